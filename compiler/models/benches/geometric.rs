//! Building and optimizing the fast geometric model: the RX-90, and generated serial chains
//! of 25, 50, 100 and 200 links (the build must stay linear in the number of links: the bench
//! ends with the time per link of each chain and its ratio to the 25-link chain's, measured in
//! the same process).

use criterion::{Criterion, criterion_group, criterion_main};
use robotc_ir::Robot;
use robotc_models::ModelOptions;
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

const CHAINS: [usize; 4] = [25, 50, 100, 200];

/// The median time of one fast-model build of the n-link chain, in seconds.
fn median_build(robot: &Robot, n: usize) -> f64 {
    let pairs = [(0, n as FrameId)];
    let mut times: Vec<f64> = (0..15)
        .map(|_| {
            let t = std::time::Instant::now();
            std::hint::black_box(fast_geometric_model(robot, &pairs, &["*"], &ModelOptions::default()));
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn bench(c: &mut Criterion) {
    let rx90 = lower(include_str!("../../../std/robots/rx90.symo"));
    let mut group = c.benchmark_group("fgm");
    group.sample_size(20);
    group.bench_function("RX-90 0T6 fast (build + optimize)", |b| {
        b.iter(|| fast_geometric_model(&rx90, &[(0, 6)], &["*"], &ModelOptions::default()))
    });
    group.bench_function("RX-90 0T6 expanded (trm)", |b| {
        b.iter(|| transformation_matrix(&rx90, &[(0, 6)], &["*"], &ModelOptions::default()))
    });
    for n in CHAINS {
        let robot = lower(&chain(n));
        let pairs = [(0, n as FrameId)];
        group.bench_function(format!("{n}-link chain 0T{n} fast"), |b| {
            b.iter(|| fast_geometric_model(&robot, &pairs, &["*"], &ModelOptions::default()))
        });
    }
    group.finish();
    // linearity: time per link against the 25-link chain's (1.0 = linear)
    let per_link: Vec<(usize, f64)> =
        CHAINS.iter().map(|&n| (n, median_build(&lower(&chain(n)), n) / n as f64)).collect();
    for &(n, t) in &per_link {
        eprintln!("{n:>4}-link chain: {:.1} µs per link, ×{:.2} the 25-link chain's", t * 1e6, t / per_link[0].1);
    }
    let fgm = fast_geometric_model(&rx90, &[(0, 6)], &["*"], &ModelOptions::default());
    eprintln!("RX-90 0T6 fast form: {} (before: {})", fgm.after, fgm.before);
}

criterion_group!(benches, bench);
criterion_main!(benches);
