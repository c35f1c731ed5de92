//! Lowering of expressions: name resolution of symbols, unit conversion to SI, dimension
//! checks, and the warnings about missing units and degrees.

use std::collections::{BTreeSet, HashMap, HashSet};
use std::ops::{Add, Div, Mul, Neg, Sub};

use robotc_ir::{Expr, Func, Number};
use robotc_syntax::ast::{self, BinOp, ExprKind};
use robotc_syntax::{Diagnostic, Span};

use crate::names::did_you_mean;
use crate::units::{Dim, parse_unit};

/// What is known of an expression's dimension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DimInfo {
    Known(Dim),
    /// A plain number written without a unit: compatible with anything, but a missing unit
    /// where a length or mass is expected.
    Bare,
    /// A purely symbolic parameter: nothing is known.
    Unknown,
}

/// A declared parameter as seen by expressions.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamInfo {
    pub dim: DimInfo,
    /// The bare literal of its value, for the missing-unit warning.
    pub bare_literal: Option<Span>,
}

/// The names visible in the expressions of one robot.
#[derive(Default)]
pub struct Scope {
    pub params: HashMap<String, ParamInfo>,
    /// Joint variables and their dimension (angle for revolute, length for prismatic).
    pub joint_vars: HashMap<String, Dim>,
    /// The numeric values of the parameters that have one, for the value checks of
    /// [`crate::numeric`].
    pub values: HashMap<String, f64>,
}

/// The expected dimension and the naming context of a field.
#[derive(Clone, Copy)]
pub struct Slot<'a> {
    /// What the field holds, for messages (`alpha`, `M`, `gravity[3]`).
    pub field: &'a str,
    /// The expected dimension, if the field has one.
    pub dim: Option<Dim>,
    /// The field is an angle (radians).
    pub angle: bool,
    /// The default symbol of the field, which may be written without a declaration.
    pub default_symbol: Option<&'a str>,
}

/// Lowers expressions, collecting diagnostics and the symbols used.
pub struct ExprLowerer<'s> {
    pub scope: &'s Scope,
    pub diagnostics: Vec<Diagnostic>,
    pub used: BTreeSet<String>,
    warned: HashSet<(usize, usize)>,
}

struct Lowered {
    expr: Expr,
    dim: DimInfo,
}

const DEGREE_LOOKING: [f64; 12] = [15.0, 30.0, 45.0, 60.0, 90.0, 120.0, 135.0, 150.0, 180.0, 210.0, 270.0, 360.0];

impl<'s> ExprLowerer<'s> {
    pub fn new(scope: &'s Scope) -> Self {
        ExprLowerer { scope, diagnostics: Vec::new(), used: BTreeSet::new(), warned: HashSet::new() }
    }

    /// Lowers the value of a field, with the checks of its slot.
    pub fn slot(&mut self, e: &ast::Expr, slot: Slot<'_>) -> Expr {
        let lowered = self.lower(e, slot.default_symbol);
        crate::numeric::check(e, &self.scope.values, &mut self.diagnostics);
        if let (Some(expected), DimInfo::Known(got)) = (slot.dim, lowered.dim)
            && expected != got
        {
            let hint = match expected.suggested_unit() {
                "" => "angles are written in `rad` or `deg`, or without a unit (radians)".to_string(),
                unit => format!("write the value in `{unit}`"),
            };
            self.diagnostics.push(
                Diagnostic::error(
                    "E0201",
                    e.span.clone(),
                    format!(
                        "unit mismatch: `{}` is {}, but this is {}",
                        slot.field,
                        expected.describe(),
                        got.describe()
                    ),
                )
                .with_hint(hint),
            );
        }
        if let Some(expected) = slot.dim
            && expected != Dim::NONE
        {
            self.warn_bare_terms(e, slot.field, expected);
        }
        if slot.angle {
            self.warn_angle_terms(e);
        }
        lowered.expr
    }

    /// Lowers a parameter's value (no expected dimension).
    pub fn value(&mut self, e: &ast::Expr) -> (Expr, DimInfo) {
        let lowered = self.lower(e, None);
        (lowered.expr, lowered.dim)
    }

    /// The top-level terms of a sum (through negations and parentheses), each with the text it
    /// is written as: itself, or the negation directly around a literal (`-0.425`).
    fn terms<'e>(e: &'e ast::Expr, out: &mut Vec<(&'e ast::Expr, &'e ast::Expr)>) {
        match &e.kind {
            ExprKind::Binary(BinOp::Add | BinOp::Sub, a, b) => {
                Self::terms(a, out);
                Self::terms(b, out);
            }
            ExprKind::Neg(x) if matches!(x.kind, ExprKind::Number { .. }) => out.push((x, e)),
            ExprKind::Neg(x) | ExprKind::Paren(x) => Self::terms(x, out),
            _ => out.push((e, e)),
        }
    }

    fn warn_bare_terms(&mut self, e: &ast::Expr, field: &str, expected: Dim) {
        let mut terms = Vec::new();
        Self::terms(e, &mut terms);
        for (term, written) in terms {
            match &term.kind {
                ExprKind::Number { text, unit: None } if Number::parse_literal(text).is_some_and(|n| !n.is_zero()) => {
                    // The hint quotes the literal with the minus written before it: `-0.425 m`.
                    let text = if written.span == term.span { text.clone() } else { format!("-{text}") };
                    self.missing_unit(written.span.clone(), field, expected, &text);
                }
                ExprKind::Ident(name) => {
                    if let Some(ParamInfo { dim: DimInfo::Bare, bare_literal: Some(span) }) =
                        self.scope.params.get(name)
                    {
                        self.missing_unit(span.clone(), name, expected, "");
                    }
                }
                _ => {}
            }
        }
    }

    fn missing_unit(&mut self, span: Span, what: &str, expected: Dim, text: &str) {
        if !self.warned.insert((span.start, span.end)) {
            return;
        }
        let unit = expected.suggested_unit();
        let hint = if text.is_empty() {
            format!("add the unit to the value, e.g. `{unit}`")
        } else {
            format!("write `{text} {unit}`")
        };
        self.diagnostics.push(
            Diagnostic::warning(
                "W0303",
                span,
                format!("missing unit: `{what}` is {}; a number without a unit is taken in SI", expected.describe()),
            )
            .with_hint(hint),
        );
    }

    fn warn_angle_terms(&mut self, e: &ast::Expr) {
        let mut terms = Vec::new();
        Self::terms(e, &mut terms);
        for (term, _) in terms {
            let ExprKind::Number { text, unit } = &term.kind else { continue };
            let Some(value) = Number::parse_literal(text).map(Number::to_f64) else { continue };
            let v = value.abs();
            match unit.as_ref().map(|u| u.text.as_str()) {
                None if DEGREE_LOOKING.contains(&v) || v > std::f64::consts::TAU + 1e-9 => {
                    self.diagnostics.push(
                        Diagnostic::warning(
                            "W0304",
                            term.span.clone(),
                            format!("`{text}` looks like degrees, but an angle without a unit is in radians"),
                        )
                        .with_hint(format!("write `{text} deg`")),
                    );
                }
                Some("deg") if value.fract() != 0.0 && looks_like_radians(v) => {
                    self.diagnostics.push(
                        Diagnostic::warning(
                            "W0304",
                            term.span.clone(),
                            format!("`{text} deg` looks like an angle in radians written in degrees"),
                        )
                        .with_hint(format!("write `{text}` (radians) or `{:.0} deg`", v.to_degrees())),
                    );
                }
                _ => {}
            }
        }
    }

    fn lower(&mut self, e: &ast::Expr, default_symbol: Option<&str>) -> Lowered {
        match &e.kind {
            ExprKind::Number { text, unit } => self.number(text, unit.as_ref(), &e.span),
            ExprKind::Ident(name) => self.ident(name, e.span.clone(), default_symbol),
            ExprKind::Paren(x) => self.lower(x, default_symbol),
            ExprKind::Neg(x) => {
                let x = self.lower(x, default_symbol);
                Lowered { expr: x.expr.neg(), dim: x.dim }
            }
            ExprKind::Binary(op, a, b) => self.binary(*op, a, b, default_symbol, e.span.clone()),
            ExprKind::Call(f, args) => self.call(f, args, &e.span, default_symbol),
        }
    }

    // The arms of `lower` that do not recurse are functions of their own, kept out of line:
    // `lower` and `binary` recurse once per level of the tree, and their frames, small this
    // way, are what bounds the depth a 2 MB stack handles (see `MAX_EXPR_DEPTH`).
    #[inline(never)]
    fn number(&mut self, text: &str, unit: Option<&ast::Unit>, span: &Span) -> Lowered {
        let Some(n) = Number::parse_literal(text) else {
            self.diagnostics.push(Diagnostic::error("E0002", span.clone(), format!("invalid number `{text}`")));
            return Lowered { expr: Expr::zero(), dim: DimInfo::Unknown };
        };
        match unit {
            None => Lowered { expr: Expr::num(n), dim: DimInfo::Bare },
            Some(unit) => {
                match parse_unit(&unit.text) {
                    Some(info) => Lowered { expr: Expr::num(n).mul(info.factor), dim: DimInfo::Known(info.dim) },
                    None => {
                        self.diagnostics.push(
                        Diagnostic::error("E0202", unit.span.clone(), format!("unknown unit `{}`", unit.text))
                            .with_hint("units are m, mm, cm, rad, deg, kg, g, s, N and their products, quotients and powers"),
                    );
                        Lowered { expr: Expr::num(n), dim: DimInfo::Unknown }
                    }
                }
            }
        }
    }

    fn call(&mut self, f: &ast::Name, args: &[ast::Expr], span: &Span, default_symbol: Option<&str>) -> Lowered {
        let Some(func) = Func::from_name(&f.text) else {
            // The arguments are still resolved: their symbols count as used, and
            // their own errors are reported.
            for arg in args {
                self.lower(arg, default_symbol);
            }
            self.diagnostics.push(
                Diagnostic::error("E0106", f.span.clone(), format!("unknown function `{}`", f.text))
                    .with_hint("the functions are sin, cos, tan and sqrt"),
            );
            return Lowered { expr: Expr::zero(), dim: DimInfo::Unknown };
        };
        if args.len() != 1 {
            for arg in args {
                self.lower(arg, default_symbol);
            }
            self.diagnostics.push(Diagnostic::error(
                "E0106",
                span.clone(),
                format!("`{}` takes 1 argument, {} given", f.text, args.len()),
            ));
            return Lowered { expr: Expr::zero(), dim: DimInfo::Unknown };
        }
        let arg = self.lower(&args[0], default_symbol);
        self.call_result(f, func, arg, &args[0].span)
    }

    #[inline(never)]
    fn call_result(&mut self, f: &ast::Name, func: Func, arg: Lowered, arg_span: &Span) -> Lowered {
        let dim = match (func, arg.dim) {
            (Func::Sqrt, DimInfo::Known(d)) if d.l % 2 == 0 && d.m % 2 == 0 && d.t % 2 == 0 => {
                DimInfo::Known(Dim { l: d.l / 2, m: d.m / 2, t: d.t / 2 })
            }
            (Func::Sqrt, DimInfo::Known(d)) => {
                self.diagnostics.push(Diagnostic::error(
                    "E0201",
                    arg_span.clone(),
                    format!("unit mismatch: the square root of {} has no unit", d.describe()),
                ));
                DimInfo::Unknown
            }
            (Func::Sqrt, other) => other,
            (_, DimInfo::Known(d)) if d != Dim::NONE => {
                self.diagnostics.push(Diagnostic::error(
                    "E0201",
                    arg_span.clone(),
                    format!("unit mismatch: `{}` takes an angle, but this is {}", f.text, d.describe()),
                ));
                DimInfo::Known(Dim::NONE)
            }
            _ => DimInfo::Known(Dim::NONE),
        };
        Lowered { expr: Expr::call(func, arg.expr), dim }
    }

    fn ident(&mut self, name: &str, span: Span, default_symbol: Option<&str>) -> Lowered {
        if name == "pi" {
            return Lowered { expr: Expr::pi(), dim: DimInfo::Known(Dim::NONE) };
        }
        if let Some(info) = self.scope.params.get(name) {
            self.used.insert(name.to_string());
            return Lowered { expr: Expr::sym(name), dim: info.dim };
        }
        if let Some(dim) = self.scope.joint_vars.get(name) {
            self.used.insert(name.to_string());
            return Lowered { expr: Expr::sym(name), dim: DimInfo::Known(*dim) };
        }
        if default_symbol == Some(name) {
            return Lowered { expr: Expr::sym(name), dim: DimInfo::Unknown };
        }
        let candidates = self
            .scope
            .params
            .keys()
            .chain(self.scope.joint_vars.keys())
            .map(String::as_str)
            .chain(default_symbol)
            .chain(["pi"]);
        let hint = did_you_mean(name, candidates)
            .unwrap_or_else(|| format!("declare it with `param {name}` (or `param {name} = <value>`)"));
        self.diagnostics.push(
            Diagnostic::error(
                "E0101",
                span,
                format!("unknown symbol `{name}`: every symbol must be declared or be a joint variable"),
            )
            .with_hint(hint),
        );
        Lowered { expr: Expr::sym(name), dim: DimInfo::Unknown }
    }

    fn binary(&mut self, op: BinOp, a: &ast::Expr, b: &ast::Expr, default_symbol: Option<&str>, span: Span) -> Lowered {
        if op == BinOp::Pow {
            let base = self.lower(a, default_symbol);
            return self.power(base, b);
        }
        let x = self.lower(a, default_symbol);
        let y = self.lower(b, default_symbol);
        self.combine(op, x, y, a, b, span)
    }

    #[inline(never)]
    fn power(&mut self, base: Lowered, b: &ast::Expr) -> Lowered {
        let Some(exp) = integer_exponent(b) else {
            self.diagnostics.push(
                Diagnostic::error("E0105", b.span.clone(), "the exponent of `^` must be an integer literal")
                    .with_hint("use sqrt() for square roots"),
            );
            return Lowered { expr: base.expr, dim: DimInfo::Unknown };
        };
        let dim = match base.dim {
            DimInfo::Known(d) => DimInfo::Known(d.pow(exp)),
            other => other,
        };
        Lowered { expr: base.expr.pow(exp), dim }
    }

    #[inline(never)]
    fn combine(&mut self, op: BinOp, x: Lowered, y: Lowered, a: &ast::Expr, b: &ast::Expr, span: Span) -> Lowered {
        let dim = match op {
            BinOp::Add | BinOp::Sub => match (x.dim, y.dim) {
                (DimInfo::Known(p), DimInfo::Known(q)) if p != q && !x.expr.is_zero() && !y.expr.is_zero() => {
                    self.diagnostics.push(
                        Diagnostic::error(
                            "E0201",
                            span,
                            format!("unit mismatch: adding {} and {}", p.describe(), q.describe()),
                        )
                        .with_label(a.span.clone(), p.describe())
                        .with_label(b.span.clone(), q.describe()),
                    );
                    DimInfo::Unknown
                }
                (DimInfo::Known(p), _) | (_, DimInfo::Known(p)) => DimInfo::Known(p),
                (DimInfo::Bare, DimInfo::Bare) => DimInfo::Bare,
                _ => DimInfo::Unknown,
            },
            BinOp::Mul | BinOp::Div => match (x.dim, y.dim) {
                (DimInfo::Known(p), DimInfo::Known(q)) => {
                    DimInfo::Known(if op == BinOp::Mul { p.mul(q) } else { p.div(q) })
                }
                (DimInfo::Known(p), DimInfo::Bare) => DimInfo::Known(p),
                (DimInfo::Bare, DimInfo::Known(q)) => {
                    DimInfo::Known(if op == BinOp::Mul { q } else { Dim::NONE.div(q) })
                }
                (DimInfo::Bare, DimInfo::Bare) => DimInfo::Bare,
                _ => DimInfo::Unknown,
            },
            BinOp::Pow => unreachable!("handled above"),
        };
        let expr = match op {
            BinOp::Add => x.expr.add(y.expr),
            BinOp::Sub => x.expr.sub(y.expr),
            BinOp::Mul => x.expr.mul(y.expr),
            BinOp::Div => x.expr.div(y.expr),
            BinOp::Pow => unreachable!("handled above"),
        };
        Lowered { expr, dim }
    }
}

fn integer_exponent(e: &ast::Expr) -> Option<i32> {
    match &e.kind {
        ExprKind::Number { text, unit: None } => text.parse().ok(),
        ExprKind::Neg(x) => integer_exponent(x).map(|n: i32| -n),
        ExprKind::Paren(x) => integer_exponent(x),
        _ => None,
    }
}

/// A value in degrees that is close to a multiple of π/12: probably radians.
fn looks_like_radians(v: f64) -> bool {
    if v > std::f64::consts::TAU + 0.01 {
        return false;
    }
    let k = (v / (std::f64::consts::PI / 12.0)).round();
    k >= 1.0 && (v - k * std::f64::consts::PI / 12.0).abs() < 1e-3
}
