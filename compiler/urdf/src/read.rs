//! The URDF reader: text → [`Urdf`], or every independent error with its line and column.
//!
//! The XML is parsed by roxmltree (the reader never looks at the text itself except to place
//! errors); then the elements are read as urdfdom, ROS's reference parser, reads them: the same
//! required attributes, the same defaults, the same rejections (a revolute or prismatic joint
//! without `<limit>`, a `<limit>` without `effort` or `velocity`). Elements that URDF does not
//! define for a robot's kinematics and dynamics (`<gazebo>`, `<transmission>`, `<material>`, …)
//! are ignored. Reading never panics.
//!
//! Errors are reported in document order, each once. An error that follows from another one is
//! not reported: the tree checks (roots, cycles, two parents) run only when every joint names
//! existing, unique links; a xacro file gets the one message that says to expand it.

mod context;
mod elements;
mod joint;
mod suggest;
mod tree;
mod values;
mod xacro;
mod xml;

use roxmltree::Document;

use crate::model::{Urdf, UrdfError};
use context::Ctx;

/// Reads a URDF document.
pub fn read(text: &str) -> Result<Urdf, Vec<UrdfError>> {
    let doc = match Document::parse(text) {
        Ok(doc) => doc,
        Err(error) => return Err(vec![xml::xml_error(text, &error)]),
    };
    let mut ctx = Ctx::new(&doc);
    let robot = doc.root_element();
    if let Some(error) = xacro::detect(&ctx, robot) {
        return Err(vec![error]);
    }
    if robot.tag_name().name() != "robot" {
        let tag = robot.tag_name().name();
        let hint = if tag == "sdf" {
            "this is an SDFormat file: robotc reads URDF (`<robot name=\"…\">`); convert it first".to_string()
        } else {
            "a URDF file's root element is `<robot name=\"…\">`".to_string()
        };
        ctx.error(ctx.node_pos(robot), format!("the root element is `<{tag}>`, not `<robot>`"), Some(hint));
        return Err(ctx.finish());
    }
    let name = ctx.required_str(robot, "name").unwrap_or_default().to_string();
    let mut links = Vec::new();
    let mut every_link_named = true;
    let mut joints = Vec::new();
    for child in robot.children().filter(|n| n.is_element()) {
        match child.tag_name().name() {
            "link" => match elements::link(&mut ctx, child) {
                Some(link) => links.push(link),
                None => every_link_named = false,
            },
            "joint" => joints.push(joint::joint(&mut ctx, child)),
            _ => {}
        }
    }
    let urdf = tree::build(&mut ctx, robot, name, links, every_link_named, joints);
    match urdf {
        Some(urdf) if ctx.errors.is_empty() => Ok(urdf),
        _ => Err(ctx.finish()),
    }
}
