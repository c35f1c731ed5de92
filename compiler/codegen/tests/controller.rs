//! The controller emitters (`robotc_codegen::controller`): the classification of a law's
//! inputs into `State`, `Reference`, `Gains` and `Params`, and the generated modules compile
//! (Rust with `-D warnings`, C with `-Wall -Wextra -Werror -pedantic`) and compute the law.

use std::path::PathBuf;
use std::process::Command;

use robotc_codegen::controller::{Class, Joint, Role, classify, emit_c, emit_python, emit_rust};
use robotc_codegen::rust::RustMath;
use robotc_codegen::{Format, Listing, files};
use robotc_symbolic::optimize::{Options, optimize};
use robotc_symbolic::{Graph, Optimized, SymbolKind};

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

fn joints() -> Vec<Joint> {
    vec![Joint { frame: 1, q: "t1".into(), qp: "QP1".into() }]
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
    // without the robot's joints, those the inputs name
    let bare = Listing::new("ctc", "ARM", &g, &opt);
    assert_eq!(classify(&bare).joints, joints());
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

fn have(tool: &str) -> bool {
    Command::new(tool).arg("--version").output().is_ok_and(|o| o.status.success())
}

/// [`have`], but a tool named in `ROBOTC_REQUIRE_TOOLS` (comma-separated; CI sets it) must be
/// here: its absence fails the test instead of skipping it (as in tests/emit.rs).
fn have_required(tool: &str) -> bool {
    let found = have(tool);
    let required = std::env::var("ROBOTC_REQUIRE_TOOLS").unwrap_or_default();
    assert!(
        found || !required.split(',').any(|t| t.trim() == tool),
        "{tool} is required (ROBOTC_REQUIRE_TOOLS) but absent"
    );
    found
}

/// The value of the law at the test point.
fn expected() -> f64 {
    let (t1, qp1, m1, g3, fs1, qd1, qpd1, qdpd1, kp1, kd1) = (0.3, -0.7, 2.5, -9.81, 0.4, 0.5, 0.2, 1.5, 16.0, 8.0);
    m1 * g3 * f64::cos(t1) - fs1 /* sign(QP1) = -1 */ + kp1 * (qd1 - t1) + kd1 * (qpd1 - qp1) + qdpd1
}

#[test]
fn the_rust_module_compiles_and_computes_the_law() {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    if !have(&rustc) {
        eprintln!("rustc not found: skipped");
        return;
    }
    let (g, opt) = law();
    let l = Listing::new("ctc", "ARM", &g, &opt).with_joints(joints());
    let dir = temp("rust");
    std::fs::write(dir.join("law.rs"), emit_rust(&l, RustMath::Std).text).unwrap();
    let main = "#[path = \"law.rs\"]\nmod law;\nfn main() {\n    let mut params = law::Params::default();\n    \
        assert!(params.set(\"G3\", -9.81) && params.set(\"FS1\", 0.4) && !params.set(\"KP1\", 1.0));\n    \
        let c = law::Controller::new(params, law::Gains::critically_damped([4.0]));\n    \
        let s = law::State { q: [0.3], qp: [-0.7] };\n    \
        let r = law::Reference { q: [0.5], qp: [0.2], qdp: [1.5] };\n    \
        println!(\"{:?}\", c.torque(&s, &r)[0]);\n}\n";
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let out = Command::new(&rustc)
        .args(["--edition", "2024", "-D", "warnings", "-o"])
        .arg(dir.join("main"))
        .arg(dir.join("main.rs"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let run = Command::new(dir.join("main")).output().unwrap();
    let v: f64 = String::from_utf8_lossy(&run.stdout).trim().parse().expect("a number");
    assert!((v - expected()).abs() < 1e-12, "{v} vs {}", expected());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_c_module_compiles_warning_free_and_computes_the_law() {
    if !have("gcc") {
        eprintln!("gcc not found: skipped");
        return;
    }
    let (g, opt) = law();
    let l = Listing::new("ctc", "ARM", &g, &opt).with_joints(joints());
    let code = emit_c(&l);
    let dir = temp("c");
    std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
    std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
    let main = "#include <stdio.h>\n#include \"ARM_ctc_controller.h\"\nint main(void)\n{\n    \
        ARM_ctc_controller c;\n    const double omega[1] = {4.0};\n    ARM_ctc_state s = {{0.3}, {-0.7}};\n    \
        ARM_ctc_reference r = {{0.5}, {0.2}, {1.5}};\n    double tau[1];\n    \
        ARM_ctc_params_default(&c.params);\n    \
        if (ARM_ctc_params_set(&c.params, \"G3\", -9.81) || ARM_ctc_params_set(&c.params, \"FS1\", 0.4)) return 2;\n    \
        if (!ARM_ctc_params_set(&c.params, \"KP1\", 1.0)) return 3;\n    \
        ARM_ctc_gains_critically_damped(&c.gains, omega);\n    ARM_ctc_torque(&c, &s, &r, tau);\n    \
        printf(\"%.17g\\n\", tau[0]);\n    return 0;\n}\n";
    std::fs::write(dir.join("main.c"), main).unwrap();
    let out = Command::new("gcc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-o",
            "main",
            "main.c",
            &code.source_name,
            "-lm",
        ])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let run = Command::new(dir.join("main")).output().unwrap();
    assert!(run.status.success());
    let v: f64 = String::from_utf8_lossy(&run.stdout).trim().parse().expect("a number");
    assert!((v - expected()).abs() < 1e-12, "{v} vs {}", expected());
    // the same program as C++ (a ros2_control plugin): the header's `extern "C"` links it to
    // the object gcc compiled
    if have_required("g++") {
        let c = |args: &[&str], program: &str| {
            let out = Command::new(program).args(args).current_dir(&dir).output().unwrap();
            assert!(out.status.success(), "{program}: {}", String::from_utf8_lossy(&out.stderr));
        };
        c(&["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c", "-o", "law.o", &code.source_name], "gcc");
        c(
            &[
                "-std=c++17",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-x",
                "c++",
                "-o",
                "main_cpp",
                "main.c",
                "-x",
                "none",
                "law.o",
                "-lm",
            ],
            "g++",
        );
        let run = Command::new(dir.join("main_cpp")).output().unwrap();
        assert!(run.status.success());
        let v: f64 = String::from_utf8_lossy(&run.stdout).trim().parse().expect("a number");
        assert!((v - expected()).abs() < 1e-12, "C++: {v} vs {}", expected());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_python_module_has_the_typed_api_and_computes_the_law() {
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
    if !have_required("python3") {
        eprintln!("note: python3 not found: the Python controller module was not run");
        return;
    }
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
        print(repr(tau[0]))\n";
    std::fs::write(dir.join("main.py"), main).unwrap();
    let run = Command::new("python3").arg("main.py").current_dir(&dir).output().unwrap();
    assert!(run.status.success(), "{}\n{}", String::from_utf8_lossy(&run.stderr), src.text);
    let v: f64 = String::from_utf8_lossy(&run.stdout).trim().parse().expect("a number");
    assert!((v - expected()).abs() < 1e-12, "{v} vs {}", expected());
    let _ = std::fs::remove_dir_all(&dir);
}
