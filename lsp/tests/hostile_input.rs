//! Hostile input: malformed JSON-RPC on the real binary's stdin, a model build whose cost
//! explodes, documents of thousands of robots, and texts that break the front end. The
//! server answers, keeps answering, and publishes diagnostics for the newest text.

mod common;

use common::stdio::{RawClient, frame};
use common::{Client, file_uri, temp_dir};
use serde_json::{Value, json};
use tower::ServiceExt;

const RX90: &str = "robot RX90 {\n    joint j1 revolute on base\n    joint j2 revolute on j1 { alpha = pi / 2 }\n}\n";

/// `a_{k+1} = a_k + a_k`, `n` times from `a0 = 1 mm`, on the `d` of a joint: each parameter
/// doubles the work of evaluating the next (2^n, without sharing).
fn doubling(n: usize) -> String {
    let mut text = String::from("robot Doubling {\n    param a0 = 1 mm\n");
    for k in 1..=n {
        text.push_str(&format!("    param a{k} = a{p} + a{p}\n", p = k - 1));
    }
    text.push_str(&format!(
        "    joint j1 revolute on base\n    joint j2 revolute on j1 {{ alpha = 90 deg, d = a{n} }}\n}}\n"
    ));
    text
}

/// A document of `n` two-joint robots, the `k`-th with `d = k mm`.
fn many_robots(n: usize) -> String {
    (0..n)
        .map(|k| {
            format!(
                "robot R{k} {{\n    joint j1 revolute on base\n    joint j2 revolute on j1 {{ alpha = 90 deg, d = {} mm }}\n}}\n",
                k + 1
            )
        })
        .collect()
}

fn open(uri: &str, version: i64, text: &str) -> Value {
    json!({"textDocument": {"uri": uri, "languageId": "symo", "version": version, "text": text}})
}

fn replace(uri: &str, version: i64, text: &str) -> Value {
    json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": text}]})
}

fn lens_titles(lenses: &Value) -> Vec<String> {
    lenses
        .as_array()
        .map(|a| a.iter().map(|l| l["command"]["title"].as_str().unwrap_or("").to_string()).collect())
        .unwrap_or_default()
}

// ---------------------------------------------------------------------------------------------
// malformed JSON-RPC (the real binary, over stdio)

/// The malformed frames a client can send, each followed by a valid request the server must
/// still answer: (what, bytes, the expected error code).
fn malformed_frames() -> Vec<(&'static str, Vec<u8>, i64)> {
    let valid = json!({"jsonrpc": "2.0", "id": 99, "method": "textDocument/hover"}).to_string();
    let too_long = format!("Content-Length: {}\r\n\r\n{valid}", valid.len() + 30).into_bytes();
    vec![
        ("a body that is not JSON", frame("{\"jsonrpc\": \"2.0\", \"id\": "), -32700),
        ("a body that is not UTF-8", [b"Content-Length: 4\r\n\r\n".as_slice(), b"{\"\xff}"].concat(), -32700),
        ("JSON that is not JSON-RPC", frame("[1, 2, 3]"), -32600),
        ("no Content-Length", format!("Content-Type: application/json\r\n\r\n{valid}").into_bytes(), -32700),
        ("a Content-Length that is no number", format!("Content-Length: many\r\n\r\n{valid}").into_bytes(), -32700),
        ("a header line that is no header", format!("hello\r\n\r\n{valid}").into_bytes(), -32700),
        ("a Content-Length too long", too_long, -32700),
    ]
}

#[test]
fn every_malformed_frame_gets_an_error_and_the_server_keeps_answering() {
    let mut lsp = RawClient::spawn();
    lsp.request(1, "initialize", json!({"processId": null, "rootUri": null, "capabilities": {}}));
    assert!(lsp.next_response()["result"]["capabilities"].is_object());
    lsp.notify("initialized", json!({}));
    for (n, (what, bytes, code)) in malformed_frames().into_iter().enumerate() {
        // with the next request in the same write: a Content-Length too long waits for its bytes
        let id = 10 + n as i64;
        let next = json!({"jsonrpc": "2.0", "id": id, "method": "robotc/debugText", "params": {"uri": "file:///nowhere.symo"}});
        lsp.write(&[bytes, frame(&next.to_string())].concat());
        let error = lsp.next_response();
        assert_eq!(error["error"]["code"], code, "{what}: {error}");
        assert_eq!(error["id"], Value::Null, "{what}: {error}");
        // the server still reads and answers
        let answer = lsp.next_response();
        assert_eq!(answer["id"], id, "{what}: {answer}");
        assert_eq!(answer["result"], Value::Null, "{what}: {answer}");
    }
    lsp.request(2, "shutdown", Value::Null);
    assert_eq!(lsp.next_response()["id"], 2);
    lsp.notify("exit", Value::Null);
    let (status, stderr) = lsp.close();
    assert!(status.success(), "{status}: {stderr}");
    // one line on stderr per malformed frame
    assert_eq!(stderr.matches("robotc-lsp: malformed message").count(), malformed_frames().len(), "{stderr}");
}

#[test]
fn a_stream_that_ends_inside_a_message_exits_non_zero_with_a_message() {
    let mut lsp = RawClient::spawn();
    lsp.request(1, "initialize", json!({"processId": null, "rootUri": null, "capabilities": {}}));
    assert_eq!(lsp.next_response()["id"], 1);
    lsp.write(b"Content-Length: 100\r\n\r\n{\"jsonrpc\":");
    let (status, stderr) = lsp.close();
    assert!(!status.success(), "{status}");
    assert!(stderr.contains("the stream ended inside a message body"), "{stderr}");
}

// ---------------------------------------------------------------------------------------------
// model work

/// A serial chain of `n` revolute joints with symbolic dynamic parameters.
fn chain(n: usize) -> String {
    let mut text = String::from("robot Chain {\n    joint j1 revolute on base\n");
    for k in 2..=n {
        text.push_str(&format!("    joint j{k} revolute on j{} {{ alpha = 90 deg, d = 0.1 m }}\n", k - 1));
    }
    text + "}\n"
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_model_over_the_live_budget_gets_a_lens_that_says_so() {
    let dir = temp_dir("budget");
    // a budget that the inverse dynamic model of a six-axis chain exceeds
    let (mut c, _) = Client::start(&dir, &["utf-8"], json!({"liveModelBudget": 100})).await;
    let uri = file_uri(&dir.join("chain.symo"));
    c.notify("textDocument/didOpen", open(&uri, 1, &chain(6))).await;
    assert_eq!(c.diagnostics_for(&uri, 1).await, Vec::<Value>::new());
    let lenses = c.request("textDocument/codeLens", json!({"textDocument": {"uri": uri}})).await.unwrap();
    let titles = lens_titles(&lenses);
    assert!(!titles.is_empty() && titles.iter().all(|t| t.contains(robotc_ide::TOO_LARGE)), "{titles:?}");
    // no command that would build it: the command line does
    assert!(lenses.as_array().unwrap().iter().all(|l| l["command"]["command"] == ""), "{lenses}");
    // with the default budget it builds
    let (mut c, _) = Client::start(&dir, &["utf-8"], Value::Null).await;
    c.notify("textDocument/didOpen", open(&uri, 1, &chain(6))).await;
    let lenses = c.request("textDocument/codeLens", json!({"textDocument": {"uri": uri}})).await.unwrap();
    let titles = lens_titles(&lenses);
    assert!(!titles.is_empty() && titles.iter().all(|t| !t.contains(robotc_ide::TOO_LARGE)), "{titles:?}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_edit_during_a_model_build_gets_its_diagnostics() {
    let dir = temp_dir("slow-build");
    let (mut c, _) = Client::start(&dir, &["utf-8"], Value::Null).await;
    let uri = file_uri(&dir.join("slow.symo"));
    c.notify("textDocument/didOpen", open(&uri, 1, &chain(40))).await;
    c.service.ready().await.unwrap();
    // the lens builds the models of 40 joints on a snapshot while the edit arrives: the edit
    // cancels the build (or waits for it), the diagnostics are those of the new text
    let lens = tokio::spawn(c.request_future("textDocument/codeLens", json!({"textDocument": {"uri": uri}})));
    let broken = RX90.replace("revolute on j1", "revolute on nowhere");
    c.notify("textDocument/didChange", replace(&uri, 2, &broken)).await;
    let diags = c.diagnostics_for(&uri, 2).await;
    assert!(diags.iter().any(|d| d["code"] == "E0101"), "{diags:?}");
    // the lens answers: for the text it was computed on, or the content was modified
    match lens.await.unwrap() {
        Ok(lenses) => assert!(lenses.is_array(), "{lenses}"),
        Err(e) => assert_eq!(e["code"], -32801, "{e}"),
    }
    let lenses = c.request("textDocument/codeLens", json!({"textDocument": {"uri": uri}})).await.unwrap();
    assert_eq!(lenses, json!([]), "a robot with frame errors has no lens");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_document_of_many_robots_gets_diagnostics_and_lenses_after_an_edit() {
    const N: usize = 150;
    let dir = temp_dir("many");
    let (mut c, _) = Client::start(&dir, &["utf-8"], Value::Null).await;
    let uri = file_uri(&dir.join("many.symo"));
    let text = many_robots(N);
    c.notify("textDocument/didOpen", open(&uri, 1, &text)).await;
    assert_eq!(c.diagnostics_for(&uri, 1).await, Vec::<Value>::new());
    let lenses = c.request("textDocument/codeLens", json!({"textDocument": {"uri": uri}})).await.unwrap();
    let lens_models = robotc_ide::models::MODEL_KINDS.iter().filter(|k| k.lens).count();
    assert_eq!(lens_titles(&lenses).len(), N * lens_models);
    // break the 150th robot: its diagnostic, at its place, and the lenses of the others
    let broken = text.replacen("on j1 { alpha = 90 deg, d = 150 mm }", "on j9 { alpha = 90 deg, d = 150 mm }", 1);
    assert_ne!(broken, text);
    c.notify("textDocument/didChange", replace(&uri, 2, &broken)).await;
    let diags = c.diagnostics_for(&uri, 2).await;
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0]["range"]["start"]["line"], 149 * 4 + 2, "{diags:?}");
    let lenses = c.request("textDocument/codeLens", json!({"textDocument": {"uri": uri}})).await.unwrap();
    assert_eq!(lens_titles(&lenses).len(), (N - 1) * lens_models);
}

// ---------------------------------------------------------------------------------------------
// texts that other work on issue 14 makes tractable: each runs the real binary, so that a
// crash fails its own test only

/// Depends on the near-linear cost of parameter chains (issue 14, the symbolic models and the
/// evaluation of parameter values, which are exponential in the chain's length without it):
/// the file whose parameters double 24 times gets its diagnostics and lenses (counts, or "too
/// large to build live").
#[test]
fn the_doubling_parameter_file_gets_diagnostics_and_lenses() {
    let dir = temp_dir("doubling");
    let mut lsp = RawClient::spawn();
    lsp.initialize(&file_uri(&dir));
    let uri = file_uri(&dir.join("doubling.symo"));
    lsp.notify("textDocument/didOpen", open(&uri, 1, &doubling(24)));
    assert!(lsp.diagnostics_for(&uri, 1).is_some(), "no diagnostics");
    lsp.request(1, "textDocument/codeLens", json!({"textDocument": {"uri": uri}}));
    let lenses = lsp.next_response();
    let titles = lens_titles(&lenses["result"]);
    assert!(!titles.is_empty(), "{lenses}");
    assert!(titles.iter().all(|t| t.contains(" mult, ") || t.contains(robotc_ide::TOO_LARGE)), "{titles:?}");
}

/// Depends on the parser's depth limit (issue 14, the front end): 3000 unary minus and 10,000
/// nested parentheses must not overflow the server's stack, and get a diagnostic.
#[test]
fn deeply_nested_expressions_get_a_diagnostic_and_the_server_lives() {
    let dir = temp_dir("deep");
    let mut lsp = RawClient::spawn();
    lsp.initialize(&file_uri(&dir));
    let minus =
        format!("robot Deep {{\n    param p = {}1\n    joint j1 revolute on base {{ d = p }}\n}}\n", "-".repeat(3000));
    let parens = format!(
        "robot Deep {{\n    param p = {}1{}\n    joint j1 revolute on base {{ d = p }}\n}}\n",
        "(".repeat(10_000),
        ")".repeat(10_000)
    );
    for (n, text) in [minus, parens].iter().enumerate() {
        let uri = file_uri(&dir.join(format!("deep{n}.symo")));
        lsp.notify("textDocument/didOpen", open(&uri, 1, text));
        let diags = lsp.diagnostics_for(&uri, 1).expect("the server died");
        assert!(!diags.is_empty(), "text {n}: no diagnostic");
        lsp.request(10 + n as i64, "textDocument/codeLens", json!({"textDocument": {"uri": uri}}));
        assert_eq!(lsp.next_response()["id"], 10 + n as i64);
    }
}

/// Depends on the non-finite checks (issue 14, constants): the SR400 with `alpha = pi / 0`,
/// then the text fixed: the diagnostics of the fixed text arrive.
#[test]
fn the_sr400_with_a_division_by_zero_then_fixed_gets_fresh_diagnostics() {
    let dir = temp_dir("sr400");
    let mut lsp = RawClient::spawn();
    lsp.initialize(&file_uri(&dir));
    let sr400 = std::fs::read_to_string(common::repo().join("std/robots/sr400.symo")).unwrap();
    let broken = sr400.replacen("alpha = pi / 2 }", "alpha = pi / 0 }", 1);
    assert_ne!(broken, sr400);
    let uri = file_uri(&dir.join("sr400.symo"));
    lsp.notify("textDocument/didOpen", open(&uri, 1, &broken));
    let diags = lsp.diagnostics_for(&uri, 1).expect("the server died");
    assert!(diags.iter().any(|d| d["severity"] == 1), "a division by zero is an error: {diags:?}");
    lsp.request(1, "textDocument/codeLens", json!({"textDocument": {"uri": uri}}));
    assert_eq!(lsp.next_response()["id"], 1);
    lsp.notify("textDocument/didChange", replace(&uri, 2, &sr400));
    let fixed = lsp.diagnostics_for(&uri, 2).expect("the server died");
    assert!(fixed.iter().all(|d| d["severity"] != 1), "{fixed:?}");
}
