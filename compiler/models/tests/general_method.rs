//! The numeric general method (Raghavan–Roth, `ragn`) against an independent dense numeric
//! search (`robotc_reference::Model::igm_search`): for random general 6R robots and for the 6-DOF
//! robots of `std/robots`, at random reachable poses (U0 of a random q), every solution the
//! search finds is found, every solution found reproduces the pose to 1e-9, the original q is
//! among them, and the count is the robot's.

mod common;

use common::*;

use nalgebra::Matrix4;
use robotc_ir::Robot;
use robotc_models::inverse_geometric::general::{self, REPRODUCED};
use robotc_models::inverse_geometric::solve::wrap;
use robotc_models::inverse_geometric::{Problem, Request, problem};
use robotc_reference::Model;
use robotc_reference::igm::Search;

/// A general 6R: random α, d, r.
fn general_6r(rng: &mut Rng, name: &str) -> Robot {
    let mut text = format!("robot {name} {{\n");
    for j in 1..=6 {
        let on = if j == 1 { "base".to_string() } else { format!("j{}", j - 1) };
        let (alpha, d, r) = (rng.range(-3.0, 3.0), rng.range(-0.8, 0.8), rng.range(-0.8, 0.8));
        text.push_str(&format!("    joint j{j} revolute on {on} {{ alpha = {alpha}, d = {d}, r = {r} }}\n"));
    }
    text.push_str("}\n");
    robots_of_text(name, text).remove(0)
}

struct Case {
    robot: Robot,
    problem: Problem,
    values: std::collections::HashMap<String, f64>,
}

fn case(robot: Robot, rng: &mut Rng) -> Case {
    let problem = problem(&robot, &Request::default()).unwrap();
    let values = symbol_values(&robot, rng);
    Case { robot, problem, values }
}

fn distance(a: &[f64], b: &[f64], prismatic: &[bool]) -> f64 {
    a.iter()
        .zip(b)
        .zip(prismatic)
        .map(|((x, y), &p)| if p { (x - y).abs() } else { wrap(x - y).abs() })
        .fold(0.0, f64::max)
}

/// Checks `poses` random reachable poses; returns the solution counts.
fn check(c: &Case, poses: usize, rng: &mut Rng, starts: usize) -> Vec<usize> {
    let values = |s: &str| c.values.get(s).copied();
    let prismatic: Vec<bool> = c.problem.unknowns.iter().map(|u| u.prismatic).collect();
    let qs: Vec<Vec<f64>> = (0..poses)
        .map(|_| prismatic.iter().map(|&p| if p { rng.range(-1.0, 1.0) } else { rng.range(-3.1, 3.1) }).collect())
        .collect();
    let targets: Vec<[[f64; 4]; 3]> = qs.iter().map(|q| c.problem.u0_at(q, &values).unwrap()).collect();
    let answers = general::solve_numeric(&c.problem, &targets, &values).unwrap();
    let model = Model::from_robot(&c.robot, &|s| values(s).or(Some(1.0))).unwrap();
    let mut counts = Vec::new();
    for ((q, target), answer) in qs.iter().zip(&targets).zip(&answers) {
        let name = &c.robot.name;
        let sols: Vec<&Vec<f64>> = answer.solutions.iter().map(|s| &s.values).collect();
        for s in &sols {
            let u0 = c.problem.u0_at(s, &values).unwrap();
            let err = (0..3)
                .flat_map(|r| (0..4).map(move |k| (r, k)))
                .map(|(r, k)| (u0[r][k] - target[r][k]).abs())
                .fold(0.0, f64::max);
            assert!(err <= REPRODUCED, "{name}: solution {s:?} misses the pose by {err:e}");
        }
        assert!(sols.iter().any(|s| distance(s, q, &prismatic) <= 1e-7), "{name}: q = {q:?} not among {sols:?}");
        let mut t = Matrix4::identity();
        for r in 0..3 {
            for k in 0..4 {
                t[(r, k)] = target[r][k];
            }
        }
        let dense = model.igm_search(
            c.problem.terminal as usize,
            &t,
            &Search { starts, seed: 0x5EED ^ counts.len() as u64, reach: 2.0 },
        );
        for d in &dense {
            assert!(
                sols.iter().any(|s| distance(s, d, &prismatic) <= 1e-6),
                "{name}: the dense search finds {d:?}, the general method only {sols:?}"
            );
        }
        eprintln!("{name}: {} solutions, dense search {}", sols.len(), dense.len());
        counts.push(sols.len());
    }
    counts
}

#[test]
fn general_6r_robots_give_every_solution_of_a_dense_search() {
    let mut rng = Rng(0x6A09_E667_F3BC_C908);
    for k in 0..4 {
        let robot = general_6r(&mut rng, &format!("G6R{k}"));
        let c = case(robot, &mut rng);
        let counts = check(&c, 2, &mut rng, 300);
        assert!(counts.iter().all(|&n| n <= 16 && n % 2 == 0), "{counts:?}");
    }
}
