//! The statements of a [`Plan`] in the languages with braces and semicolons (C, Rust): what
//! they write alike (assignments, `if … { } else { }`, `continue;`), each language giving its
//! own spelling of the rest through [`Braces`].

use super::plan::{Cond, Lit, Plan, Stmt};
use crate::expr::Printer;

/// What C and Rust spell differently.
pub(super) trait Braces {
    /// The expression printer.
    fn printer(&self) -> &Printer<'_>;
    /// A comment line's text (without the indentation).
    fn comment(&self, text: &str) -> String;
    /// A literal.
    fn literal(&self, l: Lit) -> &'static str;
    /// A condition, as the `if` reads it (C adds the parentheses).
    fn condition(&self, c: &Cond) -> String;
    /// The head of `for var in 0..count`, up to and without the `{`.
    fn for_head(&self, var: &str, count: &str) -> String;
    /// The real roots into `roots`, their count into `count` (lines at `ind`).
    fn real_roots(&self, ind: &str, coefficients: &[String], roots: &str, count: &str, infinity: &str) -> String;
    /// `failed |= bit`.
    fn fail(&self, bit: u64) -> String;
    /// The solution stored unless not finite or seen (lines at `ind`).
    fn leaf(&self, ind: &str, masks: &[String], plan: &Plan) -> String;
}

/// `stmts` at `depth` (four spaces a level).
pub(super) fn block(s: &mut String, stmts: &[Stmt], depth: usize, lang: &dyn Braces, plan: &Plan) {
    let ind = "    ".repeat(depth);
    for st in stmts {
        let line = match st {
            Stmt::Comment(t) => lang.comment(t),
            Stmt::Let(x, e) => format!("{x} = {};", lang.printer().print(*e)),
            Stmt::Real(x, l) => format!("{x} = {};", lang.literal(*l)),
            Stmt::Int(x, k) => format!("{x} = {k};"),
            Stmt::IntCopy(x, y) | Stmt::Copy(x, y) => format!("{x} = {y};"),
            Stmt::IntInc(x) => format!("{x} += 1;"),
            Stmt::Wrap(x, y) => format!("{x} = robotc_wrap({y});"),
            Stmt::RootAt(x, arr, v) => format!("{x} = {arr}[{v}];"),
            Stmt::Continue => "continue;".to_string(),
            Stmt::Fail(bit) => lang.fail(*bit),
            Stmt::RealRoots { coefficients, roots, count, infinity } => {
                s.push_str(&lang.real_roots(&ind, coefficients, roots, count, infinity));
                continue;
            }
            Stmt::Leaf(masks) => {
                s.push_str(&lang.leaf(&ind, masks, plan));
                continue;
            }
            Stmt::If(c, a, b) => {
                s.push_str(&format!("{ind}if {} {{\n", lang.condition(c)));
                block(s, a, depth + 1, lang, plan);
                if !b.is_empty() {
                    s.push_str(&format!("{ind}}} else {{\n"));
                    block(s, b, depth + 1, lang, plan);
                }
                s.push_str(&format!("{ind}}}\n"));
                continue;
            }
            Stmt::For(v, n, body) => {
                s.push_str(&format!("{ind}{} {{\n", lang.for_head(v, n)));
                block(s, body, depth + 1, lang, plan);
                s.push_str(&format!("{ind}}}\n"));
                continue;
            }
        };
        s.push_str(&format!("{ind}{line}\n"));
    }
}
