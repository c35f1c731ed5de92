//! What `robotc model` generates for a user's program, end to end: the Jacobian takes the joint
//! velocities only when its `VQPk` outputs are asked for, and the generated code called with its
//! defaults (the spec's `param D3 = 0.45 m`, …) gives the numbers of `robotc eval` with the
//! spec's values, from C, from C++ (the header's `extern "C"`) and from Python.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const ROBOT: &str = "examples/rx90.symo";

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

fn ok(out: Output) -> String {
    assert!(out.status.success(), "robotc failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("robotc-generated-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `robotc model --format c` into `dir`: the header's text.
fn emit_c(dir: &Path, extra: &[&str]) -> String {
    let d = dir.to_str().unwrap();
    let mut args = vec!["model", ROBOT, "--model", "jac", "--format", "c", "-o", d];
    args.extend_from_slice(extra);
    ok(robotc(&args));
    std::fs::read_to_string(dir.join("RX90Tool_jac.h")).expect("the header is written")
}

/// The fields of `struct RX90Tool_jac_in`.
fn input_fields(header: &str) -> Vec<String> {
    let body = header.split("struct RX90Tool_jac_in {").nth(1).expect("the input struct").split("};").next().unwrap();
    body.lines().filter_map(|l| l.trim().strip_prefix("double ")?.split(';').next().map(str::to_string)).collect()
}

fn run(dir: &Path, program: &str, args: &[&str]) -> String {
    let out = Command::new(program).args(args).current_dir(dir).output().unwrap_or_else(|e| panic!("{program}: {e}"));
    assert!(
        out.status.success(),
        "{program} {args:?}:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn jac_takes_the_joint_velocities_only_for_vqp() {
    let dir = temp_dir("jac-inputs");
    let plain = input_fields(&emit_c(&dir, &[]));
    assert_eq!(plain, ["t1", "t2", "t3", "t4", "t5", "t6", "D3", "RL4"]);
    for outputs in ["VQP*", "*"] {
        let fields = input_fields(&emit_c(&dir, &["--outputs", outputs]));
        assert!((1..=6).all(|k| fields.contains(&format!("QP{k}"))), "--outputs {outputs}: {fields:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The joint positions of the check, and what `robotc eval` gives there with the spec's values.
fn eval_at(dir: &Path) -> (Vec<f64>, BTreeMap<String, f64>) {
    let q = [0.3, -0.8, 1.1, 0.4, -1.3, 0.9];
    let values: BTreeMap<String, f64> = q.iter().enumerate().map(|(k, v)| (format!("t{}", k + 1), *v)).collect();
    let path = dir.join("values.json");
    std::fs::write(&path, serde_json::to_string(&values).unwrap()).unwrap();
    let text = ok(robotc(&["eval", ROBOT, "--model", "jac", "--values", path.to_str().unwrap()]));
    (q.to_vec(), serde_json::from_str(&text).expect("eval prints a JSON object"))
}

fn check(lang: &str, text: &str, names: &[String], expected: &BTreeMap<String, f64>) {
    let got: Vec<f64> = text.split_whitespace().map(|t| t.parse().unwrap()).collect();
    assert_eq!(got.len(), names.len(), "{lang}: {text}");
    for (n, g) in names.iter().zip(got) {
        let e = expected[n];
        assert!((g - e).abs() <= 1e-12 * e.abs().max(1.0), "{lang}: {n} = {g}, eval {e}");
    }
}

/// A C program over the emitted `jac` that fills the inputs with the header's defaults and
/// the joint positions of [`eval_at`], and prints the outputs; written to `dir/main.c`. The
/// joint positions, the output names, and `robotc eval` there.
fn c_program(dir: &Path) -> (Vec<f64>, Vec<String>, BTreeMap<String, f64>) {
    let header = emit_c(dir, &[]);
    assert!(header.contains("[6] D3: constant, default 0.45"), "{header}");
    let (q, expected) = eval_at(dir);
    let names: Vec<String> = expected.keys().cloned().collect();
    let mut body = String::from(
        "    struct RX90Tool_jac_in in;\n    struct RX90Tool_jac_out out;\n    RX90Tool_jac_defaults(&in);\n",
    );
    for (k, v) in q.iter().enumerate() {
        body.push_str(&format!("    in.t{} = {v:e};\n", k + 1));
    }
    body.push_str("    RX90Tool_jac(&in, &out);\n");
    for n in &names {
        body.push_str(&format!("    printf(\"%.17g\\n\", out.{n});\n"));
    }
    let program =
        format!("#include <stdio.h>\n#include \"RX90Tool_jac.h\"\n\nint main(void)\n{{\n{body}    return 0;\n}}\n");
    std::fs::write(dir.join("main.c"), &program).unwrap();
    (q, names, expected)
}

const C_FLAGS: [&str; 5] = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"];

/// The C and the Python of `jac` fill the constants the caller leaves out with the spec's values:
/// both print `robotc eval`'s numbers.
#[test]
#[cfg_attr(not(all(have_gcc, have_python3)), ignore = "needs gcc and python3 on PATH")]
fn the_defaults_give_the_numbers_of_eval() {
    let dir = temp_dir("defaults");
    let (q, names, expected) = c_program(&dir);
    run(&dir, "gcc", &[&C_FLAGS[..], &["-o", "main", "main.c", "RX90Tool_jac.c", "-lm"]].concat());
    check("C", &run(&dir, "./main", &[]), &names, &expected);
    // Python: D3 and RL4 are default arguments
    let d = dir.to_str().unwrap();
    ok(robotc(&["model", ROBOT, "--model", "jac", "--format", "python", "-o", d]));
    let args: Vec<String> = q.iter().map(|v| format!("{v:e}")).collect();
    let script = format!(
        "import RX90Tool_jac as m\nout = dict(zip(m.OUTPUTS, m.jac({})))\nfor n in {:?}:\n    print(repr(out[n]))\n",
        args.join(", "),
        names
    );
    std::fs::write(dir.join("check.py"), script).unwrap();
    check("Python", &run(&dir, "python3", &["check.py"]), &names, &expected);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The C program of the defaults as C++, linked to the object gcc compiled: the same numbers.
#[test]
#[cfg_attr(not(all(have_gcc, have_gxx)), ignore = "needs gcc and g++ on PATH")]
fn the_defaults_give_the_numbers_of_eval_in_cpp() {
    let dir = temp_dir("defaults-cpp");
    let (_, names, expected) = c_program(&dir);
    run(&dir, "gcc", &[&C_FLAGS[..], &["-c", "-o", "jac.o", "RX90Tool_jac.c"]].concat());
    let cpp = ["-std=c++17", "-Wall", "-Wextra", "-Werror", "-x", "c++", "-o", "main_cpp", "main.c"];
    run(&dir, "g++", &[&cpp[..], &["-x", "none", "jac.o", "-lm"]].concat());
    check("C++", &run(&dir, "./main_cpp", &[]), &names, &expected);
    let _ = std::fs::remove_dir_all(&dir);
}
