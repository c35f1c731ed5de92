//! `robotc table` of the guide's robots equals the guide's tables 1.1–1.6, transcribed as data
//! in `tests/fixtures/tables/` (one checker for every table).

use std::path::{Path, PathBuf};

use robotc_db::{Workspace, queries};
use robotc_ir::table::{GEOMETRIC_COLUMNS, geometric_rows};

struct TableFixture {
    name: String,
    file: PathBuf,
    robot: String,
    columns: Vec<String>,
    rows: Vec<Vec<String>>,
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}

fn read_fixture(path: &Path) -> TableFixture {
    let text = std::fs::read_to_string(path).expect("fixture");
    let mut file = None;
    let mut robot = None;
    let mut lines = Vec::new();
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("# file:") {
            file = Some(repo().join(rest.trim()));
        } else if let Some(rest) = line.strip_prefix("# robot:") {
            robot = Some(rest.trim().to_string());
        } else if !line.starts_with('#') && !line.trim().is_empty() {
            lines.push(line.split_whitespace().map(String::from).collect::<Vec<_>>());
        }
    }
    let columns = lines.remove(0);
    TableFixture {
        name: path.file_name().unwrap().to_string_lossy().into_owned(),
        file: file.expect("# file: line"),
        robot: robot.expect("# robot: line"),
        columns,
        rows: lines,
    }
}

#[test]
fn tables_match_the_guide() {
    let dir = repo().join("tests/fixtures/tables");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    paths.sort();
    assert_eq!(paths.len(), 6, "tables 1.1 to 1.6");
    let mut failures = Vec::new();
    let mut cells = 0;
    for path in paths {
        let fixture = read_fixture(&path);
        let mut ws = Workspace::for_file(&fixture.file).unwrap();
        let file = ws.load(&fixture.file, &fixture.file.display().to_string()).unwrap();
        let db = &ws.db;
        let errors: Vec<_> = queries::file_diagnostics(db, file)
            .iter()
            .filter(|d| d.severity == robotc_syntax::Severity::Error)
            .collect();
        assert!(errors.is_empty(), "{}: {errors:?}", fixture.name);
        let loc = queries::robots(db, file).into_iter().find(|l| l.name(db) == &fixture.robot).expect("robot in file");
        let robot = queries::robot_ir(db, loc).as_ref().expect("lowered");
        let ours = geometric_rows(robot);
        if ours.len() != fixture.rows.len() {
            failures.push(format!("{}: {} frames, the guide has {}", fixture.name, ours.len(), fixture.rows.len()));
            continue;
        }
        for (expected, actual) in fixture.rows.iter().zip(&ours) {
            for (column, cell) in fixture.columns.iter().zip(expected) {
                let index = GEOMETRIC_COLUMNS
                    .iter()
                    .position(|c| c == column)
                    .unwrap_or_else(|| panic!("unknown column {column}"));
                cells += 1;
                if &actual[index] != cell {
                    failures.push(format!(
                        "{} frame {}: {column} is `{}`, the guide says `{cell}`",
                        fixture.name, actual[0], actual[index]
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} of {cells} cells differ:\n{}", failures.len(), failures.join("\n"));
}
