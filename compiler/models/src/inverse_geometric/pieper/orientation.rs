//! The orientation problem (2.13): M = Rot(z, φa)·Rb·Rot(z, φb)·Rc·Rot(z, φc), M known
//! (3A0·[s n a] for a wrist 4-5-6; in general the rotation between the two links around the
//! spherical joint, or around the three revolute joints of a robot with three prismatic ones).
//!
//! - The middle angle: the (3,3) element, M33 = bᵀ·Rot(z, φb)·c with b the third row of Rb and
//!   c the third column of Rc: a·Cφb + b·Sφb + c = 0 (type 3, two solutions).
//! - The first: Rot(z, φa)·k = m, k = K·z, K = Rb·Rot(z, φb)·Rc, m = M·z (type 4:
//!   φa = atan2(k × m, k · m), with the sign of the middle angle's sine in k). k_x = k_y = 0 is
//!   the singular wrist: φa is free, only φa ± φc is determined.
//! - The last: Rot(z, φc) = Kᵀ·Rot(z, φa)ᵀ·M, φc = atan2(Q21, Q11) (type 4), valid in the
//!   singular case too (φa = 0 there).

use robotc_symbolic::ExprId;

use super::algebra::{Joint, Probe, Ring, Solved};
use super::forms::Builder;
use crate::geometric::Mat4;

/// Rot(z, φ) of a solved joint.
fn rot_z(b: &mut Builder, j: Joint) -> [[ExprId; 3]; 3] {
    let (c, s) = Solved(j).trig(&mut b.g);
    let (zero, one) = (b.g.int(0), b.g.int(1));
    let ns = b.g.neg(s);
    [[c, ns, zero], [s, c, zero], [zero, zero, one]]
}

fn mul3(b: &mut Builder, x: &[[ExprId; 3]; 3], y: &[[ExprId; 3]; 3]) -> [[ExprId; 3]; 3] {
    std::array::from_fn(|r| {
        std::array::from_fn(|s| {
            let t: Vec<ExprId> = (0..3).map(|k| b.g.mul2(x[r][k], y[k][s])).collect();
            b.g.add(&t)
        })
    })
}

fn rot(m: &Mat4) -> [[ExprId; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|s| m.m[r][s]))
}

fn transpose(m: &[[ExprId; 3]; 3]) -> [[ExprId; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|s| m[s][r]))
}

/// The discriminant s² − (M33 − w)² of the middle angle (s² = a² + b², w = bz·cz) when the
/// wrist can be singular (an extreme w ± s of M33 is ±1): near the singularity 1 ∓ M33 is
/// small and cancels; 1 − M33² = M13² + M23² does not. So, with |m|² = M13² + M23²:
/// w = 0, s = 1 (orthogonal axes, every industrial wrist): |m|²; w + s = 1:
/// |m|²·(M33 − w + s)/(1 + M33); w − s = −1: |m|²·(w + s − M33)/(1 − M33). `None` otherwise
/// (the singular wrist cannot occur).
fn stable_discriminant(
    b: &mut Builder,
    probe: &Probe,
    [a, bb]: [ExprId; 2],
    w: ExprId,
    m: [[ExprId; 3]; 3],
) -> Option<ExprId> {
    let (a2, b2) = (b.g.pow(a, 2), b.g.pow(bb, 2));
    let s2 = b.g.add2(a2, b2);
    let s = b.g.sqrt(s2);
    let one = b.g.int(1);
    let (m13, m23) = (b.g.pow(m[0][2], 2), b.g.pow(m[1][2], 2));
    let mm = b.g.add2(m13, m23);
    let s2m1 = b.g.sub(s2, one);
    if probe.zero(&b.g, w) && probe.zero(&b.g, s2m1) {
        return Some(mm);
    }
    let m33 = m[2][2];
    let top = b.g.add2(w, s);
    let top1 = b.g.sub(top, one);
    let bottom = b.g.sub(w, s);
    let bottom1 = b.g.add2(bottom, one);
    if probe.zero(&b.g, top1) {
        // (w + s − M33)(M33 − w + s), w + s − M33 = 1 − M33 = |m|²/(1 + M33)
        let f = b.g.sub(m33, bottom);
        let den = b.g.add2(one, m33);
        let num = b.g.mul2(mm, f);
        return Some(b.g.div(num, den));
    }
    if probe.zero(&b.g, bottom1) {
        let f = b.g.sub(top, m33);
        let den = b.g.sub(one, m33);
        let num = b.g.mul2(mm, f);
        return Some(b.g.div(num, den));
    }
    None
}

/// The three steps of the orientation problem; `what`: the problem in words.
pub fn solve(
    b: &mut Builder,
    probe: &Probe,
    m: [[ExprId; 3]; 3],
    rb: &Mat4,
    rc: &Mat4,
    joints: [Joint; 3],
    what: &str,
) {
    let [ja, jb, jc] = joints;
    let k = b.next_number();
    let mut pre = Vec::new();
    let mut ms = m;
    for (r, row) in ms.iter_mut().enumerate() {
        for (s, cell) in row.iter_mut().enumerate() {
            *cell = b.name(&mut pre, &format!("M{k}{}{}", r + 1, s + 1), m[r][s]);
        }
    }
    let (rb, rc) = (rot(rb), rot(rc));
    let bv = rb[2];
    let cv = [rc[0][2], rc[1][2], rc[2][2]];
    let t1 = b.g.mul2(bv[0], cv[0]);
    let t2 = b.g.mul2(bv[1], cv[1]);
    let a = b.g.add2(t1, t2);
    let t1 = b.g.mul2(bv[1], cv[0]);
    let t2 = b.g.mul2(bv[0], cv[1]);
    let bb = b.g.sub(t1, t2);
    let t = b.g.mul2(bv[2], cv[2]);
    let c = b.g.sub(t, ms[2][2]);
    let qb = b.names[jb.unknown].clone();
    let disc = stable_discriminant(b, probe, [a, bb], t, ms);
    b.type3_with(pre, jb, [a, bb, c], disc, format!("{what}: the (3,3) element (2.13), in {qb}"));
    // φa
    let rzb = rot_z(b, jb);
    let kb = mul3(b, &rb, &rzb);
    let kk = mul3(b, &kb, &rc);
    let kv = [kk[0][2], kk[1][2]];
    let mv = [ms[0][2], ms[1][2]];
    let t1 = b.g.mul2(kv[0], mv[0]);
    let t2 = b.g.mul2(kv[1], mv[1]);
    let x = b.g.add2(t1, t2);
    let t1 = b.g.mul2(kv[0], mv[1]);
    let t2 = b.g.mul2(kv[1], mv[0]);
    let y = b.g.sub(t1, t2);
    let (qa, qc) = (b.names[ja.unknown].clone(), b.names[jc.unknown].clone());
    let why =
        format!("the axes of {qa} and {qc} are aligned (a singular wrist): {qa} is free, {qa} ± {qc} is determined");
    b.type4(Vec::new(), ja, [x, y], mv.to_vec(), why, format!("{what}: the third column (2.13), {qa}"));
    // φc
    let rza = rot_z(b, ja);
    let lhs = mul3(b, &transpose(&kk), &transpose(&rza));
    let q = mul3(b, &lhs, &ms);
    b.type4(
        Vec::new(),
        jc,
        [q[0][0], q[1][0]],
        vec![],
        String::new(),
        format!("{what}: the first column (2.13), {qc}"),
    );
}
