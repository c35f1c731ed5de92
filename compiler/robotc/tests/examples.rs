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
            // the build's header: three comment lines
            let body: String = checked_in.split_inclusive('\n').skip(3).collect();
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
}

/// The C version of the example: -Wall -Wextra -Werror, and its run stays within the bound of
/// the gains (it exits 1 otherwise).
#[test]
fn the_rx90_controller_example_in_c_compiles_and_tracks() {
    if Command::new("gcc").arg("--version").output().is_err() {
        eprintln!("gcc not found: skipped");
        return;
    }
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
/// the operational-space law refuses what it cannot do, with the robot's name.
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
        ("std/robots/sr400.symo", vec![], "SR400: closed loops"),
        ("std/robots/rx90.symo", vec!["--projection", "0"], "0J6,0 has no symbolic inverse"),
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
