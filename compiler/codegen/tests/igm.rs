//! The closed-form inverse geometric models as generated code: every language's function,
//! compiled and run, gives the solutions, their count and their free-joint masks that
//! `ClosedForm::solve` (robotc_models, the reference semantics) gives, to 1e-9, at reachable,
//! out-of-reach and singular inputs; the real-root routines agree with the models' `real_roots`
//! (nalgebra's eigenvalues) on random quartics; the listing and JSON state the structure.
//!
//! The models are built by hand here (a planar 2R arm by types 8 and 2 of table 2.1, its
//! coupled form as one step, a wrist with a degenerate case, quartics and a half-angle
//! polynomial), converted to a [`robotc_codegen::igm::Program`] field by field.

use std::path::Path;
use std::process::Command;

use robotc_codegen::igm::{self, Program};
use robotc_models::inverse_geometric::{
    Branch, ClosedForm, EquationType, Free, Guard, Method, Named, Roots, Step, StepSolve, Unknown,
};
use robotc_symbolic::{ExprId, Graph, SymbolKind};

#[path = "../../test-support/igm.rs"]
mod support;
use support::{Case, check, lit, program, run, run_c, run_python, run_rust, temp_dir};

// ---- hand-built models ---------------------------------------------------------------------

/// A graph with the twelve pose symbols declared (as `problem` declares them).
fn pose_graph() -> Graph {
    let mut g = Graph::new();
    for n in igm::POSE {
        g.symbol(n, SymbolKind::GENERIC);
    }
    g
}

fn var(g: &mut Graph, name: &str) -> ExprId {
    let s = g.symbol_by_name(name).unwrap_or_else(|| g.symbol(name, SymbolKind::GENERIC));
    g.sym(s)
}

fn named(g: &mut Graph, name: &str, expr: ExprId) -> Named {
    let symbol = g.symbol(name, SymbolKind::GENERIC);
    Named { name: name.to_string(), symbol, expr }
}

fn joint(g: &mut Graph, name: &str, frame: i64, prismatic: bool) -> Unknown {
    let symbol = g.symbol(name, SymbolKind::JOINT_VAR);
    Unknown { name: name.to_string(), symbol, frame, prismatic }
}

fn sq(g: &mut Graph, e: ExprId) -> ExprId {
    g.pow(e, 2)
}

fn model(
    robot: &str,
    method: Method,
    graph: Graph,
    unknowns: Vec<Unknown>,
    preamble: Vec<Named>,
    steps: Vec<Step>,
) -> ClosedForm {
    ClosedForm {
        robot: robot.to_string(),
        method,
        graph,
        unknowns,
        preamble,
        steps,
        notes: vec![format!("built by hand for the tests")],
    }
}

/// A planar 2R arm, PX = L1 C1 + L2 C12, PY = L1 S1 + L2 S12, L1 with a value: a preamble
/// moving the wrist point by E (U014 = PX − E·SX), then t2 by type 8 (± branches, its
/// condition), then t1 by type 2 (one branch, nonzero PX² + PY²).
fn arm2r() -> ClosedForm {
    let mut g = pose_graph();
    let t1 = joint(&mut g, "t1", 1, false);
    let t2 = joint(&mut g, "t2", 2, false);
    let l1s = g.symbol("L1", SymbolKind::CONSTANT);
    g.set_value(l1s, Some(0.7));
    let l1 = g.sym(l1s);
    let l2 = var(&mut g, "L2");
    let (px, py, sx, e) = (var(&mut g, "PX"), var(&mut g, "PY"), var(&mut g, "SX"), var(&mut g, "E"));
    let esx = g.mul(&[e, sx]);
    let u14 = g.sub(px, esx);
    let pre = named(&mut g, "U014", u14);
    let x = g.sym(pre.symbol);
    // W = (X² + PY² − L1² − L2²) / (2 L1 L2), D = 1 − W²
    let (xx, yy, aa, bb) = (sq(&mut g, x), sq(&mut g, py), sq(&mut g, l1), sq(&mut g, l2));
    let num = g.add(&[xx, yy]);
    let num = g.sub(num, aa);
    let num = g.sub(num, bb);
    let two = g.int(2);
    let den = g.mul(&[two, l1, l2]);
    let w = g.div(num, den);
    let wn = named(&mut g, "W2", w);
    let ws = g.sym(wn.symbol);
    let one = g.int(1);
    let w2 = sq(&mut g, ws);
    let d = g.sub(one, w2);
    let dn = named(&mut g, "D2", d);
    let ds = g.sym(dn.symbol);
    let root = g.sqrt(ds);
    let minus = g.neg(root);
    let plus_v = g.atan2(root, ws);
    let minus_v = g.atan2(minus, ws);
    let lhs = g.add(&[xx, yy]);
    let step2 = Step {
        solves: vec![1],
        equation: EquationType::Paul(8),
        source: "U0(1,4), U0(2,4)".to_string(),
        equations: vec![(lhs, num)],
        intermediates: vec![wn.clone(), dn.clone()],
        guards: vec![Guard { symbol: dn.symbol, text: "W2^2 <= 1 (type 8 for t2)".to_string() }],
        free: None,
        solve: StepSolve::Branches(vec![
            Branch { label: "+".to_string(), nonzero: vec![(den, "L1 L2 != 0".to_string())], values: vec![plus_v] },
            Branch { label: "-".to_string(), nonzero: vec![(den, "L1 L2 != 0".to_string())], values: vec![minus_v] },
        ]),
    };
    // t1 = atan2(B1 PY − B2 X, B1 X + B2 PY), B1 = L1 + L2 C2, B2 = L2 S2
    let t2s = g.sym(t2.symbol);
    let (c2, s2) = (g.cos(t2s), g.sin(t2s));
    let l2c2 = g.mul(&[l2, c2]);
    let b1 = g.add(&[l1, l2c2]);
    let b2 = g.mul(&[l2, s2]);
    let b1n = named(&mut g, "B1", b1);
    let b2n = named(&mut g, "B2", b2);
    let (b1s, b2s) = (g.sym(b1n.symbol), g.sym(b2n.symbol));
    let (p1, p2, p3, p4) = (g.mul(&[b1s, py]), g.mul(&[b2s, x]), g.mul(&[b1s, x]), g.mul(&[b2s, py]));
    let yv = g.sub(p1, p2);
    let xv = g.add(&[p3, p4]);
    let t1v = g.atan2(yv, xv);
    let r2 = g.add(&[xx, yy]);
    let step1 = Step {
        solves: vec![0],
        equation: EquationType::Paul(2),
        source: "U0(1,4), U0(2,4) after t2".to_string(),
        equations: vec![],
        intermediates: vec![b1n, b2n],
        guards: vec![],
        free: None,
        solve: StepSolve::Branches(vec![Branch {
            label: "unique".to_string(),
            nonzero: vec![(r2, "PX^2 + PY^2 != 0 (type 2 for t1)".to_string())],
            values: vec![t1v],
        }]),
    };
    model("Arm2R", Method::Paul, g, vec![t1, t2], vec![pre], vec![step2, step1])
}

/// The same arm solved as one coupled step of type 8 (both joints per branch), with r3, a
/// prismatic joint along z: PZ = r3 (type 1).
fn arm2r_coupled() -> ClosedForm {
    let mut g = pose_graph();
    let t1 = joint(&mut g, "t1", 1, false);
    let t2 = joint(&mut g, "t2", 2, false);
    let r3 = joint(&mut g, "r3", 3, true);
    let (l1, l2) = (var(&mut g, "L1"), var(&mut g, "L2"));
    let (px, py, pz) = (var(&mut g, "PX"), var(&mut g, "PY"), var(&mut g, "PZ"));
    let (xx, yy, aa, bb) = (sq(&mut g, px), sq(&mut g, py), sq(&mut g, l1), sq(&mut g, l2));
    let num = g.add(&[xx, yy]);
    let num = g.sub(num, aa);
    let num = g.sub(num, bb);
    let two = g.int(2);
    let den = g.mul(&[two, l1, l2]);
    let w = g.div(num, den);
    let wn = named(&mut g, "W1", w);
    let ws = g.sym(wn.symbol);
    let one = g.int(1);
    let w2 = sq(&mut g, ws);
    let d = g.sub(one, w2);
    let dn = named(&mut g, "D1", d);
    let ds = g.sym(dn.symbol);
    let root = g.sqrt(ds);
    let mut branches = Vec::new();
    for (label, sign) in [("+", 1), ("-", -1)] {
        let k = g.int(sign);
        let s2 = g.mul(&[k, root]);
        let t2v = g.atan2(s2, ws);
        let l2c = g.mul(&[l2, ws]);
        let b1 = g.add(&[l1, l2c]);
        let b2 = g.mul(&[l2, s2]);
        let (p1, p2, p3, p4) = (g.mul(&[b1, py]), g.mul(&[b2, px]), g.mul(&[b1, px]), g.mul(&[b2, py]));
        let yv = g.sub(p1, p2);
        let xv = g.add(&[p3, p4]);
        let t1v = g.atan2(yv, xv);
        branches.push(Branch {
            label: label.to_string(),
            nonzero: vec![(l1, "L1 != 0".to_string())],
            values: vec![t1v, t2v],
        });
    }
    let pair = Step {
        solves: vec![0, 1],
        equation: EquationType::Paul(8),
        source: "U0(1,4), U0(2,4)".to_string(),
        equations: vec![],
        intermediates: vec![wn, dn.clone()],
        guards: vec![Guard { symbol: dn.symbol, text: "W1^2 <= 1".to_string() }],
        free: None,
        solve: StepSolve::Branches(branches),
    };
    let prism = Step {
        solves: vec![2],
        equation: EquationType::Paul(1),
        source: "U0(3,4)".to_string(),
        equations: vec![],
        intermediates: vec![],
        guards: vec![],
        free: None,
        solve: StepSolve::Branches(vec![Branch { label: "unique".to_string(), nonzero: vec![], values: vec![pz] }]),
    };
    model("Arm2RP", Method::Paul, g, vec![t1, t2, r3], vec![], vec![pair, prism])
}

/// A two-axis wrist, a = rot(z, t1) rot(y, t2) z = (C1 S2, S1 S2, C2): t2 = atan2(±√(AX² +
/// AY²), AZ), then t1 = atan2(S2 AY, S2 AX), free when S2 = 0 (a = ±z).
fn wrist() -> ClosedForm {
    let mut g = pose_graph();
    let t1 = joint(&mut g, "t1", 1, false);
    let t2 = joint(&mut g, "t2", 2, false);
    let (ax, ay, az) = (var(&mut g, "AX"), var(&mut g, "AY"), var(&mut g, "AZ"));
    let (a2, b2) = (sq(&mut g, ax), sq(&mut g, ay));
    let r = g.add(&[a2, b2]);
    let rn = named(&mut g, "R2", r);
    let rs = g.sym(rn.symbol);
    let root = g.sqrt(rs);
    let minus = g.neg(root);
    let (vp, vm) = (g.atan2(root, az), g.atan2(minus, az));
    let step2 = Step {
        solves: vec![1],
        equation: EquationType::Pieper(3),
        source: "a".to_string(),
        equations: vec![],
        intermediates: vec![rn.clone()],
        guards: vec![Guard { symbol: rn.symbol, text: "AX^2 + AY^2 >= 0".to_string() }],
        free: None,
        solve: StepSolve::Branches(vec![
            Branch { label: "+".to_string(), nonzero: vec![], values: vec![vp] },
            Branch { label: "-".to_string(), nonzero: vec![], values: vec![vm] },
        ]),
    };
    let t2s = g.sym(t2.symbol);
    let s2 = g.sin(t2s);
    let (y, x) = (g.mul(&[s2, ay]), g.mul(&[s2, ax]));
    let v = g.atan2(y, x);
    let step1 = Step {
        solves: vec![0],
        equation: EquationType::Pieper(3),
        source: "a after t2".to_string(),
        equations: vec![],
        intermediates: vec![],
        guards: vec![],
        free: Some(Free { zero: vec![s2], unknown: 0, text: "S2 = 0: t1 is free".to_string() }),
        solve: StepSolve::Branches(vec![Branch { label: "unique".to_string(), nonzero: vec![], values: vec![v] }]),
    };
    model("Wrist", Method::Pieper, g, vec![t1, t2], vec![], vec![step2, step1])
}

/// r1 = the real roots of A4 x⁴ + A3 x³ + A2 x² + A1 x + A0 (type 5 of table 2.2).
fn quartic() -> ClosedForm {
    let mut g = pose_graph();
    let r1 = joint(&mut g, "r1", 1, true);
    let cs: Vec<ExprId> = ["A4", "A3", "A2", "A1", "A0"].iter().map(|n| var(&mut g, n)).collect();
    let x = g.symbol("x1", SymbolKind::GENERIC);
    let xs = g.sym(x);
    let step = Step {
        solves: vec![0],
        equation: EquationType::Pieper(5),
        source: "the position".to_string(),
        equations: vec![],
        intermediates: vec![],
        guards: vec![],
        free: None,
        solve: StepSolve::Roots(Roots {
            coefficients: cs,
            root: x,
            half_angle: false,
            values: vec![xs],
            nonzero: vec![],
        }),
    };
    model("Quartic", Method::Pieper, g, vec![r1], vec![], vec![step])
}

/// a C1 + b S1 + c = 0 by x = tan(t1/2): (c − a) x² + 2b x + (a + c) = 0, half-angle; t2 = P +
/// 2 atan2(x, 1) in the same step (P + π at x = ∞); the root's nonzero check 1 + x².
fn half_angle() -> ClosedForm {
    let mut g = pose_graph();
    let t1 = joint(&mut g, "t1", 1, false);
    let t2 = joint(&mut g, "t2", 2, false);
    let (a, b, c, p) = (var(&mut g, "NX"), var(&mut g, "NY"), var(&mut g, "NZ"), var(&mut g, "PX"));
    let c2 = g.sub(c, a);
    let two = g.int(2);
    let c1 = g.mul(&[two, b]);
    let c0 = g.add(&[a, c]);
    let x = g.symbol("x1", SymbolKind::GENERIC);
    let xs = g.sym(x);
    let one = g.int(1);
    let at = g.atan2(xs, one);
    let v1 = g.mul(&[two, at]);
    let v2 = g.add(&[p, v1]);
    let xx = sq(&mut g, xs);
    let nz = g.add(&[one, xx]);
    let step = Step {
        solves: vec![0, 1],
        equation: EquationType::Pieper(3),
        source: "n".to_string(),
        equations: vec![],
        intermediates: vec![],
        guards: vec![],
        free: None,
        solve: StepSolve::Roots(Roots {
            coefficients: vec![c2, c1, c0],
            root: x,
            half_angle: true,
            values: vec![v1, v2],
            nonzero: vec![(nz, "1 + x^2 != 0".to_string())],
        }),
    };
    model("HalfAngle", Method::Pieper, g, vec![t1, t2], vec![], vec![step])
}

// ---- inputs and the reference ---------------------------------------------------------------

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// The inputs of `p` named `name` → value, the others random.
fn point(p: &Program<'_>, rng: &mut Rng, set: &[(&str, f64)]) -> Vec<f64> {
    p.inputs()
        .iter()
        .map(|i| set.iter().find(|(n, _)| *n == i.name).map(|(_, v)| *v).unwrap_or_else(|| rng.uniform(-1.0, 1.0)))
        .collect()
}

fn cases() -> Vec<Case> {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let mut out = Vec::new();
    // the arm: reachable, at the boundary (|W| = 1 within the guard), out of reach, L2 = 0
    let m = arm2r();
    let pts = {
        let p = program(&m);
        let mut v = Vec::new();
        for _ in 0..6 {
            let (q1, q2) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
            let (l1, l2, e, sx) = (0.7, 0.5, 0.2, rng.uniform(-1.0, 1.0));
            let px = l1 * q1.cos() + l2 * (q1 + q2).cos() + e * sx;
            let py = l1 * q1.sin() + l2 * (q1 + q2).sin();
            v.push(point(&p, &mut rng, &[("PX", px), ("PY", py), ("SX", sx), ("E", e), ("L1", l1), ("L2", l2)]));
        }
        v.push(point(&p, &mut rng, &[("PX", 1.2), ("PY", 0.0), ("SX", 0.0), ("E", 0.1), ("L1", 0.7), ("L2", 0.5)]));
        v.push(point(&p, &mut rng, &[("PX", 3.0), ("PY", 1.0), ("SX", 0.0), ("E", 0.1), ("L1", 0.7), ("L2", 0.5)]));
        v.push(point(&p, &mut rng, &[("PX", 0.7), ("PY", 0.0), ("SX", 0.0), ("E", 0.1), ("L1", 0.7), ("L2", 0.0)]));
        v
    };
    out.push(Case { model: m, points: pts });
    let m = arm2r_coupled();
    let pts = {
        let p = program(&m);
        let mut v: Vec<Vec<f64>> = (0..5)
            .map(|_| {
                let (q1, q2) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
                let px = 0.9 * q1.cos() + 0.4 * (q1 + q2).cos();
                let py = 0.9 * q1.sin() + 0.4 * (q1 + q2).sin();
                point(&p, &mut rng, &[("PX", px), ("PY", py), ("L1", 0.9), ("L2", 0.4)])
            })
            .collect();
        v.push(point(&p, &mut rng, &[("PX", 2.0), ("PY", 0.1), ("L1", 0.9), ("L2", 0.4)]));
        // L1 = 0 where W1 is 0/0 (NaN in every language: Python has no IEEE ±∞ for x/0, module docs of
        // `igm::python`): the guard holds, the nonzero check fails
        v.push(point(&p, &mut rng, &[("PX", 0.4), ("PY", 0.0), ("L1", 0.0), ("L2", 0.4)]));
        v
    };
    out.push(Case { model: m, points: pts });
    let m = wrist();
    let pts = {
        let p = program(&m);
        let mut v: Vec<Vec<f64>> = (0..4)
            .map(|_| {
                let (q1, q2) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
                let a = [q1.cos() * q2.sin(), q1.sin() * q2.sin(), q2.cos()];
                point(&p, &mut rng, &[("AX", a[0]), ("AY", a[1]), ("AZ", a[2])])
            })
            .collect();
        // singular: a = z, a = −z (t1 free)
        v.push(point(&p, &mut rng, &[("AX", 0.0), ("AY", 0.0), ("AZ", 1.0)]));
        v.push(point(&p, &mut rng, &[("AX", 0.0), ("AY", 0.0), ("AZ", -1.0)]));
        v
    };
    out.push(Case { model: m, points: pts });
    let m = quartic();
    let pts = {
        let p = program(&m);
        let mut v = Vec::new();
        for k in 0..120 {
            // (x − r1)(x − r2)(x² + b x + c) scaled, b² − 4c of either sign; a few with a vanishing
            // leading coefficient (a cubic), a double root, four real roots
            let (r1, r2) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
            let (b, c) = (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
            let s = rng.uniform(0.2, 5.0) * if k % 2 == 0 { 1.0 } else { -1.0 };
            let (p1, p0) = (-(r1 + r2), r1 * r2);
            let mut co = [s, s * (p1 + b), s * (p0 + p1 * b + c), s * (p0 * b + p1 * c), s * p0 * c];
            if k % 7 == 3 {
                co = [0.0, s, s * (-r1 - r2 - b), s * (r1 * r2 + (r1 + r2) * b), -s * r1 * r2 * b];
            }
            if k % 9 == 4 {
                // (x − r1)(x − r1 − 1e-3)(x² + 1): two close roots
                let (u, v) = (-(2.0 * r1 + 1e-3), r1 * (r1 + 1e-3));
                co = [1.0, u, v + 1.0, u, v];
            }
            if k % 11 == 5 {
                // four distinct real roots
                let rs = [-2.5, -0.7, 0.4, 1.9 + r1 * 0.1];
                let mut poly = vec![1.0];
                for r in rs {
                    let mut next = vec![0.0; poly.len() + 1];
                    for (i, a) in poly.iter().enumerate() {
                        next[i] += a;
                        next[i + 1] -= a * r;
                    }
                    poly = next;
                }
                co = [poly[0], poly[1], poly[2], poly[3], poly[4]];
            }
            v.push(point(&p, &mut rng, &[("A4", co[0]), ("A3", co[1]), ("A2", co[2]), ("A1", co[3]), ("A0", co[4])]));
        }
        v.push(point(&p, &mut rng, &[("A4", 0.0), ("A3", 0.0), ("A2", 0.0), ("A1", 0.0), ("A0", 0.0)]));
        v.push(point(&p, &mut rng, &[("A4", 1.0), ("A3", 0.0), ("A2", 2.0), ("A1", 0.0), ("A0", 1.0)]));
        v
    };
    out.push(Case { model: m, points: pts });
    let m = half_angle();
    let pts = {
        let p = program(&m);
        let mut v: Vec<Vec<f64>> = (0..6).map(|_| point(&p, &mut rng, &[])).collect();
        // a = c: the leading coefficient vanishes, θ = π is a solution
        v.push(point(&p, &mut rng, &[("NX", 0.3), ("NY", 0.5), ("NZ", 0.3)]));
        // no real root: a² + b² < c²
        v.push(point(&p, &mut rng, &[("NX", 0.3), ("NY", 0.2), ("NZ", 0.9)]));
        v
    };
    out.push(Case { model: m, points: pts });
    out
}

// ---- compiled and run ----------------------------------------------------------------------

#[test]
#[cfg_attr(not(have_gcc), ignore = "gcc is not on PATH")]
fn c_compiles_warning_free_and_matches_the_model() {
    let cases = cases();
    check("C", &run_c(&cases), &cases);
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "rustc is not on PATH")]
fn rust_compiles_warning_free_and_matches_the_model() {
    let cases = cases();
    check("Rust", &run_rust(&cases), &cases);
}

#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn python_runs_and_matches_the_model() {
    let cases = cases();
    check("Python", &run_python(&cases), &cases);
}

#[test]
fn rust_no_std_compiles_and_matches_the_model() {
    let cases = cases();
    let dir = temp_dir("rust_no_std");
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let lock = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../Cargo.lock")).unwrap();
    let version = lock
        .split("[[package]]")
        .find(|p| p.contains("name = \"libm\""))
        .and_then(|p| p.split("version = \"").nth(1))
        .and_then(|v| v.split('"').next())
        .expect("libm in Cargo.lock");
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"robotc_igm_no_std\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
             [dependencies]\nlibm = \"={version}\"\n\n[workspace]\n"
        ),
    )
    .unwrap();
    let mut lib = String::from("#![no_std]\n#![deny(warnings)]\n");
    let mut body = String::new();
    for (i, case) in cases.iter().enumerate() {
        let p = program(&case.model);
        let src = igm::rust::emit(&p, robotc_codegen::rust::RustMath::Libm);
        assert!(!src.text.contains("std::") && !src.text.contains("f64::sin"), "{}", src.text);
        std::fs::write(dir.join("src").join(format!("m{i}.rs")), &src.text).unwrap();
        lib.push_str(&format!("#[path = \"m{i}.rs\"]\npub mod m{i};\n"));
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            body.push_str(&format!(
                "    let s = robotc_igm_no_std::m{i}::{}(&[{}]);\n    println!(\"{{}} {{}}\", s.count, s.failed);\n    for k in 0..s.count {{\n        print!(\"{{}}\", s.free[k]);\n        for v in s.q[k] {{\n            print!(\" {{v:e}}\");\n        }}\n        println!();\n    }}\n",
                src.function,
                vals.join(", ")
            ));
        }
    }
    std::fs::write(dir.join("src/lib.rs"), lib).unwrap();
    std::fs::write(dir.join("src/main.rs"), format!("fn main() {{\n{body}}}\n")).unwrap();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .args(["build", "--offline", "--quiet", "--manifest-path"])
        .arg(dir.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .env("RUSTFLAGS", "-D warnings")
        .current_dir(&dir)
        .output()
        .expect("cargo runs");
    assert!(out.status.success(), "cargo build of the no_std crate failed:\n{}", String::from_utf8_lossy(&out.stderr));
    check("Rust no_std", &run(&dir, &dir.join("target/debug/robotc_igm_no_std").to_string_lossy(), &[]), &cases);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_octave), ignore = "octave is not on PATH (CI installs it)")]
fn octave_runs_and_matches_the_model() {
    let cases = cases();
    let dir = temp_dir("octave");
    let mut drv = String::new();
    for case in &cases {
        let p = program(&case.model);
        let src = igm::matlab::emit(&p);
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            drv.push_str(&format!(
                "[q, c, f, failed] = {}({});\nprintf(\"%d %d\\n\", c, failed);\nfor k = 1:c\n  printf(\"%d\", f(k));\n  printf(\" %.17g\", q(k, :));\n  printf(\"\\n\");\nend\n",
                src.function,
                vals.join(", ")
            ));
        }
    }
    std::fs::write(dir.join("driver.m"), drv).unwrap();
    check("Octave", &run(&dir, "octave", &["--no-gui", "--quiet", "--no-init-file", "driver.m"]), &cases);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_gfortran), ignore = "gfortran is not on PATH (CI installs it)")]
fn fortran_compiles_and_matches_the_model() {
    let cases = cases();
    let dir = temp_dir("fortran");
    let (mut uses, mut body, mut files) = (String::new(), String::new(), Vec::new());
    for case in &cases {
        let p = program(&case.model);
        let src = igm::fortran::emit(&p);
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        files.push(src.file_name.clone());
        uses.push_str(&format!("  use {}_mod\n", src.function));
        let (n, max) = (p.unknowns.len(), p.max_solutions());
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v).replace('e', "d")).collect();
            let vals = if vals.is_empty() { "0.0d0".to_string() } else { vals.join(", &\n      ") };
            body.push_str(&format!(
                "  block\n    real(8) :: q({max}, {n})\n    integer :: f({max})\n    integer(8) :: failed\n    call {}([ &\n      {vals}], q, c, f, failed)\n    write(*, '(i0, 1x, i0)') c, failed\n    do k = 1, c\n      write(*, '(i0, *(1x, es25.17))') f(k), q(k, :)\n    end do\n  end block\n",
                src.function
            ));
        }
    }
    let prog = format!("program driver\n{uses}  implicit none\n  integer :: c, k\n{body}end program driver\n");
    std::fs::write(dir.join("driver.f90"), prog).unwrap();
    let mut args = vec!["-std=f2008", "-Wall", "-Werror", "-ffree-line-length-132", "-o", "driver"];
    args.extend(files.iter().map(String::as_str));
    args.push("driver.f90");
    run(&dir, "gfortran", &args);
    check("Fortran", &run(&dir, "./driver", &[]), &cases);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_julia), ignore = "julia is not on PATH")]
fn julia_runs_and_matches_the_model() {
    let cases = cases();
    let dir = temp_dir("julia");
    let mut drv = String::new();
    for case in &cases {
        let p = program(&case.model);
        let src = igm::julia::emit(&p);
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        drv.push_str(&format!("include(\"{}\")\n", src.file_name));
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            drv.push_str(&format!(
                "r = {}({})\nprintln(r.count, \" \", Int(r.failed))\nfor k in 1:r.count\n    println(join([string(Int(r.free[k])); [repr(v) for v in r.q[k, :]]], \" \"))\nend\n",
                src.function,
                vals.join(", ")
            ));
        }
    }
    std::fs::write(dir.join("driver.jl"), drv).unwrap();
    check("Julia", &run(&dir, "julia", &["--startup-file=no", "driver.jl"]), &cases);
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- the listing and JSON ------------------------------------------------------------------

#[test]
fn the_listing_states_every_step_branch_condition_and_the_operation_count() {
    for case in cases() {
        let text = igm::listing::emit(&program(&case.model));
        program(&case.model).with_shared(|p| listing_states(p, &text));
        let count = program(&case.model).operation_count();
        assert!(text.contains(&count.to_string()), "{text}");
    }
}

/// The listing `text` of the shared program `p` states its steps, conditions, branches and
/// operation count.
fn listing_states(p: &Program<'_>, text: &str) {
    for (k, st) in p.steps.iter().enumerate() {
        let head = format!("(* Step {}: ", k + 1);
        let line = text.lines().find(|l| l.starts_with(&head)).unwrap_or_else(|| panic!("no {head}\n{text}"));
        assert!(line.contains(&st.equation.name()), "{line}");
        assert!(text.contains(&format!("(* from {} *)", st.source)), "{text}");
        for g in &st.guards {
            assert!(text.contains(&g.text), "{text}");
        }
        if let Some(f) = &st.free {
            assert!(text.contains(&f.text), "{text}");
        }
        match &st.solve {
            igm::Solve::Branches(bs) => {
                for b in bs {
                    assert!(text.contains(&format!("(* branch {}", b.label)), "{text}");
                    for (&u, &v) in st.solves.iter().zip(&b.values) {
                        assert!(text.contains(&format!("{}={}", p.unknowns[u].name, p.graph.display(v))), "{text}");
                    }
                }
            }
            igm::Solve::Roots(r) => {
                assert!(text.contains(&format!("{} = each real root of", p.graph.symbol_info(r.root).name)))
            }
        }
    }
    assert!(text.contains("Number of operations : "), "{text}");
}

#[test]
fn json_holds_the_structure() {
    for case in cases() {
        let p = program(&case.model);
        let v: serde_json::Value = serde_json::from_str(&igm::json::emit(&p)).expect("valid JSON");
        assert_eq!(v["model"], p.model.as_str());
        assert_eq!(v["max_solutions"], p.max_solutions());
        let names: Vec<&str> = v["inputs"].as_array().unwrap().iter().map(|i| i["name"].as_str().unwrap()).collect();
        let expected: Vec<String> = p.inputs().iter().map(|i| i.name.clone()).collect();
        assert_eq!(names, expected);
        assert_eq!(&names[..12], igm::POSE.as_slice(), "the pose comes first");
        let steps = v["steps"].as_array().unwrap();
        assert_eq!(steps.len(), p.steps.len());
        for (js, st) in steps.iter().zip(&p.steps) {
            assert_eq!(js["guards"].as_array().unwrap().len(), st.guards.len());
            assert_eq!(js["free"].is_null(), st.free.is_none());
            match &st.solve {
                igm::Solve::Branches(bs) => assert_eq!(js["branches"].as_array().unwrap().len(), bs.len()),
                igm::Solve::Roots(r) => assert_eq!(js["roots"]["half_angle"], r.half_angle),
            }
        }
    }
}

// ---- the reasons of empty answers ------------------------------------------------------------

/// Per point of every case, the reason `ClosedForm::solve` gives (`-` when there are solutions),
/// after checking that the programs' table of conditions is the models' and that the text rule
/// of the emitters gives the same words from the mask.
fn reasons(cases: &[Case]) -> String {
    let mut out = String::new();
    for case in cases {
        let p = program(&case.model);
        assert_eq!(p.conditions(), case.model.conditions(), "{}: the table of conditions", case.model.robot);
        let inputs = p.inputs();
        for pt in &case.points {
            let value = |s: robotc_symbolic::SymbolId| inputs.iter().position(|i| i.symbol == s).map(|k| pt[k]);
            let sols = case.model.solve(&value).expect("the model evaluates");
            let mask = support::failed_mask(&p, &sols.failed);
            let text = igm::reasons::reason_text(&p.reason_table(), sols.solutions.len(), mask);
            assert_eq!(text, sols.reason(), "{}: the reason from the mask", case.model.robot);
            out.push_str(text.as_deref().unwrap_or("-"));
            out.push('\n');
        }
    }
    assert!(out.lines().any(|l| l.starts_with("no solution: ")), "some point fails a condition:\n{out}");
    out
}

#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn python_reasons_are_the_models() {
    let cases = cases();
    let dir = temp_dir("python_reasons");
    let mut drv = String::from("import sys\nsys.path.insert(0, '.')\n");
    for (i, case) in cases.iter().enumerate() {
        let src = igm::python::emit(&program(&case.model));
        std::fs::write(dir.join(format!("m{i}.py")), &src.text).unwrap();
        drv.push_str(&format!("import m{i}\n"));
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            drv.push_str(&format!("print(m{i}.{}({}).reason() or '-')\n", src.function, vals.join(", ")));
        }
    }
    std::fs::write(dir.join("driver.py"), drv).unwrap();
    assert_eq!(run(&dir, "python3", &["driver.py"]), reasons(&cases));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_gcc), ignore = "gcc is not on PATH")]
fn c_reasons_are_the_models() {
    let cases = cases();
    let dir = temp_dir("c_reasons");
    let (mut drv, mut body, mut files) = (String::from("#include <stdio.h>\n"), String::new(), Vec::new());
    for case in &cases {
        let p = program(&case.model);
        let code = igm::c::emit(&p);
        std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
        std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
        files.push(code.source_name.clone());
        drv.push_str(&format!("#include \"{}\"\n", code.header_name));
        let (f, n, max) = (&code.function, p.unknowns.len(), p.max_solutions());
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            body.push_str(&format!(
                "    {{\n        const double in[] = {{{}}};\n        double q[{max}][{n}];\n        unsigned m[{max}];\n        unsigned long long failed;\n        char text[400], small[8];\n        int c = {f}(in, q, m, &failed);\n        int len = {f}_reason(c, failed, text, sizeof text);\n        if ({f}_reason(c, failed, small, sizeof small) != len || (len > 0 && small[7] != '\\0')) return 1;\n        puts(c > 0 ? \"-\" : text);\n    }}\n",
                vals.join(", ")
            ));
        }
    }
    drv.push_str(&format!("\nint main(void)\n{{\n{body}    return 0;\n}}\n"));
    std::fs::write(dir.join("driver.c"), drv).unwrap();
    let mut args = vec!["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", "driver", "driver.c"];
    args.extend(files.iter().map(String::as_str));
    args.push("-lm");
    run(&dir, "gcc", &args);
    assert_eq!(run(&dir, "./driver", &[]), reasons(&cases));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "rustc is not on PATH")]
fn rust_reasons_are_the_models() {
    let cases = cases();
    let dir = temp_dir("rust_reasons");
    let (mut main, mut body) = (String::new(), String::new());
    for (i, case) in cases.iter().enumerate() {
        let src = igm::rust::emit(&program(&case.model), robotc_codegen::rust::RustMath::Std);
        std::fs::write(dir.join(format!("m{i}.rs")), &src.text).unwrap();
        main.push_str(&format!("#[path = \"m{i}.rs\"]\nmod m{i};\n"));
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            body.push_str(&format!(
                "    println!(\"{{}}\", m{i}::{}(&[{}]).reason().unwrap_or_else(|| \"-\".to_string()));\n",
                src.function,
                vals.join(", ")
            ));
        }
    }
    main.push_str(&format!("\nfn main() {{\n{body}}}\n"));
    std::fs::write(dir.join("main.rs"), main).unwrap();
    run(&dir, "rustc", &["--edition", "2021", "-D", "warnings", "-o", "main", "main.rs"]);
    assert_eq!(run(&dir, "./main", &[]), reasons(&cases));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_octave), ignore = "octave is not on PATH (CI installs it)")]
fn octave_reasons_are_the_models() {
    let cases = cases();
    let dir = temp_dir("octave_reasons");
    let mut drv = String::new();
    for case in &cases {
        let src = igm::matlab::emit(&program(&case.model));
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            drv.push_str(&format!(
                "[q, c, f, failed, reason] = {}({});\nif c > 0\n  reason = '-';\nend\nprintf(\"%s\\n\", reason);\n",
                src.function,
                vals.join(", ")
            ));
        }
    }
    std::fs::write(dir.join("driver.m"), drv).unwrap();
    let out = run(&dir, "octave", &["--no-gui", "--quiet", "--no-init-file", "driver.m"]);
    assert_eq!(out, reasons(&cases));
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- numpy and the Julia syntax ----------------------------------------------------------------

#[test]
#[cfg_attr(not(have_numpy), ignore = "python3 cannot import numpy (CI installs it from PyPI)")]
fn numpy_over_arrays_of_poses_matches_the_model() {
    let cases = cases();
    let dir = temp_dir("igm_numpy");
    let mut drv = String::from("import sys\nsys.path.insert(0, '.')\nimport numpy as np\n");
    for (i, case) in cases.iter().enumerate() {
        let p = program(&case.model);
        let src = igm::python::emit_numpy(&p);
        std::fs::write(dir.join(format!("m{i}.py")), &src.text).unwrap();
        drv.push_str(&format!("import m{i}\n"));
        // every input an array over the points, shaped (2, m/2) when m is even: the broadcast keeps S
        let columns: Vec<String> = (0..p.inputs().len())
            .map(|k| {
                let v: Vec<String> = case.points.iter().map(|pt| lit(pt[k])).collect();
                format!("np.array([{}])", v.join(", "))
            })
            .collect();
        let shape = if case.points.len() % 2 == 0 { format!("(2, {})", case.points.len() / 2) } else { "(-1,)".into() };
        drv.push_str(&format!(
            "args = [a.reshape({shape}) for a in ({},)]\nq, count, free, failed = m{i}.{}(*args)\nassert count.shape == args[0].shape and q.shape == args[0].shape + (m{i}.MAX_SOLUTIONS, len(m{i}.UNKNOWNS))\nq, count, free, failed = q.reshape((-1,) + q.shape[-2:]), count.ravel(), free.reshape(-1, free.shape[-1]), failed.ravel()\nfor i in range(count.size):\n    print(count[i], failed[i])\n    for k in range(count[i]):\n        print(free[i, k], *[repr(float(v)) for v in q[i, k]])\n    assert not np.any(q[i, count[i]:]) and not np.any(free[i, count[i]:])\n",
            columns.join(", "),
            src.function
        ));
    }
    std::fs::write(dir.join("driver.py"), drv).unwrap();
    check("numpy", &run(&dir, "python3", &["driver.py"]), &cases);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Where no Julia compiler exists (Debian ships none), the emitted Julia is parsed by
/// tree-sitter's Julia grammar (PyPI `tree-sitter-julia`), as `emit.rs` does for the other
/// models: no ERROR or MISSING node anywhere, and the parser rejects a broken file.
#[test]
#[cfg_attr(not(have_tree_sitter_julia), ignore = "python3 cannot import tree_sitter_julia (CI installs it from PyPI)")]
fn julia_parses_with_tree_sitter_if_installed() {
    let dir = temp_dir("igm_julia_ts");
    let mut files = Vec::new();
    for case in cases() {
        let src = igm::julia::emit(&program(&case.model));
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
