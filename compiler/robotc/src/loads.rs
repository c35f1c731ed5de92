//! `robotc loads`: the load decomposition (`--model loads`, docs/models/loads.md) evaluated
//! along a trajectory, as the partial-loads paper does for the Fanuc AM100iB: the total,
//! resultant and partial torques on the motor shafts (÷ GRj, the paper's (54)), the energy of
//! each joint and component (∫ Γ q̇ dt, trapezoid rule) and SVG plots like its figures 9–12.
//!
//! Inputs (docs/models/loads.md, "robotc loads"):
//! - `--trajectory`: a CSV with the header `t`, then the robot's joint symbols (`t1`, `QP1`,
//!   `QDP1`, … in any order): positions, velocities and accelerations at each time;
//! - `--waypoints`: a CSV with the header `duration,accel,decel` then the joint positions: the
//!   first row is the start (its duration 0), each next row a segment reached in `duration`
//!   seconds with a trapezoidal velocity profile of acceleration `accel` and deceleration
//!   `decel` (in joint units, rad/s² or m/s², for every joint), as the paper's table 3 gives
//!   time, acceleration and deceleration per segment; sampled every `--dt` seconds, at most
//!   [`MAX_SAMPLES`] samples (counted before anything is allocated).
//!
//! Every number of either file must be finite, and so must `--dt`.

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use robotc_ir::Robot;
use robotc_models::dynamic::partial_loads::{Kind, partial_loads_model, resultant_name};
use robotc_models::dynamic::{Terms, tree_joints};
use robotc_models::{ModelListing, ModelOptions};

/// The most samples `--waypoints` is sampled into: the count (total duration / `--dt`) is
/// checked before allocating (one sample holds q, q̇, q̈ and the torques of every joint).
pub const MAX_SAMPLES: usize = 1_000_000;

/// The output format of the data.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum DataFormat {
    /// `torques.csv` (one row per sample) and `energy.csv` (one row per joint).
    Csv,
    /// `loads.json`: the same in one object.
    Json,
}

/// What `robotc loads` was asked for.
pub struct Options<'a> {
    pub trajectory: Option<&'a Path>,
    pub waypoints: Option<&'a Path>,
    pub values: Option<&'a Path>,
    pub out: &'a Path,
    pub format: DataFormat,
    pub plot: bool,
    /// The sampling step of `--waypoints` (s).
    pub dt: f64,
    pub terms: Terms,
}

/// One joint of the robot: its frame and the names of q, q̇, q̈.
struct Joint {
    frame: usize,
    q: String,
    qp: String,
    qdp: String,
}

/// A trajectory: times and, per sample, q, q̇, q̈ of every joint.
pub struct Trajectory {
    pub t: Vec<f64>,
    pub q: Vec<Vec<f64>>,
    pub qd: Vec<Vec<f64>>,
    pub qdd: Vec<Vec<f64>>,
}

fn joints(robot: &Robot) -> Vec<Joint> {
    tree_joints(robot)
        .into_iter()
        .map(|(j, _)| {
            let v = robot.frame(j).and_then(|f| f.joint.as_ref()).expect("joint");
            Joint { frame: j, q: v.q.clone(), qp: v.qp.clone(), qdp: v.qdp.clone() }
        })
        .collect()
}

/// A CSV of finite numbers with a header: (header, rows). Blank lines and `#` comments are
/// skipped; an empty cell is 0. `row` names a row in messages (`waypoint`, `sample`): a NaN or
/// an infinity (which `f64` parsing accepts as `nan`, `inf`) is an error naming the row and the
/// column.
fn read_csv(path: &Path, row: &str) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines.next().ok_or_else(|| format!("{}: empty file", path.display()))?;
    let header: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
    let mut rows = Vec::new();
    for (k, line) in lines {
        let values: Vec<f64> = line
            .split(',')
            .map(|s| {
                let s = s.trim();
                if s.is_empty() { Ok(0.0) } else { s.parse::<f64>() }
            })
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{}:{}: {e}", path.display(), k + 1))?;
        if values.len() != header.len() {
            return Err(format!("{}:{}: {} values for {} columns", path.display(), k + 1, values.len(), header.len()));
        }
        if let Some((name, v)) = header.iter().zip(&values).find(|(_, v)| !v.is_finite()) {
            return Err(format!(
                "{}:{}: {row} {}: `{name}` is {v}: every value must be a finite number",
                path.display(),
                k + 1,
                rows.len() + 1
            ));
        }
        rows.push(values);
    }
    Ok((header, rows))
}

fn column(header: &[String], name: &str, path: &Path, what: &str) -> Result<usize, String> {
    header
        .iter()
        .position(|h| h == name)
        .ok_or_else(|| format!("{}: no column `{name}` ({what}); the header is {}", path.display(), header.join(",")))
}

fn read_trajectory(path: &Path, joints: &[Joint]) -> Result<Trajectory, String> {
    let (header, rows) = read_csv(path, "sample")?;
    let t = column(&header, "t", path, "the time, s")?;
    let mut cols = Vec::new();
    for j in joints {
        cols.push([
            column(&header, &j.q, path, "a joint position")?,
            column(&header, &j.qp, path, "a joint velocity")?,
            column(&header, &j.qdp, path, "a joint acceleration")?,
        ]);
    }
    if rows.len() < 2 {
        return Err(format!("{}: a trajectory needs at least 2 samples", path.display()));
    }
    let pick = |r: &Vec<f64>, k: usize| cols.iter().map(|c| r[c[k]]).collect::<Vec<f64>>();
    let traj = Trajectory {
        t: rows.iter().map(|r| r[t]).collect(),
        q: rows.iter().map(|r| pick(r, 0)).collect(),
        qd: rows.iter().map(|r| pick(r, 1)).collect(),
        qdd: rows.iter().map(|r| pick(r, 2)).collect(),
    };
    if traj.t.windows(2).any(|w| w[1] <= w[0]) {
        return Err(format!("{}: the times must increase", path.display()));
    }
    Ok(traj)
}

/// One segment of a trapezoidal profile: from `q0` by `dist` in `time`, acceleration `a`,
/// deceleration `d`, cruise velocity `v` (signed).
#[derive(Clone, Copy, Debug)]
struct Trapezoid {
    q0: f64,
    time: f64,
    a: f64,
    d: f64,
    v: f64,
}

impl Trapezoid {
    /// The profile that covers `dist` in exactly `time`: the cruise velocity v solves
    /// dist = v T − v²/(2a) − v²/(2d) (the smaller root); `None` if `time` is too short.
    fn new(q0: f64, dist: f64, time: f64, a: f64, d: f64) -> Option<Trapezoid> {
        let k = 0.5 / a + 0.5 / d;
        let disc = time * time - 4.0 * k * dist.abs();
        if disc < 0.0 {
            return None;
        }
        let v = (time - disc.sqrt()) / (2.0 * k);
        Some(Trapezoid { q0, time, a, d, v: v * dist.signum() })
    }

    /// q, q̇, q̈ at time `t` of the segment (0 ≤ t ≤ T).
    fn at(&self, t: f64) -> (f64, f64, f64) {
        let s = self.v.signum();
        let vm = self.v.abs();
        let (ta, td) = (vm / self.a, vm / self.d);
        let (pos, vel, acc) = if t < ta {
            (0.5 * self.a * t * t, self.a * t, self.a)
        } else if t <= self.time - td {
            (0.5 * self.a * ta * ta + vm * (t - ta), vm, 0.0)
        } else {
            let r = (self.time - t).max(0.0);
            let total = vm * self.time - 0.5 * vm * ta - 0.5 * vm * td;
            (total - 0.5 * self.d * r * r, self.d * r, -self.d)
        };
        (self.q0 + s * pos, s * vel, if vm == 0.0 { 0.0 } else { s * acc })
    }
}

/// The trajectory through the waypoints of `path` (module docs), sampled every `dt`.
pub fn waypoints_trajectory(path: &Path, names: &[String], dt: f64) -> Result<Trajectory, String> {
    let (header, rows) = read_csv(path, "waypoint")?;
    let [dur, acc, dec] = ["duration", "accel", "decel"]
        .map(|c| column(&header, c, path, "the segment's time, acceleration and deceleration"));
    let (dur, acc, dec) = (dur?, acc?, dec?);
    let cols: Vec<usize> =
        names.iter().map(|n| column(&header, n, path, "a joint position")).collect::<Result<_, _>>()?;
    if rows.len() < 2 {
        return Err(format!("{}: give the start point and at least one more", path.display()));
    }
    if !dt.is_finite() || dt <= 0.0 {
        return Err(format!("--dt {dt}: the step must be a positive finite number of seconds"));
    }
    let mut segments: Vec<(f64, Vec<Trapezoid>)> = Vec::new();
    for (k, pair) in rows.windows(2).enumerate() {
        let (from, to) = (&pair[0], &pair[1]);
        let (time, a, d) = (to[dur], to[acc], to[dec]);
        // (the file's numbers are finite: `read_csv`)
        if [time, a, d].iter().any(|x| *x <= 0.0) {
            return Err(format!(
                "{}: segment {} needs a positive duration, accel and decel (got {time}, {a}, {d})",
                path.display(),
                k + 1
            ));
        }
        let mut joints = Vec::new();
        for (n, &c) in names.iter().zip(&cols) {
            let dist = to[c] - from[c];
            let p = Trapezoid::new(from[c], dist, time, a, d).ok_or_else(|| {
                let k2 = 0.5 / a + 0.5 / d;
                format!(
                    "{}: segment {}: `{n}` cannot move {dist} in {time} s with accel {a} and decel {d} \
                     (at most {:.6}): lengthen the segment or raise the accelerations",
                    path.display(),
                    k + 1,
                    time * time / (4.0 * k2)
                )
            })?;
            joints.push(p);
        }
        segments.push((time, joints));
    }
    let total: f64 = segments.iter().map(|s| s.0).sum();
    // counted in f64 before anything is allocated: a 1e12 s segment is refused, not sampled
    let samples = (total / dt).floor() + 2.0;
    if samples > MAX_SAMPLES as f64 {
        return Err(format!(
            "{}: the waypoints last {total} s, {samples:.0} samples at --dt {dt} s: more than the limit of {MAX_SAMPLES} \
             samples (raise --dt, or shorten the segments)",
            path.display()
        ));
    }
    let steps = (total / dt).floor() as usize;
    let mut times: Vec<f64> = (0..=steps).map(|s| s as f64 * dt).filter(|&t| t < total - 1e-9 * dt).collect();
    times.push(total);
    let mut traj = Trajectory { t: vec![], q: vec![], qd: vec![], qdd: vec![] };
    for t in times {
        let (mut start, mut seg) = (0.0, 0);
        while seg + 1 < segments.len() && t > start + segments[seg].0 {
            start += segments[seg].0;
            seg += 1;
        }
        let local = (t - start).clamp(0.0, segments[seg].0);
        let (mut q, mut qd, mut qdd) = (vec![], vec![], vec![]);
        for p in &segments[seg].1 {
            let (a, b, c) = p.at(local);
            q.push(a);
            qd.push(b);
            qdd.push(c);
        }
        traj.t.push(t);
        traj.q.push(q);
        traj.qd.push(qd);
        traj.qdd.push(qdd);
    }
    Ok(traj)
}

/// The results: the columns (motor-shaft torques) per sample and the energies.
pub struct Loads {
    pub t: Vec<f64>,
    /// Column names, then one row per sample.
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    /// Per joint (frame), per component (`GG`, `GC`, `GI`, `GF`, `GW`, `GM`, and the partial
    /// `GGj_i` …): ∫ Γ q̇ dt (J).
    pub energy: BTreeMap<usize, Vec<(String, f64)>>,
}

/// The components of joint `j` in the order of the columns: GMj, GGj, GCj, GIj, GFj, (GWj),
/// then the partial loads GGj_i …, GCj_i …, GIj_i … (model output names).
fn components(listing: &ModelListing, j: usize) -> Vec<String> {
    let has = |n: &str| listing.outputs.iter().any(|(o, _)| o == n);
    let mut out = vec![format!("GM{j}")];
    out.extend(Kind::ALL.iter().map(|&k| resultant_name(k, j)));
    out.push(format!("GF{j}"));
    if has(&format!("GW{j}")) {
        out.push(format!("GW{j}"));
    }
    for kind in Kind::ALL {
        let prefix = format!("{}_", resultant_name(kind, j));
        out.extend(listing.outputs.iter().filter(|(o, _)| o.starts_with(&prefix)).map(|(o, _)| o.clone()));
    }
    out
}

/// Evaluates the decomposition of `robot` along `traj`.
pub fn evaluate(
    robot: &Robot,
    traj: &Trajectory,
    values: &HashMap<String, f64>,
    terms: Terms,
) -> Result<Loads, String> {
    let listing = partial_loads_model(robot, terms, &["*"], &ModelOptions::default());
    let joints = joints(robot);
    let graph = &listing.graph;
    // the parameters that have no value: named all at once
    let missing: RefCell<BTreeSet<String>> = RefCell::new(BTreeSet::new());
    let joint_names: BTreeSet<&str> =
        joints.iter().flat_map(|j| [j.q.as_str(), j.qp.as_str(), j.qdp.as_str()]).collect();
    let probe = listing.run(&|s| {
        let info = graph.symbol_info(s);
        if joint_names.contains(info.name.as_str()) {
            return Some(0.1);
        }
        values.get(&info.name).copied().or_else(|| {
            if info.value.is_none() {
                missing.borrow_mut().insert(info.name.clone());
                Some(1.0)
            } else {
                None
            }
        })
    });
    let missing = missing.into_inner();
    if !missing.is_empty() {
        return Err(format!(
            "{} has parameters without a numeric value: {}; give them in the description or in a JSON \
             object with --values (`{{\"{}\": 1.0, …}}`)",
            robot.name,
            missing.iter().cloned().collect::<Vec<_>>().join(", "),
            missing.first().expect("one")
        ));
    }
    probe.map_err(|e| format!("{e}"))?;
    let symbols = robotc_models::SymbolMap::new(robot);
    let lookup = |x: &str| values.get(x).copied().or(symbols.get(x).1);
    let mut gr = Vec::new();
    for j in &joints {
        let link = &robot.links[j.frame - 1];
        let r = link.gr.eval(&lookup).ok_or_else(|| format!("GR of link {} has no numeric value", link.name))?;
        if r <= 0.0 {
            return Err(format!("GR of link {} is {r}: a transmission ratio must be positive", link.name));
        }
        gr.push(r);
    }
    let per_joint: Vec<Vec<String>> = joints.iter().map(|j| components(&listing, j.frame)).collect();
    let mut columns = vec!["t".to_string()];
    for (k, j) in joints.iter().enumerate() {
        columns.extend([j.q.clone(), j.qp.clone()]);
        columns.extend(per_joint[k].iter().cloned());
    }
    let mut rows = Vec::new();
    let mut power: Vec<Vec<Vec<f64>>> = vec![Vec::new(); joints.len()];
    for s in 0..traj.t.len() {
        let mut state: HashMap<&str, f64> = HashMap::new();
        for (k, j) in joints.iter().enumerate() {
            state.insert(&j.q, traj.q[s][k]);
            state.insert(&j.qp, traj.qd[s][k]);
            state.insert(&j.qdp, traj.qdd[s][k]);
        }
        let out: HashMap<String, f64> = listing
            .run(&|x| {
                let name = graph.symbol_info(x).name.as_str();
                state.get(name).copied().or_else(|| values.get(name).copied())
            })
            .map_err(|e| format!("t = {}: {e}", traj.t[s]))?
            .into_iter()
            .collect();
        let mut row = vec![traj.t[s]];
        for (k, _) in joints.iter().enumerate() {
            row.extend([traj.q[s][k], traj.qd[s][k]]);
            let mut p = Vec::new();
            for c in &per_joint[k] {
                let v = out[c];
                // on the motor shaft (54): GMj already is; every component ÷ GRj
                let motor = if c.starts_with("GM") { v } else { v / gr[k] };
                row.push(motor);
                // the power: motor torque × motor speed = Γ q̇ (joint side)
                p.push(motor * gr[k] * traj.qd[s][k]);
            }
            power[k].push(p);
        }
        rows.push(row);
    }
    let mut energy = BTreeMap::new();
    for (k, j) in joints.iter().enumerate() {
        let mut e = vec![0.0; per_joint[k].len()];
        for s in 1..traj.t.len() {
            let h = traj.t[s] - traj.t[s - 1];
            for (c, x) in e.iter_mut().enumerate() {
                *x += 0.5 * h * (power[k][s - 1][c] + power[k][s][c]);
            }
        }
        energy.insert(j.frame, per_joint[k].iter().cloned().zip(e).collect());
    }
    Ok(Loads { t: traj.t.clone(), columns, rows, energy })
}

/// Strips the joint index from a component name: `GG3` → `GG`, `GG3_5` → `GG_5`.
fn component_kind(name: &str, j: usize) -> String {
    let head: String = name.chars().take_while(|c| c.is_ascii_alphabetic()).collect();
    let rest = &name[head.len()..];
    let tail = rest.strip_prefix(&j.to_string()).unwrap_or(rest);
    format!("{head}{tail}")
}

fn write_csv(path: &Path, columns: &[String], rows: &[Vec<f64>]) -> Result<(), String> {
    let mut text = columns.join(",");
    text.push('\n');
    for r in rows {
        let cells: Vec<String> = r.iter().map(|x| format!("{x:.9e}")).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes the data files and the plots; returns the files written.
pub fn write(robot: &Robot, loads: &Loads, options: &Options<'_>) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(options.out).map_err(|e| format!("{}: {e}", options.out.display()))?;
    let mut files = Vec::new();
    let energy_rows: Vec<(usize, String, f64)> =
        loads.energy.iter().flat_map(|(&j, es)| es.iter().map(move |(c, e)| (j, component_kind(c, j), *e))).collect();
    match options.format {
        DataFormat::Csv => {
            let p = options.out.join("torques.csv");
            write_csv(&p, &loads.columns, &loads.rows)?;
            files.push(p);
            let p = options.out.join("energy.csv");
            let mut text = String::from("joint,component,energy\n");
            for (j, c, e) in &energy_rows {
                let _ = writeln!(text, "{j},{c},{e:.9e}");
            }
            std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))?;
            files.push(p);
        }
        DataFormat::Json => {
            let mut energy = serde_json::Map::new();
            for (j, es) in &loads.energy {
                let m: serde_json::Map<String, serde_json::Value> =
                    es.iter().map(|(c, e)| (component_kind(c, *j), serde_json::json!(e))).collect();
                energy.insert(j.to_string(), serde_json::Value::Object(m));
            }
            let json = serde_json::json!({
                "robot": robot.name,
                "columns": loads.columns,
                "rows": loads.rows,
                "energy": energy,
            });
            let p = options.out.join("loads.json");
            std::fs::write(&p, serde_json::to_string_pretty(&json).expect("JSON"))
                .map_err(|e| format!("{}: {e}", p.display()))?;
            files.push(p);
        }
    }
    if options.plot {
        files.extend(plot::all(robot, loads, options.out)?);
    }
    Ok(files)
}

/// `robotc loads`: reads the trajectory, evaluates, writes. Returns a summary for the terminal.
pub fn run(robot: &Robot, options: &Options<'_>) -> Result<String, String> {
    let joints = joints(robot);
    let traj = match (options.trajectory, options.waypoints) {
        (Some(p), None) => read_trajectory(p, &joints)?,
        (None, Some(p)) => {
            let names: Vec<String> = joints.iter().map(|j| j.q.clone()).collect();
            waypoints_trajectory(p, &names, options.dt)?
        }
        _ => return Err("give one of --trajectory FILE.csv or --waypoints FILE.csv".to_string()),
    };
    let values: HashMap<String, f64> = match options.values {
        Some(path) => crate::model::read_values(path)?.into_iter().collect(),
        None => HashMap::new(),
    };
    let loads = evaluate(robot, &traj, &values, options.terms)?;
    let files = write(robot, &loads, options)?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} samples, t = {} … {} s",
        robot.name,
        loads.t.len(),
        loads.t[0],
        loads.t[loads.t.len() - 1]
    );
    let _ = writeln!(out, "energy per joint (J): total GM, gravity GG, Coriolis GC, inertial GI, friction GF");
    for (j, es) in &loads.energy {
        let get = |p: &str| es.iter().find(|(c, _)| *c == format!("{p}{j}")).map_or(0.0, |x| x.1);
        let _ = writeln!(
            out,
            "  joint {j}: {:>12.4} {:>12.4} {:>12.4} {:>12.4} {:>12.4}",
            get("GM"),
            get("GG"),
            get("GC"),
            get("GI"),
            get("GF")
        );
    }
    for f in files {
        let _ = writeln!(out, "wrote {}", f.display());
    }
    Ok(out)
}

mod plot {
    //! The SVG plots (plotters): one panel per joint, like the paper's figures 9–12.

    use std::path::{Path, PathBuf};

    use plotters::prelude::*;

    use super::{Loads, component_kind};
    use robotc_ir::Robot;

    /// A panel: its title and its series (label, values per sample).
    type Panel = (String, Vec<(String, Vec<f64>)>);

    fn series(loads: &Loads, name: &str) -> Option<Vec<f64>> {
        let c = loads.columns.iter().position(|x| x == name)?;
        Some(loads.rows.iter().map(|r| r[c]).collect())
    }

    /// loads.svg (total vs. the resultants and friction, figure 9–like) and loads-gravity.svg,
    /// loads-coriolis.svg, loads-inertial.svg (each resultant vs. its partials, figures 10–12).
    pub fn all(robot: &Robot, loads: &Loads, dir: &Path) -> Result<Vec<PathBuf>, String> {
        let joints: Vec<usize> = loads.energy.keys().copied().collect();
        let mut files = Vec::new();
        let title = |j: usize| format!("joint {j} ({})", robot.frame(j).map_or("", |f| f.name.as_str()));
        let total: Vec<Panel> = joints
            .iter()
            .map(|&j| {
                let names = ["GM", "GG", "GC", "GI", "GF", "GW"].map(|p| format!("{p}{j}"));
                let s = names.iter().filter_map(|n| Some((label(n, j), series(loads, n)?))).collect();
                (title(j), s)
            })
            .collect();
        let p = dir.join("loads.svg");
        draw(&p, &format!("{}: motor-shaft torques, total and components (N·m)", robot.name), &loads.t, &total)?;
        files.push(p);
        for (letter, word) in [('G', "gravity"), ('C', "coriolis"), ('I', "inertial")] {
            let panels: Vec<Panel> = joints
                .iter()
                .map(|&j| {
                    let resultant = format!("G{letter}{j}");
                    let mut s = vec![(label(&resultant, j), series(loads, &resultant).unwrap_or_default())];
                    let prefix = format!("{resultant}_");
                    for c in loads.columns.iter().filter(|c| c.starts_with(&prefix)) {
                        s.push((label(c, j), series(loads, c).unwrap_or_default()));
                    }
                    (title(j), s)
                })
                .collect();
            let p = dir.join(format!("loads-{word}.svg"));
            draw(
                &p,
                &format!("{}: {word} loads on the motor shafts, resultant and partial (N·m)", robot.name),
                &loads.t,
                &panels,
            )?;
            files.push(p);
        }
        Ok(files)
    }

    fn label(name: &str, j: usize) -> String {
        let k = component_kind(name, j);
        let what = match &k[..2.min(k.len())] {
            "GM" => "total",
            "GG" => "gravity",
            "GC" => "Coriolis",
            "GI" => "inertial",
            "GF" => "friction",
            "GW" => "wrench",
            _ => "",
        };
        match k.split_once('_') {
            Some((_, i)) => format!("link {i}"),
            None => format!("{what} ({name})"),
        }
    }

    /// The first series (the total or the resultant) first, then the components.
    const COLORS: [RGBColor; 8] = [
        RGBColor(200, 30, 30),
        RGBColor(40, 150, 60),
        RGBColor(230, 140, 0),
        RGBColor(30, 90, 200),
        RGBColor(120, 120, 120),
        RGBColor(150, 60, 170),
        RGBColor(0, 170, 170),
        RGBColor(120, 80, 30),
    ];

    /// The frame drawn around each plotting rectangle (the legend is to its right, outside).
    const FRAME: RGBColor = RGBColor(90, 90, 90);

    /// The width of the legend column at the right of each panel (px).
    const LEGEND_WIDTH: u32 = 150;

    /// Whether a curve is zero at every sample, up to rounding relative to `scale` (the largest
    /// magnitude of its panel, at least 1): joint 1's gravity on a vertical axis, the friction
    /// of a joint without any.
    fn is_zero(v: &[f64], scale: f64) -> bool {
        v.iter().all(|x| x.abs() <= 1e-12 * scale.max(1.0))
    }

    /// A tick label with enough decimals for steps of `span / 10` (one more, then trailing zeros
    /// dropped: `0.15`, `0.1`, `0`), and never `-0`.
    fn tick(x: f64, span: f64) -> String {
        let decimals = (1.0 - (span / 10.0).log10().floor()).clamp(0.0, 12.0) as usize;
        let mut s = format!("{x:.decimals$}");
        if s.contains('.') {
            s = s.trim_end_matches('0').trim_end_matches('.').to_string();
        }
        if s == "-0" { "0".to_string() } else { s }
    }

    fn draw(path: &Path, caption: &str, t: &[f64], panels: &[Panel]) -> Result<(), String> {
        let err = |e: String| format!("{}: {e}", path.display());
        let cols = if panels.len() > 3 { 2 } else { 1 };
        let rows = panels.len().div_ceil(cols).max(1);
        let width = 480 + LEGEND_WIDTH;
        let root = SVGBackend::new(path, (width * cols as u32, 40 + 260 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        let root = root.titled(caption, ("sans-serif", 18)).map_err(|e| err(e.to_string()))?;
        let areas = root.split_evenly((rows, cols));
        // at most ~600 points a series: the file stays small, the curve is the same
        let step = t.len().div_ceil(600).max(1);
        let (t0, t1) = (t[0], t[t.len() - 1]);
        for (area, (title, series)) in areas.iter().zip(panels) {
            let scale = series.iter().flat_map(|(_, v)| v.iter()).fold(0.0f64, |m, x| m.max(x.abs()));
            // the curves drawn and in the legend, with their colour index (stable across panels)
            let shown: Vec<(usize, &String, &Vec<f64>)> = series
                .iter()
                .enumerate()
                .filter(|(_, (_, v))| !is_zero(v, scale))
                .map(|(k, (l, v))| (k, l, v))
                .collect();
            let (mut lo, mut hi) = shown
                .iter()
                .flat_map(|(_, _, v)| v.iter().copied())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
            if !lo.is_finite() || !hi.is_finite() {
                (lo, hi) = (-1.0, 1.0);
            }
            if hi - lo < 1e-9 * (1.0 + lo.abs().max(hi.abs())) {
                (lo, hi) = (0.5 * (lo + hi) - 0.1, 0.5 * (lo + hi) + 0.1);
            }
            let pad = ((hi - lo) * 0.05).max(1e-9);
            let (y0, y1) = (lo - pad, hi + pad);
            let (plot_area, legend_area) = area.split_horizontally(width - LEGEND_WIDTH);
            let mut chart = ChartBuilder::on(&plot_area)
                .caption(title, ("sans-serif", 14))
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(64)
                .build_cartesian_2d(t0..t1, y0..y1)
                .map_err(|e| err(e.to_string()))?;
            let (x_label, y_label) = (|x: &f64| tick(*x, t1 - t0), |y: &f64| tick(*y, y1 - y0));
            chart
                .configure_mesh()
                .x_desc("t (s)")
                .y_desc("N·m")
                .x_label_formatter(&x_label)
                .y_label_formatter(&y_label)
                .light_line_style(WHITE)
                .draw()
                .map_err(|e| err(e.to_string()))?;
            chart
                .plotting_area()
                .draw(&Rectangle::new([(t0, y0), (t1, y1)], FRAME.stroke_width(1)))
                .map_err(|e| err(e.to_string()))?;
            for &(k, _, v) in &shown {
                let color = COLORS[k % COLORS.len()].to_rgba();
                let points: Vec<(f64, f64)> = t.iter().zip(v).step_by(step).map(|(&x, &y)| (x, y)).collect();
                chart
                    .draw_series(LineSeries::new(points, color.stroke_width(if k == 0 { 2 } else { 1 })))
                    .map_err(|e| err(e.to_string()))?;
            }
            // the legend: to the right of the plotting rectangle, its top at the rectangle's
            let top = chart.plotting_area().get_base_pixel().1 - legend_area.get_base_pixel().1;
            let row = 16;
            if shown.is_empty() {
                legend_area
                    .draw(&Text::new("every curve is 0", (8, top + 4), ("sans-serif", 11)))
                    .map_err(|e| err(e.to_string()))?;
                continue;
            }
            let bottom = top + 8 + row * shown.len() as i32;
            legend_area
                .draw(&Rectangle::new([(4, top), (LEGEND_WIDTH as i32 - 8, bottom)], BLACK.stroke_width(1)))
                .map_err(|e| err(e.to_string()))?;
            for (e, &(k, label, _)) in shown.iter().enumerate() {
                let color = COLORS[k % COLORS.len()].to_rgba();
                let y = top + 4 + row * e as i32 + row / 2;
                legend_area
                    .draw(&PathElement::new(vec![(10, y), (26, y)], color.stroke_width(if k == 0 { 2 } else { 1 })))
                    .map_err(|e| err(e.to_string()))?;
                legend_area
                    .draw(&Text::new(label.clone(), (32, y - 6), ("sans-serif", 11)))
                    .map_err(|e| err(e.to_string()))?;
            }
        }
        root.present().map_err(|e| err(e.to_string()))?;
        Ok(())
    }
}
