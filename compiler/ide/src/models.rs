//! The table of model kinds that hover and code lenses show. A model joins the IDE by adding
//! a row here: the server needs no change.
//!
//! The inverse geometric model (guide 2.3) is not a [`ModelListing`] (a closed form is a
//! sequence of steps with branches; the general method is numeric), so it has its own small
//! entry, [`IGM`]: the robot's hover and its code lens say what [`igm_summary`] finds.

use robotc_ir::Robot;
use robotc_models::dynamic::{Terms, direct, inertia_matrix, lagrange, newton_euler};
use robotc_models::inverse_geometric::{self as igm, Choice, Method, Refusal, Request};
use robotc_models::{ModelListing, ModelOptions, geometric, kinematic};

pub use robotc_generate::igm::method_title;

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

/// The inverse geometric model's entry: shown on a robot's hover and as a code lens.
pub struct IgmKind {
    /// The `--model` name of `robotc model` (`igm`: the automatic choice of the method).
    pub id: &'static str,
    /// The guide's name for it.
    pub title: &'static str,
}

/// The inverse geometric model (guide 2.3): the method [`igm::automatic`] chooses for the
/// chain from the base to the last frame, and its number of solutions in general position; its
/// lens generates it as `robotc model --model igm` does ([`igm_files`]).
pub const IGM: IgmKind = IgmKind { id: "igm", title: "inverse geometric model" };

/// What the IDE says of a robot's inverse geometric model.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum IgmSummary {
    /// A closed form (Pieper's or Paul's method) and its number of solutions in general
    /// position ([`igm::ClosedForm::generic_count`]).
    ClosedForm { method: Method, solutions: usize },
    /// No closed form: the general method (Appendix 1), numeric.
    General,
    /// No method gives the chain: why, in short.
    Refused(String),
}

/// The longest refusal shown (characters); the command line gives the whole text.
const REASON_CHARS: usize = 140;

impl IgmSummary {
    /// `Pieper's method (`pie`), 8 solutions in general`.
    pub fn text(&self) -> String {
        match self {
            IgmSummary::ClosedForm { method, solutions } => {
                let s = if *solutions == 1 { "" } else { "s" };
                format!("{} (`{}`), {solutions} solution{s} in general", method_title(*method), method.id())
            }
            IgmSummary::General => "no closed form: the general method (`rag`, numeric `ragn`)".to_string(),
            IgmSummary::Refused(reason) => format!("none: {reason}"),
        }
    }
}

/// The refusal, its obstacle then its hint, cut to [`REASON_CHARS`].
fn short_reason(r: &Refusal) -> String {
    let text = r.to_string();
    if text.chars().count() <= REASON_CHARS {
        return text;
    }
    let cut: String = text.chars().take(REASON_CHARS).collect();
    format!("{}… (`robotc model --model igm` says more)", cut.trim_end())
}

/// The inverse geometric model of the chain from the base to the last frame, with every joint
/// unknown and the default elements of U0 (2.3.5), by the automatic choice of the method, the
/// active joints off the direct path of a closed-loop robot appended (2.3.8): what the lens's
/// command ([`igm_files`]) generates.
pub fn igm_summary(robot: &Robot) -> IgmSummary {
    let p = match igm::problem(robot, &Request::default()) {
        Ok(p) => p,
        Err(r) => return IgmSummary::Refused(short_reason(&r)),
    };
    match igm::automatic(&p) {
        // with the active joints off the direct path (2.3.8), as `robotc model --model igm` builds it
        Ok(Choice::ClosedForm(m)) => match igm::loops::with_loop_joints(robot, &p, m) {
            Ok(m) => IgmSummary::ClosedForm { method: m.method, solutions: m.generic_count() },
            Err(r) => IgmSummary::Refused(short_reason(&r)),
        },
        Ok(Choice::General(_)) => IgmSummary::General,
        Err(r) => IgmSummary::Refused(short_reason(&r)),
    }
}

/// The inverse geometric model of the chain from the base to the last frame by the automatic
/// choice, as `robotc model --model igm` writes it with the default options: the listing and
/// the C files, named after [`IGM`]'s id (the method is in their headers).
pub fn igm_files(robot: &Robot) -> Result<Vec<(String, String)>, String> {
    use robotc_generate::igm::{Built, build, emit, refused};
    let problem = igm::problem(robot, &Request::default())
        .map_err(|r| refused(robot, None, igm::problem::end_effector(robot), &r))?;
    match build(robot, None, &problem)? {
        Built::ClosedForm(m) => {
            use robotc_codegen::igm::Format;
            Ok(emit(&m, IGM.id, &[Format::Listing, Format::C]).files)
        }
        Built::General(_) => {
            use robotc_codegen::Format;
            let listing = igm::general::general_listing(&problem, igm::general::Stop::A13, &ModelOptions::default())
                .map_err(|r| refused(robot, Some(Method::General), problem.terminal, &r))?;
            Ok(robotc_generate::listing::files(robot, IGM.id, &listing, &[Format::Listing, Format::C]))
        }
    }
}
