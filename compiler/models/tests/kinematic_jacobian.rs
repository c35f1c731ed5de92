//! Numeric verification of the Jacobian models (guide 2.4, 5.6.1–5.6.3): the Pinocchio
//! reference Jacobians of the RX-90, finite differences of the geometric model on every std and
//! example robot, the factored determinant and the inverses.

mod common;

use common::*;

use std::collections::HashMap;

use nalgebra::{DMatrix, Matrix3, Matrix4};
use robotc_ir::{FrameRole, Robot};
use robotc_models::geometric::{FrameId, Mat4, transform_between};
use robotc_models::kinematic::determinant::{determinant_model, jacobian_determinant, submatrix};
use robotc_models::kinematic::inverse::{InverseKind, inverse_kind, inverse_model};
use robotc_models::kinematic::jacobian::{DEFAULT_OUTPUTS, JacobianParts, jacobian_matrix, jacobian_model};
use robotc_models::{ModelListing, ModelOptions};
use robotc_symbolic::{ExprId, Graph, Node, SymbolKind, evaluate};

fn rx90() -> Robot {
    robots_of(&workspace().join("std/robots/rx90.symo")).remove(0)
}

fn eval(g: &Graph, ids: &[ExprId], values: &HashMap<String, f64>) -> Vec<f64> {
    evaluate(g, ids, &|s| values.get(&g.symbol_info(s).name).copied()).unwrap()
}

fn eval_matrix(g: &Graph, m: &[Vec<ExprId>], values: &HashMap<String, f64>) -> DMatrix<f64> {
    let (rows, cols) = (m.len(), m.first().map_or(0, |r| r.len()));
    let ids: Vec<ExprId> = m.iter().flatten().copied().collect();
    let v = eval(g, &ids, values);
    DMatrix::from_row_slice(rows, cols, &v)
}

fn listing_values(l: &ModelListing, values: &HashMap<String, f64>) -> HashMap<String, f64> {
    l.run(&|s| values.get(&l.graph.symbol_info(s).name).copied()).unwrap().into_iter().collect()
}

fn q_name(robot: &Robot, k: FrameId) -> String {
    robot.frame(k as usize).unwrap().joint.as_ref().unwrap().q.clone()
}

fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64, what: &str) {
    assert_eq!(a.shape(), b.shape(), "{what}");
    let scale = 1.0f64.max(b.abs().max());
    let err = (a - b).abs().max();
    assert!(err <= tol * scale, "{what}: error {err:e}\n{a}\n{b}");
}

fn t4(g: &Graph, m: &Mat4, values: &HashMap<String, f64>) -> Matrix4<f64> {
    let v = eval(g, &m.m.iter().flatten().copied().collect::<Vec<_>>(), values);
    let mut out = Matrix4::identity();
    for r in 0..3 {
        for s in 0..4 {
            out[(r, s)] = v[r * 4 + s];
        }
    }
    out
}

/// The reference Jacobian of the RX-90's frame 6, for every case, via j = 0, 3, 4 and 6.
#[test]
fn rx90_matches_the_reference_jacobian() {
    let robot = rx90();
    let data = pinocchio_data("rx90_reference.json");
    let mut g = Graph::new();
    let options = ModelOptions::default();
    let parts: Vec<JacobianParts> =
        [0, 3, 4, 6].iter().map(|&j| jacobian_matrix(&robot, &mut g, 6, 0, j, &options)).collect();
    let base = symbol_values(&robot, &mut Rng(1));
    let mut checked = 0;
    for case in data["cases"].as_array().unwrap() {
        let mut values = base.clone();
        for (k, q) in case["q"].as_array().unwrap().iter().enumerate() {
            values.insert(q_name(&robot, k as FrameId + 1), q.as_f64().unwrap());
        }
        let rows = case["jacobian_origin_in_frame0_lin_ang"]["frame6"].as_array().unwrap();
        let flat: Vec<f64> =
            rows.iter().flat_map(|r| r.as_array().unwrap().iter().map(|v| v.as_f64().unwrap())).collect();
        let want = DMatrix::from_row_slice(6, 6, &flat);
        for p in &parts {
            close(&eval_matrix(&g, &p.product, &values), &want, 1e-9, "0J6");
            checked += 1;
        }
    }
    assert_eq!(checked, 20);
}

fn last_tree_frame(robot: &Robot) -> FrameId {
    robot.frames.iter().filter(|f| f.role == FrameRole::Tree).map(|f| f.j).max().unwrap() as FrameId
}

/// Every robot: iJr (r the last tree frame) against central differences of 0Tr, for several
/// projection and intermediate frames, and the listing against the parts.
#[test]
fn jacobians_are_derivatives_of_the_geometric_model_on_every_robot() {
    let mut rng = Rng(0x5DEE_CE66_D1CE_4E5B);
    let mut checked = 0;
    for (file, robot) in all_robots() {
        let r = last_tree_frame(&robot);
        let mid = robot.frame(r as usize).unwrap().ant as FrameId;
        let options = ModelOptions::default();
        let values = symbol_values(&robot, &mut rng);
        for (i, j) in [(0, 0), (0, r), (mid, mid), (r, 0), (mid, r)] {
            let mut g = Graph::new();
            let parts = jacobian_matrix(&robot, &mut g, r, i, j, &options);
            let (m0r, mi0) = (transform_between(&robot, &mut g, 0, r), transform_between(&robot, &mut g, i, 0));
            let n = parts.columns.len();
            // finite differences in frame 0, projected in i
            let h = 1e-6;
            let mut fd = DMatrix::zeros(6, n);
            for (c, &k) in parts.columns.iter().enumerate() {
                let q = q_name(&robot, k);
                let mut plus = values.clone();
                *plus.get_mut(&q).unwrap() += h;
                let mut minus = values.clone();
                *minus.get_mut(&q).unwrap() -= h;
                let (tp, tm) = (t4(&g, &m0r, &plus), t4(&g, &m0r, &minus));
                let t0 = t4(&g, &m0r, &values);
                let d = (tp - tm) / (2.0 * h);
                let dr: Matrix3<f64> = d.fixed_view::<3, 3>(0, 0).into();
                let rot: Matrix3<f64> = t0.fixed_view::<3, 3>(0, 0).into();
                let w = dr * rot.transpose();
                let lin = [d[(0, 3)], d[(1, 3)], d[(2, 3)]];
                let ang = [w[(2, 1)], w[(0, 2)], w[(1, 0)]];
                for x in 0..3 {
                    fd[(x, c)] = lin[x];
                    fd[(x + 3, c)] = ang[x];
                }
            }
            let ti0 = t4(&g, &mi0, &values);
            let a: Matrix3<f64> = ti0.fixed_view::<3, 3>(0, 0).into();
            let mut want = DMatrix::zeros(6, n);
            for c in 0..n {
                for x in 0..3 {
                    for y in 0..3 {
                        want[(x, c)] += a[(x, y)] * fd[(y, c)];
                        want[(x + 3, c)] += a[(x, y)] * fd[(y + 3, c)];
                    }
                }
            }
            let what = format!("{file} {}: {i}J{r} via {j}", robot.name);
            let got = eval_matrix(&g, &parts.product, &values);
            close(&got, &want, 1e-6, &what);
            // the listing computes the same L, J and L·J
            let listing = jacobian_model(&robot, r, i, j, &["*"], &options);
            let mut with_qp = values.clone();
            for f in &robot.frames {
                if let Some(v) = &f.joint {
                    with_qp.insert(v.qp.clone(), 0.5);
                }
            }
            let out = listing_values(&listing, &with_qp);
            let jj = eval_matrix(&g, &parts.jj, &values);
            let shift = eval_matrix(&g, &parts.shift.iter().map(|r| r.to_vec()).collect::<Vec<_>>(), &values);
            for row in 0..6 {
                for c in 0..n {
                    let (jn, jjn) = (format!("J{}{}", row + 1, c + 1), format!("JJ{}{}", row + 1, c + 1));
                    assert!((out[&jn] - got[(row, c)]).abs() < 1e-9, "{what}: {jn}");
                    assert!((out[&jjn] - jj[(row, c)]).abs() < 1e-9, "{what}: {jjn}");
                }
            }
            for x in 0..3 {
                for y in 0..3 {
                    let name = format!("L{}{}", x + 1, y + 4);
                    assert!((out[&name] - shift[(x, y)]).abs() < 1e-9, "{what}: {name}");
                }
            }
            for (c, &k) in parts.columns.iter().enumerate() {
                let qp = &robot.frame(k as usize).unwrap().joint.as_ref().unwrap().qp;
                let a = &listing.assignments.iter().find(|a| a.name == format!("VQP{}", c + 1)).unwrap();
                assert_eq!(listing.graph.display(a.expr).to_string(), *qp, "{what}");
            }
            checked += 1;
        }
    }
    assert!(checked >= 50, "{checked}");
}

#[test]
fn rx90_jacobian_listing_names_and_op_counts() {
    let robot = rx90();
    let product_only = ["J1*", "J2*", "J3*", "J4*", "J5*", "J6*"];
    for (i, j) in [(0, 0), (0, 3), (0, 4), (3, 4)] {
        let p = jacobian_model(&robot, 6, i, j, &product_only, &ModelOptions::default());
        assert!(p.assignments.iter().all(|a| !a.name.starts_with("JJ")));
        println!("{i}J6 via {j}, L·J only: after: {}", p.after.to_string().replace('\n', "; "));
        let l = jacobian_model(&robot, 6, i, j, &["*"], &ModelOptions::default());
        println!("{i}J6 via {j}, all outputs: after: {}", l.after.to_string().replace('\n', "; "));
        if (i, j) == (3, 4) {
            println!("{}", l.listing());
        }
        assert!(l.assignments.iter().any(|a| a.name == "J11"));
        assert!(l.assignments.iter().any(|a| a.name == "JJ66"));
        assert!(l.assignments.iter().any(|a| a.name == "VQP6"));
    }
}

fn factor_values(g: &Graph, factors: &[(ExprId, u32)], values: &HashMap<String, f64>) -> Vec<f64> {
    let ids: Vec<ExprId> = factors.iter().map(|(e, _)| *e).collect();
    eval(g, &ids, values)
}

/// det(3J6 via 4) of the RX-90 = D3·RL4·C3·(D3·C2 − RL4·S23)·S5 up to sign and form.
#[test]
fn rx90_determinant_factors_into_the_singularities() {
    let robot = rx90();
    let options = ModelOptions::default();
    let mut g = Graph::new();
    let (det, f) = jacobian_determinant(&robot, &mut g, (6, 3, 4), &[], &[], &options);
    let product = f.to_expr(&mut g);
    println!("det 3J6,4 = {}", g.display(product));
    for (e, k) in &f.factors {
        println!("  factor^{k}: {}", g.display(*e));
    }
    assert!(f.count() >= 4, "{}", g.display(product));
    let names: Vec<String> = f.factors.iter().map(|(e, _)| g.display(*e).to_string()).collect();
    assert!(names.iter().any(|n| n == "D3") && names.iter().any(|n| n == "RL4"), "{names:?}");
    let parts = jacobian_matrix(&robot, &mut g, 6, 3, 4, &options);
    let mut rng = Rng(7);
    for _ in 0..10 {
        let values = symbol_values(&robot, &mut rng);
        let v = eval(&g, &[det, product], &values);
        let num = eval_matrix(&g, &parts.product, &values).determinant();
        assert!((v[0] - num).abs() < 1e-9 * num.abs().max(1.0), "{} {num}", v[0]);
        assert!((v[1] - num).abs() < 1e-9 * num.abs().max(1.0), "{} {num}", v[1]);
        // exactly zero at the singularities, non-zero elsewhere
        let fv = factor_values(&g, &f.factors, &values);
        assert!(fv.iter().all(|x| x.abs() > 1e-12));
        for (q, at) in [("t5", 0.0), ("t3", std::f64::consts::FRAC_PI_2)] {
            let mut s = values.clone();
            s.insert(q.into(), at);
            let fv = factor_values(&g, &f.factors, &s);
            assert!(fv.iter().any(|x| x.abs() < 1e-15), "{q} = {at}: {fv:?}");
        }
        // the wrist-centre singularity D3·C2 − RL4·S23 = 0: q2 = atan2(D3, RL4·...) with q3 = 0
        let mut s = values.clone();
        s.insert("t3".into(), 0.0);
        s.insert("t2".into(), (values["D3"] / values["RL4"]).atan());
        let fv = factor_values(&g, &f.factors, &s);
        assert!(fv.iter().any(|x| x.abs() < 1e-15), "elbow: {fv:?}");
    }
    // the listing: DET and the factors
    let l = determinant_model(&robot, 6, 3, 4, &[], &[], &["*"], &options);
    println!("{}", l.listing());
    let out = listing_values(&l, &symbol_values(&robot, &mut rng));
    assert!(out.contains_key("DET") && out.contains_key("DETF4"));
}

#[test]
fn non_square_determinant_is_that_of_the_gram_matrix() {
    let robot = rx90();
    let options = ModelOptions::default();
    let mut g = Graph::new();
    let parts = jacobian_matrix(&robot, &mut g, 6, 3, 4, &options);
    let mut rng = Rng(11);
    for (rows, cols) in [(vec![4usize, 5, 6], vec![]), (vec![], vec![6usize]), (vec![6], vec![1, 6])] {
        let (det, f) = jacobian_determinant(&robot, &mut g, (6, 3, 4), &rows, &cols, &options);
        let product = f.to_expr(&mut g);
        let sub = submatrix(&parts.jj, &rows, &cols);
        for _ in 0..5 {
            let values = symbol_values(&robot, &mut rng);
            let m = eval_matrix(&g, &sub, &values);
            let want = if m.nrows() < m.ncols() { &m * m.transpose() } else { m.transpose() * &m }.determinant();
            let v = eval(&g, &[det, product], &values);
            for x in v {
                assert!((x - want).abs() < 1e-9 * want.abs().max(1.0), "{rows:?} {cols:?}: {x} {want}");
            }
        }
    }
}

#[test]
fn inverses_invert() {
    let robot = rx90();
    let options = ModelOptions::default();
    let mut rng = Rng(5);
    type Case = (FrameId, FrameId, FrameId, Vec<usize>, Vec<usize>, InverseKind);
    let cases: [Case; 4] = [
        (6, 3, 4, vec![], vec![], InverseKind::BlockTriangular),
        (6, 3, 4, vec![4, 5, 6], vec![4, 5, 6], InverseKind::Symbolic),
        (6, 0, 6, vec![1, 2, 3], vec![1, 2, 3], InverseKind::Symbolic),
        (6, 0, 0, vec![], vec![], InverseKind::Numeric),
    ];
    for (r, i, j, rows, cols, kind) in cases {
        assert_eq!(inverse_kind(&robot, r, i, j, &rows, &cols, &options), kind, "{i}J{r} via {j}");
        let l = inverse_model(&robot, r, i, j, &rows, &cols, &["*"], &options);
        let mut g = Graph::new();
        let parts = jacobian_matrix(&robot, &mut g, r, i, j, &options);
        let sub = submatrix(&parts.jj, &rows, &cols);
        let n = sub.len();
        for _ in 0..5 {
            let values = symbol_values(&robot, &mut rng);
            let m = eval_matrix(&g, &sub, &values);
            let out = listing_values(&l, &values);
            // the numeric route inverts by the listing's generated LU solve
            assert_eq!(l.solve.is_some(), kind == InverseKind::Numeric);
            assert!(out.keys().all(|k| k.starts_with("JI")));
            assert_eq!(out.len(), n * n);
            let mut inv = DMatrix::zeros(n, n);
            for a in 0..n {
                for b in 0..n {
                    inv[(a, b)] = out[&format!("JI{}{}", a + 1, b + 1)];
                }
            }
            close(&(inv * &m), &DMatrix::identity(n, n), 1e-9, &format!("{i}J{r} via {j} {rows:?} {cols:?}"));
        }
    }
}

/// The kinds of the symbols the assignments of `l` read.
fn kinds_read(l: &ModelListing) -> Vec<SymbolKind> {
    let mut stack: Vec<ExprId> = l.assignments.iter().map(|a| a.expr).collect();
    let mut seen = std::collections::HashSet::new();
    let mut kinds = Vec::new();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        match l.graph.node(e) {
            Node::Sym(s) => kinds.push(l.graph.symbol_info(*s).kind),
            _ => stack.extend(l.graph.children(e)),
        }
    }
    kinds
}

/// `jac` without named outputs ([`DEFAULT_OUTPUTS`]) is L, JJ and J and reads no joint velocity;
/// with `VQP*` (or `*`) the VQPk are there and read the QPj; the entries are the same numbers.
#[test]
fn the_joint_velocities_are_read_only_when_vqp_is_asked_for() {
    let robot = rx90();
    let options = ModelOptions::default();
    let patterns: Vec<&str> = DEFAULT_OUTPUTS.split(',').collect();
    let plain = jacobian_model(&robot, 6, 0, 0, &patterns, &options);
    let names = plain.output_names();
    assert_eq!(names.len(), 9 + 36 + 36, "{names:?}");
    assert!(names.iter().all(|n| !n.starts_with("VQP")), "{names:?}");
    assert!(!kinds_read(&plain).contains(&SymbolKind::VELOCITY));
    for select in [&["VQP*"][..], &["*"][..]] {
        let with = jacobian_model(&robot, 6, 0, 0, select, &options);
        assert!(with.output_names().contains(&"VQP6".to_string()), "{select:?}");
        assert!(kinds_read(&with).contains(&SymbolKind::VELOCITY), "{select:?}");
    }
    let all = jacobian_model(&robot, 6, 0, 0, &["*"], &options);
    let mut values: HashMap<String, f64> = (1..=6).map(|k| (format!("t{k}"), 0.3 * k as f64 - 0.7)).collect();
    values.extend((1..=6).map(|k| (format!("QP{k}"), 0.1 * k as f64)));
    let (a, b) = (listing_values(&plain, &values), listing_values(&all, &values));
    for n in &names {
        assert_eq!(a[n], b[n], "{n}");
    }
}
