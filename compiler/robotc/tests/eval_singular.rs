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

/// Values by input name.
type Point = Vec<(&'static str, f64)>;

/// The planar arm's values for `ddm`, with ZZ2 = `zz2` (IA2 = 0: ZZ2 = 0 is the singular
/// inertia).
fn planar_values(zz2: f64) -> Point {
    let names = ["t1", "t2", "QP1", "QP2", "ZZ1", "MX1", "MY1", "IA1", "FV1", "FS1", "ZZ2"];
    let mut v: Vec<(&str, f64)> =
        names.into_iter().zip([0.1, 0.2, 0.3, -0.2, 0.2, 0.1, 0.0, 0.0, 0.0, 0.0, zz2]).collect();
    let more = ["MX2", "MY2", "M2", "IA2", "FV2", "FS2", "GAM1", "GAM2"];
    v.extend(more.into_iter().zip([0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.5]));
    v
}

fn eval_ddm(dir: &Path, zz2: f64) -> Output {
    let json: Vec<String> = planar_values(zz2).iter().map(|(n, v)| format!("\"{n}\": {v:e}")).collect();
    std::fs::write(dir.join("v.json"), format!("{{{}}}", json.join(", "))).unwrap();
    robotc(dir, &["eval", "--color", "never", "--model", "ddm", "--values", "v.json", "planar.symo"])
}

#[test]
fn eval_of_ddm_reports_a_division_by_a_zero_inertia() {
    let dir = temp_dir("ddm");
    std::fs::write(dir.join("planar.symo"), PLANAR).unwrap();
    let out = eval_ddm(&dir, 0.0);
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(out.stdout.is_empty());
    assert!(text.contains("divides by `H2`, which is 0e0: zero to working precision"), "{text}");
    let out = eval_ddm(&dir, 0.05);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(outputs(&out).values().all(|v| v.is_finite()));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The generated `ddm` of the planar arm in `format`, run by `driver` (which writes, per value
/// of ZZ2 in [0, 0.05], the status then the outputs `name value`, and the files it needs into
/// the directory): status 1 at ZZ2 = 0, where `robotc eval` reports the division; status 0 and
/// the outputs of `robotc eval` at ZZ2 = 0.05.
fn check_generated_ddm(format: &str, driver: &dyn Fn(&Path, &[Point]) -> String) {
    let dir = temp_dir(&format!("ddm_{format}"));
    std::fs::write(dir.join("planar.symo"), PLANAR).unwrap();
    let out = robotc(&dir, &["model", "--model", "ddm", "--format", format, "-o", ".", "planar.symo"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = driver(&dir, &[planar_values(0.0), planar_values(0.05)]);
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    assert_eq!(lines.next(), Some("1"), "{format}: ZZ2 = 0 is singular for the generated code:\n{text}");
    assert_eq!(eval_ddm(&dir, 0.0).status.code(), Some(2));
    assert_eq!(lines.next(), Some("0"), "{format}: ZZ2 = 0.05 is regular for the generated code:\n{text}");
    let reference = outputs(&eval_ddm(&dir, 0.05));
    let got: BTreeMap<String, f64> = lines
        .map(|l| {
            let (name, v) = l.split_once(' ').unwrap();
            (name.to_string(), v.parse().unwrap())
        })
        .collect();
    assert_eq!(got.keys().collect::<Vec<_>>(), reference.keys().collect::<Vec<_>>(), "{format}: {text}");
    for (name, want) in &reference {
        let v = got[name];
        assert!((v - want).abs() <= 1e-12 * want.abs().max(1.0), "{format} {name}: {v}, eval {want}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

const DDM_OUTPUTS: [&str; 2] = ["QDP1", "QDP2"];

#[test]
#[cfg_attr(not(have_gcc), ignore = "needs gcc on PATH")]
fn the_generated_c_of_ddm_reports_a_zero_inertia() {
    check_generated_ddm("c", &|dir, points| {
        let mut body = String::new();
        for p in points {
            body.push_str(
                "    {\n        struct Planar2_ddm_in in;\n        struct Planar2_ddm_out out;\n        int st;\n",
            );
            for (n, v) in p {
                body.push_str(&format!("        in.{n} = {v:e};\n"));
            }
            body.push_str("        st = Planar2_ddm(&in, &out);\n        printf(\"%d\\n\", st);\n");
            body.push_str("        if (st != 0 && !isnan(out.QDP1)) printf(\"not NaN\\n\");\n");
            for o in DDM_OUTPUTS {
                body.push_str(&format!("        if (st == 0) printf(\"{o} %.17g\\n\", out.{o});\n"));
            }
            body.push_str("    }\n");
        }
        let driver = format!(
            "#include <stdio.h>\n#include <math.h>\n#include \"Planar2_ddm.h\"\nint main(void)\n{{\n{body}    return 0;\n}}\n"
        );
        std::fs::write(dir.join("driver.c"), driver).unwrap();
        let args =
            ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", "driver", "driver.c", "Planar2_ddm.c"];
        run(dir, "gcc", &[&args[..], &["-lm"]].concat());
        run(dir, "./driver", &[])
    });
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "needs rustc on PATH")]
fn the_generated_rust_of_ddm_reports_a_zero_inertia() {
    check_generated_ddm("rust", &|dir, points| {
        let mut body = String::new();
        for p in points {
            let fields: Vec<String> = p.iter().map(|(n, v)| format!("{n}: {v:e}")).collect();
            body.push_str(&format!("    match m::ddm(&m::Inputs {{ {} }}) {{\n", fields.join(", ")));
            body.push_str(
                "        Err(m::SolveError) => println!(\"1\"),\n        Ok(o) => {\n            println!(\"0\");\n",
            );
            for o in DDM_OUTPUTS {
                body.push_str(&format!("            println!(\"{o} {{:e}}\", o.{o});\n"));
            }
            body.push_str("        }\n    }\n");
        }
        let main = format!("#[path = \"Planar2_ddm.rs\"]\nmod m;\nfn main() {{\n{body}}}\n");
        std::fs::write(dir.join("main.rs"), main).unwrap();
        run(dir, "rustc", &["--edition", "2021", "-D", "warnings", "-A", "dead_code", "-o", "main", "main.rs"]);
        run(dir, "./main", &[])
    });
}

#[test]
#[cfg_attr(not(have_python3), ignore = "needs python3 on PATH")]
fn the_generated_python_of_ddm_reports_a_zero_inertia() {
    check_generated_ddm("python", &|dir, points| {
        let mut s = String::from("import Planar2_ddm as m\n");
        for p in points {
            let args: Vec<String> = p.iter().map(|(n, v)| format!("{n}={v:e}")).collect();
            s.push_str(&format!("try:\n    o = m.ddm({})\n    print(0)\n", args.join(", ")));
            for (k, name) in DDM_OUTPUTS.iter().enumerate() {
                s.push_str(&format!("    print(\"{name}\", repr(o[{k}]))\n"));
            }
            s.push_str("except ZeroDivisionError:\n    print(1)\n");
        }
        std::fs::write(dir.join("check.py"), s).unwrap();
        run(dir, "python3", &["check.py"])
    });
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
