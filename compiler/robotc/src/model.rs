//! `robotc model` and `robotc eval`: generate a model of a robot, emit it in a language, or
//! evaluate it numerically.

use std::collections::BTreeMap;
use std::path::Path;

use clap::ValueEnum;
use robotc_ir::Robot;
use robotc_models::dynamic::{self, Terms};
use robotc_models::geometric::{self, FrameId};
use robotc_models::{AngleSums, ModelListing, ModelOptions};
use robotc_models::{kinematic, loops};

/// The models, named as the guide's file extensions (appendix 5.1).
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Model {
    /// Transformation matrices iTj, expanded (5.5.1).
    Trm,
    /// The fast geometric model, with intermediate variables (5.5.2).
    Fgm,
    /// The transformation matrices for the inverse geometric model, Uk = T[k, n] (5.5.5).
    Mpi,
    /// The same in the backward direction, Uk = T[0, n−k] (outputs `UBkrs`).
    MpiBackward,
    /// The inverse geometric model by Paul's method (2.3.3, 5.5.6): every solution in closed
    /// form, of the chain to `--link`, with `--known` and `--satisfy` (docs/models/
    /// inverse-geometric.md).
    Pau,
    /// The inverse geometric model by Pieper's method (2.3.6, 5.5.3): three intersecting
    /// revolute axes or three prismatic joints.
    Pie,
    /// The general method symbolically (Raghavan and Roth, Appendix 1, 5.5.4): X, Y, A, B of
    /// (A1-4), the reduction (A1-17), E (A1-8) and Σ (A1-13), up to `--stop`.
    Rag,
    /// The numeric general method (Raghavan and Roth, Appendix 1, 5.5.4): every real solution
    /// of a six-joint chain with numeric geometry, for up to ten poses; `robotc eval` only.
    Ragn,
    /// The inverse geometric model by the method that applies: Pieper's, else Paul's, else the
    /// general one; the output says which and why.
    Igm,
    /// The Jacobian iJr of link r (`--link`) projected in frame i (`--projection`) via frame j
    /// (`--via`), as the product L·J (5.6.1).
    Jac,
    /// The determinant of the Jacobian or of a sub-matrix (`--remove-rows`, `--remove-cols`),
    /// factorised (5.6.2).
    Det,
    /// The inverse of the Jacobian or of a sub-matrix (5.6.3).
    Inv,
    /// The link velocities W, V (5.6.4).
    Vel,
    /// The link accelerations WP, VP (5.6.5).
    Acc,
    /// The accelerations with q̈ = 0: J̇q̇ of each link (5.6.6).
    Jpqp,
    /// The geometric constraint equations of the loops, k+BTk − I4 (5.5.7).
    Cgel,
    /// The explicit solution of the loops where it exists: passive joints as functions of the
    /// active ones (Appendix 3).
    LoopSolution,
    /// The kinematic constraint equations: Wa, Wp, Wac, Wpc, Wc, Psi, Phi (2.36), (2.40), 5.6.7.
    Ckel,
    /// Their resolution W = −Wp⁻¹ Wa (2.39), 5.6.8.
    Ickel,
    /// The inverse dynamic model by Newton–Euler: GAMj, and the reactions Ekj, Nkj with
    /// `--outputs 'GAM*,E*,N*'` (5.7.1).
    Dyn,
    /// The inertia matrix A by the composite-link algorithm: the lower triangle Aij (5.7.3).
    Inm,
    /// The dynamic coefficients of Γ = A q̈ + B q̇q̇ + C q̇² + Q by Lagrange: Aij, Bijk, Cij, Qj,
    /// and the torques GAMj with `--outputs 'GAM*'` (5.7.2, appendix 2).
    Lag,
    /// The centrifugal, Coriolis and gravity torques H = Γ(q̈ = 0) (5.7.4).
    Ccg,
    /// The load decomposition: the gravitational, centrifugal and Coriolis, and inertial loads
    /// of every joint, resultant (GGj, GCj, GIj) and partial per link (GGj_i, …), friction GFj,
    /// the total GAMj and the motor-shaft torque GMj = GAMj / GRj (docs/models/loads.md).
    Loads,
    /// The direct dynamic model: the joint accelerations QDPj from the torques GAMj, by the
    /// recursive algorithm of Appendix 4, without inverting A; elastic joints take −Kj qj
    /// (5.7.5).
    Ddm,
    /// Closed loops: the torques Γm of the active joints, Γa + Wᵀ Γp (4.39), from the positions
    /// of every joint and the velocities and accelerations of the active ones.
    DynClosed,
    /// Closed loops: the inertia matrix Ac of the active joints (4.48).
    InmClosed,
    /// Closed loops: Hc, the centrifugal, Coriolis and gravity torques of the active joints
    /// (4.49).
    CcgClosed,
    /// Closed loops: q̈a = Ac⁻¹(Γm − Hc), by a generated Cholesky solve.
    DdmClosed,
    /// Computed-torque control (3.121)–(3.124): GAMj = Newton–Euler at (q, q̇) with q̈ = w,
    /// w = QDPD + KD (QPD − QP) + KP (QD − q); the active joints of a closed-loop robot.
    Ctc,
    /// The predictive computed-torque law (3.125): Newton–Euler at (qd, q̇d) with q̈ = w.
    CtcPredictive,
    /// Gravity compensation: GAMj = Newton–Euler at (q, 0, 0).
    Gravity,
    /// Feed-forward torque: GAMj = Newton–Euler at the desired state (QD, QPD, QDPD).
    Feedforward,
    /// Operational-space decoupling control (3.126)–(3.143) of frame `--link` (default: the
    /// last): Newton–Euler with q̈ = J⁻¹(W − J̇q̇), J⁻¹ through iJn,j (`--projection i --via j`,
    /// default: a pair with a symbolic inverse, 3J6,4 for the RX-90).
    CtcOperational,
    /// The dynamic identification model Γ = D K: DGiKj, element i of the column of the
    /// parameter Kj, for the standard inertial, rotor and friction parameters (5.8.3).
    Dim,
    /// The filtered dynamic identification model Γ = [d/dt D1 + D2] K: DEPiKj (D1) and DLQiKj
    /// (D2), without q̈ (5.8.4, appendix 5).
    Fdi,
    /// The energy identification model H = h K: the coefficients HKi of the inertial
    /// parameters and rotor inertias in the total energy (3.109)–(3.112), 5.8.2.
    Eim,
    /// The power identification model Γᵀq̇ = ḣ K: DHKi = dHKi/dt (3.113).
    Pim,
}

impl Model {
    /// Whether the model is a control law (which the controller formats emit).
    pub fn is_control_law(self) -> bool {
        matches!(self, Model::Ctc | Model::CtcPredictive | Model::Gravity | Model::Feedforward | Model::CtcOperational)
    }

    pub fn extension(self) -> &'static str {
        match self {
            Model::Trm => "trm",
            Model::Fgm => "fgm",
            Model::Mpi | Model::MpiBackward => "mpi",
            Model::Pau => "pau",
            Model::Pie => "pie",
            Model::Rag => "rag",
            Model::Ragn => "ragn",
            Model::Igm => "igm",
            Model::Jac => "jac",
            Model::Det => "det",
            Model::Inv => "inv",
            Model::Vel => "vel",
            Model::Acc => "acc",
            Model::Jpqp => "jpqp",
            Model::Cgel => "cgel",
            Model::LoopSolution => "sol",
            Model::Ckel => "ckel",
            Model::Ickel => "ickel",
            Model::Dyn => "dyn",
            Model::Inm => "inm",
            Model::Lag => "lag",
            Model::Ccg => "ccg",
            Model::Loads => "loads",
            Model::Ddm => "ddm",
            Model::DynClosed => "dyn-closed",
            Model::InmClosed => "inm-closed",
            Model::CcgClosed => "ccg-closed",
            Model::DdmClosed => "ddm-closed",
            Model::Ctc => "ctc",
            Model::CtcPredictive => "ctc-predictive",
            Model::Gravity => "gravity",
            Model::Feedforward => "feedforward",
            Model::CtcOperational => "ctc-operational",
            Model::Dim => "dim",
            Model::Fdi => "fdi",
            Model::Eim => "eim",
            Model::Pim => "pim",
        }
    }

    /// The outputs a model keeps when `--outputs` is not given: every output, except for the
    /// dynamic models, whose reactions are asked for by name, and `jac`, whose joint velocities
    /// `VQPk` are.
    pub fn default_outputs(self) -> &'static str {
        match self {
            Model::Jac => kinematic::jacobian::DEFAULT_OUTPUTS,
            Model::Dyn => "GAM*",
            Model::Ccg => "H*",
            Model::Ddm => "QDP*",
            Model::DynClosed => "GAM*",
            Model::CcgClosed => "H*",
            Model::Ctc | Model::CtcPredictive | Model::Gravity | Model::Feedforward | Model::CtcOperational => "GAM*",
            _ => "*",
        }
    }
}

/// `--without`: the optional terms of the dynamic table a dynamic model leaves out.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum TermArg {
    /// FS sign(q̇) + FV q̇.
    Friction,
    /// IA q̈.
    RotorInertia,
    /// FX … CZ.
    Wrench,
}

/// The [`Terms`] left after `--without`.
pub fn terms_without(without: &[TermArg]) -> Terms {
    Terms {
        friction: !without.contains(&TermArg::Friction),
        rotor_inertia: !without.contains(&TermArg::RotorInertia),
        wrench: !without.contains(&TermArg::Wrench),
    }
}

/// `--angle-sums`: how sines and cosines of sums of angles are written ([`AngleSums`]).
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum AngleSumsArg {
    /// C23 = cos(t2 + t3) across parallel axes (the guide's customized form).
    Contracted,
    /// C2·C3 − S2·S3, as (1.3) multiplies them.
    Expanded,
}

impl From<AngleSumsArg> for AngleSums {
    fn from(a: AngleSumsArg) -> AngleSums {
        match a {
            AngleSumsArg::Contracted => AngleSums::Contracted,
            AngleSumsArg::Expanded => AngleSums::Expanded,
        }
    }
}

impl From<Emit> for robotc_codegen::Format {
    fn from(e: Emit) -> robotc_codegen::Format {
        use robotc_codegen::Format as F;
        match e {
            Emit::Listing => F::Listing,
            Emit::C => F::C,
            Emit::Rust => F::Rust,
            Emit::RustNoStd => F::RustNoStd,
            Emit::Python => F::Python,
            Emit::Numpy => F::Numpy,
            Emit::Matlab => F::Matlab,
            Emit::Fortran => F::Fortran,
            Emit::Julia => F::Julia,
            Emit::Json => F::Json,
            Emit::RustController => F::RustController,
            Emit::RustControllerNoStd => F::RustControllerNoStd,
            Emit::CController => F::CController,
            Emit::PythonController => F::PythonController,
        }
    }
}

/// The output formats of `robotc model`.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Emit {
    /// SYMORO+'s customized text form with the operation count.
    Listing,
    C,
    Rust,
    /// Rust for `#![no_std]` crates: math through the `libm` crate.
    RustNoStd,
    Python,
    /// Python on numpy arrays.
    Numpy,
    Matlab,
    Fortran,
    Julia,
    Json,
    /// A control law as a typed Rust module: `Params`, `Gains`, `State`, `Reference`,
    /// `Controller::torque` (docs/models/control.md).
    RustController,
    /// The same for `#![no_std]` crates: math through the `libm` crate.
    RustControllerNoStd,
    /// A control law as a typed C header and source.
    CController,
    /// A control law as a typed Python module (dataclasses, `Controller.torque`).
    PythonController,
}

impl Emit {
    /// Whether this is a controller module format, which only the control laws have.
    pub fn is_controller(self) -> bool {
        robotc_codegen::Format::from(self).is_controller()
    }

    /// The controller module format of a language (`rust` → `rust-controller`, …), itself for
    /// a controller format, none for a language without one.
    pub fn controller(self) -> Option<Emit> {
        match self {
            Emit::Rust | Emit::RustController => Some(Emit::RustController),
            Emit::RustNoStd | Emit::RustControllerNoStd => Some(Emit::RustControllerNoStd),
            Emit::C | Emit::CController => Some(Emit::CController),
            Emit::Python | Emit::PythonController => Some(Emit::PythonController),
            _ => None,
        }
    }
}

/// A frame as the command line names it: its number (−1 the world frame through Z, 0 the base)
/// or its name in the description (`j3`, `tool`, `wrist.1`, `base`, `world`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FrameRef {
    Number(FrameId),
    Name(String),
}

impl std::str::FromStr for FrameRef {
    type Err = String;

    fn from_str(text: &str) -> Result<FrameRef, String> {
        let text = text.trim();
        if text.is_empty() {
            return Err("a frame is a number or a name".to_string());
        }
        Ok(text.parse().map(FrameRef::Number).unwrap_or_else(|_| FrameRef::Name(text.to_string())))
    }
}

impl From<FrameId> for FrameRef {
    fn from(j: FrameId) -> FrameRef {
        FrameRef::Number(j)
    }
}

impl FrameRef {
    /// The frame's number in `robot`: a name of the description first, then `base` (0) and
    /// `world` (−1). Numbers are checked where the model takes them ([`check_frames`]).
    pub fn resolve(&self, robot: &Robot) -> Result<FrameId, String> {
        let name = match self {
            FrameRef::Number(j) => return Ok(*j),
            FrameRef::Name(name) => name,
        };
        if let Some(f) = robot.frame_by_name(name) {
            return Ok(f.j as FrameId);
        }
        match name.as_str() {
            "base" => Ok(0),
            "world" => Ok(-1),
            _ => {
                let frames: Vec<String> = robot.frames.iter().map(|f| format!("{} ({})", f.name, f.j)).collect();
                Err(format!(
                    "no frame `{name}` in {}: its frames are world (-1), base (0), {}",
                    robot.name,
                    frames.join(", ")
                ))
            }
        }
    }
}

/// Parses `i:j,k:l`, each frame a number or a name ([`FrameRef`]): the syntax of `--frames`
/// (and of the manifest's `frames`).
pub fn parse_frames(robot: &Robot, text: &str) -> Result<Vec<(FrameId, FrameId)>, String> {
    text.split(',')
        .map(|pair| {
            let (i, j) = pair.trim().split_once(':').ok_or_else(|| format!("`{pair}`: write frame pairs as `i:j`"))?;
            let frame = |s: &str| s.parse::<FrameRef>().and_then(|f| f.resolve(robot));
            Ok((frame(i)?, frame(j)?))
        })
        .collect()
}

/// The default frames: 0Tn for the last frame of the tree.
fn default_frames(robot: &Robot) -> Vec<(FrameId, FrameId)> {
    vec![(0, robot.n_links() as FrameId)]
}

fn check_frames(robot: &Robot, frames: &[(FrameId, FrameId)]) -> Result<(), String> {
    let last = robot.n_frames() as FrameId;
    for &(i, j) in frames {
        for f in [i, j] {
            if f < -1 || f > last {
                return Err(format!(
                    "frame {f} does not exist: {} has frames -1 (world), 0 (base) … {last}",
                    robot.name
                ));
            }
        }
    }
    Ok(())
}

/// What to build, besides the model: the choices of `robotc model` / `robotc eval`.
#[derive(Clone, Debug, Default)]
pub struct Request<'a> {
    /// `--frames i:j,…` (geometric models).
    pub frames: Option<&'a str>,
    /// `--outputs`: names or prefixes.
    pub outputs: Option<&'a str>,
    /// `--link r` (Jacobian models; default: the last frame of the tree).
    pub link: Option<FrameRef>,
    /// `--projection i` (default 0).
    pub projection: Option<FrameRef>,
    /// `--via j` (default: the projection frame).
    pub via: Option<FrameRef>,
    /// `--remove-rows`, `--remove-cols`: 1-based rows and columns removed for `det`, `inv`.
    pub remove_rows: Vec<usize>,
    pub remove_cols: Vec<usize>,
    /// `--without`: the dynamic models' optional terms.
    pub terms: Terms,
    /// `--base`: [`build`] builds the model on the robot with its base parameters
    /// ([`base_robot`]); the identification models take the base parameters' columns.
    ///
    /// [`base_robot`]: robotc_models::identification::base_symbolic::base_robot
    pub base: bool,
}

/// The columns of the identification models: the base parameters (`XXR6`, …) with `--base`,
/// else the standard ones (`XX6`, …), with the rotor inertias and friction parameters that
/// `--without` keeps (the energy models skip friction).
pub fn identification_columns(
    robot: &Robot,
    request: &Request<'_>,
) -> Vec<robotc_models::identification::dynamic_model::Column> {
    use robotc_models::identification::dynamic_model::{base_columns, standard_columns};
    if request.base { base_columns(robot, request.terms) } else { standard_columns(robot, request.terms) }
}

/// `--link`, `--projection`, `--via` of a request, resolved to numbers.
fn requested_frames(robot: &Robot, request: &Request<'_>) -> Result<[Option<FrameId>; 3], String> {
    let resolve = |f: &Option<FrameRef>| f.as_ref().map(|f| f.resolve(robot)).transpose();
    Ok([resolve(&request.link)?, resolve(&request.projection)?, resolve(&request.via)?])
}

/// The Jacobian's frames (r, i, j) of a request, checked.
fn jacobian_frames(robot: &Robot, request: &Request<'_>) -> Result<(FrameId, FrameId, FrameId), String> {
    let [r, i, j] = requested_frames(robot, request)?;
    let r = r.unwrap_or(robot.n_links() as FrameId);
    let i = i.unwrap_or(0);
    let j = j.unwrap_or(i);
    check_frames(robot, &[(i, r), (j, j)])?;
    if r < 1 {
        return Err(format!("--link {r}: the Jacobian is of a moving link (1 … {})", robot.n_frames()));
    }
    Ok((r, i, j))
}

/// What the user must know about a built model beyond its listing: for `inv` (5.6.3) and
/// `ickel` (5.6.8), which route the inverse takes ("symbolic", "block-triangular", or a
/// "generated numeric LU solve" that the emitted code performs itself); with `--base` on a
/// closed-loop robot, that a model of the equivalent tree is not preserved.
pub fn note(robot: &Robot, model: Model, request: &Request<'_>, options: &ModelOptions) -> Option<String> {
    use kinematic::inverse::{InverseKind, inverse_kind};
    let closed_model = matches!(
        model,
        Model::DynClosed | Model::InmClosed | Model::CcgClosed | Model::DdmClosed | Model::Ckel | Model::Ickel
    ) || model.is_control_law();
    if request.base && !robot.loops.is_empty() && !closed_model {
        return Some(format!(
            "{} has loops: its base parameters keep the torques of the active joints (`--model dyn-closed \
             --base`, 4.39); this model of the equivalent tree is not the one of the standard parameters",
            robot.name
        ));
    }
    if model == Model::Ickel && !robot.loops.is_empty() {
        return Some(match loops::loop_resolution_route(robot, options) {
            loops::LoopResolutionRoute::Symbolic => {
                "W = -Wp^-1 Wa is symbolic (closed-form blocks of at most 3 passive joints)".into()
            }
            loops::LoopResolutionRoute::NumericLu => {
                "a block has more than 3 passive joints: the listing computes WArc, \
                 WPrc and W = -Wp^-1 Wa by a generated numeric LU solve (the emitted code solves it)"
                    .into()
            }
            loops::LoopResolutionRoute::Unsolvable => "Wp is not square: W = -Wp^-1 Wa does not exist".into(),
        });
    }
    if model != Model::Inv {
        return None;
    }
    let (r, i, j) = jacobian_frames(robot, request).ok()?;
    let kind = inverse_kind(robot, r, i, j, &request.remove_rows, &request.remove_cols, options);
    Some(match kind {
        InverseKind::Symbolic => "the inverse is symbolic (adjugate over the determinant)".into(),
        InverseKind::BlockTriangular => "the inverse is symbolic, block-triangular: by the form (2.46)-(2.47)".into(),
        InverseKind::Numeric => {
            let columns = kinematic::jacobian::jacobian_columns(robot, r).len();
            let kept = |n: usize, removed: &[usize]| (1..=n).filter(|x| !removed.contains(x)).count();
            let square = kept(6, &request.remove_rows) == kept(columns, &request.remove_cols);
            if square {
                "the matrix is neither small nor block-triangular: the listing computes JJrs and the inverse JIrs \
                 by a generated numeric LU solve (the emitted code inverts it)"
                    .into()
            } else {
                "the matrix is not square: it has no inverse, the outputs JJrs are the matrix itself".into()
            }
        }
    })
}

/// Builds a model of `robot`.
pub fn build(
    robot: &Robot,
    model: Model,
    request: &Request<'_>,
    options: &ModelOptions,
) -> Result<ModelListing, String> {
    // `--base`: every model is built on the robot that carries its base parameters
    let based;
    let robot = if request.base {
        use robotc_models::identification::base_symbolic::{base_parameters, base_robot};
        based = base_robot(robot, &base_parameters(robot));
        &based
    } else {
        robot
    };
    let frames = match request.frames {
        Some(text) => parse_frames(robot, text)?,
        None => default_frames(robot),
    };
    check_frames(robot, &frames)?;
    let patterns: Vec<&str> = request.outputs.unwrap_or(model.default_outputs()).split(',').map(str::trim).collect();
    let (rows, cols) = (request.remove_rows.as_slice(), request.remove_cols.as_slice());
    let listing = match model {
        Model::Trm => geometric::transformation_matrix(robot, &frames, &patterns, options),
        Model::Fgm => geometric::fast_geometric_model(robot, &frames, &patterns, options),
        Model::Jac => {
            let (r, i, j) = jacobian_frames(robot, request)?;
            kinematic::jacobian::jacobian_model(robot, r, i, j, &patterns, options)
        }
        Model::Det => {
            let (r, i, j) = jacobian_frames(robot, request)?;
            kinematic::determinant::determinant_model(robot, r, i, j, rows, cols, &patterns, options)
        }
        Model::Inv => {
            let (r, i, j) = jacobian_frames(robot, request)?;
            kinematic::inverse::inverse_model(robot, r, i, j, rows, cols, &patterns, options)
        }
        Model::Vel => kinematic::velocities::velocity_model(robot, &patterns, options),
        Model::Acc => kinematic::accelerations::acceleration_model(robot, &patterns, options),
        Model::Jpqp => kinematic::jpqp::jpqp_model(robot, &patterns, options),
        Model::Cgel | Model::LoopSolution | Model::Ckel | Model::Ickel if robot.loops.is_empty() => {
            return Err(format!("{} has no closed loop: the loop models do not apply", robot.name));
        }
        Model::Cgel => loops::constraint_model(robot, &patterns, options),
        Model::LoopSolution => loops::explicit_model(robot, &patterns, options),
        Model::Ckel => loops::kinematic_constraints_model(robot, &patterns, options),
        Model::Ickel => loops::loop_resolution_model(robot, &patterns, options).ok_or_else(|| {
            format!("W = -Wp^-1 Wa of {} does not exist: Wp is not square (see `--model ckel`)", robot.name)
        })?,
        Model::Dyn => dynamic::newton_euler::inverse_dynamic_model(robot, request.terms, &patterns, options),
        Model::Inm => dynamic::inertia_matrix::inertia_matrix_model(robot, request.terms, &patterns, options),
        Model::Lag => dynamic::lagrange::lagrange_model(robot, request.terms, &patterns, options),
        Model::Ccg => dynamic::newton_euler::ccg_model(robot, request.terms, &patterns, options),
        Model::Loads => dynamic::partial_loads::partial_loads_model(robot, request.terms, &patterns, options),
        Model::Ddm => dynamic::direct::direct_dynamic_model(robot, request.terms, &patterns, options),
        Model::Dim => {
            robotc_models::identification::dynamic_model::dynamic_identification(
                robot,
                &identification_columns(robot, request),
                &patterns,
                options,
            )
            .listing
        }
        Model::Fdi => {
            robotc_models::identification::filtered_model::filtered_identification(
                robot,
                &identification_columns(robot, request),
                &patterns,
                options,
            )
            .listing
        }
        Model::Eim | Model::Pim => {
            use robotc_models::identification::energy::{energy_identification_model, power_identification_model};
            let columns = identification_columns(robot, request);
            let model_fn = if model == Model::Eim { energy_identification_model } else { power_identification_model };
            model_fn(robot, &columns, &patterns, options).map_err(|e| format!("{}: {e}", robot.name))?
        }
        Model::DynClosed | Model::InmClosed | Model::CcgClosed | Model::DdmClosed => {
            use dynamic::closed_loop::{ClosedLoopModel as C, closed_loop_model};
            let kind = match model {
                Model::DynClosed => C::InverseDynamics,
                Model::InmClosed => C::InertiaMatrix,
                Model::CcgClosed => C::Ccg,
                _ => C::DirectDynamics,
            };
            closed_loop_model(robot, kind, request.terms, &patterns, options)
                .map_err(|e| format!("{}: {e}", robot.name))?
        }
        Model::Ctc | Model::CtcPredictive | Model::Gravity | Model::Feedforward => {
            use robotc_models::control::{Law, control_model};
            let law = match model {
                Model::Ctc => Law::ComputedTorque,
                Model::CtcPredictive => Law::Predictive,
                Model::Gravity => Law::Gravity,
                _ => Law::FeedForward,
            };
            control_model(robot, law, request.terms, &patterns, options).map_err(|e| format!("{}: {e}", robot.name))?
        }
        Model::CtcOperational => {
            let [link, projection, via] = requested_frames(robot, request)?;
            robotc_models::control::operational::operational_model(
                robot,
                link,
                projection,
                via,
                request.terms,
                &patterns,
                options,
            )
            .map_err(|e| format!("{}: {e}", robot.name))?
        }
        Model::Pau | Model::Pie | Model::Rag | Model::Ragn | Model::Igm => {
            return Err(format!(
                "`{}` is not a listing of expressions: `robotc model` and `robotc eval` build it (crate::igm)",
                model.extension()
            ));
        }
        Model::Mpi | Model::MpiBackward => {
            // The chain from the base to the terminal frame of the (single) pair 0:n.
            let &[(0, terminal)] = frames.as_slice() else {
                return Err("the mpi model takes one pair `0:n` (the chain from the base to frame n)".to_string());
            };
            geometric::igm_matrices(robot, terminal, model == Model::MpiBackward, &patterns, options)
        }
    };
    if let Some(solve) = &listing.solve
        && !solve.outputs().iter().any(|x| patterns.iter().any(|p| robotc_symbolic::optimize::matches(p, x)))
    {
        return Err(format!(
            "no output matches `{}` (the numeric solve gives {} whole)",
            patterns.join(","),
            solve.equation()
        ));
    }
    if listing.intermediates == listing.assignments.len() {
        return Err(format!("no output matches `{}`", patterns.join(",")));
    }
    Ok(listing)
}

/// The model as text in the chosen format: `(file name, text)` pairs. A controller format
/// takes a control law ([`check_format`]).
pub fn emit(robot: &Robot, model: Model, listing: &ModelListing, format: Emit) -> Vec<(String, String)> {
    robotc_generate::listing::files(robot, model.extension(), listing, &[format.into()])
}

/// An error unless `model` can be emitted in `format`: the controller formats take the
/// control laws only.
pub fn check_format(model: Model, format: Emit) -> Result<(), String> {
    if format.is_controller() && !model.is_control_law() {
        let name = clap::ValueEnum::to_possible_value(&format).map(|p| p.get_name().to_string()).unwrap_or_default();
        return Err(format!(
            "--format {name} is for the control laws (ctc, ctc-predictive, gravity, feedforward, ctc-operational), \
             not `{}`",
            model.extension()
        ));
    }
    Ok(())
}

/// Evaluates a model at `values` (symbol name → number, read from `source`); symbols with a
/// value in the spec need not be given. Every symbol without a value is named at once, in table
/// order. Returns output name → value, and the condition of the listing's numeric solve if it
/// has one. A singular solve or a division by zero (to working precision) is an error: the
/// outputs would have no correct digit.
pub fn evaluate(
    listing: &ModelListing,
    values: &BTreeMap<String, f64>,
    source: &Path,
) -> Result<(BTreeMap<String, f64>, Option<robotc_models::Condition>), String> {
    let graph = &listing.graph;
    let missing = std::cell::RefCell::new(std::collections::BTreeSet::new());
    let run = listing.run_checked(&|s| {
        let info = graph.symbol_info(s);
        values.get(&info.name).copied().or_else(|| {
            // a stand-in, so that the run goes on and meets every missing symbol
            info.value.is_none().then(|| {
                missing.borrow_mut().insert(s);
                1.0
            })
        })
    });
    let missing = missing.into_inner();
    if !missing.is_empty() {
        let names: Vec<&str> = missing.iter().map(|&s| graph.symbol_info(s).name.as_str()).collect();
        return Err(format!(
            "no value for {} symbol(s): {}; give them in {} (`{{\"{}\": 0.1, …}}`)",
            names.len(),
            names.join(", "),
            source.display(),
            names[0]
        ));
    }
    let run = run.map_err(|e| format!("{e}; no output is printed"))?;
    let bad: Vec<String> =
        run.outputs.iter().filter(|(_, v)| !v.is_finite()).map(|(name, v)| format!("`{name}` = {v}")).collect();
    if !bad.is_empty() {
        return Err(format!(
            "the model is not finite at the values of {}: {} (a division by zero or an overflow at these values)",
            source.display(),
            bad.join(", ")
        ));
    }
    Ok((run.outputs.into_iter().collect(), run.condition))
}

/// Refuses a listing that holds a non-finite constant: generated code never says `INFINITY` or
/// `NAN` (the front end reports the values at fault first, E0203–E0207; this is the last guard).
pub fn refuse_non_finite(listing: &ModelListing) -> Result<(), String> {
    match robotc_symbolic::non_finite_constant(&listing.graph, &listing.assignments) {
        Some((name, value)) => Err(format!(
            "the model holds a non-finite constant ({value} in `{name}`): check the values of the description"
        )),
        None => Ok(()),
    }
}

/// A flat JSON object of symbol values (`--values`): name → number.
pub fn read_values(path: &Path) -> Result<BTreeMap<String, f64>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let json: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: not JSON: {e}", path.display()))?;
    let object =
        json.as_object().ok_or_else(|| format!("{}: expected an object {{\"name\": number}}", path.display()))?;
    object
        .iter()
        .map(|(k, v)| {
            v.as_f64()
                .filter(|x| x.is_finite())
                .map(|x| (k.clone(), x))
                .ok_or_else(|| format!("{}: `{k}` is not a finite number", path.display()))
        })
        .collect()
}
