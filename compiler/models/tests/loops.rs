//! Numeric checks of the closed-loop models on the SR400 and the AKR-3000 (guide examples
//! 1.3, 1.4): closure from random active values, the explicit SR400 solution (Appendix 3),
//! the kinematic constraint equations (2.36) against first-order closure, and W = −Wp⁻¹Wa.

mod common;

use common::{closed_configurations, loop_matrix as matrix, robot, run_generic as run, wrap};

use std::collections::HashMap;
use std::f64::consts::PI;

use nalgebra::DMatrix;
use robotc_ir::Robot;
use robotc_models::ModelOptions;
use robotc_models::loops::{self, LoopSystem, Rng, generic_value};

fn sr400() -> Robot {
    robot("std/robots/sr400.symo")
}

fn akr3000() -> Robot {
    robot("std/robots/akr3000.symo")
}

fn vector(sys: &LoopSystem, values: &HashMap<String, f64>) -> Vec<f64> {
    sys.vars.iter().map(|v| values[&v.name]).collect()
}

#[test]
fn sr400_closes_from_random_active_values() {
    let r = sr400();
    let sys = LoopSystem::new(&r, &HashMap::new());
    let mut rng = Rng::new(7);
    for _ in 0..20 {
        let active: HashMap<String, f64> =
            [("t2", rng.sym(PI)), ("t7", rng.sym(PI))].iter().map(|(n, v)| (n.to_string(), *v)).collect();
        let solved = loops::close_loops(&r, &active, &HashMap::new()).expect("the parallelogram always closes");
        let residual = sys.loop_residuals(&vector(&sys, &solved))[0];
        assert!(residual < 1e-10, "residual {residual}");
    }
}

#[test]
fn both_robots_close_and_residuals_are_small() {
    for r in [sr400(), akr3000()] {
        let sys = LoopSystem::new(&r, &HashMap::new());
        for q in closed_configurations(&r, 10, 11) {
            for res in sys.loop_residuals(&vector(&sys, &q)) {
                assert!(res < 1e-10, "{}: residual {res}", r.name);
            }
        }
    }
}

#[test]
fn close_loops_reports_the_loop_that_does_not_close() {
    // the parallelogram with d8 = 0.2 and a closure offset of 0.9: cannot close
    let mut r = sr400();
    r.frames[9].d = robotc_ir::Expr::Num(robotc_ir::Number::rational(9, 10));
    let active: HashMap<String, f64> = [("d3".to_string(), 0.1), ("d8".to_string(), 0.2)].into();
    let err = loops::close_loops(&r, &active, &HashMap::new()).unwrap_err();
    assert_eq!(err.loop_name, "parallelogram");
    assert!(err.residual > 1e-3, "{err}");
}

#[test]
fn sr400_explicit_solution_is_appendix_3() {
    let r = sr400();
    let relations = loops::explicit_solution(&r);
    let shown: Vec<String> = relations.iter().map(|(v, e)| format!("{v} = {e}")).collect();
    assert!(shown.contains(&"t3 = Pi/2 - t2 + t7".to_string()), "{shown:?}");
    assert!(shown.contains(&"t8 = t2 - t7".to_string()), "{shown:?}");
    // the listing computes them (Q3 = pi/2 + X1 with X1 = -t2 + t7 shared with Q9)
    let model = loops::explicit_model(&r, &["*"], &ModelOptions::default());
    let (t2, t7) = (0.3, -1.1);
    let out: HashMap<String, f64> = model
        .run(&|s| match model.graph.symbol_info(s).name.as_str() {
            "t2" => Some(t2),
            "t7" => Some(t7),
            _ => None,
        })
        .unwrap()
        .into_iter()
        .collect();
    assert!((out["Q3"] - (PI / 2.0 - t2 + t7)).abs() < 1e-15, "{}", model.listing());
    assert!((out["Q8"] - (t2 - t7)).abs() < 1e-15, "{}", model.listing());
    // the relations hold at configurations solved from random active values, in the
    // parallelogram's assembly mode (started near it)
    let mut rng = Rng::new(3);
    for _ in 0..20 {
        // away from the folded parallelogram (θ2 − θ7 = ±π), where the assembly modes meet
        let t2 = rng.sym(PI);
        let t7 = t2 + rng.sym(2.0);
        let active: HashMap<String, f64> = [("t2".to_string(), t2), ("t7".to_string(), t7)].into();
        let start: HashMap<String, f64> =
            [("t3", PI / 2.0 - t2 + t7 + 0.2), ("t8", t2 - t7 - 0.2), ("t9", PI - t2 + t7 + 0.1)]
                .iter()
                .map(|(n, v)| (n.to_string(), *v))
                .collect();
        let q = loops::close_loops(&r, &active, &start).unwrap();
        for (var, e) in &relations {
            let v = e.eval(&|s| q.get(s).copied()).unwrap();
            assert!(wrap(q[var] - v).abs() < 1e-9, "{var}: {} vs {v}", q[var]);
        }
    }
}

#[test]
fn akr3000_angle_sums_hold() {
    let r = akr3000();
    let relations = loops::explicit_solution(&r);
    assert_eq!(relations.len(), 2, "{relations:?}");
    for q in closed_configurations(&r, 5, 5) {
        let lookup = |s: &str| q.get(s).copied().or_else(|| Some(generic_value(s)));
        for (var, e) in &relations {
            let v = e.eval(&lookup).unwrap();
            assert!(wrap(q[var] - v).abs() < 1e-9, "{var}: {} vs {v}", q[var]);
        }
    }
}

/// The outputs of a listing at a configuration (parameters: the generic values).
#[test]
fn resolution_and_first_order_closure() {
    let options = ModelOptions::default();
    for r in [sr400(), akr3000()] {
        let layout = loops::kinematic_layout(&r);
        let (n, p, c) = (layout.active.len(), layout.passive.len(), layout.cut.len());
        assert_eq!(layout.rows.len(), p, "{}: {layout:?}", r.name);
        assert_eq!(layout.c_rows.len(), c);
        let ckel = loops::kinematic_constraints_model(&r, &["*"], &options);
        let ickel = loops::loop_resolution_model(&r, &["*"], &options).expect("closed form");
        let sys = LoopSystem::new(&r, &HashMap::new());
        let mut rng = Rng::new(99);
        for q in closed_configurations(&r, 5, 21) {
            let k = run(&ckel, &q);
            let (wa, wp) = (matrix(&k, "WA", p, n), matrix(&k, "WP", p, p));
            let (wac, wpc, wc) = (matrix(&k, "WAC", c, n), matrix(&k, "WPC", c, p), matrix(&k, "WC", c, c));
            // rank Wp = p
            let rank = wp.clone().svd(false, false).singular_values.iter().filter(|&&s| s > 1e-8).count();
            assert_eq!(rank, p, "{}", r.name);
            // W = −Wp⁻¹Wa
            let w_numeric = -(wp.clone().lu().solve(&wa).unwrap());
            let w = matrix(&run(&ickel, &q), "W", p, n);
            assert!((&w - &w_numeric).abs().max() < 1e-9, "{}: {w} vs {w_numeric}", r.name);
            // q̇p = W q̇a, Wc q̇c = −(Wac q̇a + Wpc q̇p) keep the loops closed to first order
            let qa = DMatrix::from_fn(n, 1, |_, _| rng.sym(1.0));
            let qp = &w * &qa;
            let qc = -(wc.clone().lu().solve(&(&wac * &qa + &wpc * &qp)).unwrap());
            let rate: HashMap<&str, f64> = layout
                .active
                .iter()
                .zip(qa.iter())
                .chain(layout.passive.iter().zip(qp.iter()))
                .chain(layout.cut.iter().zip(qc.iter()))
                .map(|(n, v)| (n.as_str(), *v))
                .collect();
            let at = |h: f64| {
                let x: Vec<f64> = sys
                    .vars
                    .iter()
                    .map(|v| q[&v.name] + h * rate.get(v.name.as_str()).copied().unwrap_or(0.0))
                    .collect();
                sys.loop_residuals(&x).into_iter().fold(0.0_f64, f64::max)
            };
            let (r1, r2) = (at(1e-3), at(5e-4));
            assert!(r1 < 1e-4, "{}: residual {r1} after a step of 1e-3", r.name);
            // O(h²): halving the step divides the residual by 4 (a parallelogram's closure is
            // affine in the joint angles: the tangent step stays closed, up to rounding)
            let ratio = r1 / r2.max(1e-300);
            assert!(r1 < 1e-11 || (ratio > 3.0 && ratio < 5.0), "{}: O(h²) expected, ratio {ratio} ({r1})", r.name);
        }
    }
}

#[test]
fn sr400_w_is_appendix_3() {
    let r = sr400();
    let listing = loops::loop_resolution_model(&r, &["*"], &ModelOptions::default()).unwrap().listing();
    // columns t1 t2 t4 t5 t6 t7; rows t3, t8: θ̇3 = −θ̇2 + θ̇7, θ̇8 = θ̇2 − θ̇7
    for line in ["W12 = -1", "W16 = 1", "W22 = 1", "W26 = -1", "W11 = 0"] {
        assert!(listing.lines().any(|l| l == line), "{line} in\n{listing}");
    }
}

#[test]
fn std_robots_raise_no_loop_problem() {
    for r in [sr400(), akr3000()] {
        assert_eq!(loops::loop_diagnostics(&r), vec![], "{}", r.name);
    }
}

#[test]
fn constraint_equations_vanish_at_closed_configurations() {
    for r in [sr400(), akr3000()] {
        let cgel = loops::constraint_model(&r, &["*"], &ModelOptions::default());
        assert_eq!(cgel.outputs.len(), 12 * r.loops.len());
        assert!(cgel.outputs.iter().any(|(n, _)| n == "L134"));
        for q in closed_configurations(&r, 3, 8) {
            for (name, v) in run(&cgel, &q) {
                assert!(v.abs() < 1e-9, "{}: {name} = {v}", r.name);
            }
        }
    }
}

#[test]
fn robots_without_loops_have_nothing() {
    let r = robot("std/robots/rx90.symo");
    assert!(r.loops.is_empty());
    assert!(loops::loop_diagnostics(&r).is_empty());
    assert!(loops::explicit_solution(&r).is_empty());
}

/// (2.40): with q̈a = 0, [Wp 0; Wpc Wc] (q̈p, q̈c) = −(Psi, Phi) gives the second derivative
/// of the passive and cut variables along the closed motion qa(t) = qa + t·q̇a, which the
/// closure solver gives by central second differences.
#[test]
fn accelerations_match_second_differences() {
    for r in [sr400(), akr3000()] {
        let configurations = closed_configurations(&r, 3, 31);
        common::check_accelerations_by_second_differences(&r, configurations);
    }
}

/// A non-finite geometric parameter on a frame of the loop (what `alpha = pi / 0` gave the
/// SR400, on which the rank checks never returned): refused before any iteration, as E0604 on
/// the loop with the frame named, by every entry point of the solver.
#[test]
fn non_finite_parameters_are_refused_before_iterating() {
    use robotc_ir::{Expr, Number};
    for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
        for (frame, name) in [(1, "j2"), (2, "j3"), (6, "j7"), (7, "j8")] {
            let mut r = sr400();
            assert_eq!(r.frames[frame].name, name);
            r.frames[frame].alpha = Expr::Num(Number::Float(bad));
            let problems = loops::loop_diagnostics(&r);
            assert_eq!(problems.len(), 1, "{name} = {bad}: {problems:?}");
            assert_eq!((problems[0].code, problems[0].error), ("E0604", true));
            assert!(problems[0].message.contains(&format!("`alpha` of `{name}`")), "{}", problems[0].message);
            assert_eq!(problems[0].joints, vec![name.to_string()]);
            assert_eq!(loops::nominal_wp_rank(&r), None);
            let err = loops::close_loops(&r, &HashMap::new(), &HashMap::new()).expect_err("refused");
            assert!(err.non_finite.is_some() && err.to_string().starts_with("loop constraints cannot be evaluated"));
            let sys = LoopSystem::new(&r, &HashMap::new());
            assert!(sys.random_closed(&mut Rng::new(1)).is_none());
            let all: Vec<usize> = (0..sys.vars.len()).collect();
            assert_eq!(sys.solve(&mut vec![0.0; sys.vars.len()], &all), f64::INFINITY);
        }
    }
    // a non-finite joint value given to the solver
    let active: HashMap<String, f64> = [("t2".to_string(), f64::NAN), ("t7".to_string(), 0.3)].into();
    let err = loops::close_loops(&sr400(), &active, &HashMap::new()).expect_err("refused");
    assert_eq!(err.non_finite.map(|b| b.what), Some("the value of `t2`".to_string()));
}

/// `n` parallelograms on joint 1, each as the SR400's; `broken` gets a closure that cannot meet.
fn parallelograms(n: usize, broken: Option<usize>) -> Robot {
    let mut s = String::from("robot P {\n    joint j1 revolute on base\n");
    for k in 0..n {
        let d = if broken == Some(k) { "0.9 m" } else { "0.4 m" };
        s += &format!(
            "    joint a{k} revolute on j1 {{ alpha = -pi / 2, d = 0.15 m }}\n\
             \x20   joint b{k} revolute passive on a{k} {{ d = 0.4 m }}\n\
             \x20   joint c{k} revolute on j1 {{ alpha = -pi / 2, d = 0.15 m }}\n\
             \x20   joint e{k} revolute passive on c{k} {{ d = 0.2 m }}\n\
             \x20   loop p{k} {{\n\
             \x20       cut k{k} revolute between e{k} and b{k} {{ d = {d} }}\n\
             \x20       closure {{ gamma = pi / 2, d = -0.2 m }}\n\
             \x20   }}\n"
        );
    }
    s.push_str("}\n");
    common::robots_of_text("parallelograms.symo", s).remove(0)
}

/// Loops that share no joint are independent systems: the SR400's two loops share joints (one
/// group), 40 parallelograms on one link are 40 groups, each checked alone, and the loop that
/// does not close is found among them as it is alone.
#[test]
fn independent_loops_are_checked_one_group_at_a_time() {
    let groups = |r: &Robot| LoopSystem::new(r, &HashMap::new()).independent_groups();
    assert_eq!(groups(&sr400()).len(), 1);
    let many = parallelograms(40, None);
    assert_eq!(groups(&many), (0..40).map(|l| vec![l]).collect::<Vec<_>>());
    assert_eq!(loops::loop_diagnostics(&many), vec![]);
    let one = loops::loop_diagnostics(&parallelograms(1, Some(0)));
    let among = loops::loop_diagnostics(&parallelograms(40, Some(17)));
    assert_eq!(one.len(), 1, "{one:?}");
    assert_eq!(among.len(), 1, "{among:?}");
    assert_eq!((one[0].code, among[0].loop_name.as_str()), ("E0601", "p17"));
    assert_eq!(among[0].message, one[0].message.replace("p0", "p17"));
}
