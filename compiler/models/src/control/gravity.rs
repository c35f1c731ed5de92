//! Gravity compensation: Γ = Q(q), the Newton–Euler algorithm with q̇ = q̈ = 0 (the `ccg`
//! recursion with QPj = 0). What remains are the gravity torques and the wrench the links
//! exert on the environment (FX … CZ, unless left out by [`Terms`]); friction vanishes
//! (sign(0) = 0).

use robotc_ir::Robot;
use robotc_symbolic::{ExprId, Graph};

use super::{Context, ControlError, Law, Map, control_model};
use crate::dynamic::Terms;
use crate::listing::ModelListing;
use crate::options::ModelOptions;

pub(super) fn substitution(g: &mut Graph, cx: &Context) -> (Map, Vec<(String, ExprId)>) {
    let zero = g.int(0);
    let map = cx.joints.iter().flat_map(|j| [(j.qp, zero), (j.qdp, zero)]).collect();
    (map, Vec::new())
}

/// The `gravity` model: `GAMj` = Qj(q) (module docs).
pub fn gravity_model(
    robot: &Robot,
    terms: Terms,
    select: &[&str],
    options: &ModelOptions,
) -> Result<ModelListing, ControlError> {
    control_model(robot, Law::Gravity, terms, select, options)
}
