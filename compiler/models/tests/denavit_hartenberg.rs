//! The conversion from standard Denavit–Hartenberg parameters to Khalil–Kleinfinger notation
//! (docs/language.md, "From Denavit–Hartenberg"), checked on the UR5 of `std/robots/ur5.symo`:
//!
//! - geometry: the fast geometric model 0T6 of the KK spec, at random q, equals the product of
//!   the published standard-DH matrices Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α), built here
//!   from elementary nalgebra transforms (the tool factor Trans_x(a6) Rot_x(α6) included);
//! - dynamics: centres of mass and inertias given in the DH link frames, moved to the KK frames
//!   as the docs say (rotation Rot_x(α), translation a along x, parallel-axis theorem, first
//!   moments m·c) and written into the spec, give through `robotc_reference` the torques of a
//!   Newton–Euler recursion written here directly in the DH frames (world coordinates, its own
//!   kinematics). The inertial values are random physical ones, not UR's.

mod common;

use common::*;

use std::collections::HashMap;

use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3, Vector3};
use robotc_models::ModelOptions;
use robotc_models::geometric::fast_geometric_model;

/// The published standard DH table of the UR5: (d, a, α) of joints 1–6, θ = q.
const UR5_DH: [(f64, f64, f64); 6] = [
    (0.089159, 0.0, std::f64::consts::FRAC_PI_2),
    (0.0, -0.425, 0.0),
    (0.0, -0.39225, 0.0),
    (0.10915, 0.0, std::f64::consts::FRAC_PI_2),
    (0.09465, 0.0, -std::f64::consts::FRAC_PI_2),
    (0.0823, 0.0, 0.0),
];

const SPEC: &str = include_str!("../../../std/robots/ur5.symo");

/// i-1Ti of standard DH: Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α).
fn dh_matrix(theta: f64, (d, a, alpha): (f64, f64, f64)) -> Matrix4<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), theta).to_homogeneous()
        * Translation3::new(0.0, 0.0, d).to_homogeneous()
        * Translation3::new(a, 0.0, 0.0).to_homogeneous()
        * Rotation3::from_axis_angle(&Vector3::x_axis(), alpha).to_homogeneous()
}

/// 0Ti of every DH frame, i = 0..6.
fn dh_frames(q: &[f64]) -> Vec<Matrix4<f64>> {
    let mut out = vec![Matrix4::identity()];
    for (qi, row) in q.iter().zip(UR5_DH) {
        let last = *out.last().unwrap();
        out.push(last * dh_matrix(*qi, row));
    }
    out
}

#[test]
fn ur5_fast_geometric_model_is_the_product_of_the_dh_matrices() {
    let robots = robots_of_text("ur5.symo", SPEC.to_string());
    let robot = &robots[0];
    assert_eq!(robot.n_frames(), 6, "the UR5 needs no tool frame (a6 = α6 = 0)");
    let fgm = fast_geometric_model(robot, &[(0, 6)], &["*"], &ModelOptions::default());
    let mut rng = Rng(0x5EED_0005);
    for _ in 0..50 {
        let q = rng.vec(6, -3.1, 3.1);
        let mut values = symbol_values(robot, &mut rng);
        for (j, qj) in q.iter().enumerate() {
            values.insert(robot.frames[j].joint.as_ref().unwrap().q.clone(), *qj);
        }
        let named: HashMap<String, f64> =
            fgm.run(&|s| values.get(&fgm.graph.symbol_info(s).name).copied()).unwrap().into_iter().collect();
        let want = dh_frames(&q)[6];
        for r in 0..3 {
            for s in 0..4 {
                let got = named[&format!("T0T6{}{}", r + 1, s + 1)];
                assert!((got - want[(r, s)]).abs() < 1e-12, "q = {q:?}: T0T6[{r}][{s}] = {got}, DH {}", want[(r, s)]);
            }
        }
    }
}

/// Inertial data of a link in its DH frame: mass, centre of mass, inertia about the centre.
struct DhLink {
    m: f64,
    c: Vector3<f64>,
    ic: Matrix3<f64>,
}

fn random_link(rng: &mut Rng) -> DhLink {
    let m = rng.range(0.2, 8.0);
    let c = Vector3::new(rng.range(-0.2, 0.2), rng.range(-0.2, 0.2), rng.range(-0.2, 0.2));
    let p = [rng.range(0.001, 0.03), rng.range(0.001, 0.03), rng.range(0.001, 0.03)];
    let principal = Matrix3::from_diagonal(&Vector3::new(p[1] + p[2], p[0] + p[2], p[0] + p[1])) * m;
    let rot = Rotation3::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
    DhLink { m, c, ic: rot.matrix() * principal * rot.matrix().transpose() }
}

/// The `link` statement of link j in KK frame j, from its data in DH frame j: KK frame j is
/// DH frame j moved by Trans_x(-a_j) Rot_x(-α_j), so a DH vector v is Rot_x(α_j) v + a_j x in
/// KK frame j. Inertia about the KK origin by the parallel-axis theorem, first moments m·c.
fn kk_link(j: usize, link: &DhLink) -> String {
    let (_, a, alpha) = UR5_DH[j - 1];
    let rot = Rotation3::from_axis_angle(&Vector3::x_axis(), alpha);
    let c = rot * link.c + Vector3::new(a, 0.0, 0.0);
    let ic = rot.matrix() * link.ic * rot.matrix().transpose();
    let j_o = ic + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * link.m;
    let ms = c * link.m;
    let inertia = |r: usize, s: usize| format!("{:e} kg*m^2", j_o[(r, s)]);
    let moment = |k: usize| format!("{:e} kg*m", ms[k]);
    format!(
        "    link j{j} {{ XX = {}, XY = {}, XZ = {}, YY = {}, YZ = {}, ZZ = {}, MX = {}, MY = {}, MZ = {}, M = {:e} kg }}\n",
        inertia(0, 0),
        inertia(0, 1),
        inertia(0, 2),
        inertia(1, 1),
        inertia(1, 2),
        inertia(2, 2),
        moment(0),
        moment(1),
        moment(2),
        link.m
    )
}

/// Newton–Euler in world coordinates on the DH frames: link i turns about z(i-1) through
/// o(i-1); its centre and inertia are given in DH frame i. Gravity (0, 0, -G).
fn dh_rnea(links: &[DhLink], q: &[f64], qd: &[f64], qdd: &[f64], gravity: f64) -> Vec<f64> {
    let frames = dh_frames(q);
    let origin = |i: usize| frames[i].fixed_view::<3, 1>(0, 3).into_owned();
    let rotation = |i: usize| frames[i].fixed_view::<3, 3>(0, 0).into_owned();
    let axis = |i: usize| rotation(i) * Vector3::z();
    let (mut w, mut wd) = (Vector3::zeros(), Vector3::zeros());
    // acceleration of o(i-1) as a point of link i-1 (the base: -g, the fictitious gravity)
    let mut a_o = Vector3::new(0.0, 0.0, gravity);
    let mut forces = Vec::new();
    for i in 1..=6 {
        if i > 1 {
            let r = origin(i - 1) - origin(i - 2);
            a_o += wd.cross(&r) + w.cross(&w.cross(&r));
        }
        let z = axis(i - 1);
        let w_prev = w;
        w = w_prev + z * qd[i - 1];
        wd += z * qdd[i - 1] + w_prev.cross(&(z * qd[i - 1]));
        let link = &links[i - 1];
        let c = (frames[i] * link.c.push(1.0)).xyz();
        let rc = c - origin(i - 1);
        let a_c = a_o + wd.cross(&rc) + w.cross(&w.cross(&rc));
        let inertia = rotation(i) * link.ic * rotation(i).transpose();
        forces.push((c, a_c * link.m, inertia * wd + w.cross(&(inertia * w))));
    }
    let (mut f, mut n) = (Vector3::zeros(), Vector3::zeros());
    let mut tau = vec![0.0; 6];
    for i in (1..=6).rev() {
        let (c, big_f, big_n) = forces[i - 1];
        // f, n: the wrench of link i+1 on link i, n about o(i); move it to o(i-1)
        n = big_n + (c - origin(i - 1)).cross(&big_f) + n + (origin(i) - origin(i - 1)).cross(&f);
        f += big_f;
        tau[i - 1] = axis(i - 1).dot(&n);
    }
    tau
}

#[test]
fn inertias_moved_from_dh_frames_give_the_dh_torques() {
    let mut rng = Rng(0xD4_0005);
    for case in 0..10 {
        let links: Vec<DhLink> = (0..6).map(|_| random_link(&mut rng)).collect();
        let body = SPEC.trim_end().strip_suffix('}').expect("the robot ends the file");
        let text: String = [body.to_string()]
            .into_iter()
            .chain(links.iter().enumerate().map(|(k, l)| kk_link(k + 1, l)))
            .chain(["}\n".to_string()])
            .collect();
        let robots = robots_of_text("ur5_dynamics.symo", text);
        let gravity = 9.81;
        let values = |s: &str| match s {
            "G3" => Some(-gravity),
            "G1" | "G2" => Some(0.0),
            s if s.starts_with("IA") || s.starts_with("FV") || s.starts_with("FS") => Some(0.0),
            _ => None,
        };
        let model = robotc_reference::Model::from_robot(&robots[0], &values).expect("numeric links");
        for _ in 0..5 {
            let (q, qd, qdd) = (rng.vec(6, -3.1, 3.1), rng.vec(6, -2.0, 2.0), rng.vec(6, -5.0, 5.0));
            let kk = model.rnea(&q, &qd, &qdd);
            let dh = dh_rnea(&links, &q, &qd, &qdd, gravity);
            for k in 0..6 {
                assert!(
                    (kk[k] - dh[k]).abs() < 1e-9 * (1.0 + dh[k].abs()),
                    "case {case}, joint {}: KK {} vs DH {}\nq = {q:?}",
                    k + 1,
                    kk[k],
                    dh[k]
                );
            }
        }
    }
}
