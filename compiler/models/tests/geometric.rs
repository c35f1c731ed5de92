//! Numeric verification of the geometric models: the Pinocchio reference data of
//! `tests/fixtures/pinocchio`, and, for every std and example robot, the expanded form, the fast
//! form and an independent nalgebra product of the elementary transforms.

mod common;

use common::*;

use std::collections::HashMap;

use nalgebra::Matrix4;
use robotc_ir::Robot;
use robotc_models::geometric::{
    self, FrameId, Mat4, WORLD, fast_geometric_model, transform_between, transformation_matrix, u_matrices,
};
use robotc_models::{AngleSums, ModelListing, ModelOptions};
use robotc_symbolic::{Graph, evaluate};

fn eval_mat(g: &Graph, m: &Mat4, values: &HashMap<String, f64>) -> Matrix4<f64> {
    let ids: Vec<_> = m.m.iter().flatten().copied().collect();
    let v = evaluate(g, &ids, &|s| values.get(&g.symbol_info(s).name).copied()).unwrap();
    let mut out = Matrix4::identity();
    for r in 0..3 {
        for s in 0..4 {
            out[(r, s)] = v[r * 4 + s];
        }
    }
    out
}

fn listing_values(l: &ModelListing, values: &HashMap<String, f64>) -> HashMap<String, f64> {
    l.run(&|s| values.get(&l.graph.symbol_info(s).name).copied()).unwrap().into_iter().collect()
}

fn mat_from_named(named: &HashMap<String, f64>, name: &str) -> Matrix4<f64> {
    let mut out = Matrix4::identity();
    for r in 0..3 {
        for s in 0..4 {
            out[(r, s)] = named[&format!("{name}{}{}", r + 1, s + 1)];
        }
    }
    out
}

fn plain_z(robot: &Robot, values: &HashMap<String, f64>) -> Matrix4<f64> {
    let lookup = |s: &str| values.get(s).copied();
    let mut z = Matrix4::identity();
    for r in 0..3 {
        for s in 0..4 {
            z[(r, s)] = robot.base.z[r][s].eval(&lookup).unwrap();
        }
    }
    z
}

fn assert_close(a: &Matrix4<f64>, b: &Matrix4<f64>, tol: f64, what: &str) {
    let err = (a - b).abs().max();
    assert!(err <= tol, "{what}: error {err:e}\n{a}\n{b}");
}

fn reference_check(robot_file: &str, reference: &str) -> usize {
    let robot = robots_of(&workspace().join(robot_file)).remove(0);
    let data = pinocchio_data(reference);
    let mut g = Graph::new();
    let n = robot.n_links();
    let mats: Vec<Mat4> = (1..=n).map(|j| transform_between(&robot, &mut g, 0, j as FrameId)).collect();
    let base = symbol_values(&robot, &mut Rng(1));
    let mut checked = 0;
    for case in data["cases"].as_array().unwrap() {
        let q: Vec<f64> = case["q"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(q.len(), n);
        let mut values = base.clone();
        for (j, qj) in q.iter().enumerate() {
            values.insert(robot.frames[j].joint.as_ref().unwrap().q.clone(), *qj);
        }
        for (j, m) in mats.iter().enumerate() {
            let got = eval_mat(&g, m, &values);
            let rows = case["transforms"][format!("0T{}", j + 1)].as_array().unwrap();
            let mut want = Matrix4::zeros();
            for (r, row) in rows.iter().enumerate() {
                for (s, v) in row.as_array().unwrap().iter().enumerate() {
                    want[(r, s)] = v.as_f64().unwrap();
                }
            }
            assert_close(&got, &want, 1e-12, &format!("{robot_file} 0T{}", j + 1));
            checked += 1;
        }
    }
    checked
}

#[test]
fn rx90_matches_the_reference_transforms() {
    assert_eq!(reference_check("std/robots/rx90.symo", "rx90_reference.json"), 30);
}

#[test]
fn tree3_matches_the_reference_transforms() {
    assert_eq!(reference_check("examples/tree3.symo", "tree3_reference.json"), 15);
}

#[test]
fn expanded_fast_and_plain_forms_agree_on_every_robot() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let robots = all_robots();
    // closed loops (cut and closure frames), trees and fixed frames are all covered
    assert!(robots.iter().any(|(_, r)| !r.loops.is_empty()));
    assert!(robots.iter().any(|(_, r)| r.structure == robotc_ir::Structure::Tree));
    assert!(robots.iter().any(|(_, r)| r.frames.iter().any(|f| f.sigma == robotc_ir::Sigma::Fixed)));
    assert!(robots.iter().any(|(_, r)| r.frames.iter().any(|f| f.sigma == robotc_ir::Sigma::Prismatic)));
    assert!(robots.iter().any(|(_, r)| r.frames.iter().any(|f| !f.gamma.is_zero() || !f.b.is_zero())));
    for (file, robot) in &robots {
        let nf = robot.n_frames() as FrameId;
        let mut pairs: Vec<(FrameId, FrameId)> = (1..=nf).map(|j| (0, j)).collect();
        pairs.push((WORLD, nf));
        let forms = [AngleSums::Contracted, AngleSums::Expanded].map(|angle_sums| {
            let options = ModelOptions { angle_sums };
            (
                transformation_matrix(robot, &pairs, &["*"], &options),
                fast_geometric_model(robot, &pairs, &["*"], &options),
            )
        });
        // the expanded form has no intermediates but Sj, Cj (S23, C23 when contracted)
        for (trm, _) in &forms {
            for a in &trm.assignments[..trm.intermediates] {
                assert!(a.name.starts_with('S') || a.name.starts_with('C'), "{file}: {}", a.name);
            }
        }
        let mut g = Graph::new();
        let plain: Vec<Mat4> = pairs.iter().map(|&(i, j)| transform_between(robot, &mut g, i, j)).collect();
        for (trm, fgm) in &forms {
            let values = symbol_values(robot, &mut rng);
            let e = listing_values(trm, &values);
            let f = listing_values(fgm, &values);
            let z = plain_z(robot, &values);
            for (k, &(i, j)) in pairs.iter().enumerate() {
                let name = geometric::matrix_name(i, j);
                let mut want = plain_0tj(robot, j as usize, &values);
                if i == WORLD {
                    want = z * want;
                }
                let what = format!("{file} {}: {name}", robot.name);
                assert_close(&mat_from_named(&e, &name), &want, 1e-12, &format!("{what} expanded"));
                assert_close(&mat_from_named(&f, &name), &want, 1e-12, &format!("{what} fast"));
                assert_close(&eval_mat(&g, &plain[k], &values), &want, 1e-12, &format!("{what} iTj"));
            }
        }
    }
}

#[test]
fn inverse_pairs_give_the_identity() {
    let mut rng = Rng(42);
    let mut count = 0;
    for (file, robot) in all_robots() {
        let nf = robot.n_frames() as i64;
        let mut g = Graph::new();
        let values = symbol_values(&robot, &mut rng);
        for _ in 0..12 {
            let i = -1 + (rng.next() * (nf + 2) as f64) as i64;
            let j = -1 + (rng.next() * (nf + 2) as f64) as i64;
            let (i, j) = (i.min(nf), j.min(nf));
            let a = {
                let m = transform_between(&robot, &mut g, i, j);
                eval_mat(&g, &m, &values)
            };
            let b = {
                let m = transform_between(&robot, &mut g, j, i);
                eval_mat(&g, &m, &values)
            };
            assert_close(&(a * b), &Matrix4::identity(), 1e-12, &format!("{file}: {i}T{j} {j}T{i}"));
            // and against the plain products through the base
            let to = |x: i64| match x {
                WORLD => Matrix4::identity(),
                _ => plain_z(&robot, &values) * plain_0tj(&robot, x as usize, &values),
            };
            let want = to(i).try_inverse().unwrap() * to(j);
            assert_close(&a, &want, 1e-11, &format!("{file}: {i}T{j} vs plain"));
            count += 1;
        }
    }
    assert!(count > 100);
}

#[test]
fn elementary_transform_and_closed_form_inverse() {
    for (file, robot) in all_robots() {
        let mut g = Graph::new();
        let values = symbol_values(&robot, &mut Rng(7));
        for j in 0..=robot.n_frames() as FrameId {
            let t = {
                let m = geometric::transform(&robot, &mut g, j);
                eval_mat(&g, &m, &values)
            };
            let inv = {
                let m = geometric::inverse_transform(&robot, &mut g, j);
                eval_mat(&g, &m, &values)
            };
            if j > 0 {
                assert_close(&t, &elementary(&robot, j as usize, &values), 1e-14, &format!("{file} (1.3) {j}"));
            }
            assert_close(&(t * inv), &Matrix4::identity(), 1e-13, &format!("{file} (1.4) {j}"));
        }
    }
}

#[test]
fn u_matrices_of_paul_method() {
    for (file, robot) in all_robots() {
        let mut g = Graph::new();
        let terminal = robot.n_links() as FrameId;
        if terminal == 0 {
            continue;
        }
        let sums = if terminal % 2 == 0 { AngleSums::Contracted } else { AngleSums::Expanded };
        let u = u_matrices(&robot, &mut g, terminal, sums);
        let m = u.chain.len() - 1;
        assert_eq!(u.forward.len(), m);
        let mut values = symbol_values(&robot, &mut Rng(3));
        let t0m = eval_mat(&g, &u.forward[0], &values);
        for (r, row) in
            [["SX", "NX", "AX", "PX"], ["SY", "NY", "AY", "PY"], ["SZ", "NZ", "AZ", "PZ"]].iter().enumerate()
        {
            for (s, n) in row.iter().enumerate() {
                values.insert(n.to_string(), t0m[(r, s)]);
            }
        }
        for k in 0..m {
            let fwd = eval_mat(&g, &u.forward[k], &values);
            let want = {
                let m = transform_between(&robot, &mut g, u.chain[k], terminal);
                eval_mat(&g, &m, &values)
            };
            assert_close(&fwd, &want, 1e-12, &format!("{file} forward U{k}"));
            assert_close(
                &eval_mat(&g, &u.forward_desired[k], &values),
                &want,
                1e-12,
                &format!("{file} U{k} [s n a P]"),
            );
            let bwd = eval_mat(&g, &u.backward[k], &values);
            let want = {
                let m = transform_between(&robot, &mut g, 0, u.chain[m - k]);
                eval_mat(&g, &m, &values)
            };
            assert_close(&bwd, &want, 1e-12, &format!("{file} backward U{k}"));
            assert_close(&eval_mat(&g, &u.backward_desired[k], &values), &want, 1e-12, &format!("{file} bU{k}"));
        }
    }
}

#[test]
fn rx90_fast_geometric_model_names_and_op_count() {
    let robot = robots_of(&workspace().join("std/robots/rx90.symo")).remove(0);
    let fgm = fast_geometric_model(&robot, &[(0, 6)], &["*"], &ModelOptions::default());
    let listing = fgm.listing();
    println!("{listing}");
    println!("before:\n{}\nafter:\n{}", fgm.before, fgm.after);
    // computed from the end: 5T6 first
    assert!(listing.starts_with("S6 = sin(t6)\nC6 = cos(t6)\n"), "{listing}");
    for n in ["S1 = sin(t1)", "C1 = cos(t1)", "T0T611 = ", "T0T634 = "] {
        assert!(listing.contains(n), "{n} in\n{listing}");
    }
    assert!(
        listing.lines().any(|l| l.starts_with("T1T6") || l.starts_with("T2T6") || l.starts_with("T3T6")),
        "{listing}"
    );
    // joints 2 and 3 are parallel (α3 = 0): the customized form writes C23, S23
    assert!(listing.contains("C23 = cos(") && listing.contains("S23 = sin("), "{listing}");
    // the figures of this implementation (a regression guard, not SYMORO+'s own figures)
    assert_eq!(fgm.after.to_string(), "Number of operations : 19 '+' or '-', 44 '*' or '/'\nFunctions : 6 sin, 6 cos");
    assert!(fgm.after.add < fgm.before.add && fgm.after.mul < fgm.before.mul);
    // expanded angle sums: the products of each joint's sine and cosine, and more operations
    let expanded = ModelOptions { angle_sums: AngleSums::Expanded };
    let plain = fast_geometric_model(&robot, &[(0, 6)], &["*"], &expanded);
    assert!(!plain.listing().contains("C23"), "{}", plain.listing());
    assert_eq!(
        plain.after.to_string(),
        "Number of operations : 25 '+' or '-', 58 '*' or '/'\nFunctions : 6 sin, 6 cos"
    );
    // every intermediate is Sj, Cj, a partial product TxT6rs or a shared Xk
    for a in &fgm.assignments[..fgm.intermediates] {
        let n = &a.name;
        let ok = n.starts_with('S')
            || n.starts_with('C')
            || n.starts_with('X')
            || (n.starts_with('T') && n[..n.len() - 2].ends_with("T6"));
        assert!(ok, "{n}");
    }
    let trm = transformation_matrix(&robot, &[(0, 6)], &["*"], &ModelOptions::default());
    println!("{}", trm.listing());
    println!("trm after:\n{}", trm.after);
}

#[test]
fn world_frame_names() {
    assert_eq!(geometric::matrix_name(WORLD, 6), "Tm1T6");
    assert_eq!(geometric::matrix_name(0, 6), "T0T6");
    let robot = robots_of(&workspace().join("std/robots/rx90.symo")).remove(0);
    let fgm = fast_geometric_model(&robot, &[(WORLD, 6), (6, 0)], &["*"], &ModelOptions::default());
    let names: Vec<&str> = fgm.outputs.iter().map(|(n, _)| n.as_str()).collect();
    assert!(names.contains(&"Tm1T611") && names.contains(&"T6T034"), "{names:?}");
}
