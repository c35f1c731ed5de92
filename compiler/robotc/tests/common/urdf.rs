//! What the URDF export tests share: running robotc, random values for a robot's symbols, the
//! comparison of a robot with its round trip through URDF, and the Pinocchio harness of
//! `tests/pinocchio/urdf_check.py`.

#![allow(dead_code)]

#[path = "../../../test-support/robots.rs"]
pub mod robots;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use robotc_ir::{Expr, Frame, FrameRole, Robot, Sigma};

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

pub fn ok(out: Output) -> String {
    assert!(out.status.success(), "robotc failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("robotc-export-urdf-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Random values for every symbol of `robot` that has none: physically valid inertial
/// parameters (test support) for the links, IA = 0 (URDF has no rotor inertia), FV and FS,
/// a tilted gravity, lengths for the geometric symbols, and a random state (q, q̇, q̈, Γ).
pub fn random_values(robot: &Robot, rng: &mut robots::Rng) -> BTreeMap<String, f64> {
    let own = robotc_ir::param_values(&robot.params);
    let free = |e: &Expr| matches!(e, Expr::Sym(s) if !own.contains_key(s.as_str()));
    let mut values = BTreeMap::new();
    for link in robot.links.iter().filter(|l| !l.massless) {
        let p = link.params();
        let random = robots::physical_link(rng);
        for (k, e) in p.iter().enumerate().take(10) {
            if let (true, Expr::Sym(s)) = (free(e), e) {
                values.insert(s.clone(), random[k]);
            }
        }
        for (k, e) in p.iter().enumerate().skip(10) {
            if let (true, Expr::Sym(s)) = (free(e), e) {
                values.insert(s.clone(), if k == 10 { 0.0 } else { rng.range(0.1, 1.0) });
            }
        }
    }
    for (g, value) in robot.gravity.iter().zip([0.7, -0.4, -9.81]) {
        if let (true, Expr::Sym(s)) = (free(g), g) {
            values.insert(s.clone(), value);
        }
    }
    for f in &robot.frames {
        if let Some(v) = &f.joint {
            values.insert(v.q.clone(), rng.range(-3.0, 3.0));
            values.insert(v.qp.clone(), rng.range(-2.0, 2.0));
            values.insert(v.qdp.clone(), rng.range(-2.0, 2.0));
            values.insert(format!("GAM{}", f.j), rng.range(-5.0, 5.0));
        }
        for e in f.params() {
            for s in e.symbols() {
                if !own.contains_key(s) && !values.contains_key(s) {
                    values.insert(s.to_string(), rng.range(0.1, 0.5));
                }
            }
        }
    }
    values
}

pub fn eval(file: &str, model: &str, values: &Path, extra: &[&str]) -> BTreeMap<String, f64> {
    let mut args = vec!["eval", file, "--model", model, "--values", values.to_str().unwrap()];
    args.extend(extra);
    serde_json::from_str(&ok(robotc(&args))).unwrap()
}

/// `robotc export urdf FILE --values VALUES -o STEM.urdf`, then `robotc import urdf` of it into
/// `STEM.symo`, which must check: the two paths.
pub fn export_import(file: &str, values: &Path, dir: &Path, stem: &str) -> (PathBuf, PathBuf) {
    let urdf = dir.join(format!("{stem}.urdf"));
    let symo = dir.join(format!("{stem}.symo"));
    ok(robotc(&["export", "urdf", file, "--values", values.to_str().unwrap(), "-o", urdf.to_str().unwrap()]));
    ok(robotc(&["import", "urdf", urdf.to_str().unwrap(), "-o", symo.to_str().unwrap()]));
    ok(robotc(&["check", symo.to_str().unwrap()]));
    (urdf, symo)
}

/// The Pinocchio harness (`tests/pinocchio/urdf_check.py`) on a URDF and the `.symo` the import
/// wrote of it: Pinocchio's rnea, crba, aba and link poses equal `robotc eval`'s at `states`
/// random states, to 1e-9; panics with its report otherwise.
pub fn harness(urdf: &Path, symo: &Path, states: usize) -> String {
    let out = Command::new("python3")
        .arg(repo().join("tests/pinocchio/urdf_check.py"))
        .arg(urdf)
        .arg(symo)
        .arg("--robotc")
        .arg(env!("CARGO_BIN_EXE_robotc"))
        .args(["--states", &states.to_string()])
        .output()
        .expect("python3 runs");
    let report = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.status.code(), Some(0), "Pinocchio disagrees:\n{report}");
    report
}

/// The value of `e` with the joint variables at `q` (all of them), the symbols from `values`
/// and the robot's parameters.
pub fn value(robot: &Robot, values: &BTreeMap<String, f64>, e: &Expr, q: f64) -> f64 {
    let own = robotc_ir::param_values(&robot.params);
    let joint = |s: &str| robot.frames.iter().any(|f| f.joint.as_ref().is_some_and(|v| v.q == s));
    e.eval(&|s| if joint(s) { Some(q) } else { values.get(s).or(own.get(s)).copied() })
        .unwrap_or_else(|| panic!("{} has no value", e.symo()))
}

pub fn same(what: &str, a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{what}: {a} then {b}");
}

/// a(j)Tj = Rot(z, γ) Trans(z, b) Rot(x, α) Trans(x, d) Rot(z, θ) Trans(z, r)  (1.3)
pub fn transform([gamma, b, alpha, d, theta, r]: [f64; 6]) -> nalgebra::Matrix4<f64> {
    let rot_z = |a: f64| nalgebra::Matrix4::new_rotation(nalgebra::Vector3::z() * a);
    let rot_x = |a: f64| nalgebra::Matrix4::new_rotation(nalgebra::Vector3::x() * a);
    let trans = |v: nalgebra::Vector3<f64>| nalgebra::Matrix4::new_translation(&v);
    rot_z(gamma)
        * trans(nalgebra::Vector3::z() * b)
        * rot_x(alpha)
        * trans(nalgebra::Vector3::x() * d)
        * rot_z(theta)
        * trans(nalgebra::Vector3::z() * r)
}

/// A frame the import adds to name a URDF link: fixed, every field 0, on the frame it names.
fn is_link_name(frame: &Frame, back: &Robot) -> bool {
    let on = if frame.ant == 0 { "base_link" } else { back.frames[frame.ant - 1].name.as_str() };
    frame.sigma == Sigma::Fixed
        && frame.params().iter().all(|e| e.is_zero())
        && (frame.name == format!("{on}_2") || frame.name == on)
}

/// `robot` (with `values`) and `back`, its round trip through URDF, are the same robot: the same
/// frames by name (antecedent, σ, a(j)Tj at q = 0 and q = 1), dynamic parameters and limits, to
/// 1e-12; `back` may add the frames that name URDF links. The frames whose six parameters differ
/// (for the same a(j)Tj) are pushed on `differ`.
pub fn compare(robot: &Robot, values: &BTreeMap<String, f64>, back: &Robot, differ: &mut Vec<String>) {
    let name = &robot.name;
    let none = BTreeMap::new();
    let tree: Vec<&Frame> = robot.frames.iter().filter(|f| f.role == FrameRole::Tree).collect();
    for f in &tree {
        let g =
            back.frame_by_name(&f.name).unwrap_or_else(|| panic!("{name}: no frame `{}` after the round trip", f.name));
        let ant = |r: &Robot, a: usize| if a == 0 { "base".to_string() } else { r.frames[a - 1].name.clone() };
        assert_eq!(ant(back, g.ant), ant(robot, f.ant), "{name} {}: the antecedent", f.name);
        assert_eq!(g.sigma, f.sigma, "{name} {}: sigma", f.name);
        assert_eq!(g.joint.is_some(), f.joint.is_some(), "{name} {}: a variable", f.name);
        // a(j)Tj at q = 0 and 1: the frame and its motion. The six parameters of a transform are
        // not unique (γ = π, α = π/2 is α = −π/2, θ0 = π), and the import writes the sparse ones
        for q in [0.0, 1.0] {
            let ta = transform(f.params().map(|e| value(robot, values, e, q)));
            let tb = transform(g.params().map(|e| value(back, &none, e, q)));
            for (k, (a, b)) in ta.iter().zip(tb.iter()).enumerate() {
                same(&format!("{name} {}: a(j)Tj entry {k} at q = {q}", f.name), *a, *b);
            }
        }
        let (ca, cb) =
            (f.params().map(|e| value(robot, values, e, 0.0)), g.params().map(|e| value(back, &none, e, 0.0)));
        if ca.iter().zip(cb).any(|(a, b)| (a - b).abs() > 1e-12 * a.abs().max(1.0)) {
            differ.push(format!("{name} {}", f.name));
        }
        let (l, m) = (&f.limits, &g.limits);
        // URDF has no one-sided position limit: the export leaves it out
        let one_sided = l.lower.is_some() != l.upper.is_some();
        let given = l.values().map(|e| e.filter(|_| !one_sided));
        let given = [given[0], given[1], l.velocity.as_ref(), l.effort.as_ref()];
        for (k, (a, b)) in given.iter().zip(m.values()).enumerate() {
            let what = format!("{name} {}: limit {}", f.name, robotc_ir::JointLimits::NAMES[k]);
            match (a, b) {
                (Some(a), Some(b)) => same(&what, value(robot, values, a, 0.0), value(back, &none, b, 0.0)),
                (None, None) => {}
                _ => panic!("{what}: {a:?} then {b:?}"),
            }
        }
        let (la, lb) = (&robot.links[f.j - 1], &back.links[g.j - 1]);
        for (k, (a, b)) in la.params().iter().zip(lb.params()).enumerate() {
            let what = format!("{name} link {}: {}", f.name, robotc_ir::Link::PARAM_NAMES[k]);
            let a = if la.massless { 0.0 } else { value(robot, values, a, 0.0) };
            same(&what, a, value(back, &none, b, 0.0));
        }
    }
    let extra: Vec<&Frame> = back.frames.iter().filter(|g| robot.frame_by_name(&g.name).is_none()).collect();
    for g in &extra {
        assert!(is_link_name(g, back), "{name}: the round trip adds `{}`, which names no URDF link", g.name);
        assert!(back.links[g.j - 1].params().iter().all(|e| e.is_zero()), "{name}: `{}` has mass", g.name);
    }
    assert_eq!(back.frames.len(), tree.len() + extra.len(), "{name}: the frames");
}
