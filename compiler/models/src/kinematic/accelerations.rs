//! The `acc` model (5.6.5): the accelerations of the links projected in their own frames, by
//! the recursion (2.32) of [`velocities`](super::velocities) (the module docs there give the
//! equations and the names).

use robotc_ir::Robot;

use super::velocities::{BaseMotion, Level, link_motion, motion_listing, named3};
use crate::listing::ModelListing;
use crate::lower::SymbolMap;
use crate::options::ModelOptions;

/// The `acc` model (5.6.5): for every frame j of the equivalent tree, `WP1j WP2j WP3j`
/// (jω̇j) and `VP1j VP2j VP3j` (jV̇j), functions of qj, q̇j (`QPj`), q̈j (`QDPj`) and the base
/// motion of `robot.base` (W, WP, V, VP; zero for a fixed base).
///
/// These are kinematic accelerations: gravity is *not* included (the dynamic models start
/// from 0V̇0 − g instead). Intermediates: `Sj`, `Cj`, `WIkj`, `Wkj`, `DVrsj`, `Ursj`, `VSPkj`,
/// and `WPkj`, `VPkj` where an acceleration is used further without being a selected output.
/// `select` keeps the outputs named exactly or by prefix (`WP*`, `VP16`, `*`). `options` has no
/// effect (see [`velocity_model`](super::velocities::velocity_model)).
pub fn acceleration_model(robot: &Robot, select: &[&str], options: &ModelOptions) -> ModelListing {
    let _ = options;
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let base = BaseMotion::of_robot(robot, &mut g, &symbols);
    let motion = link_motion(robot, &mut g, &symbols, &base, Level::Accelerations);
    let mut outputs = Vec::new();
    for f in motion.tree() {
        let a = f.acc.as_ref().expect("accelerations computed");
        outputs.extend(named3("WP", f.frame, &a.wp));
        outputs.extend(named3("VP", f.frame, &a.vp));
    }
    motion_listing(g, &symbols, &motion, outputs, select)
}
