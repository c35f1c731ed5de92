//! Hostile input: expressions nested or chained past the depth limit, floods of diagnostics,
//! files past the size limit. Each is refused with its diagnostic (E0004, E0006, E0005), and
//! nothing overflows the stack: in the CLI, and through the whole pipeline (parse, check, the
//! IR, a model) on a thread with the 2 MB stack of the language server's workers. The inputs
//! are generated here.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use robotc_db::{Workspace, queries};
use robotc_models::ModelOptions;
use robotc_models::geometric::fast_geometric_model;
use robotc_syntax::{MAX_DIAGNOSTICS, MAX_EXPR_DEPTH, MAX_FILE_BYTES};

/// The stack of a tokio worker thread (the language server's), and of Rust's spawned threads.
const WORKER_STACK: usize = 2 << 20;

/// A deep expression: the text of `depth` levels (see `MAX_EXPR_DEPTH`).
type Shape = fn(usize) -> String;

/// The shapes of deep expressions, by name.
const SHAPES: [(&str, Shape); 5] = [
    ("signs", |d| format!("{}y", "-".repeat(d))),
    ("sum", |d| vec!["y"; d + 1].join(" + ")),
    ("product", |d| vec!["y"; d + 1].join(" * ")),
    ("parentheses", |d| format!("{}y{}", "(".repeat(d), ")".repeat(d))),
    ("calls", |d| format!("{}y{}", "sin(".repeat(d), ")".repeat(d))),
];

/// A robot whose parameter `x` is `expr`, used in a joint's `alpha`.
fn robot(expr: &str) -> String {
    format!(
        "robot Deep {{\n    param y = 0.5\n    param x = {expr}\n    joint j1 revolute on base\n    \
         joint j2 revolute on j1 {{ alpha = x, d = 0.2 m * y }}\n}}\n"
    )
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-deep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn robotc(args: &[&str], file: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).arg(file).output().expect("robotc runs")
}

fn json_diagnostics(out: &Output) -> Vec<serde_json::Value> {
    serde_json::from_slice::<Vec<serde_json::Value>>(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)))
}

fn codes(out: &Output) -> Vec<String> {
    json_diagnostics(out).iter().map(|d| d["code"].as_str().unwrap_or_default().to_string()).collect()
}

/// At the limit every shape checks clean; one level past it, `check` reports E0004 alone
/// (the parameter is then read without its value), and ten thousand levels do not abort.
#[test]
fn the_cli_accepts_the_limit_and_refuses_past_it() {
    for (name, shape) in SHAPES {
        for (depth, expected) in
            [(MAX_EXPR_DEPTH, vec![]), (MAX_EXPR_DEPTH + 1, vec!["E0004"]), (10_000, vec!["E0004"])]
        {
            let path = temp_file(&format!("{name}-{depth}.symo"), &robot(&shape(depth)));
            let out = robotc(&["check", "--format", "json"], &path);
            assert_eq!(codes(&out), expected, "{name} at depth {depth}: {}", String::from_utf8_lossy(&out.stderr));
            assert_eq!(out.status.code(), Some(if expected.is_empty() { 0 } else { 1 }), "{name} at depth {depth}");
        }
    }
}

/// Powers (whose exponent must be an integer literal, so never deep when correct), vectors and
/// braces nested ten thousand deep are refused too (E0004), not a stack overflow.
#[test]
fn nested_powers_brackets_and_braces_are_refused() {
    let powers = robot(&format!("y^{}", vec!["1"; 10_000].join("^")));
    let vectors = format!(
        "robot R {{\n  gravity {}0{}\n  joint j1 revolute on base\n}}\n",
        "[".repeat(10_000),
        "]".repeat(10_000)
    );
    let braces = format!("{}{}\nrobot R {{ joint j1 revolute on base }}\n", "{".repeat(10_000), "}".repeat(10_000));
    for (name, text) in [("powers", powers), ("vectors", vectors), ("braces", braces)] {
        let out = robotc(&["check", "--format", "json"], &temp_file(&format!("{name}.symo"), &text));
        assert_eq!(out.status.code(), Some(1), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(codes(&out).contains(&"E0004".to_string()), "{name}: {:?}", codes(&out));
    }
}

/// A flood of unexpected characters: the first `MAX_DIAGNOSTICS` are reported, then one E0006
/// that counts the others.
#[test]
fn a_flood_of_errors_is_capped() {
    let lines = 5 * MAX_DIAGNOSTICS;
    let out = robotc(&["check", "--format", "json"], &temp_file("flood.symo", &"@\n".repeat(lines)));
    let diagnostics = json_diagnostics(&out);
    assert_eq!(diagnostics.len(), MAX_DIAGNOSTICS + 1);
    assert!(diagnostics[..MAX_DIAGNOSTICS].iter().all(|d| d["code"] == "E0001"));
    let last = &diagnostics[MAX_DIAGNOSTICS];
    assert_eq!(last["code"], "E0006");
    let more = lines - MAX_DIAGNOSTICS;
    assert!(last["message"].as_str().unwrap().contains(&format!("and {more} more")), "{last}");
}

/// A file past the size limit is refused whole (E0005 at its start), without being parsed.
#[test]
fn a_file_past_the_size_limit_is_refused() {
    let one = "robot R { joint j1 revolute on base }\n";
    let text = one.repeat(MAX_FILE_BYTES / one.len() + 1);
    let out = robotc(&["check", "--format", "json"], &temp_file("large.symo", &text));
    let diagnostics = json_diagnostics(&out);
    assert_eq!(codes(&out), ["E0005"]);
    assert_eq!(diagnostics[0]["span"]["start"], 0, "{}", diagnostics[0]);
    let fits = one.repeat(MAX_FILE_BYTES / one.len() / 64);
    assert!(
        codes(&robotc(&["check", "--format", "json"], &temp_file("fits.symo", &fits))).iter().all(|c| c != "E0005")
    );
}

/// The whole pipeline on a 2 MB stack, at the limit (clean, lowered, a geometric model built)
/// and past it (E0004 only).
#[test]
fn the_pipeline_runs_on_a_worker_stack() {
    std::thread::Builder::new()
        .stack_size(WORKER_STACK)
        .spawn(|| {
            for (name, shape) in SHAPES {
                for depth in [MAX_EXPR_DEPTH, MAX_EXPR_DEPTH + 1] {
                    let mut ws = Workspace::with_root(Path::new("/deep"));
                    let file = ws.set_text(Path::new("/deep/deep.symo"), robot(&shape(depth)));
                    let db = &ws.db;
                    let codes: Vec<_> = queries::file_diagnostics(db, file).iter().map(|d| d.code).collect();
                    let robots = queries::robots(db, file);
                    let ir = queries::robot_ir(db, robots[0]).as_ref().expect("the robot lowers");
                    if depth == MAX_EXPR_DEPTH {
                        assert_eq!(codes, Vec::<&str>::new(), "{name} at depth {depth}");
                        assert!(ir.params.iter().any(|p| p.name == "x" && p.value.is_some()), "{name}");
                    } else {
                        assert_eq!(codes, ["E0004"], "{name} at depth {depth}");
                    }
                    let listing = fast_geometric_model(ir, &[(0, 2)], &["*"], &ModelOptions::default());
                    assert!(!listing.outputs.is_empty(), "{name} at depth {depth}");
                }
            }
        })
        .unwrap()
        .join()
        .expect("no stack overflow on a 2 MB stack");
}
