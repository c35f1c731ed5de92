//! The generated closed-form inverse geometric model of the RX-90 (`std/robots/rx90.symo`, the
//! automatic choice: Pieper's method), compiled and run in C, Rust and Python: at poses made by
//! U0 = F1 … F6 at seeded random q (8 solutions each), at a singular wrist (t5 = 0: a family,
//! its free joint flagged) and out of reach (P moved 1000 m away: none), every language gives
//! the solutions, count, free masks and failed conditions of `ClosedForm::solve` to 1e-9; the
//! reason of an empty answer is the same in `robotc eval` and the generated Python; the numpy
//! format runs over arrays of poses.

use std::process::Command;

use robotc_models::inverse_geometric::{Choice, ClosedForm, Problem, Request, automatic, problem};

#[path = "../../test-support/igm.rs"]
mod support;
use support::{Case, check, expected, program, run_c, run_python, run_rust};

fn rx90() -> (Problem, ClosedForm) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../std/robots/rx90.symo");
    let db = robotc_db::RootDatabase::new();
    let text = std::fs::read_to_string(&path).expect("rx90.symo");
    let file = robotc_db::SourceFile::new(&db, path.display().to_string(), String::new(), text);
    let loc = robotc_db::queries::robots(&db, file)[0];
    let robot = robotc_db::queries::robot_ir(&db, loc).clone().expect("the RX-90 lowers");
    let prob = problem(&robot, &Request::default()).expect("the RX-90's IGM problem");
    match automatic(&prob) {
        Ok(Choice::ClosedForm(cf)) => (prob, cf),
        Ok(Choice::General(why)) => panic!("no closed form for the RX-90: {why}"),
        Err(r) => panic!("no closed form for the RX-90: {r}"),
    }
}

/// The RX-90's model and its points: U0 at seeded q (t5 = 0 for the last two), then one out of
/// reach.
fn case() -> Case {
    let (prob, model) = rx90();
    assert!(prob.preamble.is_empty(), "Z = E = I: the inputs are U0");
    let p = program(&model);
    let inputs = p.inputs();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        -3.0 + 6.0 * (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut points = Vec::new();
    for k in 0..10 {
        let mut q: Vec<f64> = (0..6).map(|_| next()).collect();
        if k >= 8 {
            q[4] = 0.0;
        }
        let u0 = prob.u0_at(&q, &|_| None).expect("U0 evaluates");
        let mut pt: Vec<f64> = inputs
            .iter()
            .map(|i| {
                let b = i.name.as_bytes();
                match (b.len(), "SNAP".find(b[0] as char), "XYZ".find(*b.get(1).unwrap_or(&b'?') as char)) {
                    (2, Some(col), Some(row)) => u0[row][col],
                    _ => i.value.expect("the other inputs have values in the spec"),
                }
            })
            .collect();
        if k == 9 {
            pt[9] += 1000.0; // PX: out of reach
        }
        points.push(pt);
    }
    Case { model, points }
}

#[test]
fn the_case_has_eight_solutions_a_family_and_none() {
    let c = case();
    let e = expected(&c);
    let counts: Vec<f64> = e.iter().map(|v| v[0]).collect();
    assert!(counts[..8].iter().all(|&n| n == 8.0), "{counts:?}");
    let n = c.model.unknowns.len();
    let masks: Vec<f64> = e[8].iter().skip(1).step_by(n + 1).copied().collect();
    assert!(counts[8] >= 1.0 && masks.iter().any(|&m| m > 0.0), "the singular wrist is a family: {:?}", e[8]);
    assert_eq!(counts[9], 0.0, "out of reach");
}

#[test]
#[cfg_attr(not(have_gcc), ignore = "gcc is not on PATH")]
fn c_gives_the_solutions_of_the_model() {
    let cases = [case()];
    check("C", &run_c(&cases), &cases);
}

#[test]
#[cfg_attr(not(have_rustc), ignore = "rustc is not on PATH")]
fn rust_gives_the_solutions_of_the_model() {
    let cases = [case()];
    check("Rust", &run_rust(&cases), &cases);
}

#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn python_gives_the_solutions_of_the_model() {
    let cases = [case()];
    check("Python", &run_python(&cases), &cases);
}

/// `robotc model … --model igm --format FORMAT -o dir`: the files written, `(name, text)`.
fn generated(format: &str, dir: &std::path::Path) -> Vec<(String, String)> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../std/robots/rx90.symo");
    let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
        .args(["model", path.to_str().unwrap(), "--model", "igm", "--format", format, "-o", dir.to_str().unwrap()])
        .output()
        .expect("robotc runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut files: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "py"))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap()))
        .collect();
    files.sort();
    files
}

/// The pose inputs of point `pt` as `robotc eval --values` reads them.
fn pose_values(p: &robotc_codegen::igm::Program<'_>, pt: &[f64]) -> serde_json::Value {
    let map: serde_json::Map<String, serde_json::Value> =
        p.inputs().iter().zip(pt).take(12).map(|(i, v)| (i.name.clone(), serde_json::json!(v))).collect();
    serde_json::Value::Object(map)
}

/// For every point (reachable, singular, out of reach), `robotc eval --model igm` and the
/// Python that `robotc model --model igm --format python` writes give the same reason (none
/// where there are solutions), and the mask the module returns is that of the model's failed
/// conditions.
#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn robotc_eval_and_the_generated_python_give_the_same_reason() {
    let c = case();
    let p = program(&c.model);
    let dir = std::env::temp_dir().join(format!("robotc_igm_reason_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let files = generated("python", &dir);
    assert_eq!(files.len(), 1, "one module: {:?}", files.iter().map(|f| &f.0).collect::<Vec<_>>());
    let (module, text) = &files[0];
    let function = text
        .lines()
        .find_map(|l| l.strip_prefix("def ").filter(|l| !l.starts_with("robotc_")))
        .and_then(|l| l.split('(').next())
        .expect("the function");
    let mut driver = format!("import sys\nsys.path.insert(0, '.')\nimport {module} as m\nf = m.{function}\n");
    let mut evals = Vec::new();
    for (k, pt) in c.points.iter().enumerate() {
        let values = dir.join(format!("pose{k}.json"));
        std::fs::write(&values, pose_values(&p, pt).to_string()).unwrap();
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../std/robots/rx90.symo");
        let out = Command::new(env!("CARGO_BIN_EXE_robotc"))
            .args(["eval", path.to_str().unwrap(), "--model", "igm", "--values", values.to_str().unwrap()])
            .output()
            .expect("robotc runs");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let answer: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        evals.push(answer["reason"].as_str().unwrap_or("-").to_string());
        let args: Vec<String> = pt.iter().map(|v| format!("{v:e}")).collect();
        driver.push_str(&format!("s = f({})\nprint(s.failed)\nprint(s.reason() or '-')\n", args.join(", ")));
    }
    std::fs::write(dir.join("driver.py"), driver).unwrap();
    let out = Command::new("python3").arg("driver.py").current_dir(&dir).output().expect("python3 runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let inputs = p.inputs();
    for (k, pt) in c.points.iter().enumerate() {
        let value = |s: robotc_symbolic::SymbolId| inputs.iter().position(|i| i.symbol == s).map(|j| pt[j]);
        let sols = c.model.solve(&value).unwrap();
        assert_eq!(lines[2 * k], support::failed_mask(&p, &sols.failed).to_string(), "point {k}: the mask");
        assert_eq!(lines[2 * k + 1], evals[k], "point {k}: the reason of robotc eval and of the generated Python");
    }
    assert!(evals[9].starts_with("no solution: "), "the pose out of reach says why: {}", evals[9]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--format numpy` writes the module with the function over arrays of poses; at the points
/// stacked as arrays it gives the solutions, counts, masks and failed conditions of the model.
#[test]
#[cfg_attr(not(have_numpy), ignore = "python3 cannot import numpy (CI installs it from PyPI)")]
fn the_numpy_format_runs_over_arrays_of_poses() {
    let c = case();
    let p = program(&c.model);
    let dir = std::env::temp_dir().join(format!("robotc_igm_numpy_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let files = generated("numpy", &dir);
    assert_eq!(files.len(), 1);
    let (module, text) = &files[0];
    let function = text
        .lines()
        .find_map(|l| l.strip_prefix("def ").filter(|l| l.contains("_numpy(")))
        .and_then(|l| l.split('(').next())
        .expect("the numpy function");
    let columns: Vec<String> = (0..p.inputs().len())
        .map(|k| {
            format!("np.array([{}])", c.points.iter().map(|pt| format!("{:e}", pt[k])).collect::<Vec<_>>().join(", "))
        })
        .collect();
    let driver = format!(
        "import sys\nsys.path.insert(0, '.')\nimport numpy as np\nimport {module} as m\nq, count, free, failed = m.{function}({})\nfor i in range(count.size):\n    print(count[i], failed[i])\n    for k in range(count[i]):\n        print(free[i, k], *[repr(float(v)) for v in q[i, k]])\n",
        columns.join(", ")
    );
    std::fs::write(dir.join("driver.py"), driver).unwrap();
    let out = Command::new("python3").arg("driver.py").current_dir(&dir).output().expect("python3 runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    check("numpy", &String::from_utf8(out.stdout).unwrap(), std::slice::from_ref(&c));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The work is shared (`robotc_codegen::igm`'s `share`): the sine and cosine of each solved
/// joint are computed once (at most one of each per unknown, where the model as given has them
/// in every expression), and the shared program, which the listing prints and counts, needs
/// fewer operations than the model as given; the code computing it gives the model's solutions
/// (the tests above).
#[test]
fn the_listing_and_the_code_share_sines_cosines_and_intermediates() {
    let c = case();
    let p = program(&c.model);
    let given = robotc_symbolic::count_ops_tree(p.graph, &p.expressions());
    let shared = p.operation_count();
    let n = p.unknowns.len() as u64;
    assert!(given.sin > n && given.cos > n, "the RX-90's model as given repeats them: {given}");
    assert!(shared.sin <= n && shared.cos <= n, "{shared}");
    assert!(shared.add < given.add && shared.mul < given.mul, "{shared} vs {given}");
    let listing = robotc_codegen::igm::listing::emit(&p);
    assert!(listing.contains(&shared.to_string()), "the listing counts the shared program:\n{listing}");
    assert!(listing.contains("S1=sin(t1)") && listing.contains("C1=cos(t1)"), "{listing}");
}
