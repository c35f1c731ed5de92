//! Units of numeric literals and the dimensions of fields.

use robotc_ir::{Expr, Number};
use std::ops::{Div, Mul};

/// A physical dimension as exponents of length, mass and time. Angles are dimensionless
/// (radians); `is_angle` only records that a literal was written in `rad` or `deg`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dim {
    pub l: i8,
    pub m: i8,
    pub t: i8,
}

impl Dim {
    pub const NONE: Dim = Dim { l: 0, m: 0, t: 0 };
    pub const LENGTH: Dim = Dim { l: 1, m: 0, t: 0 };
    pub const MASS: Dim = Dim { l: 0, m: 1, t: 0 };
    pub const FIRST_MOMENT: Dim = Dim { l: 1, m: 1, t: 0 };
    pub const INERTIA: Dim = Dim { l: 2, m: 1, t: 0 };
    pub const ACCELERATION: Dim = Dim { l: 1, m: 0, t: -2 };
    pub const VELOCITY: Dim = Dim { l: 1, m: 0, t: -1 };
    pub const RATE: Dim = Dim { l: 0, m: 0, t: -1 };
    pub const ANGULAR_ACCELERATION: Dim = Dim { l: 0, m: 0, t: -2 };
    pub const FORCE: Dim = Dim { l: 1, m: 1, t: -2 };
    pub const TORQUE: Dim = Dim { l: 2, m: 1, t: -2 };

    pub fn mul(self, o: Dim) -> Dim {
        Dim { l: self.l + o.l, m: self.m + o.m, t: self.t + o.t }
    }

    pub fn div(self, o: Dim) -> Dim {
        Dim { l: self.l - o.l, m: self.m - o.m, t: self.t - o.t }
    }

    pub fn pow(self, e: i32) -> Dim {
        let e = e.clamp(-8, 8) as i8;
        Dim { l: self.l.saturating_mul(e), m: self.m.saturating_mul(e), t: self.t.saturating_mul(e) }
    }

    /// A name for messages: "a length", "an angle or a number", "kg·m²".
    pub fn describe(self) -> String {
        match self {
            Dim::NONE => "an angle or a plain number".into(),
            Dim::LENGTH => "a length (m)".into(),
            Dim::MASS => "a mass (kg)".into(),
            Dim::FIRST_MOMENT => "a first moment (kg·m)".into(),
            Dim::INERTIA => "an inertia (kg·m²)".into(),
            Dim::ACCELERATION => "an acceleration (m/s²)".into(),
            Dim::VELOCITY => "a velocity (m/s)".into(),
            Dim::RATE => "an angular velocity (rad/s)".into(),
            Dim::ANGULAR_ACCELERATION => "an angular acceleration (rad/s²)".into(),
            Dim::FORCE => "a force (N)".into(),
            Dim::TORQUE => "a torque (N·m)".into(),
            d => {
                let mut parts = Vec::new();
                for (sym, e) in [("kg", d.m), ("m", d.l), ("s", d.t)] {
                    match e {
                        0 => {}
                        1 => parts.push(sym.to_string()),
                        e => parts.push(format!("{sym}^{e}")),
                    }
                }
                format!("a quantity in {}", parts.join("·"))
            }
        }
    }

    /// The unit to suggest in a hint.
    pub fn suggested_unit(self) -> &'static str {
        match self {
            Dim::LENGTH => "m",
            Dim::MASS => "kg",
            Dim::FIRST_MOMENT => "kg*m",
            Dim::INERTIA => "kg*m^2",
            Dim::ACCELERATION => "m/s^2",
            Dim::VELOCITY => "m/s",
            Dim::RATE => "rad/s",
            Dim::FORCE => "N",
            Dim::TORQUE => "N*m",
            _ => "",
        }
    }
}

/// A parsed unit: the factor to SI and the dimension.
pub struct UnitInfo {
    /// The SI value of one unit, exact.
    pub factor: Expr,
    pub dim: Dim,
}

fn base_unit(name: &str) -> Option<(Expr, Dim)> {
    let n = |num: i64, den: i64| Expr::num(Number::rational(num as i128, den as i128));
    Some(match name {
        "m" => (n(1, 1), Dim::LENGTH),
        "mm" => (n(1, 1000), Dim::LENGTH),
        "cm" => (n(1, 100), Dim::LENGTH),
        "rad" => (n(1, 1), Dim::NONE),
        "deg" => (Expr::Pi(Number::rational(1, 180)), Dim::NONE),
        "kg" => (n(1, 1), Dim::MASS),
        "g" => (n(1, 1000), Dim::MASS),
        "s" => (n(1, 1), Dim { l: 0, m: 0, t: 1 }),
        "N" => (n(1, 1), Dim::FORCE),
        _ => return None,
    })
}

/// Parses a unit as normalised by the parser: factors joined by `*` and `/`, each with an
/// optional `^n` (`kg*m^2`, `m/s^2`, `N*m/rad`).
pub fn parse_unit(text: &str) -> Option<UnitInfo> {
    let mut factor = Expr::one();
    let mut dim = Dim::NONE;
    let mut rest = text;
    let mut op = '*';
    loop {
        let end = rest.find(['*', '/']).unwrap_or(rest.len());
        let (part, tail) = rest.split_at(end);
        let (name, exp) = match part.split_once('^') {
            Some((name, exp)) => (name, exp.parse::<i32>().ok()?),
            None => (part, 1),
        };
        let (f, d) = base_unit(name)?;
        let (f, d) = (f.pow(exp), d.pow(exp));
        if op == '*' {
            factor = factor.mul(f);
            dim = dim.mul(d);
        } else {
            factor = factor.div(f);
            dim = dim.div(d);
        }
        if tail.is_empty() {
            break;
        }
        op = tail.chars().next()?;
        rest = &tail[1..];
    }
    Some(UnitInfo { factor, dim })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_compound_units() {
        let u = parse_unit("kg*m^2").unwrap();
        assert_eq!(u.dim, Dim::INERTIA);
        let u = parse_unit("m/s^2").unwrap();
        assert_eq!(u.dim, Dim::ACCELERATION);
        let u = parse_unit("mm").unwrap();
        assert_eq!(u.factor, Expr::num(Number::rational(1, 1000)));
        let u = parse_unit("deg").unwrap();
        assert_eq!(u.factor, Expr::Pi(Number::rational(1, 180)));
        assert!(parse_unit("furlong").is_none());
    }

    #[test]
    fn parses_the_units_of_joint_limits() {
        assert_eq!(parse_unit("rad/s").unwrap().dim, Dim::RATE);
        let u = parse_unit("deg/s").unwrap();
        assert_eq!((u.dim, u.factor), (Dim::RATE, Expr::Pi(Number::rational(1, 180))));
        assert_eq!(parse_unit("m/s").unwrap().dim, Dim::VELOCITY);
        assert_eq!(parse_unit("N*m").unwrap().dim, Dim::TORQUE);
        assert_eq!(parse_unit("N").unwrap().dim, Dim::FORCE);
        assert_eq!(Dim::RATE.suggested_unit(), "rad/s");
    }
}
