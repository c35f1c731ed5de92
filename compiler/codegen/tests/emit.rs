//! Data-driven tests of the emitters: a few listings built with robotc_symbolic, evaluated with
//! `robotc_symbolic::evaluate` at random points, and the generated code compiled and run (for
//! every language whose toolchain is on this machine) with all cases in one program.
//!
//! Values are compared with a relative tolerance of 1e-12 and an absolute floor of 1e-12 for
//! values below 1 in magnitude (the code and `evaluate` may round differently).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use robotc_codegen::{Listing, c, fortran, json, julia, listing, matlab, python, rust};
use robotc_symbolic::optimize::Options;
use robotc_symbolic::{
    ExprId, Graph, LinearSolve, Node, Optimized, Rhs, SolveMethod, SymbolId, SymbolKind, Then, evaluate, optimize,
};

// ---- cases ---------------------------------------------------------------------------------

struct Case {
    model: &'static str,
    robot: &'static str,
    g: Graph,
    roots: Vec<ExprId>,
    opt: Optimized,
    /// Extra points (values by symbol name), besides the random ones.
    special: Vec<Vec<(&'static str, f64)>>,
    /// A numeric linear solve over the outputs.
    solve: Option<LinearSolve>,
    /// For a solve in the middle: the outputs after it, as expressions over the inputs and the
    /// symbols of X (`roots` are then those of the solve's inputs).
    then_roots: Vec<ExprId>,
}

impl Case {
    fn listing(&self) -> Listing<'_> {
        Listing::new(self.model, self.robot, &self.g, &self.opt).with_solve(self.solve.clone())
    }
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

fn finish(
    model: &'static str,
    robot: &'static str,
    mut g: Graph,
    outputs: Vec<(String, ExprId)>,
    hook: bool,
    special: Vec<Vec<(&'static str, f64)>>,
) -> Case {
    let roots = outputs.iter().map(|(_, e)| *e).collect();
    let opt = if hook {
        let mut h = symoro_names;
        optimize(&mut g, &outputs, &["*"], Options { prefix: "X", naming: Some(&mut h) })
    } else {
        optimize(&mut g, &outputs, &["*"], Options::default())
    };
    Case { model, robot, g, roots, opt, special, solve: None, then_roots: Vec::new() }
}

/// The planar 2R arm: 0T2 (rotation and position) with SYMORO+ names S1, C1, …
fn arm2r() -> Case {
    let mut g = Graph::new();
    let th1 = g.var("th1", SymbolKind::JOINT_VAR);
    let th2 = g.var("th2", SymbolKind::JOINT_VAR);
    let l1 = g.var("L1", SymbolKind::CONSTANT);
    let l2 = g.var("L2", SymbolKind::CONSTANT);
    let (s1, c1, s2, c2) = (g.sin(th1), g.cos(th1), g.sin(th2), g.cos(th2));
    let a = g.mul2(c1, c2);
    let b = g.mul2(s1, s2);
    let t11 = g.sub(a, b);
    let a = g.mul2(s1, c2);
    let b = g.mul2(c1, s2);
    let t21 = g.add2(a, b);
    let t12 = g.neg(t21);
    let a = g.mul2(l1, c1);
    let b = g.mul2(l2, t11);
    let px = g.add2(a, b);
    let a = g.mul2(l1, s1);
    let b = g.mul2(l2, t21);
    let py = g.add2(a, b);
    let outputs = vec![
        ("T0T211".to_string(), t11),
        ("T0T212".to_string(), t12),
        ("T0T221".to_string(), t21),
        ("T0T222".to_string(), t11),
        ("T0T214".to_string(), px),
        ("T0T224".to_string(), py),
    ];
    finish("fgm", "arm2r", g, outputs, true, vec![vec![("th1", 0.0), ("th2", 0.0), ("L1", 1.0), ("L2", 0.5)]])
}

/// Every node kind, rational constants, π/2, negative powers, a constant output, an output
/// that is an input, and names that are keywords somewhere (`in`, `end`, `lambda`).
fn mixed() -> Case {
    let mut g = Graph::new();
    let x = g.var("x", SymbolKind::GENERIC);
    let y = g.var("y", SymbolKind::GENERIC);
    let z = g.var("z", SymbolKind::VELOCITY);
    let kin = g.var("in", SymbolKind::CONSTANT);
    let kend = g.var("end", SymbolKind::INERTIAL);
    let lam = g.var("lambda", SymbolKind::GRAVITY);
    let third = g.rat(1, 3);
    let half_pi = g.pi_times(1, 2);
    let x2 = g.pow(x, 2);
    let y2 = g.pow(y, 2);
    let r2 = g.add(&[x2, y2, third]);
    let e1 = g.sqrt(r2);
    let xm = g.sub(x, half_pi);
    let e2 = g.atan2(y, xm);
    let d = g.sub(x, y);
    let sg = g.sign(d);
    let x3 = g.pow(x, 3);
    let one = g.int(1);
    let y2p1 = g.add2(y2, one);
    let q = g.div(x3, y2p1);
    let e3 = g.mul2(sg, q);
    let two = g.int(2);
    let ty = g.mul2(two, y);
    let xty = g.add2(x, ty);
    let p = g.pow(xty, -2);
    let three = g.int(3);
    let z3 = g.div(z, three);
    let cz = g.cos(z3);
    let zs = g.add2(z, half_pi);
    let sz = g.sin(zs); // = cos z
    let czsz = g.mul2(cz, sz);
    let e4 = g.add2(p, czsz);
    let inv = g.pow(kin, -1);
    let seven_halves = g.rat(7, 2);
    let e5 = g.sub(inv, seven_halves);
    let e6 = g.rat(5, 7);
    let d3 = g.pow(d, 3);
    let z2 = g.pow(z, 2);
    let z2p2 = g.add2(z2, two);
    let sq = g.sqrt(z2p2);
    let e7 = g.mul2(d3, sq);
    let tenth = g.float(0.1);
    let ke = g.mul2(tenth, kend);
    let sz0 = g.sign(z);
    let lam5 = g.pow(lam, 5);
    let e8 = g.add(&[ke, sz0, lam5, e7]);
    let e9 = g.mul(&[e1, e2, p]);
    let m = g.pow(xty, -3);
    let e10 = g.mul(&[x, m, sq]);
    let outputs = vec![
        ("E1".to_string(), e1),
        ("E2".to_string(), e2),
        ("E3".to_string(), e3),
        ("E4".to_string(), e4),
        ("E5".to_string(), e5),
        ("E6".to_string(), e6),
        ("E7".to_string(), e7),
        ("E8".to_string(), e8),
        ("E9".to_string(), e9),
        ("E10".to_string(), e10),
        ("x".to_string(), x),
    ];
    // x = y: sign(x - y) = 0; z = 0: sign(z) = 0
    let special = vec![vec![("x", 0.75), ("y", 0.75), ("z", 0.0), ("in", 2.0), ("end", -1.0), ("lambda", 1.5)]];
    finish("mix", "test", g, outputs, false, special)
}

/// A small deterministic generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `e² + 1/3`: positive, so it can be divided by and square-rooted.
fn positive(g: &mut Graph, e: ExprId) -> ExprId {
    let sq = g.pow(e, 2);
    let t = g.rat(1, 3);
    g.add2(sq, t)
}

fn random_expr(g: &mut Graph, rng: &mut Rng, vars: &[ExprId], depth: u32) -> ExprId {
    if depth == 0 || rng.below(5) == 0 {
        return match rng.below(6) {
            0 => {
                let (p, q) = [(1, 3), (-7, 2), (2, 1), (-1, 1), (5, 4)][rng.below(5) as usize];
                g.rat(p, q)
            }
            1 => g.pi_times(1, 2),
            _ => vars[rng.below(vars.len() as u64) as usize],
        };
    }
    let a = random_expr(g, rng, vars, depth - 1);
    match rng.below(12) {
        0 | 1 => {
            let b = random_expr(g, rng, vars, depth - 1);
            g.add2(a, b)
        }
        2 => {
            let b = random_expr(g, rng, vars, depth - 1);
            g.sub(a, b)
        }
        3 | 4 => {
            let b = random_expr(g, rng, vars, depth - 1);
            g.mul2(a, b)
        }
        5 => {
            let b = random_expr(g, rng, vars, depth - 1);
            let p = positive(g, b);
            g.div(a, p)
        }
        6 => {
            let k = [2, 3, -2, -1][rng.below(4) as usize];
            if k < 0 {
                let p = positive(g, a);
                g.pow(p, k)
            } else {
                g.pow(a, k)
            }
        }
        7 => g.sin(a),
        8 => g.cos(a),
        9 => {
            let p = positive(g, a);
            g.sqrt(p)
        }
        10 => {
            let b = random_expr(g, rng, vars, depth - 1);
            g.atan2(a, b)
        }
        _ => g.sign(a),
    }
}

fn random_case(seed: u64, model: &'static str) -> Case {
    let mut g = Graph::new();
    let vars: Vec<ExprId> =
        ["q1", "q2", "QP1", "M2"].iter().enumerate().map(|(i, n)| g.var(n, SymbolKind(i as u8 + 1))).collect();
    let mut rng = Rng(seed);
    // a shared pool so that the optimizer finds common subexpressions
    let pool: Vec<ExprId> = (0..4).map(|_| random_expr(&mut g, &mut rng, &vars, 2)).collect();
    let mut all = vars.clone();
    all.extend(&pool);
    let outputs: Vec<(String, ExprId)> =
        (0..8).map(|i| (format!("OUT{}", i + 1), random_expr(&mut g, &mut rng, &all, 3))).collect();
    finish(model, "rand", g, outputs, false, vec![])
}

fn matrix_names(p: &str, n: usize, m: usize) -> Vec<Vec<String>> {
    (0..n).map(|r| (0..m).map(|c| format!("{p}{}{}", r + 1, c + 1)).collect()).collect()
}

/// A 3×3 LU solve with two right-hand sides, −B, over random entries (pivoting happens).
fn lu_case() -> Case {
    let mut g = Graph::new();
    let vars: Vec<ExprId> = ["q1", "q2", "L"].iter().map(|n| g.var(n, SymbolKind::JOINT_VAR)).collect();
    let mut rng = Rng(0xABCD);
    let mut outputs = Vec::new();
    for (p, cols) in [("A", 3), ("B", 2)] {
        for row in matrix_names(p, 3, cols) {
            for name in row {
                let e = random_expr(&mut g, &mut rng, &vars, 2);
                outputs.push((name, e));
            }
        }
    }
    let mut case = finish("lus", "solve", g, outputs, false, vec![]);
    case.solve = Some(LinearSolve {
        method: SolveMethod::Lu,
        a: matrix_names("A", 3, 3),
        b: Rhs::Matrix(matrix_names("B", 3, 2)),
        negate: true,
        x: matrix_names("X", 3, 2),
        then: None,
    });
    case
}

/// A = G·Gᵀ + I (symmetric positive definite) of a random 3×3 G, inverted by Cholesky.
fn cholesky_case() -> Case {
    let mut g = Graph::new();
    let vars: Vec<ExprId> = ["t1", "t2"].iter().map(|n| g.var(n, SymbolKind::JOINT_VAR)).collect();
    let mut rng = Rng(0x5EED);
    let gm: Vec<Vec<ExprId>> =
        (0..3).map(|_| (0..3).map(|_| random_expr(&mut g, &mut rng, &vars, 2)).collect()).collect();
    let mut outputs = Vec::new();
    for (r, row) in matrix_names("M", 3, 3).into_iter().enumerate() {
        for (c, name) in row.into_iter().enumerate() {
            let mut terms: Vec<ExprId> = (0..3).map(|k| g.mul2(gm[r][k], gm[c][k])).collect();
            if r == c {
                terms.push(g.int(1));
            }
            outputs.push((name, g.add(&terms)));
        }
    }
    let mut case = finish("chol", "solve", g, outputs, false, vec![]);
    case.solve = Some(LinearSolve {
        method: SolveMethod::Cholesky,
        a: matrix_names("M", 3, 3),
        b: Rhs::Identity,
        negate: false,
        x: matrix_names("MI", 3, 3),
        then: None,
    });
    case
}

/// A 1×1 LU solve with one right-hand side (the degenerate shapes of the emitters).
fn scalar_solve_case() -> Case {
    let mut g = Graph::new();
    let x = g.var("x", SymbolKind::GENERIC);
    let c = g.cos(x);
    let two = g.int(2);
    let a = g.add2(two, c);
    let b = g.sin(x);
    let mut case = finish("one", "solve", g, vec![("A11".into(), a), ("B11".into(), b)], false, vec![]);
    case.solve = Some(LinearSolve {
        method: SolveMethod::Lu,
        a: matrix_names("A", 1, 1),
        b: Rhs::Matrix(matrix_names("B", 1, 1)),
        negate: false,
        x: matrix_names("X", 1, 1),
        then: None,
    });
    case
}

/// A solve in the middle: A = G·Gᵀ + I (3×3, so LU never meets a zero pivot) and B (3×1) of
/// random expressions, W = −A⁻¹B, then outputs that read W11 and W21 (not W31: an entry nothing
/// reads is not bound) and sines that the part before the solve shares, so that intermediates
/// after the solve read intermediates before it.
fn continued_solve_case() -> Case {
    let mut g = Graph::new();
    let vars: Vec<ExprId> = ["t1", "t2", "u"].iter().map(|n| g.var(n, SymbolKind::JOINT_VAR)).collect();
    let mut rng = Rng(0xC0_2719);
    let gm: Vec<Vec<ExprId>> =
        (0..3).map(|_| (0..3).map(|_| random_expr(&mut g, &mut rng, &vars, 2)).collect()).collect();
    let mut before = Vec::new();
    for (r, row) in matrix_names("A", 3, 3).into_iter().enumerate() {
        for (c, name) in row.into_iter().enumerate() {
            let mut terms: Vec<ExprId> = (0..3).map(|k| g.mul2(gm[r][k], gm[c][k])).collect();
            if r == c {
                terms.push(g.int(1));
            }
            before.push((name, g.add(&terms)));
        }
    }
    let s1 = g.sin(vars[0]);
    for name in matrix_names("B", 3, 1).into_iter().flatten() {
        let e = random_expr(&mut g, &mut rng, &vars, 2);
        before.push((name, g.mul2(s1, e)));
    }
    let w: Vec<ExprId> = ["W11", "W21"].iter().map(|n| g.var(n, SymbolKind::INTERMEDIATE)).collect();
    let shared = g.mul(&[w[0], w[1], s1]);
    let c2 = g.cos(vars[1]);
    let after = vec![
        ("OUT1".to_string(), g.add(&[shared, w[0], vars[2]])),
        ("OUT2".to_string(), g.add(&[shared, c2])),
        ("OUT3".to_string(), g.mul(&[w[1], c2, s1])),
    ];
    let all: Vec<(String, ExprId)> = before.iter().chain(&after).cloned().collect();
    let opt = optimize(&mut g, &all, &["*"], Options::default());
    // the intermediates that read W (through others too) move after the solve
    let mut late: Vec<SymbolId> = ["W11", "W21"].iter().map(|n| g.symbol_by_name(n).unwrap()).collect();
    let reads = |g: &Graph, e: ExprId, late: &[SymbolId]| {
        let mut stack = vec![e];
        while let Some(x) = stack.pop() {
            match g.node(x) {
                Node::Sym(s) if late.contains(s) => return true,
                _ => stack.extend(g.children(x)),
            }
        }
        false
    };
    let (mut early, mut moved) = (Vec::new(), Vec::new());
    for a in &opt.assignments[..opt.intermediates] {
        if reads(&g, a.expr, &late) {
            late.extend(a.symbol);
            moved.push(a.clone());
        } else {
            early.push(a.clone());
        }
    }
    assert!(!early.is_empty() && !moved.is_empty(), "intermediates on both sides of the solve");
    let outputs = &opt.assignments[opt.intermediates..];
    let assignments: Vec<_> =
        early.iter().chain(&outputs[..before.len()]).chain(&moved).chain(&outputs[before.len()..]).cloned().collect();
    let then = Then { intermediates: moved.len(), outputs: after.iter().map(|(n, _)| n.clone()).collect() };
    let opt = Optimized { assignments, intermediates: early.len(), ..opt };
    Case {
        model: "mid",
        robot: "solve",
        roots: before.iter().map(|(_, e)| *e).collect(),
        then_roots: after.iter().map(|(_, e)| *e).collect(),
        g,
        opt,
        special: vec![],
        solve: Some(LinearSolve {
            method: SolveMethod::Lu,
            a: matrix_names("A", 3, 3),
            b: Rhs::Matrix(matrix_names("B", 3, 1)),
            negate: true,
            x: matrix_names("W", 3, 1),
            then: Some(then),
        }),
    }
}

/// The cases the compiled and run tests take: [`cases`] and the solve cases.
fn runnable() -> (Vec<Case>, Vec<Data>) {
    let mut cases = cases();
    cases.extend([lu_case(), cholesky_case(), scalar_solve_case(), continued_solve_case()]);
    let data: Vec<Data> = cases.iter().enumerate().map(|(i, c)| data(c, 1000 + i as u64)).collect();
    (cases, data)
}

/// The reference of the solve: A·X = ±B by Gaussian elimination with partial pivoting (a
/// Cholesky A is symmetric positive definite, which LU solves as well), its residual checked.
#[allow(clippy::needless_range_loop)] // the textbook loops, indices as in the algorithm
fn reference_solve(s: &LinearSolve, value: &HashMap<String, f64>) -> Vec<f64> {
    let (n, m) = (s.n(), s.m());
    let a0: Vec<Vec<f64>> = s.a.iter().map(|r| r.iter().map(|x| value[x]).collect()).collect();
    let sign = if s.negate { -1.0 } else { 1.0 };
    let b0: Vec<Vec<f64>> = match &s.b {
        Rhs::Identity => (0..n).map(|i| (0..n).map(|j| if i == j { sign } else { 0.0 }).collect()).collect(),
        Rhs::Matrix(b) => b.iter().map(|r| r.iter().map(|x| sign * value[x]).collect()).collect(),
    };
    let (mut a, mut b) = (a0.clone(), b0.clone());
    for k in 0..n {
        let p = (k..n).fold(k, |p, i| if a[i][k].abs() > a[p][k].abs() { i } else { p });
        assert!(a[p][k] != 0.0, "singular reference matrix");
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            for j in k..n {
                a[i][j] -= f * a[k][j];
            }
            for j in 0..m {
                b[i][j] -= f * b[k][j];
            }
        }
    }
    let mut x = vec![vec![0.0; m]; n];
    for i in (0..n).rev() {
        for j in 0..m {
            let t: f64 = (i + 1..n).map(|c| a[i][c] * x[c][j]).sum();
            x[i][j] = (b[i][j] - t) / a[i][i];
        }
    }
    for i in 0..n {
        for j in 0..m {
            let r: f64 = (0..n).map(|c| a0[i][c] * x[c][j]).sum();
            assert!(close(r, b0[i][j], 1e-9), "residual of the reference solve: {r} vs {}", b0[i][j]);
        }
    }
    x.into_iter().flatten().collect()
}

fn cases() -> Vec<Case> {
    vec![arm2r(), mixed(), random_case(0x9e37_79b9_7f4a_7c15, "r1"), random_case(12345, "r2"), random_case(777, "r3")]
}

// ---- reference values ----------------------------------------------------------------------

/// Input points (by listing input position) and the expected outputs at each.
struct Data {
    points: Vec<Vec<f64>>,
    expected: Vec<Vec<f64>>,
}

fn data(case: &Case, seed: u64) -> Data {
    let l = case.listing();
    let mut rng = Rng(seed);
    let mut points: Vec<Vec<f64>> = (0..4).map(|_| l.inputs.iter().map(|_| rng.uniform(-2.0, 2.0)).collect()).collect();
    for sp in &case.special {
        points.push(
            l.inputs
                .iter()
                .map(|i| {
                    sp.iter().find(|(n, _)| *n == i.name).map(|(_, v)| *v).expect("special point names every input")
                })
                .collect(),
        );
    }
    let mut expected = Vec::new();
    for pt in &points {
        let by_sym: HashMap<SymbolId, f64> = l.inputs.iter().zip(pt).map(|(i, v)| (i.symbol, *v)).collect();
        // the original expressions
        let orig = evaluate(&case.g, &case.roots, &|s| by_sym.get(&s).copied()).expect("all inputs given");
        // the optimized assignments, in order (the shape the generated code computes)
        let mut vals = by_sym.clone();
        let mut outs = Vec::new();
        let mut by_name: HashMap<String, f64> = HashMap::new();
        let split = l.assignments.len() - l.solve.as_ref().map_or(0, LinearSolve::after);
        for (k, a) in l.assignments[..split].iter().enumerate() {
            let v = evaluate(&case.g, &[a.expr], &|s| vals.get(&s).copied()).expect("defined before use")[0];
            by_name.insert(a.name.clone(), v);
            match a.symbol {
                Some(s) if k < l.intermediates => {
                    vals.insert(s, v);
                }
                _ => outs.push(v),
            }
        }
        for (o, e) in orig.iter().zip(&outs) {
            assert!(close(*o, *e, 1e-9), "{}: optimized {e} vs original {o}", case.model);
        }
        if let Some(s) = &l.solve {
            outs = reference_solve(s, &by_name);
        }
        if let Some(s) = l.solve.as_ref().filter(|s| s.then.is_some()) {
            // the outputs after the solve: the original expressions at X
            let mut at = by_sym.clone();
            for (name, v) in s.results().iter().zip(&outs) {
                at.extend(case.g.symbol_by_name(name).map(|x| (x, *v)));
            }
            outs = evaluate(&case.g, &case.then_roots, &|s| at.get(&s).copied()).expect("inputs and X given");
        }
        expected.push(outs);
    }
    Data { points, expected }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

/// Compares the numbers printed by a driver (one per line, case by case, point by point).
fn check_output(lang: &str, text: &str, cases: &[Case], data: &[Data]) {
    let got: Vec<f64> = text
        .split_whitespace()
        .map(|t| t.parse::<f64>().unwrap_or_else(|_| panic!("{lang}: not a number: {t:?}\n{text}")))
        .collect();
    let mut i = 0;
    for (case, d) in cases.iter().zip(data) {
        let outs = case.listing().outputs;
        for (p, exp) in d.expected.iter().enumerate() {
            for (k, e) in exp.iter().enumerate() {
                let g = *got.get(i).unwrap_or_else(|| panic!("{lang}: output too short ({} numbers)", got.len()));
                assert!(
                    close(g, *e, 1e-12),
                    "{lang}: {} point {p} output {}: got {g:e}, expected {e:e}",
                    case.model,
                    outs[k]
                );
                i += 1;
            }
        }
    }
    assert_eq!(i, got.len(), "{lang}: extra numbers");
}

// ---- tools ---------------------------------------------------------------------------------

#[path = "../../test-support/compile.rs"]
mod compile;

use compile::{lit, run};

fn temp_dir(name: &str) -> PathBuf {
    compile::temp_dir(&format!("codegen_{name}"))
}

fn all() -> (Vec<Case>, Vec<Data>) {
    let cases = cases();
    let data: Vec<Data> = cases.iter().enumerate().map(|(i, c)| data(c, 1000 + i as u64)).collect();
    (cases, data)
}

// ---- compiled and run ----------------------------------------------------------------------

#[test]
#[cfg_attr(not(have_gcc), ignore = "gcc is not on PATH")]
fn c_compiles_warning_free_and_matches() {
    let (cases, data) = runnable();
    let dir = temp_dir("c");
    let mut driver = String::from("#include <stdio.h>\n");
    let mut body = String::new();
    let mut files: Vec<String> = Vec::new();
    for (case, d) in cases.iter().zip(&data) {
        let l = case.listing();
        let code = c::emit(&l);
        std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
        std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
        files.push(code.source_name.clone());
        driver.push_str(&format!("#include \"{}\"\n", code.header_name));
        for pt in &d.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            let vals = if vals.is_empty() { "0.0".to_string() } else { vals.join(", ") };
            body.push_str(&format!(
                "    {{\n        const double in[] = {{{vals}}};\n        double out[{m}];\n        int k;\n        {f}_array(in, out);\n        for (k = 0; k < {m}; k++) printf(\"%.17g\\n\", out[k]);\n    }}\n",
                m = l.outputs.len(),
                f = code.function
            ));
        }
    }
    driver.push_str(&format!("\nint main(void)\n{{\n{body}    return 0;\n}}\n"));
    std::fs::write(dir.join("driver.c"), driver).unwrap();
    let out = compile::gcc_driver(&dir, "-O1", &files);
    check_output("C", &out, &cases, &data);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "rustc is not on PATH")]
fn rust_compiles_warning_free_and_matches() {
    let (cases, data) = runnable();
    let dir = temp_dir("rust");
    let mut main = String::from("#![allow(dead_code)]\n");
    let mut body = String::new();
    for (i, (case, d)) in cases.iter().zip(&data).enumerate() {
        let l = case.listing();
        let src = rust::emit(&l);
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        // each module alone as a library crate, warnings denied
        compile::rustc_check_lib(&dir, &src.file_name, i);
        main.push_str(&format!("#[path = \"{}\"]\nmod m{i};\n", src.file_name));
        for pt in &d.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            body.push_str(&format!(
                "    for v in m{i}::{}_array(&[{}]){} {{\n        println!(\"{{v:e}}\");\n    }}\n",
                src.function,
                vals.join(", "),
                if l.has_status() { ".unwrap()" } else { "" }
            ));
        }
    }
    main.push_str(&format!("\nfn main() {{\n{body}}}\n"));
    std::fs::write(dir.join("main.rs"), main).unwrap();
    run(&dir, "rustc", &["--edition", "2021", "-D", "warnings", "-o", "main", "main.rs"]);
    let out = run(&dir, "./main", &[]);
    check_output("Rust", &out, &cases, &data);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The `libm` version this workspace locks (the test crate must resolve offline to it).
fn locked_libm_version() -> String {
    let lock = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../Cargo.lock");
    let lock = std::fs::read_to_string(&lock).unwrap_or_else(|e| panic!("{}: {e}", lock.display()));
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == "name = \"libm\"" {
            let v = lines.next().and_then(|v| v.trim().strip_prefix("version = \"")).and_then(|v| v.strip_suffix('"'));
            return v.expect("a version line after the name").to_owned();
        }
    }
    panic!("libm is not in Cargo.lock (it is a dev-dependency of robotc_codegen)")
}

#[test]
fn rust_no_std_compiles_and_matches() {
    let (cases, data) = runnable();
    let dir = temp_dir("rust_no_std");
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let version = locked_libm_version();
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"robotc_no_std_check\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
             [dependencies]\nlibm = \"={version}\"\n\n[workspace]\n"
        ),
    )
    .unwrap();
    let mut lib = String::from("#![no_std]\n#![deny(warnings)]\n");
    let mut body = String::new();
    for (i, (case, d)) in cases.iter().zip(&data).enumerate() {
        let l = case.listing();
        let src = rust::emit_with(&l, rust::RustMath::Libm);
        let calls = src
            .text
            .match_indices("f64::")
            .filter(|(k, _)| src.text[k + 5..].starts_with(|c: char| c.is_ascii_lowercase()));
        assert_eq!(calls.count(), 0, "{}: an f64 method call\n{}", case.model, src.text);
        assert!(
            !src.text.contains("std::") && !src.text.contains("alloc::"),
            "{}: std/alloc\n{}",
            case.model,
            src.text
        );
        assert!(src.text.contains("//! Variant: no_std") && src.text.contains("libm = \"0.2\""), "{}", src.text);
        assert_eq!(src.file_name, rust::emit(&l).file_name);
        std::fs::write(dir.join("src").join(&src.file_name), &src.text).unwrap();
        lib.push_str(&format!("#[path = \"{}\"]\npub mod m{i};\n", src.file_name));
        for pt in &d.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            body.push_str(&format!(
                "    for v in robotc_no_std_check::m{i}::{}_array(&[{}]){} {{\n        println!(\"{{v:e}}\");\n    }}\n",
                src.function,
                vals.join(", "),
                if l.has_status() { ".unwrap()" } else { "" }
            ));
        }
    }
    // the cases use every function and both power forms
    let all_text: String = cases.iter().map(|c| rust::emit_with(&c.listing(), rust::RustMath::Libm).text).collect();
    for f in ["libm::sin(", "libm::cos(", "libm::sqrt(", "libm::atan2(", "libm::pow(", "*inp."] {
        assert!(all_text.contains(f), "no {f} in the cases");
    }
    std::fs::write(dir.join("src/lib.rs"), lib).unwrap();
    std::fs::write(dir.join("src/main.rs"), format!("fn main() {{\n{body}}}\n")).unwrap();
    let manifest = dir.join("Cargo.toml");
    // the cargo running this test (`CARGO`), so the same toolchain and registry cache
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .args(["build", "--offline", "--quiet", "--manifest-path"])
        .arg(&manifest)
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .env("RUSTFLAGS", "-D warnings")
        .current_dir(&dir)
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo build of the no_std crate in {} failed:\n{}\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let out = run(&dir, &dir.join("target/debug/robotc_no_std_check").to_string_lossy(), &[]);
    check_output("Rust no_std", &out, &cases, &data);
    let _ = std::fs::remove_dir_all(&dir);
}

fn python_driver(cases: &[Case], data: &[Data], numpy: bool) -> (PathBuf, String) {
    let dir = temp_dir(if numpy { "numpy" } else { "python" });
    let mut drv = String::from("import sys\nsys.path.insert(0, '.')\n");
    if numpy {
        drv.push_str("import numpy as np\n");
    }
    for (i, (case, d)) in cases.iter().zip(data).enumerate() {
        let l = case.listing();
        let src = if numpy { python::emit_numpy(&l) } else { python::emit(&l) };
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        let module = src.file_name.trim_end_matches(".py");
        drv.push_str(&format!("import {module} as m{i}\n"));
        if numpy {
            // all points at once, as arrays
            let cols: Vec<String> = (0..l.inputs.len())
                .map(|k| format!("np.array([{}])", d.points.iter().map(|p| lit(p[k])).collect::<Vec<_>>().join(", ")))
                .collect();
            drv.push_str(&format!(
                "outs = [np.broadcast_to(np.asarray(o, dtype=float), ({n},)) for o in m{i}.{f}({args})]\nfor p in range({n}):\n    for o in outs:\n        print(repr(float(o[p])))\n",
                n = d.points.len(),
                f = src.function,
                args = cols.join(", ")
            ));
        } else {
            for pt in &d.points {
                let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
                drv.push_str(&format!("for v in m{i}.{}({}):\n    print(repr(v))\n", src.function, vals.join(", ")));
            }
        }
    }
    (dir, drv)
}

#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn python_math_runs_and_matches() {
    let (cases, data) = runnable();
    let (dir, drv) = python_driver(&cases, &data, false);
    std::fs::write(dir.join("driver.py"), drv).unwrap();
    let out = run(&dir, "python3", &["driver.py"]);
    check_output("Python", &out, &cases, &data);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_numpy), ignore = "python3 cannot import numpy (CI installs it from PyPI)")]
fn python_numpy_runs_and_matches() {
    let (cases, data) = runnable();
    let (dir, drv) = python_driver(&cases, &data, true);
    std::fs::write(dir.join("driver.py"), drv).unwrap();
    let out = run(&dir, "python3", &["driver.py"]);
    check_output("numpy", &out, &cases, &data);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The numpy variant compiles to bytecode: a syntax check that needs no numpy.
#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn python_numpy_modules_compile() {
    let (cases, _) = runnable();
    let dir = temp_dir("numpy_compile");
    for case in &cases {
        let src = python::emit_numpy(&case.listing());
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        run(&dir, "python3", &["-m", "py_compile", &src.file_name]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_octave), ignore = "octave is not on PATH (CI installs it)")]
fn octave_runs_and_matches_if_installed() {
    let (cases, data) = runnable();
    let dir = temp_dir("octave");
    let mut drv = String::from("format long;\n");
    for (case, d) in cases.iter().zip(&data) {
        let src = matlab::emit(&case.listing());
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        let m = case.listing().outputs.len();
        let outs: Vec<String> = (0..m).map(|k| format!("o{k}")).collect();
        for pt in &d.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            drv.push_str(&format!("[{}] = {}({});\n", outs.join(", "), src.function, vals.join(", ")));
            for o in &outs {
                drv.push_str(&format!("printf(\"%.17g\\n\", {o});\n"));
            }
        }
    }
    std::fs::write(dir.join("driver.m"), drv).unwrap();
    let out = run(&dir, "octave", &["--no-gui", "--quiet", "--no-init-file", "driver.m"]);
    check_output("Octave", &out, &cases, &data);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_gfortran), ignore = "gfortran is not on PATH (CI installs it)")]
fn fortran_compiles_and_matches_if_installed() {
    let (cases, data) = runnable();
    let dir = temp_dir("fortran");
    let mut uses = String::new();
    let mut body = String::new();
    let mut files = Vec::new();
    for (case, d) in cases.iter().zip(&data) {
        let src = fortran::emit(&case.listing());
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        files.push(src.file_name.clone());
        uses.push_str(&format!("  use {}_mod\n", src.function));
        let m = case.listing().outputs.len();
        let outs: Vec<String> = (1..=m).map(|k| format!("o({k})")).collect();
        for pt in &d.points {
            let mut args: Vec<String> = pt.iter().map(|v| lit(*v).replace('e', "d")).collect();
            args.extend(outs.iter().cloned());
            // one argument a line: the driver's lines stay within the free-form limit
            body.push_str(&format!("  call {}( &\n      {})\n", src.function, args.join(", &\n      ")));
            body.push_str(&format!("  do k = 1, {m}\n    write(*, '(es25.17)') o(k)\n  end do\n"));
        }
    }
    let prog = format!(
        "program driver\n{uses}  implicit none\n  real(8) :: o(64)\n  integer :: k\n{body}end program driver\n"
    );
    std::fs::write(dir.join("driver.f90"), prog).unwrap();
    let mut args = vec!["-std=f2008", "-Wall", "-Werror", "-ffree-line-length-132", "-o", "driver"];
    args.extend(files.iter().map(String::as_str));
    args.push("driver.f90");
    run(&dir, "gfortran", &args);
    let out = run(&dir, "./driver", &[]);
    check_output("Fortran", &out, &cases, &data);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_julia), ignore = "julia is not on PATH (CI parses the Julia with tree-sitter instead)")]
fn julia_runs_and_matches_if_installed() {
    let (cases, data) = runnable();
    let dir = temp_dir("julia");
    let mut drv = String::new();
    for (case, d) in cases.iter().zip(&data) {
        let src = julia::emit(&case.listing());
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        drv.push_str(&format!("include(\"{}\")\n", src.file_name));
        for pt in &d.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            drv.push_str(&format!(
                "for v in values({}({}))\n    println(repr(v))\nend\n",
                src.function,
                vals.join(", ")
            ));
        }
    }
    std::fs::write(dir.join("driver.jl"), drv).unwrap();
    let out = run(&dir, "julia", &["--startup-file=no", "driver.jl"]);
    check_output("Julia", &out, &cases, &data);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Where no Julia compiler exists (Debian ships none), the emitted Julia is parsed by
/// tree-sitter's Julia grammar (PyPI `tree-sitter-julia`): no ERROR or MISSING node anywhere.
/// The same parser must reject a broken file, so the check can fail.
#[test]
#[cfg_attr(not(have_tree_sitter_julia), ignore = "python3 cannot import tree_sitter_julia (CI installs it from PyPI)")]
fn julia_parses_with_tree_sitter_if_installed() {
    let (cases, _) = runnable();
    let dir = temp_dir("julia_ts");
    let mut files = Vec::new();
    for case in &cases {
        let src = julia::emit(&case.listing());
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        files.push(src.file_name);
    }
    std::fs::write(dir.join("broken.jl"), "function f(x)\n    y = (x +\nend\n").unwrap();
    std::fs::write(dir.join("check.py"), include_str!("support/julia_parse.py")).unwrap();
    let mut args = vec!["check.py"];
    args.extend(files.iter().map(String::as_str));
    run(&dir, "python3", &args);
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- no compiler needed --------------------------------------------------------------------

fn balanced(s: &str) -> bool {
    let mut depth = 0i32;
    for c in s.chars() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            _ => {}
        }
        if depth < 0 {
            return false;
        }
    }
    depth == 0
}

/// `name = expr` statements of a body (comments dropped, `&` continuations joined).
fn statements(text: &str, comment: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut pending = String::new();
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with(comment) || t.is_empty() {
            continue;
        }
        let t = t.strip_prefix('&').unwrap_or(t);
        if let Some(head) = t.strip_suffix('&') {
            pending.push_str(head);
            continue;
        }
        pending.push_str(t);
        out.push(std::mem::take(&mut pending));
    }
    out
}

/// `stmts` without the checks of the divisions (`lang`: "matlab", "julia" or "fortran"), and
/// their number.
fn without_checks(stmts: Vec<String>, lang: &str) -> (Vec<String>, usize) {
    let (mut out, mut checks) = (Vec::new(), 0);
    let mut it = stmts.into_iter();
    while let Some(s) = it.next() {
        let skip = match lang {
            "matlab" if s.starts_with("robotc_ok = ") => 3,
            "julia" if s.starts_with("if !(") => 2,
            "fortran" if s.starts_with("if (.not. (") => 0,
            "fortran" if s == "if (robotc_division /= 0) then" => {
                it.by_ref().take_while(|x| x != "end if").for_each(drop);
                continue;
            }
            "fortran"
                if s == "robotc_division = 0"
                    || s == "integer :: robotc_division"
                    || s == "integer, intent(out), optional :: info"
                    || s.starts_with("if (present(info)) info = ") =>
            {
                continue;
            }
            _ => {
                out.push(s);
                continue;
            }
        };
        assert!(balanced(&s), "{s}");
        checks += 1;
        it.by_ref().take(skip).for_each(drop);
    }
    (out, checks)
}

/// The number of division checks of the C source of `l`, which the other languages repeat.
fn c_checks(l: &Listing<'_>) -> usize {
    c::emit(l).source.matches("robotc_division = 1;").count()
}

fn lhs(stmt: &str) -> Option<&str> {
    let (l, r) = stmt.split_once(" = ")?;
    (l.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') && !r.is_empty()).then_some(l)
}

#[test]
fn matlab_structure() {
    for case in cases() {
        let l = case.listing();
        let src = matlab::emit(&l);
        let t = &src.text;
        assert!(t.starts_with("function ["), "{t}");
        let (stmts, checks) = without_checks(statements(t, "%"), "matlab");
        assert_eq!(checks, c_checks(&l), "{t}");
        let opens = stmts
            .iter()
            .filter(|s| s.starts_with("function ") || s.starts_with("if ") || s.starts_with("for "))
            .count();
        let ends = stmts.iter().filter(|s| s.as_str() == "end").count();
        assert_eq!((opens, ends), (1, 1), "{t}");
        assert_eq!(stmts.last().map(String::as_str), Some("end"));
        let header = &stmts[0];
        assert!(header.contains(&format!("= {}(", src.function)) && balanced(header), "{header}");
        let assigned: Vec<&str> = stmts[1..stmts.len() - 1]
            .iter()
            .map(|s| {
                assert!(s.ends_with(';') && balanced(s), "MATLAB statement: {s}");
                lhs(s).unwrap_or_else(|| panic!("not an assignment: {s}"))
            })
            .collect();
        assert_eq!(assigned.len(), l.assignments.len());
        // every output variable of the signature is assigned
        let outs = header.trim_start_matches("function [").split(']').next().unwrap();
        for o in outs.split(", ").filter(|o| !o.is_empty()) {
            assert!(assigned.contains(&o), "output {o} not assigned");
        }
        // element-wise operators only
        for s in &stmts[1..stmts.len() - 1] {
            let rhs = s.split_once(" = ").unwrap().1;
            let b = rhs.as_bytes();
            for (i, &c) in b.iter().enumerate() {
                if matches!(c, b'*' | b'/' | b'^') {
                    assert!(i > 0 && b[i - 1] == b'.', "non element-wise operator in {s}");
                }
            }
        }
    }
}

#[test]
fn fortran_structure() {
    for case in cases() {
        let l = case.listing();
        let src = fortran::emit(&l);
        let t = &src.text;
        for line in t.lines() {
            assert!(line.len() <= 132, "line too long: {line}");
        }
        let (stmts, checks) = without_checks(statements(t, "!"), "fortran");
        assert_eq!(checks, c_checks(&l), "{t}");
        let f = &src.function;
        let pos = |s: &str| stmts.iter().position(|x| x == s).unwrap_or_else(|| panic!("missing `{s}` in\n{t}"));
        let (m0, m1) = (pos(&format!("module {f}_mod")), pos(&format!("end module {f}_mod")));
        assert!(m0 < pos("implicit none") && pos("contains") < m1 && m1 == stmts.len() - 1);
        let s0 = stmts.iter().position(|x| x.starts_with(&format!("subroutine {f}("))).expect("subroutine");
        let s1 = pos(&format!("end subroutine {f}"));
        assert!(s0 < s1 && balanced(&stmts[s0]));
        let opens = stmts.iter().filter(|s| s.starts_with("subroutine ") || s.starts_with("pure function ")).count();
        let ends = stmts.iter().filter(|s| s.starts_with("end subroutine ") || s.starts_with("end function ")).count();
        assert_eq!(opens, ends);
        // declarations, then assignments of declared names only
        let mut declared: Vec<String> = Vec::new();
        let mut assigned = 0;
        for s in &stmts[s0 + 1..s1] {
            if let Some(d) = s.split_once(" :: ").filter(|(h, _)| h.starts_with("real(8)")) {
                declared.push(d.1.to_ascii_lowercase());
                continue;
            }
            let name = lhs(s).unwrap_or_else(|| panic!("not an assignment: {s}"));
            assert!(declared.contains(&name.to_ascii_lowercase()), "{name} is not declared");
            assert!(balanced(s) && !s.contains("**-") && !s.contains("*-") && !s.contains("/-"), "{s}");
            assigned += 1;
        }
        assert_eq!(assigned, l.assignments.len());
        // declared names are distinct regardless of case
        let mut d2 = declared.clone();
        d2.sort();
        d2.dedup();
        assert_eq!(d2.len(), declared.len());
        // every real literal is double precision
        let words: Vec<&str> = t.split(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '_')).collect();
        for w in words {
            if w.starts_with(|c: char| c.is_ascii_digit()) && w.contains('.') {
                assert!(w.contains('d'), "single-precision literal {w}");
            }
        }
    }
}

#[test]
fn julia_structure() {
    for case in cases() {
        let l = case.listing();
        let src = julia::emit(&l);
        let (stmts, checks) =
            without_checks(statements(src.text.split("\"\"\"").nth(2).expect("docstring then code"), "#"), "julia");
        assert_eq!(checks, c_checks(&l), "{}", src.text);
        assert!(stmts[0].starts_with(&format!("function {}(", src.function)) && balanced(&stmts[0]));
        assert_eq!(stmts.last().map(String::as_str), Some("end"));
        assert_eq!(stmts.iter().filter(|s| s.as_str() == "end").count(), 1);
        let ret = &stmts[stmts.len() - 2];
        assert!(ret.starts_with("return (") && balanced(ret), "{ret}");
        let assigned: Vec<&str> = stmts[1..stmts.len() - 2]
            .iter()
            .map(|s| {
                assert!(balanced(s), "{s}");
                lhs(s).unwrap_or_else(|| panic!("not an assignment: {s}"))
            })
            .collect();
        assert_eq!(assigned.len(), l.assignments.len());
    }
}

/// The MATLAB, Fortran and Julia bodies rewritten into Python by token substitution and run
/// with python3: checks their expressions (operators, precedence, literals, function names)
/// numerically even where those toolchains are missing.
#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn transliterated() {
    let (cases, data) = all();
    let dir = temp_dir("translit");
    let mut drv = String::from(TRANSLIT);
    for (case, d) in cases.iter().zip(&data) {
        let l = case.listing();
        let sources = [("matlab", matlab::emit(&l)), ("fortran", fortran::emit(&l)), ("julia", julia::emit(&l))];
        for (lang, src) in &sources {
            std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
            let pts: Vec<String> = d
                .points
                .iter()
                .map(|p| format!("[{}]", p.iter().map(|v| lit(*v)).collect::<Vec<_>>().join(", ")))
                .collect();
            drv.push_str(&format!("run_{lang}({:?}, [{}])\n", src.file_name, pts.join(", ")));
        }
    }
    std::fs::write(dir.join("driver.py"), drv).unwrap();
    let out = run(&dir, "python3", &["driver.py"]);
    // the driver prints each case's numbers three times (MATLAB, Fortran, Julia) in a row
    let lines: Vec<&str> = out.lines().collect();
    let mut per_lang: [Vec<&str>; 3] = Default::default();
    let mut i = 0;
    for d in &data {
        let n = d.expected.iter().map(Vec::len).sum::<usize>();
        for block in &mut per_lang {
            block.extend(&lines[i..i + n]);
            i += n;
        }
    }
    assert_eq!(i, lines.len());
    for (lang, block) in ["MATLAB", "Fortran", "Julia"].iter().zip(&per_lang) {
        check_output(&format!("{lang} (transliterated)"), &block.join("\n"), &cases, &data);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

const TRANSLIT: &str = r##"
import math, re

def _sign(x):
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else x * 0.0)

FUNCS = {"sin": "math.sin", "cos": "math.cos", "sqrt": "math.sqrt", "atan2": "math.atan2",
         "sign": "_sign", "robotc_sign": "_sign"}

def py_expr(rhs, funcs):
    rhs = re.sub(r"\b(\d+(?:\.\d*)?)d([+-]?\d+)", r"\1e\2", rhs)
    def word(m):
        w = m.group(0)
        if m.end() < len(rhs) and rhs[m.end()] == "(":
            return funcs[w]
        return "v_" + w
    return re.sub(r"(?<![\w.])[A-Za-z_]\w*", word, rhs)

def run(stmts, params, outs, points, funcs):
    for pt in points:
        env = {"math": math, "_sign": _sign}
        for p, v in zip(params, pt):
            env["v_" + p] = v
        for lhs, rhs in stmts:
            env["v_" + lhs] = eval(py_expr(rhs, funcs), env)
        for o in outs:
            print(repr(float(env["v_" + o])))

def joined(text, comment):
    out, pending = [], ""
    for line in text.splitlines():
        t = line.strip()
        if not t or t.startswith(comment):
            continue
        if t.startswith("&"):
            t = t[1:]
        if t.endswith("&"):
            pending += t[:-1]
            continue
        out.append(pending + t)
        pending = ""
    return out

def assignments(lines):
    # the checks of the divisions are not assignments of the model
    res, nan_block = [], False
    for s in lines:
        nan_block = nan_block or s == "if (robotc_division /= 0) then"
        if nan_block or s.startswith("robotc_ok = "):
            nan_block = nan_block and s != "end if"
            continue
        m = re.match(r"^(\w+) = (.*)$", s)
        if m:
            res.append((m.group(1), m.group(2)))
    return res

def run_matlab(path, points):
    lines = joined(open(path).read(), "%")
    m = re.match(r"function \[(.*)\] = \w+\((.*)\)", lines[0])
    outs = [o for o in m.group(1).split(", ") if o]
    params = [p for p in m.group(2).split(", ") if p]
    stmts = [(l, r.rstrip(";").replace(".*", "*").replace("./", "/").replace(".^", "**")) for l, r in assignments(lines[1:])]
    run(stmts, params, outs, points, FUNCS)

def run_fortran(path, points):
    lines = joined(open(path).read(), "!")
    head = [l for l in lines if l.startswith("subroutine ")][0]
    args = [a for a in re.match(r"subroutine \w+\((.*)\)", head).group(1).split(", ") if a]
    outs = [l.split(" :: ")[1] for l in lines if l.startswith("real(8), intent(out) :: ")]
    params = [a for a in args if a not in outs]
    start = lines.index(head)
    end = [i for i, l in enumerate(lines) if l.startswith("end subroutine")][0]
    stmts = assignments(lines[start + 1:end])
    run(stmts, params, outs, points, FUNCS)

def run_julia(path, points):
    text = open(path).read().split('"""')[2]
    lines = joined(text, "#")
    params = [p.split("=")[0] for p in re.match(r"function \w+\((.*)\)", lines[0]).group(1).split(", ") if p]
    ret = [l for l in lines if l.startswith("return ")][0]
    outs = re.findall(r"(\w+) = \w+", ret)
    funcs = dict(FUNCS, atan="math.atan2")
    stmts = [(l, r.replace("^", "**")) for l, r in assignments(lines[1:]) if not l == "return"]
    run(stmts, params, outs, points, funcs)

"##;

// ---- text forms ----------------------------------------------------------------------------

#[test]
fn listing_form() {
    let case = arm2r();
    let l = case.listing();
    let text = listing::emit(&l);
    assert!(text.starts_with("(* Model fgm of robot arm2r, generated by robotc (do not edit). *)\n"), "{text}");
    assert!(text.contains("\nS1=sin(th1)\n"), "{text}");
    assert!(text.contains("\nT0T214=L1*C1 + L2*") || text.contains("\nT0T214="), "{text}");
    assert!(text.trim_end().ends_with(&l.after.to_string()), "{text}");
    assert!(text.contains("Number of operations : "));
    // deterministic
    assert_eq!(text, listing::emit(&arm2r().listing()));
}

/// A solve in the middle: X's symbols are not inputs; the text listing, JSON and every language
/// put the assignments that read X after the solve and bind only the entries they read.
#[test]
fn a_solve_in_the_middle_is_followed_by_what_reads_it() {
    let case = continued_solve_case();
    let l = case.listing();
    let inputs: Vec<&str> = l.inputs.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(inputs, ["t1", "t2", "u"]);
    assert_eq!(l.outputs, ["OUT1", "OUT2", "OUT3"]);
    let text = listing::emit(&l);
    let (before, after) = text.split_once("(* Then, reading X: *)\n").expect(&text);
    assert!(before.contains("\nA11=") && before.contains("\nB31=") && !before.contains("OUT1="), "{text}");
    assert!(after.contains("\nOUT3=") && !after.contains("A11="), "{text}");
    let v: serde_json::Value = serde_json::from_str(&json::emit(&l)).unwrap();
    assert_eq!(v["outputs"], serde_json::json!(["OUT1", "OUT2", "OUT3"]));
    assert_eq!(v["output_assignments"].as_array().unwrap().len(), 12);
    assert_eq!(v["solve"]["then"]["output_assignments"].as_array().unwrap().len(), 3);
    assert!(v["solve"]["then"].to_string().contains(r#""name":"W11","op":"sym","ref":"solve""#), "{}", v["solve"]);
    let c = c::emit(&l).source;
    let rust = rust::emit(&l).text;
    let python = python::emit(&l).text;
    for (lang, text, call, bound) in [
        ("C", &c, "= robotc_lu_solve(", "const double W11 = robotc_x[0];"),
        ("Rust", &rust, "= robotc_lu_solve(", "let W11: f64 = robotc_x[0][0];"),
        ("Python", &python, "= _robotc_lu_solve(", "W11 = _x[0][0]"),
    ] {
        let solve = text.find(call).unwrap_or_else(|| panic!("{lang}: {text}"));
        assert!(text.find(bound).is_some_and(|k| k > solve), "{lang}: `{bound}` after the solve in\n{text}");
        assert!(!text.contains("W31 ="), "{lang}: W31 is read by nothing, so not bound:\n{text}");
    }
}

#[test]
fn inputs_are_the_used_symbols_in_table_order() {
    let case = mixed();
    let l = case.listing();
    let names: Vec<&str> = l.inputs.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(names, ["x", "y", "z", "in", "end", "lambda"]);
    assert_eq!(l.outputs.len(), 11);
    assert_eq!(l.outputs[0], "E1");
}

#[test]
fn json_trees() {
    let case = mixed();
    let l = case.listing();
    let v: serde_json::Value = serde_json::from_str(&json::emit(&l)).unwrap();
    assert_eq!(v["model"], "mix");
    assert_eq!(v["inputs"][3]["name"], "in");
    assert_eq!(v["inputs"][3]["kind"], "constant");
    assert_eq!(v["output_assignments"].as_array().unwrap().len(), 11);
    assert_eq!(v["intermediates"].as_array().unwrap().len(), l.intermediates);
    // E6 = 5/7 exactly
    assert_eq!(v["output_assignments"][5]["expr"]["rat"], serde_json::json!([5, 7]));
    // E2 = atan2(y, x - pi/2): y first
    let e2 = &v["output_assignments"][1]["expr"];
    let e2 = if e2["op"] == "atan2" { e2.clone() } else { find_op(&v, "atan2").expect("an atan2 node") };
    assert_eq!(e2["args"][0]["name"], "y");
    assert_eq!(v["ops"]["after"]["add"], l.after.add);
}

fn find_op(v: &serde_json::Value, op: &str) -> Option<serde_json::Value> {
    match v {
        serde_json::Value::Object(m) => {
            if m.get("op").and_then(|o| o.as_str()) == Some(op) {
                return Some(v.clone());
            }
            m.values().find_map(|x| find_op(x, op))
        }
        serde_json::Value::Array(a) => a.iter().find_map(|x| find_op(x, op)),
        _ => None,
    }
}

#[test]
fn keywords_are_renamed() {
    let case = mixed();
    let l = case.listing();
    let c = c::emit(&l);
    assert!(c.header.contains("double in_1;") && c.header.contains("[3] in (as in_1): constant"), "{}", c.header);
    let py = python::emit(&l).text;
    assert!(py.contains("def mix(x, y, z, in_1, end, lambda_1):"), "{py}");
    let m = matlab::emit(&l).text;
    assert!(m.contains("(x, y, z, in, end_1, lambda)"), "{m}");
}

#[test]
#[ignore = "a tool for reading the output, not a check: cargo test -p robotc_codegen --test emit dump -- --ignored"]
/// Writes every emitted file of every case to `$TMPDIR/robotc_codegen_dump` for reading.
fn dump() {
    let dir = &std::env::temp_dir().join("robotc_codegen_dump");
    std::fs::create_dir_all(dir).unwrap();
    for case in cases() {
        let l = case.listing();
        let cc = c::emit(&l);
        std::fs::write(dir.join(&cc.header_name), &cc.header).unwrap();
        std::fs::write(dir.join(&cc.source_name), &cc.source).unwrap();
        for s in [
            rust::emit(&l),
            python::emit(&l),
            python::emit_numpy(&l),
            matlab::emit(&l),
            fortran::emit(&l),
            julia::emit(&l),
        ] {
            std::fs::write(dir.join(&s.file_name), &s.text).unwrap();
        }
        std::fs::write(dir.join(format!("{}.lst", l.model)), listing::emit(&l)).unwrap();
        std::fs::write(dir.join(format!("{}.json", l.model)), json::emit(&l)).unwrap();
    }
}

/// A singular matrix (two equal rows at every point) and one that is not positive definite
/// are reported: C returns 1 (outputs NaN), Rust `Err(SolveError)`, Python raises.
#[test]
#[cfg_attr(not(all(have_gcc, have_rustc, have_python3)), ignore = "needs gcc, rustc and python3 on PATH")]
fn singular_solves_are_reported() {
    for method in [SolveMethod::Lu, SolveMethod::Cholesky] {
        let mut g = Graph::new();
        let x = g.var("x", SymbolKind::GENERIC);
        let y = g.var("y", SymbolKind::GENERIC);
        // [[x, y], [x, y]]: singular; [[x, y], [y, x]] at x = 1, y = 2: not positive definite
        let a21 = if method == SolveMethod::Lu { x } else { y };
        let a22 = if method == SolveMethod::Lu { y } else { x };
        let outputs = vec![("A11".into(), x), ("A12".into(), y), ("A21".into(), a21), ("A22".into(), a22)];
        let mut case = finish("sing", "solve", g, outputs, false, vec![]);
        case.solve = Some(LinearSolve {
            method,
            a: matrix_names("A", 2, 2),
            b: Rhs::Identity,
            negate: false,
            x: matrix_names("X", 2, 2),
            then: None,
        });
        let l = case.listing();
        let dir = temp_dir(&format!("singular_{}", method.key()));
        let code = c::emit(&l);
        std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
        std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
        let driver = format!(
            "#include <stdio.h>\n#include <math.h>\n#include \"{}\"\nint main(void)\n{{\n    const double in[2] = {{1.0, 2.0}};\n    double out[4];\n    const int status = {}_array(in, out);\n    printf(\"%d %d\\n\", status, isnan(out[0]) ? 1 : 0);\n    return 0;\n}}\n",
            code.header_name, code.function
        );
        std::fs::write(dir.join("driver.c"), driver).unwrap();
        run(
            &dir,
            "gcc",
            &[
                "-std=c99",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-pedantic",
                "-o",
                "driver",
                "driver.c",
                &code.source_name,
                "-lm",
            ],
        );
        assert_eq!(run(&dir, "./driver", &[]).trim(), "1 1", "C {method:?}");

        let src = rust::emit(&l);
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        let main = format!(
            "#[path = \"{}\"]\nmod m;\nfn main() {{\n    assert_eq!(m::{}_array(&[1.0, 2.0]), Err(m::SolveError));\n    println!(\"ok\");\n}}\n",
            src.file_name, src.function
        );
        std::fs::write(dir.join("main.rs"), main).unwrap();
        run(&dir, "rustc", &["--edition", "2021", "-D", "warnings", "-o", "main", "main.rs"]);
        assert_eq!(run(&dir, "./main", &[]).trim(), "ok", "Rust {method:?}");

        let py = python::emit(&l);
        std::fs::write(dir.join(&py.file_name), &py.text).unwrap();
        let module = py.file_name.trim_end_matches(".py");
        let script = format!(
            "import {module}\ntry:\n    {module}.{}(1.0, 2.0)\n    print('no error')\nexcept ZeroDivisionError as e:\n    print('raised')\n",
            py.function
        );
        std::fs::write(dir.join("check.py"), script).unwrap();
        assert_eq!(run(&dir, "python3", &["check.py"]).trim(), "raised", "Python {method:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

// ---- defaults and C++ ----------------------------------------------------------------------

/// Inputs with and without a spec value, in an order where one with a value (`L`) comes
/// before one without (`M`), and a C++ keyword (`new`) among those with one.
fn defaults_case() -> Case {
    let mut g = Graph::new();
    let q = g.var("q", SymbolKind::JOINT_VAR);
    let l = g.var("L", SymbolKind::CONSTANT);
    let m = g.var("M", SymbolKind::CONSTANT);
    let new = g.var("new", SymbolKind::GRAVITY);
    let k = g.var("k", SymbolKind::INERTIAL);
    for (name, value) in [("L", 0.45), ("new", -9.81), ("k", 1e-5)] {
        let s = g.symbol_by_name(name).unwrap();
        g.set_value(s, Some(value));
    }
    let (s, c) = (g.sin(q), g.cos(q));
    let ls = g.mul2(l, s);
    let mg = g.mul(&[m, new, c]);
    let e1 = g.add2(ls, mg);
    let kq = g.mul2(k, q);
    let e2 = g.add(&[kq, l, m]);
    finish("dflt", "test", g, vec![("E1".into(), e1), ("E2".into(), e2)], false, vec![])
}

/// The inputs without a default (the caller's) at a few points, and the outputs that
/// `evaluate` gives there with the symbols' values for the rest.
/// Values by input name.
type Point = Vec<(String, f64)>;

fn defaults_data(case: &Case) -> (Vec<Point>, Vec<Vec<f64>>) {
    let l = case.listing();
    let mut rng = Rng(4242);
    let mut points = Vec::new();
    let mut expected = Vec::new();
    for _ in 0..3 {
        let pt: Vec<(String, f64)> =
            l.inputs.iter().filter(|i| i.value.is_none()).map(|i| (i.name.clone(), rng.uniform(-2.0, 2.0))).collect();
        let by_sym: HashMap<SymbolId, f64> =
            pt.iter().map(|(n, v)| (l.inputs.iter().find(|i| i.name == *n).unwrap().symbol, *v)).collect();
        expected.push(evaluate(&case.g, &case.roots, &|s| by_sym.get(&s).copied()).expect("the rest has values"));
        points.push(pt);
    }
    (points, expected)
}

fn check_numbers(lang: &str, text: &str, expected: &[Vec<f64>]) {
    let got: Vec<f64> =
        text.split_whitespace().map(|t| t.parse().unwrap_or_else(|_| panic!("{lang}: {t:?}"))).collect();
    let want: Vec<f64> = expected.iter().flatten().copied().collect();
    assert_eq!(got.len(), want.len(), "{lang}: {text}");
    for (g, w) in got.iter().zip(&want) {
        assert!(close(*g, *w, 1e-12), "{lang}: got {g:e}, expected {w:e}");
    }
}

/// Every input with a value, and only those, is described as having a default; the others
/// say they have none (the joint variable says nothing).
#[test]
fn defaults_are_the_spec_values() {
    let case = defaults_case();
    let l = case.listing();
    let c = c::emit(&l);
    for line in [
        "[0] q: joint variable\n",
        "[1] L: constant, default 0.45\n",
        "[2] M: constant, no value in the spec: no default\n",
        "[3] new (as new_1): gravity, default -9.81\n",
        "[4] k: inertial parameter, default 1e-5\n",
    ] {
        assert!(c.header.contains(line), "{line}{}", c.header);
    }
    let rs = rust::emit(&l).text;
    assert!(
        rs.contains("pub const DEFAULTS: [(&str, f64); 3] = [(\"L\", 0.45), (\"new\", -9.81), (\"k\", 1e-5)];"),
        "{rs}"
    );
    let py = python::emit(&l).text;
    assert!(py.contains("DEFAULTS = {\"L\": 0.45, \"new\": -9.81, \"k\": 1e-5}\n"), "{py}");
    assert!(py.contains("def dflt(q, L, M, new=-9.81, k=1e-5):"), "{py}");
    let jl = julia::emit(&l).text;
    assert!(jl.contains("function test_dflt(q, L, M, new=-9.81, k=1e-5)"), "{jl}");
    let js: serde_json::Value = serde_json::from_str(&json::emit(&l)).unwrap();
    let d: Vec<serde_json::Value> = js["inputs"].as_array().unwrap().iter().map(|i| i["default"].clone()).collect();
    assert_eq!(d, [serde_json::json!(null), 0.45.into(), serde_json::json!(null), (-9.81).into(), 1e-5.into()]);
}

/// The generated code called with its defaults (C `_defaults`, Rust `with_defaults`, Python
/// `DEFAULTS` and default arguments) and the other inputs gives what `evaluate` gives with the
/// symbols' values.
#[test]
#[cfg_attr(not(all(have_gcc, have_rustc, have_python3)), ignore = "needs gcc, rustc and python3 on PATH")]
fn defaults_give_the_evaluator_numbers() {
    let case = defaults_case();
    let l = case.listing();
    let (points, expected) = defaults_data(&case);
    let dir = temp_dir("defaults");
    // C
    let code = c::emit(&l);
    std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
    std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
    let f = &code.function;
    let mut body = String::new();
    for pt in &points {
        body.push_str(&format!(
            "    {{\n        struct {f}_in in;\n        struct {f}_out out;\n        {f}_defaults(&in);\n"
        ));
        for (n, v) in pt {
            body.push_str(&format!("        in.{n} = {};\n", lit(*v)));
        }
        body.push_str(&format!(
            "        {f}(&in, &out);\n        printf(\"%.17g\\n%.17g\\n\", out.E1, out.E2);\n    }}\n"
        ));
    }
    let driver = format!(
        "#include <stdio.h>\n#include \"{}\"\n\nint main(void)\n{{\n{body}    return 0;\n}}\n",
        code.header_name
    );
    std::fs::write(dir.join("driver.c"), driver).unwrap();
    let gcc =
        ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", "driver", "driver.c", &code.source_name, "-lm"];
    run(&dir, "gcc", &gcc);
    check_numbers("C defaults", &run(&dir, "./driver", &[]), &expected);
    // Rust
    let src = rust::emit(&l);
    std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
    let mut body = String::new();
    for pt in &points {
        let fields: Vec<String> = pt.iter().map(|(n, v)| format!("{n}: {}", lit(*v))).collect();
        body.push_str(&format!(
            "    let o = m::{}(&m::Inputs {{ {}, ..m::Inputs::default() }}.with_defaults());\n    println!(\"{{:e}}\\n{{:e}}\", o.E1, o.E2);\n",
            src.function,
            fields.join(", ")
        ));
    }
    std::fs::write(dir.join("main.rs"), format!("#[path = \"{}\"]\nmod m;\n\nfn main() {{\n{body}}}\n", src.file_name))
        .unwrap();
    run(&dir, "rustc", &["--edition", "2021", "-D", "warnings", "-o", "main", "main.rs"]);
    check_numbers("Rust defaults", &run(&dir, "./main", &[]), &expected);
    // Python: DEFAULTS for an input before one without a value, default arguments after it
    let py = python::emit(&l);
    std::fs::write(dir.join(&py.file_name), &py.text).unwrap();
    let module = py.file_name.trim_end_matches(".py");
    let mut script = format!("import {module} as m\n");
    for pt in &points {
        let get = |n: &str| lit(pt.iter().find(|(x, _)| x == n).unwrap().1);
        script.push_str(&format!(
            "for v in m.{}({}, m.DEFAULTS['L'], {}):\n    print(repr(v))\n",
            py.function,
            get("q"),
            get("M")
        ));
    }
    std::fs::write(dir.join("check.py"), script).unwrap();
    check_numbers("Python defaults", &run(&dir, "python3", &["check.py"]), &expected);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every header, included by a C++ translation unit (g++ -Wall -Wextra -Werror) that calls
/// the functions compiled from the C sources by gcc: the `extern "C"` guards make the names
/// link, and the numbers are the evaluator's.
#[test]
#[cfg_attr(not(all(have_gcc, have_gxx)), ignore = "needs gcc and g++ on PATH")]
fn cpp_includes_the_c_headers_and_matches() {
    let (mut cases, mut data) = runnable();
    let extra = defaults_case();
    let extra_data = self::data(&extra, 2000);
    data.push(extra_data);
    cases.push(extra);
    let dir = temp_dir("cpp");
    let mut driver = String::from("#include <cstdio>\n");
    let mut body = String::new();
    let mut objects: Vec<String> = Vec::new();
    for (case, d) in cases.iter().zip(&data) {
        let l = case.listing();
        let code = c::emit(&l);
        assert!(code.header.contains("#ifdef __cplusplus\nextern \"C\" {\n#endif\n"), "{}", code.header);
        std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
        std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
        let object = code.source_name.replace(".c", ".o");
        run(
            &dir,
            "gcc",
            &["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c", "-o", &object, &code.source_name],
        );
        objects.push(object);
        driver.push_str(&format!("#include \"{}\"\n", code.header_name));
        for pt in &d.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            let vals = if vals.is_empty() { "0.0".to_string() } else { vals.join(", ") };
            body.push_str(&format!(
                "    {{\n        const double in[] = {{{vals}}};\n        double out[{m}];\n        {f}_array(in, out);\n        for (double v : out) std::printf(\"%.17g\\n\", v);\n    }}\n",
                m = l.outputs.len().max(1),
                f = code.function
            ));
        }
    }
    driver.push_str(&format!("\nint main()\n{{\n{body}    return 0;\n}}\n"));
    std::fs::write(dir.join("driver.cpp"), driver).unwrap();
    let mut args = vec!["-std=c++17", "-Wall", "-Wextra", "-Werror", "-o", "driver", "driver.cpp"];
    args.extend(objects.iter().map(String::as_str));
    args.push("-lm");
    run(&dir, "g++", &args);
    check_output("C++", &run(&dir, "./driver", &[]), &cases, &data);
    let _ = std::fs::remove_dir_all(&dir);
}
