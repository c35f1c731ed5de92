//! The expression printer shared by the emitters, parameterised by the target language.

use std::collections::HashMap;

use robotc_symbolic::{ExprId, Graph, Node, Number, SymbolId};

const ADD: u8 = 1;
const MUL: u8 = 2;
const POW: u8 = 3;
const ATOM: u8 = 4;

/// The target of a printer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Lang {
    C,
    Rust,
    /// Rust for `no_std`: functions are `libm::` calls, powers as in C (`libm::pow`).
    RustLibm,
    Python,
    Numpy,
    Matlab,
    Fortran,
    Julia,
}

/// Prints expressions of `graph` in `lang`; symbols print as `names[symbol]`.
pub(crate) struct Printer<'a> {
    pub lang: Lang,
    pub graph: &'a Graph,
    pub names: &'a HashMap<SymbolId, String>,
}

fn wrap(s: String, prec: u8, ctx: u8) -> String {
    if prec < ctx { format!("({s})") } else { s }
}

impl Printer<'_> {
    /// The text of `e` as a complete expression.
    pub fn print(&self, e: ExprId) -> String {
        self.text(e, 0)
    }

    /// A float literal (always with a `.`/exponent; Fortran's `d` exponent for double).
    pub fn float(&self, x: f64) -> String {
        if x.is_nan() {
            return match self.lang {
                Lang::C => "NAN".into(),
                Lang::Rust | Lang::RustLibm => "f64::NAN".into(),
                Lang::Python => "math.nan".into(),
                Lang::Numpy => "np.nan".into(),
                Lang::Matlab | Lang::Julia => "NaN".into(),
                Lang::Fortran => "ieee_value(0.0d0, ieee_quiet_nan)".into(),
            };
        }
        if x.is_infinite() {
            let s = match self.lang {
                Lang::C => "INFINITY",
                Lang::Rust | Lang::RustLibm => "f64::INFINITY",
                Lang::Python => "math.inf",
                Lang::Numpy => "np.inf",
                Lang::Matlab | Lang::Julia => "Inf",
                Lang::Fortran => "ieee_value(0.0d0, ieee_positive_inf)",
            };
            return if x < 0.0 { format!("-{s}") } else { s.to_owned() };
        }
        // Debug is the shortest round-trip form and always has a `.` or an exponent
        let s = format!("{x:?}");
        if self.lang == Lang::Fortran {
            match s.split_once('e') {
                Some((m, e)) => format!("{m}d{e}"),
                None => format!("{s}d0"),
            }
        } else {
            s
        }
    }

    fn number(&self, n: Number) -> (String, u8) {
        match n {
            Number::Rat(p, 1) => (self.float(p as f64), ATOM),
            Number::Rat(p, q) => (format!("{}{}{}", self.float(p as f64), self.divide(), self.float(q as f64)), MUL),
            Number::Float(x) => (self.float(x), ATOM),
        }
    }

    fn call(&self, f: &str, args: &[ExprId]) -> String {
        let name = match (self.lang, f) {
            (Lang::Rust, _) => format!("f64::{f}"),
            (Lang::RustLibm, _) => format!("libm::{f}"),
            (Lang::Python, _) => format!("math.{f}"),
            (Lang::Numpy, "atan2") => "np.arctan2".into(),
            (Lang::Numpy, _) => format!("np.{f}"),
            (Lang::Julia, "atan2") => "atan".into(),
            _ => f.to_owned(),
        };
        let args: Vec<String> = args.iter().map(|&a| self.text(a, 0)).collect();
        format!("{name}({})", args.join(", "))
    }

    fn sign(&self, x: ExprId) -> String {
        let f = match self.lang {
            Lang::C | Lang::Fortran => "robotc_sign",
            Lang::Rust | Lang::RustLibm => "sign",
            Lang::Python => "_sign",
            Lang::Numpy => "np.sign",
            Lang::Matlab | Lang::Julia => "sign",
        };
        format!("{f}({})", self.text(x, 0))
    }

    /// `b^k` for `k ≥ 2`, with its precedence.
    fn power(&self, b: ExprId, k: u32) -> (String, u8) {
        if k == 1 {
            return (self.text(b, ATOM), ATOM);
        }
        match self.lang {
            Lang::C | Lang::RustLibm => {
                if k <= 3 && matches!(self.graph.node(b), Node::Sym(_)) {
                    let x = self.text(b, ATOM);
                    (format!("({})", vec![x; k as usize].join("*")), ATOM)
                } else {
                    let pow = if self.lang == Lang::C { "pow" } else { "libm::pow" };
                    (format!("{pow}({}, {k}.0)", self.text(b, 0)), ATOM)
                }
            }
            Lang::Rust => (format!("f64::powi({}, {k})", self.text(b, 0)), ATOM),
            Lang::Python | Lang::Numpy | Lang::Fortran => (format!("{}**{k}", self.text(b, ATOM)), POW),
            Lang::Matlab => {
                // `3.14.^2` would read as `3.14.` then `^`: parenthesise a literal base
                let x = self.text(b, ATOM);
                let x = if x.starts_with(|c: char| c.is_ascii_digit()) { format!("({x})") } else { x };
                (format!("{x}.^{k}"), POW)
            }
            Lang::Julia => (format!("{}^{k}", self.text(b, ATOM)), POW),
        }
    }

    fn times(&self) -> &'static str {
        if self.lang == Lang::Matlab { " .* " } else { "*" }
    }

    fn divide(&self) -> &'static str {
        if self.lang == Lang::Matlab { " ./ " } else { "/" }
    }

    fn text(&self, e: ExprId, ctx: u8) -> String {
        let g = self.graph;
        match g.node(e) {
            Node::Add(ts) => {
                let mut s = String::new();
                for (i, &t) in ts.iter().enumerate() {
                    let (neg, body) = self.signed(t);
                    match (i, neg) {
                        (0, true) => s.push('-'),
                        (0, false) => {}
                        (_, true) => s.push_str(" - "),
                        (_, false) => s.push_str(" + "),
                    }
                    s.push_str(&body);
                }
                wrap(s, ADD, ctx)
            }
            Node::Num(_) | Node::Mul(_) => {
                let (neg, body) = self.signed(e);
                if neg {
                    // unary minus binds like a sum term: parenthesise in any tighter context
                    wrap(format!("-{body}"), ADD, ctx)
                } else {
                    let prec = match g.node(e) {
                        Node::Num(n) => self.number(*n).1,
                        _ => MUL,
                    };
                    wrap(body, prec, ctx)
                }
            }
            Node::Pi => self.float(std::f64::consts::PI),
            Node::Sym(s) => self.names.get(s).cloned().unwrap_or_else(|| g.symbol_info(*s).name.clone()),
            Node::Pow(b, k) if *k > 0 => {
                let (s, p) = self.power(*b, k.unsigned_abs());
                wrap(s, p, ctx)
            }
            Node::Pow(b, k) => {
                let (d, p) = self.power(*b, k.unsigned_abs());
                let d = wrap(d, p, POW);
                wrap(format!("{}{}{d}", self.float(1.0), self.divide()), MUL, ctx)
            }
            Node::Sin(x) => self.call("sin", &[*x]),
            Node::Cos(x) => self.call("cos", &[*x]),
            Node::Sqrt(x) => self.call("sqrt", &[*x]),
            Node::Atan2(y, x) => self.call("atan2", &[*y, *x]),
            Node::Sign(x) => self.sign(*x),
        }
    }

    /// `(negative, text of the absolute value)` of a term; the text has precedence ≥ MUL
    /// (a product, quotient or atom) and no leading sign.
    fn signed(&self, e: ExprId) -> (bool, String) {
        let g = self.graph;
        match g.node(e) {
            Node::Num(n) => {
                let neg = n.is_negative();
                (neg, self.number(if neg { -*n } else { *n }).0)
            }
            Node::Mul(fs) => {
                let (coeff, factors) = match g.node(fs[0]) {
                    Node::Num(c) => (*c, &fs[1..]),
                    _ => (Number::ONE, &fs[..]),
                };
                let neg = coeff.is_negative();
                let c = if neg { -coeff } else { coeff };
                let mut num: Vec<String> = Vec::new();
                let mut den: Vec<(String, u8)> = Vec::new();
                match c {
                    // a power of two divides exactly (`x/2.0`); any other denominator stays in
                    // the constant, `(5173.0/100000.0)*x`, which the compiler folds to the
                    // correctly rounded p/q that `evaluate` multiplies by (`5173.0*x/100000.0`
                    // would round twice and divide at run time)
                    Number::Rat(p, q) if q != 1 && (q as u64).is_power_of_two() => {
                        if p != 1 {
                            num.push(self.float(p as f64));
                        }
                        den.push((self.float(q as f64), ATOM));
                    }
                    Number::Rat(p, 1) => {
                        if p != 1 {
                            num.push(self.float(p as f64));
                        }
                    }
                    Number::Rat(p, q) => {
                        num.push(format!("({}{}{})", self.float(p as f64), self.divide(), self.float(q as f64)))
                    }
                    Number::Float(x) => num.push(self.float(x)),
                }
                for &f in factors {
                    match g.node(f) {
                        Node::Pow(b, k) if *k < 0 => den.push(self.power(*b, k.unsigned_abs())),
                        _ => num.push(self.text(f, MUL)),
                    }
                }
                let mut s = if num.is_empty() { self.float(1.0) } else { num.join(self.times()) };
                match den.len() {
                    0 => {}
                    1 => {
                        let (d, p) = den.pop().expect("one divisor");
                        s.push_str(self.divide());
                        s.push_str(&wrap(d, p, POW));
                    }
                    _ => {
                        let inner: Vec<String> = den.into_iter().map(|(d, p)| wrap(d, p, MUL)).collect();
                        s.push_str(self.divide());
                        s.push('(');
                        s.push_str(&inner.join(self.times()));
                        s.push(')');
                    }
                }
                (neg, s)
            }
            _ => (false, self.text(e, MUL)),
        }
    }
}
