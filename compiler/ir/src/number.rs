use std::fmt;
use std::ops::{Add, Div, Mul, Neg};

/// An exact rational when the literal allows it (decimal literals are rationals, so `30 deg`
/// is exactly π/6), a float otherwise.
#[derive(Clone, Copy, Debug)]
pub enum Number {
    Rational(i64, i64),
    Float(f64),
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.abs()
}

impl Number {
    pub const ZERO: Number = Number::Rational(0, 1);
    pub const ONE: Number = Number::Rational(1, 1);

    pub fn int(n: i64) -> Number {
        Number::Rational(n, 1)
    }

    /// A reduced rational, or a float when it does not fit in i64.
    pub fn rational(num: i128, den: i128) -> Number {
        if den == 0 {
            return Number::Float(num as f64 / 0.0);
        }
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Number::Rational(n, d),
            _ => Number::Float(n as f64 / d as f64),
        }
    }

    /// Parses a decimal literal (`12`, `0.45`, `.5`, `1e-3`) exactly when possible.
    pub fn parse_literal(text: &str) -> Option<Number> {
        let (mantissa, exponent) = match text.find(['e', 'E']) {
            Some(i) => (&text[..i], text[i + 1..].parse::<i32>().ok()?),
            None => (text, 0),
        };
        let (int_part, frac_part) = mantissa.split_once('.').unwrap_or((mantissa, ""));
        if !(int_part.bytes().chain(frac_part.bytes()).all(|b| b.is_ascii_digit())) {
            return None;
        }
        let digits = format!("{int_part}{frac_part}");
        let scale = exponent - frac_part.len() as i32;
        let exact = digits.parse::<i128>().ok().and_then(|n| {
            let p = 10i128.checked_pow(scale.unsigned_abs())?;
            if scale >= 0 { n.checked_mul(p).map(|n| Number::rational(n, 1)) } else { Some(Number::rational(n, p)) }
        });
        match exact {
            Some(n @ Number::Rational(..)) => Some(n),
            _ => text.parse::<f64>().ok().map(Number::Float),
        }
    }

    pub fn to_f64(self) -> f64 {
        match self {
            Number::Rational(n, d) => n as f64 / d as f64,
            Number::Float(x) => x,
        }
    }

    pub fn is_zero(self) -> bool {
        self.to_f64() == 0.0
    }

    pub fn is_one(self) -> bool {
        matches!(self, Number::Rational(1, 1)) || matches!(self, Number::Float(x) if x == 1.0)
    }

    pub fn is_integer(self) -> bool {
        match self {
            Number::Rational(_, d) => d == 1,
            Number::Float(x) => x.fract() == 0.0,
        }
    }

    pub fn is_negative(self) -> bool {
        self.to_f64() < 0.0
    }

    fn binary(
        self,
        other: Number,
        exact: impl Fn(i128, i128, i128, i128) -> Option<(i128, i128)>,
        float: impl Fn(f64, f64) -> f64,
    ) -> Number {
        if let (Number::Rational(a, b), Number::Rational(c, d)) = (self, other)
            && let Some((n, m)) = exact(a as i128, b as i128, c as i128, d as i128)
        {
            return Number::rational(n, m);
        }
        Number::Float(float(self.to_f64(), other.to_f64()))
    }

    /// An integer power, exact for rationals; by squaring (O(log |e|) products), so that a huge
    /// exponent (`1^2000000000`) costs what a small one does.
    pub fn powi(self, e: i32) -> Number {
        let mut base = if e < 0 { Number::ONE.div(self) } else { self };
        let (mut result, mut k) = (Number::ONE, e.unsigned_abs());
        while k > 0 {
            if k & 1 == 1 {
                result = result.mul(base);
            }
            k >>= 1;
            if k > 0 {
                base = base.mul(base);
            }
        }
        result
    }
}

impl std::ops::Add for Number {
    type Output = Number;

    fn add(self, o: Number) -> Number {
        self.binary(
            o,
            |a, b, c, d| Some((a.checked_mul(d)?.checked_add(c.checked_mul(b)?)?, b.checked_mul(d)?)),
            |x, y| x + y,
        )
    }
}

impl std::ops::Sub for Number {
    type Output = Number;

    fn sub(self, o: Number) -> Number {
        self.add(o.neg())
    }
}

impl std::ops::Mul for Number {
    type Output = Number;

    fn mul(self, o: Number) -> Number {
        self.binary(o, |a, b, c, d| Some((a.checked_mul(c)?, b.checked_mul(d)?)), |x, y| x * y)
    }
}

impl std::ops::Div for Number {
    type Output = Number;

    fn div(self, o: Number) -> Number {
        if o.is_zero() {
            return Number::Float(self.to_f64() / 0.0);
        }
        self.binary(o, |a, b, c, d| Some((a.checked_mul(d)?, b.checked_mul(c)?)), |x, y| x / y)
    }
}

impl std::ops::Neg for Number {
    type Output = Number;

    fn neg(self) -> Number {
        match self {
            Number::Rational(n, d) => Number::rational(-(n as i128), d as i128),
            Number::Float(x) => Number::Float(-x),
        }
    }
}

impl PartialEq for Number {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Number::Rational(a, b), Number::Rational(c, d)) => a == c && b == d,
            _ => self.to_f64() == other.to_f64(),
        }
    }
}

impl fmt::Display for Number {
    /// Decimal when the rational has a finite decimal expansion (`0.45`), `n/d` otherwise.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Number::Rational(n, 1) => write!(f, "{n}"),
            Number::Rational(n, d) => {
                let (mut rest, mut twos, mut fives) = (d, 0u32, 0u32);
                while rest % 2 == 0 {
                    rest /= 2;
                    twos += 1;
                }
                while rest % 5 == 0 {
                    rest /= 5;
                    fives += 1;
                }
                if rest == 1 && twos.max(fives) <= 18 {
                    let places = twos.max(fives);
                    let scaled = n as i128 * 10i128.pow(places) / d as i128;
                    let sign = if scaled < 0 { "-" } else { "" };
                    let abs = scaled.unsigned_abs();
                    let p = 10u128.pow(places);
                    write!(f, "{sign}{}.{:0width$}", abs / p, abs % p, width = places as usize)
                } else {
                    write!(f, "{n}/{d}")
                }
            }
            Number::Float(x) => write!(f, "{x}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ops::Div;

    #[test]
    fn literals_are_exact() {
        assert_eq!(Number::parse_literal("0.45"), Some(Number::Rational(9, 20)));
        assert_eq!(Number::parse_literal(".5"), Some(Number::Rational(1, 2)));
        assert_eq!(Number::parse_literal("1e-3"), Some(Number::Rational(1, 1000)));
        assert_eq!(Number::parse_literal("12"), Some(Number::int(12)));
        assert_eq!(Number::parse_literal("0.45").unwrap().to_string(), "0.45");
        assert_eq!(Number::rational(-1, 3).to_string(), "-1/3");
        assert_eq!(Number::rational(-1, 20).to_string(), "-0.05");
        assert_eq!(Number::parse_literal("30").unwrap().div(Number::int(180)), Number::Rational(1, 6));
    }

    /// Powers by squaring: exact while they fit, a float past it, and a huge exponent costs
    /// O(log e) products (sequential products took 2·10⁹ steps for the last two).
    #[test]
    fn powers() {
        assert_eq!(Number::rational(2, 3).powi(5), Number::Rational(32, 243));
        assert_eq!(Number::int(-3).powi(-3), Number::rational(-1, 27));
        assert_eq!(Number::int(10).powi(20).to_f64(), 1e20);
        assert_eq!(Number::int(7).powi(0), Number::ONE);
        assert_eq!(Number::ONE.powi(2_000_000_000), Number::ONE);
        assert_eq!(Number::int(-1).powi(-2_000_000_001), Number::int(-1));
        assert!(Number::int(2).powi(i32::MAX).to_f64().is_infinite());
        assert!(Number::ZERO.powi(-1).to_f64().is_infinite());
    }
}
