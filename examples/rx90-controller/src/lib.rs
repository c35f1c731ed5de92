//! Computed-torque control of the Stäubli RX-90 (SYMORO+ guide 3.6.4) with the modules robotc
//! generates from `rx90.symo` (`robotc build`, see `robotc.toml`, into `generated/rust/`):
//!
//! - [`ctc`]: the controller module of the computed-torque law (`kind = "computed-torque"`):
//!   `ctc::Controller { params, gains }.torque(&state, &reference)`,
//!   Γ = Â(q) w + Ĥ(q, q̇), w = q̈d + Kd (q̇d − q̇) + Kp (qd − q), by Newton–Euler with q̈ = w;
//! - [`ctc_operational`]: the controller module of the operational-space law
//!   (`kind = "operational-space"`), Γ = Â J⁻¹ (W − J̇q̇) + Ĥ, W = Ẍd + Kd (Ẋd − Ẋ) + Kp ex;
//! - [`ddm`]: the direct dynamic model q̈ = f(q, q̇, Γ), which the example uses as the robot;
//! - [`fgm`]: 0T6, the situation of the end effector.
//!
//! The generated files are checked in; `compiler/robotc/tests/examples.rs` runs
//! `robotc build --check` on the manifest and fails when they are stale. The controller API is
//! generated (docs/models/control.md); this crate only adds the simulation: the robot's true
//! dynamic parameters ([`Physical`], from which the generated `Params` are filled by name), the
//! robot ([`Robot`], over the flat `ddm` module), the situation of the end effector
//! ([`Situation`]) and an RK4 step. Nothing allocates. (The modules are `rust` modules, which
//! call `f64::sin`; a `no_std` firmware lists `rust-no-std` instead, with the `libm` crate.)

#[rustfmt::skip]
#[path = "../generated/rust/RX90_ctc_controller.rs"]
pub mod ctc;
#[rustfmt::skip]
#[path = "../generated/rust/RX90_ctc_operational_controller.rs"]
pub mod ctc_operational;
#[rustfmt::skip]
#[path = "../generated/rust/RX90_ddm.rs"]
pub mod ddm;
#[rustfmt::skip]
#[path = "../generated/rust/RX90_fgm.rs"]
pub mod fgm;

/// The number of joints.
pub const N: usize = ctc::N;

/// The measured state of the simulation (the computed-torque module's).
pub use ctc::State;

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

/// The simulated robot's true parameters: gravity and the dynamic table (the geometry D3, RL4
/// is the spec's, the generated `Params::default()`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Physical {
    /// G3: gravity along z0 (m/s², −9.81 for z0 up).
    pub g3: f64,
    /// Links 1 … 6.
    pub links: [Link; N],
}

impl Physical {
    /// The value of an input of the generated modules by its SYMORO+ name (`G3`, `XX2`, `FS6`,
    /// …), or the spec's declared value (`D3`, `RL4`).
    pub fn value(&self, name: &str) -> Option<f64> {
        match name {
            "G3" => return Some(self.g3),
            "D3" | "RL4" => return ctc::Params::DEFAULT.get(name),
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

    /// The generated `Params` of the computed-torque law: the spec's values, then these.
    pub fn ctc_params(&self) -> ctc::Params {
        let mut p = ctc::Params::default();
        for name in ctc::Params::NAMES {
            if let Some(v) = self.value(name) {
                p.set(name, v);
            }
        }
        p
    }

    /// The same for the operational-space law.
    pub fn operational_params(&self) -> ctc_operational::Params {
        let mut p = ctc_operational::Params::default();
        for name in ctc_operational::Params::NAMES {
            if let Some(v) = self.value(name) {
                p.set(name, v);
            }
        }
        p
    }
}

/// The position in `names` of `prefix` followed by the joint number j = k + 1, for each k.
fn indices<const M: usize>(names: &[&str; M], prefix: &str) -> [Option<usize>; N] {
    core::array::from_fn(|k| {
        names.iter().position(|n| {
            n.strip_prefix(prefix).and_then(|rest| rest.parse::<usize>().ok()).is_some_and(|j| j == k + 1)
        })
    })
}

/// The flat inputs `names` of a generated model with every parameter filled.
fn fill<const M: usize>(names: &[&str; M], physical: &Physical) -> [f64; M] {
    core::array::from_fn(|k| physical.value(names[k]).unwrap_or(0.0))
}

fn set(x: &mut [f64], at: &[Option<usize>; N], v: &[f64; N]) {
    for k in 0..N {
        if let Some(i) = at[k] {
            x[i] = v[k];
        }
    }
}

/// The robot, simulated by its generated direct dynamic model.
#[derive(Clone, Copy, Debug)]
pub struct Robot {
    base: [f64; ddm::INPUT_NAMES.len()],
    at: [[Option<usize>; N]; 3],
}

impl Robot {
    /// The robot of `physical`.
    pub fn new(physical: &Physical) -> Robot {
        let names = &ddm::INPUT_NAMES;
        Robot { base: fill(names, physical), at: [indices(names, "t"), indices(names, "QP"), indices(names, "GAM")] }
    }

    /// q̈ at `state` under the torques `torque`.
    ///
    /// # Panics
    ///
    /// If the direct dynamic model reports a singular configuration (an articulated inertia
    /// zero to working precision): the robot's physical parameters are then not those of a robot.
    pub fn acceleration(&self, state: &State, torque: &[f64; N]) -> [f64; N] {
        let mut x = self.base;
        for (at, v) in self.at.iter().zip([&state.q, &state.qp, torque]) {
            set(&mut x, at, v);
        }
        ddm::ddm_array(&x).expect("the RX-90's articulated inertias are not zero")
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
    pub fn of(physical: &Physical, q: &[f64; N]) -> Situation {
        let names = &fgm::INPUT_NAMES;
        let mut x = fill(names, physical);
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

    /// The operational-space law's reference: this situation as the desired one, with the
    /// desired velocity [0V6d; 0ω6d] and acceleration.
    pub fn reference(&self, velocity: [f64; 6], acceleration: [f64; 6]) -> ctc_operational::Reference {
        ctc_operational::Reference { p: self.p, s: self.s, n: self.n, a: self.a, velocity, acceleration }
    }
}
