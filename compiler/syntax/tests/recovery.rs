//! Error recovery: k independent broken statements give exactly k syntax errors, each on the
//! line of its statement, and recovery loses none of the well-formed statements around them.
//!
//! A robot is generated from statements, one per line, drawn from well-formed ones and from
//! broken ones, each with one mistake of the kinds users make: a forgotten `on`, a field
//! without `=` or without a value, the last field of a block broken, a parameter without a
//! name or with a keyword as its name, a wrench without its link, a joint without its name.
//! Two robots are written, so that an error in the first does not hide the second.

use proptest::prelude::*;
use robotc_syntax::ast::Item;
use robotc_syntax::{LineIndex, parse};

/// Well-formed statements (`{i}` is replaced by the statement's index, to vary the names).
const GOOD: &[&str] = &[
    "param L{i} = 0.{i} m",
    "joint j{i} revolute on base { alpha = 90 deg, d = 0.1 m }",
    "joint j{i} prismatic passive on j0 { theta = -pi/2 }",
    "frame f{i} on base { r = 0.1 m }",
    "link j{i} { M = 2 kg, XX = 0.1 kg*m^2 }",
    "link j{i} massless",
    "wrench j{i} { FX = 1 N }",
    "gravity [0, 0, -9.81 m/s^2]",
    "base mobile",
];

/// Broken statements, each with one mistake, and whether the parser keeps the statement (read
/// as if the mistake were not there, or with the broken field left out) or drops it.
const BROKEN: &[(&str, bool)] = &[
    ("joint j{i} revolute base { alpha = 90 deg }", true),
    ("frame f{i} j0 { r = 0.1 m }", true),
    ("joint j{i} revolute on base { alpha 90 deg }", true),
    ("joint j{i} revolute on base { d = , alpha = 1 }", true),
    ("joint j{i} revolute on base { d = 0.1 m, alpha }", true),
    ("link j{i} { M = 2 kg XX = }", true),
    ("link j{i} { M = 2 kg, com = [0, 0.1 m, }", true),
    ("param = 0.2 m", false),
    ("param link = 0.3 m", false),
    ("wrench { FX = 1 N }", false),
    ("joint revolute on base", false),
];

/// One generated statement: its template index in `GOOD` (`Ok`) or `BROKEN` (`Err`).
fn statement() -> impl Strategy<Value = Result<usize, usize>> {
    prop_oneof![(0..GOOD.len()).prop_map(Ok), (0..BROKEN.len()).prop_map(Err)]
}

/// The text of a robot of `stmts`, and per statement its line (0-based) in the whole file that
/// starts at line `first_line`.
fn robot(name: &str, stmts: &[Result<usize, usize>], first_line: usize) -> (String, Vec<usize>) {
    let mut text = format!("robot {name} {{\n");
    let mut lines = Vec::new();
    for (i, s) in stmts.iter().enumerate() {
        let template = match s {
            Ok(g) => GOOD[*g],
            Err(b) => BROKEN[*b].0,
        };
        lines.push(first_line + 1 + i);
        text.push_str("    ");
        text.push_str(&template.replace("{i}", &i.to_string()));
        text.push('\n');
    }
    text.push_str("}\n");
    (text, lines)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn k_broken_statements_give_k_errors(
        a in prop::collection::vec(statement(), 1..12),
        b in prop::collection::vec(statement(), 1..6),
    ) {
        let (text_a, lines_a) = robot("A", &a, 0);
        let (text_b, lines_b) = robot("B", &b, text_a.lines().count());
        let text = format!("{text_a}{text_b}");
        let (file, errors) = parse(&text);

        let index = LineIndex::new(&text);
        let mut error_lines: Vec<usize> = errors.iter().map(|d| index.line_col(d.span.start).line as usize).collect();
        error_lines.sort_unstable();
        let broken_lines: Vec<usize> = a
            .iter()
            .zip(&lines_a)
            .chain(b.iter().zip(&lines_b))
            .filter(|(s, _)| s.is_err())
            .map(|(_, line)| *line)
            .collect();
        prop_assert_eq!(&error_lines, &broken_lines, "{}\n{:#?}", text, errors);
        prop_assert!(errors.iter().all(|d| d.code == "E0002"), "{errors:#?}");

        let kept = |stmts: &[Result<usize, usize>]| {
            stmts.iter().filter(|s| match s { Ok(_) => true, Err(b) => BROKEN[*b].1 }).count()
        };
        prop_assert_eq!(file.items.len(), 2);
        for (item, stmts) in file.items.iter().zip([&a, &b]) {
            let Item::Robot(robot) = item else { panic!("not a robot: {item:?}") };
            prop_assert_eq!(robot.stmts.len(), kept(stmts), "{}\n{:#?}", text, robot.stmts);
        }
    }
}

/// The statements of the generator are what they claim: each well-formed one parses alone
/// without error, each broken one gives exactly one error (so the property above cannot pass by
/// a template that is not broken, or broken twice).
#[test]
fn templates_are_what_they_claim() {
    for good in GOOD {
        let (_, errors) = parse(&format!("robot A {{\n    {}\n}}\n", good.replace("{i}", "1")));
        assert!(errors.is_empty(), "{good}: {errors:?}");
    }
    for (broken, _) in BROKEN {
        let (_, errors) = parse(&format!("robot A {{\n    {}\n}}\n", broken.replace("{i}", "1")));
        assert_eq!(errors.len(), 1, "{broken}: {errors:?}");
    }
}
