//! The three algorithms check each other on every robot of `std/robots` and `examples`, with
//! random values for the free symbols (physical inertias), random q, q̇, q̈, friction, rotor
//! inertia, wrenches and base motion: rnea = A q̈ + rnea(q̇, 0), ABA inverts rnea, A is symmetric
//! positive definite, E = ½ q̇ᵀ A q̇, G = ∂U/∂q and the power balance Γᵀ q̇ = d(E + U)/dt.

mod common;

use std::collections::HashMap;

use robotc_ir::{Expr, Robot};
use robotc_reference::Model;

use common::*;

const CONFIGS: usize = 4;

/// The robot with a symbolic base motion (ω0, ω̇0, V0, V̇0) given random values, and the model.
fn moving_base_model(robot: &Robot, rng: &mut Rng) -> Model {
    let mut robot = robot.clone();
    let mut values = random_values(&robot, rng, Options { friction: true, rotor: true, wrench: true });
    for (name, v) in
        [("W", &mut robot.base.w), ("WP", &mut robot.base.wp), ("V", &mut robot.base.v), ("VP", &mut robot.base.vp)]
    {
        for (k, e) in v.iter_mut().enumerate() {
            let s = format!("REF_BASE_{name}{k}");
            values.insert(s.clone(), rng.range(-1.0, 1.0));
            *e = Expr::sym(s);
        }
    }
    Model::from_robot(&robot, &|s| values.get(s).copied()).unwrap_or_else(|e| panic!("{e}"))
}

/// The robot on a fixed base, with no friction and no wrench (rotor inertia kept): a conservative
/// system.
fn conservative_model(robot: &Robot, rng: &mut Rng) -> Model {
    let mut robot = robot.clone();
    robot.base.w = Default::default();
    robot.base.wp = Default::default();
    robot.base.v = Default::default();
    robot.base.vp = Default::default();
    for link in &mut robot.links {
        link.fv = Expr::zero();
        link.fs = Expr::zero();
        link.wrench = Default::default();
    }
    let values: HashMap<String, f64> =
        random_values(&robot, rng, Options { friction: false, rotor: true, wrench: false });
    Model::from_robot(&robot, &|s| values.get(s).copied()).unwrap_or_else(|e| panic!("{e}"))
}

fn robots() -> Vec<(String, Robot)> {
    let all = all_robots();
    assert!(all.len() >= 13, "{} robots", all.len());
    all
}

fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

#[test]
fn rnea_is_inertia_matrix_times_qdd_plus_bias() {
    let mut rng = Rng(0x5eed_0001);
    for (file, robot) in robots() {
        let model = moving_base_model(&robot, &mut rng);
        let n = model.dof();
        for _ in 0..CONFIGS {
            let (q, qd, qdd) = (rng.vec(n, -3.0, 3.0), rng.vec(n, -2.0, 2.0), rng.vec(n, -5.0, 5.0));
            let tau = model.rnea(&q, &qd, &qdd);
            let bias = model.rnea(&q, &qd, &vec![0.0; n]);
            let a = model.inertia_matrix(&q);
            let aq = (&a * nalgebra::DVector::from_column_slice(&qdd)).as_slice().to_vec();
            let e = rel_err(&sub(&tau, &bias), &aq);
            assert!(e < 1e-10, "{file} {}: rnea − bias vs A q̈: {e:e}", robot.name);
        }
    }
}

#[test]
fn articulated_body_inverts_newton_euler() {
    let mut rng = Rng(0x5eed_0002);
    for (file, robot) in robots() {
        let model = moving_base_model(&robot, &mut rng);
        let n = model.dof();
        let mut worst = 0.0f64;
        for _ in 0..CONFIGS {
            let (q, qd, qdd) = (rng.vec(n, -3.0, 3.0), rng.vec(n, -2.0, 2.0), rng.vec(n, -5.0, 5.0));
            let tau = model.rnea(&q, &qd, &qdd);
            let back = model.forward_dynamics(&q, &qd, &tau);
            let e = rel_err(&back, &qdd);
            worst = worst.max(e);
            assert!(e < 1e-8, "{file} {}: ABA(rnea(q̈)) vs q̈: {e:e}", robot.name);
            // And the other way round: rnea of the ABA accelerations gives back the torques.
            let tau2 = rng.vec(n, -10.0, 10.0);
            let qdd2 = model.forward_dynamics(&q, &qd, &tau2);
            let e = rel_err(&model.rnea(&q, &qd, &qdd2), &tau2);
            assert!(e < 1e-8, "{file} {}: rnea(ABA(Γ)) vs Γ: {e:e}", robot.name);
        }
        eprintln!("{}: dof {n}, ABA(rnea) max rel err {worst:e}", robot.name);
    }
}

#[test]
fn inertia_matrix_is_symmetric_positive_definite() {
    let mut rng = Rng(0x5eed_0003);
    for (file, robot) in robots() {
        let model = moving_base_model(&robot, &mut rng);
        let n = model.dof();
        for _ in 0..CONFIGS {
            let q = rng.vec(n, -3.0, 3.0);
            let a = model.inertia_matrix(&q);
            let asym = (&a - a.transpose()).amax();
            assert!(asym <= 1e-14 * (1.0 + a.amax()), "{file} {}: A not symmetric ({asym:e})", robot.name);
            let eig = a.clone().symmetric_eigen().eigenvalues;
            let min = eig.min();
            assert!(min > 1e-9 * a.amax(), "{file} {}: A not positive definite (min eigenvalue {min:e})", robot.name);
            assert!(a.clone().cholesky().is_some(), "{file} {}", robot.name);
        }
    }
}

#[test]
fn kinetic_energy_is_quadratic_form_of_inertia_matrix() {
    let mut rng = Rng(0x5eed_0004);
    for (file, robot) in robots() {
        let model = conservative_model(&robot, &mut rng);
        let n = model.dof();
        for _ in 0..CONFIGS {
            let (q, qd) = (rng.vec(n, -3.0, 3.0), rng.vec(n, -2.0, 2.0));
            let a = model.inertia_matrix(&q);
            let v = nalgebra::DVector::from_column_slice(&qd);
            let quad = 0.5 * v.dot(&(&a * &v));
            let e = model.kinetic_energy(&q, &qd);
            assert!((e - quad).abs() < 1e-11 * (1.0 + quad.abs()), "{file} {}: E = {e} vs ½q̇ᵀAq̇ = {quad}", robot.name);
        }
    }
}

/// The derivative of f at x by the 5-point central difference (error O(h⁴)).
fn derivative(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (f(x - 2.0 * h) - 8.0 * f(x - h) + 8.0 * f(x + h) - f(x + 2.0 * h)) / (12.0 * h)
}

#[test]
fn gravity_torque_is_gradient_of_potential_energy() {
    let mut rng = Rng(0x5eed_0005);
    for (file, robot) in robots() {
        let model = conservative_model(&robot, &mut rng);
        let n = model.dof();
        for _ in 0..CONFIGS {
            let q = rng.vec(n, -3.0, 3.0);
            let g = model.rnea(&q, &vec![0.0; n], &vec![0.0; n]);
            let grad: Vec<f64> = (0..n)
                .map(|k| {
                    derivative(
                        |x| {
                            let mut qk = q.clone();
                            qk[k] = x;
                            model.potential_energy(&qk)
                        },
                        q[k],
                        1e-3,
                    )
                })
                .collect();
            let e = rel_err(&grad, &g);
            assert!(e < 1e-8, "{file} {}: G vs ∂U/∂q: {e:e}\n{g:?}\n{grad:?}", robot.name);
        }
    }
}

#[test]
fn power_balance_along_a_trajectory() {
    let mut rng = Rng(0x5eed_0006);
    for (file, robot) in robots() {
        let model = conservative_model(&robot, &mut rng);
        let n = model.dof();
        // q(t) = q0 + a sin(ω t + φ).
        let (q0, amp, om, ph) =
            (rng.vec(n, -2.0, 2.0), rng.vec(n, 0.2, 1.0), rng.vec(n, 0.5, 2.0), rng.vec(n, 0.0, 6.0));
        let traj = |t: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            let q = (0..n).map(|k| q0[k] + amp[k] * (om[k] * t + ph[k]).sin()).collect();
            let qd = (0..n).map(|k| amp[k] * om[k] * (om[k] * t + ph[k]).cos()).collect();
            let qdd = (0..n).map(|k| -amp[k] * om[k] * om[k] * (om[k] * t + ph[k]).sin()).collect();
            (q, qd, qdd)
        };
        let energy = |t: f64| {
            let (q, qd, _) = traj(t);
            model.kinetic_energy(&q, &qd) + model.potential_energy(&q)
        };
        let mut worst = 0.0f64;
        for step in 0..6 {
            let t = 0.37 * step as f64;
            let (q, qd, qdd) = traj(t);
            let tau = model.rnea(&q, &qd, &qdd);
            let power: f64 = tau.iter().zip(&qd).map(|(g, v)| g * v).sum();
            let scale: f64 = 1.0 + tau.iter().zip(&qd).map(|(g, v)| (g * v).abs()).sum::<f64>();
            let de = derivative(energy, t, 1e-3);
            let e = (power - de).abs() / scale;
            worst = worst.max(e);
            assert!(e < 1e-8, "{file} {}: t = {t}: Γᵀq̇ = {power} vs d(E+U)/dt = {de}", robot.name);
        }
        eprintln!("{}: power balance max rel err {worst:e}", robot.name);
    }
}

#[test]
fn joint_names_follow_the_tree_frames() {
    for (_, robot) in robots() {
        let model = Model::from_robot(&robot, &|_| Some(0.5)).unwrap();
        let expected: Vec<String> = robot
            .frames
            .iter()
            .filter(|f| f.role == robotc_ir::FrameRole::Tree)
            .filter_map(|f| f.joint.as_ref().map(|j| j.q.clone()))
            .collect();
        assert_eq!(model.joint_names(), expected);
        assert_eq!(model.dof(), robot.n_tree_joints());
    }
}

#[test]
fn missing_symbol_is_an_error() {
    let robot = robot("std/robots/puma560.symo");
    let err = Model::from_robot(&robot, &|_| None).unwrap_err();
    assert!(err.contains("has no value for"), "{err}");
}

/// With friction and wrenches on a fixed base, the power of the joints goes into the energy, the
/// friction and the work the links do on the environment:
/// Γᵀq̇ = d(E+U)/dt + Σ (FS |q̇| + FV q̇²) + Σ (fe·Vj + ne·ωj), Vj and ωj (in frame j) from the
/// derivative of 0Tj. This fixes the sign of the wrench (the link acts on the environment).
#[test]
fn power_balance_with_friction_and_wrenches() {
    let mut rng = Rng(0x5eed_0007);
    for (file, robot) in robots() {
        let mut robot = robot.clone();
        robot.base = Default::default();
        let mut values = random_values(&robot, &mut rng, Options { friction: false, rotor: true, wrench: false });
        // (frame j, fe, ne) of every tree link, and (FS, FV) by frame.
        let mut wrenches = Vec::new();
        let mut friction = HashMap::new();
        for link in &mut robot.links {
            let j = link.j;
            let mut w = [0.0; 6];
            for (k, e) in link.wrench.iter_mut().enumerate() {
                let s = format!("REF_W{j}_{k}");
                w[k] = rng.range(-3.0, 3.0);
                values.insert(s.clone(), w[k]);
                *e = Expr::sym(s);
            }
            wrenches.push((j, w));
            let (fs, fv) = (rng.range(0.0, 2.0), rng.range(0.0, 2.0));
            values.insert(format!("REF_FS{j}"), fs);
            values.insert(format!("REF_FV{j}"), fv);
            link.fs = Expr::sym(format!("REF_FS{j}"));
            link.fv = Expr::sym(format!("REF_FV{j}"));
            friction.insert(j, (fs, fv));
        }
        let model = Model::from_robot(&robot, &|s| values.get(s).copied()).unwrap_or_else(|e| panic!("{e}"));
        let n = model.dof();
        let joint_frames: Vec<usize> = robot
            .frames
            .iter()
            .filter(|f| f.role == robotc_ir::FrameRole::Tree && f.joint.is_some())
            .map(|f| f.j)
            .collect();
        let (q0, amp, om, ph) =
            (rng.vec(n, -2.0, 2.0), rng.vec(n, 0.2, 1.0), rng.vec(n, 0.5, 2.0), rng.vec(n, 0.0, 6.0));
        let traj = |t: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            let q = (0..n).map(|k| q0[k] + amp[k] * (om[k] * t + ph[k]).sin()).collect();
            let qd = (0..n).map(|k| amp[k] * om[k] * (om[k] * t + ph[k]).cos()).collect();
            let qdd = (0..n).map(|k| -amp[k] * om[k] * om[k] * (om[k] * t + ph[k]).sin()).collect();
            (q, qd, qdd)
        };
        let energy = |t: f64| {
            let (q, qd, _) = traj(t);
            model.kinetic_energy(&q, &qd) + model.potential_energy(&q)
        };
        let h = 1e-3;
        for step in 0..4 {
            let t = 0.41 * step as f64 + 0.1;
            let (q, qd, qdd) = traj(t);
            let tau = model.rnea(&q, &qd, &qdd);
            let power: f64 = tau.iter().zip(&qd).map(|(g, v)| g * v).sum();
            let mut spent = derivative(energy, t, h);
            for (k, &j) in joint_frames.iter().enumerate() {
                let (fs, fv) = friction[&j];
                spent += fs * qd[k].abs() + fv * qd[k] * qd[k];
            }
            for &(j, w) in &wrenches {
                let t0 = model.transform(&q, j);
                let td =
                    nalgebra::Matrix4::from_fn(|r, c| derivative(|s| model.transform(&traj(s).0, j)[(r, c)], t, h));
                let rot = t0.fixed_view::<3, 3>(0, 0).into_owned();
                let v = rot.transpose() * td.fixed_view::<3, 1>(0, 3);
                let wm = rot.transpose() * td.fixed_view::<3, 3>(0, 0);
                let omega = nalgebra::Vector3::new(wm[(2, 1)], wm[(0, 2)], wm[(1, 0)]);
                spent += w[0] * v.x + w[1] * v.y + w[2] * v.z + w[3] * omega.x + w[4] * omega.y + w[5] * omega.z;
            }
            let scale: f64 = 1.0 + tau.iter().zip(&qd).map(|(g, v)| (g * v).abs()).sum::<f64>();
            let e = (power - spent).abs() / scale;
            assert!(e < 1e-8, "{file} {}: t = {t}: Γᵀq̇ = {power} vs spent {spent}", robot.name);
        }
    }
}
