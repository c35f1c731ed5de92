//! The robot IR against the Pinocchio reference data of `tests/fixtures/pinocchio/`: geometry
//! rows, and the exact conversion of the mass form (mass, centre of mass, inertia about the
//! centre of mass) into SYMORO's inertial parameters about the frame origin.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use robotc_db::{RootDatabase, SourceFile, Workspace, queries};
use robotc_ir::{Expr, Robot};
use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn reference(name: &str) -> Value {
    let path = repo().join("tests/fixtures/pinocchio").join(name);
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// The numeric value of an IR expression: parameters take their values, and the symbol
/// `zero` (a joint variable) is 0.
fn value_at(robot: &Robot, e: &Expr, zero: Option<&str>) -> f64 {
    let params: HashMap<&str, &Expr> =
        robot.params.iter().filter_map(|p| Some((p.name.as_str(), p.value.as_ref()?))).collect();
    fn eval(e: &Expr, zero: Option<&str>, params: &HashMap<&str, &Expr>) -> Option<f64> {
        e.eval(&|s| if Some(s) == zero { Some(0.0) } else { params.get(s).and_then(|v| eval(v, zero, params)) })
    }
    eval(e, zero, &params).unwrap_or_else(|| panic!("not numeric: {e}"))
}

fn value(robot: &Robot, e: &Expr) -> f64 {
    value_at(robot, e, None)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

/// Compares the geometry of `robot` (joint variables at 0) with the reference rows.
fn compare_geometry(robot: &Robot, reference: &Value, label: &str) -> Vec<String> {
    let mut failures = Vec::new();
    let rows = reference["geometry"].as_array().unwrap();
    assert_eq!(robot.n_links(), rows.len(), "{label}: number of links");
    for (frame, row) in robot.frames.iter().zip(rows) {
        assert_eq!(frame.ant as u64, row["a"].as_u64().unwrap(), "{label}: a({})", frame.j);
        assert_eq!(frame.sigma.code() as u64, row["sigma"].as_u64().unwrap());
        let q = frame.joint.as_ref().map(|v| v.q.as_str());
        for (name, ours) in [
            ("gamma", &frame.gamma),
            ("b", &frame.b),
            ("alpha", &frame.alpha),
            ("d", &frame.d),
            ("theta_offset", &frame.theta),
            ("r", &frame.r),
        ] {
            let expected = row[name].as_f64().unwrap();
            let got = value_at(robot, ours, q);
            if !close(got, expected) {
                failures.push(format!("{label} frame {}: {name} = {got}, reference {expected}", frame.j));
            }
        }
    }
    failures
}

fn compare_inertia(robot: &Robot, reference: &Value, label: &str) -> Vec<String> {
    let mut failures = Vec::new();
    for (link, row) in robot.links.iter().zip(reference["inertial_symoro"].as_array().unwrap()) {
        for (name, ours) in robotc_ir::Link::PARAM_NAMES.iter().zip(link.params()).take(10) {
            let expected = row[*name].as_f64().unwrap();
            let got = value(robot, ours);
            if (got - expected).abs() > 1e-9 {
                failures.push(format!("{label} link {}: {name} = {got}, reference {expected}", link.j));
            }
        }
    }
    failures
}

fn load_robot(path: &Path, name: &str) -> Robot {
    let mut ws = Workspace::for_file(path).unwrap();
    let file = ws.load(path, &path.display().to_string()).unwrap();
    let errors: Vec<_> = queries::file_diagnostics(&ws.db, file)
        .iter()
        .filter(|d| d.severity == robotc_syntax::Severity::Error)
        .cloned()
        .collect();
    assert!(errors.is_empty(), "{errors:?}");
    let loc = queries::robots(&ws.db, file).into_iter().find(|l| l.name(&ws.db) == name).expect("robot");
    queries::robot_ir(&ws.db, loc).clone().unwrap()
}

/// A `.symo` text built from the reference file: numeric geometry, links in the mass form.
fn symo_from_reference(reference: &Value) -> String {
    let mut text = String::from("robot Reference {\n    gravity [0, 0, -9.81 m/s^2]\n");
    for row in reference["geometry"].as_array().unwrap() {
        let j = row["j"].as_u64().unwrap();
        let a = row["a"].as_u64().unwrap();
        let ant = if a == 0 { "base".to_string() } else { format!("j{a}") };
        let kind = if row["sigma"].as_u64() == Some(1) { "prismatic" } else { "revolute" };
        let f = |k: &str| row[k].as_f64().unwrap();
        text.push_str(&format!(
            "    joint j{j} {kind} on {ant} {{ gamma = {:e} rad, b = {:e} m, alpha = {:e} rad, d = {:e} m, r = {:e} m }}\n",
            f("gamma"), f("b"), f("alpha"), f("d"), f("r")
        ));
    }
    for row in reference["inertial_com_form_for_reference"].as_array().unwrap() {
        let j = row["j"].as_u64().unwrap();
        let com: Vec<String> =
            row["com"].as_array().unwrap().iter().map(|v| format!("{:e} m", v.as_f64().unwrap())).collect();
        let i = row["inertia_about_com"].as_array().unwrap();
        let at = |r: usize, c: usize| i[r][c].as_f64().unwrap();
        let inertia = [at(0, 0), at(0, 1), at(0, 2), at(1, 1), at(1, 2), at(2, 2)].map(|v| format!("{v:e} kg*m^2"));
        text.push_str(&format!(
            "    link j{j} {{ mass = {:e} kg, com = [{}], inertia_com = [{}] }}\n",
            row["mass"].as_f64().unwrap(),
            com.join(", "),
            inertia.join(", ")
        ));
    }
    text.push_str("}\n");
    text
}

#[test]
fn std_robots_match_the_reference_geometry_and_inertia() {
    let mut failures = Vec::new();
    let rx90 = reference("rx90_reference.json");
    failures.extend(compare_geometry(&load_robot(&repo().join("std/robots/rx90.symo"), "RX90"), &rx90, "std RX90"));
    let tree3 = reference("tree3_reference.json");
    let robot = load_robot(&repo().join("examples/tree3.symo"), "Tree3");
    failures.extend(compare_geometry(&robot, &tree3, "examples Tree3"));
    failures.extend(compare_inertia(&robot, &tree3, "examples Tree3"));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_mass_form_converts_exactly_to_symoro_parameters() {
    let mut failures = Vec::new();
    for name in ["rx90_reference.json", "tree3_reference.json"] {
        let reference = reference(name);
        let text = symo_from_reference(&reference);
        let db = RootDatabase::new();
        let file = SourceFile::new(&db, "reference.symo".into(), String::new(), text.clone());
        let errors: Vec<_> = queries::file_diagnostics(&db, file)
            .iter()
            .filter(|d| d.severity == robotc_syntax::Severity::Error)
            .cloned()
            .collect();
        assert!(errors.is_empty(), "{errors:?}\n{text}");
        let loc = queries::robots(&db, file)[0];
        let robot = queries::robot_ir(&db, loc).clone().unwrap();
        failures.extend(compare_geometry(&robot, &reference, name));
        failures.extend(compare_inertia(&robot, &reference, name));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
