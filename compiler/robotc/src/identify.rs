//! `robotc identify`: the identification of the dynamic parameters from measurements (guide
//! 3.6.3, appendices 3 and 5, 5.8.3, 5.8.4), end to end.
//!
//! 1. The CSV (`t`, the joint positions, velocities and accelerations by the description's
//!    names, then `GAMj`) is read; the velocities and accelerations are optional with
//!    `--model fdi` (the velocities are then the central differences of the positions).
//! 2. The observation matrix W is stacked from the generated identification model evaluated
//!    at every sample: `dim`, W = D(q, q̇, q̈), Y = Γ; or `fdi`, W = F'(D1) + F(D2), Y = F(Γ),
//!    with F(s) = a²/(s+a)² and F'(s) = s F(s) (A5-7), discretised by Tustin's rule and run
//!    causally over every column and over Γ (parallel filtering); the first 10/a seconds
//!    (the filters' transient) are left out, and the filtered rows are decimated to one
//!    sample every π/(2a) seconds (the filtered noise is correlated over about 1/a: without
//!    decimation the standard deviations below would be too small).
//! 3. Columns that are zero (no effect) are removed; the identifiable set is the first
//!    independent columns in the order of the standard parameters: columns normalised to unit
//!    norm, reduced one after the other against those kept (Gram–Schmidt, twice), kept when
//!    what is left is above τ = r ε (A3-5, max |Rii| = 1 for unit columns), r the number of
//!    rows. A dependent column Wp = Σ βqp Wq is regrouped: KBq = Kq + Σp βqp Kp (A3-11).
//! 4. Weighted least squares (Gautier): an ordinary solution gives the residual of each
//!    joint's rows, σj² = ‖ρj‖² / (rj − b rj / r); the rows of joint j are divided by σj and the
//!    system solved again (SVD). σ² = ‖Yw − Ww K̂‖² / (r − b), C = σ² (WwᵀWw)⁻¹, and the
//!    relative standard deviation %σk = 100 √Ckk / |K̂k|; the condition number of Ww and the
//!    relative residual ‖Y − W K̂‖ / ‖Y‖ are reported.
//! 5. Warnings ([`checks`]): too few equations per parameter or a condition number of Ww
//!    above `--max-condition` (poor excitation; Ww in SI units, not column-scaled: unit columns
//!    would hide the columns that are small because the trajectory hardly excites them), and estimates that no physical robot has (a mass,
//!    moment, rotor inertia or friction identified alone and negative; a link whose ten
//!    inertial parameters are identified alone with a pseudo-inertia matrix that is not positive
//!    semi-definite). `--strict` makes them exit code 1.

mod checks;

use std::collections::HashMap;
use std::path::Path;
use std::process::ExitCode;

use nalgebra::{DMatrix, DVector};
use robotc_ir::Robot;
use robotc_models::dynamic::{Terms, tree_joints};
use robotc_models::identification::dynamic_model::{Column, base_columns, dynamic_identification, standard_columns};
use robotc_models::identification::filtered_model::filtered_identification;
use robotc_models::identification::parameters::Parameter;
use robotc_models::{ModelListing, ModelOptions};
use robotc_symbolic::{SymbolId, Tape};

pub use checks::DEFAULT_MAX_CONDITION;
use checks::Warning;

/// Which identification model builds W.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IdModel {
    /// The dynamic identification model (5.8.3): needs q, q̇, q̈.
    Dim,
    /// The filtered dynamic identification model (5.8.4): q (and q̇ if measured), no q̈.
    Fdi,
}

/// What `robotc identify` was asked.
pub struct Options<'a> {
    /// The CSV of measurements.
    pub data: &'a Path,
    /// The model.
    pub model: IdModel,
    /// Start from the base parameters of the symbolic method (`robotc base`) instead of the
    /// standard ones.
    pub base: bool,
    /// Values of constants the description leaves symbolic (`{"G3": 9.81}`).
    pub values: Option<&'a Path>,
    /// The terms identified besides the inertial parameters.
    pub terms: Terms,
    /// a of the filter of `fdi`, in rad/s.
    pub cutoff: f64,
    /// JSON output.
    pub json: bool,
    /// The condition number above which the data are said not to excite the parameters.
    pub max_condition: f64,
    /// Exit with code 1 when there is a warning.
    pub strict: bool,
}

/// The measurements.
struct Data {
    t: Vec<f64>,
    /// Per joint (tree order): the samples.
    q: Vec<Vec<f64>>,
    qp: Option<Vec<Vec<f64>>>,
    qdp: Option<Vec<Vec<f64>>>,
    gam: Vec<Vec<f64>>,
}

fn read_csv(path: &Path, robot: &Robot) -> Result<Data, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| format!("{}: empty", path.display()))?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (k, line) in lines.enumerate() {
        let row: Result<Vec<f64>, _> = line.split(',').map(|s| s.trim().parse::<f64>()).collect();
        let row = row.map_err(|e| format!("{}: data line {}: {e}", path.display(), k + 1))?;
        if row.len() != header.len() {
            return Err(format!(
                "{}: data line {} has {} fields, the header {}",
                path.display(),
                k + 1,
                row.len(),
                header.len()
            ));
        }
        rows.push(row);
    }
    let get = |c: usize| rows.iter().map(|r| r[c]).collect::<Vec<f64>>();
    let need = |name: &str| col(name).map(get).ok_or_else(|| format!("{}: no column `{name}`", path.display()));
    let joints = tree_joints(robot);
    let vars: Vec<&robotc_ir::JointVar> =
        joints.iter().map(|&(j, _)| robot.frame(j).and_then(|f| f.joint.as_ref()).expect("joint")).collect();
    let optional = |names: Vec<&str>| -> Result<Option<Vec<Vec<f64>>>, String> {
        let found: Vec<Option<usize>> = names.iter().map(|n| col(n)).collect();
        if found.iter().all(Option::is_none) {
            return Ok(None);
        }
        found
            .iter()
            .zip(&names)
            .map(|(c, n)| c.map(get).ok_or_else(|| format!("{}: no column `{n}`", path.display())))
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    };
    Ok(Data {
        t: need("t")?,
        q: vars.iter().map(|v| need(&v.q)).collect::<Result<_, _>>()?,
        qp: optional(vars.iter().map(|v| v.qp.as_str()).collect())?,
        qdp: optional(vars.iter().map(|v| v.qdp.as_str()).collect())?,
        gam: joints.iter().map(|(j, _)| need(&format!("GAM{j}"))).collect::<Result<_, _>>()?,
    })
}

/// The listing's outputs compiled for repeated evaluation, the joint variables as inputs.
struct Evaluator {
    tape: Tape,
    names: Vec<String>,
}

impl Evaluator {
    fn new(listing: &ModelListing, inputs: &[String], values: &HashMap<String, f64>) -> Result<Evaluator, String> {
        let g = &listing.graph;
        let mut missing = Vec::new();
        let roots: Vec<_> = listing.outputs.iter().map(|(_, e)| *e).collect();
        let symbol = |s: SymbolId| -> Result<usize, f64> {
            let info = g.symbol_info(s);
            if let Some(k) = inputs.iter().position(|n| *n == info.name) {
                return Ok(k);
            }
            Err(values.get(&info.name).copied().or(info.value).unwrap_or(f64::NAN))
        };
        let tape = Tape::new(g, &roots, &symbol);
        // a symbol without value that the outputs use is an error that names it
        let mut used = std::collections::HashSet::new();
        let mut stack = roots.clone();
        while let Some(e) = stack.pop() {
            if !used.insert(e) {
                continue;
            }
            match g.node(e) {
                robotc_symbolic::Node::Sym(s) => {
                    if symbol(*s).is_err_and(f64::is_nan) {
                        missing.push(g.symbol_info(*s).name.clone());
                    }
                }
                n => stack.extend(node_children(n)),
            }
        }
        if !missing.is_empty() {
            missing.sort();
            missing.dedup();
            return Err(format!("no value for {} (give them with --values)", missing.join(", ")));
        }
        Ok(Evaluator { tape, names: listing.outputs.iter().map(|(n, _)| n.clone()).collect() })
    }
}

fn node_children(n: &robotc_symbolic::Node) -> Vec<robotc_symbolic::ExprId> {
    use robotc_symbolic::Node;
    match n {
        Node::Add(ts) | Node::Mul(ts) => ts.to_vec(),
        Node::Pow(b, _) => vec![*b],
        Node::Sin(x) | Node::Cos(x) | Node::Sqrt(x) | Node::Sign(x) => vec![*x],
        Node::Atan2(y, x) => vec![*y, *x],
        _ => Vec::new(),
    }
}

/// A first-order section y = b0 x[k] + b1 x[k−1] − a1 y[k−1].
#[derive(Clone, Copy)]
struct Section {
    b0: f64,
    b1: f64,
    a1: f64,
}

impl Section {
    /// a/(s+a) by Tustin's rule, step `h`.
    fn low_pass(a: f64, h: f64) -> Section {
        let d = 2.0 + a * h;
        Section { b0: a * h / d, b1: a * h / d, a1: -(2.0 - a * h) / d }
    }

    /// a s/(s+a) by Tustin's rule.
    fn derivative(a: f64, h: f64) -> Section {
        let d = 2.0 + a * h;
        Section { b0: 2.0 * a / d, b1: -2.0 * a / d, a1: -(2.0 - a * h) / d }
    }

    fn run(&self, x: &[f64]) -> Vec<f64> {
        let mut y = Vec::with_capacity(x.len());
        let (mut xp, mut yp) = (0.0, 0.0);
        for &v in x {
            let out = self.b0 * v + self.b1 * xp - self.a1 * yp;
            y.push(out);
            (xp, yp) = (v, out);
        }
        y
    }
}

/// F = a²/(s+a)² (`derivative`: F' = a² s/(s+a)²), causal.
fn filter(x: &[f64], a: f64, h: f64, derivative: bool) -> Vec<f64> {
    let first = if derivative { Section::derivative(a, h) } else { Section::low_pass(a, h) };
    Section::low_pass(a, h).run(&first.run(x))
}

/// Central differences (one-sided at the ends).
fn differentiate(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            (x[b] - x[a]) / (t[b] - t[a])
        })
        .collect()
}

/// One identified parameter.
struct Estimate {
    name: String,
    /// KBq = Σ coefficient · K over the standard names (the first is the parameter itself).
    relation: Vec<(String, f64)>,
    value: f64,
    std: f64,
    /// The standard parameter, when it is identified alone (not regrouped, not a base
    /// parameter of the symbolic method that groups others): its estimate can be judged.
    alone: Option<Parameter>,
}

struct Report {
    model: IdModel,
    samples: usize,
    /// The samples whose equations are used (`fdi`: after the transient, decimated).
    used: usize,
    rows: usize,
    no_effect: Vec<String>,
    estimates: Vec<Estimate>,
    condition: f64,
    residual: f64,
    relative_residual: f64,
    joint_sigma: Vec<(String, f64)>,
    warnings: Vec<Warning>,
}

/// The columns: standard or base parameters, with friction and rotor inertia as `terms` asks.
fn columns(robot: &Robot, options: &Options<'_>) -> Vec<Column> {
    if options.base { base_columns(robot, options.terms) } else { standard_columns(robot, options.terms) }
}

/// Runs the identification of `robot` (module docs).
pub fn run(robot: &Robot, options: &Options<'_>) -> Result<ExitCode, String> {
    let report = identify(robot, options)?;
    if options.json {
        println!("{}", serde_json::to_string_pretty(&json(&report)).expect("serializable"));
    } else {
        print!("{}", text(&report));
        for w in &report.warnings {
            eprintln!("warning: {}", w.message);
        }
    }
    Ok(if options.strict && !report.warnings.is_empty() { ExitCode::from(1) } else { ExitCode::SUCCESS })
}

fn identify(robot: &Robot, options: &Options<'_>) -> Result<Report, String> {
    let data = read_csv(options.data, robot)?;
    let values: HashMap<String, f64> = match options.values {
        Some(path) => crate::model::read_values(path)?.into_iter().collect(),
        None => HashMap::new(),
    };
    let joints = tree_joints(robot);
    let n = joints.len();
    let samples = data.t.len();
    if samples < 3 {
        return Err(format!("{}: {samples} samples", options.data.display()));
    }
    let vars: Vec<&robotc_ir::JointVar> =
        joints.iter().map(|&(j, _)| robot.frame(j).and_then(|f| f.joint.as_ref()).expect("joint")).collect();
    let columns = columns(robot, options);
    let model_options = ModelOptions::default();
    let qp = match &data.qp {
        Some(qp) => qp.clone(),
        None if options.model == IdModel::Fdi => data.q.iter().map(|q| differentiate(&data.t, q)).collect(),
        None => return Err(format!("{}: `dim` needs the joint velocities", options.data.display())),
    };
    // W (rows sample-major, joint-minor) and Y
    let (kept, no_effect, w_rows, y, used) = match options.model {
        IdModel::Dim => {
            let Some(qdp) = &data.qdp else {
                return Err(format!(
                    "{}: `dim` needs the joint accelerations (or use --model fdi)",
                    options.data.display()
                ));
            };
            let m = dynamic_identification(robot, &columns, &["*"], &model_options);
            let mut inputs: Vec<String> = vars.iter().map(|v| v.q.clone()).collect();
            inputs.extend(vars.iter().map(|v| v.qp.clone()));
            inputs.extend(vars.iter().map(|v| v.qdp.clone()));
            let ev = Evaluator::new(&m.listing, &inputs, &values)?;
            let at = index(&ev.names, "DG", &joints, &m.kept);
            let (mut buf, mut out) = (Vec::new(), Vec::new());
            let mut rows = Vec::with_capacity(samples * n);
            let mut y = Vec::with_capacity(samples * n);
            for k in 0..samples {
                let x: Vec<f64> = data.q.iter().chain(&qp).chain(qdp).map(|s| s[k]).collect();
                ev.tape.eval(&x, &mut buf, &mut out);
                for (i, row_at) in at.iter().enumerate() {
                    rows.push(row_at.iter().map(|o| o.map_or(0.0, |o| out[o])).collect::<Vec<f64>>());
                    y.push(data.gam[i][k]);
                }
            }
            (m.kept, m.dropped, rows, y, samples)
        }
        IdModel::Fdi => {
            let m = filtered_identification(robot, &columns, &["*"], &model_options);
            let mut inputs: Vec<String> = vars.iter().map(|v| v.q.clone()).collect();
            inputs.extend(vars.iter().map(|v| v.qp.clone()));
            let ev = Evaluator::new(&m.listing, &inputs, &values)?;
            let dep = index(&ev.names, "DEP", &joints, &m.kept);
            let dlq = index(&ev.names, "DLQ", &joints, &m.kept);
            let c = m.kept.len();
            // d1[i][col][k], d2[i][col][k]
            let mut d1 = vec![vec![vec![0.0; samples]; c]; n];
            let mut d2 = vec![vec![vec![0.0; samples]; c]; n];
            let (mut buf, mut out) = (Vec::new(), Vec::new());
            for k in 0..samples {
                let x: Vec<f64> = data.q.iter().chain(&qp).map(|s| s[k]).collect();
                ev.tape.eval(&x, &mut buf, &mut out);
                for i in 0..n {
                    for col in 0..c {
                        d1[i][col][k] = dep[i][col].map_or(0.0, |o| out[o]);
                        d2[i][col][k] = dlq[i][col].map_or(0.0, |o| out[o]);
                    }
                }
            }
            let h = (data.t[samples - 1] - data.t[0]) / (samples - 1) as f64;
            if h <= 0.0 || data.t.windows(2).any(|w| ((w[1] - w[0]) - h).abs() > 0.01 * h) {
                return Err(format!(
                    "{}: `fdi` filters at a constant sampling period: `t` is not evenly spaced",
                    options.data.display()
                ));
            }
            let a = options.cutoff;
            let first = ((10.0 / a) / h).ceil() as usize;
            if first + 2 >= samples {
                return Err(format!(
                    "{}: {samples} samples of {h} s do not outlast the filter's transient (10/a = {} s)",
                    options.data.display(),
                    10.0 / a
                ));
            }
            let wf: Vec<Vec<Vec<f64>>> = (0..n)
                .map(|i| {
                    (0..c)
                        .map(|col| {
                            let p = filter(&d1[i][col], a, h, true);
                            let q = filter(&d2[i][col], a, h, false);
                            p.iter().zip(&q).map(|(x, y)| x + y).collect()
                        })
                        .collect()
                })
                .collect();
            let gf: Vec<Vec<f64>> = data.gam.iter().map(|g| filter(g, a, h, false)).collect();
            let mut rows = Vec::new();
            let mut y = Vec::new();
            // decimation: the filtered residual is correlated over about 1/a; keep samples
            // π/(2a) apart (Nyquist at 2a) so that the residual is nearly white (module docs)
            let step = ((std::f64::consts::PI / (2.0 * a)) / h).floor().max(1.0) as usize;
            for k in (first..samples).step_by(step) {
                for i in 0..n {
                    rows.push((0..c).map(|col| wf[i][col][k]).collect());
                    y.push(gf[i][k]);
                }
            }
            let used = y.len() / n;
            (m.kept, m.dropped, rows, y, used)
        }
    };
    let r = w_rows.len();
    let c = kept.len();
    let w = DMatrix::from_fn(r, c, |i, j| w_rows[i][j]);
    let y = DVector::from_vec(y);
    let mut no_effect: Vec<String> = no_effect.into_iter().map(|(_, s)| s).collect();
    // identifiable set (module docs, 3.)
    let norms: Vec<f64> = (0..c).map(|j| w.column(j).norm()).collect();
    let largest = norms.iter().cloned().fold(0.0, f64::max);
    let tau = r as f64 * f64::EPSILON;
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut independent: Vec<usize> = Vec::new();
    let mut dependent: Vec<usize> = Vec::new();
    for j in 0..c {
        if norms[j] <= tau * largest {
            no_effect.push(kept[j].1.clone());
            continue;
        }
        let mut v = w.column(j) / norms[j];
        for _ in 0..2 {
            for b in &basis {
                let d = b.dot(&v);
                v -= b * d;
            }
        }
        let left = v.norm();
        if left > tau {
            basis.push(v / left);
            independent.push(j);
        } else {
            dependent.push(j);
        }
    }
    let b = independent.len();
    if b == 0 {
        return Err("the observation matrix is zero: the trajectory excites no parameter".into());
    }
    if r <= b {
        return Err(format!("{r} equations for {b} parameters: give more samples"));
    }
    let w1 = DMatrix::from_fn(r, b, |i, k| w[(i, independent[k])]);
    // relations: Wp = W1 βp (A3-8)
    let w1_qr = LeastSquares::new(&w1);
    let mut relation: Vec<Vec<(String, f64)>> = independent.iter().map(|&j| vec![(kept[j].1.clone(), 1.0)]).collect();
    for &p in &dependent {
        let beta = w1_qr.solve(&w.column(p).into_owned());
        for (k, &bk) in beta.iter().enumerate() {
            if bk.abs() > 1e-9 {
                relation[k].push((kept[p].1.clone(), bk));
            }
        }
    }
    // ordinary LS, then the weights of each joint (Gautier)
    let k0 = w1_qr.solve(&y);
    let res0 = &y - &w1 * &k0;
    let mut sigma = vec![0.0; n];
    for (i, s) in sigma.iter_mut().enumerate() {
        let ri: f64 = (0..r).filter(|row| row % n == i).map(|row| res0[row] * res0[row]).sum();
        let rows_i = (r / n) as f64;
        *s = (ri / (rows_i - b as f64 / n as f64).max(1.0)).sqrt();
    }
    let scale = sigma.iter().cloned().fold(0.0, f64::max);
    let weight: Vec<f64> = sigma.iter().map(|&s| if scale > 0.0 { 1.0 / s.max(1e-6 * scale) } else { 1.0 }).collect();
    let ww = DMatrix::from_fn(r, b, |i, k| w1[(i, k)] * weight[i % n]);
    let yw = DVector::from_fn(r, |i, _| y[i] * weight[i % n]);
    let ww_qr = LeastSquares::new(&ww);
    let kh = ww_qr.solve(&yw);
    let resw = &yw - &ww * &kh;
    let s2 = resw.norm_squared() / (r - b) as f64;
    // the singular values of Ww are those of R; C = σ² (WwᵀWw)⁻¹ = σ² R⁻¹ R⁻ᵀ
    // the condition number of Ww in SI, not column-scaled: scaling the columns to unit norm
    // hides the columns that are small because the trajectory hardly excites them (module
    // docs, 5.)
    let sv = ww_qr.r.clone().singular_values();
    let (smax, smin) = (sv.max(), sv.min());
    let r_inv = ww_qr.r.clone().try_inverse().ok_or("the observation matrix is singular")?;
    let std: Vec<f64> = (0..b).map(|k| (s2 * r_inv.row(k).norm_squared()).sqrt()).collect();
    let residual = (&y - &w1 * &kh).norm();
    let estimates = independent
        .iter()
        .enumerate()
        .map(|(k, &j)| {
            let (p, name) = &kept[j];
            let name = if relation[k].len() > 1 && name == &p.name() {
                format!("{}R{}", p.kind.name(), p.frame)
            } else {
                name.clone()
            };
            let alone = (relation[k].len() == 1 && name == p.name()).then_some(*p);
            Estimate { name, relation: relation[k].clone(), value: kh[k], std: std[k], alone }
        })
        .collect::<Vec<_>>();
    let condition = smax / smin;
    let mut warnings = checks::excitation(r, b, condition, options.max_condition);
    warnings.extend(checks::consistency(&estimates));
    Ok(Report {
        model: options.model,
        samples,
        used,
        rows: r,
        no_effect,
        estimates,
        condition,
        residual,
        relative_residual: residual / y.norm(),
        joint_sigma: joints.iter().zip(&sigma).map(|(&(j, _), &s)| (format!("GAM{j}"), s)).collect(),
        warnings,
    })
}

/// Least squares by Householder QR: W = Q R, x = R⁻¹ Qᵀ y.
struct LeastSquares {
    qr: nalgebra::linalg::QR<f64, nalgebra::Dyn, nalgebra::Dyn>,
    r: DMatrix<f64>,
}

impl LeastSquares {
    fn new(w: &DMatrix<f64>) -> LeastSquares {
        let qr = w.clone().qr();
        let r = qr.r();
        LeastSquares { qr, r }
    }

    fn solve(&self, y: &DVector<f64>) -> DVector<f64> {
        let mut qty = y.clone();
        self.qr.q_tr_mul(&mut qty);
        let b = self.r.ncols();
        let top = qty.rows(0, b).into_owned();
        self.r.solve_upper_triangular(&top).unwrap_or_else(|| DVector::from_element(b, f64::NAN))
    }
}

/// For each joint i and kept column, the position of `{prefix}{i}{suffix}` in the outputs.
fn index(names: &[String], prefix: &str, joints: &[(usize, bool)], kept: &[Column]) -> Vec<Vec<Option<usize>>> {
    let at: HashMap<&str, usize> = names.iter().enumerate().map(|(k, n)| (n.as_str(), k)).collect();
    joints
        .iter()
        .map(|&(i, _)| kept.iter().map(|(_, s)| at.get(format!("{prefix}{i}{s}").as_str()).copied()).collect())
        .collect()
}

fn relative(e: &Estimate) -> f64 {
    100.0 * e.std / e.value.abs()
}

fn text(r: &Report) -> String {
    let mut s = String::new();
    let model = match r.model {
        IdModel::Dim => "dim",
        IdModel::Fdi => "fdi",
    };
    let used = if r.used == r.samples {
        String::new()
    } else {
        format!(" ({} used: after the filter's transient, decimated)", r.used)
    };
    s.push_str(&format!(
        "model {model}: {} samples{used}, {} equations, {} identifiable parameters\n",
        r.samples,
        r.rows,
        r.estimates.len()
    ));
    s.push_str(&format!("{:<10} {:>14} {:>12} {:>9}  relation\n", "parameter", "estimate", "std dev", "%sigma"));
    for e in &r.estimates {
        let rel: Vec<String> = e
            .relation
            .iter()
            .skip(1)
            .map(|(n, c)| {
                let sign = if *c < 0.0 { '-' } else { '+' };
                if (c.abs() - 1.0).abs() < 1e-9 {
                    format!(" {sign} {n}")
                } else {
                    format!(" {sign} {:.6} {n}", c.abs())
                }
            })
            .collect();
        let rel = if rel.is_empty() { String::new() } else { format!("{}{}", e.relation[0].0, rel.join("")) };
        let line = format!("{:<10} {:>14.6e} {:>12.3e} {:>8.2}%  {rel}", e.name, e.value, e.std, relative(e));
        s.push_str(line.trim_end());
        s.push('\n');
    }
    if !r.no_effect.is_empty() {
        s.push_str(&format!("no effect: {}\n", r.no_effect.join(" ")));
    }
    let sig: Vec<String> = r.joint_sigma.iter().map(|(n, v)| format!("{n} {v:.3e}")).collect();
    s.push_str(&format!("sigma of the joints' residuals (weights 1/sigma): {}\n", sig.join(", ")));
    s.push_str(&format!("condition number of W: {:.4e}\n", r.condition));
    s.push_str(&format!("residual |Y - W K| = {:.4e}, relative {:.4e}\n", r.residual, r.relative_residual));
    s
}

fn json(r: &Report) -> serde_json::Value {
    use serde_json::json;
    json!({
        "model": match r.model { IdModel::Dim => "dim", IdModel::Fdi => "fdi" },
        "samples": r.samples,
        "samples_used": r.used,
        "equations": r.rows,
        "parameters": r.estimates.iter().map(|e| json!({
            "name": e.name,
            "estimate": e.value,
            "std": e.std,
            "relative_std_percent": relative(e),
            "relation": e.relation.iter().map(|(n, c)| json!({"parameter": n, "coefficient": c})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "no_effect": r.no_effect,
        "joint_sigma": r.joint_sigma.iter().map(|(n, v)| json!({"torque": n, "sigma": v})).collect::<Vec<_>>(),
        "condition_number": r.condition,
        "residual": r.residual,
        "relative_residual": r.relative_residual,
        "warnings": r.warnings.iter().map(|w| json!({
            "kind": w.kind.name(),
            "parameters": w.parameters,
            "message": w.message,
        })).collect::<Vec<_>>(),
    })
}
