//! `robotc build`: every model a project's `robotc.toml` asks for, written into its output
//! directory (docs/build.md).
//!
//! The invariants:
//! - **deterministic**: targets in manifest order, globs sorted, no dates; the same inputs
//!   give the same bytes;
//! - **incremental**: every file's header carries a content hash of its inputs (the spec and
//!   the modules it uses, the model and its options, the language, the robotc version) and the
//!   hash of its own content ([`fresh`]); a target whose files all carry the current hash,
//!   unedited, is not built and nothing is written;
//! - **atomic**: a file is written to a temporary file in its directory, then renamed over the
//!   old one; the temporary files of interrupted builds are removed ([`output`]);
//! - **contained**: nothing is read outside the project root nor written outside the output
//!   directory (no `..`, no absolute path, no symbolic link leading out, none written through);
//! - **polite**: a file that does not carry robotc's header is reported and left alone;
//! - **resilient**: a file that cannot be written is reported, and the other targets are built.

mod fresh;
mod output;

use std::collections::BTreeMap;
use std::io::IsTerminal;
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
use fresh::State;
use output::Output;

/// The file in the output directory that remembers, per target, the hash and the files it
/// wrote, so that an unchanged target is recognised without building it.
pub const INDEX: &str = ".robotc-index.json";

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
    // not read through a symbolic link (the rename of the next write replaces the link)
    let index_is_file = std::fs::symlink_metadata(&index_path).is_ok_and(|m| m.is_file());
    let old_index: BTreeMap<String, IndexEntry> = index_is_file
        .then(|| std::fs::read_to_string(&index_path).ok())
        .flatten()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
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
    // every file written, by the target that writes it: its key and manifest line (two targets
    // that would write one file are an error, not a silent overwrite)
    let mut claimed: BTreeMap<PathBuf, (String, usize)> = BTreeMap::new();
    let line_of = |span: &std::ops::Range<usize>| text[..span.start.min(text.len())].lines().count().max(1);
    let clash = |relative: &str, other: &(String, usize), key: &str, span: &std::ops::Range<usize>| ManifestError {
        span: span.clone(),
        message: format!(
            "`{relative}` is written by two targets: {} (line {}) and {key} (line {})",
            other.0,
            other.1,
            line_of(span)
        ),
        help: Some("give one of them another `dir`".into()),
    };
    // claims `path` for the target `key`; the target that claimed it first, if another did
    let claim = |claimed: &mut BTreeMap<PathBuf, (String, usize)>,
                 path: PathBuf,
                 key: &str,
                 span: &std::ops::Range<usize>| match claimed.entry(path) {
        std::collections::btree_map::Entry::Occupied(first) => Some(first.get().clone()),
        std::collections::btree_map::Entry::Vacant(slot) => {
            slot.insert((key.to_string(), line_of(span)));
            None
        }
    };
    let mut errors = 0usize;
    // the lines of `--check`: `stale: FILE (why)`, `missing: FILE`
    let mut out_of_date: Vec<String> = Vec::new();
    let output = Output::new(&plan.root, &plan.output, options.check);
    // the directories whose stale temporary files were looked for (not by `--check`)
    let mut swept: std::collections::BTreeSet<PathBuf> = std::collections::BTreeSet::new();
    let mut removed_temps = 0usize;
    let mut sweep = |dir: &Path| {
        if !options.check && swept.insert(dir.to_path_buf()) {
            removed_temps += output::remove_stale_temps(dir);
        }
    };
    sweep(&plan.output);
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
                let dir = match output.dir(&dir_relative) {
                    Ok(d) => {
                        sweep(&d);
                        d
                    }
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
                    && entry.files.iter().all(|f| fresh::state_of(&plan.output.join(f), &hash, None) == State::Fresh)
                {
                    let mut collision = false;
                    for f in &entry.files {
                        if let Some(other) = claim(&mut claimed, plan.output.join(f), &key, &target.span) {
                            collision = true;
                            report(&clash(f, &other, &key, &target.span));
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
                        status: if collision { "error" } else { "fresh" },
                    });
                    new_index.insert(key, entry.clone());
                    bar.inc(1);
                    continue;
                }
                let started = Instant::now();
                let generated = if crate::igm::is_inverse_geometric(target.model) {
                    let options = crate::igm::Options {
                        link: target.link.clone(),
                        known: target.known.clone(),
                        satisfy: target.satisfy.clone(),
                        stop: target.stop.clone(),
                    };
                    crate::igm::generate(ir, target.model, &options, target.language).map(|g| (g.files, g.ops))
                } else {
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
                    model::build(ir, target.model, &request, &model_options)
                        .map(|listing| (model::emit(ir, target.model, &listing, target.language), listing.after))
                };
                let (files, ops) = match generated {
                    Ok(g) => g,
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
                    fresh::content_line(),
                ];
                let mut entry = IndexEntry { hash: hash.clone(), ops: ops_text(&ops), files: Vec::new() };
                let mut status = "fresh";
                let mut failed = false;
                for (name, body) in &files {
                    let relative = if dir_relative.is_empty() || dir_relative == "." {
                        name.clone()
                    } else {
                        format!("{}/{name}", dir_relative.trim_end_matches('/'))
                    };
                    let target_path = dir.join(name);
                    // the first target's file stays: this one is not written
                    if let Some(other) = claim(&mut claimed, target_path.clone(), &key, &target.span) {
                        report(&clash(&relative, &other, &key, &target.span));
                        errors += 1;
                        status = "error";
                        failed = true;
                        continue;
                    }
                    entry.files.push(relative.clone());
                    let shown = relative_to_root(&target_path);
                    let text = fresh::seal(&header::prepend(target.language.into(), body, &lines, &hash));
                    let refused = match fresh::state_of(&target_path, &hash, Some(&text)) {
                        State::Fresh => None,
                        State::Foreign => Some("exists and was not generated by robotc (no robotc header)"),
                        State::Link => Some("is a symbolic link: robotc does not write through one"),
                        state @ (State::Missing | State::Stale(_)) => {
                            if options.check {
                                out_of_date.push(match state {
                                    State::Stale(why) => format!("stale: {shown} ({why})"),
                                    _ => format!("missing: {shown}"),
                                });
                                status = if state == State::Missing { "missing" } else { "stale" };
                            } else if let Err(e) = output::write_atomic(&target_path, text.as_bytes()) {
                                // reported, and the other files and targets are still built
                                eprintln!("error: {shown}: {e} (the old file, if any, is unchanged)");
                                errors += 1;
                                status = "error";
                                failed = true;
                            } else {
                                written += 1;
                                if status == "fresh" {
                                    status = "written";
                                }
                            }
                            None
                        }
                    };
                    if let Some(why) = refused {
                        eprintln!("error: {shown} {why}: left alone");
                        errors += 1;
                        status = "error";
                        failed = true;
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
                // a target with a file not written is built again next time
                if !failed {
                    new_index.insert(key, entry);
                }
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();

    if !options.check && new_index != old_index {
        let text = serde_json::to_string_pretty(&new_index).expect("serializable") + "\n";
        let written =
            std::fs::create_dir_all(&plan.output).and_then(|()| output::write_atomic(&index_path, text.as_bytes()));
        if let Err(e) = written {
            eprintln!("error: {}: {e}", relative_to_root(&index_path));
            errors += 1;
        }
    }
    if !options.quiet {
        print_table(&rows);
    }
    if options.check {
        for line in &out_of_date {
            println!("{line}");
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
        if removed_temps > 0 {
            println!(
                "build: removed {removed_temps} stale temporary file(s) (`.NAME.PID.robotc-tmp` of a process that \
                 no longer runs)"
            );
        }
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
