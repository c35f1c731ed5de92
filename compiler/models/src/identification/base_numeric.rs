//! The numerical method for the base inertial parameters (guide Appendix 3, [Gautier 91]).
//!
//! The energy H = h(q, q̇) K is linear in the standard parameters (A3-1); a parameter whose hi
//! is constant has no effect on the dynamic model (3.69), and a parameter whose hi is a
//! constant combination of other hj is grouped with them (3.70). Numerically:
//!
//! 1. W (A3-2) is the difference of two sets of r random samples of h (remark 1), so that a
//!    column of W is zero exactly when hi is constant and the relations between the other
//!    columns are not hidden by constants. A sample is q random (revolute: [−π, π], prismatic:
//!    [−1, 1]) and q̇ random in [−1, 1]; r = 2c for c parameters (at least 2·11). The generator
//!    is [`crate::loops::Rng`] (SplitMix64) from the caller's seed: the result is
//!    deterministic.
//! 2. Closed loops (remark 2, (A3-3)): every sample is a closed configuration (random, brought
//!    onto the closure manifold by the loop solver, in the assembly mode of the explicit
//!    solution where there is one, then refined by Gauss–Newton steps to rounding level, 1e-14;
//!    a configuration that does not get there is replaced by another), the
//!    passive velocities are q̇p = W q̇a with W = −Wp⁻¹Wa from the evaluated `ckel`
//!    ([`crate::loops::numeric_resolution`]) and the cut joint velocities
//!    q̇c = −Wc⁻¹(Wac q̇a + Wpc q̇p) (the second row of (2.36)), for the frames of composite cut
//!    joints that the tree carries. The joints outside the loops are sampled freely.
//! 3. A column j is zero (no effect) when ‖Wj‖ ≤ r ε ‖[H¹j; H²j]‖: the difference is rounding
//!    of the sampled values themselves. The other columns are normalised to unit norm before
//!    the rank test, so that a parameter with small hi (a short link, a light wrist) does not
//!    look dependent.
//! 4. The rank, the base set and the relations come from one *unpivoted, incremental*
//!    Householder QR over the normalised columns in the order of `params`: column j is reduced
//!    by the reflectors of the columns kept so far; the norm of what is left is |Rkk| if it is
//!    kept. With unit columns max |Rii| = |R11| = 1, so (A3-5) τ = r ε max |Rii| = r ε is known
//!    before the factorisation: a column with |Rkk| < τ ℓj is a combination of the columns kept
//!    before it and is dependent, otherwise it is kept. ℓj = max(1, ‖[H¹j; H²j]‖ / ‖Wj‖) is the
//!    rounding level of the unit column: its samples are accurate to ε‖Hj‖, not ε‖Wj‖, and a
//!    column whose h has a large constant part (the potential energy of a mass, hMj = ½V² −
//!    gᵀ0Pj with a short link: Tree3's M2) would otherwise leave a residual of rounding above
//!    τ and look independent. This gives exactly "the first b independent columns" of step b
//!    (with column pivoting the base would be chosen by size, not order, and would need a
//!    second pass to honour the order). The relations (A3-8) are β = R1⁻¹ R2 by back
//!    substitution over the columns kept before the dependent one (the later base columns have
//!    coefficient 0 by construction), scaled back from the unit columns:
//!    βpq = β'q ‖Wp‖ / ‖Wq‖. Coefficients below 1e-10 in the unit columns are rounding and are
//!    dropped; the others are reported as computed (f64, not rounded to rationals). The base
//!    parameters are then KBq = Kq + Σp βpq Kp (A3-11), [`NumericBase::base_values`].
//!
//! Over the repository's robots the two groups of (A3-5) are far apart: the kept columns have
//! |Rkk|/ℓj ≥ 1e-2, the dependent ones ≤ 3e-15 (closed loops included, thanks to the
//! refinement of the closure).
//!
//! The geometric parameters and the gravity must be numeric (5.8.1 i): from the spec, else from
//! the caller's `values`; a missing one is an error that names it. The inertial parameters are
//! not needed (h does not contain them). Friction parameters are not in the energy (3.109): the
//! energy method cannot see them, so asking for them is an error.

use std::cell::RefCell;
use std::collections::{BTreeSet, HashMap};

use nalgebra::{DMatrix, DVector};
use robotc_ir::{Robot, Sigma};
use robotc_symbolic::{ExprId, SymbolKind, Tape};

use super::energy::{base_at_rest, energy_functions};
use super::parameters::{Kind, Parameter};
use crate::loops::{self, LoopSystem, Rng, VarKind};
use crate::lower::SymbolMap;
use crate::options::ModelOptions;

/// The base parameters found by the numerical method (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct NumericBase {
    /// r: the number of samples in each of the two sets.
    pub samples: usize,
    /// τ of (A3-5), on the normalised columns.
    pub tolerance: f64,
    /// b.
    pub rank: usize,
    /// The first b independent columns, in the order of `params`.
    pub base: Vec<Parameter>,
    /// The zero columns of the difference matrix (no effect).
    pub no_effect: Vec<Parameter>,
    /// Every other parameter p: its column = Σ β_q col_q over base q (A3-8); so the base
    /// parameters are KB_q = K_q + Σ_p β_pq K_p (A3-11).
    pub grouped: Vec<(Parameter, Vec<(Parameter, f64)>)>,
    /// The smallest |Rkk|/ℓj of a kept (base) column (module docs, step 4): how far the base
    /// is from rank deficiency, to compare with `tolerance`.
    pub smallest_kept: f64,
    /// The largest |Rkk|/ℓj of a dependent column (0 when there is none): rounding, below
    /// `tolerance`.
    pub largest_dropped: f64,
}

impl NumericBase {
    /// The numeric values of the base parameters (A3-11) from those of the standard ones
    /// (`value(p)`), in the order of [`NumericBase::base`].
    pub fn base_values(&self, value: &dyn Fn(Parameter) -> f64) -> Vec<(Parameter, f64)> {
        let mut kb: Vec<(Parameter, f64)> = self.base.iter().map(|&q| (q, value(q))).collect();
        for (p, relation) in &self.grouped {
            let kp = value(*p);
            for (q, beta) in relation {
                if let Some(x) = kb.iter_mut().find(|(b, _)| b == q) {
                    x.1 += beta * kp;
                }
            }
        }
        kb
    }
}

/// The base inertial parameters of `robot` among `params` by the numerical method of
/// Appendix 3 (module docs). `values` gives the constants the spec leaves without a numeric
/// value (geometric parameters, gravity `G3`, …); `seed` fixes the random samples.
pub fn numeric_base_parameters(
    robot: &Robot,
    params: &[Parameter],
    values: &dyn Fn(&str) -> Option<f64>,
    seed: u64,
) -> Result<NumericBase, String> {
    if let Some(p) = params.iter().find(|p| matches!(p.kind, Kind::FV | Kind::FS)) {
        return Err(format!(
            "{}: friction is not in the energy (3.109), the numerical method (appendix 3) cannot group it",
            p.name()
        ));
    }
    if !base_at_rest(robot) {
        return Err("the numerical method needs the base at rest (the potential energy is measured in frame 0)".into());
    }
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let constants = constant_values(robot, &symbols, values)?;
    let f = energy_functions(robot, &mut g, &symbols, params);
    let roots: Vec<ExprId> = f.h.iter().map(|&(_, e)| e).collect();

    // inputs: q then q̇ of every joint variable, in frame order
    let joints: Vec<Joint> = robot
        .frames
        .iter()
        .filter_map(|fr| {
            fr.joint.as_ref().map(|v| Joint {
                q: v.q.clone(),
                qp: v.qp.clone(),
                prismatic: fr.sigma == Sigma::Prismatic,
            })
        })
        .collect();
    let nj = joints.len();
    let mut input: HashMap<&str, usize> = HashMap::new();
    for (k, j) in joints.iter().enumerate() {
        input.insert(j.q.as_str(), k);
        input.insert(j.qp.as_str(), nj + k);
    }
    let missing: RefCell<BTreeSet<String>> = RefCell::default();
    let symbol = |g: &robotc_symbolic::Graph, s| {
        let name = &g.symbol_info(s).name;
        if let Some(&k) = input.get(name.as_str()) {
            return Ok(k);
        }
        match constants.get(name) {
            Some(&v) => Err(v),
            None => {
                missing.borrow_mut().insert(name.clone());
                Err(f64::NAN)
            }
        }
    };
    let tape = Tape::new(&g, &roots, &|s| symbol(&g, s));
    if let Some(name) = missing.borrow().iter().next() {
        return Err(format!("`{name}` needs a numeric value for the numerical method (5.8.1 i)"));
    }

    let c = params.len();
    let r = (2 * c).max(22);
    let mut rng = Rng::new(seed ^ 0xA3A3_A3A3_A3A3_A3A3);
    let sampler = if robot.loops.is_empty() {
        Sampler::Open
    } else {
        Sampler::Closed(Box::new(ClosedSampler::new(robot, &constants, &joints)?))
    };
    let mut h = DMatrix::zeros(2 * r, c);
    let (mut buf, mut out) = (Vec::new(), Vec::new());
    for i in 0..2 * r {
        let x = sampler.sample(&joints, &mut rng)?;
        tape.eval(&x, &mut buf, &mut out);
        for (k, v) in out.iter().enumerate() {
            h[(i, k)] = *v;
        }
    }
    if let Some(k) = (0..c).find(|&k| (0..2 * r).any(|i| !h[(i, k)].is_finite())) {
        return Err(format!("h of {} is not finite at a sample", params[k].name()));
    }

    let eps = f64::EPSILON;
    let tolerance = r as f64 * eps;
    let w = DMatrix::from_fn(r, c, |i, k| h[(i, k)] - h[(r + i, k)]);
    let mut no_effect = Vec::new();
    let mut scale = vec![0.0; c];
    // the rounding level of a unit column: its samples are accurate to ε‖Hj‖, not ε‖Wj‖
    let mut level = vec![1.0; c];
    for k in 0..c {
        let nw = w.column(k).norm();
        let nh = h.column(k).norm();
        if nw == 0.0 || nw <= tolerance * nh {
            no_effect.push(params[k]);
        } else {
            scale[k] = nw;
            level[k] = (nh / nw).max(1.0);
        }
    }

    // incremental, unpivoted Householder QR over the unit columns
    let mut reflectors: Vec<DVector<f64>> = Vec::new(); // v of H = I − 2vvᵀ (unit v), acting on rows k..
    let mut r1: Vec<Vec<f64>> = Vec::new(); // column k of R1: rows 0..=k
    let mut kept: Vec<usize> = Vec::new();
    let mut dependent: Vec<(usize, Vec<f64>)> = Vec::new(); // (column, R2 column over the kept so far)
    let (mut smallest_kept, mut largest_dropped) = (f64::INFINITY, 0.0_f64);
    for k in 0..c {
        if scale[k] == 0.0 {
            continue;
        }
        let mut a: DVector<f64> = w.column(k) / scale[k];
        for (m, v) in reflectors.iter().enumerate() {
            let mut tail = a.rows_mut(m, r - m);
            let d = v.dot(&tail);
            tail.axpy(-2.0 * d, v, 1.0);
        }
        let m = kept.len();
        let rest = if m < r { a.rows(m, r - m).norm() } else { 0.0 };
        if rest < tolerance * level[k] {
            largest_dropped = largest_dropped.max(rest / level[k]);
            dependent.push((k, a.rows(0, m).iter().copied().collect()));
            continue;
        }
        smallest_kept = smallest_kept.min(rest / level[k]);
        let head = a[m];
        let alpha = if head >= 0.0 { -rest } else { rest };
        let mut v: DVector<f64> = a.rows(m, r - m).into_owned();
        v[0] -= alpha;
        let nv = v.norm();
        if nv > 0.0 {
            v /= nv;
        }
        let mut col: Vec<f64> = a.rows(0, m).iter().copied().collect();
        col.push(alpha);
        r1.push(col);
        reflectors.push(v);
        kept.push(k);
    }

    let mut grouped = Vec::new();
    for (k, r2) in dependent {
        // R1[..m, ..m] β' = r2 by back substitution
        let m = r2.len();
        let mut beta = r2.clone();
        for i in (0..m).rev() {
            let mut s = beta[i];
            for (jj, b) in beta.iter().enumerate().take(m).skip(i + 1) {
                s -= r1[jj][i] * b;
            }
            beta[i] = s / r1[i][i];
        }
        let relation: Vec<(Parameter, f64)> = beta
            .iter()
            .enumerate()
            .filter(|(_, b)| b.abs() > 1e-10)
            .map(|(i, b)| (params[kept[i]], b * scale[k] / scale[kept[i]]))
            .collect();
        grouped.push((params[k], relation));
    }
    Ok(NumericBase {
        samples: r,
        tolerance,
        rank: kept.len(),
        base: kept.iter().map(|&k| params[k]).collect(),
        no_effect,
        grouped,
        smallest_kept: if kept.is_empty() { 0.0 } else { smallest_kept },
        largest_dropped,
    })
}

struct Joint {
    q: String,
    qp: String,
    prismatic: bool,
}

/// The value of every constant of the geometry and the gravity: the spec's, else the
/// caller's; an error naming the first that has neither.
fn constant_values(
    robot: &Robot,
    symbols: &SymbolMap,
    values: &dyn Fn(&str) -> Option<f64>,
) -> Result<HashMap<String, f64>, String> {
    let mut names: BTreeSet<&str> = BTreeSet::new();
    for fr in &robot.frames {
        for e in fr.params() {
            names.extend(e.symbols());
        }
    }
    for e in robot.gravity.iter().chain(robot.base.z.iter().flatten()) {
        names.extend(e.symbols());
    }
    let mut out = HashMap::new();
    let mut missing = Vec::new();
    for name in names {
        let (kind, value) = symbols.get(name);
        if kind != SymbolKind::CONSTANT {
            continue;
        }
        match value.or_else(|| values(name)) {
            Some(v) => {
                out.insert(name.to_string(), v);
            }
            None => missing.push(format!("`{name}`")),
        }
    }
    match missing.as_slice() {
        [] => Ok(out),
        [one] => Err(format!(
            "{one} needs a numeric value for the numerical method (5.8.1 i: the geometric parameters and the \
             gravity must be numeric)"
        )),
        _ => Err(format!(
            "{} need numeric values for the numerical method (5.8.1 i: the geometric parameters and the gravity \
             must be numeric)",
            missing.join(", ")
        )),
    }
}

enum Sampler {
    Open,
    Closed(Box<ClosedSampler>),
}

impl Sampler {
    /// One sample: q then q̇ of every joint ([`numeric_base_parameters`]'s inputs).
    fn sample(&self, joints: &[Joint], rng: &mut Rng) -> Result<Vec<f64>, String> {
        let nj = joints.len();
        let mut x = vec![0.0; 2 * nj];
        for (k, j) in joints.iter().enumerate() {
            x[k] = if j.prismatic { rng.sym(1.0) } else { rng.sym(std::f64::consts::PI) };
            x[nj + k] = rng.sym(1.0);
        }
        if let Sampler::Closed(s) = self {
            s.close(&mut x, nj, rng)?;
        }
        Ok(x)
    }
}

/// Closed configurations and velocities (A3-3) of a robot with loops.
struct ClosedSampler {
    sys: LoopSystem,
    explicit: Vec<(String, robotc_ir::Expr)>,
    constants: HashMap<String, f64>,
    /// The joint index (into the sample's q) of every variable of `sys`.
    var_joint: Vec<usize>,
    /// Wa, Wp, Wac, Wpc, Wc of `ckel`, compiled over q.
    tape: Tape,
    /// The joint indices of the columns of Wa, Wp, Wc.
    active: Vec<usize>,
    passive: Vec<usize>,
    cut: Vec<usize>,
    rows: usize,
    c_rows: usize,
}

impl ClosedSampler {
    fn new(robot: &Robot, constants: &HashMap<String, f64>, joints: &[Joint]) -> Result<ClosedSampler, String> {
        let sys = LoopSystem::new(robot, constants);
        let index = |name: &str| joints.iter().position(|j| j.q == name).ok_or(format!("no joint `{name}`"));
        let var_joint = sys.vars.iter().map(|v| index(&v.name)).collect::<Result<Vec<_>, _>>()?;
        let layout = loops::kinematic_layout(robot);
        let ckel = loops::kinematic_constraints_model(robot, &["*"], &ModelOptions::default());
        let (n, p, nc) = (layout.active.len(), layout.passive.len(), layout.cut.len());
        let (rows, c_rows) = (p, nc);
        let by_name: HashMap<&str, ExprId> = ckel.outputs.iter().map(|(s, e)| (s.as_str(), *e)).collect();
        let mut roots = Vec::new();
        for (prefix, nr, ncol) in
            [("WA", rows, n), ("WP", rows, p), ("WAC", c_rows, n), ("WPC", c_rows, p), ("WC", c_rows, nc)]
        {
            let wide = nr > 9 || ncol > 9;
            for a in 0..nr {
                for b in 0..ncol {
                    let name = loops::element_name(prefix, a, b, wide);
                    let e = by_name.get(name.as_str()).copied();
                    roots.push(e.ok_or(format!("the kinematic constraint model has no `{name}`"))?);
                }
            }
        }
        let missing: RefCell<Option<String>> = RefCell::default();
        let q_index: HashMap<&str, usize> = joints.iter().enumerate().map(|(k, j)| (j.q.as_str(), k)).collect();
        let g = &ckel.graph;
        let tape = Tape::new(g, &roots, &|s| {
            let name = &g.symbol_info(s).name;
            if let Some(&k) = q_index.get(name.as_str()) {
                return Ok(k);
            }
            match constants.get(name) {
                Some(&v) => Err(v),
                None => {
                    missing.borrow_mut().get_or_insert(name.clone());
                    Err(f64::NAN)
                }
            }
        });
        if let Some(name) = missing.into_inner() {
            return Err(format!("`{name}` needs a numeric value for the numerical method (5.8.1 i)"));
        }
        let cols = |names: &[String]| names.iter().map(|s| index(s)).collect::<Result<Vec<_>, _>>();
        Ok(ClosedSampler {
            explicit: loops::explicit_solution(robot),
            constants: constants.clone(),
            var_joint,
            tape,
            active: cols(&layout.active)?,
            passive: cols(&layout.passive)?,
            cut: cols(&layout.cut)?,
            rows,
            c_rows,
            sys,
        })
    }

    /// Replaces the loop variables of `x` (q then q̇ of `nj` joints) by a closed configuration,
    /// and the passive and cut velocities by those of the active ones (A3-3b).
    fn close(&self, x: &mut [f64], nj: usize, rng: &mut Rng) -> Result<(), String> {
        let sys = &self.sys;
        let unknowns: Vec<usize> = (0..sys.vars.len()).filter(|&k| sys.vars[k].kind != VarKind::Active).collect();
        let mut q = None;
        for _ in 0..50 {
            let Some(mut y) = sys.random_closed(rng) else { continue };
            // away from singular configurations of the loops (W must be well conditioned)
            let j = sys.twist_jacobian(&y);
            let m = DMatrix::from_fn(j.nrows(), unknowns.len(), |a, b| j[(a, unknowns[b])]);
            if loops::limits::svd(m, false, false).is_none_or(|svd| svd.singular_values.min() < 0.05) {
                continue;
            }
            // the assembly mode of the explicit solution, where there is one
            if !self.explicit.is_empty() {
                let current: HashMap<&str, f64> = sys.vars.iter().zip(&y).map(|(v, &x)| (v.name.as_str(), x)).collect();
                let lookup = |s: &str| {
                    current.get(s).or(self.constants.get(s)).copied().or_else(|| Some(loops::generic_value(s)))
                };
                let starts: Vec<(usize, f64)> =
                    self.explicit.iter().filter_map(|(var, e)| Some((sys.var(var)?, e.eval(&lookup)?))).collect();
                for (k, v) in starts {
                    y[k] = v;
                }
                if sys.solve_with_restarts(&mut y, &unknowns, 4, rng) >= loops::TOLERANCE * 100.0 {
                    continue;
                }
            }
            refine(sys, &mut y, &unknowns);
            // closed to rounding level, or another sample (a closure error of 1e-13 would show in
            // the dependent columns of W above τ)
            if sys.residual(&y).iter().any(|v| v.abs() > CLOSURE) {
                continue;
            }
            q = Some(y);
            break;
        }
        let y = q.ok_or("the loops do not close at random configurations")?;
        for (k, v) in y.iter().enumerate() {
            x[self.var_joint[k]] = *v;
        }
        // W = −Wp⁻¹Wa and the cut velocities from ckel at q
        let (mut buf, mut out) = (Vec::new(), Vec::new());
        self.tape.eval(&x[..nj], &mut buf, &mut out);
        let (n, p, nc) = (self.active.len(), self.passive.len(), self.cut.len());
        let mut at = 0;
        let mut take = |nr: usize, ncol: usize| {
            let m = DMatrix::from_fn(nr, ncol, |a, b| out[at + a * ncol + b]);
            at += nr * ncol;
            m
        };
        let (wa, wp) = (take(self.rows, n), take(self.rows, p));
        let (wac, wpc, wc) = (take(self.c_rows, n), take(self.c_rows, p), take(self.c_rows, nc));
        let w = loops::numeric_resolution(&wa, &wp).ok_or("Wp is singular at a closed configuration")?;
        let qda = DVector::from_fn(n, |a, _| x[nj + self.active[a]]);
        let qdp = &w * &qda;
        for (a, &k) in self.passive.iter().enumerate() {
            x[nj + k] = qdp[a];
        }
        if nc > 0 {
            let rhs = &wac * &qda + &wpc * &qdp;
            let qdc = wc.lu().solve(&rhs).ok_or("Wc is singular at a closed configuration")?;
            for (a, &k) in self.cut.iter().enumerate() {
                x[nj + k] = -qdc[a];
            }
        }
        Ok(())
    }
}

/// The closure the samples of a closed loop reach ([`refine`]): the largest element of
/// k+BTk − I4.
const CLOSURE: f64 = 1e-14;

/// Gauss–Newton steps on the residual of the loops (the solver stops at its tolerance,
/// 1e-13): the samples then close to rounding level, and the dependent columns of W stay
/// below τ.
fn refine(sys: &LoopSystem, x: &mut [f64], unknowns: &[usize]) {
    let norm = |r: &[f64]| r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut r = sys.residual(x);
    for _ in 0..3 {
        if norm(&r) == 0.0 {
            return;
        }
        let mut jac = DMatrix::zeros(r.len(), unknowns.len());
        let mut xp = x.to_vec();
        for (col, &k) in unknowns.iter().enumerate() {
            let h = 1e-7;
            xp[k] = x[k] + h;
            let plus = sys.residual(&xp);
            xp[k] = x[k] - h;
            let minus = sys.residual(&xp);
            xp[k] = x[k];
            for row in 0..r.len() {
                jac[(row, col)] = (plus[row] - minus[row]) / (2.0 * h);
            }
        }
        let Some(Ok(step)) =
            loops::limits::svd(jac, true, true).map(|svd| svd.solve(&DVector::from_column_slice(&r), 1e-9))
        else {
            return;
        };
        let mut y = x.to_vec();
        for (col, &k) in unknowns.iter().enumerate() {
            y[k] -= step[col];
        }
        let ry = sys.residual(&y);
        if norm(&ry) >= norm(&r) {
            return;
        }
        x.copy_from_slice(&y);
        r = ry;
    }
}
