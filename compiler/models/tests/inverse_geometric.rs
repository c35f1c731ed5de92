//! The data-driven check of the inverse geometric models (guide 2.3): the cases of
//! `tests/fixtures/igm/{pau,pie,igm}.txt` (the format is documented at the top of each file).
//!
//! For each case: the robot of the file, the problem of the request (`link=`, `known=`,
//! `satisfy=`), the model by the case's method, then for `poses` seeded random configurations
//! q (the other symbols: declared values, else seeded random ones):
//! - the pose: the world pose fTEd = Z 0Tn E (2.6) of q by the `fgm` model (frame −1 to the
//!   terminal frame), an independent computation; where the problem has no preamble (Z = E = I)
//!   it must equal U0 = F1 … Fm of [`Problem::u0_at`];
//! - [`ClosedForm::solve`] at that pose: every solution is finite, reproduces the pose (the
//!   satisfied columns of U0 by `u0_at`, and of the world pose by `fgm` where they are the same
//!   elements) to 1e-9, q itself is among the solutions, their number (distinct at 1e-6)
//!   equals `count`, and `generic_count()` ≥ `count`;
//! - a pose out of reach (P moved 1000 units out, the orientation kept) where the workspace is
//!   bounded (every unknown revolute, P satisfied): no solution and a reason;
//! - with `singular=t5:0`: configurations with that joint at that value: solutions that
//!   reproduce the pose, at least one with a free joint, and q among them up to the first free
//!   joint (the later ones depend on the free one's value, set to 0).
//!
//! A configuration is sampled in general position only by this test's own criterion: the
//! Jacobian of the satisfied elements of U0 with respect to the unknowns (central differences)
//! has its smallest singular value ≥ 1e-3 times its largest. Rejected samples are counted; more
//! rejections than accepted samples fail the case.
//!
//! The checker's own check (`the_checker_fails_wrong_models`): a model of a planar arm written
//! here by hand passes, and each way of breaking it (a branch missing, a value off by 1e-6, a
//! step reading an unknown before it is solved, a count that is not the model's) fails.
//!
//! `pending` marks a case whose method is not built yet: it is run, and reported as skipped
//! while it fails; a pending case that passes FAILS, so that the mark is removed when the
//! method lands.

mod common;

use std::collections::HashMap;

use common::{Rng, robots_of, symbol_values, workspace};
use nalgebra::DMatrix;
use robotc_ir::Robot;
use robotc_models::ModelOptions;
use robotc_models::geometric::{FrameId, WORLD, fast_geometric_model, matrix_name};
use robotc_models::inverse_geometric::solve::wrap;
use robotc_models::inverse_geometric::{
    Choice, ClosedForm, Elements, Problem, Refusal, Request, automatic, paul, pieper, problem,
};

/// Reproduction of the pose.
const POSE_TOL: f64 = 1e-9;
/// q among the solutions; two solutions are distinct.
const SAME_Q: f64 = 1e-6;
/// σmin / σmax of the Jacobian below which a sample is not in general position.
const REGULAR: f64 = 1e-3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum MethodArg {
    Paul,
    Pieper,
    Automatic,
}

#[derive(Debug)]
enum Expect {
    /// A closed form with this many solutions in general position.
    Count(usize),
    /// A refusal, its obstacle or hint containing this text (may be empty).
    Refused(String),
    /// `chosen=general` without a count: the automatic choice is the general method.
    General,
}

#[derive(Debug)]
struct Case {
    line: usize,
    text: String,
    file: String,
    robot: String,
    method: MethodArg,
    expect: Expect,
    /// `chosen=pieper|paul|general` (method=igm only).
    chosen: Option<String>,
    request: Request,
    poses: usize,
    singular: Option<(String, f64)>,
    pending: bool,
}

fn parse_case(line: usize, text: &str) -> Result<Case, String> {
    let mut words = text.split_whitespace();
    let file = words.next().ok_or("no robot file")?.to_string();
    let robot = words.next().ok_or("no robot name")?.to_string();
    let (mut method, mut expect, mut chosen, mut singular) = (None, None, None, None);
    let (mut request, mut poses, mut pending) = (Request::default(), 20, false);
    for w in words {
        let (key, value) = w.split_once('=').unwrap_or((w, ""));
        match key {
            "method" => {
                method = Some(match value {
                    "pau" => MethodArg::Paul,
                    "pie" => MethodArg::Pieper,
                    "igm" => MethodArg::Automatic,
                    _ => return Err(format!("method `{value}`: pau, pie or igm")),
                })
            }
            "count" => expect = Some(Expect::Count(value.parse().map_err(|e| format!("count: {e}"))?)),
            "refused" => expect = Some(Expect::Refused(value.replace('_', " "))),
            "chosen" => chosen = Some(value.to_string()),
            "link" => request.terminal = Some(value.parse::<FrameId>().map_err(|e| format!("link: {e}"))?),
            "known" => request.known = value.split(',').map(str::to_string).collect(),
            "satisfy" => request.satisfy = Some(Elements::parse(value)?),
            "poses" => poses = value.parse().map_err(|e| format!("poses: {e}"))?,
            "singular" => {
                let (q, v) = value.split_once(':').ok_or("singular=q:value")?;
                singular = Some((q.to_string(), v.parse::<f64>().map_err(|e| format!("singular: {e}"))?));
            }
            "pending" => pending = true,
            _ => return Err(format!("unknown option `{w}`")),
        }
    }
    Ok(Case {
        line,
        text: text.to_string(),
        file,
        robot,
        method: method.ok_or("no method=")?,
        expect: match (expect, chosen.as_deref()) {
            (Some(e), _) => e,
            (None, Some("general")) => Expect::General,
            (None, _) => return Err("no count= or refused=".into()),
        },
        chosen,
        request,
        poses,
        singular,
        pending,
    })
}

fn cases(name: &str) -> Vec<Case> {
    let path = workspace().join("tests/fixtures/igm").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut out = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap().trim();
        if line.is_empty() {
            continue;
        }
        out.push(parse_case(k + 1, line).unwrap_or_else(|e| panic!("{name}:{}: {e}", k + 1)));
    }
    assert!(!out.is_empty(), "{name} holds no case");
    out
}

/// The model of the case: the method's closed form, or what [`automatic`] chose.
fn model(case: &Case, p: &Problem) -> Result<Choice, Refusal> {
    match case.method {
        MethodArg::Paul => paul::paul(p).map(Choice::ClosedForm),
        MethodArg::Pieper => pieper::pieper(p).map(Choice::ClosedForm),
        MethodArg::Automatic => automatic(p),
    }
}

/// The numeric evaluation of one case's robot: the world pose by `fgm`, U0 by the problem.
struct Numeric<'a> {
    problem: &'a Problem,
    fgm: robotc_models::ModelListing,
    fgm_name: String,
    /// Every symbol of the geometry that is not an unknown (parameters, known joints).
    values: HashMap<String, f64>,
}

type Pose = [[f64; 4]; 3];

impl Numeric<'_> {
    fn world(&self, q: &[f64]) -> Pose {
        let mut values = self.values.clone();
        for (u, &x) in self.problem.unknowns.iter().zip(q) {
            values.insert(u.name.clone(), x);
        }
        let g = &self.fgm.graph;
        let out: HashMap<String, f64> = self
            .fgm
            .run(&|s| values.get(&g.symbol_info(s).name).copied())
            .expect("fgm evaluates")
            .into_iter()
            .collect();
        std::array::from_fn(|r| std::array::from_fn(|s| out[&format!("{}{}{}", self.fgm_name, r + 1, s + 1)]))
    }

    fn u0(&self, q: &[f64]) -> Pose {
        self.problem.u0_at(q, &|n| self.values.get(n).copied()).expect("U0 evaluates")
    }

    /// The satisfied elements of U0 at q.
    fn satisfied(&self, q: &[f64]) -> Vec<f64> {
        let u = self.u0(q);
        (0..4).filter(|&s| self.problem.satisfy.column(s)).flat_map(|s| (0..3).map(move |r| u[r][s])).collect()
    }

    /// σmin / σmax of ∂(satisfied elements)/∂q.
    fn regularity(&self, q: &[f64]) -> f64 {
        let h = 1e-6;
        let m = self.satisfied(q).len();
        let n = q.len();
        let mut j = DMatrix::<f64>::zeros(m, n);
        for k in 0..n {
            let (mut a, mut b) = (q.to_vec(), q.to_vec());
            a[k] += h;
            b[k] -= h;
            let (fa, fb) = (self.satisfied(&a), self.satisfied(&b));
            for r in 0..m {
                j[(r, k)] = (fa[r] - fb[r]) / (2.0 * h);
            }
        }
        let sv = j.singular_values();
        let max = sv.max();
        if max == 0.0 { 0.0 } else { sv.min() / max }
    }

    fn random_q(&self, rng: &mut Rng) -> Vec<f64> {
        self.problem
            .unknowns
            .iter()
            .map(|u| if u.prismatic { rng.range(-1.5, 1.5) } else { rng.range(-3.1, 3.1) })
            .collect()
    }
}

/// The largest difference of the columns `cols` of two poses.
fn pose_error(a: &Pose, b: &Pose, satisfy: Elements) -> f64 {
    (0..4)
        .filter(|&s| satisfy.column(s))
        .flat_map(|s| (0..3).map(move |r| (a[r][s] - b[r][s]).abs()))
        .fold(0.0, f64::max)
}

fn distance(cf: &ClosedForm, a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(&cf.unknowns)
        .map(|((x, y), u)| if u.prismatic { (x - y).abs() } else { wrap(x - y).abs() })
        .fold(0.0, f64::max)
}

/// The outcome of one case: `Ok(summary)` or the failures.
fn check(case: &Case) -> Result<String, Vec<String>> {
    let robots = robots_of(&workspace().join(&case.file));
    let robot = robots
        .iter()
        .find(|r| r.name == case.robot)
        .ok_or_else(|| vec![format!("no robot {} in {}", case.robot, case.file)])?;
    let result = problem(robot, &case.request).and_then(|p| model(case, &p).map(|m| (p, m)));
    let (p, cf, count) = match (result, &case.expect) {
        (Err(r), Expect::Refused(text)) => {
            let all = r.to_string();
            return if all.contains(text.as_str()) && !r.obstacle.is_empty() {
                Ok(format!("refused: {all}"))
            } else {
                Err(vec![format!("refused, but `{all}` does not say `{text}`")])
            };
        }
        (Err(r), _) => return Err(vec![format!("refused: {r}")]),
        (Ok(_), Expect::Refused(_)) => return Err(vec!["a model was given where a refusal is expected".into()]),
        (Ok((_, Choice::General(why))), Expect::General) => return Ok(format!("the general method: {why}")),
        (Ok((_, Choice::General(why))), _) => {
            return Err(vec![format!("the automatic choice is the general method ({why})")]);
        }
        (Ok((_, Choice::ClosedForm(cf))), Expect::General) => {
            return Err(vec![format!("the automatic choice is {}, not the general method", cf.method.name())]);
        }
        (Ok((p, Choice::ClosedForm(cf))), Expect::Count(n)) => (p, cf, *n),
    };
    if let Some(want) = &case.chosen
        && want != cf.method.name()
    {
        return Err(vec![format!("the automatic choice is {}, not {want}: {:?}", cf.method.name(), cf.notes.first())]);
    }
    check_closed_form(case, robot, &p, &cf, count)
}

/// The numeric checks of a closed form (module docs).
fn check_closed_form(
    case: &Case,
    robot: &Robot,
    p: &Problem,
    cf: &ClosedForm,
    count: usize,
) -> Result<String, Vec<String>> {
    let mut rng = Rng(0x5eed_0000 + case.line as u64);
    let mut values = symbol_values(robot, &mut rng);
    for u in &p.unknowns {
        values.remove(&u.name);
    }
    let fgm_name = matrix_name(WORLD, p.terminal);
    let fgm = fast_geometric_model(robot, &[(WORLD, p.terminal)], &["*"], &ModelOptions::default());
    let num = Numeric { problem: p, fgm, fgm_name, values };
    let mut failures = Vec::new();
    if cf.generic_count() < count {
        failures.push(format!("generic_count() = {} < count {count}", cf.generic_count()));
    }
    let (accepted, rejected) = poses(case, &num, cf, count, &mut rng, &mut failures);
    if rejected > accepted {
        failures.push(format!("{rejected} samples rejected as not in general position for {accepted} accepted"));
    }
    let each = match case.singular {
        Some(_) => "a family with a free joint among the solutions of each".to_string(),
        None => format!("{count} solutions each"),
    };
    if failures.is_empty() {
        Ok(format!(
            "{}: {accepted} poses ({rejected} rejected), {each}, generic count {}",
            cf.method.name(),
            cf.generic_count()
        ))
    } else {
        Err(failures)
    }
}

/// The poses of one case: (accepted, rejected) samples.
fn poses(
    case: &Case,
    num: &Numeric,
    cf: &ClosedForm,
    count: usize,
    rng: &mut Rng,
    failures: &mut Vec<String>,
) -> (usize, usize) {
    let p = num.problem;
    let (mut accepted, mut rejected) = (0, 0);
    let singular = case.singular.as_ref().map(|(name, v)| {
        let k = p.unknowns.iter().position(|u| &u.name == name);
        (k.unwrap_or_else(|| panic!("line {}: singular={name}: not an unknown", case.line)), *v)
    });
    let bounded = p.unknowns.iter().all(|u| !u.prismatic) && p.satisfy.p;
    while accepted < case.poses && accepted + rejected < 10 * case.poses && failures.len() < 8 {
        let mut q = num.random_q(rng);
        if let Some((k, v)) = singular {
            q[k] = v;
        } else if num.regularity(&q) < REGULAR {
            rejected += 1;
            continue;
        }
        accepted += 1;
        let world = num.world(&q);
        let u0 = num.u0(&q);
        if p.preamble.is_empty() && pose_error(&world, &u0, Elements::ALL) > POSE_TOL {
            failures.push(format!("q = {q:?}: U0 by u0_at {u0:?} is not the fgm pose {world:?} (Z = E = I)"));
            continue;
        }
        let answer = match solve(num, cf, &world) {
            Ok(a) => a,
            Err(e) => {
                failures.push(format!("q = {q:?}: solve: {e:?}"));
                continue;
            }
        };
        let sols = &answer.solutions;
        for s in sols {
            let qs = in_problem_order(p, cf, &s.values);
            let bad = s.values.iter().any(|v| !v.is_finite()) || qs.is_none();
            let err = qs.as_ref().map_or(f64::INFINITY, |qs| {
                let mut e = pose_error(&num.u0(qs), &u0, p.satisfy);
                if p.preamble.is_empty() || p.satisfy == Elements::ALL {
                    e = e.max(pose_error(&num.world(qs), &world, p.satisfy));
                }
                e
            });
            if bad || err > POSE_TOL || err.is_nan() {
                failures
                    .push(format!("q = {q:?}: solution {:?} (free {:?}) misses the pose by {err:e}", s.values, s.free));
            }
        }
        let orig = in_cf_order(p, cf, &q);
        match singular {
            None => {
                if !sols.iter().any(|s| distance(cf, &s.values, &orig) <= SAME_Q) {
                    failures.push(format!("q = {q:?} is not among the solutions {:?}", values_of(&answer)));
                }
                let distinct = distinct(cf, &answer);
                if distinct != count {
                    failures.push(format!(
                        "q = {q:?}: {distinct} distinct solutions, expected {count}: {:?}",
                        values_of(&answer)
                    ));
                }
            }
            Some(_) => {
                let free: Vec<_> = sols.iter().filter(|s| !s.free.is_empty()).collect();
                if free.is_empty() {
                    failures
                        .push(format!("q = {q:?} (singular): no solution with a free joint: {:?}", values_of(&answer)));
                }
                let before = |s: &&robotc_models::inverse_geometric::Solution| {
                    let first = s.free[0];
                    distance(cf, &s.values[..first], &orig[..first]) <= SAME_Q
                };
                if !free.is_empty() && !free.iter().any(before) {
                    failures.push(format!(
                        "q = {q:?} (singular): no family agrees with q before its free joint: {:?}",
                        values_of(&answer)
                    ));
                }
            }
        }
        if bounded {
            let mut far = world;
            let norm = (0..3).map(|r| far[r][3] * far[r][3]).sum::<f64>().sqrt();
            for (r, row) in far.iter_mut().enumerate() {
                row[3] = if norm > 1e-6 { row[3] * (1.0 + 1000.0 / norm) } else { [1000.0, 0.0, 0.0][r] };
            }
            match solve(num, cf, &far) {
                Ok(a) if a.solutions.is_empty() && a.reason().is_some_and(|r| !r.is_empty()) => {}
                Ok(a) => failures.push(format!("q = {q:?}: P moved out of reach gives {:?}", values_of(&a))),
                Err(e) => failures.push(format!("q = {q:?}: out of reach: solve: {e:?}")),
            }
        }
    }
    (accepted, rejected)
}

fn solve(
    num: &Numeric,
    cf: &ClosedForm,
    pose: &Pose,
) -> Result<robotc_models::inverse_geometric::Solutions, robotc_symbolic::EvalError> {
    let mut inputs = num.values.clone();
    for (r, row) in robotc_models::inverse_geometric::problem::POSE_INPUTS.iter().enumerate() {
        for (s, name) in row.iter().enumerate() {
            inputs.insert(name.to_string(), pose[r][s]);
        }
    }
    // never the unknowns: a step that read one before solving it must fail
    cf.solve(&|s| inputs.get(&cf.graph.symbol_info(s).name).copied())
}

/// A solution (in `cf.unknowns` order) as q of the problem (`p.unknowns` order).
fn in_problem_order(p: &Problem, cf: &ClosedForm, values: &[f64]) -> Option<Vec<f64>> {
    p.unknowns.iter().map(|u| cf.unknowns.iter().position(|c| c.name == u.name).map(|k| values[k])).collect()
}

/// q of the problem in `cf.unknowns` order.
fn in_cf_order(p: &Problem, cf: &ClosedForm, q: &[f64]) -> Vec<f64> {
    cf.unknowns.iter().map(|c| p.unknowns.iter().position(|u| u.name == c.name).map_or(f64::NAN, |k| q[k])).collect()
}

fn values_of(a: &robotc_models::inverse_geometric::Solutions) -> Vec<&Vec<f64>> {
    a.solutions.iter().map(|s| &s.values).collect()
}

fn distinct(cf: &ClosedForm, a: &robotc_models::inverse_geometric::Solutions) -> usize {
    let mut kept: Vec<&[f64]> = Vec::new();
    for s in &a.solutions {
        if !kept.iter().any(|k| distance(cf, k, &s.values) <= SAME_Q) {
            kept.push(&s.values);
        }
    }
    kept.len()
}

fn run_file(name: &str) {
    let mut failed = Vec::new();
    for case in cases(name) {
        let at = format!("{name}:{} `{}`", case.line, case.text);
        match (check(&case), case.pending) {
            (Ok(summary), false) => eprintln!("ok      {at}: {summary}"),
            (Ok(summary), true) => {
                failed.push(format!("{at}: passes ({summary}): remove `pending` from the case"));
            }
            (Err(f), true) => eprintln!("pending {at}: {}", f[0]),
            (Err(f), false) => failed.push(format!("{at}:\n    {}", f.join("\n    "))),
        }
    }
    assert!(failed.is_empty(), "{} case(s) failed:\n{}", failed.len(), failed.join("\n"));
}

#[test]
fn paul_cases() {
    run_file("pau.txt");
}

#[test]
fn pieper_cases() {
    run_file("pie.txt");
}

#[test]
fn automatic_cases() {
    run_file("igm.txt");
}

// ---- the checker's own check: a model written here by hand, right and then wrong ----

/// Planar2R of `robots.symo`, P satisfied: t2 by the law of cosines (both signs), then t1.
/// `wrong` breaks it one way.
fn planar_by_hand(p: &Problem, wrong: &str) -> ClosedForm {
    use robotc_models::inverse_geometric::{Branch, EquationType, Guard, Named, Step, StepSolve};
    use robotc_symbolic::SymbolKind;
    let mut g = p.graph.clone();
    let [px, py] = [p.desired.m[0][3], p.desired.m[1][3]];
    let [l1, l2] = ["L1", "L2"].map(|n| {
        let s = g.symbol_by_name(n).expect("a parameter");
        g.sym(s)
    });
    let [t1, t2] = [0, 1].map(|k| g.sym(p.unknowns[k].symbol));
    // C = (PX² + PY² − L1² − L2²) / (2 L1 L2), D = 1 − C²
    let sq = |g: &mut robotc_symbolic::Graph, x| g.pow(x, 2);
    let (px2, py2, l12, l22) = (sq(&mut g, px), sq(&mut g, py), sq(&mut g, l1), sq(&mut g, l2));
    let num = g.add(&[px2, py2]);
    let lens = g.add(&[l12, l22]);
    let num = g.sub(num, lens);
    let two = g.int(2);
    let den = g.mul(&[two, l1, l2]);
    let c_expr = g.div(num, den);
    let c_sym = g.symbol("C", SymbolKind::GENERIC);
    let c = g.sym(c_sym);
    let one = g.int(1);
    let c2 = sq(&mut g, c);
    let d_expr = g.sub(one, c2);
    let d_sym = g.symbol("D", SymbolKind::GENERIC);
    let d = g.sym(d_sym);
    let root = g.sqrt(d);
    let minus_root = g.neg(root);
    let mut branches: Vec<Branch> = [("+", root), ("-", minus_root)]
        .into_iter()
        .map(|(label, s)| {
            let value = if wrong == "reads t1 early" { g.atan2(s, t1) } else { g.atan2(s, c) };
            Branch { label: label.into(), nonzero: Vec::new(), values: vec![value] }
        })
        .collect();
    if wrong == "one branch" {
        branches.pop();
    }
    // t1 = atan2(PY, PX) − atan2(L2 S2, L1 + L2 C2)
    let (s2, c2) = (g.sin(t2), g.cos(t2));
    let y = g.mul(&[l2, s2]);
    let l2c2 = g.mul(&[l2, c2]);
    let x = g.add(&[l1, l2c2]);
    let a = g.atan2(py, px);
    let b = g.atan2(y, x);
    let mut t1_value = g.sub(a, b);
    if wrong == "t1 off" {
        let off = g.float(1e-6);
        t1_value = g.add(&[t1_value, off]);
    }
    let step = |solves: usize, intermediates: Vec<Named>, guards: Vec<Guard>, values: Vec<Branch>| Step {
        solves: vec![solves],
        equation: EquationType::Paul(8),
        source: "by hand".into(),
        equations: Vec::new(),
        intermediates,
        guards,
        free: None,
        solve: StepSolve::Branches(values),
    };
    let steps = vec![
        step(
            1,
            vec![
                Named { name: "C".into(), symbol: c_sym, expr: c_expr },
                Named { name: "D".into(), symbol: d_sym, expr: d_expr },
            ],
            vec![Guard { symbol: d_sym, text: "C² ≤ 1".into() }],
            branches,
        ),
        step(
            0,
            Vec::new(),
            Vec::new(),
            vec![Branch { label: String::new(), nonzero: Vec::new(), values: vec![t1_value] }],
        ),
    ];
    ClosedForm {
        robot: p.robot.clone(),
        method: robotc_models::inverse_geometric::Method::Paul,
        graph: g,
        unknowns: p.unknowns.clone(),
        preamble: p.preamble.clone(),
        steps,
        notes: Vec::new(),
    }
}

/// The checker passes the right model and fails each wrong one, saying why.
#[test]
fn the_checker_fails_wrong_models() {
    let line = "tests/fixtures/igm/robots.symo Planar2R method=pau count=2 satisfy=P poses=6";
    let case = parse_case(1, line).unwrap();
    let robot = robots_of(&workspace().join(&case.file)).into_iter().find(|r| r.name == "Planar2R").unwrap();
    let p = problem(&robot, &case.request).unwrap();
    assert!(p.preamble.is_empty(), "E stays in the last factor when only P is satisfied (2.3.5)");
    let right = check_closed_form(&case, &robot, &p, &planar_by_hand(&p, ""), 2);
    assert!(right.is_ok(), "{right:?}");
    for (wrong, count, says) in [
        ("", 3, "distinct solutions, expected 3"),
        ("one branch", 2, "is not among the solutions"),
        ("t1 off", 2, "misses the pose"),
        ("reads t1 early", 2, "solve:"),
    ] {
        let out = check_closed_form(&case, &robot, &p, &planar_by_hand(&p, wrong), count);
        let failures = out.expect_err(wrong);
        assert!(failures.iter().any(|f| f.contains(says)), "{wrong}: {failures:?}");
    }
}
