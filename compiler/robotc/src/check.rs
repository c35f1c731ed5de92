//! `robotc check`: every diagnostic of the files and of the modules they use, and a summary
//! line per file without errors.

use std::path::PathBuf;
use std::process::ExitCode;

use robotc::render::FileText;
use robotc_db::{RootDatabase, SourceFile, queries};
use robotc_syntax::Severity;

use crate::report::Reporter;

/// `robotc check`: the diagnostics of every file (and of the modules it uses); a file without
/// errors gets its summary line ([`summary`]) on standard output.
pub fn run(files: &[PathBuf], out: &Reporter) -> Result<ExitCode, String> {
    let mut errors = 0;
    let mut warnings = 0;
    let mut json = Vec::new();
    for path in files {
        let (ws, main) = crate::load(path)?;
        let db: &RootDatabase = &ws.db;
        let mut file_errors = 0;
        for file in ws.files().collect::<Vec<_>>() {
            let text = file.text(db);
            let rendered = FileText::new(file.path(db), text);
            for d in queries::file_diagnostics(db, file) {
                match d.severity {
                    Severity::Error => file_errors += 1,
                    Severity::Warning => warnings += 1,
                    Severity::Hint => {}
                }
                if out.json {
                    json.push(rendered.json(d));
                } else {
                    out.diagnostic_in(&rendered, d);
                }
            }
        }
        if file_errors == 0 && !out.json {
            println!("ok: {}: {}", path.display(), summary(db, main));
        }
        errors += file_errors;
    }
    if out.json {
        println!("{}", serde_json::to_string_pretty(&json).expect("serializable"));
    } else if errors + warnings > 0 {
        eprintln!("{errors} error(s), {warnings} warning(s)");
    }
    Ok(if errors > 0 { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

/// What a file without errors declares: `robot RX90, 6 joints`, `robots A (6 joints), B (3
/// joints)`, `7 joint types`, or `no robot` (with W0001). Joints are the frames that carry a
/// joint variable.
fn summary(db: &RootDatabase, file: SourceFile) -> String {
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    let robots: Vec<(&str, usize)> = queries::robots(db, file)
        .iter()
        .map(|&loc| {
            let joints = queries::robot_ir(db, loc)
                .as_ref()
                .map_or(0, |ir| ir.frames.iter().filter(|f| f.joint.is_some()).count());
            (loc.name(db).as_str(), joints)
        })
        .collect();
    let joint_types = queries::parse_file(db, file)
        .file
        .items
        .iter()
        .filter(|i| matches!(i, robotc_syntax::ast::Item::JointType(_)))
        .count();
    let mut parts = Vec::new();
    match robots.as_slice() {
        [] => {}
        [(name, joints)] => parts.push(format!("robot {name}, {}", plural(*joints, "joint"))),
        several => {
            let each: Vec<String> =
                several.iter().map(|(name, joints)| format!("{name} ({})", plural(*joints, "joint"))).collect();
            parts.push(format!("robots {}", each.join(", ")));
        }
    }
    if joint_types > 0 {
        parts.push(plural(joint_types, "joint type"));
    }
    if parts.is_empty() { "no robot".to_string() } else { parts.join("; ") }
}
