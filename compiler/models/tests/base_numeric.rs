//! The numerical method for the base inertial parameters (guide Appendix 3): for every robot of
//! the repository, the base set it finds gives the same dynamic model (the `dyn` model, or the
//! closed-loop Γm at closed configurations) as the standard parameters, once grouped by (A3-11);
//! the ranks of the RX-90 and the PUMA 560 are the guide's; the RX-90's relations are the
//! symbolic method's.
//!
//! The identity needs the standard parameters as free symbols of the model: a parameter whose
//! value in the spec is numeric (a literal, or a parameter with a value, as the free flyer's
//! masses) cannot be set, so the identity is checked over the free ones only (their base is
//! computed among them: the fixed ones are constants of the model).

mod common;

use std::collections::{BTreeSet, HashMap};
use std::time::Instant;

use common::{Rng, close, closed_configurations, parameter_values, random_state, robot, run};
use robotc_ir::{Expr, Robot};
use robotc_models::dynamic::Terms;
use robotc_models::dynamic::closed_loop::{ClosedLoopModel, closed_loop_model};
use robotc_models::dynamic::newton_euler::inverse_dynamic_model;
use robotc_models::identification::base_numeric::{NumericBase, numeric_base_parameters};
use robotc_models::identification::energy::base_at_rest;
use robotc_models::identification::parameters::{Extra, Kind, Parameter, standard_parameters};
use robotc_models::{ModelOptions, SymbolMap, loops};

const TERMS: Terms = Terms { friction: false, rotor_inertia: true, wrench: false };
const WITH_IA: Extra = Extra { rotor_inertia: true, friction: false };
const WITHOUT_IA: Extra = Extra { rotor_inertia: false, friction: false };

/// The geometry the spec leaves symbolic: the loops' generic values (the closure solver of
/// `closed_configurations` uses them too); the gravity, when symbolic (the default
/// `[G1, G2, G3]`), along −z0 as SYMORO+'s examples take it.
fn generic(s: &str) -> Option<f64> {
    Some(match s {
        "G1" | "G2" => 0.0,
        "G3" => -9.81,
        _ => loops::generic_value(s),
    })
}

/// An oblique gravity: G1, G2, G3 generic.
fn oblique(s: &str) -> Option<f64> {
    Some(loops::generic_value(s))
}

/// Robots with an expected rank (`None`: reported only); the last field: an oblique gravity.
const EXPECTED: &[(&str, Extra, Option<usize>, bool)] = &[
    ("std/robots/rx90.symo", WITH_IA, Some(40), false),
    ("std/robots/rx90.symo", WITHOUT_IA, Some(36), false),
    ("std/robots/puma560.symo", WITHOUT_IA, Some(36), false),
    ("std/robots/puma560.symo", WITH_IA, Some(40), false),
    // gravity not along z0: MX1 and MY1 act
    ("std/robots/puma560.symo", WITHOUT_IA, Some(38), true),
    ("std/robots/stanford.symo", WITH_IA, None, false),
    ("std/robots/sr400.symo", WITH_IA, None, false),
    ("std/robots/akr3000.symo", WITH_IA, None, false),
];

fn base(robot: &Robot, extra: Extra) -> NumericBase {
    let params = standard_parameters(robot, extra);
    numeric_base_parameters(robot, &params, &generic, 1).unwrap_or_else(|e| panic!("{}: {e}", robot.name))
}

#[test]
fn expected_ranks() {
    let mut failures = Vec::new();
    for &(file, extra, rank, tilted) in EXPECTED {
        let r = robot(file);
        let t = Instant::now();
        let params = standard_parameters(&r, extra);
        let values: &dyn Fn(&str) -> Option<f64> = if tilted { &oblique } else { &generic };
        let nb = numeric_base_parameters(&r, &params, values, 1).unwrap();
        eprintln!(
            "{file} IA={} oblique gravity={tilted}: {} params, rank {}, {} no effect, r = {}, |Rkk| kept ≥ {:.2e}, dropped ≤ {:.2e}, {:.2?}",
            extra.rotor_inertia,
            standard_parameters(&r, extra).len(),
            nb.rank,
            nb.no_effect.len(),
            nb.samples,
            nb.smallest_kept,
            nb.largest_dropped,
            t.elapsed()
        );
        if let Some(b) = rank
            && nb.rank != b
        {
            failures.push(format!(
                "{file} (IA {}, oblique {tilted}): rank {} instead of {b}",
                extra.rotor_inertia, nb.rank
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn beta(nb: &NumericBase, p: &str, q: &str) -> f64 {
    let (_, rel) = nb.grouped.iter().find(|(x, _)| x.name() == p).unwrap_or_else(|| panic!("{p} is not grouped"));
    rel.iter().find(|(x, _)| x.name() == q).map_or(0.0, |&(_, b)| b)
}

#[test]
fn rx90_base_set_and_relations() {
    let nb = base(&robot("std/robots/rx90.symo"), WITH_IA);
    let mut expected = vec!["ZZ1".to_string()];
    for k in 2..=6 {
        expected.extend(["XX", "XY", "XZ", "YZ", "ZZ", "MX", "MY"].map(|s| format!("{s}{k}")));
        if k >= 3 {
            expected.push(format!("IA{k}"));
        }
    }
    let names: Vec<String> = nb.base.iter().map(Parameter::name).collect();
    assert_eq!(names, expected);
    let no_effect: Vec<String> = nb.no_effect.iter().map(Parameter::name).collect();
    eprintln!("no effect: {no_effect:?}");
    for (p, rel) in &nb.grouped {
        let terms: Vec<String> = rel.iter().map(|(q, b)| format!("{b:+.6} {}", q.name())).collect();
        eprintln!("{} -> {}", p.name(), terms.join(" "));
    }
    let check = |p: &str, q: &str, want: f64| {
        let b = beta(&nb, p, q);
        assert!((b - want).abs() < 1e-9, "β of {p} on {q}: {b}, expected {want}");
    };
    // MR5 = M5 + M6 is the symbolic method's intermediate grouping: M5 is not a base parameter
    // either, so in the final relations M5 and M6 are grouped identically (they only appear as
    // M5 + M6), and so is M4 (MR4 = M4 + MR5: RL4 places O4 and O5 alike)
    for k in 4..=5 {
        let (_, a) = nb.grouped.iter().find(|(x, _)| x.name() == format!("M{k}")).unwrap();
        let (_, b) = nb.grouped.iter().find(|(x, _)| x.name() == "M6").unwrap();
        assert_eq!(a.len(), b.len(), "M{k} and M6 are grouped alike");
        for ((p, x), (q, y)) in a.iter().zip(b) {
            assert!(p == q && (x - y).abs() < 1e-9, "M{k} and M6: {} {x} vs {} {y}", p.name(), q.name());
        }
    }
    check("YY6", "XX6", -1.0);
    // ZZR1 = ZZ1 + IA1 + YY2 + YY3 + D3²(M3 + M4 + M5 + M6)
    check("IA1", "ZZ1", 1.0);
    check("IA2", "ZZ2", 1.0);
    check("YY2", "ZZ1", 1.0);
    check("YY3", "ZZ1", 1.0);
    for k in 3..=6 {
        check(&format!("M{k}"), "ZZ1", 0.45 * 0.45);
    }
}

/// `robot` with the general parameters (`XX1`, …, `IA6`: [`Parameter::name`]) in place of its
/// dynamic table, massless links left massless: the base depends on the geometry only, and the
/// identity needs the parameters as free symbols of the model (a spec may give numbers).
fn general(robot: &Robot) -> Robot {
    let mut r = robot.clone();
    for l in r.links.iter_mut().filter(|l| !l.massless) {
        let name = |kind: Kind| Expr::sym(Parameter { frame: l.j, kind }.name());
        l.inertia = [Kind::XX, Kind::XY, Kind::XZ, Kind::YY, Kind::YZ, Kind::ZZ].map(name);
        l.ms = [Kind::MX, Kind::MY, Kind::MZ].map(name);
        l.mass = name(Kind::M);
        l.ia = name(Kind::IA);
    }
    r
}

/// The constants of the geometry and the gravity that the spec leaves symbolic.
fn symbolic_constants(robot: &Robot) -> BTreeSet<String> {
    let map = SymbolMap::new(robot);
    let mut out = BTreeSet::new();
    let exprs = robot.frames.iter().flat_map(|f| f.params()).chain(&robot.gravity).chain(robot.base.z.iter().flatten());
    for e in exprs {
        for s in e.symbols() {
            let (kind, value) = map.get(s);
            if kind == robotc_symbolic::SymbolKind::CONSTANT && value.is_none() {
                out.insert(s.to_string());
            }
        }
    }
    out
}

/// The states of the identity check: parameter values with the geometry `generic`, joint values.
fn states(robot: &Robot, rng: &mut Rng) -> Vec<HashMap<String, f64>> {
    let constants = symbolic_constants(robot);
    let mut out = Vec::new();
    if robot.loops.is_empty() {
        for _ in 0..3 {
            let mut s = random_state(robot, rng).values;
            for c in &constants {
                s.insert(c.clone(), generic(c).unwrap());
            }
            out.push(s);
        }
        return out;
    }
    for q in closed_configurations(robot, 3, 17) {
        let mut values = parameter_values(robot, rng);
        for c in &constants {
            values.insert(c.clone(), generic(c).unwrap());
        }
        values.extend(q.iter().map(|(k, v)| (k.clone(), *v)));
        // velocities and accelerations of the active joints only: the passive ones NaN
        let layout = loops::kinematic_layout(robot);
        for f in &robot.frames {
            let Some(v) = &f.joint else { continue };
            if !q.contains_key(&v.q) {
                values.insert(v.q.clone(), rng.range(-2.0, 2.0));
            }
            let active = layout.active.contains(&v.q);
            values.insert(v.qp.clone(), if active { rng.range(-1.0, 1.0) } else { f64::NAN });
            values.insert(v.qdp.clone(), if active { rng.range(-1.0, 1.0) } else { f64::NAN });
        }
        out.push(values);
    }
    out
}

/// Γ with K equals Γ with the grouped parameters (K_q := KB_q, 0 for the others).
fn identity(robot: &Robot, nb: &NumericBase, params: &[Parameter], failures: &mut Vec<String>) {
    let options = ModelOptions::default();
    let model = if robot.loops.is_empty() {
        inverse_dynamic_model(robot, TERMS, &["GAM*"], &options)
    } else {
        closed_loop_model(robot, ClosedLoopModel::InverseDynamics, TERMS, &["*"], &options)
            .unwrap_or_else(|e| panic!("{}: {e}", robot.name))
    };
    let symbol: HashMap<Parameter, String> = params.iter().map(|p| (*p, p.name())).collect();
    let mut rng = Rng(0xBA5E ^ robot.name.len() as u64);
    for (s, values) in states(robot, &mut rng).into_iter().enumerate() {
        let full = run(&model, &values);
        let kb = nb.base_values(&|p| values[&symbol[&p]]);
        let mut grouped = values.clone();
        for p in params {
            grouped.insert(symbol[p].clone(), 0.0);
        }
        for (q, v) in &kb {
            grouped.insert(symbol[q].clone(), *v);
        }
        let reduced = run(&model, &grouped);
        for (name, v) in &full {
            close(failures, &format!("{} state {s} {name}", robot.name), reduced[name], *v);
        }
    }
}

#[test]
fn numeric_base_of_every_robot_keeps_the_dynamic_model() {
    let mut failures = Vec::new();
    let mut table = vec![format!(
        "{:<40} {:<20} {:>6} {:>5} {:>9} {:>9} {:>9}",
        "file", "robot", "params", "rank", "kept≥", "drop≤", "time"
    )];
    let mut checked = 0;
    for (file, r) in common::all_robots() {
        let file = file.rsplit_once("../").map_or(file.as_str(), |(_, f)| f).to_string();
        let params = standard_parameters(&r, WITH_IA);
        if !base_at_rest(&r) {
            let e = numeric_base_parameters(&r, &params, &generic, 1).unwrap_err();
            table.push(format!("{file:<40} {:<20} skipped: {e}", r.name));
            continue;
        }
        let t = Instant::now();
        let nb = numeric_base_parameters(&r, &params, &generic, 1).unwrap_or_else(|e| panic!("{file}: {e}"));
        let time = t.elapsed();
        table.push(format!(
            "{file:<40} {:<20} {:>6} {:>5} {:>9.1e} {:>9.1e} {:>9.2?}",
            r.name,
            params.len(),
            nb.rank,
            nb.smallest_kept,
            nb.largest_dropped,
            time
        ));
        assert_eq!(nb.base.len() + nb.no_effect.len() + nb.grouped.len(), params.len());
        let g = general(&r);
        assert_eq!(standard_parameters(&g, WITH_IA), params);
        identity(&g, &nb, &params, &mut failures);
        checked += 1;
    }
    eprintln!("{}", table.join("\n"));
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
    assert!(checked >= 8, "{checked} robots checked");
}

#[test]
fn missing_geometry_is_an_error() {
    let r = robot("std/robots/sr400.symo");
    let params = standard_parameters(&r, WITH_IA);
    let e = numeric_base_parameters(&r, &params, &|s| (s != "d3").then(|| loops::generic_value(s)), 1).unwrap_err();
    assert!(e.contains("`d3`"), "{e}");
    let rx90 = robot("std/robots/rx90.symo");
    let e = numeric_base_parameters(&rx90, &standard_parameters(&rx90, WITH_IA), &|_| None, 1).unwrap_err();
    assert!(e.contains("`G3`"), "{e}");
}

#[test]
fn the_base_does_not_depend_on_the_samples() {
    for file in ["std/robots/rx90.symo", "std/robots/puma560.symo", "std/robots/sr400.symo"] {
        let r = robot(file);
        let params = standard_parameters(&r, WITH_IA);
        let first = numeric_base_parameters(&r, &params, &generic, 1).unwrap();
        for seed in [2, 0xDEAD_BEEF] {
            let other = numeric_base_parameters(&r, &params, &generic, seed).unwrap();
            assert_eq!(other.base, first.base, "{file}, seed {seed}");
            assert_eq!(other.no_effect, first.no_effect, "{file}, seed {seed}");
            for ((p, a), (q, b)) in first.grouped.iter().zip(&other.grouped) {
                assert_eq!(p, q);
                let (pa, pb): (Vec<_>, Vec<_>) = (a.iter().map(|x| x.0).collect(), b.iter().map(|x| x.0).collect());
                assert_eq!(pa, pb, "{file} {}: seed {seed}", p.name());
                for ((_, x), (_, y)) in a.iter().zip(b) {
                    assert!((x - y).abs() < 1e-8 * (1.0 + x.abs()), "{file} {}: {x} vs {y}", p.name());
                }
            }
        }
    }
}
