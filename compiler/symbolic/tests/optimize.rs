//! The optimizer on a small hand-made model.

use robotc_symbolic::optimize::{Options, matches};
use robotc_symbolic::{ExprId, Graph, Node, OpCount, SymbolKind, non_finite_constant, optimize};

struct Model {
    g: Graph,
    outputs: Vec<(String, ExprId)>,
}

/// T11 = C1*C2 - S1*S2*D3, T21 = S1*C2 + C1*S2*D3, GAM1 = (C1*C2 - S1*S2*D3)*L + sin(th3),
/// W1 = C1*C2*L (dead for a selection of T*).
fn model() -> Model {
    let mut g = Graph::new();
    let th1 = g.var("th1", SymbolKind::JOINT_VAR);
    let th2 = g.var("th2", SymbolKind::JOINT_VAR);
    let th3 = g.var("th3", SymbolKind::JOINT_VAR);
    let d3 = g.var("D3", SymbolKind::CONSTANT);
    let l = g.var("L", SymbolKind::CONSTANT);
    let (s1, c1, s2, c2) = (g.sin(th1), g.cos(th1), g.sin(th2), g.cos(th2));
    let a = g.mul2(c1, c2);
    let b = g.mul(&[s1, s2, d3]);
    let t11 = g.sub(a, b);
    let a2 = g.mul2(s1, c2);
    let b2 = g.mul(&[c1, s2, d3]);
    let t21 = g.add2(a2, b2);
    let s3 = g.sin(th3);
    let gl = g.mul2(t11, l);
    let gam1 = g.add2(gl, s3);
    let w1 = g.mul(&[c1, c2, l]);
    let outputs = vec![("T11".into(), t11), ("T21".into(), t21), ("GAM1".into(), gam1), ("W1".into(), w1)];
    Model { g, outputs }
}

fn symoro_names(g: &Graph, e: ExprId) -> Option<String> {
    let (f, x) = match g.node(e) {
        Node::Sin(x) => ("S", *x),
        Node::Cos(x) => ("C", *x),
        _ => return None,
    };
    match g.node(x) {
        Node::Sym(s) => Some(format!("{f}{}", g.symbol_info(*s).name.trim_start_matches("th"))),
        _ => None,
    }
}

#[test]
fn patterns() {
    assert!(matches("*", "T11"));
    assert!(matches("GAM*", "GAM12"));
    assert!(matches("T0T6*", "T0T6_11"));
    assert!(!matches("GAM*", "T11"));
    assert!(matches("T11", "T11"));
    assert!(!matches("T1", "T11"));
}

#[test]
fn default_names_and_listing() {
    let Model { mut g, outputs } = model();
    let opt = optimize(&mut g, &outputs, &["T*", "GAM*", "NOPE*"], Options::default());
    assert_eq!(opt.unmatched, vec!["NOPE*".to_string()]);
    // W1 is not selected: nothing of its own (C1*C2*L) is computed
    assert_eq!(
        opt.listing(&g),
        "X1 = sin(th1)\nX2 = cos(th1)\nX3 = sin(th2)\nX4 = cos(th2)\nX5 = X2*X4 - D3*X1*X3\n\
         T11 = X5\nT21 = X1*X4 + D3*X2*X3\nGAM1 = sin(th3) + L*X5\n"
    );
    assert_eq!(opt.intermediates, 5);
    assert_eq!(opt.after, OpCount { add: 3, mul: 7, sin: 3, cos: 2, ..Default::default() });
    // T11: 1 +, 3 *, 2 sin, 2 cos; T21 the same; GAM1: T11 again, then 1 + and 1 * and sin(th3)
    assert_eq!(opt.before, OpCount { add: 4, mul: 10, sin: 7, cos: 6, ..Default::default() });
}

#[test]
fn naming_hook() {
    let Model { mut g, outputs } = model();
    let mut hook = symoro_names;
    let opt = optimize(&mut g, &outputs, &["*"], Options { prefix: "WI", naming: Some(&mut hook) });
    assert_eq!(
        opt.listing(&g),
        "S1 = sin(th1)\nC1 = cos(th1)\nS2 = sin(th2)\nC2 = cos(th2)\nWI1 = C1*C2\nWI2 = WI1 - D3*S1*S2\n\
         S3 = sin(th3)\nT11 = WI2\nT21 = S1*C2 + D3*C1*S2\nGAM1 = S3 + L*WI2\nW1 = L*WI1\n"
    );
}

#[test]
fn negated_and_scaled_products_share_the_product() {
    let mut g = Graph::new();
    let (a, b, x, y) = (
        g.var("a", SymbolKind::GENERIC),
        g.var("b", SymbolKind::GENERIC),
        g.var("x", SymbolKind::GENERIC),
        g.var("y", SymbolKind::GENERIC),
    );
    let xy = g.mul2(x, y);
    let o1 = g.add2(a, xy);
    let o2 = g.sub(b, xy);
    let two = g.int(2);
    let o3 = g.mul(&[two, x, y]);
    let outputs = vec![("O1".to_string(), o1), ("O2".to_string(), o2), ("O3".to_string(), o3)];
    let opt = optimize(&mut g, &outputs, &["O*"], Options::default());
    assert_eq!(opt.listing(&g), "X1 = x*y\nO1 = a + X1\nO2 = b - X1\nO3 = 2*X1\n");
    assert_eq!(opt.before, OpCount { add: 2, mul: 4, ..Default::default() });
    assert_eq!(opt.after, OpCount { add: 2, mul: 2, ..Default::default() });
    assert_eq!(opt.after.to_string(), "Number of operations : 2 '+' or '-', 2 '*' or '/'");
}

#[test]
fn selection_by_exact_name_drops_the_rest() {
    let Model { mut g, outputs } = model();
    let opt = optimize(&mut g, &outputs, &["W1"], Options::default());
    assert_eq!(opt.listing(&g), "W1 = L*cos(th1)*cos(th2)\n");
    assert_eq!(opt.intermediates, 0);
}

/// A 6R arm (the guide's RX-90 geometry): T0T6 = T01·T12·…·T56 with exact α = ±π/2, 0.
/// Exercises the customized form (zeros and ±1 from the exact α) at a realistic size, and checks
/// that the optimized listing computes the same matrix.
#[test]
fn forward_kinematics_of_a_6r_arm() {
    type M = [[ExprId; 4]; 4];
    let mut g = Graph::new();
    let zero = g.int(0);
    let one = g.int(1);
    let d3 = g.var("D3", SymbolKind::CONSTANT);
    let rl4 = g.var("RL4", SymbolKind::CONSTANT);
    let alphas = [(0, 1), (-1, 2), (0, 1), (1, 2), (-1, 2), (1, 2)];
    let mut total: Option<M> = None;
    for (j, &(p, q)) in alphas.iter().enumerate() {
        let th = g.var(&format!("th{}", j + 1), SymbolKind::JOINT_VAR);
        let alpha = g.pi_times(p, q);
        let (s, c) = (g.sin(th), g.cos(th));
        let (sa, ca) = (g.sin(alpha), g.cos(alpha));
        let d = if j == 2 { d3 } else { zero };
        let r = if j == 3 { rl4 } else { zero };
        let ns = g.neg(s);
        let nsa = g.neg(sa);
        let t: M = [
            [c, ns, zero, d],
            [g.mul2(ca, s), g.mul2(ca, c), nsa, g.mul(&[nsa, r])],
            [g.mul2(sa, s), g.mul2(sa, c), ca, g.mul2(ca, r)],
            [zero, zero, zero, one],
        ];
        total = Some(match total {
            None => t,
            Some(a) => {
                let mut m = [[zero; 4]; 4];
                for (i, row) in m.iter_mut().enumerate() {
                    for (k, cell) in row.iter_mut().enumerate() {
                        let terms: Vec<ExprId> = (0..4).map(|l| g.mul2(a[i][l], t[l][k])).collect();
                        *cell = g.add(&terms);
                    }
                }
                m
            }
        });
    }
    let t = total.unwrap();
    let mut outputs = Vec::new();
    for (i, row) in t.iter().enumerate().take(3) {
        for (k, &e) in row.iter().enumerate() {
            outputs.push((format!("T0T6_{}{}", i + 1, k + 1), e));
        }
    }
    let mut hook = symoro_names;
    let opt = optimize(&mut g, &outputs, &["T0T6*"], Options { prefix: "WI", naming: Some(&mut hook) });
    assert_eq!(opt.outputs().len(), 12);
    assert!(opt.after.mul < opt.before.mul && opt.after.add < opt.before.add, "{} vs {}", opt.after, opt.before);
    assert_eq!((opt.after.sin, opt.after.cos), (6, 6), "each joint's sine and cosine once");
    // values
    let vals = [0.1, -0.7, 1.3, 0.4, -1.1, 2.0, 0.45, 0.35];
    let names = ["th1", "th2", "th3", "th4", "th5", "th6", "D3", "RL4"];
    for (n, v) in names.iter().zip(vals) {
        let s = g.symbol_by_name(n).unwrap();
        g.set_value(s, Some(v));
    }
    let roots: Vec<ExprId> = outputs.iter().map(|o| o.1).collect();
    let direct = robotc_symbolic::evaluate(&g, &roots, &|_| None).unwrap();
    let mut inter = std::collections::HashMap::new();
    let mut got = Vec::new();
    for a in &opt.assignments {
        let v = robotc_symbolic::evaluate(&g, &[a.expr], &|s| inter.get(&s).copied()).unwrap()[0];
        match a.symbol {
            Some(s) => {
                inter.insert(s, v);
            }
            None => got.push(v),
        }
    }
    for (d, o) in direct.iter().zip(&got) {
        assert!((d - o).abs() < 1e-12, "{d} vs {o}");
    }
    // rotation part is orthonormal: first column has unit norm
    let n2: f64 = (0..3).map(|i| got[i * 4].powi(2)).sum();
    assert!((n2 - 1.0).abs() < 1e-12);
    // pinned: lower is better; update when the optimizer improves
    assert_eq!(opt.after.to_string(), "Number of operations : 25 '+' or '-', 54 '*' or '/'\nFunctions : 6 sin, 6 cos");
    assert_eq!(
        opt.before.to_string(),
        "Number of operations : 55 '+' or '-', 153 '*' or '/'\nFunctions : 106 sin, 108 cos"
    );
}

/// The flattened sums of the Newton–Euler backward recursion: N = a·x + b·y + c·z + d·w is a
/// part of GAM = N + k (no node holds N alone), of P = N + e and, negated, of Q = f − N. The
/// optimizer computes N once and uses it in all three.
#[test]
fn shared_and_negated_sub_sums() {
    let mut g = Graph::new();
    let v: Vec<ExprId> = ["a", "b", "c", "d", "x", "y", "z", "w", "k", "e", "f"]
        .iter()
        .map(|n| g.var(n, SymbolKind::CONSTANT))
        .collect();
    let products: Vec<ExprId> = (0..4).map(|i| g.mul2(v[i], v[i + 4])).collect();
    let n = g.add(&products);
    let gam = g.add2(n, v[8]);
    let p = g.add2(n, v[9]);
    let q = g.sub(v[10], n);
    let outputs = vec![("GAM".into(), gam), ("P".into(), p), ("Q".into(), q)];
    let naive = 3 * (3 + 1);
    let opt = optimize(&mut g, &outputs, &["*"], Options::default());
    // N: 3 additions and 4 products once; each output one more addition
    assert_eq!(opt.after, OpCount { add: 3 + 3, mul: 4, ..OpCount::default() }, "{:?}", opt.assignments);
    assert_eq!(opt.before.add, naive);
}

/// Non-finite coefficients (what `alpha = 1/0` gave a Jacobian) break the identities sub-node
/// sharing relies on; the optimizer still lists every output, without panicking.
#[test]
fn non_finite_constants_do_not_break_the_optimizer() {
    for c in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut g = Graph::new();
        let (x, y, z) =
            (g.var("x", SymbolKind::GENERIC), g.var("y", SymbolKind::GENERIC), g.var("z", SymbolKind::GENERIC));
        let k = g.num(robotc_symbolic::Number::float(c));
        let (sx, cx) = (g.sin(x), g.cos(x));
        let a = g.mul(&[k, sx]);
        let b = g.mul(&[k, cx]);
        let s1 = g.add(&[a, b, k]);
        let kxy = g.mul(&[k, x, y]);
        let s2 = g.add(&[kxy, a, z]);
        let s3 = g.sub(s1, s2);
        let p = g.mul(&[s1, s2, k]);
        let q = g.mul(&[s1, s2]);
        let outputs: Vec<(String, ExprId)> =
            [s1, s2, s3, p, q, kxy].iter().enumerate().map(|(i, &e)| (format!("O{i}"), e)).collect();
        let opt = optimize(&mut g, &outputs, &["*"], Options::default());
        assert_eq!(opt.assignments.len() - opt.intermediates, outputs.len());
        // what the CLI refuses to emit
        let (_, found) = non_finite_constant(&g, &opt.assignments).expect("a non-finite constant is found");
        assert!(found.is_nan() && c.is_nan() || found == c, "{found} for {c}");
    }
    let Model { mut g, outputs } = model();
    let opt = optimize(&mut g, &outputs, &["*"], Options::default());
    assert_eq!(non_finite_constant(&g, &opt.assignments), None);
}
