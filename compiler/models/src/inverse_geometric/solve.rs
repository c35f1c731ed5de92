//! The numeric evaluation of a closed-form inverse geometric model: every path through the
//! branches of every step whose guards hold (the semantics the generated code follows, module
//! docs of [`super`]).

use std::collections::HashMap;
use std::f64::consts::PI;

use nalgebra::DMatrix;
use robotc_symbolic::{EvalError, ExprId, SymbolId, evaluate};

use super::general::pep::eigenvalues;
use super::{ClosedForm, Named, SAME, Step, StepSolve, TOLERANCE};

/// One configuration that reaches the pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// The joint variables in [`ClosedForm::unknowns`] order (revolute ones in (−π, π]).
    pub values: Vec<f64>,
    /// The indices of the unknowns that are free (a one-parameter family, set to 0 here).
    pub free: Vec<usize>,
}

/// The answer for one pose.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Solutions {
    /// The distinct solutions, in branch order.
    pub solutions: Vec<Solution>,
    /// The conditions that failed on some path (guards, nonzero denominators), each once, in
    /// the order of [`ClosedForm::conditions`]: the reason when `solutions` is empty.
    pub failed: Vec<String>,
}

impl Solutions {
    /// Why there is no solution: `out of reach: X² + Y² ≥ Z² (…)`; `None` when there are some.
    pub fn reason(&self) -> Option<String> {
        if !self.solutions.is_empty() {
            return None;
        }
        Some(if self.failed.is_empty() {
            "no branch gives a solution".to_string()
        } else {
            format!("no solution: {} fails", self.failed.join("; "))
        })
    }
}

/// `x` in (−π, π].
pub fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y <= -PI { y + 2.0 * PI } else { y }
}

impl ClosedForm {
    /// Every solution at the inputs `values` (the pose `SX … PZ`, the known joints, the
    /// parameters without a value); a symbol not given takes its value in the graph.
    pub fn solve(&self, values: &dyn Fn(SymbolId) -> Option<f64>) -> Result<Solutions, EvalError> {
        let mut run = Run { model: self, values, env: HashMap::new(), free: Vec::new(), out: Solutions::default() };
        for n in &self.preamble {
            run.assign(n)?;
        }
        run.step(0)?;
        let order = self.conditions();
        run.out.failed.sort_by_key(|t| order.iter().position(|c| c == t));
        Ok(run.out)
    }

    /// The conditions a path can fail on, each once, in the order of the model: per step its
    /// guards, then the nonzero denominators of its branches or roots. [`Solutions::failed`]
    /// lists the failed ones in this order; the generated code numbers them so (bit k of its
    /// mask of failed conditions: the k-th).
    pub fn conditions(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for s in &self.steps {
            let nonzero: Vec<&(ExprId, String)> = match &s.solve {
                StepSolve::Branches(bs) => bs.iter().flat_map(|b| &b.nonzero).collect(),
                StepSolve::Roots(r) => r.nonzero.iter().collect(),
            };
            for t in s.guards.iter().map(|g| &g.text).chain(nonzero.into_iter().map(|(_, t)| t)) {
                if !out.contains(t) {
                    out.push(t.clone());
                }
            }
        }
        out
    }
}

struct Run<'a> {
    model: &'a ClosedForm,
    values: &'a dyn Fn(SymbolId) -> Option<f64>,
    env: HashMap<SymbolId, f64>,
    free: Vec<usize>,
    out: Solutions,
}

impl Run<'_> {
    fn eval(&self, e: ExprId) -> Result<f64, EvalError> {
        let g = &self.model.graph;
        let v =
            evaluate(g, &[e], &|s| self.env.get(&s).copied().or_else(|| (self.values)(s)).or(g.symbol_info(s).value))?;
        Ok(v[0])
    }

    fn assign(&mut self, n: &Named) -> Result<(), EvalError> {
        let v = self.eval(n.expr)?;
        self.env.insert(n.symbol, v);
        Ok(())
    }

    fn fail(&mut self, text: &str) {
        if !self.out.failed.iter().any(|t| t == text) {
            self.out.failed.push(text.to_string());
        }
    }

    /// Sets the step's unknowns to `values` (wrapped) and goes on with the next step.
    fn descend(&mut self, k: usize, step: &Step, values: &[f64]) -> Result<(), EvalError> {
        for (&u, &v) in step.solves.iter().zip(values) {
            let unknown = &self.model.unknowns[u];
            let v = if unknown.prismatic { v } else { wrap(v) };
            self.env.insert(unknown.symbol, v);
        }
        self.step(k + 1)
    }

    fn nonzero(&mut self, checks: &[(ExprId, String)]) -> Result<bool, EvalError> {
        for (e, text) in checks {
            if self.eval(*e)?.abs() <= TOLERANCE {
                self.fail(text);
                return Ok(false);
            }
        }
        Ok(true)
    }

    fn step(&mut self, k: usize) -> Result<(), EvalError> {
        let model = self.model;
        let Some(step) = model.steps.get(k) else {
            self.leaf();
            return Ok(());
        };
        for n in &step.intermediates {
            self.assign(n)?;
        }
        for guard in &step.guards {
            let v = self.env[&guard.symbol];
            if v < -TOLERANCE {
                self.fail(&guard.text);
                return Ok(());
            }
            self.env.insert(guard.symbol, v.max(0.0));
        }
        if let Some(free) = &step.free {
            let mut all_zero = true;
            for &z in &free.zero {
                all_zero &= self.eval(z)?.abs() <= TOLERANCE;
            }
            if all_zero {
                self.free.push(free.unknown);
                let values: Vec<f64> = step.solves.iter().map(|_| 0.0).collect();
                self.descend(k, step, &values)?;
                self.free.pop();
                return Ok(());
            }
        }
        match &step.solve {
            StepSolve::Branches(branches) => {
                for b in branches {
                    if !self.nonzero(&b.nonzero)? {
                        continue;
                    }
                    let values = b.values.iter().map(|&e| self.eval(e)).collect::<Result<Vec<f64>, _>>()?;
                    self.descend(k, step, &values)?;
                }
            }
            StepSolve::Roots(r) => {
                let coefficients = r.coefficients.iter().map(|&e| self.eval(e)).collect::<Result<Vec<f64>, _>>()?;
                let (roots, at_infinity) = real_roots(&coefficients);
                let mut candidates: Vec<Option<f64>> = roots.into_iter().map(Some).collect();
                if r.half_angle && at_infinity {
                    candidates.push(None);
                }
                for x in candidates {
                    match x {
                        Some(x) => {
                            self.env.insert(r.root, x);
                        }
                        None => {
                            // θ = π: x = tan(θ/2) is infinite; the values are read from θ itself
                            self.env.insert(r.root, f64::INFINITY);
                        }
                    }
                    if !self.nonzero(&r.nonzero)? {
                        continue;
                    }
                    let values = match x {
                        Some(_) => r.values.iter().map(|&e| self.eval(e)).collect::<Result<Vec<f64>, _>>()?,
                        None => {
                            let mut v = vec![PI];
                            for &e in r.values.iter().skip(1) {
                                let first = model.unknowns[step.solves[0]].symbol;
                                self.env.insert(first, PI);
                                v.push(self.eval(e)?);
                            }
                            v
                        }
                    };
                    self.descend(k, step, &values)?;
                }
            }
        }
        Ok(())
    }

    fn leaf(&mut self) {
        let model = self.model;
        let values: Vec<f64> = model.unknowns.iter().map(|u| self.env[&u.symbol]).collect();
        if values.iter().any(|v| !v.is_finite()) {
            return;
        }
        let same = |a: &[f64], b: &[f64]| {
            a.iter().zip(b).zip(&model.unknowns).all(|((x, y), u)| {
                let d = if u.prismatic { x - y } else { wrap(x - y) };
                d.abs() <= SAME
            })
        };
        if self.out.solutions.iter().any(|s| same(&s.values, &values)) {
            return;
        }
        let mut free = self.free.clone();
        free.sort_unstable();
        self.out.solutions.push(Solution { values, free });
    }
}

/// How far a double root may split: a complex pair of imaginary part ≤ DOUBLE·(1 + |x|), or
/// two real roots within 2·DOUBLE·(1 + |x|) of each other, is one double root (rounding splits
/// an exact double root by about √ε ≈ 1.5e-8).
pub const DOUBLE: f64 = 1e-7;

/// The real roots of a_d x^d + … + a_0 (coefficients highest degree first), ascending, and
/// whether the polynomial has a root at infinity (its leading coefficient vanishes relative to
/// the others). Leading coefficients within [`TOLERANCE`]·max|aᵢ| of 0 lower the degree.
///
/// The rule, which every emitter's root routine follows:
/// - the candidates are the eigenvalues of the companion matrix (nalgebra, [`eigenvalues`]) of imaginary part
///   ≤ [`DOUBLE`]·(1 + |x|);
/// - a double root: at an extremum x* of p (p'(x*) = 0, found by Newton on p' from the mean of
///   the candidates within 2·DOUBLE·(1 + |x|) of each other) where |2 p(x*)/p''(x*)| ≤
///   (DOUBLE·(1 + |x*|))², the roots nearby (a complex pair of imaginary part, or two real
///   roots at half-distance, at most that reach) are the one root x*;
/// - every other candidate is polished by Newton steps on p (while they decrease |p|);
/// - roots within [`SAME`]·(1 + |x|) of each other are one.
pub fn real_roots(coefficients: &[f64]) -> (Vec<f64>, bool) {
    let scale = coefficients.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    if scale == 0.0 || coefficients.iter().any(|a| !a.is_finite()) {
        return (Vec::new(), false);
    }
    let start = coefficients.iter().position(|a| a.abs() > TOLERANCE * scale).unwrap_or(coefficients.len());
    let at_infinity = start > 0;
    let c = &coefficients[start..];
    let d = c.len().saturating_sub(1);
    if d == 0 {
        return (Vec::new(), at_infinity);
    }
    let mut m = DMatrix::<f64>::zeros(d, d);
    for k in 0..d {
        m[(0, k)] = -c[k + 1] / c[0];
        if k + 1 < d {
            m[(k + 1, k)] = 1.0;
        }
    }
    let mut candidates: Vec<f64> = eigenvalues(m)
        .unwrap_or_default()
        .iter()
        .filter(|z| z.im.abs() <= DOUBLE * (1.0 + z.re.abs()))
        .map(|z| z.re)
        .collect();
    candidates.sort_by(f64::total_cmp);
    let mut roots: Vec<f64> = Vec::new();
    let mut i = 0;
    while i < candidates.len() {
        // the candidates close to candidates[i]
        let mut j = i + 1;
        while j < candidates.len() && candidates[j] - candidates[j - 1] <= 2.0 * DOUBLE * (1.0 + candidates[j].abs()) {
            j += 1;
        }
        let group = &candidates[i..j];
        match (group.len() > 1).then(|| double_root(c, group)).flatten() {
            Some(x) => push_root(&mut roots, x),
            None => group.iter().for_each(|&x| push_root(&mut roots, newton(c, x))),
        }
        i = j;
    }
    roots.sort_by(f64::total_cmp);
    (roots, at_infinity)
}

/// p, p', p'' at x (Horner).
fn horner(c: &[f64], x: f64) -> (f64, f64, f64) {
    c.iter().fold((0.0, 0.0, 0.0), |(p, dp, ddp), &a| (p * x + a, dp * x + p, ddp * x + 2.0 * dp))
}

/// `x` polished by Newton's method on p: at most eight steps, each kept while it lowers |p|.
fn newton(c: &[f64], mut x: f64) -> f64 {
    for _ in 0..8 {
        let (p, dp, _) = horner(c, x);
        if p == 0.0 || dp == 0.0 {
            break;
        }
        let next = x - p / dp;
        if horner(c, next).0.abs() >= p.abs() {
            break;
        }
        x = next;
    }
    x
}

/// The double root the close candidates `group` come from, if they do (the rule of
/// [`real_roots`]): the extremum x* of p near their mean, where |2 p/p''| ≤ (DOUBLE (1 + |x*|))².
fn double_root(c: &[f64], group: &[f64]) -> Option<f64> {
    let mut x = group.iter().sum::<f64>() / group.len() as f64;
    for _ in 0..8 {
        let (_, dp, ddp) = horner(c, x);
        if ddp == 0.0 {
            break;
        }
        x -= dp / ddp;
    }
    let (p, _, ddp) = horner(c, x);
    let reach = DOUBLE * (1.0 + x.abs());
    (ddp != 0.0 && (2.0 * p / ddp).abs() <= reach * reach).then_some(x)
}

fn push_root(roots: &mut Vec<f64>, x: f64) {
    if x.is_finite() && !roots.iter().any(|r| (r - x).abs() <= SAME * (1.0 + x.abs())) {
        roots.push(x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_a_quartic_with_two_real_roots() {
        // (x − 1)(x + 2)(x² + 1) = x⁴ + x³ − x² + x − 2
        let (r, inf) = real_roots(&[1.0, 1.0, -1.0, 1.0, -2.0]);
        assert!(!inf);
        assert_eq!(r.len(), 2);
        assert!((r[0] + 2.0).abs() < 1e-12 && (r[1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_vanishing_leading_coefficient_is_a_root_at_infinity() {
        let (r, inf) = real_roots(&[0.0, 2.0, -4.0]);
        assert!(inf);
        assert_eq!(r, vec![2.0]);
    }

    /// (x − 0.3)²(x + 1)(x − 2) with its coefficients rounded, a tiny perturbation either way
    /// (two real roots 2e-8 apart, or a complex pair): one root at 0.3, as the emitters give.
    #[test]
    fn a_double_root_is_one_root() {
        // (x² − 0.6x + 0.09)(x² − x − 2) = x⁴ − 1.6x³ − 1.31x² + 1.11x − 0.18
        for e in [0.0, 4e-16, -4e-16, 1e-16] {
            let (r, _) = real_roots(&[1.0, -1.6, -1.31, 1.11, -0.18 + e]);
            assert_eq!(r.len(), 3, "{e}: {r:?}");
            assert!((r[0] + 1.0).abs() < 1e-12 && (r[1] - 0.3).abs() < 1e-8 && (r[2] - 2.0).abs() < 1e-12, "{r:?}");
        }
        // two distinct real roots 1e-3 apart stay two
        let (r, _) = real_roots(&[1.0, -0.601, 0.0903]);
        assert_eq!(r.len(), 2, "{r:?}");
    }

    #[test]
    fn wrap_is_in_the_half_open_interval() {
        assert_eq!(wrap(PI), PI);
        assert!((wrap(-PI) - PI).abs() < 1e-15);
        assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
    }
}
