//! Properties: reading never panics, whatever the input; every error has a place in the text
//! (line and column); whatever reads without error is stable through `write_par` and translates
//! into `.symo` that parses; random valid robots survive `write_par` → `read_par` unchanged, and
//! with a malformed value spliced in (`0.1.5`, `0.45 0.1`, `0x10`, `1e`, `--0.45`, a line break
//! before `-`, a Latin-1 byte in UTF-8 text) they give an error with a place or a robot that
//! translates into `.symo` that parses (`tests/tests/par_round_trip.rs` runs those through the
//! real front end).

use std::collections::BTreeMap;

use proptest::prelude::*;

#[path = "common/malformed.rs"]
mod malformed;
use malformed::{MALFORMED, splice};
use robotc_par::{DYNAMIC_KEYS, ParError, ParRobot, import, read_par, to_symo, write_par};

/// Every error is at a place of the text: a line of it, a column at most one past the line's end.
fn check_places(bytes: &[u8], errors: &[ParError]) -> Result<(), TestCaseError> {
    // lines end with `\n`, `\r\n` or a lone `\r`
    let text: Vec<u8> = bytes
        .iter()
        .enumerate()
        .filter(|&(i, &b)| !(b == b'\r' && bytes.get(i + 1) == Some(&b'\n')))
        .map(|(_, &b)| if b == b'\r' { b'\n' } else { b })
        .collect();
    let lines: Vec<&[u8]> = text.split(|&b| b == b'\n').collect();
    for e in errors {
        let line = lines.get(e.line.wrapping_sub(1));
        prop_assert!(
            line.is_some_and(|l| e.column >= 1 && e.column <= l.len() + 1),
            "{e:?} is not a place of the text ({} lines)",
            lines.len()
        );
    }
    Ok(())
}

/// Reads `bytes`: the errors have places, or the robot read is [`check_readable`].
fn check_read(bytes: &[u8]) -> Result<(), TestCaseError> {
    match import(bytes) {
        Ok(imported) => {
            check_readable(&imported.robot)?;
            let (_, diagnostics) = robotc_syntax::parse(&imported.symo());
            prop_assert!(diagnostics.is_empty(), "{:?}", diagnostics);
            Ok(())
        }
        Err(errors) => check_places(bytes, &errors),
    }
}

/// A robot that read without error: stable through `write_par`, and translated into `.symo`
/// without syntax errors.
fn check_readable(robot: &ParRobot) -> Result<(), TestCaseError> {
    let written = write_par(robot);
    let again = read_par(written.as_bytes()).map_err(|e| TestCaseError::fail(format!("{e:?}\n{written}")))?;
    prop_assert_eq!(&again, robot, "{}", written);
    let symo = to_symo(robot);
    let (_, diagnostics) = robotc_syntax::parse(&symo);
    prop_assert!(diagnostics.is_empty(), "{:?}\n{}", diagnostics, symo);
    Ok(())
}

const KEYS: &[&str] = &[
    "NF",
    "NL",
    "NJ",
    "Type",
    "Ant",
    "ant",
    "Sigma",
    "Mu",
    "gamma",
    "B",
    "Alpha",
    "d",
    "Theta",
    "theta",
    "R",
    "XX",
    "M",
    "IA",
    "FX",
    "CZ",
    "QP",
    "QDP",
    "W0",
    "VP0",
    "Z",
    "G",
    "GAM",
    "eta",
    "k",
    "is_mobile",
    "is_floating",
    "Robotname",
    "Foo",
];

const TOKENS: &[&str] = &[
    "0", "1", "2", "3", "-1", "Pi", "pi/2", "-Pi/2", "t1", "th2", "R3", "D3", "2 Pi", "Sin[x]", "sqrt(2)", "1.5*^-3",
    "(", ")", "{", "}", "[", "]", "+", "-", "*", "/", "^", "**", "True", "False", "'RX90'", "(*", "*)", "base", "j1",
    "link", "=", ";", "ä", "0.1.5", "0.45 0.1", "0x10", "1e", "1E+", "--0.45", "- -0.45", "\n-0.2", "2Pi", "1.5*^",
];

/// A robot's `.par` text with one malformed value spliced in.
fn spliced(robot: &ParRobot, at: usize, shape: &[u8]) -> Vec<u8> {
    splice(write_par(robot).as_bytes(), at, shape)
}

proptest! {
    // 512 cases, or PROPTEST_CASES.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(512),
        ..ProptestConfig::default()
    })]

    #[test]
    fn byte_soup_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        check_read(&bytes)?;
    }

    #[test]
    fn text_soup_never_panics(text in "[ -~\n\r\tä]{0,400}") {
        check_read(text.as_bytes())?;
    }

    #[test]
    fn key_value_soup_never_panics(text in key_value_soup()) {
        check_read(text.as_bytes())?;
    }

    #[test]
    fn malformed_values_give_a_placed_error_or_a_clean_translation(
        robot in valid_robot(),
        at in any::<usize>(),
        shape in prop::sample::select(MALFORMED),
    ) {
        check_read(&spliced(&robot, at, shape))?;
    }

    #[test]
    fn valid_robots_survive_write_par(robot in valid_robot()) {
        let written = write_par(&robot);
        let again = read_par(written.as_bytes()).map_err(|e| TestCaseError::fail(format!("{e:?}\n{written}")))?;
        prop_assert_eq!(&again, &robot, "{}", written);
        let symo = to_symo(&robot);
        let (_, diagnostics) = robotc_syntax::parse(&symo);
        prop_assert!(diagnostics.is_empty(), "{:?}\n{}", diagnostics, symo);
    }
}
