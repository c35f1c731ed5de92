//! `<joint>`: its type, links, origin, axis, limit, dynamics and mimic. The links are kept by
//! name here; `tree` resolves them.

use roxmltree::Node;

use super::context::Ctx;
use super::elements::origin;
use super::suggest::closest;
use super::values::{attribute, child};
use crate::model::{JointDynamics, JointKind, Limit, Mimic, Pos, Pose};

/// URDF's joint types, by their `type` attribute.
const KINDS: [(&str, JointKind); 6] = [
    ("revolute", JointKind::Revolute),
    ("continuous", JointKind::Continuous),
    ("prismatic", JointKind::Prismatic),
    ("fixed", JointKind::Fixed),
    ("floating", JointKind::Floating),
    ("planar", JointKind::Planar),
];

/// A link named by `<parent link>` or `<child link>`.
pub(super) struct LinkRef {
    pub name: String,
    pub pos: Pos,
}

/// A joint as written, its links not yet resolved. `None` fields had an error.
pub(super) struct RawJoint {
    pub name: Option<String>,
    pub pos: Pos,
    pub kind: Option<JointKind>,
    pub parent: Option<LinkRef>,
    pub child: Option<LinkRef>,
    pub origin: Pose,
    pub axis: [f64; 3],
    pub limit: Option<Limit>,
    pub dynamics: Option<JointDynamics>,
    pub mimic: Option<Mimic>,
}

pub(super) fn joint(ctx: &mut Ctx, node: Node) -> RawJoint {
    let name = ctx.required_str(node, "name").map(str::to_string);
    let kind = kind(ctx, node);
    let parent = link_ref(ctx, node, "parent");
    let child_link = link_ref(ctx, node, "child");
    let origin = origin(ctx, node);
    let axis = axis(ctx, node, kind);
    let limit = child(node, "limit").and_then(|n| limit(ctx, n));
    if limit.is_none() && child(node, "limit").is_none() {
        missing_limit(ctx, node, kind, name.as_deref());
    }
    let dynamics = child(node, "dynamics").map(|n| JointDynamics {
        damping: ctx.number_or(n, "damping", 0.0),
        friction: ctx.number_or(n, "friction", 0.0),
    });
    let mimic = child(node, "mimic").and_then(|n| {
        let joint = ctx.required_str(n, "joint");
        let multiplier = ctx.number_or(n, "multiplier", 1.0);
        let offset = ctx.number_or(n, "offset", 0.0);
        Some(Mimic { pos: ctx.node_pos(n), joint: joint?.to_string(), multiplier, offset })
    });
    RawJoint { name, pos: ctx.node_pos(node), kind, parent, child: child_link, origin, axis, limit, dynamics, mimic }
}

fn kind(ctx: &mut Ctx, node: Node) -> Option<JointKind> {
    let written = ctx.required_str(node, "type")?;
    if let Some((_, kind)) = KINDS.iter().find(|(name, _)| *name == written) {
        return Some(*kind);
    }
    let names = KINDS.map(|(name, _)| name);
    let hint = match closest(written, names) {
        Some(near) => format!("did you mean `{near}`? The joint types are {}", names.join(", ")),
        None => format!("the joint types are {}", names.join(", ")),
    };
    let pos = ctx.attribute_pos(node, "type");
    ctx.error(pos, format!("unknown joint type `{written}`"), Some(hint));
    None
}

/// `<parent link>` or `<child link>`, both required.
fn link_ref(ctx: &mut Ctx, node: Node, tag: &str) -> Option<LinkRef> {
    let Some(element) = child(node, tag) else {
        ctx.error(
            ctx.node_pos(node),
            format!("`<joint>` has no `<{tag}>`"),
            Some(format!("add `<{tag} link=\"…\"/>`")),
        );
        return None;
    };
    if attribute(element, "link").is_none() {
        let written = attribute(element, "name").map_or("…", |a| a.value());
        ctx.error(
            ctx.node_pos(element),
            format!("`<{tag}>` has no `link` attribute"),
            Some(format!("write `<{tag} link=\"{written}\"/>`")),
        );
        return None;
    }
    let name = ctx.required_str(element, "link")?;
    Some(LinkRef { name: name.to_string(), pos: ctx.attribute_pos(element, "link") })
}

/// The unit axis of a joint that moves about or along one; (1, 0, 0) when `<axis>` or its
/// `xyz` is absent, as in urdfdom. Fixed and floating joints have no axis (urdfdom does not
/// read it): (1, 0, 0).
fn axis(ctx: &mut Ctx, node: Node, kind: Option<JointKind>) -> [f64; 3] {
    let default = [1.0, 0.0, 0.0];
    let (Some(kind), Some(element)) = (kind, child(node, "axis")) else {
        return default;
    };
    if matches!(kind, JointKind::Fixed | JointKind::Floating) {
        return default;
    }
    let Some(xyz) = ctx.opt_numbers::<3>(element, "xyz") else {
        return default;
    };
    let norm = xyz.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm == 0.0 || !norm.is_finite() {
        let pos = ctx.attribute_pos(element, "xyz");
        ctx.error(
            pos,
            "the joint's axis is zero",
            Some("write the direction of the axis in the joint frame, e.g. `<axis xyz=\"0 0 1\"/>`".into()),
        );
        return default;
    }
    xyz.map(|x| x / norm)
}

/// A `<limit>`: `effort` and `velocity` are required (urdfdom rejects a limit without them);
/// `lower` and `upper` are optional (urdfdom reads them as 0).
fn limit(ctx: &mut Ctx, node: Node) -> Option<Limit> {
    let missing: Vec<&str> = ["effort", "velocity"].into_iter().filter(|a| attribute(node, a).is_none()).collect();
    if !missing.is_empty() {
        let list = missing.iter().map(|a| format!("`{a}`")).collect::<Vec<_>>().join(" and no ");
        ctx.error(
            ctx.node_pos(node),
            format!("`<limit>` has no {list} attribute: urdfdom requires `effort` and `velocity`"),
            Some("write the joint's maximum effort (N*m or N) and velocity (rad/s or m/s), e.g. `effort=\"150\" velocity=\"3.15\"`".into()),
        );
    }
    let [lower, upper, effort, velocity] = ["lower", "upper", "effort", "velocity"].map(|a| ctx.opt_number(node, a));
    let ok =
        ["lower", "upper"].into_iter().zip([lower, upper]).all(|(a, v)| v.is_some() || attribute(node, a).is_none());
    (ok && effort.is_some() && velocity.is_some()).then_some(Limit {
        pos: ctx.node_pos(node),
        lower,
        upper,
        velocity,
        effort,
    })
}

/// urdfdom requires a `<limit>` on revolute and prismatic joints.
fn missing_limit(ctx: &mut Ctx, node: Node, kind: Option<JointKind>, name: Option<&str>) {
    let (kind, hint) = match kind {
        Some(JointKind::Revolute) => (
            "revolute",
            "add `<limit effort=\"…\" velocity=\"…\" lower=\"…\" upper=\"…\"/>` (N*m, rad/s, rad), or use type `continuous` for a joint without position limits",
        ),
        Some(JointKind::Prismatic) => {
            ("prismatic", "add `<limit effort=\"…\" velocity=\"…\" lower=\"…\" upper=\"…\"/>` (N, m/s, m)")
        }
        _ => return,
    };
    let name = name.map(|n| format!(" `{n}`")).unwrap_or_default();
    ctx.error(
        ctx.node_pos(node),
        format!("{kind} joint{name} has no `<limit>`: urdfdom requires one"),
        Some(hint.into()),
    );
}
