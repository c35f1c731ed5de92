//! xacro files are macro sources that expand into URDF; they are recognised and rejected with
//! the command that expands them. An expanded URDF may keep the `xmlns:xacro` declaration
//! (the UR5 of example-robot-data does), so the declaration alone is not the sign: an element
//! in the xacro namespace is, and so is a `${…}` or `$(…)` substitution in an attribute of a
//! link or joint.

use roxmltree::Node;

use super::context::Ctx;
use crate::model::UrdfError;

pub(super) const MESSAGE: &str = "this is a xacro file: expand it first: `xacro in.xacro > out.urdf`";

fn is_xacro_namespace(uri: &str) -> bool {
    uri.contains("xacro")
}

/// The xacro error at the first xacro element, else at the first substitution, if there is
/// one.
pub(super) fn detect(ctx: &Ctx, robot: Node) -> Option<UrdfError> {
    if let Some(node) =
        robot.descendants().find(|n| n.is_element() && n.tag_name().namespace().is_some_and(is_xacro_namespace))
    {
        return Some(UrdfError {
            pos: ctx.node_pos(node),
            message: MESSAGE.into(),
            hint: Some(format!("`<xacro:{}>` is a xacro element, which only xacro expands", node.tag_name().name())),
        });
    }
    let links_and_joints = robot
        .children()
        .filter(|n| n.is_element() && matches!(n.tag_name().name(), "link" | "joint"))
        .flat_map(|n| n.descendants());
    let substitution = std::iter::once(robot)
        .chain(links_and_joints)
        .flat_map(|n| n.attributes())
        .find(|a| a.value().contains("${") || a.value().contains("$("))?;
    Some(UrdfError {
        pos: ctx.pos_at(substitution.range_value().start),
        message: MESSAGE.into(),
        hint: Some(format!("`{}` is a xacro substitution, which only xacro expands", substitution.value())),
    })
}
