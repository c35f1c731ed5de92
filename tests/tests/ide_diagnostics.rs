//! The language server's diagnostics are those of `robotc check`: for every bad-input
//! fixture (each kind of error, `tests/fixtures/bad`), every std robot and every example, the
//! IDE layer (`robotc_ide::Analysis::diagnostics`, on a file opened as an editor buffer)
//! reports exactly what the command-line pipeline (`Workspace::load` + `file_diagnostics`)
//! does: the same codes, spans, severities, messages, hints and related locations.

use std::path::{Path, PathBuf};

use robotc_db::{Workspace, queries};
use robotc_ide::AnalysisHost;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").canonicalize().unwrap()
}

fn symo_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "symo"))
        .collect();
    v.sort();
    v
}

#[test]
fn editor_diagnostics_equal_the_check_command() {
    let repo = repo();
    let mut files = symo_files(&repo.join("tests/fixtures/bad"));
    assert!(files.len() >= 100, "{} bad fixtures", files.len());
    files.extend(symo_files(&repo.join("std/robots")));
    files.extend(symo_files(&repo.join("examples")));
    let mut compared = 0;
    for path in files {
        let path = path.canonicalize().unwrap();
        let mut ws = Workspace::for_file(&path).unwrap();
        let file = ws.load(&path, "x").unwrap();
        let expected: Vec<_> = queries::file_diagnostics(&ws.db, file)
            .iter()
            .map(|d| {
                let labels: Vec<_> = d.labels.iter().map(|l| (l.span.clone(), l.message.clone())).collect();
                (d.code, d.severity, d.span.clone(), d.message.clone(), d.hint.clone(), labels)
            })
            .collect();
        let mut host = AnalysisHost::new(&ws.root);
        // the editor sends the decoded text (a Latin-1 file arrives as UTF-8)
        host.set_file_text(&path, file.text(&ws.db).clone());
        let got: Vec<_> = host
            .analysis()
            .diagnostics(&path)
            .unwrap()
            .into_iter()
            .map(|d| {
                let related: Vec<_> = d
                    .related
                    .iter()
                    .map(|r| {
                        assert_eq!(r.file, path, "related information stays in the file");
                        (r.range.clone(), r.message.clone())
                    })
                    .collect();
                (d.code, d.severity, d.range, d.message, d.hint, related)
            })
            .collect();
        assert_eq!(got, expected, "{}", path.display());
        compared += expected.len();
    }
    assert!(compared >= 100, "{compared} diagnostics compared");
}
