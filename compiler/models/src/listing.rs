//! The result of a model generator, and graph rewrites shared by the generators.

use std::collections::{HashMap, HashSet};

use nalgebra::DMatrix;
use robotc_symbolic::optimize::Options;
use robotc_symbolic::{Assignment, EvalError, ExprId, Graph, OpCount, Optimized, SymbolId, evaluate, optimize};
pub use robotc_symbolic::{LinearSolve, Rhs, SolveMethod, Then};

/// A generated model: the graph, the named outputs (full expressions over the robot's
/// symbols), the listing of assignments that computes them (intermediates first, then the
/// outputs, as SYMORO+ prints a model file), and the operation counts.
///
/// A model whose result is a matrix inverse or a linear solve that is not done symbolically
/// ends with a [`LinearSolve`] ([`ModelListing::solve`]): the assignments after the
/// intermediates (and `outputs`) are then the entries of A and B, and the model's results are
/// the entries of X, which the generated code computes numerically (LU with partial pivoting or
/// Cholesky) and [`ModelListing::run`] computes with nalgebra. A solve in the middle
/// ([`LinearSolve::then`]) is followed by the assignments that read X: the model's results are
/// then the last of them (and `outputs` holds the entries of A and B and these results, over
/// the symbols of X).
#[derive(Clone, Debug)]
pub struct ModelListing {
    /// The graph every id below lives in.
    pub graph: Graph,
    /// The outputs as full expressions over the robot's symbols (no intermediates).
    pub outputs: Vec<(String, ExprId)>,
    /// The assignments in computation order: intermediates, then one per output.
    pub assignments: Vec<Assignment>,
    /// The number of leading assignments that are intermediates.
    pub intermediates: usize,
    /// The cost of the outputs as independent expanded trees.
    pub before: OpCount,
    /// The cost of the assignments.
    pub after: OpCount,
    /// The numeric linear solve after the assignments, if any: its A and B are assignments
    /// (in the output position), its X the model's results.
    pub solve: Option<LinearSolve>,
}

impl ModelListing {
    /// The listing as the optimizer's result (what the emitters take).
    pub fn optimized(&self) -> Optimized {
        Optimized {
            assignments: self.assignments.clone(),
            intermediates: self.intermediates,
            before: self.before,
            after: self.after,
            unmatched: Vec::new(),
        }
    }

    /// The listing `name = expr`, one assignment a line.
    pub fn listing(&self) -> String {
        let mut s = String::new();
        for a in &self.assignments {
            s.push_str(&format!("{} = {}\n", a.name, self.graph.display(a.expr)));
        }
        s
    }

    /// The names of the model's results: the output assignments, or with a solve, the
    /// entries of X (row-major).
    pub fn output_names(&self) -> Vec<String> {
        match &self.solve {
            Some(s) => s.outputs(),
            None => self.assignments[self.intermediates..].iter().map(|a| a.name.clone()).collect(),
        }
    }

    /// Evaluates the assignments in order (as the generated code would), the caller's symbol
    /// values first, then the symbols' default values; returns the outputs' values by name
    /// ([`ModelListing::run_checked`] without the condition estimate).
    pub fn run(&self, values: &dyn Fn(SymbolId) -> Option<f64>) -> Result<Vec<(String, f64)>, EvalError> {
        self.run_checked(values).map(|r| r.outputs)
    }

    /// Evaluates the assignments in order, the caller's symbol values first, then the symbols'
    /// default values. With a [`solve`](ModelListing::solve), the solve is done by
    /// [`robotc_symbolic::solve::solve_f64`] (the generated code's loops) after the assignments
    /// that compute its A and B, and its condition estimate is returned; a singular matrix (by
    /// the rule of [`robotc_symbolic::solve::SINGULARITY_RULE`]) is an [`EvalError::Solve`].
    /// The outputs are then its X, or when the solve is in the middle
    /// ([`LinearSolve::then`]), the assignments after it, which read X by the symbols of its
    /// entries' names. A division by a denominator that is zero to working precision
    /// ([`singular_denominator`]) is an [`EvalError::Division`] naming the assignment.
    pub fn run_checked(&self, values: &dyn Fn(SymbolId) -> Option<f64>) -> Result<Run, EvalError> {
        let mut computed: HashMap<SymbolId, f64> = HashMap::new();
        let mut assigned: Vec<(String, f64)> = Vec::new();
        let split = self.assignments.len() - self.solve.as_ref().map_or(0, LinearSolve::after);
        let step = |a: &Assignment, computed: &mut HashMap<SymbolId, f64>| -> Result<f64, EvalError> {
            let v = evaluate_checked(&self.graph, a, computed, values)?;
            if let Some(s) = a.symbol {
                computed.insert(s, v);
            }
            Ok(v)
        };
        for a in &self.assignments[..split] {
            let v = step(a, &mut computed)?;
            assigned.push((a.name.clone(), v));
        }
        let Some(solve) = &self.solve else {
            return Ok(Run { outputs: assigned.split_off(self.intermediates), condition: None });
        };
        let by_name: HashMap<&str, f64> = assigned.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        let (x, condition) = solve_numerically(solve, &|name| by_name.get(name).copied())?;
        let condition = Some(Condition { solve: describe_solve(solve), estimate: condition });
        let results: Vec<(String, f64)> = solve.results().into_iter().zip(x.transpose().iter().copied()).collect();
        let Some(then) = &solve.then else { return Ok(Run { outputs: results, condition }) };
        for (name, v) in &results {
            if let Some(s) = self.graph.symbol_by_name(name) {
                computed.insert(s, *v);
            }
        }
        let mut out = Vec::new();
        let first_output = self.assignments.len() - then.outputs.len();
        for (k, a) in self.assignments.iter().enumerate().skip(split) {
            let v = step(a, &mut computed)?;
            if k >= first_output {
                out.push((a.name.clone(), v));
            }
        }
        Ok(Run { outputs: out, condition })
    }

    /// This listing with `solve` in its middle ([`LinearSolve::then`]). The listing is the
    /// optimizer's, over outputs that are the solve's inputs (A and B, by their names) and the
    /// model's outputs, which read X through symbols named as X's entries. The intermediates
    /// that read X (directly or through other intermediates) move after the solve; the order
    /// becomes: the other intermediates, the solve's inputs, the intermediates after the solve,
    /// the outputs.
    ///
    /// # Panics
    ///
    /// If an input of the solve reads X (a generator's error).
    pub(crate) fn with_solve_in_the_middle(mut self, mut solve: LinearSolve) -> ModelListing {
        let mut late: HashSet<SymbolId> =
            solve.results().iter().filter_map(|name| self.graph.symbol_by_name(name)).collect();
        let (mut early, mut after) = (Vec::new(), Vec::new());
        for a in self.assignments.drain(..self.intermediates) {
            if reads(&self.graph, a.expr, &late) {
                late.extend(a.symbol);
                after.push(a);
            } else {
                early.push(a);
            }
        }
        let inputs = solve.inputs();
        let (solve_inputs, outputs): (Vec<Assignment>, Vec<Assignment>) =
            self.assignments.drain(..).partition(|a| inputs.contains(&a.name));
        for a in &solve_inputs {
            assert!(!reads(&self.graph, a.expr, &late), "the solve's input {} reads its result", a.name);
        }
        self.intermediates = early.len();
        solve.then =
            Some(Then { intermediates: after.len(), outputs: outputs.iter().map(|a| a.name.clone()).collect() });
        self.assignments = early.into_iter().chain(solve_inputs).chain(after).chain(outputs).collect();
        self.solve = Some(solve);
        self
    }
}

/// Whether `e` reaches one of the symbols `of`.
fn reads(g: &Graph, e: ExprId, of: &HashSet<SymbolId>) -> bool {
    let mut seen: HashSet<ExprId> = HashSet::new();
    let mut stack = vec![e];
    while let Some(x) = stack.pop() {
        if !seen.insert(x) {
            continue;
        }
        match g.node(x) {
            robotc_symbolic::Node::Sym(s) if of.contains(s) => return true,
            _ => stack.extend(g.children(x)),
        }
    }
    false
}

/// A successful [`ModelListing::run_checked`].
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// The outputs' values by name, in order.
    pub outputs: Vec<(String, f64)>,
    /// The condition estimate of the listing's solve, if it has one.
    pub condition: Option<Condition>,
}

/// The condition of a numeric linear solve that was not singular.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// The solve in words: `the 6x6 matrix [JJ11 .. JJ66] of the numeric LU solve`.
    pub solve: String,
    /// κ₁(A) = ‖A‖₁·‖A⁻¹‖₁ (A⁻¹ by nalgebra, so that it is not the solve's own factors).
    pub estimate: f64,
}

impl Condition {
    /// Whether the estimate is above [`robotc_symbolic::solve::ill_conditioned`].
    pub fn is_ill(&self) -> bool {
        self.estimate > robotc_symbolic::solve::ill_conditioned() || self.estimate.is_nan()
    }
}

/// `the 6x6 matrix [JJ11 .. JJ66] of the numeric LU solve`.
fn describe_solve(solve: &LinearSolve) -> String {
    let n = solve.n();
    let method = match solve.method {
        SolveMethod::Lu => "LU",
        SolveMethod::Cholesky => "Cholesky",
    };
    format!("the {n}x{n} matrix [{} .. {}] of the numeric {method} solve", solve.a[0][0], solve.a[n - 1][n - 1])
}

/// Evaluates `a` over the values of the intermediates computed before it, and checks each of its
/// divisions: a denominator d with [`singular_denominator`] is an [`EvalError::Division`]. The
/// magnitude of a subexpression, which its rounding errors scale with, is its value with every
/// sum replaced by the sum of its terms' magnitudes (Σ|tᵢ|) within the assignment; a symbol
/// (an input, or an intermediate computed before) counts by its |value|, so that the bound does
/// not compound through a deep recursion (ddm's products of articulated inertias).
fn evaluate_checked(
    g: &Graph,
    a: &Assignment,
    computed: &HashMap<SymbolId, f64>,
    values: &dyn Fn(SymbolId) -> Option<f64>,
) -> Result<f64, EvalError> {
    use robotc_symbolic::Node;
    // the nodes of the assignment, children first (smaller ids), not beyond symbols
    let mut nodes: Vec<ExprId> = Vec::new();
    let mut seen: HashSet<ExprId> = HashSet::new();
    let mut stack = vec![a.expr];
    while let Some(e) = stack.pop() {
        if seen.insert(e) {
            nodes.push(e);
            stack.extend(g.children(e));
        }
    }
    nodes.sort();
    let lookup = |s: SymbolId| computed.get(&s).copied().or_else(|| values(s));
    let value: HashMap<ExprId, f64> = nodes.iter().copied().zip(evaluate(g, &nodes, &lookup)?).collect();
    let mut mag: HashMap<ExprId, f64> = HashMap::with_capacity(nodes.len());
    for &e in &nodes {
        let m = match g.node(e) {
            Node::Add(ts) => ts.iter().map(|t| mag[t]).sum(),
            Node::Mul(fs) => fs.iter().map(|f| mag[f]).product(),
            Node::Pow(b, k) if *k > 0 => mag[b].powi(*k),
            Node::Pow(b, _) => {
                let terms = match g.node(*b) {
                    Node::Add(ts) => ts.len(),
                    _ => 1,
                };
                if singular_denominator(value[b], mag[b], terms) {
                    return Err(EvalError::Division(format!(
                        "`{}` divides by `{}`, which is {:e}: zero to working precision (|d| <= {terms}*eps*{:e}, \
                         the sum of its terms' magnitudes in `{}`); the configuration is singular for this model",
                        a.name,
                        g.display(*b),
                        value[b],
                        mag[b],
                        a.name
                    )));
                }
                value[&e].abs()
            }
            _ => value[&e].abs(),
        };
        mag.insert(e, m);
    }
    Ok(value[&a.expr])
}

/// Whether a denominator of `value`, whose magnitude (the sum of its `terms` terms' magnitudes
/// within its assignment, [`ModelListing::run_checked`]) is `magnitude`, is zero to working precision: the rule of the
/// solves ([`robotc_symbolic::solve::SINGULARITY_RULE`]) for a 1×1 pivot, |d| ≤ t·ε·Σ|tᵢ| (t
/// the number of terms, 1 for a product, a symbol or a function), or not a number. A symbol or
/// a function value is so only when it is exactly zero (its magnitude is its own |d|).
pub fn singular_denominator(value: f64, magnitude: f64, terms: usize) -> bool {
    let tolerance = robotc_symbolic::solve::pivot_tolerance(terms, magnitude);
    robotc_symbolic::solve::singular_pivot(SolveMethod::Lu, value, tolerance)
}

/// X of `solve` by [`robotc_symbolic::solve::solve_f64`] (the generated code's loops and
/// singularity rule, [`robotc_symbolic::solve::SINGULARITY_RULE`]), the entries of A and B by
/// name, and the condition estimate κ₁(A) = ‖A‖₁·‖A⁻¹‖₁ (A⁻¹ by nalgebra; the symmetric A of
/// the lower triangle for Cholesky). The matrix is the n×m X. A singular (not positive definite)
/// matrix, or a non-finite entry, is an [`EvalError::Solve`] that gives the pivot and the
/// tolerance.
pub fn solve_numerically(
    solve: &LinearSolve,
    value: &dyn Fn(&str) -> Option<f64>,
) -> Result<(DMatrix<f64>, f64), EvalError> {
    solve.check().map_err(|e| EvalError::Solve(e.to_string()))?;
    let (n, m) = (solve.n(), solve.m());
    let get = |name: &String| value(name).ok_or_else(|| EvalError::MissingSymbol(name.clone()));
    let mut a = DMatrix::zeros(n, n);
    for (r, row) in solve.a.iter().enumerate() {
        for (c, name) in row.iter().enumerate() {
            a[(r, c)] = get(name)?;
        }
    }
    let mut b = match &solve.b {
        Rhs::Identity => DMatrix::identity(n, n),
        Rhs::Matrix(rows) => {
            let mut b = DMatrix::zeros(n, m);
            for (r, row) in rows.iter().enumerate() {
                for (c, name) in row.iter().enumerate() {
                    b[(r, c)] = get(name)?;
                }
            }
            b
        }
    };
    if solve.negate {
        b = -b;
    }
    let what = describe_solve(solve);
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(EvalError::Solve(format!("{what} is not finite (an entry is NaN or infinite)")));
    }
    let row_major = |x: &DMatrix<f64>| x.transpose().iter().copied().collect::<Vec<f64>>();
    let x = robotc_symbolic::solve::solve_f64(solve.method, n, m, &row_major(&a), &row_major(&b)).map_err(|e| {
        let name = match solve.method {
            SolveMethod::Lu => "singular",
            SolveMethod::Cholesky => "not positive definite",
        };
        EvalError::Solve(format!(
            "{what} is {name}: pivot {} is {:e}, not above the tolerance {:e} ({})",
            e.step + 1,
            e.pivot,
            e.tolerance,
            robotc_symbolic::solve::SINGULARITY_RULE
        ))
    })?;
    let sym = match solve.method {
        SolveMethod::Lu => a,
        SolveMethod::Cholesky => {
            let lower = a.lower_triangle();
            &lower + lower.transpose() - DMatrix::from_diagonal(&a.diagonal())
        }
    };
    let norm1 = |x: &DMatrix<f64>| x.column_iter().map(|c| c.abs().sum()).fold(0.0, f64::max);
    let condition = sym.clone().try_inverse().map_or(f64::INFINITY, |inv| norm1(&sym) * norm1(&inv));
    Ok((DMatrix::from_row_slice(n, m, &x), condition))
}

/// Rewrites `roots` bottom-up: every reachable node `e` for which `f(g, e)` is `Some(r)` is
/// replaced by `r` (its children are not visited further), every other node is rebuilt from
/// its rewritten children through the simplifying constructors.
pub fn substitute(
    g: &mut Graph,
    roots: &[ExprId],
    mut f: impl FnMut(&mut Graph, ExprId) -> Option<ExprId>,
) -> Vec<ExprId> {
    let mut memo: HashMap<ExprId, ExprId> = HashMap::new();
    roots.iter().map(|&r| rewrite(g, r, &mut f, &mut memo)).collect()
}

fn rewrite(
    g: &mut Graph,
    root: ExprId,
    f: &mut impl FnMut(&mut Graph, ExprId) -> Option<ExprId>,
    memo: &mut HashMap<ExprId, ExprId>,
) -> ExprId {
    // iterative post-order: children have smaller ids, so recursion depth is bounded by the
    // expression depth, which is small for models; an explicit stack keeps it safe anyway
    let mut stack = vec![(root, false)];
    while let Some((e, expanded)) = stack.pop() {
        if memo.contains_key(&e) {
            continue;
        }
        if !expanded {
            if let Some(r) = f(g, e) {
                memo.insert(e, r);
                continue;
            }
            stack.push((e, true));
            for c in g.children(e) {
                if !memo.contains_key(&c) {
                    stack.push((c, false));
                }
            }
        } else {
            let r = g.rebuild_with(e, |c| memo[&c]);
            memo.insert(e, r);
        }
    }
    memo[&root]
}

/// The terms of a sum (the expression itself if it is not a sum).
fn terms(g: &Graph, e: ExprId) -> Vec<ExprId> {
    match g.node(e) {
        robotc_symbolic::Node::Add(ts) => ts.to_vec(),
        _ => vec![e],
    }
}

/// `a·b` with the product distributed over the sums of `a` and `b` (both already expanded).
pub(crate) fn expand_mul(g: &mut Graph, a: ExprId, b: ExprId) -> ExprId {
    let (ta, tb) = (terms(g, a), terms(g, b));
    let mut out = Vec::with_capacity(ta.len() * tb.len());
    for &x in &ta {
        for &y in &tb {
            let p = g.mul2(x, y);
            out.extend(terms(g, p));
        }
    }
    g.add(&out)
}

/// Expands `e` fully: products distributed over sums, positive integer powers of sums
/// multiplied out (arguments of functions are expanded too).
pub(crate) fn expand(g: &mut Graph, e: ExprId) -> ExprId {
    use robotc_symbolic::Node;
    let mut memo: HashMap<ExprId, ExprId> = HashMap::new();
    let mut stack = vec![(e, false)];
    while let Some((x, done)) = stack.pop() {
        if memo.contains_key(&x) {
            continue;
        }
        if !done {
            stack.push((x, true));
            for c in g.children(x) {
                if !memo.contains_key(&c) {
                    stack.push((c, false));
                }
            }
            continue;
        }
        let r = match g.node(x).clone() {
            Node::Mul(fs) => {
                let mut acc = g.int(1);
                for f in fs.iter() {
                    let f = memo[f];
                    acc = expand_mul(g, acc, f);
                }
                acc
            }
            Node::Pow(b, k) if k > 1 && matches!(g.node(memo[&b]), Node::Add(_)) => {
                let b = memo[&b];
                let mut acc = b;
                for _ in 1..k {
                    acc = expand_mul(g, acc, b);
                }
                acc
            }
            _ => g.rebuild_with(x, |c| memo[&c]),
        };
        memo.insert(x, r);
    }
    memo[&e]
}

/// Optimizes the selected `outputs` (intermediates named by `naming`, else `X1, X2, …`) and
/// packages the listing.
pub(crate) fn optimized_listing(
    mut g: Graph,
    mut outputs: Vec<(String, ExprId)>,
    select: &[&str],
    naming: &mut dyn FnMut(&Graph, ExprId) -> Option<String>,
) -> ModelListing {
    let opt = optimize(&mut g, &outputs, select, Options { prefix: "X", naming: Some(naming) });
    outputs.retain(|(name, _)| select.iter().any(|p| robotc_symbolic::optimize::matches(p, name)));
    ModelListing {
        graph: g,
        outputs,
        assignments: opt.assignments,
        intermediates: opt.intermediates,
        before: opt.before,
        after: opt.after,
        solve: None,
    }
}

#[cfg(test)]
mod tests {
    use super::singular_denominator;

    #[test]
    fn a_denominator_is_singular_when_its_sum_cancels_to_rounding() {
        // 0.1 + 0.2 - 0.3 is 5.55e-17 in f64, a rounding residue of 0: singular
        let d: f64 = 0.1 + 0.2 - 0.3;
        assert!(d != 0.0 && singular_denominator(d, 0.6, 3));
        // a small value that is no cancellation (a product, a symbol): not singular
        assert!(!singular_denominator(1e-300, 1e-300, 1));
        // the same sum scaled by 1e-20 stays singular (relative), exact zero and NaN are
        assert!(singular_denominator(d * 1e-20, 0.6e-20, 3));
        assert!(singular_denominator(0.0, 0.0, 1) && singular_denominator(f64::NAN, 1.0, 2));
        // a sum whose value is well above its rounding: regular
        assert!(!singular_denominator(1e-10, 0.6, 3));
    }
}
