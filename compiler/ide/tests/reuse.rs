//! Salsa reuse through the IDE layer: an editor edit to a link's mass re-runs the robot's
//! dynamics only; its geometry diagnostics are reused.

mod common;

use common::Fixture;

const ARM: &str = "robot Arm {
    param D3 = 0.45 m
    joint j1 revolute on base
    joint j2 revolute on j1 { alpha = 90 deg }
    joint j3 revolute on j2 { d = D3 }
    link j3 { M = 5 kg }
}
";

#[test]
fn editing_a_mass_does_not_recompute_geometry_diagnostics() {
    let mut f = Fixture::new(ARM);
    let path = f.main();
    assert!(f.analysis().diagnostics(&path).unwrap().is_empty());
    f.host.db().start_logging();
    f.host.set_file_text(&path, ARM.replace("M = 5 kg", "M = 5.5 kg"));
    let a = f.analysis();
    assert!(a.diagnostics(&path).unwrap().is_empty());
    let log = f.host.db().take_log();
    let count = |q: &str| log.iter().filter(|e| e.starts_with(&format!("{q}("))).count();
    assert_eq!(count("robot_dynamics"), 1, "{log:#?}");
    assert_eq!(count("geometry_diagnostics"), 0, "{log:#?}");
    // and an edit to the geometry does re-validate it
    drop(a);
    f.host.db().start_logging();
    f.host.set_file_text(&path, ARM.replace("alpha = 90 deg", "alpha = -90 deg"));
    assert!(f.analysis().diagnostics(&path).unwrap().is_empty());
    let log = f.host.db().take_log();
    assert_eq!(log.iter().filter(|e| e.starts_with("geometry_diagnostics(")).count(), 1, "{log:#?}");
}
