//! The position problem (2.12) of three joints: Ja·B1·Jb·B2·Jc·x = y, x and y points known
//! (the centre of the spherical joint seen from both sides), B1, B2 rigid transforms known.
//!
//! Ja is revolute: Rot(z, φa)·g = y keeps |g| and g_z, so with h = B2·Jc·x and
//! g = B1·Jb·h, u = R1ᵀt1, u' = R1ᵀz (B1 = [R1, t1]), w the x, y components of Jb·h:
//!
//! - E1: |g|² = |y|²: 2(u_x·w_x + u_y·w_y) + γ1 = 0, γ1 = |t1|² + |h|² + 2u_z·h_z − |y|²;
//! - E2: g_z = y_z: u'_x·w_x + u'_y·w_y + γ2 = 0, γ2 = t1_z + u'_z·h_z − y_z;
//!
//! γ1, γ2 are affine in (Cφc, Sφc) (|h|² too: Jc keeps |x|), or polynomials of degree ≤ 2
//! in a prismatic φc. Then:
//!
//! - u_x = u_y = 0: E1 is in φc alone (type 3, or type 2 for a prismatic φc); E2 then gives φb
//!   (type 3);
//! - u'_x = u'_y = 0 (axes a and b parallel): E2 is in φc alone (type 3 or type 1), E1 gives
//!   φb (type 3);
//! - else w = N⁻¹(−γ1, −γ2) and |w|² = h_x² + h_y²: a quartic in tan(φc/2) (type 6) or in φc
//!   (type 5), every real root; φb = atan2(h × w, h · w) (type 4, one value: no root of the
//!   quartic is spurious, w satisfies E1 and E2 exactly).
//!
//! A prismatic Jb = Trans(z, ρb) (RPR, RPP: a cylindrical arm): E2 is linear in ρb when
//! u'_z ≠ 0 (the slide not perpendicular to the first axis), so ρb = −γ2'/u'_z (type 1) and E1
//! becomes one equation in φc: a quartic in tan(φc/2) (type 6) or a quadratic in ρc.
//!
//! Finally φa = atan2(g × y, g · y) (type 4). A prismatic Ja is handled by the reversed chain
//! Jc⁻¹·B2⁻¹·Jb⁻¹·B1⁻¹·Ja⁻¹·y = x (PRR is RRP reversed). Prismatic Ja and Jc both (PRP):
//! Trans(z, ρa)·g = y, so the x, y components of g = B1·Jb·h do not read ρa: a pair
//! a_r·Cφb + b_r·Sφb + c_r = 0 with coefficients affine in ρc, whose resultant is a quartic in
//! ρc (type 5), then φb (type 4) and ρa = y_z − g_z (type 1) ([`Form::Prp`]). A slide
//! perpendicular to the first axis, and a PRP chain whose resultant vanishes identically, are
//! refused.

use robotc_symbolic::{ExprId, Graph};

use super::super::{Named, StepSolve};
use super::algebra::{Joint, Probe, Ring, Solved, Unsolved, Vec3, combine, dot, point, rotate_back, translation};
use super::forms::Builder;
use crate::geometric::Mat4;

/// Ja·B1·Jb·B2·Jc·x = y.
#[derive(Clone, Copy, Debug)]
pub struct Chain3 {
    /// The joints, outermost first.
    pub joints: [Joint; 3],
    /// B1, B2.
    pub between: [Mat4; 2],
    /// B1⁻¹, B2⁻¹ (written by the caller: U0⁻¹·A1 inverts to A1⁻¹·U0 without Rᵀ·R products).
    pub inverses: [Mat4; 2],
    /// The point moved.
    pub x: Vec3,
    /// Where it must be.
    pub y: Vec3,
}

impl Chain3 {
    /// Jc⁻¹·B2⁻¹·Jb⁻¹·B1⁻¹·Ja⁻¹·y = x.
    pub fn reversed(&self) -> Chain3 {
        let flip = |j: Joint| Joint { sign: -j.sign, ..j };
        let [a, b, c] = self.joints;
        Chain3 {
            joints: [flip(c), flip(b), flip(a)],
            between: [self.inverses[1], self.inverses[0]],
            inverses: [self.between[1], self.between[0]],
            x: self.y,
            y: self.x,
        }
    }
}

/// Which form the position equations take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// u_x = u_y = 0: E1 in φc alone.
    NoB1,
    /// u'_x = u'_y = 0: E2 in φc alone.
    NoB2,
    /// The quartic.
    Quartic,
    /// The middle joint prismatic: ρb from E2, then E1 in φc, a quartic in tan(φc/2) (type 6)
    /// or a quadratic in a prismatic φc (type 2 as a polynomial, [`super::forms`] roots).
    Slide {
        /// φc is revolute.
        revolute: bool,
    },
    /// The outer joints prismatic, the middle one revolute (PRP): ρa eliminated by the x, y
    /// components of g, a pair a_r·Cφb + b_r·Sφb + c_r = 0 (r = x, y) whose coefficients are
    /// affine in ρc; their resultant (b_x c_y − b_y c_x)² + (c_x a_y − c_y a_x)² = (a_x b_y −
    /// a_y b_x)² is a quartic in ρc (type 5), φb by type 4, ρa by type 1 from g_z = y_z − ρa.
    Prp,
}

impl Form {
    /// The degree of the equation in φc (its number of solutions in general).
    pub fn degree(self) -> usize {
        match self {
            Form::NoB1 | Form::NoB2 | Form::Slide { revolute: false } => 2,
            Form::Quartic | Form::Slide { revolute: true } | Form::Prp => 4,
        }
    }
}

struct Eqs<T> {
    h: [T; 3],
    h2: T,
    g1: T,
    g2: T,
}

fn u_vectors(g: &mut Graph, b1: &Mat4) -> (Vec3, Vec3) {
    let t1 = translation(b1);
    let u = rotate_back(g, b1, t1);
    let up = [b1.m[2][0], b1.m[2][1], b1.m[2][2]];
    (u, up)
}

/// h, γ1, γ2 in the ring `r` (the innermost joint c solved or not).
fn equations<R: Ring>(r: &R, g: &mut Graph, chain: &Chain3, prismatic: bool) -> Eqs<R::T> {
    let [b1, b2] = chain.between;
    let x = chain.x;
    let (c, s) = r.trig(g);
    let k = |r: &R, g: &mut Graph, e: ExprId| r.konst(g, e);
    let jx: [R::T; 3] = if prismatic {
        let z = k(r, g, x[2]);
        [k(r, g, x[0]), k(r, g, x[1]), r.add(g, &z, &c)]
    } else {
        let (x0, x1) = (x[0], x[1]);
        let m1 = g.int(-1);
        let nx1 = g.mul2(m1, x1);
        [combine(r, g, &[(x0, &c), (nx1, &s)]), combine(r, g, &[(x0, &s), (x1, &c)]), k(r, g, x[2])]
    };
    let t2 = translation(&b2);
    let h: [R::T; 3] = std::array::from_fn(|row| {
        let lin = combine(r, g, &[(b2.m[row][0], &jx[0]), (b2.m[row][1], &jx[1]), (b2.m[row][2], &jx[2])]);
        let t = k(r, g, t2[row]);
        r.add(g, &t, &lin)
    });
    // |h|² = |t2|² + |Jc x|² + 2 (R2ᵀ t2)·(Jc x), |Jc x| = |x| for a revolute joint
    let v = rotate_back(g, &b2, t2);
    let two = g.int(2);
    let v2: Vec3 = v.map(|e| g.mul2(two, e));
    let vjx = combine(r, g, &[(v2[0], &jx[0]), (v2[1], &jx[1]), (v2[2], &jx[2])]);
    let tt = dot(g, t2, t2);
    let h2 = if prismatic {
        let sq = r.mul(g, &jx[0], &jx[0]);
        let y2 = r.mul(g, &jx[1], &jx[1]);
        let z2 = r.mul(g, &jx[2], &jx[2]);
        let sum = r.add(g, &sq, &y2);
        let sum = r.add(g, &sum, &z2);
        let t = k(r, g, tt);
        let sum = r.add(g, &sum, &t);
        r.add(g, &sum, &vjx)
    } else {
        let xx = dot(g, x, x);
        let c0 = g.add2(tt, xx);
        let t = k(r, g, c0);
        r.add(g, &t, &vjx)
    };
    let (u, up) = u_vectors(g, &b1);
    let t1 = translation(&b1);
    let y = chain.y;
    let t1t1 = dot(g, t1, t1);
    let yy = dot(g, y, y);
    let c1 = g.sub(t1t1, yy);
    let uz2 = g.mul2(two, u[2]);
    let hz = combine(r, g, &[(uz2, &h[2])]);
    let kc1 = k(r, g, c1);
    let g1 = r.add(g, &kc1, &h2.clone());
    let g1 = r.add(g, &g1, &hz);
    let c2 = g.sub(t1[2], y[2]);
    let kc2 = k(r, g, c2);
    let hz2 = combine(r, g, &[(up[2], &h[2])]);
    let g2 = r.add(g, &kc2, &hz2);
    Eqs { h, h2, g1, g2 }
}

/// A prismatic Jb = Trans(z, ρb): E2 is u'_z·ρb + γ2' = 0, γ2' = t1_z + u'·h − y_z, and E1 times
/// u'_z² is N² + 2u'_z·N·(h_z + u_z) + u'_z²·(|h|² + 2u·h + |t1|² − |y|²) = 0 with
/// N = u'_z·ρb = −γ2'. Returns (γ2', that equation).
fn slide<R: Ring>(r: &R, g: &mut Graph, chain: &Chain3, e: &Eqs<R::T>) -> (R::T, R::T) {
    let b1 = chain.between[0];
    let (u, up) = u_vectors(g, &b1);
    let t1 = translation(&b1);
    let y = chain.y;
    let c2 = g.sub(t1[2], y[2]);
    let kc2 = r.konst(g, c2);
    let uph = combine(r, g, &[(up[0], &e.h[0]), (up[1], &e.h[1]), (up[2], &e.h[2])]);
    let gamma = r.add(g, &kc2, &uph);
    let m1 = g.int(-1);
    let n = r.scale(g, &gamma, m1);
    let nn = r.mul(g, &n, &n);
    let two = g.int(2);
    let k = g.mul2(two, up[2]);
    let uz = r.konst(g, u[2]);
    let hzu = r.add(g, &e.h[2], &uz);
    let mid = r.mul(g, &n, &hzu);
    let mid = r.scale(g, &mid, k);
    let (u2, t1t1, yy) = (g.mul2(two, u[0]), dot(g, t1, t1), dot(g, y, y));
    let (u2y, u2z) = (g.mul2(two, u[1]), g.mul2(two, u[2]));
    let uh = combine(r, g, &[(u2, &e.h[0]), (u2y, &e.h[1]), (u2z, &e.h[2])]);
    let c1 = g.sub(t1t1, yy);
    let kc1 = r.konst(g, c1);
    let rest = r.add(g, &e.h2, &uh);
    let rest = r.add(g, &rest, &kc1);
    let upz2 = g.pow(up[2], 2);
    let rest = r.scale(g, &rest, upz2);
    let f = r.add(g, &nn, &mid);
    (gamma, r.add(g, &f, &rest))
}

/// The pair of a PRP chain: for r = x, y, g_r − y_r = a_r·Cφb + b_r·Sφb + c_r with
/// a_r = R1[r][0]·h_x + R1[r][1]·h_y, b_r = R1[r][1]·h_x − R1[r][0]·h_y,
/// c_r = R1[r][2]·h_z + t1_r − y_r (g = R1·Rot(z, φb)·h + t1).
fn prp_pair<R: Ring>(r: &R, g: &mut Graph, chain: &Chain3, e: &Eqs<R::T>) -> [[R::T; 3]; 2] {
    let b1 = chain.between[0];
    let t1 = translation(&b1);
    let m1 = g.int(-1);
    std::array::from_fn(|row| {
        let (r0, r1) = (b1.m[row][0], b1.m[row][1]);
        let nr0 = g.mul2(m1, r0);
        let a = combine(r, g, &[(r0, &e.h[0]), (r1, &e.h[1])]);
        let bb = combine(r, g, &[(r1, &e.h[0]), (nr0, &e.h[1])]);
        let k = g.sub(t1[row], chain.y[row]);
        let k = r.konst(g, k);
        let hz = combine(r, g, &[(b1.m[row][2], &e.h[2])]);
        [a, bb, r.add(g, &hz, &k)]
    })
}

/// The 2×2 minors of the PRP pair: (b_x c_y − b_y c_x, c_x a_y − c_y a_x, a_x b_y − a_y b_x),
/// so that Cφb = first / third, Sφb = second / third.
fn prp_minors<R: Ring>(r: &R, g: &mut Graph, pair: &[[R::T; 3]; 2]) -> [R::T; 3] {
    let m1 = g.int(-1);
    let minor = |g: &mut Graph, i: usize, j: usize| {
        let p = r.mul(g, &pair[0][i], &pair[1][j]);
        let q = r.mul(g, &pair[1][i], &pair[0][j]);
        let q = r.scale(g, &q, m1);
        r.add(g, &p, &q)
    };
    [minor(g, 1, 2), minor(g, 2, 0), minor(g, 0, 1)]
}

/// The resultant of the PRP pair in ρc: x² + y² − d² of [`prp_minors`] (a quartic, type 5).
fn prp_resultant<R: Ring>(r: &R, g: &mut Graph, chain: &Chain3, e: &Eqs<R::T>) -> R::T {
    let pair = prp_pair(r, g, chain, e);
    let [x, y, d] = prp_minors(r, g, &pair);
    let (xx, yy, dd) = (r.mul(g, &x, &x), r.mul(g, &y, &y), r.mul(g, &d, &d));
    let m1 = g.int(-1);
    let dd = r.scale(g, &dd, m1);
    let s = r.add(g, &xx, &yy);
    r.add(g, &s, &dd)
}

/// The steps of a PRP chain ([`Form::Prp`]): ρc (type 5), φb (type 4), ρa (type 1).
fn prp(b: &mut Builder, chain: &Chain3, pre: Vec<Named>, what: &str) {
    let [ja, jb, jc] = chain.joints;
    let qb = b.names[jb.unknown].clone();
    let r = Unsolved { revolute: false };
    let eqs = equations(&r, &mut b.g, chain, true);
    let poly = prp_resultant(&r, &mut b.g, chain, &eqs);
    let poly = trim(&mut b.g, poly);
    let source = format!("{what}: the x, y components of g (2.12), {qb} eliminated");
    b.roots(pre, jc, &poly, vec![], source);
    // φb: Cφb ∝ x, Sφb ∝ y, the common factor d ≠ 0 (type 4 on x·d, y·d)
    let solved = Solved(jc);
    let e = equations(&solved, &mut b.g, chain, true);
    let pair = prp_pair(&solved, &mut b.g, chain, &e);
    let [x, y, d] = prp_minors(&solved, &mut b.g, &pair);
    let (xd, yd) = (b.g.mul2(x, d), b.g.mul2(y, d));
    b.type4(
        Vec::new(),
        jb,
        [xd, yd],
        vec![],
        String::new(),
        format!("{what}: the x, y components of g (2.12), in {qb}"),
    );
    let k = b.steps.len();
    if let Some(StepSolve::Branches(branches)) = b.steps.last_mut().map(|s| &mut s.solve) {
        let text = format!("the x, y equations of {qb} are independent (type 4, step {k})");
        branches[0].nonzero.push((d, text));
    }
    // ρa: Trans(z, ρa)·g = y, so ρa = y_z − g_z (type 1)
    let (c, s) = Solved(jb).trig(&mut b.g);
    let [hx, hy, hz] = e.h;
    let w0 = {
        let p = b.g.mul2(c, hx);
        let m = b.g.mul2(s, hy);
        b.g.sub(p, m)
    };
    let w1 = {
        let p = b.g.mul2(s, hx);
        let m = b.g.mul2(c, hy);
        b.g.add2(p, m)
    };
    let gv = point(&mut b.g, &chain.between[0], [w0, w1, hz]);
    let one = b.g.int(1);
    let rest = b.g.sub(gv[2], chain.y[2]);
    b.type1(Vec::new(), ja, [one, rest], format!("{what}: g_z = y_z (2.12), in {}", b.names[ja.unknown]));
}

/// The form of the equations of `chain`, or why they are not solved here.
pub fn classify(g: &mut Graph, probe: &Probe, chain: &Chain3) -> Result<Form, String> {
    let [a, b, c] = chain.joints;
    if a.prismatic && c.prismatic && !b.prismatic {
        let r = Unsolved { revolute: false };
        let eqs = equations(&r, g, chain, true);
        let poly = prp_resultant(&r, g, chain, &eqs);
        return if probe.all_zero(g, &poly.c) {
            Err("the equations of the outer prismatic joints are dependent (PRP)".to_string())
        } else {
            Ok(Form::Prp)
        };
    }
    if a.prismatic {
        return Err("the outermost of the three joints is prismatic both ways".to_string());
    }
    let (u, up) = u_vectors(g, &chain.between[0]);
    if b.prismatic {
        return if probe.zero(g, up[2]) {
            Err("the middle joint is prismatic and perpendicular to the first axis".to_string())
        } else {
            Ok(Form::Slide { revolute: !c.prismatic })
        };
    }
    let no_b1 = probe.all_zero(g, &u[..2]);
    let no_b2 = probe.all_zero(g, &up[..2]);
    let depends = |g: &mut Graph, e: fn(&Eqs<super::algebra::Poly>) -> &super::algebra::Poly| {
        let r = Unsolved { revolute: !c.prismatic };
        let eqs = equations(&r, g, chain, c.prismatic);
        let p = e(&eqs).clone();
        let w = p.c.len();
        // a revolute joint's equation of weight 1 is a·C + b·S + c: it depends on φc unless
        // its numerator is a multiple of (1 + t²)
        if c.prismatic {
            !probe.all_zero(g, &p.c[1..])
        } else {
            let (n0, n2) = (p.c[0], *p.c.get(2).unwrap_or(&p.c[0]));
            let diff = g.sub(n0, n2);
            w > 1 && !(probe.zero(g, diff) && probe.zero(g, p.c[1]))
        }
    };
    match (no_b1, no_b2) {
        (true, true) => Err("the axes of the first two joints coincide".to_string()),
        (true, false) if depends(g, |e| &e.g1) => Ok(Form::NoB1),
        (false, true) if depends(g, |e| &e.g2) => Ok(Form::NoB2),
        (false, false) => {
            let d = det(g, u, up);
            if probe.zero(g, d) {
                Err("the first two joints' equations are dependent".to_string())
            } else {
                Ok(Form::Quartic)
            }
        }
        _ => Err("the position equations do not determine the innermost joint".to_string()),
    }
}

fn det(g: &mut Graph, u: Vec3, up: Vec3) -> ExprId {
    let a = g.mul2(u[0], up[1]);
    let b = g.mul2(u[1], up[0]);
    let d = g.sub(a, b);
    let two = g.int(2);
    g.mul2(two, d)
}

/// The steps of the position problem of `chain` in `form`; `what`: the problem in words.
pub fn solve(b: &mut Builder, chain: &Chain3, form: Form, what: &str) {
    let [ja, jb, jc] = chain.joints;
    let k = b.next_number();
    // the known points, named once
    let mut pre = Vec::new();
    let (mut xs, mut ys) = (chain.x, chain.y);
    for i in 0..3 {
        xs[i] = b.name(&mut pre, &format!("V{k}{}", i + 1), chain.x[i]);
        ys[i] = b.name(&mut pre, &format!("W{k}{}", i + 1), chain.y[i]);
    }
    let named = Chain3 { x: xs, y: ys, ..*chain };
    let (u, up) = u_vectors(&mut b.g, &chain.between[0]);
    let (qa, qb, qc) = (b.names[ja.unknown].clone(), b.names[jb.unknown].clone(), b.names[jc.unknown].clone());
    let r = Unsolved { revolute: !jc.prismatic };
    let eqs = equations(&r, &mut b.g, &named, jc.prismatic);
    let zero = b.g.int(0);
    let two = b.g.int(2);
    match form {
        Form::NoB1 | Form::NoB2 => {
            let (p, which) = if form == Form::NoB1 { (&eqs.g1, "|g|² = |y|²") } else { (&eqs.g2, "g_z = y_z") };
            let source = format!("{what}: {which} (2.12), in {qc} alone");
            if jc.prismatic {
                let c: Vec<ExprId> = (0..3).map(|i| *p.c.get(i).unwrap_or(&zero)).collect();
                if b.g.as_num(c[2]).is_some_and(|n| n.is_zero()) || p.c.len() < 3 {
                    b.type1(pre, jc, [c[1], c[0]], source);
                } else {
                    b.type2(pre, jc, [c[2], c[1], c[0]], source);
                }
            } else {
                let p = pad(&mut b.g, p.clone(), 3);
                let [n0, n1, n2] = [p.c[0], p.c[1], p.c[2]];
                let half = b.g.rat(1, 2);
                let d = b.g.sub(n0, n2);
                let a = b.g.mul2(half, d);
                let bb = b.g.mul2(half, n1);
                let s = b.g.add2(n0, n2);
                let c = b.g.mul2(half, s);
                b.type3(pre, jc, [a, bb, c], source);
            }
            // φb from the other equation, type 3
            let solved = Solved(jc);
            let e = equations(&solved, &mut b.g, &named, jc.prismatic);
            let [hx, hy, hz] = e.h;
            let (coef, rest, which) = if form == Form::NoB1 {
                (up, e.g2, "g_z = y_z")
            } else {
                let (ux, uy) = (b.g.mul2(two, u[0]), b.g.mul2(two, u[1]));
                (([ux, uy, u[2]]), e.g1, "|g|² = |y|²")
            };
            let t1 = b.g.mul2(coef[0], hx);
            let t2 = b.g.mul2(coef[1], hy);
            let alpha = b.g.add2(t1, t2);
            let t1 = b.g.mul2(coef[1], hx);
            let t2 = b.g.mul2(coef[0], hy);
            let beta = b.g.sub(t1, t2);
            let disc = (form == Form::NoB1).then(|| shoulder_discriminant(b, chain, ys, hz));
            b.type3_with(Vec::new(), jb, [alpha, beta, rest], disc, format!("{what}: {which} (2.12), in {qb}"));
        }
        Form::Prp => {
            prp(b, &named, pre, what);
            return;
        }
        Form::Slide { .. } => {
            let (_, f) = slide(&r, &mut b.g, &named, &eqs);
            let f = if jc.prismatic { trim(&mut b.g, f) } else { pad(&mut b.g, f, 5) };
            let source = format!("{what}: |g|² = |y|² with {qb} from g_z = y_z (2.12)");
            b.roots(pre, jc, &f, vec![], source);
            let solved = Solved(jc);
            let e = equations(&solved, &mut b.g, &named, jc.prismatic);
            let (gamma, _) = slide(&solved, &mut b.g, &named, &e);
            b.type1(Vec::new(), jb, [up[2], gamma], format!("{what}: g_z = y_z (2.12), in {qb}"));
        }
        Form::Quartic => {
            let r = Unsolved { revolute: !jc.prismatic };
            let wp = wprime(&r, &mut b.g, u, up, &eqs.g1, &eqs.g2);
            let d = det(&mut b.g, u, up);
            let d2 = b.g.pow(d, 2);
            let nd2 = b.g.neg(d2);
            let hx2 = r.mul(&mut b.g, &eqs.h[0], &eqs.h[0]);
            let hy2 = r.mul(&mut b.g, &eqs.h[1], &eqs.h[1]);
            let hxy = r.add(&mut b.g, &hx2, &hy2);
            let wx2 = r.mul(&mut b.g, &wp[0], &wp[0]);
            let wy2 = r.mul(&mut b.g, &wp[1], &wp[1]);
            let ww = r.add(&mut b.g, &wx2, &wy2);
            let rhs = r.scale(&mut b.g, &hxy, nd2);
            let poly = r.add(&mut b.g, &ww, &rhs);
            let poly = if jc.prismatic { trim(&mut b.g, poly) } else { pad(&mut b.g, poly, 5) };
            let source = format!("{what}: |g|² = |y|² and g_z = y_z (2.12), {qb} eliminated");
            let text = format!("the equations of {qb} are independent (det ≠ 0, {what})");
            b.roots(pre, jc, &poly, vec![(d, text)], source);
            // φb: w = N⁻¹(−γ1, −γ2) = Jb·h (type 4)
            let solved = Solved(jc);
            let e = equations(&solved, &mut b.g, &named, jc.prismatic);
            let w = wprime(&solved, &mut b.g, u, up, &e.g1, &e.g2);
            let [hx, hy, _] = e.h;
            let a1 = b.g.mul2(hx, w[0]);
            let a2 = b.g.mul2(hy, w[1]);
            let cx = b.g.add2(a1, a2);
            let a1 = b.g.mul2(hx, w[1]);
            let a2 = b.g.mul2(hy, w[0]);
            let cy = b.g.sub(a1, a2);
            let (cx, cy) = (b.g.mul2(d, cx), b.g.mul2(d, cy));
            let why = format!("h_x = h_y = 0 (the centre on the axis of {qb}): {qb} is free");
            b.type4(Vec::new(), jb, [cx, cy], vec![hx, hy], why, format!("{what}: E1, E2 solved for C, S of {qb}"));
        }
    }
    // φa: Rot(z, φa)·g = y (type 4)
    let sb = Solved(jb);
    let sc = Solved(jc);
    let e = equations(&sc, &mut b.g, &named, jc.prismatic);
    let (c, s) = sb.trig(&mut b.g);
    let [hx, hy, hz] = e.h;
    let jbh = if jb.prismatic {
        [hx, hy, b.g.add2(hz, c)]
    } else {
        let w0 = {
            let a = b.g.mul2(c, hx);
            let m = b.g.mul2(s, hy);
            b.g.sub(a, m)
        };
        let w1 = {
            let a = b.g.mul2(s, hx);
            let m = b.g.mul2(c, hy);
            b.g.add2(a, m)
        };
        [w0, w1, hz]
    };
    let gv = point(&mut b.g, &chain.between[0], jbh);
    let a1 = b.g.mul2(gv[0], ys[0]);
    let a2 = b.g.mul2(gv[1], ys[1]);
    let cx = b.g.add2(a1, a2);
    let a1 = b.g.mul2(gv[0], ys[1]);
    let a2 = b.g.mul2(gv[1], ys[0]);
    let cy = b.g.sub(a1, a2);
    let why = format!("the centre on the axis of {qa}: {qa} is free");
    b.type4(Vec::new(), ja, [cx, cy], vec![gv[0], gv[1]], why, format!("{what}: the x, y components of g (2.12)"));
}

/// The discriminant of φb's type 3 (E2) when the first two axes meet (u_x = u_y = 0, so
/// t1 = u_z·e2, e2 = R1·z the second axis, at the angle κ = u'_z = cos from the first):
/// a² + b² − c² = s²·(h_x² + h_y²) − (κ·H − y_z)² with s² = u'_x² + u'_y² and H = h_z + u_z
/// the height of g along e2; E1 (|g|² = H² + h_x² + h_y² = |y|²) makes it
/// s²·(y_x² + y_y²) − (H − κ·y_z)², which does not cancel when the centre nears the first
/// axis (the shoulder singularity, y_x = y_y = 0: a double root, and the first joint free). At
/// right angles (κ = 0, t1 = 0: RX-90, PUMA 560, Stanford) it is y_x² + y_y² − h_z².
fn shoulder_discriminant(b: &mut Builder, chain: &Chain3, y: Vec3, hz: ExprId) -> ExprId {
    let (u, up) = u_vectors(&mut b.g, &chain.between[0]);
    let terms = [b.g.pow(up[0], 2), b.g.pow(up[1], 2)];
    let s2 = b.g.add(&terms);
    let terms = [b.g.pow(y[0], 2), b.g.pow(y[1], 2)];
    let yy = b.g.add(&terms);
    let radial = b.g.mul2(s2, yy);
    let height = b.g.add2(hz, u[2]);
    let ky = b.g.mul2(up[2], y[2]);
    let off = b.g.sub(height, ky);
    let off2 = b.g.pow(off, 2);
    b.g.sub(radial, off2)
}

/// w' = adj(N)·(−γ1, −γ2) = det(N)·w.
fn wprime<R: Ring>(r: &R, g: &mut Graph, u: Vec3, up: Vec3, g1: &R::T, g2: &R::T) -> [R::T; 2] {
    let m2 = g.int(-2);
    let two = g.int(2);
    let m1 = g.int(-1);
    let nuy = g.mul2(m1, up[1]);
    let a = g.mul2(two, u[1]);
    let x = combine(r, g, &[(nuy, g1), (a, g2)]);
    let b = g.mul2(m2, u[0]);
    let y = combine(r, g, &[(up[0], g1), (b, g2)]);
    [x, y]
}

/// The numerator with `n` coefficients (a revolute joint's: the vanishing leading ones are
/// the root t = ∞, φ = π).
fn pad(g: &mut Graph, mut p: super::algebra::Poly, n: usize) -> super::algebra::Poly {
    while p.c.len() < n {
        p.c.push(g.int(0));
    }
    p
}

/// The polynomial without its trailing zero coefficients (highest degree).
fn trim(g: &mut Graph, mut p: super::algebra::Poly) -> super::algebra::Poly {
    while p.c.len() > 1 && g.as_num(*p.c.last().expect("nonempty")).is_some_and(|n| n.is_zero()) {
        p.c.pop();
    }
    p
}
