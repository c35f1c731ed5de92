//! Pieper's method (2.3.6, 5.5.3): the inverse geometric model of a 6-DOF chain with three
//! consecutive revolute joints whose axes meet in one point (a spherical joint), or with three
//! prismatic joints; the position problem (2.12), then the orientation problem (2.13).
//!
//! # What is recognised
//!
//! Each factor of the chain is Fk = Ak·Jk(qk), Ak constant and Jk = Rot(z, qk) or
//! Trans(z, qk) ([`algebra`]).
//!
//! - **A spherical joint at k, k+1, k+2** (k = 4, the wrist, first; then 1, 2, 3): the axes of
//!   k and k+1 meet (the guide's d5 = 0 for the wrist), the axis of k+2 passes through that
//!   point C (d6 = r5 = 0) and no two of them are parallel (Sα5·Sα6 ≠ 0). This is checked on
//!   the constant factors, symbolically, with a numeric probe for what does not simplify to 0
//!   (numeric parameters at their values, symbolic ones generic). C is fixed on the link
//!   before the group and on the link after it, so F1 … F(k−1)·C = U0·(F(k+3) … F6)⁻¹·C: three
//!   equations in the three other joints, written as one chain Ja·B1·Jb·B2·Jc·x = y
//!   ([`position`]; for k = 1 this is the reversed chain, the centre seen from the tip through
//!   U0⁻¹; for k = 2, 3 the chain goes from the tip through U0⁻¹ to the base). Then the
//!   orientation of the group, [`orientation`].
//! - **Three prismatic joints** anywhere: the orientation depends on the three revolute joints
//!   only ([`orientation`], the same solver), then the position is linear in the three
//!   prismatic variables (type 1, by Cramer's rule, the determinant nonzero).
//!
//! # Equation types (table 2.2, [`forms`])
//!
//! Position: type 3 (or 2 for a prismatic joint) when the first two axes of the three meet or
//! are parallel (RX-90, PUMA 560, Stanford: two solutions, then two; the chain is taken in the
//! direction that gives this form when one does), else the quartic, type 6 in tan(θ/2) (type 5
//! in r), every real root; the next joint by type 4, the first by type 4. A prismatic middle
//! joint: type 1 for it, after the quartic (or quadratic) in the innermost one. Prismatic outer
//! joints around a revolute one (PRP): the quartic in the innermost slide (type 5), the middle
//! angle by type 4, the outer slide by type 1.
//! Orientation: type 3 for the middle angle, type 4 for the outer two. A general arm with a
//! spherical wrist has up to 4 × 2 = 8 solutions.
//!
//! Degenerate cases are families ([`super::Free`]): the centre on the first axis (the
//! shoulder singularity), on the second axis, and the singular wrist (the first and last axes
//! of the group aligned: the first angle free, the sum determined).
//!
//! # What is refused
//!
//! A chain with other than 6 unknowns or fewer than all of s, n, a, P to satisfy; a chain
//! with no three consecutive revolute joints with concurrent axes and not three prismatic
//! joints; a position problem with a prismatic middle joint perpendicular to the first axis,
//! prismatic joints at both ends whose equations are dependent, or first two axes that coincide; three prismatic
//! joints with dependent axes, or revolute ones of which two consecutive are parallel. The hint
//! is Paul's method or the general one.

mod algebra;
mod forms;
mod orientation;
mod position;

use robotc_symbolic::{ExprId, Graph};

use super::{ClosedForm, Method, Problem, Refusal};
use algebra::{Joint, Probe, Vec3, constant_part, point, rotation, translation, z_axis};
use forms::Builder;
use position::Chain3;

/// The inverse geometric model of `problem` by Pieper's method.
pub fn pieper(problem: &Problem) -> Result<ClosedForm, Refusal> {
    let names: Vec<&str> = problem.unknowns.iter().map(|u| u.name.as_str()).collect();
    if problem.unknowns.len() != 6 || problem.satisfy != super::Elements::ALL {
        return Err(Refusal {
            obstacle: format!(
                "Pieper's method solves six joint variables for the whole location (this chain: {} — {}; satisfied: {})",
                names.len(),
                names.join(", "),
                problem.satisfy
            ),
            hint: Some("Paul's method handles fewer joints and partial locations: --model pau".to_string()),
        });
    }
    let mut g = problem.graph.clone();
    let probe = Probe::new(problem, &g);
    let joints: Vec<Joint> = problem
        .unknowns
        .iter()
        .enumerate()
        .map(|(k, u)| Joint { unknown: k, prismatic: u.prismatic, symbol: u.symbol, sign: 1 })
        .collect();
    let a: Vec<Mat4> = problem.factors.iter().zip(&joints).map(|(f, j)| constant_part(&mut g, f, j.symbol)).collect();
    let mut why = Vec::new();
    for first in [3usize, 0, 1, 2] {
        let group = [first, first + 1, first + 2];
        let label = group.map(|k| names[k]).join(", ");
        let centre = match spherical(&mut g, &probe, &a, &joints, group) {
            Ok(c) => c,
            Err(e) => {
                why.push(format!("{label}: {e}"));
                continue;
            }
        };
        match spherical_model(problem, g.clone(), &probe, &a, &joints, group, centre) {
            Ok(m) => return Ok(m),
            Err(e) => why.push(format!("{label} meet, but {e}")),
        }
    }
    let prismatic: Vec<usize> = joints.iter().filter(|j| j.prismatic).map(|j| j.unknown).collect();
    if prismatic.len() == 3 {
        match three_prismatic(problem, g, &probe, &a, &joints) {
            Ok(m) => return Ok(m),
            Err(e) => why.push(e),
        }
    } else {
        why.push(format!("{} prismatic joints, not three", prismatic.len()));
    }
    Err(Refusal {
        obstacle: format!("no three intersecting revolute axes and no three prismatic joints ({})", why.join("; ")),
        hint: Some("Paul's method (--model pau) or the general method (--model rag)".to_string()),
    })
}

use crate::geometric::Mat4;

/// The centre C of the spherical joint `group`: its coordinates on the axis of the first
/// joint in the frame after A(first), and in the frame after the last joint.
fn spherical(
    g: &mut Graph,
    probe: &Probe,
    a: &[Mat4],
    joints: &[Joint],
    group: [usize; 3],
) -> Result<(Vec3, Vec3), String> {
    if group.iter().any(|&k| joints[k].prismatic) {
        return Err("not three revolute joints".to_string());
    }
    let [_, j1, j2] = group;
    // the axis of j1 in the frame of the first joint: it meets z at (0, 0, c)
    let t = translation(&a[j1]);
    let e = z_axis(&a[j1]);
    let (ex2, ey2) = (g.pow(e[0], 2), g.pow(e[1], 2));
    let n = g.add2(ex2, ey2);
    if probe.zero(g, n) {
        return Err("the first two axes are parallel".to_string());
    }
    let (p, q) = (g.mul2(t[0], e[0]), g.mul2(t[1], e[1]));
    let num = g.add2(p, q);
    let neg = g.neg(num);
    let c = g.div(neg, n);
    let rx = g.mul2(c, e[0]);
    let rx = g.add2(t[0], rx);
    let ry = g.mul2(c, e[1]);
    let ry = g.add2(t[1], ry);
    if !probe.all_zero(g, &[rx, ry]) {
        return Err("the first two axes do not meet".to_string());
    }
    let zero = g.int(0);
    let centre = [zero, zero, c];
    let inv1 = a[j1].rigid_inverse(g);
    let c1 = point(g, &inv1, centre);
    let e2 = z_axis(&a[j2]);
    let (ex2, ey2) = (g.pow(e2[0], 2), g.pow(e2[1], 2));
    let n2 = g.add2(ex2, ey2);
    if probe.zero(g, n2) {
        return Err("the last two axes are parallel".to_string());
    }
    let inv2 = a[j2].rigid_inverse(g);
    let c2 = point(g, &inv2, c1);
    if !probe.all_zero(g, &c2[..2]) {
        return Err("the third axis does not pass through the point where the first two meet".to_string());
    }
    Ok((centre, c2))
}

fn product(g: &mut Graph, ms: &[Mat4]) -> Mat4 {
    let mut t = Mat4::identity(g);
    for m in ms {
        t = t.mul(g, m);
    }
    t
}

/// The position chain of a spherical joint at `group`: post·U0⁻¹·pre·p = C(tip side), each
/// factor with its inverse (U0⁻¹·A1 ↔ A1⁻¹·U0).
fn spherical_chain(
    g: &mut Graph,
    problem: &Problem,
    a: &[Mat4],
    joints: &[Joint],
    group: [usize; 3],
    centre: (Vec3, Vec3),
) -> Chain3 {
    let [first, _, last] = group;
    let u0 = problem.desired;
    let u0i = u0.rigid_inverse(g);
    // the point on the side of the base, in the frame after J(first − 1)
    let p = point(g, &a[first], centre.0);
    let mut seq: Vec<(Mat4, Mat4, Joint)> = Vec::new();
    for k in (last + 1)..6 {
        let inv = a[k].rigid_inverse(g);
        seq.push((a[k], inv, joints[k]));
    }
    let x = if first == 0 {
        point(g, &u0i, p)
    } else {
        let b = u0i.mul(g, &a[0]);
        let a0i = a[0].rigid_inverse(g);
        let bi = a0i.mul(g, &u0);
        seq.push((b, bi, joints[0]));
        for k in 1..first {
            let inv = a[k].rigid_inverse(g);
            seq.push((a[k], inv, joints[k]));
        }
        p
    };
    let y = point(g, &seq[0].1, centre.1);
    Chain3 {
        joints: [seq[0].2, seq[1].2, seq[2].2],
        between: [seq[1].0, seq[2].0],
        inverses: [seq[1].1, seq[2].1],
        x,
        y,
    }
}

#[allow(clippy::too_many_arguments)]
fn spherical_model(
    problem: &Problem,
    g: Graph,
    probe: &Probe,
    a: &[Mat4],
    joints: &[Joint],
    group: [usize; 3],
    centre: (Vec3, Vec3),
) -> Result<ClosedForm, String> {
    let names: Vec<String> = problem.unknowns.iter().map(|u| u.name.clone()).collect();
    let mut b = Builder { g, steps: Vec::new(), names: names.clone() };
    let chain = spherical_chain(&mut b.g, problem, a, joints, group, centre);
    let reversed = chain.reversed();
    let forward = position::classify(&mut b.g, probe, &chain);
    let backward = position::classify(&mut b.g, probe, &reversed);
    let (chain, form) = match (forward, backward) {
        (Ok(f), Ok(r)) if r.degree() < f.degree() => (reversed, r),
        (Ok(f), _) => (chain, f),
        (_, Ok(r)) => (reversed, r),
        (Err(e), Err(_)) => return Err(format!("the position problem is not of a form solved here: {e}")),
    };
    let group_names = group.map(|k| names[k].as_str()).join(", ");
    let others: Vec<&str> = chain.joints.iter().map(|j| names[j.unknown].as_str()).collect();
    let what = format!("position of the centre of {group_names}");
    position::solve(&mut b, &chain, form, &what);
    // orientation (2.13): M = [R(F1 … F(k−1))·R(A(k))]ᵀ·R(U0)·R(F(k+3) … F6)ᵀ
    let [first, mid, last] = group;
    let mut before: Vec<Mat4> = problem.factors[..first].to_vec();
    before.push(a[first]);
    let pre = product(&mut b.g, &before);
    let post = product(&mut b.g, &problem.factors[last + 1..]);
    let m = orientation_target(&mut b.g, &pre, &problem.desired, &post);
    orientation::solve(
        &mut b,
        probe,
        m,
        &a[mid],
        &a[last],
        group.map(|k| joints[k]),
        &format!("orientation of {group_names}"),
    );
    let notes = vec![
        format!("the axes of {group_names} meet in one point (a spherical joint, 2.3.6)"),
        format!(
            "position (2.12): {} from the centre of the spherical joint ({} solutions in general), then orientation (2.13): {group_names} (2 solutions)",
            others.join(", "),
            form.degree()
        ),
    ];
    Ok(finish(problem, b, notes))
}

/// Rᵀ(pre)·R(U0)·Rᵀ(post), 3 × 3.
fn orientation_target(g: &mut Graph, pre: &Mat4, u0: &Mat4, post: &Mat4) -> [[ExprId; 3]; 3] {
    let pre = rotation(g, pre).rigid_inverse(g);
    let post = rotation(g, post).rigid_inverse(g);
    let u = rotation(g, u0);
    let m = pre.mul(g, &u).mul(g, &post);
    std::array::from_fn(|r| std::array::from_fn(|s| m.m[r][s]))
}

fn finish(problem: &Problem, b: Builder, notes: Vec<String>) -> ClosedForm {
    ClosedForm {
        robot: problem.robot.clone(),
        method: Method::Pieper,
        graph: b.g,
        unknowns: problem.unknowns.clone(),
        preamble: problem.preamble.clone(),
        steps: b.steps,
        notes,
    }
}

/// Three prismatic joints: the orientation from the three revolute ones, then the position,
/// linear in the prismatic variables.
fn three_prismatic(
    problem: &Problem,
    g: Graph,
    probe: &Probe,
    a: &[Mat4],
    joints: &[Joint],
) -> Result<ClosedForm, String> {
    let names: Vec<String> = problem.unknowns.iter().map(|u| u.name.clone()).collect();
    let mut b = Builder { g, steps: Vec::new(), names: names.clone() };
    let rev: Vec<usize> = joints.iter().filter(|j| !j.prismatic).map(|j| j.unknown).collect();
    let pri: Vec<usize> = joints.iter().filter(|j| j.prismatic).map(|j| j.unknown).collect();
    // the rotations between the revolute joints (a prismatic factor rotates by its Ak only)
    let rots: Vec<Mat4> = a.iter().map(|m| rotation(&mut b.g, m)).collect();
    let pre = product(&mut b.g, &rots[..=rev[0]]);
    let rb = product(&mut b.g, &rots[rev[0] + 1..=rev[1]]);
    let rc = product(&mut b.g, &rots[rev[1] + 1..=rev[2]]);
    let post = product(&mut b.g, &rots[rev[2] + 1..]);
    // the middle angle needs the axes not parallel: Rb·z and Rc·z off z
    for (m, what) in [(&rb, "first two"), (&rc, "last two")] {
        let e = z_axis(m);
        if probe.all_zero(&b.g, &e[..2]) {
            return Err(format!("three prismatic joints, but the {what} revolute axes are parallel"));
        }
    }
    let m = orientation_target(&mut b.g, &pre, &problem.desired, &post);
    let rev_names = rev.iter().map(|&k| names[k].as_str()).collect::<Vec<_>>().join(", ");
    orientation::solve(
        &mut b,
        probe,
        m,
        &rb,
        &rc,
        [joints[rev[0]], joints[rev[1]], joints[rev[2]]],
        &format!("orientation of {rev_names}"),
    );
    // P(U0) = Σ r_k·(R(F1 … F(k−1)·A_k)·z) + P at r = 0
    let mut t = Mat4::identity(&mut b.g);
    let mut columns: Vec<Vec3> = Vec::new();
    for (k, f) in problem.factors.iter().enumerate() {
        if joints[k].prismatic {
            let with = t.mul(&mut b.g, &a[k]);
            columns.push(z_axis(&with));
            t = with;
        } else {
            t = t.mul(&mut b.g, f);
        }
    }
    let p0 = translation(&t);
    let pd = translation(&problem.desired);
    let rhs: Vec3 = std::array::from_fn(|r| b.g.sub(pd[r], p0[r]));
    let det3 = |g: &mut Graph, c: [Vec3; 3]| {
        let m = |g: &mut Graph, i: usize, j: usize, k: usize| {
            let p = g.mul(&[c[0][i], c[1][j], c[2][k]]);
            let q = g.mul(&[c[0][i], c[1][k], c[2][j]]);
            g.sub(p, q)
        };
        let terms = [m(g, 0, 1, 2), m(g, 1, 2, 0), m(g, 2, 0, 1)];
        g.add(&terms)
    };
    let cols = [columns[0], columns[1], columns[2]];
    let d = det3(&mut b.g, cols);
    if probe.zero(&b.g, d) {
        return Err("three prismatic joints, but their axes are dependent".to_string());
    }
    let k = b.next_number();
    let mut pre_named = Vec::new();
    let mut named = cols;
    for (i, col) in named.iter_mut().enumerate() {
        for (r, cell) in col.iter_mut().enumerate() {
            *cell = b.name(&mut pre_named, &format!("E{k}{}{}", r + 1, i + 1), *cell);
        }
    }
    let rhs = rhs.map(|e| e);
    let mut rn = rhs;
    for (r, cell) in rn.iter_mut().enumerate() {
        *cell = b.name(&mut pre_named, &format!("W{k}{}", r + 1), *cell);
    }
    let dn = det3(&mut b.g, named);
    let mut first = Some(pre_named);
    for (i, &p) in pri.iter().enumerate() {
        let mut c = named;
        c[i] = rn;
        let di = det3(&mut b.g, c);
        let ndi = b.g.neg(di);
        let source = format!(
            "the position (2.12), linear in {}: Cramer's rule for {}",
            pri.iter().map(|&k| names[k].as_str()).collect::<Vec<_>>().join(", "),
            names[p]
        );
        b.type1(first.take().unwrap_or_default(), joints[p], [dn, ndi], source);
    }
    let notes = vec![format!(
        "three prismatic joints ({}): the orientation from {rev_names} (2 solutions), then the position, linear",
        pri.iter().map(|&k| names[k].as_str()).collect::<Vec<_>>().join(", ")
    )];
    Ok(finish(problem, b, notes))
}
