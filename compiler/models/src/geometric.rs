//! The direct geometric model (SYMORO+ guide 1.3–1.6, 2.2, 5.5.1, 5.5.2, 5.5.5).
//!
//! - [`transform`]: a(j)Tj by (1.3) (six parameters γ, b, α, d, θ, r; (1.1) is the case
//!   γ = b = 0, which the simplifying constructors reduce to exactly);
//! - [`inverse_transform`]: jTa(j) by the closed form (1.4) (= (1.2) when γ = b = 0);
//! - [`transform_between`]: iTj for any two frames by (1.9), along the path i → common
//!   ancestor → j: inverses going towards the base, direct transforms going away from it.
//!   Frame −1 is the world frame f, with −1T0 = Z = fT0 (guide 2.2.1, (2.2); 5.5.1 "frame −1
//!   indicates the general reference frame"). Cut frames k (a(k) = i) and closure frames k+B
//!   (a(k+B) = j) are ordinary frames here;
//! - [`transformation_matrix`]: the `trm` model (5.5.1), outputs in expanded form;
//! - [`fast_geometric_model`]: the `fgm` model (2.2.3, 5.5.2), intermediate matrices;
//! - [`u_matrices`]: the matrices Uk of Paul's method (5.5.5, 5.5.6), the `mpi` model.
//!
//! # Names
//!
//! - The (r, s) element of iTj is `TiTjrs` (guide 5.5.2: "The (r,s) element of the matrix
//!   T[i,j] is denoted as TiTjrs"), r, s 1-based, r ≤ 3 (the last row is 0 0 0 1 and is not
//!   output). The guide writes no name for frame −1; a `-` is not valid in the identifiers of
//!   the generated C / Matlab / Fortran code, so frame −1 is written `m1`: `Tm1T6` (see
//!   [`matrix_name`]).
//! - `Sj = sin(qj)`, `Cj = cos(qj)` for the joint variable of frame j (the guide's C(.), S(.)
//!   of (1.1)).
//! - The fast model computes iTj from the end, T ← (factor)·T, as SYMORO+ does, and names
//!   each partial product by the frames it goes between: for the chain 0T1 1T2 … 5T6 the
//!   partial products are T5T6, T4T6, …, T1T6 and the result T0T6; going towards the base
//!   (the inverse factor xTa(x)) the partial product is xTj. The elements of a partial
//!   product that are not trivial (a constant, a symbol, −symbol) are named `TxTjrs` like the
//!   outputs.
//! - Uk: `Uk` with elements `Ukrs` (5.5.5 names the matrices Uk; the guide shows no element
//!   names, this follows the TiTjrs pattern).

use std::collections::HashMap;

use robotc_ir::{FrameRole, Robot};
use robotc_symbolic::{ExprId, Graph, Node, OpCount, SymbolKind, contract_trig, contract_trig_sum, count_ops_tree};

use crate::listing::{ModelListing, expand, expand_mul, optimized_listing, substitute};
use crate::lower::{SymbolMap, lower_expr};
use crate::options::{AngleSums, ModelOptions};

/// A frame number: 0 the base, 1 … n + 2B the frames of the robot, −1 the world frame.
pub type FrameId = i64;

/// The world frame f (guide 2.2.1: Z = fT0 "will be denoted also as −1T0").
pub const WORLD: FrameId = -1;

/// A homogeneous transform: the first three rows (the last is 0 0 0 1), as graph ids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Mat4 {
    /// `m[r][s]`, 0-based: rows of [A P].
    pub m: [[ExprId; 4]; 3],
}

impl Mat4 {
    /// The identity.
    pub fn identity(g: &mut Graph) -> Mat4 {
        let (zero, one) = (g.int(0), g.int(1));
        Mat4 { m: std::array::from_fn(|r| std::array::from_fn(|s| if r == s { one } else { zero })) }
    }

    /// The element of row `r`, column `s` (0-based; row 3 is 0 0 0 1, not stored).
    pub fn get(&self, r: usize, s: usize) -> ExprId {
        self.m[r][s]
    }

    /// `self · other` by the plain product (sums of products, not expanded).
    pub fn mul(&self, g: &mut Graph, other: &Mat4) -> Mat4 {
        self.product(g, other, |g, a, b| g.mul2(a, b))
    }

    /// `self · other` with every product distributed over sums (expanded form).
    pub fn mul_expanded(&self, g: &mut Graph, other: &Mat4) -> Mat4 {
        self.product(g, other, expand_mul)
    }

    fn product(&self, g: &mut Graph, o: &Mat4, mut mul: impl FnMut(&mut Graph, ExprId, ExprId) -> ExprId) -> Mat4 {
        let mut m = [[g.int(0); 4]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            for (s, cell) in row.iter_mut().enumerate() {
                let mut terms: Vec<ExprId> = (0..3).map(|k| mul(g, self.m[r][k], o.m[k][s])).collect();
                if s == 3 {
                    terms.push(self.m[r][3]);
                }
                *cell = g.add(&terms);
            }
        }
        Mat4 { m }
    }

    /// Every element with its sums of sine·cosine products contracted (`C2·C3 − S2·S3` →
    /// `cos(t2 + t3)`), the element itself only: its subexpressions are taken as already
    /// contracted.
    pub fn contracted(&self, g: &mut Graph) -> Mat4 {
        Mat4 { m: self.m.map(|row| row.map(|e| contract_trig_sum(g, e))) }
    }

    /// The matrix in the form `sums` asks for: [`Mat4::contracted`] or as it is.
    fn in_form(self, g: &mut Graph, sums: AngleSums) -> Mat4 {
        match sums {
            AngleSums::Contracted => self.contracted(g),
            AngleSums::Expanded => self,
        }
    }

    /// The inverse of a rigid transform: [Aᵀ, −AᵀP].
    pub fn rigid_inverse(&self, g: &mut Graph) -> Mat4 {
        let mut m = [[g.int(0); 4]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            for (s, cell) in row.iter_mut().take(3).enumerate() {
                *cell = self.m[s][r];
            }
            let terms: Vec<ExprId> = (0..3).map(|k| g.mul2(self.m[k][r], self.m[k][3])).collect();
            let sum = g.add(&terms);
            row[3] = g.neg(sum);
        }
        Mat4 { m }
    }

    /// The twelve elements with their SYMORO+ names `{name}rs` (r = 1…3, s = 1…4).
    pub fn named(&self, name: &str) -> Vec<(String, ExprId)> {
        let mut out = Vec::with_capacity(12);
        for r in 0..3 {
            for s in 0..4 {
                out.push((format!("{name}{}{}", r + 1, s + 1), self.m[r][s]));
            }
        }
        out
    }
}

/// How a frame number is written in names: `-1` is `m1`.
pub fn frame_label(i: FrameId) -> String {
    if i < 0 { format!("m{}", -i) } else { i.to_string() }
}

/// The name of iTj: `TiTj` (guide 5.5.2), frame −1 written `m1` (`Tm1T6`).
pub fn matrix_name(i: FrameId, j: FrameId) -> String {
    format!("T{}T{}", frame_label(i), frame_label(j))
}

/// a(j) for any frame: frame 0's antecedent is the world frame −1; `None` for −1.
///
/// # Panics
/// If `j` is not a frame of `robot`.
pub fn antecedent(robot: &Robot, j: FrameId) -> Option<FrameId> {
    match j {
        WORLD => None,
        0 => Some(WORLD),
        _ => Some(frame_of(robot, j).ant as FrameId),
    }
}

fn frame_of(robot: &Robot, j: FrameId) -> &robotc_ir::Frame {
    usize::try_from(j).ok().and_then(|j| robot.frame(j)).unwrap_or_else(|| panic!("no frame {j} in {}", robot.name))
}

/// The frames from `j` to the world frame, `j` first, −1 last.
pub fn path_to_world(robot: &Robot, j: FrameId) -> Vec<FrameId> {
    let mut path = vec![j];
    let mut x = j;
    while let Some(a) = antecedent(robot, x) {
        path.push(a);
        x = a;
    }
    path
}

/// The sines and cosines of the three angles of a frame, lowered.
struct Trig {
    sg: ExprId,
    cg: ExprId,
    sa: ExprId,
    ca: ExprId,
    st: ExprId,
    ct: ExprId,
    b: ExprId,
    d: ExprId,
    r: ExprId,
}

fn trig(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, j: FrameId) -> Trig {
    let f = frame_of(robot, j);
    let [gamma, b, alpha, d, theta, r] = f.params().map(|e| lower_expr(g, e, symbols));
    Trig {
        sg: g.sin(gamma),
        cg: g.cos(gamma),
        sa: g.sin(alpha),
        ca: g.cos(alpha),
        st: g.sin(theta),
        ct: g.cos(theta),
        b,
        d,
        r,
    }
}

/// Z = −1T0 (the rows of `robot.base.z`).
pub fn base_matrix(robot: &Robot, g: &mut Graph, symbols: &SymbolMap) -> Mat4 {
    let z = &robot.base.z;
    Mat4 { m: std::array::from_fn(|r| std::array::from_fn(|s| lower_expr(g, &z[r][s], symbols))) }
}

/// a(j)Tj by (1.3) (frame 0: Z = −1T0).
///
/// iTj = Rot(z,γj) Trans(z,bj) Rot(x,αj) Trans(x,dj) Rot(z,θj) Trans(z,rj).
pub fn transform(robot: &Robot, g: &mut Graph, j: FrameId) -> Mat4 {
    let symbols = SymbolMap::new(robot);
    transform_with(robot, g, &symbols, j)
}

fn transform_with(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, j: FrameId) -> Mat4 {
    if j == 0 {
        return base_matrix(robot, g, symbols);
    }
    let Trig { sg, cg, sa, ca, st, ct, b, d, r } = trig(robot, g, symbols, j);
    let m = |g: &mut Graph, fs: &[ExprId]| g.mul(fs);
    // row 1: CγCθ − SγCαSθ, −CγSθ − SγCαCθ, SγSα, dCγ + rSγSα
    let a = m(g, &[cg, ct]);
    let bb = m(g, &[sg, ca, st]);
    let e11 = g.sub(a, bb);
    let a = m(g, &[cg, st]);
    let bb = m(g, &[sg, ca, ct]);
    let s = g.add2(a, bb);
    let e12 = g.neg(s);
    let e13 = m(g, &[sg, sa]);
    let a = m(g, &[d, cg]);
    let bb = m(g, &[r, sg, sa]);
    let e14 = g.add2(a, bb);
    // row 2: SγCθ + CγCαSθ, −SγSθ + CγCαCθ, −CγSα, dSγ − rCγSα
    let a = m(g, &[sg, ct]);
    let bb = m(g, &[cg, ca, st]);
    let e21 = g.add2(a, bb);
    let a = m(g, &[sg, st]);
    let bb = m(g, &[cg, ca, ct]);
    let e22 = g.sub(bb, a);
    let a = m(g, &[cg, sa]);
    let e23 = g.neg(a);
    let a = m(g, &[d, sg]);
    let bb = m(g, &[r, cg, sa]);
    let e24 = g.sub(a, bb);
    // row 3: SαSθ, SαCθ, Cα, rCα + b
    let e31 = m(g, &[sa, st]);
    let e32 = m(g, &[sa, ct]);
    let a = m(g, &[r, ca]);
    let e34 = g.add2(a, b);
    Mat4 { m: [[e11, e12, e13, e14], [e21, e22, e23, e24], [e31, e32, ca, e34]] }
}

/// jTa(j) by the closed form (1.4): [a(j)Ajᵀ, (−bSαSθ − dCθ, −bSαCθ + dSθ, −bCα − r)]
/// ((1.2) when γ = b = 0). Frame 0: Z⁻¹ = [Rᵀ, −RᵀP] (Z is a rigid transform).
pub fn inverse_transform(robot: &Robot, g: &mut Graph, j: FrameId) -> Mat4 {
    let symbols = SymbolMap::new(robot);
    inverse_transform_with(robot, g, &symbols, j)
}

fn inverse_transform_with(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, j: FrameId) -> Mat4 {
    let t = transform_with(robot, g, symbols, j);
    if j == 0 {
        return t.rigid_inverse(g);
    }
    let Trig { sa, ca, st, ct, b, d, r, .. } = trig(robot, g, symbols, j);
    let x = g.mul(&[b, sa, st]);
    let y = g.mul2(d, ct);
    let s = g.add2(x, y);
    let p1 = g.neg(s);
    let x = g.mul(&[b, sa, ct]);
    let y = g.mul2(d, st);
    let p2 = g.sub(y, x);
    let x = g.mul2(b, ca);
    let s = g.add2(x, r);
    let p3 = g.neg(s);
    let a = t.m;
    Mat4 { m: [[a[0][0], a[1][0], a[2][0], p1], [a[0][1], a[1][1], a[2][1], p2], [a[0][2], a[1][2], a[2][2], p3]] }
}

/// One factor of a product (1.9): a(x)Tx, or xTa(x) when `inverse`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Factor {
    /// The frame x.
    pub frame: FrameId,
    /// xTa(x) (going towards the base) instead of a(x)Tx.
    pub inverse: bool,
}

impl Factor {
    /// The frame the product starting with this factor goes from: x if inverse, else a(x).
    pub fn from(&self, robot: &Robot) -> FrameId {
        if self.inverse { self.frame } else { antecedent(robot, self.frame).expect("frame −1 is never a factor") }
    }
}

/// The factors of iTj in product order (1.9): iTa(i) … (towards the common ancestor k),
/// then kT… a(j)Tj (away from it).
pub fn chain(robot: &Robot, i: FrameId, j: FrameId) -> Vec<Factor> {
    let (pi, pj) = (path_to_world(robot, i), path_to_world(robot, j));
    let k = *pj.iter().find(|x| pi.contains(x)).expect("every path ends at −1");
    let mut out: Vec<Factor> =
        pi.iter().take_while(|&&x| x != k).map(|&x| Factor { frame: x, inverse: true }).collect();
    let up: Vec<FrameId> = pj.iter().take_while(|&&x| x != k).copied().collect();
    out.extend(up.iter().rev().map(|&x| Factor { frame: x, inverse: false }));
    out
}

fn factor_matrix(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, f: Factor) -> Mat4 {
    if f.inverse {
        inverse_transform_with(robot, g, symbols, f.frame)
    } else {
        transform_with(robot, g, symbols, f.frame)
    }
}

/// Whether factor `q` follows `p` in a product (1.9) across a joint axis parallel to the
/// previous one (α = 0): going away from the base, q is a(q)Tq with a(q) = p's frame and
/// α_q = 0; towards it, p is pTa(p) with α_p = 0 and q is a(p)Ta(a(p)). Their product holds
/// Rot(z, θp + θq) (1.3), which contracts to C23, S23.
fn parallel(robot: &Robot, p: Factor, q: Factor) -> bool {
    let alpha_zero = |x: FrameId| x > 0 && frame_of(robot, x).alpha.is_zero();
    match (p.inverse, q.inverse) {
        (false, false) => antecedent(robot, q.frame) == Some(p.frame) && alpha_zero(q.frame),
        (true, true) => antecedent(robot, p.frame) == Some(q.frame) && alpha_zero(p.frame),
        _ => false,
    }
}

/// iTj for any two frames (−1 the world frame) by (1.9), computed from the end:
/// T ← (factor)·T, each step in the form `sums` asks for. Returns the partial products too:
/// `(from, matrix)` for each step, the last one being iTj itself (the identity when i = j).
///
/// With [`AngleSums::Contracted`], a run of factors across parallel axes is one factor: their
/// expanded product with the sines and cosines of the angle sums contracted (the customized
/// form: `C23 = cos(t2 + t3)` for the RX-90's parallel joints 2 and 3).
fn product_from_end(
    robot: &Robot,
    g: &mut Graph,
    symbols: &SymbolMap,
    (i, j): (FrameId, FrameId),
    expanded: bool,
    sums: AngleSums,
) -> (Mat4, Vec<(FrameId, Mat4)>) {
    let factors = chain(robot, i, j);
    let mut partial = Vec::with_capacity(factors.len());
    let mut t: Option<Mat4> = None;
    // the factors after this one that are across parallel axes from it, multiplied out
    let mut run: Option<Mat4> = None;
    for (k, &f) in factors.iter().enumerate().rev() {
        let mut m = factor_matrix(robot, g, symbols, f);
        if let Some(next) = run.take() {
            let product = m.mul_expanded(g, &next);
            m = Mat4 { m: product.m.map(|row| row.map(|e| contract_trig(g, e))) };
        }
        if sums == AngleSums::Contracted && k > 0 && parallel(robot, factors[k - 1], f) {
            run = Some(m);
            continue;
        }
        let next = match t {
            None => m,
            Some(t) if expanded => m.mul_expanded(g, &t).in_form(g, sums),
            Some(t) => m.mul(g, &t).in_form(g, sums),
        };
        partial.push((f.from(robot), next));
        t = Some(next);
    }
    let t = match t {
        Some(t) => t,
        None => Mat4::identity(g),
    };
    (t, partial)
}

/// iTj for any pair of frames (i or j may be −1, the world frame), by (1.9).
pub fn transform_between(robot: &Robot, g: &mut Graph, i: FrameId, j: FrameId) -> Mat4 {
    let symbols = SymbolMap::new(robot);
    product_from_end(robot, g, &symbols, (i, j), false, AngleSums::Expanded).0
}

/// The SYMORO+ name of a sine or cosine of joint variables: `Sj`/`Cj` for sin(qj)/cos(qj),
/// `S23`/`C23` for sin(q2 + q3)/cos(q2 + q3) (the frames concatenated, as the guide writes
/// C23), `S2m3` for sin(q2 − q3) (`m` before a subtracted joint).
pub(crate) fn sin_cos_name(g: &Graph, symbols: &SymbolMap, e: ExprId) -> Option<String> {
    let (prefix, x) = match g.node(e) {
        Node::Sin(x) => ("S", *x),
        Node::Cos(x) => ("C", *x),
        _ => return None,
    };
    let terms: Vec<ExprId> = match g.node(x) {
        Node::Add(ts) => ts.to_vec(),
        _ => vec![x],
    };
    // (subtracted, frame) of each term, added ones first, each group by frame number
    let mut joints: Vec<(bool, usize)> = Vec::with_capacity(terms.len());
    for t in terms {
        let (minus, t) = match g.node(t) {
            Node::Mul(fs) if fs.len() == 2 && g.as_num(fs[0]).is_some_and(|n| n.is_minus_one()) => (true, fs[1]),
            _ => (false, t),
        };
        let Node::Sym(s) = g.node(t) else { return None };
        joints.push((minus, symbols.joint_frame(&g.symbol_info(*s).name)?));
    }
    joints.sort_unstable();
    if joints[0].0 {
        return None;
    }
    let mut name = String::from(prefix);
    for (minus, j) in joints {
        name.push_str(&format!("{}{j}", if minus { "m" } else { "" }));
    }
    Some(name)
}

/// The `trm` model (5.5.1): the matrices iTj of `pairs`, elements `TiTjrs` in expanded form
/// (products distributed), with `Sj = sin(qj)`, `Cj = cos(qj)` (and `S23`, `C23` … when
/// `options` contracts sums of angles) as the only intermediates. `select` keeps the outputs
/// named exactly or by prefix (`T0T6*`, `*`).
pub fn transformation_matrix(
    robot: &Robot,
    pairs: &[(FrameId, FrameId)],
    select: &[&str],
    options: &ModelOptions,
) -> ModelListing {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let mut outputs = Vec::new();
    for &(i, j) in pairs {
        let (t, _) = product_from_end(robot, &mut g, &symbols, (i, j), true, options.angle_sums);
        for (name, e) in t.named(&matrix_name(i, j)) {
            if select.iter().any(|p| robotc_symbolic::optimize::matches(p, &name)) {
                let mut e = expand(&mut g, e);
                if options.angle_sums == AngleSums::Contracted {
                    e = contract_trig(&mut g, e);
                }
                outputs.push((name, e));
            }
        }
    }
    let roots: Vec<ExprId> = outputs.iter().map(|(_, e)| *e).collect();
    let before = count_ops_tree(&g, &roots);
    // Sj, Cj: in the order of first use (ascending ids are a topological order)
    let mut sc: Vec<(String, ExprId)> = Vec::new();
    let mut sc_ids: HashMap<ExprId, ExprId> = HashMap::new();
    let replaced = substitute(&mut g, &roots, |g, e| {
        if let Some(v) = sc_ids.get(&e) {
            return Some(*v);
        }
        let name = sin_cos_name(g, &symbols, e)?;
        let s = g.symbol(&name, SymbolKind::INTERMEDIATE);
        let v = g.sym(s);
        sc.push((name, e));
        sc_ids.insert(e, v);
        Some(v)
    });
    sc.sort_by_key(|(_, e)| *e);
    let mut assignments: Vec<robotc_symbolic::Assignment> = sc
        .iter()
        .map(|(name, e)| robotc_symbolic::Assignment { name: name.clone(), symbol: g.symbol_by_name(name), expr: *e })
        .collect();
    let intermediates = assignments.len();
    for ((name, _), e) in outputs.iter().zip(replaced) {
        assignments.push(robotc_symbolic::Assignment { name: name.clone(), symbol: None, expr: e });
    }
    let after = assignments.iter().fold(OpCount::default(), |acc, a| acc + count_ops_tree(&g, &[a.expr]));
    ModelListing { graph: g, outputs, assignments, intermediates, before, after, solve: None }
}

/// The fast geometric model (2.2.3, 5.5.2, the `fgm` model): iTj of `pairs` computed from
/// the end with intermediate matrices, through [`optimize`] with a naming hook: `Sj`, `Cj`
/// for the sines and cosines of the joint variables, `TxTjrs` for the elements of the
/// partial products (see the module docs), `X1, X2, …` for other shared subexpressions.
/// `select` keeps the outputs named exactly or by prefix (`T0T6*`, `*`); what they do not use
/// is removed. With [`AngleSums::Contracted`] every partial product is contracted as it is
/// built (`S23`, `C23` where joint axes are parallel).
pub fn fast_geometric_model(
    robot: &Robot,
    pairs: &[(FrameId, FrameId)],
    select: &[&str],
    options: &ModelOptions,
) -> ModelListing {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let mut outputs = Vec::new();
    let mut names: HashMap<ExprId, String> = HashMap::new();
    for &(i, j) in pairs {
        let (t, partial) = product_from_end(robot, &mut g, &symbols, (i, j), false, options.angle_sums);
        let out_name = matrix_name(i, j);
        let n = partial.len();
        for (from, m) in partial.into_iter().take(n.saturating_sub(1)) {
            for (name, e) in m.named(&matrix_name(from, j)) {
                names.entry(e).or_insert(name);
            }
        }
        outputs.extend(t.named(&out_name));
    }
    let output_ids: std::collections::HashSet<ExprId> = outputs.iter().map(|(_, e)| *e).collect();
    let mut hook = |g: &Graph, e: ExprId| -> Option<String> {
        if let Some(n) = sin_cos_name(g, &symbols, e) {
            return Some(n);
        }
        if output_ids.contains(&e) {
            return None;
        }
        names.get(&e).cloned()
    };
    optimized_listing(g, outputs, select, &mut hook)
}

/// The `mpi` model (5.5.5): the matrices Uk of the chain from the base to `terminal`, in the
/// forward direction (Uk = T[k, n], elements `Ukrs`) or the backward one (Uk = T[0, n−k],
/// elements `UBkrs`), through the optimizer with `Sj`, `Cj` for the sines and cosines.
pub fn igm_matrices(
    robot: &Robot,
    terminal: FrameId,
    backward: bool,
    select: &[&str],
    options: &ModelOptions,
) -> ModelListing {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let u = u_matrices(robot, &mut g, terminal, options.angle_sums);
    let (matrices, prefix) = if backward { (&u.backward, "UB") } else { (&u.forward, "U") };
    let mut outputs = Vec::new();
    for (k, m) in matrices.iter().enumerate() {
        outputs.extend(m.named(&format!("{prefix}{k}")));
    }
    let mut hook = |g: &Graph, e: ExprId| sin_cos_name(g, &symbols, e);
    optimized_listing(g, outputs, select, &mut hook)
}

/// The matrices of Paul's method (5.5.5) for the chain c0 = 0, c1, …, cm = `terminal` (for a
/// simple open loop, ck = k and m = n).
#[derive(Clone, Debug)]
pub struct UMatrices {
    /// The frames of the chain, c0 = 0 first, `terminal` last.
    pub chain: Vec<FrameId>,
    /// Forward direction: `forward[k]` = Uk = T[ck, cm] (k = 0 … m−1), computed by the
    /// guide's recursion Uj = T[cj, cj−1] Uj−1 from U0 = 0Tm.
    pub forward: Vec<Mat4>,
    /// Backward direction: `backward[k]` = Uk = T[0, cm−k] (k = 0 … m−1), computed by
    /// Uj = Uj−1 T[cm−j+1, cm−j] from U0 = 0Tm.
    pub backward: Vec<Mat4>,
    /// The left-hand sides of Paul's equations (5.5.6): U0 = [s n a P] (symbols `SX SY SZ NX
    /// NY NZ AX AY AZ PX PY PZ`), Uj = T[cj, cj−1] Uj−1; `forward_desired[k]` = `forward[k]`
    /// at the desired location U0 = 0Tm.
    pub forward_desired: Vec<Mat4>,
    /// Backward: U0 = [s n a P], Uj = Uj−1 T[cm−j+1, cm−j].
    pub backward_desired: Vec<Mat4>,
}

/// The U matrices of 5.5.5 for the chain from the base to `terminal`.
///
/// The guide writes Uk = T[k,n] with Uj = T[j,j−1] Uj−1 (forward) and Uk = T[0,n−k] with
/// Uj = Uj−1 T[n−j,n−j+1] (backward). The backward recursion as printed does not give
/// T[0,n−k] (U1 = 0Tn · n−1Tn); the defining equality Uk = T[0,n−k] is implemented, i.e.
/// Uj = Uj−1 · T[n−j+1,n−j] (the inverse of the printed factor). Each product is in the
/// form `sums` asks for.
pub fn u_matrices(robot: &Robot, g: &mut Graph, terminal: FrameId, sums: AngleSums) -> UMatrices {
    let symbols = SymbolMap::new(robot);
    let mut chain: Vec<FrameId> = path_to_world(robot, terminal).into_iter().filter(|&x| x >= 0).collect();
    chain.reverse();
    let m = chain.len() - 1;
    let u0 = product_from_end(robot, g, &symbols, (0, terminal), false, sums).0;
    let desired = {
        let names = [["SX", "NX", "AX", "PX"], ["SY", "NY", "AY", "PY"], ["SZ", "NZ", "AZ", "PZ"]];
        Mat4 { m: names.map(|row| row.map(|n| g.var(n, SymbolKind::GENERIC))) }
    };
    let step_fwd = |g: &mut Graph, k: usize| inverse_transform_with(robot, g, &symbols, chain[k]);
    let step_bwd = |g: &mut Graph, k: usize| inverse_transform_with(robot, g, &symbols, chain[m - k + 1]);
    let mut forward = vec![u0];
    let mut forward_desired = vec![desired];
    let mut backward = vec![u0];
    let mut backward_desired = vec![desired];
    for k in 1..m {
        let f = step_fwd(g, k);
        let u = f.mul(g, &forward[k - 1]).in_form(g, sums);
        forward.push(u);
        let u = f.mul(g, &forward_desired[k - 1]).in_form(g, sums);
        forward_desired.push(u);
        let b = step_bwd(g, k);
        let u = backward[k - 1].mul(g, &b).in_form(g, sums);
        backward.push(u);
        let u = backward_desired[k - 1].mul(g, &b).in_form(g, sums);
        backward_desired.push(u);
    }
    UMatrices { chain, forward, backward, forward_desired, backward_desired }
}

/// Every frame of `robot` that is a frame of the equivalent tree (not a cut or closure
/// frame).
pub fn tree_frames(robot: &Robot) -> impl Iterator<Item = FrameId> + '_ {
    robot.frames.iter().filter(|f| f.role == FrameRole::Tree).map(|f| f.j as FrameId)
}

#[cfg(test)]
mod tests {
    use super::*;
    use robotc_ir::{Expr, Frame, JointVar, Sigma, Structure};

    fn frame(j: usize, ant: usize, params: [Expr; 6], q: &str) -> Frame {
        let [gamma, b, alpha, d, theta, r] = params;
        Frame {
            j,
            name: format!("j{j}"),
            ant,
            sigma: Sigma::Revolute,
            mu: true,
            role: FrameRole::Tree,
            gamma,
            b,
            alpha,
            d,
            theta,
            r,
            joint: Some(JointVar { q: q.into(), qp: format!("QP{j}"), qdp: format!("QDP{j}") }),
            stiffness: None,
            composite: None,
            limits: Default::default(),
        }
    }

    fn robot(frames: Vec<Frame>) -> Robot {
        Robot {
            name: "R".into(),
            structure: Structure::Tree,
            frames,
            links: vec![],
            loops: vec![],
            params: vec![],
            gravity: Default::default(),
            base: Default::default(),
        }
    }

    /// (1.1) is (1.3) with γ = b = 0, and (1.4) reduces to (1.2), by construction.
    #[test]
    fn four_parameter_special_case() {
        let s = Expr::sym;
        let r = robot(vec![frame(1, 0, [Expr::zero(), Expr::zero(), s("al1"), s("d1"), s("t1"), s("r1")], "t1")]);
        let mut g = Graph::new();
        let t = transform(&r, &mut g, 1);
        let inv = inverse_transform(&r, &mut g, 1);
        let (al, d, th, rr) = (
            g.var("al1", SymbolKind::CONSTANT),
            g.var("d1", SymbolKind::CONSTANT),
            g.var("t1", SymbolKind::JOINT_VAR),
            g.var("r1", SymbolKind::CONSTANT),
        );
        let (sa, ca, st, ct) = (g.sin(al), g.cos(al), g.sin(th), g.cos(th));
        let zero = g.int(0);
        let m = |g: &mut Graph, fs: &[ExprId]| g.mul(fs);
        let nst = g.neg(st);
        let (a21, a22) = (m(&mut g, &[ca, st]), m(&mut g, &[ca, ct]));
        let nsa = g.neg(sa);
        let rsa = m(&mut g, &[rr, sa]);
        let nrsa = g.neg(rsa);
        let (a31, a32, rca) = (m(&mut g, &[sa, st]), m(&mut g, &[sa, ct]), m(&mut g, &[rr, ca]));
        let want = [[ct, nst, zero, d], [a21, a22, nsa, nrsa], [a31, a32, ca, rca]];
        assert_eq!(t.m, want);
        // (1.2): [Aᵀ, (−dCθ, dSθ, −r)]
        let dct = m(&mut g, &[d, ct]);
        let p1 = g.neg(dct);
        let p2 = m(&mut g, &[d, st]);
        let p3 = g.neg(rr);
        assert_eq!([inv.m[0][3], inv.m[1][3], inv.m[2][3]], [p1, p2, p3]);
        assert_eq!(inv.m[0][1], a21);
    }

    #[test]
    fn names_of_sines_and_cosines_of_angle_sums() {
        let z = || Expr::zero();
        let f = |j| frame(j, j - 1, [z(), z(), z(), z(), Expr::sym(format!("t{j}")), z()], &format!("t{j}"));
        let r = robot(vec![f(1), f(2), f(3)]);
        let symbols = SymbolMap::new(&r);
        let mut g = Graph::new();
        let [t1, t2, t3] = [1, 2, 3].map(|j| g.var(&format!("t{j}"), SymbolKind::JOINT_VAR));
        let name = |g: &mut Graph, x: ExprId, sin: bool| {
            let mut e = if sin { g.sin(x) } else { g.cos(x) };
            // sin(−x) is built as −sin(x): name the sine itself
            if let Node::Mul(fs) = g.node(e)
                && fs.len() == 2
            {
                e = fs[1];
            }
            sin_cos_name(g, &symbols, e)
        };
        assert_eq!(name(&mut g, t2, true).as_deref(), Some("S2"));
        let s32 = g.add2(t3, t2);
        assert_eq!(name(&mut g, s32, false).as_deref(), Some("C23"));
        let d = g.sub(t3, t1);
        let n = name(&mut g, d, true);
        assert!(matches!(n.as_deref(), Some("S3m1" | "S1m3")), "{n:?}");
        let d = g.sub(t3, t1);
        let n = name(&mut g, d, false);
        assert!(matches!(n.as_deref(), Some("C3m1" | "C1m3")), "{n:?}");
        let s123 = g.add(&[t3, t1, t2]);
        assert_eq!(name(&mut g, s123, true).as_deref(), Some("S123"));
        let h = g.var("H", SymbolKind::CONSTANT);
        let other = g.add2(t1, h);
        assert_eq!(name(&mut g, other, true), None);
    }

    #[test]
    fn chains_go_through_the_common_ancestor() {
        let z = || Expr::zero();
        let f = |j, a| frame(j, a, [z(), z(), z(), z(), Expr::sym(format!("t{j}")), z()], &format!("t{j}"));
        // a(j) = 0, 1, 1, 3
        let r = robot(vec![f(1, 0), f(2, 1), f(3, 1), f(4, 3)]);
        let fs = |c: Vec<Factor>| c.iter().map(|f| (f.frame, f.inverse)).collect::<Vec<_>>();
        assert_eq!(fs(chain(&r, 2, 4)), vec![(2, true), (3, false), (4, false)]);
        assert_eq!(fs(chain(&r, 4, 0)), vec![(4, true), (3, true), (1, true)]);
        assert_eq!(fs(chain(&r, WORLD, 2)), vec![(0, false), (1, false), (2, false)]);
        assert_eq!(fs(chain(&r, 3, 3)), vec![]);
        assert_eq!(path_to_world(&r, 4), vec![4, 3, 1, 0, WORLD]);
        let mut g = Graph::new();
        let id = transform_between(&r, &mut g, 3, 3);
        assert_eq!(id, Mat4::identity(&mut g));
    }

    #[test]
    fn world_frame_with_a_rotated_base() {
        let z = || Expr::zero();
        let mut r = robot(vec![frame(1, 0, [z(), z(), Expr::sym("a1"), Expr::sym("d1"), Expr::sym("t1"), z()], "t1")]);
        // Z = RotZ(π/2) with the origin at (0, 0, H)
        let n = |k: i64| Expr::Num(robotc_ir::Number::int(k));
        r.base.z = [[n(0), n(-1), n(0), n(0)], [n(1), n(0), n(0), n(0)], [n(0), n(0), n(1), Expr::sym("H")]];
        let mut g = Graph::new();
        let a = transform_between(&r, &mut g, WORLD, 1);
        let b = transform_between(&r, &mut g, 1, WORLD);
        let values = |name: &str| match name {
            "a1" => 0.3,
            "d1" => 0.7,
            "t1" => -1.1,
            _ => 2.5,
        };
        let ids: Vec<ExprId> = a.m.iter().chain(b.m.iter()).flatten().copied().collect();
        let v = robotc_symbolic::evaluate(&g, &ids, &|s| Some(values(&g.symbol_info(s).name))).unwrap();
        let get = |m: usize, r: usize, s: usize| if r == 3 { [0.0, 0.0, 0.0, 1.0][s] } else { v[m * 12 + r * 4 + s] };
        for r in 0..4 {
            for s in 0..4 {
                let p: f64 = (0..4).map(|k| get(0, r, k) * get(1, k, s)).sum();
                assert!((p - if r == s { 1.0 } else { 0.0 }).abs() < 1e-14, "({r},{s}) = {p}");
            }
        }
        // the position of frame 1 in the world frame: Z·(d1, 0, 0) = (0, d1, H)
        assert!(
            (get(0, 0, 3)).abs() < 1e-15 && (get(0, 1, 3) - 0.7).abs() < 1e-15 && (get(0, 2, 3) - 2.5).abs() < 1e-15
        );
    }
}
