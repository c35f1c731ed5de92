//! `robotc import urdf` checked against Pinocchio on real robots (docs/urdf.md, "How the import is
//! checked"): each URDF is imported, and `tests/pinocchio/urdf_check.py` compares `robotc eval`'s
//! inverse dynamics, inertia matrix, direct dynamics and the pose of every URDF link with Pinocchio's
//! rnea, crba, aba and framesForwardKinematics on the same URDF, at random states, to 1e-9.
//!
//! The four robots of the issue are copied in `tests/fixtures/urdf/real/` (PROVENANCE.md); the sweep
//! over the other robots of example-robot-data finds the installed package through python and reads
//! its list from `tests/fixtures/urdf/sweep.txt`. Two tests break a model on purpose (a mass, a
//! length) and expect the harness to fail, so that the check is known to fail when the import is wrong.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Instant;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-urdf-pinocchio-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

/// `robotc import urdf URDF -o SYMO OPTIONS…`; panics with the diagnostics if it fails.
fn import(urdf: &Path, symo: &Path, options: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["--color", "never", "import", "urdf"])
        .arg(urdf)
        .arg("-o")
        .arg(symo)
        .args(options)
        .output()
        .expect("robotc runs");
    assert!(out.status.success(), "robotc import urdf {} {options:?}:\n{}", urdf.display(), text(&out.stderr));
}

/// The harness on an imported `.symo`: its exit code (0 agreement, 1 a model above the tolerance, 2
/// cannot check) and its report.
fn harness(urdf: &Path, symo: &Path, options: &[&str], states: usize, seed: u64) -> (Option<i32>, String) {
    let out: Output = Command::new("python3")
        .arg(repo().join("tests/pinocchio/urdf_check.py"))
        .arg(urdf)
        .arg(symo)
        .arg("--robotc")
        .arg(env!("CARGO_BIN_EXE_robotc"))
        .args(["--states", &states.to_string(), "--seed", &seed.to_string()])
        .args(options)
        .output()
        .expect("python3 runs");
    (out.status.code(), format!("{}{}", text(&out.stdout), text(&out.stderr)))
}

/// Imports a URDF of `tests/fixtures/urdf/real/` with `options` and checks it at 5 random states.
fn check_real(file: &str, options: &[&str]) {
    let urdf = repo().join("tests/fixtures/urdf/real").join(file);
    let symo = scratch(file).join("robot.symo");
    import(&urdf, &symo, options);
    let (code, report) = harness(&urdf, &symo, options, 5, 15);
    println!("{report}");
    assert_eq!(code, Some(0), "{file} {options:?} disagrees with Pinocchio:\n{report}");
}

#[test]
#[cfg_attr(not(have_pinocchio), ignore = "Pinocchio (python3 -m pip install pin) is not installed")]
fn ur5_matches_pinocchio() {
    check_real("ur5_robot.urdf", &[]);
}

#[test]
#[cfg_attr(not(have_pinocchio), ignore = "Pinocchio (python3 -m pip install pin) is not installed")]
fn panda_without_its_fingers_matches_pinocchio() {
    check_real("panda.urdf", &["--tip", "panda_hand"]);
}

#[test]
#[cfg_attr(not(have_pinocchio), ignore = "Pinocchio (python3 -m pip install pin) is not installed")]
fn twodofs_matches_pinocchio() {
    check_real("TwoDofs.urdf", &[]);
}

#[test]
#[cfg_attr(not(have_pinocchio), ignore = "Pinocchio (python3 -m pip install pin) is not installed")]
fn double_pendulum_with_continuous_joints_matches_pinocchio() {
    check_real("double_pendulum_continuous.urdf", &[]);
}

/// `text` with the number after the first `key` (that is not 0) multiplied by `factor`.
fn scale_first(text: &str, key: &str, factor: f64) -> String {
    let mut from = 0;
    while let Some(at) = text[from..].find(key) {
        let start = from + at + key.len();
        let end = start + text[start..].find(|c: char| !(c.is_ascii_digit() || ".-+e".contains(c))).unwrap_or(0);
        match text[start..end].parse::<f64>() {
            Ok(v) if v != 0.0 => return format!("{}{}{}", &text[..start], v * factor, &text[end..]),
            _ => from = end.max(start),
        }
    }
    panic!("no nonzero `{key}` value in the .symo:\n{text}");
}

/// The harness's report on the double pendulum with one number of its `.symo` changed by 1 %.
fn broken_double_pendulum(key: &str) -> (Option<i32>, String) {
    let urdf = repo().join("tests/fixtures/urdf/real/double_pendulum_continuous.urdf");
    let dir = scratch(&format!("broken-{}", key.trim_end_matches([' ', '='])));
    let symo = dir.join("robot.symo");
    import(&urdf, &symo, &[]);
    let imported = std::fs::read_to_string(&symo).expect("imported .symo");
    std::fs::write(&symo, scale_first(&imported, key, 1.01)).expect("write");
    harness(&urdf, &symo, &[], 2, 15)
}

fn failed(report: &str, model: &str) -> bool {
    report.lines().any(|l| l.trim_start().starts_with(&format!("{model}:")) && l.ends_with("FAILED"))
}

#[test]
#[cfg_attr(not(have_pinocchio), ignore = "Pinocchio (python3 -m pip install pin) is not installed")]
fn a_wrong_mass_fails_the_dynamic_models_only() {
    let (code, report) = broken_double_pendulum("mass = ");
    assert_eq!(code, Some(1), "{report}");
    for model in ["dyn", "inm", "ddm"] {
        assert!(failed(&report, model), "{model} should fail:\n{report}");
    }
    assert!(!failed(&report, "fgm"), "the poses do not depend on a mass:\n{report}");
}

#[test]
#[cfg_attr(not(have_pinocchio), ignore = "Pinocchio (python3 -m pip install pin) is not installed")]
fn a_wrong_length_fails_the_poses() {
    let (code, report) = broken_double_pendulum("d = ");
    assert_eq!(code, Some(1), "{report}");
    assert!(failed(&report, "fgm"), "{report}");
}

/// The directory of example-robot-data's robots, found through python (the package installs them
/// with its data files), or `None` when it is not installed.
fn example_robot_data() -> Option<PathBuf> {
    let find = "from importlib.metadata import distribution as d\n\
                files = [str(f) for f in d('example-robot-data').files]\n\
                top = next(f[: f.index('example-robot-data/robots/')] for f in files if 'example-robot-data/robots/' in f)\n\
                print(d('example-robot-data').locate_file(top + 'example-robot-data/robots'))";
    let out = Command::new("python3").args(["-c", find]).output().ok()?;
    out.status.success().then(|| PathBuf::from(text(&out.stdout).trim()))
}

/// A row of `tests/fixtures/urdf/sweep.txt`: a URDF path relative to the package's `robots/`
/// directory, then the options of `robotc import urdf` (`--tip LINK`, `--merge-fixed`, `--exact`).
fn sweep_rows() -> Vec<(String, Vec<String>)> {
    let list = std::fs::read_to_string(repo().join("tests/fixtures/urdf/sweep.txt")).expect("sweep.txt");
    list.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .map(|l| {
            let mut words = l.split_whitespace().map(str::to_string);
            (words.next().expect("a path"), words.collect())
        })
        .collect()
}

#[test]
#[cfg_attr(not(have_pinocchio), ignore = "Pinocchio (python3 -m pip install pin) is not installed")]
fn the_robots_of_example_robot_data_match_pinocchio() {
    let robots = example_robot_data().expect("example-robot-data is installed with pin (python3 -m pip install)");
    let rows = sweep_rows();
    assert!(rows.len() >= 10, "the sweep lists {} robots", rows.len());
    let (rows, dir) = (&rows, scratch("sweep"));
    let check = &|(k, (path, options)): (usize, &(String, Vec<String>))| {
        let start = Instant::now();
        let urdf = robots.join(path);
        assert!(urdf.is_file(), "sweep.txt: {path} is not in {}", robots.display());
        let options: Vec<&str> = options.iter().map(String::as_str).collect();
        let symo = dir.join(format!("{k}.symo"));
        import(&urdf, &symo, &options);
        let (code, report) = harness(&urdf, &symo, &options, 2, 15);
        println!("{path} {options:?} ({:.1} s)\n{report}", start.elapsed().as_secs_f64());
        (code == Some(0)).then_some(()).ok_or(format!("{path} {options:?}:\n{report}"))
    };
    // two workers: CI has two cores, and each check waits on its robotc processes
    let failures: Vec<String> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|w| {
                s.spawn(move || {
                    rows.iter().enumerate().skip(w).step_by(2).filter_map(|r| check(r).err()).collect::<Vec<_>>()
                })
            })
            .collect();
        workers.into_iter().flat_map(|h| h.join().expect("a sweep worker")).collect()
    });
    assert!(failures.is_empty(), "{} of the robots disagree with Pinocchio:\n{}", failures.len(), failures.join("\n"));
}
