//! `robotc loads` on the geared RX-90 of `examples/loads`: the files it writes, the consistency
//! of its columns (partial loads sum to the resultant, the components to the total, all on the
//! motor shaft), and the energy balance: with friction left out, Σj ∫ Γj q̇j dt over a smooth
//! trajectory equals the change of kinetic plus potential energy of the independent reference
//! (`robotc_reference`), within the trapezoid rule's error.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const ROBOT: &str = "examples/loads/rx90_geared.symo";

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-loads-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn ok(out: &Output) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "robotc failed:\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    stdout
}

/// A CSV of numbers with a header.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect()).collect();
    (header, rows)
}

fn robot() -> robotc_ir::Robot {
    let text = std::fs::read_to_string(repo().join(ROBOT)).unwrap();
    let db = robotc_db::RootDatabase::new();
    let file = robotc_db::SourceFile::new(&db, ROBOT.to_string(), String::new(), text);
    let loc = robotc_db::queries::robots(&db, file)[0];
    robotc_db::queries::robot_ir(&db, loc).clone().expect("lowered")
}

fn close(failures: &mut Vec<String>, what: &str, a: f64, b: f64, tol: f64) {
    if (a - b).abs() > tol * (1.0 + b.abs()) || a.is_nan() {
        failures.push(format!("{what}: {a} vs {b}"));
    }
}

#[test]
fn waypoints_give_consistent_torques_energies_and_plots() {
    let dir = out_dir("waypoints");
    let d = dir.display().to_string();
    let stdout = ok(&robotc(&[
        "loads",
        ROBOT,
        "--waypoints",
        "examples/loads/rx90_waypoints.csv",
        "--dt",
        "0.02",
        "--plot",
        "--out",
        &d,
    ]));
    assert!(stdout.contains("energy per joint"), "{stdout}");
    for f in ["torques.csv", "energy.csv", "loads.svg", "loads-gravity.svg", "loads-coriolis.svg", "loads-inertial.svg"]
    {
        assert!(dir.join(f).is_file(), "{f} not written");
    }
    for f in ["loads.svg", "loads-gravity.svg", "loads-coriolis.svg", "loads-inertial.svg"] {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap();
        let head = svg.trim_start();
        assert!(head.starts_with("<svg") || head.starts_with("<?xml"), "{f}: {}", &head[..40.min(head.len())]);
        assert!(svg.trim_end().ends_with("</svg>"), "{f} is not closed");
        assert!(svg.contains("<polyline") || svg.contains("<path"), "{f} has no curve");
        assert!(svg.contains("joint 6"), "{f}: one panel per joint");
    }
    let (header, rows) = read_csv(&dir.join("torques.csv"));
    assert_eq!(rows.len(), 241, "4.8 s every 0.02 s");
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let col = |n: &str| header.iter().position(|h| h == n).unwrap_or_else(|| panic!("no column {n}: {header:?}"));
    let mut failures = Vec::new();
    let robot = robot();
    for j in 1..=6usize {
        // the columns of joint j: every link it carries, each kind
        for kind in ["GG", "GC", "GI"] {
            let parts: Vec<usize> = (j..=6).map(|i| col(&format!("{kind}{j}_{i}"))).collect();
            for r in &rows {
                let sum: f64 = parts.iter().map(|&c| r[c]).sum();
                close(&mut failures, &format!("{kind}{j} = sum of partials"), sum, r[col(&format!("{kind}{j}"))], 1e-9);
            }
        }
        let gr = robot.links[j - 1].gr.eval(&|_| None).unwrap();
        let fv = robot.links[j - 1].fv.eval(&|_| None).unwrap();
        for r in &rows {
            let parts: f64 = ["GG", "GC", "GI", "GF"].iter().map(|k| r[col(&format!("{k}{j}"))]).sum();
            close(&mut failures, &format!("GM{j} = GG + GC + GI + GF"), parts, r[col(&format!("GM{j}"))], 1e-9);
            // friction on the motor shaft: FV q̇ / GR
            let qp = r[col(&format!("QP{j}"))];
            close(&mut failures, &format!("GF{j} = FV q̇ / GR"), r[col(&format!("GF{j}"))], fv * qp / gr, 1e-9);
        }
        // the trajectory ends at rest at the last waypoint C
        let last = rows.last().unwrap();
        close(&mut failures, &format!("QP{j} at the end"), last[col(&format!("QP{j}"))], 0.0, 1e-9);
    }
    let c = [-0.6, 0.2, 1.1, -0.4, 0.7, -0.8];
    for (k, &x) in c.iter().enumerate() {
        close(&mut failures, "t at C", rows.last().unwrap()[col(&format!("t{}", k + 1))], x, 1e-9);
    }
    // energy.csv: per joint, GM = GG + GC + GI + GF, friction dissipates
    let text = std::fs::read_to_string(dir.join("energy.csv")).unwrap();
    let mut energy: HashMap<(usize, String), f64> = HashMap::new();
    for line in text.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        energy.insert((v[0].parse().unwrap(), v[1].to_string()), v[2].parse().unwrap());
    }
    for j in 1..=6 {
        let e = |k: &str| energy[&(j, k.to_string())];
        close(&mut failures, &format!("energy {j}"), e("GG") + e("GC") + e("GI") + e("GF"), e("GM"), 1e-9);
        assert!(e("GF") > 0.0, "friction of joint {j} dissipates: {}", e("GF"));
        let partial: f64 = (j..=6).map(|i| e(&format!("GG_{i}"))).sum();
        close(&mut failures, &format!("energy GG {j} = sum of partials"), partial, e("GG"), 1e-9);
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Without friction, the energy the motors give is the change of kinetic plus potential
/// energy (the rotor's ½ IA q̇² included), over a smooth trajectory sampled finely.
#[test]
fn the_energy_without_friction_is_the_change_of_mechanical_energy() {
    let dir = out_dir("energy");
    std::fs::create_dir_all(&dir).unwrap();
    let robot = robot();
    let n = 6;
    let (t_end, dt) = (1.5, 0.0025);
    let steps = (t_end / dt) as usize;
    let q = |k: usize, t: f64| 0.3 * (k as f64) - 0.5 + 0.6 * ((1.0 + 0.3 * k as f64) * t).sin();
    let qd = |k: usize, t: f64| 0.6 * (1.0 + 0.3 * k as f64) * ((1.0 + 0.3 * k as f64) * t).cos();
    let qdd = |k: usize, t: f64| -0.6 * (1.0 + 0.3 * k as f64).powi(2) * ((1.0 + 0.3 * k as f64) * t).sin();
    let mut csv = String::from("t");
    for p in ["t", "QP", "QDP"] {
        for k in 1..=n {
            csv.push_str(&format!(",{p}{k}"));
        }
    }
    csv.push('\n');
    for s in 0..=steps {
        let t = s as f64 * dt;
        csv.push_str(&format!("{t}"));
        for f in [&q as &dyn Fn(usize, f64) -> f64, &qd, &qdd] {
            for k in 0..n {
                csv.push_str(&format!(",{}", f(k, t)));
            }
        }
        csv.push('\n');
    }
    let traj = dir.join("traj.csv");
    std::fs::write(&traj, csv).unwrap();
    let d = dir.display().to_string();
    ok(&robotc(&[
        "loads",
        ROBOT,
        "--trajectory",
        &traj.display().to_string(),
        "--without",
        "friction",
        "--format",
        "json",
        "--out",
        &d,
    ]));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("loads.json")).unwrap()).unwrap();
    assert_eq!(json["rows"].as_array().unwrap().len(), steps + 1);
    let energy = json["energy"].as_object().unwrap();
    assert_eq!(energy.len(), n);
    let total: f64 = energy.values().map(|e| e["GM"].as_f64().unwrap()).sum();
    let friction: f64 = energy.values().map(|e| e["GF"].as_f64().unwrap()).sum();
    assert_eq!(friction, 0.0, "--without friction");
    let reference = robotc_reference::Model::from_robot(&robot, &|_| None).expect("numeric robot");
    let at =
        |t: f64| -> (Vec<f64>, Vec<f64>) { ((0..n).map(|k| q(k, t)).collect(), (0..n).map(|k| qd(k, t)).collect()) };
    let mech = |t: f64| {
        let (q, qd) = at(t);
        reference.kinetic_energy(&q, &qd) + reference.potential_energy(&q)
    };
    let change = mech(t_end) - mech(0.0);
    assert!(change.abs() > 1.0, "a trajectory that changes the energy: {change}");
    // the trapezoid rule's error is O(dt²): ~1e-5 relative here
    assert!((total - change).abs() < 1e-4 * (1.0 + change.abs()), "∫Γᵀq̇ dt = {total}, ΔE + ΔU = {change}");
    // and with friction, the motors give more
    let with = dir.join("with");
    ok(&robotc(&[
        "loads",
        ROBOT,
        "--trajectory",
        &traj.display().to_string(),
        "--format",
        "json",
        "--out",
        &with.display().to_string(),
    ]));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(with.join("loads.json")).unwrap()).unwrap();
    let total_with: f64 = json["energy"].as_object().unwrap().values().map(|e| e["GM"].as_f64().unwrap()).sum();
    assert!(total_with > total + 0.1, "{total_with} vs {total}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_parameters_are_named_with_the_values_option() {
    let dir = out_dir("missing");
    let out = robotc(&[
        "loads",
        "std/robots/rx90.symo",
        "--waypoints",
        "examples/loads/rx90_waypoints.csv",
        "--out",
        &dir.display().to_string(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("XX2") && err.contains("M6") && err.contains("G3") && err.contains("--values"), "{err}");
    assert!(!err.contains("QP1") && !err.contains(" t1"), "joint variables are not parameters: {err}");
}

#[test]
fn an_infeasible_segment_is_refused() {
    let dir = out_dir("infeasible");
    std::fs::create_dir_all(&dir).unwrap();
    let wp = dir.join("wp.csv");
    std::fs::write(&wp, "duration,accel,decel,t1,t2,t3,t4,t5,t6\n0,0,0,0,0,0,0,0,0\n1,1,1,3,0,0,0,0,0\n").unwrap();
    let out = robotc(&["loads", ROBOT, "--waypoints", &wp.display().to_string(), "--out", &dir.display().to_string()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("segment 1") && err.contains("`t1`"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Hostile inputs are refused up front with a message naming what is wrong: NaN or infinite
/// waypoints (from the file) and `--dt` (from the command line), a duration that is not finite,
/// and a segment so long that its samples would exhaust the memory (1e12 s at 5 ms is 2e14
/// samples: the refusal comes before any allocation, so this test is fast).
#[test]
fn hostile_waypoints_are_refused_with_the_waypoint_or_the_limit() {
    const HEADER: &str = "duration,accel,decel,t1,t2,t3,t4,t5,t6\n0,0,0,0,0,0,0,0,0\n";
    let cases: &[(&str, &str, &[&str], &[&str])] = &[
        ("nan", "1,2,2,NaN,0,0,0,0,0\n", &[], &["waypoint 2", "`t1` is NaN", "finite"]),
        ("inf", "1,2,2,0,0,0,0,inf,0\n", &[], &["waypoint 2", "`t5` is inf", "finite"]),
        ("minus-inf-start", "", &[], &["waypoint 1"]),
        ("inf-duration", "inf,2,2,0.1,0,0,0,0,0\n", &[], &["waypoint 2", "`duration` is inf"]),
        ("nan-accel", "1,nan,2,0.1,0,0,0,0,0\n", &[], &["waypoint 2", "`accel` is NaN"]),
        ("dt-inf", "1,2,2,0.1,0,0,0,0,0\n", &["--dt", "inf"], &["--dt inf", "positive finite"]),
        ("dt-nan", "1,2,2,0.1,0,0,0,0,0\n", &["--dt", "NaN"], &["--dt NaN", "positive finite"]),
        ("dt-zero", "1,2,2,0.1,0,0,0,0,0\n", &["--dt", "0"], &["--dt 0", "positive finite"]),
        (
            "huge",
            "1e12,2,2,0.1,0,0,0,0,0\n",
            &[],
            &["the waypoints last 1000000000000 s", "limit of 1000000 samples", "raise --dt"],
        ),
        ("many", "1e4,2,2,0.1,0,0,0,0,0\n", &["--dt", "0.001"], &["at --dt 0.001 s", "limit of 1000000 samples"]),
    ];
    let dir = out_dir("hostile");
    std::fs::create_dir_all(&dir).unwrap();
    let mut failures = Vec::new();
    for (name, rows, args, expected) in cases {
        let wp = dir.join(format!("{name}.csv"));
        let text = if *name == "minus-inf-start" {
            HEADER.replace("0,0,0,0,0,0,0,0,0", "0,0,0,-inf,0,0,0,0,0") + "1,2,2,0.1,0,0,0,0,0\n"
        } else {
            format!("{HEADER}{rows}")
        };
        std::fs::write(&wp, text).unwrap();
        let (wp, out) = (wp.display().to_string(), dir.join(name).display().to_string());
        let mut all = vec!["loads", ROBOT, "--waypoints", &wp, "--out", &out];
        all.extend_from_slice(args);
        let output = robotc(&all);
        let err = String::from_utf8_lossy(&output.stderr);
        if output.status.success() {
            failures.push(format!("{name}: accepted"));
        } else if let Some(missing) = expected.iter().find(|e| !err.contains(*e)) {
            failures.push(format!("{name}: no {missing:?} in: {err}"));
        }
        if dir.join(name).exists() {
            failures.push(format!("{name}: wrote {out} before refusing"));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The same check for `--trajectory`: a NaN sample is named, not evaluated into NaN torques.
#[test]
fn a_non_finite_trajectory_sample_is_refused() {
    let dir = out_dir("nan-trajectory");
    std::fs::create_dir_all(&dir).unwrap();
    let names: Vec<String> = (1..=6).flat_map(|j| [format!("t{j}"), format!("QP{j}"), format!("QDP{j}")]).collect();
    let zeros = vec!["0"; names.len()].join(",");
    let mut nan = vec!["0"; names.len()];
    nan[4] = "nan";
    let text = format!("t,{}\n0,{zeros}\n0.1,{}\n", names.join(","), nan.join(","));
    let path = dir.join("traj.csv");
    std::fs::write(&path, text).unwrap();
    let out = dir.join("out").display().to_string();
    let output = robotc(&["loads", ROBOT, "--trajectory", &path.display().to_string(), "--out", &out]);
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "accepted");
    assert!(err.contains("sample 2") && err.contains(&format!("`{}` is NaN", names[4])), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---- the plots, read back from the SVG ------------------------------------------------------

/// The elements `<tag …>` of an SVG as (attributes, text content), the content trimmed.
fn elements(svg: &str, tag: &str) -> Vec<(HashMap<String, String>, String)> {
    let open = format!("<{tag} ");
    let mut out = Vec::new();
    for piece in svg.split(&open).skip(1) {
        let end = piece.find('>').expect("a closed tag");
        let (head, rest) = (&piece[..end], &piece[end + 1..]);
        let mut attrs = HashMap::new();
        for pair in head.trim_end_matches('/').split("\" ") {
            if let Some((k, v)) = pair.split_once("=\"") {
                attrs.insert(k.trim().to_string(), v.trim_end_matches('"').to_string());
            }
        }
        let content = if head.ends_with('/') { "" } else { rest.split(&format!("</{tag}>")).next().unwrap_or("") };
        out.push((attrs, content.trim().to_string()));
    }
    out
}

/// An axis-aligned rectangle: x0, y0, x1, y1 (px).
type Rect = [f64; 4];

fn rects(svg: &str, stroke: &str) -> Vec<Rect> {
    let num = |a: &HashMap<String, String>, k: &str| a[k].parse::<f64>().unwrap();
    elements(svg, "rect")
        .into_iter()
        .filter(|(a, _)| a.get("stroke").map(String::as_str) == Some(stroke))
        .map(|(a, _)| {
            let (x, y) = (num(&a, "x"), num(&a, "y"));
            [x, y, x + num(&a, "width"), y + num(&a, "height")]
        })
        .collect()
}

fn inside(r: &Rect, (x, y): (f64, f64), slack: f64) -> bool {
    x >= r[0] - slack && x <= r[2] + slack && y >= r[1] - slack && y <= r[3] + slack
}

fn overlap(a: &Rect, b: &Rect) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// The frame plotters draws around each plotting rectangle (`FRAME` in src/loads.rs) and the
/// legend's border.
const FRAME: &str = "#5A5A5A";
const LEGEND: &str = "#000000";

/// The plots: every legend lies outside every plotting rectangle, to the right of its panel's;
/// its entries are the panel's curves that are not zero everywhere (from torques.csv), and
/// only those are drawn, inside the rectangle; no tick reads `-0`.
#[test]
fn the_plots_put_legends_outside_and_leave_out_zero_curves() {
    let dir = out_dir("plots");
    let d = dir.display().to_string();
    ok(&robotc(&[
        "loads",
        ROBOT,
        "--waypoints",
        "examples/loads/rx90_waypoints.csv",
        "--dt",
        "0.05",
        "--plot",
        "--out",
        &d,
    ]));
    let (header, rows) = read_csv(&dir.join("torques.csv"));
    let column = |n: &str| -> Option<Vec<f64>> {
        let c = header.iter().position(|h| h == n)?;
        Some(rows.iter().map(|r| r[c]).collect())
    };
    // the legend keys of a panel: `GG2` for a resultant or total, `link 3` for a partial load
    let expected = |names: Vec<(String, String)>| -> Vec<String> {
        let curves: Vec<(String, Vec<f64>)> = names.into_iter().filter_map(|(k, n)| Some((k, column(&n)?))).collect();
        let scale = curves.iter().flat_map(|(_, v)| v.iter()).fold(1.0f64, |m, x| m.max(x.abs()));
        let mut keys: Vec<String> =
            curves.into_iter().filter(|(_, v)| v.iter().any(|x| x.abs() > 1e-12 * scale)).map(|(k, _)| k).collect();
        keys.sort();
        keys
    };
    let mut omitted = 0;
    for (file, letter) in [("loads.svg", None), ("loads-gravity.svg", Some('G')), ("loads-inertial.svg", Some('I'))] {
        let svg = std::fs::read_to_string(dir.join(file)).unwrap();
        let mut frames = rects(&svg, FRAME);
        let legends = rects(&svg, LEGEND);
        assert_eq!(frames.len(), 6, "{file}: one plotting rectangle a joint");
        // row-major, as the panels are laid out: joint 1 first
        frames.sort_by(|a, b| (a[1], a[0]).partial_cmp(&(b[1], b[0])).unwrap());
        let texts: Vec<((f64, f64), String)> = elements(&svg, "text")
            .into_iter()
            .map(|(a, c)| ((a["x"].parse().unwrap(), a["y"].parse().unwrap()), c))
            .collect();
        for (_, t) in &texts {
            let negative_zero = t.strip_prefix('-').and_then(|r| r.parse::<f64>().ok()) == Some(0.0);
            assert!(!negative_zero, "{file}: a tick reads {t:?}");
        }
        let mut entries_total = 0;
        for (j, frame) in frames.iter().enumerate().map(|(k, f)| (k + 1, f)) {
            let names: Vec<(String, String)> = match letter {
                None => ["GM", "GG", "GC", "GI", "GF", "GW"]
                    .iter()
                    .map(|p| (format!("{p}{j}"), format!("{p}{j}")))
                    .collect(),
                Some(l) => {
                    let mut v = vec![(format!("G{l}{j}"), format!("G{l}{j}"))];
                    v.extend((j..=6).map(|i| (format!("link {i}"), format!("G{l}{j}_{i}"))));
                    v
                }
            };
            let want = expected(names.clone());
            omitted += names.iter().filter(|(_, n)| column(n).is_some()).count() - want.len();
            // its legend: level with it, to its right, no other plotting rectangle between
            let between = |l: &Rect| frames.iter().any(|f| f[0] >= frame[2] && f[0] < l[0]);
            let legend = legends.iter().find(|l| (l[1] - frame[1]).abs() < 1.0 && l[0] >= frame[2] && !between(l));
            let Some(legend) = legend else {
                assert!(want.is_empty(), "{file}: joint {j} has curves {want:?} but no legend");
                continue;
            };
            let mut got: Vec<String> = texts
                .iter()
                .filter(|(p, _)| inside(legend, *p, 0.0))
                .map(|(_, t)| t.split_once('(').map_or(t.clone(), |(_, r)| r.trim_end_matches(')').to_string()))
                .collect();
            got.sort();
            assert_eq!(got, want, "{file}: the legend of joint {j}");
            entries_total += got.len();
        }
        for l in &legends {
            for f in &frames {
                assert!(!overlap(l, f), "{file}: legend {l:?} over the plotting rectangle {f:?}");
            }
        }
        // the curves: polylines of many points (a legend's sample line has two), each inside a
        // plotting rectangle, one per legend entry
        let curves: Vec<Vec<(f64, f64)>> = elements(&svg, "polyline")
            .into_iter()
            .map(|(a, _)| {
                a["points"]
                    .split_whitespace()
                    .map(|p| {
                        let (x, y) = p.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect::<Vec<(f64, f64)>>()
            })
            .filter(|p| p.len() > 2)
            .collect();
        assert_eq!(curves.len(), entries_total, "{file}: one curve a legend entry");
        for c in &curves {
            assert!(frames.iter().any(|f| c.iter().all(|p| inside(f, *p, 1.0))), "{file}: a curve outside the plots");
        }
    }
    // joint 1's axis is vertical: its gravity load and all its partial gravity loads are zero
    assert!(omitted >= 7, "zero curves left out: {omitted}");
    std::fs::remove_dir_all(&dir).unwrap();
}
