//! The contents of a `.par` file as data: [`ParRobot`], and the errors of reading one, [`ParError`].

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

/// The dynamic parameters of a link, in the order SYMORO+ writes them: inertia about the origin of
/// frame j (`XX … ZZ`), first moments (`MX MY MZ`), mass `M`, rotor inertia `IA`, viscous and
/// Coulomb friction (`FV FS`), then the external wrench the link exerts on the environment
/// (`FX FY FZ CX CY CZ`).
pub const DYNAMIC_KEYS: [&str; 19] =
    ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA", "FV", "FS", "FX", "FY", "FZ", "CX", "CY", "CZ"];

/// The inertial, rotor and friction parameters among [`DYNAMIC_KEYS`] (a link's `link` block).
pub const INERTIAL_KEYS: [&str; 13] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA", "FV", "FS"];

/// The external-wrench parameters among [`DYNAMIC_KEYS`] (a link's `wrench`).
pub const WRENCH_KEYS: [&str; 6] = ["FX", "FY", "FZ", "CX", "CY", "CZ"];

/// A robot as a SYMORO+ `.par` file describes it (guide 5.4.1), in Khalil–Kleinfinger notation.
///
/// Every per-frame, per-link and per-joint vector is indexed from 0 for number 1: `ant[0]` is
/// a(1). Values are **value strings**: expressions in the `.symo` expression syntax, normalised
/// (`pi` for π, numbers as written, symbols as written, operators `+ - * / ^`, function calls
/// `sin(x)`, parentheses only where needed), for example `-pi/2`, `th2 - pi/2`, `0.45`, `D3`.
/// [`crate::read_par`] produces them in that form; [`crate::write_par`] turns them back into
/// Mathematica (`Pi`, `Sin[x]`, `1.5*^-3`).
///
/// Invariants of a robot returned by [`crate::read_par`] (a robot filled by hand should keep them,
/// [`crate::write_par`] does not check them): `nf = nl + 2 (nj − nl)`; the frame vectors have `nf`
/// entries, the joint vectors `nj`, each `dynamic` entry `nl`; `eta` and `k` are empty or have `nj`
/// entries; a(j) < j.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ParRobot {
    /// The robot's name, from `(* Robotname = 'name' *)`; empty when the file gives none.
    pub name: String,
    /// NF, the number of frames: `nl + 2 B` where B = `nj − nl` is the number of closed loops.
    pub nf: usize,
    /// NL, the number of moving links.
    pub nl: usize,
    /// NJ, the number of joints (`nl` for open structures, `nl + B` for closed ones).
    pub nj: usize,
    /// `Type`: 0 simple open chain, 1 tree, 2 closed loops.
    pub structure: u8,
    /// OpenSYMORO's `is_mobile` (the base link 0 moves); false for SYMORO+ files.
    pub is_mobile: bool,
    /// OpenSYMORO's `is_floating` (the base link 0 floats); false for SYMORO+ files.
    pub is_floating: bool,
    /// a(j), the antecedent of frame j, per frame 1..=NF (0 is the base).
    pub ant: Vec<usize>,
    /// σj per frame: 0 revolute, 1 prismatic, 2 fixed frame.
    pub sigma: Vec<u8>,
    /// µj per frame: 1 active (motorised), 0 passive.
    pub mu: Vec<u8>,
    /// γj per frame (angle about zi between xi and uj).
    pub gamma: Vec<String>,
    /// bj per frame (distance along zi between xi and uj).
    pub b: Vec<String>,
    /// αj per frame (angle about uj between zi and zj).
    pub alpha: Vec<String>,
    /// dj per frame (distance along uj between zi and zj).
    pub d: Vec<String>,
    /// θj per frame: the joint variable of a revolute joint (or an expression holding it), else a
    /// constant.
    pub theta: Vec<String>,
    /// rj per frame: the joint variable of a prismatic joint (or an expression holding it), else a
    /// constant.
    pub r: Vec<String>,
    /// OpenSYMORO's `eta` per joint 1..=NJ: 1 for an elastic joint, 0 for a rigid one. Empty when
    /// the file has no `eta` (every joint rigid).
    pub eta: Vec<u8>,
    /// OpenSYMORO's `k` per joint: the stiffness Kj of an elastic joint. Empty when absent.
    pub k: Vec<String>,
    /// The dynamic parameters per link 1..=NL, keyed by the upper-case names of
    /// [`DYNAMIC_KEYS`] (`"XX"`, …, `"CZ"`); [`crate::read_par`] fills all 19 keys.
    pub dynamic: BTreeMap<String, Vec<String>>,
    /// The dynamic parameters of the base link 0 that OpenSYMORO writes for mobile and floating
    /// robots (its lists then have NL + 1 values, link 0 first), keyed like `dynamic`. Empty
    /// otherwise; [`crate::write_par`] writes them only when `is_mobile` or `is_floating` is set.
    pub base_dynamic: BTreeMap<String, String>,
    /// The names (or values) of q̇j per joint 1..=NJ, `QPj` by default.
    pub qp: Vec<String>,
    /// The names (or values) of q̈j per joint, `QDPj` by default.
    pub qdp: Vec<String>,
    /// `W0`: angular velocity of the base, in frame 0.
    pub w0: [String; 3],
    /// `WP0`: angular acceleration of the base.
    pub wp0: [String; 3],
    /// `V0`: linear velocity of the base.
    pub v0: [String; 3],
    /// `VP0`: linear acceleration of the base.
    pub vp0: [String; 3],
    /// `Z`: the 4×4 transformation fT0 of frame 0 in the general fixed frame, row-major
    /// (Z11, Z12, Z13, Z14, Z21, …, Z44).
    pub z: [String; 16],
    /// `G`: the acceleration of gravity in frame 0.
    pub g: [String; 3],
    /// The values of the symbols that have one, in SI (lengths in m, masses in kg, angles in
    /// radians), in order: `D3 = 0.45;` lines, the form SYMORO+'s `.cons` file gives constants
    /// in (guide 5.8.1). Name and value string.
    pub constants: Vec<(String, String)>,
    /// The joint limits, which `.par` has no key for: per limited joint, its name in the spec
    /// and its `lower`, `upper`, `velocity`, `effort` as value strings in SI (rad or m, rad/s or
    /// m/s, N·m or N), `None` where absent. [`crate::write_par`] writes them as a comment
    /// `(* limits j2: lower = …, upper = … *)`, which [`crate::read_par`] ignores: always empty
    /// after reading.
    #[serde(default)]
    pub limits: Vec<(String, [Option<String>; 4])>,
}

impl ParRobot {
    /// A robot with SYMORO+'s defaults for a new robot (guide 5.4.1): every joint revolute and
    /// active, a(j) = j − 1, every geometric parameter 0 but θj = `tj`; for a closed structure
    /// (`nj > nl`) the frames nj+1..nf are fixed frames (σ = 2, µ = 0) on link 0 and the cut
    /// frames nl+1..nj sit on link 0 too, to be placed by the caller; general dynamic parameters
    /// and external forces (`XXj`, …, `CZj`); `QPj`, `QDPj`; a base at rest, Z the identity;
    /// gravity `G1, G2, G3`.
    pub fn new(name: impl Into<String>, nl: usize, nj: usize) -> ParRobot {
        let nj = nj.max(nl);
        let nf = nl + 2 * (nj - nl);
        let zero = || "0".to_string();
        let frame_is_fixed = |j: usize| j > nj;
        let ant = (1..=nf).map(|j| if j <= nl { j - 1 } else { 0 }).collect();
        let sigma = (1..=nf).map(|j| if frame_is_fixed(j) { 2 } else { 0 }).collect();
        let mu = (1..=nf).map(|j| u8::from(j <= nl)).collect();
        let theta = (1..=nf).map(|j| if frame_is_fixed(j) { zero() } else { format!("t{j}") }).collect();
        let dynamic =
            DYNAMIC_KEYS.iter().map(|key| (key.to_string(), (1..=nl).map(|j| format!("{key}{j}")).collect())).collect();
        let vector = |prefix: &str| [1, 2, 3].map(|i| if prefix.is_empty() { zero() } else { format!("{prefix}{i}") });
        ParRobot {
            name: name.into(),
            nf,
            nl,
            nj,
            structure: if nj > nl { 2 } else { 0 },
            is_mobile: false,
            is_floating: false,
            ant,
            sigma,
            mu,
            gamma: vec![zero(); nf],
            b: vec![zero(); nf],
            alpha: vec![zero(); nf],
            d: vec![zero(); nf],
            theta,
            r: vec![zero(); nf],
            eta: Vec::new(),
            k: Vec::new(),
            dynamic,
            base_dynamic: BTreeMap::new(),
            qp: (1..=nj).map(|j| format!("QP{j}")).collect(),
            qdp: (1..=nj).map(|j| format!("QDP{j}")).collect(),
            w0: vector(""),
            wp0: vector(""),
            v0: vector(""),
            vp0: vector(""),
            z: identity(),
            g: vector("G"),
            constants: Vec::new(),
            limits: Vec::new(),
        }
    }

    /// The number of closed loops, B = NJ − NL.
    pub fn loops(&self) -> usize {
        self.nj.saturating_sub(self.nl)
    }
}

impl Default for ParRobot {
    /// An empty robot (no links), to be filled field by field.
    fn default() -> ParRobot {
        ParRobot::new("", 0, 0)
    }
}

/// The 4×4 identity, row-major, as value strings.
pub(crate) fn identity() -> [String; 16] {
    std::array::from_fn(|i| if i % 5 == 0 { "1" } else { "0" }.to_string())
}

/// A place in a `.par` file: 1-based line and column (in characters of the decoded text).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Pos {
    pub line: usize,
    pub column: usize,
}

impl Pos {
    /// The start of the file, for what the file lacks (`missing NL`).
    pub(crate) const START: Pos = Pos { line: 1, column: 1 };
}

/// An error in a `.par` file, at a line and column.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ParError {
    /// The 1-based line of the error (of the key, for an error about a whole list).
    pub line: usize,
    /// The 1-based column of the error on its line, in characters.
    pub column: usize,
    /// What is wrong, citing the key or value.
    pub message: String,
    /// How to fix it, where that is known.
    pub hint: Option<String>,
}

impl ParError {
    pub(crate) fn new(pos: Pos, message: impl Into<String>) -> ParError {
        ParError { line: pos.line, column: pos.column, message: message.into(), hint: None }
    }

    pub(crate) fn with_hint(mut self, hint: impl Into<String>) -> ParError {
        self.hint = Some(hint.into());
        self
    }
}

impl fmt::Display for ParError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}: {}", self.line, self.column, self.message)?;
        if let Some(hint) = &self.hint {
            write!(f, " (hint: {hint})")?;
        }
        Ok(())
    }
}

impl std::error::Error for ParError {}
