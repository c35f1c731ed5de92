//! Any bytes, as lossy UTF-8 text, through the parser, the formatter, the pure semantic
//! pipeline and the whole database pipeline (`file_diagnostics`, then `robot_ir` of every
//! robot). Fails on a panic, or on a diagnostic span outside the text or off a char boundary.

#![no_main]

use std::collections::HashMap;

use libfuzzer_sys::fuzz_target;
use robotc_db::{RootDatabase, SourceFile, queries};
use robotc_sema::JointTypeDef;
use robotc_syntax::ast::Item;
use robotc_syntax::{Diagnostic, Span};

fn check_span(text: &str, span: &Span, code: &str) {
    assert!(
        span.start <= span.end && span.end <= text.len(),
        "{code}: span {span:?} outside the text ({} bytes)",
        text.len()
    );
    assert!(
        text.is_char_boundary(span.start) && text.is_char_boundary(span.end),
        "{code}: span {span:?} off a char boundary"
    );
}

fn check_spans(text: &str, diagnostics: &[Diagnostic]) {
    for d in diagnostics {
        check_span(text, &d.span, d.code);
        for label in &d.labels {
            check_span(text, &label.span, d.code);
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let text: &str = &text;

    let (file, diagnostics) = robotc_syntax::parse(text);
    check_spans(text, &diagnostics);
    let _ = robotc_syntax::fmt::format(text);

    // The pure pipeline on the whole file's tree (spans relative to the file).
    let no_types: HashMap<String, JointTypeDef> = HashMap::new();
    for item in &file.items {
        if let Item::Robot(robot) = item {
            let analysis = robotc_sema::analyze_robot(robot, &no_types);
            check_spans(text, &analysis.diagnostics);
        }
    }

    // The database pipeline (with the std modules, so `use std::joints::…` resolves).
    let db = RootDatabase::new();
    let source = SourceFile::new(&db, "fuzz.symo".to_string(), String::new(), text.to_string());
    check_spans(text, queries::file_diagnostics(&db, source));
    for loc in queries::robots(&db, source) {
        let _ = queries::robot_ir(&db, loc);
    }
});
