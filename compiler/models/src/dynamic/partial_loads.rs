//! The load decomposition (`loads`): the torque of every joint split into its gravitational,
//! centrifugal and Coriolis, and inertial parts, each the sum of the partial loads of the links
//! it carries, after the partial-loads paper on the Fanuc AM100iB
//! (Świder and Zbilski, “The modeling and analysis of a partial loads in the Fanuc AM100iB robot
//! joints”, Int. J. of Modern Manufacturing Technologies V(2), 2013, section 3.2).
//!
//! # The decomposition
//!
//! Newton–Euler (guide 3.5.1, [`newton_euler`](super::newton_euler)) is linear in the inertial
//! parameters of each link and in (0ω̇0, 0V̇0 − g, q̈), and quadratic in (0ω0, q̇). So, with NE
//! the two recursions and Γj^i the torque of joint j with the inertial parameters of link i
//! only (the others zero, the paper's "masses zeroed"):
//!
//! ```text
//! GGj_i = NE(q, q̇ = 0, q̈ = 0; link i)_j                      gravity only          (80)
//! GCj_i = NE(q, q̇, q̈ = 0, g = 0; link i)_j                   centrifugal, Coriolis (81)
//! GIj_i = NE(q, q̇ = 0, q̈, g = 0; link i)_j (+ IAj q̈j, i = j)  inertial              (82)
//! GGj = NE(q, 0, 0; every link)_j,  GCj, GIj likewise          the resultants
//! GFj = FSj sign(q̇j) + FVj q̇j                                  friction (3.44)
//! GWj = NE(wrench FX … CZ only)_j                              the wrench (5.4.1.3)
//! GAMj = GGj + GCj + GIj + GFj + GWj                           the total, = `dyn`'s GAMj
//! GMj = GAMj / GRj                                             on the motor shaft (54)
//! ```
//!
//! The three kinds take three forward recursions: gravity (q̇ = q̈ = 0, 0V̇0 = −g), Coriolis (q̇
//! and the base velocity 0ω0, no acceleration, g = 0), inertial (q̈ and the base accelerations
//! 0ω̇0, 0V̇0, q̇ = 0, g = 0); each is followed by the backward recursion with every link (the
//! resultant) and with each link alone (the partials). The rotor inertia IAj q̈j is the
//! inertial load of joint j's own link (it is in GIj_j and GIj). GIj_i is structurally zero
//! unless link i is carried by joint j (j on the path from i to the base): only those are
//! outputs. The sums are computed independently of the partials (by the recursion with every
//! link), so the identity Σi GKj_i = GKj checks the decomposition; the motor torque uses the
//! transmission ratio `GR` of the link block (default 1): motor torque = Γ / GR, motor speed
//! = q̇ GR (the paper's (54)), so the power is the same on both sides of the gear.
//!
//! # Names
//!
//! The outputs above (`GG3_5`: the gravitational load of link 5 on joint 3). The intermediates
//! are those of `dyn` with the letter of their recursion appended: `VP31G`, `WP22C`, `U113I`,
//! `N32G` for the resultant, `N32G_5` for the recursion of link 5 alone, `E31W` for the wrench.

use std::collections::HashMap;

use robotc_ir::Robot;
use robotc_symbolic::{ExprId, Graph};

use super::newton_euler::{LinkForces, joint_component, link_forces};
use super::{LinkParams, Terms, tree_joints};
use crate::kinematic::velocities::{BaseMotion, Level, LinkMotion, link_motion_at, named_listing};
use crate::listing::ModelListing;
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

/// The three kinds of load of the paper's (80)–(82).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// Gravitational: NE(q, 0, 0) (80).
    Gravity,
    /// Centrifugal and Coriolis: NE(q, q̇, 0, g = 0) (81).
    Coriolis,
    /// Inertial: NE(q, 0, q̈, g = 0) (82).
    Inertial,
}

impl Kind {
    /// The three, in the order of the outputs.
    pub const ALL: [Kind; 3] = [Kind::Gravity, Kind::Coriolis, Kind::Inertial];

    /// The letter of the outputs (`GGj`, `GCj`, `GIj`) and of the recursion's intermediates.
    pub fn letter(self) -> char {
        match self {
            Kind::Gravity => 'G',
            Kind::Coriolis => 'C',
            Kind::Inertial => 'I',
        }
    }
}

/// The name of the partial load of link `i` on joint `j` (`GG3_5`).
pub fn partial_name(kind: Kind, j: usize, i: usize) -> String {
    format!("G{}{j}_{i}", kind.letter())
}

/// The name of the resultant load of a kind on joint `j` (`GG3`).
pub fn resultant_name(kind: Kind, j: usize) -> String {
    format!("G{}{j}", kind.letter())
}

/// The decomposition of every joint's torque (module docs).
#[derive(Clone, Debug)]
pub struct PartialLoads {
    /// The joints of the equivalent tree, in frame order: `(frame, σ is prismatic)`.
    pub joints: Vec<(usize, bool)>,
    /// For each joint j, the links it carries that have mass, in frame order (the i of GKj_i).
    pub carried: HashMap<usize, Vec<usize>>,
    /// The partial loads: `(kind, joint j, link i)` → GKj_i.
    pub partial: HashMap<(Kind, usize, usize), ExprId>,
    /// The resultants: `(kind, joint j)` → GKj.
    pub resultant: HashMap<(Kind, usize), ExprId>,
    /// GFj, the friction torque.
    pub friction: HashMap<usize, ExprId>,
    /// GWj, the torque of the wrench, when the description has one (and `terms` keeps it).
    pub wrench: Option<HashMap<usize, ExprId>>,
    /// GAMj, the total.
    pub total: HashMap<usize, ExprId>,
    /// GMj = GAMj / GRj, the torque on the motor shaft (54).
    pub motor: HashMap<usize, ExprId>,
    names: Vec<(String, ExprId)>,
}

fn zero_params(g: &mut Graph) -> LinkParams {
    let z = g.int(0);
    LinkParams { inertia: [z; 6], ms: [z; 3], mass: z, ia: z, fv: z, fs: z, force: [z; 3], moment: [z; 3] }
}

/// The names of a backward recursion, with `suffix` appended.
fn force_names(out: &mut Vec<(String, ExprId)>, links: &[LinkForces], suffix: &str) {
    for l in links {
        for (prefix, v) in [("F", &l.f), ("PIS", &l.pis), ("No", &l.no), ("E", &l.e), ("N", &l.n), ("FDI", &l.fdi)] {
            for (k, &e) in v.iter().enumerate() {
                out.push((format!("{prefix}{}{}{suffix}", k + 1, l.frame), e));
            }
        }
    }
}

/// Builds the decomposition of the module docs on `robot`.
pub fn partial_loads(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, terms: Terms) -> PartialLoads {
    let joints = tree_joints(robot);
    let base = BaseMotion::of_robot(robot, g, symbols);
    let zero = g.int(0);
    let z3 = [zero; 3];
    let minus_g: [ExprId; 3] = std::array::from_fn(|k| {
        let gk = lower_expr(g, &robot.gravity[k], symbols);
        g.neg(gk)
    });
    let mut names: Vec<(String, ExprId)> = Vec::new();
    // the forward recursions of the three kinds
    let motions: Vec<(Kind, LinkMotion)> = Kind::ALL
        .iter()
        .map(|&kind| {
            let (b, level, velocities) = match kind {
                Kind::Gravity => (BaseMotion { w: z3, wp: z3, v: z3, vp: minus_g }, Level::Bias, false),
                Kind::Coriolis => (BaseMotion { w: base.w, wp: z3, v: base.v, vp: z3 }, Level::Bias, true),
                Kind::Inertial => (BaseMotion { w: z3, wp: base.wp, v: z3, vp: base.vp }, Level::Accelerations, false),
            };
            (kind, link_motion_at(robot, g, symbols, &b, level, velocities))
        })
        .collect();
    for (kind, motion) in &motions {
        names.extend(motion.names().into_iter().map(|(n, e)| (format!("{n}{}", kind.letter()), e)));
    }
    let tree: Vec<usize> = motions[0].1.tree().iter().map(|f| f.frame).collect();
    // the parameters: every link, and each link with mass alone
    let inertial_terms = Terms { wrench: false, ..terms };
    let all: HashMap<usize, LinkParams> =
        tree.iter().map(|&j| (j, LinkParams::of_frame(robot, j, g, symbols, inertial_terms))).collect();
    let massive: Vec<usize> = tree.iter().copied().filter(|&i| !robot.links[i - 1].massless).collect();
    let zp = zero_params(g);
    let alone = |i: usize| -> HashMap<usize, LinkParams> {
        tree.iter().map(|&j| (j, if j == i { all[&j] } else { zp })).collect()
    };
    let carried: HashMap<usize, Vec<usize>> = joints
        .iter()
        .map(|&(j, _)| (j, massive.iter().copied().filter(|&i| robot.path_to_base(i).contains(&j)).collect()))
        .collect();
    let at: HashMap<usize, usize> = tree.iter().enumerate().map(|(k, &j)| (j, k)).collect();
    let qdp = |g: &mut Graph, j: usize| {
        let v = robot.frame(j).and_then(|f| f.joint.as_ref()).expect("joint");
        lower_expr(g, &robotc_ir::Expr::sym(&v.qdp), symbols)
    };
    let mut partial = HashMap::new();
    let mut resultant = HashMap::new();
    for (kind, motion) in &motions {
        let letter = kind.letter();
        let links = link_forces(g, motion, &all);
        force_names(&mut names, &links, &letter.to_string());
        for &(j, prismatic) in &joints {
            let mut gam = joint_component(&links[at[&j]], prismatic);
            if *kind == Kind::Inertial {
                let rotor = {
                    let a = qdp(g, j);
                    g.mul2(all[&j].ia, a)
                };
                gam = g.add2(gam, rotor);
            }
            resultant.insert((*kind, j), gam);
        }
        for &i in &massive {
            let links = link_forces(g, motion, &alone(i));
            force_names(&mut names, &links, &format!("{letter}_{i}"));
            for &(j, prismatic) in &joints {
                if !carried[&j].contains(&i) {
                    continue;
                }
                let mut gam = joint_component(&links[at[&j]], prismatic);
                if *kind == Kind::Inertial && i == j {
                    let a = qdp(g, j);
                    let rotor = g.mul2(all[&j].ia, a);
                    gam = g.add2(gam, rotor);
                }
                partial.insert((*kind, j, i), gam);
            }
        }
    }
    // friction, wrench, total, motor shaft
    let mut friction = HashMap::new();
    for &(j, _) in &joints {
        let v = robot.frame(j).and_then(|f| f.joint.as_ref()).expect("joint");
        let qp = lower_expr(g, &robotc_ir::Expr::sym(&v.qp), symbols);
        let p = &all[&j];
        let sign = g.sign(qp);
        let fs = g.mul2(p.fs, sign);
        let fv = g.mul2(p.fv, qp);
        friction.insert(j, g.add2(fs, fv));
    }
    let has_wrench = terms.wrench && robot.links.iter().any(|l| l.wrench.iter().any(|e| !e.is_zero()));
    let wrench: Option<HashMap<usize, ExprId>> = has_wrench.then(|| {
        let only: HashMap<usize, LinkParams> = tree
            .iter()
            .map(|&j| {
                let p = LinkParams::of_frame(robot, j, g, symbols, terms);
                (j, LinkParams { force: p.force, moment: p.moment, ..zp })
            })
            .collect();
        let links = link_forces(g, &motions[0].1, &only);
        force_names(&mut names, &links, "W");
        joints.iter().map(|&(j, prismatic)| (j, joint_component(&links[at[&j]], prismatic))).collect()
    });
    let mut total = HashMap::new();
    let mut motor = HashMap::new();
    for &(j, _) in &joints {
        let mut ts: Vec<ExprId> = Kind::ALL.iter().map(|&k| resultant[&(k, j)]).collect();
        ts.push(friction[&j]);
        if let Some(w) = &wrench {
            ts.push(w[&j]);
        }
        let gam = g.add(&ts);
        let gr = lower_expr(g, &robot.links[j - 1].gr, symbols);
        total.insert(j, gam);
        motor.insert(j, g.div(gam, gr));
    }
    PartialLoads { joints, carried, partial, resultant, friction, wrench, total, motor, names }
}

impl PartialLoads {
    /// The outputs, joint by joint: GGj_i …, GGj, GCj_i …, GCj, GIj_i …, GIj, GFj, (GWj),
    /// GAMj, GMj.
    pub fn outputs(&self) -> Vec<(String, ExprId)> {
        let mut out = Vec::new();
        for &(j, _) in &self.joints {
            for kind in Kind::ALL {
                for &i in &self.carried[&j] {
                    out.push((partial_name(kind, j, i), self.partial[&(kind, j, i)]));
                }
                out.push((resultant_name(kind, j), self.resultant[&(kind, j)]));
            }
            out.push((format!("GF{j}"), self.friction[&j]));
            if let Some(w) = &self.wrench {
                out.push((format!("GW{j}"), w[&j]));
            }
            out.push((format!("GAM{j}"), self.total[&j]));
            out.push((format!("GM{j}"), self.motor[&j]));
        }
        out
    }
}

/// The `loads` model: the decomposition of the module docs, every output unless `select`
/// keeps fewer (`GG*`, `GAM*,GM*`, …).
pub fn partial_loads_model(robot: &Robot, terms: Terms, select: &[&str], options: &ModelOptions) -> ModelListing {
    let _ = options;
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let loads = partial_loads(robot, &mut g, &symbols, terms);
    let outputs = loads.outputs();
    named_listing(g, &symbols, loads.names, outputs, select)
}
