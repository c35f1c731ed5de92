//! Round trips through URDF with `robotc export urdf` and `robotc import urdf`:
//!
//! - `.symo → URDF → .symo` gives the same IR for every tree of `std/robots` with random values
//!   for its symbols: the same frames (names, antecedents, σ, a(j)Tj at q = 0 and q = 1 from the
//!   geometric parameters as numbers), the same dynamic parameters as numbers, the same limits; the import adds only the frames that name the URDF links (`frame j3_2 on j3`, all
//!   fields 0, and the root link's `frame base_link on base`). What URDF cannot hold is not
//!   compared: gravity (URDF has none; import writes Pinocchio's), μ (no passive joints),
//!   stiffness, wrenches.
//! - `URDF → .symo → URDF` gives Pinocchio the same numbers (rnea, crba, aba, every link's pose)
//!   for the four real URDFs of `tests/fixtures/urdf/real`.

#[path = "common/urdf.rs"]
mod urdf;

use std::collections::BTreeMap;
use std::path::Path;

use robotc_ir::{Expr, Frame, FrameRole, Robot, Sigma, Structure};
use serde_json::{Value, json};
use urdf::{ok, pinocchio, random_values, repo, robotc, robots, temp_dir};

/// The value of `e` with the joint variables at `q` (all of them), the symbols from `values`
/// and the robot's parameters.
fn value(robot: &Robot, values: &BTreeMap<String, f64>, e: &Expr, q: f64) -> f64 {
    let own = robotc_ir::param_values(&robot.params);
    let joint = |s: &str| robot.frames.iter().any(|f| f.joint.as_ref().is_some_and(|v| v.q == s));
    e.eval(&|s| if joint(s) { Some(q) } else { values.get(s).or(own.get(s)).copied() })
        .unwrap_or_else(|| panic!("{} has no value", e.symo()))
}

fn same(what: &str, a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{what}: {a} then {b}");
}

/// a(j)Tj = Rot(z, γ) Trans(z, b) Rot(x, α) Trans(x, d) Rot(z, θ) Trans(z, r)  (1.3)
fn transform([gamma, b, alpha, d, theta, r]: [f64; 6]) -> nalgebra::Matrix4<f64> {
    let rot_z = |a: f64| nalgebra::Matrix4::new_rotation(nalgebra::Vector3::z() * a);
    let rot_x = |a: f64| nalgebra::Matrix4::new_rotation(nalgebra::Vector3::x() * a);
    let trans = |v: nalgebra::Vector3<f64>| nalgebra::Matrix4::new_translation(&v);
    rot_z(gamma)
        * trans(nalgebra::Vector3::z() * b)
        * rot_x(alpha)
        * trans(nalgebra::Vector3::x() * d)
        * rot_z(theta)
        * trans(nalgebra::Vector3::z() * r)
}

/// A frame the import adds to name a URDF link: fixed, every field 0, on the frame it names.
fn is_link_name(frame: &Frame, back: &Robot) -> bool {
    let on = if frame.ant == 0 { "base_link" } else { back.frames[frame.ant - 1].name.as_str() };
    frame.sigma == Sigma::Fixed
        && frame.params().iter().all(|e| e.is_zero())
        && (frame.name == format!("{on}_2") || frame.name == on)
}

/// `robot` (with `values`) and `back`, its round trip, are the same robot.
fn compare(robot: &Robot, values: &BTreeMap<String, f64>, back: &Robot, differ: &mut Vec<String>) {
    let name = &robot.name;
    let tree: Vec<&Frame> = robot.frames.iter().filter(|f| f.role == FrameRole::Tree).collect();
    for f in &tree {
        let g =
            back.frame_by_name(&f.name).unwrap_or_else(|| panic!("{name}: no frame `{}` after the round trip", f.name));
        let ant = |r: &Robot, a: usize| if a == 0 { "base".to_string() } else { r.frames[a - 1].name.clone() };
        assert_eq!(ant(back, g.ant), ant(robot, f.ant), "{name} {}: the antecedent", f.name);
        assert_eq!(g.sigma, f.sigma, "{name} {}: sigma", f.name);
        assert_eq!(g.joint.is_some(), f.joint.is_some(), "{name} {}: a variable", f.name);
        // a(j)Tj at q = 0 and 1: the frame and its motion. The six parameters of a transform are
        // not unique (γ = π, α = π/2 is α = −π/2, θ0 = π), and the import writes the sparse ones
        for q in [0.0, 1.0] {
            let ta = transform(f.params().map(|e| value(robot, values, e, q)));
            let tb = transform(g.params().map(|e| value(back, &BTreeMap::new(), e, q)));
            for (k, (a, b)) in ta.iter().zip(tb.iter()).enumerate() {
                same(&format!("{name} {}: a(j)Tj entry {k} at q = {q}", f.name), *a, *b);
            }
        }
        let cells = |r: &Robot, v: &BTreeMap<String, f64>, fr: &Frame| fr.params().map(|e| value(r, v, e, 0.0));
        let (ca, cb) = (cells(robot, values, f), cells(back, &BTreeMap::new(), g));
        if ca.iter().zip(cb).any(|(a, b)| (a - b).abs() > 1e-12 * a.abs().max(1.0)) {
            differ.push(format!("{name} {}", f.name));
        }
        let (l, m) = (&f.limits, &g.limits);
        // URDF has no one-sided position limit: the export leaves it out
        let one_sided = l.lower.is_some() != l.upper.is_some();
        let given = l.values().map(|e| e.filter(|_| !one_sided));
        let given = [given[0], given[1], l.velocity.as_ref(), l.effort.as_ref()];
        for (k, (a, b)) in given.iter().zip(m.values()).enumerate() {
            let what = format!("{name} {}: limit {}", f.name, robotc_ir::JointLimits::NAMES[k]);
            match (a, b) {
                (Some(a), Some(b)) => same(&what, value(robot, values, a, 0.0), value(back, &BTreeMap::new(), b, 0.0)),
                (None, None) => {}
                _ => panic!("{what}: {a:?} then {b:?}"),
            }
        }
        let (la, lb) = (&robot.links[f.j - 1], &back.links[g.j - 1]);
        for (k, (a, b)) in la.params().iter().zip(lb.params()).enumerate() {
            let what = format!("{name} link {}: {}", f.name, robotc_ir::Link::PARAM_NAMES[k]);
            let a = if la.massless { 0.0 } else { value(robot, values, a, 0.0) };
            same(&what, a, value(back, &BTreeMap::new(), b, 0.0));
        }
    }
    let extra: Vec<&Frame> = back.frames.iter().filter(|g| robot.frame_by_name(&g.name).is_none()).collect();
    for g in &extra {
        assert!(is_link_name(g, back), "{name}: the round trip adds `{}`, which names no URDF link", g.name);
        assert!(back.links[g.j - 1].params().iter().all(|e| e.is_zero()), "{name}: `{}` has mass", g.name);
    }
    assert_eq!(back.frames.len(), tree.len() + extra.len(), "{name}: the frames");
}

/// `robotc export urdf` then `robotc import urdf`: the robot read back.
fn round_trip(file: &str, values: &Path, dir: &Path, stem: &str) -> Robot {
    let urdf = dir.join(format!("{stem}.urdf"));
    let symo = dir.join(format!("{stem}.symo"));
    ok(robotc(&["export", "urdf", file, "--values", values.to_str().unwrap(), "-o", urdf.to_str().unwrap()]));
    ok(robotc(&["import", "urdf", urdf.to_str().unwrap(), "-o", symo.to_str().unwrap()]));
    ok(robotc(&["check", symo.to_str().unwrap()]));
    robots::robots_of(&symo).remove(0)
}

#[test]
fn std_trees_through_urdf_and_back_are_the_same_robot() {
    let dir = temp_dir("round-trip");
    let mut files: Vec<_> = std::fs::read_dir(repo().join("std/robots")).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    let mut checked = Vec::new();
    let (mut frames, mut differ) = (0, Vec::new());
    for path in files {
        let file = path.strip_prefix(repo()).unwrap().to_str().unwrap().to_string();
        for robot in robots::robots_of(&path).into_iter().filter(|r| r.structure != Structure::Closed) {
            for seed in [3u64, 5] {
                let values = random_values(&robot, &mut robots::Rng(seed * 6151));
                let values_path = dir.join(format!("{}-{seed}.json", robot.name));
                std::fs::write(&values_path, serde_json::to_string(&values).unwrap()).unwrap();
                let back = round_trip(&file, &values_path, &dir, &format!("{}-{seed}", robot.name));
                compare(&robot, &values, &back, &mut differ);
                frames += robot.frames.iter().filter(|f| f.role == FrameRole::Tree).count();
            }
            checked.push(robot.name.clone());
        }
    }
    differ.sort();
    differ.dedup();
    eprintln!("{}: {frames} frames; other parameters, same a(j)Tj: {}", checked.join(", "), differ.join(", "));
    // akr3000 and sr400 are closed loops
    assert_eq!(checked.len(), 8, "{checked:?}");
}

/// The fixture with limits, offsets, γ, b, a fixed joint with mass, without its base placement
/// (which URDF holds as a `world` link and a fixed joint: the import reads them as frames).
#[test]
fn the_shapes_fixture_through_urdf_and_back_is_the_same_robot() {
    let dir = temp_dir("round-trip-shapes");
    let text = std::fs::read_to_string(repo().join("compiler/robotc/tests/fixtures/urdf_export.symo")).unwrap();
    let z = text.lines().find(|l| l.trim_start().starts_with("base { Z")).expect("the fixture's Z");
    let file = dir.join("shapes.symo");
    std::fs::write(&file, text.replace(z, "")).unwrap();
    let robot = robots::robots_of(&file).remove(0);
    let values = random_values(&robot, &mut robots::Rng(99));
    let values_path = dir.join("values.json");
    std::fs::write(&values_path, serde_json::to_string(&values).unwrap()).unwrap();
    let back = round_trip(file.to_str().unwrap(), &values_path, &dir, "back");
    compare(&robot, &values, &back, &mut Vec::new());
}

/// The URDF's moving joints and its links, each with its name in the `.symo` of the import (the
/// names of the URDF written back), and the root link.
fn names(text: &str) -> (Vec<(String, String)>, Vec<(String, String)>, String) {
    let urdf = robotc_urdf::read(text).unwrap_or_else(|e| panic!("{e:?}"));
    let imported = robotc_urdf::import(&urdf, &Default::default()).unwrap_or_else(|e| panic!("{e:?}"));
    let moving: Vec<&str> = urdf
        .joints
        .iter()
        .filter(|j| j.kind != robotc_urdf::model::JointKind::Fixed)
        .map(|j| j.name.as_str())
        .collect();
    let joints =
        imported.joints.iter().filter(|j| moving.contains(&j.urdf.as_str())).map(|j| (j.urdf.clone(), j.symo.clone()));
    let links = imported.links.iter().map(|l| (l.urdf.clone(), l.symo.clone()));
    (joints.collect(), links.collect(), urdf.links[urdf.root].name.clone())
}

/// The values of `joints` (URDF name, name written back) keyed by one of the two names.
fn keyed(values: &[f64], joints: &[(String, String)], back: bool) -> Value {
    let key = |(u, s): &(String, String)| if back { s.clone() } else { u.clone() };
    joints.iter().zip(values).map(|(j, v)| (key(j), json!(v))).collect::<serde_json::Map<_, _>>().into()
}

#[test]
#[cfg_attr(not(have_python3), ignore = "needs python3 (with pinocchio) on PATH")]
fn real_urdfs_through_symo_and_back_give_pinocchio_the_same_numbers() {
    let dir = temp_dir("real");
    let mut checked = Vec::new();
    for stem in ["ur5_robot", "panda", "TwoDofs", "double_pendulum_continuous"] {
        let original = repo().join(format!("tests/fixtures/urdf/real/{stem}.urdf"));
        let symo = dir.join(format!("{stem}.symo"));
        let back = dir.join(format!("{stem}.urdf"));
        ok(robotc(&["import", "urdf", original.to_str().unwrap(), "-o", symo.to_str().unwrap()]));
        ok(robotc(&["export", "urdf", symo.to_str().unwrap(), "-o", back.to_str().unwrap()]));
        let (joints, links, root) = names(&std::fs::read_to_string(&original).unwrap());
        let mut worst: f64 = 0.0;
        for seed in 0..3 {
            let mut rng = robots::Rng(7 + seed);
            let n = joints.len();
            let state: Vec<Vec<f64>> = [1.5, 2.0, 2.0, 5.0].iter().map(|&a| rng.vec(n, -a, a)).collect();
            let request = |urdf: &Path, back: bool| {
                let link = |(u, s): &(String, String)| if back { s.clone() } else { u.clone() };
                let root = links.iter().find(|l| l.0 == root).map(link).expect("the root link");
                json!({
                    "urdf": urdf, "root": root, "gravity": [0.0, 0.0, -9.81],
                    "q": keyed(&state[0], &joints, back), "v": keyed(&state[1], &joints, back),
                    "a": keyed(&state[2], &joints, back), "tau": keyed(&state[3], &joints, back),
                    "links": links.iter().map(link).collect::<Vec<_>>(),
                })
            };
            let (pa, pb) = (pinocchio(&request(&original, false)), pinocchio(&request(&back, true)));
            // the back URDF's names in the original's
            let rename = |v: &Value, names: &[(String, String)]| -> Value {
                let map = v.as_object().unwrap();
                names.iter().map(|(u, s)| (u.clone(), map[s].clone())).collect::<serde_json::Map<_, _>>().into()
            };
            for key in ["rnea", "aba", "poses"] {
                let names = if key == "poses" { &links } else { &joints };
                worst = worst.max(agree(&format!("{stem} {key}"), &pa[key], &rename(&pb[key], names)));
            }
            for (u, s) in &joints {
                worst = worst.max(agree(&format!("{stem} crba {u}"), &pa["crba"][u], &rename(&pb["crba"][s], &joints)));
            }
        }
        checked.push(format!("{stem} ({} joints, {} links) {worst:.1e}", joints.len(), links.len()));
    }
    eprintln!("worst relative differences: {}", checked.join(", "));
    assert_eq!(checked.len(), 4);
}

/// Two JSON trees of numbers agree to 1e-9 (relative above 1): the worst difference.
fn agree(what: &str, a: &Value, b: &Value) -> f64 {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len(), "{what}: the keys {:?} then {:?}", x.keys(), y.keys());
            x.iter()
                .map(|(k, v)| agree(&format!("{what} {k}"), v, y.get(k).unwrap_or(&Value::Null)))
                .fold(0.0, f64::max)
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{what}");
            x.iter().zip(y).map(|(u, v)| agree(what, u, v)).fold(0.0, f64::max)
        }
        _ => urdf::close(what, a.as_f64().unwrap_or_else(|| panic!("{what}: {a}")), b),
    }
}
