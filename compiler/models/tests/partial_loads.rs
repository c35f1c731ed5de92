//! The load decomposition (`loads`, docs/models/loads.md) on every robot of `std/robots` and
//! `examples`, with random parameters and states: the partial loads of each kind sum to the
//! resultant (computed by a separate recursion with every link), the resultants and friction
//! sum to `dyn`'s GAM and to the independent reference's RNEA, each kind is the reference's
//! RNEA at the state the paper's (80)–(82) name, and GM = GAM / GR.

mod common;

use std::collections::HashMap;

use common::{Rng, all_robots, close, random_state, run, without};
use robotc_ir::Robot;
use robotc_models::ModelOptions;
use robotc_models::dynamic::partial_loads::{Kind, partial_loads_model, partial_name, resultant_name};
use robotc_models::dynamic::{Terms, newton_euler, tree_joints};

fn reference(robot: &Robot, values: &HashMap<String, f64>) -> robotc_reference::Model {
    robotc_reference::Model::from_robot(robot, &|s| values.get(s).copied()).expect("reference model")
}

/// The robot with every wrench, friction and rotor term removed and the gravity and base
/// motion zero where `keep_gravity`/`keep_base` say so: the reference of one kind.
fn values_with(
    values: &HashMap<String, f64>,
    robot: &Robot,
    gravity: bool,
    base_w: bool,
    base_acc: bool,
) -> HashMap<String, f64> {
    let mut v = values.clone();
    let mut zero = |es: &[robotc_ir::Expr]| {
        for e in es {
            for s in e.symbols() {
                v.insert(s.to_string(), 0.0);
            }
        }
    };
    if !gravity {
        zero(&robot.gravity);
    }
    let b = &robot.base;
    if !base_w {
        zero(&b.w);
        zero(&b.v);
    }
    if !base_acc {
        zero(&b.wp);
        zero(&b.vp);
    }
    v
}

/// The robot whose symbols of gravity and base motion are replaced by 0 where a kind leaves them
/// out (a description may give them as numbers, which a value map cannot zero).
fn robot_with(robot: &Robot, gravity: bool, base_w: bool, base_acc: bool) -> Robot {
    let mut r = robot.clone();
    let z = || robotc_ir::Expr::zero();
    if !gravity {
        r.gravity = [z(), z(), z()];
    }
    if !base_w {
        r.base.w = [z(), z(), z()];
        r.base.v = [z(), z(), z()];
    }
    if !base_acc {
        r.base.wp = [z(), z(), z()];
        r.base.vp = [z(), z(), z()];
    }
    r
}

#[test]
fn partial_loads_sum_to_resultants_and_resultants_to_the_torque() {
    let options = ModelOptions::default();
    let mut rng = Rng(0x10AD_5EED);
    let mut failures: Vec<String> = Vec::new();
    let (mut robots, mut partials) = (0, 0);
    for (file, robot) in all_robots() {
        let joints = tree_joints(&robot);
        if joints.is_empty() {
            continue;
        }
        for terms in [Terms::default(), Terms::NONE] {
            let loads = partial_loads_model(&robot, terms, &["*"], &options);
            let dyn_model = newton_euler::inverse_dynamic_model(&robot, terms, &["GAM*"], &options);
            let ccg = newton_euler::ccg_model(&robot, terms, &["H*"], &options);
            let bare = without(&robot, Terms::NONE);
            for _ in 0..2 {
                let s = random_state(&robot, &mut rng);
                let out = run(&loads, &s.values);
                let gam = run(&dyn_model, &s.values);
                let h = run(&ccg, &s.values);
                let n = joints.len();
                let zeros = vec![0.0; n];
                let total_ref = reference(&without(&robot, terms), &s.values).rnea(&s.q, &s.qd, &s.qdd);
                // each kind against the reference at the state of (80), (81), (82), no friction,
                // rotor inertia or wrench (the rotor term of GI is added below)
                let g_ref = reference(
                    &robot_with(&bare, true, false, false),
                    &values_with(&s.values, &bare, true, false, false),
                )
                .rnea(&s.q, &zeros, &zeros);
                let c_ref = reference(
                    &robot_with(&bare, false, true, false),
                    &values_with(&s.values, &bare, false, true, false),
                )
                .rnea(&s.q, &s.qd, &zeros);
                let i_ref = reference(
                    &robot_with(&bare, false, false, true),
                    &values_with(&s.values, &bare, false, false, true),
                )
                .rnea(&s.q, &zeros, &s.qdd);
                for (k, &(j, _)) in joints.iter().enumerate() {
                    let what = |x: &str| format!("{file} {} {x} ({terms:?})", robot.name);
                    let link = &robot.links[j - 1];
                    let lookup = |x: &str| s.values.get(x).copied();
                    let rotor = if terms.rotor_inertia { link.ia.eval(&lookup).unwrap() * s.qdd[k] } else { 0.0 };
                    let fric = if terms.friction {
                        link.fs.eval(&lookup).unwrap() * s.qd[k].signum() + link.fv.eval(&lookup).unwrap() * s.qd[k]
                    } else {
                        0.0
                    };
                    let mut sum = 0.0;
                    for (kind, kref) in [(Kind::Gravity, &g_ref), (Kind::Coriolis, &c_ref), (Kind::Inertial, &i_ref)] {
                        let r = out[&resultant_name(kind, j)];
                        sum += r;
                        let parts: Vec<f64> = out
                            .iter()
                            .filter(|(name, _)| name.starts_with(&format!("{}_", resultant_name(kind, j))))
                            .map(|(_, &v)| v)
                            .collect();
                        partials += parts.len();
                        if parts.is_empty() && r != 0.0 {
                            failures.push(what(&format!("{} has no partial loads", resultant_name(kind, j))));
                        }
                        close(
                            &mut failures,
                            &what(&format!("sum of {}_i", resultant_name(kind, j))),
                            parts.iter().sum(),
                            r,
                        );
                        let extra = if kind == Kind::Inertial { rotor } else { 0.0 };
                        close(&mut failures, &what(&resultant_name(kind, j)), r, kref[k] + extra);
                    }
                    let gw = out.get(&format!("GW{j}")).copied().unwrap_or(0.0);
                    close(&mut failures, &what("GF"), out[&format!("GF{j}")], fric);
                    close(
                        &mut failures,
                        &what("GG+GC+GI+GF+GW"),
                        sum + out[&format!("GF{j}")] + gw,
                        gam[&format!("GAM{j}")],
                    );
                    close(&mut failures, &what("GAM vs dyn"), out[&format!("GAM{j}")], gam[&format!("GAM{j}")]);
                    close(&mut failures, &what("GAM vs reference"), out[&format!("GAM{j}")], total_ref[k]);
                    // H of ccg = GG + GC + GF + GW (q̈ = 0)
                    let hj = out[&resultant_name(Kind::Gravity, j)] + out[&resultant_name(Kind::Coriolis, j)];
                    close(
                        &mut failures,
                        &what("GG+GC+GF+GW = H"),
                        hj + out[&format!("GF{j}")] + gw,
                        h[&format!("H{j}")],
                    );
                    let gr = link.gr.eval(&lookup).unwrap();
                    close(&mut failures, &what("GM = GAM / GR"), out[&format!("GM{j}")], out[&format!("GAM{j}")] / gr);
                }
            }
            robots += 1;
        }
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(robots >= 20, "{robots} robots × terms");
    assert!(partials >= 500, "{partials} partial loads");
}

/// A partial load is the torque of one link: with every other link's mass, first moments and
/// inertia zeroed in the reference (the paper's "masses zeroed"), the reference's RNEA of each
/// kind equals GKj_i, on the RX-90 and a tree.
#[test]
fn a_partial_load_is_the_torque_of_its_link_alone() {
    let options = ModelOptions::default();
    let mut rng = Rng(0x000A_110E);
    let mut failures = Vec::new();
    let mut compared = 0;
    for path in ["std/robots/rx90.symo", "examples/tree3.symo"] {
        let robot = without(&common::robot(path), Terms::NONE);
        let joints = tree_joints(&robot);
        let n = joints.len();
        let loads = partial_loads_model(&robot, Terms::NONE, &["*"], &options);
        let s = random_state(&robot, &mut rng);
        let out = run(&loads, &s.values);
        let zeros = vec![0.0; n];
        for i in 1..=robot.n_links() {
            if robot.links[i - 1].massless {
                continue;
            }
            // link i alone
            let mut alone = robot.clone();
            for l in &mut alone.links {
                if l.j != i {
                    l.inertia = Default::default();
                    l.ms = Default::default();
                    l.mass = robotc_ir::Expr::zero();
                }
            }
            for (kind, state) in [
                (Kind::Gravity, (true, &zeros, &zeros)),
                (Kind::Coriolis, (false, &s.qd, &zeros)),
                (Kind::Inertial, (false, &zeros, &s.qdd)),
            ] {
                let (gravity, qd, qdd) = state;
                let r = robot_with(&alone, gravity, false, false);
                let tau = reference(&r, &s.values).rnea(&s.q, qd, qdd);
                for (k, &(j, _)) in joints.iter().enumerate() {
                    let carried = robot.path_to_base(i).contains(&j);
                    let ours = out.get(&partial_name(kind, j, i)).copied();
                    match ours {
                        Some(v) => close(&mut failures, &format!("{path} {}", partial_name(kind, j, i)), v, tau[k]),
                        None if carried => failures.push(format!("{path}: no output {}", partial_name(kind, j, i))),
                        None => close(&mut failures, &format!("{path} zero {}", partial_name(kind, j, i)), 0.0, tau[k]),
                    }
                    compared += 1;
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(compared >= 3 * 36, "{compared}");
}

/// The transmission ratio of the link block reaches the motor torque: GR = 50 on joint 2 of
/// the RX-90 gives GM2 = GAM2 / 50.
#[test]
fn the_motor_torque_divides_by_the_transmission_ratio() {
    let text = std::fs::read_to_string(common::workspace().join("std/robots/rx90.symo")).unwrap();
    let robot = common::robot("std/robots/rx90.symo");
    let name = &robot.links[1].name;
    let text = format!("{}\n", text.trim_end());
    let pos = text.rfind('}').unwrap();
    let text = format!("{}  link {name} {{ GR = 50 }}\n}}\n", &text[..pos]);
    let robot = common::robots_of_text("rx90_gr.symo", text).remove(0);
    assert_eq!(robot.links[1].gr, robotc_ir::Expr::num(robotc_ir::Number::int(50)));
    let loads = partial_loads_model(&robot, Terms::default(), &["GAM*", "GM*"], &ModelOptions::default());
    let s = random_state(&robot, &mut Rng(7));
    let out = run(&loads, &s.values);
    assert!(out["GAM2"].abs() > 1e-6);
    close_ok(out["GM2"], out["GAM2"] / 50.0);
    close_ok(out["GM1"], out["GAM1"]);
}

fn close_ok(a: f64, b: f64) {
    let mut f = Vec::new();
    close(&mut f, "value", a, b);
    assert!(f.is_empty(), "{f:?}");
}
