//! Semantic tokens: the lexer's tokens classified with the syntax tree (fields, functions,
//! units, `use` paths) and the index (what each name resolves to).

use std::collections::HashMap;
use std::ops::Range;
use std::path::Path;

use robotc_db::{Db, SourceFile, queries};
use robotc_syntax::ast::{self, ExprKind, Item, JointKind, LinkBody, Stmt, UseImports, Value};
use robotc_syntax::{Token, lex};

use crate::index::{DefKind, index};
use crate::{Analysis, Cancellable};

/// The kind of a semantic token.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TokenKind {
    Keyword,
    Comment,
    Number,
    Unit,
    Operator,
    Robot,
    Joint,
    Frame,
    Param,
    JointType,
    Loop,
    Field,
    Function,
    Module,
}

impl TokenKind {
    /// Every kind, in the order of the legend (the index is the LSP token type).
    pub const ALL: [TokenKind; 14] = [
        TokenKind::Keyword,
        TokenKind::Comment,
        TokenKind::Number,
        TokenKind::Unit,
        TokenKind::Operator,
        TokenKind::Robot,
        TokenKind::Joint,
        TokenKind::Frame,
        TokenKind::Param,
        TokenKind::JointType,
        TokenKind::Loop,
        TokenKind::Field,
        TokenKind::Function,
        TokenKind::Module,
    ];
}

/// Token modifier bits.
pub mod modifiers {
    /// The declaration of the name.
    pub const DECLARATION: u32 = 1;
    /// Declared in std.
    pub const DEFAULT_LIBRARY: u32 = 2;
    /// The names of the modifier bits, in bit order (the LSP legend).
    pub const NAMES: [&str; 2] = ["declaration", "defaultLibrary"];
}

/// A token: never spans two lines; tokens are sorted and do not overlap.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SemanticToken {
    pub range: Range<usize>,
    pub kind: TokenKind,
    pub modifiers: u32,
}

impl Analysis {
    /// The semantic tokens of the file.
    pub fn semantic_tokens(&self, path: &Path) -> Cancellable<Vec<SemanticToken>> {
        let Some(file) = self.file(path) else { return Ok(Vec::new()) };
        self.with_db(move |db| tokens(db, file))
    }
}

fn def_kind(kind: DefKind) -> TokenKind {
    match kind {
        DefKind::Robot => TokenKind::Robot,
        DefKind::Joint | DefKind::CutJoint => TokenKind::Joint,
        DefKind::Frame => TokenKind::Frame,
        DefKind::Param => TokenKind::Param,
        DefKind::Loop => TokenKind::Loop,
        DefKind::JointType => TokenKind::JointType,
        DefKind::Module => TokenKind::Module,
    }
}

/// The spans the syntax tree classifies: units, fields, functions, `use` paths, joint kinds.
#[derive(Default)]
struct Syntactic {
    units: Vec<Range<usize>>,
    /// By start offset.
    names: HashMap<usize, (TokenKind, u32)>,
}

impl Syntactic {
    fn expr(&mut self, e: &ast::Expr) {
        match &e.kind {
            ExprKind::Number { unit: Some(u), .. } => self.units.push(u.span.clone()),
            ExprKind::Number { .. } => {}
            // a symbol: a joint variable or a default symbol when no param resolves it
            ExprKind::Ident(name) => {
                let m = if name == "pi" { modifiers::DEFAULT_LIBRARY } else { 0 };
                self.names.insert(e.span.start, (TokenKind::Param, m));
            }
            ExprKind::Neg(x) | ExprKind::Paren(x) => self.expr(x),
            ExprKind::Binary(_, a, b) => {
                self.expr(a);
                self.expr(b);
            }
            ExprKind::Call(f, args) => {
                self.names.insert(f.span.start, (TokenKind::Function, modifiers::DEFAULT_LIBRARY));
                args.iter().for_each(|a| self.expr(a));
            }
        }
    }

    fn value(&mut self, v: &Value) {
        match v {
            Value::Expr(e) => self.expr(e),
            Value::Vector(vs, _) => vs.iter().for_each(|v| self.value(v)),
        }
    }

    fn block(&mut self, b: &ast::Block) {
        for f in &b.fields {
            self.names.insert(f.name.span.start, (TokenKind::Field, 0));
            self.value(&f.value);
        }
    }

    fn kind(&mut self, k: &ast::Spanned<JointKind>) {
        if let JointKind::Named(_) = k.value {
            self.names.insert(k.span.start, (TokenKind::JointType, 0));
        }
    }
}

fn syntactic(file: &ast::File) -> Syntactic {
    let mut s = Syntactic::default();
    for item in &file.items {
        match item {
            Item::Use(u) => {
                let std = u.path.first().is_some_and(|p| p.text == "std");
                let m = if std { modifiers::DEFAULT_LIBRARY } else { 0 };
                for seg in &u.path {
                    s.names.insert(seg.span.start, (TokenKind::Module, m));
                }
                if let UseImports::Names(names) = &u.imports {
                    for n in names {
                        s.names.insert(n.span.start, (TokenKind::JointType, m));
                    }
                }
            }
            Item::JointType(t) => {
                for e in &t.elements {
                    if let Some(b) = &e.block {
                        s.block(b);
                    }
                }
            }
            Item::Robot(r) => {
                for st in &r.stmts {
                    match st {
                        Stmt::Param(p) => p.value.iter().for_each(|e| s.expr(e)),
                        Stmt::Joint(j) => {
                            if let Some(k) = &j.kind {
                                s.kind(k);
                            }
                            j.block.iter().for_each(|b| s.block(b));
                        }
                        Stmt::Link(l) => {
                            if let LinkBody::Block(b) = &l.body {
                                s.block(b);
                            }
                        }
                        Stmt::Wrench(w) => w.block.iter().for_each(|b| s.block(b)),
                        Stmt::Loop(l) => {
                            if let Some(c) = &l.cut {
                                s.kind(&c.kind);
                                c.block.iter().for_each(|b| s.block(b));
                            }
                            l.closure.iter().for_each(|b| s.block(b));
                        }
                        Stmt::Gravity(g) => s.value(&g.value),
                        Stmt::Base(b) => b.block.iter().for_each(|b| s.block(b)),
                    }
                }
            }
        }
    }
    s
}

fn tokens(db: &dyn Db, file: SourceFile) -> Vec<SemanticToken> {
    let text = file.text(db).as_str();
    let tree = &queries::parse_file(db, file).file;
    let syn = syntactic(tree);
    let idx = index(db, file);
    let mut by_name: HashMap<usize, (TokenKind, u32)> = HashMap::new();
    let is_std = |f: SourceFile| f.path(db).starts_with("<std>");
    for d in &idx.defs {
        by_name.insert(d.name_range.start, (def_kind(d.kind), modifiers::DECLARATION));
    }
    for r in &idx.refs {
        if let Some(t) = &r.target {
            let m = if is_std(t.file) { modifiers::DEFAULT_LIBRARY } else { 0 };
            by_name.entry(r.range.start).or_insert((def_kind(t.kind), m));
        }
    }
    // the units as sorted disjoint ranges: a lookup per token is a binary search, not a scan
    // (a file of thousands of robots has thousands of units)
    let mut units: Vec<Range<usize>> = syn.units.clone();
    units.sort_by_key(|u| u.start);
    let mut merged: Vec<Range<usize>> = Vec::with_capacity(units.len());
    for u in units {
        match merged.last_mut() {
            Some(last) if u.start <= last.end => last.end = last.end.max(u.end),
            _ => merged.push(u),
        }
    }
    let in_unit = |offset: usize| {
        let i = merged.partition_point(|u| u.start <= offset);
        i > 0 && offset < merged[i - 1].end
    };

    let mut out = Vec::new();
    for (t, span) in lex(text) {
        let kind = match t {
            Token::Comment(_) | Token::DocComment(_) => {
                // one token per line
                let mut start = span.start;
                for piece in text[span.clone()].split('\n') {
                    let end = start + piece.len();
                    let trimmed = piece.trim_end_matches('\r');
                    if !trimmed.is_empty() {
                        out.push(SemanticToken {
                            range: start..start + trimmed.len(),
                            kind: TokenKind::Comment,
                            modifiers: 0,
                        });
                    }
                    start = end + 1;
                }
                continue;
            }
            Token::Number(_) => Some((TokenKind::Number, 0)),
            Token::Error(_) | Token::Str(_) => None,
            Token::Eq | Token::Plus | Token::Minus | Token::Star | Token::MidDot | Token::Slash | Token::Caret => {
                Some((TokenKind::Operator, 0))
            }
            Token::Squared => Some((TokenKind::Operator, 0)),
            Token::LBrace
            | Token::RBrace
            | Token::LBracket
            | Token::RBracket
            | Token::LParen
            | Token::RParen
            | Token::Comma
            | Token::Semi
            | Token::ColonColon
            | Token::Colon
            | Token::Dot => None,
            Token::Ident(_) if in_unit(span.start) => Some((TokenKind::Unit, 0)),
            Token::Ident(_) => by_name.get(&span.start).or_else(|| syn.names.get(&span.start)).copied(),
            _ => match syn.names.get(&span.start) {
                // a keyword as a `use` path segment
                Some(&(TokenKind::Module, m)) => Some((TokenKind::Module, m)),
                _ => Some((TokenKind::Keyword, 0)),
            },
        };
        if let Some((kind, modifiers)) = kind {
            out.push(SemanticToken { range: span, kind, modifiers });
        }
    }
    out.sort_by_key(|t| (t.range.start, t.range.end));
    out.dedup_by(|b, a| b.range.start < a.range.end);
    out
}
