//! The controller emitters (`robotc_codegen::controller`): the classification of a law's
//! inputs into `State`, `Reference`, `Gains` and `Params`, and the generated modules compile
//! (Rust with `-D warnings`, C with `-Wall -Wextra -Werror -pedantic`) and compute the law.

use std::path::{Path, PathBuf};
use std::process::Command;

use robotc_codegen::controller::{Class, Joint, Limits, Role, classify, emit_c, emit_python, emit_rust};
use robotc_codegen::rust::RustMath;
use robotc_codegen::{Format, Listing, files};
use robotc_symbolic::optimize::{Options, optimize};
use robotc_symbolic::{Graph, LinearSolve, Optimized, Rhs, SolveMethod, SymbolKind, Then};

/// A one-joint law: GAM1 = M1 G3 cos(t1) + FS1 sign(QP1) + KP1 (QD1 − t1) + KD1 (QPD1 − QP1) + QDPD1.
fn law() -> (Graph, Optimized) {
    let mut g = Graph::new();
    let t1 = g.var("t1", SymbolKind::JOINT_VAR);
    let qp1 = g.var("QP1", SymbolKind::VELOCITY);
    let m1 = g.var("M1", SymbolKind::CONSTANT);
    let g3 = g.var("G3", SymbolKind::CONSTANT);
    let fs1 = g.var("FS1", SymbolKind::CONSTANT);
    let qd1 = g.var("QD1", SymbolKind::JOINT_VAR);
    let qpd1 = g.var("QPD1", SymbolKind::VELOCITY);
    let qdpd1 = g.var("QDPD1", SymbolKind::ACCELERATION);
    let kp1 = g.var("KP1", SymbolKind::CONSTANT);
    let kd1 = g.var("KD1", SymbolKind::CONSTANT);
    let m1_symbol = g.symbol("M1", SymbolKind::CONSTANT);
    g.set_value(m1_symbol, Some(2.5));
    let c = g.cos(t1);
    let gravity = g.mul(&[m1, g3, c]);
    let s = g.sign(qp1);
    let friction = g.mul2(fs1, s);
    let e = g.sub(qd1, t1);
    let ev = g.sub(qpd1, qp1);
    let p = g.mul2(kp1, e);
    let d = g.mul2(kd1, ev);
    let gam = g.add(&[gravity, friction, p, d, qdpd1]);
    let opt = optimize(&mut g, &[("GAM1".to_string(), gam)], &["*"], Options::default());
    (g, opt)
}

/// The limits of the one joint of [`law`]: finite position limits, a velocity limit given by a
/// parameter without a value (NaN), no effort limit (+∞).
const LIMITS_1: Limits = Limits { lower: -2.5, upper: 0.125, velocity: f64::NAN, effort: f64::INFINITY };

fn joints() -> Vec<Joint> {
    vec![Joint { frame: 1, q: "t1".into(), qp: "QP1".into(), limits: LIMITS_1 }]
}

#[test]
fn the_inputs_are_classified_by_kind_and_name() {
    let (g, opt) = law();
    let l = Listing::new("ctc", "ARM", &g, &opt).with_joints(joints());
    let layout = classify(&l);
    let role = |name: &str| {
        let k = l.inputs.iter().position(|i| i.name == name).expect(name);
        layout.roles[k].clone()
    };
    let at = |class, field: &str, index| Role { class, field: field.into(), index: Some(index) };
    assert_eq!(role("t1"), at(Class::State, "q", 0));
    assert_eq!(role("QP1"), at(Class::State, "qp", 0));
    assert_eq!(role("QD1"), at(Class::Reference, "q", 0));
    assert_eq!(role("QPD1"), at(Class::Reference, "qp", 0));
    assert_eq!(role("QDPD1"), at(Class::Reference, "qdp", 0));
    assert_eq!(role("KP1"), at(Class::Gains, "kp", 0));
    assert_eq!(role("KD1"), at(Class::Gains, "kd", 0));
    for name in ["M1", "G3", "FS1"] {
        assert_eq!(role(name), Role { class: Class::Params, field: name.into(), index: None });
    }
    assert_eq!(layout.reference, [("q".to_string(), 1), ("qp".to_string(), 1), ("qdp".to_string(), 1)]);
    assert_eq!(layout.gains, [("kp".to_string(), 1), ("kd".to_string(), 1)]);
    // without the robot's joints, those the inputs name, without limits
    let bare = Listing::new("ctc", "ARM", &g, &opt);
    let unlimited: Vec<Joint> = joints().into_iter().map(|j| Joint { limits: Limits::NONE, ..j }).collect();
    assert_eq!(classify(&bare).joints, unlimited);
}

#[test]
fn the_rust_module_has_the_typed_api() {
    let (g, opt) = law();
    let l = Listing::new("ctc", "ARM", &g, &opt).with_joints(joints());
    let text = emit_rust(&l, RustMath::Std).text;
    for line in [
        "pub struct Params {",
        "    pub M1: f64,",
        "        M1: 2.5,",
        "        G3: 0.0,",
        "pub struct Gains {",
        "    pub kp: [f64; 1],",
        "pub struct State {",
        "    pub q: [f64; N],",
        "    pub qp: [f64; N],",
        "pub struct Reference {",
        "    pub qdp: [f64; N],",
        "pub struct Controller {",
        "    pub fn torque(&self, state: &State, reference: &Reference) -> [f64; 1] {",
        "    pub fn critically_damped(omega: [f64; 1]) -> Gains {",
    ] {
        assert!(text.lines().any(|l| l == line), "`{line}` missing in\n{text}");
    }
    let no_std = emit_rust(&l, RustMath::Libm).text;
    assert!(no_std.contains("libm::cos(") && !no_std.contains("f64::cos(") && !no_std.contains("std::"));
    let names: Vec<String> = files(&l, Format::CController).into_iter().map(|(n, _)| n).collect();
    assert_eq!(names, ["ARM_ctc_controller.h", "ARM_ctc_controller.c"]);
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-controller-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The value of the law at the test point.
fn expected() -> f64 {
    let (t1, qp1, m1, g3, fs1, qd1, qpd1, qdpd1, kp1, kd1) = (0.3, -0.7, 2.5, -9.81, 0.4, 0.5, 0.2, 1.5, 16.0, 8.0);
    m1 * g3 * f64::cos(t1) - fs1 /* sign(QP1) = -1 */ + kp1 * (qd1 - t1) + kd1 * (qpd1 - qp1) + qdpd1
}

/// Writes `law` (a Rust controller module) and `main` (a program that includes it) into `dir`,
/// compiles them warning-free and returns what the program prints.
fn run_rust(dir: &Path, law: &str, main: &str) -> String {
    std::fs::write(dir.join("law.rs"), law).unwrap();
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(&rustc)
        .args(["--edition", "2024", "-D", "warnings", "-o"])
        .arg(dir.join("main"))
        .arg(dir.join("main.rs"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}\n{law}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&Command::new(dir.join("main")).output().unwrap().stdout).into_owned()
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "rustc is not on PATH")]
fn the_rust_module_compiles_and_computes_the_law() {
    let (g, opt) = law();
    let l = Listing::new("ctc", "ARM", &g, &opt).with_joints(joints());
    let dir = temp("rust");
    let main = "#[path = \"law.rs\"]\nmod law;\nfn main() {\n    let mut params = law::Params::default();\n    \
        assert!(params.set(\"G3\", -9.81) && params.set(\"FS1\", 0.4) && !params.set(\"KP1\", 1.0));\n    \
        let c = law::Controller::new(params, law::Gains::critically_damped([4.0]));\n    \
        let s = law::State { q: [0.3], qp: [-0.7] };\n    \
        let r = law::Reference { q: [0.5], qp: [0.2], qdp: [1.5] };\n    \
        let l = law::LIMITS[0];\n    \
        assert!(law::LIMITS.len() == law::N && l.lower == -2.5 && l.upper == 0.125);\n    \
        assert!(l.velocity.is_nan() && l.effort == f64::INFINITY);\n    \
        println!(\"{:?}\", c.torque(&s, &r)[0]);\n}\n";
    assert_eq!((LIMITS_1.lower, LIMITS_1.upper), (-2.5, 0.125));
    let printed = run_rust(&dir, &emit_rust(&l, RustMath::Std).text, main);
    let v: f64 = printed.trim().parse().expect("a number");
    assert!((v - expected()).abs() < 1e-12, "{v} vs {}", expected());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The C controller of [`law`] and a `main.c` that prints its torque at the test point, in a
/// fresh `temp(name)`: the directory and the name of the controller's source.
fn c_program(name: &str) -> (PathBuf, String) {
    let (g, opt) = law();
    let l = Listing::new("ctc", "ARM", &g, &opt).with_joints(joints());
    let code = emit_c(&l);
    let dir = temp(name);
    std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
    std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
    let main = "#include <math.h>\n#include <stdio.h>\n#include \"ARM_ctc_controller.h\"\nint main(void)\n{\n    \
        const ARM_ctc_limits l = ARM_CTC_LIMITS[0];\n    \
        if (l.lower != -2.5 || l.upper != 0.125 || !isnan(l.velocity) || !isinf(l.effort) || l.effort < 0) return 4;\n    \
        ARM_ctc_controller c;\n    const double omega[1] = {4.0};\n    ARM_ctc_state s = {{0.3}, {-0.7}};\n    \
        ARM_ctc_reference r = {{0.5}, {0.2}, {1.5}};\n    double tau[1];\n    \
        ARM_ctc_params_default(&c.params);\n    \
        if (ARM_ctc_params_set(&c.params, \"G3\", -9.81) || ARM_ctc_params_set(&c.params, \"FS1\", 0.4)) return 2;\n    \
        if (!ARM_ctc_params_set(&c.params, \"KP1\", 1.0)) return 3;\n    \
        ARM_ctc_gains_critically_damped(&c.gains, omega);\n    ARM_ctc_torque(&c, &s, &r, tau);\n    \
        printf(\"%.17g\\n\", tau[0]);\n    return 0;\n}\n";
    std::fs::write(dir.join("main.c"), main).unwrap();
    (dir, code.source_name)
}

/// Runs `program` in `dir`; it must succeed.
fn build(dir: &Path, program: &str, args: &[&str]) {
    let out = Command::new(program).args(args).current_dir(dir).output().unwrap();
    assert!(out.status.success(), "{program}: {}", String::from_utf8_lossy(&out.stderr));
}

/// Runs the program `exe` built in `dir`: it succeeds and prints the law's value.
fn prints_the_law(dir: &Path, exe: &str) {
    let run = Command::new(dir.join(exe)).output().unwrap();
    assert!(run.status.success(), "{exe}: status {:?}", run.status);
    let v: f64 = String::from_utf8_lossy(&run.stdout).trim().parse().expect("a number");
    assert!((v - expected()).abs() < 1e-12, "{exe}: {v} vs {}", expected());
}

#[test]
#[cfg_attr(not(have_gcc), ignore = "gcc is not on PATH")]
fn the_c_module_compiles_warning_free_and_computes_the_law() {
    let (dir, source) = c_program("c");
    build(
        &dir,
        "gcc",
        &["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", "main", "main.c", &source, "-lm"],
    );
    prints_the_law(&dir, "main");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The same program as C++ (a ros2_control plugin): the header's `extern "C"` links it to the
/// object gcc compiled.
#[test]
#[cfg_attr(not(all(have_gcc, have_gxx)), ignore = "needs gcc and g++ on PATH")]
fn the_c_module_links_into_cpp_and_computes_the_law() {
    let (dir, source) = c_program("cpp");
    build(&dir, "gcc", &["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c", "-o", "law.o", &source]);
    let cpp = ["-std=c++17", "-Wall", "-Wextra", "-Werror", "-x", "c++", "-o", "main_cpp", "main.c"];
    build(&dir, "g++", &[&cpp[..], &["-x", "none", "law.o", "-lm"]].concat());
    prints_the_law(&dir, "main_cpp");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_python_module_has_the_typed_api() {
    let (g, opt) = law();
    let l = Listing::new("ctc", "ARM", &g, &opt).with_joints(joints());
    let src = emit_python(&l);
    assert_eq!(src.file_name, "ARM_ctc_controller.py");
    for line in [
        "class Params:",
        "    M1: float = 2.5  # M1 (declared 2.5)",
        "class Gains:",
        "    def critically_damped(omega):",
        "class State:",
        "class Reference:",
        "class Controller:",
        "    def torque(self, state, reference):",
    ] {
        assert!(src.text.lines().any(|l| l == line), "`{line}` missing in\n{}", src.text);
    }
    assert!(src.text.contains("math.cos(state.q[0])") && src.text.contains("_sign(state.qp[0])"), "{}", src.text);
    let names: Vec<String> = files(&l, Format::PythonController).into_iter().map(|(n, _)| n).collect();
    assert_eq!(names, ["ARM_ctc_controller.py"]);
}

#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn the_python_module_computes_the_law() {
    let (g, opt) = law();
    let src = emit_python(&Listing::new("ctc", "ARM", &g, &opt).with_joints(joints()));
    let dir = temp("python");
    std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
    let main = "import ARM_ctc_controller as law\n\
        params = law.Params()\n\
        assert params.M1 == 2.5 and params.G3 == 0.0\n\
        assert params.set('G3', -9.81) and params.set('FS1', 0.4) and not params.set('KP1', 1.0)\n\
        assert params.get('G3') == -9.81 and params.get('KP1') is None and law.Params.NAMES == ('M1', 'G3', 'FS1')\n\
        c = law.Controller(params, law.Gains.critically_damped([4.0]))\n\
        s = law.State(q=[0.3], qp=[-0.7])\n\
        r = law.Reference(q=[0.5], qp=[0.2], qdp=[1.5])\n\
        tau = c.torque(s, r)\n\
        assert isinstance(tau, list) and len(tau) == len(law.TORQUES) == law.N\n\
        lim = law.LIMITS[0]\n\
        assert len(law.LIMITS) == law.N and (lim.lower, lim.upper, lim.effort) == (-2.5, 0.125, float('inf'))\n\
        assert lim.velocity != lim.velocity\n\
        print(repr(tau[0]))\n";
    std::fs::write(dir.join("main.py"), main).unwrap();
    let run = Command::new("python3").arg("main.py").current_dir(&dir).output().unwrap();
    assert!(run.status.success(), "{}\n{}", String::from_utf8_lossy(&run.stderr), src.text);
    let v: f64 = String::from_utf8_lossy(&run.stdout).trim().parse().expect("a number");
    assert!((v - expected()).abs() < 1e-12, "{v} vs {}", expected());
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- a law whose accelerations come from a numeric solve in its middle ----

/// A two-joint law shaped like `ctc-operational` without a symbolic inverse: A w = b solved
/// numerically, A = [2 + cos t2, sin t1; sin(t1)/2, 3 + cos t1] (never singular),
/// b = [KP1 (QD1 − t1) + QDPD1; KD2 (QPD2 − QP2) + QDPD2], then
/// GAM1 = M1 w1 + G3 cos t1, GAM2 = M1 w2 cos t2 + w1 QP1 (w = `QDPC1`, `QDPC2`).
fn solved_law() -> (Graph, Optimized, LinearSolve) {
    let mut g = Graph::new();
    let [t1, t2] = ["t1", "t2"].map(|n| g.var(n, SymbolKind::JOINT_VAR));
    let [qp1, qp2] = ["QP1", "QP2"].map(|n| g.var(n, SymbolKind::VELOCITY));
    let [m1, g3] = ["M1", "G3"].map(|n| g.var(n, SymbolKind::CONSTANT));
    let m1_symbol = g.symbol("M1", SymbolKind::CONSTANT);
    g.set_value(m1_symbol, Some(2.5));
    let qd1 = g.var("QD1", SymbolKind::JOINT_VAR);
    let qpd2 = g.var("QPD2", SymbolKind::VELOCITY);
    let [qdpd1, qdpd2] = ["QDPD1", "QDPD2"].map(|n| g.var(n, SymbolKind::ACCELERATION));
    let [kp1, kd2] = ["KP1", "KD2"].map(|n| g.var(n, SymbolKind::CONSTANT));
    let (s1, c1, c2) = (g.sin(t1), g.cos(t1), g.cos(t2));
    let (two, three, half) = (g.int(2), g.int(3), g.rat(1, 2));
    let e1 = g.sub(qd1, t1);
    let p1 = g.mul2(kp1, e1);
    let e2 = g.sub(qpd2, qp2);
    let d2 = g.mul2(kd2, e2);
    let before = vec![
        ("A11".to_string(), g.add2(two, c2)),
        ("A12".to_string(), s1),
        ("A21".to_string(), g.mul2(half, s1)),
        ("A22".to_string(), g.add2(three, c1)),
        ("B11".to_string(), g.add2(p1, qdpd1)),
        ("B21".to_string(), g.add2(d2, qdpd2)),
    ];
    let [w1, w2] = ["QDPC1", "QDPC2"].map(|n| g.var(n, SymbolKind::INTERMEDIATE));
    let m1w1 = g.mul2(m1, w1);
    let gc = g.mul2(g3, c1);
    let w1qp1 = g.mul2(w1, qp1);
    let m1w2c2 = g.mul(&[m1, w2, c2]);
    let after = vec![("GAM1".to_string(), g.add2(m1w1, gc)), ("GAM2".to_string(), g.add2(m1w2c2, w1qp1))];
    let pre = optimize(&mut g, &before, &["*"], Options { prefix: "P", naming: None });
    let post = optimize(&mut g, &after, &["*"], Options { prefix: "Q", naming: None });
    let then = Then { intermediates: post.intermediates, outputs: vec!["GAM1".into(), "GAM2".into()] };
    let assignments = pre.assignments.iter().chain(&post.assignments).cloned().collect();
    let opt = Optimized { assignments, intermediates: pre.intermediates, after: pre.after + post.after, ..pre };
    let names = |p: &str, n: usize, m: usize| -> Vec<Vec<String>> {
        (1..=n).map(|r| (1..=m).map(|c| format!("{p}{r}{c}")).collect()).collect()
    };
    let solve = LinearSolve {
        method: SolveMethod::Lu,
        a: names("A", 2, 2),
        b: Rhs::Matrix(names("B", 2, 1)),
        negate: false,
        x: vec![vec!["QDPC1".into()], vec!["QDPC2".into()]],
        then: Some(then),
    };
    (g, opt, solve)
}

/// The torques of [`solved_law`] at the test point of the three programs, w by Cramer's rule.
fn solved_expected() -> [f64; 2] {
    let (t1, t2, qp1, qp2, m1, g3) = (0.3f64, -0.4f64, -0.7, 0.6, 2.5, -9.81);
    let (qd1, qpd2, qdpd1, qdpd2, kp1, kd2) = (0.5, -0.3, 1.5, -0.8, 16.0, 6.0);
    let a = [[2.0 + t2.cos(), t1.sin()], [t1.sin() / 2.0, 3.0 + t1.cos()]];
    let b = [kp1 * (qd1 - t1) + qdpd1, kd2 * (qpd2 - qp2) + qdpd2];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let w1 = (b[0] * a[1][1] - a[0][1] * b[1]) / det;
    let w2 = (a[0][0] * b[1] - a[1][0] * b[0]) / det;
    [m1 * w1 + g3 * t1.cos(), m1 * w2 * t2.cos() + w1 * qp1]
}

fn two_joints() -> Vec<Joint> {
    (1..=2).map(|j| Joint { frame: j, q: format!("t{j}"), qp: format!("QP{j}"), limits: Limits::NONE }).collect()
}

fn close_to_expected(text: &str) {
    let v: Vec<f64> = text.split_whitespace().map(|x| x.parse().expect("a number")).collect();
    let e = solved_expected();
    assert!(v.len() == 2 && (0..2).all(|k| (v[k] - e[k]).abs() < 1e-12 * (1.0 + e[k].abs())), "{v:?} vs {e:?}");
}

/// The three controller modules accept a law with a solve in its middle (`ctc-operational` on an
/// arm without a symbolic inverse): Rust `torque` returns a `Result`, C an `int` status, and each
/// computes the torques of an independent evaluation (the 2×2 system by Cramer's rule).
#[test]
#[cfg_attr(not(all(have_rustc, have_gcc)), ignore = "needs rustc and gcc on PATH")]
fn a_law_with_a_solve_in_its_middle_compiles_and_computes() {
    let (g, opt, solve) = solved_law();
    let l = Listing::new("ctc", "ARM", &g, &opt).with_solve(Some(solve)).with_joints(two_joints());
    assert!(!l.inputs.iter().any(|i| i.name.starts_with("QDPC")), "the solve's results are not inputs");
    let dir = temp("solved");
    let rust = emit_rust(&l, RustMath::Std).text;
    assert!(rust.contains("-> Result<[f64; 2], SolveError> {"), "{rust}");
    let main = "#[path = \"law.rs\"]\nmod law;\nfn main() {\n    let mut params = law::Params::default();\n    \
        assert!(params.set(\"G3\", -9.81));\n    \
        let c = law::Controller::new(params, law::Gains::critically_damped([4.0, 3.0]));\n    \
        let s = law::State { q: [0.3, -0.4], qp: [-0.7, 0.6] };\n    \
        let r = law::Reference { q: [0.5, 0.1], qp: [0.2, -0.3], qdp: [1.5, -0.8] };\n    \
        let tau = c.torque(&s, &r).expect(\"not singular\");\n    \
        println!(\"{:?} {:?}\", tau[0], tau[1]);\n}\n";
    close_to_expected(&run_rust(&dir, &rust, main));

    let code = emit_c(&l);
    assert!(code.header.contains("int ARM_ctc_torque("), "{}", code.header);
    std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
    std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
    let main = "#include <math.h>\n#include <stdio.h>\n#include \"ARM_ctc_controller.h\"\nint main(void)\n{\n    \
        const ARM_ctc_limits l = ARM_CTC_LIMITS[1];\n    \
        if (l.lower != -INFINITY || l.upper != INFINITY || l.velocity != INFINITY || l.effort != INFINITY) return 4;\n    \
        ARM_ctc_controller c;\n    const double omega[2] = {4.0, 3.0};\n    \
        ARM_ctc_state s = {{0.3, -0.4}, {-0.7, 0.6}};\n    \
        ARM_ctc_reference r = {{0.5, 0.1}, {0.2, -0.3}, {1.5, -0.8}};\n    double tau[2];\n    \
        ARM_ctc_params_default(&c.params);\n    if (ARM_ctc_params_set(&c.params, \"G3\", -9.81)) return 2;\n    \
        ARM_ctc_gains_critically_damped(&c.gains, omega);\n    if (ARM_ctc_torque(&c, &s, &r, tau)) return 3;\n    \
        printf(\"%.17g %.17g\\n\", tau[0], tau[1]);\n    return 0;\n}\n";
    std::fs::write(dir.join("main.c"), main).unwrap();
    let args =
        ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", "main", "main.c", &code.source_name, "-lm"];
    let out = Command::new("gcc").args(args).current_dir(&dir).output().unwrap();
    assert!(out.status.success(), "{}\n{}", String::from_utf8_lossy(&out.stderr), code.source);
    let run = Command::new(dir.join("main")).output().unwrap();
    assert!(run.status.success(), "status {:?}", run.status);
    close_to_expected(&String::from_utf8_lossy(&run.stdout));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Python controller module of the law with a solve in its middle computes the torques of
/// the independent evaluation.
#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn a_law_with_a_solve_in_its_middle_runs_in_python() {
    let (g, opt, solve) = solved_law();
    let l = Listing::new("ctc", "ARM", &g, &opt).with_solve(Some(solve)).with_joints(two_joints());
    let src = emit_python(&l);
    let dir = temp("solved-python");
    std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
    let main = "import ARM_ctc_controller as law\nparams = law.Params()\nparams.set('G3', -9.81)\n\
        c = law.Controller(params, law.Gains.critically_damped([4.0, 3.0]))\n\
        tau = c.torque(law.State(q=[0.3, -0.4], qp=[-0.7, 0.6]), law.Reference(q=[0.5, 0.1], qp=[0.2, -0.3], qdp=[1.5, -0.8]))\n\
        print(repr(tau[0]), repr(tau[1]))\n";
    std::fs::write(dir.join("main.py"), main).unwrap();
    let run = Command::new("python3").arg("main.py").current_dir(&dir).output().unwrap();
    assert!(run.status.success(), "{}\n{}", String::from_utf8_lossy(&run.stderr), src.text);
    close_to_expected(&String::from_utf8_lossy(&run.stdout));
    let _ = std::fs::remove_dir_all(&dir);
}
