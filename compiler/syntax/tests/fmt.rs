//! Tests of the canonical formatter.
//!
//! - `fixtures`: every `tests/fmt/NAME.in.symo` formats to `tests/fmt/NAME.out.symo`, the
//!   output is a fixed point, and formatting loses no comment and changes no syntax tree.
//!   Run with `UPDATE_FMT_FIXTURES=1` to (re)write the `.out.symo` files, then review them.
//! - `random_programs`: the same properties on generated programs, written with random
//!   white space, comments and optional separators.
//! - `workspace_symo_files`: the same properties on the `.symo` files of `std/` and
//!   `examples/` (files that do not parse are skipped; the files are never written).

use std::fs;
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use robotc_syntax::fmt::format;
use robotc_syntax::{Token, lex, parse};

/// The `Debug` print of a syntax tree with every span (`12..15`) replaced by `_`.
fn strip_spans(debug: &str) -> String {
    let bytes = debug.as_bytes();
    let mut out = String::with_capacity(debug.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() && (i == 0 || !bytes[i - 1].is_ascii_digit()) {
            let mut j = i;
            while j < bytes.len() && bytes[j].is_ascii_digit() {
                j += 1;
            }
            if debug[j..].starts_with("..") {
                let mut k = j + 2;
                while k < bytes.len() && bytes[k].is_ascii_digit() {
                    k += 1;
                }
                if k > j + 2 {
                    out.push('_');
                    i = k;
                    continue;
                }
            }
            out.push_str(&debug[i..j]);
            i = j;
            continue;
        }
        let c = debug[i..].chars().next().expect("in bounds");
        out.push(c);
        i += c.len_utf8();
    }
    out
}

/// The syntax tree of a text without its spans; panics on syntax errors.
fn tree(text: &str) -> String {
    let (file, errors) = parse(text);
    assert!(errors.is_empty(), "syntax errors in\n{text}\n{errors:?}");
    strip_spans(&format!("{file:?}"))
}

/// The comments of a text, in order, as the formatter prints them.
fn comments(text: &str) -> Vec<String> {
    lex(text)
        .into_iter()
        .filter_map(|(t, _)| match t {
            Token::Comment(c) | Token::DocComment(c) if c.starts_with("/*") => Some(c.replace("\r\n", "\n")),
            Token::Comment(c) | Token::DocComment(c) => Some(c.trim_end().to_string()),
            _ => None,
        })
        .collect()
}

/// Formats `input` and checks every property of the output; returns it.
fn check(input: &str) -> Result<String, String> {
    let output = format(input).ok_or_else(|| "format returned None".to_string())?;
    let again = format(&output).ok_or_else(|| format!("the output does not parse:\n{output}"))?;
    if again != output {
        return Err(format!("not idempotent:\n--- once\n{output}\n--- twice\n{again}"));
    }
    if tree(input) != tree(&output) {
        return Err(format!("the syntax tree changed:\n{}\n{}\n--- output\n{output}", tree(input), tree(&output)));
    }
    let (before, after) = (comments(input), comments(&output));
    if before != after {
        return Err(format!("comments changed:\n{before:#?}\n{after:#?}\n--- output\n{output}"));
    }
    if !output.is_empty() && (!output.ends_with('\n') || output.ends_with("\n\n")) {
        return Err(format!("the output must end with exactly one newline:\n{output:?}"));
    }
    if output.starts_with('\n') || output.contains("\n\n\n") {
        return Err(format!("stray blank lines:\n{output}"));
    }
    Ok(output)
}

fn fixture_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fmt")
}

#[test]
fn fixtures() {
    let update = std::env::var_os("UPDATE_FMT_FIXTURES").is_some();
    let mut inputs: Vec<PathBuf> = fs::read_dir(fixture_dir())
        .expect("tests/fmt exists")
        .map(|e| e.expect("readable").path())
        .filter(|p| p.to_string_lossy().ends_with(".in.symo"))
        .collect();
    inputs.sort();
    assert!(inputs.len() >= 12, "expected at least 12 fixtures, found {}", inputs.len());
    let mut failures = Vec::new();
    for input_path in &inputs {
        let name = input_path.file_name().unwrap().to_string_lossy().trim_end_matches(".in.symo").to_string();
        let expected_path = input_path.with_file_name(format!("{name}.out.symo"));
        let input = fs::read_to_string(input_path).expect("readable fixture");
        let output = match check(&input) {
            Ok(output) => output,
            Err(e) => {
                failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        if update {
            fs::write(&expected_path, &output).expect("writable fixture");
            continue;
        }
        let expected = fs::read_to_string(&expected_path).unwrap_or_default();
        if output != expected {
            failures.push(format!(
                "{name}: output differs from {name}.out.symo:\n--- got\n{output}\n--- expected\n{expected}"
            ));
        } else if format(&expected).as_deref() != Some(expected.as_str()) {
            failures.push(format!("{name}: {name}.out.symo is not a fixed point"));
        }
        if output.lines().any(|l| l.ends_with([' ', '\t'])) {
            failures.push(format!("{name}: trailing white space in the output"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn refuses_text_with_syntax_errors() {
    for text in [
        "robot A { joint j1 revolute base }",
        "robot A { joint j1 revolute on base { alpha = } }",
        "robot A {",
        "use std::joints::spherical",
        "robot A { param x = 1 } @",
        "robot A { } /* unterminated",
        "joint_type t { revolute { d = 1 m = 2 } }",
        "robot A { param x = \"text\" }",
    ] {
        assert_eq!(format(text), None, "{text}");
    }
}

#[test]
fn empty_and_comment_only_files() {
    assert_eq!(format("").as_deref(), Some(""));
    assert_eq!(format(" \n\n\t\n").as_deref(), Some(""));
    assert_eq!(
        format("\n\n// only a comment   \n\n\n/* and another */\n\n").as_deref(),
        Some("// only a comment\n\n/* and another */\n")
    );
}

#[test]
fn crlf_line_ends() {
    let input =
        "// Stäubli\r\nrobot A {\r\n    param x = 1 // x\r\n\r\n\r\n    /* a\r\n       b */\r\n    param y\r\n}\r\n";
    let output = check(input).unwrap();
    assert_eq!(output, "// Stäubli\nrobot A {\n    param x = 1 // x\n\n    /* a\n       b */\n    param y\n}\n");
}

/// Files of the workspace (written by other people): the formatter must be lossless and
/// idempotent on them. They are only read.
#[test]
fn workspace_symo_files() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files = Vec::new();
    for dir in ["std", "examples"] {
        collect_symo(&root.join(dir), &mut files);
    }
    let mut failures = Vec::new();
    for path in files {
        let Ok(text) = fs::read_to_string(&path) else { continue };
        if !parse(&text).1.is_empty() {
            continue;
        }
        if let Err(e) = check(&text) {
            failures.push(format!("{}: {e}", path.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

fn collect_symo(dir: &Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            collect_symo(&path, files);
        } else if path.extension().is_some_and(|e| e == "symo") {
            files.push(path);
        }
    }
}

// ------------------------------------------------------------------------ random programs

/// A program as a list of tokens; they are joined with random separators.
type Toks = Vec<String>;

fn toks(parts: &[&str]) -> Toks {
    parts.iter().map(|s| s.to_string()).collect()
}

fn one_of(options: &'static [&'static str]) -> impl Strategy<Value = Toks> + Clone {
    proptest::sample::select(options).prop_map(|s| vec![s.to_string()])
}

fn name() -> impl Strategy<Value = Toks> + Clone {
    one_of(&["A", "RX90", "j1", "j2", "wrist", "β", "_x", "Stäubli", "tool", "a_rather_long_joint_name_to_wrap_blocks"])
}

/// Any name, including those of units.
fn ident() -> impl Strategy<Value = Toks> + Clone {
    one_of(&["x", "D3", "pi", "m", "s", "g", "deg", "β", "t2", "RL4", "a_rather_long_parameter_name_to_wrap"])
}

fn number() -> impl Strategy<Value = Toks> + Clone {
    let literal = proptest::sample::select(&["0", "12", "0.450", ".5", "1e-3", "90", "2.", "3", "1E+2"][..]);
    let unit = prop_oneof![
        6 => Just(toks(&[])),
        1 => Just(toks(&["m"])),
        1 => Just(toks(&["deg"])),
        1 => Just(toks(&["kg", "*", "m", "^", "2"])),
        1 => Just(toks(&["kg", "·", "m", "²"])),
        1 => Just(toks(&["m", "/", "s", "^", "2"])),
        1 => Just(toks(&["N", "*", "m", "/", "rad"])),
        1 => Just(toks(&["g"])),
    ];
    (literal, unit).prop_map(|(l, mut u)| {
        u.insert(0, l.to_string());
        u
    })
}

fn wrap(open: &str, mut inner: Toks, close: &str) -> Toks {
    inner.insert(0, open.to_string());
    inner.push(close.to_string());
    inner
}

fn prefix(op: &str, mut inner: Toks) -> Toks {
    inner.insert(0, op.to_string());
    inner
}

fn expr() -> impl Strategy<Value = Toks> + Clone {
    let leaf = prop_oneof![number(), ident()];
    leaf.prop_recursive(3, 24, 3, |inner| {
        // Exponents never carry a unit: `2 m ^ 3 kg` is no expression.
        let exponent = prop_oneof![
            one_of(&["2", "3", "0.5", "x", "n"]),
            one_of(&["2", "x"]).prop_map(|t| prefix("-", t)),
            one_of(&["3", "s"]).prop_map(|t| prefix("+", t)),
            inner.clone().prop_map(|t| wrap("(", t, ")")),
        ];
        prop_oneof![
            (inner.clone(), one_of(&["+", "-", "*", "/", "·"]), inner.clone()).prop_map(|(mut l, op, r)| {
                l.extend(op);
                l.extend(r);
                l
            }),
            inner.clone().prop_map(|t| prefix("-", t)),
            inner.clone().prop_map(|t| prefix("+", t)),
            inner.clone().prop_map(|t| wrap("(", t, ")")),
            (inner.clone(), exponent).prop_map(|(mut b, e)| {
                b.push("^".to_string());
                b.extend(e);
                b
            }),
            (one_of(&["sin", "cos", "sqrt"]), proptest::collection::vec(inner, 0..3), any::<bool>()).prop_map(
                |(mut f, args, trailing)| {
                    f.push("(".to_string());
                    let n = args.len();
                    for (i, a) in args.into_iter().enumerate() {
                        f.extend(a);
                        if i + 1 < n || trailing {
                            f.push(",".to_string());
                        }
                    }
                    f.push(")".to_string());
                    f
                }
            ),
        ]
    })
}

fn list(items: Vec<Toks>, trailing: bool) -> Toks {
    let n = items.len();
    let mut out = Toks::new();
    for (i, item) in items.into_iter().enumerate() {
        out.extend(item);
        if i + 1 < n || (trailing && n > 0) {
            out.push(",".to_string());
        }
    }
    out
}

fn value() -> impl Strategy<Value = Toks> + Clone {
    let vector = |inner: BoxedStrategy<Toks>| {
        (proptest::collection::vec(inner, 0..5), any::<bool>()).prop_map(|(items, t)| wrap("[", list(items, t), "]"))
    };
    let row = vector(expr().boxed());
    prop_oneof![
        3 => expr(),
        2 => row.clone(),
        1 => vector(row.boxed()),
    ]
}

fn block() -> impl Strategy<Value = Toks> + Clone {
    let field_name = one_of(&["alpha", "d", "r", "Z", "XX", "M", "m", "s", "deg", "vars"]);
    proptest::collection::vec((field_name, value(), any::<bool>()), 0..5).prop_map(|fields| {
        let mut out = toks(&["{"]);
        let n = fields.len();
        for i in 0..n {
            let (name, value, comma) = &fields[i];
            out.extend(name.clone());
            out.push("=".to_string());
            out.extend(value.clone());
            // A value followed by a unit's name needs its comma: `d = 2 m = 3` reads `2 m`.
            let next_is_unit = fields.get(i + 1).is_some_and(|(n, _, _)| ["m", "s", "deg"].contains(&n[0].as_str()));
            if *comma || next_is_unit {
                out.push(",".to_string());
            }
        }
        out.push("}".to_string());
        out
    })
}

fn opt_block() -> impl Strategy<Value = Toks> + Clone {
    prop_oneof![2 => Just(Toks::new()), 3 => block()]
}

fn name_ref() -> impl Strategy<Value = Toks> + Clone {
    prop_oneof![
        4 => one_of(&["base", "j1", "j2", "wrist"]),
        1 => Just(toks(&["wrist", ".1"])),
        1 => Just(toks(&["wrist", ".", "2"])),
        1 => Just(toks(&["wrist", ".", "pitch"])),
        1 => Just(toks(&["wrist", ".", "1e5"])),
    ]
}

fn kind() -> impl Strategy<Value = Toks> + Clone {
    one_of(&["revolute", "prismatic", "fixed", "spherical"])
}

fn modifiers() -> impl Strategy<Value = Toks> + Clone {
    proptest::collection::vec(one_of(&["active", "passive", "elastic"]), 0..3).prop_map(|m| m.concat())
}

fn semi() -> impl Strategy<Value = Toks> + Clone {
    prop_oneof![3 => Just(Toks::new()), 1 => Just(toks(&[";"]))]
}

fn cat(parts: Vec<Toks>) -> Toks {
    parts.concat()
}

fn stmt() -> impl Strategy<Value = Toks> + Clone {
    let param = (name(), proptest::option::of(expr()), semi()).prop_map(|(n, v, s)| {
        let v = v.map(|v| prefix("=", v)).unwrap_or_default();
        cat(vec![toks(&["param"]), n, v, s])
    });
    let joint = (name(), kind(), modifiers(), name_ref(), opt_block(), semi())
        .prop_map(|(n, k, m, r, b, s)| cat(vec![toks(&["joint"]), n, k, m, toks(&["on"]), r, b, s]));
    let frame = (name(), name_ref(), opt_block(), semi())
        .prop_map(|(n, r, b, s)| cat(vec![toks(&["frame"]), n, toks(&["on"]), r, b, s]));
    let link = (name_ref(), prop_oneof![one_of(&["general", "massless"]), block()], semi())
        .prop_map(|(r, b, s)| cat(vec![toks(&["link"]), r, b, s]));
    let wrench = (name_ref(), opt_block(), semi()).prop_map(|(r, b, s)| cat(vec![toks(&["wrench"]), r, b, s]));
    let cut = (name(), kind(), modifiers(), name_ref(), name_ref(), opt_block(), semi()).prop_map(
        |(n, k, m, a, b, blk, s)| cat(vec![toks(&["cut"]), n, k, m, toks(&["between"]), a, toks(&["and"]), b, blk, s]),
    );
    let closure = (block(), semi()).prop_map(|(b, s)| cat(vec![toks(&["closure"]), b, s]));
    let loop_ = (name(), proptest::option::of(cut), proptest::option::of(closure), semi()).prop_map(|(n, c, cl, s)| {
        cat(vec![toks(&["loop"]), n, toks(&["{"]), c.unwrap_or_default(), cl.unwrap_or_default(), toks(&["}"]), s])
    });
    let gravity = (value(), semi()).prop_map(|(v, s)| cat(vec![toks(&["gravity"]), v, s]));
    let base = (prop_oneof![one_of(&["mobile"]), block()], semi()).prop_map(|(b, s)| cat(vec![toks(&["base"]), b, s]));
    prop_oneof![param, joint, frame, link, wrench, loop_, gravity, base]
}

fn item() -> impl Strategy<Value = Toks> + Clone {
    let use_ = prop_oneof![
        Just(toks(&["use", "std", "::", "joints", "::", "spherical", ";"])),
        Just(toks(&["use", "x", ";"])),
        Just(toks(&["use", "std", "::", "joints", "::", "{", "spherical", ",", "universal", ",", "}", ";"])),
        Just(toks(&["use", "lib", "::", "{", "a", "}", ";"])),
        Just(toks(&["use", "lib", "::", "grippers", "::", "*", ";"])),
    ];
    let element = (one_of(&["revolute", "prismatic", "fixed"]), proptest::option::of(name()), opt_block(), semi())
        .prop_map(|(k, n, b, s)| cat(vec![k, n.unwrap_or_default(), b, s]));
    let joint_type = (name(), proptest::collection::vec(element, 0..4))
        .prop_map(|(n, e)| cat(vec![toks(&["joint_type"]), n, toks(&["{"]), e.concat(), toks(&["}"])]));
    let robot = (name(), proptest::collection::vec(stmt(), 0..6))
        .prop_map(|(n, s)| cat(vec![toks(&["robot"]), n, toks(&["{"]), s.concat(), toks(&["}"])]));
    prop_oneof![1 => use_, 1 => joint_type, 3 => robot]
}

fn separator() -> impl Strategy<Value = &'static str> {
    proptest::sample::select(
        &[
            " ",
            " ",
            " ",
            " ",
            " ",
            " ",
            " ",
            " ",
            " ",
            " ",
            " ",
            " ",
            "\n",
            "\n",
            "\n",
            "\n    ",
            "\n\n\n",
            "\t",
            " /* c */ ",
            " // Stäubli β\n",
            "\n/// doc\n",
            " /* two\n   lines */\n",
            "\n\n// own line\n",
            "\r\n",
            " // trailing spaces  \r\n",
        ][..],
    )
}

fn program() -> impl Strategy<Value = String> {
    proptest::collection::vec(item(), 0..4)
        .prop_map(|items| items.concat())
        .prop_flat_map(|tokens| {
            let n = tokens.len();
            (Just(tokens), proptest::collection::vec(separator(), n + 1))
        })
        .prop_map(|(tokens, seps)| {
            let mut text = String::new();
            for (token, sep) in tokens.iter().zip(&seps) {
                text.push_str(sep);
                text.push_str(token);
            }
            text.push_str(seps[seps.len() - 1]);
            text
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn random_programs(text in program()) {
        let (_, errors) = parse(&text);
        prop_assert!(errors.is_empty(), "the generator wrote an invalid program:\n{text}\n{errors:?}");
        if let Err(e) = check(&text) {
            prop_assert!(false, "{}\n--- input\n{}", e, text);
        }
    }
}
