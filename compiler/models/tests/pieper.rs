//! Pieper's method (2.3.6) checked numerically: for random configurations q of each robot, the
//! pose 0Tn(q) by the independent product of elementary matrices; every solution of the model
//! reproduces it to 1e-9, q is among them, and the solutions are the ones a dense numeric
//! search (Gauss–Newton from many random starts) finds, or the known count.

mod common;

use std::collections::HashMap;
use std::f64::consts::PI;

use common::{Rng, elementary, plain_0tj, robot, robots_of_text, symbol_values};
use nalgebra::{Matrix4, SMatrix, SVector};
use robotc_ir::{Robot, Sigma};
use robotc_models::inverse_geometric::solve::wrap;
use robotc_models::inverse_geometric::{ClosedForm, Problem, Request, Solutions, StepSolve, pieper::pieper, problem};

const INPUTS: [[&str; 4]; 3] = [["SX", "NX", "AX", "PX"], ["SY", "NY", "AY", "PY"], ["SZ", "NZ", "AZ", "PZ"]];

struct Case {
    robot: Robot,
    problem: Problem,
    model: ClosedForm,
    params: HashMap<String, f64>,
    /// The path's elementary matrices at q = 0 and the index of their unknown.
    factors: Vec<(Matrix4<f64>, Option<usize>)>,
}

fn case(robot: Robot, rng: &mut Rng) -> Case {
    let problem = problem(&robot, &Request::default()).expect("a problem");
    let model = pieper(&problem).unwrap_or_else(|r| panic!("{}: {r}", robot.name));
    let params = symbol_values(&robot, rng);
    let mut at_zero = params.clone();
    for u in &problem.unknowns {
        at_zero.insert(u.name.clone(), 0.0);
    }
    let factors = robot
        .path_to_base(problem.terminal as usize)
        .iter()
        .rev()
        .skip(1)
        .map(|&j| {
            let f = robot.frame(j).unwrap();
            let index = f.joint.as_ref().and_then(|v| problem.unknowns.iter().position(|u| u.name == v.q));
            (elementary(&robot, j, &at_zero), index)
        })
        .collect();
    Case { robot, problem, model, params, factors }
}

impl Case {
    fn values(&self, q: &[f64]) -> HashMap<String, f64> {
        let mut v = self.params.clone();
        for (u, &x) in self.problem.unknowns.iter().zip(q) {
            v.insert(u.name.clone(), x);
        }
        v
    }

    /// 0Tn(q) by the plain product of elementary matrices.
    fn pose(&self, q: &[f64]) -> Matrix4<f64> {
        plain_0tj(&self.robot, self.problem.terminal as usize, &self.values(q))
    }

    /// 0Tn(q) for the numeric search, in plain arrays: the elementary matrices at q = 0,
    /// times Rot(z, qj) or Trans(z, qj) (the joint variable enters θ or r as q + offset).
    fn fast_pose(&self, q: &[f64]) -> [[f64; 4]; 3] {
        let mut t = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
        for (k, index) in &self.factors {
            // t ← t·k
            let mut n = [[0.0; 4]; 3];
            for r in 0..3 {
                for s in 0..4 {
                    n[r][s] = (0..3).map(|i| t[r][i] * k[(i, s)]).sum::<f64>() + if s == 3 { t[r][3] } else { 0.0 };
                }
            }
            t = n;
            if let Some(i) = *index {
                let x = q[i];
                for row in &mut t {
                    if self.problem.unknowns[i].prismatic {
                        row[3] += row[2] * x;
                    } else {
                        let (sn, cs) = x.sin_cos();
                        let (a, b) = (row[0], row[1]);
                        row[0] = a * cs + b * sn;
                        row[1] = -a * sn + b * cs;
                    }
                }
            }
        }
        t
    }

    fn solve(&self, pose: &Matrix4<f64>) -> Solutions {
        let g = &self.model.graph;
        let by_name: HashMap<&str, f64> =
            (0..3).flat_map(|r| (0..4).map(move |s| (r, s))).map(|(r, s)| (INPUTS[r][s], pose[(r, s)])).collect();
        self.model
            .solve(&|s| {
                let name = g.symbol_info(s).name.as_str();
                by_name.get(name).copied().or_else(|| self.params.get(name).copied())
            })
            .expect("evaluation")
    }

    fn same(&self, a: &[f64], b: &[f64], tol: f64) -> bool {
        a.iter().zip(b).zip(&self.problem.unknowns).all(|((x, y), u)| {
            let d = if u.prismatic { x - y } else { wrap(x - y) };
            d.abs() <= tol
        })
    }

    fn random_q(&self, rng: &mut Rng) -> Vec<f64> {
        self.problem
            .unknowns
            .iter()
            .map(|u| if u.prismatic { rng.range(-1.0, 1.0) } else { rng.range(-PI, PI) })
            .collect()
    }

    /// Checks `poses` random poses; returns the solution counts.
    fn check(&self, rng: &mut Rng, poses: usize, dense: bool) -> Vec<usize> {
        let mut counts = Vec::new();
        for _ in 0..poses {
            let q = self.random_q(rng);
            let pose = self.pose(&q);
            let out = self.solve(&pose);
            for s in &out.solutions {
                let p = self.pose(&s.values);
                let err = (p - pose).abs().max();
                assert!(err < 1e-9, "{}: solution {:?} misses the pose of {q:?} by {err:e}", self.robot.name, s.values);
                assert!(s.free.is_empty(), "{}: a family at a generic pose", self.robot.name);
            }
            assert!(
                out.solutions.iter().any(|s| self.same(&s.values, &q, 1e-7)),
                "{}: q = {q:?} is not among {:?}",
                self.robot.name,
                out.solutions
            );
            if dense {
                for found in dense_search(self, &pose, rng) {
                    assert!(
                        out.solutions.iter().any(|s| self.same(&s.values, &found, 1e-6)),
                        "{}: the numeric search finds {found:?}, the model gives {:?}",
                        self.robot.name,
                        out.solutions
                    );
                }
            }
            counts.push(out.solutions.len());
        }
        counts
    }
}

/// Every configuration Gauss–Newton (damped normal equations) converges to from 300 random
/// starts.
fn dense_search(c: &Case, pose: &Matrix4<f64>, rng: &mut Rng) -> Vec<Vec<f64>> {
    assert_eq!(c.problem.unknowns.len(), 6);
    let residual = |q: &[f64]| {
        let p = c.fast_pose(q);
        SVector::<f64, 12>::from_iterator(
            (0..3).flat_map(|r| (0..4).map(move |s| (r, s))).map(|(r, s)| p[r][s] - pose[(r, s)]),
        )
    };
    let mut found: Vec<Vec<f64>> = Vec::new();
    for _ in 0..300 {
        let mut q = c.random_q(rng);
        for (x, u) in q.iter_mut().zip(&c.problem.unknowns) {
            if u.prismatic {
                *x *= 3.0;
            }
        }
        let mut ok = false;
        for it in 0..40 {
            let r = residual(&q);
            if r.norm() < 1e-13 {
                ok = true;
                break;
            }
            if it >= 20 && r.norm() > 1e-2 {
                break;
            }
            let mut j = SMatrix::<f64, 12, 6>::zeros();
            for k in 0..6 {
                let mut qp = q.clone();
                qp[k] += 1e-7;
                j.set_column(k, &((residual(&qp) - r) / 1e-7));
            }
            let n = j.transpose() * j + SMatrix::<f64, 6, 6>::identity() * 1e-12;
            let Some(step) = n.lu().solve(&(j.transpose() * r)) else { break };
            for k in 0..6 {
                q[k] -= step[k].clamp(-0.5, 0.5);
            }
        }
        if ok && !found.iter().any(|f| c.same(f, &q, 1e-6)) {
            found.push(q);
        }
    }
    found
}

fn file(path: &str) -> Robot {
    robot(path)
}

#[test]
fn industrial_arms_with_a_spherical_wrist_have_eight_solutions() {
    let mut rng = Rng(11);
    for path in ["std/robots/rx90.symo", "std/robots/puma560.symo", "examples/rx90.symo"] {
        let c = case(file(path), &mut rng);
        assert_eq!(c.model.generic_count(), 8, "{path}");
        let counts = c.check(&mut rng, 20, false);
        assert!(counts.iter().all(|&n| n == 8), "{path}: {counts:?}");
    }
}

#[test]
fn stanford_matches_the_numeric_search() {
    let mut rng = Rng(12);
    let c = case(file("std/robots/stanford.symo"), &mut rng);
    let counts = c.check(&mut rng, 4, true);
    assert!(counts.iter().all(|&n| n == 8), "{counts:?}");
}

/// The Fanuc's shoulder offset d2 makes the reach behind the first axis differ from the reach
/// in front: 4 or 8 real solutions, as the numeric search finds.
#[test]
fn fanuc_matches_the_numeric_search() {
    let mut rng = Rng(17);
    let c = case(file("std/robots/fanuc_am100ib.symo"), &mut rng);
    assert_eq!(c.model.generic_count(), 8);
    c.check(&mut rng, 4, true);
}

/// Closed-loop robots: the IGM of the direct path (2.3.8), its passive joints unknowns like
/// the others; the loop solution is appended elsewhere.
#[test]
fn the_direct_path_of_closed_loop_robots_matches_the_numeric_search() {
    let mut rng = Rng(21);
    for path in ["std/robots/sr400.symo", "std/robots/akr3000.symo"] {
        let c = case(file(path), &mut rng);
        assert_eq!(c.model.generic_count(), 8, "{path}");
        c.check(&mut rng, 2, true);
    }
}

/// A 6R with random α, d, r and a spherical joint at `first`, `first` + 1, `first` + 2: the
/// axes meet when d(first+1) = r(first+1) = d(first+2) = 0.
fn spherical_arm(rng: &mut Rng, first: usize) -> Robot {
    let mut text = format!("robot Gen{first} {{\n");
    for j in 1..=6 {
        let on = if j == 1 { "base".to_string() } else { format!("j{}", j - 1) };
        let alpha = if j == 1 { 0.0 } else { rng.range(0.3, 2.8) };
        let mut d = if j == 1 { 0.0 } else { rng.range(-0.8, 0.8) };
        let mut r = rng.range(-0.8, 0.8);
        if j == first + 1 {
            (d, r) = (0.0, 0.0);
        }
        if j == first + 2 {
            d = 0.0;
        }
        text.push_str(&format!("    joint j{j} revolute on {on} {{ alpha = {alpha}, d = {d}, r = {r} }}\n"));
    }
    text.push('}');
    robots_of_text("gen.symo", text).remove(0)
}

#[test]
fn general_arms_with_a_spherical_joint_anywhere_match_the_numeric_search() {
    let mut rng = Rng(13);
    for first in [4, 1, 2, 3] {
        for _ in 0..2 {
            let robot = spherical_arm(&mut rng, first);
            let c = case(robot, &mut rng);
            assert_eq!(c.model.generic_count(), 8, "spherical joint at {first}");
            c.check(&mut rng, 2, true);
        }
    }
}

/// Arms of random α, d, r whose first three joints are `kinds` (R or P), with a spherical
/// wrist: the prismatic joint in the middle (RPR, RPP: a cylindrical arm), first (PRR, solved
/// by the reversed chain), or first and third (PRP: the quartic in r3, type 5 of table 2.2).
#[test]
fn arms_with_prismatic_joints_and_a_spherical_wrist_match_the_numeric_search() {
    let mut rng = Rng(20);
    for kinds in ["RPR", "RPP", "PRR", "RRP", "PRP"] {
        let mut text = format!("robot Arm{kinds} {{\n");
        for j in 1..=6 {
            let on = if j == 1 { "base".to_string() } else { format!("j{}", j - 1) };
            let prismatic = j <= 3 && kinds.as_bytes()[j - 1] == b'P';
            let alpha = if j == 1 { 0.0 } else { rng.range(0.3, 2.8) };
            let d = if j == 1 || j >= 5 { 0.0 } else { rng.range(-0.8, 0.8) };
            let r = if j == 5 { 0.0 } else { rng.range(-0.8, 0.8) };
            let (kind, fixed) =
                if prismatic { ("prismatic", format!("theta = {r}")) } else { ("revolute", format!("r = {r}")) };
            text.push_str(&format!("    joint j{j} {kind} on {on} {{ alpha = {alpha}, d = {d}, {fixed} }}\n"));
        }
        text.push('}');
        let c = case(robots_of_text("arm.symo", text).remove(0), &mut rng);
        assert!(c.model.generic_count() >= 4, "{kinds}: {}", c.model.generic_count());
        c.check(&mut rng, 2, true);
    }
}

#[test]
fn three_prismatic_joints() {
    let mut rng = Rng(14);
    let mut text = "robot PRPRPR {\n".to_string();
    for j in 1..=6 {
        let on = if j == 1 { "base".to_string() } else { format!("j{}", j - 1) };
        let kind = if j % 2 == 1 { "prismatic" } else { "revolute" };
        let (alpha, d, r) = (rng.range(0.3, 2.8), rng.range(-0.8, 0.8), rng.range(-0.8, 0.8));
        let fixed = if kind == "prismatic" { format!("theta = {r}") } else { format!("r = {r}") };
        text.push_str(&format!("    joint j{j} {kind} on {on} {{ alpha = {alpha}, d = {d}, {fixed} }}\n"));
    }
    text.push('}');
    let robot = robots_of_text("pr.symo", text).remove(0);
    assert_eq!(robot.frames.iter().filter(|f| f.sigma == Sigma::Prismatic).count(), 3);
    let c = case(robot, &mut rng);
    assert_eq!(c.model.generic_count(), 2);
    c.check(&mut rng, 3, true);
}

#[test]
fn a_singular_wrist_is_a_family() {
    let mut rng = Rng(15);
    let c = case(file("std/robots/rx90.symo"), &mut rng);
    for _ in 0..5 {
        let mut q = c.random_q(&mut rng);
        q[4] = 0.0;
        let pose = c.pose(&q);
        let out = c.solve(&pose);
        assert!(!out.solutions.is_empty());
        // the position solutions whose wrist is singular are families in t4
        let families: Vec<_> = out.solutions.iter().filter(|s| s.values[4].abs() < 1e-9).collect();
        assert!(!families.is_empty(), "{:?}", out.solutions);
        for s in &out.solutions {
            let singular = s.values[4].abs() < 1e-9;
            assert_eq!(s.free, if singular { vec![3] } else { vec![] }, "{:?}", out.solutions);
            let err = (c.pose(&s.values) - pose).abs().max();
            assert!(err < 1e-9, "{err:e}");
        }
        assert!(families.iter().any(|s| c.same(&s.values[..3], &q[..3], 1e-7)));
    }
}

#[test]
fn a_pose_out_of_reach_has_no_solution_and_a_reason() {
    let mut rng = Rng(16);
    let c = case(file("std/robots/rx90.symo"), &mut rng);
    let mut pose = c.pose(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
    pose[(0, 3)] += 5.0;
    let out = c.solve(&pose);
    assert!(out.solutions.is_empty());
    assert!(out.reason().is_some_and(|r| r.contains("type 3")), "{:?}", out.reason());
}

/// The UR5 (three parallel axes, no point where three meet) and a general 6R: refused, with
/// the general method as the hint.
#[test]
fn robots_without_the_structure_are_refused_with_a_hint() {
    let mut rng = Rng(18);
    let general = spherical_arm(&mut rng, 0);
    for robot in [file("std/robots/ur5.symo"), general] {
        let p = problem(&robot, &Request::default()).expect("a problem");
        let r = pieper(&p).expect_err(&robot.name);
        assert!(r.obstacle.contains("no three intersecting revolute axes"), "{}: {r}", robot.name);
        assert!(r.hint.as_deref().is_some_and(|h| h.contains("--model rag")), "{}: {r}", robot.name);
    }
}

/// The centre of the RX-90's wrist on the first axis (P = (0, 0, z), the wrist centre is the
/// origin of frame 6): t1 is free, every solution of the family reproduces the pose.
#[test]
fn the_centre_on_the_first_axis_is_a_family_in_t1() {
    let mut rng = Rng(19);
    let c = case(file("std/robots/rx90.symo"), &mut rng);
    for _ in 0..5 {
        let mut pose = c.pose(&c.random_q(&mut rng));
        pose[(0, 3)] = 0.0;
        pose[(1, 3)] = 0.0;
        pose[(2, 3)] = rng.range(-0.6, 0.6);
        let out = c.solve(&pose);
        assert!(!out.solutions.is_empty(), "{:?}", out.reason());
        for s in &out.solutions {
            assert_eq!(s.free.first(), Some(&0), "{:?}", out.solutions);
            let err = (c.pose(&s.values) - pose).abs().max();
            assert!(err < 1e-9, "{err:e}");
        }
    }
}

/// An arm whose first two axes meet at a random angle α2 (d2 = 0, not 90°), a random third
/// joint and a spherical wrist of orthogonal axes (every orientation reachable, so the first
/// joint is free when the centre is on its axis): with the wrist centre on the first axis (q2, q3 found by Newton
/// on the centre's x, y in frame 0) the solutions are families in t1 that reproduce the pose
/// to 1e-9, the original q2, q3 among them.
#[test]
fn the_shoulder_singularity_of_oblique_first_axes_is_a_family() {
    let mut rng = Rng(22);
    let mut arms = 0;
    for arm in 0..6 {
        let mut text = format!("robot Oblique{arm} {{\n");
        for j in 1..=6 {
            let on = if j == 1 { "base".to_string() } else { format!("j{}", j - 1) };
            let alpha = match j {
                1 => 0.0,
                5 | 6 => std::f64::consts::FRAC_PI_2,
                _ => rng.range(0.3, 2.8),
            };
            let d = if j <= 2 || j >= 5 { 0.0 } else { rng.range(-0.8, 0.8) };
            let r = if j == 5 { 0.0 } else { rng.range(-0.8, 0.8) };
            text.push_str(&format!("    joint j{j} revolute on {on} {{ alpha = {alpha}, d = {d}, r = {r} }}\n"));
        }
        text.push('}');
        let c = case(robots_of_text("oblique.symo", text).remove(0), &mut rng);
        let mut checked = 0;
        for _ in 0..20 {
            let mut q = c.random_q(&mut rng);
            if !centre_on_the_first_axis(&c, &mut q) {
                continue;
            }
            let pose = c.pose(&q);
            let out = c.solve(&pose);
            assert!(!out.solutions.is_empty(), "arm {arm}: {:?}", out.reason());
            for s in &out.solutions {
                assert_eq!(s.free.first(), Some(&0), "arm {arm}: {:?}", out.solutions);
                let err = (c.pose(&s.values) - pose).abs().max();
                assert!(err < 1e-9, "arm {arm}: {:?} misses the pose by {err:e}", s.values);
            }
            assert!(
                out.solutions.iter().any(|s| c.same(&s.values[1..3], &q[1..3], 1e-7)),
                "arm {arm}: {q:?} not among {:?}",
                out.solutions
            );
            checked += 1;
        }
        // some arms cannot bring the centre onto the first axis (an offset too long)
        arms += usize::from(checked >= 3);
    }
    assert!(arms >= 3, "only {arms} arms reach the shoulder singularity");
}

/// Moves q2, q3 so that the wrist centre (the origin of frame 4) is on the first axis; false
/// when Newton does not get there.
fn centre_on_the_first_axis(c: &Case, q: &mut [f64]) -> bool {
    let xy = |q: &[f64]| {
        let t = plain_0tj(&c.robot, 4, &c.values(q));
        [t[(0, 3)], t[(1, 3)]]
    };
    for _ in 0..60 {
        let f = xy(q);
        if f[0].hypot(f[1]) < 1e-14 {
            return true;
        }
        let mut j = [[0.0; 2]; 2];
        for k in 0..2 {
            let mut qp = q.to_vec();
            qp[k + 1] += 1e-7;
            let fp = xy(&qp);
            j[0][k] = (fp[0] - f[0]) / 1e-7;
            j[1][k] = (fp[1] - f[1]) / 1e-7;
        }
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det.abs() < 1e-12 {
            return false;
        }
        q[1] -= ((j[1][1] * f[0] - j[0][1] * f[1]) / det).clamp(-0.3, 0.3);
        q[2] -= ((j[0][0] * f[1] - j[1][0] * f[0]) / det).clamp(-0.3, 0.3);
    }
    xy(q)[0].hypot(xy(q)[1]) < 1e-14
}

/// A general arm with a spherical wrist (the quartic of table 2.2, type 6) at a pose where two
/// position solutions merge (q3 moved by Newton until the Jacobian of the wrist centre in
/// q1, q2, q3 is singular): the quartic has a double root there, which is one solution, not two
/// a few 1e-9 apart; every solution reproduces the pose.
#[test]
fn a_double_root_of_the_quartic_is_one_solution() {
    let mut rng = Rng(23);
    let mut checked = 0;
    for _ in 0..4 {
        let c = case(spherical_arm(&mut rng, 4), &mut rng);
        assert!(c.model.steps.iter().any(|s| matches!(s.solve, StepSolve::Roots(_))), "{}", c.robot.name);
        for _ in 0..5 {
            let mut q = c.random_q(&mut rng);
            if !singular_position(&c, &mut q) {
                continue;
            }
            let pose = c.pose(&q);
            let out = c.solve(&pose);
            for s in &out.solutions {
                let err = (c.pose(&s.values) - pose).abs().max();
                assert!(err < 1e-9, "{:?} misses the pose by {err:e}", s.values);
            }
            let near = out.solutions.iter().filter(|s| c.same(&s.values, &q, 1e-6)).count();
            assert_eq!(near, 1, "q = {q:?}: {:?}", out.solutions);
            checked += 1;
        }
    }
    assert!(checked >= 5, "only {checked} singular poses");
}

/// The wrist centre (the origin of frame 4) in frame 0.
fn centre(c: &Case, q: &[f64]) -> [f64; 3] {
    let t = plain_0tj(&c.robot, 4, &c.values(q));
    [t[(0, 3)], t[(1, 3)], t[(2, 3)]]
}

/// det ∂centre/∂(q1, q2, q3): the columns zk × (centre − ok), zk and ok the axis and origin
/// of frame k.
fn position_jacobian_det(c: &Case, q: &[f64]) -> f64 {
    let p = nalgebra::Vector3::from(centre(c, q));
    let columns: Vec<nalgebra::Vector3<f64>> = (1..=3)
        .map(|k| {
            let t = plain_0tj(&c.robot, k, &c.values(q));
            let z = nalgebra::Vector3::new(t[(0, 2)], t[(1, 2)], t[(2, 2)]);
            let o = nalgebra::Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]);
            z.cross(&(p - o))
        })
        .collect();
    nalgebra::Matrix3::from_columns(&columns).determinant()
}

/// Moves q3 (secant steps) until the position Jacobian is singular; false when it does not
/// converge.
fn singular_position(c: &Case, q: &mut [f64]) -> bool {
    let (mut a, mut b) = (q[2], q[2] + 0.1);
    let f = |x: f64| {
        let mut p = q.to_vec();
        p[2] = x;
        position_jacobian_det(c, &p)
    };
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..60 {
        if fb.abs() < 1e-15 {
            q[2] = b;
            return true;
        }
        if fb == fa {
            return false;
        }
        let next = b - fb * (b - a) / (fb - fa);
        (a, fa, b) = (b, fb, next.clamp(b - 0.5, b + 0.5));
        fb = f(b);
    }
    false
}
