//! The example projects under `examples/`: their checked-in generated modules are what
//! `robotc model` gives today (so they cannot go stale), and the C version of the RX-90
//! controller example compiles with -Wall -Wextra -Werror and tracks its trajectory.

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

/// The generated modules of examples/rx90-controller, as `(model, checked-in file)`.
const RX90_MODULES: [(&str, &str); 4] = [
    ("ctc", "examples/rx90-controller/src/generated/ctc.rs"),
    ("ctc-operational", "examples/rx90-controller/src/generated/ctc_operational.rs"),
    ("ddm", "examples/rx90-controller/src/generated/ddm.rs"),
    ("fgm", "examples/rx90-controller/src/generated/fgm.rs"),
];

#[test]
fn the_rx90_controller_example_modules_are_up_to_date() {
    let mut stale = Vec::new();
    for (model, file) in RX90_MODULES {
        let fresh = generate("examples/rx90-controller/rx90.symo", model, "rust");
        let checked_in = std::fs::read_to_string(repo().join(file)).expect("checked in");
        if fresh != checked_in {
            stale.push(file);
        }
    }
    assert!(
        stale.is_empty(),
        "stale generated files {stale:?}: regenerate with `robotc model examples/rx90-controller/rx90.symo \
         --model <m> --format rust > <file>` (see examples/rx90-controller/README.md)"
    );
}

#[test]
fn the_rx90_controller_example_c_modules_are_up_to_date() {
    let dir = std::env::temp_dir().join(format!("robotc-example-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut stale = Vec::new();
    for model in ["ctc", "ddm"] {
        let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
            .args(["model", "examples/rx90-controller/rx90.symo", "--model", model, "--format", "c", "-o"])
            .arg(&dir)
            .current_dir(repo())
            .output()
            .expect("robotc runs");
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        for ext in ["h", "c"] {
            let name = format!("RX90_{model}.{ext}");
            let fresh = std::fs::read_to_string(dir.join(&name)).expect("generated");
            let checked_in = std::fs::read_to_string(repo().join("examples/rx90-controller/c/generated").join(&name))
                .expect("checked in");
            if fresh != checked_in {
                stale.push(name);
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(stale.is_empty(), "stale generated files {stale:?} in examples/rx90-controller/c/generated");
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
        .args(["main.c", "controller.c", "generated/RX90_ctc.c", "generated/RX90_ddm.c", "-lm"])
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
