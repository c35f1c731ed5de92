//! Every robot of `std/` and `examples/` checks without any diagnostic and is formatted.

use std::path::{Path, PathBuf};

use robotc_db::{Workspace, queries};

fn symo_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            symo_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "symo") {
            out.push(path);
        }
    }
}

#[test]
fn std_and_examples_are_clean() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let mut files = Vec::new();
    symo_files(&root.join("std"), &mut files);
    symo_files(&root.join("examples"), &mut files);
    files.sort();
    assert!(files.len() >= 12, "{files:?}");
    let mut problems = Vec::new();
    let mut robots = 0;
    for path in &files {
        let mut ws = Workspace::for_file(path).unwrap();
        let file = ws.load(path, &path.display().to_string()).unwrap();
        let text = std::fs::read_to_string(path).unwrap();
        if robotc_syntax::fmt::format(&text).as_deref() != Some(text.as_str()) {
            problems.push(format!("{}: not in canonical format (run `robotc fmt`)", path.display()));
        }
        for d in queries::file_diagnostics(&ws.db, file) {
            problems.push(format!("{}: {} {}", path.display(), d.code, d.message));
        }
        for loc in queries::robots(&ws.db, file) {
            assert!(queries::robot_ir(&ws.db, loc).is_some());
            robots += 1;
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert!(robots >= 13, "{robots} robots");
}
