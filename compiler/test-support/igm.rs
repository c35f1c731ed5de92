//! Test support for the generated inverse geometric models (included by `#[path]` from the
//! tests of `robotc_codegen` and `robotc` and the benchmark of `robotc`): the conversion of a
//! `robotc_models` closed form into the emitters' [`robotc_codegen::igm::Program`] named after its
//! method, the reference answers of `ClosedForm::solve`, and the drivers that
//! compile and run the generated C, Rust and Python at input points and print, per point, the
//! count and the mask of failed conditions, then per solution its free mask and unknowns.

#![allow(dead_code)]

#[path = "compile.rs"]
mod compile;

pub use compile::{lit, run};

use robotc_codegen::igm::{self, Program};
use robotc_models::inverse_geometric::ClosedForm;
use robotc_symbolic::SymbolId;

/// The program of `cf` named after its method, borrowing its graph (the one conversion,
/// [`robotc_generate::igm::program`]).
pub fn program(cf: &ClosedForm) -> Program<'_> {
    robotc_generate::igm::program(cf, cf.method.id())
}

/// A model with its input points (in `Program::inputs` order).
pub struct Case {
    pub model: ClosedForm,
    pub points: Vec<Vec<f64>>,
}

/// The mask of the conditions `failed` of `p` (bit k: entry k of `Program::reason_table`).
pub fn failed_mask(p: &Program<'_>, failed: &[String]) -> u64 {
    let table = p.conditions();
    let bit = |t: &String| table.iter().position(|c| c == t).expect("a condition of the program").min(63);
    failed.iter().fold(0, |m, t| m | 1u64 << bit(t))
}

/// What `ClosedForm::solve` gives at `pt`: per point `count` and the mask of failed
/// conditions, then per solution `mask` and the unknowns.
pub fn expected(case: &Case) -> Vec<Vec<f64>> {
    let p = program(&case.model);
    let inputs = p.inputs();
    case.points
        .iter()
        .map(|pt| {
            let value = |s: SymbolId| inputs.iter().position(|i| i.symbol == s).map(|k| pt[k]);
            let sols = case.model.solve(&value).expect("the model evaluates");
            let mut v = vec![sols.solutions.len() as f64, failed_mask(&p, &sols.failed) as f64];
            for s in &sols.solutions {
                v.push(s.free.iter().map(|&k| (1u32 << k) as f64).sum());
                v.extend(&s.values);
            }
            v
        })
        .collect()
}

fn wrap(x: f64) -> f64 {
    let y = (x + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
    if y <= -std::f64::consts::PI { y + 2.0 * std::f64::consts::PI } else { y }
}

/// Compares a driver's numbers (per point: count and failed conditions, then per solution mask
/// and unknowns) with the reference to 1e-9 (revolute unknowns modulo 2π).
pub fn check(lang: &str, text: &str, cases: &[Case]) {
    let got: Vec<f64> = text
        .split_whitespace()
        .map(|t| t.parse::<f64>().unwrap_or_else(|_| panic!("{lang}: not a number: {t:?}\n{text}")))
        .collect();
    let mut i = 0;
    for case in cases {
        let revolute: Vec<bool> = case.model.unknowns.iter().map(|u| !u.prismatic).collect();
        let n = revolute.len();
        for (k, exp) in expected(case).iter().enumerate() {
            let at = |i: usize| *got.get(i).unwrap_or_else(|| panic!("{lang}: output too short"));
            let count = at(i);
            assert_eq!(
                count, exp[0],
                "{lang}: {} point {k}: {count} solutions, expected {}: {exp:?}",
                case.model.robot, exp[0]
            );
            assert_eq!(at(i + 1), exp[1], "{lang}: {} point {k}: the mask of failed conditions", case.model.robot);
            for j in 2..exp.len() {
                let (g, e) = (at(i + j), exp[j]);
                let slot = (j - 2) % (n + 1);
                let d = if slot > 0 && revolute[slot - 1] { wrap(g - e) } else { g - e };
                assert!(
                    d.abs() <= 1e-9 * e.abs().max(1.0),
                    "{lang}: {} point {k}: number {j} is {g}, expected {e} (expected {exp:?})",
                    case.model.robot
                );
            }
            i += exp.len();
        }
    }
    assert_eq!(i, got.len(), "{lang}: extra numbers");
}

/// A scratch directory of the inverse geometric models' tests.
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    compile::temp_dir(&format!("igm_{name}"))
}

// ---- drivers -------------------------------------------------------------------------------

pub fn run_c(cases: &[Case]) -> String {
    let dir = temp_dir("c");
    let mut driver = String::from("#include <stdio.h>\n");
    let mut body = String::new();
    let mut files = Vec::new();
    for case in cases {
        let p = program(&case.model);
        let code = igm::c::emit(&p);
        std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
        std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
        files.push(code.source_name.clone());
        driver.push_str(&format!("#include \"{}\"\n", code.header_name));
        let (f, n, max) = (&code.function, p.unknowns.len(), p.max_solutions());
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            body.push_str(&format!(
                "    {{\n        const double in[] = {{{}}};\n        double q[{max}][{n}];\n        unsigned m[{max}];\n        unsigned long long failed;\n        int k, j, c = {f}(in, q, m, &failed);\n        printf(\"%d %llu\\n\", c, failed);\n        for (k = 0; k < c; k++) {{\n            printf(\"%u\", m[k]);\n            for (j = 0; j < {n}; j++) printf(\" %.17g\", q[k][j]);\n            printf(\"\\n\");\n        }}\n    }}\n",
                vals.join(", ")
            ));
        }
    }
    driver.push_str(&format!("\nint main(void)\n{{\n{body}    return 0;\n}}\n"));
    std::fs::write(dir.join("driver.c"), driver).unwrap();
    let out = compile::gcc_driver(&dir, "-O2", &files);
    let _ = std::fs::remove_dir_all(&dir);
    out
}

pub fn run_rust(cases: &[Case]) -> String {
    let dir = temp_dir("rust");
    let mut main = String::new();
    let mut body = String::new();
    for (i, case) in cases.iter().enumerate() {
        let p = program(&case.model);
        let src = igm::rust::emit(&p, robotc_codegen::rust::RustMath::Std);
        let file = format!("m{i}.rs");
        std::fs::write(dir.join(&file), &src.text).unwrap();
        compile::rustc_check_lib(&dir, &file, i);
        main.push_str(&format!("#[path = \"{file}\"]\nmod m{i};\n"));
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            body.push_str(&format!(
                "    let s = m{i}::{}(&[{}]);\n    println!(\"{{}} {{}}\", s.count, s.failed);\n    for k in 0..s.count {{\n        print!(\"{{}}\", s.free[k]);\n        for v in s.q[k] {{\n            print!(\" {{v:e}}\");\n        }}\n        println!();\n    }}\n",
                src.function,
                vals.join(", ")
            ));
        }
    }
    main.push_str(&format!("\nfn main() {{\n{body}}}\n"));
    std::fs::write(dir.join("main.rs"), main).unwrap();
    run(&dir, "rustc", &["--edition", "2021", "-D", "warnings", "-O", "-o", "main", "main.rs"]);
    let out = run(&dir, "./main", &[]);
    let _ = std::fs::remove_dir_all(&dir);
    out
}

pub fn run_python(cases: &[Case]) -> String {
    let dir = temp_dir("python");
    let mut drv = String::from("import sys\nsys.path.insert(0, '.')\n");
    for (i, case) in cases.iter().enumerate() {
        let p = program(&case.model);
        let src = igm::python::emit(&p);
        std::fs::write(dir.join(format!("m{i}.py")), &src.text).unwrap();
        drv.push_str(&format!("import m{i}\n"));
        for pt in &case.points {
            let vals: Vec<String> = pt.iter().map(|v| lit(*v)).collect();
            drv.push_str(&format!(
                "s = m{i}.{}({})\nprint(len(s), s.failed)\nfor q, f in s:\n    print(f, *[repr(v) for v in q])\n",
                src.function,
                vals.join(", ")
            ));
        }
    }
    std::fs::write(dir.join("driver.py"), drv).unwrap();
    let out = run(&dir, "python3", &["driver.py"]);
    let _ = std::fs::remove_dir_all(&dir);
    out
}
