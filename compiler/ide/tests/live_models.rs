//! Models built live: the lens of a model whose cost explodes says so instead of building it,
//! and an edit of one robot of a many-robot file rebuilds the lens models of that robot only.

mod common;

use common::Fixture;
use robotc_ide::TOO_LARGE;
use robotc_ide::models::{IGM, MODEL_KINDS};

fn many_robots(n: usize) -> String {
    (0..n)
        .map(|k| {
            format!(
                "robot R{k} {{\n    joint j1 revolute on base\n    joint j2 revolute on j1 {{ alpha = 90 deg, d = {} mm }}\n}}\n",
                k + 1
            )
        })
        .collect()
}

const RX90: &str = include_str!("../../../std/robots/rx90.symo");

#[test]
fn a_model_over_the_live_budget_gets_a_lens_without_a_command() {
    let mut f = Fixture::new(RX90);
    f.host.set_live_model_budget(100);
    let a = f.analysis();
    let lenses = a.code_lenses(&f.main()).unwrap();
    // the lens models, then the inverse geometric model's
    assert_eq!(lenses.len(), MODEL_KINDS.iter().filter(|k| k.lens).count() + 1, "{lenses:?}");
    for l in &lenses {
        assert!(l.title.contains(TOO_LARGE) && l.command.is_none(), "{l:?}");
    }
    // the hover says so too, for every model
    let at = RX90.find("robot RX90").unwrap() + "robot ".len();
    let hover = a.hover(&f.main(), at).unwrap().expect("a hover").markdown;
    assert!(hover.contains(TOO_LARGE) && !hover.contains("Number of operations"), "{hover}");
    // with the default budget every lens builds
    drop(a);
    f.host.set_live_model_budget(robotc_ide::LIVE_MODEL_BUDGET);
    let lenses = f.analysis().code_lenses(&f.main()).unwrap();
    assert!(lenses.iter().all(|l| !l.title.contains(TOO_LARGE)), "{lenses:?}");
    // each with its command, the inverse geometric model's too
    assert!(lenses.iter().any(|l| l.title.starts_with(IGM.title)), "{lenses:?}");
    assert!(lenses.iter().all(|l| l.command.is_some()), "{lenses:?}");
}

#[test]
fn an_edit_of_one_robot_rebuilds_the_lens_models_of_that_robot_only() {
    const N: usize = 60;
    let text = many_robots(N);
    let mut f = Fixture::new(&text);
    let path = f.main();
    let lenses = f.analysis().code_lenses(&path).unwrap();
    // the lens models of each robot, and its inverse geometric model's lens where a method applies
    let models = MODEL_KINDS.iter().filter(|k| k.lens).count();
    let igm = lenses.iter().filter(|l| l.title.starts_with(IGM.title)).count();
    assert!(igm == 0 || igm == N, "{igm} IGM lenses for {N} robots of the same structure");
    let per_robot = models + igm / N;
    assert_eq!(lenses.len(), N * per_robot);
    f.host.db().start_logging();
    let edited = text.replacen("d = 30 mm", "d = 31 mm", 1);
    assert_ne!(edited, text);
    f.host.set_file_text(&path, edited);
    let a = f.analysis();
    assert_eq!(a.code_lenses(&path).unwrap().len(), N * per_robot);
    assert!(a.diagnostics(&path).unwrap().is_empty());
    let log = f.host.db().take_log();
    let count = |q: &str| log.iter().filter(|e| e.starts_with(&format!("{q}("))).count();
    assert_eq!(count("lens_counts"), 1, "{log:#?}");
    assert_eq!(count("igm_live"), 1, "{log:#?}");
    assert_eq!(count("robot_geometry"), 1, "{log:#?}");
    // the file is parsed and indexed once
    assert_eq!(count("parse_file"), 1, "{log:#?}");
    assert_eq!(count("robot_items"), 1, "{log:#?}");
}
