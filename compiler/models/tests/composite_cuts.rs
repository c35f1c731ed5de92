//! Loops cut at a composite joint (guide 2.6, remark 1): an R-U-S-R four-bar cut at its
//! spherical joint, an R-S-U-R one cut at its universal joint and an R-S-C-R one cut at its
//! cylindrical joint (`tests/fixtures/*_cut.symo`). All the element variables of the cut joint are in q̇c; the
//! solver closes the loops, Wp has rank p, q̇p = W q̇a keeps the loop closed to first order,
//! and Wc q̇c (the second block row of (2.36)) gives the rates of the cut variables.

mod common;

use common::{loop_matrix as matrix, run_generic as run, wrap};

use std::collections::HashMap;
use std::f64::consts::PI;

use nalgebra::DMatrix;
use robotc_ir::{FrameRole, Robot};
use robotc_models::ModelOptions;
use robotc_models::loops::{self, LoopSystem, Rng, VarKind};

fn rusr() -> Robot {
    common::robot("compiler/models/tests/fixtures/rusr_spherical_cut.symo")
}

fn rsur() -> Robot {
    common::robot("compiler/models/tests/fixtures/rsur_universal_cut.symo")
}

fn rscr() -> Robot {
    common::robot("compiler/models/tests/fixtures/rscr_cylindrical_cut.symo")
}

/// Closed configurations from active values drawn around random closed ones, away from the
/// singular configurations.
fn closed_configurations(robot: &Robot, count: usize, seed: u64) -> Vec<HashMap<String, f64>> {
    let sys = LoopSystem::new(robot, &HashMap::new());
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let x = sys.random_closed(&mut rng).expect("the loop closes");
        let j = sys.twist_jacobian(&x);
        let pc: Vec<usize> = (0..sys.vars.len()).filter(|&k| sys.vars[k].kind != VarKind::Active).collect();
        let m = DMatrix::from_fn(j.nrows(), pc.len(), |r, c| j[(r, pc[c])]);
        if m.svd(false, false).singular_values.min() < 0.1 {
            continue;
        }
        let mut active = HashMap::new();
        let mut start = HashMap::new();
        for (v, &q) in sys.vars.iter().zip(&x) {
            if v.kind == VarKind::Active {
                active.insert(v.name.clone(), q + rng.sym(0.05));
            } else {
                start.insert(v.name.clone(), q);
            }
        }
        out.push(loops::close_loops(robot, &active, &start).expect("closes"));
    }
    out
}

/// (robot, elements of the cut (frame numbers), cut frame k, passive, cut, c_rows)
type CutCase = (Robot, Vec<usize>, usize, Vec<&'static str>, Vec<&'static str>, Vec<usize>);

#[test]
fn composite_cuts_expand_into_tree_elements_and_the_cut_frame() {
    let cases: [CutCase; 3] = [
        (rusr(), vec![6, 7], 8, vec!["t2", "t3", "t4"], vec!["t6", "t7", "t8"], vec![3, 4, 5]),
        (rsur(), vec![6], 7, vec!["t2", "t3", "t4", "t5"], vec!["t6", "t7"], vec![4, 5]),
        (rscr(), vec![6], 7, vec!["t2", "t3", "t4", "t5"], vec!["r6", "t7"], vec![2, 5]),
    ];
    for (r, elements, k, passive, cut, c_rows) in cases {
        let lp = &r.loops[0];
        assert_eq!(lp.cut_elements, elements, "{}", r.name);
        assert_eq!((lp.cut, lp.closure, lp.i), (k, k + 1, k - 1), "{}", r.name);
        for &e in &elements {
            let f = &r.frames[e - 1];
            assert_eq!(f.role, FrameRole::Tree, "{}", f.name);
            assert!(!f.mu, "{}: the elements of a cut joint are passive", f.name);
            assert!(r.links[e - 1].massless, "{}: a virtual link", f.name);
        }
        assert_eq!(r.frames[k - 1].role, FrameRole::Cut { loop_index: 0 });
        assert_eq!(r.frames[k - 1].ant, k - 1);
        let layout = loops::kinematic_layout(&r);
        assert_eq!(layout.active, vec!["t1"], "{}", r.name);
        assert_eq!(layout.passive, passive, "{}", r.name);
        assert_eq!(layout.cut, cut, "{}", r.name);
        assert_eq!(layout.c_rows, c_rows.iter().map(|&c| (0, c)).collect::<Vec<_>>(), "{}", r.name);
        assert_eq!(layout.rows.len(), passive.len(), "{}: {layout:?}", r.name);
    }
}

#[test]
fn composite_cuts_close_and_raise_no_loop_problem() {
    for r in [rusr(), rsur(), rscr()] {
        assert_eq!(loops::loop_diagnostics(&r), vec![], "{}", r.name);
        let sys = LoopSystem::new(&r, &HashMap::new());
        let mut rng = Rng::new(17);
        let mut closed = 0;
        for _ in 0..20 {
            let active: HashMap<String, f64> = [("t1".to_string(), rng.sym(PI))].into();
            let Ok(q) = loops::close_loops(&r, &active, &HashMap::new()) else { continue };
            let x: Vec<f64> = sys.vars.iter().map(|v| q[&v.name]).collect();
            assert!(sys.loop_residuals(&x)[0] < 1e-10, "{}", r.name);
            closed += 1;
        }
        // the crank turns fully (the output crank reaches the coupler at every angle)
        assert_eq!(closed, 20, "{}", r.name);
        let cgel = loops::constraint_model(&r, &["*"], &ModelOptions::default());
        for q in closed_configurations(&r, 3, 8) {
            for (name, v) in run(&cgel, &q) {
                assert!(v.abs() < 1e-9, "{}: {name} = {v}", r.name);
            }
        }
    }
}

#[test]
fn composite_cuts_velocity_constraints() {
    let options = ModelOptions::default();
    for r in [rusr(), rsur(), rscr()] {
        let layout = loops::kinematic_layout(&r);
        let (n, p, c) = (layout.active.len(), layout.passive.len(), layout.cut.len());
        let ckel = loops::kinematic_constraints_model(&r, &["*"], &options);
        let ickel = loops::loop_resolution_model(&r, &["*"], &options);
        let sys = LoopSystem::new(&r, &HashMap::new());
        let mut rng = Rng::new(99);
        for q in closed_configurations(&r, 5, 21) {
            let k = run(&ckel, &q);
            let (wa, wp) = (matrix(&k, "WA", p, n), matrix(&k, "WP", p, p));
            let (wac, wpc, wc) = (matrix(&k, "WAC", c, n), matrix(&k, "WPC", c, p), matrix(&k, "WC", c, c));
            let rank =
                |m: &DMatrix<f64>| m.clone().svd(false, false).singular_values.iter().filter(|&&s| s > 1e-8).count();
            assert_eq!(rank(&wp), p, "{}: rank Wp", r.name);
            assert_eq!(rank(&wc), c, "{}: Wc invertible", r.name);
            let w = loops::numeric_resolution(&wa, &wp).expect("Wp invertible");
            if let Some(ickel) = &ickel {
                let ws = matrix(&run(ickel, &q), "W", p, n);
                assert!((&ws - &w).abs().max() < 1e-9, "{}: {ws} vs {w}", r.name);
            }
            let qa = DMatrix::from_fn(n, 1, |_, _| rng.sym(1.0));
            let qp = &w * &qa;
            let qc = -(wc.clone().lu().solve(&(&wac * &qa + &wpc * &qp)).unwrap());
            let rate: HashMap<&str, f64> = layout
                .active
                .iter()
                .zip(qa.iter())
                .chain(layout.passive.iter().zip(qp.iter()))
                .chain(layout.cut.iter().zip(qc.iter()))
                .map(|(n, v)| (n.as_str(), *v))
                .collect();
            // first-order closure along (q̇a, q̇p, q̇c)
            let at = |h: f64| {
                let x: Vec<f64> = sys.vars.iter().map(|v| q[&v.name] + h * rate[v.name.as_str()]).collect();
                sys.loop_residuals(&x).into_iter().fold(0.0_f64, f64::max)
            };
            let (r1, r2) = (at(1e-3), at(5e-4));
            assert!(r1 < 1e-4, "{}: residual {r1} after a step of 1e-3", r.name);
            let ratio = r1 / r2.max(1e-300);
            assert!(ratio > 3.0 && ratio < 5.0, "{}: O(h²) expected, ratio {ratio} ({r1})", r.name);
            // central differences of the closed motion qa + t·q̇a: the passive rates are W q̇a,
            // the cut ones Wc⁻¹(−Wac q̇a − Wpc q̇p)
            let h = 1e-5;
            let closed_at = |t: f64| {
                let active: HashMap<String, f64> =
                    layout.active.iter().zip(qa.iter()).map(|(a, v)| (a.clone(), q[a] + t * v)).collect();
                let start: HashMap<String, f64> = layout
                    .passive
                    .iter()
                    .chain(&layout.cut)
                    .map(|a| (a.clone(), q[a] + t * rate[a.as_str()]))
                    .collect();
                loops::close_loops(&r, &active, &start).unwrap()
            };
            let (plus, minus) = (closed_at(h), closed_at(-h));
            for name in layout.passive.iter().chain(&layout.cut) {
                let fd = wrap(plus[name] - minus[name]) / (2.0 * h);
                let want = rate[name.as_str()];
                assert!((fd - want).abs() < 1e-5 * (1.0 + want.abs()), "{}: rate of {name}: {want} vs {fd}", r.name);
            }
        }
    }
}

/// (2.40) with a composite cut: with q̈a = 0, [Wp 0; Wpc Wc] (q̈p, q̈c) = −(Psi, Phi) gives the
/// second derivatives of the passive and cut variables along qa + t·q̇a (second differences of
/// the closure solver).
#[test]
fn composite_cuts_accelerations_match_second_differences() {
    for r in [rusr(), rsur(), rscr()] {
        let configurations = closed_configurations(&r, 3, 31);
        common::check_accelerations_by_second_differences(&r, configurations);
    }
}
