//! 1,000 random edits through `didChange` (UTF-16 positions), with requests along the way; the
//! final diagnostics equal what `robotc check` computes on the final text.

mod common;

use std::time::Instant;

use common::{Client, file_uri, temp_dir, utf16_pos};
use serde_json::{Value, json};

/// xorshift64: reproducible without a dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const SNIPPETS: &[&str] = &[
    "joint jz revolute on j1\n",
    "    joint j7 prismatic on j6 { r = 0.1 m }\n",
    "param L = 0.2 m\n",
    "{",
    "}",
    " = ",
    "alpha = pi / 2, ",
    "d = D3",
    "// Stäubli — ü\n",
    "/* 😀 */",
    "ü",
    "—",
    "𝛼",
    "\n",
    " ",
    "on base",
    "robot R2 { joint k1 revolute on base }\n",
    "use std::joints::spherical\n",
    "@#$%",
    "0.45 m",
    "deg",
    "\"",
    "/*",
    "\r\n",
];

fn floor_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn position(text: &str, offset: usize) -> Value {
    let (line, character) = utf16_pos(text, offset);
    json!({"line": line, "character": character})
}

fn ok_or_content_modified(what: &str, r: Result<Value, Value>) {
    if let Err(e) = r {
        assert_eq!(e["code"], -32801, "{what} failed: {e}");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn thousand_random_edits() {
    let started = Instant::now();
    let dir = temp_dir("random");
    let (mut c, _) = Client::start(&dir, &["utf-16"], Value::Null).await;
    let path = dir.join("rx90.symo");
    let mut text = std::fs::read_to_string(common::repo().join("std/robots/rx90.symo")).unwrap();
    std::fs::write(&path, &text).unwrap();
    let uri = file_uri(&path);
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
    )
    .await;
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let mut version = 1;
    for i in 1..=1000 {
        let a = floor_boundary(&text, rng.below(text.len() + 1));
        let (range, new) = match rng.below(10) {
            // insertions
            0..=4 => (a..a, SNIPPETS[rng.below(SNIPPETS.len())].to_string()),
            // deletions (more of them once the text grows)
            5..=7 => {
                let len = if text.len() > 2000 { 1 + rng.below(200) } else { 1 + rng.below(12) };
                (a..floor_boundary(&text, a + len), String::new())
            }
            // replacements
            _ => (a..floor_boundary(&text, a + 1 + rng.below(6)), SNIPPETS[rng.below(SNIPPETS.len())].to_string()),
        };
        let change =
            json!({"range": {"start": position(&text, range.start), "end": position(&text, range.end)}, "text": new});
        text.replace_range(range, &new);
        version += 1;
        c.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [change]}),
        )
        .await;
        if i % 50 == 0 {
            let at = position(&text, floor_boundary(&text, rng.below(text.len() + 1)));
            let doc = json!({"uri": uri});
            let tdp = json!({"textDocument": doc, "position": at});
            ok_or_content_modified("hover", c.request("textDocument/hover", tdp.clone()).await);
            ok_or_content_modified("completion", c.request("textDocument/completion", tdp).await);
            ok_or_content_modified(
                "semanticTokens",
                c.request("textDocument/semanticTokens/full", json!({"textDocument": doc})).await,
            );
            ok_or_content_modified(
                "documentSymbol",
                c.request("textDocument/documentSymbol", json!({"textDocument": doc})).await,
            );
        }
    }
    let server_text = c.request("robotc/debugText", json!({"uri": uri})).await.unwrap();
    assert_eq!(server_text, json!(text));

    let published = c.diagnostics_for(&uri, version).await;
    let mut got: Vec<(String, Value)> =
        published.iter().map(|d| (d["code"].as_str().unwrap().to_string(), d["range"].clone())).collect();

    // what `robotc check` reports on the final text
    let mut ws = robotc_db::Workspace::with_root(&dir);
    let file = ws.set_text(&path, text.clone());
    let mut expected: Vec<(String, Value)> = robotc_db::queries::file_diagnostics(&ws.db, file)
        .iter()
        .map(|d| (d.code.to_string(), common::range_json(&text, d.span.clone(), true)))
        .collect();
    let key = |v: &(String, Value)| format!("{} {}", v.0, v.1);
    got.sort_by_key(key);
    expected.sort_by_key(key);
    assert_eq!(got, expected);
    let elapsed = started.elapsed();
    eprintln!("1000 edits, final text {} bytes, {} diagnostics, {elapsed:?}", text.len(), got.len());
    assert!(elapsed.as_secs() < 60, "too slow: {elapsed:?}");
}
