//! End to end: the real `robotc-lsp` binary over stdio, JSON-RPC with Content-Length framing,
//! positions in UTF-16 (the client offers nothing else).

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::str::FromStr;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use serde_json::{Value, json};
use tower_lsp_server::ls_types::Uri;

const TIMEOUT: Duration = Duration::from_secs(30);

struct Lsp {
    child: Child,
    stdin: ChildStdin,
    rx: mpsc::Receiver<Value>,
    /// Notifications received while waiting for a response.
    pending: Vec<Value>,
    next_id: i64,
}

fn read_message(reader: &mut impl BufRead) -> Option<Value> {
    let mut length = None;
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix("Content-Length:") {
            length = v.trim().parse::<usize>().ok();
        }
    }
    let mut body = vec![0; length?];
    reader.read_exact(&mut body).ok()?;
    serde_json::from_slice(&body).ok()
}

impl Lsp {
    fn spawn() -> Lsp {
        let mut child = Command::new(env!("CARGO_BIN_EXE_robotc-lsp"))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("spawn robotc-lsp");
        let stdin = child.stdin.take().unwrap();
        let stdout = child.stdout.take().unwrap();
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            while let Some(msg) = read_message(&mut reader) {
                if tx.send(msg).is_err() {
                    break;
                }
            }
        });
        Lsp { child, stdin, rx, pending: Vec::new(), next_id: 1 }
    }

    fn send(&mut self, msg: Value) {
        let body = serde_json::to_string(&msg).unwrap();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
        self.stdin.flush().unwrap();
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// Sends a request and waits for its response (the whole message: `result` or `error`).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let msg = self.rx.recv_timeout(left).unwrap_or_else(|_| panic!("no response to {method} in time"));
            if msg.get("id") == Some(&json!(id)) && msg.get("method").is_none() {
                return msg;
            }
            self.pending.push(msg);
        }
    }

    /// The next notification satisfying `pred` (earlier ones are kept in order in `seen`).
    fn wait_notification(&mut self, seen: &mut Vec<Value>, pred: impl Fn(&Value) -> bool) -> Value {
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let msg = if self.pending.is_empty() {
                let left = deadline.saturating_duration_since(Instant::now());
                self.rx.recv_timeout(left).expect("no notification in time")
            } else {
                self.pending.remove(0)
            };
            seen.push(msg.clone());
            if pred(&msg) {
                return msg;
            }
        }
    }

    /// Every message that arrives within `d`.
    fn drain(&mut self, d: Duration) -> Vec<Value> {
        let mut out = std::mem::take(&mut self.pending);
        let deadline = Instant::now() + d;
        while let Ok(msg) = self.rx.recv_timeout(deadline.saturating_duration_since(Instant::now())) {
            out.push(msg);
        }
        out
    }
}

/// The UTF-16 position of a byte offset.
fn pos(text: &str, offset: usize) -> Value {
    let before = &text[..offset];
    let line = before.matches('\n').count();
    let start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    json!({"line": line, "character": before[start..].encode_utf16().count()})
}

/// Applies `range → new` to the local text and gives the LSP change (UTF-16 positions).
fn edit(text: &mut String, range: std::ops::Range<usize>, new: &str) -> Value {
    let change = json!({"range": {"start": pos(text, range.start), "end": pos(text, range.end)}, "text": new});
    text.replace_range(range, new);
    change
}

fn is_diagnostics(msg: &Value, uri: &str) -> bool {
    msg["method"] == "textDocument/publishDiagnostics" && msg["params"]["uri"] == uri
}

#[test]
fn stdio_session_in_utf16() {
    let dir = std::env::temp_dir().join(format!("robotc-lsp-e2e-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let dir = dir.canonicalize().unwrap();
    let file = dir.join("rx90.symo");
    let mut text = "// Stäubli RX-90 — ü\n\
                    robot RX90 {\n    \
                    joint   j1 revolute on base\n    \
                    joint j2 revolute on j1 { alpha = 90 deg }\n    \
                    /* Stäubli — ü */ joint j3 revolute on jX { d = 0.45 m }\n\
                    }\n"
    .to_string();
    std::fs::write(&file, &text).unwrap();
    let uri = tower_lsp_server::ls_types::Uri::from_file_path(&file).unwrap().as_str().to_string();

    let mut lsp = Lsp::spawn();
    let init = lsp.request(
        "initialize",
        json!({
            "processId": null,
            "rootUri": tower_lsp_server::ls_types::Uri::from_file_path(&dir).unwrap().as_str(),
            "capabilities": {"general": {"positionEncodings": ["utf-16"]}},
        }),
    );
    assert_eq!(init["result"]["capabilities"]["positionEncoding"], "utf-16", "{init}");
    lsp.notify("initialized", json!({}));
    lsp.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
    );

    // the diagnostic's UTF-16 range points exactly at `jX`, after non-ASCII text on its line
    let mut seen = Vec::new();
    let first = lsp.wait_notification(&mut seen, |m| is_diagnostics(m, &uri));
    assert_eq!(first["params"]["version"], 1);
    let diags = first["params"]["diagnostics"].as_array().unwrap();
    assert_eq!(diags.len(), 1, "{first}");
    let d = &diags[0];
    assert_eq!(d["code"], "E0101");
    assert_eq!(d["source"], "robotc");
    assert!(d["message"].as_str().unwrap().contains("\nhelp: "), "{d}");
    let bad = text.find("jX").unwrap();
    assert_eq!(d["range"]["start"], json!({"line": 4, "character": 43}));
    assert_eq!(d["range"]["start"], pos(&text, bad));
    assert_eq!(d["range"]["end"], pos(&text, bad + 2));
    // the link opens the server's own copy of the page, at an anchor the page has
    let href = d["codeDescription"]["href"].as_str().unwrap();
    assert!(href.ends_with("language.md#e0101"), "{d}");
    let page = Uri::from_str(href.split('#').next().unwrap()).unwrap().to_file_path().unwrap().into_owned();
    assert!(!page.starts_with(concat!(env!("CARGO_MANIFEST_DIR"), "/..")), "{}", page.display());
    assert!(std::fs::read_to_string(&page).unwrap().contains("id=\"e0101\""), "{}", page.display());

    // hover: a valid response (content may be empty until hover lands)
    let j1 = text.find("on j1").unwrap() + 3;
    let hover = lsp.request("textDocument/hover", json!({"textDocument": {"uri": uri}, "position": pos(&text, j1)}));
    assert!(hover.get("result").is_some() && hover.get("error").is_none(), "{hover}");

    // incremental edits, sent without waiting: fix, break, fix, break, fix, add non-ASCII
    let mut version = 1;
    let mut send = |lsp: &mut Lsp, text: &mut String, range: std::ops::Range<usize>, new: &str| {
        version += 1;
        let change = edit(text, range, new);
        lsp.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [change]}),
        );
        version
    };
    let at = text.find("jX").unwrap();
    send(&mut lsp, &mut text, at..at + 2, "j2");
    let end = text.rfind('}').unwrap();
    send(&mut lsp, &mut text, end..end, "    joint j4 revolute on j9\n");
    let at = text.find("j9").unwrap();
    send(&mut lsp, &mut text, at..at + 2, "j3");
    let at = text.find("d = 0.45 m").unwrap();
    send(&mut lsp, &mut text, at..at, "= = ");
    send(&mut lsp, &mut text, at..at + 4, "");
    let eol = text.find('\n').unwrap();
    let last = send(&mut lsp, &mut text, eol..eol, " 😀 ok");

    let mut seen = Vec::new();
    let final_diags = lsp.wait_notification(&mut seen, |m| is_diagnostics(m, &uri) && m["params"]["version"] == last);
    assert_eq!(final_diags["params"]["diagnostics"], json!([]), "{final_diags}");
    // nothing older is published after the final version
    seen.extend(lsp.drain(Duration::from_millis(400)));
    let last_published = seen.iter().rev().find(|m| is_diagnostics(m, &uri)).unwrap();
    assert_eq!(last_published["params"]["version"], last, "{seen:?}");

    // the server's text is the client's: definition of `j2` in `joint j3 revolute on j2`
    let j3 = text.find("joint j3").unwrap();
    let antecedent = j3 + text[j3..].find("on j2").unwrap() + 3;
    let def = lsp
        .request("textDocument/definition", json!({"textDocument": {"uri": uri}, "position": pos(&text, antecedent)}));
    let decl_line = text[..text.find("joint j2").unwrap()].matches('\n').count();
    let loc = &def["result"];
    assert_eq!(loc["uri"], uri, "{def}");
    assert_eq!(loc["range"]["start"]["line"], decl_line, "{def}");

    // formatting: one edit (the text has extra spaces)
    let fmt = lsp.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": 4, "insertSpaces": true}}),
    );
    let edits = fmt["result"].as_array().unwrap_or_else(|| panic!("{fmt}"));
    assert_eq!(edits.len(), 1, "{fmt}");
    assert!(edits[0]["newText"].as_str().unwrap().contains("joint j1 revolute on base"));

    // every other feature, over the same stdio session, on the final text
    let doc = json!({"uri": uri});
    let at = |needle: &str, plus: usize| pos(&text, text.find(needle).unwrap_or_else(|| panic!("{needle}")) + plus);
    let result = |lsp: &mut Lsp, method: &str, params: Value| -> Value {
        let r = lsp.request(method, params);
        assert!(r.get("error").is_none(), "{method}: {r}");
        r["result"].clone()
    };
    let hover = result(&mut lsp, "textDocument/hover", json!({"textDocument": doc, "position": at("joint j2", 7)}));
    let markdown = hover["contents"]["value"].as_str().unwrap_or_default();
    assert!(markdown.contains("frame 2") && markdown.contains("1T2"), "{hover}");
    let completion =
        result(&mut lsp, "textDocument/completion", json!({"textDocument": doc, "position": at("on j2", 3)}));
    let items = completion.get("items").unwrap_or(&completion).as_array().cloned().unwrap_or_default();
    let labels: Vec<&str> = items.iter().filter_map(|i| i["label"].as_str()).collect();
    assert!(labels.contains(&"j1") && labels.contains(&"base"), "{labels:?}");
    let refs = result(
        &mut lsp,
        "textDocument/references",
        json!({"textDocument": doc, "position": at("joint j2", 7), "context": {"includeDeclaration": true}}),
    );
    assert_eq!(refs.as_array().map(Vec::len), Some(2), "{refs}");
    let prepare =
        result(&mut lsp, "textDocument/prepareRename", json!({"textDocument": doc, "position": at("joint j2", 7)}));
    assert!(!prepare.is_null(), "{prepare}");
    let rename = result(
        &mut lsp,
        "textDocument/rename",
        json!({"textDocument": doc, "position": at("joint j2", 7), "newName": "shoulder"}),
    );
    assert_eq!(rename["changes"][&uri].as_array().map(Vec::len), Some(2), "{rename}");
    let symbols = result(&mut lsp, "textDocument/documentSymbol", json!({"textDocument": doc}));
    assert_eq!(symbols[0]["name"], "RX90", "{symbols}");
    assert_eq!(symbols[0]["children"].as_array().map(Vec::len), Some(4), "{symbols}");
    let tokens = result(&mut lsp, "textDocument/semanticTokens/full", json!({"textDocument": doc}));
    let data = tokens["data"].as_array().unwrap();
    assert!(!data.is_empty() && data.len() % 5 == 0, "{tokens}");
    let folds = result(&mut lsp, "textDocument/foldingRange", json!({"textDocument": doc}));
    assert!(folds.as_array().is_some_and(|f| f.iter().any(|r| r["startLine"] == 1)), "{folds}");
    let sig =
        result(&mut lsp, "textDocument/signatureHelp", json!({"textDocument": doc, "position": at("{ d = 0.45", 2)}));
    assert!(sig["signatures"][0]["label"].as_str().unwrap_or_default().starts_with("revolute"), "{sig}");
    let hints = result(
        &mut lsp,
        "textDocument/inlayHint",
        json!({"textDocument": doc, "range": {"start": {"line": 0, "character": 0}, "end": pos(&text, text.len())}}),
    );
    let hint_labels: Vec<String> = hints.as_array().unwrap().iter().map(|h| h["label"].to_string()).collect();
    assert!(hint_labels.iter().any(|l| l.contains("j = 2")), "{hint_labels:?}");
    let lenses = result(&mut lsp, "textDocument/codeLens", json!({"textDocument": doc}));
    let lens = &lenses[0];
    assert!(lens["command"]["title"].as_str().unwrap_or_default().contains("fast geometric model"), "{lenses}");
    let generated = lsp.request(
        "workspace/executeCommand",
        json!({"command": lens["command"]["command"], "arguments": lens["command"]["arguments"]}),
    );
    assert!(generated.get("error").is_none(), "{generated}");
    assert!(dir.join("gen/rx90_fgm.fgm").is_file(), "generate writes into the output directory");
    let actions = result(
        &mut lsp,
        "textDocument/codeAction",
        json!({"textDocument": doc,
               "range": {"start": at("90 deg", 0), "end": at("90 deg", 6)},
               "context": {"diagnostics": []}}),
    );
    let titles: Vec<&str> = actions.as_array().unwrap().iter().filter_map(|a| a["title"].as_str()).collect();
    assert!(titles.iter().any(|t| t.contains("radians")), "{titles:?}");

    let shutdown = lsp.request("shutdown", Value::Null);
    assert!(shutdown.get("error").is_none(), "{shutdown}");
    lsp.notify("exit", Value::Null);
    let deadline = Instant::now() + TIMEOUT;
    let status = loop {
        if let Some(status) = lsp.child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            let _ = lsp.child.kill();
            panic!("the server did not exit");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status.success(), "{status}");
    let _ = std::fs::remove_dir_all(&dir);
}
