//! The numeric pose of every frame at a configuration: a(j)Tj by the models' (1.3)
//! ([`robotc_models::geometric::transform`]) evaluated with [`robotc_symbolic::evaluate`], and
//! 0Tj = 0Ta(j) · a(j)Tj, frame by frame (a(j) < j for every frame, cut and closure frames
//! included, guide 1.5). Also the corners of the path (1.3) walks from O_a(j) to O_j: along
//! z_a(j) by b_j, along u_j (the common normal, x_a(j) turned by γ_j about z_a(j)) by d_j, along
//! z_j by r_j.

use std::collections::HashMap;

use robotc_ir::Robot;
use robotc_models::SymbolMap;
use robotc_models::geometric::transform;
use robotc_symbolic::Graph;

/// A point or a direction in frame 0.
pub type Vec3 = [f64; 3];

/// The pose of a frame in frame 0: the columns of 0Rj and the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub x: Vec3,
    pub y: Vec3,
    pub z: Vec3,
    pub origin: Vec3,
}

impl Pose {
    /// Frame 0 itself.
    pub const BASE: Pose = Pose { x: [1.0, 0.0, 0.0], y: [0.0, 1.0, 0.0], z: [0.0, 0.0, 1.0], origin: [0.0; 3] };
}

/// Every frame's pose, and the path (1.3) from its antecedent's origin to its own.
#[derive(Clone, Debug)]
pub struct Poses {
    /// `frames[j]` is frame j's pose, 0 the base.
    pub frames: Vec<Pose>,
    /// `paths[j]`: O_a(j), O_a(j) + b z_a(j), … + d u_j, O_j (empty for frame 0).
    pub paths: Vec<[Vec3; 4]>,
}

/// What stops a pose from being computed.
#[derive(Clone, Debug, PartialEq)]
pub enum PoseError {
    /// Geometric parameters without a numeric value, in the order the table uses them.
    Missing(Vec<String>),
    /// A pose came out infinite or NaN (a parameter's value makes the geometry undefined).
    NonFinite(usize),
    /// The evaluation failed otherwise.
    Eval(String),
}

/// The symbols of the geometric table of `robot` that have no value: not a joint variable (0
/// by default), not in `values`, no value in the spec.
pub fn missing_values(robot: &Robot, values: &HashMap<String, f64>) -> Vec<String> {
    let symbols = SymbolMap::new(robot);
    let mut missing: Vec<String> = Vec::new();
    for s in robot.frames.iter().flat_map(|f| f.params()).flat_map(|e| e.symbols()) {
        let known = values.contains_key(s) || symbols.joint_frame(s).is_some() || symbols.get(s).1.is_some();
        if !known && !missing.iter().any(|m| m == s) {
            missing.push(s.to_string());
        }
    }
    missing
}

fn add(a: Vec3, b: Vec3, k: f64) -> Vec3 {
    [a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]]
}

/// The poses of every frame of `robot` with the joint variables and parameters of `values`
/// (joint variables missing there are 0).
pub fn poses(robot: &Robot, values: &HashMap<String, f64>) -> Result<Poses, PoseError> {
    let missing = missing_values(robot, values);
    if !missing.is_empty() {
        return Err(PoseError::Missing(missing));
    }
    let symbols = SymbolMap::new(robot);
    let mut g = Graph::new();
    symbols.declare(&mut g);
    // per frame: the 12 elements of a(j)Tj, then γ, b, d
    let mut roots = Vec::with_capacity(15 * robot.frames.len());
    for f in &robot.frames {
        let t = transform(robot, &mut g, f.j as i64);
        roots.extend(t.m.iter().flatten().copied());
        for e in [&f.gamma, &f.b, &f.d] {
            roots.push(robotc_models::lower_expr(&mut g, e, &symbols));
        }
    }
    let lookup = |s| {
        let name = &g.symbol_info(s).name;
        values.get(name).copied().or_else(|| symbols.joint_frame(name).map(|_| 0.0))
    };
    let v = robotc_symbolic::evaluate(&g, &roots, &lookup).map_err(|e| match e {
        robotc_symbolic::EvalError::MissingSymbol(name) => PoseError::Missing(vec![name]),
        other => PoseError::Eval(other.to_string()),
    })?;
    let mut frames = vec![Pose::BASE];
    let mut paths = vec![[[0.0; 3]; 4]];
    for (k, f) in robot.frames.iter().enumerate() {
        let e = &v[15 * k..15 * k + 15];
        let [gamma, b, d] = [e[12], e[13], e[14]];
        let a = frames[f.ant];
        // 0Tj = 0Ta · aTj: columns of 0Ra · aRj, origin 0Pa + 0Ra · aPj
        let apply = |c: [f64; 3]| -> Vec3 { std::array::from_fn(|r| a.x[r] * c[0] + a.y[r] * c[1] + a.z[r] * c[2]) };
        let col = |s: usize| [e[s], e[4 + s], e[8 + s]];
        let origin = add(a.origin, apply(col(3)), 1.0);
        let pose = Pose { x: apply(col(0)), y: apply(col(1)), z: apply(col(2)), origin };
        if [pose.x, pose.y, pose.z, pose.origin].iter().flatten().any(|c| !c.is_finite()) {
            return Err(PoseError::NonFinite(f.j));
        }
        // (1.3): Rot(z, γ) Trans(z, b) Rot(x, α) Trans(x, d) Rot(z, θ) Trans(z, r)
        let (sg, cg) = gamma.sin_cos();
        let u = apply([cg, sg, 0.0]);
        let p1 = add(a.origin, a.z, b);
        let p2 = add(p1, u, d);
        paths.push([a.origin, p1, p2, origin]);
        frames.push(pose);
    }
    Ok(Poses { frames, paths })
}

#[cfg(test)]
mod tests {
    use super::*;
    use robotc_ir::{Expr, Frame, FrameRole, JointVar, Sigma, Structure};

    fn robot() -> Robot {
        let frame = |j: usize, ant: usize, [gamma, b, alpha, d, theta, r]: [Expr; 6]| Frame {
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
            joint: Some(JointVar { q: format!("t{j}"), qp: format!("QP{j}"), qdp: format!("QDP{j}") }),
            stiffness: None,
            composite: None,
            limits: Default::default(),
        };
        let n = |x: i64| Expr::Num(robotc_ir::Number::int(x));
        Robot {
            name: "R".into(),
            structure: Structure::Serial,
            frames: vec![
                frame(1, 0, [n(0), n(0), n(0), n(0), Expr::sym("t1"), n(1)]),
                frame(2, 1, [Expr::sym("G"), n(2), Expr::sym("A"), n(3), Expr::sym("t2"), Expr::sym("L")]),
            ],
            links: vec![],
            loops: vec![],
            params: vec![],
            gravity: Default::default(),
            base: Default::default(),
        }
    }

    #[test]
    fn missing_parameters_are_named_once_in_table_order() {
        let r = robot();
        assert_eq!(missing_values(&r, &HashMap::new()), ["G", "A", "L"]);
        let given: HashMap<String, f64> = [("A".to_string(), 0.3)].into();
        assert_eq!(poses(&r, &given).unwrap_err(), PoseError::Missing(vec!["G".into(), "L".into()]));
    }

    /// The path of (1.3) ends at the origin of 0Tj, and its corners are where (1.3) puts them.
    #[test]
    fn the_path_of_each_frame_ends_at_its_origin() {
        let r = robot();
        let values: HashMap<String, f64> =
            [("G", 0.4), ("A", -0.9), ("L", 0.7), ("t1", 0.3), ("t2", -1.2)].map(|(k, v)| (k.to_string(), v)).into();
        let p = poses(&r, &values).unwrap();
        for j in 1..=2 {
            let end = p.paths[j][3];
            assert_eq!(end, p.frames[j].origin);
            assert_eq!(p.paths[j][0], p.frames[r.frames[j - 1].ant].origin);
        }
        // frame 2: b = 2 along z1 = z0, then d = 3 along x1 turned by γ = 0.4 about z1
        let [_, p1, p2, o2] = p.paths[2];
        let close = |a: Vec3, b: Vec3| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12);
        assert!(close(p1, [0.0, 0.0, 3.0]), "{p1:?}");
        let (s, c) = (0.3_f64 + 0.4).sin_cos();
        assert!(close(p2, [3.0 * c, 3.0 * s, 3.0]), "{p2:?}");
        // then r = L along z2, which is z1 turned by α about u2
        let z2 = p.frames[2].z;
        assert!(close(o2, add(p2, z2, 0.7)));
        assert!((z2[2] - (-0.9_f64).cos()).abs() < 1e-12);
    }
}
