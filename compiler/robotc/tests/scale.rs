//! Pathological but legal input at scale: parameter chains, doubling chains, cycles of
//! definitions, thousands of unknown antecedents, thousands of robots of one name. Each input
//! is generated here; each test asserts a deterministic quantity that the naive algorithm gets
//! wrong or cannot reach (a diagnostic counted once, a value computed through 10,000
//! definitions, a graph whose size does not depend on the chain), never a time: the times are
//! in `benches/process.rs`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use robotc_db::{Workspace, queries};
use robotc_models::{ModelOptions, SymbolMap, geometric};
use robotc_syntax::{Diagnostic, MAX_DIAGNOSTICS};

#[path = "common/scale_inputs.rs"]
mod scale_inputs;
use scale_inputs::{chain, cycle, doubling, orphans, robots_named_a};

/// A file holding `text`, in a fresh directory of its own.
fn write(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-scale-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let path = dir.join(format!("{name}.symo"));
    std::fs::write(&path, text).expect("write the input");
    path
}

/// The diagnostics of a file, through the pipeline every command uses.
fn diagnostics(path: &Path) -> Vec<Diagnostic> {
    let mut ws = Workspace::for_file(path).expect("a workspace");
    let file = ws.load(path, "input.symo").expect("loads");
    queries::file_diagnostics(&ws.db, file).clone()
}

/// The robot of a file that checks clean, and the fgm of its frame 2 (the graph's node count).
fn fgm_nodes(name: &str, text: &str) -> (robotc_ir::Robot, usize) {
    let path = write(name, text);
    let mut ws = Workspace::for_file(&path).expect("a workspace");
    let file = ws.load(&path, "input.symo").expect("loads");
    let errors: Vec<_> = queries::file_diagnostics(&ws.db, file).iter().filter(|d| d.code.starts_with('E')).collect();
    assert!(errors.is_empty(), "{name}: {errors:?}");
    let loc = queries::robots(&ws.db, file)[0];
    let robot = queries::robot_ir(&ws.db, loc).clone().expect("lowered");
    let listing = geometric::fast_geometric_model(&robot, &[(0, 2)], &["*"], &ModelOptions::default());
    (robot, listing.graph.len())
}

fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).output().expect("robotc runs")
}

/// A chain of 2,500 and one of 5,000 definitions: every value is computed (p_i = i + 1 m,
/// through all the others) and the parameters are symbols of the graph, so the fgm of the
/// longer chain has exactly as many nodes as the shorter one's.
#[test]
fn a_parameter_chain_is_lowered_once_per_parameter() {
    let (short, short_nodes) = fgm_nodes("chain2500", &chain(2_500));
    let (long, long_nodes) = fgm_nodes("chain5000", &chain(5_000));
    assert_eq!(SymbolMap::new(&short).get("p2499").1, Some(2_500.0));
    assert_eq!(SymbolMap::new(&long).get("p4999").1, Some(5_000.0));
    assert_eq!(long_nodes, short_nodes, "the graph does not grow with the chain");
}

/// `p_i = p_(i-1) + p_(i-1)` 40 times: a value that inlines or re-evaluates its parameters costs
/// 2^40 here. From a numeric p0 the last value is 2^40 m; from a symbolic one, none; the fgm
/// has a few dozen nodes either way.
#[test]
fn a_doubling_chain_costs_one_evaluation_a_parameter() {
    for numeric in [true, false] {
        let (robot, nodes) = fgm_nodes(&format!("doubling{numeric}"), &doubling(40, numeric));
        let expected = numeric.then(|| 2f64.powi(40));
        assert_eq!(SymbolMap::new(&robot).get("p40").1, expected, "numeric p0: {numeric}");
        assert!(nodes < 200, "{nodes} nodes");
    }
}

/// A cycle of 5,000 definitions is one E0107, at its first member, which names the cycle's
/// size; the parameters that depend on it get no error of their own.
#[test]
fn a_cycle_of_definitions_is_reported_once() {
    let mut text = cycle(5_000);
    text = text.replacen("    joint j1", "    param after = p17 * 2\n    joint j1", 1);
    let found = diagnostics(&write("cycle", &text));
    let cycles: Vec<_> = found.iter().filter(|d| d.code == "E0107").collect();
    assert_eq!(cycles.len(), 1, "{cycles:?}");
    assert!(cycles[0].message.starts_with("parameter `p0` is defined in terms of itself, through `p4999`"));
    assert!(cycles[0].message.contains("5000 parameters"), "{}", cycles[0].message);
    assert_eq!(found.iter().filter(|d| d.severity == robotc_syntax::Severity::Error).count(), 1, "{found:?}");
}

/// 1,000 joints on antecedents never declared: one E0101 each, each with the generic hint (no
/// declared name is one edit away), except for a planted typo, which gets its suggestion (the
/// 8,000 of the issue are timed by the bench). The file reports its first
/// `MAX_DIAGNOSTICS` (the typo among them, after `j77`) and counts the others (E0006).
#[test]
fn thousands_of_unknown_antecedents_each_get_one_error() {
    let text = orphans(1_000).replacen("on x77\n", "on x77\n    joint typo revolute on j77_\n", 1);
    let found = diagnostics(&write("orphans", &text));
    let unknown: Vec<_> = found.iter().filter(|d| d.code == "E0101").collect();
    assert_eq!(unknown.len(), MAX_DIAGNOSTICS);
    let more: Vec<_> = found.iter().filter(|d| d.code == "E0006").collect();
    assert_eq!(more.len(), 1, "{found:?}");
    assert!(more[0].message.contains(&format!("and {} more", 1_001 - MAX_DIAGNOSTICS)), "{}", more[0].message);
    let suggested: Vec<_> =
        unknown.iter().filter_map(|d| d.hint.as_deref()).filter(|h| h.starts_with("did you mean")).collect();
    assert_eq!(suggested, ["did you mean `j77`?"]);
}

/// `robotc table` of a file with 3,000 robots named `A`: 2,999 E0102, each found once, the
/// first `MAX_DIAGNOSTICS` reported and the others counted (E0006), and no table (the 10,000
/// of the issue are timed by the bench).
#[test]
fn table_of_ten_thousand_robots_of_one_name_reports_each_duplicate() {
    let text = robots_named_a(3_000);
    let path = write("robots", &text);
    let out = robotc(&["table", "--color", "never", path.to_str().expect("UTF-8")]);
    assert_eq!(out.status.code(), Some(2), "refused: the file has errors");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.matches("[E0102] Error: duplicate robot `A`").count(), MAX_DIAGNOSTICS);
    assert!(stderr.contains(&format!("and {} more diagnostics", 2_999 - MAX_DIAGNOSTICS)), "{stderr}");
    assert!(out.stdout.is_empty());
}
