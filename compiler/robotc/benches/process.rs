//! Whole-process benchmark: spawns the built `robotc` binary.
//!
//! - `robotc check std/robots/rx90.symo`: start-up, loading, the whole front end, exit;
//! - `robotc --version`, the baseline: process start-up and argument parsing only.
//!
//! Prints the median (and quartiles) of each and their ratio. Run with
//! `cargo bench -p robotc --bench process`; `ROBOTC_BENCH_RUNS` sets the number of runs
//! (default 200).
//!
//! Then pathological but legal inputs at scale, generated (`tests/common/scale_inputs.rs`, and
//! the parallelograms here; `compiler/models/tests/loops.rs` checks 40 of them, unoptimised),
//! each timed `ROBOTC_BENCH_SCALE_RUNS` times (default 5) as a ratio to the start-up baseline:
//! `fgm` of a chain of 800 and of 5,000 parameter definitions and of a doubling chain of 24
//! (numeric and symbolic p0), `check` of a cycle of 5,000 definitions, of 8,000 joints on
//! undeclared antecedents and of 100 parallelograms, `table` of 10,000 robots named `A`.

use std::fmt::Write as _;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const ROBOTC: &str = env!("CARGO_BIN_EXE_robotc");

#[path = "../tests/common/scale_inputs.rs"]
mod scale_inputs;

/// Runs `robotc args…` `runs` times (after a few warm-up runs) and returns the sorted times.
fn time_runs(args: &[&str], runs: usize) -> Vec<Duration> {
    time_runs_exiting(args, runs, 0)
}

/// [`time_runs`] of a command that exits with `code` (1: the input has errors).
fn time_runs_exiting(args: &[&str], runs: usize, code: i32) -> Vec<Duration> {
    let run = || {
        let start = Instant::now();
        let status = Command::new(ROBOTC)
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .expect("robotc runs");
        let elapsed = start.elapsed();
        assert_eq!(status.code(), Some(code), "robotc {args:?}: {status}");
        elapsed
    };
    for _ in 0..runs.div_ceil(20) {
        run();
    }
    let mut times: Vec<Duration> = (0..runs).map(|_| run()).collect();
    times.sort();
    times
}

fn quantile(sorted: &[Duration], q: f64) -> Duration {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn report(label: &str, times: &[Duration]) -> Duration {
    let median = quantile(times, 0.5);
    println!(
        "{label:<52} median {:>7.3} ms   [q1 {:.3} ms, q3 {:.3} ms, min {:.3} ms]   ({} runs)",
        ms(median),
        ms(quantile(times, 0.25)),
        ms(quantile(times, 0.75)),
        ms(times[0]),
        times.len()
    );
    median
}

fn main() {
    // `cargo bench` passes `--bench`; with a filter argument that is not ours, do nothing.
    let filters: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();
    if !filters.is_empty() && !filters.iter().any(|f| "process".contains(f.as_str())) {
        return;
    }
    let runs: usize = std::env::var("ROBOTC_BENCH_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(200);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let rx90 = root.join("std/robots/rx90.symo");
    let rx90 = rx90.to_str().expect("UTF-8 path");
    let example = root.join("examples/rx90.symo");
    let example = example.to_str().expect("UTF-8 path");

    println!("robotc: {ROBOTC}");
    let version = report("robotc --version (start-up baseline)", &time_runs(&["--version"], runs));
    let check = report("robotc check std/robots/rx90.symo", &time_runs(&["check", rx90], runs));
    let check_example =
        report("robotc check examples/rx90.symo (uses std::joints)", &time_runs(&["check", example], runs));
    println!(
        "ratio check / --version: {:.2} (check costs {:.3} ms over start-up); examples/rx90: {:.2}",
        check.as_secs_f64() / version.as_secs_f64(),
        ms(check.saturating_sub(version)),
        check_example.as_secs_f64() / version.as_secs_f64(),
    );
    scale(version);
}

/// The inputs at scale, each written to a temporary directory and timed with the command of
/// the issue that reported it.
fn scale(baseline: Duration) {
    use scale_inputs::*;
    let runs: usize = std::env::var("ROBOTC_BENCH_SCALE_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(5);
    let dir = std::env::temp_dir().join(format!("robotc-bench-scale-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let cases: [(&str, String, &[&str], i32); 8] = [
        ("chain800", chain(800), &["model", "--model", "fgm", "--format", "c"], 0),
        ("chain5000", chain(5_000), &["model", "--model", "fgm", "--format", "c"], 0),
        ("doubling24", doubling(24, true), &["model", "--model", "fgm", "--format", "c"], 0),
        ("doubling24sym", doubling(24, false), &["model", "--model", "fgm", "--format", "c"], 0),
        ("cycle5000", cycle(5_000), &["check", "--color", "never"], 1),
        ("orphans8000", orphans(8_000), &["check", "--color", "never"], 1),
        ("parallelograms100", parallelograms(100), &["check"], 0),
        ("robotsA10000", robots_named_a(10_000), &["table", "--color", "never", "--robot", "A"], 2),
    ];
    for (name, text, command, code) in cases {
        let path = dir.join(format!("{name}.symo"));
        std::fs::write(&path, text).expect("write the input");
        let path = path.to_str().expect("UTF-8 path");
        let mut args = command.to_vec();
        args.push(path);
        let times = time_runs_exiting(&args, runs, code);
        let median = report(&format!("robotc {} {name}", command[0]), &times);
        println!("{:<52} ratio to start-up {:.1}", "", median.as_secs_f64() / baseline.as_secs_f64());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `n` parallelograms on joint 1, each as the SR400's (joints 2, 3, 7, 8 and the cut joint 9).
fn parallelograms(n: usize) -> String {
    let mut s = String::from("robot Parallelograms {\n    joint j1 revolute on base\n");
    for k in 0..n {
        let _ = write!(
            s,
            "    joint a{k} revolute on j1 {{ alpha = -pi / 2, d = 0.15 m }}\n\
             \x20   joint b{k} revolute passive on a{k} {{ d = 0.4 m }}\n\
             \x20   joint c{k} revolute on j1 {{ alpha = -pi / 2, d = 0.15 m }}\n\
             \x20   joint e{k} revolute passive on c{k} {{ d = 0.2 m }}\n\
             \x20   loop p{k} {{\n\
             \x20       cut k{k} revolute between e{k} and b{k} {{ d = 0.4 m }}\n\
             \x20       closure {{ gamma = pi / 2, d = -0.2 m }}\n\
             \x20   }}\n"
        );
    }
    s.push_str("}\n");
    s
}
