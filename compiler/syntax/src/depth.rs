//! The depth limit on expressions and blocks, checked on the tokens before parsing.
//!
//! The grammar is recursive (brackets, signs, `^`), and so is every stage that walks an
//! expression after it (lowering, units, evaluation, the IDE). A linear scan of the tokens
//! bounds the depth of every expression the parser will see by [`MAX_EXPR_DEPTH`]: an
//! expression that may be deeper is reported (E0004) and its tokens, with the field or
//! `gravity` that holds it, are removed before the parser runs, so that no stage recurses
//! past the limit. Braces nested deeper than [`MAX_EXPR_DEPTH`] (the recovery of the parser
//! skips `{ ... }` groups recursively) are reported and removed the same way.

use chumsky::span::SimpleSpan;

use crate::Diagnostic;
use crate::lexer::Token;

/// The deepest expression a file may hold, counted on its tokens: every operator and sign
/// (`+ - * · / ^`) and every bracket (`(`, `[`, a call) is one level, and a bracket's level
/// starts from the depth where it opens. A flat sum of k terms counts k - 1 levels. This
/// bounds the depth of the syntax tree, so every later stage is safe below it (see
/// `docs/language.md`, "Limits"). Also the deepest nesting of braces.
pub const MAX_EXPR_DEPTH: usize = 256;

type Tokens<'src> = Vec<(Token<'src>, SimpleSpan)>;

/// Returns the tokens with every expression deeper than [`MAX_EXPR_DEPTH`] (and the field or
/// statement head that holds it) removed, reporting each one (E0004).
pub fn limit_depth<'src>(tokens: Tokens<'src>, diagnostics: &mut Vec<Diagnostic>) -> Tokens<'src> {
    let tokens = limit_braces(tokens, diagnostics);
    let mut kept: Tokens<'src> = Vec::with_capacity(tokens.len());
    let mut scan = Scan::default();
    let mut i = 0;
    while i < tokens.len() {
        let (token, span) = tokens[i];
        if scan.starts_expression(&token) {
            // `name =`, `param name =`, `gravity`: what to remove with a deep expression.
            let head = match token {
                Token::Eq if kept.len() >= 2 && !matches!(kept[kept.len() - 2].0, Token::Param) => kept.len() - 1,
                _ => kept.len(),
            };
            kept.push((token, span));
            i += 1;
            let start = i;
            scan.reset();
            while i < tokens.len() && !ends_expression(&tokens, i, scan.open.is_empty()) {
                if scan.step(&tokens[i].0) > MAX_EXPR_DEPTH {
                    let crossing = tokens[i].1;
                    let mut end = i;
                    while end < tokens.len() && !ends_expression(&tokens, end, scan.open.is_empty()) {
                        scan.step(&tokens[end].0);
                        end += 1;
                    }
                    diagnostics.push(too_deep(tokens[start].1.start..tokens[end - 1].1.end, crossing.into_range()));
                    kept.truncate(head);
                    // the `,` after a removed field goes with it
                    i = if matches!(tokens.get(end), Some((Token::Comma, _))) { end + 1 } else { end };
                    break;
                }
                kept.push(tokens[i]);
                i += 1;
            }
        } else {
            kept.push((token, span));
            i += 1;
        }
    }
    kept
}

fn too_deep(span: std::ops::Range<usize>, crossing: std::ops::Range<usize>) -> Diagnostic {
    Diagnostic::error("E0004", span, format!("expression nested deeper than {MAX_EXPR_DEPTH} levels"))
        .with_label(crossing, format!("level {} here (each bracket, sign and operator is a level)", MAX_EXPR_DEPTH + 1))
        .with_hint("split it into named parameters (`param a = ...`) and use their names")
}

/// Removes the braces nested deeper than [`MAX_EXPR_DEPTH`] and what they hold.
fn limit_braces<'src>(tokens: Tokens<'src>, diagnostics: &mut Vec<Diagnostic>) -> Tokens<'src> {
    let mut depth = 0usize;
    let mut dropping: Option<(usize, SimpleSpan)> = None;
    let mut kept = Vec::with_capacity(tokens.len());
    for (token, span) in tokens {
        match token {
            Token::LBrace => depth += 1,
            Token::RBrace => depth = depth.saturating_sub(1),
            _ => {}
        }
        match dropping {
            None if depth > MAX_EXPR_DEPTH => dropping = Some((depth, span)),
            Some((level, first)) if depth < level => {
                diagnostics.push(brace_too_deep(first.start..span.end));
                dropping = None;
            }
            Some(_) => {}
            None => kept.push((token, span)),
        }
    }
    if let Some((_, first)) = dropping {
        diagnostics.push(brace_too_deep(first.start..kept.last().map_or(first.end, |(_, s): &(_, SimpleSpan)| s.end)));
    }
    kept
}

fn brace_too_deep(span: std::ops::Range<usize>) -> Diagnostic {
    let crossing = span.start..span.start + 1;
    Diagnostic::error("E0004", span, format!("braces nested deeper than {MAX_EXPR_DEPTH} levels"))
        .with_label(crossing, format!("level {} here", MAX_EXPR_DEPTH + 1))
        .with_hint("a robot nests blocks at most three deep (`robot { loop { cut { } } }`); close the blocks")
}

/// Where an expression ends: at a statement keyword, a brace, a `;`, the next `name =`, or a
/// `,` outside its brackets.
fn ends_expression(tokens: &Tokens<'_>, i: usize, outside_brackets: bool) -> bool {
    match tokens[i].0 {
        Token::LBrace | Token::RBrace | Token::Semi | Token::Eq => true,
        Token::Comma => outside_brackets,
        Token::Ident(_) => matches!(tokens.get(i + 1), Some((Token::Eq, _))),
        ref t => is_keyword(t),
    }
}

fn is_keyword(token: &Token<'_>) -> bool {
    matches!(
        token,
        Token::Use
            | Token::Robot
            | Token::JointType
            | Token::Joint
            | Token::Frame
            | Token::Link
            | Token::Loop
            | Token::Cut
            | Token::Between
            | Token::And
            | Token::Closure
            | Token::On
            | Token::Param
            | Token::Gravity
            | Token::Base
            | Token::Wrench
            | Token::Revolute
            | Token::Prismatic
            | Token::Fixed
            | Token::Active
            | Token::Passive
            | Token::Elastic
            | Token::General
            | Token::Massless
            | Token::Mobile
    )
}

/// The running depth of one expression.
#[derive(Default)]
struct Scan {
    /// For each open bracket, the depth where it opened.
    open: Vec<usize>,
    /// The depth at the current token.
    depth: usize,
    /// The depth where the current bracket's content (or the expression) starts.
    base: usize,
}

impl Scan {
    fn starts_expression(&self, token: &Token<'_>) -> bool {
        matches!(token, Token::Eq | Token::Gravity)
    }

    fn reset(&mut self) {
        self.open.clear();
        self.depth = 0;
        self.base = 0;
    }

    /// Takes one token of the expression; returns the depth it reaches.
    fn step(&mut self, token: &Token<'_>) -> usize {
        match token {
            Token::LParen | Token::LBracket => {
                self.open.push(self.depth);
                self.depth += 1;
                self.base = self.depth;
            }
            Token::RParen | Token::RBracket => {
                if let Some(depth) = self.open.pop() {
                    self.depth = depth;
                    self.base = self.open.last().map_or(0, |d| d + 1);
                }
            }
            Token::Comma => self.depth = self.base,
            Token::Plus | Token::Minus | Token::Star | Token::MidDot | Token::Slash | Token::Caret => self.depth += 1,
            _ => {}
        }
        self.depth
    }
}

#[cfg(test)]
mod tests {
    use super::MAX_EXPR_DEPTH;
    use crate::ast::{Item, Stmt, Value};
    use crate::parse;

    fn codes(text: &str) -> Vec<&'static str> {
        parse(text).1.iter().map(|d| d.code).collect()
    }

    /// Each kind of level counts one: signs, operators, brackets, calls, vectors.
    #[test]
    fn every_kind_of_level_counts_one() {
        let shapes: [fn(usize) -> String; 6] = [
            |d| format!("param x = {}1", "-".repeat(d)),
            |d| format!("param x = {}", vec!["1"; d + 1].join(" / ")),
            |d| format!("param x = {}1{}", "(".repeat(d), ")".repeat(d)),
            |d| format!("param x = {}1{}", "f(".repeat(d), ")".repeat(d)),
            |d| format!("param x = 2^{}", vec!["1"; d].join("^")),
            |d| format!("gravity {}0{}", "[".repeat(d), "]".repeat(d)),
        ];
        for shape in shapes {
            let ok = format!("robot R {{ {} }}", shape(MAX_EXPR_DEPTH));
            assert_eq!(codes(&ok), Vec::<&str>::new(), "{ok}");
            let deep = format!("robot R {{ {} }}", shape(MAX_EXPR_DEPTH + 1));
            assert_eq!(codes(&deep), ["E0004"], "{deep}");
        }
    }

    /// A level is counted from where its bracket opens: elements of a vector or arguments do
    /// not add up, and each field starts again from zero.
    #[test]
    fn siblings_do_not_add_up() {
        let half = vec!["1"; MAX_EXPR_DEPTH / 2].join(" + ");
        let text = format!(
            "robot R {{ gravity [{half}, {half}, {half}] joint j1 revolute on base {{ d = {half}, r = {half} }} }}"
        );
        assert_eq!(codes(&text), Vec::<&str>::new());
    }

    /// What holds a deep expression goes with it: a field (and its comma), the value of a
    /// `param`, a `gravity`; the rest of the robot is read.
    #[test]
    fn the_holder_of_a_deep_expression_is_removed() {
        let deep = "-".repeat(MAX_EXPR_DEPTH + 1) + "1";
        let text = format!(
            "robot R {{ param p = {deep} gravity {deep} joint j1 revolute on base {{ d = {deep}, r = 1 m }} }}"
        );
        let (file, diagnostics) = parse(&text);
        assert_eq!(diagnostics.iter().map(|d| d.code).collect::<Vec<_>>(), ["E0004"; 3]);
        let Item::Robot(robot) = &file.items[0] else { panic!() };
        let [Stmt::Param(p), Stmt::Joint(j)] = robot.stmts.as_slice() else { panic!("{:?}", robot.stmts) };
        assert!(p.value.is_none());
        let fields = &j.block.as_ref().unwrap().fields;
        assert_eq!(fields.len(), 1);
        assert_eq!(fields[0].name.text, "r");
        assert!(matches!(fields[0].value, Value::Expr(_)));
    }

    /// Braces nested past the limit are removed with what they hold.
    #[test]
    fn deep_braces_are_removed() {
        let text = format!("{}{}\nrobot R {{ joint j1 revolute on base }}", "{".repeat(10_000), "}".repeat(10_000));
        let (file, diagnostics) = parse(&text);
        assert!(diagnostics.iter().any(|d| d.code == "E0004"));
        assert!(matches!(file.items.as_slice(), [Item::Robot(_)]));
    }
}
