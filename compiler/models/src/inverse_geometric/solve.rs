//! The numeric evaluation of a closed-form inverse geometric model: every path through the
//! branches of every step whose guards hold (the semantics the generated code follows, module
//! docs of [`super`]).

use std::collections::HashMap;
use std::f64::consts::PI;

use nalgebra::DMatrix;
use robotc_symbolic::{EvalError, ExprId, SymbolId, evaluate};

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

/// The real roots of a_d x^d + … + a_0 (coefficients highest degree first), by the eigenvalues
/// of the companion matrix (nalgebra), each polished by two Newton steps; and whether the
/// polynomial has a root at infinity (its leading coefficient vanishes relative to the others).
/// Leading coefficients within [`TOLERANCE`]·max|aᵢ| of 0 lower the degree.
pub fn real_roots(coefficients: &[f64]) -> (Vec<f64>, bool) {
    let scale = coefficients.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    if scale == 0.0 {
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
    let horner = |x: f64| c.iter().fold((0.0, 0.0), |(p, dp), &a| (p * x + a, dp * x + p));
    let mut roots: Vec<f64> = Vec::new();
    for z in m.complex_eigenvalues().iter() {
        if z.im.abs() > 1e-7 * (1.0 + z.re.abs()) {
            continue;
        }
        let mut x = z.re;
        for _ in 0..2 {
            let (p, dp) = horner(x);
            if dp != 0.0 {
                x -= p / dp;
            }
        }
        if !roots.iter().any(|r| (r - x).abs() <= SAME * (1.0 + x.abs())) {
            roots.push(x);
        }
    }
    roots.sort_by(f64::total_cmp);
    (roots, at_infinity)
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

    #[test]
    fn wrap_is_in_the_half_open_interval() {
        assert_eq!(wrap(PI), PI);
        assert!((wrap(-PI) - PI).abs() < 1e-15);
        assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
    }
}
