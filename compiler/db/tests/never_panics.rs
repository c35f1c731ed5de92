//! The front end never panics, whatever the text: random sequences of real tokens and random
//! byte-range mutations of the std and example files go through the whole database pipeline
//! (`file_diagnostics`, then `robot_ir` of every robot), and every diagnostic's spans lie
//! within the text, on char boundaries.

use proptest::prelude::*;
use robotc_db::{RootDatabase, SourceFile, queries};
use robotc_syntax::Span;

/// The seed texts of the mutation tests.
const SOURCES: &[&str] = &[
    include_str!("../../../std/joints.symo"),
    include_str!("../../../std/robots/akr3000.symo"),
    include_str!("../../../std/robots/fanuc_am100ib.symo"),
    include_str!("../../../std/robots/highspeed2axis.symo"),
    include_str!("../../../std/robots/kuka_iiwa7.symo"),
    include_str!("../../../std/robots/mobile_planar.symo"),
    include_str!("../../../std/robots/puma560.symo"),
    include_str!("../../../std/robots/rx90.symo"),
    include_str!("../../../std/robots/sr400.symo"),
    include_str!("../../../std/robots/stanford.symo"),
    include_str!("../../../std/robots/ur5.symo"),
    include_str!("../../../examples/free_flyer.symo"),
    include_str!("../../../examples/mobile_planar_base.symo"),
    include_str!("../../../examples/rx90.symo"),
    include_str!("../../../examples/tree3.symo"),
];

/// The keywords.
const KEYWORDS: &str = "use robot joint_type joint frame link loop cut between and closure on param gravity base wrench
    revolute prismatic fixed active passive elastic general massless mobile";

/// Names: joints, joint types, std paths, fields, functions, default symbols.
const NAMES: &str = "j1 j2 j3 wrist w R β std joints spherical universal planar_base floating_base lib gamma b alpha
    d theta r var vars qp qdp k XX XY ZZ MX M IA FV FS mass com inertia_com FZ CX Z W WP V VP t1 t2 r3 D3 G3 pi sin
    cos sqrt tan foo";

/// Numbers and units.
const NUMBERS: &str = "0 1 2 90 0.45 .5 1e-3 2. 1E+9 99999999999999999999 m mm cm rad deg kg g s N";

/// Punctuation and operators.
const PUNCTUATION: &str = "{ } [ ] ( ) = , ; :: : . + - * / ^ · ²";

/// Trivia, and characters that start no token.
const TRIVIA: &[&str] = &["// comment\n", "/// doc\n", "/* block */", "/*", "\"str\"", "@", "°", "\n"];

/// Every token of the soups.
fn tokens() -> Vec<&'static str> {
    [KEYWORDS, NAMES, NUMBERS, PUNCTUATION]
        .iter()
        .flat_map(|s| s.split_whitespace())
        .chain(TRIVIA.iter().copied())
        .collect()
}

fn check(text: &str) -> Result<(), TestCaseError> {
    let db = RootDatabase::new();
    let file = SourceFile::new(&db, "prop.symo".to_string(), String::new(), text.to_string());
    let diagnostics = queries::file_diagnostics(&db, file);
    for d in diagnostics {
        let spans = std::iter::once(&d.span).chain(d.labels.iter().map(|l| &l.span));
        for span in spans {
            check_span(text, span, d.code)?;
        }
    }
    for loc in queries::robots(&db, file) {
        let _ = queries::robot_ir(&db, loc);
    }
    Ok(())
}

fn check_span(text: &str, span: &Span, code: &str) -> Result<(), TestCaseError> {
    prop_assert!(span.start <= span.end, "{code}: reversed span {span:?}");
    prop_assert!(span.end <= text.len(), "{code}: span {span:?} past the end ({} bytes)", text.len());
    prop_assert!(
        text.is_char_boundary(span.start) && text.is_char_boundary(span.end),
        "{code}: span {span:?} not on char boundaries"
    );
    Ok(())
}

/// Token soup: tokens separated by a space, a newline or nothing.
fn soup() -> impl Strategy<Value = String> {
    let token = (proptest::sample::select(tokens()), proptest::sample::select(&[" ", " ", " ", "\n", ""][..]));
    proptest::collection::vec(token, 0..80).prop_map(|tokens| {
        let mut text = String::new();
        for (token, sep) in tokens {
            text.push_str(token);
            text.push_str(sep);
        }
        text
    })
}

/// A robot-shaped soup: `robot R {` … `}` around tokens, so that statements are reached.
fn robot_soup() -> impl Strategy<Value = String> {
    (soup(), any::<bool>()).prop_map(|(body, with_use)| {
        let header = if with_use { "use std::joints::*;\n" } else { "" };
        format!("{header}robot R {{\n joint j1 revolute on base\n {body}\n}}\n")
    })
}

#[derive(Clone, Debug)]
enum Edit {
    Delete { at: usize, len: usize },
    Insert { at: usize, bytes: Vec<u8> },
    Replace { at: usize, len: usize, bytes: Vec<u8> },
}

fn inserted() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        proptest::sample::select(tokens()).prop_map(|t| t.as_bytes().to_vec()),
        proptest::collection::vec(any::<u8>(), 1..4),
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    // Positions are fractions of the text's length, resolved when the edit is applied.
    prop_oneof![
        (any::<usize>(), 1..16usize).prop_map(|(at, len)| Edit::Delete { at, len }),
        (any::<usize>(), inserted()).prop_map(|(at, bytes)| Edit::Insert { at, bytes }),
        (any::<usize>(), 1..8usize, inserted()).prop_map(|(at, len, bytes)| Edit::Replace { at, len, bytes }),
    ]
}

fn apply(source: &str, edits: &[Edit]) -> String {
    let mut bytes = source.as_bytes().to_vec();
    for edit in edits {
        let n = bytes.len();
        match edit {
            Edit::Delete { at, len } => {
                let at = at % (n + 1);
                bytes.drain(at..(at + len).min(n));
            }
            Edit::Insert { at, bytes: new } => {
                let at = at % (n + 1);
                bytes.splice(at..at, new.iter().copied());
            }
            Edit::Replace { at, len, bytes: new } => {
                let at = at % (n + 1);
                bytes.splice(at..(at + len).min(n), new.iter().copied());
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn mutated() -> impl Strategy<Value = String> {
    (0..SOURCES.len(), proptest::collection::vec(edit(), 1..6)).prop_map(|(i, edits)| apply(SOURCES[i], &edits))
}

/// 256 cases per property, or `PROPTEST_CASES` (for a longer run).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn token_soup_never_panics(text in soup()) {
        check(&text)?;
    }

    #[test]
    fn robot_shaped_token_soup_never_panics(text in robot_soup()) {
        check(&text)?;
    }

    #[test]
    fn mutated_sources_never_panic(text in mutated()) {
        check(&text)?;
    }
}

#[test]
fn the_unmutated_sources_check() {
    for source in SOURCES {
        check(source).expect("spans within the text");
    }
}
