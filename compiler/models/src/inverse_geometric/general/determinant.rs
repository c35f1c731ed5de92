//! det C(x1) of (A1-18) as a polynomial in x1 (`rag --stop 15` when D has at most six
//! independent columns): the guide's "factorized determinant of Σ that represents the
//! polynomial equation of the first joint variable", for the square system that replaces Σ.
//!
//! C(x1) = C0 + C1 x1 + C2 x1² is a×a (a ≤ 6), so det C has degree ≤ 2a. It is expanded by
//! minors along the rows, each minor (rows 1…k, a set of k columns) computed once from the
//! minors of size k − 1 (2^a minors in all: 64 for a = 6), on polynomials whose coefficients
//! are expressions of the listing. The 12×12 Σ of the general case (4096 minors of polynomials
//! of degree up to 24) is not expanded: the guide notes that it is impossible symbolically for
//! some robots, and `robotc eval --model rag --stop 15` computes it at a pose.

use std::collections::HashMap;

use robotc_symbolic::{ExprId, Graph};

/// A polynomial in x1: its coefficients, constant first.
type Poly = Vec<ExprId>;

/// The coefficients of det(C0 + C1 x1 + C2 x1²), constant first (degree 2a), where
/// `c[i][j]` = [C0, C1, C2] of entry (i, j).
pub(super) fn determinant(g: &mut Graph, c: &[Vec<[ExprId; 3]>]) -> Vec<ExprId> {
    let a = c.len();
    let mut minors: HashMap<u32, Poly> = HashMap::new();
    minors.insert(0, vec![g.int(1)]);
    // minors of rows 0..k over every set of k columns, by increasing k
    for k in 1..=a {
        for mask in (0u32..1 << a).filter(|m| m.count_ones() as usize == k) {
            let mut terms: Vec<Poly> = Vec::new();
            // Laplace along row k − 1: (−1)^(k−1+p) c[k−1][j] minor(mask \ j), p = j's place
            for (p, j) in (0..a).filter(|&j| mask & (1 << j) != 0).enumerate() {
                let rest = &minors[&(mask & !(1 << j))];
                let entry = c[k - 1][j].to_vec();
                let mut product = multiply(g, &entry, rest);
                if (k - 1 + p) % 2 == 1 {
                    product = product.into_iter().map(|e| g.neg(e)).collect();
                }
                terms.push(product);
            }
            let sum = add(g, &terms);
            minors.insert(mask, sum);
        }
    }
    minors.remove(&((1u32 << a) - 1)).expect("the full minor")
}

/// a · b.
fn multiply(g: &mut Graph, a: &[ExprId], b: &[ExprId]) -> Poly {
    let mut out: Vec<Vec<ExprId>> = vec![Vec::new(); a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        if is_zero(g, x) {
            continue;
        }
        for (j, &y) in b.iter().enumerate() {
            if !is_zero(g, y) {
                out[i + j].push(g.mul2(x, y));
            }
        }
    }
    out.iter().map(|t| g.add(t)).collect()
}

/// Σ of `terms`, coefficient by coefficient.
fn add(g: &mut Graph, terms: &[Poly]) -> Poly {
    let n = terms.iter().map(Vec::len).max().unwrap_or(1);
    (0..n).map(|k| g.add(&terms.iter().filter_map(|t| t.get(k).copied()).collect::<Vec<_>>())).collect()
}

fn is_zero(g: &Graph, e: ExprId) -> bool {
    g.as_num(e).is_some_and(|x| x.is_zero())
}
