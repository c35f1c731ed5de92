//! Code actions: quick fixes for the diagnostics under the cursor, and the conversion of an
//! angle literal between degrees and radians.
//!
//! Quick fixes: E0401 (make the cut joint passive), E0101 (declare the unknown symbol as a
//! parameter; the "did you mean" name of the hint), W0304 (the unit of an angle that looks
//! like degrees or radians), E0301 (move the antecedent before the joint), W0302 (remove the
//! unused parameter).

use std::ops::Range;
use std::path::{Path, PathBuf};

use robotc_db::queries;
use robotc_syntax::ast::{self, BinOp, ExprKind, Item, LinkBody, Modifier, Stmt, Value};
use robotc_syntax::{Token, lex};

use crate::{Analysis, Cancellable, DiagnosticItem, SourceChange, TextEdit};

/// What a code action is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ActionKind {
    QuickFix,
    Refactor,
}

/// A code action: a titled edit, with the code of the diagnostic it fixes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodeAction {
    pub title: String,
    pub kind: ActionKind,
    pub diagnostic_code: Option<&'static str>,
    pub edit: SourceChange,
    pub is_preferred: bool,
}

impl Analysis {
    /// The code actions for `range` of the file.
    pub fn code_actions(&self, path: &Path, range: Range<usize>) -> Cancellable<Vec<CodeAction>> {
        let Some(file) = self.file(path) else { return Ok(Vec::new()) };
        let diagnostics = self.diagnostics(path)?;
        let file_path = self.path(file);
        self.with_db(move |db| {
            let text = file.text(db).as_str();
            let tree = &queries::parse_file(db, file).file;
            let b = Builder { text, tree, path: file_path };
            let mut out = Vec::new();
            for d in &diagnostics {
                if d.range.start <= range.end && range.start <= d.range.end {
                    b.quick_fixes(d, &mut out);
                }
            }
            b.angle_refactor(range.start, &mut out);
            out
        })
    }
}

struct Builder<'a> {
    text: &'a str,
    tree: &'a ast::File,
    path: PathBuf,
}

/// The text between the first pair of backticks of `s`.
fn quoted(s: &str) -> Option<&str> {
    let start = s.find('`')? + 1;
    let len = s[start..].find('`')?;
    Some(&s[start..start + len])
}

impl Builder<'_> {
    fn action(&self, title: String, kind: ActionKind, code: Option<&'static str>, edits: Vec<TextEdit>) -> CodeAction {
        let mut edit = SourceChange::default();
        for e in edits {
            edit.insert(self.path.clone(), e);
        }
        CodeAction { title, kind, diagnostic_code: code, edit, is_preferred: false }
    }

    fn fix(&self, title: String, d: &DiagnosticItem, edits: Vec<TextEdit>, preferred: bool) -> CodeAction {
        CodeAction { is_preferred: preferred, ..self.action(title, ActionKind::QuickFix, Some(d.code), edits) }
    }

    fn robots(&self) -> impl Iterator<Item = &ast::Robot> {
        self.tree.items.iter().filter_map(|i| match i {
            Item::Robot(r) => Some(r),
            _ => None,
        })
    }

    fn robot_at(&self, offset: usize) -> Option<&ast::Robot> {
        self.robots().find(|r| r.span.start <= offset && offset < r.span.end)
    }

    fn line_start(&self, offset: usize) -> usize {
        self.text[..offset].rfind('\n').map_or(0, |i| i + 1)
    }

    /// The end of the line of `offset`, after its newline.
    fn next_line_start(&self, offset: usize) -> usize {
        self.text[offset..].find('\n').map_or(self.text.len(), |i| offset + i + 1)
    }

    /// The range of a statement with its whole line(s) when nothing else is on them (comments
    /// after it included), else the statement alone.
    fn statement_lines(&self, span: &Range<usize>) -> Range<usize> {
        let start = self.line_start(span.start);
        let end = self.next_line_start(span.end);
        let before = &self.text[start..span.start];
        let after = self.text[span.end..end].trim();
        if before.trim().is_empty() && (after.is_empty() || after.starts_with("//")) {
            start..end
        } else {
            span.clone()
        }
    }

    fn quick_fixes(&self, d: &DiagnosticItem, out: &mut Vec<CodeAction>) {
        // a "did you mean" hint names the replacement
        if let Some(hint) = &d.hint
            && hint.starts_with("did you mean")
            && let Some(name) = quoted(hint)
            && d.code == "E0101"
        {
            out.push(self.fix(
                format!("replace by `{name}`"),
                d,
                vec![TextEdit { range: d.range.clone(), new_text: name.to_string() }],
                true,
            ));
        }
        match d.code {
            "E0401" => self.passive_cut(d, out),
            "E0101" => self.declare_param(d, out),
            "W0304" => self.angle_unit(d, out),
            "E0301" => self.move_antecedent(d, out),
            "W0302" => self.remove_param(d, out),
            _ => {}
        }
    }

    fn passive_cut(&self, d: &DiagnosticItem, out: &mut Vec<CodeAction>) {
        let cut = self
            .robots()
            .flat_map(|r| r.stmts.iter())
            .filter_map(|s| match s {
                Stmt::Loop(l) => l.cut.as_ref(),
                _ => None,
            })
            .find(|c| c.span.start <= d.range.start && d.range.end <= c.span.end);
        let Some(cut) = cut else { return };
        let has_passive = cut.modifiers.iter().any(|m| m.value == Modifier::Passive);
        let mut edits = Vec::new();
        let actives: Vec<&ast::Spanned<Modifier>> =
            cut.modifiers.iter().filter(|m| m.value == Modifier::Active).collect();
        for (k, m) in actives.iter().enumerate() {
            if k == 0 && !has_passive {
                edits.push(TextEdit { range: m.span.clone(), new_text: "passive".into() });
            } else {
                // remove the keyword and the blank after it
                let end = m.span.end + self.text[m.span.end..].len()
                    - self.text[m.span.end..].trim_start_matches([' ', '\t']).len();
                edits.push(TextEdit { range: m.span.start..end, new_text: String::new() });
            }
        }
        if edits.is_empty() {
            // no `active` keyword: insert `passive` after the kind
            edits.push(TextEdit { range: cut.kind.span.end..cut.kind.span.end, new_text: " passive".into() });
        }
        out.push(self.fix(format!("make the cut joint `{}` passive", cut.name.text), d, edits, true));
    }

    fn declare_param(&self, d: &DiagnosticItem, out: &mut Vec<CodeAction>) {
        if !d.message.starts_with("unknown symbol") {
            return;
        }
        let Some(name) = quoted(&d.message) else { return };
        let Some(robot) = self.robot_at(d.range.start) else { return };
        let edit = match robot.stmts.first() {
            Some(first) => {
                let start = self.line_start(first.span().start);
                let indent = &self.text[start..first.span().start];
                if indent.trim().is_empty() {
                    TextEdit { range: start..start, new_text: format!("{indent}param {name}\n") }
                } else {
                    TextEdit { range: first.span().start..first.span().start, new_text: format!("param {name} ") }
                }
            }
            None => {
                let Some(brace) = self.text[robot.name.span.end..robot.span.end].find('{') else { return };
                let at = robot.name.span.end + brace + 1;
                TextEdit { range: at..at, new_text: format!("\n    param {name}\n") }
            }
        };
        out.push(self.fix(format!("declare the parameter `param {name}`"), d, vec![edit], false));
    }

    fn angle_unit(&self, d: &DiagnosticItem, out: &mut Vec<CodeAction>) {
        let Some(literal) = self.text.get(d.range.clone()) else { return };
        let Some((Token::Number(number), _)) = lex(literal).into_iter().next() else { return };
        if d.message.contains("looks like degrees") {
            out.push(self.fix(
                format!("write `{number} deg`"),
                d,
                vec![TextEdit { range: d.range.clone(), new_text: format!("{number} deg") }],
                true,
            ));
        } else if d.message.contains("in radians written in degrees") {
            out.push(self.fix(
                format!("write `{number} rad`"),
                d,
                vec![TextEdit { range: d.range.clone(), new_text: format!("{number} rad") }],
                true,
            ));
            if let Ok(v) = number.parse::<f64>() {
                let deg = format!("{:.0} deg", v.to_degrees());
                out.push(self.fix(
                    format!("write `{deg}`"),
                    d,
                    vec![TextEdit { range: d.range.clone(), new_text: deg }],
                    false,
                ));
            }
        }
    }

    fn move_antecedent(&self, d: &DiagnosticItem, out: &mut Vec<CodeAction>) {
        let Some(robot) = self.robot_at(d.range.start) else { return };
        let Some(user) = robot.stmts.iter().find(|s| matches!(s, Stmt::Joint(j) if j.antecedent.span == d.range))
        else {
            return;
        };
        let Stmt::Joint(joint) = user else { return };
        let head = joint.antecedent.text.split('.').next().unwrap_or_default();
        let Some(ant) = robot
            .stmts
            .iter()
            .find(|s| matches!(s, Stmt::Joint(j) if j.name.text == head) && s.span().start > user.span().start)
        else {
            return;
        };
        let from = self.statement_lines(&ant.span());
        let to = self.line_start(user.span().start);
        if from.start <= to || !self.text[to..user.span().start].trim().is_empty() {
            return;
        }
        let moved = &self.text[from.clone()];
        let moved = if moved.ends_with('\n') { moved.to_string() } else { format!("{moved}\n") };
        let edits =
            vec![TextEdit { range: to..to, new_text: moved }, TextEdit { range: from, new_text: String::new() }];
        out.push(self.fix(format!("move `{head}` before `{}`", joint.name.text), d, edits, true));
    }

    fn remove_param(&self, d: &DiagnosticItem, out: &mut Vec<CodeAction>) {
        let Some(robot) = self.robot_at(d.range.start) else { return };
        let Some(Stmt::Param(p)) = robot.stmts.iter().find(|s| matches!(s, Stmt::Param(p) if p.name.span == d.range))
        else {
            return;
        };
        let range = self.statement_lines(&p.span);
        out.push(self.fix(
            format!("remove the unused parameter `{}`", p.name.text),
            d,
            vec![TextEdit { range, new_text: String::new() }],
            true,
        ));
    }

    /// "convert to radians" / "convert to degrees" for the angle literal at `offset`.
    fn angle_refactor(&self, offset: usize, out: &mut Vec<CodeAction>) {
        let mut found: Option<Found<'_>> = None;
        for robot in self.robots() {
            for s in &robot.stmts {
                let mut blocks: Vec<&ast::Block> = Vec::new();
                match s {
                    Stmt::Joint(j) => blocks.extend(j.block.iter()),
                    Stmt::Loop(l) => {
                        blocks.extend(l.cut.iter().filter_map(|c| c.block.as_ref()));
                        blocks.extend(l.closure.iter());
                    }
                    Stmt::Param(p) => {
                        if let Some(e) = &p.value {
                            find_literal(e, offset, false, None, &mut found);
                        }
                    }
                    Stmt::Link(l) => {
                        if let LinkBody::Block(b) = &l.body {
                            blocks.push(b);
                        }
                    }
                    Stmt::Wrench(w) => blocks.extend(w.block.iter()),
                    Stmt::Gravity(_) | Stmt::Base(_) => {}
                }
                for b in blocks {
                    for f in &b.fields {
                        let angle = matches!(f.name.text.as_str(), "gamma" | "alpha" | "theta");
                        if let Value::Expr(e) = &f.value {
                            find_literal(e, offset, angle, None, &mut found);
                        }
                    }
                }
            }
        }
        for item in &self.tree.items {
            if let Item::JointType(t) = item {
                for b in t.elements.iter().filter_map(|e| e.block.as_ref()) {
                    for f in &b.fields {
                        let angle = matches!(f.name.text.as_str(), "gamma" | "alpha" | "theta");
                        if let Value::Expr(e) = &f.value {
                            find_literal(e, offset, angle, None, &mut found);
                        }
                    }
                }
            }
        }
        let Some(Found { expr, text, unit, paren }) = found else { return };
        let Ok(value) = text.parse::<f64>() else { return };
        if !value.is_finite() {
            return;
        }
        match unit {
            Some("deg") => {
                let new = radians_of_degrees(value);
                let new = if paren && new.contains('/') { format!("({new})") } else { new };
                out.push(self.action(
                    "convert to radians".into(),
                    ActionKind::Refactor,
                    None,
                    vec![TextEdit { range: expr.span.clone(), new_text: new }],
                ));
            }
            Some("rad") | None => {
                let deg = value.to_degrees();
                let new = if (deg - deg.round()).abs() < 1e-9 * deg.abs().max(1.0) {
                    format!("{} deg", deg.round() as i64)
                } else {
                    format!("{} deg", significant(deg, 10))
                };
                out.push(self.action(
                    "convert to degrees".into(),
                    ActionKind::Refactor,
                    None,
                    vec![TextEdit { range: expr.span.clone(), new_text: new }],
                ));
            }
            _ => {}
        }
    }
}

struct Found<'a> {
    expr: &'a ast::Expr,
    text: &'a str,
    unit: Option<&'a str>,
    /// The literal is the right operand of `/` or an operand of `^`: a fraction needs
    /// parentheses.
    paren: bool,
}

/// The angle literal containing `offset`: one with `deg` or `rad`, or a bare number in an
/// angle field.
fn find_literal<'a>(
    e: &'a ast::Expr,
    offset: usize,
    angle_field: bool,
    parent: Option<(BinOp, bool)>,
    found: &mut Option<Found<'a>>,
) {
    if !(e.span.start <= offset && offset <= e.span.end) {
        return;
    }
    match &e.kind {
        ExprKind::Number { text, unit } => {
            let unit = unit.as_ref().map(|u| u.text.as_str());
            if matches!(unit, Some("deg" | "rad")) || (unit.is_none() && angle_field) {
                let paren = matches!(parent, Some((BinOp::Div, true)) | Some((BinOp::Pow, _)) | Some((BinOp::Mul, _)));
                *found = Some(Found { expr: e, text, unit, paren });
            }
        }
        ExprKind::Ident(_) => {}
        ExprKind::Neg(x) => find_literal(x, offset, angle_field, None, found),
        ExprKind::Paren(x) => find_literal(x, offset, angle_field, None, found),
        ExprKind::Binary(op, a, b) => {
            find_literal(a, offset, angle_field, Some((*op, false)), found);
            find_literal(b, offset, angle_field, Some((*op, true)), found);
        }
        ExprKind::Call(_, args) => args.iter().for_each(|a| find_literal(a, offset, false, None, found)),
    }
}

/// `90` degrees as radians: a fraction of `pi` for a multiple of 15°, else a decimal `rad`.
fn radians_of_degrees(deg: f64) -> String {
    let fifteen = deg / 15.0;
    if fifteen.fract() == 0.0 && fifteen.abs() < 1e12 {
        // deg/180 = k/12, reduced
        let k = fifteen as i64;
        if k == 0 {
            return "0".into();
        }
        let g = gcd(k.unsigned_abs(), 12) as i64;
        let (num, den) = (k / g, 12 / g);
        let sign = if num < 0 { "-" } else { "" };
        let n = num.abs();
        let head = if n == 1 { "pi".to_string() } else { format!("{n}*pi") };
        return if den == 1 { format!("{sign}{head}") } else { format!("{sign}{head}/{den}") };
    }
    format!("{} rad", significant(deg.to_radians(), 10))
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// `x` with `digits` significant digits, without trailing zeros.
pub(crate) fn significant(x: f64, digits: i32) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs().log10().floor() as i32;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}
