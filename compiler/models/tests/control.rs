//! The generated controllers (guide 3.6.4) against the independent numeric dynamics of
//! `robotc_reference`: on every tree robot of `std/robots` and `examples`, computed torque is
//! rnea(q, q̇, w), the predictive law rnea(qd, q̇d, w), gravity compensation rnea(q, 0, 0) and
//! feed-forward rnea(qd, q̇d, q̈d); on closed-loop robots, the laws are the closed-loop torques
//! Γm at the substituted state. Then a closed-loop simulation: the RX-90 under computed torque,
//! integrated by RK4 with the reference's forward dynamics, tracks a trajectory with the error
//! of ë + Kd ė + Kp e = 0.

mod common;

use std::collections::HashMap;

use common::{Rng, all_robots, close, random_state, run, without};
use robotc_ir::Robot;
use robotc_models::ModelOptions;
use robotc_models::control::{self, Law, control_model, desired_acceleration, desired_position, desired_velocity};
use robotc_models::dynamic::closed_loop::{ClosedLoopError, ClosedLoopModel, closed_loop_model};
use robotc_models::dynamic::{Terms, tree_joints};

fn reference(robot: &Robot, values: &HashMap<String, f64>) -> robotc_reference::Model {
    robotc_reference::Model::from_robot(robot, &|s| values.get(s).copied()).expect("reference model")
}

/// A random desired state and gains for the joints of `frames`, entered in `values`; returns
/// (qd, q̇d, q̈d, w) in the order of `frames`, w from the current state `q`, `qp`.
#[allow(clippy::type_complexity)]
fn random_reference(
    frames: &[usize],
    q: &[f64],
    qp: &[f64],
    values: &mut HashMap<String, f64>,
    rng: &mut Rng,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut qd, mut qpd, mut qdpd, mut w) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (k, &j) in frames.iter().enumerate() {
        let (a, b, c) = (rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
        let (kp, kd) = (rng.range(1.0, 100.0), rng.range(1.0, 20.0));
        values.insert(desired_position(j), a);
        values.insert(desired_velocity(j), b);
        values.insert(desired_acceleration(j), c);
        values.insert(control::kp(j), kp);
        values.insert(control::kd(j), kd);
        qd.push(a);
        qpd.push(b);
        qdpd.push(c);
        w.push(c + kd * (b - qp[k]) + kp * (a - q[k]));
    }
    (qd, qpd, qdpd, w)
}

const LAWS: [Law; 4] = [Law::ComputedTorque, Law::Predictive, Law::Gravity, Law::FeedForward];

#[test]
fn controllers_of_tree_robots_match_the_reference_newton_euler() {
    let mut rng = Rng(0x00C0_4701);
    let options = ModelOptions::default();
    let mut failures = Vec::new();
    let mut checked = 0;
    for (file, robot) in all_robots() {
        if !robot.loops.is_empty() {
            continue;
        }
        let joints = tree_joints(&robot);
        let frames: Vec<usize> = joints.iter().map(|&(j, _)| j).collect();
        let n = frames.len();
        for terms in [Terms::default(), Terms::NONE] {
            let models: Vec<_> =
                LAWS.iter().map(|&law| control_model(&robot, law, terms, &["GAM*"], &options).unwrap()).collect();
            for _ in 0..2 {
                let mut s = random_state(&robot, &mut rng);
                let (qd, qpd, qdpd, w) = random_reference(&frames, &s.q, &s.qd, &mut s.values, &mut rng);
                // the QDP symbols must not matter: make them garbage
                for &(j, _) in &joints {
                    let v = robot.frame(j).unwrap().joint.as_ref().unwrap();
                    s.values.insert(v.qdp.clone(), f64::NAN);
                }
                let r = reference(&without(&robot, terms), &s.values);
                let expected = [
                    r.rnea(&s.q, &s.qd, &w),
                    r.rnea(&qd, &qpd, &w),
                    r.rnea(&s.q, &vec![0.0; n], &vec![0.0; n]),
                    r.rnea(&qd, &qpd, &qdpd),
                ];
                for ((law, model), tau) in LAWS.iter().zip(&models).zip(&expected) {
                    let out = run(model, &s.values);
                    for (k, &j) in frames.iter().enumerate() {
                        let what = format!("{file} {} {law:?} {terms:?} GAM{j}", robot.name);
                        close(&mut failures, &what, out[&format!("GAM{j}")], tau[k]);
                    }
                }
                checked += 1;
            }
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(checked >= 30, "{checked} cases");
}

/// On closed-loop robots the laws are `dyn-closed` (Γm = Γa + Wᵀ Γp, checked against the
/// projected reference in tests/dynamic_closed.rs) at the substituted state.
#[test]
fn controllers_of_closed_loop_robots_are_the_closed_loop_torques_at_the_law_state() {
    let mut rng = Rng(0xC105_EDC7);
    let options = ModelOptions::default();
    let terms = Terms::default();
    let mut failures = Vec::new();
    let mut robots = 0;
    for (file, robot) in all_robots() {
        if robot.loops.is_empty() {
            continue;
        }
        let dyn_closed = match closed_loop_model(&robot, ClosedLoopModel::InverseDynamics, terms, &["GAM*"], &options) {
            Ok(m) => m,
            Err(ClosedLoopError::NoSymbolicResolution) => {
                let e = control_model(&robot, Law::ComputedTorque, terms, &["GAM*"], &options).unwrap_err();
                assert!(e.to_string().contains("symbolic form"), "{e}");
                continue;
            }
            Err(e) => panic!("{file}: {e}"),
        };
        robots += 1;
        let models: Vec<_> =
            LAWS.iter().map(|&law| control_model(&robot, law, terms, &["GAM*"], &options).unwrap()).collect();
        let active: Vec<usize> = robot
            .frames
            .iter()
            .filter(|f| {
                f.role == robotc_ir::FrameRole::Tree && f.mu && f.sigma != robotc_ir::Sigma::Fixed && f.joint.is_some()
            })
            .map(|f| f.j)
            .collect();
        let var = |j: usize| robot.frame(j).unwrap().joint.clone().unwrap();
        for _ in 0..2 {
            let mut s = random_state(&robot, &mut rng);
            for f in &robot.frames {
                if let Some(v) = &f.joint {
                    s.values.entry(v.q.clone()).or_insert_with(|| rng.range(-2.0, 2.0));
                }
            }
            let q: Vec<f64> = active.iter().map(|&j| s.values[&var(j).q]).collect();
            let qp: Vec<f64> = active.iter().map(|&j| s.values[&var(j).qp]).collect();
            let (_, qpd, qdpd, w) = random_reference(&active, &q, &qp, &mut s.values, &mut rng);
            // desired positions of every joint (passive and cut ones too)
            for f in &robot.frames {
                if f.joint.is_some() && !active.contains(&f.j) {
                    s.values.insert(desired_position(f.j), rng.range(-2.0, 2.0));
                }
            }
            let at = |positions_desired: bool, vel: &[f64], acc: &[f64]| {
                let mut v = s.values.clone();
                if positions_desired {
                    for f in &robot.frames {
                        if let Some(x) = &f.joint {
                            v.insert(x.q.clone(), s.values[&desired_position(f.j)]);
                        }
                    }
                }
                for (k, &j) in active.iter().enumerate() {
                    v.insert(var(j).qp, vel[k]);
                    v.insert(var(j).qdp, acc[k]);
                }
                run(&dyn_closed, &v)
            };
            let zero = vec![0.0; active.len()];
            let expected = [at(false, &qp, &w), at(true, &qpd, &w), at(false, &zero, &zero), at(true, &qpd, &qdpd)];
            for ((law, model), gam) in LAWS.iter().zip(&models).zip(&expected) {
                let mut values = s.values.clone();
                for &j in &active {
                    values.insert(var(j).qdp, f64::NAN);
                }
                let out = run(model, &values);
                assert_eq!(out.len(), active.len(), "{file} {law:?}: the active joints");
                for &j in &active {
                    let name = format!("GAM{j}");
                    close(&mut failures, &format!("{file} {} {law:?} {name}", robot.name), out[&name], gam[&name]);
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(robots >= 2, "{robots} closed-loop robots");
}

/// The bound of ë + 2ω ė + ω² e = 0 (critically damped, Kp = ω², Kd = 2ω):
/// e(t) = (e0 + (ė0 + ω e0) t) e^{−ωt}, so |e(t)| ≤ (|e0| + (|ė0| + ω|e0|) t) e^{−ωt}.
fn critical_bound(omega: f64, e0: f64, ev0: f64, t: f64) -> f64 {
    (e0.abs() + (ev0.abs() + omega * e0.abs()) * t) * (-omega * t).exp()
}

#[test]
fn computed_torque_tracks_the_rx90_as_the_gains_predict() {
    let robot = common::robot("std/robots/rx90.symo");
    let mut rng = Rng(0x7AC4_1234);
    let mut values = common::parameter_values(&robot, &mut rng);
    common::physical_parameters(&robot, &mut values, &mut rng);
    values.insert("G3".into(), -9.81);
    let frames: Vec<usize> = tree_joints(&robot).iter().map(|&(j, _)| j).collect();
    let n = frames.len();
    let omega: Vec<f64> = (0..n).map(|k| 6.0 + k as f64).collect();
    for (k, &j) in frames.iter().enumerate() {
        values.insert(control::kp(j), omega[k] * omega[k]);
        values.insert(control::kd(j), 2.0 * omega[k]);
    }
    let law =
        control_model(&robot, Law::ComputedTorque, Terms::default(), &["GAM*"], &ModelOptions::default()).unwrap();
    // the law as a tape over (q, q̇, qd, q̇d, q̈d), the parameters constant
    let var = |j: usize| robot.frame(j).unwrap().joint.clone().unwrap();
    let mut inputs: Vec<String> = Vec::new();
    for names in [
        frames.iter().map(|&j| var(j).q).collect::<Vec<_>>(),
        frames.iter().map(|&j| var(j).qp).collect(),
        frames.iter().map(|&j| desired_position(j)).collect(),
        frames.iter().map(|&j| desired_velocity(j)).collect(),
        frames.iter().map(|&j| desired_acceleration(j)).collect(),
    ] {
        inputs.extend(names);
    }
    let g = &law.graph;
    let roots: Vec<_> = law.outputs.iter().map(|&(_, e)| e).collect();
    let tape = robotc_symbolic::Tape::new(g, &roots, &|s| {
        let name = &g.symbol_info(s).name;
        inputs.iter().position(|x| x == name).ok_or_else(|| values[name])
    });
    let plant = reference(&robot, &values);
    // the desired trajectory: qd = a sin(ν t) + b
    let (a, nu, b): (Vec<f64>, Vec<f64>, Vec<f64>) = (
        (0..n).map(|_| rng.range(0.2, 0.6)).collect(),
        (0..n).map(|_| rng.range(0.5, 2.0)).collect(),
        (0..n).map(|_| rng.range(-1.0, 1.0)).collect(),
    );
    let desired = |t: f64| {
        let qd: Vec<f64> = (0..n).map(|k| a[k] * (nu[k] * t).sin() + b[k]).collect();
        let qpd: Vec<f64> = (0..n).map(|k| a[k] * nu[k] * (nu[k] * t).cos()).collect();
        let qdpd: Vec<f64> = (0..n).map(|k| -a[k] * nu[k] * nu[k] * (nu[k] * t).sin()).collect();
        (qd, qpd, qdpd)
    };
    let (mut buf, mut tau) = (Vec::new(), Vec::new());
    let mut f = |t: f64, x: &[f64]| -> Vec<f64> {
        let (q, qp) = x.split_at(n);
        let (qd, qpd, qdpd) = desired(t);
        let input: Vec<f64> = [q, qp, &qd, &qpd, &qdpd].concat();
        tape.eval(&input, &mut buf, &mut tau);
        let qdd = plant.forward_dynamics(q, qp, &tau);
        [qp.to_vec(), qdd].concat()
    };
    // an initial error in position and velocity
    let (qd0, qpd0, _) = desired(0.0);
    let e0: Vec<f64> = (0..n).map(|_| rng.range(-0.3, 0.3)).collect();
    let ev0: Vec<f64> = (0..n).map(|_| rng.range(-0.5, 0.5)).collect();
    let mut x: Vec<f64> = (0..n).map(|k| qd0[k] - e0[k]).chain((0..n).map(|k| qpd0[k] - ev0[k])).collect();
    let (dt, steps) = (1e-3, 1500);
    let mut worst: f64 = 0.0;
    for step in 0..steps {
        let t = step as f64 * dt;
        let axpy = |x: &[f64], k: &[f64], h: f64| -> Vec<f64> { x.iter().zip(k).map(|(a, b)| a + h * b).collect() };
        let k1 = f(t, &x);
        let k2 = f(t + dt / 2.0, &axpy(&x, &k1, dt / 2.0));
        let k3 = f(t + dt / 2.0, &axpy(&x, &k2, dt / 2.0));
        let k4 = f(t + dt, &axpy(&x, &k3, dt));
        for i in 0..2 * n {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let t = t + dt;
        let (qd, _, _) = desired(t);
        for k in 0..n {
            let e = qd[k] - x[k];
            let bound = critical_bound(omega[k], e0[k], ev0[k], t);
            assert!(e.abs() <= bound + 1e-6, "joint {k} at t = {t}: |e| = {} above the bound {bound}", e.abs());
            // and the error is the solution of (3.124) itself
            let exact = (e0[k] + (ev0[k] + omega[k] * e0[k]) * t) * (-omega[k] * t).exp();
            worst = worst.max((e - exact).abs());
        }
    }
    assert!(worst < 1e-6, "the error departs from ë + Kd ė + Kp e = 0 by {worst}");
    let (qd, _, _) = desired(steps as f64 * dt);
    let final_error = (0..n).map(|k| (qd[k] - x[k]).abs()).fold(0.0, f64::max);
    assert!(final_error < 1e-3 * e0.iter().fold(0.0f64, |m, e| m.max(e.abs())), "final error {final_error}");
}

// ---- the operational-space law (3.126)–(3.143) ----

use nalgebra::{Matrix3, Rotation3, Vector3};
use robotc_models::control::operational::{DESIRED, operational_model};

/// The values of the operational-space inputs: the desired situation (position, rotation
/// matrix columns), velocity, acceleration, gains.
fn operational_values(
    values: &mut HashMap<String, f64>,
    pd: Vector3<f64>,
    rd: &Matrix3<f64>,
    xpd: [f64; 6],
    xppd: [f64; 6],
    kp: [f64; 6],
    kd: [f64; 6],
) {
    let mut v: Vec<f64> = pd.iter().copied().collect();
    for c in 0..3 {
        v.extend(rd.column(c).iter());
    }
    v.extend(xpd);
    v.extend(xppd);
    for (name, x) in DESIRED.iter().zip(v) {
        values.insert(name.to_string(), x);
    }
    for k in 0..6 {
        values.insert(format!("KPX{}", k + 1), kp[k]);
        values.insert(format!("KDX{}", k + 1), kd[k]);
    }
}

/// ex (3.132), (3.133) of the situation `t` (0Tn) for the desired (pd, rd).
fn situation_error(t: &nalgebra::Matrix4<f64>, pd: &Vector3<f64>, rd: &Matrix3<f64>) -> [f64; 6] {
    let p = Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]);
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    let dp = pd - p;
    let dr =
        (r.column(0).cross(&rd.column(0)) + r.column(1).cross(&rd.column(1)) + r.column(2).cross(&rd.column(2))) * 0.5;
    [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z]
}

/// The operational velocity Ẋ = [0Vr; 0ωr] and acceleration Ẍ = [0V̇r; 0ω̇r] of frame `r` at
/// (q, q̇, q̈) (in `tree_joints` order), and its Jacobian 0Jr, by the plain recursion over the
/// reference's 0Tj (axes zj and origins pj in frame 0), independent of the models' recursions:
/// ωj = ωi + σ̄j q̇j zj, ω̇j = ω̇i + σ̄j (q̈j zj + ωi × q̇j zj), vj = vi + ωi × dj + σj q̇j zj,
/// aj = ai + ω̇i × dj + ωi × (ωi × dj) + σj (q̈j zj + 2 ωi × q̇j zj), dj = pj − pi.
fn operational_motion(
    robot: &Robot,
    plant: &robotc_reference::Model,
    r: usize,
    (q, qd, qdd): (&[f64], &[f64], &[f64]),
) -> ([f64; 6], [f64; 6], nalgebra::DMatrix<f64>) {
    let joints: Vec<usize> = tree_joints(robot).iter().map(|&(j, _)| j).collect();
    let at = |j: usize| {
        if j == 0 {
            return (Vector3::zeros(), Vector3::z());
        }
        let t = plant.transform(q, j);
        (Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]), Vector3::new(t[(0, 2)], t[(1, 2)], t[(2, 2)]))
    };
    let (mut w, mut wp, mut v, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    let mut p_prev = Vector3::zeros();
    let mut axes = Vec::new();
    for &j in robot.path_to_base(r).iter().rev().skip(1) {
        let (p, z) = at(j);
        let d = p - p_prev;
        let (wi, wpi) = (w, wp);
        a += wpi.cross(&d) + wi.cross(&wi.cross(&d));
        v += wi.cross(&d);
        if let Some(k) = joints.iter().position(|&x| x == j) {
            let frame = robot.frame(j).unwrap();
            match frame.sigma {
                robotc_ir::Sigma::Revolute => {
                    w += z * qd[k];
                    wp += z * qdd[k] + wi.cross(&(z * qd[k]));
                }
                robotc_ir::Sigma::Prismatic => {
                    v += z * qd[k];
                    a += z * qdd[k] + 2.0 * wi.cross(&(z * qd[k]));
                }
                robotc_ir::Sigma::Fixed => {}
            }
            axes.push((k, frame.sigma, p, z));
        }
        p_prev = p;
    }
    let mut jac = nalgebra::DMatrix::zeros(6, joints.len());
    for (k, sigma, p, z) in axes {
        let (lin, ang) =
            if sigma == robotc_ir::Sigma::Prismatic { (z, Vector3::zeros()) } else { (z.cross(&(p_prev - p)), z) };
        for row in 0..3 {
            jac[(row, k)] = lin[row];
            jac[(row + 3, k)] = ang[row];
        }
    }
    let six = |x: Vector3<f64>, y: Vector3<f64>| [x.x, x.y, x.z, y.x, y.y, y.z];
    (six(v, w), six(a, wp), jac)
}

/// A law to check: the robot, its file, the frames (i, j) asked for (`None`: the default), and
/// whether the law must take the numeric route (a solve in the middle of the listing).
struct OperationalCase {
    what: String,
    robot: Robot,
    frames: Option<(usize, usize)>,
    numeric: Option<bool>,
}

/// Every six-joint serial robot of `std/robots` and `examples` with the default frames (the RX-90
/// on its symbolic 3J6,4), the RX-90 on 0J6,0 (no symbolic inverse: the numeric route), and the
/// UR5-type fixture (no spherical wrist: no iJ6,j has a symbolic inverse).
fn operational_cases() -> Vec<OperationalCase> {
    let options = ModelOptions::default();
    let mut cases: Vec<OperationalCase> = all_robots()
        .into_iter()
        .filter(|(_, r)| operational_model(r, None, None, None, Terms::default(), &["GAM*"], &options).is_ok())
        .map(|(file, robot)| {
            let numeric = (robot.name == "RX90").then_some(false);
            OperationalCase { what: format!("{file} {}", robot.name), robot, frames: None, numeric }
        })
        .collect();
    let rx90 = common::robot("std/robots/rx90.symo");
    cases.push(OperationalCase { what: "RX90 0J6,0".into(), robot: rx90, frames: Some((0, 0)), numeric: Some(true) });
    let ur5 = common::robot("compiler/models/tests/fixtures/control/ur5.symo");
    cases.push(OperationalCase { what: "UR5".into(), robot: ur5, frames: None, numeric: Some(true) });
    cases
}

/// Under the law, the robot (the reference's forward dynamics) has the operational
/// acceleration Ẍ = J q̈ + J̇q̇ = W = Ẍd + Kd (Ẋd − Ẋ) + Kp ex (3.128)–(3.130), Ẋ and Ẍ by the
/// plain recursion of [`operational_motion`], to 1e-8, at random states away from singularities
/// (the smallest singular value of 0J6 at least 0.02): by the symbolic inverse, and by the
/// numeric solve in the middle of the listing where iJr,j has none.
#[test]
fn the_operational_space_law_gives_the_commanded_operational_acceleration() {
    let options = ModelOptions::default();
    let mut rng = Rng(0x0BE2_A7E5);
    let mut failures = Vec::new();
    let mut checked = Vec::new();
    for case in operational_cases() {
        let robot = &case.robot;
        let (i, j) = case.frames.map_or((None, None), |(i, j)| (Some(i as _), Some(j as _)));
        let law = operational_model(robot, None, i, j, Terms::default(), &["GAM*"], &options).unwrap();
        let numeric = law.solve.as_ref().is_some_and(|s| s.then.is_some());
        if let Some(expected) = case.numeric {
            assert_eq!(numeric, expected, "{}: the numeric route", case.what);
        }
        let r = robot.n_links();
        let frames: Vec<usize> = tree_joints(robot).iter().map(|&(j, _)| j).collect();
        let mut states = 0;
        while states < 3 {
            let mut s = random_state(robot, &mut rng);
            common::physical_parameters(robot, &mut s.values, &mut rng);
            let plant = reference(robot, &s.values);
            let (xp, _, jac) = operational_motion(robot, &plant, r, (&s.q, &s.qd, &s.qdd));
            if jac.svd(false, false).singular_values.min() < 0.02 {
                continue;
            }
            states += 1;
            let t = plant.transform(&s.q, r);
            let pd = Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let rd = *Rotation3::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-1.5, 1.5), rng.range(-3.0, 3.0))
                .matrix();
            let six = |rng: &mut Rng, a: f64, b: f64| -> [f64; 6] { std::array::from_fn(|_| rng.range(a, b)) };
            let (xpd, xppd, kp, kd) = (
                six(&mut rng, -1.0, 1.0),
                six(&mut rng, -1.0, 1.0),
                six(&mut rng, 1.0, 50.0),
                six(&mut rng, 1.0, 10.0),
            );
            operational_values(&mut s.values, pd, &rd, xpd, xppd, kp, kd);
            // the accelerations must not matter: make them garbage
            for &j in &frames {
                let v = robot.frame(j).unwrap().joint.as_ref().unwrap();
                s.values.insert(v.qdp.clone(), f64::NAN);
            }
            let out = run(&law, &s.values);
            let tau: Vec<f64> = frames.iter().map(|j| out[&format!("GAM{j}")]).collect();
            let qdd = plant.forward_dynamics(&s.q, &s.qd, &tau);
            let (_, xpp, _) = operational_motion(robot, &plant, r, (&s.q, &s.qd, &qdd));
            let ex = situation_error(&t, &pd, &rd);
            for k in 0..6 {
                let w = xppd[k] + kd[k] * (xpd[k] - xp[k]) + kp[k] * ex[k];
                let tol = 1e-8 * (1.0 + w.abs());
                if (xpp[k] - w).abs() > tol || xpp[k].is_nan() {
                    failures.push(format!("{}: Ẍ{} = {} vs W = {w}", case.what, k + 1, xpp[k]));
                }
            }
        }
        checked.push((case.what.clone(), numeric));
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(checked.len() >= 5 && checked.iter().filter(|c| c.1).count() >= 2, "{checked:?}");
    let sr400 = common::robot("std/robots/sr400.symo");
    let e = operational_model(&sr400, None, None, None, Terms::default(), &["GAM*"], &options).unwrap_err();
    assert!(e.to_string().contains("closed loops"), "{e}");
}

/// On the RX-90 the numeric route (0J6,0, a generated LU solve) and the symbolic one (3J6,4, the
/// default, no solve) are one law: equal torques at random states.
#[test]
fn the_numeric_and_symbolic_routes_give_the_same_torques_on_the_rx90() {
    let options = ModelOptions::default();
    let robot = common::robot("std/robots/rx90.symo");
    let symbolic = operational_model(&robot, None, None, None, Terms::default(), &["GAM*"], &options).unwrap();
    let numeric = operational_model(&robot, None, Some(0), Some(0), Terms::default(), &["GAM*"], &options).unwrap();
    assert!(symbolic.solve.is_none(), "the RX-90's default law is symbolic");
    let solve = numeric.solve.as_ref().expect("0J6,0 has no symbolic inverse");
    assert_eq!(solve.outputs(), symbolic.output_names());
    assert_eq!(numeric.output_names(), symbolic.output_names());
    let mut rng = Rng(0x5EED_0060);
    let mut failures = Vec::new();
    for _ in 0..5 {
        let mut s = random_state(&robot, &mut rng);
        common::physical_parameters(&robot, &mut s.values, &mut rng);
        let rd =
            *Rotation3::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-1.5, 1.5), rng.range(-3.0, 3.0)).matrix();
        let six = |rng: &mut Rng| -> [f64; 6] { std::array::from_fn(|_| rng.range(-1.0, 1.0)) };
        let pd = Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let (a, b, c, d) = (six(&mut rng), six(&mut rng), six(&mut rng), six(&mut rng));
        operational_values(&mut s.values, pd, &rd, a, b, c.map(|x| 30.0 + 20.0 * x), d.map(|x| 6.0 + 4.0 * x));
        let (ours, theirs) = (run(&numeric, &s.values), run(&symbolic, &s.values));
        for (name, v) in &theirs {
            close(&mut failures, &format!("RX90 {name}"), ours[name], *v);
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
}

/// The names the numeric route adds (the solve's inputs and results) are refused when the robot
/// declares them, as the law's inputs are.
#[test]
fn the_numeric_route_refuses_a_robot_that_declares_its_names() {
    let text =
        std::fs::read_to_string(common::workspace().join("compiler/models/tests/fixtures/control/ur5.symo")).unwrap();
    for name in ["JJ11", "YJ6", "QDPC3"] {
        let clash = text.replacen("gravity [0, 0, G3]", &format!("gravity [0, 0, G3]\n    param {name} = 1"), 1);
        let robot = common::robots_of_text("ur5.symo", clash).remove(0);
        let e = operational_model(&robot, None, None, None, Terms::default(), &["GAM*"], &ModelOptions::default());
        assert_eq!(e.unwrap_err(), control::ControlError::NameClash(name.to_string()));
    }
}

/// The RX-90 under the operational-space law tracks a Cartesian trajectory: the position error
/// obeys ë + Kd ė + Kp e = 0 exactly (below the critically damped bound at every step), the
/// orientation error (3.133) decays.
#[test]
fn operational_space_control_tracks_a_cartesian_target_on_the_rx90() {
    let robot = common::robot("std/robots/rx90.symo");
    let mut rng = Rng(0x5EA7_C0DE);
    let mut values = common::parameter_values(&robot, &mut rng);
    common::physical_parameters(&robot, &mut values, &mut rng);
    values.insert("G3".into(), -9.81);
    let omega = 8.0;
    for k in 1..=6 {
        values.insert(format!("KPX{k}"), omega * omega);
        values.insert(format!("KDX{k}"), 2.0 * omega);
    }
    let law =
        operational_model(&robot, None, None, None, Terms::default(), &["GAM*"], &ModelOptions::default()).unwrap();
    let frames: Vec<usize> = tree_joints(&robot).iter().map(|&(j, _)| j).collect();
    let var = |j: usize| robot.frame(j).unwrap().joint.clone().unwrap();
    let mut inputs: Vec<String> = frames.iter().map(|&j| var(j).q).collect();
    inputs.extend(frames.iter().map(|&j| var(j).qp));
    inputs.extend(DESIRED.iter().map(|s| s.to_string()));
    let g = &law.graph;
    let roots: Vec<_> = law.outputs.iter().map(|&(_, e)| e).collect();
    let tape = robotc_symbolic::Tape::new(g, &roots, &|s| {
        let name = &g.symbol_info(s).name;
        inputs.iter().position(|x| x == name).ok_or_else(|| values[name])
    });
    let plant = reference(&robot, &values);
    // the target: around the situation of q0, a position offset e0 and a turn about x
    let q0 = [0.3, -0.5, 0.8, 0.4, 1.0, 0.2];
    let t0 = plant.transform(&q0, 6);
    let p0 = Vector3::new(t0[(0, 3)], t0[(1, 3)], t0[(2, 3)]);
    let r0: Matrix3<f64> = t0.fixed_view::<3, 3>(0, 0).into();
    let e0 = Vector3::new(0.03, -0.02, 0.025);
    let (amp, nu, beta) = (Vector3::new(0.05, 0.04, 0.03), 1.5, 0.15);
    let target = |t: f64| {
        let pd = p0 + e0 + amp * (nu * t).sin();
        let vd = amp * (nu * t).cos() * nu;
        let ad = -amp * (nu * t).sin() * nu * nu;
        // Rd = R0 Rx(0.1) Rz(θ(t)), θ = β sin(ν t): ω = Rd0 z θ̇ with Rd0 = R0 Rx(0.1)
        let rd0 = r0 * Rotation3::from_axis_angle(&Vector3::x_axis(), 0.1).matrix();
        let theta = beta * (nu * t).sin();
        let rd = rd0 * Rotation3::from_axis_angle(&Vector3::z_axis(), theta).matrix();
        let axis = rd0.column(2).into_owned();
        let w = axis * (beta * nu * (nu * t).cos());
        let wp = axis * (-beta * nu * nu * (nu * t).sin());
        let mut x: Vec<f64> = pd.iter().copied().collect();
        for c in 0..3 {
            x.extend(rd.column(c).iter());
        }
        x.extend(vd.iter().chain(w.iter()).chain(ad.iter()).chain(wp.iter()));
        (pd, rd, vd, x)
    };
    let (mut buf, mut tau) = (Vec::new(), Vec::new());
    let mut f = |t: f64, x: &[f64]| -> Vec<f64> {
        let (q, qp) = x.split_at(6);
        let (_, _, _, desired) = target(t);
        let input: Vec<f64> = [q, qp, &desired].concat();
        tape.eval(&input, &mut buf, &mut tau);
        [qp.to_vec(), plant.forward_dynamics(q, qp, &tau)].concat()
    };
    let mut x: Vec<f64> = q0.iter().copied().chain([0.0; 6]).collect();
    let (pd0, rd0, vd0, _) = target(0.0);
    let ex0 = situation_error(&t0, &pd0, &rd0);
    let ev0 = vd0; // the robot starts at rest
    let (dt, steps) = (1e-3, 1500);
    for step in 0..steps {
        let t = step as f64 * dt;
        let axpy = |x: &[f64], k: &[f64], h: f64| -> Vec<f64> { x.iter().zip(k).map(|(a, b)| a + h * b).collect() };
        let k1 = f(t, &x);
        let k2 = f(t + dt / 2.0, &axpy(&x, &k1, dt / 2.0));
        let k3 = f(t + dt / 2.0, &axpy(&x, &k2, dt / 2.0));
        let k4 = f(t + dt, &axpy(&x, &k3, dt));
        for i in 0..12 {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let t = t + dt;
        let (pd, rd, _, _) = target(t);
        let ex = situation_error(&plant.transform(&x[..6], 6), &pd, &rd);
        for k in 0..3 {
            let bound = critical_bound(omega, ex0[k], ev0[k], t);
            assert!(ex[k].abs() <= bound + 1e-6, "axis {k} at t = {t}: |e| = {} above the bound {bound}", ex[k].abs());
        }
    }
    let (pd, rd, _, _) = target(steps as f64 * dt);
    let ex = situation_error(&plant.transform(&x[..6], 6), &pd, &rd);
    let (position, orientation) =
        (ex[..3].iter().fold(0.0f64, |m, e| m.max(e.abs())), ex[3..].iter().fold(0.0f64, |m, e| m.max(e.abs())));
    let orientation0 = ex0[3..].iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(position < 1e-4, "final position error {position}");
    assert!(orientation < 1e-2 * orientation0, "final orientation error {orientation} (initially {orientation0})");
}
