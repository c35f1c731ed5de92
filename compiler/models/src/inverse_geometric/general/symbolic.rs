//! `rag`: the general method symbolically, up to a stop point of Appendix 1 ("Symbolic versus
//! numerical calculations"), as a [`ModelListing`] that every emitter writes.
//!
//! Outputs, by stop point:
//! - (A1-4) [`Stop::A4`]: the vectors `X1_1 … X1_9` (A1-5) and `Y1 … Y8` (A1-6) over the
//!   joint variables; the coefficient matrices of A = A0 + AC·C1 + AS·S1 (for a prismatic first
//!   joint, 1, r1, r1²): `A0_i_j`, `AC_i_j`, `AS_i_j`, and A itself, `Aij` (i = 1…14, j = 1…9);
//!   B, `Bij` (j = 1…8). When A has zero or dependent columns (A1-17), also the grouped vector
//!   `X1R_k` and the reduced `ARij`.
//! - (A1-8) [`Stop::A8`]: Y eliminated (A1-7) by b = rank B equations: Z = B(R,C)⁻¹ A(R) is
//!   a numeric linear solve in the middle of the listing (`Z` over the three coefficient
//!   matrices of A), then D = A(rest) − B(rest, C) Z, and E(x1) = E0 + E1 x1 + E2 x1² of (A1-8)
//!   by the half-angle substitution of x1, x2, x3 (C → r, S → r² for a prismatic joint):
//!   `E0_i_j`, `E1_i_j`, `E2_i_j` (j over X2 of (A1-9)).
//!   When D has at most six independent columns (A1-18) (the dependencies found in numbers at
//!   the sample points, D computed there from A and B, and kept when the basis and the multiples
//!   are the same at every point: module [`reduced`](super::reduced)), also the grouped vector
//!   `XRb` (over X1, its first element 1) and C(x1) = C0 + C1 x1 + C2 x1², `Ck_i_j`: a rows of D,
//!   its basis columns, the half-angle form of x1; C(x1) XR = 0 and det C = 0 gives x1.
//! - (A1-13) [`Stop::A13`]: Σ = [E 0; 0 E] too, `SIGk_r_c` for its entries that are not zero;
//!   not in the (A1-18) case, where Σ is not needed (and det Σ ≡ 0).
//! - (A1-15) [`Stop::A15`]: in the (A1-18) case, the outputs of (A1-8) and the coefficients
//!   `DETk` of det C(x1) = Σ DETk x1^k, expanded by minors (module
//!   [`determinant`](super::determinant)). Otherwise refused as a listing: det Σ is the
//!   determinant of a 12×12 matrix of quadratics in x1, far too large to expand symbolically,
//!   and a listing has no numeric determinant (its one numeric step is a linear solve). At a
//!   pose with numeric parameters, [`characteristic`](super::characteristic) computes the
//!   polynomial, factorised (`robotc eval --model rag --stop 15`).
//!
//! The starting equation is (A1-16d), or when the fourth joint is prismatic the first of
//! (A1-16e, f, a, b, c) whose fourth joint is revolute. The coefficients of A and B are found by
//! evaluating the 14 equations (A1-3) at three values of each variable (θ = 0, π/2, π; r = 0,
//! 1, −1): exact, since the sides are linear in each joint's (1, C, S) (or (1, r, r²)). The
//! dependencies of A's columns are found at random values of the symbols and kept when the same
//! multiples hold at two more random points (to 1e-12).

use std::collections::HashMap;

use nalgebra::DMatrix;
use robotc_symbolic::{ExprId, Graph, LinearSolve, Node, Rhs, SolveMethod, SymbolId, SymbolKind, evaluate};

use super::super::{Problem, Refusal};
use super::equations::{X1, Y};
use super::numeric::{half_angle, rank};
use super::reduced::Reduced;
use crate::geometric::{Mat4, sin_cos_name};
use crate::listing::{ModelListing, expand, optimized_listing, substitute};
use crate::options::ModelOptions;

/// Where the symbolic computation stops (Appendix 1, "Symbolic versus numerical calculations").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stop {
    /// A X1 = B Y (A1-4).
    A4,
    /// E X2 = 0 (A1-8).
    A8,
    /// Σ (A1-13).
    A13,
    /// det Σ = 0 (A1-15).
    A15,
}

impl Stop {
    /// `4`, `8`, `13`, `15` as given on the command line (the equation number).
    pub fn parse(text: &str) -> Result<Stop, String> {
        match text.trim().trim_start_matches("A1-") {
            "4" => Ok(Stop::A4),
            "8" => Ok(Stop::A8),
            "13" => Ok(Stop::A13),
            "15" => Ok(Stop::A15),
            other => Err(format!("`{other}`: the stop points are (A1-4), (A1-8), (A1-13), (A1-15): 4, 8, 13, 15")),
        }
    }
}

/// The symbolic general method of `problem` up to `stop` (module docs). The options' angle
/// sums do not apply: A reads θ1 alone, and X1, Y are the products of (A1-5), (A1-6).
#[allow(clippy::needless_range_loop)] // the matrices of (A1-4)–(A1-13) by their indices
pub fn general_listing(problem: &Problem, stop: Stop, _options: &ModelOptions) -> Result<ModelListing, Refusal> {
    super::applies(problem)?;
    let n = problem.unknowns.len();
    let first = super::starting_equation(problem).ok_or_else(|| Refusal {
        obstacle: "every joint is prismatic: no starting equation (A1-16) has a revolute fourth joint".to_string(),
        hint: None,
    })?;
    let mut g = problem.graph.clone();
    let desired = desired_over_inputs(problem, &mut g);
    let order: Vec<usize> = (0..n).map(|i| (first + i) % n).collect();
    let mut factors: Vec<Mat4> = order.iter().map(|&k| problem.factors[k]).collect();
    let t = if first == 0 {
        desired
    } else {
        let inv = desired.rigid_inverse(&mut g);
        let k = order.iter().position(|&k| k == 0).expect("joint 1");
        factors[k] = inv.mul(&mut g, &factors[k]);
        Mat4::identity(&mut g)
    };
    let sym: Vec<SymbolId> = order.iter().map(|&k| problem.unknowns[k].symbol).collect();
    let prismatic: Vec<bool> = order.iter().map(|&k| problem.unknowns[k].prismatic).collect();
    // (A1-1): F1 F2 F3 F4 = t F6⁻¹ F5⁻¹, columns a and P (q4 = 0: they do not read it); each
    // side at the nodes of its variables, the factors substituted before they are multiplied
    let zero = g.int(0);
    let left = |g: &mut Graph, subs: &[(SymbolId, ExprId)]| {
        let mut subs = subs.to_vec();
        subs.push((sym[3], zero));
        let mut m = substituted(g, &factors[0], &subs);
        for f in &factors[1..4] {
            let f = substituted(g, f, &subs);
            m = m.mul(g, &f);
        }
        fourteen(g, &m.m.iter().flatten().copied().collect::<Vec<_>>())
    };
    let right = |g: &mut Graph, subs: &[(SymbolId, ExprId)]| {
        let i6 = substituted(g, &factors[5], subs).rigid_inverse(g);
        let i5 = substituted(g, &factors[4], subs).rigid_inverse(g);
        let m = t.mul(g, &i6).mul(g, &i5);
        fourteen(g, &m.m.iter().flatten().copied().collect::<Vec<_>>())
    };
    // the coefficients on (1, C, S)^3 of the left side, (1, C, S)^2 of the right side
    let cl = coefficients(&mut g, &left, &[(sym[0], prismatic[0]), (sym[1], prismatic[1]), (sym[2], prismatic[2])]);
    let cr = coefficients(&mut g, &right, &[(sym[4], prismatic[4]), (sym[5], prismatic[5])]);
    let basis_of = |g: &mut Graph, k: usize| -> [ExprId; 3] {
        let q = g.sym(sym[k]);
        if prismatic[k] { [g.int(1), q, g.pow(q, 2)] } else { [g.int(1), g.cos(q), g.sin(q)] }
    };
    // A parts (14×9 each) and B (14×8)
    let mut a_parts: [Vec<Vec<ExprId>>; 3] = std::array::from_fn(|_| vec![vec![zero; 9]; 14]);
    for (i, part) in a_parts.iter_mut().enumerate() {
        for (e, row) in part.iter_mut().enumerate() {
            for (col, &(j, k)) in X1.iter().enumerate() {
                row[col] = cl[(i * 3 + j) * 3 + k][e];
            }
        }
    }
    for e in 0..14 {
        a_parts[0][e][8] = g.sub(a_parts[0][e][8], cr[0][e]);
        a_parts[0][e][8] = expand(&mut g, a_parts[0][e][8]);
    }
    let b: Vec<Vec<ExprId>> = (0..14).map(|e| Y.iter().map(|&(i, j)| cr[i * 3 + j][e]).collect()).collect();
    let b1 = basis_of(&mut g, 0);
    let (b2, b3, b5, b6) = (basis_of(&mut g, 1), basis_of(&mut g, 2), basis_of(&mut g, 4), basis_of(&mut g, 5));
    let mut outputs: Vec<(String, ExprId)> = Vec::new();
    let x1: Vec<ExprId> = X1.iter().map(|&(i, j)| g.mul2(b2[i], b3[j])).collect();
    for (k, &e) in x1.iter().enumerate() {
        outputs.push((format!("X1_{}", k + 1), e));
    }
    for (k, &(i, j)) in Y.iter().enumerate() {
        let e = g.mul2(b5[i], b6[j]);
        outputs.push((format!("Y{}", k + 1), e));
    }
    for (i, tag) in ["A0", "AC", "AS"].iter().enumerate() {
        for e in 0..14 {
            for col in 0..9 {
                outputs.push((format!("{tag}_{}_{}", e + 1, col + 1), a_parts[i][e][col]));
            }
        }
    }
    let mut a_full = vec![vec![zero; 9]; 14];
    for e in 0..14 {
        for col in 0..9 {
            let terms: Vec<ExprId> = (0..3).map(|i| g.mul2(a_parts[i][e][col], b1[i])).collect();
            a_full[e][col] = g.add(&terms);
            outputs.push((format!("A{}{}", e + 1, col + 1), a_full[e][col]));
        }
    }
    for (e, row) in b.iter().enumerate() {
        for (col, &v) in row.iter().enumerate() {
            outputs.push((format!("B{}{}", e + 1, col + 1), v));
        }
    }
    let numeric = Sampler::new(problem, &g);
    if let Some(groups) = column_groups(&g, &a_parts, &numeric) {
        // (A1-17): A X1 = AR X1R
        for (k, group) in groups.iter().enumerate() {
            let terms: Vec<ExprId> = group
                .iter()
                .map(|&(col, p)| {
                    let c = g.float(p);
                    g.mul2(c, x1[col])
                })
                .collect();
            let e = g.add(&terms);
            outputs.push((format!("X1R_{}", k + 1), e));
            for (e_row, row) in a_full.iter().enumerate() {
                outputs.push((format!("AR{}{}", e_row + 1, k + 1), row[group[0].0]));
            }
        }
    }
    let mut hook = |g: &Graph, e| sin_cos_name(g, &problem.symbols, e);
    if stop == Stop::A4 {
        return Ok(optimized_listing(g, outputs, &["*"], &mut hook));
    }
    // (A1-7): Y eliminated by b rows R of B restricted to b independent columns C
    let (rows, cols) = numeric.pivots(&g, &b);
    let rest: Vec<usize> = (0..14).filter(|e| !rows.contains(e)).collect();
    let nb = rows.len();
    let z: Vec<Vec<String>> = (0..nb).map(|r| (0..27).map(|c| format!("Z{}_{}", r + 1, c + 1)).collect()).collect();
    let solve = LinearSolve {
        method: SolveMethod::Lu,
        a: rows.iter().map(|&e| cols.iter().map(|&c| format!("B{}{}", e + 1, c + 1)).collect()).collect(),
        b: Rhs::Matrix(
            rows.iter()
                .map(|&e| {
                    ["A0", "AC", "AS"]
                        .iter()
                        .flat_map(|tag| (0..9).map(move |c| format!("{tag}_{}_{}", e + 1, c + 1)))
                        .collect()
                })
                .collect(),
        ),
        negate: false,
        x: z.clone(),
        then: None,
    };
    let zs: Vec<Vec<ExprId>> =
        z.iter().map(|row| row.iter().map(|name| g.var(name, SymbolKind::GENERIC)).collect()).collect();
    // D_i = A_i(rest) − B(rest, C) Z_i
    let d: [Vec<Vec<ExprId>>; 3] = std::array::from_fn(|i| {
        rest.iter()
            .map(|&e| {
                (0..9)
                    .map(|col| {
                        let mut terms = vec![a_parts[i][e][col]];
                        for (r, &c) in cols.iter().enumerate() {
                            let m = g.mul2(b[e][c], zs[r][9 * i + col]);
                            terms.push(g.neg(m));
                        }
                        g.add(&terms)
                    })
                    .collect()
            })
            .collect()
    });
    let t2 = super::numeric::x1_of_x2((prismatic[1], prismatic[2]));
    let h: [[f64; 3]; 3] = std::array::from_fn(|i| half_angle(prismatic[0], i));
    let m = rest.len();
    let mut e_mats = vec![vec![vec![zero; 9]; m]; 3];
    for (k, ek) in e_mats.iter_mut().enumerate() {
        for (row, erow) in ek.iter_mut().enumerate() {
            for (col2, cell) in erow.iter_mut().enumerate() {
                let mut terms = Vec::new();
                for (i, hi) in h.iter().enumerate() {
                    for col in 0..9 {
                        let c = hi[2 - k] * t2[(col, col2)];
                        if c != 0.0 {
                            let cc = g.float(c);
                            terms.push(g.mul2(cc, d[i][row][col]));
                        }
                    }
                }
                *cell = g.add(&terms);
            }
        }
    }
    let mut after: Vec<(String, ExprId)> = Vec::new();
    // (A1-18): D with at most six independent columns, C(x1) XR = 0 instead of Σ
    let eighteen = numeric.reduced(&g, &a_parts, &b, (&rows, &cols, &rest)).and_then(|r| {
        let square = r.square(prismatic[0])?;
        Some((r, square))
    });
    if stop == Stop::A15 && eighteen.is_none() {
        return Err(Refusal {
            obstacle: "det Σ (A1-15) is the determinant of a 12×12 matrix whose entries are quadratic in x1: \
                       too large to expand symbolically (D has more than six independent columns, so the \
                       square system of (A1-18) does not apply), and a listing has no numeric determinant"
                .to_string(),
            hint: Some(
                "the polynomial at a pose, for numeric geometric parameters (give the symbolic ones in the \
                 values): `robotc eval --model rag --stop 15 --values POSE.json`; Σ itself: `--stop 13`"
                    .to_string(),
            ),
        });
    }
    let mut c_entries: Vec<Vec<[ExprId; 3]>> = Vec::new();
    if let Some((r, square)) = &eighteen {
        c_entries = vec![vec![[zero; 3]; r.basis.len()]; square.rows.len()];
        for (bi, row) in r.grouping.row_iter().enumerate() {
            let terms: Vec<ExprId> = row
                .iter()
                .enumerate()
                .filter(|(_, p)| p.abs() > 1e-12)
                .map(|(j, &p)| {
                    let c = g.float(p);
                    g.mul2(c, x1[j])
                })
                .collect();
            let e = g.add(&terms);
            after.push((format!("XR{}", bi + 1), e));
        }
        for k in 0..3 {
            for (ri, &row) in square.rows.iter().enumerate() {
                for (bi, &col) in r.basis.iter().enumerate() {
                    // C_k = Σ_i h_i[2 − k] D_i (the half-angle form of x1, (A1-8))
                    let terms: Vec<ExprId> = (0..3)
                        .filter(|&i| h[i][2 - k] != 0.0)
                        .map(|i| {
                            let c = g.float(h[i][2 - k]);
                            g.mul2(c, d[i][row][col])
                        })
                        .collect();
                    let e = g.add(&terms);
                    c_entries[ri][bi][k] = e;
                    after.push((format!("C{k}_{}_{}", ri + 1, bi + 1), e));
                }
            }
        }
    }
    for (k, ek) in e_mats.iter().enumerate() {
        for (row, erow) in ek.iter().enumerate() {
            for (col, &v) in erow.iter().enumerate() {
                after.push((format!("E{k}_{}_{}", row + 1, col + 1), v));
            }
        }
    }
    if stop == Stop::A13 && eighteen.is_none() {
        for (k, ek) in e_mats.iter().enumerate() {
            for (row, erow) in ek.iter().enumerate() {
                for (col, &v) in erow.iter().enumerate() {
                    if g.as_num(v).is_some_and(|x| x.is_zero()) {
                        continue;
                    }
                    // Σ = [E 0; 0 E] (A1-13)
                    after.push((format!("SIG{k}_{}_{}", row + 1, col + 1), v));
                    after.push((format!("SIG{k}_{}_{}", row + m + 1, col + 4), v));
                }
            }
        }
    }
    if stop == Stop::A15 {
        // det C(x1) = Σ DETk x1^k, the polynomial equation of the first joint (A1-18)
        for (k, e) in super::determinant::determinant(&mut g, &c_entries).into_iter().enumerate() {
            after.push((format!("DET{k}"), e));
        }
    }
    outputs.extend(after);
    Ok(optimized_listing(g, outputs, &["*"], &mut hook).with_solve_in_the_middle(solve))
}

/// `desired` with the preamble's `U0rs` replaced by their expressions over `SX … PZ`.
fn desired_over_inputs(problem: &Problem, g: &mut Graph) -> Mat4 {
    let map: HashMap<SymbolId, ExprId> = problem.preamble.iter().map(|n| (n.symbol, n.expr)).collect();
    let ids: Vec<ExprId> = problem.desired.m.iter().flatten().copied().collect();
    let out = substitute(g, &ids, |g, e| match g.node(e) {
        Node::Sym(s) => map.get(s).copied(),
        _ => None,
    });
    Mat4 { m: std::array::from_fn(|r| std::array::from_fn(|s| out[r * 4 + s])) }
}

/// `exprs` with each symbol of `subs` replaced by its value.
fn at(g: &mut Graph, exprs: &[ExprId], subs: &[(SymbolId, ExprId)]) -> Vec<ExprId> {
    substitute(g, exprs, |g, e| match g.node(e) {
        Node::Sym(s) => subs.iter().find(|(x, _)| x == s).map(|(_, v)| *v),
        _ => None,
    })
}

/// `m` with each symbol of `subs` replaced by its value.
fn substituted(g: &mut Graph, m: &Mat4, subs: &[(SymbolId, ExprId)]) -> Mat4 {
    let v = at(g, &m.m.iter().flatten().copied().collect::<Vec<_>>(), subs);
    Mat4 { m: std::array::from_fn(|r| std::array::from_fn(|s| v[r * 4 + s])) }
}

/// The 14 quantities of (A1-3) of a side (its 12 elements, row by row).
fn fourteen(g: &mut Graph, m: &[ExprId]) -> Vec<ExprId> {
    let a = [m[2], m[6], m[10]];
    let p = [m[3], m[7], m[11]];
    let dot = |g: &mut Graph, u: &[ExprId; 3], v: &[ExprId; 3]| {
        let t: Vec<ExprId> = (0..3).map(|k| g.mul2(u[k], v[k])).collect();
        g.add(&t)
    };
    let ap = dot(g, &a, &p);
    let pp = dot(g, &p, &p);
    let cross: Vec<ExprId> = (0..3)
        .map(|k| {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let x = g.mul2(a[i], p[j]);
            let y = g.mul2(a[j], p[i]);
            g.sub(x, y)
        })
        .collect();
    let two = g.int(2);
    let f: Vec<ExprId> = (0..3)
        .map(|k| {
            let x = g.mul2(a[k], pp);
            let y = g.mul(&[two, p[k], ap]);
            g.sub(x, y)
        })
        .collect();
    a.into_iter().chain(p).chain([ap, pp]).chain(cross).chain(f).collect()
}

/// A side of (A1-1) as its 14 quantities (A1-3), at values of its variables.
type Side<'a> = dyn Fn(&mut Graph, &[(SymbolId, ExprId)]) -> Vec<ExprId> + 'a;

/// The value expressions of a joint's interpolation nodes: θ = 0, π/2, π; r = 0, 1, −1.
fn node_values(g: &mut Graph, prismatic: bool) -> [ExprId; 3] {
    if prismatic { [g.int(0), g.int(1), g.int(-1)] } else { [g.int(0), g.pi_times(1, 2), g.pi()] }
}

/// The coefficients on the products of the variables' bases (1, C, S) (or (1, r, r²)) of each
/// of `exprs`: entry `((i·3 + j)·3 + k)` (for three variables; `i·3 + j` for two) holds the 14
/// coefficients of basis i of the first variable, j of the second, k of the third.
#[allow(clippy::needless_range_loop)] // the grid of nodes by its strides
fn coefficients(g: &mut Graph, side: &Side, vars: &[(SymbolId, bool)]) -> Vec<Vec<ExprId>> {
    let nv = vars.len();
    let count = 3usize.pow(nv as u32);
    let nodes: Vec<[ExprId; 3]> = vars.iter().map(|&(_, p)| node_values(g, p)).collect();
    // values at every node of the grid
    let mut grid: Vec<Vec<ExprId>> = (0..count)
        .map(|idx| {
            let subs: Vec<(SymbolId, ExprId)> =
                (0..nv).map(|v| (vars[v].0, nodes[v][(idx / 3usize.pow((nv - 1 - v) as u32)) % 3])).collect();
            side(g, &subs).into_iter().map(|e| expand(g, e)).collect()
        })
        .collect();
    let width = grid[0].len();
    // interpolate along each axis
    for v in 0..nv {
        let stride = 3usize.pow((nv - 1 - v) as u32);
        for idx in 0..count {
            if !(idx / stride).is_multiple_of(3) {
                continue;
            }
            for e in 0..width {
                let f = [grid[idx][e], grid[idx + stride][e], grid[idx + 2 * stride][e]];
                let c = interpolate(g, vars[v].1, f);
                for (k, ck) in c.into_iter().enumerate() {
                    grid[idx + k * stride][e] = ck;
                }
            }
        }
    }
    for row in grid.iter_mut() {
        for e in row.iter_mut() {
            *e = expand(g, *e);
        }
    }
    grid
}

/// (1, C, S) or (1, r, r²) coefficients from the values at the nodes (the numeric
/// `equations::interpolate`, in expressions).
fn interpolate(g: &mut Graph, prismatic: bool, f: [ExprId; 3]) -> [ExprId; 3] {
    let half = g.rat(1, 2);
    if prismatic {
        let d = g.sub(f[1], f[2]);
        let b = g.mul2(half, d);
        let s = g.add2(f[1], f[2]);
        let hs = g.mul2(half, s);
        let c = g.sub(hs, f[0]);
        [f[0], b, c]
    } else {
        let s = g.add2(f[0], f[2]);
        let one = g.mul2(half, s);
        let d = g.sub(f[0], f[2]);
        let c = g.mul2(half, d);
        let sn = g.sub(f[1], one);
        [one, c, sn]
    }
}

/// Random numeric values of the symbols of a listing: the parameters without a value, the joint
/// variables, and a pose U0 (a valid rigid transform) for `SX … PZ`.
struct Sampler {
    points: Vec<HashMap<SymbolId, f64>>,
}

impl Sampler {
    fn new(problem: &Problem, g: &Graph) -> Sampler {
        let mut state: u64 = 0x2545_F491_4F6C_DD1D;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        };
        let points = (0..3)
            .map(|_| {
                let mut values: HashMap<SymbolId, f64> = HashMap::new();
                for info in g.symbols() {
                    let s = g.symbol_by_name(&info.name).expect("declared");
                    if info.value.is_none() {
                        values.insert(s, 1.3 * next());
                    }
                }
                let q: Vec<f64> = problem.unknowns.iter().map(|_| 3.0 * next()).collect();
                let lookup = |name: &str| values.get(&g.symbol_by_name(name)?).copied();
                if let Ok(u0) = problem.u0_at(&q, &lookup) {
                    for (r, row) in super::super::problem::POSE_INPUTS.iter().enumerate() {
                        for (c, name) in row.iter().enumerate() {
                            if let Some(s) = g.symbol_by_name(name) {
                                values.insert(s, u0[r][c]);
                            }
                        }
                    }
                }
                values
            })
            .collect();
        Sampler { points }
    }

    /// The grouping of the columns of D = A(rest) − B(rest, C) B(R, C)⁻¹ A(R) (A1-7), (A1-17)
    /// at the sample points (`None` when its columns are independent, or when the basis or the
    /// multiples are not the same at every point: they are then not constants). D is computed in numbers from A and B at each point: its
    /// symbolic entries read the solve's Z.
    fn reduced(
        &self,
        g: &Graph,
        a: &[Vec<Vec<ExprId>>; 3],
        b: &[Vec<ExprId>],
        (rows, cols, rest): (&[usize], &[usize], &[usize]),
    ) -> Option<Reduced> {
        let at = |k: usize| -> Option<Reduced> {
            let bm = self.matrix(g, b, k);
            let pivot = DMatrix::from_fn(rows.len(), cols.len(), |r, c| bm[(rows[r], cols[c])]);
            let lu = pivot.lu();
            let d: [DMatrix<f64>; 3] = std::array::from_fn(|i| {
                let am = self.matrix(g, &a[i], k);
                let ar = DMatrix::from_fn(rows.len(), 9, |r, c| am[(rows[r], c)]);
                let z = lu.solve(&ar).unwrap_or_else(|| DMatrix::from_element(rows.len(), 9, f64::NAN));
                let brest = DMatrix::from_fn(rest.len(), cols.len(), |r, c| bm[(rest[r], cols[c])]);
                DMatrix::from_fn(rest.len(), 9, |r, c| am[(rest[r], c)]) - brest * z
            });
            if d.iter().any(|m| m.iter().any(|v| !v.is_finite())) {
                return None;
            }
            Reduced::of(&d)
        };
        let first = at(0)?;
        let same = |r: Reduced| r.basis == first.basis && (&r.grouping - &first.grouping).amax() <= 1e-9;
        (1..self.points.len()).all(|k| at(k).is_some_and(same)).then_some(first)
    }

    /// `m` (rows of expressions) at sample point `k`.
    fn matrix(&self, g: &Graph, m: &[Vec<ExprId>], k: usize) -> DMatrix<f64> {
        let ids: Vec<ExprId> = m.iter().flatten().copied().collect();
        let point = &self.points[k];
        let v = evaluate(g, &ids, &|s| point.get(&s).copied().or(g.symbol_info(s).value))
            .unwrap_or_else(|_| vec![f64::NAN; ids.len()]);
        DMatrix::from_row_slice(m.len(), m[0].len(), &v)
    }

    /// Rows R and columns C of `b` with B(R, C) invertible, |R| = |C| = rank B (at the first
    /// point, by complete pivoting).
    fn pivots(&self, g: &Graph, b: &[Vec<ExprId>]) -> (Vec<usize>, Vec<usize>) {
        let mut m = self.matrix(g, b, 0);
        let r = rank(&m);
        let (mut rows, mut cols) = (Vec::new(), Vec::new());
        for _ in 0..r {
            let mut best = (0, 0, 0.0);
            for i in 0..m.nrows() {
                for j in 0..m.ncols() {
                    if !rows.contains(&i) && !cols.contains(&j) && m[(i, j)].abs() > best.2 {
                        best = (i, j, m[(i, j)].abs());
                    }
                }
            }
            let (pi, pj, _) = best;
            rows.push(pi);
            cols.push(pj);
            let pivot_row = m.row(pi).into_owned();
            for i in 0..m.nrows() {
                if i != pi {
                    let f = m[(i, pj)] / m[(pi, pj)];
                    let mut row = m.row_mut(i);
                    row -= &pivot_row * f;
                }
            }
        }
        (rows, cols)
    }
}

/// The groups of (A1-17) when A has zero or dependent columns: for each independent column i,
/// the columns (i, 1), (j, p), … with A(:, j) = p A(:, i) (zero columns are in no group);
/// `None` when the columns are independent.
fn column_groups(g: &Graph, a: &[Vec<Vec<ExprId>>; 3], s: &Sampler) -> Option<Vec<Vec<(usize, f64)>>> {
    let stacked = |k: usize| -> DMatrix<f64> {
        let mut rows: Vec<Vec<ExprId>> = Vec::new();
        for part in a {
            rows.extend(part.iter().cloned());
        }
        s.matrix(g, &rows, k)
    };
    let m: Vec<DMatrix<f64>> = (0..3).map(stacked).collect();
    if rank(&m[0]) == 9 {
        return None;
    }
    let scale = m[0].amax().max(1e-300);
    let mut groups: Vec<Vec<(usize, f64)>> = Vec::new();
    for j in 0..9 {
        let column = m[0].column(j);
        if column.amax() <= 1e-12 * scale && m[1].column(j).amax() <= 1e-12 * scale {
            continue;
        }
        let mut placed = false;
        for group in groups.iter_mut() {
            let i = group[0].0;
            let ci = m[0].column(i);
            let p = column.dot(&ci) / ci.dot(&ci);
            let same = m.iter().all(|mk| (mk.column(j) - mk.column(i) * p).amax() <= 1e-12 * scale);
            if same {
                group.push((j, p));
                placed = true;
                break;
            }
        }
        if !placed {
            groups.push(vec![(j, 1.0)]);
        }
    }
    (groups.iter().map(Vec::len).sum::<usize>() < 9 || groups.len() < 9).then_some(groups)
}
