//! The data-driven bad-input suite.
//!
//! Every `tests/fixtures/bad/NNN_short_name.symo` holds one mistake a user makes (a few hold
//! two related ones). Its header lists every diagnostic the compiler must report for it, one
//! per line:
//!
//! ```text
//! // expect: E0101 4:26-4:29 unknown link
//! ```
//!
//! that is the code, the primary span as 1-based `LINE:COL-LINE:COL` (columns in bytes of the
//! text as loaded, UTF-8) and a substring of the message. A `// help:` line right after it
//! gives a substring of the diagnostic's hint (`// help: write `-0.425 m``). The check is
//! exact: the file must produce the same multiset of (code, span), each message (and hint)
//! containing its substring, and no other diagnostic. The pipeline is the real one (`Workspace` + `file_diagnostics`), with
//! `tests/fixtures/bad` as the project root (it holds a `robotc.toml`) so that fixtures can
//! `use lib::...` modules; those modules must raise no diagnostic themselves.
//!
//! Besides, the suite checks that the pipeline never panics, that the severities are those of
//! the table in `docs/language.md`, and that the fixtures cover every code of that table.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use robotc_db::{Workspace, queries};
use robotc_syntax::{LineIndex, Severity};

/// Codes of the docs table that no input can produce today, with the reason.
///
/// Two remarks on codes that are reachable only in part:
/// - E0404 (more active joints than joints of the tree): tree frames are active only when they
///   are joints (σ ≠ 2) and closure frames never are, so the count can exceed the tree's
///   joints only through an active cut joint, which is E0401. E0404 therefore never comes
///   alone (fixture 079 has both).
const UNREACHABLE: &[(&str, &str)] = &[(
    "E0604",
    "a non-finite loop parameter is reported at the source first (E0203-E0207), and the loop checks do \
     not run on a robot with geometry errors; E0604 guards the solver's other callers \
     (compiler/models/tests/loops.rs)",
)];

/// Codes the compiler produces that the docs table does not list.
const UNDOCUMENTED: &[(&str, &str)] = &[];

/// The least number of fixtures the suite must hold.
const MIN_FIXTURES: usize = 45;

fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/bad")
}

/// A 1-based line and byte column.
type Pos = (u32, u32);

fn show_span((start, end): (Pos, Pos)) -> String {
    format!("{}:{}-{}:{}", start.0, start.1, end.0, end.1)
}

/// One `// expect:` line.
#[derive(Debug)]
struct Expectation {
    code: String,
    span: (Pos, Pos),
    message: String,
    /// A substring of the hint, from a `// help:` line.
    help: Option<String>,
}

/// One diagnostic reported by the pipeline, positioned.
#[derive(Debug)]
struct Actual {
    code: &'static str,
    severity: Severity,
    span: (Pos, Pos),
    message: String,
    hint: Option<String>,
}

fn parse_pos(s: &str) -> Option<Pos> {
    let (line, col) = s.split_once(':')?;
    let (line, col): (u32, u32) = (line.parse().ok()?, col.parse().ok()?);
    (line >= 1 && col >= 1).then_some((line, col))
}

/// The expectations of the header: the leading `//` lines, of which the `// expect:` ones.
fn parse_expectations(text: &str) -> Result<Vec<Expectation>, String> {
    let mut out: Vec<Expectation> = Vec::new();
    let mut previous_was_expect = false;
    for (number, line) in text.lines().enumerate() {
        let line = line.trim_end_matches('\r');
        if !line.starts_with("//") {
            break;
        }
        let bad = |why: &str| format!("line {}: {why}: `{line}`", number + 1);
        if let Some(help) = line.strip_prefix("// help:") {
            let help = help.trim();
            match out.last_mut() {
                _ if help.is_empty() => return Err(bad("no hint substring")),
                Some(Expectation { help: h @ None, .. }) if previous_was_expect => *h = Some(help.to_string()),
                _ => return Err(bad("a `// help:` line must follow an `// expect:` line")),
            }
            previous_was_expect = false;
            continue;
        }
        previous_was_expect = false;
        let Some(rest) = line.strip_prefix("// expect:") else { continue };
        let mut parts = rest.trim().splitn(3, ' ');
        let code = parts.next().unwrap_or_default();
        let span = parts.next().ok_or_else(|| bad("no span"))?;
        let message = parts.next().map(str::trim).unwrap_or_default();
        let valid_code = code.len() == 5
            && matches!(code.as_bytes()[0], b'E' | b'W' | b'H')
            && code[1..].bytes().all(|b| b.is_ascii_digit());
        if !valid_code {
            return Err(bad("the code must look like E0101, W0303 or H0401"));
        }
        let (start, end) = span.split_once('-').ok_or_else(|| bad("the span must be LINE:COL-LINE:COL"))?;
        let (Some(start), Some(end)) = (parse_pos(start), parse_pos(end)) else {
            return Err(bad("the span must be LINE:COL-LINE:COL, 1-based"));
        };
        if end < start {
            return Err(bad("the span ends before it starts"));
        }
        if message.is_empty() {
            return Err(bad("no message substring"));
        }
        out.push(Expectation { code: code.to_string(), span: (start, end), message: message.to_string(), help: None });
        previous_was_expect = true;
    }
    Ok(out)
}

/// What the pipeline says of a fixture.
struct Analysis {
    text: String,
    diagnostics: Vec<Actual>,
    /// Diagnostics of the project modules the fixture loaded (there must be none).
    in_modules: Vec<String>,
}

fn analyse(path: &Path, display: &str) -> Result<Analysis, String> {
    let mut ws = Workspace::for_file(path).map_err(|e| format!("workspace: {e}"))?;
    let file = ws.load(path, display).map_err(|e| format!("load: {e}"))?;
    let db = &ws.db;
    let text = file.text(db).clone();
    let index = LineIndex::new(&text);
    let pos = |offset: usize| {
        let lc = index.line_col(offset);
        (lc.line + 1, lc.col + 1)
    };
    let diagnostics = queries::file_diagnostics(db, file)
        .iter()
        .map(|d| Actual {
            code: d.code,
            severity: d.severity,
            span: (pos(d.span.start), pos(d.span.end)),
            message: d.message.clone(),
            hint: d.hint.clone(),
        })
        .collect();
    let in_modules = ws
        .files()
        .filter(|&f| f != file)
        .flat_map(|f| {
            queries::file_diagnostics(db, f).iter().map(move |d| format!("{}: {} {}", f.path(db), d.code, d.message))
        })
        .collect();
    Ok(Analysis { text, diagnostics, in_modules })
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic with a non-string payload".to_string()
    }
}

/// Matches the expectations against the diagnostics; `None` when they agree exactly.
fn compare(expected: &[Expectation], actual: &[Actual]) -> Option<String> {
    let mut taken = vec![false; actual.len()];
    let mut matched: Vec<Option<usize>> = Vec::with_capacity(expected.len());
    for e in expected {
        let found = actual.iter().enumerate().position(|(i, a)| {
            !taken[i]
                && a.code == e.code
                && a.span == e.span
                && a.message.contains(&e.message)
                && e.help.as_ref().is_none_or(|h| a.hint.as_ref().is_some_and(|hint| hint.contains(h)))
        });
        if let Some(i) = found {
            taken[i] = true;
        }
        matched.push(found);
    }
    if matched.iter().all(Option::is_some) && taken.iter().all(|&t| t) {
        return None;
    }
    let mut table = String::new();
    let _ = writeln!(table, "    {:<6} {:<5} {:<15} message", "", "code", "span");
    for (e, m) in expected.iter().zip(&matched) {
        match m {
            Some(i) => {
                let _ =
                    writeln!(table, "    {:<6} {:<5} {:<15} {}", "ok", e.code, show_span(e.span), actual[*i].message);
            }
            None => {
                let _ = writeln!(
                    table,
                    "    {:<6} {:<5} {:<15} expected, not reported: \"{}\"{}",
                    "MISS",
                    e.code,
                    show_span(e.span),
                    e.message,
                    e.help.as_ref().map_or(String::new(), |h| format!(" with help \"{h}\""))
                );
            }
        }
    }
    for (a, _) in actual.iter().zip(&taken).filter(|(_, t)| !**t) {
        let _ = writeln!(
            table,
            "    {:<6} {:<5} {:<15} reported, not expected: {}",
            "EXTRA",
            a.code,
            show_span(a.span),
            a.message
        );
    }
    let _ = writeln!(table, "    all the diagnostics reported, as header lines:");
    for a in actual {
        let _ = writeln!(table, "      // expect: {} {} {}", a.code, show_span(a.span), a.message);
        if let Some(hint) = &a.hint {
            let _ = writeln!(table, "      // help: {hint}");
        }
    }
    Some(table)
}

/// The table of diagnostic codes of docs/language.md: code → severity. Every row starts with the
/// anchor the editor's links open (`<a id="e0301"></a>E0301`, the `codeDescription.href` of the
/// language server).
fn documented_codes() -> BTreeMap<String, String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/language.md");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let section = text.split("## Diagnostics").nth(1).expect("docs/language.md has a Diagnostics section");
    let mut codes = BTreeMap::new();
    for line in section.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if let [_, cell, severity, _, ..] = cells.as_slice() {
            let code = cell.rsplit("</a>").next().unwrap_or(cell);
            if code.len() == 5 && code[1..].bytes().all(|b| b.is_ascii_digit()) {
                let anchored = format!("<a id=\"{}\"></a>{code}", code.to_ascii_lowercase());
                assert_eq!(*cell, anchored, "docs/language.md: the row of {code} must start with its anchor");
                codes.insert(code.to_string(), severity.to_string());
            }
        }
    }
    assert!(codes.len() >= 30, "the code table of docs/language.md was not found: {codes:?}");
    codes
}

/// The fixtures, sorted by name.
fn fixtures() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(fixtures_dir())
        .expect("tests/fixtures/bad exists")
        .map(|entry| entry.expect("readable directory").path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "symo"))
        .collect();
    paths.sort();
    paths
}

fn valid_fixture_name(name: &str) -> bool {
    let Some(stem) = name.strip_suffix(".symo") else { return false };
    let (number, rest) = stem.split_at(stem.len().min(4));
    number.len() == 4
        && number[..3].bytes().all(|b| b.is_ascii_digit())
        && number.ends_with('_')
        && !rest.is_empty()
        && rest.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
}

#[test]
fn bad_inputs_report_exactly_the_expected_diagnostics() {
    let documented = documented_codes();
    let paths = fixtures();
    let mut failures: Vec<String> = Vec::new();
    let mut covered: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut numbers: BTreeMap<String, String> = BTreeMap::new();

    for path in &paths {
        let name = path.file_name().expect("a file name").to_string_lossy().into_owned();
        let display = format!("tests/fixtures/bad/{name}");
        let mut problems: Vec<String> = Vec::new();

        if !valid_fixture_name(&name) {
            problems.push("the name must be NNN_short_name.symo (lowercase, digits, `_`)".to_string());
        }
        if let Some(other) = numbers.insert(name.get(..3).unwrap_or(&name).to_string(), name.clone()) {
            problems.push(format!("its number is also the number of {other}"));
        }

        let analysis = match catch_unwind(AssertUnwindSafe(|| analyse(path, &display))) {
            Ok(Ok(analysis)) => analysis,
            Ok(Err(e)) => {
                failures.push(format!("{display}: could not be analysed: {e}"));
                continue;
            }
            Err(payload) => {
                failures.push(format!("{display}: the pipeline PANICKED: {}", panic_message(payload.as_ref())));
                continue;
            }
        };

        match parse_expectations(&analysis.text) {
            Err(e) => problems.push(format!("malformed header: {e}")),
            Ok(expected) if expected.is_empty() => {
                problems.push("no `// expect:` line: every fixture states the diagnostics it must raise".to_string())
            }
            Ok(expected) => {
                if let Some(table) = compare(&expected, &analysis.diagnostics) {
                    problems.push(format!("the diagnostics differ from the expectations:\n{table}"));
                } else {
                    for e in &expected {
                        covered.entry(e.code.clone()).or_default().push(name.clone());
                    }
                }
            }
        }
        for d in &analysis.diagnostics {
            match documented.get(d.code) {
                Some(severity) if severity != d.severity.as_str() => problems.push(format!(
                    "{} is reported as {} but docs/language.md says {severity}",
                    d.code,
                    d.severity.as_str()
                )),
                Some(_) => {}
                None if UNDOCUMENTED.iter().any(|(c, _)| *c == d.code) => {}
                None => problems.push(format!("{} is not in the table of docs/language.md", d.code)),
            }
        }
        for m in &analysis.in_modules {
            problems.push(format!("a project module it uses has a diagnostic: {m}"));
        }
        if !problems.is_empty() {
            failures.push(format!("{display}:\n  {}", problems.join("\n  ")));
        }
    }

    if paths.len() < MIN_FIXTURES {
        failures.push(format!("only {} fixtures in tests/fixtures/bad, at least {MIN_FIXTURES} expected", paths.len()));
    }
    let unreachable: BTreeSet<&str> = UNREACHABLE.iter().map(|(c, _)| *c).collect();
    let missing: Vec<&str> = documented
        .keys()
        .map(String::as_str)
        .filter(|c| !covered.contains_key(*c) && !unreachable.contains(c))
        .collect();
    if !missing.is_empty() {
        failures.push(format!(
            "codes of docs/language.md that no passing fixture covers (add a fixture, or prove them unreachable in UNREACHABLE): {}",
            missing.join(", ")
        ));
    }
    for (code, _) in UNREACHABLE {
        if covered.contains_key(*code) {
            failures.push(format!("{code} is listed as unreachable but a fixture produces it"));
        }
    }
    for (code, _) in UNDOCUMENTED {
        if documented.contains_key(*code) {
            failures.push(format!("{code} is now in docs/language.md: remove it from UNDOCUMENTED"));
        }
    }

    if !failures.is_empty() {
        panic!("{} of {} bad-input fixtures failed:\n\n{}\n", failures.len(), paths.len(), failures.join("\n\n"));
    }
    eprintln!(
        "{} fixtures, {} codes covered: {}",
        paths.len(),
        covered.len(),
        covered.keys().cloned().collect::<Vec<_>>().join(" ")
    );
}

#[test]
fn expectation_headers_parse() {
    let text = "// expect: E0101 4:26-4:29 unknown link `j11`\n// a description\n// expect: W0303 1:1-1:1 missing unit\nrobot A {}\n// expect: E0002 9:9-9:9 not in the header\n";
    let e = parse_expectations(text).expect("valid");
    assert_eq!(e.len(), 2);
    assert_eq!(e[0].code, "E0101");
    assert_eq!(e[0].span, ((4, 26), (4, 29)));
    assert_eq!(e[0].message, "unknown link `j11`");
    assert_eq!(e[1].span, ((1, 1), (1, 1)));
    assert_eq!(e[0].help, None);
    let e = parse_expectations("// expect: W0303 1:1-1:3 missing unit\n// help: write `-0.425 m`\nrobot A {}\n")
        .expect("valid");
    assert_eq!(e[0].help.as_deref(), Some("write `-0.425 m`"));
    for bad in [
        "// expect: E101 1:1-1:2 x",
        "// expect: E0101 1:1 x",
        "// expect: E0101 0:1-1:2 x",
        "// expect: E0101 2:1-1:2 x",
        "// expect: E0101 1:1-1:2",
        "// help: a hint with no expectation",
        "// expect: E0101 1:1-1:2 x\n// a comment\n// help: not right after it",
        "// expect: E0101 1:1-1:2 x\n// help:",
    ] {
        assert!(parse_expectations(bad).is_err(), "{bad}");
    }
    assert!(valid_fixture_name("012_unknown_symbol.symo"));
    assert!(!valid_fixture_name("12_unknown_symbol.symo"));
    assert!(!valid_fixture_name("012-unknown.symo"));
    assert!(!valid_fixture_name("012_.symo"));
}
