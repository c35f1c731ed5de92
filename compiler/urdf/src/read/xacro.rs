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

/// The xacro error at the first xacro element or substitution, if there is one.
pub(super) fn detect(ctx: &Ctx, root: Node) -> Option<UrdfError> {
    for node in root.descendants().filter(|n| n.is_element()) {
        if node.tag_name().namespace().is_some_and(is_xacro_namespace) {
            return Some(UrdfError {
                pos: ctx.node_pos(node),
                message: MESSAGE.into(),
                hint: Some(format!(
                    "`<xacro:{}>` is a xacro element, which only xacro expands",
                    node.tag_name().name()
                )),
            });
        }
        if in_link_or_joint(node) {
            for attr in node.attributes() {
                if attr.value().contains("${") || attr.value().contains("$(") {
                    return Some(UrdfError {
                        pos: ctx.pos_at(attr.range_value().start),
                        message: MESSAGE.into(),
                        hint: Some(format!("`{}` is a xacro substitution, which only xacro expands", attr.value())),
                    });
                }
            }
        }
    }
    None
}

/// The robot element itself, or an element inside one of its `<link>`s or `<joint>`s.
fn in_link_or_joint(node: Node) -> bool {
    let mut ancestors = node.ancestors().filter(|n| n.is_element()).collect::<Vec<_>>();
    ancestors.reverse();
    match ancestors.as_slice() {
        [_robot] => true,
        [_robot, top, ..] => matches!(top.tag_name().name(), "link" | "joint"),
        _ => false,
    }
}
