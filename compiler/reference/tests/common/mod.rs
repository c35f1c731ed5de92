//! What the reference tests share: loading the robots of the repository through the real front
//! end, a deterministic RNG, and physically valid random inertial parameters.

#![allow(dead_code)]

use std::collections::HashMap;

use robotc_ir::{Expr, Robot};

#[path = "../../../test-support/robots.rs"]
mod robots;
#[allow(unused_imports)]
pub use robots::{Rng, all_robots, physical_link, pinocchio_data, robot, robots_of, robots_of_text, workspace};

/// The symbol of an expression that is a bare symbol.
fn bare(e: &Expr) -> Option<&str> {
    match e {
        Expr::Sym(s) => Some(s),
        _ => None,
    }
}

/// Options for the random values of a robot's symbols.
#[derive(Clone, Copy)]
pub struct Options {
    pub friction: bool,
    pub rotor: bool,
    pub wrench: bool,
}

/// Values for the free symbols of a robot: its declared parameters are left to the model (it
/// reads them), general link parameters get a physical set, IA a positive value, FV, FS and the
/// wrench random values or 0, every other symbol (geometry, gravity, base) a random value.
pub fn random_values(robot: &Robot, rng: &mut Rng, opts: Options) -> HashMap<String, f64> {
    let declared = |s: &str| robot.params.iter().any(|p| p.name == s && p.value.is_some());
    let mut out: HashMap<String, f64> = HashMap::new();
    for link in &robot.links {
        let exprs: Vec<&Expr> = link.inertia.iter().chain(&link.ms).chain([&link.mass]).collect();
        let names: Vec<Option<&str>> = exprs.iter().map(|e| bare(e)).collect();
        if names.iter().all(|n| n.is_some_and(|s| !declared(s))) {
            for (name, v) in names.iter().zip(physical_link(rng)) {
                out.insert(name.unwrap().to_string(), v);
            }
        }
        let mut set = |e: &Expr, v: f64| {
            for s in e.symbols() {
                if !declared(s) {
                    out.entry(s.to_string()).or_insert(v);
                }
            }
        };
        let ia = if opts.rotor { rng.range(0.01, 0.5) } else { 0.0 };
        set(&link.ia, ia);
        let fv = if opts.friction { rng.range(0.0, 2.0) } else { 0.0 };
        set(&link.fv, fv);
        let fs = if opts.friction { rng.range(0.0, 2.0) } else { 0.0 };
        set(&link.fs, fs);
        for e in &link.wrench {
            let w = if opts.wrench { rng.range(-3.0, 3.0) } else { 0.0 };
            set(e, w);
        }
    }
    let base = &robot.base;
    let others = robot
        .frames
        .iter()
        .flat_map(|f| f.params())
        .chain(robot.gravity.iter())
        .chain(base.w.iter().chain(&base.wp).chain(&base.v).chain(&base.vp))
        .chain(robot.links.iter().flat_map(|l| l.params()));
    let joints: Vec<&str> = robot.frames.iter().filter_map(|f| f.joint.as_ref().map(|j| j.q.as_str())).collect();
    for e in others {
        for s in e.symbols() {
            if !declared(s) && !joints.contains(&s) && !out.contains_key(s) {
                let v = rng.range(-1.5, 1.5);
                out.insert(s.to_string(), v);
            }
        }
    }
    out
}

/// max |a − b| / (1 + max |b|) over the elements.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}
