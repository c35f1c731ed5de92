//! The RX-90 simulated by its generated direct dynamic model under the generated
//! computed-torque law, with exact parameters: the tracking error obeys ë + Kd ė + Kp e = 0
//! (guide 3.124), so with Kp = ω², Kd = 2ω it stays below
//! (|e0| + (|ė0| + ω|e0|) t) e^{−ωt} and, after a set time, below a bound computed from the gains.

use rx90_controller::ctc::{Controller, Gains, Reference};
use rx90_controller::{Link, N, Physical, Robot, Situation, State, ctc_operational, rk4_step};

/// A physically valid RX-90-like arm (masses, centres of mass and inertias of its links).
fn physical() -> Physical {
    let mut links = [
        Link::body(20.0, [0.0, 0.0, -0.1], [0.6, 0.6, 0.4]),
        Link::body(15.0, [0.2, 0.0, 0.05], [0.1, 0.5, 0.5]),
        Link::body(6.0, [0.02, -0.05, 0.01], [0.08, 0.05, 0.08]),
        Link::body(4.0, [0.0, 0.01, -0.15], [0.05, 0.05, 0.01]),
        Link::body(1.0, [0.0, -0.02, 0.0], [0.002, 0.001, 0.002]),
        Link::body(0.5, [0.0, 0.0, 0.05], [0.0005, 0.0005, 0.0003]),
    ];
    for (k, l) in links.iter_mut().enumerate() {
        l.ia = 0.5 / (k + 1) as f64;
        l.fv = 1.0 + 0.2 * k as f64;
        l.fs = 0.5;
    }
    Physical { g3: -9.81, links }
}

/// qd = a sin(ν t) + b per joint.
fn reference(t: f64) -> Reference {
    let a = [0.5, 0.4, 0.3, 0.6, 0.4, 0.8];
    let nu = [1.0, 1.3, 0.7, 1.7, 2.0, 1.1];
    let b = [0.1, -0.4, 0.5, 0.0, 0.8, -0.2];
    Reference {
        q: core::array::from_fn(|k| a[k] * (nu[k] * t).sin() + b[k]),
        qp: core::array::from_fn(|k| a[k] * nu[k] * (nu[k] * t).cos()),
        qdp: core::array::from_fn(|k| -a[k] * nu[k] * nu[k] * (nu[k] * t).sin()),
    }
}

#[test]
fn the_tracking_error_decays_as_the_gains_predict() {
    let physical = physical();
    let omega = [8.0, 8.0, 10.0, 12.0, 12.0, 15.0];
    let controller = Controller::new(physical.ctc_params(), Gains::critically_damped(omega));
    let robot = Robot::new(&physical);
    let r0 = reference(0.0);
    let e0 = [0.2, -0.15, 0.1, -0.3, 0.25, 0.2];
    let ev0 = [0.0, 0.5, -0.4, 0.0, 0.3, -0.6];
    let mut state =
        State { q: core::array::from_fn(|k| r0.q[k] - e0[k]), qp: core::array::from_fn(|k| r0.qp[k] - ev0[k]) };
    let (dt, t_end) = (1e-3, 1.5);
    let steps = (t_end / dt) as usize;
    let bound = |k: usize, t: f64| {
        (f64::abs(e0[k]) + (f64::abs(ev0[k]) + omega[k] * f64::abs(e0[k])) * t) * (-omega[k] * t).exp()
    };
    for step in 0..steps {
        let t = step as f64 * dt;
        state = rk4_step(&robot, &|t, s| controller.torque(s, &reference(t)), t, dt, &state);
        let r = reference(t + dt);
        for k in 0..N {
            let e = r.q[k] - state.q[k];
            assert!(e.abs() <= bound(k, t + dt) + 1e-6, "joint {} at t = {}: |e| = {e} above the bound", k + 1, t + dt);
        }
    }
    // after T the error is below the gains' bound, a thousandth of the initial one
    let r = reference(t_end);
    for k in 0..N {
        let e = (r.q[k] - state.q[k]).abs();
        let b = bound(k, t_end);
        assert!(b < 1e-3 * 0.3, "the gains' bound at T for joint {}: {b}", k + 1);
        assert!(e <= b + 1e-6, "joint {}: |e(T)| = {e} above {b}", k + 1);
    }
}

#[test]
fn the_controller_gives_the_desired_acceleration_when_on_the_trajectory() {
    // on the reference, w = q̈d: the robot under the law accelerates as the reference
    let physical = physical();
    let controller = Controller::new(physical.ctc_params(), Gains::critically_damped([5.0; N]));
    let robot = Robot::new(&physical);
    let r = reference(0.37);
    let s = State { q: r.q, qp: r.qp };
    let qdd = robot.acceleration(&s, &controller.torque(&s, &r));
    for (k, (a, d)) in qdd.iter().zip(&r.qdp).enumerate() {
        assert!((a - d).abs() < 1e-9, "joint {}: {a} vs {d}", k + 1);
    }
}

type M3 = [[f64; 3]; 3];

fn mul(a: &M3, b: &M3) -> M3 {
    core::array::from_fn(|r| core::array::from_fn(|c| (0..3).map(|k| a[r][k] * b[k][c]).sum()))
}

fn rot_x(t: f64) -> M3 {
    let (s, c) = t.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

fn rot_z(t: f64) -> M3 {
    let (s, c) = t.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn column(m: &M3, c: usize) -> [f64; 3] {
    [m[0][c], m[1][c], m[2][c]]
}

/// The operational-space law on a Cartesian target: with exact parameters the position error
/// obeys ë + Kd ė + Kp e = 0 (guide 3.130), so it stays below the critically damped bound; the
/// orientation error (3.133) decays.
#[test]
fn the_operational_space_controller_tracks_a_cartesian_target() {
    let physical = physical();
    let omega = 8.0;
    let controller = ctc_operational::Controller::new(
        physical.operational_params(),
        ctc_operational::Gains::critically_damped([omega; 6]),
    );
    let robot = Robot::new(&physical);
    let q0 = [0.3, -0.5, 0.8, 0.4, 1.0, 0.2];
    let start = Situation::of(&physical, &q0);
    let r0: M3 = core::array::from_fn(|r| [start.s[r], start.n[r], start.a[r]]);
    let rd0 = mul(&r0, &rot_x(0.1));
    let e0 = [0.03, -0.02, 0.025];
    let (amp, nu, beta) = ([0.05, 0.04, 0.03], 1.5, 0.15);
    // Pd = P0 + e0 + amp sin(ν t); Rd = R0 Rx(0.1) Rz(β sin(ν t)), ωd along the z of R0 Rx(0.1)
    let target = |t: f64| {
        let rd = mul(&rd0, &rot_z(beta * (nu * t).sin()));
        let axis = column(&rd0, 2);
        let (w, wp) = (beta * nu * (nu * t).cos(), -beta * nu * nu * (nu * t).sin());
        let situation = Situation {
            p: core::array::from_fn(|k| start.p[k] + e0[k] + amp[k] * (nu * t).sin()),
            s: column(&rd, 0),
            n: column(&rd, 1),
            a: column(&rd, 2),
        };
        let velocity: [f64; 6] =
            core::array::from_fn(|k| if k < 3 { amp[k] * nu * (nu * t).cos() } else { axis[k - 3] * w });
        let acceleration: [f64; 6] =
            core::array::from_fn(|k| if k < 3 { -amp[k] * nu * nu * (nu * t).sin() } else { axis[k - 3] * wp });
        (situation, situation.reference(velocity, acceleration))
    };
    let ex0 = start.error(&target(0.0).0);
    let ev0 = target(0.0).1.velocity; // the robot starts at rest
    let bound = |k: usize, t: f64| (ex0[k].abs() + (ev0[k].abs() + omega * ex0[k].abs()) * t) * (-omega * t).exp();
    let mut state = State { q: q0, qp: [0.0; N] };
    let (dt, steps) = (1e-3, 1500);
    for step in 0..steps {
        let t = step as f64 * dt;
        let law = |t: f64, s: &State| controller.torque(&ctc_operational::State { q: s.q, qp: s.qp }, &target(t).1);
        state = rk4_step(&robot, &law, t, dt, &state);
        let ex = Situation::of(&physical, &state.q).error(&target(t + dt).0);
        for (k, e) in ex.iter().take(3).enumerate() {
            assert!(e.abs() <= bound(k, t + dt) + 1e-6, "axis {} at t = {}: |e| = {e}", k + 1, t + dt);
        }
    }
    let ex = Situation::of(&physical, &state.q).error(&target(steps as f64 * dt).0);
    let max = |v: &[f64]| v.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(max(&ex[..3]) < 1e-4, "final position error {:?}", &ex[..3]);
    assert!(max(&ex[3..]) < 1e-2 * max(&ex0[3..]), "final orientation error {:?} from {:?}", &ex[3..], &ex0[3..]);
}
