//! The `robotc` binary, end to end: exit codes, output formats, and the import/export path.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn check_exits_0_on_a_clean_file_and_1_on_errors() {
    let clean = robotc(&["check", "examples/rx90.symo", "std/robots/sr400.symo"]);
    assert_eq!(clean.status.code(), Some(0), "{}", String::from_utf8_lossy(&clean.stderr));
    assert!(clean.stderr.is_empty());

    let bad = robotc(&["check", "--color", "never", "tests/fixtures/bad/060_antecedent_declared_later.symo"]);
    assert_eq!(bad.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(stderr.contains("[E0301] Error"), "{stderr}");

    let missing = robotc(&["check", "no/such/file.symo"]);
    assert_eq!(missing.status.code(), Some(2));
}

#[test]
fn check_json_lists_diagnostics_with_positions() {
    let out = robotc(&["check", "--format", "json", "tests/fixtures/bad/060_antecedent_declared_later.symo"]);
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("json");
    let first = &json.as_array().expect("a list")[0];
    assert_eq!(first["code"], "E0301");
    assert!(first["start"]["line"].as_u64().unwrap() >= 1);
    assert!(first["hint"].is_string());
}

#[test]
fn table_prints_the_frames_and_json_has_every_column() {
    let out = robotc(&["table", "std/robots/sr400.symo"]);
    assert_eq!(out.status.code(), Some(0));
    let text = stdout(&out);
    assert!(text.contains("Robot SR400: closed loop"), "{text}");
    assert!(text.contains("10  3     0   2      Pi/2   0  0      -d8"), "{text}");

    let out = robotc(&["table", "--format", "json", "std/robots/akr3000.symo"]);
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("json");
    assert_eq!(json["NF"], 14);
    assert_eq!(json["B"], 2);
    assert_eq!(json["frames"][12]["ant"], 7);
    assert_eq!(json["frames"][12]["gamma"], "g13");

    let dir = std::env::temp_dir().join(format!("robotc-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let two = dir.join("two.symo");
    std::fs::write(&two, "robot A { joint a1 revolute on base }\nrobot B { joint b1 prismatic on base }\n").unwrap();
    let several = robotc(&["table", two.to_str().unwrap()]);
    assert_eq!(several.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&several.stderr).contains("--robot"));
    let chosen = robotc(&["table", two.to_str().unwrap(), "--robot", "B"]);
    assert!(stdout(&chosen).contains("Robot B: simple open loop"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The joint limits: a table after the geometric one (only when a joint has limits), in SI with
/// their units; in JSON a `limits` object per frame, numbers in SI for constant limits, the
/// expression for a symbolic one, `null` where there is none.
#[test]
fn table_shows_the_joint_limits_in_si() {
    let dir = std::env::temp_dir().join(format!("robotc-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("limits.symo");
    std::fs::write(
        &file,
        "robot L {\n  param Q\n  joint j1 revolute on base { lower = -170 deg, upper = 170 deg, velocity = 90 deg/s, \
         effort = 150 N*m }\n  joint j2 prismatic on j1 { lower = 10 mm, upper = Q, velocity = 1 m/s }\n  \
         frame tool on j2 { r = 0.1 m }\n}\n",
    )
    .unwrap();
    let text = stdout(&robotc(&["table", file.to_str().unwrap()]));
    let section: Vec<&str> = text.lines().skip_while(|l| *l != "Joint limits (SI)").take(4).collect();
    assert_eq!(
        section,
        [
            "Joint limits (SI)",
            "j  name  lower          upper         velocity    effort",
            "1  j1    -17*Pi/18 rad  17*Pi/18 rad  Pi/2 rad/s  150 N*m",
            "2  j2    0.01 m         Q m           1 m/s       -",
        ],
        "{text}"
    );
    let geometric = text.find("Geometric parameters").unwrap();
    assert!(geometric < text.find("Joint limits").unwrap(), "{text}");

    let json: serde_json::Value =
        serde_json::from_str(&stdout(&robotc(&["table", "--format", "json", file.to_str().unwrap()]))).expect("json");
    let limits = |j: usize, name: &str| json["frames"][j]["limits"][name].clone();
    let degrees = |x: f64| x.to_radians();
    assert!((limits(0, "lower").as_f64().unwrap() - degrees(-170.0)).abs() < 1e-15);
    assert!((limits(0, "upper").as_f64().unwrap() - degrees(170.0)).abs() < 1e-15);
    assert!((limits(0, "velocity").as_f64().unwrap() - degrees(90.0)).abs() < 1e-15);
    assert_eq!(limits(0, "effort"), 150.0);
    assert_eq!(limits(1, "lower"), 0.01);
    assert_eq!(limits(1, "upper"), "Q");
    assert_eq!(limits(1, "effort"), serde_json::Value::Null);
    assert_eq!(
        json["frames"][2]["limits"],
        serde_json::json!({"lower": null, "upper": null, "velocity": null, "effort": null})
    );

    let plain = stdout(&robotc(&["table", "std/robots/sr400.symo"]));
    assert!(!plain.contains("Joint limits"), "{plain}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn import_then_check_then_export_par() {
    let dir = std::env::temp_dir().join(format!("robotc-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let symo = dir.join("sr400.symo");
    let par = dir.join("sr400.par");
    let out = robotc(&["import", "par", "compiler/par/tests/fixtures/sr400.par", "-o", symo.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let check = robotc(&["check", symo.to_str().unwrap()]);
    assert_eq!(check.status.code(), Some(0), "{}", String::from_utf8_lossy(&check.stderr));
    let export = robotc(&["export", "par", symo.to_str().unwrap(), "-o", par.to_str().unwrap()]);
    assert_eq!(export.status.code(), Some(0));
    let text = std::fs::read_to_string(&par).unwrap();
    assert!(text.contains("Ant = 0,1,2,3,4,5,1,7,8,3"), "{text}");

    let _ = std::fs::remove_dir_all(&dir);

    let bad = robotc(&["import", "par", "compiler/par/tests/fixtures/bad/ant_too_short.par"]);
    assert_eq!(bad.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(stderr.contains("ant_too_short.par:") && stderr.contains("error:"), "{stderr}");
}

#[test]
fn fmt_check_accepts_the_formatted_std_library() {
    let out = robotc(&["fmt", "--check", "std/joints.symo", "std/robots/rx90.symo"]);
    assert_eq!(out.status.code(), Some(0), "{}", stdout(&out));
}

/// `robotc eval` of the fast geometric model equals the Pinocchio reference transforms.
#[test]
fn eval_of_the_fast_geometric_model_matches_the_reference_transforms() {
    let reference: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("tests/fixtures/pinocchio/rx90_reference.json")).unwrap(),
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("robotc-eval-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (index, case) in reference["cases"].as_array().unwrap().iter().enumerate() {
        let q = case["q"].as_array().unwrap();
        let values: serde_json::Map<String, serde_json::Value> =
            q.iter().enumerate().map(|(j, v)| (format!("t{}", j + 1), v.clone())).collect();
        let path = dir.join(format!("case{index}.json"));
        std::fs::write(&path, serde_json::Value::Object(values).to_string()).unwrap();
        for (model, sums) in [("fgm", "contracted"), ("fgm", "expanded"), ("trm", "contracted"), ("trm", "expanded")] {
            let out = robotc(&[
                "eval",
                "std/robots/rx90.symo",
                "--model",
                model,
                "--angle-sums",
                sums,
                "--frames",
                "0:6",
                "--values",
                path.to_str().unwrap(),
            ]);
            assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
            let got: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
            let expected = &case["transforms"]["0T6"];
            for r in 0..3 {
                for s in 0..4 {
                    let name = format!("T0T6{}{}", r + 1, s + 1);
                    let g = got[&name].as_f64().unwrap_or_else(|| panic!("{name} missing"));
                    let e = expected[r][s].as_f64().unwrap();
                    assert!((g - e).abs() < 1e-12, "case {index} {model} {sums} {name}: {g} vs {e}");
                }
            }
        }
    }
    let missing = robotc(&[
        "eval",
        "std/robots/rx90.symo",
        "--model",
        "fgm",
        "--values",
        dir.join("none.json").to_str().unwrap(),
    ]);
    assert_eq!(missing.status.code(), Some(2));
    std::fs::write(dir.join("partial.json"), "{\"t1\": 0.5}").unwrap();
    let partial = robotc(&[
        "eval",
        "std/robots/rx90.symo",
        "--model",
        "fgm",
        "--values",
        dir.join("partial.json").to_str().unwrap(),
    ]);
    assert_eq!(partial.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&partial.stderr);
    assert!(
        stderr.contains("no value for") && stderr.contains("t2, t3"),
        "the error names the missing symbols: {stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The C emitted for the RX-90 fast geometric model compiles with -Wall -Wextra -Werror and
/// prints the numbers of `robotc eval`.
#[test]
#[cfg_attr(not(have_gcc), ignore = "gcc is not on PATH")]
fn emitted_c_compiles_and_agrees_with_eval() {
    let dir = std::env::temp_dir().join(format!("robotc-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out =
        robotc(&["model", "std/robots/rx90.symo", "--model", "fgm", "--format", "c", "-o", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let header = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .find(|n| n.ends_with(".h"))
        .expect("a header");
    let text = std::fs::read_to_string(dir.join(&header)).unwrap();
    let stem = header.trim_end_matches(".h").to_string();
    // The array entry point takes the inputs in the order of the header's comment block.
    assert!(text.contains(&format!("{stem}_array")), "{text}");
    // ` *   [0] t6: joint variable` lines between `Inputs (` and `Outputs (`.
    let block = &text[text.find("Inputs (").unwrap()..text.find("Outputs (").unwrap()];
    let inputs: Vec<String> = block
        .lines()
        .filter_map(|l| l.split_once("] ").and_then(|(_, rest)| rest.split_once(':')).map(|(n, _)| n.to_string()))
        .collect();
    assert!(inputs.len() >= 8, "{inputs:?}");
    let values: Vec<(String, f64)> =
        inputs.iter().enumerate().map(|(k, name)| (name.clone(), 0.1 + 0.07 * k as f64)).collect();
    let n_in = values.len();
    let driver = format!(
        "#include <stdio.h>\n#include \"{header}\"\nint main(void) {{\n    const double in[{n_in}] = {{{}}};\n    double out[12];\n    {stem}_array(in, out);\n    for (int i = 0; i < 12; i++) printf(\"%.17g\\n\", out[i]);\n    return 0;\n}}\n",
        values.iter().map(|(_, v)| format!("{v:?}")).collect::<Vec<_>>().join(", ")
    );
    std::fs::write(dir.join("main.c"), driver).unwrap();
    let compile = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-o", "model", "main.c", &format!("{stem}.c"), "-lm"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(compile.status.success(), "{}", String::from_utf8_lossy(&compile.stderr));
    let run = Command::new(dir.join("model")).output().unwrap();
    let printed: Vec<f64> = stdout(&run).lines().map(|l| l.parse().unwrap()).collect();

    let json: serde_json::Map<String, serde_json::Value> =
        values.iter().map(|(n, v)| (n.clone(), serde_json::json!(v))).collect();
    std::fs::write(dir.join("values.json"), serde_json::Value::Object(json).to_string()).unwrap();
    let eval = robotc(&[
        "eval",
        "std/robots/rx90.symo",
        "--model",
        "fgm",
        "--values",
        dir.join("values.json").to_str().unwrap(),
    ]);
    assert_eq!(eval.status.code(), Some(0), "{}", String::from_utf8_lossy(&eval.stderr));
    let expected: serde_json::Value = serde_json::from_str(&stdout(&eval)).unwrap();
    let mut k = 0;
    for r in 1..=3 {
        for s in 1..=4 {
            let e = expected[format!("T0T6{r}{s}")].as_f64().unwrap();
            assert!((printed[k] - e).abs() <= 1e-12 * (1.0 + e.abs()), "T0T6{r}{s}: C {} vs eval {e}", printed[k]);
            k += 1;
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The RX-90 fast geometric model emitted as `format` (`rust` or `python`) into `dir`, the
/// arguments of a point in the order of its inputs (`INPUT_NAMES` / `INPUTS`), and a check
/// that printed numbers are those of `robotc eval` there.
fn rx90_fgm(dir: &Path, format: &str) -> (String, Vec<String>, impl Fn(&str, &str)) {
    std::fs::create_dir_all(dir).unwrap();
    let source = |format: &str| {
        let out = robotc(&["model", "std/robots/rx90.symo", "--model", "fgm", "--format", format]);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        stdout(&out)
    };
    // The input names, in order, from the Rust constant.
    let rust = source("rust");
    let line = rust.lines().find(|l| l.starts_with("pub const INPUT_NAMES")).expect("INPUT_NAMES");
    let names: Vec<String> = line.split('"').skip(1).step_by(2).map(str::to_string).collect();
    let values: Vec<f64> = (0..names.len()).map(|k| 0.3 - 0.11 * k as f64).collect();
    let json: serde_json::Map<String, serde_json::Value> =
        names.iter().zip(&values).map(|(n, v)| (n.clone(), serde_json::json!(v))).collect();
    std::fs::write(dir.join("values.json"), serde_json::Value::Object(json).to_string()).unwrap();
    let eval = robotc(&[
        "eval",
        "std/robots/rx90.symo",
        "--model",
        "fgm",
        "--values",
        dir.join("values.json").to_str().unwrap(),
    ]);
    let expected: serde_json::Value = serde_json::from_str(&stdout(&eval)).unwrap();
    let expected: Vec<f64> = (1..=3)
        .flat_map(|r| (1..=4).map(move |s| (r, s)))
        .map(|(r, s)| expected[format!("T0T6{r}{s}")].as_f64().unwrap())
        .collect();
    let args: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
    let compare = move |label: &str, printed: &str| {
        let got: Vec<f64> = printed.lines().map(|l| l.trim().parse().unwrap()).collect();
        assert_eq!(got.len(), 12, "{label}: {printed}");
        for (g, e) in got.iter().zip(&expected) {
            assert!((g - e).abs() <= 1e-12 * (1.0 + e.abs()), "{label}: {g} vs eval {e}");
        }
    };
    let text = if format == "rust" { rust } else { source(format) };
    (text, args, compare)
}

/// The Rust emitted for the RX-90 fast geometric model runs and prints the numbers of
/// `robotc eval`.
#[test]
#[cfg_attr(not(have_rustc), ignore = "rustc is not on PATH")]
fn emitted_rust_runs_and_agrees_with_eval() {
    let dir = std::env::temp_dir().join(format!("robotc-rs-{}", std::process::id()));
    let (rust, args, compare) = rx90_fgm(&dir, "rust");
    std::fs::write(dir.join("model.rs"), &rust).unwrap();
    let main = format!(
        "mod model;\nfn main() {{\n    let out = model::fgm_array(&[{}]);\n    for v in out {{ println!(\"{{v:?}}\"); }}\n}}\n",
        args.join(", ")
    );
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let rustc = Command::new("rustc")
        .args(["--edition", "2021", "-D", "warnings", "-O", "-o", "model_rs", "main.rs"])
        .current_dir(&dir)
        .output()
        .expect("rustc runs");
    assert!(rustc.status.success(), "{}", String::from_utf8_lossy(&rustc.stderr));
    compare("rust", &stdout(&Command::new(dir.join("model_rs")).output().unwrap()));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Python emitted for the RX-90 fast geometric model runs and prints the numbers of
/// `robotc eval`.
#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn emitted_python_runs_and_agrees_with_eval() {
    let dir = std::env::temp_dir().join(format!("robotc-py-{}", std::process::id()));
    let (python, args, compare) = rx90_fgm(&dir, "python");
    std::fs::write(dir.join("model_py.py"), &python).unwrap();
    let script = format!("import model_py\nfor v in model_py.fgm({}):\n    print(repr(v))\n", args.join(", "));
    let out = Command::new("python3").arg("-c").arg(&script).current_dir(&dir).output().expect("python3 runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    compare("python", &stdout(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The matrices of the inverse geometric model equal the transforms they are defined as:
/// forward U0 = 0T6 and U2 = 2T6, backward UB1 = 0T5 (5.5.5).
#[test]
fn igm_matrices_equal_their_definitions() {
    let dir = std::env::temp_dir().join(format!("robotc-mpi-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let values = dir.join("values.json");
    std::fs::write(&values, r#"{"t1": 0.3, "t2": -0.7, "t3": 1.1, "t4": 0.2, "t5": -1.3, "t6": 0.9}"#).unwrap();
    let eval = |args: &[&str]| -> serde_json::Value {
        let mut all = vec!["eval", "std/robots/rx90.symo"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--values", values.to_str().unwrap()]);
        let out = robotc(&all);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_str(&stdout(&out)).unwrap()
    };
    let forward = eval(&["--model", "mpi"]);
    let backward = eval(&["--model", "mpi-backward"]);
    let t06 = eval(&["--model", "trm", "--frames", "0:6"]);
    let t26 = eval(&["--model", "trm", "--frames", "2:6"]);
    let t05 = eval(&["--model", "trm", "--frames", "0:5"]);
    for r in 1..=3 {
        for s in 1..=4 {
            let pairs =
                [(&forward, "U0", &t06, "T0T6"), (&forward, "U2", &t26, "T2T6"), (&backward, "UB1", &t05, "T0T5")];
            for (u, u_name, t, matrix) in pairs {
                let name = format!("{u_name}{r}{s}");
                let a = u[&name].as_f64().unwrap_or_else(|| panic!("{name}"));
                let b = t[format!("{matrix}{r}{s}")].as_f64().unwrap();
                assert!((a - b).abs() < 1e-12, "{name} = {a}, {matrix}{r}{s} = {b}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// One model's emitted C, Rust and Python, compiled and run at one point, against `robotc
/// eval` at the same point (inputs and outputs in the order of the JSON format's lists).
fn emitted_code_agrees_with_eval(file: &str, model_args: &[&str], function: &str) {
    // the file too: tests run in parallel and two may emit the same model of different robots
    let stem = Path::new(file).file_stem().unwrap().to_string_lossy().into_owned();
    let tag = format!("{stem}{}", model_args.join("_").replace(['-', ','], ""));
    let dir = std::env::temp_dir().join(format!("robotc-emit-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let emit = |format: &str, out_dir: Option<&Path>| {
        let mut args = vec!["model", file];
        args.extend_from_slice(model_args);
        args.extend_from_slice(&["--format", format]);
        if let Some(d) = out_dir {
            args.extend_from_slice(&["-o", d.to_str().unwrap()]);
        }
        let out = robotc(&args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        stdout(&out)
    };
    let json: serde_json::Value = serde_json::from_str(&emit("json", None)).unwrap();
    let inputs: Vec<String> =
        json["inputs"].as_array().unwrap().iter().map(|i| i["name"].as_str().unwrap().to_string()).collect();
    let outputs: Vec<String> =
        json["outputs"].as_array().unwrap().iter().map(|o| o.as_str().unwrap().to_string()).collect();
    assert!(!outputs.is_empty());
    let values: Vec<f64> = (0..inputs.len()).map(|k| 0.35 - 0.09 * k as f64).collect();
    let object: serde_json::Map<String, serde_json::Value> =
        inputs.iter().zip(&values).map(|(n, v)| (n.clone(), serde_json::json!(v))).collect();
    std::fs::write(dir.join("values.json"), serde_json::Value::Object(object).to_string()).unwrap();
    let values_path = dir.join("values.json");
    let mut eval_args = vec!["eval", file];
    eval_args.extend_from_slice(model_args);
    eval_args.extend_from_slice(&["--values", values_path.to_str().unwrap()]);
    let eval = robotc(&eval_args);
    assert_eq!(eval.status.code(), Some(0), "{}", String::from_utf8_lossy(&eval.stderr));
    let expected: serde_json::Value = serde_json::from_str(&stdout(&eval)).unwrap();
    let expected: Vec<f64> = outputs.iter().map(|o| expected[o].as_f64().unwrap()).collect();
    let (n, m) = (inputs.len(), outputs.len());
    let args: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
    let compare = |label: &str, printed: &str| {
        let got: Vec<f64> = printed.lines().map(|l| l.trim().parse().unwrap()).collect();
        assert_eq!(got.len(), m, "{label}: {printed}");
        for ((g, e), name) in got.iter().zip(&expected).zip(&outputs) {
            assert!((g - e).abs() <= 1e-12 * (1.0 + e.abs()), "{label} {name}: {g} vs eval {e}");
        }
    };
    // C
    emit("c", Some(&dir));
    let header = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .find(|n| n.ends_with(".h"))
        .expect("a header");
    let stem = header.trim_end_matches(".h").to_string();
    // a model without inputs still takes an array of one (C has no empty arrays)
    let c_inputs = if n == 0 { "0.0".to_string() } else { args.join(", ") };
    let driver = format!(
        "#include <stdio.h>\n#include \"{header}\"\nint main(void) {{\n    const double in[{}] = {{{c_inputs}}};\n    double out[{m}];\n    {stem}_array(in, out);\n    for (int i = 0; i < {m}; i++) printf(\"%.17g\\n\", out[i]);\n    return 0;\n}}\n",
        n.max(1)
    );
    std::fs::write(dir.join("main.c"), driver).unwrap();
    let cc = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-o", "model_c", "main.c", &format!("{stem}.c"), "-lm"])
        .current_dir(&dir)
        .output()
        .expect("gcc runs");
    assert!(cc.status.success(), "{}", String::from_utf8_lossy(&cc.stderr));
    compare("C", &stdout(&Command::new(dir.join("model_c")).output().unwrap()));
    // Rust (a model ending with a numeric solve returns a `Result`)
    let rust = emit("rust", None);
    let unwrap = if rust.contains("pub struct SolveError") { ".unwrap()" } else { "" };
    std::fs::write(dir.join("model.rs"), rust).unwrap();
    let main = format!(
        "mod model;\nfn main() {{\n    let out = model::{function}_array(&[{}]){unwrap};\n    for v in out {{ println!(\"{{v:?}}\"); }}\n}}\n",
        args.join(", ")
    );
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let rustc = Command::new("rustc")
        .args(["--edition", "2021", "-D", "warnings", "-o", "model_rs", "main.rs"])
        .current_dir(&dir)
        .output()
        .expect("rustc runs");
    assert!(rustc.status.success(), "{}", String::from_utf8_lossy(&rustc.stderr));
    compare("Rust", &stdout(&Command::new(dir.join("model_rs")).output().unwrap()));
    // Python
    std::fs::write(dir.join("model_py.py"), emit("python", None)).unwrap();
    let script = format!("import model_py\nfor v in model_py.{function}({}):\n    print(repr(v))\n", args.join(", "));
    let py = Command::new("python3").arg("-c").arg(&script).current_dir(&dir).output().expect("python3 runs");
    assert!(py.status.success(), "{}", String::from_utf8_lossy(&py.stderr));
    compare("Python", &stdout(&py));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The kinematic and loop models' emitted code (C, Rust, Python) agrees with `robotc eval`.
#[test]
#[cfg_attr(not(all(have_gcc, have_rustc, have_python3)), ignore = "needs gcc, rustc and python3 on PATH")]
fn emitted_kinematic_models_agree_with_eval() {
    emitted_code_agrees_with_eval("std/robots/rx90.symo", &["--model", "jac"], "jac");
    emitted_code_agrees_with_eval(
        "std/robots/rx90.symo",
        &["--model", "jac", "--link", "6", "--projection", "3", "--via", "4"],
        "jac",
    );
    emitted_code_agrees_with_eval(
        "std/robots/rx90.symo",
        &["--model", "det", "--projection", "3", "--via", "4"],
        "det",
    );
    emitted_code_agrees_with_eval("std/robots/rx90.symo", &["--model", "vel"], "vel");
    emitted_code_agrees_with_eval("std/robots/sr400.symo", &["--model", "acc"], "acc");
    emitted_code_agrees_with_eval("std/robots/sr400.symo", &["--model", "ckel"], "ckel");
    emitted_code_agrees_with_eval("std/robots/akr3000.symo", &["--model", "ckel"], "ckel");
    emitted_code_agrees_with_eval("std/robots/sr400.symo", &["--model", "ickel"], "ickel");
    emitted_code_agrees_with_eval("std/robots/sr400.symo", &["--model", "cgel"], "cgel");
}

/// The dynamic models' emitted code (C, Rust, Python) agrees with `robotc eval`: a serial
/// robot with friction, rotor inertia and wrench symbols, a tree, and the equivalent tree of
/// a closed loop.
#[test]
#[cfg_attr(not(all(have_gcc, have_rustc, have_python3)), ignore = "needs gcc, rustc and python3 on PATH")]
fn emitted_dynamic_models_agree_with_eval() {
    emitted_code_agrees_with_eval("std/robots/rx90.symo", &["--model", "dyn"], "dyn");
    emitted_code_agrees_with_eval("examples/rx90.symo", &["--model", "dyn", "--outputs", "GAM*,E*,N*"], "dyn");
    emitted_code_agrees_with_eval("examples/tree3.symo", &["--model", "inm"], "inm");
    emitted_code_agrees_with_eval("examples/tree3.symo", &["--model", "lag"], "lag");
    emitted_code_agrees_with_eval("examples/tree3.symo", &["--model", "ddm"], "ddm");
    emitted_code_agrees_with_eval("std/robots/sr400.symo", &["--model", "ccg"], "ccg");
    emitted_code_agrees_with_eval("examples/loads/rx90_geared.symo", &["--model", "loads"], "loads");
    emitted_code_agrees_with_eval("std/robots/sr400.symo", &["--model", "dyn-closed"], "dyn_closed");
    emitted_code_agrees_with_eval("std/robots/akr3000.symo", &["--model", "ccg-closed"], "ccg_closed");
}

/// The identification models' emitted code (C, Rust, Python) agrees with `robotc eval`: `dim`
/// of the RX-90 (sign(q̇) of the Coulomb friction columns included), `fdi` of a tree, and the
/// energy (on the base parameters) and power models of the RX-90.
#[test]
#[cfg_attr(not(all(have_gcc, have_rustc, have_python3)), ignore = "needs gcc, rustc and python3 on PATH")]
fn emitted_identification_models_agree_with_eval() {
    emitted_code_agrees_with_eval("std/robots/rx90.symo", &["--model", "dim"], "dim");
    emitted_code_agrees_with_eval("examples/tree3.symo", &["--model", "fdi"], "fdi");
    emitted_code_agrees_with_eval("std/robots/rx90.symo", &["--model", "eim", "--base"], "eim");
    emitted_code_agrees_with_eval("std/robots/rx90.symo", &["--model", "pim"], "pim");
}

/// The models that end with a generated numeric LU solve (the RX-90's full 0J6, which is not
/// block-triangular, and a 7R loop with a block of 5 passive joints): their emitted C, Rust and
/// Python solve it and agree with `robotc eval`.
#[test]
#[cfg_attr(not(all(have_gcc, have_rustc, have_python3)), ignore = "needs gcc, rustc and python3 on PATH")]
fn emitted_numeric_solves_agree_with_eval() {
    emitted_code_agrees_with_eval("std/robots/rx90.symo", &["--model", "inv", "--projection", "0"], "inv");
    emitted_code_agrees_with_eval("compiler/robotc/tests/fixtures/spatial_7r.symo", &["--model", "ickel"], "ickel");
}

/// X of A·X = B by Gauss-Jordan elimination with partial pivoting (the test's own solver).
#[allow(clippy::needless_range_loop)] // the textbook loops, indices as in the algorithm
fn gauss_jordan(mut a: Vec<Vec<f64>>, mut b: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let n = a.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs())).unwrap();
        a.swap(k, p);
        b.swap(k, p);
        for i in 0..n {
            if i != k {
                let f = a[i][k] / a[k][k];
                for j in 0..n {
                    a[i][j] -= f * a[k][j];
                }
                for j in 0..b[i].len() {
                    b[i][j] -= f * b[k][j];
                }
            }
        }
    }
    (0..n).map(|i| b[i].iter().map(|x| x / a[i][i]).collect()).collect()
}

/// `robotc eval` of a model at `values` (a JSON object), as name → value.
fn eval_model(file: &str, model_args: &[&str], values: &serde_json::Value) -> serde_json::Value {
    let path = std::env::temp_dir().join(format!("robotc-solve-{}-{}.json", model_args.join("_"), std::process::id()));
    std::fs::write(&path, values.to_string()).unwrap();
    let mut args = vec!["eval", file];
    args.extend_from_slice(model_args);
    args.extend_from_slice(&["--values", path.to_str().unwrap()]);
    let out = robotc(&args);
    let _ = std::fs::remove_file(&path);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_str(&stdout(&out)).unwrap()
}

fn entries(v: &serde_json::Value, prefix: &str, rows: usize, cols: usize) -> Vec<Vec<f64>> {
    (1..=rows)
        .map(|r| {
            (1..=cols)
                .map(|c| v[format!("{prefix}{r}{c}")].as_f64().unwrap_or_else(|| panic!("{prefix}{r}{c}")))
                .collect()
        })
        .collect()
}

/// `robotc eval` of the numeric `inv` is the inverse of the evaluated `jac` matrix, and of the
/// numeric `ickel` is −Wp⁻¹Wa of the evaluated `ckel`; `robotc model` says which route it took.
#[test]
fn eval_of_numeric_solves_inverts_the_evaluated_matrices() {
    let values = serde_json::json!({"t1": 0.3, "t2": -0.5, "t3": 0.7, "t4": 0.2, "t5": -0.9, "t6": 0.4,
        "QP1": 0.0, "QP2": 0.0, "QP3": 0.0, "QP4": 0.0, "QP5": 0.0, "QP6": 0.0});
    let rx90 = "std/robots/rx90.symo";
    let inv = eval_model(rx90, &["--model", "inv", "--projection", "0"], &values);
    let jac = eval_model(rx90, &["--model", "jac", "--projection", "0"], &values);
    let identity: Vec<Vec<f64>> = (0..6).map(|i| (0..6).map(|j| if i == j { 1.0 } else { 0.0 }).collect()).collect();
    let expected = gauss_jordan(entries(&jac, "JJ", 6, 6), identity);
    let got = entries(&inv, "JI", 6, 6);
    for (r, (g, e)) in got.iter().zip(&expected).enumerate() {
        for (c, (g, e)) in g.iter().zip(e).enumerate() {
            assert!((g - e).abs() <= 1e-12 * (1.0 + e.abs()), "JI{}{}: {g} vs {e}", r + 1, c + 1);
        }
    }
    let listing = robotc(&["model", rx90, "--model", "inv", "--projection", "0"]);
    let text = stdout(&listing);
    assert!(text.contains("plus a numeric LU solve (partial pivoting): 6x6, 6 right-hand sides"), "{text}");
    assert!(String::from_utf8_lossy(&listing.stderr).contains("generated numeric LU solve"));
    let block = robotc(&["model", rx90, "--model", "inv", "--projection", "3", "--via", "4"]);
    assert!(String::from_utf8_lossy(&block.stderr).contains("block-triangular"));

    let seven = "compiler/robotc/tests/fixtures/spatial_7r.symo";
    let fixture = std::fs::read_to_string(repo().join(seven)).unwrap();
    let t7: f64 = fixture.split("t7 = ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    let closed = serde_json::json!({"t1": 0.0, "t2": 0.4, "t3": -0.7, "t4": 0.9, "t5": 0.5, "t6": -0.6, "t7": t7});
    let ickel = eval_model(seven, &["--model", "ickel"], &closed);
    let ckel = eval_model(seven, &["--model", "ckel", "--outputs", "WA*,WP*"], &closed);
    let minus_wa: Vec<Vec<f64>> = entries(&ckel, "WA", 5, 1).into_iter().map(|r| vec![-r[0]]).collect();
    let expected = gauss_jordan(entries(&ckel, "WP", 5, 5), minus_wa);
    let got = entries(&ickel, "W", 5, 1);
    for (r, (g, e)) in got.iter().zip(&expected).enumerate() {
        assert!((g[0] - e[0]).abs() <= 1e-12 * (1.0 + e[0].abs()), "W{}1: {} vs {}", r + 1, g[0], e[0]);
    }
    let note = robotc(&["model", seven, "--model", "ickel"]);
    assert!(String::from_utf8_lossy(&note.stderr).contains("generated numeric LU solve"));
    let symbolic = robotc(&["model", "std/robots/sr400.symo", "--model", "ickel"]);
    assert!(String::from_utf8_lossy(&symbolic.stderr).contains("symbolic"));
}

/// `robotc base` end to end on a robot with numeric parameters (Tree3): the symbolic and
/// numerical methods agree, the written base robot (`--symo`) checks and gives the torques of
/// the original, and `--base` gives them too, with fewer operations.
#[test]
fn base_parameters_end_to_end() {
    let dir = std::env::temp_dir().join(format!("robotc-base-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (symo, regp) = (dir.join("tree3base.symo"), dir.join("tree3.regp"));
    let out = robotc(&[
        "base",
        "examples/tree3.symo",
        "--numeric",
        "--format",
        "json",
        "--symo",
        symo.to_str().unwrap(),
        "--regp",
        regp.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("json");
    let count = json["count"].as_u64().unwrap();
    assert_eq!(json["numeric"]["rank"].as_u64(), Some(count), "{json}");
    assert!(json["numeric"]["leftovers"].as_array().unwrap().is_empty(), "{json}");
    let relations = std::fs::read_to_string(&regp).unwrap();
    assert!(relations.lines().count() >= 5 && relations.contains("XXR3 = XX3 - YY3"), "{relations}");
    let check = robotc(&["check", symo.to_str().unwrap()]);
    assert_eq!(check.status.code(), Some(0), "{}", String::from_utf8_lossy(&check.stderr));
    // the torques: original, --base, and the written base robot, at one state
    let values = dir.join("state.json");
    std::fs::write(
        &values,
        r#"{"t1": 0.3, "t2": -0.7, "t3": 1.1, "QP1": 0.5, "QP2": -1.2, "QP3": 0.8, "QDP1": 0.9, "QDP2": 0.4, "QDP3": -0.6}"#,
    )
    .unwrap();
    let eval = |args: &[&str]| -> serde_json::Value {
        let mut all = vec!["eval"];
        all.extend_from_slice(args);
        all.extend(["--model", "dyn", "--values", values.to_str().unwrap()]);
        let o = robotc(&all);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_str(&stdout(&o)).unwrap()
    };
    let standard = eval(&["examples/tree3.symo"]);
    for other in [eval(&["examples/tree3.symo", "--base"]), eval(&[symo.to_str().unwrap()])] {
        for (k, v) in standard.as_object().unwrap() {
            let (a, b) = (v.as_f64().unwrap(), other[k].as_f64().unwrap());
            assert!((a - b).abs() < 1e-9 * (1.0 + a.abs()), "{k}: {a} vs {b}");
        }
    }
    let ops = |args: &[&str]| -> u64 {
        let mut all = vec!["model", "std/robots/rx90.symo", "--model", "dyn"];
        all.extend_from_slice(args);
        let text = stdout(&robotc(&all));
        let line = text.lines().find(|l| l.starts_with("Number of operations")).expect("a count").to_string();
        line.split(|c: char| !c.is_ascii_digit()).filter_map(|x| x.parse::<u64>().ok()).sum()
    };
    assert!(ops(&["--base"]) < ops(&[]), "the base parameters cut the operations");
    // a closed loop: `dyn --base` of the equivalent tree comes with a note, `dyn-closed --base` not
    let tree = robotc(&["model", "std/robots/sr400.symo", "--model", "dyn", "--base"]);
    assert!(String::from_utf8_lossy(&tree.stderr).contains("has loops"), "{}", String::from_utf8_lossy(&tree.stderr));
    let closed = robotc(&["model", "std/robots/sr400.symo", "--model", "dyn-closed", "--base"]);
    assert_eq!(closed.status.code(), Some(0));
    assert!(closed.stderr.is_empty(), "{}", String::from_utf8_lossy(&closed.stderr));
    std::fs::remove_dir_all(&dir).ok();
}
