//! The URDF description as read: links, joints and their attributes, in SI units and URDF's
//! own conventions, with the line and column of every element so that every later error can
//! point into the file. Plain data; the reader (`read`) fills it, the translation to `.symo`
//! (`import`) consumes it.

/// A 1-based line and column in the URDF text (columns count characters).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct Pos {
    pub line: u32,
    pub col: u32,
}

/// An `<origin xyz rpy>`: the translation, then the fixed-axis roll, pitch, yaw
/// (R = Rz(yaw)·Ry(pitch)·Rx(roll)). Both default to 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

/// A `<robot name>` with its links and joints in document order.
#[derive(Clone, Debug, PartialEq)]
pub struct Urdf {
    pub name: String,
    pub links: Vec<UrdfLink>,
    pub joints: Vec<UrdfJoint>,
    /// The index in `links` of the one link that is no joint's child.
    pub root: usize,
}

/// A `<link>`.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfLink {
    pub name: String,
    pub pos: Pos,
    pub inertial: Option<Inertial>,
    pub visuals: Vec<Shape>,
    pub collisions: Vec<Shape>,
}

/// An `<inertial>`: the centre of mass and the axes of `inertia` (`origin`, in the link frame),
/// the mass, and the inertia about the centre of mass in those axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    pub pos: Pos,
    pub origin: Pose,
    pub mass: f64,
    /// ixx, ixy, ixz, iyy, iyz, izz (URDF's products of inertia are the tensor's entries).
    pub inertia: [f64; 6],
}

/// A `<visual>` or `<collision>`: its pose in the link frame and its geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub pos: Pos,
    pub name: Option<String>,
    pub origin: Pose,
    pub geometry: Geometry,
}

/// A `<geometry>`.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    Box { size: [f64; 3] },
    Cylinder { radius: f64, length: f64 },
    Sphere { radius: f64 },
    Mesh { filename: String, scale: [f64; 3] },
}

/// A `<joint type>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

/// A `<joint>`: the child link's frame is `origin` in the parent's frame, moved by the joint
/// position q about (or along) `axis`, a unit vector in the joint frame.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfJoint {
    pub name: String,
    pub pos: Pos,
    pub kind: JointKind,
    /// Indices into `Urdf::links`.
    pub parent: usize,
    pub child: usize,
    pub origin: Pose,
    /// Normalised; (1, 0, 0) when the element is absent, as URDF specifies.
    pub axis: [f64; 3],
    pub limit: Option<Limit>,
    pub dynamics: Option<JointDynamics>,
    pub mimic: Option<Mimic>,
}

/// A `<limit>`: position limits (rad or m), velocity (rad/s or m/s) and effort (N·m or N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    pub pos: Pos,
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub velocity: Option<f64>,
    pub effort: Option<f64>,
}

/// A `<dynamics damping friction>`: viscous (FV) and Coulomb (FS) friction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointDynamics {
    pub damping: f64,
    pub friction: f64,
}

/// A `<mimic joint multiplier offset>`: q = multiplier · q(joint) + offset.
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    pub pos: Pos,
    pub joint: String,
    pub multiplier: f64,
    pub offset: f64,
}

/// An error in a URDF file: where, what, and how to fix it when that is known.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfError {
    pub pos: Pos,
    pub message: String,
    pub hint: Option<String>,
}
