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

    let bad = robotc(&["check", "--color", "false", "tests/fixtures/bad/060_antecedent_declared_later.symo"]);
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
