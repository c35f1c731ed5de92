//! The loop checks behind the E06xx / W06xx diagnostics, which run on every edit of a robot
//! with loops: `loop_diagnostics` for the SR400 and the AKR-3000 must stay under 10 ms.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use robotc_ir::Robot;
use robotc_models::loops::{close_loops, loop_diagnostics};

fn robot(path: &str) -> Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path);
    let text = std::fs::read_to_string(&path).unwrap();
    let db = robotc_db::RootDatabase::new();
    let file = robotc_db::SourceFile::new(&db, path.display().to_string(), String::new(), text);
    let loc = robotc_db::queries::robots(&db, file)[0];
    robotc_db::queries::robot_ir(&db, loc).clone().expect("lowered")
}

fn loops(c: &mut Criterion) {
    let sr400 = robot("std/robots/sr400.symo");
    let akr = robot("std/robots/akr3000.symo");
    c.bench_function("loop_diagnostics/sr400", |b| b.iter(|| loop_diagnostics(black_box(&sr400))));
    c.bench_function("loop_diagnostics/akr3000", |b| b.iter(|| loop_diagnostics(black_box(&akr))));
    let active = [("t2".to_string(), 0.3), ("t7".to_string(), -0.2)].into();
    let start = Default::default();
    c.bench_function("close_loops/sr400", |b| b.iter(|| close_loops(black_box(&sr400), &active, &start)));
}

criterion_group!(benches, loops);
criterion_main!(benches);
