//! The reader never panics and places every error inside the text, on damaged versions of the
//! real URDFs: every prefix (a truncated file), and every line deleted, doubled or cut in two.
//! (`fuzz/fuzz_targets/read_urdf.rs` does the same on arbitrary bytes.)

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

/// Reads `text`; panics (with `what`) if the reader panics or places an error outside it.
fn check(text: &str, what: &dyn Fn() -> String) {
    let result = catch_unwind(AssertUnwindSafe(|| robotc_urdf::read(text)));
    let Ok(result) = result else { panic!("the reader panicked on {}", what()) };
    let Err(errors) = result else { return };
    assert!(!errors.is_empty(), "no error and no model on {}", what());
    let lines: Vec<&str> = text.split('\n').collect();
    for e in &errors {
        let line = lines.get(e.pos.line as usize - 1).unwrap_or_else(|| panic!("{e:?} past the end of {}", what()));
        assert!(e.pos.line >= 1 && e.pos.col >= 1, "{e:?} on {}", what());
        assert!(e.pos.col as usize <= line.chars().count() + 1, "{e:?} past the end of its line on {}", what());
    }
    let mut sorted = errors.clone();
    sorted.sort_by_key(|e| e.pos);
    assert_eq!(sorted.iter().map(|e| e.pos).collect::<Vec<_>>(), errors.iter().map(|e| e.pos).collect::<Vec<_>>());
}

fn real_files() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf/real");
    let mut files: Vec<(String, String)> = std::fs::read_dir(&dir)
        .expect("real fixtures")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .map(|p| (p.display().to_string(), std::fs::read_to_string(&p).expect("readable")))
        .collect();
    files.sort();
    files
}

#[test]
fn every_prefix_of_a_real_urdf() {
    for (name, text) in real_files() {
        // Every character boundary of the first and last 300 bytes, every 7th in between.
        let len = text.len();
        let cuts = (0..=len).filter(|&i| text.is_char_boundary(i) && (i < 300 || len - i < 300 || i % 7 == 0));
        for cut in cuts {
            check(&text[..cut], &|| format!("{name} cut at byte {cut}"));
        }
    }
}

#[test]
fn every_line_deleted_doubled_or_cut() {
    for (name, text) in real_files() {
        let lines: Vec<&str> = text.split_inclusive('\n').collect();
        for i in 0..lines.len() {
            let without: String = lines.iter().enumerate().filter(|&(k, _)| k != i).map(|(_, l)| *l).collect();
            check(&without, &|| format!("{name} without line {}", i + 1));
            let doubled: String = lines[..=i].iter().chain(&lines[i..]).copied().collect();
            check(&doubled, &|| format!("{name} with line {} twice", i + 1));
            let line = lines[i];
            let mid = (0..=line.len() / 2).rev().find(|&m| line.is_char_boundary(m)).unwrap_or(0);
            let cut: String = lines[..i]
                .iter()
                .copied()
                .chain([&line[..mid], "\n", &line[mid..]])
                .chain(lines[i + 1..].iter().copied())
                .collect();
            check(&cut, &|| format!("{name} with line {} cut in two", i + 1));
        }
    }
}
