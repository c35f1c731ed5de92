//! Rendering of diagnostics: ariadne reports for people, JSON for tools.
//!
//! The lines of a file are found once for all its diagnostics ([`FileText`]): a file with
//! thousands of diagnostics costs the size of the file once, not once per diagnostic.

use std::cell::OnceCell;

use ariadne::{Color, Config, IndexType, Label, Report, ReportKind, Source};
use robotc_syntax::{Diagnostic, LineIndex, Severity};
use serde_json::{Value, json};

/// The page of the diagnostic codes; every code has an anchor there (`#e0301`).
const DOCS: &str = "docs/language.md";

/// A source file to render diagnostics of: its path as shown, its text, and its lines, found
/// on first use (ariadne's for the reports, a [`LineIndex`] for JSON).
pub struct FileText<'a> {
    path: &'a str,
    text: &'a str,
    source: OnceCell<Source<&'a str>>,
    index: OnceCell<LineIndex>,
}

impl<'a> FileText<'a> {
    pub fn new(path: &'a str, text: &'a str) -> Self {
        FileText { path, text, source: OnceCell::new(), index: OnceCell::new() }
    }

    /// One diagnostic as an ariadne report.
    pub fn report(&self, d: &Diagnostic, color: bool) -> String {
        let (path, text) = (self.path, self.text);
        let kind = match d.severity {
            Severity::Error => ReportKind::Error,
            Severity::Warning => ReportKind::Warning,
            Severity::Hint => ReportKind::Advice,
        };
        let clamp =
            |r: &std::ops::Range<usize>| r.start.min(text.len())..r.end.min(text.len()).max(r.start.min(text.len()));
        let primary = clamp(&d.span);
        let main_color = match d.severity {
            Severity::Error => Color::Red,
            Severity::Warning => Color::Yellow,
            Severity::Hint => Color::Cyan,
        };
        let mut builder = Report::build(kind, (path, primary.clone()))
            .with_config(Config::new().with_index_type(IndexType::Byte).with_color(color))
            .with_code(d.code)
            .with_message(&d.message)
            .with_label(Label::new((path, primary)).with_message(short(&d.message)).with_color(main_color));
        for label in &d.labels {
            builder = builder.with_label(
                Label::new((path, clamp(&label.span))).with_message(&label.message).with_color(Color::Blue),
            );
        }
        if let Some(hint) = &d.hint {
            builder = builder.with_help(hint);
        }
        builder = builder.with_note(format!("see {DOCS}#{}", d.code.to_ascii_lowercase()));
        let source = self.source.get_or_init(|| Source::from(text));
        let mut out = Vec::new();
        builder.finish().write((path, source), &mut out).expect("writing to a Vec cannot fail");
        String::from_utf8_lossy(&out).into_owned()
    }

    /// One diagnostic as JSON, with 1-based lines and columns.
    pub fn json(&self, d: &Diagnostic) -> Value {
        let index = self.index.get_or_init(|| LineIndex::new(self.text));
        let position = |offset: usize| {
            let lc = index.line_col(offset);
            json!({"line": lc.line + 1, "column": lc.col + 1})
        };
        json!({
            "file": self.path,
            "code": d.code,
            "severity": d.severity.as_str(),
            "message": d.message,
            "span": {"start": d.span.start, "end": d.span.end},
            "start": position(d.span.start),
            "end": position(d.span.end),
            "hint": d.hint,
            "labels": d.labels.iter().map(|l| json!({"span": {"start": l.span.start, "end": l.span.end}, "message": l.message})).collect::<Vec<_>>(),
        })
    }
}

/// One diagnostic as an ariadne report (for several of a file, use one [`FileText`]).
pub fn report(path: &str, text: &str, d: &Diagnostic, color: bool) -> String {
    FileText::new(path, text).report(d, color)
}

/// The first clause of a message, for the label under the code.
fn short(message: &str) -> &str {
    message.split(": ").next().unwrap_or(message)
}

/// An error at a byte range of a file that is not a robot description (the manifest
/// `robotc.toml`): an ariadne report with the file, line and column.
pub fn manifest_error(
    path: &str,
    text: &str,
    span: std::ops::Range<usize>,
    message: &str,
    help: Option<&str>,
    color: bool,
) -> String {
    let start = span.start.min(text.len());
    let span = start..span.end.clamp(start, text.len());
    let mut builder = Report::build(ReportKind::Error, (path, span.clone()))
        .with_config(Config::new().with_index_type(IndexType::Byte).with_color(color))
        .with_message(message)
        .with_label(Label::new((path, span)).with_message(short(message)).with_color(Color::Red));
    if let Some(help) = help {
        builder = builder.with_help(help);
    }
    let mut out = Vec::new();
    builder.finish().write((path, Source::from(text)), &mut out).expect("writing to a Vec cannot fail");
    String::from_utf8_lossy(&out).into_owned()
}
