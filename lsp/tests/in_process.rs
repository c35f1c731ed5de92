//! The service in-process: encoding negotiation, edit ordering, commands.

mod common;

use common::{Client, file_uri, temp_dir};
use serde_json::{Value, json};

const RX90: &str = "robot RX90 {\n    joint j1 revolute on base\n    joint j2 revolute on j1 { alpha = pi / 2 }\n}\n";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn negotiates_utf8_when_offered() {
    let dir = temp_dir("enc");
    let (_c, init) = Client::start(&dir, &["utf-16", "utf-8"], Value::Null).await;
    assert_eq!(init["capabilities"]["positionEncoding"], "utf-8");
    let (_c, init) = Client::start(&dir, &["utf-16"], Value::Null).await;
    assert_eq!(init["capabilities"]["positionEncoding"], "utf-16");
    let (_c, init) = Client::start(&dir, &[], Value::Null).await;
    assert_eq!(init["capabilities"]["positionEncoding"], "utf-16");
    // every capability is declared
    let caps = &init["capabilities"];
    for cap in [
        "hoverProvider",
        "completionProvider",
        "definitionProvider",
        "referencesProvider",
        "renameProvider",
        "documentSymbolProvider",
        "semanticTokensProvider",
        "foldingRangeProvider",
        "documentFormattingProvider",
        "signatureHelpProvider",
        "codeLensProvider",
        "executeCommandProvider",
        "inlayHintProvider",
        "codeActionProvider",
    ] {
        assert!(!caps[cap].is_null(), "{cap} missing: {caps}");
    }
    assert_eq!(caps["textDocumentSync"]["change"], 2);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn utf8_positions_are_byte_columns() {
    let dir = temp_dir("utf8");
    let (mut c, _) = Client::start(&dir, &["utf-8"], Value::Null).await;
    let path = dir.join("a.symo");
    let text = "robot R {\n    /* ü — */ joint j1 revolute on jX\n}\n";
    let uri = file_uri(&path);
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
    )
    .await;
    let diags = c.diagnostics_for(&uri, 1).await;
    let bad = text.find("jX").unwrap();
    let col = bad - text.find('\n').unwrap() - 1;
    assert_eq!(diags[0]["range"]["start"], json!({"line": 1, "character": col}), "{diags:?}");
}

/// A tiny xorshift, for reproducible edits.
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

fn floor_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fifty_changes_sent_at_once_apply_in_order() {
    let dir = temp_dir("order");
    let (mut c, _) = Client::start(&dir, &["utf-8"], Value::Null).await;
    let path = dir.join("rx90.symo");
    let uri = file_uri(&path);
    let mut text = RX90.to_string();
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
    )
    .await;
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let snippets = ["x", "ü", "joint", " ", "\n", "—", "{", "}", "42"];
    let mut futures = Vec::new();
    for version in 2..52 {
        // each notification carries one or two changes, applied in order
        let mut changes = Vec::new();
        for _ in 0..1 + rng.below(2) {
            let a = floor_boundary(&text, rng.below(text.len() + 1));
            let b = floor_boundary(&text, a + rng.below(4));
            let new = snippets[rng.below(snippets.len())];
            changes.push(json!({"range": common::range_json(&text, a..b, false), "text": new}));
            text.replace_range(a..b, new);
        }
        if version == 30 {
            // a change without a range replaces the whole text
            text = format!("{text}// full\n");
            changes.push(json!({"text": text}));
        }
        futures.push(c.notify_future(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": changes}),
        ));
    }
    futures_util::future::join_all(futures).await;
    let server_text = c.request("robotc/debugText", json!({"uri": uri})).await.unwrap();
    assert_eq!(server_text, json!(text));
    // and the diagnostics of the last version arrive
    c.diagnostics_for(&uri, 51).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn out_of_range_positions_are_clamped() {
    let dir = temp_dir("clamp");
    let (mut c, _) = Client::start(&dir, &["utf-16"], Value::Null).await;
    let uri = file_uri(&dir.join("a.symo"));
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": "ab\ncd"}}),
    )
    .await;
    let change =
        json!({"range": {"start": {"line": 0, "character": 99}, "end": {"line": 7, "character": 3}}, "text": "!"});
    c.notify("textDocument/didChange", json!({"textDocument": {"uri": uri, "version": 2}, "contentChanges": [change]}))
        .await;
    let t = c.request("robotc/debugText", json!({"uri": uri})).await.unwrap();
    assert_eq!(t, json!("ab!"));
    // requests far outside the text answer
    let r = c
        .request(
            "textDocument/hover",
            json!({"textDocument": {"uri": uri}, "position": {"line": 1000, "character": 5}}),
        )
        .await;
    assert!(r.is_ok(), "{r:?}");
    // and on a file that is not open
    let other = file_uri(&dir.join("missing.symo"));
    let r = c.request("textDocument/documentSymbol", json!({"textDocument": {"uri": other}})).await;
    assert!(r.is_ok(), "{r:?}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn closing_clears_diagnostics() {
    let dir = temp_dir("close");
    let (mut c, _) = Client::start(&dir, &["utf-16"], Value::Null).await;
    let uri = file_uri(&dir.join("a.symo"));
    let text = "robot R {\n    joint j1 revolute on jX\n}\n";
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
    )
    .await;
    assert_eq!(c.diagnostics_for(&uri, 1).await.len(), 1);
    c.notify("textDocument/didClose", json!({"textDocument": {"uri": uri}})).await;
    loop {
        let n = c.notifications.recv().await.unwrap();
        if n["method"] == "textDocument/publishDiagnostics"
            && n["params"]["uri"] == uri
            && n["params"]["version"].is_null()
        {
            assert_eq!(n["params"]["diagnostics"], json!([]));
            break;
        }
    }
}

/// Opens `text` as `dir/rx90.symo` in a server that generates into `dir/out`: the client, the
/// file's URI and the first code lens `pick` accepts.
async fn open_with_lens(dir: &std::path::Path, text: &str, pick: impl Fn(&Value) -> bool) -> (Client, String, Value) {
    let (mut c, _) = Client::start(dir, &["utf-16"], json!({"outputDirectory": "out"})).await;
    let path = dir.join("rx90.symo");
    std::fs::write(&path, text).unwrap();
    let uri = file_uri(&path);
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
    )
    .await;
    let lenses = c.request("textDocument/codeLens", json!({"textDocument": {"uri": uri}})).await.unwrap();
    let lens = lenses.as_array().unwrap().iter().find(|l| pick(l)).unwrap_or_else(|| panic!("no such lens: {lenses}"));
    let lens = lens.clone();
    (c, uri, lens)
}

/// Runs a lens's command: its answer.
async fn run_lens(c: &mut Client, lens: &Value) -> Result<Value, Value> {
    let command = json!({"command": lens["command"]["command"], "arguments": lens["command"]["arguments"]});
    c.request("workspace/executeCommand", command).await
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn execute_command_generates_into_the_output_directory() {
    let dir = temp_dir("gen");
    // the code lens carries the command's arguments
    let (mut c, uri, lens) = open_with_lens(&dir, RX90, |l| l["command"]["command"] == "robotc.generate").await;
    assert_eq!(lens["command"]["arguments"][0], json!(uri), "{lens}");
    assert_eq!(lens["command"]["arguments"][1], "RX90", "{lens}");
    let r = run_lens(&mut c, &lens).await;
    let v = r.expect("generate");
    let files = v["files"].as_array().unwrap();
    assert!(!files.is_empty(), "{v}");
    for f in files {
        let f = std::path::Path::new(f.as_str().unwrap());
        assert!(f.starts_with(dir.join("out")), "{}", f.display());
        assert!(!std::fs::read_to_string(f).unwrap().is_empty());
    }
    // the user is told
    loop {
        let n = c.notifications.recv().await.unwrap();
        if n["method"] == "window/showMessage" {
            assert!(n["params"]["message"].as_str().unwrap().starts_with("robotc"));
            break;
        }
    }
    // bad arguments are an error, not a crash
    let r = c.request("workspace/executeCommand", json!({"command": "robotc.generate", "arguments": [1]})).await;
    assert!(r.is_err());
}

/// The inverse geometric model's lens runs like the others: the listing and the C files of
/// the automatic choice, named `igm`, the method in their headers, and the C compiles.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_inverse_geometric_lens_command_writes_the_model() {
    let dir = temp_dir("gen-igm");
    let rx90 = include_str!("../../std/robots/rx90.symo");
    let (mut c, _, lens) = open_with_lens(&dir, rx90, |l| l["command"]["arguments"][2] == "igm").await;
    assert_eq!(lens["command"]["command"], "robotc.generate", "{lens}");
    assert!(lens["command"]["title"].as_str().unwrap().contains("Pieper's method, 8 solutions"), "{lens}");
    let v = run_lens(&mut c, &lens).await.expect("generate");
    let mut names: Vec<String> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| std::path::Path::new(f.as_str().unwrap()).file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["RX90_igm.c", "RX90_igm.h", "rx90_igm.igm"], "{v}");
    let out = dir.join("out");
    let header = std::fs::read_to_string(out.join("RX90_igm.h")).unwrap();
    assert!(header.contains("the inverse geometric model by Pieper's method"), "{header}");
    let cc = std::process::Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-c", "RX90_igm.c", "-o", "RX90_igm.o"])
        .current_dir(&out)
        .output()
        .expect("gcc runs");
    assert!(cc.status.success(), "{}", String::from_utf8_lossy(&cc.stderr));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn go_to_definition_into_std_opens_a_real_file() {
    let dir = temp_dir("std");
    let (mut c, _) = Client::start(&dir, &["utf-16"], Value::Null).await;
    let uri = file_uri(&dir.join("a.symo"));
    let text = std::fs::read_to_string(common::repo().join("examples/rx90.symo")).unwrap();
    let at = text.find("\n    joint j4 spherical on").unwrap() + 14;
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
    )
    .await;
    let (line, character) = common::utf16_pos(&text, at + 2);
    let r = c
        .request(
            "textDocument/definition",
            json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": character}}),
        )
        .await
        .unwrap();
    let target = r["uri"].as_str().unwrap();
    assert!(target.ends_with("joints.symo"), "{r}");
    let target_uri: tower_lsp_server::ls_types::Uri = target.parse().unwrap();
    let file = target_uri.to_file_path().unwrap().into_owned();
    assert!(std::fs::read_to_string(&file).unwrap().contains("spherical"));
    // a request on the std file maps back to the std module
    let r = c.request("textDocument/documentSymbol", json!({"textDocument": {"uri": target}})).await.unwrap();
    assert!(!r.as_array().unwrap().is_empty(), "{r}");
}

/// UTF-16 units of `line` up to `col` units → the substring of `len` units.
fn utf16_slice(line: &str, col: u32, len: u32) -> Option<String> {
    let units: Vec<u16> = line.encode_utf16().collect();
    let (a, b) = (col as usize, (col + len) as usize);
    (b <= units.len()).then(|| String::from_utf16_lossy(&units[a..b]))
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_feature_answers_in_utf16() {
    let dir = temp_dir("features");
    let (mut c, init) = Client::start(&dir, &["utf-16"], Value::Null).await;
    let legend_len = init["capabilities"]["semanticTokensProvider"]["legend"]["tokenTypes"].as_array().unwrap().len();
    let path = dir.join("rx90.symo");
    let text = "// Stäubli RX-90 — ü\nrobot RX90 {\n    param D3 = 0.45 m // ü—\n    joint j1 revolute on base\n    \
                /* é */ joint j2 revolute on j1 { alpha = pi / 2, d = D3 }\n    joint j3 revolute on j2 { d = D3 }\n}\n";
    std::fs::write(&path, text).unwrap();
    let uri = file_uri(&path);
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
    )
    .await;
    let doc = json!({"uri": uri});
    let lines: Vec<&str> = text.split('\n').collect();
    let at = |needle: &str, plus: usize| {
        let (line, character) = common::utf16_pos(text, text.find(needle).unwrap() + plus);
        json!({"line": line, "character": character})
    };

    // semantic tokens: in range, on one line, with a type of the legend
    let tokens = c.request("textDocument/semanticTokens/full", json!({"textDocument": doc})).await.unwrap();
    let data: Vec<u32> = tokens["data"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as u32).collect();
    assert_eq!(data.len() % 5, 0);
    let (mut line, mut start) = (0u32, 0u32);
    let mut decoded = Vec::new();
    for t in data.chunks(5) {
        line += t[0];
        start = if t[0] == 0 { start + t[1] } else { t[1] };
        assert!((t[3] as usize) < legend_len, "{t:?}");
        let s = utf16_slice(lines[line as usize], start, t[2]).unwrap_or_else(|| panic!("token past its line: {t:?}"));
        decoded.push(s);
    }
    assert!(decoded.iter().any(|s| s == "j1"), "{decoded:?}");
    assert!(decoded.iter().any(|s| s == "D3"), "{decoded:?}");
    assert!(decoded.iter().any(|s| s == "// Stäubli RX-90 — ü"), "{decoded:?}");

    // hover on `D3` after non-ASCII text: its range covers exactly `D3`
    let h = c.request("textDocument/hover", json!({"textDocument": doc, "position": at("d = D3", 5)})).await.unwrap();
    if !h.is_null() {
        let r = &h["range"];
        let l = lines[r["start"]["line"].as_u64().unwrap() as usize];
        let len = r["end"]["character"].as_u64().unwrap() - r["start"]["character"].as_u64().unwrap();
        assert_eq!(utf16_slice(l, r["start"]["character"].as_u64().unwrap() as u32, len as u32).unwrap(), "D3");
    }

    // references and rename of `j1`
    let refs = c
        .request(
            "textDocument/references",
            json!({"textDocument": doc, "position": at("on j1", 4), "context": {"includeDeclaration": true}}),
        )
        .await
        .unwrap();
    assert_eq!(refs.as_array().unwrap().len(), 2, "{refs}");
    let prep = c.request("textDocument/prepareRename", json!({"textDocument": doc, "position": at("on j1", 4)})).await;
    assert!(prep.unwrap()["start"].is_object());
    let edit = c
        .request("textDocument/rename", json!({"textDocument": doc, "position": at("on j1", 4), "newName": "shoulder"}))
        .await
        .unwrap();
    let edits = edit["changes"][&uri].as_array().unwrap();
    assert_eq!(edits.len(), 2, "{edit}");
    for e in edits {
        let r = &e["range"];
        let l = lines[r["start"]["line"].as_u64().unwrap() as usize];
        let s = r["start"]["character"].as_u64().unwrap() as u32;
        let len = r["end"]["character"].as_u64().unwrap() as u32 - s;
        assert_eq!(utf16_slice(l, s, len).unwrap(), "j1", "{e}");
    }
    // renaming a keyword or into std is refused with a message
    let bad = c
        .request("textDocument/rename", json!({"textDocument": doc, "position": at("on j1", 4), "newName": "joint"}))
        .await;
    assert!(bad.unwrap_err()["message"].as_str().unwrap().contains("not a valid name"));

    // the outline is hierarchical
    let symbols = c.request("textDocument/documentSymbol", json!({"textDocument": doc})).await.unwrap();
    let robot = &symbols.as_array().unwrap()[0];
    assert_eq!(robot["name"], "RX90");
    let children: Vec<&str> =
        robot["children"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert!(children.contains(&"j1") && children.contains(&"D3"), "{children:?}");

    // the rest answer (their content belongs to the IDE layer)
    for (method, params) in [
        ("textDocument/completion", json!({"textDocument": doc, "position": at("on j1", 3)})),
        ("textDocument/signatureHelp", json!({"textDocument": doc, "position": at("{ alpha", 1)})),
        ("textDocument/foldingRange", json!({"textDocument": doc})),
        ("textDocument/codeLens", json!({"textDocument": doc})),
        (
            "textDocument/inlayHint",
            json!({"textDocument": doc, "range": {"start": {"line": 0, "character": 0}, "end": {"line": 9, "character": 0}}}),
        ),
        (
            "textDocument/codeAction",
            json!({"textDocument": doc, "range": {"start": at("j2", 0), "end": at("j2", 2)}, "context": {"diagnostics": []}}),
        ),
        ("textDocument/formatting", json!({"textDocument": doc, "options": {"tabSize": 4, "insertSpaces": true}})),
    ] {
        let r = c.request(method, params).await;
        assert!(r.is_ok(), "{method}: {r:?}");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn code_actions_carry_their_diagnostics() {
    let dir = temp_dir("actions");
    let (mut c, _) = Client::start(&dir, &["utf-16"], Value::Null).await;
    let uri = file_uri(&dir.join("a.symo"));
    let text =
        "// ü —\nrobot R {\n    joint j1 revolute on base { d = Lü }\n    joint j2 revolute on j1 { d = L2 }\n}\n";
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": text}}),
    )
    .await;
    let diags = c.diagnostics_for(&uri, 1).await;
    let Some(d) = diags.iter().find(|d| d["code"] == "E0101" && d["message"].as_str().unwrap().contains("L2")) else {
        panic!("no E0101 for L2: {diags:?}")
    };
    let actions = c
        .request(
            "textDocument/codeAction",
            json!({"textDocument": {"uri": uri}, "range": d["range"], "context": {"diagnostics": diags}}),
        )
        .await
        .unwrap();
    let actions = actions.as_array().unwrap();
    let fix = actions.iter().find(|a| a["kind"] == "quickfix").unwrap_or_else(|| panic!("no quick fix: {actions:?}"));
    let attached = fix["diagnostics"].as_array().unwrap_or_else(|| panic!("no diagnostics attached: {fix}"));
    assert!(attached.iter().all(|a| a["code"] == "E0101"), "{fix}");
    assert!(attached.contains(d), "{fix}");
    assert!(fix["edit"]["changes"][&uri].is_array(), "{fix}");
}

/// Workspace awareness: a file's diagnostics change when a project file it `use`s changes,
/// whether that file is open in the editor or changes on disk.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn diagnostics_follow_the_files_a_file_uses() {
    let dir = temp_dir("uses");
    std::fs::create_dir_all(dir.join("lib")).unwrap();
    let tools = "joint_type gripper {\n    prismatic\n}\n";
    std::fs::write(dir.join("lib/tools.symo"), tools).unwrap();
    let main = "use lib::tools::gripper;\n\nrobot R {\n    joint j1 revolute on base\n    joint g gripper on j1\n}\n";
    std::fs::write(dir.join("main.symo"), main).unwrap();
    let (mut c, _) = Client::start(&dir, &["utf-16"], Value::Null).await;
    let main_uri = file_uri(&dir.join("main.symo"));
    let tools_uri = file_uri(&dir.join("lib/tools.symo"));
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": main_uri, "languageId": "symo", "version": 1, "text": main}}),
    )
    .await;
    assert_eq!(c.diagnostics_for(&main_uri, 1).await, Vec::<Value>::new(), "the module is loaded from disk");
    // edit the used module in the editor: the joint type is renamed
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": tools_uri, "languageId": "symo", "version": 1, "text": tools}}),
    )
    .await;
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": tools_uri, "version": 2},
               "contentChanges": [{"text": tools.replace("gripper", "claw")}]}),
    )
    .await;
    let codes = |d: &[Value]| d.iter().map(|x| x["code"].as_str().unwrap_or("").to_string()).collect::<Vec<_>>();
    let mut got = Vec::new();
    for _ in 0..10 {
        got = c.diagnostics_for(&main_uri, 1).await;
        if !got.is_empty() {
            break;
        }
    }
    assert!(codes(&got).contains(&"E0103".to_string()), "{got:?}");
    // close it (its text on disk still declares `gripper`): main is valid again
    c.notify("textDocument/didClose", json!({"textDocument": {"uri": tools_uri}})).await;
    for _ in 0..10 {
        got = c.diagnostics_for(&main_uri, 1).await;
        if got.is_empty() {
            break;
        }
    }
    assert_eq!(got, Vec::<Value>::new());
    // a change on disk, announced by the client's file watcher
    std::fs::write(dir.join("lib/tools.symo"), "joint_type hand {\n    prismatic\n}\n").unwrap();
    c.notify("workspace/didChangeWatchedFiles", json!({"changes": [{"uri": tools_uri, "type": 2}]})).await;
    for _ in 0..10 {
        got = c.diagnostics_for(&main_uri, 1).await;
        if !got.is_empty() {
            break;
        }
    }
    assert!(codes(&got).contains(&"E0103".to_string()), "{got:?}");
}

/// The next `publishDiagnostics` for `uri` whose `version` is `version` (`null` for a file the
/// client has not opened).
async fn diagnostics_with(c: &mut Client, uri: &str, version: Value) -> Vec<Value> {
    let deadline = tokio::time::Instant::now() + std::time::Duration::from_secs(30);
    loop {
        let n = tokio::time::timeout_at(deadline, c.notifications.recv())
            .await
            .expect("no diagnostics in time")
            .expect("socket closed");
        if n["method"] == "textDocument/publishDiagnostics"
            && n["params"]["uri"] == uri
            && n["params"]["version"] == version
        {
            return n["params"]["diagnostics"].as_array().cloned().unwrap_or_default();
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn manifest_diagnostics_are_published_and_the_build_lens_uses_it() {
    let dir = temp_dir("manifest");
    let manifest = dir.join("robotc.toml");
    let broken = "[[robot]]\nfile = \"rx90.symo\"\nmodels = [\"fgm\", \"dyno\"]\n";
    std::fs::write(&manifest, broken).unwrap();
    let path = dir.join("rx90.symo");
    std::fs::write(&path, RX90).unwrap();
    let (mut c, init) = Client::start(&dir, &["utf-16"], Value::Null).await;
    let commands = &init["capabilities"]["executeCommandProvider"]["commands"];
    assert!(commands.as_array().unwrap().contains(&json!("robotc.build")), "{commands}");
    let uri = file_uri(&path);
    let manifest_uri = file_uri(&manifest);
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "symo", "version": 1, "text": RX90}}),
    )
    .await;
    // the manifest is not open: its diagnostics come without a version, at the unknown model
    let diags = diagnostics_with(&mut c, &manifest_uri, Value::Null).await;
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0]["range"]["start"], json!({"line": 2, "character": 17}), "{diags:?}");
    assert!(diags[0]["message"].as_str().unwrap().starts_with("unknown model `dyno`"), "{diags:?}");
    assert_eq!(diags[0]["code"], "manifest");
    // a broken manifest: the generate lenses
    let lenses = c.request("textDocument/codeLens", json!({"textDocument": {"uri": uri}})).await.unwrap();
    assert!(lenses.as_array().unwrap().iter().all(|l| l["command"]["command"] == "robotc.generate"), "{lenses}");

    // the manifest opened and fixed in the editor: no diagnostics, and the build lens
    let fixed = "[[robot]]\nfile = \"rx90.symo\"\nmodels = [\"fgm\", \"dyn\"]\nlanguages = [\"c\", \"rust\"]\n";
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": manifest_uri, "languageId": "toml", "version": 1, "text": broken}}),
    )
    .await;
    assert_eq!(diagnostics_with(&mut c, &manifest_uri, json!(1)).await.len(), 1);
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": manifest_uri, "version": 2}, "contentChanges": [{"text": fixed}]}),
    )
    .await;
    assert!(diagnostics_with(&mut c, &manifest_uri, json!(2)).await.is_empty());
    let lenses = c.request("textDocument/codeLens", json!({"textDocument": {"uri": uri}})).await.unwrap();
    let lenses = lenses.as_array().unwrap();
    assert_eq!(lenses.len(), 1, "{lenses:?}");
    let command = &lenses[0]["command"];
    assert_eq!(command["title"], "build: 4 targets (fgm, dyn → c, rust)", "{command}");
    assert_eq!(command["command"], "robotc.build");
    assert_eq!(command["arguments"], json!([manifest_uri, uri, "RX90"]), "{command}");
    // bad arguments are an error, not a crash
    let r = c.request("workspace/executeCommand", json!({"command": "robotc.build", "arguments": [1]})).await;
    assert!(r.is_err());
}
