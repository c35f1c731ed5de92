//! `<link>` and what it holds: `<inertial>`, `<visual>`, `<collision>`, `<geometry>`, and the
//! `<origin>` that links and joints share.

use roxmltree::Node;

use super::context::Ctx;
use super::values::{attribute, child};
use crate::model::{Geometry, Inertial, Pose, Shape, UrdfLink};

/// The six attributes of `<inertia>`, in the order of `Inertial::inertia`.
const INERTIA: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];

/// A `<link>`; `None` when it has no name (an error then).
pub(super) fn link(ctx: &mut Ctx, node: Node) -> Option<UrdfLink> {
    let name = ctx.required_str(node, "name");
    let inertial = child(node, "inertial").and_then(|n| inertial(ctx, n));
    let mut shapes = |tag: &str| -> Vec<Shape> {
        node.children().filter(|n| n.is_element() && n.tag_name().name() == tag).filter_map(|n| shape(ctx, n)).collect()
    };
    let visuals = shapes("visual");
    let collisions = shapes("collision");
    Some(UrdfLink { name: name?.to_string(), pos: ctx.node_pos(node), inertial, visuals, collisions })
}

/// The `<origin>` child of `node`, the identity when there is none.
pub(super) fn origin(ctx: &mut Ctx, node: Node) -> Pose {
    match child(node, "origin") {
        Some(origin) => {
            Pose { xyz: ctx.numbers_or(origin, "xyz", [0.0; 3]), rpy: ctx.numbers_or(origin, "rpy", [0.0; 3]) }
        }
        None => Pose::default(),
    }
}

/// An `<inertial>`: `<mass value>` and `<inertia>` with its six entries are required, as in
/// urdfdom.
fn inertial(ctx: &mut Ctx, node: Node) -> Option<Inertial> {
    let origin = origin(ctx, node);
    let mass = match child(node, "mass") {
        Some(mass) => ctx
            .required_number(mass, "value", Some("write the mass in kg: `<mass value=\"1.5\"/>`".into()))
            .and_then(|m| {
                if m < 0.0 {
                    let pos = ctx.attribute_pos(mass, "value");
                    ctx.error(pos, format!("the mass is negative ({m} kg)"), Some("a mass is at least 0 kg".into()));
                    None
                } else {
                    Some(m)
                }
            }),
        None => {
            ctx.error(
                ctx.node_pos(node),
                "`<inertial>` has no `<mass>`",
                Some("add `<mass value=\"…\"/>` (kg)".into()),
            );
            None
        }
    };
    let inertia = match child(node, "inertia") {
        Some(inertia) => inertia_entries(ctx, inertia),
        None => {
            ctx.error(
                ctx.node_pos(node),
                "`<inertial>` has no `<inertia>`",
                Some("add `<inertia ixx=\"…\" ixy=\"0\" ixz=\"0\" iyy=\"…\" iyz=\"0\" izz=\"…\"/>` (kg*m^2, about the centre of mass)".into()),
            );
            None
        }
    };
    Some(Inertial { pos: ctx.node_pos(node), origin, mass: mass?, inertia: inertia? })
}

/// The six entries of `<inertia>`, all required (URDF has no default for them).
fn inertia_entries(ctx: &mut Ctx, node: Node) -> Option<[f64; 6]> {
    let missing: Vec<&str> = INERTIA.into_iter().filter(|a| attribute(node, a).is_none()).collect();
    if !missing.is_empty() {
        let list = missing.iter().map(|a| format!("`{a}`")).collect::<Vec<_>>().join(", ");
        ctx.error(
            ctx.node_pos(node),
            format!("`<inertia>` has no {list}: it needs all six of ixx, ixy, ixz, iyy, iyz, izz"),
            Some(format!("write the missing ones, `{}=\"0\"` for a zero product of inertia", missing[0])),
        );
    }
    let mut out = [0.0; 6];
    let mut ok = missing.is_empty();
    for (slot, name) in out.iter_mut().zip(INERTIA) {
        match ctx.opt_number(node, name) {
            Some(x) => *slot = x,
            None => ok = false,
        }
    }
    ok.then_some(out)
}

/// A `<visual>` or `<collision>`.
fn shape(ctx: &mut Ctx, node: Node) -> Option<Shape> {
    let origin = origin(ctx, node);
    let tag = node.tag_name().name();
    let geometry = match child(node, "geometry") {
        Some(geometry) => self::geometry(ctx, geometry),
        None => {
            ctx.error(ctx.node_pos(node), format!("`<{tag}>` has no `<geometry>`"), None);
            None
        }
    };
    Some(Shape {
        pos: ctx.node_pos(node),
        name: attribute(node, "name").map(|a| a.value().to_string()),
        origin,
        geometry: geometry?,
    })
}

/// The one element of a `<geometry>`.
fn geometry(ctx: &mut Ctx, node: Node) -> Option<Geometry> {
    let Some(shape) = node.children().find(|n| n.is_element()) else {
        ctx.error(
            ctx.node_pos(node),
            "`<geometry>` is empty",
            Some("write one of `<box size>`, `<cylinder radius length>`, `<sphere radius>`, `<mesh filename>`".into()),
        );
        return None;
    };
    match shape.tag_name().name() {
        "box" => ctx.required_numbers(shape, "size", None).map(|size| Geometry::Box { size }),
        "cylinder" => {
            let radius = ctx.required_number(shape, "radius", None);
            let length = ctx.required_number(shape, "length", None);
            Some(Geometry::Cylinder { radius: radius?, length: length? })
        }
        "sphere" => ctx.required_number(shape, "radius", None).map(|radius| Geometry::Sphere { radius }),
        "mesh" => {
            let filename = ctx.required_str(shape, "filename");
            let scale = ctx.numbers_or(shape, "scale", [1.0; 3]);
            Some(Geometry::Mesh { filename: filename?.to_string(), scale })
        }
        other => {
            ctx.error(
                ctx.node_pos(shape),
                format!("unknown geometry `<{other}>`"),
                Some("URDF's geometries are `<box>`, `<cylinder>`, `<sphere>` and `<mesh>`".into()),
            );
            None
        }
    }
}
