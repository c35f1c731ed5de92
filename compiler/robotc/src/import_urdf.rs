//! `robotc import urdf`: a URDF file as a `.symo` robot (docs/urdf.md, "Import"). Errors and
//! warnings are ariadne reports at the URDF's line and column.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use ariadne::{Color, Config, IndexType, Label, Report, ReportKind, Source};
use robotc_urdf::model::UrdfError;
use serde_json::json;

use crate::report::Reporter;

#[derive(clap::Args)]
pub struct Args {
    /// The URDF file to read (expand a `.xacro` first: `xacro in.xacro > out.urdf`).
    file: PathBuf,
    /// The `.symo` file to write (default: standard output).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Put a 6-DOF `std::joints::floating_base` between the base and the root link.
    #[arg(long)]
    floating: bool,
    /// Keep only the links on the paths from the root to these links.
    #[arg(long = "tip", value_name = "LINK", num_args = 1..)]
    tips: Vec<String>,
    /// Merge the links of fixed joints into their parents' links (inertias combined).
    #[arg(long)]
    merge_fixed: bool,
    /// Write the frames' angles as computed, without snapping those within 1e-10 rad of a multiple of π/2 to it.
    #[arg(long)]
    exact: bool,
}

pub fn run(args: &Args, out: &Reporter) -> Result<ExitCode, String> {
    let path = &args.file;
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let shown = path.display().to_string();
    let options = robotc_urdf::ImportOptions {
        source: path.file_name().map(|n| n.to_string_lossy().into_owned()),
        floating: args.floating,
        tips: args.tips.clone(),
        merge_fixed: args.merge_fixed,
        exact: args.exact,
    };
    match robotc_urdf::read(&text).and_then(|urdf| robotc_urdf::import(&urdf, &options)) {
        Ok(imported) => {
            for w in &imported.warnings {
                report(out, &shown, &text, w, ReportKind::Warning);
            }
            write(args.output.as_deref(), &imported.symo)?;
            Ok(ExitCode::SUCCESS)
        }
        Err(errors) => {
            for e in &errors {
                report(out, &shown, &text, e, ReportKind::Error);
            }
            eprintln!("{} error(s)", errors.len());
            Ok(ExitCode::FAILURE)
        }
    }
}

fn write(output: Option<&Path>, text: &str) -> Result<(), String> {
    match output {
        Some(path) => std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display())),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// An error or warning of the URDF: JSON (line, column) or an ariadne report on the word at
/// its position; one without a position (`--tip` names no link) is a plain message.
fn report(out: &Reporter, path: &str, text: &str, e: &UrdfError, kind: ReportKind<'_>) {
    let severity = if kind == ReportKind::Error { "error" } else { "warning" };
    if out.json {
        let at = (e.pos.line > 0).then(|| json!({"line": e.pos.line, "column": e.pos.col}));
        eprintln!("{}", json!({"file": path, "severity": severity, "message": e.message, "start": at, "hint": e.hint}));
        return;
    }
    if e.pos.line == 0 {
        match kind {
            ReportKind::Error => out.error_with_hint(&e.message, e.hint.as_deref()),
            _ => out.warning(&e.message, e.hint.as_deref()),
        }
        return;
    }
    let span = word_at(text, e.pos.line, e.pos.col);
    let color = if kind == ReportKind::Error { Color::Red } else { Color::Yellow };
    let mut builder = Report::build(kind, (path, span.clone()))
        .with_config(Config::new().with_index_type(IndexType::Byte).with_color(out.color))
        .with_message(&e.message)
        .with_label(
            Label::new((path, span)).with_message(e.message.split(": ").next().unwrap_or("")).with_color(color),
        );
    if let Some(hint) = &e.hint {
        builder = builder.with_help(hint);
    }
    let mut buffer = Vec::new();
    builder.finish().write((path, Source::from(text)), &mut buffer).expect("writing to a Vec cannot fail");
    eprint!("{}", String::from_utf8_lossy(&buffer));
}

/// The bytes of the word (up to white space, `>` or `/`) at a 1-based line and column (in
/// characters); the end of the text when the position is past it.
fn word_at(text: &str, line: u32, col: u32) -> std::ops::Range<usize> {
    let line_start = text.split_inclusive('\n').take(line as usize - 1).map(str::len).sum::<usize>();
    let rest = &text[line_start.min(text.len())..];
    let start = line_start + rest.char_indices().nth(col.saturating_sub(1) as usize).map_or(rest.len(), |(i, _)| i);
    let start = start.min(text.len());
    let len = text[start..].find(|c: char| c.is_whitespace() || c == '>' || c == '/').unwrap_or(text.len() - start);
    start..start + len.max(1).min(text.len() - start)
}
