//! `robotc draw` as a user runs it: the documentation's images are what the current robotc
//! draws (docs/draw.md gives their commands), `-o` writes what standard output shows, and bad
//! input (symbolic lengths without values, a `--q` that names no joint, a view that does not
//! exist, loops that cannot close) gets a clear message. The drawing itself is checked against
//! the numeric reference in `compiler/draw/tests/draw.rs`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The images of the documentation and the arguments that draw them (docs/draw.md shows each
/// command as `robotc ARGS -o IMAGE`).
const IMAGES: [(&str, &[&str]); 2] = [
    ("docs/img/rx90.svg", &["draw", "std/robots/rx90.symo"]),
    (
        "docs/img/sr400.svg",
        &["draw", "std/robots/sr400.symo", "--values", "docs/img/sr400-values.json", "--q", "t2=0.3,t7=-0.5"],
    ),
];

/// `UPDATE_DOCS_IMAGES=1 cargo test -p robotc --test draw` rewrites them after a change to the
/// drawing (review the images before committing).
#[test]
fn the_documentation_images_are_what_robotc_draws() {
    let page = std::fs::read_to_string(repo().join("docs/draw.md")).expect("docs/draw.md");
    for (image, args) in IMAGES {
        let out = robotc(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).is_empty(), "{args:?}: {}", stderr(&out));
        let command = format!("robotc {} -o {image}", args.join(" "));
        assert!(page.contains(&command), "docs/draw.md does not show `{command}`");
        let path = repo().join(image);
        if std::env::var_os("UPDATE_DOCS_IMAGES").is_some() {
            std::fs::write(&path, &out.stdout).unwrap();
        }
        let kept = std::fs::read(&path).unwrap_or_else(|e| panic!("{image}: {e}"));
        assert!(kept == out.stdout, "{image} is not what `{command}` draws: UPDATE_DOCS_IMAGES=1 to redraw it");
    }
}

#[test]
fn output_goes_to_the_file_named_by_o() {
    let dir = std::env::temp_dir().join(format!("robotc-draw-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("ur5.svg");
    let args = ["draw", "std/robots/ur5.symo", "--view", "side", "--q", "t2=-1.2,t3=0.7"];
    let to_stdout = robotc(&args);
    assert_eq!(to_stdout.status.code(), Some(0), "{}", stderr(&to_stdout));
    let written = robotc(&[&args[..], &["-o", file.to_str().unwrap()]].concat());
    assert_eq!(written.status.code(), Some(0), "{}", stderr(&written));
    assert!(written.stdout.is_empty());
    assert_eq!(std::fs::read(&file).unwrap(), to_stdout.stdout);
    let svg = String::from_utf8(to_stdout.stdout).unwrap();
    assert!(svg.contains("data-view=\"side\"") && svg.contains("data-var=\"t2\" data-q=\"-1.2\""), "{svg}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn symbolic_lengths_without_values_are_named_with_a_hint() {
    let out = robotc(&["draw", "std/robots/sr400.symo"]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains("`d2`, `d3`, `d4`, `RL4`, `d8` have no value"), "{err}");
    assert!(err.contains("--values") && err.contains("\"d8\""), "{err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn bad_arguments_are_refused_with_the_reason() {
    let out = robotc(&["draw", "std/robots/rx90.symo", "--q", "T2=0.5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("`T2` is not a joint variable") && stderr(&out).contains("did you mean `t2`"));
    let out = robotc(&["draw", "std/robots/rx90.symo", "--q", "t2=90deg"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not a finite number"), "{}", stderr(&out));
    let out = robotc(&["draw", "std/robots/rx90.symo", "--view", "sideways"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("iso") && stderr(&out).contains("front"), "{}", stderr(&out));
}

#[test]
fn loops_that_cannot_close_are_drawn_open_with_a_warning() {
    let dir = std::env::temp_dir().join(format!("robotc-draw-values-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let values = dir.join("akr.json");
    let geometry = r#"{"d3": 0.3, "d4": 0.5, "d7": 0.4, "r8": 0.2, "g13": 0.0, "d13": 0.3, "g14": 0.0, "d14": 0.3}"#;
    std::fs::write(&values, geometry).unwrap();
    // an actuator 100 m long: the loop cannot close
    let out = robotc(&["draw", "std/robots/akr3000.symo", "--values", values.to_str().unwrap(), "--q", "r5=100"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(err.contains("warning") && err.contains("does not close") && err.contains("drawn open"), "{err}");
    assert!(String::from_utf8(out.stdout).unwrap().contains("stroke-dasharray=\"6 3\""));
    std::fs::remove_dir_all(&dir).unwrap();
}
