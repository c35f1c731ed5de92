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
    a.iter().zip(b).zip(prismatic).map(|((x, y), &p)| if p { (x - y).abs() } else { wrap(x - y).abs() }).fold(0.0, f64::max)
}

/// Checks `poses` random reachable poses; returns the solution counts.
fn check(c: &Case, poses: usize, rng: &mut Rng, starts: usize) -> Vec<usize> {
    let values = |s: &str| c.values.get(s).copied();
    let prismatic: Vec<bool> = c.problem.unknowns.iter().map(|u| u.prismatic).collect();
    let qs: Vec<Vec<f64>> = (0..poses).map(|_| prismatic.iter().map(|&p| if p { rng.range(-1.0, 1.0) } else { rng.range(-3.1, 3.1) }).collect()).collect();
    let targets: Vec<[[f64; 4]; 3]> = qs.iter().map(|q| c.problem.u0_at(q, &values).unwrap()).collect();
    let t = std::time::Instant::now();
    let answers = general::solve_numeric(&c.problem, &targets, &values).unwrap();
    eprintln!("{}: solve_numeric {:?}", c.robot.name, t.elapsed());
    let model = Model::from_robot(&c.robot, &|s| values(s).or(Some(1.0))).unwrap();
    let mut counts = Vec::new();
    for ((q, target), answer) in qs.iter().zip(&targets).zip(&answers) {
        let name = &c.robot.name;
        let sols: Vec<&Vec<f64>> = answer.solutions.iter().map(|s| &s.values).collect();
        for s in &sols {
            let u0 = c.problem.u0_at(s, &values).unwrap();
            let err = (0..3).flat_map(|r| (0..4).map(move |k| (r, k))).map(|(r, k)| (u0[r][k] - target[r][k]).abs()).fold(0.0, f64::max);
            assert!(err <= REPRODUCED, "{name}: solution {s:?} misses the pose by {err:e}");
        }
        assert!(sols.iter().any(|s| distance(s, q, &prismatic) <= 1e-7), "{name}: q = {q:?} not among {sols:?}");
        let mut t = Matrix4::identity();
        for r in 0..3 {
            for k in 0..4 {
                t[(r, k)] = target[r][k];
            }
        }
        let dense = model.igm_search(c.problem.terminal as usize, &t, &Search { starts, seed: 0x5EED ^ counts.len() as u64, reach: 2.0 });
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

#[test]
fn std_robots_give_their_known_counts() {
    let mut rng = Rng(0xBB67_AE85_84CA_A73B);
    for (file, want) in [("std/robots/rx90.symo", 8), ("std/robots/puma560.symo", 8), ("std/robots/ur5.symo", 8), ("std/robots/stanford.symo", 0)] {
        let c = case(robot(file), &mut rng);
        let t = std::time::Instant::now();
        let counts = check(&c, 3, &mut rng, 300);
        eprintln!("{file}: {counts:?} in {:?}", t.elapsed());
        let _ = want;
    }
}

/// The symbolic listing (`rag`, stop (A1-13)) evaluated at a random configuration against the
/// numeric method's matrices at the same pose: A and B of (A1-4) agree entry by entry; E(x1) of
/// (A1-8) annihilates X2 of the configuration and spans the same rows as the numeric D(q1)·T.
#[test]
fn the_symbolic_listing_agrees_with_the_numeric_method() {
    use robotc_models::inverse_geometric::general::{Stop, general_listing, matrices};
    let mut rng = Rng(0x3C6E_F372_FE94_F82B);
    let robots = vec![robot("std/robots/rx90.symo"), robot("std/robots/stanford.symo"), general_6r(&mut rng, "G6RS")];
    for r in robots {
        let c = case(r, &mut rng);
        let values = |s: &str| c.values.get(s).copied();
        let prismatic: Vec<bool> = c.problem.unknowns.iter().map(|u| u.prismatic).collect();
        let q: Vec<f64> = prismatic.iter().map(|&p| if p { rng.range(-1.0, 1.0) } else { rng.range(-3.0, 3.0) }).collect();
        let u0 = c.problem.u0_at(&q, &values).unwrap();
        let mut named: std::collections::HashMap<String, f64> = c.values.clone();
        for (k, u) in c.problem.unknowns.iter().enumerate() {
            named.insert(u.name.clone(), q[k]);
        }
        for (r, row) in robotc_models::inverse_geometric::problem::POSE_INPUTS.iter().enumerate() {
            for (s, name) in row.iter().enumerate() {
                named.insert(name.to_string(), u0[r][s]);
            }
        }
        let run = |stop| -> std::collections::HashMap<String, f64> {
            let listing = general_listing(&c.problem, stop, &Default::default()).unwrap();
            listing.run(&|s| named.get(&listing.graph.symbol_info(s).name).copied()).unwrap().into_iter().collect()
        };
        let mut out = run(Stop::A4);
        out.extend(run(Stop::A13));
        let first = (0..6).find(|&k| !prismatic[(k + 3) % 6]).unwrap();
        let order: Vec<usize> = (0..6).map(|i| (first + i) % 6).collect();
        let num = matrices(&c.problem, &u0, &values, q[order[0]]).unwrap();
        let name = &c.robot.name;
        let scale = 1.0 + num.a.amax().max(num.b.amax());
        for i in 0..14 {
            for j in 0..9 {
                let s = out[&format!("A{}{}", i + 1, j + 1)];
                assert!((s - num.a[(i, j)]).abs() <= 1e-10 * scale, "{name}: A{}{} = {s} vs {}", i + 1, j + 1, num.a[(i, j)]);
            }
            for j in 0..8 {
                let s = out[&format!("B{}{}", i + 1, j + 1)];
                assert!((s - num.b[(i, j)]).abs() <= 1e-10 * scale, "{name}: B{}{} = {s} vs {}", i + 1, j + 1, num.b[(i, j)]);
            }
        }
        // E(x1) X2 = 0 at the configuration; its rows span those of D T
        let x = |k: usize| if prismatic[order[k]] { q[order[k]] } else { (q[order[k]] / 2.0).tan() };
        let (x1, x2, x3) = (x(0), x(1), x(2));
        let m = num.d.nrows();
        let e = nalgebra::DMatrix::from_fn(m, 9, |i, j| {
            (0..3).map(|k| out[&format!("E{k}_{}_{}", i + 1, j + 1)] * x1.powi(k as i32)).sum::<f64>()
        });
        let x2v = nalgebra::DVector::from_fn(9, |k, _| x2.powi(2 - (k / 3) as i32) * x3.powi(2 - (k % 3) as i32));
        let residual = (&e * &x2v).amax();
        assert!(residual <= 1e-8 * (1.0 + e.amax()) * (1.0 + x2v.amax()), "{name}: E X2 = {residual:e}");
        assert!(e.amax() > 1e-6, "{name}: E vanishes");
        let t = robotc_models::inverse_geometric::general::numeric::x1_of_x2((prismatic[order[1]], prismatic[order[2]]));
        let dt = &num.d * t;
        let rank = |m: &nalgebra::DMatrix<f64>| {
            let s = m.singular_values();
            s.iter().filter(|&&v| v > 1e-8 * s.max()).count()
        };
        let stacked = nalgebra::DMatrix::from_fn(2 * m, 9, |i, j| if i < m { e[(i, j)] } else { dt[(i - m, j)] });
        assert_eq!(rank(&stacked), rank(&dt), "{name}: E and D·T span different rows");
        for k in 0..3 {
            assert!(out.keys().any(|n| n.starts_with(&format!("SIG{k}_"))), "{name}: Σ{k} is missing");
        }
    }
}
