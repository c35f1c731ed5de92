//! Round trips through URDF with `robotc export urdf` and `robotc import urdf`, and the export
//! checked against Pinocchio through them:
//!
//! - `.symo → URDF → .symo` gives the same robot ([`urdf::compare`]: the same frames by name,
//!   antecedents, σ, a(j)Tj at q = 0 and q = 1, the same dynamic parameters and limits, to 1e-12;
//!   the import adds only the frames that name URDF links) for every tree of `std/robots` with
//!   random physical values for its symbols, and for the fixture of limits and offsets; and the
//!   Pinocchio harness (`tests/pinocchio/urdf_check.py`) finds that Pinocchio's rnea, crba, aba
//!   and link poses of the exported URDF are `robotc eval`'s of that same robot. What URDF cannot
//!   hold is not compared: gravity (URDF has none; the import writes Pinocchio's), μ (no passive
//!   joints), stiffness, wrenches.
//! - `URDF → .symo → URDF → .symo` gives the same robot for the four real URDFs of
//!   `tests/fixtures/urdf/real`, and Pinocchio gives the numbers of that robot on both URDFs, the
//!   original and the one written back.

#[path = "common/urdf.rs"]
mod urdf;

use std::path::Path;

use robotc_ir::Structure;
use urdf::{compare, export_import, harness, ok, random_values, repo, robotc, robots, temp_dir};

/// The robot of `file` (a path in the repository or absolute) with random values, through URDF
/// and back: compared, and the exported URDF checked against Pinocchio; the frames whose
/// parameters differ for the same a(j)Tj are pushed on `differ`.
fn check(file: &Path, seed: u64, dir: &Path, differ: &mut Vec<String>) -> String {
    let robot = robots::robots_of(&repo().join(file)).remove(0);
    let values = random_values(&robot, &mut robots::Rng(seed * 6151));
    let values_path = dir.join(format!("{}-{seed}.json", robot.name));
    std::fs::write(&values_path, serde_json::to_string(&values).unwrap()).unwrap();
    let (urdf, symo) = export_import(file.to_str().unwrap(), &values_path, dir, &format!("{}-{seed}", robot.name));
    compare(&robot, &values, &robots::robots_of(&symo).remove(0), differ);
    if cfg!(have_pinocchio) { harness(&urdf, &symo, 2) } else { String::new() }
}

#[test]
fn std_trees_through_urdf_and_back_are_the_same_robot_and_pinocchio_agrees() {
    let dir = temp_dir("round-trip");
    let mut files: Vec<_> = std::fs::read_dir(repo().join("std/robots")).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    let (mut checked, mut differ, mut reports) = (Vec::new(), Vec::new(), Vec::new());
    for path in files {
        let robot = robots::robots_of(&path).remove(0);
        if robot.structure == Structure::Closed {
            continue;
        }
        for seed in [3u64, 5] {
            reports.push(check(&path, seed, &dir, &mut differ));
        }
        checked.push(robot.name.clone());
    }
    differ.sort();
    differ.dedup();
    eprintln!("{}\nother parameters for the same a(j)Tj: {}", reports.join(""), differ.join(", "));
    // akr3000 and sr400 are closed loops
    assert_eq!(checked.len(), 8, "{checked:?}");
}

/// The fixture with limits, offsets, γ, b, a fixed joint with mass, without its base placement
/// (which URDF holds as a `world` link and a fixed joint: the import reads them as frames).
#[test]
fn the_shapes_fixture_through_urdf_and_back_is_the_same_robot_and_pinocchio_agrees() {
    let dir = temp_dir("round-trip-shapes");
    let text = std::fs::read_to_string(repo().join("compiler/robotc/tests/fixtures/urdf_export.symo")).unwrap();
    let z = text.lines().find(|l| l.trim_start().starts_with("base { Z")).expect("the fixture's Z");
    let file = dir.join("shapes.symo");
    std::fs::write(&file, text.replace(z, "")).unwrap();
    eprintln!("{}", check(&file, 1, &dir, &mut Vec::new()));
}

#[test]
fn real_urdfs_through_symo_and_back_are_the_same_robot_and_pinocchio_agrees() {
    let dir = temp_dir("real");
    for stem in ["ur5_robot", "panda", "TwoDofs", "double_pendulum_continuous"] {
        let original = repo().join(format!("tests/fixtures/urdf/real/{stem}.urdf"));
        let symo = dir.join(format!("{stem}.symo"));
        ok(robotc(&["import", "urdf", original.to_str().unwrap(), "-o", symo.to_str().unwrap()]));
        let robot = robots::robots_of(&symo).remove(0);
        let values = dir.join(format!("{stem}.json"));
        std::fs::write(&values, "{}").unwrap();
        let (back, back_symo) = export_import(symo.to_str().unwrap(), &values, &dir, &format!("{stem}-back"));
        compare(&robot, &Default::default(), &robots::robots_of(&back_symo).remove(0), &mut Vec::new());
        if cfg!(have_pinocchio) {
            eprintln!("{}{}", harness(&original, &symo, 3), harness(&back, &back_symo, 3));
        }
    }
}
