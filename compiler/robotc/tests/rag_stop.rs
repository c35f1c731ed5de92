//! `robotc eval --model rag --stop 15`: the characteristic polynomial of the general method at a
//! pose, end to end. Its values of the first joint are those of the solutions of `robotc eval
//! --model ragn` at the same pose; its factor has degree 16 for the general 6R (det Σ of degree
//! 24, (1 + x1²)⁴ split off) and vanishes at each value; `robotc model --stop 15` of the general
//! 6R (a 12×12 Σ) is refused with the route to the polynomial.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::{Value, json};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

/// `robotc eval FILE --robot R --model M [--stop 15]` at the pose `pose`: the JSON printed.
fn eval(file: &str, robot: &str, model: &str, stop: bool, pose: &Value) -> Value {
    let dir = std::env::temp_dir().join(format!("robotc-rag-stop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{robot}-{model}.json"));
    std::fs::write(&path, pose.to_string()).unwrap();
    let path = path.display().to_string();
    let mut args = vec!["eval", file, "--robot", robot, "--model", model, "--values", &path];
    if stop {
        args.extend(["--stop", "15"]);
    }
    let out = robotc(&args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn wrap(x: f64) -> f64 {
    let t = std::f64::consts::TAU;
    x - t * ((x + std::f64::consts::PI) / t).floor()
}

#[test]
fn the_polynomial_gives_the_first_joint_of_every_solution() {
    let file = "tests/fixtures/igm/robots.symo";
    let poses = [
        json!({"PHI": 0.3, "THETA": 1.1, "PSI": -0.4, "PX": 0.3, "PY": 0.2, "PZ": 0.4}),
        json!({"PHI": -1.2, "THETA": 0.6, "PSI": 2.1, "PX": -0.2, "PY": 0.35, "PZ": 0.1}),
    ];
    let mut compared = 0;
    for pose in &poses {
        let c = eval(file, "General6R", "rag", true, pose);
        assert_eq!(c["method"], "general");
        assert!(c["system"].as_str().unwrap().contains("(A1-15)"), "{c}");
        assert_eq!(c["degree"], 16, "{c}");
        assert_eq!(c["spurious"], "(1 + x^2)^4", "{c}");
        let factor: Vec<f64> = c["factor"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(factor.len(), 17);
        let values: Vec<f64> = c["values"]["t1"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        for &v in &values {
            let x = (v / 2.0).tan();
            let p = factor.iter().fold(0.0, |p, &a| p * x + a);
            assert!(p.abs() <= 1e-9 * x.abs().max(1.0).powi(16), "the factor is {p:e} at x1 = {x}");
        }
        let n = eval(file, "General6R", "ragn", false, pose);
        let mut t1: Vec<f64> = Vec::new();
        for s in n["solutions"].as_array().unwrap() {
            let t = s["t1"].as_f64().unwrap();
            if !t1.iter().any(|u| wrap(u - t).abs() <= 1e-7) {
                t1.push(t);
            }
        }
        assert_eq!(t1.len(), values.len(), "ragn: {t1:?}, the polynomial: {values:?}");
        for t in &t1 {
            assert!(values.iter().any(|v| wrap(v - t).abs() <= 1e-6), "t1 = {t} of ragn is not in {values:?}");
        }
        compared += t1.len();
    }
    assert!(compared > 0, "the poses have no solution: nothing compared");
}

#[test]
fn the_listing_of_the_determinant_is_refused_with_the_route() {
    let out =
        robotc(&["model", "tests/fixtures/igm/robots.symo", "--robot", "General6R", "--model", "rag", "--stop", "15"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("(A1-15)") && err.contains("robotc eval --model rag --stop 15"), "{err}");
}
