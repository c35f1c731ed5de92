//! The example projects under `examples/`: their checked-in generated modules are what
//! `robotc build` gives today (`--check`, so they cannot go stale), and the C version of the
//! RX-90 controller example compiles with -Wall -Wextra -Werror and tracks its trajectory.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn generate(spec: &str, model: &str, format: &str) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["model", spec, "--model", model, "--format", format])
        .current_dir(repo())
        .output()
        .expect("robotc runs");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("utf-8")
}

/// The generated files of examples/rx90-controller (its `robotc.toml`: the controller modules,
/// `ddm`, `fgm`) are what `robotc build` writes today: `robotc build --check` passes.
#[test]
fn the_rx90_controller_example_modules_are_up_to_date() {
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["build", "--check", "--quiet", "--manifest", "examples/rx90-controller/robotc.toml"])
        .current_dir(repo())
        .output()
        .expect("robotc runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "stale generated files in examples/rx90-controller/generated: run `robotc build` there \
         (see examples/rx90-controller/README.md)\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `--check` compares the content hashes of the inputs; the bytes below the header are also
/// exactly what `robotc model` emits today (an emitter change without a version bump shows).
#[test]
fn the_rx90_controller_example_files_are_the_emitters_bytes() {
    let dir = std::env::temp_dir().join(format!("robotc-example-bytes-{}", std::process::id()));
    let mut stale = Vec::new();
    for (model, format, sub) in [
        ("ddm", "rust", "rust"),
        ("ddm", "c", "c"),
        ("fgm", "rust", "rust"),
        ("ctc", "rust-controller", "rust"),
        ("ctc", "c-controller", "c"),
        ("ctc-operational", "rust-controller", "rust"),
    ] {
        let out_dir = dir.join(format!("{model}-{format}"));
        let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
            .args(["model", "examples/rx90-controller/rx90.symo", "--model", model, "--format", format, "-o"])
            .arg(&out_dir)
            .current_dir(repo())
            .output()
            .expect("robotc runs");
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        for entry in std::fs::read_dir(&out_dir).unwrap() {
            let entry = entry.unwrap();
            let name = entry.file_name().to_string_lossy().into_owned();
            let fresh = std::fs::read_to_string(entry.path()).unwrap();
            let path = repo().join("examples/rx90-controller/generated").join(sub).join(&name);
            let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
            // the build's header: four comment lines
            let body: String = checked_in.split_inclusive('\n').skip(4).collect();
            if body != fresh {
                stale.push(format!("{sub}/{name}"));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(stale.is_empty(), "stale generated files {stale:?}: run `robotc build` in examples/rx90-controller");
}

/// The controller modules are `robotc model --format rust-controller|c-controller` below the
/// build's header, and the controller formats refuse a model that is not a control law.
#[test]
fn the_controller_formats_on_the_command_line() {
    let text = generate("examples/rx90-controller/rx90.symo", "ctc", "rust-controller");
    let checked_in =
        std::fs::read_to_string(repo().join("examples/rx90-controller/generated/rust/RX90_ctc_controller.rs"))
            .expect("checked in");
    assert!(checked_in.ends_with(&text), "the checked-in module is the emitter's text below a header");
    for line in [
        "pub struct Params {",
        "pub struct Gains {",
        "pub struct State {",
        "pub struct Reference {",
        "pub struct Controller {",
        "    pub fn torque(&self, state: &State, reference: &Reference) -> [f64; 6] {",
        "        D3: 0.45,",
    ] {
        assert!(text.lines().any(|l| l == line), "`{line}` missing");
    }
    let no_std = generate("examples/rx90-controller/rx90.symo", "gravity", "rust-controller-no-std");
    assert!(no_std.contains("libm::") && !no_std.contains("f64::sin"));
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["model", "examples/rx90-controller/rx90.symo", "--model", "fgm", "--format", "c-controller"])
        .current_dir(repo())
        .output()
        .expect("robotc runs");
    assert_ne!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("for the control laws"));
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["model", "examples/rx90-controller/rx90.symo", "--model", "ddm", "--format", "python-controller"])
        .current_dir(repo())
        .output()
        .expect("robotc runs");
    assert_ne!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--format python-controller is for the control laws"));
}

/// The C version of the example: -Wall -Wextra -Werror, and its run stays within the bound of
/// the gains (it exits 1 otherwise).
#[test]
#[cfg_attr(not(have_gcc), ignore = "gcc is not on PATH")]
fn the_rx90_controller_example_in_c_compiles_and_tracks() {
    let src = repo().join("examples/rx90-controller/c");
    let exe = std::env::temp_dir().join(format!("robotc-rx90-controller-{}", std::process::id()));
    let compile = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O1", "-o"])
        .arg(&exe)
        .args(["main.c", "robot.c", "../generated/c/RX90_ctc_controller.c", "../generated/c/RX90_ddm.c", "-lm"])
        .current_dir(&src)
        .output()
        .expect("gcc runs");
    assert!(compile.status.success(), "{}", String::from_utf8_lossy(&compile.stderr));
    let run = Command::new(&exe).output().expect("the example runs");
    let _ = std::fs::remove_file(&exe);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}");
    assert!(stdout.contains("tracking error after 1.5 s"), "{stdout}");
}

/// The controller models through the CLI: the closed-loop robot's law is on its active joints,
/// the operational-space law refuses what it cannot do, with the robot's name (an iJr,j without
/// a symbolic inverse is not refused: see the UR5-type test below).
#[test]
fn controller_models_on_the_command_line() {
    let json = generate("std/robots/sr400.symo", "ctc", "json");
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    let outputs: Vec<&str> = v["outputs"].as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect();
    assert_eq!(outputs, ["GAM1", "GAM2", "GAM4", "GAM5", "GAM6", "GAM7"]);
    let inputs = v["inputs"].to_string();
    for name in ["QD1", "QPD1", "QDPD1", "KP1", "KD1"] {
        assert!(inputs.contains(&format!("\"{name}\"")), "{name} in {inputs}");
    }
    for (spec, args, message) in [
        ("std/robots/sr400.symo", Vec::<&str>::new(), "SR400: closed loops"),
        ("std/robots/kuka_iiwa7.symo", vec![], "needs six joints"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
            .args(["model", spec, "--model", "ctc-operational"])
            .args(&args)
            .current_dir(repo())
            .output()
            .expect("robotc runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_ne!(out.status.code(), Some(0), "{spec}");
        assert!(stderr.contains(message), "{spec}: {stderr}");
    }
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-examples-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const RX90: &str = "examples/rx90-controller/rx90.symo";

/// A test point of the RX-90's `ctc`: every input of the law (by name, in input order) with
/// a value, and the torques `robotc eval` gives there (in the order of the outputs).
fn rx90_ctc_point(dir: &Path) -> (Vec<(String, f64)>, Vec<f64>) {
    let json: serde_json::Value = serde_json::from_str(&generate(RX90, "ctc", "json")).expect("json");
    let values: Vec<(String, f64)> = json["inputs"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .map(|(k, i)| (i["name"].as_str().unwrap().to_string(), ((k * 37 % 101) as f64 / 101.0 - 0.4) * 1.5))
        .collect();
    let object: serde_json::Map<String, serde_json::Value> =
        values.iter().map(|(n, v)| (n.clone(), serde_json::json!(v))).collect();
    let path = dir.join("values.json");
    std::fs::write(&path, serde_json::Value::Object(object).to_string()).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["eval", RX90, "--model", "ctc", "--values"])
        .arg(&path)
        .current_dir(repo())
        .output()
        .expect("robotc runs");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let result: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let torques = json["outputs"].as_array().unwrap().iter().map(|o| result[o.as_str().unwrap()].as_f64().unwrap());
    (values, torques.collect())
}

/// Agreement to 1e-12, relative above 1 in magnitude.
fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}: {got:?} vs {want:?}");
    for (a, b) in got.iter().zip(want) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{what}: {got:?} vs {want:?}");
    }
}

/// `--format python-controller` of the RX-90's `ctc`: the module runs with python3 and its
/// `Controller.torque` is `robotc eval` of the law to 1e-12.
#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn the_rx90_python_controller_computes_the_law() {
    let dir = temp("python-controller");
    let (_, want) = rx90_ctc_point(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["model", RX90, "--model", "ctc", "--format", "python-controller", "-o"])
        .arg(&dir)
        .current_dir(repo())
        .output()
        .expect("robotc runs");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.join("RX90_ctc_controller.py").is_file());
    let driver = "import json\nimport RX90_ctc_controller as law\n\
        v = json.load(open('values.json'))\n\
        assert law.Params().D3 == 0.45 and law.Params().G3 == 0.0, 'the spec values are the defaults'\n\
        params = law.Params()\n\
        for name in law.Params.NAMES:\n    assert params.set(name, v[name])\n\
        assert not params.set('KP1', 1.0) and params.get('KP1') is None\n\
        joints = range(1, law.N + 1)\n\
        gains = law.Gains(kp=[v['KP%d' % j] for j in joints], kd=[v['KD%d' % j] for j in joints])\n\
        state = law.State(q=[v['t%d' % j] for j in joints], qp=[v['QP%d' % j] for j in joints])\n\
        reference = law.Reference(q=[v['QD%d' % j] for j in joints], qp=[v['QPD%d' % j] for j in joints], \
        qdp=[v['QDPD%d' % j] for j in joints])\n\
        tau = law.Controller(params, gains).torque(state, reference)\n\
        assert law.TORQUES == tuple('GAM%d' % j for j in joints)\n\
        print(json.dumps(tau))\n";
    std::fs::write(dir.join("driver.py"), driver).unwrap();
    let run = Command::new("python3").arg("driver.py").current_dir(&dir).output().expect("python3 runs");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let got: Vec<f64> = serde_json::from_slice(&run.stdout).expect("a list of numbers");
    assert_close("python-controller vs eval", &got, &want);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The `libm` version this workspace locks (the test crate must resolve offline to it).
fn locked_libm_version() -> String {
    let lock = std::fs::read_to_string(repo().join("Cargo.lock")).expect("Cargo.lock");
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == "name = \"libm\"" {
            let v = lines.next().and_then(|v| v.trim().strip_prefix("version = \"")).and_then(|v| v.strip_suffix('"'));
            return v.expect("a version line after the name").to_owned();
        }
    }
    panic!("libm is not in Cargo.lock (it is a dev-dependency of robotc_codegen)")
}

/// `--format rust-controller-no-std` of the RX-90's `ctc` compiles in a `#![no_std]`,
/// `#![deny(warnings)]` library (offline, against the locked `libm`) that calls
/// `Controller::torque`, and a binary over it agrees with the std variant and `robotc eval`.
#[test]
fn the_rx90_no_std_controller_compiles_and_agrees() {
    let dir = temp("no-std-controller");
    let (values, want) = rx90_ctc_point(&dir);
    let src = dir.join("src");
    std::fs::create_dir_all(&src).unwrap();
    let no_std = generate(RX90, "ctc", "rust-controller-no-std");
    assert!(!no_std.contains("std::") && !no_std.contains("f64::sin") && no_std.contains("libm::"));
    std::fs::write(src.join("ctc_no_std.rs"), &no_std).unwrap();
    std::fs::write(src.join("ctc_std.rs"), generate(RX90, "ctc", "rust-controller")).unwrap();
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"robotc_no_std_controller_check\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\
             publish = false\n\n[dependencies]\nlibm = \"={}\"\n\n[workspace]\n",
            locked_libm_version()
        ),
    )
    .unwrap();
    let lib = "#![no_std]\n#![deny(warnings)]\n\n#[path = \"ctc_no_std.rs\"]\npub mod ctc;\n\n\
        /// The law's torques: `Controller::torque` in a no_std crate.\n\
        pub fn torque(params: &ctc::Params, gains: &ctc::Gains, state: &ctc::State, reference: &ctc::Reference) \
        -> [f64; ctc::N] {\n    ctc::Controller::new(*params, *gains).torque(state, reference)\n}\n";
    std::fs::write(src.join("lib.rs"), lib).unwrap();
    let value = |name: &str| values.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("{name}")).1;
    let array = |prefix: &str| {
        let v: Vec<String> = (1..=6).map(|j| format!("{:e}", value(&format!("{prefix}{j}")))).collect();
        format!("[{}]", v.join(", "))
    };
    let sets: String = values.iter().map(|(n, v)| format!("        let _ = p.set({n:?}, {v:e});\n")).collect();
    let main = format!(
        "#![deny(warnings)]\n\n#[path = \"ctc_std.rs\"]\nmod ctc_std;\nuse robotc_no_std_controller_check::{{ctc, torque}};\n\n\
         fn main() {{\n    let no_std = {{\n        let mut p = ctc::Params::default();\n{sets}\
         let g = ctc::Gains {{ kp: {kp}, kd: {kd} }};\n        \
         let s = ctc::State {{ q: {q}, qp: {qp} }};\n        \
         let r = ctc::Reference {{ q: {qd}, qp: {qpd}, qdp: {qdpd} }};\n        torque(&p, &g, &s, &r)\n    }};\n    \
         let with_std = {{\n        let mut p = ctc_std::Params::default();\n{sets}\
         let g = ctc_std::Gains {{ kp: {kp}, kd: {kd} }};\n        \
         let s = ctc_std::State {{ q: {q}, qp: {qp} }};\n        \
         let r = ctc_std::Reference {{ q: {qd}, qp: {qpd}, qdp: {qdpd} }};\n        \
         ctc_std::Controller::new(p, g).torque(&s, &r)\n    }};\n    \
         for v in no_std.iter().chain(&with_std) {{\n        println!(\"{{v:e}}\");\n    }}\n}}\n",
        kp = array("KP"),
        kd = array("KD"),
        q = array("t"),
        qp = array("QP"),
        qd = array("QD"),
        qpd = array("QPD"),
        qdpd = array("QDPD"),
    );
    std::fs::write(src.join("main.rs"), main).unwrap();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .args(["build", "--offline", "--quiet", "--manifest-path"])
        .arg(dir.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .env("RUSTFLAGS", "-D warnings")
        .current_dir(&dir)
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo build of the no_std crate in {} failed:\n{}\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(dir.join("target/debug/robotc_no_std_controller_check")).output().expect("it runs");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let got: Vec<f64> = String::from_utf8_lossy(&run.stdout).lines().map(|l| l.parse().expect("a number")).collect();
    assert_eq!(got.len(), 12, "{got:?}");
    assert_close("rust-controller-no-std vs eval", &got[..6], &want);
    assert_close("rust-controller-no-std vs rust-controller", &got[..6], &got[6..]);
    let _ = std::fs::remove_dir_all(&dir);
}

const UR5: &str = "compiler/models/tests/fixtures/control/ur5.symo";

/// `ctc-operational` on a UR5-type arm (no spherical wrist, so no symbolic inverse of iJ6,j):
/// the listing solves numerically in its middle; every format is written into `dir`. The
/// point's values as a C/Rust/Python argument list, and `robotc eval` there.
fn ur5_operational(dir: &Path) -> (String, Vec<f64>) {
    let json: serde_json::Value = serde_json::from_str(&generate(UR5, "ctc-operational", "json")).expect("json");
    assert!(json["solve"]["then"].is_object(), "a solve in the middle: {}", json["solve"]);
    let names: Vec<String> =
        json["inputs"].as_array().unwrap().iter().map(|i| i["name"].as_str().unwrap().into()).collect();
    let values: Vec<f64> = (0..names.len()).map(|k| ((k * 37 % 101) as f64 / 101.0 - 0.4) * 1.5).collect();
    let object: serde_json::Map<String, serde_json::Value> =
        names.iter().zip(&values).map(|(n, v)| (n.clone(), serde_json::json!(v))).collect();
    std::fs::write(dir.join("values.json"), serde_json::Value::Object(object).to_string()).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["eval", UR5, "--model", "ctc-operational", "--values"])
        .arg(dir.join("values.json"))
        .current_dir(repo())
        .output()
        .expect("robotc runs");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let result: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let outputs: Vec<&str> = json["outputs"].as_array().unwrap().iter().map(|o| o.as_str().unwrap()).collect();
    assert_eq!(outputs, ["GAM1", "GAM2", "GAM3", "GAM4", "GAM5", "GAM6"]);
    let want: Vec<f64> = outputs.iter().map(|o| result[*o].as_f64().unwrap()).collect();
    for format in ["c", "rust", "python", "rust-controller", "c-controller", "python-controller"] {
        let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
            .args(["model", UR5, "--model", "ctc-operational", "--format", format, "-o"])
            .arg(dir)
            .current_dir(repo())
            .output()
            .expect("robotc runs");
        assert_eq!(out.status.code(), Some(0), "{format}: {}", String::from_utf8_lossy(&out.stderr));
    }
    (values.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(", "), want)
}

fn numbers(bytes: &[u8]) -> Vec<f64> {
    String::from_utf8_lossy(bytes).split_whitespace().map(|x| x.parse().expect("a number")).collect()
}

/// The UR5-type `ctc-operational`: the flat C (-Wall -Wextra -Werror) and Rust (-D warnings)
/// compile and run, equal to `robotc eval` to 1e-12; the controller modules compile.
#[test]
#[cfg_attr(not(all(have_gcc, have_rustc)), ignore = "needs gcc and rustc on PATH")]
fn the_operational_law_without_a_symbolic_inverse_compiles_and_agrees() {
    let dir = temp("ur5-operational");
    let (list, want) = ur5_operational(&dir);
    let driver = format!(
        "#include <stdio.h>\n#include \"UR5_ctc_operational.h\"\nint main(void)\n{{\n    const double in[] = {{{list}}};\n    \
         double out[6];\n    int k;\n    if (UR5_ctc_operational_array(in, out)) return 2;\n    \
         for (k = 0; k < 6; k++) printf(\"%.17g\\n\", out[k]);\n    return 0;\n}}\n"
    );
    std::fs::write(dir.join("driver.c"), driver).unwrap();
    let flags = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"];
    let gcc = |args: &[&str]| {
        let out = Command::new("gcc").args(flags).args(args).current_dir(&dir).output().expect("gcc runs");
        assert!(out.status.success(), "gcc {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    };
    gcc(&["-o", "driver", "driver.c", "UR5_ctc_operational.c", "-lm"]);
    gcc(&["-c", "UR5_ctc_operational_controller.c"]);
    let run = Command::new(dir.join("driver")).output().expect("the driver runs");
    assert!(run.status.success(), "C status {:?}", run.status);
    assert_close("C vs eval", &numbers(&run.stdout), &want);
    let main = format!(
        "#[path = \"UR5_ctc_operational.rs\"]\nmod law;\n#[path = \"UR5_ctc_operational_controller.rs\"]\nmod controller;\n\
         fn main() {{\n    let _ = controller::Controller::torque;\n    \
         for x in law::ctc_operational_array(&[{list}]).expect(\"not singular\") {{\n        println!(\"{{x:?}}\");\n    }}\n}}\n"
    );
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let out = Command::new("rustc")
        .args(["--edition", "2021", "-D", "warnings", "-o", "main", "main.rs"])
        .current_dir(&dir)
        .output()
        .expect("rustc runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let run = Command::new(dir.join("main")).output().expect("the program runs");
    assert_close("Rust vs eval", &numbers(&run.stdout), &want);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The UR5-type `ctc-operational` Python module runs (and the controller module imports),
/// equal to `robotc eval` to 1e-12.
#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn the_operational_law_without_a_symbolic_inverse_runs_in_python() {
    let dir = temp("ur5-operational-python");
    let (list, want) = ur5_operational(&dir);
    let script = format!(
        "import UR5_ctc_operational as m\nimport UR5_ctc_operational_controller\nfor x in m.ctc_operational({list}):\n    print(repr(x))\n"
    );
    std::fs::write(dir.join("run.py"), script).unwrap();
    let run = Command::new("python3").arg("run.py").current_dir(&dir).output().expect("python3 runs");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert_close("Python vs eval", &numbers(&run.stdout), &want);
    let _ = std::fs::remove_dir_all(&dir);
}
