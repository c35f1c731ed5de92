//! A clone of the repository is all a user has: no tracked file may read or cite a path outside
//! it (the design folder that sits beside the repository on the developers' machines is not part
//! of a clone). `.ci/run` is the one exception: it documents where CI runs.
//!
//! The test lists the tracked files with `git ls-files` (or walks the tree when there is no git
//! checkout) and fails on any path to that folder, naming each file and line.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// The name of the folder beside the repository, spelled so that this file does not match itself.
fn outside() -> String {
    ["sha", "red"].concat()
}

/// Whether a line names a path into the folder beside the repository.
fn cites_outside(line: &str) -> bool {
    let dir = outside();
    line.contains(&format!("../{dir}"))
        || ["reference", "seeds", "design", "hooks"].iter().any(|sub| line.contains(&format!("{dir}/{sub}")))
}

fn tracked_files(root: &Path) -> Vec<PathBuf> {
    let git = Command::new("git").args(["ls-files", "-z"]).current_dir(root).output();
    match git {
        Ok(out) if out.status.success() && !out.stdout.is_empty() => out
            .stdout
            .split(|&b| b == 0)
            .filter(|p| !p.is_empty())
            .map(|p| root.join(String::from_utf8_lossy(p).as_ref()))
            .collect(),
        _ => {
            let mut files = Vec::new();
            walk(root, &mut files);
            files
        }
    }
}

fn walk(dir: &Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name();
        if matches!(name.to_str(), Some("target" | ".git" | "node_modules")) {
            continue;
        }
        if path.is_dir() {
            walk(&path, files);
        } else {
            files.push(path);
        }
    }
}

#[test]
fn no_tracked_file_reads_or_cites_a_path_outside_the_repository() {
    let root = repo();
    let files = tracked_files(&root);
    assert!(files.len() > 100, "found only {} files under {}", files.len(), root.display());
    let mut leaks = Vec::new();
    for file in &files {
        let relative = file.strip_prefix(&root).unwrap_or(file);
        if relative == Path::new(".ci/run") {
            continue;
        }
        let Ok(bytes) = std::fs::read(file) else { continue };
        let text = String::from_utf8_lossy(&bytes);
        for (i, line) in text.lines().enumerate() {
            if cites_outside(line) {
                leaks.push(format!("{}:{}: {}", relative.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(leaks.is_empty(), "copy the data into the repository and cite documents by title:\n{}", leaks.join("\n"));
}

#[test]
fn the_check_recognises_what_it_forbids() {
    let dir = outside();
    for bad in [format!("read ../{dir}/x.json"), format!("see {dir}/seeds/guide.txt"), format!("{dir}/reference/")] {
        assert!(cites_outside(&bad), "{bad}");
    }
    for fine in ["the state shared by every handler", "shared subexpressions", "tests/fixtures/pinocchio/"] {
        assert!(!cites_outside(fine), "{fine}");
    }
}
