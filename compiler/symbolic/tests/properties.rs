//! Property tests: simplification, trig rewriting and the optimizer never change a value; the
//! DAG count never exceeds the tree count.

use proptest::prelude::*;
use robotc_symbolic::optimize::Options;
use robotc_symbolic::{
    ExprId, Graph, Node, Number, SymbolId, SymbolKind, contract_trig, count_ops, count_ops_tree, evaluate, expand_trig,
    optimize, sign_f64,
};
use rustc_hash::FxHashMap;

/// A raw tree, evaluated naively without any simplification.
#[derive(Clone, Debug)]
enum Raw {
    Sym(usize),
    Rat(i64, i64),
    PiTimes(i64, i64),
    Add(Box<Raw>, Box<Raw>),
    Sub(Box<Raw>, Box<Raw>),
    Mul(Box<Raw>, Box<Raw>),
    Div(Box<Raw>, Box<Raw>),
    Neg(Box<Raw>),
    Pow(Box<Raw>, i32),
    Sin(Box<Raw>),
    Cos(Box<Raw>),
    Sqrt(Box<Raw>),
    Atan2(Box<Raw>, Box<Raw>),
    Sign(Box<Raw>),
}

const NSYM: usize = 4;

fn raw() -> impl Strategy<Value = Raw> {
    let leaf = prop_oneof![
        4 => (0..NSYM).prop_map(Raw::Sym),
        2 => (-3i64..4, prop_oneof![Just(1i64), Just(2), Just(3)]).prop_map(|(p, q)| Raw::Rat(p, q)),
        1 => (-4i64..5, prop_oneof![Just(1i64), Just(2), Just(3), Just(4), Just(6)]).prop_map(|(p, q)| Raw::PiTimes(p, q)),
    ];
    leaf.prop_recursive(5, 48, 2, |inner| {
        let b = |r: Raw| Box::new(r);
        prop_oneof![
            4 => (inner.clone(), inner.clone()).prop_map(move |(x, y)| Raw::Add(b(x), b(y))),
            3 => (inner.clone(), inner.clone()).prop_map(move |(x, y)| Raw::Sub(b(x), b(y))),
            4 => (inner.clone(), inner.clone()).prop_map(move |(x, y)| Raw::Mul(b(x), b(y))),
            1 => (inner.clone(), inner.clone()).prop_map(move |(x, y)| Raw::Div(b(x), b(y))),
            1 => inner.clone().prop_map(move |x| Raw::Neg(b(x))),
            2 => (inner.clone(), -3i32..4).prop_map(move |(x, k)| Raw::Pow(b(x), k)),
            3 => inner.clone().prop_map(move |x| Raw::Sin(b(x))),
            3 => inner.clone().prop_map(move |x| Raw::Cos(b(x))),
            1 => inner.clone().prop_map(move |x| Raw::Sqrt(b(x))),
            1 => (inner.clone(), inner.clone()).prop_map(move |(x, y)| Raw::Atan2(b(x), b(y))),
            1 => inner.prop_map(move |x| Raw::Sign(b(x))),
        ]
    })
}

/// Naive value and the largest magnitude met on the way (the scale of rounding errors).
fn eval_raw(r: &Raw, vals: &[f64]) -> (f64, f64) {
    let (v, s) = match r {
        Raw::Sym(i) => (vals[*i], 0.0),
        Raw::Rat(p, q) => (*p as f64 / *q as f64, 0.0),
        Raw::PiTimes(p, q) => (*p as f64 / *q as f64 * std::f64::consts::PI, 0.0),
        Raw::Add(a, b) | Raw::Sub(a, b) | Raw::Mul(a, b) | Raw::Div(a, b) | Raw::Atan2(a, b) => {
            let ((x, sx), (y, sy)) = (eval_raw(a, vals), eval_raw(b, vals));
            let v = match r {
                Raw::Add(..) => x + y,
                Raw::Sub(..) => x - y,
                Raw::Mul(..) => x * y,
                Raw::Div(..) => x / y,
                _ => x.atan2(y),
            };
            (v, sx.max(sy))
        }
        Raw::Neg(a) | Raw::Pow(a, _) | Raw::Sin(a) | Raw::Cos(a) | Raw::Sqrt(a) | Raw::Sign(a) => {
            let (x, s) = eval_raw(a, vals);
            let v = match r {
                Raw::Neg(_) => -x,
                Raw::Pow(_, k) => x.powi(*k),
                Raw::Sin(_) => x.sin(),
                Raw::Cos(_) => x.cos(),
                Raw::Sqrt(_) => x.sqrt(),
                _ => sign_f64(x),
            };
            (v, s)
        }
    };
    (v, s.max(v.abs()))
}

/// Whether the naive value is well conditioned enough to compare: finite, moderate, and no
/// `sign`/`atan2` evaluated next to a discontinuity (where rounding decides the branch).
fn fragile(r: &Raw, vals: &[f64]) -> bool {
    match r {
        Raw::Sym(_) | Raw::Rat(..) | Raw::PiTimes(..) => false,
        Raw::Sign(a) => eval_raw(a, vals).0.abs() < 1e-6 || fragile(a, vals),
        Raw::Atan2(a, b) => {
            let (y, x) = (eval_raw(a, vals).0, eval_raw(b, vals).0);
            (x < 1e-6 && y.abs() < 1e-6) || fragile(a, vals) || fragile(b, vals)
        }
        Raw::Sqrt(a) => eval_raw(a, vals).0 < 1e-6 || fragile(a, vals),
        Raw::Div(a, b) => eval_raw(b, vals).0.abs() < 1e-3 || fragile(a, vals) || fragile(b, vals),
        Raw::Pow(a, k) => (*k < 0 && eval_raw(a, vals).0.abs() < 1e-3) || fragile(a, vals),
        Raw::Add(a, b) | Raw::Sub(a, b) | Raw::Mul(a, b) => fragile(a, vals) || fragile(b, vals),
        Raw::Neg(a) | Raw::Sin(a) | Raw::Cos(a) => fragile(a, vals),
    }
}

fn build(g: &mut Graph, r: &Raw, syms: &[ExprId]) -> ExprId {
    match r {
        Raw::Sym(i) => syms[*i],
        Raw::Rat(p, q) => g.rat(*p, *q),
        Raw::PiTimes(p, q) => g.pi_times(*p, *q),
        Raw::Add(a, b) | Raw::Sub(a, b) | Raw::Mul(a, b) | Raw::Div(a, b) | Raw::Atan2(a, b) => {
            let (x, y) = (build(g, a, syms), build(g, b, syms));
            match r {
                Raw::Add(..) => g.add2(x, y),
                Raw::Sub(..) => g.sub(x, y),
                Raw::Mul(..) => g.mul2(x, y),
                Raw::Div(..) => g.div(x, y),
                _ => g.atan2(x, y),
            }
        }
        Raw::Neg(a) | Raw::Pow(a, _) | Raw::Sin(a) | Raw::Cos(a) | Raw::Sqrt(a) | Raw::Sign(a) => {
            let x = build(g, a, syms);
            match r {
                Raw::Neg(_) => g.neg(x),
                Raw::Pow(_, k) => g.pow(x, *k),
                Raw::Sin(_) => g.sin(x),
                Raw::Cos(_) => g.cos(x),
                Raw::Sqrt(_) => g.sqrt(x),
                _ => g.sign(x),
            }
        }
    }
}

struct Setup {
    g: Graph,
    ids: Vec<SymbolId>,
    syms: Vec<ExprId>,
}

fn setup() -> Setup {
    let mut g = Graph::new();
    let ids: Vec<SymbolId> = (0..NSYM).map(|i| g.symbol(&format!("q{}", i + 1), SymbolKind::JOINT_VAR)).collect();
    let syms = ids.iter().map(|&s| g.sym(s)).collect();
    Setup { g, ids, syms }
}

fn values(ids: &[SymbolId], vals: &[f64]) -> impl Fn(SymbolId) -> Option<f64> {
    let map: FxHashMap<SymbolId, f64> = ids.iter().copied().zip(vals.iter().copied()).collect();
    move |s| map.get(&s).copied()
}

/// Compares when the naive value is trustworthy.
fn check(r: &Raw, vals: &[f64], got: f64, what: &str) -> Result<(), TestCaseError> {
    let (want, scale) = eval_raw(r, vals);
    if !want.is_finite() || scale > 1e6 || fragile(r, vals) {
        return Ok(());
    }
    let tol = 1e-8 * scale.max(1.0);
    prop_assert!((want - got).abs() <= tol, "{what}: naive {want}, got {got} (tol {tol}) for {r:?} at {vals:?}");
    Ok(())
}

fn vals() -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-2.0f64..2.0, NSYM)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn simplification_never_changes_a_value(r in raw(), vals in vals()) {
        let Setup { mut g, ids, syms } = setup();
        let e = build(&mut g, &r, &syms);
        let got = evaluate(&g, &[e], &values(&ids, &vals)).unwrap()[0];
        check(&r, &vals, got, "simplified")?;
    }

    #[test]
    fn trig_rewrites_never_change_a_value(r in raw(), vals in vals()) {
        let Setup { mut g, ids, syms } = setup();
        let e = build(&mut g, &r, &syms);
        let x = expand_trig(&mut g, e);
        let c = contract_trig(&mut g, e);
        let xc = contract_trig(&mut g, x);
        let got = evaluate(&g, &[x, c, xc], &values(&ids, &vals)).unwrap();
        check(&r, &vals, got[0], "expanded")?;
        check(&r, &vals, got[1], "contracted")?;
        check(&r, &vals, got[2], "expanded then contracted")?;
    }

    #[test]
    fn optimizer_never_changes_an_output(rs in proptest::collection::vec(raw(), 1..4), vals in vals()) {
        let Setup { mut g, ids, syms } = setup();
        let outputs: Vec<(String, ExprId)> =
            rs.iter().enumerate().map(|(i, r)| (format!("O{}", i + 1), build(&mut g, r, &syms))).collect();
        let direct = evaluate(&g, &outputs.iter().map(|o| o.1).collect::<Vec<_>>(), &values(&ids, &vals)).unwrap();
        let opt = optimize(&mut g, &outputs, &["*"], Options::default());
        prop_assert_eq!(opt.outputs().len(), outputs.len());
        let base = values(&ids, &vals);
        let mut inter: FxHashMap<SymbolId, f64> = FxHashMap::default();
        let mut got = Vec::new();
        for a in &opt.assignments {
            let v = evaluate(&g, &[a.expr], &|s| inter.get(&s).copied().or_else(|| base(s))).unwrap()[0];
            match a.symbol {
                Some(s) => { inter.insert(s, v); }
                None => got.push(v),
            }
        }
        for (i, r) in rs.iter().enumerate() {
            // the optimizer must reproduce the simplified value bit for bit up to reassociation
            let same = (direct[i] - got[i]).abs() <= 1e-9 * direct[i].abs().max(1.0)
                || (direct[i].is_nan() && got[i].is_nan())
                || direct[i] == got[i];
            prop_assert!(same, "output {}: direct {}, optimized {}\n{}", i, direct[i], got[i], opt.listing(&g));
            check(r, &vals, got[i], "optimized")?;
        }
        prop_assert!(opt.after.add <= opt.before.add && opt.after.mul <= opt.before.mul,
            "after {:?} > before {:?}\n{}", opt.after, opt.before, opt.listing(&g));
        prop_assert!(opt.after.functions() <= opt.before.functions());
    }

    #[test]
    fn dag_count_never_exceeds_tree_count(rs in proptest::collection::vec(raw(), 1..4)) {
        let Setup { mut g, syms, .. } = setup();
        let roots: Vec<ExprId> = rs.iter().map(|r| build(&mut g, r, &syms)).collect();
        let (dag, tree) = (count_ops(&g, &roots), count_ops_tree(&g, &roots));
        prop_assert!(dag.add <= tree.add && dag.mul <= tree.mul && dag.functions() <= tree.functions(),
            "dag {:?} tree {:?}", dag, tree);
    }
}

/// Sums of products of sines and cosines of joint angles and of their sums (robot-like terms).
fn trig_sum() -> impl Strategy<Value = Vec<(i64, Vec<(bool, u8)>)>> {
    proptest::collection::vec((-2i64..3, proptest::collection::vec((any::<bool>(), 0u8..6), 1..4)), 1..7)
}

fn build_trig_sum(g: &mut Graph, syms: &[ExprId], terms: &[(i64, Vec<(bool, u8)>)]) -> ExprId {
    let mut out = Vec::new();
    for (c, fs) in terms {
        let mut prod = vec![g.int(*c)];
        for &(is_sin, a) in fs {
            let angle = match a {
                0..=2 => syms[a as usize],
                3 => g.add2(syms[0], syms[1]),
                4 => g.add2(syms[1], syms[2]),
                _ => g.sub(syms[0], syms[1]),
            };
            prod.push(if is_sin { g.sin(angle) } else { g.cos(angle) });
        }
        out.push(g.mul(&prod));
    }
    g.add(&out)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn trig_rewrites_of_robot_like_sums_never_change_a_value(terms in trig_sum(), vals in vals()) {
        let Setup { mut g, ids, syms } = setup();
        let e = build_trig_sum(&mut g, &syms, &terms);
        let x = expand_trig(&mut g, e);
        let c = contract_trig(&mut g, e);
        let xc = contract_trig(&mut g, x);
        let cx = expand_trig(&mut g, c);
        let v = evaluate(&g, &[e, x, c, xc, cx], &values(&ids, &vals)).unwrap();
        for (what, got) in ["expanded", "contracted", "expanded then contracted", "contracted then expanded"]
            .iter()
            .zip(&v[1..])
        {
            prop_assert!((v[0] - got).abs() <= 1e-9 * v[0].abs().max(1.0), "{}: {} vs {}", what, v[0], got);
        }
        // expanding is idempotent and leaves no sine or cosine of a sum
        prop_assert_eq!(expand_trig(&mut g, x), x);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// The canonical form does not depend on how an expression was written.
    #[test]
    fn canonical_form_is_independent_of_order(a in raw(), b in raw(), c in raw()) {
        let Setup { mut g, syms, .. } = setup();
        let (x, y, z) = (build(&mut g, &a, &syms), build(&mut g, &b, &syms), build(&mut g, &c, &syms));
        // floats (from atan2 of constants, divisions by zero: ±∞, NaN) do not obey algebra
        // exactly (x − x ≠ 0 for ∞, float products do not associate): exact expressions only
        let exact = (0..g.len()).all(|i| !matches!(g.node(g.id_at(i)), Node::Num(Number::Float(_))));
        if !exact {
            return Ok(());
        }
        prop_assert_eq!(g.add2(x, y), g.add2(y, x));
        prop_assert_eq!(g.mul2(x, y), g.mul2(y, x));
        let l = g.add2(x, y);
        let r = g.add2(y, z);
        prop_assert_eq!(g.add2(l, z), g.add2(x, r));
        let l = g.mul2(x, y);
        let r = g.mul2(y, z);
        prop_assert_eq!(g.mul2(l, z), g.mul2(x, r));
        let zero = g.int(0);
        prop_assert_eq!(g.sub(x, x), zero);
        let n = g.neg(x);
        prop_assert_eq!(g.neg(n), x);
        let d = g.sub(x, y);
        let e = g.sub(y, x);
        prop_assert_eq!(g.cos(d), g.cos(e));
        let sd = g.sin(d);
        let se = g.sin(e);
        prop_assert_eq!(g.neg(sd), se);
    }
}
