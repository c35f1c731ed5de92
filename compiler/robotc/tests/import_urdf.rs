//! `robotc import urdf`, checked numerically: for every fixture of `tests/fixtures/urdf/import`
//! (small cases, each with its options and expected warnings in leading comments) and the real
//! URDFs of `tests/fixtures/urdf/real` (with the options the issue names), the `.symo` written
//! checks with no diagnostic, and at random joint positions the pose of every URDF link (the
//! product of the `.symo`'s (1.3) matrices) equals the URDF chain origin · Rot(axis, q) … computed
//! here from the URDF model, the inertia of every link (mass, first moment and inertia about the
//! world origin, in world axes) equals the URDF links' it carries, and the limits and damping
//! are the URDF's. One snapshot (the UR5) checks the format only.
//!
//! Fixture header lines (XML comments before `<robot>`):
//! `<!-- import: OPTIONS -->` the command-line options without their dashes, which XML comments
//! cannot hold (`merge-fixed tip a b floating`),
//! `<!-- expect-warning: TEXT -->` a warning whose message contains TEXT (every warning must be
//! expected), `<!-- expect-error: TEXT -->` the import fails with an error containing TEXT,
//! `<!-- expect-check: CODE -->` `robotc check` reports CODE (else it must report nothing),
//! `<!-- tolerance: X -->` the tolerance of the comparisons (default 1e-12).

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3, Unit, Vector3};
use robotc_ir::{Robot, Sigma};
use robotc_urdf::model::{JointKind, Pose, Urdf};
use robotc_urdf::{ImportOptions, Imported};

fn fixtures(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf").join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    files.sort();
    files
}

/// The header lines `<!-- KEY: VALUE -->` of a fixture.
fn header<'a>(text: &'a str, key: &str) -> Vec<&'a str> {
    let prefix = format!("<!-- {key}:");
    text.lines().filter_map(|l| l.trim().strip_prefix(prefix.as_str())?.strip_suffix("-->").map(str::trim)).collect()
}

fn options(args: &str) -> ImportOptions {
    let mut o = ImportOptions::default();
    let mut tips = false;
    for word in args.split_whitespace() {
        match word {
            "--floating" | "floating" => o.floating = true,
            "--merge-fixed" | "merge-fixed" => o.merge_fixed = true,
            "--exact" | "exact" => o.exact = true,
            "--tip" | "tip" => tips = true,
            tip if tips => o.tips.push(tip.to_string()),
            other => panic!("unknown option {other}"),
        }
    }
    o
}

fn iso(p: &Pose) -> Matrix4<f64> {
    let [r, pi, y] = p.rpy;
    let m = nalgebra::IsometryMatrix3::from_parts(Translation3::from(p.xyz), Rotation3::from_euler_angles(r, pi, y));
    m.to_homogeneous()
}

/// The URDF pose of every link at q (floating and planar joints at their origin): the chain
/// origin · Rot(axis, q) (or Trans(axis q)) from the root, straight from the URDF model.
fn urdf_poses(urdf: &Urdf, q: &HashMap<String, f64>) -> Vec<Matrix4<f64>> {
    let mut poses = vec![None; urdf.links.len()];
    poses[urdf.root] = Some(Matrix4::identity());
    // as many passes as links: a joint is placed once its parent is
    for _ in 0..urdf.links.len() {
        for joint in &urdf.joints {
            let (Some(parent), None) = (poses[joint.parent], poses[joint.child]) else { continue };
            let axis = Unit::new_normalize(Vector3::from(joint.axis));
            let angle = q.get(&joint.name).copied().unwrap_or(0.0);
            let motion = match joint.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    Rotation3::from_axis_angle(&axis, angle).to_homogeneous()
                }
                JointKind::Prismatic => Translation3::from(axis.into_inner() * angle).to_homogeneous(),
                _ => Matrix4::identity(),
            };
            poses[joint.child] = Some(parent * iso(&joint.origin) * motion);
        }
    }
    poses.into_iter().map(|p| p.expect("a tree")).collect()
}

/// The `.symo` pose of every frame: the product of its (1.3) matrices from frame 0.
fn symo_poses(robot: &Robot, values: &HashMap<String, f64>) -> Vec<Matrix4<f64>> {
    let lookup = |name: &str| values.get(name).copied();
    let mut poses: Vec<Matrix4<f64>> = vec![Matrix4::identity()];
    for f in &robot.frames {
        let v = |e: &robotc_ir::Expr| e.eval(&lookup).unwrap_or_else(|| panic!("{}: not numeric", f.name));
        let rz = |a: f64| Rotation3::from_axis_angle(&Vector3::z_axis(), a).to_homogeneous();
        let rx = |a: f64| Rotation3::from_axis_angle(&Vector3::x_axis(), a).to_homogeneous();
        let tz = |l: f64| Translation3::new(0.0, 0.0, l).to_homogeneous();
        let tx = |l: f64| Translation3::new(l, 0.0, 0.0).to_homogeneous();
        // (1.3): Rot(z, γ) Trans(z, b) Rot(x, α) Trans(x, d) Rot(z, θ) Trans(z, r)
        let t = rz(v(&f.gamma)) * tz(v(&f.b)) * rx(v(&f.alpha)) * tx(v(&f.d)) * rz(v(&f.theta)) * tz(v(&f.r));
        poses.push(poses[f.ant] * t);
    }
    poses
}

/// Mass, first moment and inertia about the world origin, in world axes.
type WorldInertia = (f64, Vector3<f64>, Matrix3<f64>);

fn about_origin(mass: f64, first: Vector3<f64>, own: Matrix3<f64>, pose: &Matrix4<f64>) -> WorldInertia {
    // J_O = R J Rᵀ + M(|p|² 1 − p pᵀ) + 2 (p·m) 1 − p mᵀ − m pᵀ, m = R MS (first moment about p)
    let r: Matrix3<f64> = pose.fixed_view::<3, 3>(0, 0).into();
    let p: Vector3<f64> = pose.fixed_view::<3, 1>(0, 3).into();
    let m = r * first;
    let j = r * own * r.transpose()
        + mass * (Matrix3::identity() * p.norm_squared() - p * p.transpose())
        + Matrix3::identity() * (2.0 * p.dot(&m))
        - p * m.transpose()
        - m * p.transpose();
    (mass, mass * p + m, j)
}

fn urdf_inertia(urdf: &Urdf, link: usize, pose: &Matrix4<f64>) -> WorldInertia {
    let Some(i) = urdf.links[link].inertial else { return (0.0, Vector3::zeros(), Matrix3::zeros()) };
    let [xx, xy, xz, yy, yz, zz] = i.inertia;
    let frame = pose * iso(&i.origin);
    let c: Vector3<f64> = frame.fixed_view::<3, 1>(0, 3).into();
    let r: Matrix3<f64> = frame.fixed_view::<3, 3>(0, 0).into();
    let about_c = r * Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz) * r.transpose();
    let shift = i.mass * (Matrix3::identity() * c.norm_squared() - c * c.transpose());
    (i.mass, i.mass * c, about_c + shift)
}

fn symo_inertia(robot: &Robot, j: usize, pose: &Matrix4<f64>) -> WorldInertia {
    let l = &robot.links[j - 1];
    let v = |e: &robotc_ir::Expr| e.eval(&|_| None).unwrap_or_else(|| panic!("{}: not numeric", l.name));
    let [xx, xy, xz, yy, yz, zz] = l.inertia.each_ref().map(v);
    let ms = Vector3::from(l.ms.each_ref().map(v));
    about_origin(v(&l.mass), ms, Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz), pose)
}

/// The links on the paths from the root to the tips, computed from the model alone.
fn kept_links(urdf: &Urdf, tips: &[String]) -> HashSet<String> {
    if tips.is_empty() {
        return urdf.links.iter().map(|l| l.name.clone()).collect();
    }
    let parent: HashMap<&str, &str> =
        urdf.joints.iter().map(|j| (urdf.links[j.child].name.as_str(), urdf.links[j.parent].name.as_str())).collect();
    let mut kept = HashSet::new();
    for tip in tips {
        let mut link = tip.as_str();
        kept.insert(link.to_string());
        while let Some(p) = parent.get(link) {
            link = p;
            kept.insert(link.to_string());
        }
    }
    kept
}

/// The URDF links whose inertia a `.symo` joint's link carries: the joint's child and, with
/// `--merge-fixed`, the links fixed to it.
fn carried(urdf: &Urdf, child: usize, merge_fixed: bool, kept: &HashSet<String>) -> Vec<usize> {
    let mut out = vec![child];
    let mut i = 0;
    while merge_fixed && i < out.len() {
        for j in &urdf.joints {
            if j.parent == out[i] && j.kind == JointKind::Fixed && kept.contains(&urdf.links[j.child].name) {
                out.push(j.child);
            }
        }
        i += 1;
    }
    out
}

struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn close(what: &str, a: f64, b: f64, tol: f64) -> Result<(), String> {
    if (a - b).abs() <= tol * (1.0 + b.abs()) { Ok(()) } else { Err(format!("{what}: {a} ≠ {b}")) }
}

fn close_m<const R: usize, const C: usize>(
    what: &str,
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
    tol: f64,
) -> Result<(), String> {
    let e = (a - b).abs().max();
    if e <= tol * (1.0 + b.abs().max()) { Ok(()) } else { Err(format!("{what}: off by {e:e}\n{a}\n{b}")) }
}

/// Imports one URDF and checks everything the module comment lists.
fn check(name: &str, text: &str, options: &ImportOptions, tol: f64, codes: &[&str]) -> Result<Imported, String> {
    let urdf = robotc_urdf::read(text).map_err(|e| format!("read: {e:?}"))?;
    let imported = robotc_urdf::import(&urdf, options).map_err(|e| format!("import: {e:?}"))?;
    let db = robotc_db::RootDatabase::new();
    let file = robotc_db::SourceFile::new(&db, format!("{name}.symo"), String::new(), imported.symo.clone());
    let diagnostics = robotc_db::queries::file_diagnostics(&db, file);
    let got: HashSet<&str> = diagnostics.iter().map(|d| d.code).collect();
    if got != codes.iter().copied().collect() {
        return Err(format!("robotc check, expected {codes:?}: {diagnostics:#?}\n{}", imported.symo));
    }
    let loc = robotc_db::queries::robots(&db, file).into_iter().next().ok_or("no robot")?;
    let robot = robotc_db::queries::robot_ir(&db, loc).clone().ok_or("no IR")?;
    let frame_of: HashMap<&str, usize> = robot.frames.iter().map(|f| (f.name.as_str(), f.j)).collect();
    let kept = kept_links(&urdf, &options.tips);
    let symo_links: HashSet<String> = imported.links.iter().map(|l| l.urdf.clone()).collect();
    if symo_links != kept {
        return Err(format!("links kept: {symo_links:?}, expected {kept:?}"));
    }
    let mut rng = Rng(0x5eed);
    for _ in 0..5 {
        let q: HashMap<String, f64> = urdf.joints.iter().map(|j| (j.name.clone(), rng.uniform(-2.0, 2.0))).collect();
        let mut values = HashMap::new();
        for f in &robot.frames {
            if let Some(var) = &f.joint {
                values.insert(var.q.clone(), 0.0); // the virtual joints of a floating base
            }
        }
        for j in &imported.joints {
            let frame = &robot.frames[j.frame - 1];
            if let (Some(var), None) = (&frame.joint, &frame.composite) {
                values.insert(var.q.clone(), q[&j.urdf]);
            }
        }
        let expected = urdf_poses(&urdf, &q);
        let got = symo_poses(&robot, &values);
        for l in &imported.links {
            let index = urdf.links.iter().position(|u| u.name == l.urdf).unwrap();
            let j = frame_of[l.symo.as_str()];
            close_m(&format!("pose of link {}", l.urdf), &got[j], &expected[index], tol)?;
        }
        // inertias, in world axes about the world origin, per `.symo` link that a URDF joint moves
        let mut bodies: Vec<(usize, usize)> = imported
            .joints
            .iter()
            .map(|j| (j.frame, urdf.joints.iter().find(|u| u.name == j.urdf).unwrap().child))
            .collect();
        if let Some(root) = robot.frames.iter().find(|f| f.name == "root_joint" && options.floating) {
            bodies.push((root.j, urdf.root));
        }
        for (frame, child) in bodies {
            let (m, first, j) = symo_inertia(&robot, frame, &got[frame]);
            let (mut um, mut ufirst, mut uj) = (0.0, Vector3::zeros(), Matrix3::zeros());
            for link in carried(&urdf, child, options.merge_fixed, &kept) {
                let (a, b, c) = urdf_inertia(&urdf, link, &expected[link]);
                (um, ufirst, uj) = (um + a, ufirst + b, uj + c);
            }
            let at = &robot.frames[frame - 1].name;
            close(&format!("mass of {at}"), m, um, tol)?;
            close_m(&format!("first moment of {at}"), &first, &ufirst, tol)?;
            close_m(&format!("inertia of {at}"), &j, &uj, tol)?;
        }
    }
    // limits and damping
    for j in &imported.joints {
        let u = urdf.joints.iter().find(|u| u.name == j.urdf).unwrap();
        let frame = &robot.frames[j.frame - 1];
        let v = |e: &Option<robotc_ir::Expr>| e.as_ref().and_then(|e| e.eval(&|_| None));
        if let Some(limit) = u.limit
            && frame.sigma != Sigma::Fixed
        {
            // the values the language refuses are left out (with a warning)
            let ordered = !matches!((limit.lower, limit.upper), (Some(lo), Some(hi)) if lo >= hi);
            let position = |v: Option<f64>| v.filter(|_| u.kind != JointKind::Continuous && ordered);
            let (lower, upper) = (position(limit.lower), position(limit.upper));
            let positive = |v: Option<f64>| v.filter(|v| *v > 0.0);
            for (what, got, want) in [
                ("lower", v(&frame.limits.lower), lower),
                ("upper", v(&frame.limits.upper), upper),
                ("velocity", v(&frame.limits.velocity), positive(limit.velocity)),
                ("effort", v(&frame.limits.effort), positive(limit.effort)),
            ] {
                match (got, want) {
                    (Some(g), Some(w)) => close(&format!("{what} limit of {}", u.name), g, w, 1e-9)?,
                    (None, None) => {}
                    (g, w) => return Err(format!("{what} limit of {}: {g:?}, URDF {w:?}", u.name)),
                }
            }
        }
        if let Some(d) = u.dynamics {
            let fv = robot.links[j.frame - 1].fv.eval(&|_| None);
            close(&format!("FV of {}", u.name), fv.unwrap_or(f64::NAN), d.damping, 1e-15)?;
        }
    }
    Ok(imported)
}

#[test]
fn import_fixtures() {
    let mut failures = Vec::new();
    let files = fixtures("import");
    assert!(files.len() >= 12, "the import fixtures are missing");
    for path in files {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        let options = options(header(&text, "import").first().copied().unwrap_or(""));
        let errors = header(&text, "expect-error");
        if !errors.is_empty() {
            let urdf = robotc_urdf::read(&text).expect("the fixture reads");
            match robotc_urdf::import(&urdf, &options) {
                Ok(_) => failures.push(format!("{name}: imported, expected an error")),
                Err(got) => {
                    for e in &errors {
                        if !got.iter().any(|g| g.message.contains(e)) {
                            failures.push(format!("{name}: no error contains `{e}`: {got:?}"));
                        }
                    }
                }
            }
            continue;
        }
        let tol = header(&text, "tolerance").first().map_or(1e-12, |t| t.parse().unwrap());
        match check(&name, &text, &options, tol, &header(&text, "expect-check")) {
            Ok(imported) => {
                let expected = header(&text, "expect-warning");
                let unexpected: Vec<_> =
                    imported.warnings.iter().filter(|w| !expected.iter().any(|e| w.message.contains(e))).collect();
                let missing: Vec<_> =
                    expected.iter().filter(|e| !imported.warnings.iter().any(|w| w.message.contains(*e))).collect();
                if !unexpected.is_empty() || !missing.is_empty() {
                    failures.push(format!("{name}: unexpected warnings {unexpected:?}, missing {missing:?}"));
                }
            }
            Err(e) => failures.push(format!("{name}: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The four real robots of the issue, with the options it names, to 1e-9 (the URDFs write π/2
/// as 1.57079632679, which the import snaps to 90 deg).
#[test]
fn real_urdfs() {
    let cases = [
        ("ur5_robot", ""),
        ("ur5_robot", "--merge-fixed"),
        ("ur5_robot", "--floating"),
        ("panda", ""),
        ("panda", "--tip panda_hand"),
        ("panda", "--merge-fixed --tip panda_link8"),
        ("TwoDofs", ""),
        ("double_pendulum_continuous", ""),
        ("double_pendulum_continuous", "--floating --merge-fixed"),
    ];
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf/real");
    let mut failures = Vec::new();
    for (name, args) in cases {
        let text = std::fs::read_to_string(dir.join(format!("{name}.urdf"))).unwrap();
        if let Err(e) = check(name, &text, &options(args), 1e-9, &[]) {
            failures.push(format!("{name} {args}: {e}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The format of the output (the numbers are checked above, not here).
#[test]
fn ur5_snapshot() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf/real");
    let text = std::fs::read_to_string(dir.join("ur5_robot.urdf")).unwrap();
    let urdf = robotc_urdf::read(&text).unwrap();
    let options = ImportOptions { source: Some("ur5_robot.urdf".into()), ..ImportOptions::default() };
    insta::assert_snapshot!(robotc_urdf::import(&urdf, &options).unwrap().symo);
}

/// The command: `-o` writes what the library gives, warnings and errors are reported at the
/// URDF's line and column, an error exits with 1.
#[test]
fn command_line() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf/import");
    let out = std::env::temp_dir().join(format!("robotc-import-urdf-{}.symo", std::process::id()));
    let run = |file: &str, extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_robotc"))
            .args(["--color", "never", "import", "urdf"])
            .arg(dir.join(file))
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run("names.urdf", &["-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{o:?}");
    let text = std::fs::read_to_string(dir.join("names.urdf")).unwrap();
    let urdf = robotc_urdf::read(&text).unwrap();
    let options = ImportOptions { source: Some("names.urdf".into()), ..ImportOptions::default() };
    assert_eq!(std::fs::read_to_string(&out).unwrap(), robotc_urdf::import(&urdf, &options).unwrap().symo);
    std::fs::remove_file(&out).unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    let line = text.lines().position(|l| l.contains(r#"<link name="base">"#)).unwrap() + 1;
    assert!(stderr.contains(&format!("names.urdf:{line}:3")), "{stderr}");
    assert!(stderr.contains("link `base` is written `base_link_`"), "{stderr}");

    let o = run("floating_not_at_root.urdf", &[]);
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let stderr = String::from_utf8_lossy(&o.stderr);
    let text = std::fs::read_to_string(dir.join("floating_not_at_root.urdf")).unwrap();
    let line = text.lines().position(|l| l.contains(r#"<joint name="free""#)).unwrap() + 1;
    assert!(stderr.contains(&format!("floating_not_at_root.urdf:{line}:3")), "{stderr}");
    assert!(o.stdout.is_empty());

    let o = run("tips.urdf", &["--tip", "nowhere"]);
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("the URDF has no link `nowhere`"));
}
