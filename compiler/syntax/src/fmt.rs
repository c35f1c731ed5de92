//! The canonical formatter (`robotc fmt`).
//!
//! [`format`] prints the syntax tree in one canonical layout and puts every comment back.
//!
//! Layout:
//! - 4-space indentation; one blank line between items, except that consecutive `use`
//!   declarations may stay together; between `use`s and inside a robot, a joint type, a loop,
//!   a multi-line block or a multi-line vector, at most one blank line where the source had
//!   one or more (never right after `{` / `[` nor right before `}` / `]`);
//! - `use a::b::c;` with its `;`; statements, elements and `closure` without `;`;
//! - a block is written inline, `{ alpha = 90 deg, r = RL4 }`, when the whole line fits in
//!   [`MAX_WIDTH`] columns and no comment is inside it, otherwise one field per line without
//!   commas (a comma is kept only where the parser needs it: after a value that ends in a
//!   plain number when the next field's name is a unit, as in `a = 2,` then `m = 3`, which
//!   would otherwise read `a = 2 m`);
//! - a vector is written inline, `[0, 0, G3]`, when it fits and holds no comment, otherwise
//!   one element per line, each followed by `,` (a matrix: one row per line);
//! - expressions with one space around every binary operator except `^`, unary minus glued
//!   to its operand (`-pi / 2`), literals and parentheses exactly as written, units after one
//!   space in the parser's normal form (`kg*m^2`). A unary `+`, which the tree does not keep,
//!   is written back only where it changes the parse (`2 m * +s` is not `2 m*s`).
//!
//! Comments are never dropped and never reordered:
//! - a comment on a line of its own is written on a line of its own before the construct that
//!   follows it, at that construct's indentation (before a closing `}`, at the indentation of
//!   the block's contents);
//! - a comment after the last token of a line stays at the end of that line;
//! - a comment between the tokens of what is printed as one line (inside an expression, a
//!   statement's header, a `use`) is moved to a line of its own just before that line;
//! - a comment inside a block or a vector forces it into its multi-line form.

use crate::ast::*;
use crate::lexer::{Token, lex};
use crate::parser::UNIT_NAMES;
use crate::{LineIndex, Severity, Span, parse};

/// The width, in characters, that inline blocks and vectors must fit in.
pub const MAX_WIDTH: usize = 100;

const INDENT: &str = "    ";

/// Formats a file. Returns `None` when the text has syntax errors (broken code is never
/// reformatted).
pub fn format(text: &str) -> Option<String> {
    let (file, diagnostics) = parse(text);
    if diagnostics.iter().any(|d| d.severity == Severity::Error) {
        return None;
    }
    let tokens = lex(text);
    if tokens.iter().any(|(t, _)| matches!(t, Token::Error(_))) {
        return None;
    }
    let mut printer = Printer::new(text, &tokens);
    printer.file(&file);
    Some(printer.out)
}

/// A comment of the source, as it will be printed.
struct Comment {
    /// The text to print: a line comment without trailing white space, a block comment with
    /// `\n` line ends.
    text: String,
    start: usize,
    end: usize,
}

struct Printer<'a> {
    src: &'a str,
    lines: LineIndex,
    /// The non-comment tokens, in order.
    tokens: Vec<(Token<'a>, Span)>,
    /// Every comment, in order; those before `next` have been printed.
    comments: Vec<Comment>,
    next: usize,
    out: String,
    indent: usize,
    /// The source offset of the end of the last token or comment printed.
    last_end: usize,
    /// The next line is the first of a list (after `{`, `[` or at the top of the file): no
    /// blank line before it.
    list_start: bool,
    /// The next line starts a new item: a blank line before it.
    force_blank: bool,
    /// The current output line ends with a `//` comment: nothing more can go on it.
    line_comment_open: bool,
}

impl<'a> Printer<'a> {
    fn new(src: &'a str, all_tokens: &[(Token<'a>, Span)]) -> Self {
        let mut tokens = Vec::new();
        let mut comments = Vec::new();
        for (token, span) in all_tokens {
            match token {
                Token::Comment(text) | Token::DocComment(text) => {
                    let text =
                        if text.starts_with("/*") { text.replace("\r\n", "\n") } else { text.trim_end().to_string() };
                    comments.push(Comment { text, start: span.start, end: span.end });
                }
                _ => tokens.push((*token, span.clone())),
            }
        }
        Printer {
            src,
            lines: LineIndex::new(src),
            tokens,
            comments,
            next: 0,
            out: String::new(),
            indent: 0,
            last_end: 0,
            list_start: true,
            force_blank: false,
            line_comment_open: false,
        }
    }

    // ---------------------------------------------------------------- lines and comments

    fn line_of(&self, offset: usize) -> u32 {
        self.lines.line_col(offset).line
    }

    /// Whether a comment starts strictly between `start` and `end`.
    fn has_comment_in(&self, start: usize, end: usize) -> bool {
        let i = self.comments.partition_point(|c| c.start <= start);
        self.comments.get(i).is_some_and(|c| c.start < end)
    }

    /// Whether `text` fits on a line at the current indentation.
    fn fits(&self, text: &str) -> bool {
        self.indent * INDENT.len() + text.chars().count() <= MAX_WIDTH
    }

    /// The start of the first token `wanted` in `from..to`.
    fn find_token(&self, from: usize, to: usize, wanted: Token<'_>) -> Option<usize> {
        let i = self.tokens.partition_point(|(_, s)| s.start < from);
        self.tokens[i..].iter().take_while(|(_, s)| s.start < to).find(|(t, _)| *t == wanted).map(|(_, s)| s.start)
    }

    /// The start of the last token `wanted` in `from..to`.
    fn find_last_token(&self, from: usize, to: usize, wanted: Token<'_>) -> Option<usize> {
        let i = self.tokens.partition_point(|(_, s)| s.start < from);
        let j = self.tokens.partition_point(|(_, s)| s.start < to);
        self.tokens[i..j].iter().rev().find(|(t, _)| *t == wanted).map(|(_, s)| s.start)
    }

    /// Writes the blank line that goes before a line whose source starts at `start`, if any.
    fn blank_before(&mut self, start: usize) {
        let blank = self.force_blank
            || (!self.list_start && start > self.last_end && has_blank_line(&self.src[self.last_end..start]));
        if blank && !self.out.is_empty() {
            self.out.push('\n');
        }
        self.force_blank = false;
        self.list_start = false;
    }

    fn push_indent(&mut self) {
        for _ in 0..self.indent {
            self.out.push_str(INDENT);
        }
    }

    /// Writes every pending comment that starts before `pos`, on lines of their own (comments
    /// that follow one another on one source line share an output line).
    fn flush_before(&mut self, pos: usize) {
        while let Some(c) = self.comments.get(self.next)
            && c.start < pos
        {
            let (start, end) = (c.start, c.end);
            self.blank_before(start);
            self.push_indent();
            self.push_comment();
            self.end_line(end, pos);
        }
    }

    /// Prints the next comment and moves past it.
    fn push_comment(&mut self) {
        let c = &self.comments[self.next];
        self.out.push_str(&c.text);
        self.last_end = self.last_end.max(c.end);
        self.line_comment_open = c.text.starts_with("//");
        self.next += 1;
    }

    /// Starts a line whose content runs from `start` to `end` in the source: writes the
    /// pending comments before `end` (those inside the content go before it), the blank line
    /// if any, and the indentation.
    fn begin_line(&mut self, start: usize, end: usize) {
        self.flush_before(end);
        self.blank_before(start);
        self.push_indent();
    }

    /// Ends a line whose content ended at `content_end` in the source: appends the comments
    /// that start on the same source line (and before `limit`, where the next construct
    /// starts), then the newline.
    fn end_line(&mut self, content_end: usize, limit: usize) {
        self.last_end = self.last_end.max(content_end);
        let mut line = self.line_of(content_end);
        while !self.line_comment_open
            && let Some(c) = self.comments.get(self.next)
            && c.start < limit
            && self.line_of(c.start) == line
        {
            line = self.line_of(c.end);
            self.out.push(' ');
            self.push_comment();
        }
        self.out.push('\n');
        self.line_comment_open = false;
    }

    /// A construct printed on one line.
    fn line(&mut self, start: usize, end: usize, limit: usize, text: &str) {
        self.begin_line(start, end);
        self.out.push_str(text);
        self.end_line(end, limit);
    }

    /// `header { children }`, the children on lines of their own. `open` and `close` are the
    /// offsets of the braces, `end` the end of the construct, `first` the start of the first
    /// child (or `close`), `limit` the start of what follows.
    #[allow(clippy::too_many_arguments)]
    fn braced(
        &mut self,
        start: usize,
        header: &str,
        (open, close, end): (usize, usize, usize),
        first: usize,
        limit: usize,
        empty: bool,
        children: impl FnOnce(&mut Self),
    ) {
        if empty && !self.has_comment_in(open, close) {
            self.line(start, end, limit, &format!("{header} {{}}"));
            return;
        }
        self.begin_line(start, open + 1);
        self.out.push_str(header);
        self.out.push_str(" {");
        self.end_line(open + 1, first);
        self.list_start = true;
        self.indent += 1;
        children(self);
        self.flush_before(close);
        self.indent -= 1;
        self.list_start = false;
        self.push_indent();
        self.out.push('}');
        // Comments after the `}` on its line stay there, even before a `;` on a later line.
        self.last_end = self.last_end.max(end);
        self.end_line(close + 1, limit);
    }

    // ---------------------------------------------------------------- items

    fn file(&mut self, file: &File) {
        for (i, item) in file.items.iter().enumerate() {
            let limit = file.items.get(i + 1).map_or(self.src.len(), |next| next.span().start);
            // Consecutive `use` declarations may stay together.
            let after_use = i > 0 && matches!((&file.items[i - 1], item), (Item::Use(_), Item::Use(_)));
            self.force_blank = i > 0 && !after_use;
            match item {
                Item::Use(u) => self.use_decl(u, limit),
                Item::JointType(t) => self.joint_type(t, limit),
                Item::Robot(r) => self.robot(r, limit),
            }
        }
        self.flush_before(usize::MAX);
    }

    fn use_decl(&mut self, u: &UseDecl, limit: usize) {
        let mut text = String::from("use ");
        for segment in &u.path {
            text.push_str(&segment.text);
            text.push_str("::");
        }
        match &u.imports {
            UseImports::Names(names) if names.len() == 1 => text.push_str(&names[0].text),
            UseImports::Names(names) => {
                text.push('{');
                text.push_str(&join(names.iter().map(|n| n.text.clone())));
                text.push('}');
            }
            UseImports::Glob(_) => text.push('*'),
        }
        text.push(';');
        self.line(u.span.start, u.span.end, limit, &text);
    }

    fn joint_type(&mut self, t: &JointTypeDecl, limit: usize) {
        let close = t.span.end - 1;
        let open = self.find_token(t.name.span.end, close, Token::LBrace).unwrap_or(close);
        let first = t.elements.first().map_or(close, |e| e.span.start);
        let header = format!("joint_type {}", t.name.text);
        self.braced(t.span.start, &header, (open, close, t.span.end), first, limit, t.elements.is_empty(), |p| {
            for (i, e) in t.elements.iter().enumerate() {
                let next = t.elements.get(i + 1).map_or(close, |n| n.span.start);
                let mut header = e.kind.value.keyword().to_string();
                if let Some(name) = &e.name {
                    header.push(' ');
                    header.push_str(&name.text);
                }
                p.with_block(&e.span, &header, e.block.as_ref(), next);
            }
        });
    }

    fn robot(&mut self, r: &Robot, limit: usize) {
        let close = r.span.end - 1;
        let open = self.find_token(r.name.span.end, close, Token::LBrace).unwrap_or(close);
        let first = r.stmts.first().map_or(close, |s| s.span().start);
        let header = format!("robot {}", r.name.text);
        self.braced(r.span.start, &header, (open, close, r.span.end), first, limit, r.stmts.is_empty(), |p| {
            for (i, s) in r.stmts.iter().enumerate() {
                let next = r.stmts.get(i + 1).map_or(close, |n| n.span().start);
                p.stmt(s, next);
            }
        });
    }

    // ---------------------------------------------------------------- statements

    fn stmt(&mut self, stmt: &Stmt, limit: usize) {
        match stmt {
            Stmt::Param(d) => {
                let mut text = format!("param {}", d.name.text);
                if let Some(value) = &d.value {
                    text.push_str(" = ");
                    text.push_str(&expr(value));
                }
                self.line(d.span.start, d.span.end, limit, &text);
            }
            Stmt::Joint(j) => {
                let header = if j.is_frame {
                    format!("frame {} on {}", j.name.text, name_ref(&j.antecedent))
                } else {
                    let mut h = format!("joint {}", j.name.text);
                    if let Some(kind) = &j.kind {
                        h.push(' ');
                        h.push_str(joint_kind(&kind.value));
                    }
                    push_modifiers(&mut h, &j.modifiers);
                    h.push_str(" on ");
                    h.push_str(&name_ref(&j.antecedent));
                    h
                };
                self.with_block(&j.span, &header, j.block.as_ref(), limit);
            }
            Stmt::Link(l) => {
                let base = if l.base.is_some() { " base" } else { "" };
                let header = format!("link {}{base}", name_ref(&l.target));
                match &l.body {
                    LinkBody::General(_) => self.line(l.span.start, l.span.end, limit, &format!("{header} general")),
                    LinkBody::Massless(_) => self.line(l.span.start, l.span.end, limit, &format!("{header} massless")),
                    LinkBody::Block(b) => self.with_block(&l.span, &header, Some(b), limit),
                }
            }
            Stmt::Wrench(w) => {
                let header = format!("wrench {}", name_ref(&w.target));
                self.with_block(&w.span, &header, w.block.as_ref(), limit);
            }
            Stmt::Loop(l) => self.loop_decl(l, limit),
            Stmt::Gravity(g) => self.value_line(g.span.start, "gravity ", &g.value, "", g.span.end, limit),
            Stmt::Base(b) => match (&b.mobile, &b.block) {
                (Some(_), _) | (None, None) => self.line(b.span.start, b.span.end, limit, "base mobile"),
                (None, Some(block)) => self.with_block(&b.span, "base", Some(block), limit),
            },
        }
    }

    fn loop_decl(&mut self, l: &LoopDecl, limit: usize) {
        let close = self.find_last_token(l.name.span.end, l.span.end, Token::RBrace).unwrap_or(l.span.end - 1);
        let open = self.find_token(l.name.span.end, close, Token::LBrace).unwrap_or(close);
        let closure_start = l.closure.as_ref().map(|b| {
            let after_cut = l.cut.as_ref().map_or(open, |c| c.span.end);
            self.find_last_token(after_cut, b.span.start, Token::Closure).unwrap_or(b.span.start)
        });
        let first = l.cut.as_ref().map(|c| c.span.start).or(closure_start).unwrap_or(close);
        let header = format!("loop {}", l.name.text);
        let empty = l.cut.is_none() && l.closure.is_none();
        self.braced(l.span.start, &header, (open, close, l.span.end), first, limit, empty, |p| {
            if let Some(cut) = &l.cut {
                let mut header = format!("cut {} {}", cut.name.text, joint_kind(&cut.kind.value));
                push_modifiers(&mut header, &cut.modifiers);
                header.push_str(&format!(" between {} and {}", name_ref(&cut.from), name_ref(&cut.to)));
                p.with_block(&cut.span, &header, cut.block.as_ref(), closure_start.unwrap_or(close));
            }
            if let (Some(block), Some(start)) = (&l.closure, closure_start) {
                p.with_block(&(start..block.span.end), "closure", Some(block), close);
            }
        });
    }

    /// `header` or `header { fields }`: inline when it fits and no comment is inside the block.
    fn with_block(&mut self, span: &Span, header: &str, block: Option<&Block>, limit: usize) {
        let Some(block) = block else {
            self.line(span.start, span.end, limit, header);
            return;
        };
        if !self.has_comment_in(block.span.start, block.span.end) {
            let text = format!("{header} {}", block_inline(block));
            if self.fits(&text) {
                self.line(span.start, span.end, limit, &text);
                return;
            }
        }
        let open = block.span.start;
        let close = block.span.end - 1;
        let first = block.fields.first().map_or(close, |f| f.span.start);
        self.braced(span.start, header, (open, close, span.end), first, limit, block.fields.is_empty(), |p| {
            for (i, field) in block.fields.iter().enumerate() {
                let next = block.fields.get(i + 1);
                let comma = next.is_some_and(|n| UNIT_NAMES.contains(&n.name.text.as_str()))
                    && value_ends_with_plain_number(&field.value);
                let prefix = format!("{} = ", field.name.text);
                let next = next.map_or(close, |n| n.span.start);
                p.value_line(
                    field.span.start,
                    &prefix,
                    &field.value,
                    if comma { "," } else { "" },
                    field.span.end,
                    next,
                );
            }
        });
    }

    /// `prefix value suffix`, the value a vector broken over several lines when it does not fit
    /// or holds a comment.
    fn value_line(&mut self, start: usize, prefix: &str, value: &Value, suffix: &str, end: usize, limit: usize) {
        if let Value::Vector(elements, span) = value
            && (self.has_comment_in(span.start, span.end)
                || !self.fits(&format!("{prefix}{}{suffix}", value_inline(value))))
        {
            let open = span.start;
            let close = span.end - 1;
            self.begin_line(start, open + 1);
            self.out.push_str(prefix);
            self.out.push('[');
            self.end_line(open + 1, elements.first().map_or(close, |e| e.span().start));
            self.list_start = true;
            self.indent += 1;
            for (i, element) in elements.iter().enumerate() {
                let next = elements.get(i + 1).map_or(close, |n| n.span().start);
                let span = element.span();
                self.value_line(span.start, "", element, ",", span.end, next);
            }
            self.flush_before(close);
            self.indent -= 1;
            self.list_start = false;
            self.push_indent();
            self.out.push(']');
            self.out.push_str(suffix);
            self.last_end = self.last_end.max(end);
            self.end_line(close + 1, limit);
            return;
        }
        let text = format!("{prefix}{}{suffix}", value_inline(value));
        self.line(start, end, limit, &text);
    }
}

/// Whether a line of `text` (not its first nor its last) holds nothing but white space.
fn has_blank_line(text: &str) -> bool {
    let mut parts = text.split('\n');
    parts.next();
    let mut parts = parts.peekable();
    while let Some(part) = parts.next() {
        if parts.peek().is_some() && part.trim().is_empty() {
            return true;
        }
    }
    false
}

fn join(parts: impl Iterator<Item = String>) -> String {
    parts.collect::<Vec<_>>().join(", ")
}

fn joint_kind(kind: &JointKind) -> &str {
    match kind {
        JointKind::Elementary(k) => k.keyword(),
        JointKind::Named(name) => name,
    }
}

fn push_modifiers(text: &mut String, modifiers: &[Spanned<Modifier>]) {
    for m in modifiers {
        text.push(' ');
        text.push_str(m.value.keyword());
    }
}

/// `j3`, `wrist.1`, `wrist.pitch`. An element written as a number that is not all digits
/// (`wrist . 1e5`) keeps a space after the dot: `wrist.1e5` would lex as `wrist` `.1e5`.
fn name_ref(r: &NameRef) -> String {
    match r.text.split_once('.') {
        Some((head, element))
            if !element.is_empty()
                && !element.bytes().all(|b| b.is_ascii_digit())
                && !element.starts_with(|c: char| c == '_' || c.is_alphabetic()) =>
        {
            format!("{head}. {element}")
        }
        _ => r.text.clone(),
    }
}

fn block_inline(block: &Block) -> String {
    if block.fields.is_empty() {
        return "{}".to_string();
    }
    let fields = join(block.fields.iter().map(|f| format!("{} = {}", f.name.text, value_inline(&f.value))));
    format!("{{ {fields} }}")
}

fn value_inline(value: &Value) -> String {
    match value {
        Value::Expr(e) => expr(e),
        Value::Vector(elements, _) => format!("[{}]", join(elements.iter().map(value_inline))),
    }
}

fn expr(e: &Expr) -> String {
    let mut out = String::new();
    write_expr(&mut out, e);
    out
}

fn write_expr(out: &mut String, e: &Expr) {
    match &e.kind {
        ExprKind::Number { text, unit } => {
            out.push_str(text);
            if let Some(unit) = unit {
                out.push(' ');
                out.push_str(&unit.text);
            }
        }
        ExprKind::Ident(name) => out.push_str(name),
        ExprKind::Neg(x) => {
            out.push('-');
            write_expr(out, x);
        }
        ExprKind::Binary(op, l, r) => {
            write_expr(out, l);
            if *op == BinOp::Pow {
                out.push('^');
            } else {
                out.push(' ');
                out.push_str(op.symbol());
                out.push(' ');
            }
            if needs_unary_plus(*op, l, r) {
                out.push('+');
            }
            write_expr(out, r);
        }
        ExprKind::Call(f, args) => {
            out.push_str(&f.text);
            out.push('(');
            out.push_str(&join(args.iter().map(expr)));
            out.push(')');
        }
        ExprKind::Paren(x) => {
            out.push('(');
            write_expr(out, x);
            out.push(')');
        }
    }
}

/// Whether `l op r` must be written `l op +r` so that the unit at the end of `l` does not
/// swallow the start of `r`: `2 m * +s` (else the unit `m*s`), `2 m^+3` (else the unit `m^3`).
fn needs_unary_plus(op: BinOp, l: &Expr, r: &Expr) -> bool {
    match op {
        BinOp::Mul | BinOp::Div => last_unit(l).is_some() && starts_with_unit_name(r),
        BinOp::Pow => {
            last_unit(l).is_some_and(|u| !u.rsplit(['*', '/']).next().unwrap_or(u).contains('^'))
                && starts_with_digits(r)
        }
        BinOp::Add | BinOp::Sub => false,
    }
}

/// The unit of the literal printed last in `e`, if `e` ends with one.
fn last_unit(e: &Expr) -> Option<&str> {
    match &e.kind {
        ExprKind::Number { unit, .. } => unit.as_ref().map(|u| u.text.as_str()),
        ExprKind::Neg(x) | ExprKind::Binary(_, _, x) => last_unit(x),
        _ => None,
    }
}

/// Whether `e` is printed starting with a unit's name (`s`, `m(x)`).
fn starts_with_unit_name(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Ident(name) => UNIT_NAMES.contains(&name.as_str()),
        ExprKind::Call(f, _) => UNIT_NAMES.contains(&f.text.as_str()),
        ExprKind::Binary(_, l, _) => starts_with_unit_name(l),
        _ => false,
    }
}

/// Whether `e` is printed starting with an integer literal (which could be read as a unit's
/// exponent).
fn starts_with_digits(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Number { text, .. } => text.bytes().all(|b| b.is_ascii_digit()),
        ExprKind::Binary(_, l, _) => starts_with_digits(l),
        _ => false,
    }
}

/// Whether a value is printed ending with a number without a unit (which a following unit
/// name would extend).
fn value_ends_with_plain_number(value: &Value) -> bool {
    fn ends(e: &Expr) -> bool {
        match &e.kind {
            ExprKind::Number { unit, .. } => unit.is_none(),
            ExprKind::Neg(x) | ExprKind::Binary(_, _, x) => ends(x),
            _ => false,
        }
    }
    matches!(value, Value::Expr(e) if ends(e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blank_lines() {
        assert!(!has_blank_line(" "));
        assert!(!has_blank_line("\n"));
        assert!(!has_blank_line("  \n  "));
        assert!(has_blank_line("\n\n"));
        assert!(has_blank_line("x\n \t\r\ny"));
        assert!(!has_blank_line("x\n;\ny"));
    }

    #[test]
    fn formats_the_reference_example() {
        let text = "robot RX90 { gravity [0,0,G3]  param D3 = 0.45 m; joint j4 revolute on j3 {alpha=-90 deg r=RL4} }";
        assert_eq!(
            format(text).unwrap(),
            "robot RX90 {\n    gravity [0, 0, G3]\n    param D3 = 0.45 m\n    joint j4 revolute on j3 { alpha = -90 deg, r = RL4 }\n}\n"
        );
    }

    #[test]
    fn refuses_broken_code() {
        assert_eq!(format("robot A { joint j1 revolute base }"), None);
        assert_eq!(format("robot A { } @"), None);
    }

    #[test]
    fn unary_plus_is_kept_where_it_matters() {
        assert_eq!(
            format("robot A { param x = 2 m * +s  param y = 2 m^+3  param z = 2 m * +x }").unwrap(),
            "robot A {\n    param x = 2 m * +s\n    param y = 2 m^+3\n    param z = 2 m * x\n}\n"
        );
    }
}
