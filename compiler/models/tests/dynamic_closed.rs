//! The closed-loop dynamic models (guide 4.3, (4.36)–(4.49)) against an independent numeric
//! route: the tree's torques, inertia matrix and bias of the numeric reference dynamics
//! (`robotc_reference`), projected with W, Wa, Wp and Psi evaluated from the kinematic
//! constraint equations (`ckel`) at closed configurations found by the loop-closure solver.
//! Γm is checked against the Lagrange multipliers λ = −Wp⁻ᵀ Γp (4.37): Γm = Γa + Waᵀ λ.

mod common;

use std::collections::HashMap;

use common::{Rng, close, closed_configurations, parameter_values, robot, robots_of, run, workspace};
use nalgebra::{DMatrix, DVector};
use robotc_ir::Robot;
use robotc_models::dynamic::closed_loop::{ClosedLoopError, ClosedLoopModel as C, closed_loop_model};
use robotc_models::dynamic::{Terms, tree_joints};
use robotc_models::{ModelOptions, loops};

/// The closed-loop robots whose W has a symbolic form: the SR400 (parallelogram), the
/// AKR-3000 (two coupled loops) and an R-U-S-R loop cut at its spherical joint (three cut
/// variables in q̇c, which Psi holds). (The universal and cylindrical cut fixtures have four
/// passive joints in one block: W only by a numeric solve.)
fn closed_robots() -> Vec<Robot> {
    let mut out = vec![robot("std/robots/sr400.symo"), robot("std/robots/akr3000.symo")];
    out.extend(robots_of(&workspace().join("compiler/models/tests/fixtures/rusr_spherical_cut.symo")));
    out
}

fn matrix(out: &HashMap<String, f64>, prefix: &str, rows: usize, cols: usize) -> DMatrix<f64> {
    let wide = rows > 9 || cols > 9;
    DMatrix::from_fn(rows, cols, |r, c| out[&loops::element_name(prefix, r, c, wide)])
}

#[test]
fn closed_loop_models_match_the_projected_reference() {
    let options = ModelOptions::default();
    let terms = Terms::default();
    let mut failures = Vec::new();
    let mut checked = 0;
    for robot in closed_robots() {
        let name = robot.name.clone();
        let layout = loops::kinematic_layout(&robot);
        let (n, p) = (layout.active.len(), layout.passive.len());
        let ckel = loops::kinematic_constraints_model(&robot, &["*"], &options);
        let build = |m| closed_loop_model(&robot, m, terms, &["*"], &options).expect("symbolic resolution");
        let (dynm, inm, ccg, ddm) =
            (build(C::InverseDynamics), build(C::InertiaMatrix), build(C::Ccg), build(C::DirectDynamics));
        let joints = tree_joints(&robot);
        let frame_of = |q: &str| robot.frames.iter().find(|f| f.joint.as_ref().is_some_and(|v| v.q == q)).unwrap();
        let mut rng = Rng(0xC105ED ^ name.len() as u64);
        for q in closed_configurations(&robot, 3, 17) {
            // parameters: random dynamics, the geometry the closure solver used
            let mut values = parameter_values(&robot, &mut rng);
            common::physical_parameters(&robot, &mut values, &mut rng);
            for (k, v) in values.iter_mut() {
                if robot.frames.iter().any(|f| f.params().iter().any(|e| e.uses(k))) {
                    *v = q.get(k).copied().unwrap_or_else(|| loops::generic_value(k));
                }
            }
            values.extend(q.iter().map(|(k, v)| (k.clone(), *v)));
            // the joints outside the loops: anywhere
            for f in robot.frames.iter().filter_map(|f| f.joint.as_ref()) {
                values.insert(f.qp.clone(), 0.0);
                if !q.contains_key(&f.q) {
                    values.insert(f.q.clone(), rng.range(-2.0, 2.0));
                }
            }
            let k = run(&ckel, &values);
            let (wa, wp) = (matrix(&k, "WA", p, n), matrix(&k, "WP", p, p));
            let w = -(wp.clone().lu().solve(&wa).unwrap());
            let qda = DVector::from_fn(n, |_, _| rng.range(-1.0, 1.0));
            let qdda = DVector::from_fn(n, |_, _| rng.range(-1.0, 1.0));
            let qdp = &w * &qda;
            // the cut joints' velocities (the second row of (2.36)), which Psi holds
            let c = layout.cut.len();
            let (wac, wpc, wc) = (matrix(&k, "WAC", c, n), matrix(&k, "WPC", c, p), matrix(&k, "WC", c, c));
            let qdc = -(wc.lu().solve(&(&wac * &qda + &wpc * &qdp)).unwrap());
            // Psi at the full velocity state, then ρ = −Wp⁻¹Psi
            let mut state = values.clone();
            for (names, v) in [(&layout.active, &qda), (&layout.passive, &qdp), (&layout.cut, &qdc)] {
                for (a, x) in names.iter().zip(v.iter()) {
                    state.insert(frame_of(a).joint.as_ref().unwrap().qp.clone(), *x);
                }
            }
            let psi = DVector::from_fn(p, |r, _| run(&ckel, &state)[&format!("PSI{}", r + 1)]);
            let rho = -(wp.clone().lu().solve(&psi).unwrap());
            let qddp = &w * &qdda + &rho;
            // the tree state in tree_joints order (cut elements: massless, at rest)
            let index = |a: &str| joints.iter().position(|&(j, _)| j == frame_of(a).j);
            let mut tq = vec![0.0; joints.len()];
            let (mut tqd, mut tqdd) = (tq.clone(), tq.clone());
            for (x, &(j, _)) in joints.iter().enumerate() {
                tq[x] = values[&robot.frame(j).unwrap().joint.as_ref().unwrap().q];
            }
            for (names, v, a) in [(&layout.active, &qda, &qdda), (&layout.passive, &qdp, &qddp)] {
                for (r, name) in names.iter().enumerate() {
                    if let Some(x) = index(name) {
                        tqd[x] = v[r];
                        tqdd[x] = a[r];
                    }
                }
            }
            let reference = robotc_reference::Model::from_robot(&robot, &|s| values.get(s).copied()).unwrap();
            let gam = reference.rnea(&tq, &tqd, &tqdd);
            let h = reference.rnea(&tq, &tqd, &vec![0.0; joints.len()]);
            let a = reference.inertia_matrix(&tq);
            // G over the tree joints
            let mut g = DMatrix::zeros(joints.len(), n);
            for (c, name) in layout.active.iter().enumerate() {
                if let Some(x) = index(name) {
                    g[(x, c)] = 1.0;
                }
            }
            let mut ap = DMatrix::zeros(joints.len(), 1);
            for (r, name) in layout.passive.iter().enumerate() {
                let x = index(name).unwrap();
                for c in 0..n {
                    g[(x, c)] = w[(r, c)];
                }
                for y in 0..joints.len() {
                    ap[(y, 0)] += a[(y, x)] * rho[r];
                }
            }
            let gam_v = DVector::from_vec(gam.clone());
            let gm = g.transpose() * &gam_v;
            let ac = g.transpose() * &a * &g;
            let hc = g.transpose() * (DVector::from_vec(h) + ap.column(0));
            // λ = −Wp⁻ᵀ Γp, Γm = Γa + Waᵀ λ (4.36)–(4.37)
            let gp = DVector::from_fn(p, |r, _| gam[index(&layout.passive[r]).unwrap()]);
            let lambda = -(wp.transpose().lu().solve(&gp).unwrap());
            let ga = DVector::from_fn(n, |c, _| index(&layout.active[c]).map_or(0.0, |x| gam[x]));
            let gm_lagrange = ga + wa.transpose() * lambda;
            // our models: positions of every joint, velocities and accelerations of the active
            // ones (the passive ones NaN: they must not be used)
            let mut inputs = values.clone();
            for f in robot.frames.iter().filter_map(|f| f.joint.as_ref()) {
                inputs.insert(f.qp.clone(), f64::NAN);
                inputs.insert(f.qdp.clone(), f64::NAN);
            }
            for (c, name) in layout.active.iter().enumerate() {
                let v = frame_of(name).joint.as_ref().unwrap();
                inputs.insert(v.qp.clone(), qda[c]);
                inputs.insert(v.qdp.clone(), qdda[c]);
            }
            for (c, name) in layout.active.iter().enumerate() {
                inputs.insert(format!("GAM{}", frame_of(name).j), gm[c]);
            }
            let (o_dyn, o_inm, o_ccg, o_ddm) =
                (run(&dynm, &inputs), run(&inm, &inputs), run(&ccg, &inputs), run(&ddm, &inputs));
            for (c, a_name) in layout.active.iter().enumerate() {
                let j = frame_of(a_name).j;
                let what = |s: &str| format!("{name} {s}{j}");
                close(&mut failures, &what("GAM"), o_dyn[&format!("GAM{j}")], gm[c]);
                close(&mut failures, &what("GAM (λ) "), o_dyn[&format!("GAM{j}")], gm_lagrange[c]);
                close(&mut failures, &what("H"), o_ccg[&format!("H{j}")], hc[c]);
                close(&mut failures, &what("QDP"), o_ddm[&format!("QDP{j}")], qdda[c]);
                for (d, b_name) in layout.active.iter().enumerate().take(c + 1) {
                    let i = frame_of(b_name).j;
                    let (hi, lo) = (i.max(j), i.min(j));
                    let label = if hi < 10 { format!("A{hi}{lo}") } else { format!("A{hi}_{lo}") };
                    close(&mut failures, &format!("{name} {label}"), o_inm[&label], ac[(c, d)]);
                }
            }
            checked += 1;
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert_eq!(checked, 9);
}

#[test]
fn closed_loop_models_need_a_loop_and_a_symbolic_w() {
    let options = ModelOptions::default();
    let rx90 = robot("std/robots/rx90.symo");
    let e = closed_loop_model(&rx90, C::InverseDynamics, Terms::default(), &["*"], &options).unwrap_err();
    assert_eq!(e, ClosedLoopError::NoLoop);
    let seven = robots_of(&workspace().join("compiler/robotc/tests/fixtures/spatial_7r.symo")).remove(0);
    let e = closed_loop_model(&seven, C::InverseDynamics, Terms::default(), &["*"], &options).unwrap_err();
    assert_eq!(e, ClosedLoopError::NoSymbolicResolution);
}
