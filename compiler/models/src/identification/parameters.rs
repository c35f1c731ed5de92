//! The standard dynamic parameters of a robot, as the identification models and the base
//! parameters index them (3.59), (3.71), 5.8: per link j, XXj XYj XZj YYj YZj ZZj MXj MYj MZj
//! Mj (Kj of (3.71)), then IAj (3.74), then the friction parameters FVj FSj.

use robotc_ir::{Expr, Link, Robot};

use super::super::dynamic::tree_joints;

/// Which parameter of a link: the columns of the guide's dynamic table (5.4.1.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// XX: jJj about Oj, (1, 1).
    XX,
    /// XY: (1, 2).
    XY,
    /// XZ: (1, 3).
    XZ,
    /// YY: (2, 2).
    YY,
    /// YZ: (2, 3).
    YZ,
    /// ZZ: (3, 3).
    ZZ,
    /// MX: jMSj, x.
    MX,
    /// MY: y.
    MY,
    /// MZ: z.
    MZ,
    /// M.
    M,
    /// IA: the rotor inertia.
    IA,
    /// FV: viscous friction.
    FV,
    /// FS: Coulomb friction.
    FS,
}

impl Kind {
    /// The ten inertial parameters of Kj (3.71), in order.
    pub const INERTIAL: [Kind; 10] =
        [Kind::XX, Kind::XY, Kind::XZ, Kind::YY, Kind::YZ, Kind::ZZ, Kind::MX, Kind::MY, Kind::MZ, Kind::M];

    /// The name as the dynamic table writes it.
    pub fn name(self) -> &'static str {
        match self {
            Kind::XX => "XX",
            Kind::XY => "XY",
            Kind::XZ => "XZ",
            Kind::YY => "YY",
            Kind::YZ => "YZ",
            Kind::ZZ => "ZZ",
            Kind::MX => "MX",
            Kind::MY => "MY",
            Kind::MZ => "MZ",
            Kind::M => "M",
            Kind::IA => "IA",
            Kind::FV => "FV",
            Kind::FS => "FS",
        }
    }

    /// The position of the parameter in [`Link::params`] (the dynamic table's order).
    pub fn column(self) -> usize {
        self as usize
    }

    /// Whether the parameter is one of the ten of Kj (3.71).
    pub fn is_inertial(self) -> bool {
        self.column() < 10
    }
}

/// One standard parameter: `kind` of the link of frame `frame`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Parameter {
    /// The frame j of the link.
    pub frame: usize,
    /// Which of its parameters.
    pub kind: Kind,
}

impl Parameter {
    /// The guide's name: the kind and the frame number, `XX6`, `IA1` (the names SYMORO+ gives
    /// the general parameters, whatever the description calls the symbol).
    pub fn name(&self) -> String {
        format!("{}{}", self.kind.name(), self.frame)
    }

    /// The parameter's value expression in the description.
    pub fn expr<'r>(&self, robot: &'r Robot) -> &'r Expr {
        link(robot, self.frame).params()[self.kind.column()]
    }
}

fn link(robot: &Robot, frame: usize) -> &Link {
    &robot.links[frame - 1]
}

/// Which parameters [`standard_parameters`] lists besides the ten inertial ones of each link.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Extra {
    /// IAj of each joint (3.74).
    pub rotor_inertia: bool,
    /// FVj, FSj of each joint.
    pub friction: bool,
}

/// The standard parameters of `robot`, link by link in frame order: the ten of Kj for every
/// link that can carry mass (massless virtual links and fixed frames declared massless are
/// left out, their parameters being 0 by the language's rules), then IAj, FVj, FSj for the
/// links with a joint of the equivalent tree, as `extra` asks.
pub fn standard_parameters(robot: &Robot, extra: Extra) -> Vec<Parameter> {
    let joints: Vec<usize> = tree_joints(robot).into_iter().map(|(j, _)| j).collect();
    let mut out = Vec::new();
    for l in &robot.links {
        if l.massless || !robot.frame(l.j).is_some_and(|f| f.role == robotc_ir::FrameRole::Tree) {
            continue;
        }
        out.extend(Kind::INERTIAL.iter().map(|&kind| Parameter { frame: l.j, kind }));
        if joints.contains(&l.j) {
            if extra.rotor_inertia {
                out.push(Parameter { frame: l.j, kind: Kind::IA });
            }
            if extra.friction {
                out.extend([Kind::FV, Kind::FS].map(|kind| Parameter { frame: l.j, kind }));
            }
        }
    }
    out
}
