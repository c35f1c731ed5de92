//! The general method (Raghavan–Roth).
//!
//! - `the_general_method_cases`: the cases of `tests/fixtures/igm/rag.txt` (format in its
//!   header): the numeric method (`ragn`) against an independent dense numeric search
//!   (`robotc_reference::Model::igm_search`) for random general 6R robots and the 6-DOF robots
//!   of `std/robots` and `examples`, at random reachable poses (U0 of a random q): every solution
//!   reproduces the pose to 1e-9, q is among them, every solution of the dense search is among
//!   them, the count is the robot's; a pose out of reach has none and a reason; the refusals.
//! - `the_symbolic_listing_agrees_with_the_numeric_method`: the symbolic listing (`rag`)
//!   evaluated against the numeric method's matrices.
//! - `the_characteristic_polynomial_gives_the_first_joint`: `rag --stop 15` in numbers: the
//!   values of the first variable from det Σ (A1-15) or det C (A1-18) are those of the
//!   solutions of `ragn` and of the dense search; the remaining factor vanishes there; its
//!   degree is 16 for a general 6R (det Σ of degree 24, (1 + x1²)⁴ split off), ≤ 16 otherwise.
//! - `the_reduced_system_of_a1_18`: the robots whose D(θ1) has at most six independent columns:
//!   C(x1) X1R vanishes at every solution and not elsewhere; every solution of the route's
//!   back-substitution reproduces the pose and is one of `ragn`'s, and it finds them all (the
//!   UR5, RX-90, PUMA 560; some of the Gantry's, whose wrist ends the chain).

mod common;

use common::*;

use std::collections::HashMap;

use robotc_ir::Robot;
use robotc_models::inverse_geometric::general::{self, REPRODUCED};
use robotc_models::inverse_geometric::solve::wrap;
use robotc_models::inverse_geometric::{Problem, Refusal, Request, problem};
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
    values: HashMap<String, f64>,
}

fn case(robot: Robot, rng: &mut Rng) -> Result<Case, Refusal> {
    let problem = problem(&robot, &Request::default())?;
    let values = symbol_values(&robot, rng);
    Ok(Case { robot, problem, values })
}

fn distance(a: &[f64], b: &[f64], prismatic: &[bool]) -> f64 {
    a.iter()
        .zip(b)
        .zip(prismatic)
        .map(|((x, y), &p)| if p { (x - y).abs() } else { wrap(x - y).abs() })
        .fold(0.0, f64::max)
}

/// The failures of `poses` random reachable poses (and their counts, with the dense search's).
fn check(c: &Case, poses: usize, rng: &mut Rng, starts: usize, failures: &mut Vec<String>) -> Vec<(usize, usize)> {
    let values = |s: &str| c.values.get(s).copied();
    let name = &c.robot.name;
    let prismatic: Vec<bool> = c.problem.unknowns.iter().map(|u| u.prismatic).collect();
    let qs: Vec<Vec<f64>> = (0..poses)
        .map(|_| prismatic.iter().map(|&p| if p { rng.range(-1.0, 1.0) } else { rng.range(-3.1, 3.1) }).collect())
        .collect();
    let mut targets: Vec<[[f64; 4]; 3]> = qs.iter().map(|q| c.problem.u0_at(q, &values).unwrap()).collect();
    let bounded = prismatic.iter().all(|p| !p);
    if bounded {
        let mut far = targets[0];
        far[0][3] += 1000.0;
        targets.push(far);
    }
    let answers = match general::solve_numeric(&c.problem, &targets, &values) {
        Ok(a) => a,
        Err(r) => {
            failures.push(format!("{name}: refused: {r}"));
            return Vec::new();
        }
    };
    if bounded {
        let far = answers.last().unwrap();
        if !far.solutions.is_empty() || far.reason().is_none() {
            failures.push(format!("{name}: a pose out of reach gives {:?}", far.solutions));
        }
    }
    let model = Model::from_robot(&c.robot, &|s| values(s).or(Some(1.0))).unwrap();
    let mut counts = Vec::new();
    for (k, (q, target)) in qs.iter().zip(&targets).enumerate() {
        let sols: Vec<&Vec<f64>> = answers[k].solutions.iter().map(|s| &s.values).collect();
        for s in &sols {
            let u0 = c.problem.u0_at(s, &values).unwrap();
            let err = (0..12).map(|i| (u0[i / 4][i % 4] - target[i / 4][i % 4]).abs()).fold(0.0, f64::max);
            if err > REPRODUCED || !s.iter().all(|v| v.is_finite()) {
                failures.push(format!("{name}: solution {s:?} misses the pose by {err:e}"));
            }
        }
        if !sols.iter().any(|s| distance(s, q, &prismatic) <= 1e-7) {
            failures.push(format!("{name}: q = {q:?} is not among {sols:?}"));
        }
        // the same pose as 0Tn of the plain model (U0 differs from it by the constant Z and E)
        let t = model.transform(q, c.problem.terminal as usize);
        let search = Search { starts, seed: 0x5EED + k as u64, reach: 2.0 };
        let dense = model.igm_search(c.problem.terminal as usize, &t, &search);
        for d in &dense {
            if !sols.iter().any(|s| distance(s, d, &prismatic) <= 1e-6) {
                failures.push(format!("{name}: the dense search finds {d:?}, the general method only {sols:?}"));
            }
        }
        counts.push((sols.len(), dense.len()));
    }
    counts
}

/// The cases of `tests/fixtures/igm/rag.txt` (its header gives the format).
#[test]
fn the_general_method_cases() {
    let text = std::fs::read_to_string(workspace().join("tests/fixtures/igm/rag.txt")).unwrap();
    let mut failures: Vec<String> = Vec::new();
    let mut cases = 0;
    for (line, raw) in text.lines().enumerate() {
        let content = raw.split('#').next().unwrap().trim();
        if content.is_empty() {
            continue;
        }
        cases += 1;
        let words: Vec<&str> = content.split_whitespace().collect();
        let option = |key: &str| words.iter().find_map(|w| w.strip_prefix(&format!("{key}=")));
        let mut rng = Rng(0x6A09_E667_F3BC_C908 ^ (line as u64 + 1));
        let robot = if words[0] == "random6r" {
            general_6r(&mut Rng(words[1].parse::<u64>().unwrap() * 0x9E37_79B9 + 7), &format!("Random6R{}", words[1]))
        } else {
            robots_of(&workspace().join(words[0]))
                .into_iter()
                .find(|r| r.name == words[1])
                .unwrap_or_else(|| panic!("line {}: no robot {}", line + 1, words[1]))
        };
        let poses: usize = option("poses").map_or(3, |v| v.parse().unwrap());
        let starts: usize = option("starts").map_or(200, |v| v.parse().unwrap());
        let mut c = match case(robot, &mut rng) {
            Ok(c) => c,
            Err(r) => {
                match option("refused") {
                    Some(want) if r.to_string().contains(&want.replace('_', " ")) => {}
                    _ => failures.push(format!("line {}: the problem is refused: {r}", line + 1)),
                }
                continue;
            }
        };
        if let Some(p) = option("unset") {
            c.values.remove(p);
        }
        if let Some(want) = option("refused") {
            let values = |s: &str| c.values.get(s).copied();
            let pose = [[1.0, 0.0, 0.0, 0.5], [0.0, 1.0, 0.0, 0.1], [0.0, 0.0, 1.0, 0.2]];
            match general::solve_numeric(&c.problem, &[pose], &values) {
                Err(r) if r.to_string().contains(&want.replace('_', " ")) => {}
                other => failures.push(format!("line {}: expected a refusal with `{want}`, got {other:?}", line + 1)),
            }
            continue;
        }
        let before = failures.len();
        let counts = check(&c, poses, &mut rng, starts, &mut failures);
        let ours: Vec<usize> = counts.iter().map(|c| c.0).collect();
        if let Some(n) = option("count") {
            let n: usize = n.parse().unwrap();
            if ours.iter().any(|&k| k != n) {
                failures.push(format!("line {}: {ours:?} solutions per pose, expected {n}", line + 1));
            }
        }
        if let Some(n) = option("max") {
            let n: usize = n.parse().unwrap();
            let most = counts.iter().map(|c| c.1).max().unwrap_or(0);
            if ours.iter().any(|&k| k > n || k % 2 == 1) || ours.iter().max() < Some(&most) {
                failures.push(format!("line {}: counts {counts:?} (ours, dense search), at most {n}", line + 1));
            }
        }
        if failures.len() > before {
            failures.insert(before, format!("line {}: {content}", line + 1));
        }
        eprintln!("line {}: {} counts (ours, dense) {counts:?}", line + 1, c.robot.name);
    }
    assert!(cases >= 10, "{cases} cases");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

/// The symbolic listing (`rag`, stop (A1-13)) evaluated at a random configuration against the
/// numeric method's matrices at the same pose: A and B of (A1-4) agree entry by entry; E(x1) of
/// (A1-8) annihilates X2 of the configuration and spans the same rows as the numeric D(q1)·T;
/// where D has at most six independent columns (the UR5), C(x1) of (A1-18) annihilates the
/// grouped XR of the configuration and is regular away from it, Σ is not given, and det C of
/// (A1-15) is nalgebra's determinant of C and vanishes at the configuration; elsewhere (A1-15)
/// is refused as a listing.
#[test]
fn the_symbolic_listing_agrees_with_the_numeric_method() {
    use robotc_models::inverse_geometric::general::{Stop, general_listing, matrices};
    let mut rng = Rng(0x3C6E_F372_FE94_F82B);
    let robots = vec![
        robot("std/robots/rx90.symo"),
        robot("std/robots/stanford.symo"),
        robot("std/robots/ur5.symo"),
        general_6r(&mut rng, "G6RS"),
    ];
    let mut reductions = 0;
    let mut eighteen = 0;
    for r in robots {
        let c = case(r, &mut rng).unwrap();
        let values = |s: &str| c.values.get(s).copied();
        let prismatic: Vec<bool> = c.problem.unknowns.iter().map(|u| u.prismatic).collect();
        let q: Vec<f64> =
            prismatic.iter().map(|&p| if p { rng.range(-1.0, 1.0) } else { rng.range(-3.0, 3.0) }).collect();
        let u0 = c.problem.u0_at(&q, &values).unwrap();
        let mut named: HashMap<String, f64> = c.values.clone();
        for (k, u) in c.problem.unknowns.iter().enumerate() {
            named.insert(u.name.clone(), q[k]);
        }
        for (r, row) in robotc_models::inverse_geometric::problem::POSE_INPUTS.iter().enumerate() {
            for (s, name) in row.iter().enumerate() {
                named.insert(name.to_string(), u0[r][s]);
            }
        }
        let run = |stop| -> HashMap<String, f64> {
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
                assert!(
                    (s - num.a[(i, j)]).abs() <= 1e-10 * scale,
                    "{name}: A{}{} = {s} vs {}",
                    i + 1,
                    j + 1,
                    num.a[(i, j)]
                );
            }
            for j in 0..8 {
                let s = out[&format!("B{}{}", i + 1, j + 1)];
                assert!(
                    (s - num.b[(i, j)]).abs() <= 1e-10 * scale,
                    "{name}: B{}{} = {s} vs {}",
                    i + 1,
                    j + 1,
                    num.b[(i, j)]
                );
            }
        }
        // (A1-17): A X1 = AR X1R where A has dependent columns (UR5)
        let reduced = (1..=9).take_while(|k| out.contains_key(&format!("X1R_{k}"))).count();
        for i in 1..=14 {
            let full: f64 = (1..=9).map(|j| out[&format!("A{i}{j}")] * out[&format!("X1_{j}")]).sum();
            let grouped: f64 = (1..=reduced).map(|k| out[&format!("AR{i}{k}")] * out[&format!("X1R_{k}")]).sum();
            assert!(
                reduced == 0 || (full - grouped).abs() <= 1e-10 * scale,
                "{name}: row {i} of A X1 = {full}, AR X1R = {grouped}"
            );
        }
        reductions += usize::from(reduced > 0);
        // E(x1) X2 = 0 at the configuration; its rows span those of D T
        let x = |k: usize| if prismatic[order[k]] { q[order[k]] } else { (q[order[k]] / 2.0).tan() };
        let (x1, x2, x3) = (x(0), x(1), x(2));
        let m = num.d.nrows();
        let e = nalgebra::DMatrix::from_fn(m, 9, |i, j| {
            (0..3).map(|k| out[&format!("E{k}_{}_{}", i + 1, j + 1)] * x1.powi(k)).sum::<f64>()
        });
        let x2v = nalgebra::DVector::from_fn(9, |k, _| x2.powi(2 - (k / 3) as i32) * x3.powi(2 - (k % 3) as i32));
        let residual = (&e * &x2v).amax();
        assert!(residual <= 1e-8 * (1.0 + e.amax()) * (1.0 + x2v.amax()), "{name}: E X2 = {residual:e}");
        assert!(e.amax() > 1e-6, "{name}: E vanishes");
        let t =
            robotc_models::inverse_geometric::general::numeric::x1_of_x2((prismatic[order[1]], prismatic[order[2]]));
        let dt = &num.d * t;
        let rank = |m: &nalgebra::DMatrix<f64>| {
            let s = m.singular_values();
            s.iter().filter(|&&v| v > 1e-8 * s.max()).count()
        };
        let stacked = nalgebra::DMatrix::from_fn(2 * m, 9, |i, j| if i < m { e[(i, j)] } else { dt[(i - m, j)] });
        assert_eq!(rank(&stacked), rank(&dt), "{name}: E and D·T span different rows");
        // (A1-18): C(x1) XR = 0 at the configuration, C regular elsewhere; then Σ is not given
        let a = (1..=9).take_while(|b| out.contains_key(&format!("XR{b}"))).count();
        if a > 0 {
            let xr = nalgebra::DVector::from_fn(a, |b, _| out[&format!("XR{}", b + 1)]);
            let c_at = |x: f64| {
                nalgebra::DMatrix::from_fn(a, a, |i, j| {
                    (0..3).map(|k| out[&format!("C{k}_{}_{}", i + 1, j + 1)] * x.powi(k)).sum::<f64>()
                })
            };
            let c = c_at(x1);
            let residual = (&c * &xr).amax();
            assert!(residual <= 1e-8 * (1.0 + c.amax()) * (1.0 + xr.amax()), "{name}: C XR = {residual:e}");
            let away = c_at(x1 + 0.5).singular_values();
            assert!(away.min() > 1e-8 * away.max(), "{name}: C(x1) is singular away from the root");
            assert!(!out.keys().any(|n| n.starts_with("SIG")), "{name}: Σ is given with (A1-18)");
            // (A1-15) on request: det C(x1) = Σ DETk x1^k, against nalgebra's determinant of C
            // at other points, and zero at the configuration's x1
            let det = run(Stop::A15);
            let degree = (0..).take_while(|k| det.contains_key(&format!("DET{k}"))).count() - 1;
            assert_eq!(degree, 2 * a, "{name}: det C has degree 2a");
            let p = |x: f64| (0..=degree).map(|k| det[&format!("DET{k}")] * x.powi(k as i32)).sum::<f64>();
            for x in [x1 + 0.5, x1 - 0.3, 2.0] {
                let expected = c_at(x).determinant();
                assert!(
                    (p(x) - expected).abs() <= 1e-9 * (1.0 + expected.abs()),
                    "{name}: det C({x}) = {} vs {expected}",
                    p(x)
                );
            }
            let size = (0..=degree).map(|k| det[&format!("DET{k}")].abs() * x1.abs().powi(k as i32)).sum::<f64>();
            assert!(p(x1).abs() <= 1e-9 * size, "{name}: det C(x1) = {:e} at the configuration", p(x1));
            eighteen += 1;
        } else {
            let refused = general_listing(&c.problem, Stop::A15, &Default::default()).unwrap_err();
            assert!(refused.obstacle.contains("12×12"), "{name}: {}", refused.obstacle);
            for k in 0..3 {
                assert!(out.keys().any(|n| n.starts_with(&format!("SIG{k}_"))), "{name}: Σ{k} is missing");
            }
        }
    }
    assert_eq!(reductions, 1, "the UR5's A has dependent columns (A1-17)");
    assert_eq!(eighteen, 1, "the UR5's D has four independent columns (A1-18)");
}

/// The robots of the characteristic polynomial's check: (file, robot, the system it reaches,
/// the degree of the remaining factor: `Some(d)` exactly, `None` at most 16).
const CHARACTERISTIC: [(&str, &str, &str, Option<usize>); 7] = [
    ("tests/fixtures/igm/robots.symo", "General6R", "(A1-15)", Some(16)),
    ("random6r", "1", "(A1-15)", Some(16)),
    ("random6r", "2", "(A1-15)", Some(16)),
    ("std/robots/ur5.symo", "UR5", "(A1-18)", None),
    ("std/robots/rx90.symo", "RX90", "(A1-1", None),
    ("std/robots/puma560.symo", "PUMA560", "(A1-15)", None),
    ("std/robots/fanuc_am100ib.symo", "FanucAM100iB", "(A1-15)", None),
];

fn named_robot(file: &str, name: &str) -> Robot {
    if file == "random6r" {
        return general_6r(&mut Rng(name.parse::<u64>().unwrap() * 0x9E37_79B9 + 7), &format!("Random6R{name}"));
    }
    robots_of(&workspace().join(file)).into_iter().find(|r| r.name == name).unwrap()
}

/// The distinct values of one joint among `solutions`, modulo 2π.
fn distinct(solutions: &[Vec<f64>], k: usize, tolerance: f64) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for s in solutions {
        if !out.iter().any(|v| wrap(v - s[k]).abs() <= tolerance) {
            out.push(wrap(s[k]));
        }
    }
    out
}

#[test]
fn the_characteristic_polynomial_gives_the_first_joint() {
    let mut rng = Rng(0x510E_527F_ADE6_82D1);
    let mut failures = Vec::new();
    for (file, name, system, degree) in CHARACTERISTIC {
        let c = case(named_robot(file, name), &mut rng).unwrap();
        let values = |s: &str| c.values.get(s).copied();
        let model = Model::from_robot(&c.robot, &|s| values(s).or(Some(1.0))).unwrap();
        for pose in 0..2 {
            let q: Vec<f64> = c.problem.unknowns.iter().map(|_| rng.range(-3.0, 3.0)).collect();
            let u0 = c.problem.u0_at(&q, &values).unwrap();
            let ch = general::characteristic(&c.problem, &u0, &values).unwrap();
            let at = format!("{name} pose {pose}");
            if !ch.system.contains(system) {
                failures.push(format!("{at}: {} is not {system}", ch.system));
            }
            let ok = match degree {
                Some(d) => ch.degree() == d && ch.spurious == 4 && ch.order == 12,
                None => ch.degree() <= 16,
            };
            if !ok {
                failures.push(format!(
                    "{at}: degree {} ((1 + x1²)^{}, {}×{})",
                    ch.degree(),
                    ch.spurious,
                    ch.order,
                    ch.order
                ));
            }
            let k = c.problem.unknowns.iter().position(|u| u.name == ch.variable).unwrap();
            let ragn = general::solve_numeric(&c.problem, &[u0], &values).unwrap().remove(0);
            let ours: Vec<Vec<f64>> = ragn.solutions.iter().map(|s| s.values.clone()).collect();
            let want = distinct(&ours, k, 1e-7);
            let near = |v: f64| ch.values.iter().any(|w| wrap(w - v).abs() <= 1e-6);
            if want.len() != ch.values.len() || !want.iter().all(|&v| near(v)) {
                failures.push(format!("{at}: {} = {:?}, ragn has {want:?}", ch.variable, ch.values));
            }
            let t = model.transform(&q, c.problem.terminal as usize);
            let dense =
                model.igm_search(c.problem.terminal as usize, &t, &Search { starts: 100, seed: 0xD15C, reach: 2.0 });
            for d in &dense {
                if !near(d[k]) {
                    failures.push(format!(
                        "{at}: the dense search's {} = {} is not a value {:?}",
                        ch.variable, d[k], ch.values
                    ));
                }
            }
            // the remaining factor vanishes at x1 = tan(θ1/2) of each value, to the rounding of
            // its coefficients (a multiple root, several solutions sharing θ1, has no useful slope)
            let largest = ch.factor.iter().fold(0.0f64, |m, a| m.max(a.abs()));
            for &v in &ch.values {
                let x = (v / 2.0).tan();
                if x.abs() > 1e6 {
                    continue;
                }
                let p = ch.factor.iter().fold(0.0, |p, &a| p * x + a);
                if p.abs() > 1e-9 * largest * x.abs().max(1.0).powi(ch.degree() as i32) {
                    failures.push(format!("{at}: the factor is {p:e} at x1 = {x}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_reduced_system_of_a1_18() {
    let mut rng = Rng(0x1F83_D9AB_FB41_BD6B);
    let cases = [
        ("std/robots/ur5.symo", "UR5"),
        ("std/robots/rx90.symo", "RX90"),
        ("std/robots/puma560.symo", "PUMA560"),
        ("tests/fixtures/igm/robots.symo", "Gantry"),
    ];
    let mut failures = Vec::new();
    let mut found = [0; 4];
    for (robot, (file, name)) in cases.into_iter().enumerate() {
        let c = case(named_robot(file, name), &mut rng).unwrap();
        let values = |s: &str| c.values.get(s).copied();
        let prismatic: Vec<bool> = c.problem.unknowns.iter().map(|u| u.prismatic).collect();
        for pose in 0..2 {
            let random = |rng: &mut Rng| -> Vec<f64> {
                prismatic.iter().map(|&p| if p { rng.range(-1.0, 1.0) } else { rng.range(-3.0, 3.0) }).collect()
            };
            let q = random(&mut rng);
            let u0 = c.problem.u0_at(&q, &values).unwrap();
            let at = format!("{name} pose {pose}");
            let Some(e) = general::Eighteen::of(&c.problem, &u0, &values).unwrap() else {
                failures.push(format!("{at}: (A1-18) is not reached"));
                continue;
            };
            if e.a() > 6 || e.basis()[0] != 9 {
                failures.push(format!("{at}: a = {}, X1R of {:?}", e.a(), e.basis()));
            }
            let ragn = general::solve_numeric(&c.problem, &[u0], &values).unwrap().remove(0);
            for s in ragn.solutions.iter().map(|s| &s.values).chain([&q]) {
                if e.residual(s) > 1e-9 {
                    failures.push(format!("{at}: C X1R = {:e} at the solution {s:?}", e.residual(s)));
                }
            }
            let elsewhere = random(&mut rng);
            if e.residual(&elsewhere) < 1e-6 {
                failures.push(format!("{at}: C X1R = {:e} away from the solutions", e.residual(&elsewhere)));
            }
            let ours = e.solutions();
            for s in &ours {
                let back = c.problem.u0_at(s, &values).unwrap();
                let err = (0..12).map(|i| (back[i / 4][i % 4] - u0[i / 4][i % 4]).abs()).fold(0.0, f64::max);
                if err > REPRODUCED || !ragn.solutions.iter().any(|r| distance(&r.values, s, &prismatic) <= 1e-7) {
                    failures.push(format!("{at}: the (A1-18) solution {s:?} misses the pose by {err:e}"));
                }
            }
            eprintln!("{at}: (A1-18) {} of {} solutions", ours.len(), ragn.solutions.len());
            // every solution, but where the wrist ends the chain (the Gantry): B then has
            // dependent columns and θ4–θ6 from the least-squares Y miss some
            if name != "Gantry" && ours.len() != ragn.solutions.len() {
                failures.push(format!("{at}: (A1-18) gives {} of the {} solutions", ours.len(), ragn.solutions.len()));
            }
            found[robot] += ours.len();
        }
    }
    assert!(found.iter().all(|&n| n > 0), "solutions of the (A1-18) route by robot: {found:?}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
