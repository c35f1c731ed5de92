//! The fixture harness of the IDE tests.
//!
//! A fixture is one text holding one or more files, each introduced by a `//- /path` line
//! (rust-analyzer style; a text without one is the single file `/main.symo`). One file holds
//! the cursor marker `$0`. The files are written into a fresh temporary directory (the
//! project root) and opened in an [`AnalysisHost`]; positions are rendered `path:line:col`
//! (1-based) with the text of the range, so snapshots read like an editor's view.

#![allow(dead_code)]

use std::ops::Range;
use std::path::{Path, PathBuf};

use robotc_ide::{Analysis, AnalysisHost};

/// A fixture opened in a host.
pub struct Fixture {
    pub root: PathBuf,
    pub host: AnalysisHost,
    /// (path, text) of every file, in fixture order.
    pub files: Vec<(PathBuf, String)>,
    /// The file and byte offset of `$0`, if any.
    pub cursor: Option<(PathBuf, usize)>,
}

impl Fixture {
    pub fn new(text: &str) -> Fixture {
        static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let root = std::env::temp_dir().join(format!("robotc-ide-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).unwrap();
        let root = root.canonicalize().unwrap();
        let mut parts: Vec<(String, String)> = Vec::new();
        if !text.trim_start().starts_with("//- ") {
            parts.push(("/main.symo".into(), text.to_string()));
        } else {
            for chunk in text.split("//- ").filter(|c| !c.trim().is_empty()) {
                let (path, body) = chunk.split_once('\n').unwrap_or((chunk, ""));
                parts.push((path.trim().to_string(), body.to_string()));
            }
        }
        let mut files = Vec::new();
        let mut cursor = None;
        for (rel, body) in parts {
            let path = root.join(rel.trim_start_matches('/'));
            let body = match body.find("$0") {
                Some(i) => {
                    cursor = Some((path.clone(), i));
                    body.replacen("$0", "", 1)
                }
                None => body,
            };
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &body).unwrap();
            files.push((path, body));
        }
        let mut host = AnalysisHost::new(&root);
        for (path, body) in &files {
            host.set_file_text(path, body.clone());
        }
        Fixture { root, host, files, cursor }
    }

    pub fn analysis(&self) -> Analysis {
        self.host.analysis()
    }

    /// The file and offset of `$0`.
    pub fn cursor(&self) -> (PathBuf, usize) {
        self.cursor.clone().expect("the fixture has no $0")
    }

    /// The first file (the one requests without a cursor are about).
    pub fn main(&self) -> PathBuf {
        self.files[0].0.clone()
    }

    /// The text of a file: a fixture file, or a std module.
    pub fn text(&self, path: &Path) -> String {
        if let Some((_, t)) = self.files.iter().find(|(p, _)| p == path) {
            return t.clone();
        }
        self.analysis().std_text(path).unwrap_or_default()
    }

    /// `path` relative to the fixture root (`/lib/x.symo`), or as is (`<std>/joints.symo`).
    pub fn name(&self, path: &Path) -> String {
        match path.strip_prefix(&self.root) {
            Ok(rel) => format!("/{}", rel.display()),
            Err(_) => path.display().to_string(),
        }
    }

    /// `path:line:col-line:col `text``, 1-based lines and columns (columns in characters).
    pub fn render_range(&self, path: &Path, range: &Range<usize>) -> String {
        let text = self.text(path);
        let lc = |offset: usize| {
            let before = &text[..offset.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
            format!("{line}:{col}")
        };
        let snippet = text.get(range.clone()).unwrap_or("").replace('\n', "⏎");
        let snippet: String = snippet.chars().take(60).collect();
        format!("{}:{}-{} `{}`", self.name(path), lc(range.start), lc(range.end), snippet)
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
    }
}

/// Every fixture file of `dir` (relative to the crate), sorted: `(name, text)`.
pub fn fixtures(dir: &str) -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "symo"))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap()))
        .collect();
    out.sort();
    out
}

/// The request line of a fixture: its first line, `// request: NAME ARGS…`.
pub fn request(text: &str) -> (String, Vec<String>) {
    let first = text.lines().find(|l| l.contains("request:")).expect("a `// request:` line");
    let mut words = first.split_once("request:").unwrap().1.split_whitespace().map(str::to_string);
    let name = words.next().expect("a request name");
    (name, words.collect())
}
