//! `robotc build`: every model a project's `robotc.toml` asks for, written into its output
//! directory (docs/build.md).
//!
//! The invariants:
//! - **deterministic**: targets in manifest order, globs sorted, no dates; the same inputs
//!   give the same bytes;
//! - **incremental**: every file's header carries a content hash of its inputs (the spec and
//!   the modules it uses, the model and its options, the language, the robotc version); a
//!   target whose files all carry the current hash is not built and nothing is written;
//! - **atomic**: a file is written to a temporary file in its directory, then renamed over the
//!   old one;
//! - **contained**: nothing is written outside the output directory (no `..`, no absolute path,
//!   no symbolic link leading out);
//! - **polite**: a file that does not carry robotc's header is reported and left alone.

use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use robotc::render;
use robotc_codegen::header;
use robotc_db::queries;
use robotc_symbolic::OpCount;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::manifest::{self, ManifestError, Plan, Target};
use crate::model;
use crate::report::Reporter;

/// The file in the output directory that remembers, per target, the hash and the files it
/// wrote, so that an unchanged target is recognised without building it.
pub const INDEX: &str = ".robotc-index.json";

/// The environment variable that makes the writer fail after writing a temporary file (for the
/// tests of atomicity).
const FAIL_AFTER_TEMP: &str = "ROBOTC_TEST_FAIL_AFTER_TEMP";

#[derive(Serialize, Deserialize, Default, PartialEq, Clone, Debug)]
struct IndexEntry {
    hash: String,
    ops: String,
    files: Vec<String>,
}

/// What to do: `robotc build [--manifest PATH] [--check] [--quiet]`.
pub struct Options {
    pub manifest: Option<PathBuf>,
    pub check: bool,
    pub quiet: bool,
    /// How errors are written (`--color`).
    pub report: Reporter,
}

/// The manifest: the one given, or `robotc.toml` in the current directory or an ancestor.
fn find_manifest(given: Option<&Path>) -> Result<PathBuf, String> {
    if let Some(path) = given {
        return if path.is_dir() { Ok(path.join("robotc.toml")) } else { Ok(path.to_path_buf()) };
    }
    let cwd = std::env::current_dir().map_err(|e| e.to_string())?;
    let mut dir = Some(cwd.as_path());
    while let Some(d) = dir {
        if d.join("robotc.toml").is_file() {
            return Ok(d.join("robotc.toml"));
        }
        dir = d.parent();
    }
    Err("no robotc.toml in this directory or any parent (`robotc init` writes one)".into())
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn ops_text(c: &OpCount) -> String {
    let functions = c.sin + c.cos + c.sqrt + c.atan2 + c.sign;
    format!("{} +, {} *, {} fn", c.add, c.mul, functions)
}

fn language_name(e: model::Emit) -> String {
    clap::ValueEnum::to_possible_value(&e).map(|p| p.get_name().to_string()).unwrap_or_default()
}

/// The state of one file to write.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum State {
    Missing,
    Stale,
    Fresh,
    /// It exists and robotc did not write it (no header, or a symbolic link).
    Foreign,
}

fn state_of(path: &Path, hash: &str) -> State {
    match std::fs::symlink_metadata(path) {
        Err(_) => State::Missing,
        Ok(m) if !m.is_file() => State::Foreign,
        Ok(_) => match std::fs::read(path) {
            Err(_) => State::Foreign,
            Ok(bytes) => match header::read_hash(&String::from_utf8_lossy(&bytes)) {
                None => State::Foreign,
                Some(h) if h == hash => State::Fresh,
                Some(_) => State::Stale,
            },
        },
    }
}

/// Writes `bytes` to `path` through a temporary file of the same directory and a rename.
fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temp = dir.join(format!(".{name}.{}.robotc-tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&temp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        if std::env::var_os(FAIL_AFTER_TEMP).is_some() {
            return Err(std::io::Error::other(format!("{FAIL_AFTER_TEMP} is set: failing before the rename")));
        }
        std::fs::rename(&temp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

/// The directory `relative` inside `output`, checked to stay inside it (symbolic links
/// included) and created unless `check`.
fn safe_dir(output: &Path, relative: &str, check: bool) -> Result<PathBuf, String> {
    manifest::check_relative(relative, "directory")?;
    let dir = output.join(relative);
    if !check {
        std::fs::create_dir_all(output).map_err(|e| format!("{}: {e}", output.display()))?;
    }
    let Ok(output_real) = output.canonicalize() else { return Ok(dir) };
    // the deepest part that exists must already be inside the output directory
    let mut existing = dir.as_path();
    while !existing.exists() {
        match existing.parent() {
            Some(p) => existing = p,
            None => break,
        }
    }
    let real = existing.canonicalize().map_err(|e| format!("{}: {e}", existing.display()))?;
    if !real.starts_with(&output_real) {
        return Err(format!(
            "`{}` leads outside the output directory `{}` (through a symbolic link): refused",
            dir.display(),
            output.display()
        ));
    }
    if !check {
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    Ok(dir)
}

/// A line of the summary table.
struct Row {
    model: String,
    language: String,
    ops: String,
    time: String,
    output: String,
    status: &'static str,
}

/// `robotc build`.
pub fn run(options: &Options) -> Result<ExitCode, String> {
    let manifest_path = find_manifest(options.manifest.as_deref())?;
    let text = std::fs::read_to_string(&manifest_path).map_err(|e| format!("{}: {e}", manifest_path.display()))?;
    let color = options.report.color;
    let display = manifest_path.display().to_string();
    let report = |e: &ManifestError| {
        eprint!("{}", render::manifest_error(&display, &text, e.span.clone(), &e.message, e.help.as_deref(), color));
    };
    let plan: Plan = match manifest::parse(&manifest_path, &text) {
        Ok(plan) => plan,
        Err(e) => {
            report(&e);
            return Ok(ExitCode::from(2));
        }
    };
    let index_path = plan.output.join(INDEX);
    let old_index: BTreeMap<String, IndexEntry> =
        std::fs::read_to_string(&index_path).ok().and_then(|t| serde_json::from_str(&t).ok()).unwrap_or_default();
    let mut new_index: BTreeMap<String, IndexEntry> = BTreeMap::new();

    let total: usize = plan.robots.iter().map(|r| r.targets.len()).sum();
    let hidden = options.quiet || std::env::var_os("CI").is_some() || !std::io::stderr().is_terminal();
    let bar = if hidden {
        ProgressBar::hidden()
    } else {
        ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr())
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}").unwrap_or_else(|_| ProgressStyle::default_bar()),
    );

    let mut rows: Vec<Row> = Vec::new();
    let mut claimed: BTreeMap<PathBuf, String> = BTreeMap::new();
    let mut errors = 0usize;
    let mut out_of_date: Vec<(String, &'static str)> = Vec::new();
    let (mut built, mut written, mut fresh_targets) = (0usize, 0usize, 0usize);
    let relative_to_root = |p: &Path| p.strip_prefix(&plan.root).unwrap_or(p).to_string_lossy().replace('\\', "/");

    for robot_file in &plan.robots {
        let path = &robot_file.path;
        let (ws, file) = crate::load(path)?;
        let db = &ws.db;
        // the spec and every module it uses, by their paths inside the project
        let mut spec_hash = Sha256::new();
        let mut sources: Vec<(String, String)> = ws
            .paths()
            .map(|(p, f)| {
                (p.strip_prefix(&ws.root).unwrap_or(p).to_string_lossy().replace('\\', "/"), f.text(db).clone())
            })
            .collect();
        sources.sort();
        for (p, t) in &sources {
            spec_hash.update(format!("{}:{p}\n{}:", p.len(), t.len()));
            spec_hash.update(t.as_bytes());
        }
        let spec_hash = hex(&spec_hash.finalize());
        let names: Vec<String> = match &robot_file.name {
            Some(n) => vec![n.clone()],
            None => queries::file_robots(db, file).clone(),
        };
        if names.is_empty() {
            report(&ManifestError {
                span: robot_file.span.clone(),
                message: format!("{} declares no robot", robot_file.relative),
                help: None,
            });
            errors += 1;
            continue;
        }
        for name in &names {
            let ir = match crate::checked_ir(db, file, path, Some(name), &options.report) {
                Ok(ir) => ir,
                Err(e) => {
                    options.report.error(&e);
                    errors += 1;
                    bar.inc(robot_file.targets.len() as u64);
                    continue;
                }
            };
            for target in &robot_file.targets {
                bar.set_message(format!("{} {}", ir.name, target.model.extension()));
                let language = language_name(target.language);
                let dir_relative = manifest::fill_dir(&target.dir, target.language, &ir.name, target.model);
                let key = format!(
                    "{}#{} {} {} {}",
                    robot_file.relative,
                    ir.name,
                    target.model.extension(),
                    language,
                    dir_relative
                );
                let hash = target_hash(&spec_hash, &robot_file.relative, &ir.name, target, &language, &dir_relative);
                let label = format!("{} {}", ir.name, target.model.extension());
                let dir = match safe_dir(&plan.output, &dir_relative, options.check) {
                    Ok(d) => d,
                    Err(e) => {
                        report(&ManifestError { span: target.span.clone(), message: e, help: None });
                        errors += 1;
                        bar.inc(1);
                        continue;
                    }
                };
                // known from the last build and every file still carries the hash: nothing to do
                if let Some(entry) = old_index.get(&key)
                    && entry.hash == hash
                    && !entry.files.is_empty()
                    && entry.files.iter().all(|f| state_of(&plan.output.join(f), &hash) == State::Fresh)
                {
                    let mut collision = false;
                    for f in &entry.files {
                        if let Some(other) = claimed.insert(plan.output.join(f), key.clone()) {
                            collision = true;
                            report(&ManifestError {
                                span: target.span.clone(),
                                message: format!("`{f}` is written by two targets ({other}, {key})"),
                                help: Some("give one of them another `dir`".into()),
                            });
                        }
                    }
                    errors += collision as usize;
                    fresh_targets += 1;
                    rows.push(Row {
                        model: label,
                        language,
                        ops: entry.ops.clone(),
                        time: "-".into(),
                        output: entry
                            .files
                            .iter()
                            .map(|f| relative_to_root(&plan.output.join(f)))
                            .collect::<Vec<_>>()
                            .join(", "),
                        status: "fresh",
                    });
                    new_index.insert(key, entry.clone());
                    bar.inc(1);
                    continue;
                }
                let started = Instant::now();
                let request = model::Request {
                    frames: target.frames.as_deref(),
                    outputs: target.outputs.as_deref(),
                    link: target.link.clone(),
                    projection: target.projection.clone(),
                    via: target.via.clone(),
                    remove_rows: target.remove_rows.clone(),
                    remove_cols: target.remove_cols.clone(),
                    terms: model::terms_without(&target.without),
                    base: target.base,
                };
                let model_options = robotc_models::ModelOptions { angle_sums: target.angle_sums.into() };
                let listing = match model::build(ir, target.model, &request, &model_options) {
                    Ok(l) => l,
                    Err(e) => {
                        report(&ManifestError {
                            span: target.span.clone(),
                            message: format!(
                                "{} of {} ({}): {e}",
                                target.model.extension(),
                                ir.name,
                                robot_file.relative
                            ),
                            help: None,
                        });
                        errors += 1;
                        bar.inc(1);
                        continue;
                    }
                };
                let files = model::emit(ir, target.model, &listing, target.language);
                let elapsed = started.elapsed();
                built += 1;
                let lines = vec![
                    format!(
                        "Generated by robotc {} from {} (robot {}), model {}, language {}.",
                        env!("CARGO_PKG_VERSION"),
                        robot_file.relative,
                        ir.name,
                        target.model.extension(),
                        language
                    ),
                    "Do not edit: `robotc build` rewrites this file while this header is here.".to_string(),
                ];
                let mut entry = IndexEntry { hash: hash.clone(), ops: ops_text(&listing.after), files: Vec::new() };
                let mut status = "fresh";
                for (name, body) in &files {
                    let relative = if dir_relative.is_empty() || dir_relative == "." {
                        name.clone()
                    } else {
                        format!("{}/{name}", dir_relative.trim_end_matches('/'))
                    };
                    let target_path = dir.join(name);
                    if let Some(other) = claimed.insert(target_path.clone(), key.clone()) {
                        report(&ManifestError {
                            span: target.span.clone(),
                            message: format!("`{relative}` is written by two targets ({other}, {key})"),
                            help: Some("give one of them another `dir`".into()),
                        });
                        errors += 1;
                        continue;
                    }
                    entry.files.push(relative.clone());
                    let shown = relative_to_root(&target_path);
                    match state_of(&target_path, &hash) {
                        State::Fresh => {}
                        State::Foreign => {
                            eprintln!(
                                "error: {shown} exists and was not generated by robotc (no robotc header): left alone"
                            );
                            errors += 1;
                            status = "error";
                        }
                        state @ (State::Missing | State::Stale) => {
                            let what = if state == State::Missing { "missing" } else { "stale" };
                            if options.check {
                                out_of_date.push((shown, what));
                                status = what;
                            } else {
                                let text = header::prepend(target.language.into(), body, &lines, &hash);
                                if let Err(e) = write_atomic(&target_path, text.as_bytes()) {
                                    bar.finish_and_clear();
                                    return Err(format!("{shown}: {e} (the old file, if any, is unchanged)"));
                                }
                                written += 1;
                                if status == "fresh" {
                                    status = "written";
                                }
                            }
                        }
                    }
                }
                rows.push(Row {
                    model: label,
                    language,
                    ops: entry.ops.clone(),
                    time: format!("{:.1?}", elapsed),
                    output: entry
                        .files
                        .iter()
                        .map(|f| relative_to_root(&plan.output.join(f)))
                        .collect::<Vec<_>>()
                        .join(", "),
                    status,
                });
                new_index.insert(key, entry);
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();

    if !options.check && errors == 0 && new_index != old_index {
        let text = serde_json::to_string_pretty(&new_index).expect("serializable") + "\n";
        if let Err(e) = std::fs::create_dir_all(&plan.output).and_then(|()| write_atomic(&index_path, text.as_bytes()))
        {
            return Err(format!("{}: {e}", index_path.display()));
        }
    }
    if !options.quiet {
        print_table(&rows);
    }
    if options.check {
        for (file, what) in &out_of_date {
            println!("{what}: {file}");
        }
        if !options.quiet || !out_of_date.is_empty() {
            println!(
                "check: {} target(s), {} file(s) out of date{}",
                rows.len(),
                out_of_date.len(),
                if out_of_date.is_empty() { "" } else { ": run `robotc build`" }
            );
        }
    } else if !options.quiet {
        println!("build: {} target(s), {built} built, {written} written, {fresh_targets} up to date", rows.len());
    }
    Ok(if errors > 0 {
        ExitCode::from(2)
    } else if !out_of_date.is_empty() {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

/// The content hash of a target's inputs.
fn target_hash(spec_hash: &str, spec: &str, robot: &str, target: &Target, language: &str, dir: &str) -> String {
    let mut h = Sha256::new();
    h.update(format!(
        "robotc {}\nspec {spec} {spec_hash}\nrobot {robot}\nmodel {:?}\noptions {}\nlanguage {language}\ndir {dir}\n",
        env!("CARGO_PKG_VERSION"),
        target.model,
        target.options_key()
    ));
    hex(&h.finalize())
}

fn print_table(rows: &[Row]) {
    if rows.is_empty() {
        return;
    }
    let header = ["model", "language", "ops", "time", "status", "output"];
    let cells: Vec<[&str; 6]> =
        rows.iter().map(|r| [&*r.model, &*r.language, &*r.ops, &*r.time, r.status, &*r.output]).collect();
    let mut widths = header.map(str::len);
    for c in &cells {
        for (w, s) in widths.iter_mut().zip(c) {
            *w = (*w).max(s.chars().count());
        }
    }
    let line = |c: [&str; 6]| {
        let mut s = String::new();
        for (i, (cell, w)) in c.iter().zip(widths).enumerate() {
            if i + 1 == c.len() {
                s.push_str(cell);
            } else {
                s.push_str(&format!("{cell:<w$}  "));
            }
        }
        println!("{}", s.trim_end());
    };
    line(header);
    for c in cells {
        line(c);
    }
}
