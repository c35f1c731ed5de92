//! What the URDF tests share: running robotc, random values for a robot's symbols, and
//! Pinocchio's models of a URDF (`export_urdf/pinocchio_eval.py`).

#![allow(dead_code)]

#[path = "../../../test-support/robots.rs"]
pub mod robots;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use robotc_ir::{Expr, Robot};
use serde_json::Value;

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

pub fn pinocchio(request: &Value) -> Value {
    let script = repo().join("compiler/robotc/tests/export_urdf/pinocchio_eval.py");
    let mut child = Command::new("python3")
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python3 runs");
    serde_json::to_writer(child.stdin.take().unwrap(), request).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "pinocchio failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

pub fn close(what: &str, robotc: f64, pinocchio: &Value) -> f64 {
    let p = pinocchio.as_f64().unwrap_or_else(|| panic!("{what}: no number from pinocchio"));
    let error = (robotc - p).abs() / robotc.abs().max(1.0);
    assert!(error < 1e-9, "{what}: robotc {robotc}, pinocchio {p}");
    error
}
