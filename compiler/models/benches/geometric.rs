//! Building and optimizing the fast geometric model: the RX-90, and generated serial chains
//! of 25, 50 and 100 links (the build must stay linear in the number of links).

use criterion::{Criterion, criterion_group, criterion_main};
use robotc_ir::Robot;
use robotc_models::geometric::{FrameId, fast_geometric_model, transformation_matrix};

fn lower(text: &str) -> Robot {
    let db = robotc_db::RootDatabase::new();
    let file = robotc_db::SourceFile::new(&db, "bench.symo".into(), String::new(), text.to_string());
    let errors: Vec<_> = robotc_db::queries::file_diagnostics(&db, file)
        .iter()
        .filter(|d| d.severity == robotc_syntax::Severity::Error)
        .cloned()
        .collect();
    assert!(errors.is_empty(), "{errors:?}");
    let loc = robotc_db::queries::robots(&db, file)[0];
    robotc_db::queries::robot_ir(&db, loc).clone().expect("lowered")
}

/// A serial chain alternating the RX-90's joint placements.
fn chain(n: usize) -> String {
    let mut text = String::from("robot Chain {\n    param L = 0.3 m\n    joint j1 revolute on base\n");
    for j in 2..=n {
        let placement = match j % 3 {
            0 => "{ alpha = 90 deg }",
            1 => "{ d = L }",
            _ => "{ alpha = -90 deg, r = L }",
        };
        text.push_str(&format!("    joint j{j} revolute on j{} {placement}\n", j - 1));
    }
    text.push_str("}\n");
    text
}

fn bench(c: &mut Criterion) {
    let rx90 = lower(include_str!("../../../std/robots/rx90.symo"));
    let mut group = c.benchmark_group("fgm");
    group.sample_size(20);
    group.bench_function("RX-90 0T6 fast (build + optimize)", |b| {
        b.iter(|| fast_geometric_model(&rx90, &[(0, 6)], &["*"]))
    });
    group.bench_function("RX-90 0T6 expanded (trm)", |b| b.iter(|| transformation_matrix(&rx90, &[(0, 6)], &["*"])));
    for n in [25usize, 50, 100] {
        let robot = lower(&chain(n));
        let pairs = [(0, n as FrameId)];
        group.bench_function(format!("{n}-link chain 0T{n} fast"), |b| {
            b.iter(|| fast_geometric_model(&robot, &pairs, &["*"]))
        });
    }
    group.finish();
    let fgm = fast_geometric_model(&rx90, &[(0, 6)], &["*"]);
    eprintln!("RX-90 0T6 fast form: {} (before: {})", fgm.after, fgm.before);
}

criterion_group!(benches, bench);
criterion_main!(benches);
