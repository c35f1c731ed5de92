//! The kinematic tree that the `.symo` numbers: which URDF joints become frames (bodies), in
//! which order, and which body carries each URDF link (`--tip`, `--merge-fixed`, `--floating`).

use nalgebra::{IsometryMatrix3, Rotation3, Translation3, Vector3};

use super::ImportOptions;
use crate::model::{JointKind, Pos, Pose, Urdf, UrdfError};

/// What a body's frame is in the `.symo`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    Revolute,
    Prismatic,
    Fixed,
    /// `std::joints::floating_base`
    Floating,
    /// `std::joints::planar_base`
    Planar,
}

/// One `joint` of the `.symo`: a URDF joint (or the virtual joint of `--floating`) and the
/// URDF link it moves.
#[derive(Clone, Debug)]
pub struct Body {
    pub kind: BodyKind,
    /// The URDF joint; `None` for the virtual floating joint of `--floating`.
    pub joint: Option<usize>,
    /// The antecedent body; `None` is the base (frame 0, the URDF root link's frame).
    pub ant: Option<usize>,
    /// That link's frame at q = 0 in the frame of the antecedent body's link (or the root's).
    pub placement: IsometryMatrix3<f64>,
    /// The joint axis in the link's frame (z for a fixed joint).
    pub axis: Vector3<f64>,
}

/// The body that carries a URDF link, and the link's frame in the frame of that body's own link.
#[derive(Clone, Debug)]
pub struct Owner {
    pub body: Option<usize>,
    pub pose: IsometryMatrix3<f64>,
}

pub struct Tree {
    /// In the `.symo`'s order: depth first from the root, children in document order.
    pub bodies: Vec<Body>,
    /// Per URDF link; `None` for a link left out by `--tip`.
    pub owners: Vec<Option<Owner>>,
}

/// An `<origin>` as a transform: Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll).
pub fn pose(p: &Pose) -> IsometryMatrix3<f64> {
    let [roll, pitch, yaw] = p.rpy;
    IsometryMatrix3::from_parts(Translation3::from(p.xyz), Rotation3::from_euler_angles(roll, pitch, yaw))
}

pub fn build(urdf: &Urdf, options: &ImportOptions) -> Result<Tree, Vec<UrdfError>> {
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
    let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
    for (j, joint) in urdf.joints.iter().enumerate() {
        children[joint.parent].push(j);
        parent_joint[joint.child] = Some(j);
    }
    let kept = kept_links(urdf, &parent_joint, &options.tips)?;
    let mut errors = Vec::new();
    let mut bodies = Vec::new();
    let mut owners: Vec<Option<Owner>> = vec![None; urdf.links.len()];
    let root_moves =
        children[urdf.root].iter().any(|&j| matches!(urdf.joints[j].kind, JointKind::Floating | JointKind::Planar));
    if options.floating && !root_moves {
        bodies.push(Body {
            kind: BodyKind::Floating,
            joint: None,
            ant: None,
            placement: IsometryMatrix3::identity(),
            axis: Vector3::z(),
        });
        owners[urdf.root] = Some(Owner { body: Some(0), pose: IsometryMatrix3::identity() });
    } else {
        owners[urdf.root] = Some(Owner { body: None, pose: IsometryMatrix3::identity() });
    }
    let mut stack: Vec<usize> = children[urdf.root].iter().rev().copied().collect();
    while let Some(j) = stack.pop() {
        let joint = &urdf.joints[j];
        if !kept[joint.child] {
            continue;
        }
        let owner = owners[joint.parent].clone().expect("a parent is visited before its children");
        let placement = owner.pose * pose(&joint.origin);
        let axis = Vector3::from(joint.axis);
        let (kind, axis) = match joint.kind {
            JointKind::Revolute | JointKind::Continuous => (BodyKind::Revolute, axis),
            JointKind::Prismatic => (BodyKind::Prismatic, axis),
            JointKind::Fixed if options.merge_fixed => {
                owners[joint.child] = Some(Owner { body: owner.body, pose: placement });
                stack.extend(children[joint.child].iter().rev());
                continue;
            }
            JointKind::Fixed => (BodyKind::Fixed, Vector3::z()),
            JointKind::Floating | JointKind::Planar if joint.parent != urdf.root || owner.body.is_some() => {
                errors.push(UrdfError {
                    pos: joint.pos,
                    message: format!(
                        "joint `{}` is {}, but not on the root link: .symo has floating and planar joints only at the base",
                        joint.name,
                        if joint.kind == JointKind::Floating { "floating" } else { "planar" }
                    ),
                    hint: Some("make its parent the root link, or replace it by revolute and prismatic joints".into()),
                });
                continue;
            }
            JointKind::Floating => (BodyKind::Floating, Vector3::z()),
            JointKind::Planar => (BodyKind::Planar, axis),
        };
        owners[joint.child] = Some(Owner { body: Some(bodies.len()), pose: IsometryMatrix3::identity() });
        bodies.push(Body { kind, joint: Some(j), ant: owner.body, placement, axis });
        stack.extend(children[joint.child].iter().rev());
    }
    if errors.is_empty() { Ok(Tree { bodies, owners }) } else { Err(errors) }
}

/// The links on the paths from the root to the tips (every link without tips).
fn kept_links(urdf: &Urdf, parent_joint: &[Option<usize>], tips: &[String]) -> Result<Vec<bool>, Vec<UrdfError>> {
    if tips.is_empty() {
        return Ok(vec![true; urdf.links.len()]);
    }
    let mut kept = vec![false; urdf.links.len()];
    let mut errors = Vec::new();
    for tip in tips {
        let Some(mut link) = urdf.links.iter().position(|l| &l.name == tip) else {
            errors.push(UrdfError {
                pos: Pos::default(),
                message: format!("--tip {tip}: the URDF has no link `{tip}`"),
                hint: Some(format!(
                    "the links are: {}",
                    urdf.links.iter().map(|l| l.name.as_str()).collect::<Vec<_>>().join(", ")
                )),
            });
            continue;
        };
        kept[link] = true;
        // bounded: the reader gives a tree, but a cycle must not hang the walk
        for _ in 0..urdf.links.len() {
            let Some(j) = parent_joint[link] else { break };
            link = urdf.joints[j].parent;
            kept[link] = true;
        }
    }
    if errors.is_empty() { Ok(kept) } else { Err(errors) }
}
