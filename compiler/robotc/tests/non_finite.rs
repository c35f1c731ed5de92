//! Non-finite numbers (issue 14): a value that is ∞ or NaN, or that over- or underflows, is an
//! error at the source with its span (E0203–E0207), so `robotc check` reports it, every model
//! refuses the file instead of panicking or emitting `INFINITY`/`NAN`, and the closed-loop
//! checks return (the SR400 with `alpha = pi / 0` used to spin forever in an SVD). Values given
//! at run time (`robotc eval --values`) that make a model non-finite are a CLI error.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// How long one command may run before the test calls it a hang (a debug build checks the
/// SR400 in well under a second).
const HANG: Duration = Duration::from_secs(60);

/// Runs robotc; a run that outlives [`HANG`] is killed and fails the test.
fn robotc(args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(args)
        .current_dir(repo())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("robotc runs");
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > HANG {
            child.kill().ok();
            panic!("robotc {args:?} did not return in {HANG:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

fn temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-non-finite-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The issue's reproducer: the SR400 (a closed loop) with one angle `pi / 0`, on a joint of
/// each branch of the parallelogram and on one outside it.
#[test]
fn sr400_with_a_non_finite_angle_is_an_error_at_its_division() {
    let source = std::fs::read_to_string(repo().join("std/robots/sr400.symo")).unwrap();
    for joint in ["j2", "j5", "j7", "j8"] {
        let line = source.lines().find(|l| l.trim_start().starts_with(&format!("joint {joint} "))).unwrap();
        let edited = if line.contains("alpha = ") {
            line.replacen("alpha = -pi / 2", "alpha = pi / 0", 1).replacen("alpha = pi / 2", "alpha = pi / 0", 1)
        } else {
            line.replacen("{ ", "{ alpha = pi / 0, ", 1)
        };
        assert!(edited.contains("pi / 0"), "{edited}");
        let text = source.replacen(line, &edited, 1);
        let path = temp(&format!("sr400_{joint}.symo"), &text);
        let out = robotc(&["check", "--color", "never", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{joint}: {stderr}");
        assert!(stderr.contains("[E0205] Error: division by zero"), "{joint}: {stderr}");
        assert!(stderr.contains("1 error(s)"), "{joint}: one error, at the source: {stderr}");
        // the model refuses the file too (it used to panic in the optimizer)
        let path = path.to_str().unwrap();
        let out = robotc(&["model", "--model", "fgm", "--format", "c", "--color", "never", path]);
        assert_eq!(out.status.code(), Some(2), "{joint}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

/// Each case: a field of joint `j1` and the code it must raise.
const CASES: &[(&str, &str)] = &[
    ("d = 1 m / 0", "E0205"),
    ("d = 0 m / 0", "E0205"),
    ("alpha = 1 / 0", "E0205"),
    ("d = (0 m)^-1 * 1 m^2", "E0205"),
    ("d = 1 m / (a - a)", "E0205"),
    ("alpha = tan(pi / 2)", "E0206"),
    ("alpha = tan(-3 * pi / 2)", "E0206"),
    ("d = sqrt(-1) * 1 m", "E0206"),
    ("r = 1e400 m", "E0203"),
    ("r = 1e-400 m", "E0204"),
    ("d = 10^400 * 1 m", "E0207"),
    ("d = 1e200 m * 1e200", "E0207"),
    ("d = 2^2000000000 * 1 m", "E0207"),
];

/// Every model the issue names, and the rest of the families (geometric, kinematic, dynamic,
/// identification), on every case: an error at the source, exit 2, never a panic (101).
#[test]
fn every_model_refuses_a_non_finite_value_at_the_source() {
    for (k, (field, code)) in CASES.iter().enumerate() {
        let text = format!(
            "robot R {{\n    param a\n    joint j1 revolute on base {{ {field} }}\n    joint j2 revolute on j1 {{ d = a }}\n}}\n"
        );
        let path = temp(&format!("case{k}.symo"), &text);
        let path = path.to_str().unwrap();
        let out = robotc(&["check", "--color", "never", path]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{field}: {stderr}");
        assert!(stderr.contains(&format!("[{code}] Error")), "{field}: {code} expected: {stderr}");
        // the span is on line 3, inside the field
        assert!(stderr.contains(&format!("{path}:3:")), "{field}: {stderr}");
        for model in ["fgm", "jac", "inv", "vel", "dyn", "eim"] {
            let out = robotc(&["model", "--model", model, "--format", "c", "--color", "never", path]);
            assert_eq!(out.status.code(), Some(2), "{field} / {model}: {}", String::from_utf8_lossy(&out.stderr));
            assert!(out.stdout.is_empty(), "{field} / {model}: no code is generated");
        }
    }
}

/// Values given at run time cannot be checked at the source: a model that is not finite at
/// them is a CLI error: a division by zero names its denominator, an overflow the outputs, and
/// a value that is not a finite number is refused.
#[test]
fn eval_at_values_that_make_a_model_non_finite_is_an_error() {
    let robot = temp(
        "runtime.symo",
        "robot R {\n    param a\n    joint j1 revolute on base\n    joint j2 revolute on j1 { d = 1 m^2 / a }\n}\n",
    );
    let robot = robot.to_str().unwrap();
    let good = temp("good.json", r#"{"a": 2, "t1": 0.1, "t2": 0.2}"#);
    let out = robotc(&["eval", "--model", "fgm", "--values", good.to_str().unwrap(), "--color", "never", robot]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let zero = temp("zero.json", r#"{"a": 0, "t1": 0.1, "t2": 0.2}"#);
    let out = robotc(&["eval", "--model", "fgm", "--values", zero.to_str().unwrap(), "--color", "never", robot]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("`T0T214` divides by `a`, which is 0e0"), "{stderr}");
    // not zero, but 1/a overflows
    let tiny = temp("tiny.json", r#"{"a": 1e-310, "t1": 0.1, "t2": 0.2}"#);
    let out = robotc(&["eval", "--model", "fgm", "--values", tiny.to_str().unwrap(), "--color", "never", robot]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("the model is not finite at the values of") && stderr.contains("`T0T214` = inf"),
        "{stderr}"
    );
    let huge = temp("huge.json", r#"{"a": 1e400, "t1": 0.1, "t2": 0.2}"#);
    let out = robotc(&["eval", "--model", "fgm", "--values", huge.to_str().unwrap(), "--color", "never", robot]);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
}

/// What the editor does (helper of the LSP end-to-end test): one database, the SR400 typed
/// with `alpha = pi / 0` then fixed. Each state is answered (the loop checks no longer spin),
/// and after the fix salsa re-runs the queries: the diagnostics are those of the original.
#[test]
fn the_database_recovers_when_the_value_is_fixed() {
    use robotc_db::{Workspace, queries};
    let good = std::fs::read_to_string(repo().join("std/robots/sr400.symo")).unwrap();
    let bad = good.replacen("joint j7 revolute on j1 { alpha = -pi / 2", "joint j7 revolute on j1 { alpha = pi / 0", 1);
    assert_ne!(good, bad);
    let path = std::env::temp_dir().join(format!("robotc-non-finite-{}", std::process::id())).join("editor.symo");
    let mut ws = Workspace::with_root(path.parent().unwrap());
    let codes = |ws: &mut Workspace, text: &str| -> Vec<&'static str> {
        let file = ws.set_text(&path, text.to_string());
        queries::file_diagnostics(&ws.db, file).iter().map(|d| d.code).collect()
    };
    let original = codes(&mut ws, &good);
    assert!(!original.iter().any(|c| c.starts_with('E')), "{original:?}");
    assert_eq!(codes(&mut ws, &bad), vec!["E0205"]);
    assert_eq!(codes(&mut ws, &good), original);
    assert_eq!(codes(&mut ws, &bad), vec!["E0205"]);
}
