//! Numbers and fields as `.symo` text: lengths in m, angles exact in degrees at multiples of
//! π/2 (after snapping) and in rad otherwise, every number in Rust's shortest round-trip form.

use super::kk::{Kk, quarter_turns};
use crate::model::{Geometry, Pose, Shape};

/// A number as the lexer reads it back to the same double. A result of arithmetic within
/// 4 ulps of a 15-digit decimal is written as that decimal (`0.425`, not `0.42500000000000004`).
pub fn number(x: f64) -> String {
    let short: f64 = format!("{x:.14e}").parse().unwrap_or(x);
    let x = if (short - x).abs() <= 4.0 * f64::EPSILON * x.abs() { short } else { x };
    if x != 0.0 && (x.abs() < 1e-4 || x.abs() >= 1e16) { format!("{x:e}") } else { format!("{x}") }
}

pub fn length(x: f64) -> String {
    if x == 0.0 { "0".into() } else { format!("{} m", number(x)) }
}

pub fn angle(a: f64) -> String {
    match quarter_turns(a) {
        Some(0) => "0".into(),
        Some(k) => format!("{} deg", 90 * k),
        None => format!("{} rad", number(a)),
    }
}

/// `var + value` or `var - value` (the value formatted by `f`); empty for 0, where the field
/// is left out (θ or r is then the variable, the default).
pub fn offset(var: &str, value: f64, f: fn(f64) -> String) -> String {
    if value == 0.0 {
        String::new()
    } else if value < 0.0 {
        format!("{var} - {}", f(-value))
    } else {
        format!("{var} + {}", f(value))
    }
}

/// The fields of a frame, `theta` and `r` as given (constants or `var ± offset`).
pub fn geometric_fields(k: &Kk, theta: Option<String>, r: Option<String>) -> Vec<String> {
    let mut out = Vec::new();
    for (name, value) in [("gamma", angle(k.gamma)), ("b", length(k.b)), ("alpha", angle(k.alpha)), ("d", length(k.d))]
    {
        if value != "0" {
            out.push(format!("{name} = {value}"));
        }
    }
    for (name, value) in [("theta", theta.unwrap_or_else(|| angle(k.theta))), ("r", r.unwrap_or_else(|| length(k.r)))] {
        if value != "0" && !value.is_empty() {
            out.push(format!("{name} = {value}"));
        }
    }
    out
}

/// A field block ` { a, b }`, or nothing without fields.
pub fn block(fields: &[String]) -> String {
    if fields.is_empty() { String::new() } else { format!(" {{ {} }}", fields.join(", ")) }
}

/// `// urdf visual: …` for a visual or collision shape, with its origin in the URDF link frame.
pub fn shape_comment(what: &str, shape: &Shape) -> String {
    let geometry = match &shape.geometry {
        Geometry::Box { size } => format!("box size {}", triple(size)),
        Geometry::Cylinder { radius, length } => {
            format!("cylinder radius {} length {}", number(*radius), number(*length))
        }
        Geometry::Sphere { radius } => format!("sphere radius {}", number(*radius)),
        Geometry::Mesh { filename, scale } => format!("mesh {filename} scale {}", triple(scale)),
    };
    let name = shape.name.as_ref().map(|n| format!(" `{n}`")).unwrap_or_default();
    format!("// urdf {what}{name}: {geometry}, origin {}", pose(&shape.origin))
}

fn pose(p: &Pose) -> String {
    format!("xyz {} rpy {}", triple(&p.xyz), triple(&p.rpy))
}

fn triple(v: &[f64; 3]) -> String {
    v.iter().map(|x| number(*x)).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back() {
        for x in [0.425, -0.39225, 0.1 + 0.2, 1.5e-7, 2.0_f64.sqrt(), 1e300, 0.089159] {
            let back: f64 = number(x).parse().unwrap();
            assert!((back - x).abs() <= 4.0 * f64::EPSILON * x.abs(), "{x} {}", number(x));
        }
        assert_eq!(number(0.1 + 0.2), "0.3");
        assert_eq!(number(2.0_f64.sqrt()), format!("{}", 2.0_f64.sqrt()));
        assert_eq!(angle(-std::f64::consts::FRAC_PI_2), "-90 deg");
        assert_eq!(angle(0.5), "0.5 rad");
        assert_eq!(offset("t3", -0.5, angle), "t3 - 0.5 rad");
    }
}
