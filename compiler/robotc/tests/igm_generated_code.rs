//! The generated closed-form inverse geometric model of the RX-90 (`std/robots/rx90.symo`, the
//! automatic choice: Pieper's method), compiled and run in C, Rust and Python: at poses made by
//! U0 = F1 … F6 at seeded random q (8 solutions each), at a singular wrist (t5 = 0: a family,
//! its free joint flagged) and out of reach (P moved 1000 m away: none), every language gives
//! the solutions, count and free masks of `ClosedForm::solve` to 1e-9.

use robotc_models::inverse_geometric::{Choice, ClosedForm, Problem, Request, automatic, problem};

#[path = "../../test-support/igm.rs"]
mod support;
use support::{Case, check, expected, program, run_c, run_python, run_rust};

fn rx90() -> (Problem, ClosedForm) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../std/robots/rx90.symo");
    let db = robotc_db::RootDatabase::new();
    let text = std::fs::read_to_string(&path).expect("rx90.symo");
    let file = robotc_db::SourceFile::new(&db, path.display().to_string(), String::new(), text);
    let loc = robotc_db::queries::robots(&db, file)[0];
    let robot = robotc_db::queries::robot_ir(&db, loc).clone().expect("the RX-90 lowers");
    let prob = problem(&robot, &Request::default()).expect("the RX-90's IGM problem");
    match automatic(&prob) {
        Ok(Choice::ClosedForm(cf)) => (prob, cf),
        Ok(Choice::General(why)) => panic!("no closed form for the RX-90: {why}"),
        Err(r) => panic!("no closed form for the RX-90: {r}"),
    }
}

/// The RX-90's model and its points: U0 at seeded q (t5 = 0 for the last two), then one out of
/// reach.
fn case() -> Case {
    let (prob, model) = rx90();
    assert!(prob.preamble.is_empty(), "Z = E = I: the inputs are U0");
    let p = program(&model);
    let inputs = p.inputs();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        -3.0 + 6.0 * (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut points = Vec::new();
    for k in 0..10 {
        let mut q: Vec<f64> = (0..6).map(|_| next()).collect();
        if k >= 8 {
            q[4] = 0.0;
        }
        let u0 = prob.u0_at(&q, &|_| None).expect("U0 evaluates");
        let mut pt: Vec<f64> = inputs
            .iter()
            .map(|i| {
                let b = i.name.as_bytes();
                match (b.len(), "SNAP".find(b[0] as char), "XYZ".find(*b.get(1).unwrap_or(&b'?') as char)) {
                    (2, Some(col), Some(row)) => u0[row][col],
                    _ => i.value.expect("the other inputs have values in the spec"),
                }
            })
            .collect();
        if k == 9 {
            pt[9] += 1000.0; // PX: out of reach
        }
        points.push(pt);
    }
    Case { model, points }
}

#[test]
fn the_case_has_eight_solutions_a_family_and_none() {
    let c = case();
    let e = expected(&c);
    let counts: Vec<f64> = e.iter().map(|v| v[0]).collect();
    assert!(counts[..8].iter().all(|&n| n == 8.0), "{counts:?}");
    let n = c.model.unknowns.len();
    let masks: Vec<f64> = e[8].iter().skip(1).step_by(n + 1).copied().collect();
    assert!(counts[8] >= 1.0 && masks.iter().any(|&m| m > 0.0), "the singular wrist is a family: {:?}", e[8]);
    assert_eq!(counts[9], 0.0, "out of reach");
}

#[test]
#[cfg_attr(not(have_gcc), ignore = "gcc is not on PATH")]
fn c_gives_the_solutions_of_the_model() {
    let cases = [case()];
    check("C", &run_c(&cases), &cases);
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "rustc is not on PATH")]
fn rust_gives_the_solutions_of_the_model() {
    let cases = [case()];
    check("Rust", &run_rust(&cases), &cases);
}

#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn python_gives_the_solutions_of_the_model() {
    let cases = [case()];
    check("Python", &run_python(&cases), &cases);
}
