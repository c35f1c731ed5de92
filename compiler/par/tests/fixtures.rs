//! Data-driven tests over `tests/fixtures/`.
//!
//! - every `*.par` reads without error, is stable through `write_par` (reading what was written
//!   gives the same robot), and translates (as `robotc import par` does, the header stating the
//!   encoding) into `.symo` that `robotc_syntax` parses without errors and that equals the
//!   checked-in `*.symo` next to it (set `UPDATE_FIXTURES=1` to rewrite those);
//! - every `bad/*.par` fails, with exactly the errors its header announces:
//!   `(* expect: line N:C: message substring *)` (line and column), or `line N: …` (any
//!   column), one such line per expected error.

use std::fs;
use std::path::{Path, PathBuf};

use robotc_par::{import, read_par, write_par};

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "par"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no fixtures in {}", dir.display());
    files
}

fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn check_fixture(path: &Path) -> Result<(), String> {
    let bytes = fs::read(path).unwrap();
    let imported = import(&bytes).map_err(|errors| format!("import failed: {errors:#?}"))?;
    let robot = imported.robot.clone();

    let written = write_par(&robot);
    let again = read_par(written.as_bytes())
        .map_err(|errors| format!("reading write_par's output failed: {errors:#?}\n{written}"))?;
    if again != robot {
        return Err(format!("not stable through write_par:\n first: {robot:?}\nsecond: {again:?}\n{written}"));
    }
    if write_par(&again) != written {
        return Err("write_par is not a fixed point".to_string());
    }

    let symo = imported.symo();
    let (_, diagnostics) = robotc_syntax::parse(&symo);
    if !diagnostics.is_empty() {
        return Err(format!("to_symo's output has syntax errors: {diagnostics:#?}\n{symo}"));
    }
    let expected_path = path.with_extension("symo");
    if std::env::var_os("UPDATE_FIXTURES").is_some() {
        fs::write(&expected_path, &symo).unwrap();
        return Ok(());
    }
    let expected = fs::read_to_string(&expected_path)
        .map_err(|e| format!("{}: {e} (run with UPDATE_FIXTURES=1 to create it)", expected_path.display()))?;
    if expected != symo {
        return Err(format!(
            "to_symo differs from {} (run with UPDATE_FIXTURES=1 to accept):\n--- expected\n{expected}\n--- actual\n{symo}",
            expected_path.display()
        ));
    }
    Ok(())
}

#[test]
fn fixtures_read_round_trip_and_translate() {
    let failures: Vec<String> = files(&fixtures_dir())
        .iter()
        .filter_map(|path| check_fixture(path).err().map(|e| format!("{}: {e}", path.display())))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// `(line, column, substring)` from the `(* expect: line N:C: text *)` header lines (the
/// column is optional: `line N: text`).
fn expectations(text: &str) -> Vec<(usize, Option<usize>, String)> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("(* expect: line ")?.strip_suffix("*)"))
        .map(|rest| {
            let (line, rest) = rest.split_once(':').expect("`line N: message`");
            let (column, message) = match rest.split_once(':') {
                Some((column, message)) if column.bytes().all(|b| b.is_ascii_digit()) => {
                    (Some(column.parse().expect("a column number")), message)
                }
                _ => (None, rest),
            };
            (line.trim().parse().expect("a line number"), column, message.trim().to_string())
        })
        .collect()
}

#[test]
fn bad_fixtures_fail_with_the_announced_errors() {
    let mut failures = Vec::new();
    for path in files(&fixtures_dir().join("bad")) {
        let bytes = fs::read(&path).unwrap();
        let expected = expectations(&String::from_utf8_lossy(&bytes));
        assert!(!expected.is_empty(), "{}: no `(* expect: line N: message *)` header", path.display());
        let errors = match read_par(&bytes) {
            Ok(robot) => {
                failures.push(format!("{}: read without error: {robot:?}", path.display()));
                continue;
            }
            Err(errors) => errors,
        };
        for (line, column, message) in &expected {
            let at = |e: &robotc_par::ParError| e.line == *line && column.is_none_or(|c| e.column == c);
            if !errors.iter().any(|e| at(e) && e.message.contains(message.as_str())) {
                failures.push(format!(
                    "{}: no error at line {line}, column {column:?} containing {message:?}; got {errors:#?}",
                    path.display()
                ));
            }
        }
        if errors.len() != expected.len() {
            failures.push(format!("{}: {} errors expected, got {errors:#?}", path.display(), expected.len()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn fixture_facts() {
    let read = |name: &str| read_par(&fs::read(fixtures_dir().join(name)).unwrap()).unwrap();
    let latin1 = read("rx90_numeric_latin1.par");
    let bytes = fs::read(fixtures_dir().join("rx90_numeric_latin1.par")).unwrap();
    assert_eq!(import(&bytes).unwrap().encoding, robotc_par::Encoding::Latin1);
    assert!(import(&bytes).unwrap().symo().contains("read as Latin-1 (Windows-1252), the whole file"));
    assert_eq!(latin1.name, "RX90N");
    assert_eq!(latin1.d[2], "0.45");
    assert_eq!(latin1.g, ["0", "0", "-9.81"]);
    let crlf = read("tree3_numeric_crlf.par");
    assert_eq!((crlf.structure, crlf.ant.as_slice()), (1, [0, 1, 1].as_slice()));
    let sr400 = read("sr400.par");
    assert_eq!((sr400.nf, sr400.nl, sr400.nj, sr400.loops()), (10, 8, 9, 1));
    assert_eq!(sr400.gamma[9], "pi/2");
    let mobile = read("planar_mobile.par");
    assert!(mobile.is_mobile);
    assert_eq!(mobile.base_dynamic.get("M").map(String::as_str), Some("0"));
    assert_eq!(mobile.dynamic["M"].len(), 7);
    let machine = read("high_speed_machine.par");
    assert_eq!(machine.eta.iter().filter(|&&e| e == 1).count(), 10);
    assert_eq!(machine.k[12], "2.5e5");
    let features = read("features.par");
    assert_eq!(features.nf, 4);
    assert_eq!(features.structure, 0);
    assert_eq!(features.theta[1], "q2 - pi/2");
    assert_eq!(features.r[3], "1.5e-3 + sin(pi/6)*ltool");
    assert_eq!(features.theta[3], "-beta/2");
    assert_eq!(features.dynamic["XX"][1], "0.25");
}
