//! Computed-torque control in the joint space (guide 3.6.4.2.1, 3.6.4.2.3):
//!
//! ```text
//! Γ = Â(q) w + Ĥ(q, q̇)                       (3.121)
//! w = q̈d + Kd (q̇d − q̇) + Kp (qd − q)          (3.123)
//! ```
//!
//! computed as the Newton–Euler algorithm with the current positions and velocities and the
//! accelerations w: the `dyn` recursion with QDPj replaced by wj. With an exact model the
//! closed loop is ë + Kd ė + Kp e = 0 (3.124).

use robotc_ir::Robot;
use robotc_symbolic::{ExprId, Graph};

use super::{Context, ControlError, Law, Map, commanded, control_model};
use crate::dynamic::Terms;
use crate::listing::ModelListing;
use crate::options::ModelOptions;

pub(super) fn substitution(g: &mut Graph, cx: &Context) -> (Map, Vec<(String, ExprId)>) {
    commanded(g, cx)
}

/// The `ctc` model: `GAMj` of the computed-torque law (module docs).
pub fn computed_torque_model(
    robot: &Robot,
    terms: Terms,
    select: &[&str],
    options: &ModelOptions,
) -> Result<ModelListing, ControlError> {
    control_model(robot, Law::ComputedTorque, terms, select, options)
}
