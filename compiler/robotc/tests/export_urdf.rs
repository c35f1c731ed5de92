//! `robotc export urdf` read back: for every tree of `std/robots` and `examples` and two fixtures
//! (a base placement, offsets, γ and b, origins at pitch ±π/2, limits),
//! with random physical values for its symbols, the URDF read by `robotc_urdf::read` has a link
//! and a joint named as every frame, and its own forward kinematics (each joint's origin, then
//! its motion along its axis, composed from the root link) gives the pose of every link that
//! `robotc eval --model fgm` gives of the frame, from the world, at random configurations; its
//! inertials moved back to the frame's origin (Huygens–Steiner) are the link's XX … M, its
//! `<dynamics>` FV and FS, its `<limit>`s the joint's limits. Also the errors and warnings of what
//! URDF cannot hold. The dynamics against Pinocchio: `urdf_round_trip.rs`.

#[path = "common/urdf.rs"]
mod urdf;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Matrix4, Rotation3, Vector3};
use robotc_ir::{FrameRole, Robot, Structure};
use robotc_urdf::model::{JointKind, Pose, Urdf};
use urdf::{eval, ok, random_values, repo, robotc, robots, same, temp_dir, value};

fn pose(p: &Pose) -> Matrix4<f64> {
    let [roll, pitch, yaw] = p.rpy;
    // R = Rz(yaw)·Ry(pitch)·Rx(roll), URDF's convention
    let mut t = Rotation3::from_euler_angles(roll, pitch, yaw).to_homogeneous();
    t.fixed_view_mut::<3, 1>(0, 3).copy_from(&Vector3::from(p.xyz));
    t
}

/// The pose of every link of `urdf` in its root link at the joint positions `q` (by joint name,
/// 0 when absent): parent pose · origin · the motion along the axis.
fn link_poses(urdf: &Urdf, q: &BTreeMap<String, f64>) -> BTreeMap<String, Matrix4<f64>> {
    let mut poses = BTreeMap::from([(urdf.links[urdf.root].name.clone(), Matrix4::identity())]);
    while poses.len() < urdf.links.len() {
        for j in &urdf.joints {
            let (parent, child) = (&urdf.links[j.parent].name, &urdf.links[j.child].name);
            let Some(base) = poses.get(parent).copied().filter(|_| !poses.contains_key(child)) else { continue };
            let x = q.get(&j.name).copied().unwrap_or(0.0);
            let axis = Vector3::from(j.axis);
            let motion = match j.kind {
                JointKind::Revolute | JointKind::Continuous => Matrix4::new_rotation(axis * x),
                JointKind::Prismatic => Matrix4::new_translation(&(axis * x)),
                _ => Matrix4::identity(),
            };
            poses.insert(child.clone(), base * pose(&j.origin) * motion);
        }
    }
    poses
}

/// One robot at one random state, read back from its URDF.
fn check(file: &str, robot: &Robot, seed: u64, dir: &Path) -> String {
    let values = random_values(robot, &mut robots::Rng(seed));
    let values_path = dir.join(format!("{}-{seed}.json", robot.name));
    std::fs::write(&values_path, serde_json::to_string(&values).unwrap()).unwrap();
    let path = dir.join(format!("{}-{seed}.urdf", robot.name));
    let v = values_path.to_str().unwrap();
    ok(robotc(&["export", "urdf", file, "--values", v, "-o", path.to_str().unwrap()]));
    let text = std::fs::read_to_string(&path).unwrap();
    let urdf = robotc_urdf::read(&text).unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
    let name = &robot.name;

    let tree: Vec<_> = robot.frames.iter().filter(|f| f.role == FrameRole::Tree).collect();
    let q: BTreeMap<String, f64> =
        tree.iter().filter_map(|f| Some((f.name.clone(), values[&f.joint.as_ref()?.q]))).collect();
    let poses = link_poses(&urdf, &q);
    let pairs: Vec<String> = tree.iter().map(|f| format!("world:{}", f.j)).collect();
    let fgm = eval(file, "fgm", &values_path, &[&format!("--frames={}", pairs.join(","))]);
    for f in &tree {
        // a frame that is the base under another name is the root link, not a joint
        let joint = urdf.joints.iter().find(|j| j.name == f.name);
        let link = urdf.links.iter().find(|l| l.name == f.name).unwrap_or_else(|| panic!("{name}: no link {}", f.name));
        for r in 0..3 {
            for c in 0..4 {
                let what = format!("{name} pose of {} [{r}][{c}]", f.name);
                same(&what, fgm[&format!("Tm1T{}{}{}", f.j, r + 1, c + 1)], poses[&f.name][(r, c)]);
            }
        }
        let Some(joint) = joint else {
            assert!(f.ant == 0 && f.joint.is_none(), "{name}: no joint {}", f.name);
            continue;
        };
        let parent = if f.ant == 0 { None } else { Some(robot.frames[f.ant - 1].name.as_str()) };
        if let Some(parent) = parent.filter(|p| urdf.joints.iter().any(|j| j.name == *p)) {
            assert_eq!(urdf.links[joint.parent].name, parent, "{name} {}: the parent link", f.name);
        }
        let l = &f.limits;
        let both = l.lower.is_some() && l.upper.is_some();
        let limit = joint.limit;
        let expected = [(&l.lower, limit.and_then(|m| m.lower)), (&l.upper, limit.and_then(|m| m.upper))];
        for (k, (e, got)) in expected.into_iter().enumerate() {
            let e = e.as_ref().filter(|_| both).map(|e| value(robot, &values, e, 0.0));
            assert_eq!(e.is_some(), got.is_some(), "{name} {}: position limit {k}", f.name);
            if let Some((e, g)) = e.zip(got) {
                same(&format!("{name} {}: position limit {k}", f.name), e, g);
            }
        }
        for (e, got) in [(&l.velocity, limit.and_then(|m| m.velocity)), (&l.effort, limit.and_then(|m| m.effort))] {
            let e = e.as_ref().map_or(0.0, |e| value(robot, &values, e, 0.0));
            same(&format!("{name} {}: velocity or effort", f.name), e, got.unwrap_or(0.0));
        }
        let lk = &robot.links[f.j - 1];
        let p = lk.params().map(|e| if lk.massless { 0.0 } else { value(robot, &values, e, 0.0) });
        let dynamics = joint.dynamics.map_or([0.0; 2], |d| [d.damping, d.friction]);
        if f.joint.is_some() {
            same(&format!("{name} {}: FV", f.name), p[11], dynamics[0]);
            same(&format!("{name} {}: FS", f.name), p[12], dynamics[1]);
        }
        // J about Oj = the inertia about c + M(|c|²·1 − c·cᵀ) (Huygens–Steiner), MS = M·c
        let (j, ms, m) = match &link.inertial {
            Some(i) => {
                assert_eq!(i.origin.rpy, [0.0; 3], "{name} {}: the inertial's axes are the frame's", f.name);
                let c = Vector3::from(i.origin.xyz);
                let [xx, xy, xz, yy, yz, zz] = i.inertia;
                let central = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
                (central + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * i.mass, c * i.mass, i.mass)
            }
            None => (Matrix3::zeros(), Vector3::zeros(), 0.0),
        };
        let got = [j[(0, 0)], j[(0, 1)], j[(0, 2)], j[(1, 1)], j[(1, 2)], j[(2, 2)], ms.x, ms.y, ms.z, m];
        for (k, (e, g)) in p.iter().zip(got).enumerate() {
            same(&format!("{name} link {}: {}", f.name, robotc_ir::Link::PARAM_NAMES[k]), *e, g);
        }
    }
    text
}

/// The trees of a directory of the repository, checked at `seeds` random states each: their names.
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
        for robot in robots::robots_of(&path).into_iter().filter(|r| r.structure != Structure::Closed) {
            for seed in 1..=seeds {
                check(&file, &robot, seed * 7919, &temp);
            }
            checked.push(robot.name.clone());
        }
    }
    checked
}

#[test]
fn std_trees_read_back_from_urdf_are_the_robot() {
    // akr3000 and sr400 are closed loops
    assert_eq!(check_dir("std/robots", 3).len(), 8);
}

/// The examples: composite joints (`j4.1`), tool frames, a floating base's virtual joints.
#[test]
fn example_trees_read_back_from_urdf_are_the_robot() {
    assert_eq!(check_dir("examples", 2).len(), 4);
}

/// The fixture of the shapes an export must get right (`fixtures/urdf_export.symo`): a base
/// placement (a `world` link), offsets, γ and b, origins at pitch ±π/2, a fixed joint with mass,
/// a tool frame, limits.
#[test]
fn the_shapes_fixture_read_back_from_urdf_is_the_robot() {
    let file = "compiler/robotc/tests/fixtures/urdf_export.symo";
    let robot = robots::robots_of(&repo().join(file)).remove(0);
    let dir = temp_dir("shapes");
    for seed in 1..=3 {
        let text = check(file, &robot, seed * 104_729, &dir);
        for expected in ["<link name=\"world\"/>", "<joint name=\"flange\" type=\"fixed\">"] {
            assert!(text.contains(expected), "{expected} in\n{text}");
        }
    }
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
