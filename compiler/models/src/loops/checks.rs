//! The loop checks behind the E06xx / W06xx diagnostics: closure, compatibility (the rank of
//! Wp, guide 2.6: "If the system is compatible, Wp will be of rank p, outside singular
//! positions") and mobility.

use std::collections::HashMap;

use nalgebra::DMatrix;
use robotc_ir::Robot;

use super::limits;
use super::system::{LoopSystem, Rng, TOLERANCE, VarKind};

/// The number of random closed configurations the rank checks sample.
pub const SAMPLES: usize = 5;

/// One problem found in the loops of a robot (plain data; the database turns it into a
/// diagnostic).
#[derive(Clone, Debug, PartialEq)]
pub struct LoopProblem {
    /// `E0601` …: see the diagnostics table of `docs/language.md`.
    pub code: &'static str,
    /// An error (else a warning).
    pub error: bool,
    /// The loop the problem is reported on.
    pub loop_name: String,
    /// The message.
    pub message: String,
    /// How to fix it.
    pub hint: String,
    /// The joints involved (frame names of the spec), if any.
    pub joints: Vec<String>,
}

/// The numeric rank of `m`, with the right singular vectors of the null space and the left
/// singular vectors of the left null space.
struct Rank {
    rank: usize,
    null: Vec<Vec<f64>>,
    left_null: Vec<Vec<f64>>,
}

/// `None` when the SVD cannot be computed ([`limits::svd`]: a non-finite element, or no
/// convergence within its bound).
fn rank(m: &DMatrix<f64>) -> Option<Rank> {
    let (rows, cols) = m.shape();
    if rows == 0 || cols == 0 {
        return Some(Rank { rank: 0, null: (0..cols).map(|c| unit(cols, c)).collect(), left_null: Vec::new() });
    }
    // pad to a square matrix so that U and V are complete
    let n = rows.max(cols);
    let mut sq = DMatrix::zeros(n, n);
    sq.view_mut((0, 0), (rows, cols)).copy_from(m);
    let svd = limits::svd(sq, true, true)?;
    let (u, vt) = (svd.u?, svd.v_t?);
    let smax = svd.singular_values.iter().fold(0.0_f64, |a, &b| a.max(b));
    let tol = 1e-7 * smax.max(1.0);
    let mut out = Rank { rank: 0, null: Vec::new(), left_null: Vec::new() };
    for (k, &s) in svd.singular_values.iter().enumerate() {
        if s > tol {
            out.rank += 1;
            continue;
        }
        let v: Vec<f64> = (0..cols).map(|c| vt[(k, c)]).collect();
        if v.iter().any(|x| x.abs() > 1e-6) {
            out.null.push(v);
        }
        let w: Vec<f64> = (0..rows).map(|r| u[(r, k)]).collect();
        if w.iter().any(|x| x.abs() > 1e-6) {
            out.left_null.push(w);
        }
    }
    Some(out)
}

/// The numeric rank of `m` (singular values above 1e-7·max(1, σmax)); `None` when it cannot
/// be computed (see [`rank`]).
pub(crate) fn numeric_rank(m: &DMatrix<f64>) -> Option<usize> {
    rank(m).map(|r| r.rank)
}

fn unit(n: usize, k: usize) -> Vec<f64> {
    (0..n).map(|i| if i == k { 1.0 } else { 0.0 }).collect()
}

fn columns(j: &DMatrix<f64>, cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(j.nrows(), cols.len(), |r, c| j[(r, cols[c])])
}

/// What the rank analysis says at one closed configuration.
struct Analysis {
    /// rank [Wp Wc] − c.
    wp_rank: usize,
    /// The passive / cut variables of the null space of [Wp Wc].
    free: Vec<usize>,
    /// rank [Wa Wp Wc] > rank [Wp Wc]: constraints on the active joints alone.
    over: Option<(usize, Vec<usize>)>,
    /// rank [Wa Wp Wc].
    full_rank: usize,
}

fn analyse(sys: &LoopSystem, x: &[f64]) -> Option<Analysis> {
    let j = sys.twist_jacobian(x);
    let (active, passive, cut) =
        (sys.of_kind(VarKind::Active), sys.of_kind(VarKind::Passive), sys.of_kind(VarKind::Cut));
    let pc: Vec<usize> = passive.iter().chain(&cut).copied().collect();
    let jpc = columns(&j, &pc);
    let r_pc = rank(&jpc)?;
    let r_all = rank(&j)?;
    let mut free = Vec::new();
    for v in &r_pc.null {
        for (k, &c) in v.iter().enumerate() {
            if c.abs() > 0.05 && !free.contains(&pc[k]) {
                free.push(pc[k]);
            }
        }
    }
    free.sort_unstable();
    let over = (r_all.rank > r_pc.rank).then(|| {
        // a combination y of the rows with yᵀ[Wp Wc] = 0 and yᵀWa ≠ 0
        let ja = columns(&j, &active);
        let mut best: Option<(f64, usize, Vec<usize>)> = None;
        for y in &r_pc.left_null {
            let ya: Vec<f64> = (0..active.len()).map(|c| (0..j.nrows()).map(|r| y[r] * ja[(r, c)]).sum()).collect();
            let size = ya.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if size < 1e-6 {
                continue;
            }
            let row = (0..y.len()).max_by(|&a, &b| y[a].abs().total_cmp(&y[b].abs())).unwrap_or(0);
            let joints: Vec<usize> =
                ya.iter().enumerate().filter(|(_, v)| v.abs() > 0.05 * size).map(|(k, _)| active[k]).collect();
            if best.as_ref().is_none_or(|b| size > b.0) {
                best = Some((size, row / 6, joints));
            }
        }
        best.map(|(_, l, js)| (l, js)).unwrap_or((0, Vec::new()))
    });
    Some(Analysis { wp_rank: r_pc.rank.saturating_sub(cut.len()), free, over, full_rank: r_all.rank })
}

/// The loop whose frames carry the most of `vars` (the first loop if none).
fn loop_of(sys: &LoopSystem, vars: &[usize]) -> usize {
    (0..sys.loops.len())
        .max_by_key(|&l| (vars.iter().filter(|v| sys.loops[l].vars.contains(v)).count(), usize::MAX - l))
        .unwrap_or(0)
}

fn names(robot: &Robot, sys: &LoopSystem, vars: &[usize]) -> Vec<String> {
    vars.iter().map(|&k| robot.frames[sys.vars[k].frame - 1].name.clone()).collect()
}

fn quoted(names: &[String]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

/// The loop problems of `robot` (none, at no cost, for a robot without loops).
///
/// 1. Closure: damped Newton on every variable of the loops from the nominal configuration
///    (every joint at 0), with restarts (a loop may not close with its active joints at 0 and
///    still be a sound mechanism). If it fails, each loop that does not close on its own is an
///    error E0601 and the other checks are skipped.
/// 2. At [`SAMPLES`] random closed configurations (seeded): the velocity constraint matrix
///    [Wa Wp Wc] of (2.36) (all six rows of every loop). rank [Wp Wc] < p + c at every one:
///    E0602, the passive joints of the null space are not determined by the active ones
///    (under-actuated); at some only: W0601 (singular configurations). rank [Wa Wp Wc] >
///    rank [Wp Wc] at every one: the loops constrain the active joints, E0603 (over-actuated).
/// 3. The degrees of freedom of the loops, (number of loop variables) − rank [Wa Wp Wc], are
///    compared with the number of active loop joints in the messages.
///
/// Loops that share no joint variable are independent systems, checked one group at a time
/// ([`LoopSystem::independent_groups`]): 100 parallelograms on one link cost 100 small systems,
/// not one of 400 variables.
///
/// Parameters without a numeric value take generic values (see [`super::LoopSystem::new`]).
/// A parameter of the loops that is not finite is E0604, and nothing is iterated; every
/// iteration is bounded (see [`super::limits`]).
pub fn loop_diagnostics(robot: &Robot) -> Vec<LoopProblem> {
    if robot.loops.is_empty() {
        return Vec::new();
    }
    let sys = LoopSystem::new(robot, &HashMap::new());
    if let Some(bad) = &sys.non_finite {
        return vec![LoopProblem {
            code: "E0604",
            error: true,
            loop_name: sys.loops[0].name.clone(),
            message: bad.to_string(),
            hint: "give the parameter a finite value: the closure, compatibility and mobility checks evaluate the loop equations (2.4) numerically".into(),
            joints: bad.frame.iter().cloned().collect(),
        }];
    }
    // independent groups of loops (sharing no joint) are checked one by one: the same checks
    // on systems of a few variables each, instead of one system of all
    let groups = sys.independent_groups();
    if groups.len() == 1 {
        return group_diagnostics(robot, &sys);
    }
    groups
        .iter()
        .flat_map(|group| group_diagnostics(robot, &LoopSystem::of_loops(robot, &HashMap::new(), group)))
        .collect()
}

/// The closure, compatibility and mobility checks of one system of loops.
fn group_diagnostics(robot: &Robot, sys: &LoopSystem) -> Vec<LoopProblem> {
    let mut out = Vec::new();
    let mut rng = Rng::new(0x1005);
    let n = sys.vars.len();
    let all: Vec<usize> = (0..n).collect();

    // 1. closure
    let mut y = vec![0.0; n];
    {
        if sys.solve_with_restarts(&mut y, &all, 8, &mut rng) >= TOLERANCE {
            // which loops fail on their own
            for (l, lp) in sys.loops.iter().enumerate() {
                let mut z = vec![0.0; n];
                sys.solve_with_restarts(&mut z, &lp.vars, 8, &mut rng);
                let r = sys.loop_residuals(&z)[l];
                if r >= TOLERANCE {
                    out.push(LoopProblem {
                        code: "E0601",
                        error: true,
                        loop_name: lp.name.clone(),
                        message: format!(
                            "loop `{}` does not close: residual {r:.3e} (k+BTj … iTk = I4, guide (2.4), has no solution for any joint values)",
                            lp.name
                        ),
                        hint: "check the lengths and offsets of the loop (d, r, b and the closure frame): the two branches must be able to meet at the cut joint".into(),
                        joints: Vec::new(),
                    });
                }
            }
            if out.is_empty() {
                out.push(LoopProblem {
                    code: "E0601",
                    error: true,
                    loop_name: sys.loops[0].name.clone(),
                    message: format!(
                        "loop `{}` does not close together with the other loops: residual {:.3e}",
                        sys.loops[0].name,
                        sys.loop_residuals(&y).iter().fold(0.0_f64, |m, v| m.max(*v))
                    ),
                    hint: "check the lengths and offsets of the loops that share links".into(),
                    joints: Vec::new(),
                });
            }
            return out;
        }
    }

    // 2. ranks at random closed configurations
    let p = sys.of_kind(VarKind::Passive).len();
    let active_n = sys.of_kind(VarKind::Active).len();
    let samples: Vec<Analysis> =
        (0..SAMPLES).filter_map(|_| sys.random_closed(&mut rng)).filter_map(|x| analyse(sys, &x)).collect();
    if samples.is_empty() {
        return out;
    }
    let deficient = samples.iter().filter(|a| a.wp_rank < p).count();
    let dof = n - samples.iter().map(|a| a.full_rank).max().unwrap_or(0);
    if deficient == samples.len() {
        let r = samples.iter().map(|a| a.wp_rank).max().unwrap_or(0);
        let mut free: Vec<usize> = samples.iter().flat_map(|a| a.free.iter().copied()).collect();
        free.sort_unstable();
        free.dedup();
        let l = loop_of(sys, &free);
        let joints = names(robot, sys, &free);
        out.push(LoopProblem {
            code: "E0602",
            error: true,
            loop_name: sys.loops[l].name.clone(),
            message: format!(
                "loop `{}` is not compatible: Wp has rank {r} < p = {p} at every closed configuration tried (guide 2.6); the passive joints {} are not determined by the active ones{}",
                sys.loops[l].name,
                quoted(&joints),
                mobility(dof, active_n)
            ),
            hint: "make one of them active, or free a joint".into(),
            joints,
        });
    } else if deficient > 0 {
        out.push(singular(sys, deficient, samples.len()));
    }
    let over = samples.iter().filter(|a| a.over.is_some()).count();
    if over == samples.len() {
        let (l, vars) = samples[0].over.clone().unwrap_or_default();
        let joints = names(robot, sys, &vars);
        out.push(LoopProblem {
            code: "E0603",
            error: true,
            loop_name: sys.loops[l].name.clone(),
            message: format!(
                "loop `{}` over-constrains its active joints {}: they cannot move independently (over-actuated){}",
                sys.loops[l].name,
                quoted(&joints),
                mobility(dof, active_n)
            ),
            hint: "make one of them passive: the active joints must stay independent".into(),
            joints,
        });
    } else if over > 0 && deficient == 0 {
        out.push(singular(sys, over, samples.len()));
    }
    out
}

/// The mobility of the loops, when it differs from the number of their active joints.
fn mobility(dof: usize, active: usize) -> String {
    if dof == active {
        String::new()
    } else {
        format!(": the loops have {dof} degree(s) of freedom for {active} active joint(s)")
    }
}

fn singular(sys: &LoopSystem, count: usize, of: usize) -> LoopProblem {
    LoopProblem {
        code: "W0601",
        error: false,
        loop_name: sys.loops[0].name.clone(),
        message: format!(
            "loop `{}` has singular configurations: the constraint equations lose rank at {count} of {of} sampled closed configurations (guide 2.6)",
            sys.loops[0].name
        ),
        hint: "the passive joint velocities are not determined at these configurations".into(),
        joints: Vec::new(),
    }
}

/// The rank of Wp (of all the loops together) at the nominal configuration, the loops closed
/// from every joint at 0: `(rank, p)` with p the number of passive joints, `None` when the
/// robot has no loop or its loops do not close.
pub fn nominal_wp_rank(robot: &Robot) -> Option<(usize, usize)> {
    if robot.loops.is_empty() {
        return None;
    }
    let sys = LoopSystem::new(robot, &HashMap::new());
    let all: Vec<usize> = (0..sys.vars.len()).collect();
    let mut y = vec![0.0; sys.vars.len()];
    if sys.solve_with_restarts(&mut y, &all, 8, &mut Rng::new(0x1005)) >= TOLERANCE {
        return None;
    }
    Some((analyse(&sys, &y)?.wp_rank, sys.of_kind(VarKind::Passive).len()))
}
