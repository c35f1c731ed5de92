//! The numeric general method (`ragn`) at singular and degenerate poses, against the closed
//! form of the same robot (Pieper's method, `ClosedForm::solve`): a singular wrist (θ5 = 0) and
//! the wrist centre on the first axis are one-parameter families; `ragn` reports each family
//! once, with its free joint, at the same values as the closed form (the free joint at 0), not
//! isolated members of it; a pose where two solutions merge (a double root) is one solution
//! (solutions are told apart at 1e-6, as the closed-form checker does).

mod common;

use std::collections::HashMap;
use std::f64::consts::PI;

use common::{Rng, robot, symbol_values};
use robotc_ir::Robot;
use robotc_models::inverse_geometric::general::{REPRODUCED, solve_numeric};
use robotc_models::inverse_geometric::problem::POSE_INPUTS;
use robotc_models::inverse_geometric::solve::wrap;
use robotc_models::inverse_geometric::{ClosedForm, Problem, Request, Solution, pieper::pieper, problem};

struct Case {
    problem: Problem,
    model: ClosedForm,
    values: HashMap<String, f64>,
}

fn case(robot: &Robot, rng: &mut Rng) -> Case {
    let problem = problem(robot, &Request::default()).expect("a problem");
    let model = pieper(&problem).expect("Pieper's method");
    Case { values: symbol_values(robot, rng), problem, model }
}

impl Case {
    fn pose(&self, q: &[f64]) -> [[f64; 4]; 3] {
        self.problem.u0_at(q, &|s| self.values.get(s).copied()).expect("u0")
    }

    fn closed_form(&self, pose: &[[f64; 4]; 3]) -> Vec<Solution> {
        let g = &self.model.graph;
        let by_name: HashMap<&str, f64> =
            (0..3).flat_map(|r| (0..4).map(move |s| (POSE_INPUTS[r][s], pose[r][s]))).collect();
        let out = self
            .model
            .solve(&|s| {
                let name = g.symbol_info(s).name.as_str();
                by_name.get(name).copied().or_else(|| self.values.get(name).copied())
            })
            .expect("evaluation");
        out.solutions
    }

    fn general(&self, pose: &[[f64; 4]; 3]) -> Vec<Solution> {
        let answers = solve_numeric(&self.problem, &[*pose], &|s| self.values.get(s).copied()).expect("ragn");
        answers[0].solutions.clone()
    }

    /// The failures of `ragn` at `pose` against the closed form: every solution reproduces the
    /// pose, the two give the same solutions with the same free joints.
    fn compare(&self, pose: &[[f64; 4]; 3], what: &str, failures: &mut Vec<String>) {
        let closed = self.closed_form(pose);
        let general = self.general(pose);
        for s in &general {
            let u0 = self.pose(&s.values);
            let err = (0..12).map(|i| (u0[i / 4][i % 4] - pose[i / 4][i % 4]).abs()).fold(0.0, f64::max);
            if err > REPRODUCED {
                failures.push(format!("{what}: {:?} misses the pose by {err:e}", s.values));
            }
        }
        // distinct at 1e-6, as the closed-form checker counts them (a double root of a type-3
        // step splits by √(rounding) there)
        let matches = |a: &Solution, b: &Solution| {
            a.free == b.free && a.values.iter().zip(&b.values).all(|(x, y)| wrap(x - y).abs() <= 1e-6)
        };
        let classes = |v: &[Solution]| {
            let mut reps: Vec<&Solution> = Vec::new();
            for s in v {
                if !reps.iter().any(|r| matches(r, s)) {
                    reps.push(s);
                }
            }
            reps.len()
        };
        let missing = closed.iter().filter(|c| !general.iter().any(|g| matches(c, g))).count();
        let extra = general.iter().filter(|g| !closed.iter().any(|c| matches(c, g))).count();
        if missing > 0 || extra > 0 || classes(&closed) != general.len() || classes(&general) != general.len() {
            failures.push(format!("{what}: the closed form gives {closed:?}\n  ragn gives {general:?}"));
        }
        if !general.iter().any(|s| !s.free.is_empty()) && closed.iter().any(|s| !s.free.is_empty()) {
            failures.push(format!("{what}: no family"));
        }
    }
}

fn random_q(rng: &mut Rng) -> Vec<f64> {
    (0..6).map(|_| rng.range(-PI, PI)).collect()
}

#[test]
fn a_singular_wrist_is_a_family_in_t4() {
    let mut rng = Rng(31);
    let mut failures = Vec::new();
    for path in ["std/robots/rx90.symo", "std/robots/puma560.symo"] {
        let c = case(&robot(path), &mut rng);
        for _ in 0..3 {
            let mut q = random_q(&mut rng);
            q[4] = 0.0;
            c.compare(&c.pose(&q), &format!("{path} at {q:?}"), &mut failures);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The RX-90's wrist centre is P (r6 = 0): P on the first axis (PX = PY = 0) makes t1 free.
#[test]
fn the_centre_on_the_first_axis_is_a_family_in_t1() {
    let mut rng = Rng(32);
    let mut failures = Vec::new();
    let c = case(&robot("std/robots/rx90.symo"), &mut rng);
    for _ in 0..3 {
        let mut pose = c.pose(&random_q(&mut rng));
        pose[0][3] = 0.0;
        pose[1][3] = 0.0;
        pose[2][3] = rng.range(-0.6, 0.6);
        c.compare(&pose, "the centre on the axis of t1", &mut failures);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The RX-90 with its elbow stretched (t3 = −π/2: the wrist centre at the largest reach, where
/// the two elbow solutions merge): `ragn` gives what the closed form gives, each merged solution
/// once. (At t3 = π/2 the centre is at the shoulder, D3 = RL4: a two-parameter family in t1, t2,
/// which `ragn` does not recognise.)
#[test]
fn a_merged_elbow_is_one_solution() {
    let mut rng = Rng(33);
    let mut failures = Vec::new();
    let c = case(&robot("std/robots/rx90.symo"), &mut rng);
    for _ in 0..4 {
        {
            let mut q = random_q(&mut rng);
            q[2] = -PI / 2.0;
            c.compare(&c.pose(&q), &format!("t3 = -π/2 at {q:?}"), &mut failures);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
