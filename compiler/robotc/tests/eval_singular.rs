//! `robotc eval` and the generated code at singular configurations: the inverse Jacobian (`inv`,
//! a numeric LU solve) of the RX-90 at its wrist singularity (q5 = 0), next to it (q5 = 1e-9:
//! ill-conditioned) and away from it (q5 = 0.3), and the direct dynamics (`ddm`) of a planar arm
//! whose second link is a point mass on its own joint axis (its inertia about the axis, ZZ2 +
//! IA2, is zero: the inertia matrix is singular).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("robotc_eval_singular_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn robotc(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(dir).output().expect("robotc runs")
}

fn rx90_values(dir: &Path, q5: f64) -> PathBuf {
    let path = dir.join(format!("q5_{q5}.json"));
    let json = format!("{{\"t1\": 0.1, \"t2\": 0.2, \"t3\": 0.3, \"t4\": 0.4, \"t5\": {q5}, \"t6\": 0.6}}");
    std::fs::write(&path, json).unwrap();
    path
}

fn eval_inv(dir: &Path, q5: f64) -> Output {
    let rx90 = repo().join("std/robots/rx90.symo");
    let values = rx90_values(dir, q5);
    robotc(
        dir,
        &["eval", "--color", "never", "--model", "inv", "--values", values.to_str().unwrap(), rx90.to_str().unwrap()],
    )
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn outputs(o: &Output) -> BTreeMap<String, f64> {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)))
}

#[test]
fn eval_of_inv_reports_the_wrist_singularity() {
    let dir = temp_dir("inv");
    // singular: an error naming the solve, its pivot and tolerance; no output; exit 2
    let out = eval_inv(&dir, 0.0);
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(out.stdout.is_empty(), "{}", String::from_utf8_lossy(&out.stdout));
    assert!(
        text.contains("error: the 6x6 matrix [JJ11 .. JJ66] of the numeric LU solve is singular: pivot 6"),
        "{text}"
    );
    assert!(text.contains("not above the tolerance"), "{text}");
    // next to it: the outputs, and a warning with the condition estimate
    let out = eval_inv(&dir, 1e-9);
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(
        text.contains(
            "warning: the 6x6 matrix [JJ11 .. JJ66] of the numeric LU solve is ill-conditioned: condition estimate"
        ),
        "{text}"
    );
    assert_eq!(outputs(&out).len(), 36);
    // away from it: no warning
    let out = eval_inv(&dir, 0.3);
    assert_eq!(out.status.code(), Some(0));
    assert!(!stderr(&out).contains("warning"), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

const PLANAR: &str = "robot Planar2 {
    gravity [0, -9.81 m/s^2, 0]
    joint j1 revolute on base
    joint j2 revolute on j1 { d = 0.5 m }
}
";

#[test]
fn eval_of_ddm_reports_a_division_by_a_zero_inertia() {
    let dir = temp_dir("ddm");
    std::fs::write(dir.join("planar.symo"), PLANAR).unwrap();
    let values = |zz2: f64| {
        let json = format!(
            "{{\"t1\": 0.1, \"t2\": 0.2, \"QP1\": 0.3, \"QP2\": -0.2, \"ZZ1\": 0.2, \"MX1\": 0.1, \"MY1\": 0, \"IA1\": 0, \"FV1\": 0, \"FS1\": 0, \"ZZ2\": {zz2}, \"MX2\": 0, \"MY2\": 0, \"M2\": 1, \"IA2\": 0, \"FV2\": 0, \"FS2\": 0, \"GAM1\": 1, \"GAM2\": 0.5}}"
        );
        std::fs::write(dir.join("v.json"), json).unwrap();
        robotc(&dir, &["eval", "--color", "never", "--model", "ddm", "--values", "v.json", "planar.symo"])
    };
    let out = values(0.0);
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(out.stdout.is_empty());
    assert!(text.contains("divides by `H2`, which is 0e0: zero to working precision"), "{text}");
    let out = values(0.05);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(outputs(&out).values().all(|v| v.is_finite()));
    let _ = std::fs::remove_dir_all(&dir);
}

fn run(dir: &Path, program: &str, args: &[&str]) -> String {
    let out = Command::new(program).args(args).current_dir(dir).output().unwrap_or_else(|e| panic!("{program}: {e}"));
    assert!(out.status.success(), "{program} {args:?}: {}{}", String::from_utf8_lossy(&out.stdout), stderr(&out));
    String::from_utf8(out.stdout).unwrap()
}

/// The generated C of `inv` at q5 = 0 returns 1 (outputs NaN); at q5 = 0.3 it returns 0 with
/// the outputs of `robotc eval`.
#[test]
#[cfg_attr(not(have_gcc), ignore = "needs gcc on PATH")]
fn the_generated_c_of_inv_reports_the_wrist_singularity() {
    let dir = temp_dir("c");
    let rx90 = repo().join("std/robots/rx90.symo");
    let out = robotc(&dir, &["model", "--model", "inv", "--format", "c", "-o", ".", rx90.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let header = std::fs::read_to_string(dir.join("RX90_inv.h")).unwrap();
    let inputs: Vec<&str> = header
        .lines()
        .skip_while(|l| !l.starts_with("struct RX90_inv_in"))
        .skip(1)
        .take_while(|l| !l.starts_with("};"))
        .map(|l| l.trim().trim_start_matches("double ").split(';').next().unwrap())
        .collect();
    let outputs_c: Vec<&str> = header
        .lines()
        .skip_while(|l| !l.starts_with("struct RX90_inv_out"))
        .skip(1)
        .take_while(|l| !l.starts_with("};"))
        .map(|l| l.trim().trim_start_matches("double ").split(';').next().unwrap())
        .collect();
    let mut body = String::new();
    for q5 in [0.0, 0.3] {
        body.push_str("    {\n        struct RX90_inv_in in;\n        struct RX90_inv_out out;\n        RX90_inv_defaults(&in);\n");
        for (j, q) in [0.1, 0.2, 0.3, 0.4, q5, 0.6].iter().enumerate() {
            assert!(inputs.contains(&format!("t{}", j + 1).as_str()), "{inputs:?}");
            body.push_str(&format!("        in.t{} = {q:e};\n", j + 1));
        }
        body.push_str("        printf(\"%d\\n\", RX90_inv(&in, &out));\n");
        for o in &outputs_c {
            body.push_str(&format!("        printf(\"{o} %.17g\\n\", out.{o});\n"));
        }
        body.push_str("    }\n");
    }
    let driver = format!("#include <stdio.h>\n#include \"RX90_inv.h\"\nint main(void)\n{{\n{body}    return 0;\n}}\n");
    std::fs::write(dir.join("driver.c"), driver).unwrap();
    run(&dir, "gcc", &["-std=c99", "-Wall", "-Wextra", "-Werror", "-o", "driver", "driver.c", "RX90_inv.c", "-lm"]);
    let text = run(&dir, "./driver", &[]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2 * (outputs_c.len() + 1), "{text}");
    let blocks: Vec<&[&str]> = lines.chunks(outputs_c.len() + 1).collect();
    assert_eq!(blocks[0][0], "1", "q5 = 0 is singular for the generated C");
    assert!(blocks[0][1..].iter().all(|l| l.ends_with("nan")), "the outputs are NaN: {:?}", &blocks[0][..3]);
    assert_eq!(blocks[1][0], "0", "q5 = 0.3 is regular for the generated C");
    let reference = outputs(&eval_inv(&dir, 0.3));
    for line in &blocks[1][1..] {
        let (name, v) = line.split_once(' ').unwrap();
        let (v, want): (f64, f64) = (v.parse().unwrap(), reference[name]);
        assert!((v - want).abs() <= 1e-12 * want.abs().max(1.0), "{name}: C {v}, eval {want}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
