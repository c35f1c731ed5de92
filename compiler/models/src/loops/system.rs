//! The numeric loop system: the loop products k+BTj … iTk of every loop, evaluated from a
//! compiled tape of the frames' geometric parameters, their residuals and Jacobians, and the
//! damped Newton (Levenberg–Marquardt) closure solver.

use std::collections::HashMap;
use std::fmt;

use nalgebra::{DMatrix, DVector};
use robotc_ir::{FrameRole, Robot, Sigma};
use robotc_symbolic::{Graph, Tape};

use super::limits::{Deadline, MAX_DAMPING_TRIES, MAX_NEWTON_ITERATIONS, MAX_RANDOM_DRAWS};
use crate::geometric::{FrameId, chain};
use crate::lower::{SymbolMap, lower_expr};

/// What a joint variable of a loop is (guide (1.6)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarKind {
    /// qa: an actuated joint of the equivalent tree (μ = 1).
    Active,
    /// qp: a passive joint of the equivalent tree (μ = 0).
    Passive,
    /// qc: the variable of a cut joint, or of an element of a composite cut joint (a tree
    /// frame of [`robotc_ir::Loop::cut_elements`]; guide 2.6, remark 1).
    Cut,
}

/// A joint variable that takes part in a loop.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopVar {
    /// The symbol (`t3`, `r5`).
    pub name: String,
    /// The frame that carries it.
    pub frame: usize,
    /// Its role.
    pub kind: VarKind,
    /// σ = 1.
    pub prismatic: bool,
}

/// One loop of the system.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopInfo {
    /// The loop's name in the spec.
    pub name: String,
    /// The cut frame k.
    pub cut: usize,
    /// The closure frame k+B.
    pub closure: usize,
    /// The indices (into [`LoopSystem::vars`]) of the variables of the frames of the loop.
    pub vars: Vec<usize>,
    /// The factors of k+BTk, (frame, inverse) in product order.
    pub factors: Vec<(usize, bool)>,
    /// A composite cut joint: the frames of e1Tk, its elements after the first e1 then k
    /// (empty for an elementary cut joint, e1 = k). The rows of the loop are projected in e1
    /// (see [`LoopSystem::twist_jacobian`]).
    pub reference: Vec<usize>,
}

/// A value the loops depend on that is not finite (∞ or NaN): a geometric parameter of a frame
/// of the loops, or a joint value given to [`close_loops`]. The constraint equations cannot be
/// evaluated, and no iteration is tried.
#[derive(Clone, Debug, PartialEq)]
pub struct NonFinite {
    /// What it is: "`alpha` of `j5`", "the value of `t1`".
    pub what: String,
    /// The frame whose parameter it is (its name in the spec), if it is one.
    pub frame: Option<String>,
    /// Its value.
    pub value: f64,
}

impl fmt::Display for NonFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "loop constraints cannot be evaluated: a non-finite parameter ({} is {})", self.what, self.value)
    }
}

/// The names of a frame's geometric parameters, in the order of [`robotc_ir::Frame::params`].
const PARAM_NAMES: [&str; 6] = ["gamma", "b", "alpha", "d", "theta", "r"];

/// Why the loops could not be closed.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosureError {
    /// The loop with the largest residual.
    pub loop_name: String,
    /// The largest element of k+BTk − I4 of that loop after the last restart.
    pub residual: f64,
    /// The loops were not solved at all: a parameter is not finite.
    pub non_finite: Option<NonFinite>,
}

impl fmt::Display for ClosureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.non_finite {
            Some(bad) => write!(f, "{bad}"),
            None => write!(f, "loop `{}` does not close: residual {:.3e}", self.loop_name, self.residual),
        }
    }
}

impl std::error::Error for ClosureError {}

/// A 3×4 rigid transform [A P] (the last row 0 0 0 1 implied).
pub(crate) type M34 = [[f64; 4]; 3];

pub(crate) fn m_identity() -> M34 {
    [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
}

pub(crate) fn m_mul(a: &M34, b: &M34) -> M34 {
    let mut m = [[0.0; 4]; 3];
    for r in 0..3 {
        for s in 0..4 {
            let mut x = if s == 3 { a[r][3] } else { 0.0 };
            for k in 0..3 {
                x += a[r][k] * b[k][s];
            }
            m[r][s] = x;
        }
    }
    m
}

fn m_inverse(a: &M34) -> M34 {
    let mut m = [[0.0; 4]; 3];
    for r in 0..3 {
        for s in 0..3 {
            m[r][s] = a[s][r];
        }
        m[r][3] = -(a[0][r] * a[0][3] + a[1][r] * a[1][3] + a[2][r] * a[2][3]);
    }
    m
}

/// a(j)Tj by (1.3) from γ, b, α, d, θ, r.
fn m_frame(p: &[f64]) -> M34 {
    let [gamma, b, alpha, d, theta, r] = [p[0], p[1], p[2], p[3], p[4], p[5]];
    let (sg, cg) = gamma.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    let (st, ct) = theta.sin_cos();
    [
        [cg * ct - sg * ca * st, -cg * st - sg * ca * ct, sg * sa, d * cg + r * sg * sa],
        [sg * ct + cg * ca * st, -sg * st + cg * ca * ct, -cg * sa, d * sg - r * cg * sa],
        [sa * st, sa * ct, ca, r * ca + b],
    ]
}

/// A value for a parameter without a numeric value: generic (pseudo-random from its name, in
/// [0.35, 1.35)), so that checks hold for almost every value of the symbolic parameters.
pub fn generic_value(name: &str) -> f64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in name.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    0.35 + (h >> 11) as f64 / (1u64 << 53) as f64
}

/// A small deterministic generator (SplitMix64), for seeded samples.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−a, a).
    pub fn sym(&mut self, a: f64) -> f64 {
        (2.0 * self.next_f64() - 1.0) * a
    }
}

/// The loops of a robot as a numeric system over their joint variables.
pub struct LoopSystem {
    /// The joint variables of the frames of the loops, in frame order.
    pub vars: Vec<LoopVar>,
    /// The loops, in the robot's order.
    pub loops: Vec<LoopInfo>,
    tape: Tape,
    frame_slot: HashMap<usize, usize>,
    /// The first geometric parameter of the loops that is not finite, if any: every solver
    /// refuses to iterate on such a system.
    pub non_finite: Option<NonFinite>,
}

/// The closure tolerance: the largest element of k+BTk − I4.
pub const TOLERANCE: f64 = 1e-12;

impl LoopSystem {
    /// The system of `robot`'s loops. Parameters take the values of `values` first (by name),
    /// then their value in the spec, else a generic value ([`generic_value`]).
    pub fn new(robot: &Robot, values: &HashMap<String, f64>) -> LoopSystem {
        let all: Vec<usize> = (0..robot.loops.len()).collect();
        LoopSystem::of_loops(robot, values, &all)
    }

    /// The system of some of `robot`'s loops (indices into `robot.loops`, in order), as
    /// [`LoopSystem::new`] builds it for all.
    pub fn of_loops(robot: &Robot, values: &HashMap<String, f64>, which: &[usize]) -> LoopSystem {
        let mut loops = Vec::new();
        let mut frames: Vec<usize> = Vec::new();
        for lp in which.iter().map(|&l| &robot.loops[l]) {
            let factors: Vec<(usize, bool)> = chain(robot, lp.closure as FrameId, lp.cut as FrameId)
                .into_iter()
                .map(|f| (f.frame as usize, f.inverse))
                .collect();
            for &(x, _) in &factors {
                if !frames.contains(&x) {
                    frames.push(x);
                }
            }
            let reference = if lp.cut_elements.is_empty() { Vec::new() } else { lp.cut_frames()[1..].to_vec() };
            loops.push(LoopInfo {
                name: lp.name.clone(),
                cut: lp.cut,
                closure: lp.closure,
                vars: Vec::new(),
                factors,
                reference,
            });
        }
        frames.sort_unstable();
        let mut vars = Vec::new();
        for &x in &frames {
            let f = &robot.frames[x - 1];
            let Some(v) = &f.joint else { continue };
            if f.sigma == Sigma::Fixed {
                continue;
            }
            let kind = match f.role {
                FrameRole::Cut { .. } => VarKind::Cut,
                _ if robot.loops.iter().any(|lp| lp.cut_elements.contains(&x)) => VarKind::Cut,
                _ if f.mu => VarKind::Active,
                _ => VarKind::Passive,
            };
            vars.push(LoopVar { name: v.q.clone(), frame: x, kind, prismatic: f.sigma == Sigma::Prismatic });
        }
        for lp in &mut loops {
            lp.vars = (0..vars.len()).filter(|&k| lp.factors.iter().any(|&(x, _)| x == vars[k].frame)).collect();
        }
        let symbols = SymbolMap::new(robot);
        let mut g = Graph::new();
        let mut roots = Vec::with_capacity(6 * frames.len());
        let mut frame_slot = HashMap::new();
        for (slot, &x) in frames.iter().enumerate() {
            frame_slot.insert(x, slot);
            for e in robot.frames[x - 1].params() {
                roots.push(lower_expr(&mut g, e, &symbols));
            }
        }
        let var_index: HashMap<&str, usize> = vars.iter().enumerate().map(|(k, v)| (v.name.as_str(), k)).collect();
        let symbol = |name: &str| -> Result<usize, f64> {
            if let Some(&k) = var_index.get(name) {
                return Ok(k);
            }
            if let Some(&v) = values.get(name) {
                return Err(v);
            }
            if symbols.joint_frame(name).is_some() {
                return Err(0.0);
            }
            Err(symbols.get(name).1.unwrap_or_else(|| generic_value(name)))
        };
        let tape = Tape::new(&g, &roots, &|s| symbol(&g.symbol_info(s).name));
        // the parameters at generic joint values (a joint variable at 0 could hide nothing and
        // reveal a division that no configuration of the loops reaches)
        let (mut buf, mut params) = (Vec::new(), Vec::new());
        let generic: Vec<f64> = vars.iter().map(|v| generic_value(&v.name)).collect();
        tape.eval(&generic, &mut buf, &mut params);
        let non_finite = params.iter().position(|p| !p.is_finite()).map(|k| NonFinite {
            what: format!("`{}` of `{}`", PARAM_NAMES[k % 6], robot.frames[frames[k / 6] - 1].name),
            frame: Some(robot.frames[frames[k / 6] - 1].name.clone()),
            value: params[k],
        });
        LoopSystem { vars, loops, tape, frame_slot, non_finite }
    }

    /// The loops in groups that share no joint variable, each in order (indices into
    /// `self.loops`): independent systems, which can be solved and checked one by one.
    pub fn independent_groups(&self) -> Vec<Vec<usize>> {
        // union–find over the loops, through the variables they share
        let mut parent: Vec<usize> = (0..self.loops.len()).collect();
        fn root(parent: &mut [usize], mut l: usize) -> usize {
            while parent[l] != l {
                parent[l] = parent[parent[l]];
                l = parent[l];
            }
            l
        }
        let mut owner: HashMap<usize, usize> = HashMap::new();
        for (l, lp) in self.loops.iter().enumerate() {
            for &v in &lp.vars {
                let first = *owner.entry(v).or_insert(l);
                let (a, b) = (root(&mut parent, first), root(&mut parent, l));
                parent[a.max(b)] = a.min(b);
            }
        }
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut group_of: HashMap<usize, usize> = HashMap::new();
        for l in 0..self.loops.len() {
            let r = root(&mut parent, l);
            let g = *group_of.entry(r).or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
            groups[g].push(l);
        }
        groups
    }

    /// The index of a variable by name.
    pub fn var(&self, name: &str) -> Option<usize> {
        self.vars.iter().position(|v| v.name == name)
    }

    /// The indices of the variables of a kind.
    pub fn of_kind(&self, kind: VarKind) -> Vec<usize> {
        (0..self.vars.len()).filter(|&k| self.vars[k].kind == kind).collect()
    }

    /// k+BTk of every loop at `x` (one value per variable).
    pub(crate) fn products(&self, x: &[f64], scratch: &mut Scratch) -> Vec<M34> {
        let Scratch { buf, params } = scratch;
        self.tape.eval(x, buf, params);
        let mut mats: Vec<Option<M34>> = vec![None; self.frame_slot.len()];
        self.loops
            .iter()
            .map(|lp| {
                let mut t = m_identity();
                for &(f, inverse) in &lp.factors {
                    let slot = self.frame_slot[&f];
                    let m = *mats[slot].get_or_insert_with(|| m_frame(&params[6 * slot..6 * slot + 6]));
                    let m = if inverse { m_inverse(&m) } else { m };
                    t = m_mul(&t, &m);
                }
                t
            })
            .collect()
    }

    /// e1Tk of every loop with a composite cut joint at `x` (`None` for an elementary cut).
    fn reference_transforms(&self, x: &[f64], scratch: &mut Scratch) -> Vec<Option<M34>> {
        let Scratch { buf, params } = scratch;
        self.tape.eval(x, buf, params);
        self.loops
            .iter()
            .map(|lp| {
                (!lp.reference.is_empty()).then(|| {
                    lp.reference.iter().fold(m_identity(), |t, f| {
                        let slot = self.frame_slot[f];
                        m_mul(&t, &m_frame(&params[6 * slot..6 * slot + 6]))
                    })
                })
            })
            .collect()
    }

    /// The 12 elements of k+BTk − I4 of every loop, loop after loop (row-major, r ≤ 3).
    pub fn residual(&self, x: &[f64]) -> Vec<f64> {
        let mut s = Scratch::default();
        self.residual_with(x, &mut s)
    }

    fn residual_with(&self, x: &[f64], s: &mut Scratch) -> Vec<f64> {
        let mut out = Vec::with_capacity(12 * self.loops.len());
        for t in self.products(x, s) {
            for (r, row) in t.iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    out.push(if r == c { v - 1.0 } else { *v });
                }
            }
        }
        out
    }

    /// The largest residual element of each loop.
    pub fn loop_residuals(&self, x: &[f64]) -> Vec<f64> {
        self.residual(x).chunks(12).map(|c| c.iter().fold(0.0_f64, |m, v| m.max(v.abs()))).collect()
    }

    /// The velocity constraint matrix of every loop at `x` (6 rows a loop: the translational
    /// then the rotational velocity of frame k relative to frame k+B, projected in k+B), one
    /// column per variable: (2.35) at a closed configuration. Central differences.
    ///
    /// A loop with a composite cut joint has its rows projected in the frame e1 of the first
    /// element of the cut, the translational velocity taken at the origin of e1 (with
    /// e1Tk = [R p]: ω' = Rω, v' = Rv + p × ω'): there the columns of the cut variables of the
    /// standard joint types are confined to as many rows as the joint has variables
    /// (spherical: ωx ωy ωz; universal: ωy ωz; cylindrical: vz ωz), the block form of (2.36).
    pub fn twist_jacobian(&self, x: &[f64]) -> DMatrix<f64> {
        let mut s = Scratch::default();
        let n = self.vars.len();
        let mut j = DMatrix::zeros(6 * self.loops.len(), n);
        let base = self.products(x, &mut s);
        let references = self.reference_transforms(x, &mut s);
        let mut xp = x.to_vec();
        for c in 0..n {
            let h = 1e-6;
            xp[c] = x[c] + h;
            let plus = self.products(&xp, &mut s);
            xp[c] = x[c] - h;
            let minus = self.products(&xp, &mut s);
            xp[c] = x[c];
            for (l, t) in base.iter().enumerate() {
                let d = |r: usize, q: usize| (plus[l][r][q] - minus[l][r][q]) / (2.0 * h);
                // dp in frame k+B; ω from S = dR·Rᵀ
                for r in 0..3 {
                    j[(6 * l + r, c)] = d(r, 3);
                }
                let sk = |a: usize, b: usize| (0..3).map(|k| d(a, k) * t[b][k]).sum::<f64>();
                j[(6 * l + 3, c)] = 0.5 * (sk(2, 1) - sk(1, 2));
                j[(6 * l + 4, c)] = 0.5 * (sk(0, 2) - sk(2, 0));
                j[(6 * l + 5, c)] = 0.5 * (sk(1, 0) - sk(0, 1));
            }
        }
        for (l, reference) in references.iter().enumerate() {
            let Some(t) = reference else { continue };
            for c in 0..n {
                let v: Vec<f64> = (0..6).map(|r| j[(6 * l + r, c)]).collect();
                let rot = |u: &[f64], r: usize| (0..3).map(|q| t[r][q] * u[q]).sum::<f64>();
                let w = [rot(&v[3..], 0), rot(&v[3..], 1), rot(&v[3..], 2)];
                let p = [t[0][3], t[1][3], t[2][3]];
                let cross = [p[1] * w[2] - p[2] * w[1], p[2] * w[0] - p[0] * w[2], p[0] * w[1] - p[1] * w[0]];
                for r in 0..3 {
                    j[(6 * l + r, c)] = rot(&v[..3], r) + cross[r];
                    j[(6 * l + 3 + r, c)] = w[r];
                }
            }
        }
        j
    }

    /// Damped Newton (Levenberg–Marquardt) on the variables `unknowns`, from `x`; returns the
    /// largest residual element reached (x is left at the best point).
    pub fn solve(&self, x: &mut [f64], unknowns: &[usize]) -> f64 {
        let mut s = Scratch::default();
        let mut r = self.residual_with(x, &mut s);
        let norm = |r: &[f64]| r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let cost = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
        let mut c = cost(&r);
        let n = unknowns.len();
        if self.non_finite.is_some() || !c.is_finite() {
            return f64::INFINITY;
        }
        if n == 0 {
            return norm(&r);
        }
        let mut lambda = 1e-3;
        let mut xp = x.to_vec();
        let mut stall = 0;
        let deadline = Deadline::start();
        for iteration in 0..MAX_NEWTON_ITERATIONS {
            if norm(&r) < TOLERANCE * 0.1 || deadline.passed() {
                break;
            }
            // damped Newton converges in a few iterations from a start in the basin of a
            // solution; crawling far from zero is a local minimum (a restart does better)
            if iteration >= 25 && norm(&r) > 1e-6 {
                break;
            }
            let m = r.len();
            let mut jac = DMatrix::zeros(m, n);
            for (col, &k) in unknowns.iter().enumerate() {
                let h = 1e-7;
                xp[k] = x[k] + h;
                let plus = self.residual_with(&xp, &mut s);
                xp[k] = x[k] - h;
                let minus = self.residual_with(&xp, &mut s);
                xp[k] = x[k];
                for row in 0..m {
                    jac[(row, col)] = (plus[row] - minus[row]) / (2.0 * h);
                }
            }
            let jt = jac.transpose();
            let a = &jt * &jac;
            let gvec = &jt * DVector::from_column_slice(&r);
            let mut improved = false;
            for _ in 0..MAX_DAMPING_TRIES {
                let mut damped = a.clone();
                for d in 0..n {
                    damped[(d, d)] += lambda * (1.0 + a[(d, d)]);
                }
                let Some(step) = damped.cholesky().map(|ch| ch.solve(&gvec)) else {
                    lambda *= 10.0;
                    continue;
                };
                for (col, &k) in unknowns.iter().enumerate() {
                    xp[k] = x[k] - step[col];
                }
                let rn = self.residual_with(&xp, &mut s);
                let cn = cost(&rn);
                if cn < c {
                    if c - cn < 1e-3 * c && lambda < 1e-2 && norm(&rn) > 1e-6 {
                        stall += 1;
                    }
                    x.copy_from_slice(&xp);
                    r = rn;
                    c = cn;
                    lambda = (lambda * 0.1).max(1e-15);
                    improved = true;
                    break;
                }
                xp.copy_from_slice(x);
                lambda *= 10.0;
            }
            if !improved || stall >= 6 {
                break;
            }
        }
        norm(&r)
    }

    /// [`LoopSystem::solve`] from `x`, then from up to `restarts` perturbed starts (angles
    /// shifted by up to ±π, lengths by up to ±0.5); returns the best residual.
    pub fn solve_with_restarts(&self, x: &mut [f64], unknowns: &[usize], restarts: usize, rng: &mut Rng) -> f64 {
        let start = x.to_vec();
        let deadline = Deadline::start();
        let mut best = self.solve(x, unknowns);
        let mut best_x = x.to_vec();
        for _ in 0..restarts {
            if best < TOLERANCE || self.non_finite.is_some() || deadline.passed() {
                break;
            }
            let mut y = start.clone();
            for &k in unknowns {
                y[k] += if self.vars[k].prismatic { rng.sym(0.5) } else { rng.sym(std::f64::consts::PI) };
            }
            let r = self.solve(&mut y, unknowns);
            if r < best {
                best = r;
                best_x = y;
            }
        }
        x.copy_from_slice(&best_x);
        best
    }

    /// A random closed configuration: every variable drawn at random (angles in [−π, π),
    /// lengths in [−1, 1)), then the whole configuration brought onto the closure manifold by
    /// damped Newton on all the variables; up to [`MAX_RANDOM_DRAWS`] draws.
    pub fn random_closed(&self, rng: &mut Rng) -> Option<Vec<f64>> {
        let all: Vec<usize> = (0..self.vars.len()).collect();
        let deadline = Deadline::start();
        for _ in 0..MAX_RANDOM_DRAWS {
            if self.non_finite.is_some() || deadline.passed() {
                return None;
            }
            let mut x: Vec<f64> = self
                .vars
                .iter()
                .map(|v| if v.prismatic { rng.sym(1.0) } else { rng.sym(std::f64::consts::PI) })
                .collect();
            if self.solve(&mut x, &all) < TOLERANCE {
                return Some(x);
            }
        }
        None
    }
}

/// Buffers reused by the evaluations.
#[derive(Default)]
pub(crate) struct Scratch {
    buf: Vec<f64>,
    params: Vec<f64>,
}

/// Closes the loops of `robot`: the passive and cut joint variables of the loops such that
/// k+BTk = I4 for every loop, by damped Newton from `start` (then from perturbed starts).
///
/// `active` gives the active joint variables (missing ones are 0) and may also give values to
/// parameters that have none in the spec (otherwise a generic value is used, see the module
/// docs). `start` gives starting values for the passive and cut variables (missing: 0).
/// Returns every variable of the loops (active ones included) by name.
pub fn close_loops(
    robot: &Robot,
    active: &HashMap<String, f64>,
    start: &HashMap<String, f64>,
) -> Result<HashMap<String, f64>, ClosureError> {
    let sys = LoopSystem::new(robot, active);
    let given = active.iter().chain(start).filter(|(_, v)| !v.is_finite()).min_by(|a, b| a.0.cmp(b.0));
    let given = given.map(|(name, &value)| NonFinite { what: format!("the value of `{name}`"), frame: None, value });
    if let Some(bad) = sys.non_finite.clone().or(given) {
        return Err(ClosureError {
            loop_name: sys.loops.first().map(|lp| lp.name.clone()).unwrap_or_default(),
            residual: f64::NAN,
            non_finite: Some(bad),
        });
    }
    let mut x: Vec<f64> = sys
        .vars
        .iter()
        .map(|v| match v.kind {
            VarKind::Active => active.get(&v.name).copied().unwrap_or(0.0),
            _ => start.get(&v.name).copied().unwrap_or(0.0),
        })
        .collect();
    let unknowns: Vec<usize> = (0..sys.vars.len()).filter(|&k| sys.vars[k].kind != VarKind::Active).collect();
    let mut rng = Rng::new(0x5EED);
    let r = sys.solve_with_restarts(&mut x, &unknowns, 12, &mut rng);
    if r >= TOLERANCE * 100.0 {
        let per = sys.loop_residuals(&x);
        let (l, res) = per.iter().enumerate().fold((0, 0.0_f64), |b, (l, &v)| if v > b.1 { (l, v) } else { b });
        return Err(ClosureError {
            loop_name: sys.loops.get(l).map(|lp| lp.name.clone()).unwrap_or_default(),
            residual: res,
            non_finite: None,
        });
    }
    Ok(sys.vars.iter().zip(x).map(|(v, x)| (v.name.clone(), x)).collect())
}
