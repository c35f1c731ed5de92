//! The syntax tree of a `.symo` file. Every node carries its byte span.
//!
//! The tree is a faithful picture of what was written: it holds no defaults and no meaning.
//! Names are resolved and units converted by the semantic layer.

use crate::Span;

/// An identifier as written, with its span.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Name {
    pub text: String,
    pub span: Span,
}

/// A whole file: a list of items. Items that failed to parse are left out (their errors are
/// reported by the parser).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct File {
    pub items: Vec<Item>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    Use(UseDecl),
    JointType(JointTypeDecl),
    Robot(Robot),
}

impl Item {
    pub fn span(&self) -> Span {
        match self {
            Item::Use(u) => u.span.clone(),
            Item::JointType(t) => t.span.clone(),
            Item::Robot(r) => r.span.clone(),
        }
    }

    /// The name an item declares (`use` declares none).
    pub fn name(&self) -> Option<&Name> {
        match self {
            Item::Use(_) => None,
            Item::JointType(t) => Some(&t.name),
            Item::Robot(r) => Some(&r.name),
        }
    }
}

/// `use std::joints::spherical;`, `use std::joints::{spherical, universal};`,
/// `use lib::tools::*;`
#[derive(Clone, Debug, PartialEq)]
pub struct UseDecl {
    /// The module path: every segment but the imported names.
    pub path: Vec<Name>,
    pub imports: UseImports,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum UseImports {
    /// The names listed (one for `use a::b::c;`, several for `use a::b::{c, d};`).
    Names(Vec<Name>),
    /// `use a::b::*;` with the span of the star.
    Glob(Span),
}

/// `joint_type spherical { revolute  revolute { alpha = 90 deg }  revolute { alpha = -90 deg } }`
#[derive(Clone, Debug, PartialEq)]
pub struct JointTypeDecl {
    pub name: Name,
    pub elements: Vec<Element>,
    pub span: Span,
}

/// One elementary joint of a composite joint type.
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    pub kind: Spanned<ElementaryKind>,
    /// An optional local name (`revolute pitch`).
    pub name: Option<Name>,
    pub block: Option<Block>,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ElementaryKind {
    Revolute,
    Prismatic,
    Fixed,
}

impl ElementaryKind {
    pub fn keyword(self) -> &'static str {
        match self {
            ElementaryKind::Revolute => "revolute",
            ElementaryKind::Prismatic => "prismatic",
            ElementaryKind::Fixed => "fixed",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Spanned<T> {
    pub value: T,
    pub span: Span,
}

/// `robot RX90 { ... }`
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: Name,
    pub stmts: Vec<Stmt>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    Param(ParamDecl),
    Joint(JointDecl),
    Link(LinkDecl),
    Wrench(WrenchDecl),
    Loop(LoopDecl),
    Gravity(GravityDecl),
    Base(BaseDecl),
}

impl Stmt {
    pub fn span(&self) -> Span {
        match self {
            Stmt::Param(s) => s.span.clone(),
            Stmt::Joint(s) => s.span.clone(),
            Stmt::Link(s) => s.span.clone(),
            Stmt::Wrench(s) => s.span.clone(),
            Stmt::Loop(s) => s.span.clone(),
            Stmt::Gravity(s) => s.span.clone(),
            Stmt::Base(s) => s.span.clone(),
        }
    }
}

/// `param D3 = 0.45 m` or `param G3`
#[derive(Clone, Debug, PartialEq)]
pub struct ParamDecl {
    pub name: Name,
    pub value: Option<Expr>,
    pub span: Span,
}

/// The kind written after a joint's name: an elementary kind or a joint type's name.
#[derive(Clone, Debug, PartialEq)]
pub enum JointKind {
    Elementary(ElementaryKind),
    Named(String),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Modifier {
    Active,
    Passive,
    Elastic,
}

impl Modifier {
    pub fn keyword(self) -> &'static str {
        match self {
            Modifier::Active => "active",
            Modifier::Passive => "passive",
            Modifier::Elastic => "elastic",
        }
    }
}

/// `joint j2 revolute on j1 { alpha = 90 deg }` or `frame tool on j6 { r = 0.1 m }`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointDecl {
    /// `frame` was written instead of `joint` (a fixed, massless frame).
    pub is_frame: bool,
    pub name: Name,
    /// `None` for `frame`, whose kind is always fixed.
    pub kind: Option<Spanned<JointKind>>,
    pub modifiers: Vec<Spanned<Modifier>>,
    pub antecedent: NameRef,
    pub block: Option<Block>,
    pub span: Span,
}

/// A reference to a joint, frame or link: `j3`, `base`, or an element of a composite
/// joint, `wrist.1` / `wrist.pitch`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct NameRef {
    pub text: String,
    pub span: Span,
}

/// `link j3 general`, `link j3 massless`, `link j3 { M = 5 kg, ... }`
#[derive(Clone, Debug, PartialEq)]
pub struct LinkDecl {
    pub target: NameRef,
    pub body: LinkBody,
    /// `link j2 base { … }`: the block's values are base (grouped) inertial parameters, not a
    /// body's (`robotc base --symo`); the physical checks do not apply to them.
    pub base: Option<Span>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum LinkBody {
    General(Span),
    Massless(Span),
    Block(Block),
}

/// `wrench j6` (all six components symbolic) or `wrench j6 { FZ = -50 }`.
#[derive(Clone, Debug, PartialEq)]
pub struct WrenchDecl {
    pub target: NameRef,
    pub block: Option<Block>,
    pub span: Span,
}

/// `loop parallelogram { cut j9 revolute between j8 and j3 { d = d3 } closure { gamma = 90 deg } }`
#[derive(Clone, Debug, PartialEq)]
pub struct LoopDecl {
    pub name: Name,
    pub cut: Option<CutDecl>,
    pub closure: Option<Block>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CutDecl {
    pub name: Name,
    pub kind: Spanned<JointKind>,
    pub modifiers: Vec<Spanned<Modifier>>,
    /// Link i = a(k): the frame of the cut joint is placed relative to it.
    pub from: NameRef,
    /// Link j: the closure frame k+B is fixed on it.
    pub to: NameRef,
    pub block: Option<Block>,
    pub span: Span,
}

/// `gravity [0, 0, G3]`
#[derive(Clone, Debug, PartialEq)]
pub struct GravityDecl {
    pub value: Value,
    pub span: Span,
}

/// `base mobile` or `base { Z = [...], W = [...], ... }`
#[derive(Clone, Debug, PartialEq)]
pub struct BaseDecl {
    pub mobile: Option<Span>,
    pub block: Option<Block>,
    pub span: Span,
}

/// `{ name = value, ... }`
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    pub fields: Vec<Field>,
    pub span: Span,
}

impl Block {
    pub fn get(&self, name: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.name.text == name)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    pub name: Name,
    pub value: Value,
    pub span: Span,
}

/// A field's value: an expression or a (possibly nested) vector of values.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Expr(Expr),
    Vector(Vec<Value>, Span),
}

impl Value {
    pub fn span(&self) -> Span {
        match self {
            Value::Expr(e) => e.span.clone(),
            Value::Vector(_, span) => span.clone(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

impl BinOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A numeric literal as written, with an optional unit (`0.45 m`, `90 deg`, `2 kg*m^2`).
    Number {
        text: String,
        unit: Option<Unit>,
    },
    Ident(String),
    Neg(Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
    Call(Name, Vec<Expr>),
    Paren(Box<Expr>),
}

/// A unit after a numeric literal, normalised (`kg*m^2` for `kg·m²`).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Unit {
    pub text: String,
    pub span: Span,
}
