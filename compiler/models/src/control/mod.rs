//! Generated controllers (guide 3.6.4): the decoupling nonlinear control laws in the joint
//! space, computed by the Newton–Euler algorithm "without calculating separately the
//! coefficients A and H" (3.6.4.2.3). One module per law:
//!
//! - [`computed_torque`]: Γ = Â(q) w + Ĥ(q, q̇), w = q̈d + Kd (q̇d − q̇) + Kp (qd − q)
//!   (3.121)–(3.124): the `dyn` recursion with q̈ replaced by w;
//! - [`predictive`]: Γ = Â(qd) w + Ĥ(qd, q̇d) (3.125): the same recursion at the desired
//!   positions and velocities, w as above (from the current state);
//! - [`gravity`]: the gravity compensation Γ = Q(q), the recursion with q̇ = q̈ = 0;
//! - [`feed_forward`]: the feed-forward torque Γ = Â(qd) q̈d + Ĥ(qd, q̇d), the recursion at the
//!   desired state;
//! - [`operational`]: decoupling control in the operational space (3.126)–(3.143),
//!   Γ = Â J⁻¹ (W − J̇q̇) + Ĥ, W = Ẍd + Kd (Ẋd − Ẋ) + Kp ex, for six-joint serial robots.
//!
//! # How
//!
//! Each law is the inverse dynamic model with its inputs substituted ([`crate::substitute`]):
//! the symbols QDPj (and for the laws at the desired state qj, QPj) are replaced by the
//! expressions of the law, in the whole recursion at once, so the intermediate names of `dyn`
//! (WIkj, WPkj, VPkj, Fkj, Nkj, …) stay, and the cost is that of `dyn` plus w. With exact
//! parameters the computed-torque law gives q̈ = w, i.e. ë + Kd ė + Kp e = 0 (3.124), e = qd − q.
//!
//! A robot with closed loops is controlled on its active joints: the laws are then the
//! substitutions into the closed-loop torques Γm = Γa + Wᵀ Γp of
//! [`closed_loop_model`](crate::dynamic::closed_loop::closed_loop_model) (4.39), whose passive
//! velocities and accelerations are already q̇p = W q̇a, q̈p = W q̈a + ρ. The positions are those
//! of every joint (a closed configuration); for the laws at the desired state, the desired
//! positions `QDj` of the passive joints too (a closed desired configuration).
//!
//! # Names
//!
//! For the controlled joint of frame j (every joint of the tree, or the active joints of a
//! closed-loop robot), besides the robot's qj, QPj:
//!
//! | input   | meaning                     |
//! |---------|-----------------------------|
//! | `QDj`   | desired position qdj        |
//! | `QPDj`  | desired velocity q̇dj        |
//! | `QDPDj` | desired acceleration q̈dj    |
//! | `KPj`   | proportional gain Kpj       |
//! | `KDj`   | derivative gain Kdj         |
//!
//! The outputs are the torques `GAMj`; the commanded accelerations wj are named `QDPCj` when
//! the listing keeps them as intermediates.

pub mod computed_torque;
pub mod feed_forward;
pub mod gravity;
pub mod operational;
pub mod predictive;

use std::collections::HashMap;

use robotc_ir::{Expr, Robot};
use robotc_symbolic::{ExprId, Graph, Node, SymbolId, SymbolKind};

use crate::dynamic::closed_loop::{ClosedLoopError, ClosedLoopModel, closed_loop_model};
use crate::dynamic::newton_euler::newton_euler;
use crate::dynamic::{Terms, tree_joints};
use crate::kinematic::velocities::named_listing;
use crate::listing::{ModelListing, substitute};
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

/// The control laws of this module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    /// [`computed_torque`] (3.121)–(3.124).
    ComputedTorque,
    /// [`predictive`] (3.125).
    Predictive,
    /// [`gravity`]: Q(q).
    Gravity,
    /// [`feed_forward`]: Γ(qd, q̇d, q̈d).
    FeedForward,
}

/// Why a controller cannot be built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ControlError {
    /// The closed-loop projection does not exist in symbolic form.
    ClosedLoop(ClosedLoopError),
    /// The robot already declares a name the controller's inputs use.
    NameClash(String),
    /// The operational-space law does not apply (why).
    Operational(String),
}

impl std::fmt::Display for ControlError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ControlError::ClosedLoop(e) => e.fmt(f),
            ControlError::Operational(why) => f.write_str(why),
            ControlError::NameClash(n) => {
                write!(
                    f,
                    "the robot declares `{n}`, a name the controller uses for its inputs (see docs/models/control.md)"
                )
            }
        }
    }
}

impl std::error::Error for ControlError {}

/// The desired position input of the joint of frame `j`.
pub fn desired_position(j: usize) -> String {
    format!("QD{j}")
}

/// The desired velocity input of the joint of frame `j`.
pub fn desired_velocity(j: usize) -> String {
    format!("QPD{j}")
}

/// The desired acceleration input of the joint of frame `j`.
pub fn desired_acceleration(j: usize) -> String {
    format!("QDPD{j}")
}

/// The proportional gain input of the joint of frame `j`.
pub fn kp(j: usize) -> String {
    format!("KP{j}")
}

/// The derivative gain input of the joint of frame `j`.
pub fn kd(j: usize) -> String {
    format!("KD{j}")
}

/// One controlled joint: the robot's symbols and the controller's.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Joint {
    pub frame: usize,
    pub q: ExprId,
    pub qp: ExprId,
    pub qdp: ExprId,
    pub qd: ExprId,
    pub qpd: ExprId,
    pub qdpd: ExprId,
    pub kp: ExprId,
    pub kd: ExprId,
}

/// What a law's substitution works on.
pub(crate) struct Context {
    /// The controlled joints, in frame order.
    pub joints: Vec<Joint>,
    /// (qj, QDj) of every joint variable of the robot (controlled or not: the passive and cut
    /// joints of the loops), for the laws at the desired state.
    pub positions: Vec<(ExprId, ExprId)>,
}

impl Context {
    /// wj = QDPDj + KDj (QPDj − QPj) + KPj (QDj − qj) (3.123), current state `q`, `qp`.
    pub fn w(&self, g: &mut Graph, j: &Joint) -> ExprId {
        let ev = g.sub(j.qpd, j.qp);
        let ep = g.sub(j.qd, j.q);
        let d = g.mul2(j.kd, ev);
        let p = g.mul2(j.kp, ep);
        g.add(&[j.qdpd, d, p])
    }
}

fn symbol_of(g: &Graph, e: ExprId) -> SymbolId {
    match g.node(e) {
        Node::Sym(s) => *s,
        _ => unreachable!("a symbol"),
    }
}

/// The kind and the name of an input of the controlled joints.
type InputKind = (SymbolKind, fn(usize) -> String);

/// A substitution: symbol (as its node) → expression.
pub(crate) type Map = Vec<(ExprId, ExprId)>;

/// The controller `law` of `robot` (module docs): `GAMj` of the controlled joints.
pub fn control_model(
    robot: &Robot,
    law: Law,
    terms: Terms,
    select: &[&str],
    options: &ModelOptions,
) -> Result<ModelListing, ControlError> {
    let declared: std::collections::HashSet<&str> = robot
        .params
        .iter()
        .map(|p| p.name.as_str())
        .chain(robot.frames.iter().filter_map(|f| f.joint.as_ref()).flat_map(|v| [&*v.q, &*v.qp, &*v.qdp]))
        .collect();
    let closed = !robot.loops.is_empty();
    let symbols = SymbolMap::new(robot);
    // the model to substitute into: (graph, names, torques)
    let (mut g, names, torques) = if closed {
        let base = closed_loop_model(robot, ClosedLoopModel::InverseDynamics, terms, &["GAM*"], options)
            .map_err(ControlError::ClosedLoop)?;
        (base.graph, Vec::new(), base.outputs)
    } else {
        let mut g = Graph::new();
        symbols.declare(&mut g);
        let ne = newton_euler(robot, &mut g, &symbols, terms, law == Law::Gravity);
        let torques: Vec<(String, ExprId)> = ne.torques.iter().map(|&(j, e)| (format!("GAM{j}"), e)).collect();
        (g, ne.names(), torques)
    };
    let controlled: Vec<usize> = if closed {
        robot
            .frames
            .iter()
            .filter(|f| {
                f.role == robotc_ir::FrameRole::Tree && f.mu && f.sigma != robotc_ir::Sigma::Fixed && f.joint.is_some()
            })
            .map(|f| f.j)
            .collect()
    } else {
        tree_joints(robot).into_iter().map(|(j, _)| j).collect()
    };
    let input = |g: &mut Graph, name: String, kind: SymbolKind| -> Result<ExprId, ControlError> {
        if declared.contains(name.as_str()) {
            return Err(ControlError::NameClash(name));
        }
        let s = g.symbol(&name, kind);
        Ok(g.sym(s))
    };
    let robot_symbol = |g: &mut Graph, name: &str| lower_expr(g, &Expr::sym(name), &symbols);
    let all: Vec<(usize, String)> =
        robot.frames.iter().filter_map(|f| f.joint.as_ref().map(|v| (f.j, v.q.clone()))).collect();
    // the inputs in table order: QD of every joint, QPD, QDPD, KP, KD of the controlled ones
    let mut positions = Vec::new();
    let mut qd_of: HashMap<usize, ExprId> = HashMap::new();
    for (j, q) in &all {
        if !closed && !controlled.contains(j) {
            continue;
        }
        let qd = input(&mut g, desired_position(*j), SymbolKind::JOINT_VAR)?;
        qd_of.insert(*j, qd);
        let q = robot_symbol(&mut g, q);
        positions.push((q, qd));
    }
    let mut joints = Vec::new();
    let kinds: [InputKind; 4] = [
        (SymbolKind::VELOCITY, desired_velocity),
        (SymbolKind::ACCELERATION, desired_acceleration),
        (SymbolKind::CONSTANT, kp),
        (SymbolKind::CONSTANT, kd),
    ];
    let zero = g.int(0);
    let mut ids: Vec<[ExprId; 4]> = vec![[zero; 4]; controlled.len()];
    for (k, (kind, name)) in kinds.into_iter().enumerate() {
        for (idx, &j) in controlled.iter().enumerate() {
            ids[idx][k] = input(&mut g, name(j), kind)?;
        }
    }
    for (idx, &j) in controlled.iter().enumerate() {
        let v = robot.frame(j).and_then(|f| f.joint.as_ref()).expect("joint");
        let [qpd, qdpd, kp, kd] = ids[idx];
        joints.push(Joint {
            frame: j,
            q: robot_symbol(&mut g, &v.q),
            qp: robot_symbol(&mut g, &v.qp),
            qdp: robot_symbol(&mut g, &v.qdp),
            qd: qd_of[&j],
            qpd,
            qdpd,
            kp,
            kd,
        });
    }
    let cx = Context { joints, positions };
    let (map, extra_names) = match law {
        Law::ComputedTorque => computed_torque::substitution(&mut g, &cx),
        Law::Predictive => predictive::substitution(&mut g, &cx),
        Law::Gravity => gravity::substitution(&mut g, &cx),
        Law::FeedForward => feed_forward::substitution(&mut g, &cx),
    };
    let map: HashMap<SymbolId, ExprId> = map.into_iter().map(|(s, e)| (symbol_of(&g, s), e)).collect();
    let roots: Vec<ExprId> = names.iter().chain(&torques).map(|&(_, e)| e).collect();
    let new = substitute(&mut g, &roots, |g, e| match g.node(e) {
        Node::Sym(s) => map.get(s).copied(),
        _ => None,
    });
    let mut new_names: Vec<(String, ExprId)> = extra_names;
    new_names.extend(names.iter().zip(&new).map(|((n, _), &e)| (n.clone(), e)));
    let outputs: Vec<(String, ExprId)> =
        torques.iter().zip(&new[names.len()..]).map(|((n, _), &e)| (n.clone(), e)).collect();
    Ok(named_listing(g, &symbols, new_names, outputs, select))
}

/// The commanded accelerations wj, and their names `QDPCj`.
pub(crate) fn commanded(g: &mut Graph, cx: &Context) -> (Map, Vec<(String, ExprId)>) {
    let mut map = Vec::new();
    let mut names = Vec::new();
    for j in &cx.joints {
        let w = cx.w(g, j);
        map.push((j.qdp, w));
        names.push((format!("QDPC{}", j.frame), w));
    }
    (map, names)
}

/// qj → QDj for every joint, QPj → QPDj for the controlled ones: the desired state.
pub(crate) fn at_desired(cx: &Context) -> Map {
    let mut map: Map = cx.positions.clone();
    map.extend(cx.joints.iter().map(|j| (j.qp, j.qpd)));
    map
}
