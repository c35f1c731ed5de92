//! Numeric verification of the link velocities (`vel`), accelerations (`acc`) and JpQp
//! (`jpqp`) over every std and example robot, fixed and with a mobile base: against central
//! differences of an independent nalgebra product of the elementary transforms (1.3) along a
//! trajectory q(t) = q0 + v t + a t²/2, against an independent numeric Jacobian (J̇q̇), and the
//! listings against direct evaluation of their outputs.

mod common;

use common::*;

use std::collections::HashMap;

use nalgebra::{Matrix3, Matrix4, Vector3};
use robotc_ir::{Expr, FrameRole, Robot, Sigma};
use robotc_models::kinematic::accelerations::acceleration_model;
use robotc_models::kinematic::jpqp::jpqp_model;
use robotc_models::kinematic::velocities::velocity_model;
use robotc_models::{ModelListing, ModelOptions, SymbolMap};
use robotc_symbolic::evaluate;

/// The robot with a mobile base: W, WP, V, VP symbolic, as `base mobile` gives them.
fn mobile(robot: &Robot) -> Robot {
    let mut r = robot.clone();
    let sym3 = |p: &str| [1, 2, 3].map(|i| Expr::sym(format!("{p}{i}")));
    r.base.w = sym3("W");
    r.base.wp = sym3("WP");
    r.base.v = sym3("V");
    r.base.vp = sym3("VP");
    r
}

/// A state: symbol values (parameters, free constants, base motion) and the trajectory
/// q(t) = q0 + v t + a t²/2 of every joint variable.
struct State {
    constants: HashMap<String, f64>,
    /// (q name, q̇ name, q̈ name, q0, v, a)
    joints: Vec<(String, String, String, f64, f64, f64)>,
}

impl State {
    fn new(robot: &Robot, rng: &mut Rng) -> State {
        let map = SymbolMap::new(robot);
        let mut joints = Vec::new();
        for f in &robot.frames {
            if let Some(v) = &f.joint {
                joints.push((
                    v.q.clone(),
                    v.qp.clone(),
                    v.qdp.clone(),
                    rng.range(-1.5, 1.5),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ));
            }
        }
        let mut constants = HashMap::new();
        let b = &robot.base;
        let exprs = robot
            .frames
            .iter()
            .flat_map(|f| f.params())
            .chain(b.z.iter().flatten())
            .chain(b.w.iter().chain(&b.wp).chain(&b.v).chain(&b.vp));
        for e in exprs {
            for s in e.symbols() {
                if !constants.contains_key(s) && !joints.iter().any(|j| j.0 == s) {
                    let v = map.get(s).1.unwrap_or_else(|| rng.range(-1.5, 1.5));
                    constants.insert(s.to_string(), v);
                }
            }
        }
        State { constants, joints }
    }

    /// Every symbol's value at time t (q̇, q̈ at t too; q̈ scaled by `qdp`).
    fn at(&self, t: f64, qdp: f64) -> HashMap<String, f64> {
        let mut out = self.constants.clone();
        for (q, qp, qd, q0, v, a) in &self.joints {
            out.insert(q.clone(), q0 + v * t + a * t * t / 2.0);
            out.insert(qp.clone(), v + a * t);
            out.insert(qd.clone(), a * qdp);
        }
        out
    }

    /// The base motion at rest (WP, VP set to zero).
    fn without_base_accelerations(&self) -> State {
        let mut constants = self.constants.clone();
        for k in 1..=3 {
            for p in ["WP", "VP"] {
                if let Some(v) = constants.get_mut(&format!("{p}{k}")) {
                    *v = 0.0;
                }
            }
        }
        State { constants, joints: self.joints.clone() }
    }
}

/// 0Tj by the IR's own path to the base.
fn t0(robot: &Robot, j: usize, values: &HashMap<String, f64>) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    for &x in robot.path_to_base(j).iter().rev().skip(1) {
        t *= elementary(robot, x, values);
    }
    t
}

fn rot(t: &Matrix4<f64>) -> Matrix3<f64> {
    t.fixed_view::<3, 3>(0, 0).into_owned()
}

fn pos(t: &Matrix4<f64>) -> Vector3<f64> {
    t.fixed_view::<3, 1>(0, 3).into_owned()
}

fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]) / 2.0
}

fn base_vec(values: &HashMap<String, f64>, p: &str) -> Vector3<f64> {
    let get = |k: usize| values.get(&format!("{p}{k}")).copied().unwrap_or(0.0);
    Vector3::new(get(1), get(2), get(3))
}

/// The motion of frame j at t = 0, relative to frame 0 and in frame 0, by central
/// differences: (0Aj, 0Pj, ṗ, p̈, ω, ω̇).
struct Numeric {
    a: Matrix3<f64>,
    p: Vector3<f64>,
    pd: Vector3<f64>,
    pdd: Vector3<f64>,
    w: Vector3<f64>,
    wd: Vector3<f64>,
}

fn numeric(robot: &Robot, state: &State, j: usize) -> Numeric {
    let at = |t: f64| t0(robot, j, &state.at(t, 1.0));
    let h1 = 1e-5;
    let (tp, tm, t) = (at(h1), at(-h1), at(0.0));
    let a = rot(&t);
    let p = pos(&t);
    let pd = (pos(&tp) - pos(&tm)) / (2.0 * h1);
    let rd = (rot(&tp) - rot(&tm)) / (2.0 * h1);
    let w = vee(&(rd * a.transpose()));
    let h2 = 1e-4;
    let (tp, tm) = (at(h2), at(-h2));
    let pdd = (pos(&tp) - 2.0 * p + pos(&tm)) / (h2 * h2);
    let rdd = (rot(&tp) - 2.0 * a + rot(&tm)) / (h2 * h2);
    // Ṡ = R̈Rᵀ + ṘṘᵀ with S = ṘRᵀ = [ω×]; ṘṘᵀ is symmetric
    let wd = vee(&(rdd * a.transpose()));
    Numeric { a, p, pd, pdd, w, wd }
}

fn values_of(l: &ModelListing, values: &HashMap<String, f64>) -> HashMap<String, f64> {
    let named: HashMap<String, f64> =
        l.run(&|s| values.get(&l.graph.symbol_info(s).name).copied()).unwrap().into_iter().collect();
    // the listing computes what its outputs' full expressions give
    let ids: Vec<_> = l.outputs.iter().map(|(_, e)| *e).collect();
    let direct = evaluate(&l.graph, &ids, &|s| values.get(&l.graph.symbol_info(s).name).copied()).unwrap();
    assert_eq!(named.len(), l.outputs.len());
    for ((name, _), d) in l.outputs.iter().zip(direct) {
        let r = named[name];
        assert!((r - d).abs() <= 1e-9 * (1.0 + d.abs()), "{name}: listing {r} vs direct {d}");
    }
    named
}

fn vec3(named: &HashMap<String, f64>, prefix: &str, j: usize) -> Vector3<f64> {
    Vector3::from_fn(|k, _| named[&format!("{prefix}{}{j}", k + 1)])
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64, what: &str) {
    let err = (a - b).abs().max();
    let scale = 1.0 + b.abs().max();
    assert!(err <= tol * scale, "{what}: error {err:e}\n model {a}\n check {b}");
}

fn tree_frames(robot: &Robot) -> Vec<usize> {
    robot.frames.iter().filter(|f| f.role == FrameRole::Tree).map(|f| f.j).collect()
}

/// vel and acc against the numeric differentiation, with the base motion of `state`
/// (absolute motion of frame j in frame 0: V0 + ω0 × p + ṗ; ω0 + ω; V̇0 + ω̇0 × p +
/// ω0 × (ω0 × p) + 2 ω0 × ṗ + p̈; ω̇0 + ω0 × ω + ω̇).
fn check_motion(name: &str, robot: &Robot, state: &State) -> usize {
    let o = ModelOptions::default();
    let values = state.at(0.0, 1.0);
    let vel = values_of(&velocity_model(robot, &["*"], &o), &values);
    let acc = values_of(&acceleration_model(robot, &["*"], &o), &values);
    let (w0, wp0, v0, vp0) =
        (base_vec(&values, "W"), base_vec(&values, "WP"), base_vec(&values, "V"), base_vec(&values, "VP"));
    let mut checked = 0;
    for j in tree_frames(robot) {
        let n = numeric(robot, state, j);
        let what = |s: &str| format!("{name} {} frame {j}: {s}", robot.name);
        close(&(n.a * vec3(&vel, "W", j)), &(w0 + n.w), 1e-7, &what("ω"));
        close(&(n.a * vec3(&vel, "V", j)), &(v0 + w0.cross(&n.p) + n.pd), 1e-7, &what("V"));
        let wd = wp0 + w0.cross(&n.w) + n.wd;
        close(&(n.a * vec3(&acc, "WP", j)), &wd, 1e-5, &what("ω̇"));
        let vd = vp0 + wp0.cross(&n.p) + w0.cross(&w0.cross(&n.p)) + 2.0 * w0.cross(&n.pd) + n.pdd;
        close(&(n.a * vec3(&acc, "VP", j)), &vd, 1e-5, &what("V̇"));
        checked += 1;
    }
    checked
}

/// 0Jk(q): columns over the joints of the path of k: revolute [a × (pk − pm); a], prismatic
/// [a; 0], with a the z axis of 0Tm (2.3: the Jacobian from the elementary transforms).
fn jacobian(robot: &Robot, k: usize, values: &HashMap<String, f64>) -> Vec<(usize, [f64; 6])> {
    let pk = pos(&t0(robot, k, values));
    let mut cols = Vec::new();
    for &m in robot.path_to_base(k).iter().filter(|&&m| m > 0) {
        let f = robot.frame(m).unwrap();
        let tm = t0(robot, m, values);
        let a: Vector3<f64> = rot(&tm).column(2).into_owned();
        let col = match f.sigma {
            Sigma::Revolute => {
                let l = a.cross(&(pk - pos(&tm)));
                [l.x, l.y, l.z, a.x, a.y, a.z]
            }
            Sigma::Prismatic => [a.x, a.y, a.z, 0.0, 0.0, 0.0],
            Sigma::Fixed => continue,
        };
        cols.push((m, col));
    }
    cols
}

/// J̇q̇ of frame k in frame 0 by central differences of `jacobian` along q0 + v t.
fn jdot_qdot(robot: &Robot, state: &State, k: usize) -> [f64; 6] {
    let h = 1e-5;
    let at = |t: f64| {
        let mut v = state.constants.clone();
        for (q, _, _, q0, vel, _) in &state.joints {
            v.insert(q.clone(), q0 + vel * t);
        }
        v
    };
    let qp = |m: usize| {
        let q = &robot.frame(m).unwrap().joint.as_ref().unwrap().q;
        state.joints.iter().find(|j| &j.0 == q).unwrap().4
    };
    let (jp, jm) = (jacobian(robot, k, &at(h)), jacobian(robot, k, &at(-h)));
    let mut out = [0.0; 6];
    for ((m, cp), (_, cm)) in jp.iter().zip(&jm) {
        for r in 0..6 {
            out[r] += (cp[r] - cm[r]) / (2.0 * h) * qp(*m);
        }
    }
    out
}

fn check_jpqp(name: &str, robot: &Robot, state: &State, against_jacobian: bool) {
    let o = ModelOptions::default();
    let rest = state.without_base_accelerations();
    let values = rest.at(0.0, 0.0);
    let jpqp = values_of(&jpqp_model(robot, &["*"], &o), &values);
    let acc = values_of(&acceleration_model(robot, &["*"], &o), &values);
    for j in tree_frames(robot) {
        let what = |s: &str| format!("{name} {} frame {j}: {s}", robot.name);
        close(&vec3(&jpqp, "VPJ", j), &vec3(&acc, "VP", j), 1e-9, &what("VPJ = VP at q̈ = 0"));
        close(&vec3(&jpqp, "WPJ", j), &vec3(&acc, "WP", j), 1e-9, &what("WPJ = WP at q̈ = 0"));
        if against_jacobian {
            let a = rot(&t0(robot, j, &values));
            let jd = jdot_qdot(robot, state, j);
            close(&(a * vec3(&jpqp, "VPJ", j)), &Vector3::new(jd[0], jd[1], jd[2]), 1e-6, &what("VPJ = J̇q̇"));
            close(&(a * vec3(&jpqp, "WPJ", j)), &Vector3::new(jd[3], jd[4], jd[5]), 1e-6, &what("WPJ = J̇q̇"));
        }
    }
}

#[test]
fn velocities_and_accelerations_are_the_derivatives_of_the_geometric_model() {
    let mut checked = 0;
    let mut prismatic = false;
    let mut fixed = false;
    let mut trees = false;
    for (file, robot) in all_robots() {
        prismatic |= robot.frames.iter().any(|f| f.role == FrameRole::Tree && f.sigma == Sigma::Prismatic);
        fixed |= robot.frames.iter().any(|f| f.role == FrameRole::Tree && f.sigma == Sigma::Fixed);
        trees |= robot.frames.iter().any(|f| f.role == FrameRole::Tree && f.ant + 1 != f.j);
        for seed in [1, 7] {
            let mut rng = Rng(seed);
            let state = State::new(&robot, &mut rng);
            checked += check_motion(&file, &robot, &state);
            let m = mobile(&robot);
            let state = State::new(&m, &mut rng);
            checked += check_motion(&format!("{file} (mobile)"), &m, &state);
        }
    }
    assert!(prismatic && fixed && trees, "the robots cover prismatic joints, fixed frames and trees");
    assert!(checked > 100, "{checked} frames checked");
}

#[test]
fn jpqp_is_the_acceleration_at_zero_joint_acceleration_and_jdot_qdot() {
    let mut against_jacobian = 0;
    for (file, robot) in all_robots() {
        let mut rng = Rng(3);
        let state = State::new(&robot, &mut rng);
        let fixed_base = robot.base.w.iter().chain(&robot.base.v).all(|e| e.is_zero());
        check_jpqp(&file, &robot, &state, fixed_base);
        against_jacobian += usize::from(fixed_base);
        let m = mobile(&robot);
        let state = State::new(&m, &mut rng);
        check_jpqp(&format!("{file} (mobile)"), &m, &state, false);
    }
    assert!(against_jacobian >= 10, "{against_jacobian} robots checked against J̇q̇");
}

#[test]
fn closed_loops_are_computed_on_the_equivalent_tree() {
    let robots = all_robots();
    let closed: Vec<_> = robots.iter().filter(|(_, r)| !r.loops.is_empty()).collect();
    assert!(!closed.is_empty(), "the std robots hold closed loops");
    for (file, robot) in &closed {
        let l = velocity_model(robot, &["*"], &ModelOptions::default());
        let frames: Vec<usize> = tree_frames(robot);
        assert_eq!(l.outputs.len(), 6 * frames.len(), "{file}: 6 outputs for each tree frame");
        for f in robot.frames.iter().filter(|f| f.role != FrameRole::Tree) {
            assert!(!l.outputs.iter().any(|(n, _)| n == &format!("W1{}", f.j)), "{file}: no cut frame");
        }
    }
}

#[test]
fn mobile_base_moves_frame_one() {
    let path = workspace().join("std/robots/mobile_planar.symo");
    let text = std::fs::read_to_string(&path).unwrap();
    let at = text.find("robot MobilePlanar {").unwrap() + "robot MobilePlanar {".len();
    let text = format!("{}\n    base mobile\n{}", &text[..at], &text[at..]);
    let robot = robots_of_text("mobile.symo", text).remove(0);
    assert!(matches!(&robot.base.w[2], Expr::Sym(s) if s == "W3"), "base mobile gives W1..W3");
    let frame1 = ["W11", "W21", "W31", "V11", "V21", "V31"];
    let l = velocity_model(&robot, &frame1, &ModelOptions::default());
    let mut rng = Rng(11);
    let state = State::new(&robot, &mut rng);
    let values = state.at(0.0, 1.0);
    let named = values_of(&l, &values);
    // frame 1: prismatic along y0: 1V1 = 1A0 (V0 + ω0 × 0P1) + q̇1 a1, 1ω1 = 1A0 ω0
    let t1 = t0(&robot, 1, &values);
    let (a, p) = (rot(&t1), pos(&t1));
    let (w0, v0) = (base_vec(&values, "W"), base_vec(&values, "V"));
    assert!(w0.norm() > 0.1 && v0.norm() > 0.1);
    let qp1 = values[&robot.frame(1).unwrap().joint.as_ref().unwrap().qp];
    let v = a.transpose() * (v0 + w0.cross(&p)) + Vector3::new(0.0, 0.0, qp1);
    close(&vec3(&named, "V", 1), &v, 1e-12, "1V1 with the base motion");
    close(&vec3(&named, "W", 1), &(a.transpose() * w0), 1e-12, "1ω1 = 1A0 ω0");
    let outputs: Vec<&str> = l.outputs.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(outputs, frame1);
    // the base symbols are inputs of the listing
    for b in ["W1", "W2", "W3", "V1", "V2", "V3"] {
        assert!(l.graph.symbol_by_name(b).is_some(), "{b} is used");
    }
    // fixed base: the same frame without base motion
    let fixed = robots_of(&path).remove(0);
    let f = values_of(&velocity_model(&fixed, &frame1, &ModelOptions::default()), &values);
    close(&vec3(&f, "V", 1), &Vector3::new(0.0, 0.0, qp1), 1e-12, "fixed base: 1V1 = q̇1 a1");
}

#[test]
fn rx90_listings() {
    let robot = robots_of(&workspace().join("std/robots/rx90.symo")).remove(0);
    let o = ModelOptions::default();
    for (model, l) in [
        ("vel", velocity_model(&robot, &["*"], &o)),
        ("acc", acceleration_model(&robot, &["*"], &o)),
        ("jpqp", jpqp_model(&robot, &["*"], &o)),
    ] {
        println!("== {model}: before {}\n   after {}\n{}", l.before, l.after, l.listing());
        assert_eq!(l.outputs.len(), 36, "{model}: 6 outputs for each of the 6 frames");
        assert!(l.after.mul < l.before.mul, "{model}: the listing is cheaper than the expanded outputs");
        let names: Vec<&str> = l.assignments[..l.intermediates].iter().map(|a| a.name.as_str()).collect();
        assert!(names.contains(&"S2") && names.contains(&"C2"), "{model}: {names:?}");
        if model != "vel" {
            assert!(names.iter().any(|n| n.starts_with("WI")), "{model}: {names:?}");
        }
    }
}
