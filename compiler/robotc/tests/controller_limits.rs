//! The joint limits of a spec reach the generated controllers: `robotc model --format
//! rust-controller|c-controller|python-controller` of a robot with limits, compiled and run, print
//! a `LIMITS` table equal to the spec's limits in SI (computed here from the numbers the spec
//! writes), +∞ (−∞ for `lower`) where the spec gives none, NaN for a limit given by a parameter
//! without a value.

use std::path::{Path, PathBuf};
use std::process::Command;

const SPEC: &str = "robot Lim {
  param VMAX = 90 deg/s
  param Q
  joint j1 revolute on base { lower = -170 deg, upper = 170 deg, velocity = 3.15 rad/s, effort = 150 N*m }
  joint j2 prismatic on j1 { alpha = 90 deg, lower = 10 mm, upper = 0.5 m, velocity = 1 m/s, effort = 400 N }
  joint j3 revolute on j2 { lower = -Q, velocity = VMAX }
  frame tool on j3 { r = 0.1 m }
}
";

/// The limits of [`SPEC`] by joint: lower, upper, velocity, effort, in SI.
fn expected() -> [[f64; 4]; 3] {
    let inf = f64::INFINITY;
    [
        [(-170.0f64).to_radians(), 170.0f64.to_radians(), 3.15, 150.0],
        [10.0 / 1000.0, 0.5, 1.0, 400.0],
        [f64::NAN, inf, 90.0f64.to_radians(), inf],
    ]
}

/// A fresh directory holding the spec and the controller of `format` generated from it.
fn generate(format: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-limits-{format}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("lim.symo"), SPEC).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["model", "lim.symo", "--model", "gravity", "--format", format, "-o", "."])
        .current_dir(&dir)
        .output()
        .expect("robotc runs");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    dir
}

/// Runs `program` in `dir` and returns its standard output; it must succeed.
fn run(dir: &Path, program: &str, args: &[&str]) -> String {
    let out = Command::new(program).args(args).current_dir(dir).output().expect("runs");
    assert!(
        out.status.success(),
        "{program}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The printed table (one joint a line, four numbers) equals [`expected`]: the same class
/// (NaN, ±∞) and finite values to 1 ulp-ish (degrees converted either way).
fn check(label: &str, printed: &str) {
    let rows: Vec<Vec<f64>> = printed
        .lines()
        .map(|l| l.split_whitespace().map(|x| x.parse::<f64>().unwrap_or_else(|_| panic!("{label}: {x:?}"))).collect())
        .collect();
    let want = expected();
    assert_eq!(rows.len(), want.len(), "{label}: {printed}");
    for (j, (got, want)) in rows.iter().zip(&want).enumerate() {
        assert_eq!(got.len(), 4, "{label}: {printed}");
        for (k, (g, w)) in got.iter().zip(want).enumerate() {
            let same = if w.is_nan() {
                g.is_nan()
            } else if w.is_infinite() {
                g == w
            } else {
                (g - w).abs() <= 1e-15 * w.abs().max(1.0)
            };
            assert!(same, "{label}: joint {}, limit {k}: {g} instead of {w}", j + 1);
        }
    }
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "rustc is not on PATH")]
fn the_rust_controller_has_the_spec_limits() {
    let dir = generate("rust-controller");
    let main = "#[path = \"Lim_gravity_controller.rs\"]\nmod law;\nfn main() {\n    \
        assert_eq!(law::LIMITS.len(), law::N);\n    \
        for l in law::LIMITS {\n        println!(\"{:?} {:?} {:?} {:?}\", l.lower, l.upper, l.velocity, l.effort);\n    }\n}\n";
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    run(&dir, &rustc, &["--edition", "2024", "-D", "warnings", "-o", "main", "main.rs"]);
    check("rust", &run(&dir, &dir.join("main").to_string_lossy(), &[]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_gcc), ignore = "gcc is not on PATH")]
fn the_c_controller_has_the_spec_limits() {
    let dir = generate("c-controller");
    let main = "#include <stdio.h>\n#include \"Lim_gravity_controller.h\"\nint main(void)\n{\n    int j;\n    \
        for (j = 0; j < LIM_GRAVITY_N; j++) {\n        const Lim_gravity_limits *l = &LIM_GRAVITY_LIMITS[j];\n        \
        printf(\"%.17g %.17g %.17g %.17g\\n\", l->lower, l->upper, l->velocity, l->effort);\n    }\n    return 0;\n}\n";
    std::fs::write(dir.join("main.c"), main).unwrap();
    let flags = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", "main", "main.c"];
    run(&dir, "gcc", &[&flags[..], &["Lim_gravity_controller.c", "-lm"]].concat());
    check("c", &run(&dir, &dir.join("main").to_string_lossy(), &[]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn the_python_controller_has_the_spec_limits() {
    let dir = generate("python-controller");
    let main = "import Lim_gravity_controller as law\nassert len(law.LIMITS) == law.N\n\
        for l in law.LIMITS:\n    print(repr(l.lower), repr(l.upper), repr(l.velocity), repr(l.effort))\n";
    std::fs::write(dir.join("main.py"), main).unwrap();
    check("python", &run(&dir, "python3", &["main.py"]));
    let _ = std::fs::remove_dir_all(&dir);
}
