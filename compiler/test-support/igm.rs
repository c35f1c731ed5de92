//! Test support for the generated inverse geometric models (included by `#[path]` from the
//! tests of `robotc_codegen` and `robotc` and the benchmark of `robotc`): the conversion of a
//! `robotc_models` closed form into the emitters' [`robotc_codegen::igm::Program`] field by field
//! (the CLI has its own), the reference answers of `ClosedForm::solve`, and the drivers that
//! compile and run the generated C, Rust and Python at input points and print, per point, the
//! count and the mask of failed conditions, then per solution its free mask and unknowns.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

use robotc_codegen::igm::{self, Program};
use robotc_models::inverse_geometric::{ClosedForm, EquationType, Named, StepSolve};
use robotc_symbolic::SymbolId;

/// The program of `cf`, borrowing its graph.
pub fn program(cf: &ClosedForm) -> Program<'_> {
    let named = |n: &Named| igm::Named { name: n.name.clone(), symbol: n.symbol, expr: n.expr };
    let steps = cf
        .steps
        .iter()
        .map(|s| igm::Step {
            solves: s.solves.clone(),
            equation: match s.equation {
                EquationType::Paul(k) => igm::Equation::Paul(k),
                EquationType::Pieper(k) => igm::Equation::Pieper(k),
                EquationType::Loop => igm::Equation::Loop,
            },
            source: s.source.clone(),
            equations: s.equations.clone(),
            intermediates: s.intermediates.iter().map(named).collect(),
            guards: s.guards.iter().map(|g| igm::Guard { symbol: g.symbol, text: g.text.clone() }).collect(),
            free: s.free.as_ref().map(|f| igm::Free { zero: f.zero.clone(), unknown: f.unknown, text: f.text.clone() }),
            solve: match &s.solve {
                StepSolve::Branches(bs) => igm::Solve::Branches(
                    bs.iter()
                        .map(|b| igm::Branch {
                            label: b.label.clone(),
                            nonzero: b.nonzero.clone(),
                            values: b.values.clone(),
                        })
                        .collect(),
                ),
                StepSolve::Roots(r) => igm::Solve::Roots(igm::Roots {
                    coefficients: r.coefficients.clone(),
                    root: r.root,
                    half_angle: r.half_angle,
                    values: r.values.clone(),
                    nonzero: r.nonzero.clone(),
                }),
            },
        })
        .collect();
    Program {
        model: cf.method.id().to_string(),
        robot: cf.robot.clone(),
        graph: &cf.graph,
        unknowns: cf
            .unknowns
            .iter()
            .map(|u| igm::Unknown { name: u.name.clone(), symbol: u.symbol, prismatic: u.prismatic })
            .collect(),
        preamble: cf.preamble.iter().map(named).collect(),
        steps,
        notes: cf.notes.clone(),
    }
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

// ---- tools ---------------------------------------------------------------------------------

pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("robotc_igm_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn run(dir: &Path, program: &str, args: &[&str]) -> String {
    let out = Command::new(program).args(args).current_dir(dir).output().unwrap_or_else(|e| panic!("{program}: {e}"));
    assert!(
        out.status.success(),
        "{program} {args:?} failed in {}:\n{}\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

pub fn lit(x: f64) -> String {
    format!("{x:e}")
}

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
    let mut args = vec!["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-o", "driver", "driver.c"];
    args.extend(files.iter().map(String::as_str));
    args.push("-lm");
    run(&dir, "gcc", &args);
    let out = run(&dir, "./driver", &[]);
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
        run(
            &dir,
            "rustc",
            &[
                "--edition",
                "2021",
                "--crate-type",
                "lib",
                "-D",
                "warnings",
                "--emit",
                "metadata",
                "-o",
                &format!("lib{i}.rmeta"),
                &file,
            ],
        );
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
