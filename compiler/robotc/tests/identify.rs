//! `robotc identify`, end to end: a three-joint arm (`tests/fixtures/ident_3r.symo`) with
//! known physical parameters (inertial, rotor inertia, viscous and Coulomb friction) tracks an
//! exciting trajectory (sums of sines) under a computed-torque controller; the motion is
//! simulated by the direct dynamics of `robotc_reference` (articulated bodies, RK4 of the
//! closed loop, sampled every 2 ms),
//! Gaussian noise is added to the torques, the CSV is written, and `robotc identify`
//! recovers the identifiable (regrouped) parameters: each estimate lies within 4 of its
//! reported standard deviations of the true regrouped value, and the well-identified ones
//! (%σ < 1) within 3 %. With `dim` (q, q̇, q̈ measured) and with `fdi` (q only).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use robotc_ir::Robot;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const FIXTURE: &str = "compiler/robotc/tests/fixtures/ident_3r.symo";

fn robot() -> Robot {
    let text = std::fs::read_to_string(repo().join(FIXTURE)).unwrap();
    let db = robotc_db::RootDatabase::new();
    let file = robotc_db::SourceFile::new(&db, FIXTURE.to_string(), String::new(), text);
    let loc = robotc_db::queries::robots(&db, file)[0];
    robotc_db::queries::robot_ir(&db, loc).clone().expect("lowered")
}

/// xorshift64*.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }

    /// Box–Muller.
    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.next().max(1e-300), self.next());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// Physical parameters of link j (origin-frame inertia by Huygens–Steiner), IAj, FVj, FSj.
fn true_parameters(rng: &mut Rng) -> HashMap<String, f64> {
    let mut k = HashMap::new();
    for j in 1..=3 {
        let m = rng.range(2.0, 8.0);
        let c = [rng.range(-0.2, 0.2), rng.range(-0.2, 0.2), rng.range(-0.2, 0.2)];
        let i = [rng.range(0.02, 0.2), rng.range(0.02, 0.2), rng.range(0.02, 0.2)];
        let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let jj = |r: usize, s: usize| {
            let central = if r == s { i[r] } else { 0.0 };
            central + m * (if r == s { c2 } else { 0.0 } - c[r] * c[s])
        };
        for (name, v) in [
            ("XX", jj(0, 0)),
            ("XY", jj(0, 1)),
            ("XZ", jj(0, 2)),
            ("YY", jj(1, 1)),
            ("YZ", jj(1, 2)),
            ("ZZ", jj(2, 2)),
            ("MX", m * c[0]),
            ("MY", m * c[1]),
            ("MZ", m * c[2]),
            ("M", m),
            ("IA", rng.range(0.05, 0.5)),
            ("FV", rng.range(0.5, 3.0)),
            ("FS", rng.range(0.5, 3.0)),
        ] {
            k.insert(format!("{name}{j}"), v);
        }
    }
    k
}

struct Simulation {
    rows: Vec<Vec<f64>>,
}

/// RK4 of the reference direct dynamics under a computed-torque law (model-based feedforward
/// and PD on the tracking error) for `steps` samples of 2 ms, the harmonics' amplitudes
/// multiplied by `amplitude`; every sample is (t, q, q̇, q̈, Γ).
fn simulate(model: &robotc_reference::Model, rng: &mut Rng, amplitude: f64, steps: usize) -> Simulation {
    let n = 3;
    // q_d = Σ a sin(w t + p), three harmonics per joint
    let harmonics: Vec<Vec<[f64; 3]>> = (0..n)
        .map(|_| {
            (1..=3)
                .map(|m| {
                    let a = amplitude * rng.range(0.3, 0.8) / m as f64;
                    [a, 0.9 * m as f64 + rng.range(0.0, 0.4), rng.range(0.0, 6.3)]
                })
                .collect()
        })
        .collect();
    let desired = |t: f64| {
        let mut out = [[0.0; 3]; 3];
        for (j, hs) in harmonics.iter().enumerate() {
            for &[a, w, p] in hs {
                out[0][j] += a * (w * t + p).sin();
                out[1][j] += a * w * (w * t + p).cos();
                out[2][j] -= a * w * w * (w * t + p).sin();
            }
        }
        out
    };
    let (kp, kd) = (100.0, 20.0);
    let torque = |t: f64, q: &[f64], qd: &[f64]| -> Vec<f64> {
        let [a, b, c] = desired(t);
        let mut ff = model.rnea(&a, &b, &c);
        for j in 0..n {
            ff[j] += kp * (a[j] - q[j]) + kd * (b[j] - qd[j]);
        }
        ff
    };
    let h = 0.002;
    let [q0, qd0, _] = desired(0.0);
    let (mut q, mut qd) = (q0.to_vec(), qd0.to_vec());
    let mut rows = Vec::with_capacity(steps);
    let axpy = |x: &[f64], a: f64, y: &[f64]| -> Vec<f64> { x.iter().zip(y).map(|(x, y)| x + a * y).collect() };
    for k in 0..steps {
        let t = k as f64 * h;
        let gam = torque(t, &q, &qd);
        let qdd = model.forward_dynamics(&q, &qd, &gam);
        let mut row = vec![t];
        row.extend(&q);
        row.extend(&qd);
        row.extend(&qdd);
        row.extend(&gam);
        rows.push(row);
        // RK4 of the closed loop (the controller is continuous: Γ(t) is smooth)
        let f = |t: f64, q: &[f64], qd: &[f64]| (qd.to_vec(), model.forward_dynamics(q, qd, &torque(t, q, qd)));
        let (k1q, k1v) = (qd.clone(), qdd);
        let (k2q, k2v) = f(t + h / 2.0, &axpy(&q, h / 2.0, &k1q), &axpy(&qd, h / 2.0, &k1v));
        let (k3q, k3v) = f(t + h / 2.0, &axpy(&q, h / 2.0, &k2q), &axpy(&qd, h / 2.0, &k2v));
        let (k4q, k4v) = f(t + h, &axpy(&q, h, &k3q), &axpy(&qd, h, &k3v));
        for j in 0..n {
            q[j] += h / 6.0 * (k1q[j] + 2.0 * k2q[j] + 2.0 * k3q[j] + k4q[j]);
            qd[j] += h / 6.0 * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j]);
        }
    }
    Simulation { rows }
}

fn write_csv(path: &Path, sim: &Simulation, columns: &[usize], header: &str) {
    let mut s = String::from(header);
    s.push('\n');
    for row in &sim.rows {
        let fields: Vec<String> = columns.iter().map(|&c| format!("{:e}", row[c])).collect();
        s.push_str(&fields.join(","));
        s.push('\n');
    }
    std::fs::write(path, s).unwrap();
}

const FULL_HEADER: &str = "t,t1,t2,t3,QP1,QP2,QP3,QDP1,QDP2,QDP3,GAM1,GAM2,GAM3";

/// The simulated measurements of the arm with parameters `truth` (see [`simulate`]), with
/// Gaussian noise of 1 % of the largest torque on Γ.
fn measured(robot: &Robot, truth: &HashMap<String, f64>, amplitude: f64, steps: usize) -> Simulation {
    let model = robotc_reference::Model::from_robot(robot, &|s| truth.get(s).copied()).expect("reference model");
    assert_eq!(model.dof(), 3);
    let mut sim = simulate(&model, &mut Rng(7), amplitude, steps);
    let peak = sim.rows.iter().flat_map(|r| r[10..13].iter().map(|x| x.abs())).fold(0.0, f64::max);
    let mut noise = Rng(8);
    for row in &mut sim.rows {
        for g in &mut row[10..13] {
            *g += 0.01 * peak * noise.gauss();
        }
    }
    sim
}

/// A fresh temporary directory for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-identify-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

/// The warnings of a JSON report: (kind, parameters, message).
fn warnings(report: &serde_json::Value) -> Vec<(String, Vec<String>, String)> {
    report["warnings"]
        .as_array()
        .expect("the report has warnings")
        .iter()
        .map(|w| {
            let parameters = w["parameters"].as_array().unwrap().iter().map(|p| p.as_str().unwrap().to_string());
            (w["kind"].as_str().unwrap().to_string(), parameters.collect(), w["message"].as_str().unwrap().to_string())
        })
        .collect()
}

fn identify(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("json")
}

/// Checks every estimate against the true value of its relation; returns the largest
/// relative error of the well-identified ones, for the report.
fn check(report: &serde_json::Value, truth: &HashMap<String, f64>, what: &str) -> f64 {
    let mut worst: f64 = 0.0;
    let params = report["parameters"].as_array().unwrap();
    assert!(params.len() >= 15, "{what}: {} parameters", params.len());
    let mut failures = Vec::new();
    for p in params {
        let name = p["name"].as_str().unwrap();
        let value: f64 = p["relation"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["coefficient"].as_f64().unwrap() * truth[r["parameter"].as_str().unwrap()])
            .sum();
        let (est, std, rel) =
            (p["estimate"].as_f64().unwrap(), p["std"].as_f64().unwrap(), p["relative_std_percent"].as_f64().unwrap());
        if (est - value).abs() > 4.0 * std + 1e-9 {
            failures.push(format!("{name}: {est} vs true {value} (std {std})"));
        }
        if rel < 1.0 {
            let err = (est - value).abs() / value.abs();
            worst = worst.max(err);
            if err > 0.03 {
                failures.push(format!("{name}: {est} vs true {value}: {:.3} % off with %sigma {rel:.3}", 100.0 * err));
            }
        }
    }
    assert!(failures.is_empty(), "{what}:\n{}\n{report:#}", failures.join("\n"));
    worst
}

#[test]
fn identify_recovers_simulated_parameters() {
    let robot = robot();
    let mut rng = Rng(0x1DE7_0001);
    let truth = true_parameters(&mut rng);
    let sim = measured(&robot, &truth, 1.0, 5000);
    let dir = scratch("recovers");
    let full = dir.join("full.csv");
    let positions = dir.join("positions.csv");
    write_csv(&full, &sim, &(0..13).collect::<Vec<_>>(), FULL_HEADER);
    write_csv(&positions, &sim, &[0, 1, 2, 3, 10, 11, 12], "t,t1,t2,t3,GAM1,GAM2,GAM3");
    let (full, positions) = (full.to_str().unwrap(), positions.to_str().unwrap());

    let dim = identify(&["identify", FIXTURE, "--data", full, "--format", "json"]);
    let worst_dim = check(&dim, &truth, "dim");
    let fdi = identify(&["identify", FIXTURE, "--data", positions, "--model", "fdi", "--format", "json"]);
    let worst_fdi = check(&fdi, &truth, "fdi");
    // the same identifiable parameters by both models
    let names = |r: &serde_json::Value| -> Vec<String> {
        r["parameters"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap().to_string()).collect()
    };
    assert_eq!(names(&dim), names(&fdi));
    // exciting data from a physical robot: no warning
    for (report, what) in [(&dim, "dim"), (&fdi, "fdi")] {
        assert_eq!(warnings(report), Vec::new(), "{what}");
    }
    // starting from the base parameters of the symbolic method: the same fit
    let based = identify(&["identify", FIXTURE, "--data", full, "--base", "--format", "json"]);
    assert_eq!(based["parameters"].as_array().unwrap().len(), dim["parameters"].as_array().unwrap().len());
    let (r1, r2) = (dim["residual"].as_f64().unwrap(), based["residual"].as_f64().unwrap());
    assert!((r1 - r2).abs() < 1e-6 * r1, "residual {r1} vs {r2} with --base");
    eprintln!(
        "dim: relative residual {:.3e}, cond {:.3e}, worst well-identified error {:.3} %; fdi: {:.3e}, {:.3e}, {:.3} %",
        dim["relative_residual"].as_f64().unwrap(),
        dim["condition_number"].as_f64().unwrap(),
        100.0 * worst_dim,
        fdi["relative_residual"].as_f64().unwrap(),
        fdi["condition_number"].as_f64().unwrap(),
        100.0 * worst_fdi
    );
    // the text report, and `dim` refusing data without accelerations
    let text = run(&["identify", FIXTURE, "--data", positions, "--model", "fdi", "--strict"]);
    assert_eq!(text.status.code(), Some(0), "{}", String::from_utf8_lossy(&text.stderr));
    assert!(!String::from_utf8_lossy(&text.stderr).contains("warning"));
    let text = String::from_utf8_lossy(&text.stdout);
    for needle in ["ZZR1", "ZZ1 + IA1 + YY2 + YY3 + 0.202500 M3", "no effect: XX1", "condition number of W"] {
        assert!(text.contains(needle), "{needle} in\n{text}");
    }
    let refused = run(&["identify", FIXTURE, "--data", positions]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("needs the joint velocities"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Data that do not excite the parameters: a trajectory that barely moves (1 % of the
/// amplitudes: the gravity columns are nearly constant, hence nearly dependent), and an
/// exciting trajectory sampled too sparsely (fewer than 10 equations per parameter). Each
/// warns, in the JSON report and on standard error, and `--strict` exits 1.
#[test]
fn identify_warns_when_the_data_do_not_excite() {
    let robot = robot();
    let truth = true_parameters(&mut Rng(0x1DE7_0001));
    let dir = scratch("excitation");
    let still = dir.join("still.csv");
    write_csv(&still, &measured(&robot, &truth, 0.01, 2500), &(0..13).collect::<Vec<_>>(), FULL_HEADER);
    let sparse = dir.join("sparse.csv");
    let mut sim = measured(&robot, &truth, 1.0, 5000);
    sim.rows = sim.rows.into_iter().step_by(100).collect();
    write_csv(&sparse, &sim, &(0..13).collect::<Vec<_>>(), FULL_HEADER);
    for (data, needle) in [(&still, "the condition number"), (&sparse, "fewer than 10 per parameter")] {
        let data = data.to_str().unwrap();
        let report = identify(&["identify", FIXTURE, "--data", data, "--format", "json"]);
        let found = warnings(&report);
        assert!(
            found.iter().any(|(kind, _, message)| kind == "excitation" && message.contains(needle)),
            "{data}: {needle} in {found:?}"
        );
        let strict = run(&["identify", FIXTURE, "--data", data, "--strict"]);
        assert_eq!(strict.status.code(), Some(1), "{data} with --strict");
        let stderr = String::from_utf8_lossy(&strict.stderr);
        assert!(stderr.contains("warning: ") && stderr.contains(needle), "{stderr}");
        assert!(String::from_utf8_lossy(&strict.stdout).contains("identifiable parameters"), "the report is printed");
    }
    // the threshold is an option: the still data pass a larger one (their estimates may still
    // be inconsistent: a barely excited parameter can come out negative)
    let still = still.to_str().unwrap();
    let condition =
        identify(&["identify", FIXTURE, "--data", still, "--format", "json"])["condition_number"].as_f64().unwrap();
    let lenient = format!("{}", 2.0 * condition);
    let report = identify(&["identify", FIXTURE, "--data", still, "--max-condition", &lenient, "--format", "json"]);
    let excitation: Vec<_> = warnings(&report).into_iter().filter(|(kind, _, _)| kind == "excitation").collect();
    assert_eq!(excitation, Vec::new());
    eprintln!("condition number of the barely moving trajectory: {condition:.3e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Data generated by a robot with a negative viscous friction on joint 2 (FV2 is identified
/// alone): the estimate is reported as physically inconsistent, and `--strict` exits 1.
#[test]
fn identify_reports_physically_inconsistent_estimates() {
    let robot = robot();
    let mut truth = true_parameters(&mut Rng(0x1DE7_0001));
    truth.insert("FV2".to_string(), -1.5);
    let dir = scratch("consistency");
    let data = dir.join("data.csv");
    write_csv(&data, &measured(&robot, &truth, 1.0, 3000), &(0..13).collect::<Vec<_>>(), FULL_HEADER);
    let data = data.to_str().unwrap();
    let report = identify(&["identify", FIXTURE, "--data", data, "--format", "json"]);
    let found = warnings(&report);
    assert_eq!(found.len(), 1, "{found:?}");
    let (kind, parameters, message) = &found[0];
    assert_eq!((kind.as_str(), parameters.clone()), ("consistency", vec!["FV2".to_string()]));
    assert!(message.contains("friction dissipates"), "{message}");
    let strict = run(&["identify", FIXTURE, "--data", data, "--strict"]);
    assert_eq!(strict.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&strict.stderr).contains("warning: the estimate of FV2 is negative"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `--help` of `--values` gives gravity with the sign the docs use: the acceleration of
/// gravity in frame 0, `G3` = −9.81 with z0 up.
#[test]
fn help_shows_gravity_as_the_docs_do() {
    let example = r#"{"G3": -9.81"#;
    let docs = std::fs::read_to_string(repo().join("docs/models/identification.md")).unwrap();
    assert!(docs.contains(example), "docs/models/identification.md gives {example}");
    let help = run(&["identify", "--help"]);
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains(example), "{help}");
    assert!(!help.contains(r#"{"G3": 9.81"#), "{help}");
}
