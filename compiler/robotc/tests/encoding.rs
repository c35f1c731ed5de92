//! One policy for `.symo` files that are not UTF-8, in every command: the diagnostic E0003 at
//! the first undecodable byte (line:column), with its hint, rendered like every other
//! diagnostic; the file is neither read as Latin-1 nor rewritten.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const LATIN1: &str = "tests/fixtures/bad/100_latin1_not_utf8.symo";

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Each command reports E0003 at 4:18 (the Latin-1 `é` of a comment) with the `iconv` hint, and
/// fails with the exit status it gives any file with errors: `check` and `fmt` 1, the commands
/// that stop on errors before their work (`table`, `model`, `export par`, `base`) 2.
#[test]
fn every_command_reports_e0003_at_the_first_bad_byte() {
    let before = std::fs::read(repo().join(LATIN1)).unwrap();
    let cases: [(&[&str], i32); 7] = [
        (&["check", "--color", "false", LATIN1], 1),
        (&["check", "--format", "json", LATIN1], 1),
        (&["fmt", LATIN1], 1),
        (&["fmt", "--check", LATIN1], 1),
        (&["table", LATIN1], 2),
        (&["model", "--model", "dyn", LATIN1], 2),
        (&["export", "par", LATIN1], 2),
    ];
    for (args, status) in cases {
        let out = robotc(args);
        assert_eq!(out.status.code(), Some(status), "{args:?}: {}", stderr(&out));
        if args.contains(&"json") {
            let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
            let list = json.as_array().expect("a list");
            assert_eq!(list.len(), 1, "{json}");
            assert_eq!(list[0]["code"], "E0003");
            assert_eq!((list[0]["start"]["line"].as_u64(), list[0]["start"]["column"].as_u64()), (Some(4), Some(18)));
            continue;
        }
        let text = stderr(&out);
        assert!(text.contains("[E0003] Error: the file is not valid UTF-8"), "{args:?}: {text}");
        assert!(text.contains("100_latin1_not_utf8.symo:4:18"), "{args:?}: {text}");
        assert!(text.contains("iconv -f latin1 -t utf-8"), "{args:?}: {text}");
        // nothing else is reported: the rest of the file was not decoded as the user wrote it
        assert_eq!(text.matches("] Error").count() + text.matches("] Warning").count(), 1, "{args:?}: {text}");
    }
    assert_eq!(std::fs::read(repo().join(LATIN1)).unwrap(), before, "fmt rewrote a file it could not decode");
}

/// A module that is not UTF-8: its own E0003, and E0003 at the `use` that imports it, so that
/// the commands acting on the importing file stop on it too.
#[test]
fn a_used_module_that_is_not_utf8_is_e0003_at_the_use() {
    let dir = std::env::temp_dir().join(format!("robotc-encoding-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("lib")).unwrap();
    std::fs::write(dir.join("robotc.toml"), "").unwrap();
    std::fs::write(
        dir.join("lib/wrists.symo"),
        b"// poignet sph\xE9rique\njoint_type ball { revolute revolute { alpha = 90 deg } revolute { alpha = -90 deg } }\n",
    )
    .unwrap();
    let main = dir.join("arm.symo");
    std::fs::write(
        &main,
        "use lib::wrists::ball;\nrobot Arm {\n    joint j1 revolute on base\n    joint w ball on j1\n}\n",
    )
    .unwrap();
    let main = main.to_str().unwrap();

    let check = robotc(&["check", "--color", "false", main]);
    assert_eq!(check.status.code(), Some(1), "{}", stderr(&check));
    let text = stderr(&check);
    assert!(
        text.contains("cannot use `lib::wrists`: lib/wrists.symo is not valid UTF-8 (line 1, column 15)"),
        "{text}"
    );
    assert!(text.contains("arm.symo:1:5"), "{text}");
    assert!(text.contains("wrists.symo:1:15"), "{text}");
    assert_eq!(text.matches("[E0003]").count(), 2, "{text}");
    assert!(!text.contains("E0101"), "the module's joint types are still imported: {text}");

    let table = robotc(&["table", main]);
    assert_eq!(table.status.code(), Some(2), "{}", stderr(&table));
    assert!(stderr(&table).contains("[E0003]"), "{}", stderr(&table));
    let _ = std::fs::remove_dir_all(&dir);
}
