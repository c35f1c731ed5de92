//! The Lagrange dynamic coefficients (`lag`), evaluated numerically, against the independent
//! numeric dynamics of `robotc_reference` on every robot of `std/robots` and `examples`, with
//! random parameters and states and a fixed base: A q̈ + B q̇q̇ + C q̇² + Q, assembled here from
//! the evaluated outputs, is the Newton–Euler Γ; A is the reference inertia matrix and Q the
//! reference Γ(q, 0, 0). The optional `GAMj` (friction and rotor inertias included) is the
//! reference Γ with friction and rotor inertias, without wrench.

mod common;

use std::collections::HashMap;
use std::time::Instant;

use common::{Rng, all_robots, close, random_state, run, without};
use robotc_ir::{Expr, Robot};
use robotc_models::ModelOptions;
use robotc_models::dynamic::{Terms, lagrange, tree_joints};

fn reference(robot: &Robot, values: &HashMap<String, f64>) -> robotc_reference::Model {
    robotc_reference::Model::from_robot(robot, &|s| values.get(s).copied()).expect("reference model")
}

/// The robot with a fixed base (the Lagrange model has no base motion).
fn fixed_base(robot: &Robot) -> Robot {
    let mut r = robot.clone();
    for v in [&mut r.base.w, &mut r.base.wp, &mut r.base.v, &mut r.base.vp] {
        *v = std::array::from_fn(|_| Expr::zero());
    }
    r
}

fn label(prefix: &str, indices: &[usize]) -> String {
    let sep = if indices.iter().all(|&i| i < 10) { "" } else { "_" };
    let parts: Vec<String> = indices.iter().map(|i| i.to_string()).collect();
    format!("{prefix}{}", parts.join(sep))
}

#[test]
fn lagrange_coefficients_match_newton_euler() {
    let mut rng = Rng(0x1A6_2A4E);
    let options = ModelOptions::default();
    let mut checked = 0;
    let mut failures: Vec<String> = Vec::new();
    for (file, robot) in all_robots() {
        let robot = fixed_base(&robot);
        let joints = tree_joints(&robot);
        let n = joints.len();
        let start = Instant::now();
        let lag = lagrange::lagrange_model(&robot, Terms::NONE, &["*"], &options);
        let with_torques = Terms { wrench: false, ..Terms::default() };
        let gam = lagrange::lagrange_model(&robot, with_torques, &["GAM*"], &options);
        let built = start.elapsed();
        assert!(built.as_secs_f64() < 20.0, "{file} {}: lag built in {built:?}", robot.name);
        let at = |out: &HashMap<String, f64>, name: &str| {
            *out.get(name).unwrap_or_else(|| panic!("{file} {}: no output {name}", robot.name))
        };
        for _ in 0..3 {
            let s = random_state(&robot, &mut rng);
            let r = reference(&without(&robot, Terms::NONE), &s.values);
            assert_eq!(r.dof(), n, "{file}");
            let tau = r.rnea(&s.q, &s.qd, &s.qdd);
            let gravity = r.rnea(&s.q, &vec![0.0; n], &vec![0.0; n]);
            let a_ref = r.inertia_matrix(&s.q);
            let out = run(&lag, &s.values);
            let what = |name: &str| format!("{file} {} {name}", robot.name);
            for (m, &(i, _)) in joints.iter().enumerate() {
                let mut sum = 0.0;
                for (c, &(j, _)) in joints.iter().enumerate() {
                    let a = if m >= c { at(&out, &label("A", &[i, j])) } else { at(&out, &label("A", &[j, i])) };
                    if m >= c {
                        close(&mut failures, &what(&label("A", &[i, j])), a, a_ref[(m, c)]);
                    }
                    sum += a * s.qdd[c];
                    sum += at(&out, &label("C", &[i, j])) * s.qd[c] * s.qd[c];
                    for (e, &(k, _)) in joints.iter().enumerate().skip(c + 1) {
                        sum += at(&out, &label("B", &[i, j, k])) * s.qd[c] * s.qd[e];
                    }
                }
                let q = at(&out, &label("Q", &[i]));
                close(&mut failures, &what(&label("Q", &[i])), q, gravity[m]);
                close(&mut failures, &what(&format!("(A q̈ + B q̇q̇ + C q̇² + Q){i}")), sum + q, tau[m]);
            }
            let r = reference(&without(&robot, with_torques), &s.values);
            let tau = r.rnea(&s.q, &s.qd, &s.qdd);
            let out = run(&gam, &s.values);
            for (m, &(j, _)) in joints.iter().enumerate() {
                close(&mut failures, &what(&format!("GAM{j}")), at(&out, &format!("GAM{j}")), tau[m]);
            }
            checked += 1;
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(checked >= 30, "{checked} cases");
}

/// The names and the number of coefficients: n(n+1)/2 A, n·n(n−1)/2 B, n² C, n Q.
#[test]
fn lagrange_outputs_are_the_coefficients() {
    let robot = common::robot("std/robots/rx90.symo");
    let lag = lagrange::lagrange_model(&robot, Terms::default(), &["*"], &ModelOptions::default());
    let names: Vec<&str> = lag.outputs.iter().map(|(n, _)| n.as_str()).collect();
    let count = |p: char| names.iter().filter(|n| n.starts_with(p)).count();
    assert_eq!((count('A'), count('B'), count('C'), count('Q')), (21, 90, 36, 6));
    assert!(names.contains(&"B123") && names.contains(&"C65") && names.contains(&"Q2"));
    assert!(!names.iter().any(|n| n.starts_with("GAM")), "GAMj only when asked for");
}
