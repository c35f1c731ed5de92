//! Models built live (code lenses, hover): under a budget of symbolic operations, and
//! cancellable.
//!
//! Every query of [`Analysis`] runs in a polling scope ([`crate::Analysis::with_db`]): the
//! symbolic graph polls salsa's cancellation flag as it builds nodes
//! ([`robotc_symbolic::budget`]), so an edit (a write to the host) unwinds a snapshot's model
//! build within [`robotc_symbolic::budget::POLL_EVERY`] operations, not when it completes. A
//! build over [`LIVE_MODEL_BUDGET`] stops and is reported as too large to build live; the
//! command line builds it in full.
//!
//! The code lenses' counts are a tracked query per robot ([`lens_counts`]): an edit of one
//! robot of a file rebuilds the models of that robot only. So is the inverse geometric model's
//! summary ([`igm_live`]), which hover and the code lens share.

use robotc_db::{Db, RobotLoc, queries};
use robotc_ir::Robot;
use robotc_models::ModelListing;
use robotc_symbolic::budget;

use crate::models::{IgmSummary, MODEL_KINDS, ModelKind, igm_summary};

/// The most symbolic operations (node constructions, new or shared, and steps of parameter
/// evaluation) one model built live may take. The models of the std robots take 400–1,300
/// (`fgm`) and 8,000–14,000 (`dyn`): the budget is over 100 times that, so every real robot
/// builds live, while a build whose cost explodes stops (and frees its thread) early.
pub const LIVE_MODEL_BUDGET: u64 = 2_000_000;

/// Robots with more frames than this get no models built live (hover, code lenses).
pub(crate) const MODEL_FRAME_CAP: usize = 60;

/// The lens text of a model over [`LIVE_MODEL_BUDGET`].
pub const TOO_LARGE: &str = "too large to build live";

/// A model built live.
pub(crate) enum Built {
    Model(Box<ModelListing>),
    /// The model does not apply to the robot (no joints), or its generator failed.
    NotApplicable,
    /// Over [`LIVE_MODEL_BUDGET`].
    TooLarge,
}

/// Builds a model of a robot under a budget of operations (the host's, [`LIVE_MODEL_BUDGET`]
/// unless set). A generator's panic is caught (it makes the model not applicable); salsa's
/// cancellation goes through.
pub(crate) fn build_model(kind: &ModelKind, robot: &Robot, limit: u64) -> Built {
    match catch_generator(|| budget::limited(limit, || (kind.build)(robot))) {
        Some(Ok(Some(listing))) => Built::Model(Box::new(listing)),
        Some(Ok(None)) | None => Built::NotApplicable,
        Some(Err(budget::OverBudget { .. })) => Built::TooLarge,
    }
}

/// Runs a pure computation (a model generator), `None` if it panics; a salsa cancellation
/// (from the poll of the graph) unwinds on.
pub(crate) fn catch_generator<T>(f: impl FnOnce() -> T) -> Option<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(v) => Some(v),
        Err(payload) if payload.is::<salsa::Cancelled>() => std::panic::resume_unwind(payload),
        Err(_) => None,
    }
}

/// The operation count of a lens model, or that it was too large to build live.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LensCount {
    /// Multiplications and additions after optimization.
    Ops {
        mul: u64,
        add: u64,
    },
    TooLarge,
}

/// The counts of the lens models ([`crate::models::ModelKind::lens`]) of a robot built under
/// `limit` operations each, by model id (the models that apply); empty for a robot whose
/// frames have errors or that is over [`MODEL_FRAME_CAP`].
#[salsa::tracked(returns(ref))]
pub(crate) fn lens_counts<'db>(db: &'db dyn Db, loc: RobotLoc<'db>, limit: u64) -> Vec<(&'static str, LensCount)> {
    if !queries::robot_geometry(db, loc).as_ref().is_some_and(|g| g.tree_valid) {
        return Vec::new();
    }
    let Some(robot) = queries::robot_ir(db, loc).as_ref().filter(|r| r.n_frames() <= MODEL_FRAME_CAP) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for kind in MODEL_KINDS.iter().filter(|k| k.lens) {
        match build_model(kind, robot, limit) {
            Built::Model(l) => out.push((kind.id, LensCount::Ops { mul: l.after.mul, add: l.after.add })),
            Built::TooLarge => out.push((kind.id, LensCount::TooLarge)),
            Built::NotApplicable => {}
        }
    }
    out
}

/// The inverse geometric model of a robot as built live.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum IgmLive {
    Summary(IgmSummary),
    /// Over the budget.
    TooLarge,
    /// The methods failed on this robot (a generator's panic, caught).
    Failed,
}

/// The summary of a robot's inverse geometric model built under `limit` operations; `None`
/// for a robot whose frames have errors or that is over [`MODEL_FRAME_CAP`].
#[salsa::tracked(returns(ref))]
pub(crate) fn igm_live<'db>(db: &'db dyn Db, loc: RobotLoc<'db>, limit: u64) -> Option<IgmLive> {
    if !queries::robot_geometry(db, loc).as_ref().is_some_and(|g| g.tree_valid) {
        return None;
    }
    let robot = queries::robot_ir(db, loc).as_ref().filter(|r| r.n_frames() <= MODEL_FRAME_CAP)?;
    Some(match catch_generator(|| budget::limited(limit, || igm_summary(robot))) {
        Some(Ok(summary)) => IgmLive::Summary(summary),
        Some(Err(budget::OverBudget { .. })) => IgmLive::TooLarge,
        None => IgmLive::Failed,
    })
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::AnalysisHost;

    #[test]
    fn a_cancellation_unwinds_a_model_build_in_progress() {
        let path = Path::new("/robotc-live-test/rx90.symo");
        let mut host = AnalysisHost::new(&std::env::temp_dir());
        host.set_file_text(path, include_str!("../../../std/robots/rx90.symo").to_string());
        let analysis = host.analysis();
        let file = analysis.file(path).expect("the file");
        // the inverse dynamic model of the RX-90 takes several polls' worth of operations
        let dyn_model = crate::models::model_kind("dyn").expect("dyn");
        let out = analysis.with_db(|db| {
            let loc = crate::hover::robot_loc(db, file, "RX90").expect("the robot");
            let robot = queries::robot_ir(db, loc).clone().expect("its IR");
            // a cancellation while no query runs: only the graph's poll sees it
            salsa::Database::cancellation_token(db).cancel();
            matches!(build_model(dyn_model, &robot, LIVE_MODEL_BUDGET), Built::Model(_))
        });
        assert!(matches!(out, Err(salsa::Cancelled::Local)), "{out:?}");
        // a snapshot not cancelled builds it
        let analysis = host.analysis();
        let out = analysis.with_db(|db| {
            let loc = crate::hover::robot_loc(db, file, "RX90").expect("the robot");
            let robot = queries::robot_ir(db, loc).clone().expect("its IR");
            matches!(build_model(dyn_model, &robot, LIVE_MODEL_BUDGET), Built::Model(_))
        });
        assert!(matches!(out, Ok(true)), "{out:?}");
    }
}
