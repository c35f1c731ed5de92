//! Whole-process benchmark: spawns the built `robotc` binary.
//!
//! - `robotc check std/robots/rx90.symo`: start-up, loading, the whole front end, exit;
//! - `robotc --version`, the baseline: process start-up and argument parsing only.
//!
//! Prints the median (and quartiles) of each and their ratio. Run with
//! `cargo bench -p robotc --bench process`; `ROBOTC_BENCH_RUNS` sets the number of runs
//! (default 200).

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const ROBOTC: &str = env!("CARGO_BIN_EXE_robotc");

/// Runs `robotc args…` `runs` times (after a few warm-up runs) and returns the sorted times.
fn time_runs(args: &[&str], runs: usize) -> Vec<Duration> {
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
        assert!(status.success(), "robotc {args:?} failed: {status}");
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
}
