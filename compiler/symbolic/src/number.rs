//! Numeric constants: exact rationals `p/q` over `i64`, with an `f64` fallback.

use std::fmt;
use std::hash::{Hash, Hasher};

/// A numeric constant.
///
/// Canonical form: a rational has `q > 0` and `gcd(p, q) == 1`; a float is never 0 or ±1 (those
/// are rationals) and every NaN is the same NaN. Arithmetic stays exact while the results fit in `i64` and falls back to
/// `f64` when they do not (or when one operand already is a float).
#[derive(Clone, Copy, Debug)]
pub enum Number {
    /// The exact rational `p/q`.
    Rat(i64, i64),
    /// An inexact value.
    Float(f64),
}

impl PartialEq for Number {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Number::Rat(a, b), Number::Rat(c, d)) => a == c && b == d,
            (Number::Float(x), Number::Float(y)) => x.to_bits() == y.to_bits(),
            _ => false,
        }
    }
}

impl Eq for Number {}

impl Hash for Number {
    fn hash<H: Hasher>(&self, state: &mut H) {
        match self {
            Number::Rat(p, q) => {
                0u8.hash(state);
                p.hash(state);
                q.hash(state);
            }
            Number::Float(x) => {
                1u8.hash(state);
                x.to_bits().hash(state);
            }
        }
    }
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Number {
    /// Zero.
    pub const ZERO: Number = Number::Rat(0, 1);
    /// One.
    pub const ONE: Number = Number::Rat(1, 1);
    /// Minus one.
    pub const MINUS_ONE: Number = Number::Rat(-1, 1);

    /// The integer `n`.
    pub fn int(n: i64) -> Number {
        Number::Rat(n, 1)
    }

    /// The rational `p/q` reduced to canonical form; `q == 0` gives the float `p/0` (±∞ or NaN).
    pub fn rat(p: i64, q: i64) -> Number {
        Number::from_i128(p as i128, q as i128)
    }

    /// A float, canonicalised: exact `0.0`, `1.0` and `-1.0` become the rationals 0, 1 and −1
    /// (identities stay identities however they were computed), and every NaN is one NaN.
    pub fn float(x: f64) -> Number {
        if x == 0.0 {
            Number::ZERO
        } else if x == 1.0 {
            Number::ONE
        } else if x == -1.0 {
            Number::MINUS_ONE
        } else if x.is_nan() {
            Number::Float(f64::NAN)
        } else {
            Number::Float(x)
        }
    }

    fn from_i128(p: i128, q: i128) -> Number {
        if q == 0 {
            return Number::float(p as f64 / 0.0);
        }
        let g = gcd(p, q);
        let (mut p, mut q) = (p / g, q / g);
        if q < 0 {
            p = -p;
            q = -q;
        }
        match (i64::try_from(p), i64::try_from(q)) {
            (Ok(p), Ok(q)) => Number::Rat(p, q),
            _ => Number::float(p as f64 / q as f64),
        }
    }

    /// The value as `f64`.
    pub fn to_f64(self) -> f64 {
        match self {
            Number::Rat(p, q) => p as f64 / q as f64,
            Number::Float(x) => x,
        }
    }

    /// Whether the value is exactly zero.
    pub fn is_zero(self) -> bool {
        self.to_f64() == 0.0
    }

    /// Whether the value is exactly one.
    pub fn is_one(self) -> bool {
        self.to_f64() == 1.0
    }

    /// Whether the value is exactly minus one.
    pub fn is_minus_one(self) -> bool {
        self.to_f64() == -1.0
    }

    /// Whether the value is exactly ±1.
    pub fn is_unit(self) -> bool {
        self.is_one() || self.is_minus_one()
    }

    /// Whether the value is `< 0`.
    pub fn is_negative(self) -> bool {
        self.to_f64() < 0.0
    }

    /// `1 / self` (a float ±∞ for zero).
    pub fn recip(self) -> Number {
        match self {
            Number::Rat(p, q) => Number::from_i128(q as i128, p as i128),
            Number::Float(x) => Number::float(1.0 / x),
        }
    }

    /// `self^k`.
    ///
    /// By squaring: O(log |k|) products, so that `1^2000000000` costs what `1^2` does.
    pub fn powi(self, k: i64) -> Number {
        let positive = self.powu(k.unsigned_abs());
        if k < 0 { positive.recip() } else { positive }
    }

    fn powu(self, k: u64) -> Number {
        let (mut acc, mut base, mut e) = (Number::ONE, self, k);
        while e > 0 {
            if e & 1 == 1 {
                acc = acc * base;
            }
            e >>= 1;
            if e > 0 {
                base = base * base;
            }
            if matches!(acc, Number::Float(_)) || matches!(base, Number::Float(_)) {
                return Number::float(self.to_f64().powf(k as f64));
            }
        }
        acc
    }

    /// The exact square root when `self` is a rational square `(a/b)²`.
    pub fn exact_sqrt(self) -> Option<Number> {
        fn isqrt(n: i64) -> Option<i64> {
            if n < 0 {
                return None;
            }
            let r = (n as f64).sqrt() as i64;
            (r.saturating_sub(1)..=r + 1).find(|&x| x >= 0 && x.checked_mul(x) == Some(n))
        }
        match self {
            Number::Rat(p, q) => Some(Number::Rat(isqrt(p)?, isqrt(q)?)),
            Number::Float(_) => None,
        }
    }
}

impl std::ops::Add for Number {
    type Output = Number;
    /// Exact while the result fits, else a float.
    fn add(self, other: Number) -> Number {
        match (self, other) {
            (Number::Rat(a, b), Number::Rat(c, d)) => {
                let (a, b, c, d) = (a as i128, b as i128, c as i128, d as i128);
                Number::from_i128(a * d + c * b, b * d)
            }
            _ => Number::float(self.to_f64() + other.to_f64()),
        }
    }
}

impl std::ops::Mul for Number {
    type Output = Number;
    /// Exact while the result fits, else a float.
    fn mul(self, other: Number) -> Number {
        match (self, other) {
            (Number::Rat(a, b), Number::Rat(c, d)) => Number::from_i128(a as i128 * c as i128, b as i128 * d as i128),
            _ => Number::float(self.to_f64() * other.to_f64()),
        }
    }
}

impl std::ops::Neg for Number {
    type Output = Number;
    fn neg(self) -> Number {
        self * Number::MINUS_ONE
    }
}

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Number::Rat(p, 1) => write!(f, "{p}"),
            Number::Rat(p, q) => write!(f, "{p}/{q}"),
            Number::Float(x) => write!(f, "{x:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Number;

    /// Powers by squaring: exact while they fit, a float past it; a huge exponent costs
    /// O(log k) products (sequential products took 2·10⁹ steps for ±1).
    #[test]
    fn powers_of_huge_exponents() {
        assert_eq!(Number::ONE.powi(2_000_000_000), Number::ONE);
        assert_eq!(Number::MINUS_ONE.powi(-2_000_000_001), Number::MINUS_ONE);
        assert_eq!(Number::rat(-2, 3).powi(3), Number::rat(-8, 27));
        assert_eq!(Number::int(2).powi(62), Number::Rat(1 << 62, 1));
        assert_eq!(Number::int(2).powi(64), Number::Float(2f64.powi(64)));
        assert_eq!(Number::int(10).powi(i32::MAX as i64), Number::Float(f64::INFINITY));
        assert_eq!(Number::int(10).powi(i64::MIN), Number::ZERO);
    }
}
