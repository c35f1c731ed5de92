//! The feed-forward torque: Γ = Â(qd) q̈d + Ĥ(qd, q̇d), the inverse dynamic model at the
//! desired state (the `dyn` recursion with qj → QDj, QPj → QPDj, QDPj → QDPDj). Added to a
//! PD loop it is the classic "feed-forward plus PD" controller; it needs no measurement.

use robotc_ir::Robot;
use robotc_symbolic::{ExprId, Graph};

use super::{Context, ControlError, Law, Map, at_desired, control_model};
use crate::dynamic::Terms;
use crate::listing::ModelListing;
use crate::options::ModelOptions;

pub(super) fn substitution(g: &mut Graph, cx: &Context) -> (Map, Vec<(String, ExprId)>) {
    let _ = g;
    let mut map = at_desired(cx);
    map.extend(cx.joints.iter().map(|j| (j.qdp, j.qdpd)));
    (map, Vec::new())
}

/// The `feedforward` model: `GAMj` at the desired state (module docs).
pub fn feed_forward_model(
    robot: &Robot,
    terms: Terms,
    select: &[&str],
    options: &ModelOptions,
) -> Result<ModelListing, ControlError> {
    control_model(robot, Law::FeedForward, terms, select, options)
}
