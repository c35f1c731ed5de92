//! Hover, inlay hints, code lenses and signature help, data-driven: every
//! `fixtures/features/*.symo` names its request on a `// request:` line, marks the cursor with
//! `$0` when the request needs one, and the rendered answer is compared with its snapshot.
//! Then checks that are not snapshots: the robot hover's operation counts are the model
//! table's, its inverse geometric model line and lens are what `igm_summary` finds, and
//! `generate` writes what `robotc model` writes (for the inverse geometric model, byte for byte:
//! `compiler/robotc/tests/igm_cli.rs`).

mod common;

use std::fmt::Write as _;

use common::{Fixture, fixtures, request};
use robotc_ide::models::{IGM, IgmSummary, MODEL_KINDS, igm_summary, method_title};
use robotc_ide::{Analysis, GenerateCommand, LensCommand};

fn run(text: &str) -> String {
    let f = Fixture::new(text);
    let a = f.analysis();
    let (name, _) = request(text);
    let mut out = String::new();
    match name.as_str() {
        "hover" => {
            let (path, offset) = f.cursor();
            match a.hover(&path, offset).unwrap() {
                Some(h) => {
                    let _ = writeln!(out, "range: {}\n", f.render_range(&path, &h.range));
                    out.push_str(&h.markdown);
                }
                None => out.push_str("no hover\n"),
            }
        }
        "inlay_hints" => {
            let path = f.main();
            let text = f.text(&path);
            let hints = a.inlay_hints(&path, None).unwrap();
            // the text with the hints inserted, `⟨label⟩`, then the hints
            let mut shown = String::new();
            let mut last = 0;
            for h in &hints {
                shown.push_str(&text[last..h.offset]);
                let _ = write!(shown, "⟨{}⟩", h.label);
                last = h.offset;
            }
            shown.push_str(&text[last..]);
            out.push_str(&shown);
            out.push('\n');
            for h in &hints {
                let at = f.render_range(&path, &(h.offset..h.offset));
                let _ = writeln!(out, "{:?} {} at {at} — {}", h.kind, h.label, h.tooltip.as_deref().unwrap_or(""));
            }
        }
        "code_lens" => {
            let path = f.main();
            for l in a.code_lenses(&path).unwrap() {
                let command = l.command.as_ref().map(|c| match c {
                    LensCommand::Generate(c) => format!("{} {} {}", f.name(&c.file), c.robot, c.model),
                    LensCommand::Build(c) => {
                        format!(
                            "build --manifest {} ({} {}, {} targets)",
                            f.name(&c.manifest),
                            f.name(&c.file),
                            c.robot,
                            c.targets
                        )
                    }
                });
                let _ = writeln!(
                    out,
                    "{} {} → {}",
                    f.render_range(&path, &l.range),
                    l.title,
                    command.unwrap_or_else(|| "no command".into())
                );
            }
        }
        // `// request: generate ROBOT MODEL`: the lens command's files, each by its name and first
        // lines (the model, the robot, the method), or its error
        "generate" => {
            let (_, args) = request(text);
            let [robot, model] = &args[..] else { panic!("generate ROBOT MODEL") };
            let command = GenerateCommand { file: f.main(), robot: robot.clone(), model: model.clone() };
            match a.generate(&command).unwrap() {
                Ok(files) => {
                    for (name, text) in files {
                        let _ = writeln!(out, "{name}:");
                        for line in text.lines().take(2) {
                            let _ = writeln!(out, "    {line}");
                        }
                    }
                }
                Err(e) => {
                    let _ = writeln!(out, "error: {e}");
                }
            }
        }
        "signature_help" => {
            let (path, offset) = f.cursor();
            match a.signature_help(&path, offset).unwrap() {
                Some(s) => {
                    let _ = writeln!(out, "label: {}", s.label);
                    let _ = writeln!(out, "documentation: {}", s.documentation.as_deref().unwrap_or("-"));
                    for (i, p) in s.parameters.iter().enumerate() {
                        let active = if s.active_parameter == Some(i) { " (active)" } else { "" };
                        let _ = writeln!(out, "parameter {i}: `{}`{active}", &s.label[p.clone()]);
                    }
                    if s.active_parameter.is_none() {
                        out.push_str("no active parameter\n");
                    }
                }
                None => out.push_str("no signature help\n"),
            }
        }
        other => panic!("unknown request `{other}`"),
    }
    out
}

#[test]
fn feature_fixtures() {
    let all = fixtures("tests/fixtures/features");
    assert!(all.len() >= 15, "{} fixtures", all.len());
    for (name, text) in all {
        let rendered = run(&text);
        insta::assert_snapshot!(name, rendered);
    }
}

const RX90: &str = "robot RX90 {
    gravity [0, 0, G3]
    param D3 = 0.45 m
    param RL4 = 0.45 m
    joint j1 revolute on base
    joint j2 revolute on j1 { alpha = pi / 2 }
    joint j3 revolute on j2 { d = D3 }
    joint j4 revolute on j3 { alpha = -pi / 2, r = RL4 }
    joint j5 revolute on j4 { alpha = pi / 2 }
    joint j6 revolute on j5 { alpha = -pi / 2 }
}
";

fn rx90() -> (Fixture, Analysis) {
    let f = Fixture::new(RX90);
    let a = f.analysis();
    (f, a)
}

/// The robot's IR, lowered the way the IDE does (through the sema functions directly).
fn rx90_ir() -> robotc_ir::Robot {
    robot_ir(RX90, "RX90")
}

/// A robot of a text, lowered through the database as the IDE does (joint types of `use`d
/// modules included).
fn robot_ir(text: &str, name: &str) -> robotc_ir::Robot {
    let db = robotc_db::RootDatabase::new();
    let file = robotc_db::SourceFile::new(&db, "/main.symo".to_string(), String::new(), text.to_string());
    let loc = robotc_db::queries::robots(&db, file).into_iter().find(|l| l.name(&db) == name).expect("the robot");
    robotc_db::queries::robot_ir(&db, loc).clone().expect("lowered")
}

#[test]
fn robot_hover_shows_the_model_table_op_counts() {
    let (f, a) = rx90();
    let offset = RX90.find("RX90").unwrap() + 2;
    let hover = a.hover(&f.main(), offset).unwrap().expect("a hover on the robot");
    let robot = rx90_ir();
    for kind in MODEL_KINDS {
        let listing = (kind.build)(&robot).expect("the model applies");
        let line = format!("Number of operations : {} '+' or '-', {} '*' or '/'", listing.after.add, listing.after.mul);
        assert!(hover.markdown.contains(&line), "{} missing `{line}` in\n{}", kind.id, hover.markdown);
    }
    let line = format!("- {} (`{}`): {}", IGM.title, IGM.id, igm_summary(&robot).text());
    assert!(hover.markdown.contains(&line), "missing `{line}` in\n{}", hover.markdown);
}

/// The files of `std/robots` and `examples`: every robot's hover has the inverse geometric
/// model's line (a method and its number of solutions, or a short reason), and its lens says
/// the same, exactly where a method applies. (That the line is `igm_summary`'s is checked on
/// the RX-90 above.)
#[test]
fn igm_hover_and_lens_of_every_robot() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files: Vec<_> = ["std/robots", "examples"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root.join(d)).unwrap().map(|e| e.unwrap().path()))
        .filter(|p| p.extension().is_some_and(|e| e == "symo"))
        .collect();
    files.sort();
    let prefix = format!("- {} (`{}`): ", IGM.title, IGM.id);
    let mut seen = 0;
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let f = Fixture::new(&text);
        let a = f.analysis();
        let lenses = a.code_lenses(&f.main()).unwrap();
        let (tree, _) = robotc_syntax::parse(&text);
        for item in &tree.items {
            let robotc_syntax::ast::Item::Robot(r) = item else { continue };
            let hover = a.hover(&f.main(), r.name.span.start).unwrap().expect("a hover on the robot").markdown;
            let Some(line) = hover.lines().find_map(|l| l.strip_prefix(&prefix)) else {
                panic!("{}: no inverse geometric model line in\n{hover}", file.display());
            };
            assert!(line.chars().count() < 240, "{}: a long line `{line}`", file.display());
            let lens = lenses.iter().find(|l| l.range == r.name.span && l.title.starts_with(IGM.title));
            // `Paul's method (`pau`), 8 solutions in general` → the lens `Paul's method, 8 solutions`
            let want = match line.split_once(" (`") {
                _ if line.starts_with("none: ") => None,
                Some((method, rest)) if rest.contains(" solution") => {
                    let count = rest.split(", ").nth(1).and_then(|c| c.split(" in general").next()).unwrap_or(rest);
                    Some(format!("{method}, {count}"))
                }
                _ => Some(method_title(robotc_models::inverse_geometric::Method::General).to_string()),
            };
            match (lens, want) {
                (Some(l), Some(w)) => {
                    assert!(l.title.contains(&w), "{}: lens `{}` lacks `{w}`", file.display(), l.title)
                }
                (None, None) => {}
                (l, w) => panic!("{}: lens {l:?}, expected {w:?} (hover `{line}`)", file.display()),
            }
            seen += 1;
        }
    }
    assert!(seen >= 10, "{seen} robots");
}

#[test]
fn code_lens_counts_and_generate() {
    let (f, a) = rx90();
    let lenses = a.code_lenses(&f.main()).unwrap();
    let robot = rx90_ir();
    let lens_kinds: Vec<_> = MODEL_KINDS.iter().filter(|k| k.lens).collect();
    // the lens models, then the inverse geometric model's
    assert_eq!(lenses.len(), lens_kinds.len() + usize::from(!matches!(igm_summary(&robot), IgmSummary::Refused(_))));
    for (lens, kind) in lenses.iter().zip(&lens_kinds) {
        let listing = (kind.build)(&robot).unwrap();
        assert_eq!(
            lens.title,
            format!("{}: {} mult, {} add · generate", kind.title, listing.after.mul, listing.after.add)
        );
        assert_eq!(&RX90[lens.range.clone()], "RX90");
    }
    let Some(LensCommand::Generate(command)) = lenses[0].command.clone() else { panic!("a generate command") };
    assert_eq!(command.model, "fgm");
    let files = a.generate(&command).unwrap().expect("generated");
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert!(names.contains(&"rx90_fgm.fgm"), "{names:?}");
    let (_, c) = files.iter().find(|(n, _)| n.ends_with(".c")).expect("a C source");
    assert!(c.contains("RX90_fgm"), "{c}");
    let (_, listing) = files.iter().find(|(n, _)| n == "rx90_fgm.fgm").unwrap();
    let counts = (MODEL_KINDS[0].build)(&robot).unwrap().after;
    // the listing ends with the operation count (and the functions line SYMORO+ adds)
    let tail: Vec<&str> = listing.trim_end().lines().rev().take_while(|l| !l.trim().is_empty()).collect();
    let ops = format!("Number of operations : {} '+' or '-', {} '*' or '/'", counts.add, counts.mul);
    assert!(
        tail.iter().all(|l| l.starts_with("Number of operations") || l.starts_with("Functions"))
            && tail.contains(&ops.as_str()),
        "the listing should end with `{ops}`:\n{listing}"
    );

    // errors
    let unknown = GenerateCommand { robot: "Nope".into(), ..command.clone() };
    assert!(a.generate(&unknown).unwrap().is_err());
    let bad_model = GenerateCommand { model: "xyz".into(), ..command };
    assert!(a.generate(&bad_model).unwrap().is_err());
}

#[test]
fn generate_refuses_a_robot_that_does_not_lower() {
    let f = Fixture::new("robot Bad {\n    joint j1 revolute on j2\n    joint j2 revolute on j1\n}\n");
    let a = f.analysis();
    let command = GenerateCommand { file: f.main(), robot: "Bad".into(), model: "fgm".into() };
    assert!(a.generate(&command).unwrap().is_err());
    assert!(a.code_lenses(&f.main()).unwrap().is_empty());
}

#[test]
fn inlay_hints_within_a_range() {
    let (f, a) = rx90();
    let all = a.inlay_hints(&f.main(), None).unwrap();
    let start = RX90.find("joint j3").unwrap();
    let end = RX90.find("joint j4").unwrap();
    let some = a.inlay_hints(&f.main(), Some(start..end)).unwrap();
    assert!(some.len() < all.len());
    assert!(some.iter().all(|h| (start..=end).contains(&h.offset)));
    assert!(some.iter().any(|h| h.label == "j = 3, a(j) = 2"), "{some:?}");
}

#[test]
fn no_panic_at_any_offset() {
    let texts = [
        RX90.to_string(),
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/rx90.symo")).unwrap(),
    ];
    for text in texts {
        let f = Fixture::new(&text);
        let a = f.analysis();
        let path = f.main();
        for offset in (0..=text.len()).filter(|o| text.is_char_boundary(*o)).step_by(7) {
            let _ = a.hover(&path, offset).unwrap();
            let _ = a.signature_help(&path, offset).unwrap();
        }
        let _ = a.inlay_hints(&path, None).unwrap();
        // and the truncated texts, as while typing
        for cut in (0..text.len()).filter(|o| text.is_char_boundary(*o)).step_by(97) {
            let f = Fixture::new(&text[..cut]);
            let a = f.analysis();
            let _ = a.inlay_hints(&f.main(), None).unwrap();
            let _ = a.code_lenses(&f.main()).unwrap();
            let _ = a.hover(&f.main(), cut).unwrap();
            let _ = a.signature_help(&f.main(), cut).unwrap();
        }
    }
}
