//! Salsa reuse: an edit re-runs only the queries whose inputs changed.

use robotc_db::{RootDatabase, SourceFile, queries};
use salsa::Setter;

const TWO_ROBOTS: &str = "robot A {
    param L1 = 0.5 m
    joint a1 revolute on base
    joint a2 revolute on a1 { d = L1 }
    link a2 { M = 2 kg }
}

robot B {
    param D3 = 0.45 m
    joint j1 revolute on base
    joint j2 revolute on j1 { alpha = 90 deg }
    joint j3 revolute on j2 { d = D3 }
    link j3 { M = 5 kg }
}
";

/// How many times `query` executed for the robot named `robot` (log entries are
/// `query(Id(..))`, keyed by the robot's interned id).
fn executed(db: &RootDatabase, file: SourceFile, log: &[String], query: &str, robot: &str) -> usize {
    let loc = queries::robots(db, file).into_iter().find(|l| l.name(db) == robot).expect("robot");
    let key = format!("{query}({:?})", salsa::plumbing::AsId::as_id(&loc));
    log.iter().filter(|entry| **entry == key).count()
}

fn analyse(db: &RootDatabase, file: SourceFile) {
    queries::file_diagnostics(db, file);
    for loc in queries::robots(db, file) {
        queries::robot_ir(db, loc);
    }
}

#[test]
fn editing_one_robots_dynamics_does_not_revalidate_the_other_robots_geometry() {
    let mut db = RootDatabase::new();
    let file = SourceFile::new(&db, "two.symo".into(), String::new(), TWO_ROBOTS.into());
    analyse(&db, file);
    assert!(queries::file_diagnostics(&db, file).is_empty(), "{:?}", queries::file_diagnostics(&db, file));

    // Edit robot A's dynamic parameters; its text gets longer, so robot B moves down.
    db.start_logging();
    file.set_text(&mut db).to(TWO_ROBOTS.replace("link a2 { M = 2 kg }", "link a2 { M = 2.75 kg, MX = 0.1 kg*m }"));
    analyse(&db, file);
    let log = db.take_log();

    // The file was re-parsed, and A's dynamics were lowered again...
    assert!(log.iter().any(|e| e.starts_with("parse_file")), "{log:#?}");
    assert_eq!(executed(&db, file, &log, "robot_dynamics", "A"), 1, "{log:#?}");
    // ...and B's syntax tree was taken out of the new file tree again, but it is equal (its
    // spans are relative to its start), so nothing of B's geometry or dynamics ran again.
    assert_eq!(executed(&db, file, &log, "robot_ast", "B"), 1, "{log:#?}");
    for query in ["robot_geometry", "geometry_diagnostics", "robot_dynamics", "robot_ir"] {
        assert_eq!(executed(&db, file, &log, query, "B"), 0, "{query} re-ran for B: {log:#?}");
    }
    // A's geometry is re-lowered (its text changed) but its validation is backdated: the
    // geometry value is equal, so geometry_diagnostics does not run.
    assert_eq!(executed(&db, file, &log, "geometry_diagnostics", "A"), 0, "{log:#?}");
    // B's diagnostics moved with its offset and are still right.
    assert!(queries::file_diagnostics(&db, file).is_empty());
}

#[test]
fn diagnostics_follow_the_robot_when_text_above_it_changes() {
    let mut db = RootDatabase::new();
    let text = TWO_ROBOTS.replace("d = D3", "d = D33");
    let file = SourceFile::new(&db, "two.symo".into(), String::new(), text.clone());
    let before = queries::file_diagnostics(&db, file).clone();
    assert_eq!(before.len(), 2, "{before:?}"); // unknown D33, unused D3
    let error = before.iter().find(|d| d.code == "E0101").expect("unknown symbol");
    assert_eq!(&text[error.span.clone()], "D33");

    let edited = format!("// a comment that shifts everything\n{text}");
    file.set_text(&mut db).to(edited.clone());
    let after = queries::file_diagnostics(&db, file);
    let error = after.iter().find(|d| d.code == "E0101").expect("unknown symbol");
    assert_eq!(&edited[error.span.clone()], "D33");
}
