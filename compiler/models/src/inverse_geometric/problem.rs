//! The problem of the inverse geometric model (2.6)–(2.7), (2.3.4), (2.3.5), (2.3.8) for the
//! chain from the base to a terminal frame.
//!
//! fTEd = Z 0Tn E (2.6). The inputs `SX … PZ` are fTEd, the desired location of the terminal
//! frame in the world frame f. The chain's unknowns are its joint variables (active or passive:
//! on a closed-loop robot, the direct path of 2.3.8), except the ones the user holds known
//! (2.3.4). Fixed frames and known joints are constant factors: the ones before the first
//! unknown join Z, the ones after the last join E, the others the next unknown's factor. So
//! 0Tn = F1 … Fm with one unknown in each Fk, and U0 = Z⁻¹ fTEd E⁻¹ (2.7): the symbols `SX … PZ`
//! themselves when Z = E = I, else the preamble's `U011 … U034`. When only some vectors of the
//! pose are satisfied (2.3.5) and a satisfied column of fTEd E⁻¹ would read one that is not
//! (E⁻¹ mixes the columns), E stays in the last factor (Fm E) and U0 = Z⁻¹ fTEd (the guide:
//! use (2.6), not (2.7)).
//!
//! The chain is written from a(j)Tj by (1.3), so the variable change of 2.3.8's remark
//! (ri' = ri + bj, θi' = θi + γj for b, γ ≠ 0 on the path) is implicit in the factors.

use std::collections::HashSet;

use robotc_ir::{Robot, Sigma};
use robotc_symbolic::{EvalError, ExprId, Graph, SymbolKind, evaluate};

use super::{Named, Refusal, Unknown};
use crate::geometric::{FrameId, Mat4, base_matrix, path_to_world, transform};
use crate::lower::SymbolMap;

/// The names of U0 = [s n a P] (2.10), row by row: the inputs.
pub const POSE_INPUTS: [[&str; 4]; 3] = [["SX", "NX", "AX", "PX"], ["SY", "NY", "AY", "PY"], ["SZ", "NZ", "AZ", "PZ"]];

/// Which vectors of U0 = [s n a P] the model must satisfy (2.3.5): all for 6 unknowns, fewer
/// for a chain with fewer joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Elements {
    /// s, column 1.
    pub s: bool,
    /// n, column 2.
    pub n: bool,
    /// a, column 3.
    pub a: bool,
    /// P, column 4.
    pub p: bool,
}

impl Elements {
    /// s, n, a and P.
    pub const ALL: Elements = Elements { s: true, n: true, a: true, p: true };

    /// The default for `unknowns` joint variables: all for 6 or more, a and P for 5 (an axis
    /// in space), P for 4 or fewer.
    pub fn default_for(unknowns: usize) -> Elements {
        match unknowns {
            6.. => Elements::ALL,
            5 => Elements { s: false, n: false, a: true, p: true },
            _ => Elements { s: false, n: false, a: false, p: true },
        }
    }

    /// Whether column `s` (0-based: s, n, a, P) is satisfied.
    pub fn column(&self, s: usize) -> bool {
        [self.s, self.n, self.a, self.p][s]
    }

    /// `s,n,a,P` as written on the command line (`--satisfy a,P`).
    pub fn parse(text: &str) -> Result<Elements, String> {
        let mut e = Elements { s: false, n: false, a: false, p: false };
        for part in text.split(',').map(str::trim) {
            match part {
                "s" | "S" => e.s = true,
                "n" | "N" => e.n = true,
                "a" | "A" => e.a = true,
                "p" | "P" => e.p = true,
                _ => return Err(format!("`{part}`: the vectors of U0 are s, n, a and P (`--satisfy a,P`)")),
            }
        }
        Ok(e)
    }
}

impl std::fmt::Display for Elements {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<&str> =
            ["s", "n", "a", "P"].into_iter().enumerate().filter(|(k, _)| self.column(*k)).map(|(_, n)| n).collect();
        f.write_str(&names.join(", "))
    }
}

/// The user's choices.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Request {
    /// The terminal frame (`--link`): default [`end_effector`].
    pub terminal: Option<FrameId>,
    /// Joint variables of the chain held known (`--known t3`, 2.3.4): inputs, not unknowns.
    pub known: Vec<String>,
    /// The vectors of U0 to satisfy (`--satisfy`, 2.3.5); default [`Elements::default_for`].
    pub satisfy: Option<Elements>,
}

/// The inverse geometric problem of one chain.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The robot's name.
    pub robot: String,
    /// Every id below lives here; the robot's symbols are declared, then `SX … PZ`.
    pub graph: Graph,
    /// The robot's symbols and parameter values.
    pub symbols: SymbolMap,
    /// The terminal frame.
    pub terminal: FrameId,
    /// The unknowns, base to tip.
    pub unknowns: Vec<Unknown>,
    /// F1 … Fm, one per unknown (Fk reads only `unknowns[k]` among the unknowns): their product
    /// is U0.
    pub factors: Vec<Mat4>,
    /// U0 as the solvers read it: the symbols `SX … PZ`, or the preamble's `U0rs`.
    pub desired: Mat4,
    /// Computes `desired` from `SX … PZ` when Z or E is not the identity (empty otherwise).
    pub preamble: Vec<Named>,
    /// The vectors of U0 to satisfy.
    pub satisfy: Elements,
    /// The joint variables held known.
    pub known: Vec<String>,
    /// On a closed-loop robot, the active joints off the direct path (2.3.8): frame numbers.
    pub loop_joints: Vec<FrameId>,
}

/// The default terminal frame: the last link of the tree, or, on a robot with closed loops, the
/// last link that no loop passes through (the end effector: link 6 of the SR400, whose links
/// 7 and 8 close the parallelogram).
pub fn end_effector(robot: &Robot) -> FrameId {
    let last = robot.n_links();
    let in_loop = |j: usize| {
        robot.loops.iter().any(|l| {
            [l.i, l.j]
                .into_iter()
                .any(|end| robot.path_to_base(end).into_iter().take_while(|&x| x != l.root).any(|x| x == j))
        })
    };
    (1..=last).rev().find(|&j| !in_loop(j)).unwrap_or(last) as FrameId
}

/// The problem of `request` on `robot`.
pub fn problem(robot: &Robot, request: &Request) -> Result<Problem, Refusal> {
    let terminal = request.terminal.unwrap_or_else(|| end_effector(robot));
    if terminal < 1 || terminal as usize > robot.n_frames() {
        return Err(Refusal {
            obstacle: format!("frame {terminal} is not a frame of {} (1 … {})", robot.name, robot.n_frames()),
            hint: None,
        });
    }
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let inputs = Mat4 { m: POSE_INPUTS.map(|row| row.map(|n| g.var(n, SymbolKind::GENERIC))) };
    let mut path: Vec<FrameId> = path_to_world(robot, terminal).into_iter().filter(|&x| x > 0).collect();
    path.reverse();
    for k in &request.known {
        let on_path =
            path.iter().any(|&j| robot.frame(j as usize).and_then(|f| f.joint.as_ref()).is_some_and(|v| &v.q == k));
        if !on_path {
            return Err(Refusal {
                obstacle: format!("`{k}` is not a joint variable of the chain from the base to frame {terminal}"),
                hint: None,
            });
        }
    }
    let known: HashSet<&str> = request.known.iter().map(String::as_str).collect();
    let mut unknowns = Vec::new();
    let mut factors = Vec::new();
    let mut pending = Mat4::identity(&mut g); // constant factors since the last unknown
    let mut head: Option<Mat4> = None; // Z · (constants before the first unknown)
    for &j in &path {
        let f = robot.frame(j as usize).expect("a frame of the path");
        let t = transform(robot, &mut g, j);
        let unknown = match (&f.joint, f.sigma) {
            (Some(v), Sigma::Revolute | Sigma::Prismatic) if !known.contains(v.q.as_str()) => Some(v),
            _ => None,
        };
        let Some(v) = unknown else {
            pending = pending.mul(&mut g, &t);
            continue;
        };
        if head.is_none() {
            let z = base_matrix(robot, &mut g, &symbols);
            head = Some(z.mul(&mut g, &pending));
            factors.push(t);
        } else {
            factors.push(pending.mul(&mut g, &t));
        }
        pending = Mat4::identity(&mut g);
        unknowns.push(Unknown {
            name: v.q.clone(),
            symbol: g.symbol_by_name(&v.q).expect("declared joint variable"),
            frame: j,
            prismatic: f.sigma == Sigma::Prismatic,
        });
    }
    if unknowns.is_empty() {
        return Err(Refusal {
            obstacle: format!("the chain from the base to frame {terminal} has no joint to solve for"),
            hint: None,
        });
    }
    if unknowns.len() > 6 {
        let names: Vec<&str> = unknowns.iter().map(|u| u.name.as_str()).collect();
        return Err(Refusal {
            obstacle: format!(
                "the chain has {} joint variables ({}): the pose gives six equations (2.3.4)",
                unknowns.len(),
                names.join(", ")
            ),
            hint: Some(format!("hold {} of them known: `--known {}`", unknowns.len() - 6, names[names.len() / 2])),
        });
    }
    let head = head.expect("an unknown was found");
    let satisfy = request.satisfy.unwrap_or_else(|| Elements::default_for(unknowns.len()));
    let mut tail = pending;
    if mixes(&mut g, &tail, satisfy) {
        // (2.3.5): only some vectors of fTEd are given, and fTEd E⁻¹ would read the others:
        // E stays in the last factor (the guide: use (2.6), not (2.7))
        let last = factors.last_mut().expect("an unknown was found");
        *last = last.mul(&mut g, &tail);
        tail = Mat4::identity(&mut g);
    }
    let mut preamble = Vec::new();
    let desired = if is_identity(&g, &head) && is_identity(&g, &tail) {
        inputs
    } else {
        // U0 = (Z C)⁻¹ fTEd E⁻¹ (2.7)
        let hi = head.rigid_inverse(&mut g);
        let ti = tail.rigid_inverse(&mut g);
        let u0 = hi.mul(&mut g, &inputs).mul(&mut g, &ti);
        let mut m = u0.m;
        for (r, row) in m.iter_mut().enumerate() {
            for (s, cell) in row.iter_mut().enumerate() {
                let name = format!("U0{}{}", r + 1, s + 1);
                let symbol = g.symbol(&name, SymbolKind::GENERIC);
                preamble.push(Named { name, symbol, expr: *cell });
                *cell = g.sym(symbol);
            }
        }
        Mat4 { m }
    };
    let loop_joints = if robot.loops.is_empty() {
        Vec::new()
    } else {
        robot
            .frames
            .iter()
            .filter(|f| f.mu && f.joint.is_some() && f.sigma != Sigma::Fixed && !path.contains(&(f.j as FrameId)))
            .map(|f| f.j as FrameId)
            .collect()
    };
    Ok(Problem {
        robot: robot.name.clone(),
        graph: g,
        symbols,
        terminal,
        unknowns,
        factors,
        desired,
        preamble,
        satisfy,
        known: request.known.clone(),
        loop_joints,
    })
}

/// Whether a satisfied column of fTEd E⁻¹ reads a column of fTEd that is not satisfied: column
/// j of the product reads column i < 3 of fTEd where E⁻¹(i, j) ≠ 0 (and P always).
fn mixes(g: &mut Graph, tail: &Mat4, satisfy: Elements) -> bool {
    let inverse = tail.rigid_inverse(g);
    let zero = |e: ExprId| g.as_num(e).is_some_and(|n| n.is_zero());
    (0..4).filter(|&j| satisfy.column(j)).any(|j| (0..3).any(|i| !satisfy.column(i) && !zero(inverse.m[i][j])))
}

/// Whether every element of `m` is exactly the identity's.
fn is_identity(g: &Graph, m: &Mat4) -> bool {
    (0..3).all(|r| {
        (0..4).all(|s| {
            let want = if r == s { 1.0 } else { 0.0 };
            g.as_num(m.m[r][s]).is_some_and(|x| x.to_f64() == want)
        })
    })
}

impl Problem {
    /// U0 = F1 … Fm at the unknowns `q` (in [`Problem::unknowns`] order), the parameters at
    /// their values and `values` for the other symbols (the known joints, symbolic
    /// parameters): the first three rows.
    pub fn u0_at(&self, q: &[f64], values: &dyn Fn(&str) -> Option<f64>) -> Result<[[f64; 4]; 3], EvalError> {
        let mut g = self.graph.clone();
        let mut t = Mat4::identity(&mut g);
        for f in &self.factors {
            t = t.mul(&mut g, f);
        }
        let roots: Vec<ExprId> = t.m.iter().flatten().copied().collect();
        let v = evaluate(&g, &roots, &|s| {
            if let Some(k) = self.unknowns.iter().position(|u| u.symbol == s) {
                return q.get(k).copied();
            }
            let info = g.symbol_info(s);
            values(&info.name).or(info.value)
        })?;
        Ok(std::array::from_fn(|r| std::array::from_fn(|s| v[r * 4 + s])))
    }
}
