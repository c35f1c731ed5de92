//! The energy and power identification models (guide 3.6.3.2, 5.8.2: `eim`, (3.113): `pim`)
//! against the independent reference: on every robot whose base is at rest, at random states
//! with random physical parameters, Σ HKi Ki = E + U (kinetic energy with the rotors, potential
//! energy) and Σ DHKi Ki = Γᵀq̇ (Newton–Euler without friction and wrench). With the base
//! parameters (`XXR6`, …) the same sums hold with the regrouped values.

mod common;

use std::collections::HashMap;

use common::{Rng, random_state, run};
use robotc_ir::Robot;
use robotc_models::ModelOptions;
use robotc_models::dynamic::Terms;
use robotc_models::identification::base_symbolic::base_parameters;
use robotc_models::identification::energy::{base_at_rest, energy_identification_model, power_identification_model};
use robotc_models::identification::parameters::{Extra, Parameter, standard_parameters};

/// The value of a standard parameter at `values` (its expression in the description).
fn value_of(robot: &Robot, p: Parameter, values: &HashMap<String, f64>) -> f64 {
    p.expr(robot).eval(&|s| values.get(s).copied()).unwrap_or_else(|| panic!("{}: no value", p.name()))
}

#[test]
fn energy_and_power_models_match_the_reference() {
    let mut rng = Rng(0xE1E1_7A5C_0FFE_E123);
    let options = ModelOptions::default();
    let mut failures = Vec::new();
    let mut checked = 0;
    for (file, robot) in common::all_robots() {
        if !base_at_rest(&robot) || !robot.loops.is_empty() {
            continue;
        }
        let robot = common::without(&robot, Terms { friction: false, rotor_inertia: true, wrench: false });
        let standard: Vec<(Parameter, String)> =
            standard_parameters(&robot, Extra { rotor_inertia: true, friction: false })
                .into_iter()
                .map(|p| (p, p.name()))
                .collect();
        let base = base_parameters(&robot);
        let based: Vec<(Parameter, String)> = base.base.iter().map(|b| (b.param, b.name.clone())).collect();
        for (columns, label) in [(&standard, "standard"), (&based, "base")] {
            let eim = energy_identification_model(&robot, columns, &["*"], &options).expect("eim");
            let pim = power_identification_model(&robot, columns, &["*"], &options).expect("pim");
            for _ in 0..2 {
                let mut s = random_state(&robot, &mut rng);
                common::physical_parameters(&robot, &mut s.values, &mut rng);
                let reference =
                    robotc_reference::Model::from_robot(&robot, &|x| s.values.get(x).copied()).expect("reference");
                let h = run(&eim, &s.values);
                let dh = run(&pim, &s.values);
                // K of each column: the standard value, or the base parameter's regrouped value
                let k = |p: Parameter, name: &str| -> f64 {
                    match base.base.iter().find(|b| b.name == name && label == "base") {
                        Some(b) => {
                            let g = &base.graph;
                            robotc_symbolic::evaluate(g, &[b.value], &|x| {
                                s.values.get(&g.symbol_info(x).name).copied().or(g.symbol_info(x).value)
                            })
                            .expect("regrouped value")[0]
                        }
                        None => value_of(&robot, p, &s.values),
                    }
                };
                let energy: f64 = columns.iter().map(|(p, n)| h[&format!("HK{n}")] * k(*p, n)).sum();
                let power: f64 = columns.iter().map(|(p, n)| dh[&format!("DHK{n}")] * k(*p, n)).sum();
                let e_ref = reference.kinetic_energy(&s.q, &s.qd) + reference.potential_energy(&s.q);
                let tau = reference.rnea(&s.q, &s.qd, &s.qdd);
                let p_ref: f64 = tau.iter().zip(&s.qd).map(|(t, v)| t * v).sum();
                // the base parameters drop constant terms of H (3.69): compare the energy up to a
                // constant only through the power, which the constants do not enter
                if label == "standard" {
                    common::close(&mut failures, &format!("{file} E + U"), energy, e_ref);
                }
                common::close(&mut failures, &format!("{file} {label} power"), power, p_ref);
                checked += 1;
            }
        }
    }
    assert!(checked >= 40, "{checked} states");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}
