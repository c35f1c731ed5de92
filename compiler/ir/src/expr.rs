use std::collections::BTreeSet;
use std::fmt;
use std::ops::Neg;

use crate::Number;

/// Functions allowed in parameter expressions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Sqrt,
}

impl Func {
    pub fn from_name(name: &str) -> Option<Func> {
        Some(match name {
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "sqrt" => Func::Sqrt,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Sqrt => "sqrt",
        }
    }

    fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Sqrt => x.sqrt(),
        }
    }
}

/// A parameter expression of the robot description: what a table cell holds.
///
/// The constructors fold constants, so `-90 deg` is `Pi(-1/2)` and `0 * x` is `0`. This is
/// a small tree for the description; the symbolic engine of the models is a separate crate.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Num(Number),
    /// A rational multiple of π, kept exact (`Pi(1/2)` is π/2).
    Pi(Number),
    Sym(String),
    Neg(Box<Expr>),
    Add(Box<Expr>, Box<Expr>),
    Sub(Box<Expr>, Box<Expr>),
    Mul(Box<Expr>, Box<Expr>),
    Div(Box<Expr>, Box<Expr>),
    Pow(Box<Expr>, i32),
    Call(Func, Box<Expr>),
}

impl Default for Expr {
    fn default() -> Self {
        Expr::zero()
    }
}

impl Expr {
    pub fn zero() -> Expr {
        Expr::Num(Number::ZERO)
    }

    pub fn one() -> Expr {
        Expr::Num(Number::ONE)
    }

    pub fn num(n: Number) -> Expr {
        Expr::Num(n)
    }

    pub fn sym(name: impl Into<String>) -> Expr {
        Expr::Sym(name.into())
    }

    pub fn pi() -> Expr {
        Expr::Pi(Number::ONE)
    }

    /// The numeric value if the expression is a constant (number or multiple of π).
    pub fn as_number(&self) -> Option<Number> {
        match self {
            Expr::Num(n) => Some(*n),
            _ => None,
        }
    }

    pub fn is_zero(&self) -> bool {
        matches!(self, Expr::Num(n) if n.is_zero()) || matches!(self, Expr::Pi(n) if n.is_zero())
    }

    /// True when the expression holds no symbol.
    pub fn is_constant(&self) -> bool {
        self.symbols().is_empty()
    }

    pub fn pow(self, e: i32) -> Expr {
        match (self, e) {
            (_, 0) => Expr::one(),
            (a, 1) => a,
            (Expr::Num(n), e) if !(n.is_zero() && e < 0) => Expr::Num(n.powi(e)),
            (a, e) => Expr::Pow(Box::new(a), e),
        }
    }

    pub fn call(f: Func, arg: Expr) -> Expr {
        if let Some(value) = arg.const_value()
            && f == Func::Sqrt
            && let Expr::Num(Number::Rational(n, d)) = arg
        {
            let (rn, rd) = ((n as f64).sqrt() as i64, (d as f64).sqrt() as i64);
            if n >= 0 && rn * rn == n && rd * rd == d {
                return Expr::Num(Number::rational(rn as i128, rd as i128));
            }
            let _ = value;
        }
        Expr::Call(f, Box::new(arg))
    }

    fn normalize_pi(self) -> Expr {
        match self {
            Expr::Pi(n) if n.is_zero() => Expr::zero(),
            x => x,
        }
    }

    /// The value of a constant expression (no symbols).
    pub fn const_value(&self) -> Option<f64> {
        self.eval(&|_| None)
    }

    /// Evaluates the expression; `lookup` gives symbol values. `None` if a symbol is missing.
    pub fn eval(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
        Some(match self {
            Expr::Num(n) => n.to_f64(),
            Expr::Pi(n) => n.to_f64() * std::f64::consts::PI,
            Expr::Sym(s) => lookup(s)?,
            Expr::Neg(x) => -x.eval(lookup)?,
            Expr::Add(a, b) => a.eval(lookup)? + b.eval(lookup)?,
            Expr::Sub(a, b) => a.eval(lookup)? - b.eval(lookup)?,
            Expr::Mul(a, b) => a.eval(lookup)? * b.eval(lookup)?,
            Expr::Div(a, b) => a.eval(lookup)? / b.eval(lookup)?,
            Expr::Pow(a, e) => a.eval(lookup)?.powi(*e),
            Expr::Call(f, x) => f.apply(x.eval(lookup)?),
        })
    }

    /// The symbols the expression uses, sorted.
    pub fn symbols(&self) -> BTreeSet<&str> {
        let mut out = BTreeSet::new();
        self.collect_symbols(&mut out);
        out
    }

    fn collect_symbols<'a>(&'a self, out: &mut BTreeSet<&'a str>) {
        match self {
            Expr::Num(_) | Expr::Pi(_) => {}
            Expr::Sym(s) => {
                out.insert(s);
            }
            Expr::Neg(x) | Expr::Pow(x, _) | Expr::Call(_, x) => x.collect_symbols(out),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                a.collect_symbols(out);
                b.collect_symbols(out);
            }
        }
    }

    pub fn uses(&self, symbol: &str) -> bool {
        self.symbols().contains(symbol)
    }

    /// The expression as the guide prints it (Mathematica style: `-Pi/2`, `t2 - Pi/2`).
    pub fn guide(&self) -> String {
        let mut s = String::new();
        write_expr(&mut s, self, 0, "Pi");
        s
    }

    /// The expression in `.symo` syntax (`-pi/2`).
    pub fn symo(&self) -> String {
        let mut s = String::new();
        write_expr(&mut s, self, 0, "pi");
        s
    }
}

/// Folds constants and identities as it builds.
impl std::ops::Add for Expr {
    type Output = Expr;

    fn add(self, other: Expr) -> Expr {
        match (self, other) {
            (a, b) if b.is_zero() => a,
            (a, b) if a.is_zero() => b,
            (Expr::Num(a), Expr::Num(b)) => Expr::Num(a.add(b)),
            (Expr::Pi(a), Expr::Pi(b)) => Expr::Pi(a.add(b)).normalize_pi(),
            (a, Expr::Neg(b)) => Expr::Sub(Box::new(a), b),
            (a, Expr::Num(n)) if n.is_negative() => Expr::Sub(Box::new(a), Box::new(Expr::Num(n.neg()))),
            (a, Expr::Pi(n)) if n.is_negative() => Expr::Sub(Box::new(a), Box::new(Expr::Pi(n.neg()))),
            (a, b) => Expr::Add(Box::new(a), Box::new(b)),
        }
    }
}

/// Folds constants and identities as it builds.
impl std::ops::Sub for Expr {
    type Output = Expr;

    fn sub(self, other: Expr) -> Expr {
        match (self, other) {
            (a, b) if b.is_zero() => a,
            (a, b) if a.is_zero() => b.neg(),
            (Expr::Num(a), Expr::Num(b)) => Expr::Num(a.sub(b)),
            (Expr::Pi(a), Expr::Pi(b)) => Expr::Pi(a.sub(b)).normalize_pi(),
            (a, Expr::Neg(b)) => Expr::Add(Box::new(a), b),
            (a, b) => Expr::Sub(Box::new(a), Box::new(b)),
        }
    }
}

/// Folds constants and identities as it builds.
impl std::ops::Mul for Expr {
    type Output = Expr;

    fn mul(self, other: Expr) -> Expr {
        match (self, other) {
            (a, b) if a.is_zero() || b.is_zero() => Expr::zero(),
            (Expr::Num(n), b) if n.is_one() => b,
            (a, Expr::Num(n)) if n.is_one() => a,
            (Expr::Num(n), b) if n == Number::int(-1) => b.neg(),
            (a, Expr::Num(n)) if n == Number::int(-1) => a.neg(),
            (Expr::Num(a), Expr::Num(b)) => Expr::Num(a.mul(b)),
            (Expr::Num(a), Expr::Pi(b)) | (Expr::Pi(b), Expr::Num(a)) => Expr::Pi(a.mul(b)),
            (Expr::Neg(a), b) => a.mul(b).neg(),
            (a, Expr::Neg(b)) => a.mul(*b).neg(),
            (a, b) => Expr::Mul(Box::new(a), Box::new(b)),
        }
    }
}

/// Folds constants and identities as it builds.
impl std::ops::Div for Expr {
    type Output = Expr;

    fn div(self, other: Expr) -> Expr {
        match (self, other) {
            (a, b) if a.is_zero() && !b.is_zero() => Expr::zero(),
            (a, Expr::Num(n)) if n.is_one() => a,
            (Expr::Num(a), Expr::Num(b)) if !b.is_zero() => Expr::Num(a.div(b)),
            (Expr::Pi(a), Expr::Num(b)) if !b.is_zero() => Expr::Pi(a.div(b)),
            (Expr::Pi(a), Expr::Pi(b)) if !b.is_zero() => Expr::Num(a.div(b)),
            (Expr::Neg(a), b) => a.div(b).neg(),
            (a, b) => Expr::Div(Box::new(a), Box::new(b)),
        }
    }
}

impl std::ops::Neg for Expr {
    type Output = Expr;

    fn neg(self) -> Expr {
        match self {
            Expr::Num(n) => Expr::Num(n.neg()),
            Expr::Pi(n) => Expr::Pi(n.neg()),
            Expr::Neg(x) => *x,
            x => Expr::Neg(Box::new(x)),
        }
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.guide())
    }
}

/// Precedences: 1 sum, 2 product, 3 unary, 4 power, 5 atom.
fn precedence(e: &Expr) -> u8 {
    match e {
        Expr::Add(..) | Expr::Sub(..) => 1,
        Expr::Mul(..) | Expr::Div(..) => 2,
        Expr::Neg(_) => 3,
        Expr::Num(n) if n.is_negative() => 3,
        Expr::Num(Number::Rational(_, d)) if *d != 1 && n_is_fraction(e) => 2,
        Expr::Pi(n) if n.is_negative() => 3,
        Expr::Pi(n) if !n.is_one() => 2,
        Expr::Pow(..) => 4,
        _ => 5,
    }
}

fn n_is_fraction(e: &Expr) -> bool {
    matches!(e, Expr::Num(n) if n.to_string().contains('/'))
}

fn write_expr(out: &mut String, e: &Expr, min_prec: u8, pi: &str) {
    let prec = precedence(e);
    let paren = prec < min_prec;
    if paren {
        out.push('(');
    }
    match e {
        Expr::Num(n) => out.push_str(&n.to_string()),
        Expr::Pi(n) => write_pi(out, *n, pi),
        Expr::Sym(s) => out.push_str(s),
        Expr::Neg(x) => {
            // −(a·b) = (−a)·b: a product or quotient needs no parentheses.
            out.push('-');
            write_expr(out, x, 2, pi);
        }
        Expr::Add(a, b) => {
            write_expr(out, a, 1, pi);
            out.push_str(" + ");
            write_expr(out, b, 2, pi);
        }
        Expr::Sub(a, b) => {
            write_expr(out, a, 1, pi);
            out.push_str(" - ");
            write_expr(out, b, 2, pi);
        }
        Expr::Mul(a, b) => {
            write_expr(out, a, 2, pi);
            out.push('*');
            write_expr(out, b, 3, pi);
        }
        Expr::Div(a, b) => {
            write_expr(out, a, 2, pi);
            out.push('/');
            write_expr(out, b, 3, pi);
        }
        Expr::Pow(a, p) => {
            write_expr(out, a, 5, pi);
            out.push('^');
            out.push_str(&p.to_string());
        }
        Expr::Call(f, x) => {
            out.push_str(f.name());
            out.push('(');
            write_expr(out, x, 0, pi);
            out.push(')');
        }
    }
    if paren {
        out.push(')');
    }
}

fn write_pi(out: &mut String, n: Number, pi: &str) {
    let (num, den) = match n {
        Number::Rational(a, b) => (a, b),
        Number::Float(x) => {
            out.push_str(&format!("{x}*{pi}"));
            return;
        }
    };
    if num < 0 {
        out.push('-');
    }
    let num = num.unsigned_abs();
    if num != 1 {
        out.push_str(&format!("{num}*"));
    }
    out.push_str(pi);
    if den != 1 {
        out.push_str(&format!("/{den}"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    #[test]
    fn prints_as_the_guide() {
        let half_pi = Expr::pi().div(Expr::num(Number::int(2)));
        assert_eq!(half_pi.clone().neg().guide(), "-Pi/2");
        assert_eq!(half_pi.clone().symo(), "pi/2");
        assert_eq!(Expr::sym("t2").sub(half_pi.clone()).guide(), "t2 - Pi/2");
        assert_eq!(Expr::sym("d8").neg().guide(), "-d8");
        assert_eq!(Expr::pi().mul(Expr::num(Number::rational(3, 2))).guide(), "3*Pi/2");
        let sum = Expr::sym("a").add(Expr::sym("b"));
        assert_eq!(sum.clone().mul(Expr::sym("c")).guide(), "(a + b)*c");
        assert_eq!(Expr::sym("a").sub(sum).guide(), "a - (a + b)");
        assert_eq!(Expr::num(Number::rational(1, 3)).mul(Expr::sym("x")).guide(), "1/3*x");
    }

    #[test]
    fn evaluates() {
        let e = Expr::sym("D3").mul(Expr::num(Number::int(2))).add(Expr::pi());
        assert_eq!(e.eval(&|s| (s == "D3").then_some(0.5)), Some(1.0 + std::f64::consts::PI));
        assert_eq!(e.eval(&|_| None), None);
    }
}
