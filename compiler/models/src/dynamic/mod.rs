//! Dynamic models (guide chapters 3 and 4, appendices 2 and 4, 5.7): one module per model,
//! named as the guide's menu names it.
//!
//! - [`newton_euler`]: the inverse dynamic model by Newton–Euler, customized (3.46)–(3.58),
//!   trees (4.1)–(4.10), `dyn` (5.7.1); with q̈ = 0 it is H, the centrifugal, Coriolis and
//!   gravity torques, `ccg` (3.104, 5.7.4);
//! - [`inertia_matrix`]: A by the composite-link algorithm (3.96)–(3.103), `inm` (5.7.3);
//! - [`lagrange`]: the dynamic coefficients A, B, C, Q of Γ = A q̈ + B q̇q̇ + C q̇² + Q
//!   (A2.1)–(A2.4), B and C by exact differentiation of A, `lag` (5.7.2);
//! - [`direct`]: the direct dynamic model q̈ = f(q, q̇, Γ) by the recursive articulated-body
//!   method of appendix 4, without inverting A, elastic joints included, `ddm` (5.7.5);
//! - [`partial_loads`]: each joint's torque split into gravitational, centrifugal and Coriolis,
//!   and inertial loads, each the sum of the partial loads of the links it carries, and the
//!   torque on the motor shaft, `loads` (the partial-loads paper's (80)–(82), (54)).
//!
//! What every dynamic model shares: the link parameters of the dynamic table (5.4.1.2),
//! lowered ([`LinkParams`]), and the choice of the terms a model includes ([`Terms`]).

pub mod closed_loop;
pub mod direct;
pub mod inertia_matrix;
pub mod lagrange;
pub mod newton_euler;
pub mod partial_loads;

use robotc_ir::{Link, Robot};
use robotc_symbolic::{ExprId, Graph};

use crate::kinematic::velocities::Vec3;
use crate::lower::{SymbolMap, lower_expr};

/// Which optional terms of the dynamic table a model includes. A term left out is taken as 0
/// whatever the description says, so the same robot gives the models "with and without
/// friction" that users compare.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Terms {
    /// FS sign(q̇j) + FV q̇j (3.44).
    pub friction: bool,
    /// IAj q̈j (3.44).
    pub rotor_inertia: bool,
    /// FX … CZ, the wrench of the links on the environment (5.4.1.3).
    pub wrench: bool,
}

impl Default for Terms {
    fn default() -> Self {
        Terms { friction: true, rotor_inertia: true, wrench: true }
    }
}

impl Terms {
    /// Every optional term left out.
    pub const NONE: Terms = Terms { friction: false, rotor_inertia: false, wrench: false };
}

/// The dynamic parameters of one link, lowered (0 where [`Terms`] leaves a term out).
#[derive(Clone, Copy, Debug)]
pub struct LinkParams {
    /// XX, XY, XZ, YY, YZ, ZZ: jJj about the origin of frame j.
    pub inertia: [ExprId; 6],
    /// MX, MY, MZ: jMSj.
    pub ms: Vec3,
    /// M.
    pub mass: ExprId,
    /// IA.
    pub ia: ExprId,
    /// FV, FS.
    pub fv: ExprId,
    /// FS.
    pub fs: ExprId,
    /// FX, FY, FZ: the force of link j on the environment, in frame j.
    pub force: Vec3,
    /// CX, CY, CZ: the moment of link j on the environment, about Oj, in frame j.
    pub moment: Vec3,
}

impl LinkParams {
    /// The parameters of `link`, with the terms `terms` leaves out set to 0.
    pub fn of(link: &Link, g: &mut Graph, symbols: &SymbolMap, terms: Terms) -> LinkParams {
        let mut low = |e: &robotc_ir::Expr, keep: bool| if keep { lower_expr(g, e, symbols) } else { g.int(0) };
        let [fx, fy, fz, cx, cy, cz] = &link.wrench;
        LinkParams {
            inertia: std::array::from_fn(|k| low(&link.inertia[k], true)),
            ms: std::array::from_fn(|k| low(&link.ms[k], true)),
            mass: low(&link.mass, true),
            ia: low(&link.ia, terms.rotor_inertia),
            fv: low(&link.fv, terms.friction),
            fs: low(&link.fs, terms.friction),
            force: [low(fx, terms.wrench), low(fy, terms.wrench), low(fz, terms.wrench)],
            moment: [low(cx, terms.wrench), low(cy, terms.wrench), low(cz, terms.wrench)],
        }
    }

    /// The parameters of link j of `robot` (1 ≤ j ≤ n).
    pub fn of_frame(robot: &Robot, j: usize, g: &mut Graph, symbols: &SymbolMap, terms: Terms) -> LinkParams {
        LinkParams::of(&robot.links[j - 1], g, symbols, terms)
    }
}

/// The joints of the equivalent tree, in frame order: `(frame, σ is prismatic)` for every tree
/// frame that carries a joint variable (the GAMj, Hj and rows of A of the dynamic models).
pub fn tree_joints(robot: &Robot) -> Vec<(usize, bool)> {
    robot
        .frames
        .iter()
        .filter(|f| f.role == robotc_ir::FrameRole::Tree && f.joint.is_some())
        .map(|f| (f.j, f.sigma == robotc_ir::Sigma::Prismatic))
        .collect()
}
