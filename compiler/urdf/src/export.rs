//! The robot IR as URDF: every frame of the tree a link named as the frame and a joint from its
//! antecedent's link, with numbers only (the values given, the parameters' own).
//!
//! - [`values`]: the table cells as numbers, the joint variables at 0;
//! - [`pose`]: a(j)Tj at q = 0 by (1.3) as `<origin xyz rpy>`;
//! - [`inertial`]: the SYMORO+ inertial parameters as a URDF `<inertial>`;
//! - [`tree`]: the links and joints, and the warnings for what URDF cannot hold;
//! - [`write`]: the XML text.

mod inertial;
mod pose;
mod tree;
mod values;
mod write;

use std::collections::BTreeMap;

use robotc_ir::Robot;

/// An error or a warning of the export, with a fix hint where one exists.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportMessage {
    pub message: String,
    pub hint: Option<String>,
}

impl ExportMessage {
    pub fn new(message: String, hint: Option<String>) -> ExportMessage {
        ExportMessage { message, hint }
    }
}

/// What the header comment of the URDF names.
#[derive(Clone, Debug, Default)]
pub struct ExportOptions {
    /// The `.symo` file the robot comes from.
    pub source: Option<String>,
    /// The file of the values given.
    pub values_source: Option<String>,
}

/// The URDF text and what it could not hold.
#[derive(Clone, Debug)]
pub struct Exported {
    pub urdf: String,
    pub warnings: Vec<ExportMessage>,
}

/// The URDF of `robot` with the symbols' values `values` (over the parameters' own values): its
/// tree (cut joints and closure frames left out with a warning), the base placement Z as a fixed
/// joint from a `world` link. Every number is needed: the symbols without a value are one error.
pub fn export(
    robot: &Robot,
    values: &BTreeMap<String, f64>,
    options: &ExportOptions,
) -> Result<Exported, Vec<ExportMessage>> {
    let tree = tree::build(robot, values)?;
    Ok(Exported { urdf: write::urdf(robot, &tree, options), warnings: tree.warnings })
}
