//! Navigation, rename, outline, formatting and diagnostics, data-driven: every
//! `fixtures/nav/*.symo` names its request on a `// request:` line, marks the cursor with
//! `$0`, and the rendered answer is compared with its snapshot (`snapshots/`). Renames are
//! also applied and re-analysed: the new text must have no new diagnostic.

mod common;

use std::fmt::Write as _;

use common::{Fixture, fixtures, request};
use robotc_ide::DocumentSymbol;

fn outline(f: &Fixture, path: &std::path::Path, symbols: &[DocumentSymbol], depth: usize, out: &mut String) {
    for s in symbols {
        let detail = s.detail.as_deref().map(|d| format!(" — {d}")).unwrap_or_default();
        let _ = writeln!(
            out,
            "{}{} {}{detail} @ {}",
            "  ".repeat(depth),
            s.kind.label(),
            s.name,
            f.render_range(path, &s.focus_range)
        );
        outline(f, path, &s.children, depth + 1, out);
    }
}

fn run(text: &str) -> String {
    let f = Fixture::new(text);
    let a = f.analysis();
    let (name, args) = request(text);
    let mut out = String::new();
    match name.as_str() {
        "definition" => {
            let (path, offset) = f.cursor();
            match a.goto_definition(&path, offset).unwrap() {
                Some(t) => {
                    let _ =
                        writeln!(out, "{} {} at {}", t.kind.label(), t.name, f.render_range(&t.file, &t.focus_range));
                    let _ = writeln!(out, "declaration {}", f.render_range(&t.file, &t.full_range));
                }
                None => out.push_str("no definition\n"),
            }
        }
        "references" => {
            let (path, offset) = f.cursor();
            for r in a.references(&path, offset, true).unwrap() {
                let _ = writeln!(out, "{}", f.render_range(&r.file, &r.range));
            }
        }
        "rename" => {
            let (path, offset) = f.cursor();
            match a.prepare_rename(&path, offset).unwrap() {
                Ok(range) => {
                    let _ = writeln!(out, "prepare: {}", f.render_range(&path, &range));
                }
                Err(e) => {
                    let _ = writeln!(out, "prepare: refused: {e}");
                }
            }
            match a.rename(&path, offset, &args[0]).unwrap() {
                Ok(change) => {
                    for (file, edits) in &change.edits {
                        for e in edits {
                            let _ = writeln!(out, "edit {} -> `{}`", f.render_range(file, &e.range), e.new_text);
                        }
                    }
                    let before: Vec<Vec<&str>> = f
                        .files
                        .iter()
                        .map(|(file, _)| a.diagnostics(file).unwrap().iter().map(|d| d.code).collect())
                        .collect();
                    // a write to the host waits for its snapshots: drop it first
                    drop(a);
                    let mut f = f;
                    for (file, _) in &change.edits {
                        let new_text = change.apply(file, &f.text(file));
                        f.host.set_file_text(file, new_text);
                    }
                    // the renamed project is as valid as before
                    let after = f.analysis();
                    for ((file, _), before) in f.files.iter().zip(&before) {
                        let now: Vec<&str> = after.diagnostics(file).unwrap().iter().map(|d| d.code).collect();
                        assert_eq!(before, &now, "{}: the rename changed the diagnostics", f.name(file));
                    }
                    for (file, _) in &change.edits {
                        let _ = writeln!(out, "--- {} after", f.name(file));
                        out.push_str(&after.file_text(file).unwrap().unwrap_or_default());
                    }
                }
                Err(e) => {
                    let _ = writeln!(out, "refused: {e}");
                }
            }
        }
        "symbols" => {
            let path = f.main();
            outline(&f, &path, &a.document_symbols(&path).unwrap(), 0, &mut out);
        }
        "format" => {
            let path = f.main();
            match a.format(&path).unwrap() {
                Some(edit) => {
                    out.push_str(&edit.new_text);
                    // formatting the result again changes nothing
                    drop(a);
                    let mut f = f;
                    f.host.set_file_text(&path, edit.new_text.clone());
                    assert_eq!(f.analysis().format(&path).unwrap(), None, "formatting is idempotent");
                }
                None => out.push_str("already formatted\n"),
            }
        }
        "diagnostics" => {
            let path = f.main();
            for d in a.diagnostics(&path).unwrap() {
                let _ = writeln!(
                    out,
                    "{} {} {} {}",
                    d.severity.as_str(),
                    d.code,
                    f.render_range(&path, &d.range),
                    d.message
                );
                if let Some(h) = &d.hint {
                    let _ = writeln!(out, "  hint: {h}");
                }
                for r in &d.related {
                    let _ = writeln!(out, "  related: {} {}", f.render_range(&r.file, &r.range), r.message);
                }
                let _ = writeln!(out, "  docs: {}", d.doc_anchor());
            }
        }
        other => panic!("unknown request `{other}`"),
    }
    out
}

#[test]
fn navigation_fixtures() {
    let all = fixtures("tests/fixtures/nav");
    assert!(all.len() >= 15, "{} fixtures", all.len());
    for (name, text) in all {
        let rendered = run(&text);
        insta::assert_snapshot!(name, rendered);
    }
}
