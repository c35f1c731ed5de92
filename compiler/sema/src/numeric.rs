//! What a value may be (docs/language.md, "Values"): every number of a description is finite
//! and what was written. Checked on the syntax tree, so that each error has the span of the
//! literal or subexpression at fault:
//!
//! - E0203: a literal that overflows to infinity (`1e400`);
//! - E0204: a nonzero literal or result that underflows to 0 (`1e-400`, `10^-400`);
//! - E0205: a division by zero (`pi / 0`, `0^-1`, `1 / (a - a)`);
//! - E0206: a function outside its domain (`sqrt(-1)`, `tan(pi / 2)`);
//! - E0207: an operation on finite values whose result overflows (`10^400`, `1e200 * 1e200`).
//!
//! A parameter with a numeric value takes it; a symbol without one (a symbolic parameter, a
//! joint variable) takes two generic values, and a defect is reported only when it holds at
//! both (`1 / (a - a)` divides by zero whatever `a` is; `1 / a` is not decided). A defect is
//! reported where it arises: an operation on a value already at fault reports nothing more.

use std::collections::HashMap;

use robotc_ir::Param;
use robotc_syntax::ast::{self, BinOp, ExprKind};
use robotc_syntax::{Diagnostic, Span};

use crate::units::parse_unit;

/// The numeric values of the parameters that have one, in SI (a parameter defined from others
/// through them); the others are absent.
pub(crate) fn param_values(params: &[Param]) -> HashMap<String, f64> {
    robotc_ir::param_values(params).into_iter().map(|(name, v)| (name.to_string(), v)).collect()
}

/// The value of a subexpression at the two assignments of the symbols without a value.
#[derive(Clone, Copy)]
struct Value {
    a: f64,
    b: f64,
    /// No symbol without a value: `a == b` is the value.
    decided: bool,
}

impl Value {
    fn exact(x: f64) -> Value {
        Value { a: x, b: x, decided: true }
    }

    /// A value already at fault (reported, or not a number the language has): nothing built on
    /// it is reported again.
    const FAULT: Value = Value { a: f64::NAN, b: f64::NAN, decided: true };

    fn finite(self) -> bool {
        self.a.is_finite() && self.b.is_finite()
    }

    fn map2(self, o: Value, f: impl Fn(f64, f64) -> f64) -> Value {
        Value { a: f(self.a, o.a), b: f(self.b, o.b), decided: self.decided && o.decided }
    }

    /// `defect` holds for the value: at its value if decided, at both assignments otherwise.
    fn holds(self, defect: impl Fn(f64) -> bool) -> bool {
        defect(self.a) && (self.decided || defect(self.b))
    }
}

/// A generic value for a symbol without one, in [0.35, 1.35), from its name and a seed.
fn generic(name: &str, seed: u64) -> f64 {
    let mut h: u64 = 0xcbf29ce484222325 ^ seed;
    for b in name.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    0.35 + (h >> 11) as f64 / (1u64 << 53) as f64
}

/// Nonzero and rounded to 0 or below the normal range of a double.
fn underflows(written: f64, value: f64) -> bool {
    written != 0.0 && (value == 0.0 || value.is_subnormal())
}

/// Checks the values of `e` (see the module docs); `values` are the numeric values of the
/// parameters ([`param_values`]).
pub(crate) fn check(e: &ast::Expr, values: &HashMap<String, f64>, out: &mut Vec<Diagnostic>) {
    Checker { values, out }.value(e);
}

struct Checker<'a> {
    values: &'a HashMap<String, f64>,
    out: &'a mut Vec<Diagnostic>,
}

impl Checker<'_> {
    fn report(&mut self, code: &'static str, span: Span, message: String, hint: &str) -> Value {
        self.out.push(Diagnostic::error(code, span, message).with_hint(hint.to_string()));
        Value::FAULT
    }

    /// Reports E0207 (or E0204) when an operation on finite values overflows (underflows).
    fn result(&mut self, operands: &[Value], v: Value, span: &Span, nonzero: bool) -> Value {
        if !operands.iter().all(|o| o.finite()) {
            return v;
        }
        if v.holds(|x| x.is_infinite()) {
            return self.report(
                "E0207",
                span.clone(),
                format!(
                    "overflow: this value is {}inf (a double ends near ±1.8e308)",
                    if v.a > 0.0 { "+" } else { "-" }
                ),
                "a value of a description is a finite number: check the exponents and the units",
            );
        }
        if nonzero && v.holds(|x| x == 0.0 || x.is_subnormal()) {
            return self.report(
                "E0204",
                span.clone(),
                format!(
                    "underflow: this nonzero value rounds to {} (the smallest normal double is about 2.2e-308)",
                    v.a
                ),
                "write 0 if zero is meant, else check the exponents and the units",
            );
        }
        v
    }

    fn value(&mut self, e: &ast::Expr) -> Value {
        match &e.kind {
            ExprKind::Number { text, unit } => self.literal(e, text, unit.as_ref()),
            ExprKind::Ident(name) if name == "pi" => Value::exact(std::f64::consts::PI),
            ExprKind::Ident(name) => match self.values.get(name) {
                Some(&v) => Value::exact(v),
                None => Value { a: generic(name, 0), b: generic(name, 0x9E3779B97F4A7C15), decided: false },
            },
            ExprKind::Paren(x) => self.value(x),
            ExprKind::Neg(x) => {
                let v = self.value(x);
                Value { a: -v.a, b: -v.b, decided: v.decided }
            }
            ExprKind::Binary(BinOp::Pow, base, exponent) => {
                let b = self.value(base);
                let Some(k) = integer_exponent(exponent) else { return Value::FAULT };
                if k < 0 && b.finite() && b.holds(|x| x == 0.0) {
                    let hint = "a negative power divides by its base: check the base, or make the exponent ≥ 0";
                    return self.division_by_zero(e, base, "a negative power of zero", hint);
                }
                let nonzero = b.holds(|x| x != 0.0);
                self.result(&[b], Value { a: b.a.powi(k), b: b.b.powi(k), decided: b.decided }, &e.span, nonzero)
            }
            ExprKind::Binary(op, x, y) => {
                let (p, q) = (self.value(x), self.value(y));
                let nonzero = p.holds(|v| v != 0.0) && q.holds(|v| v != 0.0);
                match op {
                    BinOp::Add => self.result(&[p, q], p.map2(q, |a, b| a + b), &e.span, false),
                    BinOp::Sub => self.result(&[p, q], p.map2(q, |a, b| a - b), &e.span, false),
                    BinOp::Mul => self.result(&[p, q], p.map2(q, |a, b| a * b), &e.span, nonzero),
                    BinOp::Div if p.finite() && q.finite() && q.holds(|v| v == 0.0) => {
                        let what = if q.decided {
                            "the divisor is zero"
                        } else {
                            "the divisor is identically zero (whatever the values of its symbols)"
                        };
                        self.division_by_zero(
                            e,
                            y,
                            what,
                            "a value of a description is a finite number: check the divisor",
                        )
                    }
                    BinOp::Div => self.result(&[p, q], p.map2(q, |a, b| a / b), &e.span, nonzero),
                    BinOp::Pow => unreachable!("matched above"),
                }
            }
            ExprKind::Call(f, args) => {
                let values: Vec<Value> = args.iter().map(|a| self.value(a)).collect();
                let [x] = values[..] else { return Value::FAULT };
                if !x.finite() {
                    return Value::FAULT;
                }
                let apply = |g: fn(f64) -> f64| Value { a: g(x.a), b: g(x.b), decided: x.decided };
                match f.text.as_str() {
                    "sin" => apply(f64::sin),
                    "cos" => apply(f64::cos),
                    // cos within a few rounding errors of 0: an odd multiple of π/2 as written
                    "tan" if x.holds(|v| v.cos().abs() <= 4.0 * f64::EPSILON * v.abs().max(1.0)) => self.report(
                        "E0206",
                        e.span.clone(),
                        format!("`tan` of an odd multiple of π/2 is infinite (its argument is {})", x.a),
                        "the tangent is defined away from π/2 + kπ: check the angle",
                    ),
                    "tan" => apply(f64::tan),
                    "sqrt" if x.holds(|v| v < 0.0) => self.report(
                        "E0206",
                        e.span.clone(),
                        format!("`sqrt` of a negative number ({}) is not a real number", x.a),
                        "the square root takes a value ≥ 0",
                    ),
                    "sqrt" => apply(f64::sqrt),
                    _ => Value::FAULT,
                }
            }
        }
    }

    fn literal(&mut self, e: &ast::Expr, text: &str, unit: Option<&ast::Unit>) -> Value {
        let Ok(written) = text.parse::<f64>() else { return Value::FAULT };
        if written.is_infinite() {
            return self.report(
                "E0203",
                e.span.clone(),
                format!("number `{text}` is out of range: it overflows to infinity (a double ends near 1.8e308)"),
                "check the exponent",
            );
        }
        let digits_nonzero =
            text.split(['e', 'E']).next().is_some_and(|m| m.bytes().any(|b| (b'1'..=b'9').contains(&b)));
        if digits_nonzero && underflows(1.0, written) {
            return self.report(
                "E0204",
                e.span.clone(),
                format!(
                    "number `{text}` is out of range: it underflows to {} (the smallest normal double is about 2.2e-308)",
                    if written == 0.0 { "0" } else { "a subnormal number, without full precision" }
                ),
                "write 0 if zero is meant, else check the exponent",
            );
        }
        let factor = unit.and_then(|u| parse_unit(&u.text)).and_then(|u| u.factor.const_value()).unwrap_or(1.0);
        let v = Value::exact(written * factor);
        self.result(&[Value::exact(written), Value::exact(factor)], v, &e.span, written != 0.0)
    }

    fn division_by_zero(&mut self, e: &ast::Expr, divisor: &ast::Expr, what: &str, hint: &str) -> Value {
        self.out.push(
            Diagnostic::error("E0205", e.span.clone(), format!("division by zero: {what}"))
                .with_label(divisor.span.clone(), "zero")
                .with_hint(hint.to_string()),
        );
        Value::FAULT
    }
}

/// The integer exponent of `^` as the lowering reads it (E0105 otherwise, reported there).
fn integer_exponent(e: &ast::Expr) -> Option<i32> {
    match &e.kind {
        ExprKind::Number { text, unit: None } => text.parse().ok(),
        ExprKind::Neg(x) => integer_exponent(x).map(|n: i32| -n),
        ExprKind::Paren(x) => integer_exponent(x),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use robotc_syntax::ast::Item;

    use crate::{JointTypeDef, analyze_robot};

    /// The value codes (E02xx from E0203) reported for a robot whose joint `j2` has the field
    /// `field`, after `params`.
    fn codes(params: &str, field: &str) -> Vec<&'static str> {
        let text =
            format!("robot R {{\n{params}\n joint j1 revolute on base\n joint j2 revolute on j1 {{ {field} }}\n}}\n");
        let (file, syntax) = robotc_syntax::parse(&text);
        assert!(syntax.is_empty(), "{text}: {syntax:?}");
        let Some(Item::Robot(robot)) = file.items.first() else { panic!("a robot") };
        let types: HashMap<String, JointTypeDef> = HashMap::new();
        let analysis = analyze_robot(robot, &types);
        analysis.diagnostics.iter().map(|d| d.code).filter(|c| ("E0203"..="E0207").contains(c)).collect()
    }

    #[test]
    fn faults_are_reported_once_where_they_arise() {
        let cases: &[(&str, &str, &[&str])] = &[
            ("", "d = 1 m / 0", &["E0205"]),
            ("param a = 0 m", "d = 1 m^2 / a", &["E0205"]),
            ("param a", "d = 1 m^2 / (a - a)", &["E0205"]),
            ("", "alpha = t2 / (t2 - t2)", &["E0205"]),
            ("param a", "d = a^-1 * (0 m)^-3 * 1 m^4", &["E0205"]),
            ("", "alpha = tan(5 * pi / 2)", &["E0206"]),
            ("", "alpha = tan(90 deg)", &["E0206"]),
            ("", "d = sqrt(-4 m^2)", &["E0206"]),
            ("", "d = 1e400 m", &["E0203"]),
            ("", "d = 1e-400 m", &["E0204"]),
            ("", "d = 1e-200 m * 1e-200", &["E0204"]),
            ("", "d = 1e308 m * 10", &["E0207"]),
            ("param big = 1e300 m", "d = big * big / 1 m", &["E0207"]),
            // one report at the source, none where the value is used
            ("param h = 1 m / 0", "d = h + 2 * h", &["E0205"]),
            ("", "d = 1 m / 0 + sqrt(1 m^2 / 0)", &["E0205", "E0205"]),
        ];
        for (params, field, want) in cases {
            assert_eq!(codes(params, field), *want, "{params} / {field}");
        }
    }

    #[test]
    fn values_that_are_finite_or_undecided_pass() {
        for (params, field) in [
            ("param a", "d = 1 m^2 / a"),
            ("param a", "d = sqrt(a * 1 m)"),
            ("", "alpha = tan(pi / 4)"),
            ("", "alpha = tan(t2)"),
            ("", "d = sqrt(0 m^2)"),
            ("", "d = 0 m / 7"),
            ("param a = 2 m", "d = sqrt(a * a - 4 m^2)"),
            ("", "d = 1.7e308 m"),
            ("", "d = 2.3e-308 m"),
            ("", "d = 0.0 m"),
            ("", "d = 2^1000 m / 2^1000"),
            ("param a", "d = 1 m^2 / (a - 1 m)"),
        ] {
            assert_eq!(codes(params, field), Vec::<&str>::new(), "{params} / {field}");
        }
    }

    /// Parameter values resolve through each other, in any order of declaration.
    #[test]
    fn parameter_values_resolve_through_definitions() {
        let (file, _) =
            robotc_syntax::parse("robot R {\n param c = b * 2\n param b = a + 1\n param a = 3\n param s\n}\n");
        let Some(Item::Robot(robot)) = file.items.first() else { panic!("a robot") };
        let types: HashMap<String, JointTypeDef> = HashMap::new();
        let params = analyze_robot(robot, &types).robot.params;
        let values = super::param_values(&params);
        assert_eq!((values["a"], values["b"], values["c"]), (3.0, 4.0, 8.0));
        assert!(!values.contains_key("s"));
    }
}
