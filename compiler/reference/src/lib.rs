//! An independent numeric rigid-body dynamics for checking the symbolic models.
//!
//! This crate is a plain floating-point implementation of the dynamics of a robot of the
//! SYMORO+ description (Khalil–Kleinfinger notation), written from the textbook algorithms and
//! sharing no code with the symbolic generators, so that the two can check each other:
//!
//! - [`Model::rnea`]: inverse dynamics by the recursive Newton–Euler algorithm with 3-vectors,
//!   exactly the recursion of the SYMORO+ guide (3.41)–(3.55) (forward velocities and
//!   accelerations from ω0, ω̇0, V̇0 − g, backward forces and moments about the link origins);
//! - [`Model::inertia_matrix`]: the inertia matrix by the composite rigid body algorithm with
//!   spatial (6-D) vectors;
//! - [`Model::forward_dynamics`]: the direct dynamics by the articulated-body algorithm with
//!   spatial vectors (it never forms nor inverts A);
//! - [`Model::kinetic_energy`], [`Model::potential_energy`] and [`Model::transform`];
//! - [`Model::igm_search`] ([`igm`]): a dense numeric search of the inverse geometric model
//!   (random Levenberg–Marquardt starts on [`Model::transform`]).
//!
//! Conventions (SYMORO+): the bodies are the frames of the equivalent tree
//! ([`FrameRole::Tree`]); cut and closure frames of closed loops are ignored. The transform of
//! frame j on its antecedent a(j) is RotZ(γ) TransZ(b) RotX(α) TransX(d) RotZ(θ) TransZ(r)
//! (guide eq. 1.1–1.3). The joint vector holds the tree frames that carry a joint variable, in
//! frame order ([`Model::joint_names`]). θ and r may be any expressions affine in the joint
//! variable (θ = q − π/2, r = q + r0, …): a slope s ≠ 1 makes the joint's unit motion s·z.
//! The inertial parameters of link j are those of frame j: jJj = [[XX,XY,XZ],[XY,YY,YZ],
//! [XZ,YZ,ZZ]] about the origin Oj, jMSj = [MX,MY,MZ] = M·c, M; IA rotor inertia, FV viscous
//! and FS Coulomb friction. The wrench FX..CZ is the force and the moment about Oj (components in
//! frame j) that link j exerts on the environment. Gravity g and the base motion ω0, ω̇0, V0,
//! V̇0 are in frame 0. The joint torque is
//! Γj = (σj fj + σ̄j nj)ᵀ zj + FSj sign(q̇j) + FVj q̇j + IAj q̈j, sign(0) = 0 (3.55).
//!
//! [`FrameRole::Tree`]: robotc_ir::FrameRole::Tree

pub mod igm;

use nalgebra::{DMatrix, Matrix3, Matrix4, Matrix6, Vector3, Vector6};
use robotc_ir::{Expr, FrameRole, Robot};

/// One body of the equivalent tree: link j, carried by frame j.
#[derive(Clone, Debug)]
struct Body {
    /// The frame number j.
    j: usize,
    /// The index in `Model::bodies` of the antecedent, `None` for the base.
    parent: Option<usize>,
    /// The index in the joint vector, `None` for a fixed frame.
    dof: Option<usize>,
    /// The constant part RotZ(γ) TransZ(b) RotX(α) TransX(d): rotation and origin.
    pre_rot: Matrix3<f64>,
    pre_pos: Vector3<f64>,
    /// θ = theta0 + s_theta·q, r = r0 + s_r·q (s = 0 for a fixed frame).
    theta0: f64,
    s_theta: f64,
    r0: f64,
    s_r: f64,
    /// jJj, jMSj, M.
    inertia: Matrix3<f64>,
    ms: Vector3<f64>,
    mass: f64,
    ia: f64,
    fv: f64,
    fs: f64,
    /// The force and the moment link j exerts on the environment.
    fe: Vector3<f64>,
    ne: Vector3<f64>,
}

/// The numeric model of a robot: every parameter evaluated.
#[derive(Clone, Debug)]
pub struct Model {
    bodies: Vec<Body>,
    /// The q symbol of every joint, in joint-vector order.
    names: Vec<String>,
    gravity: Vector3<f64>,
    w0: Vector3<f64>,
    wp0: Vector3<f64>,
    v0: Vector3<f64>,
    vp0: Vector3<f64>,
}

/// The placement of a body on its antecedent at a joint value: iRj and iPj.
struct Local {
    rot: Matrix3<f64>,
    pos: Vector3<f64>,
}

const Z: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// A spatial vector from its angular and linear parts.
fn spatial(ang: &Vector3<f64>, lin: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(ang.x, ang.y, ang.z, lin.x, lin.y, lin.z)
}

fn angular(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

fn linear(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[3], v[4], v[5])
}

/// A 6x6 matrix from its four 3x3 blocks.
fn blocks(a: &Matrix3<f64>, b: &Matrix3<f64>, c: &Matrix3<f64>, d: &Matrix3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(b);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(c);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(d);
    m
}

/// The motion transform from frame i to frame j, with E = jRi and p = iPj (Featherstone's
/// X = [E 0; −E p× E]); its transpose carries forces from j to i.
fn motion_transform(local: &Local) -> Matrix6<f64> {
    let e = local.rot.transpose();
    blocks(&e, &Matrix3::zeros(), &(-e * skew(&local.pos)), &e)
}

/// The motion cross product v×.
fn cross_motion(v: &Vector6<f64>) -> Matrix6<f64> {
    let (w, u) = (skew(&angular(v)), skew(&linear(v)));
    blocks(&w, &Matrix3::zeros(), &u, &w)
}

/// The force cross product v×* = −(v×)ᵀ.
fn cross_force(v: &Vector6<f64>) -> Matrix6<f64> {
    -cross_motion(v).transpose()
}

impl Body {
    fn local(&self, q: f64) -> Local {
        let theta = self.theta0 + self.s_theta * q;
        let r = self.r0 + self.s_r * q;
        Local { rot: self.pre_rot * rot_z(theta), pos: self.pre_pos + self.pre_rot.column(2) * r }
    }

    /// The spatial inertia about Oj: [[J, MS×], [MS×ᵀ, M·1]].
    fn spatial_inertia(&self) -> Matrix6<f64> {
        let s = skew(&self.ms);
        blocks(&self.inertia, &s, &s.transpose(), &(Matrix3::identity() * self.mass))
    }

    /// The unit motion of the joint in frame j (angular, linear).
    fn motion_subspace(&self) -> Vector6<f64> {
        spatial(&(Z * self.s_theta), &(Z * self.s_r))
    }

    /// The spatial force (moment about Oj, force) link j exerts on the environment.
    fn wrench(&self) -> Vector6<f64> {
        spatial(&self.ne, &self.fe)
    }
}

/// The value of a declared parameter of the robot, evaluated with `lookup` for the symbols it uses.
fn param_value(robot: &Robot, name: &str, values: &dyn Fn(&str) -> Option<f64>, depth: usize) -> Option<f64> {
    if depth > 64 {
        return None;
    }
    if let Some(v) = values(name) {
        return Some(v);
    }
    let param = robot.params.iter().find(|p| p.name == name)?;
    let value = param.value.as_ref()?;
    value.eval(&|s| param_value(robot, s, values, depth + 1))
}

impl Model {
    /// Evaluates every parameter of `robot` with `values` (symbol → value; joint symbols are
    /// not needed). A symbol that `values` does not know is taken from the value declared by a
    /// `param` of the robot, when it has one. Err(message) if an expression has a symbol without
    /// value, if θ or r of a joint is not affine in its joint variable, or if a tree frame's
    /// antecedent is not an earlier frame.
    pub fn from_robot(robot: &Robot, values: &dyn Fn(&str) -> Option<f64>) -> Result<Model, String> {
        let lookup = |s: &str| param_value(robot, s, values, 0);
        let eval = |e: &Expr, what: &str| -> Result<f64, String> {
            e.eval(&lookup).ok_or_else(|| {
                let missing: Vec<&str> = e.symbols().into_iter().filter(|s| lookup(s).is_none()).collect();
                format!("{}: {what} = {} has no value for {}", robot.name, e.symo(), missing.join(", "))
            })
        };
        let vec3 = |e: &[Expr; 3], what: &str| -> Result<Vector3<f64>, String> {
            Ok(Vector3::new(eval(&e[0], what)?, eval(&e[1], what)?, eval(&e[2], what)?))
        };

        let mut bodies: Vec<Body> = Vec::new();
        let mut names = Vec::new();
        // The index in `bodies` of every tree frame number.
        let mut index_of = std::collections::HashMap::new();
        for frame in robot.frames.iter().filter(|f| f.role == FrameRole::Tree) {
            let j = frame.j;
            let parent = if frame.ant == 0 {
                None
            } else {
                Some(*index_of.get(&frame.ant).ok_or_else(|| {
                    format!("{}: the antecedent {} of frame {j} is not an earlier tree frame", robot.name, frame.ant)
                })?)
            };
            let what = |p: &str| format!("{p} of frame {j}");
            let gamma = eval(&frame.gamma, &what("gamma"))?;
            let b = eval(&frame.b, &what("b"))?;
            let alpha = eval(&frame.alpha, &what("alpha"))?;
            let d = eval(&frame.d, &what("d"))?;
            let pre_rot = rot_z(gamma) * rot_x(alpha);
            let pre_pos = Vector3::new(0.0, 0.0, b) + rot_z(gamma) * Vector3::new(d, 0.0, 0.0);

            let (theta0, s_theta, r0, s_r, dof) = match &frame.joint {
                None => (eval(&frame.theta, &what("theta"))?, 0.0, eval(&frame.r, &what("r"))?, 0.0, None),
                Some(var) => {
                    // θ(x) and r(x) with the joint variable x: fitted on 0 and 1, checked on two more points.
                    let at = |e: &Expr, x: f64, p: &str| -> Result<f64, String> {
                        e.eval(&|s| if s == var.q { Some(x) } else { lookup(s) }).ok_or_else(|| {
                            let missing: Vec<&str> =
                                e.symbols().into_iter().filter(|s| *s != var.q && lookup(s).is_none()).collect();
                            format!(
                                "{}: {} = {} has no value for {}",
                                robot.name,
                                what(p),
                                e.symo(),
                                missing.join(", ")
                            )
                        })
                    };
                    let affine = |e: &Expr, p: &str| -> Result<(f64, f64), String> {
                        let c = at(e, 0.0, p)?;
                        let s = at(e, 1.0, p)? - c;
                        for x in [-0.7, 2.3] {
                            let v = at(e, x, p)?;
                            if (v - (c + s * x)).abs() > 1e-9 * (1.0 + v.abs()) {
                                return Err(format!(
                                    "{}: {p} of frame {j} = {} is not affine in {}",
                                    robot.name,
                                    e.symo(),
                                    var.q
                                ));
                            }
                        }
                        Ok((c, s))
                    };
                    let (theta0, s_theta) = affine(&frame.theta, "theta")?;
                    let (r0, s_r) = affine(&frame.r, "r")?;
                    names.push(var.q.clone());
                    (theta0, s_theta, r0, s_r, Some(names.len() - 1))
                }
            };

            let link = robot
                .links
                .iter()
                .find(|l| l.j == j)
                .ok_or_else(|| format!("{}: no link for tree frame {j}", robot.name))?;
            let what = |p: &str| format!("{p} of link {j}");
            let mut inertial = [0.0; 6];
            for (k, e) in link.inertia.iter().enumerate() {
                inertial[k] = eval(e, &what(robotc_ir::Link::PARAM_NAMES[k]))?;
            }
            let [xx, xy, xz, yy, yz, zz] = inertial;
            let mut wrench = [0.0; 6];
            for (k, e) in link.wrench.iter().enumerate() {
                wrench[k] = eval(e, &what(robotc_ir::Link::WRENCH_NAMES[k]))?;
            }
            bodies.push(Body {
                j,
                parent,
                dof,
                pre_rot,
                pre_pos,
                theta0,
                s_theta,
                r0,
                s_r,
                inertia: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
                ms: vec3(&link.ms, &what("MS"))?,
                mass: eval(&link.mass, &what("M"))?,
                ia: eval(&link.ia, &what("IA"))?,
                fv: eval(&link.fv, &what("FV"))?,
                fs: eval(&link.fs, &what("FS"))?,
                fe: Vector3::new(wrench[0], wrench[1], wrench[2]),
                ne: Vector3::new(wrench[3], wrench[4], wrench[5]),
            });
            index_of.insert(j, bodies.len() - 1);
        }
        Ok(Model {
            bodies,
            names,
            gravity: vec3(&robot.gravity, "gravity")?,
            w0: vec3(&robot.base.w, "base w")?,
            wp0: vec3(&robot.base.wp, "base wp")?,
            v0: vec3(&robot.base.v, "base v")?,
            vp0: vec3(&robot.base.vp, "base vp")?,
        })
    }

    /// The number of joint variables (the tree frames that are not fixed).
    pub fn dof(&self) -> usize {
        self.names.len()
    }

    /// The q symbols of the joint vector, in its order (the tree frames with a joint variable,
    /// in frame order).
    pub fn joint_names(&self) -> Vec<String> {
        self.names.clone()
    }

    fn check(&self, v: &[f64], what: &str) {
        assert_eq!(v.len(), self.dof(), "{what} has {} values for {} joints", v.len(), self.dof());
    }

    /// The joint value of a body (0 for a fixed frame).
    fn joint(&self, body: &Body, v: &[f64]) -> f64 {
        body.dof.map_or(0.0, |k| v[k])
    }

    fn locals(&self, q: &[f64]) -> Vec<Local> {
        self.bodies.iter().map(|b| b.local(self.joint(b, q))).collect()
    }

    /// Inverse dynamics Γ (with gravity, base motion, friction, rotor inertia, wrenches), by the
    /// Newton–Euler recursion of the guide (3.41)–(3.55) with 3-vectors.
    pub fn rnea(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        self.check(q, "q");
        self.check(qd, "qd");
        self.check(qdd, "qdd");
        let locals = self.locals(q);
        let n = self.bodies.len();
        let mut w = vec![Vector3::zeros(); n];
        let mut wd = vec![Vector3::zeros(); n];
        let mut vd = vec![Vector3::zeros(); n];
        let mut f = vec![Vector3::zeros(); n];
        let mut m = vec![Vector3::zeros(); n];
        for (i, body) in self.bodies.iter().enumerate() {
            let (w_a, wd_a, vd_a) = match body.parent {
                None => (self.w0, self.wp0, self.vp0 - self.gravity),
                Some(a) => (w[a], wd[a], vd[a]),
            };
            let Local { rot, pos } = &locals[i];
            let rt = rot.transpose();
            let (qdj, qddj) = (self.joint(body, qd), self.joint(body, qdd));
            let w_carried = rt * w_a;
            w[i] = w_carried + Z * (body.s_theta * qdj);
            wd[i] = rt * wd_a + (Z * qddj + w_carried.cross(&(Z * qdj))) * body.s_theta;
            vd[i] = rt * (vd_a + wd_a.cross(pos) + w_a.cross(&w_a.cross(pos)))
                + (Z * qddj + w_carried.cross(&(Z * qdj)) * 2.0) * body.s_r;
            let big_f = vd[i] * body.mass + wd[i].cross(&body.ms) + w[i].cross(&w[i].cross(&body.ms));
            let big_n = body.inertia * wd[i] + w[i].cross(&(body.inertia * w[i])) + body.ms.cross(&vd[i]);
            f[i] = big_f + body.fe;
            m[i] = big_n + body.ne;
        }
        let mut tau = vec![0.0; self.dof()];
        for i in (0..n).rev() {
            let body = &self.bodies[i];
            if let Some(k) = body.dof {
                tau[k] = body.s_r * f[i].z
                    + body.s_theta * m[i].z
                    + body.fs * sign(qd[k])
                    + body.fv * qd[k]
                    + body.ia * qdd[k];
            }
            if let Some(a) = body.parent {
                let Local { rot, pos } = &locals[i];
                let f_a = rot * f[i];
                f[a] += f_a;
                let m_a = rot * m[i] + pos.cross(&f_a);
                m[a] += m_a;
            }
        }
        tau
    }

    /// Inertia matrix A(q) by the composite-link (composite rigid body) algorithm with spatial
    /// vectors, IA on the diagonal.
    pub fn inertia_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        self.check(q, "q");
        let locals = self.locals(q);
        let xs: Vec<Matrix6<f64>> = locals.iter().map(motion_transform).collect();
        let mut composite: Vec<Matrix6<f64>> = self.bodies.iter().map(Body::spatial_inertia).collect();
        for i in (0..self.bodies.len()).rev() {
            if let Some(a) = self.bodies[i].parent {
                let carried = xs[i].transpose() * composite[i] * xs[i];
                composite[a] += carried;
            }
        }
        let mut h = DMatrix::zeros(self.dof(), self.dof());
        for (i, body) in self.bodies.iter().enumerate() {
            let Some(k) = body.dof else { continue };
            let mut force = composite[i] * body.motion_subspace();
            h[(k, k)] = body.motion_subspace().dot(&force) + body.ia;
            let mut current = i;
            while let Some(a) = self.bodies[current].parent {
                force = xs[current].transpose() * force;
                current = a;
                if let Some(l) = self.bodies[a].dof {
                    let v = self.bodies[a].motion_subspace().dot(&force);
                    h[(k, l)] = v;
                    h[(l, k)] = v;
                }
            }
        }
        h
    }

    /// The spatial velocity (ω0, V0) and acceleration of the base, gravity included as the
    /// fictitious acceleration −g. The spatial acceleration of a body is (ω̇, V̇ − ω × V) with V̇
    /// the classical acceleration of the origin.
    fn base_motion(&self) -> (Vector6<f64>, Vector6<f64>) {
        let v = spatial(&self.w0, &self.v0);
        let a = spatial(&self.wp0, &(self.vp0 - self.w0.cross(&self.v0) - self.gravity));
        (v, a)
    }

    /// Forward dynamics by the articulated-body algorithm: q̈ from Γ (IA, friction, gravity,
    /// wrench, base motion included).
    pub fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> Vec<f64> {
        self.check(q, "q");
        self.check(qd, "qd");
        self.check(tau, "tau");
        let n = self.bodies.len();
        let locals = self.locals(q);
        let xs: Vec<Matrix6<f64>> = locals.iter().map(motion_transform).collect();
        let (v_base, a_base) = self.base_motion();
        let mut v = vec![Vector6::zeros(); n];
        let mut c = vec![Vector6::zeros(); n];
        let mut art: Vec<Matrix6<f64>> = Vec::with_capacity(n);
        let mut bias = vec![Vector6::zeros(); n];
        for (i, body) in self.bodies.iter().enumerate() {
            let v_a = body.parent.map_or(v_base, |a| v[a]);
            let joint_velocity = body.motion_subspace() * self.joint(body, qd);
            v[i] = xs[i] * v_a + joint_velocity;
            c[i] = cross_motion(&v[i]) * joint_velocity;
            let inertia = body.spatial_inertia();
            bias[i] = cross_force(&v[i]) * (inertia * v[i]) + body.wrench();
            art.push(inertia);
        }
        let mut u_vec = vec![Vector6::zeros(); n];
        let mut d = vec![0.0; n];
        let mut u = vec![0.0; n];
        for i in (0..n).rev() {
            let body = &self.bodies[i];
            let (ia_carried, pa_carried) = match body.dof {
                Some(k) => {
                    let s = body.motion_subspace();
                    u_vec[i] = art[i] * s;
                    d[i] = s.dot(&u_vec[i]) + body.ia;
                    u[i] = tau[k] - body.fs * sign(qd[k]) - body.fv * qd[k] - s.dot(&bias[i]);
                    let ia = art[i] - u_vec[i] * u_vec[i].transpose() / d[i];
                    let pa = bias[i] + ia * c[i] + u_vec[i] * (u[i] / d[i]);
                    (ia, pa)
                }
                None => (art[i], bias[i] + art[i] * c[i]),
            };
            if let Some(a) = body.parent {
                art[a] += xs[i].transpose() * ia_carried * xs[i];
                bias[a] += xs[i].transpose() * pa_carried;
            }
        }
        let mut acc = vec![Vector6::zeros(); n];
        let mut qdd = vec![0.0; self.dof()];
        for (i, body) in self.bodies.iter().enumerate() {
            let a_a = body.parent.map_or(a_base, |a| acc[a]);
            acc[i] = xs[i] * a_a + c[i];
            if let Some(k) = body.dof {
                qdd[k] = (u[i] - u_vec[i].dot(&acc[i])) / d[i];
                acc[i] += body.motion_subspace() * qdd[k];
            }
        }
        qdd
    }

    /// Kinetic energy ½ Σ (M v_c² + ωᵀ I_c ω) of the links (base motion included; rotor energy
    /// ½ IA q̇² included).
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.check(q, "q");
        self.check(qd, "qd");
        let locals = self.locals(q);
        let (v_base, _) = self.base_motion();
        let mut v: Vec<Vector6<f64>> = Vec::with_capacity(self.bodies.len());
        let mut energy = 0.0;
        for (i, body) in self.bodies.iter().enumerate() {
            let v_a = body.parent.map_or(v_base, |a| v[a]);
            let qdj = self.joint(body, qd);
            let vi = motion_transform(&locals[i]) * v_a + body.motion_subspace() * qdj;
            energy += 0.5 * vi.dot(&(body.spatial_inertia() * vi)) + 0.5 * body.ia * qdj * qdj;
            v.push(vi);
        }
        energy
    }

    /// Potential energy −Σ M gᵀ ⁰p_c (zero at the origin of frame 0).
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        self.check(q, "q");
        let transforms = self.transforms(q);
        self.bodies
            .iter()
            .zip(&transforms)
            .map(|(body, (rot, pos))| -self.gravity.dot(&(pos * body.mass + rot * body.ms)))
            .sum()
    }

    /// ⁰Rj and ⁰Pj of every body.
    fn transforms(&self, q: &[f64]) -> Vec<(Matrix3<f64>, Vector3<f64>)> {
        let locals = self.locals(q);
        let mut out: Vec<(Matrix3<f64>, Vector3<f64>)> = Vec::with_capacity(self.bodies.len());
        for (body, local) in self.bodies.iter().zip(&locals) {
            let placed = match body.parent {
                None => (local.rot, local.pos),
                Some(a) => {
                    let (rot_a, pos_a) = &out[a];
                    (rot_a * local.rot, pos_a + rot_a * local.pos)
                }
            };
            out.push(placed);
        }
        out
    }

    /// 0Tj of tree frame j (4x4), for tests. Panics if j is not a tree frame.
    pub fn transform(&self, q: &[f64], j: usize) -> Matrix4<f64> {
        self.check(q, "q");
        let i = self.bodies.iter().position(|b| b.j == j).unwrap_or_else(|| panic!("frame {j} is not a tree frame"));
        let (rot, pos) = &self.transforms(q)[i];
        let mut t = Matrix4::identity();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(rot);
        t.fixed_view_mut::<3, 1>(0, 3).copy_from(pos);
        t
    }
}
