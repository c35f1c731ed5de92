//! The inertia matrix A by the composite-link algorithm (guide 3.6.1 (3.96)–(3.103),
//! appendix 2, 5.7.3: `inm`), for serial and tree robots (the equivalent tree of a closed
//! loop).
//!
//! # The algorithm
//!
//! Column j of A is Γ for q̇ = 0, g = 0, q̈ = ej and no wrench (3.96). The links carried by j
//! (j and every link after it on its subtree) move as one rigid body, the generalized link j,
//! whose parameters about Oj, in frame j, are computed once, for j = n … 1 with i = a(j) ≠ 0,
//! P = iPj, S+ = iAj jMS+j, and [x]^ the cross-product matrix (3.97)–(3.100):
//!
//! ```text
//! iJ+i  = iJ+i + iAj jJ+j jAi − ([P]^ [S+]^ + ([P]^ [S+]^)ᵀ) + [P]^ [P]^ᵀ M+j   (3.97)
//! iMS+i = iMS+i + S+ + P M+j                                              (3.98)
//! M+i   = M+i + M+j                                                       (3.99)
//! ```
//!
//! initialized by jJj, jMSj, Mj. Then for every joint j (3.101)–(3.103):
//!
//! ```text
//! jfj = σj [0 0 M+j]ᵀ + σ̄j [−MY+j  MX+j  0]ᵀ
//! jnj = σj [MY+j  −MX+j  0]ᵀ + σ̄j [XZ+j  YZ+j  ZZ+j]ᵀ
//! A(j, j) = σj M+j + σ̄j ZZ+j + IAj
//! for k = j, a(j), … while a(k) ≠ 0, with i = a(k):
//!     ifi = iAk kfk,  ini = iAk knk + iPk × ifi
//!     A(i, j) = σi (ifi)z + σ̄i (ini)z          (i a joint; a fixed frame passes f, n on)
//! ```
//!
//! A(i, j) = 0 when i is not on the path from j to the base. (The guide's (3.103) writes σj
//! in the last line; the row is joint i's, so it is σi, as the Newton–Euler projection (3.55)
//! on axis i requires.)
//!
//! # Names
//!
//! The outputs are the lower triangle `Aij`, i ≥ j (frame numbers, written `Ai_j` when a
//! number has two digits); A is symmetric. Intermediates as appendix A2.3 names them: the
//! generalized link's `XXPj` … `ZZPj`, `MXPj` … `MZPj`, `MPj`; `ASkj` (a(j)Aj jMS+j),
//! `AJrsj` (a(j)Aj jJ+j) and `AJArsj` (a(j)Aj jJ+j jAa(j)).

use std::collections::HashMap;

use robotc_ir::{FrameRole, Robot, Sigma};
use robotc_symbolic::{ExprId, Graph};

use super::{LinkParams, Terms, tree_joints};
use crate::geometric::{FrameId, Mat4, transform};
use crate::kinematic::velocities::{Vec3, cross, named_listing};
use crate::listing::ModelListing;
use crate::lower::SymbolMap;
use crate::options::ModelOptions;

type Mat3 = [Vec3; 3];

/// The parameters of a generalized link: J+ (symmetric, full), MS+, M+.
#[derive(Clone, Copy, Debug)]
struct Composite {
    j: Mat3,
    ms: Vec3,
    m: ExprId,
}

fn mat_mul(g: &mut Graph, a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|r| {
        std::array::from_fn(|s| {
            let ts: Vec<ExprId> = (0..3).map(|k| g.mul2(a[r][k], b[k][s])).collect();
            g.add(&ts)
        })
    })
}

fn rotation(t: &Mat4) -> Mat3 {
    std::array::from_fn(|r| std::array::from_fn(|s| t.m[r][s]))
}

fn transpose(a: &Mat3) -> Mat3 {
    std::array::from_fn(|r| std::array::from_fn(|s| a[s][r]))
}

fn rotate(g: &mut Graph, a: &Mat3, x: &Vec3) -> Vec3 {
    std::array::from_fn(|r| {
        let ts: Vec<ExprId> = (0..3).map(|k| g.mul2(a[r][k], x[k])).collect();
        g.add(&ts)
    })
}

/// The element (r, s) of P Sᵀ + S Pᵀ − 2 (P·S) I, i.e. −([P]^[S]^ + ([P]^[S]^)ᵀ).
fn shift_term(g: &mut Graph, p: &Vec3, s: &Vec3, r: usize, c: usize) -> ExprId {
    let a = g.mul2(p[r], s[c]);
    let b = g.mul2(s[r], p[c]);
    let mut ts = vec![g.neg(a), g.neg(b)];
    if r == c {
        let dot: Vec<ExprId> = (0..3).map(|k| g.mul2(p[k], s[k])).collect();
        let d = g.add(&dot);
        let two = g.int(2);
        ts.push(g.mul2(two, d));
    }
    g.add(&ts)
}

/// The element (r, s) of [P]^[P]^ᵀ = |P|² I − P Pᵀ.
fn square_term(g: &mut Graph, p: &Vec3, r: usize, c: usize) -> ExprId {
    let mut ts = Vec::new();
    if r == c {
        for k in (0..3).filter(|&k| k != r) {
            ts.push(g.mul2(p[k], p[k]));
        }
    } else {
        let x = g.mul2(p[r], p[c]);
        ts.push(g.neg(x));
    }
    g.add(&ts)
}

/// Named expressions: the outputs of a model, or the names of its intermediates.
pub type Named = Vec<(String, ExprId)>;

/// The inertia matrix of `robot` in `g`: the outputs `Aij` (i ≥ j) and the names of the
/// intermediates (module docs).
pub fn inertia_matrix(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, terms: Terms) -> (Named, Named) {
    let tree: Vec<usize> = robot.frames.iter().filter(|f| f.role == FrameRole::Tree).map(|f| f.j).collect();
    let transforms: HashMap<usize, Mat4> = tree.iter().map(|&j| (j, transform(robot, g, j as FrameId))).collect();
    let params: HashMap<usize, LinkParams> =
        tree.iter().map(|&j| (j, LinkParams::of_frame(robot, j, g, symbols, terms))).collect();
    let mut plus: HashMap<usize, Composite> = HashMap::new();
    for &j in &tree {
        let p = &params[&j];
        let [xx, xy, xz, yy, yz, zz] = p.inertia;
        plus.insert(j, Composite { j: [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], ms: p.ms, m: p.mass });
    }
    let mut names: Vec<(String, ExprId)> = Vec::new();
    // (3.97)–(3.100), j = n … 1
    for &j in tree.iter().rev() {
        let c = plus[&j];
        let name_composite = |names: &mut Vec<(String, ExprId)>| {
            for (n, (r, s)) in
                ["XX", "XY", "XZ", "YY", "YZ", "ZZ"].iter().zip([(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)])
            {
                names.push((format!("{n}P{j}"), c.j[r][s]));
            }
            for (n, &e) in ["MX", "MY", "MZ"].iter().zip(&c.ms) {
                names.push((format!("{n}P{j}"), e));
            }
            names.push((format!("MP{j}"), c.m));
        };
        name_composite(&mut names);
        let i = robot.frame(j).expect("frame").ant;
        if i == 0 {
            continue;
        }
        let t = &transforms[&j];
        let a = rotation(t);
        let p: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
        let s_plus = rotate(g, &a, &c.ms);
        let aj = mat_mul(g, &a, &c.j);
        let aja = mat_mul(g, &aj, &transpose(&a));
        for k in 0..3 {
            names.push((format!("AS{}{j}", k + 1), s_plus[k]));
            for s in 0..3 {
                names.push((format!("AJ{}{}{j}", k + 1, s + 1), aj[k][s]));
                names.push((format!("AJA{}{}{j}", k + 1, s + 1), aja[k][s]));
            }
        }
        let mut parent = plus[&i];
        for (r, s) in [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)] {
            let shift = shift_term(g, &p, &s_plus, r, s);
            let sq = square_term(g, &p, r, s);
            let sqm = g.mul2(sq, c.m);
            let e = g.add(&[parent.j[r][s], aja[r][s], shift, sqm]);
            parent.j[r][s] = e;
            parent.j[s][r] = e;
        }
        for k in 0..3 {
            let pm = g.mul2(p[k], c.m);
            parent.ms[k] = g.add(&[parent.ms[k], s_plus[k], pm]);
        }
        parent.m = g.add2(parent.m, c.m);
        plus.insert(i, parent);
    }
    // (3.101)–(3.103)
    let joints = tree_joints(robot);
    let label = |i: usize, j: usize| if i < 10 && j < 10 { format!("A{i}{j}") } else { format!("A{i}_{j}") };
    let mut outputs = Vec::new();
    let zero = g.int(0);
    let mut column: HashMap<(usize, usize), ExprId> = HashMap::new();
    for &(j, prismatic) in &joints {
        let c = plus[&j];
        let ia = params[&j].ia;
        let (mut f, mut n): (Vec3, Vec3) = if prismatic {
            let mx = g.neg(c.ms[0]);
            ([zero, zero, c.m], [c.ms[1], mx, zero])
        } else {
            let my = g.neg(c.ms[1]);
            ([my, c.ms[0], zero], [c.j[0][2], c.j[1][2], c.j[2][2]])
        };
        let diag = if prismatic { c.m } else { c.j[2][2] };
        column.insert((j, j), g.add2(diag, ia));
        let mut k = j;
        loop {
            let i = robot.frame(k).expect("frame").ant;
            if i == 0 {
                break;
            }
            let t = &transforms[&k];
            let a = rotation(t);
            let p: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
            let fi = rotate(g, &a, &f);
            let an = rotate(g, &a, &n);
            let pxf = cross(g, &p, &fi);
            let ni: Vec3 = std::array::from_fn(|r| g.add2(an[r], pxf[r]));
            let frame = robot.frame(i).expect("frame");
            if frame.joint.is_some() {
                let e = if frame.sigma == Sigma::Prismatic { fi[2] } else { ni[2] };
                column.insert((i, j), e);
            }
            (f, n, k) = (fi, ni, i);
        }
    }
    for (a, &(i, _)) in joints.iter().enumerate() {
        for &(j, _) in &joints[..=a] {
            outputs.push((label(i, j), column.get(&(i, j)).or(column.get(&(j, i))).copied().unwrap_or(zero)));
        }
    }
    (outputs, names)
}

/// The `inm` model (5.7.3): the lower triangle `Aij` (i ≥ j) of the inertia matrix of the
/// equivalent tree, rotor inertias IAj on the diagonal unless `terms` leaves them out.
pub fn inertia_matrix_model(robot: &Robot, terms: Terms, select: &[&str], options: &ModelOptions) -> ModelListing {
    let _ = options;
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let (outputs, names) = inertia_matrix(robot, &mut g, &symbols, terms);
    named_listing(g, &symbols, names, outputs, select)
}
