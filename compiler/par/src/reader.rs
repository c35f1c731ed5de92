//! Reading a `.par` file: statements `key = values`, then a [`ParRobot`] checked against the
//! rules of the guide (chapter 1 and 5.4.1).
//!
//! A statement starts with `key =` at the beginning of a line and runs to the next one. Its
//! values are a brace list `{a, b, c}` (OpenSYMORO; nested braces are flattened) or a bare list
//! `a, b, c` (SYMORO+); either may continue over several lines, and a line break between two
//! values separates them like a comma.

use std::collections::BTreeMap;

use crate::ParRobot;
use crate::decode::{Encoding, decode};
use crate::expr::{Expr, Parser};
use crate::keys::{FrameKey, KNOWN_KEYS, Key};
use crate::lexer::{Tok, Token, lex};
use crate::robot::{DYNAMIC_KEYS, ParError, Pos};

/// Larger robots are refused (SYMORO+ allows NJ ≤ 100, n ≤ 80).
const MAX_COUNT: usize = 1000;
/// Reading stops reporting after this many errors.
const MAX_ERRORS: usize = 100;

/// One value of a list, with its place.
struct Item {
    expr: Expr,
    pos: Pos,
}

/// `key = values`.
struct Statement {
    key: Key,
    key_text: String,
    pos: Pos,
    items: Vec<Item>,
    /// A string value (`Robotname = 'x'`).
    string: Option<String>,
}

/// `name = value;`: the numeric value of a symbol (the form of SYMORO+'s `.cons` file, guide
/// 5.8.1, remark 2 of the numerical method).
struct Constant {
    name: String,
    pos: Pos,
    expr: Expr,
}

/// Reads a robot from the bytes of a `.par` file (UTF-8, or Latin-1 when not valid UTF-8).
pub fn read_par(bytes: &[u8]) -> Result<ParRobot, Vec<ParError>> {
    import(bytes).map(|imported| imported.robot)
}

/// A robot read from a `.par` file, with the encoding it was read in.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    /// The robot.
    pub robot: ParRobot,
    /// The encoding decided for the whole file.
    pub encoding: Encoding,
}

impl Imported {
    /// The `.symo` translation ([`crate::to_symo`]), its header stating the encoding.
    pub fn symo(&self) -> String {
        crate::symo::translate(&self.robot, Some(self.encoding))
    }
}

/// Reads a robot from the bytes of a `.par` file: [`read_par`], and the encoding decided for
/// the file (UTF-8 when valid, else Latin-1 throughout; a file that mixes them is an error).
pub fn import(bytes: &[u8]) -> Result<Imported, Vec<ParError>> {
    let (text, encoding) = decode(bytes).map_err(|e| vec![e])?;
    let robot = read_text(&text)?;
    Ok(Imported { robot, encoding })
}

fn read_text(text: &str) -> Result<ParRobot, Vec<ParError>> {
    let lexed = lex(text);
    let mut errors = lexed.errors;
    let mut constants = Vec::new();
    let statements = statements(&lexed.tokens, &mut constants, &mut errors);
    let robot = assemble(statements, constants, lexed.name, &mut errors);
    if errors.is_empty() {
        Ok(robot.expect("a robot when there is no error"))
    } else {
        errors.sort_by_key(|e| (e.line, e.column));
        errors.truncate(MAX_ERRORS);
        Err(errors)
    }
}

/// Splits the tokens into statements and parses their values. A statement may end with `;`;
/// one whose name is not a key and that ends with `;` is a constant.
fn statements(tokens: &[Token], constants: &mut Vec<Constant>, errors: &mut Vec<ParError>) -> Vec<Statement> {
    let starts_statement = |i: usize| {
        matches!(tokens[i].tok, Tok::Ident(_))
            && tokens[i].nl_before
            && tokens.get(i + 1).is_some_and(|t| t.tok == Tok::Eq)
    };
    let starts: Vec<usize> = (0..tokens.len()).filter(|&i| starts_statement(i)).collect();
    if let Some(first) = tokens.first().filter(|_| starts.first() != Some(&0)) {
        errors.push(
            ParError::new(
                first.pos,
                format!("expected `key = value` at the start of a line, found {}", first.tok.describe()),
            )
            .with_hint("each line of a .par file is `key = values` or a continuation of the values above"),
        );
    }
    let mut out = Vec::new();
    for (n, &start) in starts.iter().enumerate() {
        let end = starts.get(n + 1).copied().unwrap_or(tokens.len());
        let Tok::Ident(key_text) = &tokens[start].tok else { unreachable!("a statement starts with its key") };
        let pos = tokens[start].pos;
        let mut value = &tokens[start + 2..end];
        let terminated = matches!(value.last(), Some(Token { tok: Tok::Semicolon, .. }));
        if terminated {
            value = &value[..value.len() - 1];
        }
        let Some(key) = Key::lookup(key_text) else {
            if terminated {
                match values(value, key_text, pos) {
                    Ok(mut items) if items.len() == 1 => {
                        let expr = items.remove(0).expr;
                        constants.push(Constant { name: key_text.clone(), pos, expr });
                    }
                    Ok(_) => errors.push(
                        ParError::new(pos, format!("the constant `{key_text}` has several values"))
                            .with_hint(format!("a constant is one value: `{key_text} = 0.45;`")),
                    ),
                    Err(error) => errors.push(error),
                }
                continue;
            }
            errors.push(ParError::new(pos, format!("unknown key `{key_text}`")).with_hint(format!(
                "the keys are {KNOWN_KEYS}; a constant's value is written `{key_text} = value;` (with the `;`)"
            )));
            continue;
        };
        let mut statement = Statement { key, key_text: key_text.clone(), pos, items: Vec::new(), string: None };
        if key == Key::Ignored {
            continue;
        }
        if let [Token { tok: Tok::Str(s), .. }] = value {
            statement.string = Some(s.clone());
        } else {
            match values(value, key_text, pos) {
                Ok(items) => statement.items = items,
                Err(error) => {
                    errors.push(error);
                    continue;
                }
            }
        }
        out.push(statement);
    }
    out
}

/// The values of one statement.
fn values(tokens: &[Token], key: &str, pos: Pos) -> Result<Vec<Item>, ParError> {
    let mut parser = Parser::new(tokens);
    let mut items = Vec::new();
    if parser.peek().is_none() {
        return Err(
            ParError::new(pos, format!("`{key}` has no value")).with_hint(format!("write `{key} = value, value, …`"))
        );
    }
    if parser.at(&Tok::LBrace) {
        braced(&mut parser, &mut items, key, pos, 0)?;
        if let Some(extra) = parser.peek() {
            return Err(ParError::new(
                extra.pos,
                format!("unexpected {} after the closing `}}` of `{key}`", extra.tok.describe()),
            ));
        }
        return Ok(items);
    }
    loop {
        let item_pos = parser.here();
        items.push(Item { expr: parser.expr()?, pos: item_pos });
        match parser.peek() {
            None => return Ok(items),
            Some(Token { tok: Tok::Comma, .. }) => {
                parser.bump();
                if parser.peek().is_none() {
                    return Ok(items); // a trailing comma before the next key
                }
                if parser.at(&Tok::Comma) {
                    return Err(ParError::new(parser.here(), format!("empty value in the list of `{key}`")));
                }
            }
            Some(Token { nl_before: true, .. }) => {}
            Some(t) => {
                return Err(ParError::new(
                    t.pos,
                    format!("expected `,` between the values of `{key}`, found {}", t.tok.describe()),
                ));
            }
        }
    }
}

/// `{ value, {nested}, … }`, flattened into `items`.
fn braced(parser: &mut Parser<'_>, items: &mut Vec<Item>, key: &str, pos: Pos, depth: usize) -> Result<(), ParError> {
    if depth > 4 {
        return Err(ParError::new(parser.here(), format!("lists nested too deeply in `{key}`")));
    }
    parser.bump(); // `{`
    let unclosed = || {
        ParError::new(pos, format!("the list of `{key}` has no closing `}}`"))
            .with_hint("close the list with `}` before the next key")
    };
    if parser.at(&Tok::RBrace) {
        parser.bump();
        return Ok(());
    }
    loop {
        if parser.at(&Tok::LBrace) {
            braced(parser, items, key, pos, depth + 1)?;
        } else {
            if parser.peek().is_none() {
                return Err(unclosed());
            }
            let item_pos = parser.here();
            items.push(Item { expr: parser.expr()?, pos: item_pos });
        }
        match parser.peek() {
            None => return Err(unclosed()),
            Some(Token { tok: Tok::Comma, .. }) => {
                parser.bump();
            }
            Some(Token { tok: Tok::RBrace, .. }) => {
                parser.bump();
                return Ok(());
            }
            Some(Token { nl_before: true, .. }) => {}
            Some(t) => {
                return Err(ParError::new(
                    t.pos,
                    format!("expected `,` or `}}` in the list of `{key}`, found {}", t.tok.describe()),
                ));
            }
        }
    }
}

/// Checks the statements and builds the robot (`None` when the counts are unusable).
fn assemble(
    statements: Vec<Statement>,
    constants: Vec<Constant>,
    comment_name: Option<String>,
    errors: &mut Vec<ParError>,
) -> Option<ParRobot> {
    let mut by_key: BTreeMap<Key, Statement> = BTreeMap::new();
    for statement in statements {
        if let Some(first) = by_key.get(&statement.key) {
            errors.push(
                ParError::new(
                    statement.pos,
                    format!("`{}` is given twice (first on line {})", statement.key_text, first.pos.line),
                )
                .with_hint("keep one of the two"),
            );
            continue;
        }
        by_key.insert(statement.key, statement);
    }
    let mut take = |key: Key| by_key.remove(&key);
    let mut ok = true;

    // Counts.
    let mut required = |key: Key, name: &str, errors: &mut Vec<ParError>| {
        let statement = take(key);
        if statement.is_none() {
            errors.push(
                ParError::new(Pos::START, format!("missing `{name}`"))
                    .with_hint("a .par file starts with `NF = …`, `NL = …`, `NJ = …` and `Type = …`"),
            );
        }
        count(statement, name, errors)
    };
    let nl = required(Key::Nl, "NL", errors);
    let nj = required(Key::Nj, "NJ", errors);
    let nf_statement = take(Key::Nf);
    let (Some((nl, _)), Some((nj, nj_pos))) = (nl, nj) else { return None };
    if nj < nl {
        errors.push(ParError::new(nj_pos, format!("NJ = {nj} is less than NL = {nl}")).with_hint(
            "a robot has at least one joint per link; a closed structure has NJ = NL + B joints, B the number of loops",
        ));
        return None;
    }
    let nf = nl + 2 * (nj - nl);
    if let Some((given, pos)) = count(nf_statement, "NF", errors)
        && given != nf
    {
        errors.push(ParError::new(pos, format!("NF = {given} but NL = {nl} and NJ = {nj} give {nf} frames")).with_hint(
            "NF = NL + 2 B, where B = NJ − NL is the number of closed loops (each adds a cut frame and a closure frame)",
        ));
        ok = false;
    }

    let mut robot = ParRobot::new(comment_name.unwrap_or_default(), nl, nj);
    if let Some(s) = take(Key::Name) {
        match s.string {
            Some(name) => robot.name = name,
            None => errors.push(ParError::new(s.pos, "`Robotname` must be a quoted name: `Robotname = 'name'`")),
        }
    }
    for c in constants {
        match robot.constants.iter().position(|(name, _)| *name == c.name) {
            Some(_) => errors.push(
                ParError::new(c.pos, format!("the constant `{}` is given twice", c.name))
                    .with_hint("keep one of the two"),
            ),
            None => robot.constants.push((c.name, c.expr.canonical())),
        }
    }
    robot.is_mobile = flag(take(Key::IsMobile), errors);
    robot.is_floating = flag(take(Key::IsFloating), errors);

    // Geometric parameters, per frame.
    let frame_count = format!("one value per frame 1..NF (NF = {nf})");
    for (key, field) in [
        (FrameKey::Gamma, &mut robot.gamma),
        (FrameKey::B, &mut robot.b),
        (FrameKey::Alpha, &mut robot.alpha),
        (FrameKey::D, &mut robot.d),
        (FrameKey::Theta, &mut robot.theta),
        (FrameKey::R, &mut robot.r),
    ] {
        if let Some(values) = expressions(take(Key::Frame(key)), nf, &frame_count, errors) {
            *field = values;
        }
    }
    let ant = integers(take(Key::Frame(FrameKey::Ant)), nf, &frame_count, errors);
    let sigma = integers(take(Key::Frame(FrameKey::Sigma)), nf, &frame_count, errors);
    let mu = integers(take(Key::Frame(FrameKey::Mu)), nf, &frame_count, errors);
    if let Some(ant) = ant {
        for (j, &(a, pos)) in (1..).zip(&ant) {
            if a >= j {
                errors.push(
                    ParError::new(pos, format!("a({j}) = {a}: the antecedent of frame {j} must have a smaller number"))
                        .with_hint("number the links from the base to the terminals, so that a(j) < j"),
                );
            } else if j > nl && a > nl {
                errors.push(
                    ParError::new(pos, format!("a({j}) = {a}: frame {j} is a cut or closure frame, its antecedent must be a link 0..NL = {nl}"))
                        .with_hint("frames NL+1..NJ are the cut joints and NJ+1..NF their closure frames; both sit on links"),
                );
            } else {
                robot.ant[j - 1] = a;
            }
        }
    }
    if let Some(sigma) = sigma {
        for (j, &(s, pos)) in (1..).zip(&sigma) {
            let expected = if j > nj {
                (s != 2).then_some("frames NJ+1..NF are closure frames: σ = 2")
            } else if j > nl {
                (s > 1).then_some("frames NL+1..NJ are cut joints: σ = 0 (revolute) or 1 (prismatic)")
            } else {
                (s > 2).then_some("σ is 0 (revolute), 1 (prismatic) or 2 (fixed frame)")
            };
            match expected {
                Some(hint) => {
                    errors.push(ParError::new(pos, format!("σ{j} = {s} is not allowed here")).with_hint(hint))
                }
                None => robot.sigma[j - 1] = s as u8,
            }
        }
    }
    if let Some(mu) = mu {
        for (j, &(m, pos)) in (1..).zip(&mu) {
            if m > 1 {
                errors.push(ParError::new(pos, format!("µ{j} = {m}: µ is 1 (active) or 0 (passive)")));
            } else {
                robot.mu[j - 1] = m as u8;
            }
        }
    }

    // Dynamic parameters, per link (OpenSYMORO adds link 0 for mobile and floating bases).
    let with_base = robot.is_mobile || robot.is_floating;
    for (i, key) in DYNAMIC_KEYS.iter().enumerate() {
        let Some(statement) = take(Key::Link(i)) else { continue };
        let mut expected = nl;
        let mut description = format!("one value per link 1..NL (NL = {nl})");
        if with_base && statement.items.len() == nl + 1 {
            expected = nl + 1;
        } else if with_base {
            description.push_str(", or NL + 1 values with link 0 first");
        }
        if let Some(mut values) = expressions(Some(statement), expected, &description, errors) {
            if expected == nl + 1 {
                robot.base_dynamic.insert(key.to_string(), values.remove(0));
            }
            robot.dynamic.insert(key.to_string(), values);
        }
    }

    // Joints.
    let joint_count = format!("one value per joint 1..NJ (NJ = {nj})");
    if let Some(values) = expressions(take(Key::Qp), nj, &joint_count, errors) {
        robot.qp = values;
    }
    if let Some(values) = expressions(take(Key::Qdp), nj, &joint_count, errors) {
        robot.qdp = values;
    }
    if let Some(values) = expressions(take(Key::K), nj, &joint_count, errors) {
        robot.k = values;
    }
    if let Some(eta) = integers(take(Key::Eta), nj, &joint_count, errors) {
        for (j, &(e, pos)) in (1..).zip(&eta) {
            if e > 1 {
                errors.push(ParError::new(pos, format!("eta{j} = {e}: eta is 1 (elastic joint) or 0 (rigid)")));
            }
        }
        robot.eta = eta.iter().map(|&(e, _)| e.min(1) as u8).collect();
    }

    // The base and gravity.
    for (key, field) in [
        (Key::W0, &mut robot.w0),
        (Key::Wp0, &mut robot.wp0),
        (Key::V0, &mut robot.v0),
        (Key::Vp0, &mut robot.vp0),
        (Key::G, &mut robot.g),
    ] {
        if let Some(values) = expressions(take(key), 3, "three components", errors) {
            *field = values.try_into().expect("three values");
        }
    }
    if let Some(mut statement) = take(Key::Z) {
        if statement.items.len() == 12 {
            // The 3×4 upper part: the last row is implied.
            for value in ["0", "0", "0", "1"] {
                statement.items.push(Item { expr: Expr::Num(value.into()), pos: statement.pos });
            }
        }
        if let Some(values) = expressions(
            Some(statement),
            16,
            "the 16 elements of the 4×4 matrix, row by row (or the 12 of its first 3 rows)",
            errors,
        ) {
            robot.z = values.try_into().expect("sixteen values");
        }
    }

    // The structure.
    let inferred = if nj > nl {
        2
    } else if robot.ant.iter().enumerate().any(|(i, &a)| a != i) {
        1
    } else {
        0
    };
    robot.structure = inferred;
    if let Some(statement) = take(Key::Type) {
        match single_integer(&statement, errors) {
            Some(t) if t > 2 => errors.push(
                ParError::new(statement.pos, format!("Type = {t}")).with_hint("Type is 0 (simple open chain), 1 (tree) or 2 (closed loops)"),
            ),
            Some(t) if (t == 2) != (nj > nl) => errors.push(
                ParError::new(statement.pos, format!("Type = {t} but NL = {nl} and NJ = {nj}")).with_hint(
                    "a closed structure (Type = 2) has more joints than links (NJ = NL + B); open ones (Type 0 or 1) have NJ = NL",
                ),
            ),
            Some(t) => robot.structure = t as u8,
            None => {}
        }
    }
    debug_assert!(by_key.is_empty(), "every key is used: {:?}", by_key.keys().collect::<Vec<_>>());
    (ok && errors.is_empty()).then_some(robot)
}

/// A whole number alone: `NL = 6`.
fn single_integer(statement: &Statement, errors: &mut Vec<ParError>) -> Option<usize> {
    match statement.items.as_slice() {
        [item] => integer(item, &statement.key_text, errors),
        _ => {
            errors.push(ParError::new(statement.pos, format!("`{}` takes one whole number", statement.key_text)));
            None
        }
    }
}

fn integer(item: &Item, key: &str, errors: &mut Vec<ParError>) -> Option<usize> {
    let value = match &item.expr {
        Expr::Num(text) if text.bytes().all(|b| b.is_ascii_digit()) => text.parse::<usize>().ok(),
        _ => None,
    };
    if value.is_none() {
        errors.push(
            ParError::new(item.pos, format!("`{key}` takes whole numbers, found `{}`", item.expr.canonical()))
                .with_hint("write a non-negative integer such as 0, 1 or 2"),
        );
    }
    value
}

/// NF, NL or NJ with its place.
fn count(statement: Option<Statement>, name: &str, errors: &mut Vec<ParError>) -> Option<(usize, Pos)> {
    let statement = statement?;
    let value = single_integer(&statement, errors)?;
    if name != "NF" && value == 0 {
        errors.push(ParError::new(statement.pos, format!("{name} = 0: a robot has at least one link and one joint")));
        return None;
    }
    if value > MAX_COUNT {
        errors.push(
            ParError::new(statement.pos, format!("{name} = {value} is more than {MAX_COUNT}"))
                .with_hint("SYMORO+ allows up to 100 joints"),
        );
        return None;
    }
    Some((value, statement.pos))
}

/// `is_mobile = True | False | 1 | 0`.
fn flag(statement: Option<Statement>, errors: &mut Vec<ParError>) -> bool {
    let Some(statement) = statement else { return false };
    let value = match statement.items.as_slice() {
        [Item { expr: Expr::Sym(s), .. }] if s.eq_ignore_ascii_case("true") => Some(true),
        [Item { expr: Expr::Sym(s), .. }] if s.eq_ignore_ascii_case("false") => Some(false),
        [Item { expr: Expr::Num(s), .. }] if s == "1" => Some(true),
        [Item { expr: Expr::Num(s), .. }] if s == "0" => Some(false),
        _ => None,
    };
    value.unwrap_or_else(|| {
        errors.push(ParError::new(statement.pos, format!("`{}` is True or False (or 1 or 0)", statement.key_text)));
        false
    })
}

/// Checks a list's length: an error at the key otherwise.
fn check_length(statement: &Statement, expected: usize, description: &str, errors: &mut Vec<ParError>) -> bool {
    let n = statement.items.len();
    if n == expected {
        return true;
    }
    errors.push(
        ParError::new(
            statement.pos,
            format!("`{}` has {n} value{} but needs {expected}", statement.key_text, if n == 1 { "" } else { "s" }),
        )
        .with_hint(format!("give {description}")),
    );
    false
}

/// The canonical value strings of a list of `expected` values.
fn expressions(
    statement: Option<Statement>,
    expected: usize,
    description: &str,
    errors: &mut Vec<ParError>,
) -> Option<Vec<String>> {
    let statement = statement?;
    check_length(&statement, expected, description, errors)
        .then(|| statement.items.iter().map(|i| i.expr.canonical()).collect())
}

/// A list of `expected` whole numbers with their lines.
fn integers(
    statement: Option<Statement>,
    expected: usize,
    description: &str,
    errors: &mut Vec<ParError>,
) -> Option<Vec<(usize, Pos)>> {
    let statement = statement?;
    if !check_length(&statement, expected, description, errors) {
        return None;
    }
    let before = errors.len();
    let values: Vec<(usize, Pos)> = statement
        .items
        .iter()
        .filter_map(|item| integer(item, &statement.key_text, errors).map(|v| (v, item.pos)))
        .collect();
    (errors.len() == before).then_some(values)
}
