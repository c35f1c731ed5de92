//! The fields each block accepts, with their dimensions: the one list the lowering checks
//! (E0104) and the IDE completes and documents.

use robotc_ir::{JointLimits, Sigma};

use crate::expr::Slot;
use crate::units::Dim;

/// The six geometric parameters, in the guide's order.
pub const GEOMETRIC_FIELDS: [&str; 6] = ["gamma", "b", "alpha", "d", "theta", "r"];

/// What to say of a Denavit–Hartenberg parameter name that is not a field of the
/// Khalil–Kleinfinger notation: the message's reason and the hint. Of DH's a, α, d, θ only `a` is
/// unknown here, and DH's `d` is another parameter: the guide's (1.1),
/// j-1Tj = Rot(x, αj) Trans(x, dj) Rot(z, θj) Trans(z, rj), names the distance along x(j-1) dj
/// and the one along zj rj.
pub fn denavit_hartenberg(name: &str) -> Option<(&'static str, &'static str)> {
    (name == "a").then_some((
        "in Khalil–Kleinfinger notation the DH length a is `d`",
        "write `d = …` for the distance between z(j-1) and zj along x(j-1); DH's d (along zj) is `r`",
    ))
}

/// The fields of a joint block besides the geometric ones.
pub const JOINT_EXTRA_FIELDS: [&str; 5] = ["var", "qp", "qdp", "k", "vars"];

/// The limit fields of a joint block: the one list of `robotc_ir::JointLimits::NAMES`.
pub const LIMIT_FIELDS: [&str; 4] = JointLimits::NAMES;

/// The slot of a limit field: `lower` and `upper` are positions of qj (an angle of a revolute
/// joint, a length of a prismatic one), `velocity` a speed (rad/s or m/s), `effort` the
/// joint's torque or force (N·m or N).
pub fn limit_slot(field: &'static str, sigma: Sigma) -> Slot<'static> {
    let prismatic = sigma == Sigma::Prismatic;
    let pick = |revolute: Dim, prismatic_dim: Dim| if prismatic { prismatic_dim } else { revolute };
    let (dim, angle) = match field {
        "velocity" => (pick(Dim::RATE, Dim::VELOCITY), false),
        "effort" => (pick(Dim::TORQUE, Dim::FORCE), false),
        _ => (pick(Dim::NONE, Dim::LENGTH), !prismatic),
    };
    Slot { field, dim: Some(dim), angle, default_symbol: None }
}

/// The slot of a geometric field: an angle (γ, α, θ) or a length.
pub fn geometric_slot(field: &'static str, sigma: Sigma) -> Slot<'static> {
    let angle = matches!(field, "gamma" | "alpha" | "theta");
    let _ = sigma;
    Slot { field, dim: Some(if angle { Dim::NONE } else { Dim::LENGTH }), angle, default_symbol: None }
}

/// The link block fields of the inertia form, with their dimensions.
pub const LINK_FIELDS: [(&str, Option<Dim>); 14] = [
    ("XX", Some(Dim::INERTIA)),
    ("XY", Some(Dim::INERTIA)),
    ("XZ", Some(Dim::INERTIA)),
    ("YY", Some(Dim::INERTIA)),
    ("YZ", Some(Dim::INERTIA)),
    ("ZZ", Some(Dim::INERTIA)),
    ("MX", Some(Dim::FIRST_MOMENT)),
    ("MY", Some(Dim::FIRST_MOMENT)),
    ("MZ", Some(Dim::FIRST_MOMENT)),
    ("M", Some(Dim::MASS)),
    ("IA", None),
    ("FV", None),
    ("FS", None),
    ("GR", Some(Dim::NONE)),
];

/// The fields of the mass form of a link block.
pub const MASS_FORM_FIELDS: [&str; 3] = ["mass", "com", "inertia_com"];

/// The wrench components with their dimensions.
pub const WRENCH_FIELDS: [(&str, Dim); 6] = [
    ("FX", Dim::FORCE),
    ("FY", Dim::FORCE),
    ("FZ", Dim::FORCE),
    ("CX", Dim::TORQUE),
    ("CY", Dim::TORQUE),
    ("CZ", Dim::TORQUE),
];

/// The fields of a base block.
pub const BASE_FIELDS: [&str; 5] = ["Z", "W", "WP", "V", "VP"];
