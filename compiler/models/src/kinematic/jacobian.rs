//! The Jacobian matrix (guide 2.4.2–2.4.5, 5.6.1): iJr, the Jacobian of the origin of frame r
//! (linear velocity rows, then angular velocity rows) projected in frame i, computed through
//! the intermediate frame j as (2.23):
//!
//! iJr = [I3, −iL̂j,r; 03, I3] · iJr,j, with iLj,r = iAj · jPr,
//!
//! where the kth column of iJr,j (2.25), (2.26) is, for the joint of frame k on the path from the
//! base to r (in path order):
//!
//! - revolute: [iAk (kak × kPj); iak] = [−isk·kPyj + ink·kPxj; iak];
//! - prismatic: [iak; 0];
//! - fixed frames (σ = 2) have no joint variable and give no column.
//!
//! The joints of other branches of a tree do not move r and have no column (the guide treats
//! each branch from the base to r separately, 2.4.3). Frame r is any frame, so the Jacobian of
//! an end-effector frame E (2.20) is the Jacobian of the frame that describes it.
//!
//! # Names (`jacobian_model`)
//!
//! The guide (5.6.1) says the result "is given by the multiplication of two matrices L*J" and
//! that "the joint velocities vector from the base to the specified link will be given by the
//! vector VQP"; it shows no element names. Following the guide's `TiTjrs` pattern:
//!
//! - `Lrs` (r = 1…3, s = 4…6): the elements of the upper-right block −iL̂j,r of L (the rest of
//!   L is I3, 03, I3);
//! - `JJrs` (r = 1…6, s = 1…n): the elements of J = iJr,j;
//! - `Jrs`: the elements of the product L·J = iJr;
//! - `VQPk` (k = 1…n): the joint velocity of the kth column (`QP3` …): q̇ = VQP; only when
//!   asked for ([`DEFAULT_OUTPUTS`] leaves them out), since they make the velocities inputs.
//!
//! r is the row, s the column, 1-based, concatenated (rows are one digit, so `J110` is row 1,
//! column 10).

use robotc_ir::{Robot, Sigma};
use std::collections::HashMap;

use robotc_symbolic::{ExprId, Graph, Node, contract_trig};

use crate::geometric::{FrameId, path_to_world, sin_cos_name, transform_between};
use crate::listing::{ModelListing, expand, optimized_listing};
use crate::lower::SymbolMap;
use crate::options::{AngleSums, ModelOptions};

/// The two factors of (2.23) and their product.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JacobianParts {
    /// The upper-right block −iL̂j,r of L = [I3, −iL̂j,r; 03, I3] (`shift[r][s]`, 0-based),
    /// with iLj,r = iAj · jPr.
    pub shift: [[ExprId; 3]; 3],
    /// iLj,r itself, the vector from the origin of j to the origin of r, in frame i.
    pub l: [ExprId; 3],
    /// iJr,j: 6 rows (linear then angular), one column per joint.
    pub jj: Vec<Vec<ExprId>>,
    /// iJr = L · iJr,j.
    pub product: Vec<Vec<ExprId>>,
    /// The frame of each column: the joints of the path from the base to r, base first
    /// (fixed frames excluded).
    pub columns: Vec<FrameId>,
}

/// The frames of the columns of the Jacobian of frame r: the joints (σ ≠ 2) from the base to r.
pub fn jacobian_columns(robot: &Robot, r: FrameId) -> Vec<FrameId> {
    let mut path: Vec<FrameId> = path_to_world(robot, r).into_iter().filter(|&x| x > 0).collect();
    path.reverse();
    path.retain(|&k| {
        let f = robot.frame(k as usize).expect("frame of the path");
        f.sigma != Sigma::Fixed && f.joint.is_some()
    });
    path
}

/// iJr through the intermediate frame j, both factors and the product (see the module docs).
/// Elements are expanded (products distributed) unless that would give more than 64 terms,
/// with sums of angles contracted when `options` asks for it (`S23`).
pub fn jacobian_matrix(
    robot: &Robot,
    g: &mut Graph,
    r: FrameId,
    i: FrameId,
    j: FrameId,
    options: &ModelOptions,
) -> JacobianParts {
    let mut sizes = HashMap::new();
    let mut form = |g: &mut Graph, e: ExprId| {
        let e = if expanded_terms(g, e, &mut sizes) <= EXPAND_LIMIT { expand(g, e) } else { e };
        match options.angle_sums {
            AngleSums::Contracted => contract_trig(g, e),
            AngleSums::Expanded => e,
        }
    };
    let columns = jacobian_columns(robot, r);
    let zero = g.int(0);
    let mut jj: Vec<Vec<ExprId>> = (0..6).map(|_| Vec::with_capacity(columns.len())).collect();
    for &k in &columns {
        let t_ik = transform_between(robot, g, i, k);
        let a = [t_ik.m[0][2], t_ik.m[1][2], t_ik.m[2][2]];
        let (lin, ang) = match robot.frame(k as usize).expect("column frame").sigma {
            Sigma::Prismatic => (a, [zero; 3]),
            _ => {
                let t_kj = transform_between(robot, g, k, j);
                let (px, py) = (t_kj.m[0][3], t_kj.m[1][3]);
                let lin = std::array::from_fn(|row| {
                    let s = g.mul2(t_ik.m[row][0], py);
                    let n = g.mul2(t_ik.m[row][1], px);
                    g.sub(n, s)
                });
                (lin, a)
            }
        };
        for row in 0..3 {
            let x = form(g, lin[row]);
            jj[row].push(x);
            let y = form(g, ang[row]);
            jj[row + 3].push(y);
        }
    }
    // iLj,r = iAj · jPr
    let t_ij = transform_between(robot, g, i, j);
    let t_jr = transform_between(robot, g, j, r);
    let l: [ExprId; 3] = std::array::from_fn(|row| {
        let ts: Vec<ExprId> = (0..3).map(|k| g.mul2(t_ij.m[row][k], t_jr.m[k][3])).collect();
        let s = g.add(&ts);
        form(g, s)
    });
    let neg = |g: &mut Graph, x: ExprId| g.neg(x);
    // −L̂ = [[0, Lz, −Ly], [−Lz, 0, Lx], [Ly, −Lx, 0]]
    let shift = [[zero, l[2], neg(g, l[1])], [neg(g, l[2]), zero, l[0]], [l[1], neg(g, l[0]), zero]];
    let mut product = jj.clone();
    for c in 0..columns.len() {
        for row in 0..3 {
            let mut ts = vec![jj[row][c]];
            for k in 0..3 {
                ts.push(g.mul2(shift[row][k], jj[3 + k][c]));
            }
            let s = g.add(&ts);
            product[row][c] = form(g, s);
        }
    }
    JacobianParts { shift, l, jj, product, columns }
}

/// Elements whose expanded form would have more terms than this are left as products of
/// sums (the optimizer shares their subexpressions), so that 7-joint robots stay fast.
const EXPAND_LIMIT: u64 = 64;

/// The number of terms of `e` once expanded (an upper bound: nothing cancels), saturating.
fn expanded_terms(g: &Graph, e: ExprId, memo: &mut HashMap<ExprId, u64>) -> u64 {
    if let Some(&n) = memo.get(&e) {
        return n;
    }
    let n = match g.node(e) {
        Node::Add(ts) => ts.iter().fold(0u64, |acc, &t| acc.saturating_add(expanded_terms(g, t, memo))),
        Node::Mul(fs) => fs.iter().fold(1u64, |acc, &f| acc.saturating_mul(expanded_terms(g, f, memo))),
        Node::Pow(b, k) if *k > 0 => expanded_terms(g, *b, memo).saturating_pow(*k as u32),
        _ => 1,
    };
    memo.insert(e, n);
    n
}

/// The outputs of the `jac` model when the caller names none (`robotc model --model jac`
/// without `--outputs`): L, JJ and J (`J*` covers `JJ*`), not the joint velocities `VQPk`, which
/// would make the generated code take q̇ as inputs it does not need for the matrix. Naming them
/// (`--outputs 'VQP*'`, or `*`) adds them, and the velocities QPj become inputs.
pub const DEFAULT_OUTPUTS: &str = "L*,J*";

/// The `jac` model (5.6.1): iJr via frame j as the product L·J, outputs `Lrs`, `JJrs`, `Jrs`
/// and `VQPk` (see the module docs), through the optimizer with `Sj`, `Cj` (`S23`, `C23`) for
/// the sines and cosines. `select` keeps the outputs named exactly or by prefix (`J1*`, `*`).
pub fn jacobian_model(
    robot: &Robot,
    r: FrameId,
    i: FrameId,
    j: FrameId,
    select: &[&str],
    options: &ModelOptions,
) -> ModelListing {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let parts = jacobian_matrix(robot, &mut g, r, i, j, options);
    let mut outputs = Vec::new();
    for (row, cols) in parts.shift.iter().enumerate() {
        for (s, &e) in cols.iter().enumerate() {
            outputs.push((format!("L{}{}", row + 1, s + 4), e));
        }
    }
    outputs.extend(named(&parts.jj, "JJ"));
    outputs.extend(named(&parts.product, "J"));
    for (k, &f) in parts.columns.iter().enumerate() {
        let qp = &robot.frame(f as usize).and_then(|f| f.joint.as_ref()).expect("joint of a column").qp;
        let (kind, _) = symbols.get(qp);
        let v = g.var(qp, kind);
        outputs.push((format!("VQP{}", k + 1), v));
    }
    let mut hook = |g: &Graph, e: ExprId| sin_cos_name(g, &symbols, e);
    optimized_listing(g, outputs, select, &mut hook)
}

/// The elements of a matrix named `{prefix}{row}{col}`, 1-based, row-major.
pub(crate) fn named(m: &[Vec<ExprId>], prefix: &str) -> Vec<(String, ExprId)> {
    let mut out = Vec::new();
    for (r, row) in m.iter().enumerate() {
        for (c, &e) in row.iter().enumerate() {
            out.push((format!("{prefix}{}{}", r + 1, c + 1), e));
        }
    }
    out
}
