//! Computed-torque control of the Stäubli RX-90 (SYMORO+ guide 3.6.4) with the modules robotc
//! generates from `rx90.symo`:
//!
//! - [`generated::ctc`]: `robotc model rx90.symo --model ctc --format rust`, the law
//!   Γ = Â(q) w + Ĥ(q, q̇), w = q̈d + Kd (q̇d − q̇) + Kp (qd − q), by Newton–Euler with q̈ = w;
//! - [`generated::ddm`]: `robotc model rx90.symo --model ddm --format rust`, the direct dynamic
//!   model q̈ = f(q, q̇, Γ), which the example uses as the robot;
//! - [`generated::ctc_operational`]: `--model ctc-operational`, the operational-space law
//!   Γ = Â J⁻¹ (W − J̇q̇) + Ĥ, W = Ẍd + Kd (Ẋd − Ẋ) + Kp ex (guide 3.126–3.143);
//! - [`generated::fgm`]: `--model fgm`, 0T6, the situation of the end effector.
//!
//! The generated files are checked in; `compiler/robotc/tests/examples.rs` regenerates them
//! and fails when they are stale. This crate adds the typed layer over their flat inputs: the
//! robot's parameters ([`Params`]), the state and the reference ([`State`], [`Reference`]), a
//! [`Controller`] with `torque(&self, state, reference)` and a [`Robot`] with `acceleration`.
//! Nothing allocates. (The modules are `--format rust`, which calls `f64::sin`; a `no_std`
//! firmware generates `--format rust-no-std` instead, with the `libm` crate.)

pub mod generated {
    //! The modules robotc generated (do not edit: regenerate, see the crate docs).
    #[rustfmt::skip]
    pub mod ctc;
    #[rustfmt::skip]
    pub mod ctc_operational;
    #[rustfmt::skip]
    pub mod ddm;
    #[rustfmt::skip]
    pub mod fgm;
}

use generated::{ctc, ctc_operational, ddm, fgm};

/// The number of joints.
pub const N: usize = 6;

/// The dynamic parameters of one link (the columns of the dynamic table, guide 5.4.1.2):
/// inertia about the origin of the link's frame, first moments, mass, rotor inertia, friction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Link {
    pub xx: f64,
    pub xy: f64,
    pub xz: f64,
    pub yy: f64,
    pub yz: f64,
    pub zz: f64,
    pub mx: f64,
    pub my: f64,
    pub mz: f64,
    pub m: f64,
    pub ia: f64,
    pub fv: f64,
    pub fs: f64,
}

impl Link {
    /// A rigid body: mass `m`, centre of mass `c` in the link's frame, principal central inertia
    /// `i` along the frame's axes, moved to the frame's origin (Huygens–Steiner).
    pub fn body(m: f64, c: [f64; 3], i: [f64; 3]) -> Link {
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        Link {
            xx: i[0] + m * (cc - c[0] * c[0]),
            yy: i[1] + m * (cc - c[1] * c[1]),
            zz: i[2] + m * (cc - c[2] * c[2]),
            xy: -m * c[0] * c[1],
            xz: -m * c[0] * c[2],
            yz: -m * c[1] * c[2],
            mx: m * c[0],
            my: m * c[1],
            mz: m * c[2],
            m,
            ..Link::default()
        }
    }
}

/// The robot's numeric parameters: the geometry of `rx90.symo`, gravity and the dynamic table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// D3, RL4 (m).
    pub d3: f64,
    pub rl4: f64,
    /// G3: gravity along z0 (m/s², −9.81 for z0 up).
    pub g3: f64,
    /// Links 1 … 6.
    pub links: [Link; N],
}

impl Params {
    /// The value of a parameter input of the generated modules, by its SYMORO+ name (`D3`,
    /// `G3`, `XX2`, `FS6`, …).
    pub fn value(&self, name: &str) -> Option<f64> {
        match name {
            "D3" => return Some(self.d3),
            "RL4" => return Some(self.rl4),
            "G3" => return Some(self.g3),
            _ => {}
        }
        let split = name.find(|c: char| c.is_ascii_digit())?;
        let (field, j) = name.split_at(split);
        let j: usize = j.parse().ok()?;
        let l = self.links.get(j.checked_sub(1)?)?;
        Some(match field {
            "XX" => l.xx,
            "XY" => l.xy,
            "XZ" => l.xz,
            "YY" => l.yy,
            "YZ" => l.yz,
            "ZZ" => l.zz,
            "MX" => l.mx,
            "MY" => l.my,
            "MZ" => l.mz,
            "M" => l.m,
            "IA" => l.ia,
            "FV" => l.fv,
            "FS" => l.fs,
            _ => return None,
        })
    }
}

/// The measured state: positions q (rad) and velocities q̇.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State {
    pub q: [f64; N],
    pub qp: [f64; N],
}

/// The desired trajectory at one instant: qd, q̇d, q̈d.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reference {
    pub q: [f64; N],
    pub qp: [f64; N],
    pub qdp: [f64; N],
}

/// The position in `names` of `prefix` followed by the joint number j = k + 1, for each k.
fn indices<const M: usize>(names: &[&str; M], prefix: &str) -> [Option<usize>; N] {
    core::array::from_fn(|k| {
        names.iter().position(|n| {
            n.strip_prefix(prefix).and_then(|rest| rest.parse::<usize>().ok()).is_some_and(|j| j == k + 1)
        })
    })
}

/// The generated inputs with every parameter filled (the joint values are set per call).
fn fill<const M: usize>(names: &[&str; M], params: &Params, extra: &dyn Fn(&str) -> Option<f64>) -> [f64; M] {
    core::array::from_fn(|k| params.value(names[k]).or_else(|| extra(names[k])).unwrap_or(0.0))
}

fn set(x: &mut [f64], at: &[Option<usize>; N], v: &[f64; N]) {
    for k in 0..N {
        if let Some(i) = at[k] {
            x[i] = v[k];
        }
    }
}

/// The computed-torque controller (guide 3.121–3.124) with gains Kp, Kd per joint.
#[derive(Clone, Copy, Debug)]
pub struct Controller {
    base: [f64; ctc::INPUT_NAMES.len()],
    at: [[Option<usize>; N]; 5],
}

impl Controller {
    /// The controller of the robot `params`, gains `kp`, `kd`.
    pub fn new(params: &Params, kp: [f64; N], kd: [f64; N]) -> Controller {
        let names = &ctc::INPUT_NAMES;
        let gain = |name: &str| {
            let pick = |prefix: &str, g: &[f64; N]| {
                name.strip_prefix(prefix).and_then(|j| j.parse::<usize>().ok()).and_then(|j| g.get(j - 1)).copied()
            };
            pick("KP", &kp).or_else(|| pick("KD", &kd))
        };
        Controller {
            base: fill(names, params, &gain),
            at: [
                indices(names, "t"),
                indices(names, "QP"),
                indices(names, "QD"),
                indices(names, "QPD"),
                indices(names, "QDPD"),
            ],
        }
    }

    /// Critically damped gains for the natural frequencies `omega` (rad/s): Kp = ω², Kd = 2ω,
    /// so the error obeys ë + 2ω ė + ω² e = 0.
    pub fn critically_damped(params: &Params, omega: [f64; N]) -> Controller {
        Controller::new(params, omega.map(|w| w * w), omega.map(|w| 2.0 * w))
    }

    /// The joint torques Γ of the law at `state` for `reference`.
    pub fn torque(&self, state: &State, reference: &Reference) -> [f64; N] {
        let mut x = self.base;
        for (at, v) in self.at.iter().zip([&state.q, &state.qp, &reference.q, &reference.qp, &reference.qdp]) {
            set(&mut x, at, v);
        }
        ctc::ctc_array(&x)
    }
}

/// The robot, simulated by its generated direct dynamic model.
#[derive(Clone, Copy, Debug)]
pub struct Robot {
    base: [f64; ddm::INPUT_NAMES.len()],
    at: [[Option<usize>; N]; 3],
}

impl Robot {
    /// The robot of `params`.
    pub fn new(params: &Params) -> Robot {
        let names = &ddm::INPUT_NAMES;
        Robot {
            base: fill(names, params, &|_| None),
            at: [indices(names, "t"), indices(names, "QP"), indices(names, "GAM")],
        }
    }

    /// q̈ at `state` under the torques `torque`.
    pub fn acceleration(&self, state: &State, torque: &[f64; N]) -> [f64; N] {
        let mut x = self.base;
        for (at, v) in self.at.iter().zip([&state.q, &state.qp, torque]) {
            set(&mut x, at, v);
        }
        ddm::ddm_array(&x)
    }
}

/// One RK4 step of length `dt` from `state` at time `t` of the robot under the torques
/// `law(t, state)` (a controller tracking its reference).
pub fn rk4_step(robot: &Robot, law: &dyn Fn(f64, &State) -> [f64; N], t: f64, dt: f64, state: &State) -> State {
    let f = |t: f64, s: &State| -> State {
        let torque = law(t, s);
        State { q: s.qp, qp: robot.acceleration(s, &torque) }
    };
    let add = |s: &State, k: &State, h: f64| State {
        q: core::array::from_fn(|i| s.q[i] + h * k.q[i]),
        qp: core::array::from_fn(|i| s.qp[i] + h * k.qp[i]),
    };
    let k1 = f(t, state);
    let k2 = f(t + dt / 2.0, &add(state, &k1, dt / 2.0));
    let k3 = f(t + dt / 2.0, &add(state, &k2, dt / 2.0));
    let k4 = f(t + dt, &add(state, &k3, dt));
    State {
        q: core::array::from_fn(|i| state.q[i] + dt / 6.0 * (k1.q[i] + 2.0 * k2.q[i] + 2.0 * k3.q[i] + k4.q[i])),
        qp: core::array::from_fn(|i| state.qp[i] + dt / 6.0 * (k1.qp[i] + 2.0 * k2.qp[i] + 2.0 * k3.qp[i] + k4.qp[i])),
    }
}

/// A situation of the end effector (frame 6) in frame 0: position 0P6 and the columns s, n, a
/// of 0A6.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Situation {
    pub p: [f64; 3],
    pub s: [f64; 3],
    pub n: [f64; 3],
    pub a: [f64; 3],
}

impl Situation {
    /// 0T6 at `q` by the generated fast geometric model.
    pub fn of(params: &Params, q: &[f64; N]) -> Situation {
        let names = &fgm::INPUT_NAMES;
        let mut x = fill(names, params, &|_| None);
        set(&mut x, &indices(names, "t"), q);
        let t = fgm::fgm_array(&x);
        // T0T6rs, row-major over r = 1 … 3, s = 1 … 4
        let col = |c: usize| [t[c], t[4 + c], t[8 + c]];
        Situation { s: col(0), n: col(1), a: col(2), p: col(3) }
    }

    /// The situation error ex = [dXp; dXr] (guide 3.132, 3.133) of `self` from `desired`.
    pub fn error(&self, desired: &Situation) -> [f64; 6] {
        let cross = |u: [f64; 3], v: [f64; 3]| {
            [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        };
        let (a, b, c) = (cross(self.s, desired.s), cross(self.n, desired.n), cross(self.a, desired.a));
        core::array::from_fn(|k| if k < 3 { desired.p[k] - self.p[k] } else { 0.5 * (a[k - 3] + b[k - 3] + c[k - 3]) })
    }
}

/// A Cartesian reference at one instant: the desired situation, velocity [0V6d; 0ω6d] and
/// acceleration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CartesianReference {
    pub situation: Situation,
    pub velocity: [f64; 6],
    pub acceleration: [f64; 6],
}

/// The operational-space controller (guide 3.126–3.143) with gains Kp, Kd over the rows of
/// X (vx, vy, vz, ωx, ωy, ωz).
#[derive(Clone, Copy, Debug)]
pub struct OperationalController {
    base: [f64; ctc_operational::INPUT_NAMES.len()],
    at: [[Option<usize>; N]; 2],
    desired: [Option<usize>; 24],
}

impl OperationalController {
    /// The controller of the robot `params`, critically damped for `omega` (Kp = ω², Kd = 2ω).
    pub fn critically_damped(params: &Params, omega: [f64; 6]) -> OperationalController {
        let names = &ctc_operational::INPUT_NAMES;
        let gain = |name: &str| {
            let pick = |prefix: &str| {
                name.strip_prefix(prefix).and_then(|j| j.parse::<usize>().ok()).and_then(|j| omega.get(j - 1)).copied()
            };
            pick("KPX").map(|w| w * w).or_else(|| pick("KDX").map(|w| 2.0 * w))
        };
        let desired = core::array::from_fn(|k| names.iter().position(|n| *n == DESIRED[k]));
        OperationalController {
            base: fill(names, params, &gain),
            at: [indices(names, "t"), indices(names, "QP")],
            desired,
        }
    }

    /// The joint torques Γ of the law at `state` for `reference`.
    pub fn torque(&self, state: &State, reference: &CartesianReference) -> [f64; N] {
        let mut x = self.base;
        set(&mut x, &self.at[0], &state.q);
        set(&mut x, &self.at[1], &state.qp);
        let d = &reference.situation;
        let values = [d.p, d.s, d.n, d.a];
        for (k, at) in self.desired.iter().enumerate() {
            if let Some(i) = at {
                x[*i] = match k {
                    0..12 => values[k / 3][k % 3],
                    12..18 => reference.velocity[k - 12],
                    _ => reference.acceleration[k - 18],
                };
            }
        }
        ctc_operational::ctc_operational_array(&x)
    }
}

/// The desired inputs of the operational-space law, in the order of [`CartesianReference`].
const DESIRED: [&str; 24] = [
    "PXD", "PYD", "PZD", "SXD", "SYD", "SZD", "NXD", "NYD", "NZD", "AXD", "AYD", "AZD", "VXD", "VYD", "VZD", "WXD",
    "WYD", "WZD", "VPXD", "VPYD", "VPZD", "WPXD", "WPYD", "WPZD",
];
