//! SYMORO+ `.par` files: `robotc table` of the imported robot equals the `.par` tables, and
//! import → export → import is stable. Fixtures: `compiler/par/tests/fixtures/*.par`. Import
//! never guesses: with a malformed value spliced in, a fixture gives errors with a place, or a
//! `.symo` that checks without error through the real front end.

use std::path::{Path, PathBuf};

use robotc_db::{RootDatabase, SourceFile, queries};
use robotc_ir::Robot;
use robotc_par::{ParRobot, from_robot, import, read_par, to_symo, write_par};

#[path = "../../compiler/par/tests/common/malformed.rs"]
mod malformed;

fn fixtures() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../compiler/par/tests/fixtures");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "par"))
        .collect();
    out.sort();
    out
}

/// The errors of a `.symo` text through the front end (`robotc check`'s diagnostics).
fn front_end_errors(db: &RootDatabase, file: SourceFile, text: &str) -> Vec<String> {
    queries::file_diagnostics(db, file)
        .iter()
        .filter(|d| d.severity == robotc_syntax::Severity::Error)
        .map(|d| format!("{} {} at {:?}", d.code, d.message, text.get(d.span.clone())))
        .collect()
}

/// The robot a `.symo` text lowers to; panics on errors.
fn lower(text: &str, label: &str) -> Robot {
    let db = RootDatabase::new();
    let file = SourceFile::new(&db, format!("{label}.symo"), String::new(), text.to_string());
    let errors = front_end_errors(&db, file, text);
    assert!(errors.is_empty(), "{label}: {errors:#?}\n{text}");
    let loc = queries::robots(&db, file)[0];
    queries::robot_ir(&db, loc).clone().unwrap()
}

/// A cell with `Pi`, no spaces, symbols renamed as the import renamed them, and every
/// numeric literal written as the shortest f64 (`1.5e-3` and `0.0015` are one number).
fn normalize(value: &str, renames: &[(String, String)]) -> String {
    let text = value.replace("pi", "Pi").replace(' ', "");
    let mut out = String::new();
    let mut chars = text.char_indices().peekable();
    while let Some((start, c)) = chars.next() {
        let starts_number = c.is_ascii_digit() && !out.ends_with(|p: char| p.is_alphanumeric() || p == '_');
        if !starts_number {
            if c.is_alphabetic() || c == '_' {
                let mut end = start + c.len_utf8();
                while let Some(&(i, n)) = chars.peek() {
                    if !(n.is_alphanumeric() || n == '_') {
                        break;
                    }
                    end = i + n.len_utf8();
                    chars.next();
                }
                let word = &text[start..end];
                out.push_str(renames.iter().find(|(from, _)| from == word).map(|(_, to)| to.as_str()).unwrap_or(word));
            } else {
                out.push(c);
            }
            continue;
        }
        let mut end = start + 1;
        let mut previous = c;
        while let Some(&(i, n)) = chars.peek() {
            let exponent_sign = (n == '-' || n == '+') && (previous == 'e' || previous == 'E');
            if !(n.is_ascii_digit() || n == '.' || n == 'e' || n == 'E' || exponent_sign) {
                break;
            }
            previous = n;
            end = i + 1;
            chars.next();
        }
        let literal = &text[start..end];
        out.push_str(&literal.parse::<f64>().map(|v| v.to_string()).unwrap_or_else(|_| literal.to_string()));
    }
    out
}

/// The renames `to_symo` lists in its `a → b` comment.
fn renames(symo: &str) -> Vec<(String, String)> {
    symo.lines()
        .filter(|l| l.trim_start().starts_with("//") && l.contains('→'))
        .flat_map(|l| l.split([':', ',']).map(str::to_string).collect::<Vec<_>>())
        .filter_map(|part| {
            let (a, b) = part.split_once('→')?;
            Some((a.trim().trim_start_matches("//").trim().to_string(), b.trim().to_string()))
        })
        .collect()
}

fn compare_tables(par: &ParRobot, robot: &Robot, symo: &str, label: &str) -> Vec<String> {
    let renames = renames(symo);
    let cell = |v: &str| normalize(v, &renames);
    let mut failures = Vec::new();
    if robot.n_frames() != par.nf || robot.n_links() != par.nl || robot.n_joints() != par.nj {
        failures.push(format!(
            "{label}: NF/NL/NJ = {}/{}/{}, the .par says {}/{}/{}",
            robot.n_frames(),
            robot.n_links(),
            robot.n_joints(),
            par.nf,
            par.nl,
            par.nj
        ));
        return failures;
    }
    for (row, f) in robotc_ir::table::geometric_rows(robot).iter().zip(&robot.frames) {
        let j = f.j - 1;
        let expected = [
            par.ant[j].to_string(),
            par.mu[j].to_string(),
            par.sigma[j].to_string(),
            cell(&par.gamma[j]),
            cell(&par.b[j]),
            cell(&par.alpha[j]),
            cell(&par.d[j]),
            cell(&par.theta[j]),
            cell(&par.r[j]),
        ];
        for ((column, ours), theirs) in robotc_ir::table::GEOMETRIC_COLUMNS[1..].iter().zip(&row[1..]).zip(&expected) {
            if normalize(ours, &[]) != *theirs {
                failures.push(format!("{label} frame {}: {column} is `{ours}`, the .par says `{theirs}`", f.j));
            }
        }
    }
    failures
}

#[test]
fn imported_tables_equal_the_par_tables_and_round_trips_are_stable() {
    let mut failures = Vec::new();
    let files = fixtures();
    assert!(files.len() >= 8, "{files:?}");
    for path in files {
        let label = path.file_stem().unwrap().to_string_lossy().into_owned();
        let original = read_par(&std::fs::read(&path).unwrap()).unwrap_or_else(|e| panic!("{label}: {e:?}"));
        let symo = to_symo(&original);
        let robot = lower(&symo, &label);
        failures.extend(compare_tables(&original, &robot, &symo, &label));

        // import → export → import: the same robot; and from then on, the same text.
        let export = |robot: &Robot| write_par(&from_robot(robot));
        let import = |par: &str| to_symo(&read_par(par.as_bytes()).unwrap_or_else(|e| panic!("{label}: {e:?}\n{par}")));
        let exported = export(&robot);
        let symo_again = import(&exported);
        let robot_again = lower(&symo_again, &label);
        if robot_again != robot {
            failures
                .push(format!("{label}: the re-imported robot differs:\n--- first\n{symo}\n--- again\n{symo_again}"));
        }
        if export(&robot_again) != exported || import(&export(&robot_again)) != symo_again {
            failures.push(format!("{label}: a second export → import round changed the text"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The errors a well-formed value can rightly cause in a robot that was valid: the base
/// transform (E0105), units (E0201: `2 Pi` spliced into a first moment), a coefficient on a joint
/// variable (E0309: `- -0.45` spliced before `q1` in a θ), inertia (E05xx), loop closure (E06xx).
/// Any other error of an imported `.symo` (syntax, names) is the import's fault.
fn caused_by_the_value(code: &str) -> bool {
    matches!(code, "E0105" | "E0201" | "E0309") || code.starts_with("E05") || code.starts_with("E06")
}

/// Each malformed shape spliced into each fixture (at a site that varies with both): the import
/// fails with every error at a line and column of the file, or it succeeds and the `.symo` it
/// writes checks without error but those [`caused_by_the_value`]. Both outcomes occur (the
/// shapes include well-formed values).
#[test]
fn malformed_values_give_placed_errors_or_a_symo_that_checks() {
    let (mut failures, mut refused, mut accepted) = (Vec::new(), 0, 0);
    for (f, path) in fixtures().iter().enumerate() {
        let label = path.file_stem().unwrap().to_string_lossy().into_owned();
        let original = std::fs::read(path).unwrap();
        for (k, shape) in malformed::MALFORMED.iter().enumerate() {
            let bytes = malformed::splice(&original, 7 * k + 3 * f + 5, shape);
            let case = format!("{label} with {:?}", String::from_utf8_lossy(shape));
            match import(&bytes) {
                Err(errors) => {
                    refused += 1;
                    let lines = String::from_utf8_lossy(&bytes).lines().count();
                    for e in errors.iter().filter(|e| e.line == 0 || e.line > lines || e.column == 0) {
                        failures.push(format!("{case}: an error without a place: {e:?}"));
                    }
                }
                Ok(imported) => {
                    accepted += 1;
                    let symo = imported.symo();
                    let db = RootDatabase::new();
                    let file = SourceFile::new(&db, format!("{label}.symo"), String::new(), symo.clone());
                    let mut errors = front_end_errors(&db, file, &symo);
                    errors.retain(|e| !caused_by_the_value(e.split(' ').next().unwrap_or_default()));
                    if !errors.is_empty() {
                        failures.push(format!("{case}: the .symo has errors: {errors:#?}\n{symo}"));
                    }
                }
            }
        }
    }
    assert!(refused > 0 && accepted > 0, "refused {refused}, accepted {accepted}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every `.symo` of std and the examples.
fn descriptions() -> Vec<PathBuf> {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut out = Vec::new();
    for dir in ["std/robots", "examples", "examples/loads", "examples/rx90-controller"] {
        for entry in std::fs::read_dir(repo.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "symo") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The W0303 (missing unit) warnings of a `.symo` text.
fn missing_units(text: &str) -> Vec<String> {
    let db = RootDatabase::new();
    let file = SourceFile::new(&db, "x.symo".to_string(), String::new(), text.to_string());
    queries::file_diagnostics(&db, file).iter().filter(|d| d.code == "W0303").map(|d| d.message.clone()).collect()
}

/// `.symo` → `export par` → `import par` → `.symo` keeps every parameter's value (the `.par`'s
/// constants, `D3 = 0.45;`), exactly, for every std robot and example; the values get the unit of
/// their fields, so the re-imported file has no missing-unit warning (W0303) the source had not.
#[test]
fn symo_to_par_to_symo_keeps_the_parameter_values() {
    let mut failures = Vec::new();
    let mut compared = 0;
    let files = descriptions();
    assert!(files.len() >= 12, "{files:?}");
    for path in files {
        let label = path.file_stem().unwrap().to_string_lossy().into_owned();
        let source = std::fs::read_to_string(&path).unwrap();
        let robot = lower(&source, &label);
        let par = write_par(&from_robot(&robot));
        let symo = to_symo(&read_par(par.as_bytes()).unwrap_or_else(|e| panic!("{label}: {e:?}\n{par}")));
        let again = lower(&symo, &label);
        for p in robot.params.iter().filter(|p| p.value.is_some()) {
            compared += 1;
            match again.params.iter().find(|q| q.name == p.name) {
                Some(q) if q.value == p.value => {}
                Some(q) => failures.push(format!("{label}: {} = {:?} came back as {:?}", p.name, p.value, q.value)),
                None => failures.push(format!("{label}: {} is lost:\n{par}\n{symo}", p.name)),
            }
        }
        let (before, after) = (missing_units(&source), missing_units(&symo));
        if after.len() > before.len() {
            failures
                .push(format!("{label}: missing units after the round trip: {after:?} (before: {before:?})\n{symo}"));
        }
    }
    assert!(compared >= 20, "only {compared} parameter values compared");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `.par` has no key for joint limits: `export par` writes them as one comment a joint, in SI and
/// Mathematica, and `import par` reads the file back (skipping the comments) to the same frames
/// without limits.
#[test]
fn joint_limits_are_a_comment_that_import_skips() {
    let source = "robot Limited {\n  param VMAX = 2 rad/s\n  param Q\n\
                  joint j1 revolute on base { lower = -170 deg, upper = 170 deg, velocity = VMAX, effort = 150 N*m }\n\
                  joint j2 prismatic on j1 { alpha = 90 deg, lower = 10 mm, upper = 0.5 m, effort = 400 N }\n\
                  joint j3 revolute on j2 { lower = -Q, upper = Q }\n  frame tool on j3 { r = 0.1 m }\n}\n";
    let robot = lower(source, "limited");
    let par = write_par(&from_robot(&robot));
    let comments: Vec<&str> = par.lines().filter(|l| l.starts_with("(* limits ")).collect();
    assert_eq!(
        comments,
        [
            "(* limits j1: lower = -17*Pi/18, upper = 17*Pi/18, velocity = VMAX, effort = 150 *)",
            "(* limits j2: lower = 0.01, upper = 0.5, effort = 400 *)",
            "(* limits j3: lower = -Q, upper = Q *)",
        ],
        "{par}"
    );
    let read = read_par(par.as_bytes()).unwrap_or_else(|e| panic!("{e:?}\n{par}"));
    assert!(read.limits.is_empty());
    let again = lower(&to_symo(&read), "limited");
    assert_eq!(again.frames.len(), robot.frames.len());
    for (before, after) in robot.frames.iter().zip(&again.frames) {
        assert!(after.limits.is_empty(), "{after:?}");
        assert_eq!(before.params(), after.params(), "frame {}", before.j);
    }
}
