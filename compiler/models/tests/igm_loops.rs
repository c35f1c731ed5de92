//! The inverse geometric model of closed-loop robots (2.3.8): the IGM of the direct path, then
//! each loop's joints off the path from its constraint equations (Paul's method on the loop's
//! chain), checked against the numeric loop closure (`close_loops`) on the SR400, the AKR-3000
//! (guide examples 1.3, 1.4) and the loops of `fixtures/igm_loops/`.
//!
//! One checker: at random closed configurations (the loops closed numerically from random
//! active joints), the pose of the terminal frame → every solution reproduces the pose (the
//! path's joints through U0 = F1 … Fm), closes every loop (k+BTk = I4 to 1e-9, all its joints
//! from the solution) and the configuration is among the solutions. A robot's loops that have
//! no closed form are refused, the refusal naming the loop and the obstacle.

mod common;

use common::{closed_configurations, robot, robots_of, workspace, wrap};

use std::collections::HashMap;

use robotc_ir::Robot;
use robotc_models::inverse_geometric::loops::{extend_solutions, loop_model, with_loop_joints};
use robotc_models::inverse_geometric::problem::POSE_INPUTS;
use robotc_models::inverse_geometric::{self, Choice, ClosedForm, Problem, Request, Solutions, general, paul, problem};
use robotc_models::loops::{self, LoopSystem, Rng};

/// The closed form of `r` to its end effector (or frame `terminal`) under Paul's method, or the
/// automatic choice when `automatic` (Pieper's where it applies), on the path, the loops
/// appended; and the number of solutions of the path alone in general.
fn model_by(r: &Robot, terminal: Option<i64>, automatic: bool) -> (Problem, ClosedForm, usize) {
    let p = problem(r, &Request { terminal, ..Request::default() }).expect("the direct path");
    let path = if automatic {
        match inverse_geometric::automatic(&p) {
            Ok(Choice::ClosedForm(m)) => m,
            other => panic!("{}: no closed form of the direct path: {other:?}", r.name),
        }
    } else {
        paul::paul(&p).unwrap_or_else(|e| panic!("{}: the direct path: {e}", r.name))
    };
    let count = path.generic_count();
    let m = with_loop_joints(r, &p, path).unwrap_or_else(|e| panic!("{}: the loops: {e}", r.name));
    (p, m, count)
}

/// [`model_by`] under Paul's method.
fn model(r: &Robot, terminal: Option<i64>) -> (Problem, ClosedForm) {
    let (p, m, _) = model_by(r, terminal, false);
    (p, m)
}

/// The value of every symbol: the joint variables of `q`, else the parameters' generic values
/// (as the loop closure takes them).
fn lookup<'a>(r: &'a Robot, q: &'a HashMap<String, f64>) -> impl Fn(&str) -> Option<f64> + 'a {
    let symbols = robotc_models::SymbolMap::new(r);
    move |s: &str| q.get(s).copied().or_else(|| Some(symbols.get(s).1.unwrap_or_else(|| loops::generic_value(s))))
}

/// The pose inputs `SX … PZ` of U0.
fn pose_inputs(u0: &[[f64; 4]; 3]) -> HashMap<&'static str, f64> {
    POSE_INPUTS
        .iter()
        .enumerate()
        .flat_map(|(r, row)| row.iter().enumerate().map(move |(s, n)| (*n, u0[r][s])))
        .collect()
}

/// The checker of the module docs, at `count` closed configurations; returns the largest
/// number of solutions met.
fn check(
    r: &Robot,
    p: &Problem,
    names: &[String],
    answer: &dyn Fn(&[[f64; 4]; 3]) -> Solutions,
    count: usize,
) -> usize {
    let sys = LoopSystem::new(r, &HashMap::new());
    let mut rng = Rng::new(2308);
    let mut most = 0;
    for config in closed_configurations(r, count, 16) {
        let mut q = config.clone();
        for u in &p.unknowns {
            q.entry(u.name.clone()).or_insert_with(|| rng.sym(3.0));
        }
        let value = lookup(r, &q);
        let path_q: Vec<f64> = p.unknowns.iter().map(|u| q[&u.name]).collect();
        let u0 = p.u0_at(&path_q, &value).expect("numeric");
        let found = answer(&u0);
        assert!(!found.solutions.is_empty(), "{}: {:?}", r.name, found.reason());
        most = most.max(found.solutions.len());
        let mut original = false;
        for s in &found.solutions {
            let u = p.u0_at(&s.values[..p.unknowns.len()], &value).expect("numeric");
            for (row, want) in u.iter().zip(&u0) {
                for (c, (x, y)) in row.iter().zip(want).enumerate() {
                    let satisfied = p.satisfy.column(c);
                    assert!(
                        !satisfied || (x - y).abs() < 1e-9,
                        "{}: the pose {u:?} of {:?}, not {u0:?}",
                        r.name,
                        s.values
                    );
                }
            }
            let of = |v: &str| names.iter().position(|n| n == v).map(|k| s.values[k]);
            let x: Vec<f64> = sys.vars.iter().map(|v| of(&v.name).expect("every loop variable is solved")).collect();
            let residual = sys.loop_residuals(&x).into_iter().fold(0.0_f64, f64::max);
            assert!(residual < 1e-9, "{}: {:?} leaves a loop open by {residual:e}", r.name, s.values);
            original |= names.iter().zip(&s.values).all(|(n, v)| {
                let is_length = sys.var(n).is_some_and(|k| sys.vars[k].prismatic)
                    || p.unknowns.iter().any(|u| &u.name == n && u.prismatic);
                let d = if is_length { v - q[n] } else { wrap(v - q[n]) };
                d.abs() < 1e-7
            });
        }
        assert!(original, "{}: the configuration {q:?} is not among {:?}", r.name, found.solutions);
    }
    most
}

/// `check` on the closed form of `r` (Paul on the path, the loops appended).
fn check_closed_form(r: &Robot, terminal: Option<i64>, count: usize) -> usize {
    let (p, m) = model(r, terminal);
    check_model(r, &p, &m, count)
}

/// `check` on the model `m` of the problem `p`.
fn check_model(r: &Robot, p: &Problem, m: &ClosedForm, count: usize) -> usize {
    let names: Vec<String> = m.unknowns.iter().map(|u| u.name.clone()).collect();
    let solve = |u0: &[[f64; 4]; 3]| {
        let inputs = pose_inputs(u0);
        let symbols = robotc_models::SymbolMap::new(r);
        m.solve(&|s| {
            let name = m.graph.symbol_info(s).name.as_str();
            inputs.get(name).copied().or_else(|| symbols.get(name).1).or_else(|| Some(loops::generic_value(name)))
        })
        .expect("numeric")
    };
    check(r, p, &names, &solve, count)
}

/// The SR400 (a parallelogram, 2.3.8): θ7, θ8, θ9 from the loop after the path 1 … 6; each
/// path solution twice, the parallelogram and the crossed assembly (the antiparallelogram:
/// joint 8 on the mirror of its place across the diagonal), 16 solutions in general.
#[test]
fn sr400_every_solution_closes_its_loop_and_reproduces_the_pose() {
    let r = robot("std/robots/sr400.symo");
    let (_, m) = model(&r, None);
    let names: Vec<&str> = m.unknowns.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(names, ["t1", "t2", "t3", "t4", "t5", "t6", "t7", "t8", "t9"]);
    assert_eq!(m.generic_count(), 16);
    assert_eq!(check_closed_form(&r, None, 10), 16);
    let (p, m, path) = model_by(&r, None, true);
    assert_eq!(m.generic_count(), 2 * path, "two assemblies of the parallelogram");
    check_model(&r, &p, &m, 10);
}

/// The AKR-3000: its prismatic joints r5, r6 are distances across its planar four-bars; each
/// loop's chain (θ3, r5, θ11 and θ4, r6, θ12) reaches a transform known from θ2, θ7 in one
/// assembly (the distance is positive).
#[test]
fn akr3000_every_solution_closes_its_loops_and_reproduces_the_pose() {
    let r = robot("std/robots/akr3000.symo");
    let (p, m) = model(&r, None);
    assert_eq!(p.loop_joints, vec![5, 6]);
    let names: Vec<&str> = m.unknowns.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(&names[6..], ["t3", "r5", "t11", "t4", "r6", "t12"]);
    check_closed_form(&r, None, 10);
    // Pieper's method on the path (the automatic choice), the same loops after it
    let (p, m, path) = model_by(&r, None, true);
    assert_eq!(m.generic_count(), 4 * path, "two values of t3, two of t4");
    check_model(&r, &p, &m, 10);
}

/// The numeric general method on the direct path, then the loop solution on each of its
/// solutions (`extend_solutions`): the same checker.
#[test]
fn the_general_method_with_the_loop_solution_passes_the_same_check() {
    for file in ["std/robots/sr400.symo", "std/robots/akr3000.symo"] {
        let r = robot(file);
        let p = problem(&r, &Request::default()).expect("the direct path");
        let lm = loop_model(&r, &p, &p.graph).expect("the loops").expect("loop joints");
        let names: Vec<String> = p.unknowns.iter().chain(&lm.unknowns).map(|u| u.name.clone()).collect();
        let symbols = robotc_models::SymbolMap::new(&r);
        let parameter = |name: &str| symbols.get(name).1.or_else(|| Some(loops::generic_value(name)));
        let solve = |u0: &[[f64; 4]; 3]| {
            let path = general::solve_numeric(&p, &[*u0], &parameter).expect("numeric").remove(0);
            extend_solutions(&lm, &p.unknowns, path, &|s| parameter(&lm.graph.symbol_info(s).name)).expect("numeric")
        };
        check(&r, &p, &names, &solve, 3);
    }
}

/// A robot without loops has no loop solution.
#[test]
fn an_open_chain_has_no_loop_model() {
    let r = robot("std/robots/rx90.symo");
    let p = problem(&r, &Request::default()).expect("6R");
    assert!(p.loop_joints.is_empty());
    assert!(loop_model(&r, &p, &p.graph).expect("nothing to refuse").is_none());
}

/// The robots of `fixtures/igm_loops/four_unknowns.symo`.
fn four_unknowns() -> Vec<Robot> {
    robots_of(&workspace().join("compiler/models/tests/fixtures/igm_loops/four_unknowns.symo"))
}

/// A loop with four joints off the path (t4, t5, r6, t7) that has a closed form: r6 from the
/// height, the two elbows of t4, t5, t7 from the angle sum; two assemblies per path solution.
#[test]
fn a_loop_with_four_unknowns_and_a_closed_form_is_solved() {
    let r = four_unknowns().remove(0);
    assert_eq!(r.name, "DrivenScara");
    let (_, m) = model(&r, Some(3));
    let names: Vec<&str> = m.unknowns.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(names, ["t1", "t2", "r3", "t4", "t5", "r6", "t7"]);
    assert_eq!(check_closed_form(&r, Some(3), 10), 4);
}

/// A planar loop with four angles off the path: its equations fix three, and the refusal says
/// so, naming the loop and its joints.
#[test]
fn a_planar_loop_with_four_unknowns_is_refused_naming_the_obstacle() {
    let r = four_unknowns().remove(1);
    assert_eq!(r.name, "PlanarFourUnknowns");
    let p = problem(&r, &Request { terminal: Some(3), ..Request::default() }).expect("the direct path");
    let path = paul::paul(&p).expect("the SCARA arm");
    let refusal = with_loop_joints(&r, &p, path).expect_err("a family of assemblies");
    let text = refusal.to_string();
    for part in ["loop `drive`", "t4, t5, t6, t7", "fix only 3 of them", "--model cgel"] {
        assert!(text.contains(part), "{part:?} not in {text}");
    }
}

/// A pose the direct path reaches but the loop cannot close (DrivenScara's arm stretched away
/// from the second arm's pivot): no solution, and the reason names the loop's condition.
#[test]
fn a_loop_that_cannot_close_gives_no_solution_and_names_the_loop() {
    let r = four_unknowns().remove(0);
    let (p, m) = model(&r, Some(3));
    let q = [std::f64::consts::PI, 0.1, 0.2];
    let u0 = p.u0_at(&q, &|_| None).expect("numeric");
    let inputs = pose_inputs(&u0);
    let answer = m.solve(&|s| inputs.get(m.graph.symbol_info(s).name.as_str()).copied()).expect("numeric");
    assert!(answer.solutions.is_empty(), "{:?}", answer.solutions);
    let reason = answer.reason().expect("a reason");
    assert!(reason.contains("loop drive:"), "{reason}");
}
