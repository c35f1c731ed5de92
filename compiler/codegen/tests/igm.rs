//! The closed-form inverse geometric models as generated code: every language's function,
//! compiled and run, gives the solutions, their count and their free-joint masks that
//! `ClosedForm::solve` (robotc_models, the reference semantics) gives, to 1e-9, at reachable,
//! out-of-reach and singular inputs; the real-root routines agree with the models' `real_roots`
//! (nalgebra's eigenvalues) on random quartics; the listing and JSON state the structure.
//!
//! The models are built by hand here (a planar 2R arm by types 8 and 2 of table 2.1, its
//! coupled form as one step, a wrist with a degenerate case, quartics and a half-angle
//! polynomial), converted to a [`robotc_codegen::igm::Program`] field by field.

use std::path::{Path, PathBuf};
use std::process::Command;

use robotc_codegen::igm::{self, Program};
use robotc_models::inverse_geometric::{
    Branch, ClosedForm, EquationType, Free, Guard, Method, Named, Roots, Step, StepSolve, Unknown,
};
use robotc_symbolic::{ExprId, Graph, SymbolId, SymbolKind};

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
        v.push(point(&p, &mut rng, &[("PX", 0.4), ("PY", 0.1), ("L1", 0.0), ("L2", 0.4)]));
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
                "    let s = robotc_igm_no_std::m{i}::{}(&[{}]);\n    println!(\"{{}}\", s.count);\n    for k in 0..s.count {{\n        print!(\"{{}}\", s.free[k]);\n        for v in s.q[k] {{\n            print!(\" {{v:e}}\");\n        }}\n        println!();\n    }}\n",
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
                "[q, c, f] = {}({});\nprintf(\"%d\\n\", c);\nfor k = 1:c\n  printf(\"%d\", f(k));\n  printf(\" %.17g\", q(k, :));\n  printf(\"\\n\");\nend\n",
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
                "  block\n    real(8) :: q({max}, {n})\n    integer :: f({max})\n    call {}([ &\n      {vals}], q, c, f)\n    write(*, '(i0)') c\n    do k = 1, c\n      write(*, '(i0, *(1x, es25.17))') f(k), q(k, :)\n    end do\n  end block\n",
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
                "r = {}({})\nprintln(r.count)\nfor k in 1:r.count\n    println(join([string(Int(r.free[k])); [repr(v) for v in r.q[k, :]]], \" \"))\nend\n",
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
        let p = program(&case.model);
        let text = igm::listing::emit(&p);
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
        let count = robotc_symbolic::count_ops_tree(p.graph, &p.expressions());
        assert!(text.contains(&count.to_string()), "{text}");
        assert!(text.contains("Number of operations : "), "{text}");
    }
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
