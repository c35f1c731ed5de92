//! The table of model kinds that hover and code lenses show. A model joins the IDE by adding
//! a row here: the server needs no change.

use robotc_ir::Robot;
use robotc_models::dynamic::{Terms, direct, inertia_matrix, lagrange, newton_euler};
use robotc_models::{ModelListing, ModelOptions, geometric, kinematic};

/// A model the IDE can show: its operation count on a robot's hover and a code lens that
/// generates it.
pub struct ModelKind {
    /// The `--model` name of `robotc model` (`fgm`).
    pub id: &'static str,
    /// The guide's name for it (`fast geometric model`).
    pub title: &'static str,
    /// Builds the model of a robot with its default frames and outputs; `None` when the model
    /// does not apply (a robot without joints).
    pub build: fn(&Robot) -> Option<ModelListing>,
    /// Shown as a code lens over each robot.
    pub lens: bool,
}

/// The last frame of the tree: the default `0:n` of the geometric models.
fn terminal(robot: &Robot) -> Option<i64> {
    let n = robot.n_links();
    (n > 0).then_some(n as i64)
}

/// Every model kind, in the order shown.
pub const MODEL_KINDS: &[ModelKind] = &[
    ModelKind {
        id: "fgm",
        title: "fast geometric model",
        build: |r| terminal(r).map(|n| geometric::fast_geometric_model(r, &[(0, n)], &["*"], &ModelOptions::default())),
        lens: true,
    },
    ModelKind {
        id: "trm",
        title: "transformation matrix (expanded)",
        build: |r| {
            terminal(r).map(|n| geometric::transformation_matrix(r, &[(0, n)], &["*"], &ModelOptions::default()))
        },
        lens: false,
    },
    ModelKind {
        id: "jac",
        title: "Jacobian 0Jn",
        build: |r| {
            terminal(r).map(|n| kinematic::jacobian::jacobian_model(r, n, 0, 0, &["*"], &ModelOptions::default()))
        },
        lens: false,
    },
    ModelKind {
        id: "vel",
        title: "link velocities",
        build: |r| terminal(r).map(|_| kinematic::velocities::velocity_model(r, &["*"], &ModelOptions::default())),
        lens: false,
    },
    ModelKind {
        id: "dyn",
        title: "inverse dynamic model (Newton–Euler)",
        build: |r| {
            terminal(r)
                .map(|_| newton_euler::inverse_dynamic_model(r, Terms::default(), &["GAM*"], &ModelOptions::default()))
        },
        lens: true,
    },
    ModelKind {
        id: "inm",
        title: "inertia matrix",
        build: |r| {
            terminal(r)
                .map(|_| inertia_matrix::inertia_matrix_model(r, Terms::default(), &["*"], &ModelOptions::default()))
        },
        lens: false,
    },
    ModelKind {
        id: "lag",
        title: "Lagrange dynamic coefficients",
        build: |r| terminal(r).map(|_| lagrange::lagrange_model(r, Terms::default(), &["*"], &ModelOptions::default())),
        lens: false,
    },
    ModelKind {
        id: "ccg",
        title: "centrifugal, Coriolis and gravity torques",
        build: |r| terminal(r).map(|_| newton_euler::ccg_model(r, Terms::default(), &["H*"], &ModelOptions::default())),
        lens: false,
    },
    ModelKind {
        id: "ddm",
        title: "direct dynamic model",
        build: |r| {
            terminal(r).map(|_| direct::direct_dynamic_model(r, Terms::default(), &["QDP*"], &ModelOptions::default()))
        },
        lens: false,
    },
    ModelKind {
        id: "mpi",
        title: "IGM matrices Uj",
        build: |r| terminal(r).map(|n| geometric::igm_matrices(r, n, false, &["*"], &ModelOptions::default())),
        lens: false,
    },
];

/// The model kind named `id`.
pub fn model_kind(id: &str) -> Option<&'static ModelKind> {
    MODEL_KINDS.iter().find(|k| k.id == id)
}
