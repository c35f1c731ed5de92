//! A [`ModelListing`] as the emitters' [`Listing`]: the model's id names the files and the
//! functions, the robot's joints (with their limits) feed the controller formats.

use std::collections::HashMap;

use robotc_codegen::controller::{Joint, Limits};
use robotc_codegen::{Format, Listing};
use robotc_ir::{Expr, JointLimits, Robot};
use robotc_models::ModelListing;

/// The listing of `model` (its `--model` id: `fgm`, `dyn`, …) of `robot`, borrowing the
/// listing's graph.
pub fn listing<'g>(robot: &Robot, model: &str, listing: &'g ModelListing) -> Listing<'g> {
    let values = robotc_ir::param_values(&robot.params);
    let joints = robot
        .frames
        .iter()
        .filter_map(|f| {
            let v = f.joint.as_ref()?;
            Some(Joint { frame: f.j, q: v.q.clone(), qp: v.qp.clone(), limits: limits(&f.limits, &values) })
        })
        .collect();
    Listing::new(model, &robot.name, &listing.graph, &listing.optimized())
        .with_solve(listing.solve.clone())
        .with_joints(joints)
}

/// The files `(name, text)` of `model` of `robot` in each of `formats`, in that order.
pub fn files(robot: &Robot, model: &str, built: &ModelListing, formats: &[Format]) -> Vec<(String, String)> {
    let l = listing(robot, model, built);
    formats.iter().flat_map(|&f| robotc_codegen::files(&l, f)).collect()
}

/// A joint's limits for the controllers' `LIMITS` table: each given limit evaluated with the
/// parameters' values (NaN when one has none), the absent ones [`Limits::NONE`]'s infinities.
fn limits(limits: &JointLimits, values: &HashMap<&str, f64>) -> Limits {
    let none = Limits::NONE;
    let value =
        |e: Option<&Expr>, absent: f64| e.map_or(absent, |e| e.eval(&|s| values.get(s).copied()).unwrap_or(f64::NAN));
    let [lower, upper, velocity, effort] = limits.values();
    Limits {
        lower: value(lower, none.lower),
        upper: value(upper, none.upper),
        velocity: value(velocity, none.velocity),
        effort: value(effort, none.effort),
    }
}
