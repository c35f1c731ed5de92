//! The command line as a person meets it: the summary of `robotc check`, the checks of
//! `--values`, frames by name, `--color` and `NO_COLOR`, errors as JSON, and `--help`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// An option or environment variable and its value.
type Flag = (&'static str, &'static str);

fn robotc_env(args: &[&str], env: &[Flag]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_robotc"));
    command.args(args).current_dir(repo()).env_remove("NO_COLOR");
    for (key, value) in env {
        command.env(key, value);
    }
    command.output().expect("robotc runs")
}

fn robotc(args: &[&str]) -> Output {
    robotc_env(args, &[])
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A scratch directory of this test process.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-interface-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `robotc table --format json FILE`: the source of the frame numbers and joint counts the
/// tests compare with.
fn table(file: &str) -> Value {
    let out = robotc(&["table", "--format", "json", file]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    serde_json::from_str(&stdout(&out)).expect("json")
}

/// The joints of a table: the frames with a joint variable.
fn joints(table: &Value) -> Vec<String> {
    table["frames"].as_array().unwrap().iter().filter_map(|f| Some(f["q"].as_str()?.to_string())).collect()
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

#[test]
fn check_prints_one_summary_line_per_clean_file() {
    let files = ["examples/rx90.symo", "std/robots/sr400.symo", "examples/free_flyer.symo"];
    let out = robotc(&["check", files[0], files[1], files[2]]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let expected: Vec<String> = files
        .iter()
        .map(|f| {
            let t = table(f);
            format!("ok: {f}: robot {}, {}", t["robot"].as_str().unwrap(), plural(joints(&t).len(), "joint"))
        })
        .collect();
    assert_eq!(stdout(&out).lines().collect::<Vec<_>>(), expected);

    // a module of joint types: counted, and no W0001
    let text = std::fs::read_to_string(repo().join("std/joints.symo")).unwrap();
    let types = text.lines().filter(|l| l.starts_with("joint_type ")).count();
    let out = robotc(&["check", "std/joints.symo"]);
    assert_eq!(stdout(&out).trim_end(), format!("ok: std/joints.symo: {}", plural(types, "joint type")));
    assert!(out.stderr.is_empty(), "{}", stderr(&out));

    // several robots; a file with errors gets no line, the clean one still does
    let dir = scratch("summary");
    let two = dir.join("two.symo");
    std::fs::write(
        &two,
        "robot A { joint a1 revolute on base\n joint a2 revolute on a1 }\nrobot B { joint b1 prismatic on base }\n",
    )
    .unwrap();
    let bad = "tests/fixtures/bad/060_antecedent_declared_later.symo";
    let out = robotc(&["check", bad, two.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(stdout(&out).trim_end(), format!("ok: {}: robots A (2 joints), B (1 joint)", two.display()));

    // JSON: standard output is the list of diagnostics and nothing else
    let out = robotc(&["check", "--format", "json", files[0]]);
    assert_eq!(serde_json::from_str::<Value>(&stdout(&out)).expect("only JSON"), serde_json::json!([]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_file_that_declares_no_robot_gets_w0001() {
    let dir = scratch("empty");
    for (name, text) in [("empty.symo", ""), ("comments.symo", "// a robot, later\n/* maybe */\n")] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out = robotc(&["check", "--color", "never", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "a warning is not an error");
        let err = stderr(&out);
        assert!(err.contains("[W0001] Warning: the file declares no robot"), "{err}");
        assert!(err.contains("robot NAME {"), "the hint shows the form: {err}");
        assert_eq!(stdout(&out).trim_end(), format!("ok: {}: no robot", path.display()));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn eval_names_every_missing_symbol_and_warns_of_unknown_keys() {
    let dir = scratch("values");
    let rx90 = "std/robots/rx90.symo";
    let q = joints(&table(rx90));
    let write = |name: &str, values: &[(&str, f64)]| {
        let path = dir.join(name);
        let object: serde_json::Map<String, Value> = values.iter().map(|(k, v)| (k.to_string(), (*v).into())).collect();
        std::fs::write(&path, Value::Object(object).to_string()).unwrap();
        path.to_str().unwrap().to_string()
    };

    // t1 given, `Q1` a typo: one error names t2 … t6, in table order; one warning for Q1
    let partial = write("partial.json", &[(&q[0], 0.1), ("Q1", 0.2)]);
    let out = robotc(&["eval", rx90, "--model", "fgm", "--values", &partial]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "{err}");
    assert!(errors[0].contains(&format!("no value for {} symbol(s): {}", q.len() - 1, q[1..].join(", "))), "{err}");
    assert!(err.contains(&format!("warning: `Q1` in {partial} is not a symbol of RX90")), "{err}");
    assert!(err.contains("help: did you mean `QP1`"), "{err}");

    // every joint given: the result, and still the warning; a robot symbol the model does not
    // use (QP1 in the geometric model) is no typo
    let mut all: Vec<(&str, f64)> = q.iter().map(|n| (n.as_str(), 0.2)).collect();
    all.extend([("QP1", 1.0), ("d3", 0.5)]);
    let full = write("full.json", &all);
    let out = robotc(&["eval", rx90, "--model", "fgm", "--values", &full]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(serde_json::from_str::<Value>(&stdout(&out)).is_ok());
    let err = stderr(&out);
    assert_eq!(err.lines().filter(|l| l.starts_with("warning:")).count(), 1, "{err}");
    assert!(err.contains("`d3`") && err.contains("did you mean `D3`?"), "{err}");

    // the commands that read --values themselves warn the same way
    let gravity = write("gravity.json", &[("G3", -9.81), ("G33", 1.0)]);
    for args in [
        vec!["base", rx90, "--numeric", "--values", &gravity],
        vec!["loads", rx90, "--waypoints", "/nonexistent.csv", "--values", &gravity],
    ] {
        let out = robotc(&args);
        let err = stderr(&out);
        assert!(err.contains("warning: `G33`") && err.contains("did you mean `G3`?"), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Replaces every frame name of `value` (`0:tool,j2:j4`) by its number in `table`.
fn numbered(table: &Value, value: &str) -> String {
    let number = |name: &str| match name {
        "world" => "-1".to_string(),
        "base" => "0".to_string(),
        _ => {
            let frames = table["frames"].as_array().unwrap();
            let frame = frames.iter().find(|f| f["name"] == name).unwrap_or_else(|| panic!("no frame {name}"));
            frame["j"].to_string()
        }
    };
    value.split(',').map(|pair| pair.split(':').map(number).collect::<Vec<_>>().join(":")).collect::<Vec<_>>().join(",")
}

#[test]
fn frames_by_name_give_the_output_of_their_numbers() {
    // (file, model, frame options by name)
    let cases: &[(&str, &str, &[Flag])] = &[
        ("examples/rx90.symo", "trm", &[("--frames", "base:tool,world:j4.2,j2:j4")]),
        ("examples/rx90.symo", "jac", &[("--link", "tool"), ("--projection", "base"), ("--via", "j3")]),
        ("examples/rx90.symo", "det", &[("--link", "j4"), ("--projection", "j2")]),
        ("std/robots/rx90.symo", "ctc-operational", &[("--link", "j6"), ("--projection", "j3"), ("--via", "j4")]),
    ];
    for (file, model, options) in cases {
        let t = table(file);
        let run = |by_number: bool| {
            let mut args: Vec<String> = ["model", file, "--model", model].map(String::from).to_vec();
            for (option, value) in *options {
                args.push(option.to_string());
                args.push(if by_number { numbered(&t, value) } else { value.to_string() });
            }
            let out = robotc(&args.iter().map(String::as_str).collect::<Vec<_>>());
            assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
            out.stdout
        };
        assert!(run(true) == run(false), "{file} {model} {options:?}: names and numbers differ");
    }

    // an unknown name lists the robot's frames
    let out = robotc(&["model", "examples/rx90.symo", "--model", "jac", "--link", "tol"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("no frame `tol` in RX90Tool: its frames are world (-1), base (0), j1 (1)"), "{err}");
    assert!(err.contains("tool (7)"), "{err}");
}

const ESC: &str = "\x1b[";

#[test]
fn color_follows_the_flag_and_no_color() {
    let bad = "tests/fixtures/bad/060_antecedent_declared_later.symo";
    // (arguments, environment, coloured)
    let cases: &[(&[&str], &[Flag], bool)] = &[
        (&["check", bad], &[], false), // auto, and standard error is not a terminal
        (&["check", "--color", "always", bad], &[], true),
        (&["check", "--color", "always", bad], &[("NO_COLOR", "1")], true),
        (&["check", "--color", "never", bad], &[], false),
        (&["--color", "always", "check", bad], &[], true),
        (&["table", "--color", "always", bad], &[], true),
        (&["table", "--color", "never", bad], &[], false),
        (
            &["eval", "--color", "always", "std/robots/rx90.symo", "--model", "fgm", "--values", "/nonexistent.json"],
            &[],
            true,
        ),
        (&["export", "par", "--color", "always", "/nonexistent.symo"], &[], true),
    ];
    for (args, env, coloured) in cases {
        let out = robotc_env(args, env);
        assert_ne!(out.status.code(), Some(0), "{args:?}");
        assert_eq!(stderr(&out).contains(ESC), *coloured, "{args:?} {env:?}: {}", stderr(&out));
    }
    // the plain messages colour their prefix
    let out = robotc(&["fmt", "--color", "always", "/nonexistent.symo"]);
    assert!(stderr(&out).starts_with("\x1b[1;31merror\x1b[0m: "), "{}", stderr(&out));
}

/// Every line of standard error, as JSON objects with a severity and a message.
fn json_lines(o: &Output) -> Vec<Value> {
    let err = stderr(o);
    assert!(!err.trim().is_empty(), "nothing on standard error");
    err.lines()
        .map(|l| {
            let v: Value = serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}\n{err}"));
            assert!(v["severity"].is_string() && v["message"].is_string(), "{l}");
            v
        })
        .collect()
}

#[test]
fn with_format_json_errors_are_json_lines_on_standard_error() {
    let dir = scratch("json");
    let values = dir.join("values.json");
    std::fs::write(&values, r#"{"G3": -9.81, "G33": 1}"#).unwrap();
    let values = values.to_str().unwrap();
    let bad = "tests/fixtures/bad/060_antecedent_declared_later.symo";
    let rx90 = "std/robots/rx90.symo";
    // (arguments, the severities of the lines in order)
    let cases: &[(&[&str], &[&str])] = &[
        (&["check", "--format", "json", "/nonexistent.symo"], &["error"]),
        (&["table", "--format", "json", "/nonexistent.symo"], &["error"]),
        (&["table", "--format", "json", bad], &["error", "error"]),
        (&["base", "--format", "json", rx90, "--numeric", "--values", values], &["warning"]),
        (&["model", rx90, "--model", "jac", "--format", "json", "--link", "nope"], &["error"]),
        (&["model", rx90, "--model", "inv", "--format", "json"], &["note"]),
        (&["identify", rx90, "--format", "json", "--data", "/nonexistent.csv"], &["error"]),
    ];
    for (args, severities) in cases {
        let out = robotc(args);
        let lines = json_lines(&out);
        let got: Vec<&str> = lines.iter().map(|l| l["severity"].as_str().unwrap()).collect();
        assert_eq!(&got, severities, "{args:?}: {}", stderr(&out));
    }
    // the diagnostics of a file that does not check are those of `check --format json`
    let out = robotc(&["table", "--format", "json", bad]);
    let lines = json_lines(&out);
    assert_eq!(lines[0]["code"], "E0301");
    assert!(lines[1]["message"].as_str().unwrap().contains("has errors"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn model_help_lists_every_model_in_one_line() {
    let out = robotc(&["model", "--help"]);
    let help = stdout(&out);
    let lines: Vec<&str> = help.lines().filter(|l| l.contains("trm, fgm, mpi, mpi-backward")).collect();
    assert_eq!(lines.len(), 1, "{help}");
    let listed: Vec<&str> = lines[0].split_once(": ").expect("a list").1.split(", ").map(str::trim).collect();
    assert_eq!(listed, robotc_project::MODELS, "the manifest's model names");
    assert!(!help.contains("- fgm"), "clap's list of the models is hidden: {help}");
}
