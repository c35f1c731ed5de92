//! Compiling and running generated code in tests (included by `#[path]` from
//! `compiler/codegen/tests/emit.rs` and [`igm.rs`](./igm.rs)): a scratch directory, a program run
//! to success, a number as a code literal, and the two steps every driver takes: each Rust
//! module checked alone as a library crate (warnings denied), and a C driver compiled C99 with
//! every warning an error, then run.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// An empty scratch directory `robotc_{name}_{pid}` in the system's temporary directory.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("robotc_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `program args` in `dir`: its standard output; a failure panics with both outputs.
pub fn run(dir: &Path, program: &str, args: &[&str]) -> String {
    let out = Command::new(program).args(args).current_dir(dir).output().unwrap_or_else(|e| panic!("{program}: {e}"));
    assert!(
        out.status.success(),
        "{program} {args:?} failed in {}:\n{}\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// `x` as a literal of every target language (`1.5e0`: exact, and a float in each).
pub fn lit(x: f64) -> String {
    format!("{x:e}")
}

/// Checks `dir/file` alone as a library crate (edition 2021, warnings denied): module `i`.
pub fn rustc_check_lib(dir: &Path, file: &str, i: usize) {
    let out = format!("lib{i}.rmeta");
    let args = ["--edition", "2021", "--crate-type", "lib", "-D", "warnings", "--emit", "metadata", "-o", &out, file];
    run(dir, "rustc", &args);
}

/// Compiles `dir/driver.c` with `sources` (C99, `-Wall -Wextra -Werror -pedantic`, at `opt`),
/// then runs it: its standard output.
pub fn gcc_driver(dir: &Path, opt: &str, sources: &[String]) -> String {
    let mut args = vec!["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", opt, "-o", "driver", "driver.c"];
    args.extend(sources.iter().map(String::as_str));
    args.push("-lm");
    run(dir, "gcc", &args);
    run(dir, "./driver", &[])
}
