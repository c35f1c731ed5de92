//! The predictive control law (guide 3.6.4.2.2, [Khalil 78]):
//!
//! ```text
//! Γ = Â(qd) w + Ĥ(qd, q̇d)                     (3.125)
//! w = q̈d + Kd (q̇d − q̇) + Kp (qd − q)          (3.123)
//! ```
//!
//! The Newton–Euler algorithm with the desired positions and velocities and the accelerations
//! w (3.6.4.2.3): the `dyn` recursion with qj → QDj, QPj → QPDj, QDPj → wj (w itself from the
//! current qj, QPj). The friction terms are those of the desired velocities.

use robotc_ir::Robot;
use robotc_symbolic::{ExprId, Graph};

use super::{Context, ControlError, Law, Map, at_desired, commanded, control_model};
use crate::dynamic::Terms;
use crate::listing::ModelListing;
use crate::options::ModelOptions;

pub(super) fn substitution(g: &mut Graph, cx: &Context) -> (Map, Vec<(String, ExprId)>) {
    let (mut map, names) = commanded(g, cx);
    map.extend(at_desired(cx));
    (map, names)
}

/// The `ctc-predictive` model: `GAMj` of the predictive law (module docs).
pub fn predictive_model(
    robot: &Robot,
    terms: Terms,
    select: &[&str],
    options: &ModelOptions,
) -> Result<ModelListing, ControlError> {
    control_model(robot, Law::Predictive, terms, select, options)
}
