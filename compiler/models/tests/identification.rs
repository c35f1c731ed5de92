//! The identification models (`dim`, `fdi`), evaluated numerically, against the independent
//! numeric dynamics of `robotc_reference` and the `dyn` model, on every robot of `std/robots`
//! and `examples` (closed loops: their equivalent tree), with physical random parameters:
//!
//! - `dim`: Σk DGiKk Kk = Γi of the reference RNEA (friction and rotor inertia included, no
//!   wrench) and of the generated `dyn`, at random states;
//! - `fdi`: along a smooth trajectory q(t), d/dt(Σk DEPiKk Kk) (central differences) +
//!   Σk DLQiKk Kk = Γi of the reference (fixed base);
//! - the columns the models drop are those of parameters with no effect: changing the value
//!   of a dropped parameter leaves the reference Γ unchanged.
//! - on the columns of the base parameters (the symbolic method's set, `XXR2`, …), the models
//!   give the same Γ (and D1 K = A q̇) with KB the regrouping relations' values.

mod common;

use std::collections::HashMap;

use common::{Rng, all_robots, physical_parameters, random_state, robot, run, without};
use robotc_ir::{Expr, Robot};
use robotc_models::ModelOptions;
use robotc_models::dynamic::{Terms, newton_euler, tree_joints};
use robotc_models::identification::dynamic_model::{
    Column, base_columns, dynamic_identification_model, standard_columns,
};
use robotc_models::identification::filtered_model::filtered_identification_model;

/// The terms of the identification models: everything but the wrench.
const TERMS: Terms = Terms { friction: true, rotor_inertia: true, wrench: false };

fn reference(robot: &Robot, values: &HashMap<String, f64>) -> robotc_reference::Model {
    robotc_reference::Model::from_robot(&without(robot, TERMS), &|s| values.get(s).copied()).expect("reference")
}

fn fixed_base(robot: &Robot) -> Robot {
    let mut r = robot.clone();
    for v in [&mut r.base.w, &mut r.base.wp, &mut r.base.v, &mut r.base.vp] {
        *v = std::array::from_fn(|_| Expr::zero());
    }
    r
}

/// The value of each column's parameter.
fn parameter_values(robot: &Robot, columns: &[Column], values: &HashMap<String, f64>) -> Vec<f64> {
    columns.iter().map(|(p, _)| p.expr(robot).eval(&|s| values.get(s).copied()).expect("parameter value")).collect()
}

/// Σk `{prefix}{i}{suffix k}` Kk for every joint i (a missing element is 0).
fn combine(out: &HashMap<String, f64>, prefix: &str, robot: &Robot, columns: &[Column], k: &[f64]) -> Vec<f64> {
    tree_joints(robot)
        .iter()
        .map(|&(i, _)| {
            columns
                .iter()
                .zip(k)
                .map(|((_, s), k)| out.get(&format!("{prefix}{i}{s}")).copied().unwrap_or(0.0) * k)
                .sum()
        })
        .collect()
}

fn check(failures: &mut Vec<String>, what: &str, ours: &[f64], theirs: &[f64], tol: f64) {
    let scale = 1.0 + theirs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
        if (a - b).abs() > tol * scale || a.is_nan() {
            failures.push(format!("{what} row {i}: {a} vs {b}"));
        }
    }
}

#[test]
fn dim_columns_sum_to_the_newton_euler_torques() {
    let mut rng = Rng(0xD1A6_0001);
    let options = ModelOptions::default();
    let mut failures = Vec::new();
    let mut robots = 0;
    for (file, robot) in all_robots() {
        let dim = dynamic_identification_model(&robot, TERMS, &["*"], &options);
        let dyn_model = newton_euler::inverse_dynamic_model(&robot, TERMS, &["GAM*"], &options);
        assert!(!dim.kept.is_empty(), "{file}: no column");
        let all = standard_columns(&robot, TERMS);
        assert_eq!(dim.kept.len() + dim.dropped.len(), all.len(), "{file}");
        // every output is named DGi<kept column>
        let kept: Vec<&String> = dim.kept.iter().map(|(_, s)| s).collect();
        for name in dim.listing.output_names() {
            assert!(name.starts_with("DG") && kept.iter().any(|s| name.ends_with(s.as_str())), "{file}: output {name}");
        }
        for _ in 0..3 {
            let mut s = random_state(&robot, &mut rng);
            physical_parameters(&robot, &mut s.values, &mut rng);
            let k = parameter_values(&robot, &dim.kept, &s.values);
            let out = run(&dim.listing, &s.values);
            let gam = combine(&out, "DG", &robot, &dim.kept, &k);
            let r = reference(&robot, &s.values);
            let tau = r.rnea(&s.q, &s.qd, &s.qdd);
            check(&mut failures, &format!("{file} {}: D K vs reference", robot.name), &gam, &tau, 1e-9);
            let d = run(&dyn_model, &s.values);
            let g: Vec<f64> = tree_joints(&robot).iter().map(|(j, _)| d[&format!("GAM{j}")]).collect();
            check(&mut failures, &format!("{file} {}: D K vs dyn", robot.name), &gam, &g, 1e-9);
            // a dropped parameter has no effect on Γ
            for (p, _) in &dim.dropped {
                if let Expr::Sym(name) = p.expr(&robot) {
                    let mut v = s.values.clone();
                    *v.get_mut(name).expect("value") += 1.5;
                    let tau2 = reference(&robot, &v).rnea(&s.q, &s.qd, &s.qdd);
                    check(&mut failures, &format!("{file} {}: dropped {}", robot.name, p.name()), &tau2, &tau, 1e-9);
                }
            }
        }
        robots += 1;
    }
    assert!(robots >= 10);
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn fdi_matches_the_reference_along_a_trajectory() {
    let mut rng = Rng(0xF1D1_0002);
    let options = ModelOptions::default();
    let mut failures = Vec::new();
    let mut robots = 0;
    for (file, robot) in all_robots() {
        let robot = fixed_base(&robot);
        let fdi = filtered_identification_model(&robot, TERMS, &["*"], &options);
        let dim = dynamic_identification_model(&robot, TERMS, &["*"], &options);
        assert!(!fdi.kept.is_empty(), "{file}: no column");
        // the same parameters have no effect in both models
        assert_eq!(fdi.kept, dim.kept, "{file} {}: fdi and dim keep other columns", robot.name);
        let joints = tree_joints(&robot);
        let mut s = random_state(&robot, &mut rng);
        physical_parameters(&robot, &mut s.values, &mut rng);
        let k = parameter_values(&robot, &fdi.kept, &s.values);
        let r = reference(&robot, &s.values);
        // q(t) = q0 + a sin(w t + phi), per joint
        let traj: Vec<[f64; 4]> = joints
            .iter()
            .map(|_| [rng.range(-1.0, 1.0), rng.range(0.3, 1.0), rng.range(0.5, 2.0), rng.range(0.0, 6.0)])
            .collect();
        let state = |t: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            let q = traj.iter().map(|[q0, a, w, p]| q0 + a * (w * t + p).sin()).collect();
            let qd = traj.iter().map(|[_, a, w, p]| a * w * (w * t + p).cos()).collect();
            let qdd = traj.iter().map(|[_, a, w, p]| -a * w * w * (w * t + p).sin()).collect();
            (q, qd, qdd)
        };
        let eval = |t: f64| {
            let (q, qd, _) = state(t);
            let mut v = s.values.clone();
            for (m, &(j, _)) in joints.iter().enumerate() {
                let var = robot.frame(j).unwrap().joint.as_ref().unwrap();
                v.insert(var.q.clone(), q[m]);
                v.insert(var.qp.clone(), qd[m]);
            }
            run(&fdi.listing, &v)
        };
        let h = 1e-4;
        for t in [0.3, 1.1, 2.7] {
            let (q, qd, qdd) = state(t);
            let (plus, minus, now) = (eval(t + h), eval(t - h), eval(t));
            let d1p = combine(&plus, "DEP", &robot, &fdi.kept, &k);
            let d1m = combine(&minus, "DEP", &robot, &fdi.kept, &k);
            let d2 = combine(&now, "DLQ", &robot, &fdi.kept, &k);
            let gam: Vec<f64> = (0..joints.len()).map(|m| (d1p[m] - d1m[m]) / (2.0 * h) + d2[m]).collect();
            let tau = r.rnea(&q, &qd, &qdd);
            check(&mut failures, &format!("{file} {} t={t}: fdi vs reference", robot.name), &gam, &tau, 1e-6);
            // D1 K is ∂E/∂q̇ = A q̇ (E = ½ q̇ᵀ A q̇, rotor inertias included)
            let d1 = combine(&now, "DEP", &robot, &fdi.kept, &k);
            let a = r.inertia_matrix(&q);
            let aq: Vec<f64> = (0..joints.len()).map(|m| (0..joints.len()).map(|c| a[(m, c)] * qd[c]).sum()).collect();
            check(&mut failures, &format!("{file} {} t={t}: D1 K vs A q̇", robot.name), &d1, &aq, 1e-9);
        }
        robots += 1;
    }
    assert!(robots >= 10);
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn rx90_names_and_dropped_parameters() {
    let rx90 = robot("std/robots/rx90.symo");
    let dim = dynamic_identification_model(&rx90, TERMS, &["*"], &ModelOptions::default());
    let names = dim.listing.output_names();
    for n in ["DG1ZZ1", "DG1XX2", "DG2XX2", "DG6MY6", "DG1FV1", "DG3FS3", "DG4IA4"] {
        assert!(names.contains(&n.to_string()), "{n} in {names:?}");
    }
    // link 1 turns about the vertical z0: only ZZ1 (and IA1, FV1, FS1) act
    let dropped: Vec<String> = dim.dropped.iter().map(|(_, s)| s.clone()).collect();
    for n in ["XX1", "XY1", "XZ1", "YY1", "YZ1", "MX1", "MY1", "MZ1", "M1"] {
        assert!(dropped.contains(&n.to_string()), "{n} dropped: {dropped:?}");
    }
    assert!(!dropped.contains(&"ZZ1".to_string()));
    // Γ of joint 2 does not depend on the parameters of link 1
    assert!(!names.contains(&"DG2ZZ1".to_string()) && !names.contains(&"DG2FV1".to_string()));
}

/// The models on the base parameters (the columns the symbolic method keeps, named `XXR2`, …,
/// plus friction): Σ DGiKB KB, with KB the regrouping relations evaluated at the standard
/// values, is the reference Γ of the standard robot; and the same for `fdi`'s D1 K = A q̇.
#[test]
fn dim_on_the_base_parameters_gives_the_same_torques() {
    use robotc_models::identification::base_symbolic::base_parameters;
    use robotc_models::identification::dynamic_model::dynamic_identification;
    use robotc_models::identification::filtered_model::filtered_identification;
    let mut rng = Rng(0xBA5E_0003);
    let options = ModelOptions::default();
    let mut failures = Vec::new();
    for path in ["std/robots/rx90.symo", "std/robots/stanford.symo", "std/robots/puma560.symo", "examples/tree3.symo"] {
        let robot = fixed_base(&robot(path));
        let base = base_parameters(&robot);
        let columns = base_columns(&robot, TERMS);
        let dim = dynamic_identification(&robot, &columns, &["*"], &options);
        let fdi = filtered_identification(&robot, &columns, &["*"], &options);
        assert!(dim.dropped.is_empty(), "{path}: base columns with no effect: {:?}", dim.dropped);
        let mut s = random_state(&robot, &mut rng);
        physical_parameters(&robot, &mut s.values, &mut rng);
        // the standard parameters' values by their guide names (the relations' symbols)
        let extra = robotc_models::identification::parameters::Extra { rotor_inertia: true, friction: true };
        let standard: HashMap<String, f64> =
            robotc_models::identification::parameters::standard_parameters(&robot, extra)
                .iter()
                .map(|p| (p.name(), p.expr(&robot).eval(&|x| s.values.get(x).copied()).expect("value")))
                .collect();
        let g = &base.graph;
        let k: Vec<f64> = columns
            .iter()
            .map(|(p, name)| match base.base.iter().find(|b| &b.name == name) {
                Some(b) => robotc_symbolic::evaluate(g, &[b.relation], &|x| {
                    let name = &g.symbol_info(x).name;
                    standard.get(name).or(s.values.get(name)).copied().or(g.symbol_info(x).value)
                })
                .expect("relation value")[0],
                None => p.expr(&robot).eval(&|x| s.values.get(x).copied()).expect("value"),
            })
            .collect();
        let r = reference(&robot, &s.values);
        let tau = r.rnea(&s.q, &s.qd, &s.qdd);
        let gam = combine(&run(&dim.listing, &s.values), "DG", &robot, &dim.kept, &k);
        check(&mut failures, &format!("{path}: D_B K_B"), &gam, &tau, 1e-9);
        let a = r.inertia_matrix(&s.q);
        let n = s.q.len();
        let aq: Vec<f64> = (0..n).map(|m| (0..n).map(|c| a[(m, c)] * s.qd[c]).sum()).collect();
        let d1 = combine(&run(&fdi.listing, &s.values), "DEP", &robot, &fdi.kept, &k);
        check(&mut failures, &format!("{path}: D1_B K_B"), &d1, &aq, 1e-9);
        eprintln!(
            "{path}: {} base columns, dim {} / {}, fdi {} / {}",
            columns.len(),
            dim.listing.after.add,
            dim.listing.after.mul,
            fdi.listing.after.add,
            fdi.listing.after.mul
        );
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
}
