//! The `jpqp` model (5.6.6): J̇q̇ of every link, the partial accelerations of the recursion
//! (3.136)–(3.138) (the accelerations of [`velocities`](super::velocities) with q̈ = 0).

use robotc_ir::Robot;

use super::velocities::{BaseMotion, Level, link_motion, motion_listing, named3};
use crate::listing::ModelListing;
use crate::lower::SymbolMap;
use crate::options::ModelOptions;

/// The `jpqp` model (5.6.6): for every frame k of the equivalent tree, the partial
/// translational acceleration `VPJ1k VPJ2k VPJ3k` (kΦk) and the partial revolute acceleration
/// `WPJ1k WPJ2k WPJ3k` (kΨk), i.e. the link accelerations with q̈ = 0, projected in frame k:
/// [kVPJk; kWPJk] = diag(kA0, kA0) J̇k q̇ with 0Jk the Jacobian of frame k in frame 0 (2.31).
///
/// The initial values are the guide's 0Ψ0 = 0Φ0 = 0 (3.138): the base velocities of
/// `robot.base` (W, V) are used, its accelerations (WP, VP) are not, and gravity never is.
/// Intermediates: `Sj`, `Cj`, `WIkj`, `Wkj`, `DVrsj`, `Ursj`, `VSPkj`, and `WPJkj`, `VPJkj`
/// where a partial acceleration is used further without being a selected output. `select`
/// keeps the outputs named exactly or by prefix (`VPJ*`, `WPJ36`, `*`). `options` has no effect
/// (see [`velocity_model`](super::velocities::velocity_model)).
pub fn jpqp_model(robot: &Robot, select: &[&str], options: &ModelOptions) -> ModelListing {
    let _ = options;
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let mut base = BaseMotion::of_robot(robot, &mut g, &symbols);
    let zero = g.int(0);
    base.wp = [zero; 3];
    base.vp = [zero; 3];
    let motion = link_motion(robot, &mut g, &symbols, &base, Level::Partial);
    let mut outputs = Vec::new();
    for f in motion.tree() {
        let a = f.acc.as_ref().expect("accelerations computed");
        outputs.extend(named3("VPJ", f.frame, &a.vp));
        outputs.extend(named3("WPJ", f.frame, &a.wp));
    }
    motion_listing(g, &symbols, &motion, outputs, select)
}
