//! What the reference tests share: loading the robots of the repository through the real front
//! end, a deterministic RNG, and physically valid random inertial parameters.

#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, Vector3};
use robotc_ir::{Expr, Robot};

/// The repository root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The shared reference data directory.
pub fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/reference")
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

    pub fn vec(&mut self, n: usize, a: f64, b: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(a, b)).collect()
    }
}

/// The symbol of an expression that is a bare symbol.
fn bare(e: &Expr) -> Option<&str> {
    match e {
        Expr::Sym(s) => Some(s),
        _ => None,
    }
}

/// A physically valid origin-frame inertial set [XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M]: a random
/// mass, centre of mass and central inertia (from the second moments of a mass distribution, so
/// the triangle inequalities hold, turned by a random rotation), moved to the origin by
/// Huygens–Steiner.
pub fn physical_link(rng: &mut Rng) -> [f64; 10] {
    let m = rng.range(0.5, 5.0);
    let c = Vector3::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), rng.range(-0.3, 0.3));
    let p = [rng.range(0.002, 0.05), rng.range(0.002, 0.05), rng.range(0.002, 0.05)];
    let principal = Matrix3::from_diagonal(&Vector3::new(p[1] + p[2], p[0] + p[2], p[0] + p[1])) * m;
    let rot = Rotation3::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
    let central = rot.matrix() * principal * rot.matrix().transpose();
    let origin = central + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * m;
    let ms = c * m;
    [
        origin[(0, 0)],
        origin[(0, 1)],
        origin[(0, 2)],
        origin[(1, 1)],
        origin[(1, 2)],
        origin[(2, 2)],
        ms.x,
        ms.y,
        ms.z,
        m,
    ]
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
