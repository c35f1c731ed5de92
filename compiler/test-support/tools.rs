//! The optional tools the tests run: compilers and interpreters for the emitted code, and
//! Pinocchio (the PyPI package `pin`) for the URDF checks. Included
//! by `#[path]` from the build scripts of `robotc_codegen` and `robotc` (test support, not a
//! crate), which call [`emit`]: every tool found becomes a cfg `have_NAME` of the package, so a
//! test that needs a missing tool is ignored with its reason
//! (`#[cfg_attr(not(have_octave), ignore = "octave is not on PATH")]`) instead of passing.
//!
//! A tool named in `ROBOTC_REQUIRE_TOOLS` (comma-separated; CI sets it) must be here: its
//! absence fails the build, so a missing install step cannot hide behind ignored tests. The
//! probe runs again when `PATH` or `ROBOTC_REQUIRE_TOOLS` changes, or when the build script is
//! touched (after a `pip install`, say).

use std::process::Command;

/// The optional tools, `(cfg name, tool)`: the cfg is `have_` and the name; the tool is a
/// program on PATH, or `py:MODULE` for a module that python3 imports.
const TOOLS: &[(&str, &str)] = &[
    ("gcc", "gcc"),
    ("gxx", "g++"),
    ("rustc", "rustc"),
    ("python3", "python3"),
    ("numpy", "py:numpy"),
    ("octave", "octave"),
    ("gfortran", "gfortran"),
    ("julia", "julia"),
    ("tree_sitter_julia", "py:tree_sitter_julia"),
    ("pinocchio", "py:pinocchio"),
];

/// Whether `tool` works here: a program answers `--version` successfully, a `py:MODULE` is
/// imported by python3.
fn present(tool: &str) -> bool {
    let mut probe = match tool.strip_prefix("py:") {
        Some(module) => {
            let mut c = Command::new("python3");
            c.args(["-c", &format!("import {module}")]);
            c
        }
        None => {
            let mut c = Command::new(tool);
            c.arg("--version");
            c
        }
    };
    probe.output().is_ok_and(|o| o.status.success())
}

/// The build script's instructions: the cfgs (declared for every tool, set for those present)
/// and their rerun triggers; panics (fails the build) on a required tool that is absent or
/// unknown.
pub fn emit() {
    println!("cargo::rerun-if-env-changed=PATH");
    println!("cargo::rerun-if-env-changed=ROBOTC_REQUIRE_TOOLS");
    let required = std::env::var("ROBOTC_REQUIRE_TOOLS").unwrap_or_default();
    let required: Vec<&str> = required.split(',').map(str::trim).filter(|t| !t.is_empty()).collect();
    let known: Vec<&str> = TOOLS.iter().map(|(_, tool)| *tool).collect();
    let unknown: Vec<&str> = required.iter().copied().filter(|t| !known.contains(t)).collect();
    assert!(
        unknown.is_empty(),
        "ROBOTC_REQUIRE_TOOLS names {unknown:?}, which no test needs (the optional tools: {known:?})"
    );
    let mut missing = Vec::new();
    for (name, tool) in TOOLS {
        println!("cargo::rustc-check-cfg=cfg(have_{name})");
        if present(tool) {
            println!("cargo::rustc-cfg=have_{name}");
        } else if required.contains(tool) {
            missing.push(*tool);
        }
    }
    assert!(
        missing.is_empty(),
        "ROBOTC_REQUIRE_TOOLS requires {missing:?}, not found (a program must answer `--version` on \
         PATH, a `py:MODULE` must import in python3): install it, or leave it out of ROBOTC_REQUIRE_TOOLS \
         to have its tests ignored"
    );
}
