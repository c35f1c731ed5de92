//! Latency of the server on rx90, sr400 and a generated 200-link tree:
//!
//! - the IDE work (no debounce): an edit applied through the session then the diagnostics of
//!   every open document in LSP terms, and a hover (criterion); an edit then the robot's hover,
//!   whose models and inverse geometric model summary are rebuilt (median of 11);
//! - the whole path as a client sees it: a `didChange` sent to the in-process server until its
//!   `publishDiagnostics` for that version arrives (debounce included), median of 31 edits.
//!
//! Prints the medians; targets < 15 ms (small robots), < 150 ms (200 links).

#[path = "../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::Criterion;
use robotc_lsp::convert::Text;
use robotc_lsp::session::Session;
use tower_lsp_server::ls_types::{Position, TextDocumentContentChangeEvent, Uri};

fn tree(links: usize) -> String {
    let mut s = String::from("robot Tree {\n    param L = 0.1 m\n    joint j1 revolute on base { d = L }\n");
    for k in 2..=links {
        s.push_str(&format!("    joint j{k} revolute on j{} {{ d = 0.1 m, alpha = pi / 2 }}\n", k / 2));
    }
    s.push_str("    link j3 { mass = 1 kg }\n    link j10 massless\n}\n");
    s
}

struct Case {
    name: &'static str,
    session: Session,
    path: PathBuf,
    version: i32,
    /// Where the edit goes: a digit toggled between 4 and 5 (a value change, same length).
    edit_at: usize,
    hover_at: Position,
    /// On the robot's name: its hover builds the models and the inverse geometric model's
    /// summary (tracked queries, rebuilt after an edit).
    robot_at: Position,
}

impl Case {
    fn new(name: &'static str, dir: &Path, text: String, digit_after: &str, hover_on: &str) -> Case {
        let path = dir.join(format!("{name}.symo"));
        std::fs::write(&path, &text).unwrap();
        let path = path.canonicalize().unwrap();
        let mut session = Session::new(dir);
        session.open(path.clone(), Uri::from_file_path(&path).unwrap(), 1, text.clone());
        let edit_at = text.find(digit_after).expect("edit site") + digit_after.len();
        assert_eq!(&text[edit_at..edit_at + 1], "4", "{name}: the edit toggles a 4");
        let t = Text::new(text.clone());
        let hover_at = t.position(session.encoding, text.find(hover_on).expect("hover site") + 3);
        let robot_at = t.position(session.encoding, text.find("robot ").expect("a robot") + "robot ".len() + 1);
        Case { name, session, path, version: 1, edit_at, hover_at, robot_at }
    }

    /// didChange + the diagnostics publication's work.
    fn edit_to_diagnostics(&mut self) -> usize {
        self.version += 1;
        let doc = &self.session.docs[&self.path];
        let old = &doc.text.text[self.edit_at..self.edit_at + 1];
        let new = if old == "4" { "5" } else { "4" };
        let range = doc.text.range(self.session.encoding, self.edit_at..self.edit_at + 1);
        let change = TextDocumentContentChangeEvent { range: Some(range), range_length: None, text: new.to_string() };
        let path = self.path.clone();
        assert!(self.session.change(&path, self.version, vec![change]));
        let snap = self.session.snapshot();
        let all = robotc_lsp::diagnostics::all_open(&snap).expect("not cancelled");
        all.iter().map(|(_, _, d)| d.len()).sum()
    }

    fn hover(&self) -> bool {
        self.hover_at(self.hover_at)
    }

    fn hover_at(&self, at: Position) -> bool {
        let snap = self.session.snapshot();
        robotc_lsp::features::hover(&snap, &self.path, at).expect("not cancelled").is_some()
    }

    /// An edit, then the robot's hover: its models and inverse geometric model rebuilt.
    fn edit_to_robot_hover(&mut self) -> bool {
        self.edit_to_diagnostics();
        self.hover_at(self.robot_at)
    }
}

fn median(mut f: impl FnMut(), n: usize) -> Duration {
    let mut times: Vec<Duration> = (0..n)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .collect();
    times.sort();
    times[n / 2]
}

/// The median time from a `didChange` to the `publishDiagnostics` of its version, through the
/// in-process server (debounce included).
fn published_latency(dir: &Path, name: &str, text: &str, edit_at: usize) -> Duration {
    use serde_json::json;
    let rt = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
    rt.block_on(async {
        let path = dir.join(format!("{name}-e2e.symo"));
        std::fs::write(&path, text).unwrap();
        let uri = common::file_uri(&path);
        let (mut c, _) = common::Client::start(dir, &["utf-8"], serde_json::Value::Null).await;
        c.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
        )
        .await;
        c.diagnostics_for(&uri, 1).await;
        let line = text[..edit_at].matches('\n').count();
        let col = edit_at - text[..edit_at].rfind('\n').map(|i| i + 1).unwrap_or(0);
        let mut times = Vec::new();
        for version in 2..33 {
            let digit = if version % 2 == 0 { "5" } else { "4" };
            let t = Instant::now();
            c.notify(
                "textDocument/didChange",
                json!({"textDocument": {"uri": uri, "version": version},
                       "contentChanges": [{"range": {"start": {"line": line, "character": col},
                                                     "end": {"line": line, "character": col + 1}},
                                           "text": digit}]}),
            )
            .await;
            c.diagnostics_for(&uri, version).await;
            times.push(t.elapsed());
        }
        times.sort();
        times[times.len() / 2]
    })
}

fn main() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let dir = std::env::temp_dir().join(format!("robotc-lsp-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dir = dir.canonicalize().unwrap();
    let read = |p: &str| std::fs::read_to_string(repo.join(p)).unwrap();
    let rx90 = read("std/robots/rx90.symo");
    let mut cases = [
        Case::new("rx90", &dir, rx90, "param D3 = 0.", "on j2"),
        Case::new(
            "sr400",
            &dir,
            read("std/robots/sr400.symo").replacen("on j4 { alpha = pi / 2 }", "on j4 { alpha = pi / 4 }", 1),
            "on j4 { alpha = pi / ",
            "on j3",
        ),
        Case::new("tree200", &dir, tree(200).replacen("d = 0.1 m", "d = 0.4 m", 1), "d = 0.", "on j50"),
    ];
    let mut criterion = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    for case in &mut cases {
        let name = case.name;
        criterion.bench_function(&format!("edit_to_diagnostics/{name}"), |b| b.iter(|| case.edit_to_diagnostics()));
        criterion.bench_function(&format!("hover/{name}"), |b| b.iter(|| case.hover()));
    }
    println!();
    for case in &mut cases {
        let edit = median(|| _ = case.edit_to_diagnostics(), 31);
        let hover = median(|| _ = case.hover(), 31);
        let robot = median(|| _ = case.edit_to_robot_hover(), 11);
        println!(
            "median {:8}: edit→diagnostics {:7.3} ms, hover {:7.3} ms (hover content: {}), \
             edit→robot hover (models and IGM rebuilt) {:8.3} ms",
            case.name,
            edit.as_secs_f64() * 1e3,
            hover.as_secs_f64() * 1e3,
            case.hover(),
            robot.as_secs_f64() * 1e3
        );
    }
    println!("debounce: {} ms", robotc_lsp::diagnostics::DEBOUNCE.as_millis());
    for case in &cases {
        let text = case.session.docs[&case.path].text.text.to_string();
        let latency = published_latency(&dir, case.name, &text, case.edit_at);
        println!("median {:8}: didChange → publishDiagnostics {:7.3} ms", case.name, latency.as_secs_f64() * 1e3);
    }
    criterion.final_summary();
    let _ = std::fs::remove_dir_all(&dir);
}
