//! The data-driven suite of broken URDFs.
//!
//! Every `tests/fixtures/urdf/bad/NN_short_name.urdf` holds one realistic mistake (a few hold
//! several independent ones). Its first lines list every error the reader must report for it,
//! in document order, one XML comment each:
//!
//! ```text
//! <!-- expect: 12:23 the parent link `panda_lnk3` does not exist -->
//! <!-- help: did you mean `panda_link3`? -->
//! ```
//!
//! that is the 1-based `LINE:COL` of the error (columns in characters, lines counted in the
//! whole file, these comments included) and a substring of its message; an optional `help:`
//! line right after gives a substring of its hint. The check is exact: `robotc_urdf::read`
//! must fail with exactly these errors, in this order, at these positions, and never panic.
//! Besides, the real URDFs of `tests/fixtures/urdf/real/` read without error.

use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use robotc_urdf::model::UrdfError;

/// The least number of fixtures the suite must hold.
const MIN_FIXTURES: usize = 30;

fn fixtures(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf").join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "urdf"))
        .collect();
    files.sort();
    files
}

/// One `expect:` line and its optional `help:` line.
#[derive(Debug)]
struct Expectation {
    line: u32,
    col: u32,
    message: String,
    help: Option<String>,
}

/// The content of `<!-- KEY: … -->`, if `line` is such a comment.
fn comment<'l>(line: &'l str, key: &str) -> Option<&'l str> {
    let body = line.trim().strip_prefix("<!--")?.strip_suffix("-->")?.trim();
    Some(body.strip_prefix(key)?.strip_prefix(':')?.trim())
}

/// The header of a fixture: its leading `expect:` and `help:` comments.
fn expectations(text: &str) -> Result<Vec<Expectation>, String> {
    let mut out: Vec<Expectation> = Vec::new();
    for line in text.lines() {
        if let Some(body) = comment(line, "expect") {
            let (at, message) = body.split_once(' ').ok_or_else(|| format!("bad expect line: {line}"))?;
            let (l, c) = at.split_once(':').ok_or_else(|| format!("bad position in: {line}"))?;
            let parse = |s: &str| s.parse::<u32>().map_err(|e| format!("bad position in {line}: {e}"));
            out.push(Expectation { line: parse(l)?, col: parse(c)?, message: message.to_string(), help: None });
        } else if let Some(body) = comment(line, "help") {
            let last = out.last_mut().ok_or_else(|| "a help: line before any expect: line".to_string())?;
            last.help = Some(body.to_string());
        } else {
            break;
        }
    }
    if out.is_empty() {
        return Err("no `<!-- expect: LINE:COL message -->` line at the top".into());
    }
    Ok(out)
}

fn show(errors: &[UrdfError]) -> String {
    let mut s = String::new();
    for e in errors {
        let _ = writeln!(s, "    {}:{} {} (hint: {:?})", e.pos.line, e.pos.col, e.message, e.hint);
    }
    s
}

/// Why a fixture fails its expectations, if it does.
fn check(path: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let expected = expectations(&text)?;
    let result =
        catch_unwind(AssertUnwindSafe(|| robotc_urdf::read(&text))).map_err(|_| "the reader panicked".to_string())?;
    let actual = match result {
        Ok(_) => return Err("read without error".into()),
        Err(errors) => errors,
    };
    let matches = expected.len() == actual.len()
        && expected.iter().zip(&actual).all(|(x, a)| {
            (a.pos.line, a.pos.col) == (x.line, x.col)
                && a.message.contains(&x.message)
                && x.help.as_ref().is_none_or(|h| a.hint.as_ref().is_some_and(|ah| ah.contains(h)))
        });
    if matches {
        Ok(())
    } else {
        let mut want = String::new();
        for x in &expected {
            let _ = writeln!(want, "    {}:{} {} (help: {:?})", x.line, x.col, x.message, x.help);
        }
        Err(format!("expected\n{want}  got\n{}", show(&actual)))
    }
}

#[test]
fn every_broken_urdf_gets_exactly_its_expected_errors() {
    let files = fixtures("bad");
    assert!(files.len() >= MIN_FIXTURES, "{} fixtures, fewer than {MIN_FIXTURES}", files.len());
    let mut failures = String::new();
    for path in &files {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("?");
        let well_named = name.len() > 3 && name[..2].bytes().all(|b| b.is_ascii_digit()) && &name[2..3] == "_";
        if !well_named {
            let _ = writeln!(failures, "{name}: not named NN_short_name.urdf");
        }
        if let Err(why) = check(path) {
            let _ = writeln!(failures, "{name}: {why}");
        }
    }
    assert!(failures.is_empty(), "\n{failures}");
}

#[test]
fn the_real_urdfs_read_without_error() {
    let files = fixtures("real");
    assert_eq!(files.len(), 4, "{files:?}");
    for path in files {
        let text = std::fs::read_to_string(&path).expect("readable");
        if let Err(errors) = robotc_urdf::read(&text) {
            panic!("{}:\n{}", path.display(), show(&errors));
        }
    }
}
