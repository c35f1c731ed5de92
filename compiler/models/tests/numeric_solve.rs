//! The generated numeric linear solve of the models (`LinearSolve`): the numeric route of `inv`
//! (5.6.3) against nalgebra's inverse of the Jacobian, the numeric route of `ickel` (5.6.8) on
//! a spatial 7R loop against `numeric_resolution` of the `ckel` matrices and against the
//! first-order motion of the closed loop, and the error of a singular matrix.

mod common;

use common::robot;

use std::collections::HashMap;

use nalgebra::DMatrix;
use robotc_models::kinematic::inverse::{InverseKind, inverse_kind, inverse_model};
use robotc_models::kinematic::jacobian::jacobian_model;
use robotc_models::loops::{self, LoopResolutionRoute};
use robotc_models::{ModelListing, ModelOptions, Rhs, SolveMethod};
use robotc_symbolic::EvalError;

const SEVEN_R: &str = "compiler/robotc/tests/fixtures/spatial_7r.symo";

fn run(l: &ModelListing, values: &HashMap<String, f64>) -> Result<HashMap<String, f64>, EvalError> {
    Ok(l.run(&|s| values.get(&l.graph.symbol_info(s).name).copied())?.into_iter().collect())
}

fn matrix(values: &HashMap<String, f64>, prefix: &str, rows: usize, cols: usize) -> DMatrix<f64> {
    DMatrix::from_fn(rows, cols, |r, c| values[&format!("{prefix}{}{}", r + 1, c + 1)])
}

fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> bool {
    a.shape() == b.shape() && a.iter().zip(b.iter()).all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
}

#[test]
fn numeric_inverse_of_the_rx90_jacobian_equals_nalgebras() {
    let rx90 = robot("std/robots/rx90.symo");
    let options = ModelOptions::default();
    assert_eq!(inverse_kind(&rx90, 6, 0, 0, &[], &[], &options), InverseKind::Numeric);
    let inv = inverse_model(&rx90, 6, 0, 0, &[], &[], &["*"], &options);
    let solve = inv.solve.as_ref().expect("the numeric route ends with a solve");
    assert_eq!((solve.method, solve.n(), solve.m(), &solve.b), (SolveMethod::Lu, 6, 6, &Rhs::Identity));
    assert_eq!(inv.output_names().len(), 36);
    let jac = jacobian_model(&rx90, 6, 0, 0, &["JJ*"], &options);
    for (k, q) in [[0.3, -0.5, 0.7, 0.2, -0.9, 0.4], [1.1, 0.2, -0.4, 2.0, 0.6, -1.3]].iter().enumerate() {
        let mut values: HashMap<String, f64> = (0..6).map(|j| (format!("t{}", j + 1), q[j])).collect();
        values.insert("D3".into(), 0.45);
        values.insert("RL4".into(), 0.45);
        let got = run(&inv, &values).unwrap();
        let jj = matrix(&run(&jac, &values).unwrap(), "JJ", 6, 6);
        let expected = jj.clone().try_inverse().expect("regular configuration");
        let x = matrix(&got, "JI", 6, 6);
        assert!(close(&x, &expected, 1e-12), "case {k}: {x} vs {expected}");
        assert!(close(&(&jj * &x), &DMatrix::identity(6, 6), 1e-12), "case {k}: J·J⁻¹ ≠ I");
    }
}

#[test]
fn a_singular_matrix_is_an_error_not_nan() {
    let rx90 = robot("std/robots/rx90.symo");
    let mut inv = inverse_model(&rx90, 6, 0, 0, &[], &[], &["*"], &ModelOptions::default());
    // two equal rows: exactly singular whatever the values
    let solve = inv.solve.as_mut().unwrap();
    solve.a[1] = solve.a[0].clone();
    let values: HashMap<String, f64> = (1..=6).map(|j| (format!("t{j}"), 0.1 * j as f64)).collect();
    match run(&inv, &values) {
        Err(EvalError::Solve(why)) => assert!(why.contains("singular"), "{why}"),
        other => panic!("expected a singular-matrix error, got {other:?}"),
    }
    // Cholesky of a matrix that is not positive definite
    let solve = inv.solve.as_mut().unwrap();
    solve.a[1] = (1..=6).map(|c| format!("JJ2{c}")).collect();
    solve.method = SolveMethod::Cholesky;
    match run(&inv, &values) {
        Err(EvalError::Solve(why)) => assert!(why.contains("positive definite"), "{why}"),
        other => panic!("expected a not-positive-definite error, got {other:?}"),
    }
}

/// The closed configuration of the fixture's header.
fn seven_r_closed() -> HashMap<String, f64> {
    let text = std::fs::read_to_string(common::workspace().join(SEVEN_R)).unwrap();
    let t7: f64 = text.split("t7 = ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    [("t1", 0.0), ("t2", 0.4), ("t3", -0.7), ("t4", 0.9), ("t5", 0.5), ("t6", -0.6), ("t7", t7)]
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect()
}

#[test]
fn numeric_loop_resolution_of_a_7r_loop_equals_numeric_resolution_and_the_motion() {
    let r7 = robot(SEVEN_R);
    let options = ModelOptions::default();
    assert_eq!(loops::loop_resolution_route(&r7, &options), LoopResolutionRoute::NumericLu);
    let layout = loops::kinematic_layout(&r7);
    let (p, n) = (layout.passive.len(), layout.active.len());
    assert_eq!((p, n, layout.rows.len()), (5, 1, 5));
    let ickel = loops::loop_resolution_model(&r7, &["*"], &options).expect("Wp is square");
    let solve = ickel.solve.as_ref().expect("a block of 5 passive joints: the numeric route");
    assert!(solve.negate && solve.method == SolveMethod::Lu);
    let ckel = loops::kinematic_constraints_model(&r7, &["WA*", "WP*"], &options);

    let closed = seven_r_closed();
    let w = matrix(&run(&ickel, &closed).unwrap(), "W", p, n);
    let c = run(&ckel, &closed).unwrap();
    let expected = loops::numeric_resolution(&matrix(&c, "WA", p, n), &matrix(&c, "WP", p, p)).unwrap();
    assert!(close(&w, &expected, 1e-12), "{w} vs {expected}");

    // q̇p = W q̇a along the closed motion: central differences of the closure in t1
    let h = 1e-6;
    let moved = |dt: f64| {
        let active: HashMap<String, f64> = [("t1".to_string(), dt)].into();
        loops::close_loops(&r7, &active, &closed).expect("the loop closes")
    };
    let (plus, minus) = (moved(h), moved(-h));
    for (r, var) in layout.passive.iter().enumerate() {
        let rate = (plus[var] - minus[var]) / (2.0 * h);
        assert!((rate - w[(r, 0)]).abs() < 1e-6 * (1.0 + rate.abs()), "{var}: {rate} vs W {}", w[(r, 0)]);
    }
}
