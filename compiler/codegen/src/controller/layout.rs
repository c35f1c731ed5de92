//! The classification of a control law's inputs into `State`, `Reference`, `Gains` and
//! `Params` (see the [module documentation](super)).

use robotc_symbolic::SymbolKind;

use super::Limits;
use crate::Listing;

/// One joint of the robot: its frame, the names of its variable and velocity, and its limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The frame j of the joint (the j of `QDj`, `KPj`, `GAMj`).
    pub frame: usize,
    /// The joint variable (`t3`, `r2`, or the spec's name).
    pub q: String,
    /// Its velocity (`QP3`).
    pub qp: String,
    /// Its limits, in SI (the `LIMITS` table).
    pub limits: Limits,
}

/// Which struct an input of a control law belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Class {
    /// The measured state.
    State,
    /// The desired trajectory.
    Reference,
    /// The gains.
    Gains,
    /// The robot's parameters.
    Params,
}

/// Where an input goes: `class.field[index]`, or for a parameter the field `field` itself.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Role {
    /// The struct.
    pub class: Class,
    /// The field (for [`Class::Params`], the input's name).
    pub field: String,
    /// The index in the field's array (none for a parameter).
    pub index: Option<usize>,
}

/// The classification of a listing's inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The joints of the state arrays, in order (N = their number).
    pub joints: Vec<Joint>,
    /// The role of each input, by input position.
    pub roles: Vec<Role>,
    /// The array fields of `Reference`, `(name, length)`, in order.
    pub reference: Vec<(String, usize)>,
    /// The array fields of `Gains`, `(name, length)`, in order.
    pub gains: Vec<(String, usize)>,
    /// The parameters: input positions, in input order.
    pub params: Vec<usize>,
}

/// The joint-space reference: field, name prefix.
pub(super) const JOINT_REFERENCE: [(&str, &str); 3] = [("q", "QD"), ("qp", "QPD"), ("qdp", "QDPD")];
/// The joint-space gains.
const JOINT_GAINS: [(&str, &str); 2] = [("kp", "KP"), ("kd", "KD")];
/// The operational-space gains (over the rows of X).
const OPERATIONAL_GAINS: [(&str, &str); 2] = [("kp", "KPX"), ("kd", "KDX")];
/// The operational-space reference: field, its inputs in order.
const OPERATIONAL_REFERENCE: [(&str, &[&str]); 6] = [
    ("p", &["PXD", "PYD", "PZD"]),
    ("s", &["SXD", "SYD", "SZD"]),
    ("n", &["NXD", "NYD", "NZD"]),
    ("a", &["AXD", "AYD", "AZD"]),
    ("velocity", &["VXD", "VYD", "VZD", "WXD", "WYD", "WZD"]),
    ("acceleration", &["VPXD", "VPYD", "VPZD", "WPXD", "WPYD", "WPZD"]),
];

/// `name` is `prefix` then a positive number: that number.
fn numbered(name: &str, prefix: &str) -> Option<usize> {
    let rest = name.strip_prefix(prefix)?;
    if rest.is_empty() || !rest.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    rest.parse().ok().filter(|&j| j > 0)
}

/// The joints of `l`: [`Listing::joints`], or when empty, those its inputs name (a joint
/// variable or velocity whose name ends in the frame number, `t3`, `QP3`).
fn joints_of(l: &Listing<'_>) -> Vec<Joint> {
    if !l.joints.is_empty() {
        return l.joints.clone();
    }
    let frame = |name: &str| {
        let digits = name.trim_start_matches(|c: char| !c.is_ascii_digit());
        digits.parse::<usize>().ok().filter(|_| !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
    };
    let mut frames: Vec<usize> = l
        .inputs
        .iter()
        .filter(|i| i.kind == SymbolKind::JOINT_VAR || i.kind == SymbolKind::VELOCITY)
        .filter(|i| !is_reference_name(&i.name))
        .filter_map(|i| frame(&i.name))
        .collect();
    frames.sort_unstable();
    frames.dedup();
    frames
        .into_iter()
        .map(|j| {
            let q = l
                .inputs
                .iter()
                .find(|i| i.kind == SymbolKind::JOINT_VAR && !is_reference_name(&i.name) && frame(&i.name) == Some(j))
                .map_or_else(|| format!("t{j}"), |i| i.name.clone());
            Joint { frame: j, q, qp: format!("QP{j}"), limits: Limits::NONE }
        })
        .collect()
}

fn is_reference_name(name: &str) -> bool {
    JOINT_REFERENCE.iter().any(|(_, p)| numbered(name, p).is_some())
        || OPERATIONAL_REFERENCE.iter().any(|(_, names)| names.contains(&name))
}

/// Classifies the inputs of `l` (see the module documentation).
pub fn classify(l: &Listing<'_>) -> Layout {
    let joints = joints_of(l);
    let n = joints.len();
    let joint_index = |j: usize| joints.iter().position(|x| x.frame == j);
    let mut roles = Vec::new();
    for inp in &l.inputs {
        let name = inp.name.as_str();
        let role = |class: Class, field: &str, index: usize| Role { class, field: field.into(), index: Some(index) };
        let state = match inp.kind {
            SymbolKind::JOINT_VAR => joints.iter().position(|j| j.q == name).map(|k| role(Class::State, "q", k)),
            SymbolKind::VELOCITY => joints.iter().position(|j| j.qp == name).map(|k| role(Class::State, "qp", k)),
            _ => None,
        };
        let found = state
            .or_else(|| {
                JOINT_REFERENCE.iter().find_map(|(field, prefix)| {
                    numbered(name, prefix).and_then(joint_index).map(|k| role(Class::Reference, field, k))
                })
            })
            .or_else(|| {
                OPERATIONAL_REFERENCE.iter().find_map(|(field, names)| {
                    names.iter().position(|x| *x == name).map(|k| role(Class::Reference, field, k))
                })
            })
            .or_else(|| {
                OPERATIONAL_GAINS.iter().find_map(|(field, prefix)| {
                    numbered(name, prefix).filter(|&k| k <= 6).map(|k| role(Class::Gains, field, k - 1))
                })
            })
            .or_else(|| {
                JOINT_GAINS.iter().find_map(|(field, prefix)| {
                    numbered(name, prefix).and_then(joint_index).map(|k| role(Class::Gains, field, k))
                })
            });
        roles.push(found.unwrap_or_else(|| Role { class: Class::Params, field: inp.name.clone(), index: None }));
    }
    let used = |class: Class, field: &str| roles.iter().any(|r| r.class == class && r.field == field);
    let mut reference = Vec::new();
    for (field, _) in JOINT_REFERENCE {
        if used(Class::Reference, field) {
            reference.push((field.to_string(), n));
        }
    }
    for (field, names) in OPERATIONAL_REFERENCE {
        if used(Class::Reference, field) {
            reference.push((field.to_string(), names.len()));
        }
    }
    let operational = roles
        .iter()
        .zip(&l.inputs)
        .any(|(r, i)| r.class == Class::Gains && OPERATIONAL_GAINS.iter().any(|(_, p)| numbered(&i.name, p).is_some()));
    let mut gains = Vec::new();
    for (field, _) in JOINT_GAINS {
        if used(Class::Gains, field) {
            gains.push((field.to_string(), if operational { 6 } else { n }));
        }
    }
    let params = roles.iter().enumerate().filter(|(_, r)| r.class == Class::Params).map(|(i, _)| i).collect();
    Layout { joints, roles, reference, gains, params }
}
