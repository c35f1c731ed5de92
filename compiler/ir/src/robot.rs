use crate::Expr;

/// The structure of a robot, inferred from its frames (guide 1.3–1.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Structure {
    /// A simple open loop: a(j) = j − 1 for every frame of the tree.
    Serial,
    Tree,
    Closed,
}

impl Structure {
    /// The `.par` `Type` code: 0 simple, 1 tree, 2 closed.
    pub fn code(self) -> u8 {
        match self {
            Structure::Serial => 0,
            Structure::Tree => 1,
            Structure::Closed => 2,
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Structure::Serial => "simple open loop",
            Structure::Tree => "tree structure",
            Structure::Closed => "closed loop",
        }
    }
}

/// σj: 0 revolute, 1 prismatic, 2 fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sigma {
    Revolute,
    Prismatic,
    Fixed,
}

impl Sigma {
    pub fn code(self) -> u8 {
        match self {
            Sigma::Revolute => 0,
            Sigma::Prismatic => 1,
            Sigma::Fixed => 2,
        }
    }
}

/// What a frame is in the description.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FrameRole {
    /// A frame of the equivalent tree, 1 ≤ j ≤ n: a link and the joint that carries it.
    Tree,
    /// A cut joint k, n < k ≤ n + B, of loop `loop_index`.
    Cut { loop_index: usize },
    /// The closure frame k + B of loop `loop_index`, fixed on link j.
    Closure { loop_index: usize },
}

/// The symbols of a joint: qj, q̇j, q̈j.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct JointVar {
    pub q: String,
    pub qp: String,
    pub qdp: String,
}

/// One row of the geometric table.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub j: usize,
    /// The name in the spec (`j3`, `wrist.1`, `tool`).
    pub name: String,
    /// a(j); 0 is the base.
    pub ant: usize,
    pub sigma: Sigma,
    /// μj: true if the joint is actuated.
    pub mu: bool,
    pub role: FrameRole,
    pub gamma: Expr,
    pub b: Expr,
    pub alpha: Expr,
    pub d: Expr,
    pub theta: Expr,
    pub r: Expr,
    /// The joint variable; `None` for fixed frames.
    pub joint: Option<JointVar>,
    /// The stiffness Kj of an elastic joint (guide 1.3, example 1.5).
    pub stiffness: Option<Expr>,
    /// The joint type and element index when the frame comes from a composite joint.
    pub composite: Option<(String, usize)>,
    /// The joint's limits (none on fixed frames, `frame`s and closure frames).
    pub limits: JointLimits,
}

/// The limits of a joint, each optional, in SI: `lower` and `upper` positions of qj (rad for a
/// revolute joint, m for a prismatic one), the largest speed |q̇j| (rad/s or m/s) and the
/// largest effort |Γj| (N·m or N). Not part of the guide's tables: the models do not use them;
/// `robotc table`, the `.par` writer (a comment), the URDF export and the controllers'
/// `LIMITS` table show them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JointLimits {
    pub lower: Option<Expr>,
    pub upper: Option<Expr>,
    pub velocity: Option<Expr>,
    pub effort: Option<Expr>,
}

impl JointLimits {
    /// The field names of the language, in the order of [`JointLimits::values`].
    pub const NAMES: [&'static str; 4] = ["lower", "upper", "velocity", "effort"];

    /// lower, upper, velocity, effort.
    pub fn values(&self) -> [Option<&Expr>; 4] {
        [self.lower.as_ref(), self.upper.as_ref(), self.velocity.as_ref(), self.effort.as_ref()]
    }

    /// The slot of a limit by its name in [`JointLimits::NAMES`].
    pub fn slot_mut(&mut self, name: &str) -> Option<&mut Option<Expr>> {
        match name {
            "lower" => Some(&mut self.lower),
            "upper" => Some(&mut self.upper),
            "velocity" => Some(&mut self.velocity),
            "effort" => Some(&mut self.effort),
            _ => None,
        }
    }

    /// No limit is given.
    pub fn is_empty(&self) -> bool {
        self.values().iter().all(Option::is_none)
    }
}

impl Frame {
    /// The geometric parameters in the order of the guide's tables: γ, b, α, d, θ, r.
    pub fn params(&self) -> [&Expr; 6] {
        [&self.gamma, &self.b, &self.alpha, &self.d, &self.theta, &self.r]
    }
}

/// One row of the dynamic table (5.4.1.2) and the wrench the link exerts (5.4.1.3).
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub j: usize,
    pub name: String,
    /// XX, XY, XZ, YY, YZ, ZZ: the inertia jJj about the origin of frame j.
    pub inertia: [Expr; 6],
    /// MX, MY, MZ: the first moments jMSj.
    pub ms: [Expr; 3],
    pub mass: Expr,
    /// IA: the rotor inertia referred to the joint side.
    pub ia: Expr,
    /// FV, FS: viscous and Coulomb friction.
    pub fv: Expr,
    pub fs: Expr,
    /// GR: the total transmission ratio of the joint's drive, joint speed × GR = motor speed
    /// (dimensionless, default 1; the partial-loads paper's (54): motor torque = Γ / GR). Not a
    /// parameter of the dynamic table: only the `loads` model uses it.
    pub gr: Expr,
    /// FX, FY, FZ, CX, CY, CZ: the wrench of the link on the environment.
    pub wrench: [Expr; 6],
    /// A virtual or declared-massless link (every inertial parameter is 0).
    pub massless: bool,
}

impl Link {
    /// The 13 parameters in the order of the guide's dynamic table:
    /// XX XY XZ YY YZ ZZ MX MY MZ M IA FV FS.
    pub fn params(&self) -> [&Expr; 13] {
        let [xx, xy, xz, yy, yz, zz] = &self.inertia;
        let [mx, my, mz] = &self.ms;
        [xx, xy, xz, yy, yz, zz, mx, my, mz, &self.mass, &self.ia, &self.fv, &self.fs]
    }

    pub const PARAM_NAMES: [&'static str; 13] =
        ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA", "FV", "FS"];

    pub const WRENCH_NAMES: [&'static str; 6] = ["FX", "FY", "FZ", "CX", "CY", "CZ"];
}

/// A closed loop: the cut joint k between links i = a(k) and j = a(k+B).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Loop {
    pub name: String,
    pub cut: usize,
    pub closure: usize,
    pub i: usize,
    pub j: usize,
    /// The first common link of the two branches (footnote of 1.5).
    pub root: usize,
    /// A composite cut joint (spherical, universal, cylindrical): the frames of its elements
    /// before the last, from link i on (tree frames, massless virtual links, their variables
    /// cut variables q̇c; guide 2.6, remark 1); the last element is the cut frame k, and
    /// `i` = a(k) is the last of them. Empty for an elementary cut joint.
    pub cut_elements: Vec<usize>,
}

impl Loop {
    /// The frames that carry the cut variables q̇c of the loop: the elements of a composite
    /// cut joint, then the cut frame k.
    pub fn cut_frames(&self) -> Vec<usize> {
        self.cut_elements.iter().copied().chain([self.cut]).collect()
    }

    /// Whether frame `j` carries a cut variable of the loop.
    pub fn is_cut_frame(&self, j: usize) -> bool {
        j == self.cut || self.cut_elements.contains(&j)
    }
}

/// A declared parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    /// The value as written, converted to SI (`0.45 m` is 9/20), or another parameter.
    pub value: Option<Expr>,
}

/// The placement and motion of the base (5.4.1.3).
#[derive(Clone, Debug, PartialEq)]
pub struct Base {
    /// The first three rows of Z = fT0, the base in the world frame.
    pub z: [[Expr; 4]; 3],
    pub w: [Expr; 3],
    pub wp: [Expr; 3],
    pub v: [Expr; 3],
    pub vp: [Expr; 3],
}

impl Default for Base {
    fn default() -> Self {
        let row = |k: usize| std::array::from_fn(|c| if c == k { Expr::one() } else { Expr::zero() });
        Base {
            z: [row(0), row(1), row(2)],
            w: Default::default(),
            wp: Default::default(),
            v: Default::default(),
            vp: Default::default(),
        }
    }
}

/// A robot description, lowered and numbered.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    pub structure: Structure,
    /// Every frame, `frames[j - 1].j == j`: the n frames of the tree, the B cut joints, the
    /// B closure frames.
    pub frames: Vec<Frame>,
    /// The dynamic table of the n moving links, `links[j - 1].j == j`.
    pub links: Vec<Link>,
    pub loops: Vec<Loop>,
    pub params: Vec<Param>,
    /// The acceleration of gravity g in frame 0 (G1, G2, G3).
    pub gravity: [Expr; 3],
    pub base: Base,
}

impl Robot {
    /// n: the number of moving links (the frames of the equivalent tree).
    pub fn n_links(&self) -> usize {
        self.links.len()
    }

    /// B: the number of closed loops.
    pub fn n_loops(&self) -> usize {
        self.loops.len()
    }

    /// L = n + B: the number of joints (fixed frames of the tree included, as SYMORO+ counts).
    pub fn n_joints(&self) -> usize {
        self.n_links() + self.n_loops()
    }

    /// Nf = n + 2B.
    pub fn n_frames(&self) -> usize {
        self.frames.len()
    }

    pub fn frame(&self, j: usize) -> Option<&Frame> {
        j.checked_sub(1).and_then(|i| self.frames.get(i))
    }

    pub fn frame_by_name(&self, name: &str) -> Option<&Frame> {
        self.frames.iter().find(|f| f.name == name)
    }

    /// The number of actuated joints N.
    pub fn n_active(&self) -> usize {
        self.frames.iter().filter(|f| f.mu).count()
    }

    /// The degrees of freedom of the tree: its frames that carry a joint variable.
    pub fn n_tree_joints(&self) -> usize {
        self.frames.iter().filter(|f| f.role == FrameRole::Tree && f.joint.is_some()).count()
    }

    /// The successors of frame (link) i: every frame whose antecedent is i.
    pub fn successors(&self, i: usize) -> impl Iterator<Item = &Frame> {
        self.frames.iter().filter(move |f| f.ant == i)
    }

    /// The path of links from `j` down to the base, `j` first, 0 last.
    pub fn path_to_base(&self, j: usize) -> Vec<usize> {
        let mut path = vec![j];
        let mut current = j;
        while current != 0 {
            match self.frame(current) {
                Some(f) if f.ant < current || f.role != FrameRole::Tree => {
                    current = f.ant;
                    path.push(current);
                }
                _ => break,
            }
        }
        path
    }
}
