//! The URDF tree of a robot: its links and joints as numbers, and what URDF cannot hold.

use std::collections::{BTreeMap, HashSet};

use robotc_ir::{Expr, Frame, FrameRole, Link, Robot, Sigma};

use super::ExportMessage;
use super::inertial::{NoInertial, UrdfInertial, inertial};
use super::pose::{Origin, kk_transform};
use super::values::Values;

/// A URDF `<link>`.
pub struct UrdfLink {
    pub name: String,
    pub inertial: Option<UrdfInertial>,
    /// The rotor inertia IA, which URDF has no place for (written as a comment).
    pub rotor_inertia: Option<f64>,
}

/// A URDF joint type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
        }
    }
}

/// A URDF `<joint>`.
pub struct UrdfJoint {
    pub name: String,
    pub kind: Kind,
    pub parent: String,
    pub child: String,
    pub origin: Origin,
    /// `<dynamics damping friction>`: FV, FS.
    pub dynamics: Option<(f64, f64)>,
    pub limit: Option<UrdfLimit>,
}

/// A URDF `<limit>`: what the joint's limits give; URDF requires effort and velocity, so the
/// absent ones are written as 0, URDF's customary "not given".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UrdfLimit {
    pub position: Option<(f64, f64)>,
    pub velocity: Option<f64>,
    pub effort: Option<f64>,
}

/// The robot as URDF: the root link first, then one link per frame of the tree, and the
/// joints in frame order (the base placement's first, when there is one).
pub struct Tree {
    /// The link of frame 0.
    pub root: String,
    pub links: Vec<UrdfLink>,
    pub joints: Vec<UrdfJoint>,
    /// The gravity of frame 0, as numbers if it has them, else as written.
    pub gravity: String,
    pub warnings: Vec<ExportMessage>,
}

/// `name`, or `name_2`, `name_3`, … : the first not in `taken`.
fn unique(name: &str, taken: &HashSet<String>) -> String {
    (1..)
        .map(|k| if k == 1 { name.to_string() } else { format!("{name}_{k}") })
        .find(|n| !taken.contains(n))
        .expect("a free name")
}

fn list(names: &[String]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

pub fn build(robot: &Robot, given: &BTreeMap<String, f64>) -> Result<Tree, Vec<ExportMessage>> {
    let values = Values::new(robot, given);
    let mut errors = Vec::new();
    let mut warnings = Vec::new();
    let mut tree: Vec<&Frame> = robot.frames.iter().filter(|f| f.role == FrameRole::Tree).collect();
    let mut taken: HashSet<String> = tree.iter().map(|f| f.name.clone()).collect();
    // a frame that is the base itself (on it, every field 0, no mass: `robotc import urdf`
    // writes the URDF's root link so) names the root link; else a new name
    let alias = tree.iter().position(|f| is_base_alias(robot, f));
    let root = match alias {
        Some(k) => tree.remove(k).name.clone(),
        None => unique("base_link", &taken),
    };
    taken.insert(root.clone());
    let alias = alias.map(|_| robot.frame_by_name(&root).expect("the alias").j);
    let link_name = |j: usize| if j == 0 || Some(j) == alias { root.clone() } else { robot.frames[j - 1].name.clone() };

    left_out(robot, &mut warnings);
    let mut links = vec![UrdfLink { name: root.clone(), inertial: None, rotor_inertia: None }];
    let mut joints = Vec::new();
    if let Some(origin) = base_placement(robot, &values, &mut errors, &mut warnings) {
        let world = unique("world", &taken);
        taken.insert(world.clone());
        let name = unique(&format!("{world}_joint"), &taken);
        links.insert(0, UrdfLink { name: world.clone(), inertial: None, rotor_inertia: None });
        joints.push(UrdfJoint {
            name,
            kind: Kind::Fixed,
            parent: world,
            child: root.clone(),
            origin,
            dynamics: None,
            limit: None,
        });
    }
    let mut unstated = Vec::new();
    for frame in &tree {
        let origin = placement(frame, &values, &mut errors);
        let limit = limits(frame, &values, &mut errors, &mut warnings);
        let kind = match (frame.joint.is_some(), frame.sigma, limit.and_then(|l| l.position)) {
            (true, Sigma::Revolute, Some(_)) => Kind::Revolute,
            (true, Sigma::Revolute, None) => Kind::Continuous,
            (true, Sigma::Prismatic, _) => Kind::Prismatic,
            _ => Kind::Fixed,
        };
        // URDF requires a <limit> on revolute and prismatic joints, with effort and velocity
        let limit = match (kind, limit) {
            (Kind::Fixed, _) => None,
            (Kind::Continuous, l) if l.is_none_or(|l| l.velocity.is_none() && l.effort.is_none()) => None,
            (Kind::Prismatic, None) => Some(UrdfLimit { position: None, velocity: None, effort: None }),
            (_, limit) => limit,
        };
        if limit.is_some_and(|l| l.velocity.is_none() || l.effort.is_none()) {
            unstated.push(frame.name.clone());
        }
        if let Some(k) = &frame.stiffness {
            warnings.push(ExportMessage::new(
                format!(
                    "joint `{}` is elastic (stiffness {}): URDF has no joint stiffness, it is left out",
                    frame.name,
                    k.symo()
                ),
                None,
            ));
        }
        let link = &robot.links[frame.j - 1];
        let (urdf_link, dynamics) = link_of(frame, link, &values, &mut errors, &mut warnings);
        links.push(urdf_link);
        joints.push(UrdfJoint {
            name: frame.name.clone(),
            kind,
            parent: link_name(frame.ant),
            child: frame.name.clone(),
            origin,
            dynamics: dynamics.filter(|_| kind != Kind::Fixed),
            limit,
        });
    }
    if !unstated.is_empty() {
        warnings.push(ExportMessage::new(
            format!(
                "URDF requires effort and velocity in the <limit> of revolute and prismatic joints: {} have none, written as 0 (URDF's customary \"not given\")",
                list(&unstated)
            ),
            Some("give the joints `velocity` and `effort` limits".to_string()),
        ));
    }
    let passive: Vec<String> = tree.iter().filter(|f| f.joint.is_some() && !f.mu).map(|f| f.name.clone()).collect();
    if !passive.is_empty() {
        warnings.push(ExportMessage::new(
            format!(
                "the joints {} are passive (μ = 0): URDF has no passive joints, they are written as any joint",
                list(&passive)
            ),
            None,
        ));
    }
    let gravity = gravity(robot, &values);
    errors.extend(values.missing_error());
    if errors.is_empty() { Ok(Tree { root, links, joints, gravity, warnings }) } else { Err(errors) }
}

/// Whether `frame` is frame 0 under another name: fixed on the base, every field 0, no mass.
fn is_base_alias(robot: &Robot, frame: &Frame) -> bool {
    let link = &robot.links[frame.j - 1];
    frame.ant == 0
        && frame.joint.is_none()
        && frame.params().iter().all(|e| e.is_zero())
        && (link.massless || link.params().iter().all(|e| e.is_zero()))
        && link.wrench.iter().all(Expr::is_zero)
}

/// The warning for the frames of closed loops, which URDF cannot hold.
fn left_out(robot: &Robot, warnings: &mut Vec<ExportMessage>) {
    let cut: Vec<String> =
        robot.frames.iter().filter(|f| matches!(f.role, FrameRole::Cut { .. })).map(|f| f.name.clone()).collect();
    let closure: Vec<String> =
        robot.frames.iter().filter(|f| matches!(f.role, FrameRole::Closure { .. })).map(|f| f.name.clone()).collect();
    if !cut.is_empty() {
        let loops: Vec<String> = robot.loops.iter().map(|l| l.name.clone()).collect();
        warnings.push(ExportMessage::new(
            format!(
                "URDF has no closed loops: the cut joints {} and the closure frames {} of the loops {} are left out; the URDF is the equivalent tree",
                list(&cut),
                list(&closure),
                list(&loops)
            ),
            None,
        ));
    }
}

/// The joint's limits as numbers, `None` when it has none; a one-sided position limit, which
/// URDF cannot write (an absent `lower` or `upper` is 0 there), is left out with a warning.
fn limits(
    frame: &Frame,
    values: &Values,
    errors: &mut Vec<ExportMessage>,
    warnings: &mut Vec<ExportMessage>,
) -> Option<UrdfLimit> {
    frame.joint.as_ref()?;
    let [lower, upper, velocity, effort] = frame.limits.values();
    if [lower, upper, velocity, effort].iter().all(Option::is_none) {
        return None;
    }
    let mut number = |e: Option<&Expr>, k: usize| {
        e.map(|e| values.number(e, &format!("{} of `{}`", robotc_ir::JointLimits::NAMES[k], frame.name), errors))
    };
    let (lower, upper, velocity, effort) = (number(lower, 0), number(upper, 1), number(velocity, 2), number(effort, 3));
    let position = match (lower, upper) {
        (Some(lo), Some(hi)) => Some((lo, hi)),
        (None, None) => None,
        _ => {
            warnings.push(ExportMessage::new(
                format!(
                    "joint `{}` has a one-sided position limit: URDF takes an absent lower or upper as 0, the limit is left out",
                    frame.name
                ),
                Some("give the joint both `lower` and `upper`".to_string()),
            ));
            None
        }
    };
    Some(UrdfLimit { position, velocity, effort })
}

/// The URDF origin of a frame of the tree (its placement at q = 0); the axis is z of the child
/// frame, since the front end admits θ = θ0 + q (r = r0 + q) only (E0309).
fn placement(frame: &Frame, values: &Values, errors: &mut Vec<ExportMessage>) -> Origin {
    const FIELDS: [&str; 6] = ["gamma", "b", "alpha", "d", "theta", "r"];
    let moving = frame.joint.as_ref().map(|v| (v.q.as_str(), if frame.sigma == Sigma::Prismatic { 5 } else { 4 }));
    let cells = frame.params();
    let numbers: [f64; 6] = std::array::from_fn(|k| {
        let what = format!("{} of `{}`", FIELDS[k], frame.name);
        let other_joint = cells[k]
            .symbols()
            .into_iter()
            .find(|s| values.is_joint(s) && moving.is_none_or(|(q, m)| m != k || *s != q));
        if let Some(q) = other_joint {
            errors.push(ExportMessage::new(
                format!("{what} = {} uses the joint variable `{q}`: a URDF origin is constant", cells[k].symo()),
                None,
            ));
            return 0.0;
        }
        let value = values.number(cells[k], &what, errors);
        if let Some((q, m)) = moving
            && m == k
            && let Some(slope) = slope(cells[k], q, values)
            && slope != 1.0
        {
            errors.push(ExportMessage::new(
                format!("{what} = {}: a URDF joint position is an offset + `{q}`", cells[k].symo()),
                Some(format!("write {} = {q} + offset", FIELDS[k])),
            ));
        }
        value
    });
    Origin::of(&kk_transform(numbers))
}

/// The slope of `e` in `q`, if `e` is affine in it (checked at q = −1, 0, 1, 2); `None` when a
/// symbol has no value (reported with the others).
fn slope(e: &Expr, q: &str, values: &Values) -> Option<f64> {
    let at = |x: f64| values.eval_with(e, Some((q, x)));
    let (m1, z, p1, p2) = (at(-1.0)?, at(0.0)?, at(1.0)?, at(2.0)?);
    let s = p1 - z;
    let affine = [(m1, -1.0), (p2, 2.0)].iter().all(|&(v, x)| (v - z - s * x).abs() <= 1e-12 * (1.0 + z.abs()));
    Some(if affine { (s * 1e12).round() / 1e12 } else { f64::NAN })
}

/// The URDF link of frame j and its `<dynamics>` (FV, FS).
fn link_of(
    frame: &Frame,
    link: &Link,
    values: &Values,
    errors: &mut Vec<ExportMessage>,
    warnings: &mut Vec<ExportMessage>,
) -> (UrdfLink, Option<(f64, f64)>) {
    let name = frame.name.clone();
    if !link.wrench.iter().all(Expr::is_zero) {
        warnings.push(ExportMessage::new(
            format!("link `{name}` has an external wrench: URDF has none, it is left out"),
            None,
        ));
    }
    if link.massless {
        return (UrdfLink { name, inertial: None, rotor_inertia: None }, None);
    }
    let p = link.params();
    let num = |k: usize, errors: &mut Vec<ExportMessage>| {
        values.number(p[k], &format!("{} of link `{name}`", Link::PARAM_NAMES[k]), errors)
    };
    let inertia: [f64; 6] = std::array::from_fn(|k| num(k, errors));
    let ms: [f64; 3] = std::array::from_fn(|k| num(6 + k, errors));
    let mass = num(9, errors);
    let [ia, fv, fs] = [10, 11, 12].map(|k| num(k, errors));
    let inertial = match inertial(inertia, ms, mass) {
        Ok(i) => Some(i),
        Err(NoInertial::Massless) => None,
        Err(NoInertial::FirstMomentsWithoutMass) => {
            errors.push(ExportMessage::new(
                format!(
                    "link `{name}` has M = 0 and first moments MS = {ms:?}: its centre of mass MS/M is not defined"
                ),
                Some("give the link its mass M, or set MX, MY, MZ to 0".to_string()),
            ));
            None
        }
    };
    if ia != 0.0 {
        warnings.push(ExportMessage::new(
            format!("link `{name}` has a rotor inertia IA = {ia}: URDF has no place for it (written as a comment)"),
            None,
        ));
    }
    let dynamics = (fv != 0.0 || fs != 0.0).then_some((fv, fs));
    (UrdfLink { name, inertial, rotor_inertia: (ia != 0.0).then_some(ia) }, dynamics)
}

/// The origin of the fixed joint from `world` for the base placement Z, `None` for Z = 1; a
/// warning for a moving base (ω0, V0 and their derivatives), which URDF cannot describe.
fn base_placement(
    robot: &Robot,
    values: &Values,
    errors: &mut Vec<ExportMessage>,
    warnings: &mut Vec<ExportMessage>,
) -> Option<Origin> {
    let base = &robot.base;
    if [&base.w, &base.wp, &base.v, &base.vp].iter().any(|v| !v.iter().all(Expr::is_zero)) {
        warnings.push(ExportMessage::new(
            "the base moves (W0, WP0, V0, VP0): URDF describes a robot at rest, the base motion is left out"
                .to_string(),
            None,
        ));
    }
    let mut z = nalgebra::Matrix4::identity();
    for (r, row) in base.z.iter().enumerate() {
        for (c, e) in row.iter().enumerate() {
            z[(r, c)] = values.number(e, &format!("Z[{}][{}] of the base", r + 1, c + 1), errors);
        }
    }
    let rotation = z.fixed_view::<3, 3>(0, 0).into_owned();
    let orthonormal = (rotation.transpose() * rotation - nalgebra::Matrix3::identity()).abs().max() <= 1e-9;
    if !orthonormal || rotation.determinant() <= 0.0 {
        errors.push(ExportMessage::new(
            "the base placement Z is not a rigid transformation at the values given".to_string(),
            None,
        ));
        return None;
    }
    let origin = Origin::of(&z);
    (!origin.is_identity()).then_some(origin)
}

/// The gravity of frame 0 for a comment: numbers where the values give them, else as written.
fn gravity(robot: &Robot, values: &Values) -> String {
    let numbers: Option<Vec<f64>> = robot.gravity.iter().map(|g| g.eval(&|s| values.peek(s))).collect();
    match numbers {
        Some(g) => format!("[{}, {}, {}] m/s^2", g[0], g[1], g[2]),
        None => format!("[{}] (symbolic)", robot.gravity.iter().map(Expr::symo).collect::<Vec<_>>().join(", ")),
    }
}
