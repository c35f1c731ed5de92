mod common;
use common::robot;
use robotc_models::inverse_geometric::{Request, paul, problem};
use robotc_symbolic::Node;

#[test]
fn debug() {
    let file = std::env::var("ROBOT").unwrap();
    let r = robot(&file);
    let p = problem(&r, &Request::default()).unwrap();
    let t = std::time::Instant::now();
    let m = paul::paul(&p).unwrap();
    eprintln!("{:?}", t.elapsed());
    for s in &m.steps {
        eprintln!("{:?} {:?} {} branches {}", s.solves, s.equation, s.source, s.branch_count());
        for n in &s.intermediates {
            eprintln!("   {} = {}", n.name, m.graph.print(n.expr));
        }
        if let Some(f) = &s.free { eprintln!("   free: {}", f.text); }
    }
    let q: Vec<f64> = std::env::var("Q").unwrap().split(',').map(|x| x.trim().parse().unwrap()).collect();
    let u0 = p.u0_at(&q, &|_| None).unwrap();
    let g = &p.graph;
    let mut vals = std::collections::HashMap::new();
    for (r, row) in p.desired.m.iter().enumerate() { for (c, &e) in row.iter().enumerate() { if let Node::Sym(s) = g.node(e) { vals.insert(*s, u0[r][c]); } } }
    let sol = m.solve(&|s| vals.get(&s).copied()).unwrap();
    for s in &sol.solutions { eprintln!("{:?}", s.values); }
    eprintln!("failed {:?}", sol.failed);
}
