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

/// `key = v, v, …` lines from a vocabulary: mostly well-formed, often not.
fn key_value_soup() -> impl Strategy<Value = String> {
    let value = prop::collection::vec(
        (prop::sample::select(TOKENS), prop::sample::select(&[",", " ", "\n", ", ", ",\n"][..])),
        0..12,
    )
    .prop_map(|items| items.into_iter().map(|(t, sep)| format!("{t}{sep}")).collect::<String>());
    let line = (prop::sample::select(KEYS), value, any::<bool>()).prop_map(|(key, value, braces)| {
        if braces { format!("{key} = {{{value}}}\n") } else { format!("{key} = {value}\n") }
    });
    let counts = (1usize..5, 0usize..3).prop_map(|(nl, b)| format!("NL = {nl}\nNJ = {}\n", nl + b));
    (counts, prop::collection::vec(line, 0..20)).prop_map(|(counts, lines)| counts + &lines.concat())
}

const POOL: &[&str] = &[
    "0",
    "0",
    "0",
    "1",
    "pi/2",
    "-pi/2",
    "pi",
    "D3",
    "RL4",
    "2*L + 0.5",
    "-d8",
    "sqrt(2)/2",
    "1.5e-3",
    "base",
    "a^2",
    "(a + b)*c",
    "sin(psi)",
    "-(x - y)",
    "2^-3",
    "atan2(y, x)",
    "0.45",
    "-9.81",
];

fn pool() -> impl Strategy<Value = String> {
    prop::sample::select(POOL).prop_map(str::to_string)
}

fn pools(n: usize) -> impl Strategy<Value = Vec<String>> {
    prop::collection::vec(pool(), n)
}

fn three() -> impl Strategy<Value = [String; 3]> {
    pools(3).prop_map(|v| v.try_into().unwrap())
}

/// A robot that keeps the invariants of `read_par`'s output, with canonical value strings.
fn valid_robot() -> impl Strategy<Value = ParRobot> {
    (1usize..7, 0usize..3).prop_flat_map(|(nl, loops)| {
        let nj = nl + loops;
        let nf = nl + 2 * loops;
        let ant = (1..=nf).map(|j| if j <= nl { (0..j).boxed() } else { (0..=nl).boxed() }).collect::<Vec<_>>();
        let sigma = (1..=nf)
            .map(|j| {
                if j > nj {
                    Just(2u8).boxed()
                } else if j > nl {
                    (0u8..2).boxed()
                } else {
                    (0u8..3).boxed()
                }
            })
            .collect::<Vec<_>>();
        let variables = (1..=nf)
            .map(|j| {
                prop::sample::select(vec![format!("t{j}"), format!("th{j}"), format!("q{j} - pi/2"), format!("r{j}")])
            })
            .collect::<Vec<_>>();
        let dynamic = prop::collection::vec(
            (1..=nl)
                .map(|j| prop::sample::select(vec!["0".to_string(), "1.5".to_string(), format!("M{j}")]))
                .collect::<Vec<_>>(),
            DYNAMIC_KEYS.len(),
        );
        let flags = (any::<bool>(), any::<bool>(), any::<bool>(), 0u8..2);
        let geometry = (pools(nf), pools(nf), pools(nf), pools(nf), pools(nf));
        let joints = (
            prop::collection::vec(0u8..2, nf),
            prop::collection::vec(0u8..2, nj),
            pools(nj),
            prop::collection::vec(prop::sample::select(vec!["QP", "dq", "QDP"]), nj),
        );
        let base =
            (three(), three(), three(), three(), three(), prop::option::of(pools(16)), pools(DYNAMIC_KEYS.len()));
        let name = prop::sample::select(vec!["RX90", "", "Stäubli RX-90", "a b"]);
        (ant, sigma, variables, dynamic, flags, geometry, joints, base, name).prop_map(
            move |(ant, sigma, variables, dynamic, flags, geometry, joints, base, name)| {
                let (is_mobile, is_floating, elastic, tree) = flags;
                let (gamma, b, alpha, d, constants) = geometry;
                let (mu, eta, k, qp) = joints;
                let (w0, wp0, v0, vp0, g, z, base_values) = base;
                let mut robot = ParRobot::new(name, nl, nj);
                robot.structure = if nj > nl { 2 } else { tree };
                robot.is_mobile = is_mobile;
                robot.is_floating = is_floating;
                for j in 1..=nf {
                    let (var, constant) = (variables[j - 1].clone(), constants[j - 1].clone());
                    let (theta, r) = match sigma[j - 1] {
                        0 => (var, constant),
                        1 => (constant, var),
                        _ => (constant, "0".to_string()),
                    };
                    robot.theta[j - 1] = theta;
                    robot.r[j - 1] = r;
                    robot.mu[j - 1] = if j > nj { 0 } else { mu[j - 1] };
                }
                robot.ant = ant;
                robot.sigma = sigma;
                (robot.gamma, robot.b, robot.alpha, robot.d) = (gamma, b, alpha, d);
                robot.dynamic = DYNAMIC_KEYS.iter().map(|k| k.to_string()).zip(dynamic).collect();
                if elastic {
                    robot.eta = eta;
                    robot.k = k;
                }
                robot.qp = qp.iter().enumerate().map(|(i, p)| format!("{p}{}", i + 1)).collect();
                (robot.w0, robot.wp0, robot.v0, robot.vp0, robot.g) = (w0, wp0, v0, vp0, g);
                if let Some(z) = z {
                    robot.z = z.try_into().unwrap();
                }
                if is_mobile || is_floating {
                    robot.base_dynamic = DYNAMIC_KEYS
                        .iter()
                        .zip(base_values)
                        .step_by(2)
                        .map(|(k, v)| (k.to_string(), v))
                        .collect::<BTreeMap<_, _>>();
                }
                robot
            },
        )
    })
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
    fn valid_robots_survive_write_par(robot in valid_robot()) {
        let written = write_par(&robot);
        let again = read_par(written.as_bytes()).map_err(|e| TestCaseError::fail(format!("{e:?}\n{written}")))?;
        prop_assert_eq!(&again, &robot, "{}", written);
        let symo = to_symo(&robot);
        let (_, diagnostics) = robotc_syntax::parse(&symo);
        prop_assert!(diagnostics.is_empty(), "{:?}\n{}", diagnostics, symo);
    }
}

proptest! {
    // 128 cases (each reads and writes a whole robot twice), or PROPTEST_CASES.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(128),
        ..ProptestConfig::default()
    })]

    #[test]
    fn malformed_values_give_a_placed_error_or_a_clean_translation(
        robot in valid_robot(),
        at in any::<usize>(),
        shape in prop::sample::select(MALFORMED),
    ) {
        check_read(&spliced(&robot, at, shape))?;
    }
}
