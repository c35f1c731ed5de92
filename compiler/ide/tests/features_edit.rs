//! Completion, semantic tokens, folding and code actions: data-driven over fixture texts with
//! a `$0` cursor marker, snapshotted in a readable rendering. The quick fixes are also checked
//! for real: the edited text is analysed again, the targeted diagnostic is gone and no new
//! error appeared.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use robotc_ide::{ActionKind, Analysis, AnalysisHost, CodeAction, DiagnosticItem};
use robotc_syntax::{LineIndex, Severity};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh project directory with `main.symo` holding `text`.
fn project(text: &str) -> (AnalysisHost, PathBuf) {
    let dir = std::env::temp_dir().join(format!(
        "robotc_ide_features_edit_{}_{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("main.symo");
    std::fs::write(&path, text).unwrap();
    let path = path.canonicalize().unwrap();
    let mut host = AnalysisHost::new(&dir);
    host.set_file_text(&path, text.to_string());
    (host, path)
}

/// The text without its `$0` marker, and the marker's offset.
fn cursor(fixture: &str) -> (String, usize) {
    let offset = fixture.find("$0").expect("a `$0` marker");
    (fixture.replacen("$0", "", 1), offset)
}

fn std_file(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../std").join(name);
    std::fs::read_to_string(path).unwrap()
}

fn bad_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/bad").canonicalize().unwrap()
}

// ---------------------------------------------------------------------------------------
// completion

const COMPLETION_CASES: &[(&str, &str)] = &[
    ("item level", "$0"),
    ("item level, partial word", "ro$0"),
    ("item level after a robot", "robot A {\n    joint j1 revolute on base\n}\n$0"),
    ("robot statement start", "robot A {\n    param D3 = 0.45 m\n    joint j1 revolute on base\n    $0\n}"),
    ("robot statement start, partial", "robot A {\n    joint j1 revolute on base\n    jo$0\n}"),
    ("joint kind", "use std::joints::spherical;\njoint_type mine { revolute }\nrobot A {\n    joint j1 $0\n}"),
    ("joint kind, partial", "robot A {\n    joint j1 rev$0\n}"),
    ("after the kind", "robot A {\n    joint j1 revolute $0\n}"),
    ("after on", "robot A {\n    joint j1 revolute on base\n    frame tool on j1\n    joint j2 revolute on $0\n}"),
    ("after on, partial", "robot A {\n    joint j1 revolute on base\n    joint j2 revolute on j$0 { alpha = 1 }\n}"),
    ("after link", "robot A {\n    joint j1 revolute on base\n    joint j2 revolute on j1\n    link $0\n}"),
    ("after wrench", "robot A {\n    joint j1 revolute on base\n    wrench $0\n}"),
    (
        "after between",
        "robot A {\n    joint j1 revolute on base\n    joint j2 revolute on j1\n    loop l { cut c revolute between $0 }\n}",
    ),
    (
        "after and",
        "robot A {\n    joint j1 revolute on base\n    joint j2 revolute on j1\n    loop l { cut c revolute between j1 and $0 }\n}",
    ),
    ("loop body", "robot A {\n    loop l {\n        $0\n    }\n}"),
    ("joint block", "robot A {\n    joint j1 revolute on base { $0 }\n}"),
    ("joint block, second field", "robot A {\n    joint j1 revolute on base { alpha = 90 deg, $0 }\n}"),
    ("joint block, next line", "robot A {\n    joint j1 revolute on base {\n        d = 1 m\n        al$0\n    }\n}"),
    ("frame block", "robot A {\n    frame f on base { $0 }\n}"),
    ("link block", "robot A {\n    joint j1 revolute on base\n    link j1 { M = 1 kg, $0 }\n}"),
    ("wrench block", "robot A {\n    joint j1 revolute on base\n    wrench j1 { $0 }\n}"),
    ("base block", "robot A {\n    base { $0 }\n}"),
    (
        "closure block",
        "robot A {\n    loop l {\n        cut c revolute between base and base\n        closure { $0 }\n    }\n}",
    ),
    ("cut block", "robot A {\n    loop l {\n        cut c revolute between base and base { $0 }\n    }\n}"),
    ("element block", "joint_type t {\n    revolute { $0 }\n}"),
    (
        "expression after =",
        "robot A {\n    param D3 = 0.45 m\n    param RL4\n    joint j1 revolute on base { d = $0 }\n}",
    ),
    (
        "expression after an operator",
        "robot A {\n    param D3 = 0.45 m\n    joint j1 revolute on base { d = 2 * D$0 }\n}",
    ),
    ("param value", "robot A {\n    param D3 = 0.45 m\n    param L = $0\n}"),
    ("gravity vector", "robot A {\n    param G\n    gravity [0, 0, $0]\n}"),
    ("unit after a number", "robot A {\n    joint j1 revolute on base { alpha = 90 $0 }\n}"),
    ("unit after a number, partial", "robot A {\n    joint j1 revolute on base { alpha = 90 de$0 }\n}"),
    ("unit in a compound", "robot A {\n    joint j1 revolute on base\n    link j1 { XX = 2 kg*$0 }\n}"),
    ("after use", "use $0"),
    ("after use std::", "use std::$0"),
    ("after use std::joints::", "use std::joints::$0"),
    ("after use std::joints::, partial", "use std::joints::sph$0"),
    ("use list", "use std::joints::{spherical, $0};"),
    ("joint_type body", "joint_type t {\n    $0\n}"),
    ("link body keyword", "robot A {\n    joint j1 revolute on base\n    link j1 $0\n}"),
    ("base keyword", "robot A {\n    base $0\n}"),
    ("inside a line comment", "robot A {\n    // joint $0\n}"),
    ("inside a block comment", "robot A {\n    /* joint $0 */\n}"),
    ("after an unterminated block comment", "robot A {\n    /* joint $0\n}"),
    ("at the end of a comment line", "// a comment$0"),
];

fn render_completions(a: &Analysis, path: &Path, offset: usize, text: &str) -> String {
    let items = a.completions(path, offset).unwrap();
    let mut s = String::new();
    let replace: Vec<String> = items
        .iter()
        .filter_map(|i| i.replace.clone())
        .map(|r| format!("{:?}", &text[r]))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    if !replace.is_empty() {
        s.push_str(&format!("  replace {}\n", replace.join(" ")));
    }
    let labels: Vec<String> = items
        .iter()
        .map(|i| match i.kind {
            robotc_ide::CompletionKind::Snippet => format!("{}(snippet)", i.label),
            k => format!("{}({k:?})", i.label),
        })
        .collect();
    if labels.is_empty() {
        s.push_str("  (nothing)\n");
    }
    for chunk in labels.chunks(6) {
        s.push_str(&format!("  {}\n", chunk.join(" ")));
    }
    s
}

#[test]
fn completion_in_every_context() {
    let mut out = String::new();
    for (name, fixture) in COMPLETION_CASES {
        let (text, offset) = cursor(fixture);
        let (host, path) = project(&text);
        let a = host.analysis();
        out.push_str(&format!("== {name}\n"));
        out.push_str(&render_completions(&a, &path, offset, &text));
    }
    insta::assert_snapshot!("completions", out);
}

#[test]
fn completion_details() {
    let (text, offset) = cursor("robot A {\n    joint j1 revolute on base { $0 }\n    joint j2 $0\n}");
    let (host, path) = project(&text);
    let a = host.analysis();
    let items = a.completions(&path, offset).unwrap();
    let alpha = items.iter().find(|i| i.label == "alpha").unwrap();
    assert_eq!(alpha.detail.as_deref(), Some("alpha — α(j) — twist angle between z(i) and z(j) about u(j) (angle)"));
    let (text, offset) = cursor("robot A {\n    joint j2 $0\n}");
    let (host, path) = project(&text);
    let items = host.analysis().completions(&path, offset).unwrap();
    let sph = items.iter().find(|i| i.label == "spherical").unwrap();
    assert_eq!(sph.detail.as_deref(), Some("std::joints — add `use`"));
    let (text, offset) = cursor("robot A {\n    $0\n}");
    let (host, path) = project(&text);
    let items = host.analysis().completions(&path, offset).unwrap();
    let joint = items.iter().find(|i| i.label == "joint" && i.is_snippet).unwrap();
    assert_eq!(
        joint.insert_text.as_deref(),
        Some("joint ${1:name} ${2|revolute,prismatic|} on ${3:antecedent} {\n    ${0}\n}")
    );
}

#[test]
fn completion_never_panics() {
    let mut texts: Vec<String> = vec![std_file("robots/rx90.symo"), std_file("joints.symo")];
    for entry in std::fs::read_dir(bad_dir()).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "symo") {
            texts.push(String::from_utf8_lossy(&std::fs::read(&p).unwrap()).into_owned());
        }
    }
    texts.push("robot A { joint j1 revolute on base { alpha = 90 deg·".into());
    texts.push("use std::joints::{".into());
    for text in texts {
        let (host, path) = project(&text);
        let a = host.analysis();
        for offset in 0..=text.len() + 1 {
            let items = a.completions(&path, offset).unwrap();
            for i in items {
                if let Some(r) = i.replace {
                    assert!(r.start <= offset && offset <= r.end, "{r:?} at {offset}");
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// semantic tokens

fn render_tokens(a: &Analysis, path: &Path, text: &str) -> String {
    let tokens = a.semantic_tokens(path).unwrap();
    let index = LineIndex::new(text);
    let mut out = String::new();
    let mut last_end = 0;
    for t in &tokens {
        assert!(t.range.start >= last_end, "sorted and non-overlapping");
        assert!(!text[t.range.clone()].contains('\n'), "one line");
        last_end = t.range.end;
        let lc = index.line_col(t.range.start);
        let mut mods = Vec::new();
        for (bit, name) in robotc_ide::modifiers::NAMES.iter().enumerate() {
            if t.modifiers & (1 << bit) != 0 {
                mods.push(*name);
            }
        }
        let mods = if mods.is_empty() { String::new() } else { format!(" [{}]", mods.join(",")) };
        out.push_str(&format!("{}:{} {:?}{} {}\n", lc.line + 1, lc.col + 1, t.kind, mods, &text[t.range.clone()]));
    }
    out
}

#[test]
fn semantic_tokens_of_rx90() {
    let text = std_file("robots/rx90.symo");
    let (host, path) = project(&text);
    insta::assert_snapshot!("semantic_tokens_rx90", render_tokens(&host.analysis(), &path, &text));
}

const TOKENS_FIXTURE: &str = "/* A block comment
   on two lines */
use std::joints::spherical;
/// A local type.
joint_type elbow { revolute { alpha = 90 deg } }
robot Arm {
    param D3 = 0.45 m // trailing
    param L = 2 * D3 + 10 mm
    joint j1 revolute on base
    joint j2 elbow on j1 { d = L, theta = t2 + sqrt(2) }
    joint wrist spherical passive on j2 { r = 0.1 m }
    frame tool on wrist { r = 5 cm }
    link j1 { XX = 0.1 kg·m², M = 5 kg }
    loop l {
        cut c revolute between j1 and j2
        closure { d = -0.1 m }
    }
}
";

#[test]
fn semantic_tokens_with_comments_and_units() {
    let (host, path) = project(TOKENS_FIXTURE);
    insta::assert_snapshot!("semantic_tokens_units", render_tokens(&host.analysis(), &path, TOKENS_FIXTURE));
}

// ---------------------------------------------------------------------------------------
// folding

const FOLDING_FIXTURE: &str = "// The header comment,
// on two lines.
use std::joints::spherical;
use std::joints::universal;

/* a block
   comment */
joint_type elbow {
    revolute {
        alpha = 90 deg
    }
}

robot Arm {
    joint j1 revolute on base {
        alpha = 90 deg
    }
    joint j2 revolute on j1 { d = 1 m } // one line: no fold
    base {
        Z = [
            [1, 0, 0, 0],
            [0, 1, 0, 0],
            [0, 0, 1, 0.5 m]
        ]
    }
    loop l {
        cut c revolute between j1 and j2
        closure { d = 1 m }
    }
}
";

#[test]
fn folding_every_construct() {
    let (host, path) = project(FOLDING_FIXTURE);
    let folds = host.analysis().folding_ranges(&path).unwrap();
    let index = LineIndex::new(FOLDING_FIXTURE);
    let mut out = String::new();
    for f in folds {
        let a = index.line_col(f.range.start);
        let b = index.line_col(f.range.end);
        let first = FOLDING_FIXTURE[f.range.clone()].lines().next().unwrap_or_default();
        out.push_str(&format!("{:?} {}-{} {}\n", f.kind, a.line + 1, b.line + 1, first));
    }
    insta::assert_snapshot!("folding", out);
}

// ---------------------------------------------------------------------------------------
// code actions

fn errors_and_targets(a: &Analysis, path: &Path) -> Vec<DiagnosticItem> {
    a.diagnostics(path).unwrap()
}

/// Applies `action` to the file, re-analyses it and checks that the diagnostic it fixes is
/// gone and that no new error appeared. Returns the new text.
fn check_fix(host: &mut AnalysisHost, path: &Path, text: &str, target: &DiagnosticItem, action: &CodeAction) -> String {
    let before = errors_and_targets(&host.analysis(), path);
    let (file, _) = &action.edit.edits[0];
    assert_eq!(file, path);
    let new_text = action.edit.apply(path, text);
    host.set_file_text(path, new_text.clone());
    let after = errors_and_targets(&host.analysis(), path);
    host.set_file_text(path, text.to_string());
    assert!(
        !after.iter().any(|d| d.code == target.code && d.message == target.message),
        "`{}` did not fix {} {}:\n{new_text}\n{after:#?}",
        action.title,
        target.code,
        target.message
    );
    // the loop checks (E06xx) run only once the geometry has no error, so a fix that removes
    // the last geometry error may reveal one: that is not an error the fix introduced
    let revealed =
        |d: &DiagnosticItem| d.code.starts_with("E06") && before.iter().any(|b| b.severity == Severity::Error);
    for d in after.iter().filter(|d| d.severity == Severity::Error && !revealed(d)) {
        assert!(
            before.iter().any(|b| b.code == d.code && b.message == d.message),
            "`{}` introduced {} {}:\n{new_text}",
            action.title,
            d.code,
            d.message
        );
    }
    new_text
}

const FIX_CASES: &[(&str, &str, &str)] = &[
    (
        "E0401",
        "active cut joint",
        "robot P {\n    joint j1 revolute on base\n    joint j2 revolute passive on j1 { d = 0.3 m }\n    joint j3 revolute passive on base { d = 0.1 m }\n    loop closing {\n        cut j4 revolute ac$0tive between j2 and j3 { d = 0.3 m }\n        closure { d = -0.1 m }\n    }\n}\n",
    ),
    (
        "E0101",
        "unknown symbol, a typo",
        "robot Arm {\n    param D3 = 0.45 m\n    joint j1 revolute on base\n    joint j2 revolute on j1 { d = D3 }\n    joint j3 revolute on j2 { d = D$033 }\n}\n",
    ),
    (
        "E0101",
        "unknown symbol, no close name",
        "robot Arm {\n    joint j1 revolute on base\n    joint j2 revolute on j1 { d = LEN$0GTH }\n}\n",
    ),
    (
        "E0101",
        "unknown antecedent",
        "robot Arm {\n    joint j1 revolute on base\n    joint j2 revolute on j1$01 { alpha = 90 deg }\n}\n",
    ),
    (
        "W0304",
        "degrees without a unit",
        "robot Arm {\n    joint j1 revolute on base\n    joint j2 revolute on j1 { alpha = 9$00 }\n    joint j3 revolute on j2 { alpha = -45, d = 0.4 m }\n}\n",
    ),
    (
        "W0304",
        "negative degrees without a unit",
        "robot Arm {\n    joint j1 revolute on base\n    joint j3 revolute on j1 { alpha = -4$05, d = 0.4 m }\n}\n",
    ),
    (
        "W0304",
        "radians in degrees",
        "robot Arm {\n    joint j1 revolute on base\n    joint j2 revolute on j1 { alpha = 1.5708$0 deg }\n}\n",
    ),
    (
        "E0301",
        "antecedent declared later",
        "robot Arm {\n    joint j1 revolute on base\n    joint j3 revolute on j$02 { d = 0.4 m }\n    joint j2 revolute on j1 { alpha = 90 deg }\n}\n",
    ),
    (
        "W0302",
        "unused parameter",
        "robot Arm {\n    param D3 = 0.45 m\n    param R$0L4 = 0.45 m\n    joint j1 revolute on base\n    joint j2 revolute on j1 { alpha = 90 deg, d = D3 }\n}\n",
    ),
];

#[test]
fn quick_fixes_remove_their_diagnostic() {
    let mut out = String::new();
    for (code, name, fixture) in FIX_CASES {
        let (text, offset) = cursor(fixture);
        let (mut host, path) = project(&text);
        let a = host.analysis();
        let target = a
            .diagnostics(&path)
            .unwrap()
            .into_iter()
            .find(|d| d.code == *code && d.range.start <= offset && offset <= d.range.end)
            .unwrap_or_else(|| panic!("{name}: no {code} at the cursor"));
        let actions: Vec<CodeAction> = a
            .code_actions(&path, offset..offset)
            .unwrap()
            .into_iter()
            .filter(|x| x.kind == ActionKind::QuickFix && x.diagnostic_code == Some(*code))
            .collect();
        assert!(!actions.is_empty(), "{name}: no fix for {code}");
        // a write to the host waits for its snapshots
        drop(a);
        out.push_str(&format!("== {code} {name}\n"));
        for action in &actions {
            let new_text = check_fix(&mut host, &path, &text, &target, action);
            let preferred = if action.is_preferred { " (preferred)" } else { "" };
            out.push_str(&format!("-- {}{preferred}\n{new_text}", action.title));
        }
    }
    insta::assert_snapshot!("quick_fixes", out);
}

/// Every quick fix offered for a diagnostic of the bad-input fixtures fixes it.
#[test]
fn quick_fixes_of_the_bad_fixtures() {
    let dir = bad_dir();
    let mut host = AnalysisHost::new(&dir);
    let mut fixed = 0;
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "symo"))
        .collect();
    paths.sort();
    for path in paths {
        let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
        host.set_file_text(&path, text.clone());
        let a = host.analysis();
        let mut todo = Vec::new();
        for d in a.diagnostics(&path).unwrap() {
            let actions = a.code_actions(&path, d.range.clone()).unwrap();
            for action in actions.into_iter().filter(|x| x.diagnostic_code == Some(d.code)) {
                todo.push((d.clone(), action));
            }
        }
        drop(a);
        for (d, action) in todo {
            check_fix(&mut host, &path, &text, &d, &action);
            fixed += 1;
        }
    }
    assert!(fixed >= 10, "{fixed}");
}

const REFACTOR_CASES: &[(&str, &str)] = &[
    ("90 deg", "robot A { joint j1 revolute on base { alpha = 9$00 deg } }"),
    ("-90 deg", "robot A { joint j1 revolute on base { alpha = -90$0 deg } }"),
    ("120 deg", "robot A { joint j1 revolute on base { alpha = 120 d$0eg } }"),
    ("180 deg", "robot A { joint j1 revolute on base { alpha = $0180 deg } }"),
    ("22.5 deg", "robot A { joint j1 revolute on base { alpha = 22.5$0 deg } }"),
    ("a / 45 deg", "robot A { param a\n joint j1 revolute on base { alpha = a / 4$05 deg } }"),
    ("1.5 rad", "robot A { joint j1 revolute on base { alpha = 1.5$0 rad } }"),
    ("bare 0.5 in an angle field", "robot A { joint j1 revolute on base { theta = t1 + 0.$05 } }"),
    ("in a joint type", "joint_type t { revolute { gamma = 3$00 deg } }"),
];

#[test]
fn angle_conversion_refactor() {
    let mut out = String::new();
    for (name, fixture) in REFACTOR_CASES {
        let (text, offset) = cursor(fixture);
        let (mut host, path) = project(&text);
        let a = host.analysis();
        let before: Vec<DiagnosticItem> = a.diagnostics(&path).unwrap();
        let actions: Vec<CodeAction> = a
            .code_actions(&path, offset..offset)
            .unwrap()
            .into_iter()
            .filter(|x| x.kind == ActionKind::Refactor)
            .collect();
        assert_eq!(actions.len(), 1, "{name}");
        drop(a);
        let new_text = actions[0].edit.apply(&path, &text);
        host.set_file_text(&path, new_text.clone());
        let after = host.analysis().diagnostics(&path).unwrap();
        // the loop checks (E06xx) run only once the geometry has no error, so a fix that removes
        // the last geometry error may reveal one: that is not an error the fix introduced
        let revealed =
            |d: &DiagnosticItem| d.code.starts_with("E06") && before.iter().any(|b| b.severity == Severity::Error);
        for d in after.iter().filter(|d| d.severity == Severity::Error && !revealed(d)) {
            assert!(before.iter().any(|b| b.code == d.code), "{name}: {d:?}");
        }
        out.push_str(&format!("== {name}: {}\n{new_text}\n", actions[0].title));
    }
    insta::assert_snapshot!("angle_refactor", out);
}
