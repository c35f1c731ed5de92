//! The reference model against the Pinocchio data of `tests/fixtures/pinocchio` (RX-90 and a 3-link
//! tree): inverse dynamics, inertia matrix, C q̇ + G, G, direct dynamics, transforms and the
//! Jacobians of the frame origins, to 1e-9.

mod common;

use std::collections::HashMap;

use nalgebra::{DMatrix, Matrix4, Vector3};
use robotc_reference::Model;
use serde_json::Value;

use common::*;

const TOL: f64 = 1e-9;

fn vector(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vector).collect()
}

fn max_abs(a: impl IntoIterator<Item = f64>) -> f64 {
    a.into_iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The model of the robot of `symo` with the inertial values of the reference `json`; checks
/// that the .symo geometry is the JSON geometry.
fn load(symo: &str, json: &str) -> (Model, Value) {
    let data: Value = pinocchio_data(json);
    let robot = robot(symo);
    let mut values: HashMap<String, f64> = HashMap::new();
    for link in data["inertial_symoro"].as_array().unwrap() {
        let j = link["j"].as_u64().unwrap();
        for p in ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"] {
            values.insert(format!("{p}{j}"), link[p].as_f64().unwrap());
        }
        for p in ["IA", "FV", "FS"] {
            values.insert(format!("{p}{j}"), 0.0);
        }
    }
    let g = vector(&data["gravity_base"]);
    values.insert("G1".into(), g[0]);
    values.insert("G2".into(), g[1]);
    values.insert("G3".into(), g[2]);
    let model = Model::from_robot(&robot, &|s| values.get(s).copied()).unwrap();
    assert_eq!(model.dof(), data["ndof"].as_u64().unwrap() as usize);

    // The .symo geometry is the reference geometry (and the inertial values were all used).
    let geometry = data["geometry"].as_array().unwrap();
    assert_eq!(robot.frames.len(), geometry.len());
    let lookup = |s: &str| {
        values
            .get(s)
            .copied()
            .or_else(|| robot.params.iter().find(|p| p.name == s).and_then(|p| p.value.as_ref()?.const_value()))
    };
    for (frame, row) in robot.frames.iter().zip(geometry) {
        assert_eq!(frame.j as u64, row["j"].as_u64().unwrap());
        assert_eq!(frame.ant as u64, row["a"].as_u64().unwrap());
        assert_eq!(frame.sigma.code() as u64, row["sigma"].as_u64().unwrap());
        let q = &frame.joint.as_ref().unwrap().q;
        let at = |e: &robotc_ir::Expr| e.eval(&|s| if s == q { Some(0.0) } else { lookup(s) }).unwrap();
        for (e, key) in [
            (&frame.gamma, "gamma"),
            (&frame.b, "b"),
            (&frame.alpha, "alpha"),
            (&frame.d, "d"),
            (&frame.theta, "theta_offset"),
            (&frame.r, "r"),
        ] {
            assert!((at(e) - row[key].as_f64().unwrap()).abs() < 1e-15, "frame {} {key}", frame.j);
        }
    }
    (model, data)
}

/// Compares every case; returns the max absolute errors by quantity.
fn compare(model: &Model, data: &Value) -> Vec<(&'static str, f64)> {
    let n = model.dof();
    let mut errs: Vec<(&'static str, f64)> = Vec::new();
    let mut record = |name: &'static str, e: f64| {
        assert!(e < TOL, "{name}: error {e:e}");
        match errs.iter_mut().find(|(k, _)| *k == name) {
            Some((_, m)) => *m = m.max(e),
            None => errs.push((name, e)),
        }
    };
    let cases = data["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 5);
    for case in cases {
        let (q, qd, qdd) = (vector(&case["q"]), vector(&case["qd"]), vector(&case["qdd"]));
        let zero = vec![0.0; n];
        let diff = |a: &[f64], b: &Value| max_abs(a.iter().zip(vector(b)).map(|(x, y)| x - y));
        record("tau_rnea", diff(&model.rnea(&q, &qd, &qdd), &case["tau_rnea"]));
        record("nle_ccg", diff(&model.rnea(&q, &qd, &zero), &case["nle_ccg"]));
        record("gravity_torque", diff(&model.rnea(&q, &zero, &zero), &case["gravity_torque"]));
        let cc: Vec<f64> =
            model.rnea(&q, &qd, &zero).iter().zip(model.rnea(&q, &zero, &zero)).map(|(a, b)| a - b).collect();
        record("coriolis_centrifugal_torque", diff(&cc, &case["coriolis_centrifugal_torque"]));
        let a = model.inertia_matrix(&q);
        let reference = matrix(&case["mass_matrix_crba"]);
        let a_ref = DMatrix::from_fn(n, n, |i, k| reference[i][k]);
        record("mass_matrix_crba", max_abs((a - a_ref).iter().copied()));
        let qdd_aba = model.forward_dynamics(&q, &qd, &vector(&case["tau_input_for_aba"]));
        record("qdd_aba", diff(&qdd_aba, &case["qdd_aba"]));

        // Transforms 0Tj, and the Jacobians of the origins built from them.
        let ts: Vec<Matrix4<f64>> = (1..=n).map(|j| model.transform(&q, j)).collect();
        for j in 1..=n {
            let t_ref = matrix(&case["transforms"][format!("0T{j}")]);
            record("transforms", max_abs((0..16).map(|k| ts[j - 1][(k / 4, k % 4)] - t_ref[k / 4][k % 4])));
        }
        let ants: Vec<usize> =
            data["geometry"].as_array().unwrap().iter().map(|r| r["a"].as_u64().unwrap() as usize).collect();
        for j in 1..=n {
            let Some(jac) = case["jacobian_origin_in_frame0_lin_ang"].get(format!("frame{j}")) else { continue };
            let jac_ref = matrix(jac);
            let p_j: Vector3<f64> = ts[j - 1].fixed_view::<3, 1>(0, 3).into();
            let mut on_path = vec![false; n + 1];
            let mut k = j;
            while k != 0 {
                on_path[k] = true;
                k = ants[k - 1];
            }
            for k in 1..=n {
                let (lin, ang) = if on_path[k] {
                    let z: Vector3<f64> = ts[k - 1].fixed_view::<3, 1>(0, 2).into();
                    let p_k: Vector3<f64> = ts[k - 1].fixed_view::<3, 1>(0, 3).into();
                    (z.cross(&(p_j - p_k)), z)
                } else {
                    (Vector3::zeros(), Vector3::zeros())
                };
                for r in 0..3 {
                    record("jacobians", (lin[r] - jac_ref[r][k - 1]).abs());
                    record("jacobians", (ang[r] - jac_ref[r + 3][k - 1]).abs());
                }
            }
        }
    }
    errs
}

#[test]
fn rx90_matches_pinocchio() {
    let (model, data) = load("std/robots/rx90.symo", "rx90_reference.json");
    let errs = compare(&model, &data);
    eprintln!("rx90 max abs errors: {errs:?}");
}

#[test]
fn tree3_matches_pinocchio() {
    let (model, data) = load("examples/tree3.symo", "tree3_reference.json");
    let errs = compare(&model, &data);
    eprintln!("tree3 max abs errors: {errs:?}");
}
