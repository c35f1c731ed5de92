//! Drawings of robots: a [`robotc_ir::Robot`] at a configuration, as SVG text
//! (`robotc draw`, docs/draw.md).
//!
//! What is drawn, as the SYMORO+ guide's figures of chapter 1 draw a robot:
//! - every frame j at 0Tj ([`pose`]: the models' a(j)Tj (1.3) evaluated numerically), its x
//!   axis (red) and z axis (blue) as arrows labelled `x<j>`, `z<j>`; frame 0 on a pedestal;
//! - the links: from O_a(j) the path of (1.3), along z_a(j) by b_j, along the common normal u_j
//!   by d_j, along z_j by r_j;
//! - the joint axes: z_j of a revolute joint with a circle at the origin, of a prismatic one
//!   with a square and an open arrow head; passive joints dashed; fixed frames (`frame`,
//!   `joint … fixed`) with smaller axes, thin links and their names;
//! - closed loops: the paths to the cut frame k and the closure frame k+B in the loop colour,
//!   the two origins joined (a ring when the loop is closed), the loop named;
//! - a legend: the robot, the view, the configuration, every symbol.
//!
//! The views ([`View`]) are orthographic projections of frame 0, scaled to fit ([`layout`]).
//! Every frame origin is a `<circle class="origin" data-frame="j" data-name="…" cx cy>` (with
//! `data-var`, `data-q` for a joint) whose centre is written to 1e-9 px, and the root `<svg>`
//! carries `data-view`, `data-scale` and `data-origin-x`/`-y`: a point p of frame 0 with view
//! coordinates (u, v) is drawn at (origin-x + scale·u, origin-y − scale·v), so a reader can
//! check the drawing against any other computation of 0Tj.
//!
//! Invariants: the drawing is a pure function of the robot, the values and the options (no
//! dates, no randomness: the same bytes every run; the numbers a reader parses are rounded,
//! 1e-9 px, 1e-12 for joint values, so that an ulp of a platform's sine does not change them); every geometric parameter has a value or
//! [`draw`] refuses with the list of those that have none; nothing panics on a robot the front
//! end accepted.

pub mod layout;
mod legend;
pub mod pose;
mod scene;
mod svg;
mod view;

use std::collections::HashMap;
use std::fmt;

use robotc_ir::Robot;

pub use view::View;

/// How to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    pub view: View,
    /// Solve the passive and cut joint variables of closed loops from the active ones
    /// (`robotc_models::loops::close_loops`, the given values as the start); when false they
    /// are drawn at the given values (0 by default) and the loops may be open.
    pub close_loops: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options { view: View::Iso, close_loops: true }
    }
}

/// A drawing and what it was drawn at.
#[derive(Clone, Debug, PartialEq)]
pub struct Drawing {
    /// The SVG document.
    pub svg: String,
    /// Every joint variable and its value in the drawing, in frame order.
    pub configuration: Vec<(String, f64)>,
    /// What the caller should tell the user (a loop that could not be closed).
    pub warnings: Vec<String>,
}

/// Why a robot cannot be drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum DrawError {
    /// Geometric parameters without a value (in table order).
    MissingValues(Vec<String>),
    /// The pose of a frame is not finite at these values.
    NonFinite { frame: String },
    /// Another evaluation failure.
    Eval(String),
}

impl DrawError {
    /// How to fix it, when that is known.
    pub fn hint(&self) -> Option<String> {
        match self {
            DrawError::MissingValues(names) => {
                let example: Vec<String> = names.iter().map(|n| format!("\"{n}\": …")).collect();
                Some(format!("give them in a JSON file with --values: {{{}}}", example.join(", ")))
            }
            DrawError::NonFinite { .. } => Some("check the values given with --values and --q".to_string()),
            DrawError::Eval(_) => None,
        }
    }
}

impl fmt::Display for DrawError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DrawError::MissingValues(names) => {
                let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
                write!(f, "the geometric parameters {} have no value: a drawing needs numbers", quoted.join(", "))
            }
            DrawError::NonFinite { frame } => write!(f, "the pose of frame `{frame}` is not finite at these values"),
            DrawError::Eval(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for DrawError {}

/// Draws `robot` with `values` (parameters and joint variables by name; a joint variable not
/// there is 0).
pub fn draw(robot: &Robot, values: &HashMap<String, f64>, options: &Options) -> Result<Drawing, DrawError> {
    let missing = pose::missing_values(robot, values);
    if !missing.is_empty() {
        return Err(DrawError::MissingValues(missing));
    }
    let mut values = values.clone();
    let mut notes = Vec::new();
    let mut warnings = Vec::new();
    if options.close_loops && !robot.loops.is_empty() {
        match robotc_models::loops::close_loops(robot, &values, &values) {
            Ok(solved) => {
                values.extend(solved);
                notes.push("passive and cut joints from the loop closure".to_string());
            }
            Err(e) => {
                let w = format!("{e}: the loops are drawn open, at the given values");
                notes.push(w.clone());
                warnings.push(w);
            }
        }
    }
    let poses = pose::poses(robot, &values).map_err(|e| match e {
        pose::PoseError::Missing(names) => DrawError::MissingValues(names),
        pose::PoseError::NonFinite(j) => DrawError::NonFinite { frame: robot.frames[j - 1].name.clone() },
        pose::PoseError::Eval(e) => DrawError::Eval(e),
    })?;
    let configuration: Vec<(String, f64)> = robot
        .frames
        .iter()
        .filter_map(|f| f.joint.as_ref())
        .map(|v| (v.q.clone(), values.get(&v.q).copied().unwrap_or(0.0)))
        .collect();
    let svg = scene::render(robot, &poses, options.view, &configuration, &notes);
    Ok(Drawing { svg, configuration, warnings })
}
