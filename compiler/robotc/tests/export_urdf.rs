//! `robotc export urdf` checked against Pinocchio: for every tree of `std/robots`, with random
//! physical values for its symbols, the URDF read by `pinocchio.buildModelFromUrdf` gives the
//! numbers of `robotc eval` on the `.symo` at random states: inverse dynamics (rnea vs `dyn`),
//! the inertia matrix (crba vs `inm`), the direct dynamics (aba vs `ddm`), the pose of every
//! link (`framesForwardKinematics` vs `fgm` from the world), and FV, FS as the joints' damping
//! and friction. Also the errors: symbols without values, M = 0 with first moments.

#[path = "common/urdf.rs"]
mod urdf;

use std::path::{Path, PathBuf};

use robotc_ir::{Expr, FrameRole, Robot, Structure};
use serde_json::{Value, json};
use urdf::{close, eval, ok, pinocchio, random_values, repo, robotc, robots, temp_dir};

/// One robot at one random state: the worst relative difference.
fn check(file: &str, robot: &Robot, seed: u64, dir: &Path, dynamics: bool) -> f64 {
    let mut rng = robots::Rng(seed);
    let values = random_values(robot, &mut rng);
    let values_path = dir.join(format!("{}-{seed}.json", robot.name));
    std::fs::write(&values_path, serde_json::to_string(&values).unwrap()).unwrap();
    let urdf = dir.join(format!("{}-{seed}.urdf", robot.name));
    let v = values_path.to_str().unwrap();
    ok(robotc(&["export", "urdf", file, "--values", v, "-o", urdf.to_str().unwrap()]));

    let tree: Vec<_> = robot.frames.iter().filter(|f| f.role == FrameRole::Tree).collect();
    let joints: Vec<_> = tree.iter().filter(|f| f.joint.is_some()).collect();
    let without = ["--without", "friction,rotor-inertia,wrench"];
    let dyn_ = eval(file, "dyn", &values_path, &without);
    let inm = eval(file, "inm", &values_path, &without);
    let ddm = eval(file, "ddm", &values_path, &without);
    let pairs: Vec<String> = tree.iter().map(|f| format!("world:{}", f.j)).collect();
    let fgm = eval(file, "fgm", &values_path, &[&format!("--frames={}", pairs.join(","))]);

    let by_name = |pick: &dyn Fn(&robotc_ir::JointVar, usize) -> String| -> Value {
        joints.iter().map(|f| (f.name.clone(), json!(values[&pick(f.joint.as_ref().unwrap(), f.j)]))).collect()
    };
    let g: Vec<f64> = robot.gravity.iter().map(|e| e.eval(&|s| values.get(s).copied()).unwrap()).collect();
    let request = json!({
        "urdf": urdf,
        "root": "base_link",
        "gravity": g,
        "q": by_name(&|v, _| v.q.clone()),
        "v": by_name(&|v, _| v.qp.clone()),
        "a": by_name(&|v, _| v.qdp.clone()),
        "tau": by_name(&|_, j| format!("GAM{j}")),
        "links": tree.iter().map(|f| f.name.clone()).collect::<Vec<_>>(),
    });
    let p = pinocchio(&request);
    let mut worst: f64 = 0.0;
    let name = &robot.name;
    for f in &tree {
        for r in 0..3 {
            for c in 0..4 {
                let what = format!("{name} pose of {} [{r}][{c}]", f.name);
                let mine = fgm[&format!("Tm1T{}{}{}", f.j, r + 1, c + 1)];
                worst = worst.max(close(&what, mine, &p["poses"][&f.name][r][c]));
            }
        }
    }
    for f in joints.iter().filter(|_| dynamics) {
        let n = &f.name;
        worst = worst.max(close(&format!("{name} rnea {n}"), dyn_[&format!("GAM{}", f.j)], &p["rnea"][n]));
        worst = worst.max(close(&format!("{name} aba {n}"), ddm[&format!("QDP{}", f.j)], &p["aba"][n]));
        for g in &joints {
            let (i, k) = (f.j.max(g.j), f.j.min(g.j));
            worst = worst.max(close(
                &format!("{name} crba {n} {}", g.name),
                inm[&format!("A{i}{k}")],
                &p["crba"][n][&g.name],
            ));
        }
        // the limits given (a position limit only when both sides are: URDF has no one-sided one)
        let own = robotc_ir::param_values(&robot.params);
        let limit = |e: &Option<Expr>| {
            e.as_ref().map(|e| e.eval(&|s| values.get(s).or(own.get(s)).copied()).expect("a numeric limit"))
        };
        let l = &f.limits;
        let [lower, upper, velocity, effort] = [&l.lower, &l.upper, &l.velocity, &l.effort].map(limit);
        let both = lower.is_some() && upper.is_some();
        for (k, value) in [lower.filter(|_| both), upper.filter(|_| both), velocity, effort].into_iter().enumerate() {
            if let Some(value) = value {
                let what = format!("{name} {} limit of {n}", robotc_ir::JointLimits::NAMES[k]);
                worst = worst.max(close(&what, value, &p["limits"][n][k]));
            }
        }
        let link = &robot.links[f.j - 1];
        for (e, key) in [(&link.fv, "damping"), (&link.fs, "friction")] {
            let expected = e.eval(&|s| values.get(s).copied()).unwrap_or(0.0);
            worst = worst.max(close(&format!("{name} {key} {n}"), expected, &p[key][n]));
        }
    }
    worst
}

/// The trees of a directory of the repository checked at `seeds` random states each: their
/// names with the worst relative difference.
fn check_dir(dir: &str, seeds: u64) -> Vec<String> {
    let temp = temp_dir(&dir.replace('/', "-"));
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "symo"))
        .collect();
    files.sort();
    let mut checked = Vec::new();
    for path in files {
        let file = path.strip_prefix(repo()).unwrap().to_str().unwrap().to_string();
        for robot in robots::robots_of(&path) {
            // URDF holds no loops, and no joint stiffness (the export warns of both)
            if robot.structure == Structure::Closed || robot.frames.iter().any(|f| f.stiffness.is_some()) {
                continue;
            }
            let worst = (1..=seeds).map(|seed| check(&file, &robot, seed * 7919, &temp, true)).fold(0.0, f64::max);
            checked.push(format!("{} {worst:.1e}", robot.name));
        }
    }
    eprintln!("{dir}: worst relative differences: {}", checked.join(", "));
    checked
}

#[test]
#[cfg_attr(not(have_python3), ignore = "needs python3 (with pinocchio) on PATH")]
fn std_trees_through_urdf_give_pinocchio_the_numbers_of_eval() {
    let checked = check_dir("std/robots", 3);
    // akr3000 and sr400 are closed loops, highspeed2axis has elastic joints
    assert_eq!(checked.len(), 7, "the std trees: {checked:?}");
}

/// The examples: composite joints, tool frames, the base placement Z through a `world` link.
#[test]
#[cfg_attr(not(have_python3), ignore = "needs python3 (with pinocchio) on PATH")]
fn example_trees_through_urdf_give_pinocchio_the_numbers_of_eval() {
    let checked = check_dir("examples", 1);
    assert_eq!(checked.len(), 4, "the example trees: {checked:?}");
}

/// The fixture of the shapes an export must get right (`fixtures/urdf_export.symo`): base
/// placement, offsets, an axis against z, γ and b, origins at pitch ±π/2, fixed frames.
#[test]
#[cfg_attr(not(have_python3), ignore = "needs python3 (with pinocchio) on PATH")]
fn the_shapes_fixture_through_urdf_gives_pinocchio_the_numbers_of_eval() {
    let file = "compiler/robotc/tests/fixtures/urdf_export.symo";
    let robot = robots::robots_of(&repo().join(file)).remove(0);
    let dir = temp_dir("shapes");
    let worst = (1..=3).map(|seed| check(file, &robot, seed * 104_729, &dir, true)).fold(0.0, f64::max);
    eprintln!("UrdfShapes: worst relative difference {worst:.1e}");
    let urdf = std::fs::read_to_string(dir.join(format!("{}-{}.urdf", robot.name, 104_729))).unwrap();
    for expected in ["<link name=\"world\"/>", "type=\"fixed\""] {
        assert!(urdf.contains(expected), "{expected} in\n{urdf}");
    }
}

/// A variable against z (`theta = 0.4 - t2`, `r = 0.2 m - r3`): the URDF axis is 0 0 -1 and the
/// poses are Pinocchio's. Not the dynamics: robotc's dynamic models take q̇ along +z whatever the
/// sign of q in θ or r (the export is right: the robot written with `theta = t2 + 0.4` gives
/// Pinocchio's torques at −q).
#[test]
#[cfg_attr(not(have_python3), ignore = "needs python3 (with pinocchio) on PATH")]
fn a_variable_against_z_is_an_axis_against_z() {
    let file = "compiler/robotc/tests/fixtures/urdf_export_reversed.symo";
    let robot = robots::robots_of(&repo().join(file)).remove(0);
    let dir = temp_dir("reversed");
    let worst = (1..=3).map(|seed| check(file, &robot, seed * 104_729, &dir, false)).fold(0.0, f64::max);
    eprintln!("UrdfReversed: worst relative difference of the poses {worst:.1e}");
    let urdf = std::fs::read_to_string(dir.join(format!("{}-{}.urdf", robot.name, 104_729))).unwrap();
    assert_eq!(urdf.matches("<axis xyz=\"0 0 -1\"/>").count(), 2, "{urdf}");
}

/// A run of `robotc export urdf` and what it must say.
struct Case {
    file: &'static str,
    /// Changes to the random values of every symbol (`None`: no `--values` at all).
    values: Option<&'static [(&'static str, f64)]>,
    success: bool,
    /// In the standard error, in order.
    stderr: &'static [&'static str],
    /// In the URDF.
    urdf: &'static [&'static str],
}

const CASES: &[Case] = &[
    Case {
        file: "std/robots/rx90.symo",
        values: None,
        success: false,
        stderr: &["URDF holds numbers only: no value for 78 symbol(s): XX1, XY1,", "FS6", "help: give their values"],
        urdf: &[],
    },
    Case {
        file: "std/robots/rx90.symo",
        values: Some(&[("M2", 0.0)]),
        success: false,
        stderr: &["link `j2` has M = 0 and first moments", "help: give the link its mass M"],
        urdf: &[],
    },
    Case {
        file: "std/robots/rx90.symo",
        values: Some(&[("IA3", 0.5)]),
        success: true,
        stderr: &["warning: link `j3` has a rotor inertia IA = 0.5: URDF has no place for it"],
        urdf: &["<!-- rotor inertia IA = 0.5 kg*m^2: URDF has no place for it -->"],
    },
    Case {
        file: "std/robots/sr400.symo",
        values: Some(&[]),
        success: true,
        stderr: &[
            "URDF has no closed loops: the cut joints `j9` and the closure frames `parallelogram.closure` of the loops `parallelogram` are left out",
        ],
        urdf: &["<link name=\"j8\">"],
    },
    Case {
        file: "std/robots/highspeed2axis.symo",
        values: Some(&[]),
        success: true,
        stderr: &["joint `j1` is elastic (stiffness K1): URDF has no joint stiffness"],
        urdf: &[],
    },
    Case {
        file: "examples/rx90.symo",
        values: Some(&[]),
        success: true,
        stderr: &["link `j4` has an external wrench: URDF has none"],
        urdf: &["<link name=\"tool\"/>"],
    },
    Case {
        file: "std/robots/stanford.symo",
        values: Some(&[]),
        success: true,
        stderr: &[
            "URDF requires effort and velocity in the <limit> of revolute and prismatic joints: `j3` have none, written as 0",
        ],
        urdf: &["<limit effort=\"0\" velocity=\"0\"/>"],
    },
    Case {
        file: "compiler/robotc/tests/fixtures/urdf_export.symo",
        values: Some(&[]),
        success: true,
        stderr: &[
            "joint `j2` has a one-sided position limit",
            "help: give the joint both `lower` and `upper`",
            "`j5` have none, written as 0",
        ],
        urdf: &[
            "<joint name=\"j1\" type=\"revolute\">",
            "<limit lower=\"-2.96705972839036\" upper=\"2.96705972839036\" effort=\"150\" velocity=\"3\"/>",
            "<joint name=\"j2\" type=\"continuous\">",
            "<limit lower=\"0\" upper=\"0.3\" effort=\"400\" velocity=\"0.5\"/>",
            "<joint name=\"j4\" type=\"continuous\">",
            "<limit effort=\"20\" velocity=\"6\"/>",
            "<limit lower=\"-1\" upper=\"2.5\" effort=\"0\" velocity=\"0\"/>",
        ],
    },
];

/// Every case of [`CASES`]: the exit status, the messages in order, the URDF's lines.
#[test]
fn what_urdf_cannot_hold_is_an_error_or_a_warning() {
    let dir = temp_dir("cases");
    for (k, case) in CASES.iter().enumerate() {
        let robot = robots::robots_of(&repo().join(case.file)).remove(0);
        let urdf = dir.join(format!("{k}.urdf"));
        let mut args =
            vec!["export".to_string(), "urdf".into(), case.file.into(), "-o".into(), urdf.display().to_string()];
        if let Some(changes) = case.values {
            let mut values = random_values(&robot, &mut robots::Rng(17));
            values.extend(changes.iter().map(|(k, v)| (k.to_string(), *v)));
            let path = dir.join(format!("{k}.json"));
            std::fs::write(&path, serde_json::to_string(&values).unwrap()).unwrap();
            args.extend(["--values".into(), path.display().to_string()]);
        }
        let out = robotc(&args.iter().map(String::as_str).collect::<Vec<_>>());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.success(), case.success, "case {k} ({}): {stderr}", case.file);
        let mut rest: &str = &stderr;
        for expected in case.stderr {
            let at = rest.find(expected).unwrap_or_else(|| panic!("case {k}: `{expected}` (in order) in\n{stderr}"));
            rest = &rest[at + expected.len()..];
        }
        let text = std::fs::read_to_string(&urdf).unwrap_or_default();
        assert_eq!(text.is_empty(), !case.success, "case {k}: a URDF only on success");
        for expected in case.urdf {
            assert!(text.contains(expected), "case {k}: `{expected}` in\n{text}");
        }
    }
}
