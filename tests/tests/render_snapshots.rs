//! Snapshots of the ariadne reports (colour off) that `robotc check` prints for representative
//! bad-input fixtures (tests/fixtures/bad): errors, warnings and hints, with labels, hints,
//! zero-width spans at the end of the file and non-ASCII text.
//!
//! The path shown is the fixture's path relative to the repository, so the snapshots do not
//! depend on where the repository is. Update with `INSTA_UPDATE=always cargo test -p
//! robotc_tests --test render_snapshots` (or `cargo insta review`) and review the diff.

use std::path::Path;

use robotc_db::{Workspace, queries};

/// Every report of a fixture, in the order `robotc check` prints them.
fn render(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/bad").join(name);
    let display = format!("tests/fixtures/bad/{name}");
    let mut ws = Workspace::for_file(&path).expect("workspace");
    let file = ws.load(&path, &display).expect("fixture loads");
    let db = &ws.db;
    let diagnostics = queries::file_diagnostics(db, file);
    assert!(!diagnostics.is_empty(), "{name} reports nothing");
    diagnostics.iter().map(|d| robotc::render::report(&display, file.text(db), d, false)).collect()
}

macro_rules! snapshots {
    ($($test:ident => $fixture:literal,)*) => {
        $(
            #[test]
            fn $test() {
                insta::assert_snapshot!(stringify!($test), render($fixture));
            }
        )*
    };
}

snapshots! {
    garbage_character => "001_garbage_character.symo",
    degree_sign => "002_degree_sign.symo",
    unterminated_block => "004_unterminated_block.symo",
    several_syntax_errors => "005_several_syntax_errors.symo",
    unknown_antecedent => "011_unknown_antecedent.symo",
    duplicate_joint => "020_duplicate_joint.symo",
    use_missing_project_item => "032_use_missing_project_item.symo",
    adding_length_and_mass => "056_adding_length_and_mass.symo",
    antecedent_declared_later => "060_antecedent_declared_later.symo",
    too_many_active_joints => "079_too_many_active_joints.symo",
    mass_on_composite_element => "084_mass_on_composite_element.symo",
    unbalanced_cut => "095_unbalanced_cut.symo",
}
