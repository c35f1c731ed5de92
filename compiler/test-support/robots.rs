//! Test support shared by the test suites of `robotc_models` and `robotc_reference` (included
//! by `#[path]` from their `tests/common/mod.rs`; not a crate, so the reference still shares
//! no code with the models): the robots of the repository through the real front end, a
//! deterministic RNG, and physically valid random inertial parameters. It needs `robotc_db`,
//! `robotc_ir` and `nalgebra`.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, Vector3};
use robotc_ir::Robot;

/// The repository root (both crates live in `compiler/<crate>`).
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The Pinocchio reference data kept in the repository (`tests/fixtures/pinocchio/README.md`).
pub fn pinocchio_data(name: &str) -> serde_json::Value {
    let path = workspace().join("tests/fixtures/pinocchio").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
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

    pub fn vec(&mut self, n: usize, a: f64, b: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(a, b)).collect()
    }
}

/// A physically valid origin-frame inertial set [XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M]: a random
/// mass, centre of mass and central inertia (the second moments of a mass distribution, so the
/// triangle inequalities hold, turned by a random rotation), moved to the origin by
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
    let o = |r: usize, s: usize| origin[(r, s)];
    [o(0, 0), o(0, 1), o(0, 2), o(1, 1), o(1, 2), o(2, 2), ms.x, ms.y, ms.z, m]
}
