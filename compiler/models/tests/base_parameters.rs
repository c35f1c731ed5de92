//! The base inertial parameters by the symbolic method (guide 3.5.2, 4.5): the fixtures of
//! `fixtures/base/*.base` (counts, parameters without effect, regrouping relations as
//! polynomials), and on every robot the identity that matters: the dynamic model with the base
//! parameters gives the torques of the standard ones, with fewer operations.

mod common;

use std::collections::{HashMap, HashSet};

use common::{Rng, closed_configurations, parameter_values, robots_of_text, run, workspace};
use robotc_ir::{Expr, Robot};
use robotc_models::ModelOptions;
use robotc_models::dynamic::Terms;
use robotc_models::dynamic::closed_loop::{ClosedLoopModel, closed_loop_model};
use robotc_models::dynamic::newton_euler::inverse_dynamic_model;
use robotc_models::identification::base_symbolic::{BaseParameters, base_parameters, base_robot};
use robotc_models::identification::parameters::Kind;
use robotc_symbolic::{ExprId, Graph, Node};

/// An expression of the fixture, through the real front end (`param E = …`).
fn parse(text: &str) -> Expr {
    let robot = robots_of_text("expected.symo", format!("robot E {{\n    param E = {text}\n}}\n")).remove(0);
    robot.params[0].value.clone().expect("a value")
}

fn graph_symbols(g: &Graph, e: ExprId) -> HashSet<String> {
    let mut out = HashSet::new();
    let mut stack = vec![e];
    while let Some(x) = stack.pop() {
        match g.node(x) {
            Node::Sym(s) => {
                out.insert(g.symbol_info(*s).name.clone());
            }
            Node::Add(ts) | Node::Mul(ts) => stack.extend(ts.iter().copied()),
            Node::Pow(b, _) => stack.push(*b),
            Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) | Node::Sign(a) => stack.push(*a),
            Node::Atan2(a, b) => stack.extend([*a, *b]),
            Node::Num(_) | Node::Pi => {}
        }
    }
    out
}

/// Whether the relation of `name` is `expected`: the same symbols, the same value at random
/// points (a polynomial identity, up to the order of the terms).
fn check_relation(b: &BaseParameters, name: &str, expected: &Expr, failures: &mut Vec<String>) {
    let Some(found) = b.base.iter().find(|p| p.name == name) else {
        failures.push(format!("{name}: not a base parameter (base: {})", names(b)));
        return;
    };
    let g = &b.graph;
    let ours = graph_symbols(g, found.relation);
    let theirs: HashSet<String> = expected.symbols().into_iter().map(str::to_string).collect();
    if ours != theirs {
        failures.push(format!("{name}: symbols {ours:?}, expected {theirs:?} ({})", g.display(found.relation)));
        return;
    }
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..5 {
        let values: HashMap<String, f64> = ours.iter().map(|s| (s.clone(), rng.range(-2.0, 2.0))).collect();
        let v = robotc_symbolic::evaluate(g, &[found.relation], &|s| values.get(&g.symbol_info(s).name).copied())
            .expect("evaluates")[0];
        let w = expected.eval(&|s| values.get(s).copied()).expect("evaluates");
        if (v - w).abs() > 1e-12 * (1.0 + w.abs()) {
            failures.push(format!("{name} = {} is not {name} (= {v} vs {w})", g.display(found.relation)));
            return;
        }
    }
}

fn names(b: &BaseParameters) -> String {
    b.base.iter().map(|p| p.name.as_str()).collect::<Vec<_>>().join(" ")
}

#[test]
fn fixtures_give_the_theorems_groupings() {
    let dir = workspace().join("compiler/models/tests/fixtures/base");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    let mut failures = Vec::new();
    let mut checked = 0;
    for file in files.iter().filter(|f| f.extension().is_some_and(|e| e == "base")) {
        let text = std::fs::read_to_string(file).unwrap();
        let mut robot: Option<Robot> = None;
        let mut base: Option<BaseParameters> = None;
        for line in text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')) {
            let what = format!("{}: {line}", file.display());
            if let Some(path) = line.strip_prefix("robot ") {
                robot = Some(common::robot(path));
                base = robot.as_ref().map(base_parameters);
                continue;
            }
            if let Some(g) = line.strip_prefix("gravity ") {
                let r = robot.as_mut().expect("`robot` comes first");
                let parts: Vec<Expr> = g.split_whitespace().map(parse).collect();
                r.gravity = parts.try_into().expect("three components");
                base = Some(base_parameters(r));
                continue;
            }
            let b = base.as_ref().expect("`robot` comes first");
            if let Some(n) = line.strip_prefix("count ") {
                let n: usize = n.parse().unwrap();
                if b.base.len() != n {
                    failures.push(format!("{what}: {} base parameters ({})", b.base.len(), names(b)));
                }
            } else if let Some(n) = line.strip_prefix("count-without-rotors ") {
                let n: usize = n.parse().unwrap();
                let m = b.base.iter().filter(|p| p.param.kind != Kind::IA).count();
                if m != n {
                    failures.push(format!("{what}: {m} without the rotor inertias ({})", names(b)));
                }
            } else if let Some(list) = line.strip_prefix("no-effect ") {
                let ours: HashSet<String> = b.no_effect.iter().map(|(p, _)| p.name()).collect();
                for p in list.split_whitespace() {
                    if !ours.contains(p) {
                        failures.push(format!("{what}: {p} is not found without effect ({ours:?})"));
                    }
                }
            } else if let Some((name, expr)) = line.split_once('=') {
                check_relation(b, name.trim(), &parse(expr.trim()), &mut failures);
            } else {
                panic!("{what}: not a fixture line");
            }
            checked += 1;
        }
    }
    assert!(checked >= 20, "the fixtures hold the RX-90 and PUMA 560 groupings ({checked} checks)");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

/// Every robot of std/ and examples/, and the fixtures for the rules near the base that none of
/// them exercises: a slide along the first axis (rule 2), across it (rule 3, table 3.2: jaz = 0
/// and jaz ≠ 0), a SCARA.
fn robots() -> Vec<(String, Robot)> {
    let dir = workspace().join("compiler/models/tests/fixtures/base");
    let mut robots = common::all_robots();
    for name in ["cylindrical", "scara", "oblique_slide"] {
        let path = dir.join(format!("{name}.symo"));
        robots.extend(common::robots_of(&path).into_iter().map(|r| (path.display().to_string(), r)));
    }
    robots
}

/// The values of the base robot's symbols: each regrouped parameter from its relation at the
/// standard values.
fn base_values(b: &BaseParameters, standard: &HashMap<String, f64>) -> HashMap<String, f64> {
    let g = &b.graph;
    let mut out = standard.clone();
    for p in &b.base {
        let v = robotc_symbolic::evaluate(g, &[p.value], &|s| {
            standard.get(&g.symbol_info(s).name).copied().or(g.symbol_info(s).value)
        })
        .expect("the standard values give the base ones")[0];
        out.insert(p.name.clone(), v);
    }
    out
}

/// The torques of a robot at `values`: Newton–Euler of the tree, or, with loops, the torques of
/// the active joints (4.39).
fn torques(robot: &Robot, values: &HashMap<String, f64>) -> (HashMap<String, f64>, usize) {
    let terms = Terms { friction: true, rotor_inertia: true, wrench: true };
    let listing = if robot.loops.is_empty() {
        inverse_dynamic_model(robot, terms, &["GAM*"], &ModelOptions::default())
    } else {
        closed_loop_model(robot, ClosedLoopModel::InverseDynamics, terms, &["GAM*"], &ModelOptions::default())
            .expect("a closed-loop model")
    };
    let ops = (listing.after.add + listing.after.mul) as usize;
    (run(&listing, values), ops)
}

#[test]
fn base_parameters_keep_the_torques_and_cut_the_operations() {
    let mut failures = Vec::new();
    let mut checked = 0;
    for (file, robot) in robots() {
        let base = base_parameters(&robot);
        let reduced = base_robot(&robot, &base);
        let mut rng = Rng(0x5DEE_CE66_D1CE_4E5B);
        // closed loops: closed configurations; trees: random states
        let states: Vec<HashMap<String, f64>> = if robot.loops.is_empty() {
            (0..3).map(|_| common::random_state(&robot, &mut rng).values).collect()
        } else {
            let has_symbolic_w = closed_loop_model(
                &robot,
                ClosedLoopModel::InverseDynamics,
                Terms::default(),
                &["GAM*"],
                &ModelOptions::default(),
            )
            .is_ok();
            if !has_symbolic_w {
                continue;
            }
            closed_configurations(&robot, 3, 7)
                .into_iter()
                .map(|q| {
                    let mut values = parameter_values(&robot, &mut rng);
                    for (k, v) in values.iter_mut() {
                        if robot.frames.iter().any(|f| f.params().iter().any(|e| e.uses(k))) {
                            *v = q.get(k).copied().unwrap_or_else(|| robotc_models::loops::generic_value(k));
                        }
                    }
                    values.extend(q);
                    for f in robot.frames.iter().filter_map(|f| f.joint.as_ref()) {
                        values.entry(f.q.clone()).or_insert_with(|| rng.range(-2.0, 2.0));
                        values.insert(f.qp.clone(), rng.range(-1.0, 1.0));
                        values.insert(f.qdp.clone(), rng.range(-1.0, 1.0));
                    }
                    values
                })
                .collect()
        };
        for values in states {
            let (standard, ops) = torques(&robot, &values);
            let (grouped, base_ops) = torques(&reduced, &base_values(&base, &values));
            for (k, v) in &standard {
                common::close(&mut failures, &format!("{file} {k}"), grouped[k], *v);
            }
            if base_ops > ops {
                failures.push(format!("{file}: {base_ops} operations with the base parameters, {ops} without"));
            }
            checked += 1;
        }
    }
    assert!(checked >= 30, "{checked} states checked");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

/// The two methods on every robot (guide 5.8.1: the numerical method verifies the symbolic
/// one), closed loops included (the SR400's parallelogram, the AKR-3000's two loops): the same
/// base set. (Where the symbolic rules would leave a parameter, `robotc base --numeric` reports
/// it; none is left on these robots.)
#[test]
fn symbolic_and_numeric_methods_agree() {
    use robotc_models::identification::base_numeric::numeric_base_parameters;
    use robotc_models::identification::parameters::{Extra, standard_parameters};
    let mut failures = Vec::new();
    let mut report = Vec::new();
    for (file, robot) in robots() {
        let symbolic = base_parameters(&robot);
        // every link of the tree, the massless virtual ones too: the symbolic method groups on them
        let mut general = robot.clone();
        for l in &mut general.links {
            l.massless = false;
        }
        let params = standard_parameters(&general, Extra { rotor_inertia: true, friction: false });
        // the geometry and gravity that the description leaves symbolic: generic values (a
        // general gravity, as the symbolic method takes [G1, G2, G3])
        let numeric = numeric_base_parameters(&general, &params, &|s| Some(robotc_models::loops::generic_value(s)), 3)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        let kept: Vec<_> = symbolic.base.iter().map(|b| b.param).chain(symbolic.zero.iter().copied()).collect();
        for q in &numeric.base {
            if !kept.contains(q) {
                failures.push(format!("{file}: the symbolic method groups {} that the numerical one keeps", q.name()));
            }
        }
        let leftovers: Vec<String> = kept.iter().filter(|p| !numeric.base.contains(p)).map(|p| p.name()).collect();
        if !leftovers.is_empty() {
            failures.push(format!("{file}: the symbolic method leaves {leftovers:?}"));
        }
        report.push(format!("{}: symbolic {}, numeric {}, left {leftovers:?}", robot.name, kept.len(), numeric.rank));
    }
    eprintln!("{}", report.join("\n"));
    assert!(report.len() >= 16, "every robot and the fixtures");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}
