//! The singularity rule of the numeric solves ([`robotc_symbolic::solve::SINGULARITY_RULE`]) in
//! the generated code: a matrix that is singular only to working precision (its last pivot is a
//! rounding residue, not zero, so a zero-pivot test would solve it into entries ~1e16) is
//! reported by the compiled C, Rust and Python (`math` and numpy), and Octave and Fortran where
//! installed, as the evaluator's solve ([`robotc_symbolic::solve::solve_f64`]) reports it; a
//! regular matrix next to it gives status 0 and the evaluator's outputs.
//!
//! A is 3×3, computed by the generated code from the inputs: rows 1 and 2 are inputs, row 3 is
//! s·row1 + t·row2 (+ e on its diagonal): e = 0 is the singular configuration, e = 0.3 the
//! regular one. For Cholesky, A = G·Gᵀ + e·e3·e3ᵀ with G 3×2 (rank 2).

use std::path::{Path, PathBuf};
use std::process::Command;

use robotc_codegen::{Listing, c, fortran, matlab, python, rust};
use robotc_symbolic::solve::solve_f64;
use robotc_symbolic::{ExprId, Graph, LinearSolve, Optimized, Rhs, SolveMethod, SymbolKind, evaluate, optimize};

struct Case {
    g: Graph,
    opt: Optimized,
    /// The entries of A, row-major, as expressions over the inputs.
    a: Vec<ExprId>,
    method: SolveMethod,
}

fn names(p: &str) -> Vec<Vec<String>> {
    (1..=3).map(|r| (1..=3).map(|c| format!("{p}{r}{c}")).collect()).collect()
}

fn case(method: SolveMethod) -> Case {
    let mut g = Graph::new();
    let var = |g: &mut Graph, n: &str| g.var(n, SymbolKind::GENERIC);
    let (s, t, e) = (var(&mut g, "s"), var(&mut g, "t"), var(&mut g, "e"));
    let p: Vec<ExprId> = (1..=6).map(|k| var(&mut g, &format!("p{k}"))).collect();
    let mut a = vec![g.int(0); 9];
    match method {
        SolveMethod::Lu => {
            a[..6].copy_from_slice(&p);
            for c in 0..3 {
                let x = g.mul2(s, p[c]);
                let y = g.mul2(t, p[3 + c]);
                a[6 + c] = g.add2(x, y);
            }
        }
        SolveMethod::Cholesky => {
            // G rows: (p1, p2), (p3, p4), (s, t)
            let rows = [[p[0], p[1]], [p[2], p[3]], [s, t]];
            for i in 0..3 {
                for j in 0..3 {
                    let x = g.mul2(rows[i][0], rows[j][0]);
                    let y = g.mul2(rows[i][1], rows[j][1]);
                    a[3 * i + j] = g.add2(x, y);
                }
            }
        }
    }
    a[8] = g.add2(a[8], e);
    let outputs: Vec<(String, ExprId)> = names("A").into_iter().flatten().zip(a.iter().copied()).collect();
    let opt = optimize(&mut g, &outputs, &["*"], Default::default());
    Case { g, opt, a, method }
}

impl Case {
    fn listing(&self) -> Listing<'_> {
        let solve = LinearSolve {
            method: self.method,
            a: names("A"),
            b: Rhs::Identity,
            negate: false,
            x: names("X"),
            then: None,
        };
        Listing::new("inv", "sing", &self.g, &self.opt).with_solve(Some(solve))
    }

    /// The evaluator at `point` (the inputs in the listing's order): A by `evaluate`, then its
    /// solve; `None` when it is singular.
    fn evaluator(&self, point: &[f64]) -> Option<Vec<f64>> {
        let l = self.listing();
        let value = |s| l.inputs.iter().position(|i| i.symbol == s).map(|k| point[k]);
        let a = evaluate(&self.g, &self.a, &value).unwrap();
        let identity: Vec<f64> = (0..9).map(|k| if k % 4 == 0 { 1.0 } else { 0.0 }).collect();
        solve_f64(self.method, 3, 3, &a, &identity).ok()
    }

    /// The singular and the regular point, in the listing's input order.
    fn points(&self) -> [Vec<f64>; 2] {
        let l = self.listing();
        let at = |e: f64| -> Vec<f64> {
            l.inputs
                .iter()
                .map(|i| match i.name.as_str() {
                    "s" => 0.1,
                    "t" => 0.7,
                    "e" => e,
                    p => [0.3, -1.1, 0.45, 0.9, 0.2, -0.6][p[1..].parse::<usize>().unwrap() - 1],
                })
                .collect()
        };
        [at(0.0), at(0.3)]
    }
}

/// The expected lines of a driver: per point, the status, then (status 0) the outputs.
fn check(lang: &str, method: SolveMethod, text: &str, case: &Case) {
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    for (k, point) in case.points().iter().enumerate() {
        let status = lines.next().unwrap_or_else(|| panic!("{lang} {method:?}: output ends early:\n{text}"));
        match case.evaluator(point) {
            None => assert_eq!(status, "1", "{lang} {method:?}: point {k} is singular for the evaluator"),
            Some(x) => {
                assert_eq!(status, "0", "{lang} {method:?}: point {k} is regular for the evaluator");
                for (j, want) in x.iter().enumerate() {
                    let got: f64 = lines.next().unwrap().parse().unwrap();
                    assert!(
                        (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                        "{lang} {method:?} X[{j}]: {got} vs {want}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_rule_flags_a_rounding_residue_pivot_and_not_its_neighbour() {
    for method in [SolveMethod::Lu, SolveMethod::Cholesky] {
        let case = case(method);
        let [singular, regular] = case.points();
        let l = case.listing();
        let value = |s| l.inputs.iter().position(|i| i.symbol == s).map(|k| singular[k]);
        let a = evaluate(&case.g, &case.a, &value).unwrap();
        let identity: Vec<f64> = (0..9).map(|k| if k % 4 == 0 { 1.0 } else { 0.0 }).collect();
        let e = solve_f64(method, 3, 3, &a, &identity).unwrap_err();
        // the residue is not an exact zero: a zero-pivot test would not report it
        assert!(e.pivot != 0.0 && e.pivot.abs() <= e.tolerance, "{method:?}: {e:?}");
        assert!(case.evaluator(&regular).is_some(), "{method:?}");
    }
}

#[path = "../../test-support/compile.rs"]
mod compile;

use compile::run;

fn temp_dir(name: &str) -> PathBuf {
    compile::temp_dir(&format!("singular_{name}"))
}

fn list(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(", ")
}

#[test]
#[cfg_attr(not(have_gcc), ignore = "needs gcc on PATH")]
fn c_reports_the_singular_configuration() {
    for method in [SolveMethod::Lu, SolveMethod::Cholesky] {
        let case = case(method);
        let code = c::emit(&case.listing());
        let dir = temp_dir(&format!("c_{}", method.key()));
        std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
        std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
        let mut body = String::new();
        for p in case.points() {
            body.push_str(&format!(
                "    {{\n        const double in[{}] = {{{}}};\n        double out[9];\n        const int st = {}_array(in, out);\n        printf(\"%d\\n\", st);\n        if (st == 0) for (k = 0; k < 9; k++) printf(\"%.17g\\n\", out[k]);\n        else if (!isnan(out[0])) printf(\"not NaN\\n\");\n    }}\n",
                p.len(),
                list(&p),
                code.function
            ));
        }
        let driver = format!(
            "#include <stdio.h>\n#include <math.h>\n#include \"{}\"\nint main(void)\n{{\n    int k;\n{body}    return 0;\n}}\n",
            code.header_name
        );
        std::fs::write(dir.join("driver.c"), driver).unwrap();
        let args = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", "driver", "driver.c"];
        let mut args: Vec<&str> = args.to_vec();
        args.extend([code.source_name.as_str(), "-lm"]);
        run(&dir, "gcc", &args);
        check("C", method, &run(&dir, "./driver", &[]), &case);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "needs rustc on PATH")]
fn rust_reports_the_singular_configuration() {
    let dir = temp_dir("rust");
    let mut main = String::new();
    let mut body = String::new();
    let cases = [case(SolveMethod::Lu), case(SolveMethod::Cholesky)];
    for (k, case) in cases.iter().enumerate() {
        let src = rust::emit(&case.listing());
        let file = format!("m{k}.rs");
        std::fs::write(dir.join(&file), &src.text).unwrap();
        main.push_str(&format!("#[path = \"{file}\"]\nmod m{k};\n"));
        for p in case.points() {
            body.push_str(&format!(
                "    match m{k}::{}_array(&[{}]) {{\n        Ok(x) => {{\n            println!(\"0\");\n            for v in x {{\n                println!(\"{{v:e}}\");\n            }}\n        }}\n        Err(m{k}::SolveError) => println!(\"1\"),\n    }}\n",
                src.function,
                list(&p)
            ));
        }
        body.push_str("    println!(\"--\");\n");
    }
    main.push_str(&format!("fn main() {{\n{body}}}\n"));
    std::fs::write(dir.join("main.rs"), main).unwrap();
    run(&dir, "rustc", &["--edition", "2021", "-D", "warnings", "-o", "main", "main.rs"]);
    let out = run(&dir, "./main", &[]);
    for (case, text) in cases.iter().zip(out.split("--")) {
        check("Rust", case.method, text, case);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A Python script that prints, per point, the status then the outputs; `numpy` selects the
/// numpy module.
fn python_script(dir: &Path, case: &Case, numpy: bool) -> String {
    let src = if numpy { python::emit_numpy(&case.listing()) } else { python::emit(&case.listing()) };
    std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
    let module = src.file_name.trim_end_matches(".py").to_string();
    let mut s = format!("import {module}\n");
    for p in case.points() {
        s.push_str(&format!(
            "try:\n    x = {module}.{}({})\n    print(0)\n    for v in x:\n        print(repr(float(v)))\nexcept ZeroDivisionError:\n    print(1)\n",
            src.function,
            list(&p)
        ));
    }
    s
}

#[test]
#[cfg_attr(not(have_python3), ignore = "needs python3 on PATH")]
fn python_reports_the_singular_configuration() {
    for numpy in [false, true] {
        if numpy && Command::new("python3").args(["-c", "import numpy"]).output().is_ok_and(|o| !o.status.success()) {
            continue;
        }
        for method in [SolveMethod::Lu, SolveMethod::Cholesky] {
            let case = case(method);
            let dir = temp_dir(&format!("python_{}_{numpy}", method.key()));
            std::fs::write(dir.join("check.py"), python_script(&dir, &case, numpy)).unwrap();
            let lang = if numpy { "numpy" } else { "Python" };
            check(lang, method, &run(&dir, "python3", &["check.py"]), &case);
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}

#[test]
#[cfg_attr(not(have_octave), ignore = "octave is not on PATH (CI installs it)")]
fn octave_reports_the_singular_configuration() {
    for method in [SolveMethod::Lu, SolveMethod::Cholesky] {
        let case = case(method);
        let dir = temp_dir(&format!("octave_{}", method.key()));
        let src = matlab::emit(&case.listing());
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        let outs: Vec<String> = (0..9).map(|k| format!("o{k}")).collect();
        let mut drv = String::new();
        for p in case.points() {
            drv.push_str(&format!(
                "try\n  [{}] = {}({});\n  printf(\"0\\n\");\n  printf(\"%.17g\\n\", [{}]);\ncatch err\n  printf(\"1\\n\");\nend\n",
                outs.join(", "),
                src.function,
                list(&p),
                outs.join(", ")
            ));
        }
        std::fs::write(dir.join("driver.m"), drv).unwrap();
        check("Octave", method, &run(&dir, "octave", &["--no-gui", "--quiet", "--no-init-file", "driver.m"]), &case);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
#[cfg_attr(not(have_gfortran), ignore = "gfortran is not on PATH (CI installs it)")]
fn fortran_reports_the_singular_configuration() {
    for method in [SolveMethod::Lu, SolveMethod::Cholesky] {
        let case = case(method);
        let dir = temp_dir(&format!("fortran_{}", method.key()));
        let src = fortran::emit(&case.listing());
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        let mut body = String::new();
        for p in case.points() {
            let mut args: Vec<String> = p.iter().map(|v| format!("{v:e}").replace('e', "d")).collect();
            args.extend((1..=9).map(|k| format!("o({k})")));
            args.push("info".into());
            body.push_str(&format!("  call {}( &\n      {})\n", src.function, args.join(", &\n      ")));
            body.push_str("  write(*, '(i1)') info\n  if (info == 0) then\n    do k = 1, 9\n      write(*, '(es25.17)') o(k)\n    end do\n  end if\n");
        }
        let prog = format!(
            "program driver\n  use {}_mod\n  implicit none\n  real(8) :: o(9)\n  integer :: k, info\n{body}end program driver\n",
            src.function
        );
        std::fs::write(dir.join("driver.f90"), prog).unwrap();
        let args = ["-std=f2008", "-Wall", "-Werror", "-ffree-line-length-132", "-o", "driver"];
        let mut args: Vec<&str> = args.to_vec();
        args.extend([src.file_name.as_str(), "driver.f90"]);
        run(&dir, "gfortran", &args);
        check("Fortran", method, &run(&dir, "./driver", &[]), &case);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// A listing that divides (no solve): y = x/(a + b − c), z = x/(a·b). At a = 0.1, b = 0.2,
/// c = 0.3 the sum a + b − c is a rounding residue (5.6e−17, not 0): the evaluator's rule for a
/// 1×1 pivot (|d| ≤ 3·ε·(|a| + |b| + |c|)) calls it zero, and so must the generated code (a
/// zero test would return y ≈ 1.8e16); at c = 0.25 the status is 0 and y, z are the evaluator's.
struct Quotient {
    g: Graph,
    opt: Optimized,
    /// a + b − c, and the outputs.
    d: ExprId,
    outputs: [ExprId; 2],
}

fn quotient() -> Quotient {
    let mut g = Graph::new();
    let [a, b, c, x] = ["a", "b", "c", "x"].map(|n| g.var(n, SymbolKind::GENERIC));
    let ab = g.add2(a, b);
    let d = g.sub(ab, c);
    let y = g.div(x, d);
    let p = g.mul2(a, b);
    let z = g.div(x, p);
    let opt = optimize(&mut g, &[("y".into(), y), ("z".into(), z)], &["*"], Default::default());
    Quotient { g, opt, d, outputs: [y, z] }
}

impl Quotient {
    fn listing(&self) -> Listing<'_> {
        Listing::new("quot", "sing", &self.g, &self.opt)
    }

    /// The singular point (a residue) and the regular one, as (a, b, c, x).
    fn points() -> [[f64; 4]; 2] {
        [[0.1, 0.2, 0.3, 1.0], [0.1, 0.2, 0.25, 1.0]]
    }

    /// The evaluator at `p`: `None` when a + b − c is zero to working precision by the rule of
    /// the solves for a 1×1 pivot with the magnitude |a| + |b| + |c|; else y and z.
    fn evaluator(&self, p: &[f64; 4]) -> Option<Vec<f64>> {
        let l = self.listing();
        assert_eq!(l.inputs.iter().map(|i| i.name.as_str()).collect::<Vec<_>>(), ["a", "b", "c", "x"]);
        let value = |s| l.inputs.iter().position(|i| i.symbol == s).map(|k| p[k]);
        let d = evaluate(&self.g, &[self.d], &value).unwrap()[0];
        let magnitude = p[0].abs() + p[1].abs() + p[2].abs();
        if robotc_symbolic::solve::singular_pivot(
            SolveMethod::Lu,
            d,
            robotc_symbolic::solve::pivot_tolerance(3, magnitude),
        ) {
            return None;
        }
        Some(evaluate(&self.g, &self.outputs, &value).unwrap())
    }

    /// The expected lines of a driver, per point the status then (status 0) y and z.
    fn check(&self, lang: &str, text: &str) {
        let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
        for (k, p) in Self::points().iter().enumerate() {
            let status = lines.next().unwrap_or_else(|| panic!("{lang}: output ends early:\n{text}"));
            match self.evaluator(p) {
                None => assert_eq!(status, "1", "{lang}: point {k} is singular for the evaluator:\n{text}"),
                Some(want) => {
                    assert_eq!(status, "0", "{lang}: point {k} is regular for the evaluator:\n{text}");
                    for (j, want) in want.iter().enumerate() {
                        let got: f64 = lines.next().unwrap().parse().unwrap();
                        assert!(
                            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                            "{lang} output {j}: {got} vs {want}"
                        );
                    }
                }
            }
        }
        assert_eq!(lines.next(), None, "{lang}: {text}");
    }
}

#[test]
fn the_quotient_s_singular_point_is_a_residue_and_its_neighbour_is_regular() {
    let q = quotient();
    let [singular, regular] = Quotient::points();
    let l = q.listing();
    let value = |s| l.inputs.iter().position(|i| i.symbol == s).map(|k| singular[k]);
    assert_ne!(evaluate(&q.g, &[q.d], &value).unwrap()[0], 0.0, "a zero test would not report it");
    assert!(q.evaluator(&singular).is_none() && q.evaluator(&regular).is_some());
}

#[test]
#[cfg_attr(not(have_gcc), ignore = "needs gcc on PATH")]
fn c_reports_a_zero_denominator() {
    let q = quotient();
    let code = c::emit(&q.listing());
    let dir = temp_dir("c_quotient");
    std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
    std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
    let mut body = String::new();
    for p in Quotient::points() {
        body.push_str(&format!(
            "    {{\n        const double in[4] = {{{}}};\n        double out[2];\n        const int st = {}_array(in, out);\n        printf(\"%d\\n\", st);\n        if (st == 0) for (k = 0; k < 2; k++) printf(\"%.17g\\n\", out[k]);\n        else if (!isnan(out[0]) || !isnan(out[1])) printf(\"not NaN\\n\");\n    }}\n",
            list(&p),
            code.function
        ));
    }
    let driver = format!(
        "#include <stdio.h>\n#include <math.h>\n#include \"{}\"\nint main(void)\n{{\n    int k;\n{body}    return 0;\n}}\n",
        code.header_name
    );
    std::fs::write(dir.join("driver.c"), driver).unwrap();
    let args = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", "driver", "driver.c"];
    run(&dir, "gcc", &[&args[..], &[code.source_name.as_str(), "-lm"]].concat());
    q.check("C", &run(&dir, "./driver", &[]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "needs rustc on PATH")]
fn rust_reports_a_zero_denominator() {
    let q = quotient();
    let src = rust::emit(&q.listing());
    let dir = temp_dir("rust_quotient");
    std::fs::write(dir.join("m.rs"), &src.text).unwrap();
    let mut body = String::new();
    for p in Quotient::points() {
        body.push_str(&format!(
            "    match m::{}_array(&[{}]) {{\n        Ok(x) => {{\n            println!(\"0\");\n            for v in x {{\n                println!(\"{{v:e}}\");\n            }}\n        }}\n        Err(m::SolveError) => println!(\"1\"),\n    }}\n",
            src.function,
            list(&p)
        ));
    }
    std::fs::write(dir.join("main.rs"), format!("#[path = \"m.rs\"]\nmod m;\nfn main() {{\n{body}}}\n")).unwrap();
    run(&dir, "rustc", &["--edition", "2021", "-D", "warnings", "-o", "main", "main.rs"]);
    q.check("Rust", &run(&dir, "./main", &[]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_python3), ignore = "needs python3 on PATH")]
fn python_reports_a_zero_denominator() {
    let q = quotient();
    for numpy in [false, true] {
        if numpy && Command::new("python3").args(["-c", "import numpy"]).output().is_ok_and(|o| !o.status.success()) {
            continue;
        }
        let dir = temp_dir(&format!("python_quotient_{numpy}"));
        let src = if numpy { python::emit_numpy(&q.listing()) } else { python::emit(&q.listing()) };
        std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
        let module = src.file_name.trim_end_matches(".py");
        let mut s = format!("import {module}\n");
        for p in Quotient::points() {
            s.push_str(&format!(
                "try:\n    x = {module}.{}({})\n    print(0)\n    for v in x:\n        print(repr(float(v)))\nexcept ZeroDivisionError:\n    print(1)\n",
                src.function,
                list(&p)
            ));
        }
        std::fs::write(dir.join("check.py"), s).unwrap();
        q.check(if numpy { "numpy" } else { "Python" }, &run(&dir, "python3", &["check.py"]));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
#[cfg_attr(not(have_octave), ignore = "octave is not on PATH (CI installs it)")]
fn octave_reports_a_zero_denominator() {
    let q = quotient();
    let dir = temp_dir("octave_quotient");
    let src = matlab::emit(&q.listing());
    std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
    let mut drv = String::new();
    for p in Quotient::points() {
        drv.push_str(&format!(
            "try\n  [o0, o1] = {}({});\n  printf(\"0\\n\");\n  printf(\"%.17g\\n\", [o0, o1]);\ncatch err\n  printf(\"1\\n\");\nend\n",
            src.function,
            list(&p)
        ));
    }
    std::fs::write(dir.join("driver.m"), drv).unwrap();
    q.check("Octave", &run(&dir, "octave", &["--no-gui", "--quiet", "--no-init-file", "driver.m"]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(not(have_gfortran), ignore = "gfortran is not on PATH (CI installs it)")]
fn fortran_reports_a_zero_denominator() {
    let q = quotient();
    let dir = temp_dir("fortran_quotient");
    let src = fortran::emit(&q.listing());
    std::fs::write(dir.join(&src.file_name), &src.text).unwrap();
    let mut body = String::new();
    for p in Quotient::points() {
        let args: Vec<String> = p.iter().map(|v| format!("{v:e}").replace('e', "d")).collect();
        body.push_str(&format!("  call {}({}, o(1), o(2), info)\n", src.function, args.join(", ")));
        body.push_str("  write(*, '(i1)') info\n  if (info == 0) then\n    write(*, '(es25.17)') o(1)\n    write(*, '(es25.17)') o(2)\n  else if (.not. (ieee_is_nan(o(1)) .and. ieee_is_nan(o(2)))) then\n    write(*, '(a)') 'not NaN'\n  end if\n");
    }
    let prog = format!(
        "program driver\n  use, intrinsic :: ieee_arithmetic, only: ieee_is_nan\n  use {}_mod\n  implicit none\n  real(8) :: o(2)\n  integer :: info\n{body}end program driver\n",
        src.function
    );
    std::fs::write(dir.join("driver.f90"), prog).unwrap();
    let args = ["-std=f2008", "-Wall", "-Werror", "-ffree-line-length-132", "-o", "driver"];
    run(&dir, "gfortran", &[&args[..], &[src.file_name.as_str(), "driver.f90"]].concat());
    q.check("Fortran", &run(&dir, "./driver", &[]));
    let _ = std::fs::remove_dir_all(&dir);
}
