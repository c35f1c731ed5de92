//! The equations of Paul's method (2.11) for a [`Problem`]: every element of the forward,
//! backward and mixed equations, and the squared distances of the P column (module docs of
//! [`super`]).

use robotc_symbolic::{ExprId, Graph, Node, SymbolId};

use super::super::equations::collect::reads;
use super::super::{Elements, Problem};
use crate::geometric::Mat4;

/// One element equation of (2.11): left = right.
#[derive(Clone, Debug)]
pub(super) struct Equation {
    pub left: ExprId,
    pub right: ExprId,
    /// left − right.
    pub expr: ExprId,
    /// The unknowns it reads (bit k: `unknowns[k]`).
    pub reads: u32,
    /// `U1(2,4)` or `UB1(2,4)`.
    pub source: String,
    /// The unknowns each side reads.
    pub left_reads: u32,
    pub right_reads: u32,
    /// The operations of `expr`: its simplicity.
    pub size: usize,
    /// `expr` expanded, once needed.
    pub expanded: Option<ExprId>,
}

/// The element equations of (2.11): for 0 ≤ i < k ≤ m,
/// Fi⁻¹ … F1⁻¹ U0 Fm⁻¹ … F(k+1)⁻¹ = F(i+1) … Fk (k = m: forward `Ui`; i = 0: backward
/// `UB(m−k)`; both: mixed `Ui,B(m−k)`; only k = m when a vector of U0 is not satisfied); and,
/// when P is satisfied and joint i+1 is revolute, the squared distance from the origin of
/// frame i+1 (the translation of F(i+1) does not depend on its angle) to the origin of frame k,
/// measured in frame 0 (rotations keep it):
/// ‖P(U0 Fm⁻¹ … F(k+1)⁻¹) − P(F1 … F(i+1))‖² = ‖P(F(i+2) … Fk)‖², written `‖Ui,B(m−k)(·,4)‖²`.
pub(super) fn equations(problem: &Problem, g: &mut Graph) -> Vec<Equation> {
    let f = &problem.factors;
    let m = f.len();
    let all = problem.satisfy == Elements::ALL;
    let inv: Vec<Mat4> = f.iter().map(|x| x.rigid_inverse(g)).collect();
    let one = Mat4::identity(g);
    // (name, left, right, i, k, F(i+2) … Fk)
    let mut pairs: Vec<(String, Mat4, Mat4, usize, usize, Mat4)> = Vec::new();
    let mut prefix = vec![one; m + 1]; // prefix[k] = F1 … Fk
    for k in 0..m {
        prefix[k + 1] = prefix[k].mul(g, &f[k]);
    }
    // u0b[k] = U0 Fm⁻¹ … F(k+1)⁻¹
    let mut u0b = vec![problem.desired; m + 1];
    for k in (0..m).rev() {
        u0b[k] = u0b[k + 1].mul(g, &inv[k]);
    }
    let mut pre = one; // Fi⁻¹ … F1⁻¹
    for i in 0..m {
        if i > 0 {
            pre = inv[i - 1].mul(g, &pre);
        }
        let mut right = one;
        let mut tail = one; // F(i+2) … Fk
        for k in i + 1..=m {
            right = right.mul(g, &f[k - 1]);
            if k > i + 1 {
                tail = tail.mul(g, &f[k - 1]);
            }
            if !all && k < m {
                continue;
            }
            let left = pre.mul(g, &u0b[k]);
            let name = match (i, m - k) {
                (i, 0) => format!("U{i}"),
                (0, j) => format!("UB{j}"),
                (i, j) => format!("U{i},B{j}"),
            };
            pairs.push((name, left, right, i, k, tail));
        }
    }
    let symbols: Vec<SymbolId> = problem.unknowns.iter().map(|u| u.symbol).collect();
    let mut out = Vec::new();
    let mut push = |g: &mut Graph, left: ExprId, right: ExprId, source: String| {
        let expr = g.sub(left, right);
        if matches!(g.node(expr), Node::Num(_)) {
            return;
        }
        let ops = |g: &Graph, e: ExprId| {
            let c = robotc_symbolic::count_ops(g, &[e]);
            (c.add + c.mul) as usize
        };
        let size = ops(g, expr);
        let mask_of = |g: &Graph, e: ExprId| {
            symbols.iter().enumerate().fold(0u32, |m, (k, &s)| if reads(g, e, &[s]) { m | 1 << k } else { m })
        };
        let (left_reads, right_reads) = (mask_of(g, left), mask_of(g, right));
        out.push(Equation {
            left,
            right,
            expr,
            reads: left_reads | right_reads,
            left_reads,
            right_reads,
            source,
            size,
            expanded: None,
        });
    };
    for (name, l, r, i, k, tail) in pairs {
        for row in 0..3 {
            for col in (0..4).filter(|&s| problem.satisfy.column(s)) {
                push(g, l.get(row, col), r.get(row, col), format!("{name}({},{})", row + 1, col + 1));
            }
        }
        if problem.satisfy.p && !problem.unknowns[i].prismatic {
            let origin: Vec<ExprId> = (0..3).map(|row| prefix[i + 1].get(row, 3)).collect();
            if origin.iter().any(|&o| reads(g, o, &[symbols[i]])) {
                continue;
            }
            let mut ls = Vec::new();
            let mut rs = Vec::new();
            for (row, &o) in origin.iter().enumerate() {
                let d = g.sub(u0b[k].get(row, 3), o);
                ls.push(g.pow(d, 2));
                let t = tail.get(row, 3);
                rs.push(g.pow(t, 2));
            }
            let (ls, rs) = (g.add(&ls), g.add(&rs));
            push(g, ls, rs, format!("‖{name}(·,4)‖²"));
        }
    }
    out
}
