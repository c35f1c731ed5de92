//! The direct dynamic model `ddm` (guide appendix 4, 5.7.5), evaluated numerically: against the
//! articulated-body algorithm of `robotc_reference` (which shares no code with the generator),
//! against its Newton–Euler (ddm(q, q̇, rnea(q̈)) = q̈, and the reactions against the `dyn`
//! model's), and against Pinocchio's ABA, on every robot of `std/robots` and `examples`, elastic
//! joints (Γj = −Kj qj) included.

mod common;

use std::collections::HashMap;

use common::{Rng, State, all_robots, close, json_vec, physical_parameters, random_state, run, without};
use robotc_ir::Robot;
use robotc_models::ModelOptions;
use robotc_models::dynamic::direct::direct_dynamic_model;
use robotc_models::dynamic::{Terms, newton_euler, tree_joints};

/// A random state whose links have physical inertial parameters (a link whose ten parameters
/// are free symbols; massless links, all zero in the IR, stay zero), positive rotor inertias,
/// stiffnesses in [0.5, 5] and torques GAMj in [-3, 3]. Returns the state and Γ (in
/// `tree_joints` order: −Kj qj for an elastic joint).
fn physical_state(robot: &Robot, rng: &mut Rng) -> (State, Vec<f64>) {
    let mut s = random_state(robot, rng);
    physical_parameters(robot, &mut s.values, rng);
    let declared = |n: &str| robot.params.iter().any(|p| p.name == n && p.value.is_some());
    let mut gam = Vec::new();
    for (k, (j, _)) in tree_joints(robot).into_iter().enumerate() {
        let frame = robot.frame(j).unwrap();
        match &frame.stiffness {
            Some(e) => {
                for n in e.symbols() {
                    if !declared(n) {
                        s.values.insert(n.to_string(), rng.range(0.5, 5.0));
                    }
                }
                let kj = e.eval(&|n| s.values.get(n).copied()).expect("stiffness value");
                gam.push(-kj * s.q[k]);
            }
            None => {
                let x = rng.range(-3.0, 3.0);
                s.values.insert(format!("GAM{j}"), x);
                gam.push(x);
            }
        }
    }
    (s, gam)
}

fn reference(robot: &Robot, values: &HashMap<String, f64>) -> robotc_reference::Model {
    robotc_reference::Model::from_robot(robot, &|s| values.get(s).copied()).expect("reference model")
}

/// The description without its elastic joints (every joint takes a GAMj).
fn rigid(robot: &Robot) -> Robot {
    let mut r = robot.clone();
    for f in &mut r.frames {
        f.stiffness = None;
    }
    r
}

/// ddm(q, q̇, Γ) against the reference's articulated-body algorithm, with and without the
/// optional terms, three states each robot; the reactions Ekj, Nkj against the `dyn` model at
/// the q̈ found.
#[test]
fn ddm_matches_the_reference_forward_dynamics() {
    let mut rng = Rng(0xADD_5EED);
    let options = ModelOptions::default();
    let (mut checked, mut elastic) = (0, 0);
    let mut failures: Vec<String> = Vec::new();
    for (file, robot) in all_robots() {
        let joints = tree_joints(&robot);
        let name = format!("{file} {}", robot.name);
        for terms in [Terms::default(), Terms::NONE] {
            let ddm = direct_dynamic_model(&robot, terms, &["*"], &options);
            let dyn_model = newton_euler::inverse_dynamic_model(&robot, terms, &["*"], &options);
            for _ in 0..3 {
                let (mut s, gam) = physical_state(&robot, &mut rng);
                let r = reference(&without(&robot, terms), &s.values);
                let qdd = r.forward_dynamics(&s.q, &s.qd, &gam);
                let out = run(&ddm, &s.values);
                for (k, &(j, _)) in joints.iter().enumerate() {
                    close(&mut failures, &format!("{name} QDP{j}"), out[&format!("QDP{j}")], qdd[k]);
                    let v = robot.frame(j).unwrap().joint.as_ref().unwrap();
                    s.values.insert(v.qdp.clone(), out[&format!("QDP{j}")]);
                }
                // the reactions: those of the inverse model at the accelerations found
                let ne = run(&dyn_model, &s.values);
                for (n, x) in &ne {
                    if n.starts_with('E') || n.starts_with('N') {
                        close(&mut failures, &format!("{name} {n}"), out[n], *x);
                    }
                }
                for (k, &(j, _)) in joints.iter().enumerate() {
                    if robot.frame(j).unwrap().stiffness.is_none() {
                        close(&mut failures, &format!("{name} GAM{j} (dyn)"), ne[&format!("GAM{j}")], gam[k]);
                    }
                }
                checked += 1;
                elastic += usize::from(robot.frames.iter().any(|f| f.stiffness.is_some()));
            }
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(checked >= 60, "{checked} cases");
    assert!(elastic >= 6, "{elastic} cases with elastic joints");
}

/// ddm(q, q̇, rnea(q, q̇, q̈)) = q̈ (elastic joints made rigid, so every Γj is an input).
#[test]
fn ddm_inverts_the_reference_newton_euler() {
    let mut rng = Rng(0x1A2B_3C4D);
    let options = ModelOptions::default();
    let mut failures: Vec<String> = Vec::new();
    let mut checked = 0;
    for (file, robot) in all_robots() {
        let robot = rigid(&robot);
        let joints = tree_joints(&robot);
        let ddm = direct_dynamic_model(&robot, Terms::default(), &["QDP*"], &options);
        assert_eq!(ddm.outputs.len(), joints.len(), "{file}");
        for _ in 0..3 {
            let (mut s, _) = physical_state(&robot, &mut rng);
            let tau = reference(&robot, &s.values).rnea(&s.q, &s.qd, &s.qdd);
            for (k, &(j, _)) in joints.iter().enumerate() {
                s.values.insert(format!("GAM{j}"), tau[k]);
            }
            let out = run(&ddm, &s.values);
            for (k, &(j, _)) in joints.iter().enumerate() {
                close(&mut failures, &format!("{file} {} QDP{j}", robot.name), out[&format!("QDP{j}")], s.qdd[k]);
            }
            checked += 1;
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(checked >= 30, "{checked} cases");
}

/// The elastic joints of HighSpeed2Axis (guide example 1.5) take no input torque: the model
/// uses GAMj of the rigid motorized joints 5 and 9 only, and Kj qj of the others.
#[test]
fn elastic_joints_have_no_input_torque() {
    let robot = common::robot("std/robots/highspeed2axis.symo");
    let ddm = direct_dynamic_model(&robot, Terms::default(), &["QDP*"], &ModelOptions::default());
    let g = &ddm.graph;
    let asked = std::cell::RefCell::new(Vec::new());
    ddm.run(&|sym| {
        asked.borrow_mut().push(g.symbol_info(sym).name.clone());
        Some(0.5)
    })
    .expect("evaluation");
    let used = asked.into_inner();
    for n in ["GAM5", "GAM9", "K1", "K13"] {
        assert!(used.iter().any(|u| u == n), "{n} not used: {used:?}");
    }
    for n in ["GAM1", "GAM13", "GAM12", "K5"] {
        assert!(!used.iter().any(|u| u == n), "{n} used");
    }
}

/// ddm against Pinocchio's ABA (`tau_input_for_aba` → `qdd_aba`), case by case, to 1e-9.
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
    let ddm = direct_dynamic_model(&robot, Terms::NONE, &["QDP*"], &ModelOptions::default());
    let joints = tree_joints(&robot);
    let mut failures = Vec::new();
    let mut compared = 0;
    for case in data["cases"].as_array().unwrap() {
        let (q, qd) = (json_vec(&case["q"]), json_vec(&case["qd"]));
        let (tau, qdd) = (json_vec(&case["tau_input_for_aba"]), json_vec(&case["qdd_aba"]));
        let mut state = values.clone();
        for (k, &(j, _)) in joints.iter().enumerate() {
            let v = robot.frame(j).unwrap().joint.as_ref().unwrap();
            state.insert(v.q.clone(), q[k]);
            state.insert(v.qp.clone(), qd[k]);
            state.insert(format!("GAM{j}"), tau[k]);
        }
        let out = run(&ddm, &state);
        for (k, &(j, _)) in joints.iter().enumerate() {
            close(&mut failures, &format!("{json} QDP{j}"), out[&format!("QDP{j}")], qdd[k]);
            compared += 1;
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    compared
}

#[test]
fn rx90_and_tree3_match_pinocchio_aba() {
    assert_eq!(pinocchio_check("std/robots/rx90.symo", "rx90_reference.json"), 5 * 6);
    assert_eq!(pinocchio_check("examples/tree3.symo", "tree3_reference.json"), 5 * 3);
}

/// The operation count of the RX-90 model (printed for the record; `--nocapture`).
#[test]
fn rx90_ddm_operation_count() {
    let robot = common::robot("std/robots/rx90.symo");
    for terms in [Terms::default(), Terms::NONE] {
        let ddm = direct_dynamic_model(&robot, terms, &["QDP*"], &ModelOptions::default());
        println!("RX-90 ddm {terms:?}: before {:?}, after {:?}", ddm.before, ddm.after);
        assert!(ddm.intermediates > 0);
    }
}
