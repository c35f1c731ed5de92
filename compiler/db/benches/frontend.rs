//! Front-end benchmarks: from `.symo` text to diagnostics.
//!
//! - `lex only 1000-link`: the baseline, the lexer alone on the generated tree;
//! - `parse only 1000-link`: the parser (lexing included);
//! - `parse+lower+validate 1000-link tree`: the whole front end, through a fresh salsa
//!   database each iteration (`salsa`) and as the pure pipeline without salsa (`pure`);
//! - `rx90 check (in process)`: the same two on `std/robots/rx90.symo`.
//!
//! Run with `cargo bench -p robotc_db`.

use std::collections::HashMap;
use std::fmt::Write;
use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use robotc_db::{RootDatabase, SourceFile, queries};
use robotc_sema::JointTypeDef;
use robotc_syntax::Severity;
use robotc_syntax::ast::Item;

const RX90: &str = include_str!("../../../std/robots/rx90.symo");

/// A small linear congruential generator with a fixed seed (Knuth's MMIX constants), so that
/// the generated robot is the same on every run.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        self.0 >> 33
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

const PARAMS: usize = 16;

/// A tree robot of `n` links as `.symo` text: revolute and prismatic joints, each on its
/// predecessor (60 %) or on a random earlier joint (40 %), alpha/d/r/theta with units, a few
/// parameters (all used), link blocks of the three forms and a few wrenches. It checks with
/// no error (W0301 warnings for gamma/b would only come from gamma/b, which are not used).
fn tree_robot(n: usize) -> String {
    let mut rng = Lcg(0x5EED_2024);
    let mut s = String::with_capacity(n * 120);
    s.push_str("// A generated tree robot for the front-end benchmarks.\n\n");
    let _ = writeln!(s, "robot Tree{n} {{");
    s.push_str("    gravity [0, 0, -9.81 m/s^2]\n\n");
    for p in 0..PARAMS {
        let _ = writeln!(s, "    param L{p} = 0.{:02} m", 10 + p * 5);
    }
    s.push_str("    param LD = 2 * L0 + 10 mm\n\n");
    let angles = ["90 deg", "-90 deg", "pi/2", "-pi/2", "45 deg", "0"];
    for j in 1..=n {
        let prismatic = j % 5 == 0;
        let kind = if prismatic { "prismatic" } else { "revolute" };
        let ant = if j == 1 {
            "base".to_string()
        } else if rng.below(10) < 6 {
            format!("j{}", j - 1)
        } else {
            format!("j{}", 1 + rng.below(j - 1))
        };
        let alpha = angles[rng.below(angles.len())];
        let mut fields = vec![format!("alpha = {alpha}")];
        match rng.below(4) {
            0 => fields.push(format!("d = L{}", rng.below(PARAMS))),
            1 => fields.push(format!("d = {}.{:02} m", rng.below(2), rng.below(100))),
            2 => fields.push("d = LD".to_string()),
            _ => {}
        }
        if prismatic {
            // r is the joint variable of a prismatic joint: give theta instead.
            if rng.below(2) == 0 {
                fields.push("theta = 90 deg".to_string());
            }
        } else {
            match rng.below(3) {
                0 => fields.push(format!("r = {} mm", 10 + rng.below(400))),
                1 => fields.push(format!("r = L{} / 2", rng.below(PARAMS))),
                _ => {}
            }
            if rng.below(8) == 0 {
                fields.push(format!("theta = t{j} - pi/2"));
            }
        }
        let _ = writeln!(s, "    joint j{j} {kind} on {ant} {{ {} }}", fields.join(", "));
    }
    s.push('\n');
    for j in (1..=n).step_by(3) {
        match j % 4 {
            0 => {
                let _ = writeln!(s, "    link j{j} massless");
            }
            1 => {
                let _ = writeln!(
                    s,
                    "    link j{j} {{ XY = 0, XZ = 0, YZ = 0, M = {}.5 kg, MX = 0.1 kg*m, IA = 0.02 kg*m^2 }}",
                    1 + j % 7
                );
            }
            2 => {
                let _ = writeln!(
                    s,
                    "    link j{j} {{ mass = 3 kg, com = [0, 0, 0.1 m], inertia_com = [0.01, 0, 0, 0.01, 0, 0.005] }}"
                );
            }
            _ => {
                let _ = writeln!(s, "    link j{j} general");
            }
        }
    }
    for j in (n / 10..=n).step_by(n / 10) {
        let _ = writeln!(s, "    wrench j{j} {{ FZ = -50 N }}");
    }
    s.push_str("}\n");
    s
}

/// The whole front end through a fresh salsa database: every diagnostic and every robot's IR.
fn check_salsa(text: &str) -> usize {
    let db = RootDatabase::new();
    let file = SourceFile::new(&db, "bench.symo".to_string(), String::new(), text.to_string());
    let mut count = queries::file_diagnostics(&db, file).len();
    for loc in queries::robots(&db, file) {
        count += queries::robot_ir(&db, loc).as_ref().map_or(0, |r| r.frames.len());
    }
    count
}

/// The pure pipeline, without salsa: parse, then analyse every robot.
fn check_pure(text: &str) -> usize {
    let types: HashMap<String, JointTypeDef> = HashMap::new();
    let (file, diagnostics) = robotc_syntax::parse(text);
    let mut count = diagnostics.len();
    for item in &file.items {
        if let Item::Robot(robot) = item {
            let analysis = robotc_sema::analyze_robot(robot, &types);
            count += analysis.diagnostics.len() + analysis.robot.frames.len();
        }
    }
    count
}

fn assert_no_errors(name: &str, text: &str) {
    let db = RootDatabase::new();
    let file = SourceFile::new(&db, format!("{name}.symo"), String::new(), text.to_string());
    let errors: Vec<_> =
        queries::file_diagnostics(&db, file).iter().filter(|d| d.severity == Severity::Error).cloned().collect();
    assert!(errors.is_empty(), "{name} has errors: {errors:#?}");
    let robots = queries::robots(&db, file);
    assert_eq!(robots.len(), 1, "{name}: one robot");
    assert!(queries::robot_ir(&db, robots[0]).is_some(), "{name}: the robot lowers");
}

fn benches(c: &mut Criterion) {
    let tree = tree_robot(1000);
    assert_no_errors("tree1000", &tree);
    assert_no_errors("rx90", RX90);
    let ir_frames = {
        let db = RootDatabase::new();
        let file = SourceFile::new(&db, "t.symo".to_string(), String::new(), tree.clone());
        let loc = queries::robots(&db, file)[0];
        queries::robot_ir(&db, loc).as_ref().map(|r| r.frames.len())
    };
    assert_eq!(ir_frames, Some(1000), "the tree has 1000 frames");
    eprintln!("generated tree: {} bytes, {} lines", tree.len(), tree.lines().count());

    let mut g = c.benchmark_group("frontend");
    g.sample_size(20).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    g.bench_function("lex only 1000-link", |b| b.iter(|| robotc_syntax::lex(black_box(&tree)).len()));
    g.bench_function("parse only 1000-link", |b| b.iter(|| robotc_syntax::parse(black_box(&tree)).0.items.len()));
    g.bench_function("parse+lower+validate 1000-link tree/salsa", |b| b.iter(|| check_salsa(black_box(&tree))));
    g.bench_function("parse+lower+validate 1000-link tree/pure", |b| b.iter(|| check_pure(black_box(&tree))));
    g.bench_function("rx90 check (in process)/salsa", |b| b.iter(|| check_salsa(black_box(RX90))));
    g.bench_function("rx90 check (in process)/pure", |b| b.iter(|| check_pure(black_box(RX90))));
    g.bench_function("fresh database only", |b| b.iter(|| black_box(RootDatabase::new())));
    g.finish();
}

criterion_group!(frontend, benches);
criterion_main!(frontend);
