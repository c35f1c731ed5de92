//! The inverse geometric model of closed-loop robots (2.3.8): the active joints off the direct
//! path from the loops' constraint equations, checked against the numeric loop closure
//! (`close_loops`) on the SR400 and the AKR-3000 (guide examples 1.3, 1.4).

mod common;

use common::{robot, wrap};

use std::collections::HashMap;
use std::f64::consts::PI;

use robotc_models::inverse_geometric::loops::{loop_relations, with_loop_joints};
use robotc_models::inverse_geometric::problem::POSE_INPUTS;
use robotc_models::inverse_geometric::{Choice, Request, automatic, problem};
use robotc_models::loops::{self, Rng};

/// Values of the SR400's lengths (all symbolic in the spec).
fn sr400_lengths() -> HashMap<String, f64> {
    [("d2", 0.3), ("d3", 0.7), ("d4", 0.25), ("RL4", 0.8), ("d8", 0.35)]
        .iter()
        .map(|(n, v)| (n.to_string(), *v))
        .collect()
}

/// The loops closed at the active values `active`, in the assembly mode of the spec's own
/// explicit solution (`loop-solution`, passive joints over active ones): the closure starts
/// there. Returns every loop variable.
fn closed_in_the_explicit_mode(r: &robotc_ir::Robot, active: &HashMap<String, f64>) -> HashMap<String, f64> {
    let start: HashMap<String, f64> = loops::explicit_solution(r)
        .iter()
        .map(|(q, e)| (q.clone(), e.eval(&|s| active.get(s).copied()).expect("numeric")))
        .collect();
    loops::close_loops(r, active, &start).expect("the loops close")
}

/// The SR400's direct path is 1 … 6 (θ3 passive); θ7, active, is off it. At random closed
/// configurations (the active joints at random, the loop closed numerically), the relation
/// gives θ7 back from the path's θ2, θ3.
#[test]
fn sr400_theta7_from_the_direct_path_matches_the_numeric_closure() {
    let r = robot("std/robots/sr400.symo");
    let p = problem(&r, &Request { terminal: Some(6), ..Request::default() }).expect("the chain 1 … 6");
    assert_eq!(p.loop_joints, vec![7]);
    let relations = loop_relations(&r, &p).expect("the parallelogram has an explicit form");
    assert_eq!(relations.len(), 1);
    let t7 = &relations[0];
    assert_eq!((t7.q.as_str(), t7.loop_name.as_str()), ("t7", "parallelogram"));
    // only the path's joint variables (and constants) are read
    let path = ["t1", "t2", "t3", "t4", "t5", "t6"];
    assert!(t7.expr.symbols().iter().all(|s| path.contains(s)), "{}", t7.expr.guide());
    let mut rng = Rng::new(16);
    for _ in 0..20 {
        let mut active = sr400_lengths();
        for q in ["t1", "t2", "t4", "t5", "t6", "t7"] {
            active.insert(q.to_string(), rng.sym(PI));
        }
        let closed = closed_in_the_explicit_mode(&r, &active);
        let value = |s: &str| closed.get(s).or(active.get(s)).copied();
        let got = t7.expr.eval(&value).expect("numeric");
        assert!(wrap(got - active["t7"]).abs() < 1e-9, "t7 = {got}, closed at {}", active["t7"]);
    }
}

/// The whole inverse geometric model of the SR400 (2.3.8): at random active configurations, the
/// loop closed numerically, the pose of the terminal frame 6 → the model of the direct path
/// with θ7 appended → every solution, its loop closed from its active joints, gives back its
/// passive θ3 and reproduces the pose; the original active joints are among the solutions.
#[test]
fn sr400_every_solution_closes_its_loop_and_reproduces_the_pose() {
    let r = robot("std/robots/sr400.symo");
    let p = problem(&r, &Request { terminal: Some(6), ..Request::default() }).expect("the chain 1 … 6");
    let model = match automatic(&p).expect("a method applies") {
        Choice::ClosedForm(m) => with_loop_joints(&r, &p, m).expect("the parallelogram has an explicit form"),
        Choice::General(why) => panic!("no closed form: {why}"),
    };
    let names: Vec<&str> = model.unknowns.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(names, ["t1", "t2", "t3", "t4", "t5", "t6", "t7"]);
    let lengths = sr400_lengths();
    let param = |s: &str| lengths.get(s).copied();
    let active_names = ["t1", "t2", "t4", "t5", "t6", "t7"];
    let mut rng = Rng::new(2308);
    for _ in 0..10 {
        let mut active = lengths.clone();
        for q in active_names {
            active.insert(q.to_string(), rng.sym(PI));
        }
        let closed = closed_in_the_explicit_mode(&r, &active);
        let at = |q: &str| closed.get(q).or(active.get(q)).copied().expect("every joint");
        let path_q: Vec<f64> = names[..6].iter().map(|q| at(q)).collect();
        let u0 = p.u0_at(&path_q, &param).expect("numeric");
        let inputs: HashMap<&str, f64> = POSE_INPUTS
            .iter()
            .enumerate()
            .flat_map(|(r, row)| row.iter().enumerate().map(move |(s, n)| (*n, u0[r][s])))
            .collect();
        let answer = model
            .solve(&|s| {
                let name = model.graph.symbol_info(s).name.as_str();
                inputs.get(name).copied().or(param(name))
            })
            .expect("numeric");
        assert!(!answer.solutions.is_empty(), "{:?}", answer.reason());
        let mut found = false;
        for sol in &answer.solutions {
            let value = |q: &str| sol.values[names.iter().position(|n| *n == q).expect("an unknown")];
            let u = p.u0_at(&sol.values[..6], &param).expect("numeric");
            for (row, want) in u.iter().zip(&u0) {
                for (x, y) in row.iter().zip(want) {
                    assert!((x - y).abs() < 1e-9, "pose {u:?} vs {u0:?}");
                }
            }
            let mut its_active = lengths.clone();
            its_active.extend(active_names.iter().map(|q| (q.to_string(), value(q))));
            let its_closure = closed_in_the_explicit_mode(&r, &its_active);
            assert!(
                wrap(its_closure["t3"] - value("t3")).abs() < 1e-9,
                "t3 {} vs closure {}",
                value("t3"),
                its_closure["t3"]
            );
            found |= active_names.iter().all(|q| wrap(value(q) - active[*q]).abs() < 1e-9);
        }
        assert!(found, "the original active joints are not among {:?}", answer.solutions);
    }
}

/// The AKR-3000's prismatic joints 5 and 6 are distances across its planar loops: no affine
/// relation or angle sum gives them, and the refusal names the loop and the joint.
#[test]
fn akr3000_loop_joints_without_an_explicit_form_are_refused_by_loop() {
    let r = robot("std/robots/akr3000.symo");
    let p = problem(&r, &Request::default()).expect("the chain 1, 2, 7, 8, 9, 10");
    assert_eq!(p.loop_joints, vec![5, 6]);
    let refusal = loop_relations(&r, &p).expect_err("r5 is a distance");
    assert!(refusal.obstacle.contains("loop `loop1`") && refusal.obstacle.contains("r5"), "{}", refusal.obstacle);
    assert!(refusal.hint.is_some());
}

/// A robot without loops has no loop joint and no relation.
#[test]
fn an_open_chain_has_no_loop_relation() {
    let r = robot("std/robots/rx90.symo");
    let p = problem(&r, &Request::default()).expect("6R");
    assert!(p.loop_joints.is_empty());
    assert_eq!(loop_relations(&r, &p), Ok(Vec::new()));
}
