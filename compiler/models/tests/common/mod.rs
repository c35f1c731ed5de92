//! What the model tests share: loading the robots of the repository, a deterministic RNG,
//! random symbol values, and the independent numeric (1.3).

#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Matrix4, Rotation3, Vector3};
use robotc_ir::{Expr, Robot};
use robotc_models::dynamic::{Terms, tree_joints};
use robotc_models::{ModelListing, SymbolMap, loops};

/// The repository root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The robots of a text, lowered through the real front end.
pub fn robots_of_text(name: &str, text: String) -> Vec<Robot> {
    let db = robotc_db::RootDatabase::new();
    let file = robotc_db::SourceFile::new(&db, name.to_string(), String::new(), text);
    robotc_db::queries::robots(&db, file)
        .into_iter()
        .map(|loc| robotc_db::queries::robot_ir(&db, loc).clone().expect("lowered"))
        .collect()
}

/// The robots of a file.
pub fn robots_of(path: &Path) -> Vec<Robot> {
    robots_of_text(&path.display().to_string(), std::fs::read_to_string(path).unwrap())
}

/// The robot of a repository file (`std/robots/rx90.symo`).
pub fn robot(path: &str) -> Robot {
    robots_of(&workspace().join(path)).remove(0)
}

/// Every robot of `std/robots` and `examples`, with its file.
pub fn all_robots() -> Vec<(String, Robot)> {
    let mut files: Vec<PathBuf> = ["std/robots", "examples"]
        .iter()
        .flat_map(|d| std::fs::read_dir(workspace().join(d)).unwrap().map(|e| e.unwrap().path()))
        .filter(|p| p.extension().is_some_and(|e| e == "symo"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "std/robots and examples hold the robots");
    files.iter().flat_map(|f| robots_of(f).into_iter().map(move |r| (f.display().to_string(), r))).collect()
}

/// xorshift64*: deterministic values without a dependency.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// Values for every symbol of the geometry: declared values of parameters, random values for
/// joint variables and free constants.
pub fn symbol_values(robot: &Robot, rng: &mut Rng) -> HashMap<String, f64> {
    let map = SymbolMap::new(robot);
    let mut out = HashMap::new();
    let exprs = robot.frames.iter().flat_map(|f| f.params()).chain(robot.base.z.iter().flatten());
    for e in exprs {
        for s in e.symbols() {
            if !out.contains_key(s) {
                let v = map.get(s).1.unwrap_or_else(|| rng.range(-1.5, 1.5));
                out.insert(s.to_string(), v);
            }
        }
    }
    out
}

/// The independent check: (1.3) as the product of elementary matrices, in f64.
pub fn elementary(robot: &Robot, j: usize, values: &HashMap<String, f64>) -> Matrix4<f64> {
    let lookup = |s: &str| values.get(s).copied();
    let f = robot.frame(j).unwrap();
    let [gamma, b, alpha, d, theta, r] = f.params().map(|e| e.eval(&lookup).unwrap());
    let rot_z = |t: f64| {
        let (s, c) = t.sin_cos();
        Matrix4::new(c, -s, 0., 0., s, c, 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.)
    };
    let rot_x = |t: f64| {
        let (s, c) = t.sin_cos();
        Matrix4::new(1., 0., 0., 0., 0., c, -s, 0., 0., s, c, 0., 0., 0., 0., 1.)
    };
    let trans = |x: f64, y: f64, z: f64| Matrix4::new(1., 0., 0., x, 0., 1., 0., y, 0., 0., 1., z, 0., 0., 0., 1.);
    rot_z(gamma) * trans(0., 0., b) * rot_x(alpha) * trans(d, 0., 0.) * rot_z(theta) * trans(0., 0., r)
}

/// 0Tj by the IR's own path to the base, from [`elementary`].
pub fn plain_0tj(robot: &Robot, j: usize, values: &HashMap<String, f64>) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    for &x in robot.path_to_base(j).iter().rev().skip(1) {
        t *= elementary(robot, x, values);
    }
    t
}

// ---- the dynamic models' evaluation (tests/dynamic.rs, tests/dynamic_direct.rs) ----

/// Every symbol of the description (geometry, dynamic table, gravity, base) with its declared
/// value or a random one in [-1, 1] (joint variables are set by the caller).
pub fn parameter_values(robot: &Robot, rng: &mut Rng) -> HashMap<String, f64> {
    let map = SymbolMap::new(robot);
    let mut exprs: Vec<&Expr> = robot.frames.iter().flat_map(|f| f.params()).collect();
    for l in &robot.links {
        exprs.extend(l.params());
        exprs.extend(&l.wrench);
    }
    exprs.extend(&robot.gravity);
    let b = &robot.base;
    exprs.extend(b.w.iter().chain(&b.wp).chain(&b.v).chain(&b.vp).chain(b.z.iter().flatten()));
    let mut out = HashMap::new();
    for e in exprs {
        for s in e.symbols() {
            if !out.contains_key(s) {
                out.insert(s.to_string(), map.get(s).1.unwrap_or_else(|| rng.range(-1.0, 1.0)));
            }
        }
    }
    out
}

/// One random state: parameters, then q, q̇, q̈ of the tree joints (in `tree_joints` order).
pub struct State {
    pub values: HashMap<String, f64>,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

pub fn random_state(robot: &Robot, rng: &mut Rng) -> State {
    let mut values = parameter_values(robot, rng);
    let (mut q, mut qd, mut qdd) = (Vec::new(), Vec::new(), Vec::new());
    for (j, _) in tree_joints(robot) {
        let v = robot.frame(j).unwrap().joint.as_ref().unwrap();
        let x = [rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(-2.0, 2.0)];
        for (name, x) in [&v.q, &v.qp, &v.qdp].into_iter().zip(x) {
            values.insert(name.clone(), x);
        }
        q.push(x[0]);
        qd.push(x[1]);
        qdd.push(x[2]);
    }
    // the joint variables of cut frames (not in the tree's dynamics, but in no expression either)
    State { values, q, qd, qdd }
}

pub fn run(listing: &ModelListing, values: &HashMap<String, f64>) -> HashMap<String, f64> {
    let g = &listing.graph;
    listing
        .run(&|s| values.get(&g.symbol_info(s).name).copied())
        .unwrap_or_else(|e| panic!("evaluation: {e:?}"))
        .into_iter()
        .collect()
}

/// The description with the terms `terms` leaves out set to 0, for the reference.
pub fn without(robot: &Robot, terms: Terms) -> Robot {
    let mut r = robot.clone();
    for l in &mut r.links {
        if !terms.friction {
            (l.fv, l.fs) = (Expr::zero(), Expr::zero());
        }
        if !terms.rotor_inertia {
            l.ia = Expr::zero();
        }
        if !terms.wrench {
            l.wrench = Default::default();
        }
    }
    r
}

/// Records a mismatch beyond 1e-9 (relative to 1 + |reference|).
pub fn close(failures: &mut Vec<String>, what: &str, ours: f64, theirs: f64) {
    let tol = 1e-9 * (1.0 + theirs.abs());
    if (ours - theirs).abs() > tol || ours.is_nan() {
        failures.push(format!("{what}: robotc {ours} vs reference {theirs}"));
    }
}

/// A JSON array of numbers.
pub fn json_vec(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// A physically valid origin-frame inertial set [XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M]: a random
/// mass, centre of mass and central inertia (the second moments of a mass distribution, turned
/// by a random rotation), moved to the origin by Huygens–Steiner.
pub fn physical_link(rng: &mut Rng) -> [f64; 10] {
    let m = rng.range(0.5, 5.0);
    let c = Vector3::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), rng.range(-0.3, 0.3));
    let p = [rng.range(0.002, 0.05), rng.range(0.002, 0.05), rng.range(0.002, 0.05)];
    let principal = Matrix3::from_diagonal(&Vector3::new(p[1] + p[2], p[0] + p[2], p[0] + p[1])) * m;
    let rot = Rotation3::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
    let central = rot.matrix() * principal * rot.matrix().transpose();
    let origin = central + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * m;
    let ms = c * m;
    let o = |r: usize, s: usize| origin[(r, s)];
    [o(0, 0), o(0, 1), o(0, 2), o(1, 1), o(1, 2), o(2, 2), ms.x, ms.y, ms.z, m]
}

/// Makes the inertial parameters of `robot` in `values` physical: every link whose ten
/// parameters are free symbols gets a [`physical_link`] (massless links, all zero in the IR,
/// stay zero), every free rotor inertia a positive value.
pub fn physical_parameters(robot: &Robot, values: &mut HashMap<String, f64>, rng: &mut Rng) {
    let declared = |n: &str| robot.params.iter().any(|p| p.name == n && p.value.is_some());
    for link in &robot.links {
        let exprs: Vec<&Expr> = link.inertia.iter().chain(&link.ms).chain([&link.mass]).collect();
        let names: Vec<Option<&str>> = exprs
            .iter()
            .map(|e| match e {
                Expr::Sym(n) if !declared(n) => Some(n.as_str()),
                _ => None,
            })
            .collect();
        if names.iter().all(Option::is_some) {
            for (n, v) in names.iter().zip(physical_link(rng)) {
                values.insert(n.unwrap().to_string(), v);
            }
        }
        for n in link.ia.symbols() {
            if !declared(n) {
                values.insert(n.to_string(), rng.range(0.01, 0.5));
            }
        }
    }
}

// ---- closed loops ----

/// Closed configurations reached by `close_loops` from active values drawn at random around
/// random closed configurations (the AKR-3000's prismatic joints only reach some lengths), in
/// the assembly mode of the explicit solution where there is one.
pub fn closed_configurations(robot: &Robot, count: usize, seed: u64) -> Vec<HashMap<String, f64>> {
    let sys = loops::LoopSystem::new(robot, &HashMap::new());
    let explicit = loops::explicit_solution(robot);
    let mut rng = loops::Rng::new(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let x = sys.random_closed(&mut rng).expect("the loops close");
        // away from the boundary of the workspace (the AKR-3000's prismatic joints reach
        // limits), where a small step of the active joints may leave it
        let j = sys.twist_jacobian(&x);
        let pc: Vec<usize> = (0..sys.vars.len()).filter(|&k| sys.vars[k].kind != loops::VarKind::Active).collect();
        let m = nalgebra::DMatrix::from_fn(j.nrows(), pc.len(), |r, c| j[(r, pc[c])]);
        if m.svd(false, false).singular_values.min() < 0.1 {
            continue;
        }
        let mut active = HashMap::new();
        let mut start = HashMap::new();
        for (v, &q) in sys.vars.iter().zip(&x) {
            if v.kind == loops::VarKind::Active {
                active.insert(v.name.clone(), q + rng.sym(0.05));
            } else {
                start.insert(v.name.clone(), q);
            }
        }
        // the explicit relations, where there are, choose the assembly mode (the SR400's
        // parallelogram rather than the crossed one)
        for (var, e) in &explicit {
            let lookup = |s: &str| active.get(s).or(start.get(s)).copied().or_else(|| Some(loops::generic_value(s)));
            if let Some(v) = e.eval(&lookup) {
                start.insert(var.clone(), v);
            }
        }
        let solved = loops::close_loops(robot, &active, &start).expect("closes");
        out.push(solved);
    }
    out
}
