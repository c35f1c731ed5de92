//! The `LIMITS` table of a controller module: per joint (in the order of `State`), the lower
//! and upper position limits, the velocity limit (the largest |q̇j|) and the effort limit (the
//! largest |Γj|), in SI (rad or m, rad/s or m/s, N·m or N).
//!
//! A limit the spec does not give is no limit: −∞ for `lower`, +∞ for the others, so that the
//! tests `lower <= q && q <= upper`, `|qp| <= velocity` and `|tau| <= effort` hold. A limit the
//! spec gives through a parameter without a value is NaN: every comparison with it is false, so
//! a check on it fails until the caller knows the value. These are the only non-finite
//! constants a generated module holds; the model's own expressions never have one.

use super::Joint;
use crate::defaults;

/// The limits of one joint, in SI; see the [module documentation](self).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// The lower position limit of qj (rad or m), −∞ when there is none.
    pub lower: f64,
    /// The upper position limit of qj (rad or m), +∞ when there is none.
    pub upper: f64,
    /// The largest |q̇j| (rad/s or m/s), +∞ when there is none.
    pub velocity: f64,
    /// The largest |Γj| (N·m or N), +∞ when there is none.
    pub effort: f64,
}

impl Limits {
    /// No limit at all.
    pub const NONE: Limits =
        Limits { lower: f64::NEG_INFINITY, upper: f64::INFINITY, velocity: f64::INFINITY, effort: f64::INFINITY };

    /// The field names, in the order of [`Limits::values`].
    pub const FIELDS: [&'static str; 4] = ["lower", "upper", "velocity", "effort"];

    /// lower, upper, velocity, effort.
    pub fn values(&self) -> [f64; 4] {
        [self.lower, self.upper, self.velocity, self.effort]
    }
}

impl Default for Limits {
    fn default() -> Limits {
        Limits::NONE
    }
}

/// A limit as a literal: the shortest round-trip decimal, or the language's infinity or NaN.
fn literal(x: f64, infinity: &str, nan: &str) -> String {
    if x.is_nan() {
        nan.to_string()
    } else if x.is_infinite() {
        if x > 0.0 { infinity.to_string() } else { format!("-{infinity}") }
    } else {
        defaults::literal(x)
    }
}

/// What the documentation of a `LIMITS` table says, one line each.
const DOC: [&str; 3] = [
    "The joint limits, by joint (the order of the state arrays), in SI: lower and upper positions (rad or m),",
    "velocity (largest |qp|, rad/s or m/s) and effort (largest |torque|, N*m or N). No limit: -infinity for",
    "lower, +infinity for the others; a limit given by a parameter without a value: NaN (every check fails).",
];

/// The joints' names for a comment: `t1, t2, r3`.
fn joint_names(joints: &[Joint]) -> String {
    joints.iter().map(|j| j.q.as_str()).collect::<Vec<_>>().join(", ")
}

/// The Rust items: `struct Limits` and `pub const LIMITS: [Limits; N]`.
pub(super) fn rust(joints: &[Joint]) -> String {
    let mut s = String::new();
    for line in DOC {
        s.push_str(&format!("/// {line}\n"));
    }
    s.push_str("#[derive(Clone, Copy, Debug, PartialEq)]\npub struct Limits {\n");
    for field in Limits::FIELDS {
        s.push_str(&format!("    pub {field}: f64,\n"));
    }
    s.push_str("}\n\n");
    s.push_str(&format!("/// The limits of {}.\npub const LIMITS: [Limits; N] = [\n", joint_names(joints)));
    for joint in joints {
        let cells: Vec<String> = Limits::FIELDS
            .iter()
            .zip(joint.limits.values())
            .map(|(field, x)| format!("{field}: {}", literal(x, "f64::INFINITY", "f64::NAN")))
            .collect();
        s.push_str(&format!("    Limits {{ {} }},\n", cells.join(", ")));
    }
    s.push_str("];\n\n");
    s
}

/// The C declarations of the header: the struct `{base}_limits` and `extern const
/// {base}_limits {UPPER}_LIMITS[{nn}]` (`nn` the macro of the number of joints).
pub(super) fn c_header(base: &str, upper: &str, nn: &str) -> String {
    let mut h = String::from("/*\n");
    for line in DOC {
        h.push_str(&format!(" * {line}\n"));
    }
    h.push_str(" */\ntypedef struct {\n");
    for field in Limits::FIELDS {
        h.push_str(&format!("    double {field};\n"));
    }
    h.push_str(&format!("}} {base}_limits;\n\nextern const {base}_limits {upper}_LIMITS[{nn}];\n\n"));
    h
}

/// The C definition of `{UPPER}_LIMITS` (`INFINITY` and `NAN` of `<math.h>`). C has no empty
/// array: a law without joints gets one entry of no limits.
pub(super) fn c_source(base: &str, upper: &str, nn: &str, joints: &[Joint]) -> String {
    let rows: Vec<Limits> =
        if joints.is_empty() { vec![Limits::NONE] } else { joints.iter().map(|j| j.limits).collect() };
    let mut s =
        format!("/* The limits of {}. */\nconst {base}_limits {upper}_LIMITS[{nn}] = {{\n", joint_names(joints));
    for row in rows {
        let cells: Vec<String> = row.values().iter().map(|&x| literal(x, "INFINITY", "NAN")).collect();
        s.push_str(&format!("    {{{}}},\n", cells.join(", ")));
    }
    s.push_str("};\n\n");
    s
}

/// The Python items: a frozen dataclass `Limits` and the tuple `LIMITS` (after the
/// `dataclass` import).
pub(super) fn python(joints: &[Joint]) -> String {
    let mut s = String::from("\n\n@dataclass(frozen=True)\nclass Limits:\n    \"\"\"");
    s.push_str(&DOC.join("\n    "));
    s.push_str("\n    \"\"\"\n\n");
    for field in Limits::FIELDS {
        s.push_str(&format!("    {field}: float\n"));
    }
    s.push_str(&format!("\n\n# The limits of {}.\nLIMITS = (\n", joint_names(joints)));
    for joint in joints {
        let cells: Vec<String> = Limits::FIELDS
            .iter()
            .zip(joint.limits.values())
            .map(|(field, x)| format!("{field}={}", literal(x, "math.inf", "math.nan")))
            .collect();
        s.push_str(&format!("    Limits({}),\n", cells.join(", ")));
    }
    s.push_str(")\n");
    s
}
