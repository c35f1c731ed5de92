//! What the model tests share: loading the robots of the repository, a deterministic RNG,
//! random symbol values, and the independent numeric (1.3).

#![allow(dead_code)]

use std::collections::HashMap;

use nalgebra::Matrix4;
use robotc_ir::{Expr, Robot};
use robotc_models::dynamic::{Terms, tree_joints};
use robotc_models::{ModelListing, SymbolMap, loops};

#[path = "../../../test-support/robots.rs"]
mod robots;
#[allow(unused_imports)]
pub use robots::{Rng, all_robots, physical_link, pinocchio_data, robot, robots_of, robots_of_text, workspace};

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

/// A loop model evaluated at `q`, the symbols not given taking the closure solver's generic
/// values ([`loops::generic_value`]).
pub fn run_generic(listing: &ModelListing, q: &HashMap<String, f64>) -> HashMap<String, f64> {
    let g = &listing.graph;
    let values = |s| {
        let name = &g.symbol_info(s).name;
        q.get(name).copied().or_else(|| Some(loops::generic_value(name)))
    };
    listing.run(&values).unwrap().into_iter().collect()
}

/// An angle difference in (−π, π].
pub fn wrap(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * std::f64::consts::PI);
    if y > std::f64::consts::PI { y - 2.0 * std::f64::consts::PI } else { y }
}

/// The matrix `{prefix}{row}{col}` (1-based) of a model's outputs (ckel's WA, WP, …).
pub fn loop_matrix(out: &HashMap<String, f64>, prefix: &str, rows: usize, cols: usize) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_fn(rows, cols, |r, c| out[&format!("{prefix}{}{}", r + 1, c + 1)])
}

/// (2.40) against the closure solver: at each closed configuration, with q̈a = 0,
/// [Wp 0; Wpc Wc] (q̈p, q̈c) = −(Psi, Phi) gives the second derivatives of the passive and cut
/// variables along qa + t·q̇a, which second differences of `close_loops` measure (angles
/// wrapped, for the cut variables of composite joints).
pub fn check_accelerations_by_second_differences(r: &Robot, configurations: Vec<HashMap<String, f64>>) {
    use nalgebra::DMatrix;
    let layout = loops::kinematic_layout(r);
    let (n, p, c) = (layout.active.len(), layout.passive.len(), layout.cut.len());
    let ckel = loops::kinematic_constraints_model(r, &["*"], &robotc_models::ModelOptions::default());
    let vel: HashMap<String, String> =
        r.frames.iter().filter_map(|f| f.joint.as_ref()).map(|v| (v.q.clone(), v.qp.clone())).collect();
    let mut rng = loops::Rng::new(5);
    for q in configurations {
        let k = run_generic(&ckel, &q);
        let (wa, wp) = (loop_matrix(&k, "WA", p, n), loop_matrix(&k, "WP", p, p));
        let (wac, wpc, wc) = (loop_matrix(&k, "WAC", c, n), loop_matrix(&k, "WPC", c, p), loop_matrix(&k, "WC", c, c));
        let qa = DMatrix::from_fn(n, 1, |_, _| rng.sym(1.0));
        let qp = -(wp.clone().lu().solve(&(&wa * &qa)).unwrap());
        let qc = -(wc.clone().lu().solve(&(&wac * &qa + &wpc * &qp)).unwrap());
        let mut state = q.clone();
        let names: Vec<&String> = layout.active.iter().chain(&layout.passive).chain(&layout.cut).collect();
        let rates: Vec<f64> = qa.iter().chain(qp.iter()).chain(qc.iter()).copied().collect();
        for (name, v) in names.iter().zip(&rates) {
            state.insert(vel[*name].clone(), *v);
            state.entry((*name).clone()).or_insert(0.0);
        }
        let k2 = run_generic(&ckel, &state);
        let psi = DMatrix::from_fn(p, 1, |i, _| k2[&format!("PSI{}", i + 1)]);
        let phi = DMatrix::from_fn(c, 1, |i, _| k2[&format!("PHI{}", i + 1)]);
        let qpp = -(wp.clone().lu().solve(&psi).unwrap());
        let qcc = -(wc.clone().lu().solve(&(&phi + &wpc * &qpp)).unwrap());
        let h = 1e-3;
        let at = |t: f64| {
            let active: HashMap<String, f64> =
                layout.active.iter().zip(qa.iter()).map(|(a, v)| (a.clone(), state[a] + t * v)).collect();
            let start: HashMap<String, f64> = layout
                .passive
                .iter()
                .zip(qp.iter())
                .chain(layout.cut.iter().zip(qc.iter()))
                .map(|(a, v)| (a.clone(), q[a] + t * v))
                .collect();
            loops::close_loops(r, &active, &start).unwrap()
        };
        let (plus, minus) = (at(h), at(-h));
        for (name, want) in layout.passive.iter().zip(qpp.iter()).chain(layout.cut.iter().zip(qcc.iter())) {
            let fd = (wrap(plus[name] - q[name]) + wrap(minus[name] - q[name])) / (h * h);
            assert!((fd - want).abs() < 1e-3 * (1.0 + want.abs()), "{}: q̈ of {name}: {want} vs {fd}", r.name);
        }
    }
}
