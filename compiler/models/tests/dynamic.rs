//! The dynamic models, evaluated numerically, against the independent numeric dynamics of
//! `robotc_reference` (a separate plain Newton–Euler, composite-link A and articulated-body
//! algorithm that shares no code with the generators), on every robot of `std/robots` and
//! `examples`, with random parameters, states, friction, rotor inertias, wrenches and base
//! motion as each description gives them.

mod common;

use std::collections::HashMap;

use common::{Rng, all_robots, close, json_vec, random_state, run, without};
use robotc_ir::Robot;
use robotc_models::ModelOptions;
use robotc_models::dynamic::{Terms, inertia_matrix, newton_euler, tree_joints};

fn reference(robot: &Robot, values: &HashMap<String, f64>) -> robotc_reference::Model {
    robotc_reference::Model::from_robot(robot, &|s| values.get(s).copied()).expect("reference model")
}

/// The dynamic models of every robot against the reference, three states each.
#[test]
fn dynamic_models_match_the_reference_dynamics() {
    let mut rng = Rng(0x5EED_0D1A);
    let options = ModelOptions::default();
    let mut checked = 0;
    let mut failures: Vec<String> = Vec::new();
    for (file, robot) in all_robots() {
        let joints = tree_joints(&robot);
        for terms in [Terms::default(), Terms::NONE] {
            let dyn_model = newton_euler::inverse_dynamic_model(&robot, terms, &["GAM*"], &options);
            let ccg = newton_euler::ccg_model(&robot, terms, &["H*"], &options);
            let inm = inertia_matrix::inertia_matrix_model(&robot, terms, &["*"], &options);
            for _ in 0..3 {
                let s = random_state(&robot, &mut rng);
                let r = reference(&without(&robot, terms), &s.values);
                assert_eq!(r.dof(), joints.len(), "{file}");
                let tau = r.rnea(&s.q, &s.qd, &s.qdd);
                let h = r.rnea(&s.q, &s.qd, &vec![0.0; joints.len()]);
                let a = r.inertia_matrix(&s.q);
                let (gam, hv, av) = (run(&dyn_model, &s.values), run(&ccg, &s.values), run(&inm, &s.values));
                for (k, &(j, _)) in joints.iter().enumerate() {
                    close(&mut failures, &format!("{file} {} GAM{j}", robot.name), gam[&format!("GAM{j}")], tau[k]);
                    close(&mut failures, &format!("{file} {} H{j}", robot.name), hv[&format!("H{j}")], h[k]);
                    for (m, &(i, _)) in joints.iter().enumerate().skip(k) {
                        let name = if i < 10 && j < 10 { format!("A{i}{j}") } else { format!("A{i}_{j}") };
                        close(&mut failures, &format!("{file} {} {name}", robot.name), av[&name], a[(m, k)]);
                    }
                }
                checked += 1;
            }
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(checked >= 60, "{checked} cases");
}

/// `dyn`, `ccg` (with q̇ and with q̇ = 0: the gravity torques) and `inm` against the Pinocchio
/// data of `tests/fixtures/pinocchio`, case by case, to 1e-9. Returns the number of values compared.
fn pinocchio_check(symo: &str, json: &str) -> usize {
    let robot = common::robot(symo);
    let data = common::pinocchio_data(json);
    let mut values: HashMap<String, f64> = HashMap::new();
    for link in data["inertial_symoro"].as_array().unwrap() {
        let j = link["j"].as_u64().unwrap();
        for p in ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"] {
            values.insert(format!("{p}{j}"), link[p].as_f64().unwrap());
        }
    }
    for (k, g) in json_vec(&data["gravity_base"]).into_iter().enumerate() {
        values.insert(format!("G{}", k + 1), g);
    }
    let options = ModelOptions::default();
    let dyn_model = newton_euler::inverse_dynamic_model(&robot, Terms::NONE, &["GAM*"], &options);
    let ccg = newton_euler::ccg_model(&robot, Terms::NONE, &["H*"], &options);
    let inm = inertia_matrix::inertia_matrix_model(&robot, Terms::NONE, &["*"], &options);
    let joints = tree_joints(&robot);
    let mut failures = Vec::new();
    let mut compared = 0;
    for case in data["cases"].as_array().unwrap() {
        let (q, qd, qdd) = (json_vec(&case["q"]), json_vec(&case["qd"]), json_vec(&case["qdd"]));
        let mut state = values.clone();
        let mut at_rest = values.clone();
        for (k, &(j, _)) in joints.iter().enumerate() {
            let v = robot.frame(j).unwrap().joint.as_ref().unwrap();
            for (map, speed) in [(&mut state, qd[k]), (&mut at_rest, 0.0)] {
                map.insert(v.q.clone(), q[k]);
                map.insert(v.qp.clone(), speed);
                map.insert(v.qdp.clone(), qdd[k]);
            }
        }
        let (gam, h, gravity) = (run(&dyn_model, &state), run(&ccg, &state), run(&ccg, &at_rest));
        let a = run(&inm, &state);
        let (tau_ref, h_ref, g_ref) =
            (json_vec(&case["tau_rnea"]), json_vec(&case["nle_ccg"]), json_vec(&case["gravity_torque"]));
        let m_ref: Vec<Vec<f64>> = case["mass_matrix_crba"].as_array().unwrap().iter().map(json_vec).collect();
        for (k, &(j, _)) in joints.iter().enumerate() {
            close(&mut failures, &format!("{json} GAM{j}"), gam[&format!("GAM{j}")], tau_ref[k]);
            close(&mut failures, &format!("{json} H{j}"), h[&format!("H{j}")], h_ref[k]);
            close(&mut failures, &format!("{json} G{j}"), gravity[&format!("H{j}")], g_ref[k]);
            compared += 3;
            for (m, &(i, _)) in joints.iter().enumerate() {
                let name = if i >= j { format!("A{i}{j}") } else { format!("A{j}{i}") };
                close(&mut failures, &format!("{json} {name}"), a[&name], m_ref[m][k]);
                compared += 1;
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    compared
}

#[test]
fn rx90_and_tree3_match_pinocchio() {
    assert_eq!(pinocchio_check("std/robots/rx90.symo", "rx90_reference.json"), 5 * (6 * 3 + 36));
    assert_eq!(pinocchio_check("examples/tree3.symo", "tree3_reference.json"), 5 * (3 * 3 + 9));
}

/// The identities of the models among themselves, on every robot with physical random
/// parameters and no friction, rotor inertia or wrench: GAM = A q̈ + H (dyn, inm, ccg); A
/// symmetric positive definite (Cholesky of the evaluated inm); and the power balance along a
/// smooth trajectory with the base at rest: Γᵀq̇ = d/dt (½ q̇ᵀ A q̇ + U), the kinetic energy
/// from `inm`, U the potential energy of the reference, d/dt by central differences.
#[test]
fn inverse_dynamics_inertia_matrix_and_power_balance_agree() {
    let options = ModelOptions::default();
    let mut rng = Rng(0x0BA1_A4CE);
    let mut failures: Vec<String> = Vec::new();
    let mut balanced = 0;
    for (file, robot) in all_robots() {
        let joints = tree_joints(&robot);
        let n = joints.len();
        let dyn_model = newton_euler::inverse_dynamic_model(&robot, Terms::NONE, &["GAM*"], &options);
        let ccg = newton_euler::ccg_model(&robot, Terms::NONE, &["H*"], &options);
        let inm = inertia_matrix::inertia_matrix_model(&robot, Terms::NONE, &["*"], &options);
        let mut s = random_state(&robot, &mut rng);
        common::physical_parameters(&robot, &mut s.values, &mut rng);
        // the base at rest (the power balance of a moving base has the base's power too)
        let b = &robot.base;
        for e in b.w.iter().chain(&b.wp).chain(&b.v).chain(&b.vp) {
            for x in e.symbols() {
                s.values.insert(x.to_string(), 0.0);
            }
        }
        let base_at_rest =
            b.w.iter()
                .chain(&b.wp)
                .chain(&b.v)
                .chain(&b.vp)
                .all(|e| e.eval(&|x| s.values.get(x).copied()).is_some_and(|v| v == 0.0));
        let name = |k: usize, f: fn(&robotc_ir::JointVar) -> &String| {
            f(robot.frame(joints[k].0).unwrap().joint.as_ref().unwrap()).clone()
        };
        let set = |values: &mut HashMap<String, f64>, q: &[f64], qd: &[f64], qdd: &[f64]| {
            for k in 0..n {
                values.insert(name(k, |v| &v.q), q[k]);
                values.insert(name(k, |v| &v.qp), qd[k]);
                values.insert(name(k, |v| &v.qdp), qdd[k]);
            }
        };
        let matrix_a = |out: &HashMap<String, f64>| {
            nalgebra::DMatrix::from_fn(n, n, |r, c| {
                let (i, j) = (joints[r.max(c)].0, joints[r.min(c)].0);
                out[&if i < 10 { format!("A{i}{j}") } else { format!("A{i}_{j}") }]
            })
        };
        // GAM = A q̈ + H; A positive definite
        let (gam, h, a) = (run(&dyn_model, &s.values), run(&ccg, &s.values), matrix_a(&run(&inm, &s.values)));
        let aq = &a * nalgebra::DVector::from_vec(s.qdd.clone());
        for (k, &(j, _)) in joints.iter().enumerate() {
            close(
                &mut failures,
                &format!("{file} GAM{j} = (A q̈ + H){j}"),
                gam[&format!("GAM{j}")],
                aq[k] + h[&format!("H{j}")],
            );
        }
        if n > 0 && a.clone().cholesky().is_none() {
            failures.push(format!("{file}: A is not positive definite"));
        }
        // the power balance along q(t) = q0 + c sin(ω t + φ)
        if !base_at_rest || n == 0 {
            continue;
        }
        let reference = robotc_reference::Model::from_robot(&robot, &|x| s.values.get(x).copied()).unwrap();
        let (c, w, phi): (Vec<f64>, Vec<f64>, Vec<f64>) = (0..n)
            .map(|_| (rng.range(0.2, 0.8), rng.range(0.5, 2.0), rng.range(-3.0, 3.0)))
            .fold((vec![], vec![], vec![]), |(mut a, mut b, mut d), (x, y, z)| {
                a.push(x);
                b.push(y);
                d.push(z);
                (a, b, d)
            });
        let at = |t: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            let q = (0..n).map(|k| s.q[k] + c[k] * (w[k] * t + phi[k]).sin()).collect();
            let qd = (0..n).map(|k| c[k] * w[k] * (w[k] * t + phi[k]).cos()).collect();
            let qdd = (0..n).map(|k| -c[k] * w[k] * w[k] * (w[k] * t + phi[k]).sin()).collect();
            (q, qd, qdd)
        };
        let energy = |t: f64| {
            let (q, qd, qdd) = at(t);
            let mut values = s.values.clone();
            set(&mut values, &q, &qd, &qdd);
            let a = matrix_a(&run(&inm, &values));
            let v = nalgebra::DVector::from_vec(qd);
            0.5 * (v.transpose() * a * &v)[(0, 0)] + reference.potential_energy(&q)
        };
        for t in [0.0, 0.7, 1.9] {
            let (q, qd, qdd) = at(t);
            let mut values = s.values.clone();
            set(&mut values, &q, &qd, &qdd);
            let gam = run(&dyn_model, &values);
            let power: f64 = joints.iter().enumerate().map(|(k, &(j, _))| gam[&format!("GAM{j}")] * qd[k]).sum();
            let h = 1e-4;
            let rate = (energy(t + h) - energy(t - h)) / (2.0 * h);
            if (power - rate).abs() > 1e-6 * (1.0 + power.abs()) {
                failures.push(format!("{file} t = {t}: Γᵀq̇ = {power} vs d(E + U)/dt = {rate}"));
            }
        }
        balanced += 1;
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(balanced >= 10, "{balanced} robots with a power balance");
}
