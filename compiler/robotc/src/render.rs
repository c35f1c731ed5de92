//! Rendering of diagnostics: ariadne reports for people, JSON for tools.

use ariadne::{Color, Config, IndexType, Label, Report, ReportKind, Source};
use robotc_syntax::{Diagnostic, LineIndex, Severity};
use serde_json::{Value, json};

/// The page of the diagnostic codes; every code has an anchor there (`#e0301`).
const DOCS: &str = "docs/language.md";

/// One diagnostic as an ariadne report.
pub fn report(path: &str, text: &str, d: &Diagnostic, color: bool) -> String {
    let kind = match d.severity {
        Severity::Error => ReportKind::Error,
        Severity::Warning => ReportKind::Warning,
        Severity::Hint => ReportKind::Advice,
    };
    let clamp =
        |r: &std::ops::Range<usize>| r.start.min(text.len())..r.end.min(text.len()).max(r.start.min(text.len()));
    let (offset, first_line, text) = window(text, std::iter::once(&d.span).chain(d.labels.iter().map(|l| &l.span)));
    let clamp = |r: &std::ops::Range<usize>| {
        let r = clamp(r);
        let shift = |i: usize| i.saturating_sub(offset).min(text.len()) + first_line;
        shift(r.start)..shift(r.end)
    };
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
        builder = builder
            .with_label(Label::new((path, clamp(&label.span))).with_message(&label.message).with_color(Color::Blue));
    }
    if let Some(hint) = &d.hint {
        builder = builder.with_help(hint);
    }
    builder = builder.with_note(format!("see {DOCS}#{}", d.code.to_ascii_lowercase()));
    let mut out = Vec::new();
    // ariadne 0.6 numbers the lines of the margin from its source's start (its display offset
    // is applied to the header only), so the lines before the window are given as empty lines
    let source = Source::from(format!("{}{text}", "\n".repeat(first_line)));
    builder.finish().write((path, source), &mut out).expect("writing to a Vec cannot fail");
    String::from_utf8_lossy(&out).into_owned()
}

/// The whole lines of `text` that `spans` touch: their byte offset, the 0-based number of the
/// first, and the text. ariadne splits its whole source into lines for every report, so a
/// report on a large file (or one of many) reads only the lines it shows (and as many bytes as
/// there are lines before them).
fn window<'t, 's>(text: &'t str, spans: impl Iterator<Item = &'s std::ops::Range<usize>>) -> (usize, usize, &'t str) {
    let (mut start, mut end) = (text.len(), 0);
    for span in spans {
        start = start.min(span.start);
        end = end.max(span.end);
    }
    let (start, end) = (start.min(text.len()), end.clamp(start.min(text.len()), text.len()));
    let from = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let to = text[end..].find('\n').map_or(text.len(), |i| end + i + 1);
    let line = text.as_bytes()[..from].iter().filter(|&&b| b == b'\n').count();
    (from, line, &text[from..to])
}

/// The first clause of a message, for the label under the code.
fn short(message: &str) -> &str {
    message.split(": ").next().unwrap_or(message)
}

/// One diagnostic as JSON, with 1-based lines and columns.
pub fn json(path: &str, text: &str, d: &Diagnostic) -> Value {
    let index = LineIndex::new(text);
    let position = |offset: usize| {
        let lc = index.line_col(offset);
        json!({"line": lc.line + 1, "column": lc.col + 1})
    };
    json!({
        "file": path,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A report shows only the lines of its spans, numbered as in the whole file.
    #[test]
    fn a_report_numbers_the_lines_of_its_window_as_in_the_file() {
        let text = "robot R {\n    joint j1 revolute on base\n    joint j2 revolute on j9\n}\n// after\n";
        let start = text.find("j9").unwrap();
        let d = Diagnostic::error("E0101", start..start + 2, "unknown joint `j9`").with_label(10..15, "here");
        let out = report("f.symo", text, &d, false);
        assert!(out.contains("f.symo:3:26"), "{out}");
        assert!(out.contains(" 3 │     joint j2 revolute on j9"), "{out}");
        assert!(out.contains(" 2 │     joint j1"), "{out}");
        assert!(!out.contains("robot R") && !out.contains("after"), "{out}");
        assert_eq!(
            window(text, std::iter::once(&(start..start + 2))),
            (text.find("    joint j2").unwrap(), 2, "    joint j2 revolute on j9\n")
        );
    }
}
