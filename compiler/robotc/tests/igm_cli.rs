//! The inverse geometric models end to end (`robotc eval --model pau|pie|igm|ragn`, `robotc
//! model --model pau|igm`, `robotc build`): poses made by `robotc eval --model fgm` at known
//! configurations, solved, and every solution put back through `fgm`.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::{Value, json};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robotc-igm-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `robotc eval FILE --values` (the values written to `dir/name.json`) with `args`: the JSON
/// printed, or the exit code and standard error.
fn eval(dir: &Path, name: &str, file: &str, args: &[&str], values: &Value) -> Result<Value, (Option<i32>, String)> {
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, values.to_string()).unwrap();
    let mut all = vec!["eval", file];
    all.extend(args);
    all.extend(["--values", path.to_str().unwrap()]);
    let out = robotc(&all);
    if out.status.code() == Some(0) {
        Ok(serde_json::from_str(&stdout(&out)).unwrap_or_else(|e| panic!("{e}: {}", stdout(&out))))
    } else {
        Err((out.status.code(), stderr(&out)))
    }
}

/// The pose `SX … PZ` of frame `frame` at `q` (and parameter values) by `robotc eval --model fgm`.
fn fgm_pose(dir: &Path, file: &str, frame: usize, q: &Value) -> BTreeMap<String, f64> {
    let frames = format!("0:{frame}");
    let t = eval(dir, "fgm", file, &["--model", "fgm", "--frames", &frames], q).expect("fgm");
    let mut pose = BTreeMap::new();
    for (c, col) in ["S", "N", "A", "P"].iter().enumerate() {
        for (r, axis) in ["X", "Y", "Z"].iter().enumerate() {
            pose.insert(format!("{col}{axis}"), t[format!("T0T{frame}{}{}", r + 1, c + 1)].as_f64().unwrap());
        }
    }
    pose
}

fn to_json(map: &BTreeMap<String, f64>) -> Value {
    Value::Object(map.iter().map(|(k, v)| (k.clone(), json!(v))).collect())
}

fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y <= -PI { y + 2.0 * PI } else { y }
}

/// Whether `solution` has the joint values `q` (angles modulo 2π).
fn is(solution: &Value, q: &[(&str, f64)]) -> bool {
    q.iter().all(|(n, v)| solution[*n].as_f64().is_some_and(|x| wrap(x - v).abs() < 1e-8))
}

fn solutions(answer: &Value) -> &Vec<Value> {
    answer["solutions"].as_array().unwrap_or_else(|| panic!("no solutions list: {answer}"))
}

const RX90: &str = "std/robots/rx90.symo";

/// Configurations of the RX-90 in general position.
fn rx90_configurations() -> Vec<Vec<(&'static str, f64)>> {
    let names = ["t1", "t2", "t3", "t4", "t5", "t6"];
    [[0.3, -0.4, 0.9, 0.5, 0.7, -1.2], [-2.1, 1.3, -0.6, 2.4, -1.1, 0.35]]
        .iter()
        .map(|q| names.iter().copied().zip(q.iter().copied()).collect())
        .collect()
}

fn q_json(q: &[(&str, f64)]) -> Value {
    Value::Object(q.iter().map(|(n, v)| (n.to_string(), json!(v))).collect())
}

/// Paul's method, the automatic choice and the numeric general method on the RX-90: the eight
/// solutions of a pose in general position, the original configuration among them, each
/// putting the end effector back at the pose (through `fgm`).
#[test]
fn rx90_solutions_contain_the_original_and_reproduce_the_pose() {
    let dir = scratch("rx90");
    let configurations = rx90_configurations();
    let poses: Vec<BTreeMap<String, f64>> =
        configurations.iter().map(|q| fgm_pose(&dir, RX90, 6, &q_json(q))).collect();
    let list = json!({ "poses": poses.iter().map(to_json).collect::<Vec<_>>() });
    for (model, method) in [("pau", Some("paul")), ("igm", None), ("ragn", Some("general"))] {
        let answer = eval(&dir, "poses", RX90, &["--model", model], &list).expect(model);
        if let Some(m) = method {
            assert_eq!(answer["method"], m);
        }
        if model == "igm" {
            assert!(answer["why"].as_str().is_some_and(|w| !w.is_empty()), "igm says why: {answer}");
        }
        let answers = answer["poses"].as_array().expect("one answer per pose");
        for ((q, pose), answer) in configurations.iter().zip(&poses).zip(answers) {
            let sols = solutions(answer);
            assert_eq!(sols.len(), 8, "{model}: {answer}");
            assert!(sols.iter().any(|s| is(s, q)), "{model}: {q:?} not among {answer}");
            for s in sols {
                assert!(s.get("free").is_none(), "{model}: {s}");
                let back = fgm_pose(&dir, RX90, 6, s);
                for (k, v) in pose {
                    assert!((back[k] - v).abs() < 1e-9, "{model}: {k} {} vs {v} at {s}", back[k]);
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Out of reach: an empty list and the condition that failed.
#[test]
fn a_pose_out_of_reach_is_an_empty_list_with_a_reason() {
    let dir = scratch("reach");
    let near = fgm_pose(&dir, RX90, 6, &q_json(&rx90_configurations()[0]));
    let mut far = near.clone();
    far.insert("PX".into(), 2.0);
    let list = json!({ "poses": [to_json(&far), to_json(&near)] });
    for model in ["pau", "ragn"] {
        let answer = eval(&dir, "far", RX90, &["--model", model], &list).expect(model);
        let (far, near) = (&answer["poses"][0], &answer["poses"][1]);
        assert_eq!(solutions(far).len(), 0, "{model}: {answer}");
        assert!(far["reason"].as_str().is_some_and(|r| !r.is_empty()), "{model}: {answer}");
        // a reachable pose has no reason
        assert!(!solutions(near).is_empty() && near.get("reason").is_none(), "{model}: {answer}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// rot(z,φ) rot(x,θ) rot(z,ψ) as rows, by matrix products (5.5.4).
fn euler_rows(phi: f64, theta: f64, psi: f64) -> [[f64; 3]; 3] {
    let rz = |t: f64| [[t.cos(), -t.sin(), 0.0], [t.sin(), t.cos(), 0.0], [0.0, 0.0, 1.0]];
    let rx = |t: f64| [[1.0, 0.0, 0.0], [0.0, t.cos(), -t.sin()], [0.0, t.sin(), t.cos()]];
    let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| {
        let mut m = [[0.0; 3]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = (0..3).map(|k| a[r][k] * b[k][c]).sum();
            }
        }
        m
    };
    mul(mul(rz(phi), rx(theta)), rz(psi))
}

/// The three ways of giving the orientation (5.5.4) give the same solutions: the twelve
/// elements, n and a (s = n × a), the Euler angles φ, θ, ψ.
#[test]
fn euler_angles_and_n_a_give_the_solutions_of_the_matrix() {
    let dir = scratch("forms");
    let (phi, theta, psi) = (0.4, 1.1, -0.7);
    let m = euler_rows(phi, theta, psi);
    let p = [("PX", 0.35), ("PY", -0.2), ("PZ", 0.3)];
    let mut matrix: BTreeMap<String, f64> = p.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    let mut n_a = matrix.clone();
    for (c, col) in ["S", "N", "A"].iter().enumerate() {
        for (r, axis) in ["X", "Y", "Z"].iter().enumerate() {
            matrix.insert(format!("{col}{axis}"), m[r][c]);
            if c > 0 {
                n_a.insert(format!("{col}{axis}"), m[r][c]);
            }
        }
    }
    let mut euler: BTreeMap<String, f64> = p.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    euler.extend([("PHI".to_string(), phi), ("THETA".to_string(), theta), ("PSI".to_string(), psi)]);
    let list = json!({ "poses": [to_json(&matrix), to_json(&n_a), to_json(&euler)] });
    let answer = eval(&dir, "forms", RX90, &["--model", "pau"], &list).unwrap();
    let reference = &answer["poses"][0];
    assert!(!solutions(reference).is_empty(), "a reachable pose: {reference}");
    for (k, name) in [(1, "n_a"), (2, "euler")] {
        let (a, b) = (solutions(&answer["poses"][k]), solutions(reference));
        assert_eq!(a.len(), b.len(), "{name}");
        for (x, y) in a.iter().zip(b) {
            for q in ["t1", "t2", "t3", "t4", "t5", "t6"] {
                assert!((x[q].as_f64().unwrap() - y[q].as_f64().unwrap()).abs() < 1e-12, "{name}: {x} vs {y}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `ragn` takes a list of poses and answers each, in order.
#[test]
fn ragn_answers_each_of_three_poses() {
    let dir = scratch("ragn");
    let configurations =
        [rx90_configurations()[0].clone(), rx90_configurations()[1].clone(), rx90_configurations()[0].clone()];
    let mut poses: Vec<Value> = Vec::new();
    for (k, q) in configurations.iter().enumerate() {
        let mut pose = fgm_pose(&dir, RX90, 6, &q_json(q));
        if k == 2 {
            pose.insert("PZ".into(), 3.0); // out of reach
        }
        poses.push(to_json(&pose));
    }
    let answer = eval(&dir, "poses", RX90, &["--model", "ragn"], &json!({ "poses": poses })).unwrap();
    assert_eq!(answer["method"], "general");
    let answers = answer["poses"].as_array().expect("one answer per pose");
    assert_eq!(answers.len(), 3);
    for (k, q) in configurations.iter().enumerate().take(2) {
        let sols = solutions(&answers[k]);
        assert_eq!(sols.len(), 8, "pose {k}");
        assert!(sols.iter().any(|s| is(s, q)), "pose {k}");
    }
    assert!(solutions(&answers[2]).is_empty() && answers[2]["reason"].is_string(), "{}", answers[2]);
    // at most ten poses (5.5.4)
    let eleven: Vec<Value> = (0..11).map(|_| poses[0].clone()).collect();
    let (code, err) = eval(&dir, "eleven", RX90, &["--model", "ragn"], &json!({ "poses": eleven })).unwrap_err();
    assert_eq!(code, Some(2));
    assert!(err.contains("at most 10"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A singular wrist (θ5 = 0): θ4 and θ6 are no longer separate, the solution is a family in
/// θ4 (reported at 0), and still reproduces the pose.
#[test]
fn a_singular_wrist_is_a_family_with_its_free_joint() {
    let dir = scratch("wrist");
    let q = [("t1", 0.3), ("t2", -0.4), ("t3", 0.9), ("t4", 0.5), ("t5", 0.0), ("t6", -1.2)];
    let pose = fgm_pose(&dir, RX90, 6, &q_json(&q));
    let answer = eval(&dir, "wrist", RX90, &["--model", "pau"], &to_json(&pose)).unwrap();
    let families: Vec<&Value> = solutions(&answer).iter().filter(|s| s.get("free").is_some()).collect();
    assert!(!families.is_empty(), "{answer}");
    for s in families {
        assert_eq!(s["free"], json!(["t4"]), "{s}");
        let mut q = s.clone();
        q.as_object_mut().unwrap().remove("free");
        let back = fgm_pose(&dir, RX90, 6, &q);
        for (k, v) in &pose {
            assert!((back[k] - v).abs() < 1e-9, "{k} at {s}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The SR400 (a parallelogram loop, 2.3.8): the chain to the end effector 6 is solved, θ7
/// follows from the loop; the original configuration (θ3 from the loop's own explicit
/// solution, `loop-solution`) is among the solutions.
#[test]
fn sr400_solutions_give_the_loop_joint_too() {
    let dir = scratch("sr400");
    let file = "std/robots/sr400.symo";
    let lengths = json!({"d2": 0.3, "d3": 0.7, "d4": 0.25, "RL4": 0.8, "d8": 0.35});
    let mut q = lengths.clone();
    for (n, v) in [("t1", 0.3), ("t2", -0.4), ("t4", 0.5), ("t5", 0.7), ("t6", -1.2), ("t7", 0.6)] {
        q[n] = json!(v);
    }
    let loops = eval(&dir, "loops", file, &["--model", "loop-solution"], &q).unwrap();
    q["t3"] = loops["Q3"].clone();
    let mut pose = fgm_pose(&dir, file, 6, &q);
    for (k, v) in lengths.as_object().unwrap() {
        pose.insert(k.clone(), v.as_f64().unwrap());
    }
    let original: Vec<(&str, f64)> =
        ["t1", "t2", "t3", "t4", "t5", "t6", "t7"].iter().map(|n| (*n, q[*n].as_f64().unwrap())).collect();
    for model in ["igm", "ragn"] {
        let answer = eval(&dir, "pose", file, &["--model", model], &to_json(&pose)).expect(model);
        let sols = solutions(&answer);
        assert!(sols.iter().any(|s| is(s, &original)), "{model}: {original:?} not among {answer}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A general 6R (no closed form): `igm` says why it takes the general method, its numeric
/// solutions hold the original configuration; as a model it is the symbolic `rag` listing.
#[test]
fn the_automatic_choice_falls_back_to_the_general_method() {
    let dir = scratch("general");
    let file = "tests/fixtures/igm/robots.symo";
    let q = [("t1", 0.4), ("t2", -0.9), ("t3", 1.3), ("t4", 0.2), ("t5", -0.5), ("t6", 2.1)];
    let t = eval(&dir, "fgm", file, &["--robot", "General6R", "--model", "fgm"], &q_json(&q)).unwrap();
    let pose: BTreeMap<String, f64> = ["S", "N", "A", "P"]
        .iter()
        .enumerate()
        .flat_map(|(c, col)| {
            let t = &t;
            ["X", "Y", "Z"]
                .iter()
                .enumerate()
                .map(move |(r, axis)| (format!("{col}{axis}"), t[format!("T0T6{}{}", r + 1, c + 1)].as_f64().unwrap()))
        })
        .collect();
    let answer = eval(&dir, "pose", file, &["--robot", "General6R", "--model", "igm"], &to_json(&pose)).unwrap();
    assert_eq!(answer["method"], "general");
    assert!(answer["why"].as_str().is_some_and(|w| w.contains("Paul")), "{answer}");
    assert!(solutions(&answer).iter().any(|s| is(s, &q)), "{answer}");
    let out = robotc(&["model", file, "--robot", "General6R", "--model", "igm", "--stop", "4"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stderr(&out).contains("the general method"), "{}", stderr(&out));
    assert!(stdout(&out).contains("B11="), "the matrices of (A1-4): {}", stdout(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Errors name what is wrong and what to do: a chain Paul's method cannot solve, a pose that
/// is not a rotation, a pose that is incomplete, a model that has no code, seven unknowns.
#[test]
fn refusals_and_bad_poses_are_clear_errors() {
    let dir = scratch("refusals");
    let pose = fgm_pose(&dir, RX90, 6, &q_json(&rx90_configurations()[0]));
    let general = "tests/fixtures/igm/robots.symo";
    let (code, err) =
        eval(&dir, "g", general, &["--robot", "General6R", "--model", "pau"], &to_json(&pose)).unwrap_err();
    assert_eq!(code, Some(2));
    assert!(err.contains("Paul's method cannot solve General6R") && err.contains("--model rag"), "{err}");

    let mut skew = pose.clone();
    skew.remove("SX");
    skew.remove("SY");
    skew.remove("SZ");
    skew.insert("NX".into(), pose["NX"] + 0.01);
    let (code, err) = eval(&dir, "skew", RX90, &["--model", "pau"], &to_json(&skew)).unwrap_err();
    assert_eq!(code, Some(2));
    assert!(err.contains("n is not a unit vector"), "{err}");

    let mut partial = pose.clone();
    partial.remove("PZ");
    let (_, err) = eval(&dir, "partial", RX90, &["--model", "pau"], &to_json(&partial)).unwrap_err();
    assert!(err.contains("PZ"), "{err}");

    let out = robotc(&["model", RX90, "--model", "ragn"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("robotc eval --model ragn"), "{}", stderr(&out));

    // a loop whose joints off the direct path have no closed form (2.3.8): the refusal names
    // the loop, its joints and the obstacle
    let loops = "compiler/models/tests/fixtures/igm_loops/four_unknowns.symo";
    let out = robotc(&["model", loops, "--robot", "PlanarFourUnknowns", "--model", "igm", "--link", "3"]);
    assert_eq!(out.status.code(), Some(2));
    let text = stderr(&out);
    assert!(text.contains("loop `drive`") && text.contains("t4, t5, t6, t7") && text.contains("fix only 3"), "{text}");

    let iiwa = "std/robots/kuka_iiwa7.symo";
    let (_, err) = eval(&dir, "iiwa", iiwa, &["--model", "pau"], &to_json(&pose)).unwrap_err();
    assert!(err.contains("--known"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The C and Python that `robotc model --model pau` writes give the solutions of `robotc eval`
/// at a pose, in the same order (C compiled with -Wall -Wextra -Werror).
#[test]
#[cfg_attr(not(have_python3), ignore = "python3 is not on PATH")]
fn emitted_c_and_python_agree_with_eval() {
    let dir = scratch("code");
    let pose = fgm_pose(&dir, RX90, 6, &q_json(&rx90_configurations()[1]));
    let answer = eval(&dir, "pose", RX90, &["--model", "pau"], &to_json(&pose)).unwrap();
    let expected: Vec<Vec<f64>> = solutions(&answer)
        .iter()
        .map(|s| ["t1", "t2", "t3", "t4", "t5", "t6"].iter().map(|q| s[*q].as_f64().unwrap()).collect())
        .collect();
    let names = ["SX", "SY", "SZ", "NX", "NY", "NZ", "AX", "AY", "AZ", "PX", "PY", "PZ"];
    let args: Vec<String> = names.iter().map(|n| format!("{:?}", pose[*n])).collect();
    let compare = |label: &str, printed: &str| {
        let got: Vec<Vec<f64>> =
            printed.lines().map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect()).collect();
        assert_eq!(got.len(), expected.len(), "{label}: {printed}");
        for (g, e) in got.iter().zip(&expected) {
            for (x, y) in g.iter().zip(e) {
                assert!((x - y).abs() < 1e-9, "{label}: {g:?} vs {e:?}");
            }
        }
    };
    let out = robotc(&["model", RX90, "--model", "pau", "--format", "c", "-o", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let driver = format!(
        "#include <stdio.h>\n#include \"RX90_pau.h\"\nint main(void) {{\n    double in[RX90_pau_INPUTS];\n    \
         RX90_pau_defaults(in);\n    const double pose[12] = {{{}}};\n    for (int i = 0; i < 12; i++) in[i] = pose[i];\n    \
         double q[RX90_pau_MAX][RX90_pau_N];\n    unsigned free_mask[RX90_pau_MAX];\n    int n = RX90_pau(in, q, free_mask, NULL);\n    \
         for (int k = 0; k < n; k++) {{\n        for (int j = 0; j < RX90_pau_N; j++) printf(\"%.17g \", q[k][j]);\n        \
         printf(\"\\n\");\n    }}\n    return 0;\n}}\n",
        args.join(", ")
    );
    std::fs::write(dir.join("main.c"), driver).unwrap();
    let cc = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-o", "igm", "main.c", "RX90_pau.c", "-lm"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(cc.status.success(), "{}", stderr(&cc));
    compare("c", &stdout(&Command::new(dir.join("igm")).output().unwrap()));

    let python = robotc(&["model", RX90, "--model", "pau", "--format", "python"]);
    std::fs::write(dir.join("rx90_pau.py"), stdout(&python)).unwrap();
    let script = format!(
        "import rx90_pau\nfor q, free in rx90_pau.pau({}):\n    print(' '.join(repr(x) for x in q))\n",
        args.join(", ")
    );
    let run = Command::new("python3").arg("-c").arg(&script).current_dir(&dir).output().unwrap();
    assert!(run.status.success(), "{}", stderr(&run));
    compare("python", &stdout(&run));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A project in a scratch directory: the RX-90 and the manifest `manifest`.
fn rx90_project(name: &str, manifest: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::copy(repo().join(RX90), dir.join("rx90.symo")).unwrap();
    std::fs::write(dir.join("robotc.toml"), manifest).unwrap();
    dir
}

/// `robotc build ARGS` in `dir`.
fn build(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).arg("build").args(args).current_dir(dir).output().unwrap()
}

/// `robotc build` builds the inverse geometric models a manifest names, with their options.
#[test]
fn build_accepts_the_inverse_geometric_models() {
    let dir = rx90_project(
        "build",
        "[[robot]]\nfile = \"rx90.symo\"\nmodels = [\"pau\"]\nlanguages = [\"c\"]\n\n\
         [[robot.model]]\nmodel = \"igm\"\nlanguages = [\"c\"]\ndir = \"auto\"\n\n\
         [[robot.model]]\nmodel = \"pau\"\nknown = [\"t1\"]\nsatisfy = \"s,n,a,P\"\nlanguages = [\"listing\"]\ndir = \"known\"\n\n\
         [[robot.model]]\nmodel = \"rag\"\nstop = \"4\"\nlanguages = [\"c\"]\ndir = \"rag\"\n",
    );
    let out = build(&dir, &["--quiet"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(dir.join("generated/c/RX90_pau.c").exists());
    // the automatic choice is named after the model asked for; the method it chose is in the header
    let auto = std::fs::read_to_string(dir.join("generated/auto/RX90_igm.h")).unwrap();
    assert!(auto.contains("Model igm of robot RX90: the inverse geometric model by Pieper's method"), "{auto}");
    assert!(dir.join("generated/auto/RX90_igm.c").exists());
    // t1 held known: an input of the model, not an unknown
    let known = std::fs::read_to_string(dir.join("generated/known/rx90_pau.pau")).unwrap();
    assert!(known.contains("Paul's method") && known.contains("Number of operations"), "{known}");
    assert!(known.contains("Unknowns (5)") && known.contains("] t1:"), "{known}");
    // the symbolic general method through the listing emitters
    let rag = std::fs::read_to_string(dir.join("generated/rag/RX90_rag.h")).unwrap();
    assert!(rag.contains("B11"), "{rag}");
    // the numeric general method has nothing to build
    std::fs::write(dir.join("robotc.toml"), "[[robot]]\nfile = \"rx90.symo\"\nmodels = [\"ragn\"]\n").unwrap();
    let out = build(&dir, &["--quiet"]);
    assert_ne!(out.status.code(), Some(0));
    assert!(stderr(&out).contains("robotc eval --model ragn"), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `pau`, `pie` and `igm` targets share a directory: each writes the files of its own name, and
/// the generated C of all three compiles and links together.
#[test]
fn build_names_the_inverse_geometric_files_after_the_model_asked_for() {
    let dir = rx90_project(
        "build-names",
        "[[robot]]\nfile = \"rx90.symo\"\nmodels = [\"pau\", \"pie\", \"igm\"]\nlanguages = [\"c\", \"listing\"]\n",
    );
    let out = build(&dir, &["--quiet"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    for (model, method) in [("pau", "Paul's method"), ("pie", "Pieper's method"), ("igm", "Pieper's method")] {
        let h = std::fs::read_to_string(dir.join(format!("generated/c/RX90_{model}.h"))).unwrap();
        assert!(h.contains(&format!("Model {model} of robot RX90: the inverse geometric model by {method}")), "{h}");
        let listing = std::fs::read_to_string(dir.join(format!("generated/listing/rx90_{model}.{model}"))).unwrap();
        assert!(listing.contains(method), "{listing}");
    }
    let main = "#include \"RX90_pau.h\"\n#include \"RX90_pie.h\"\n#include \"RX90_igm.h\"\n\
                int main(void) { return RX90_pau_MAX + RX90_pie_MAX != 2 * RX90_igm_MAX; }\n";
    std::fs::write(dir.join("generated/c/main.c"), main).unwrap();
    let cc = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-o", "all", "main.c", "RX90_pau.c", "RX90_pie.c"])
        .args(["RX90_igm.c", "-lm"])
        .current_dir(dir.join("generated/c"))
        .output()
        .unwrap();
    assert!(cc.status.success(), "{}", stderr(&cc));
    let run = Command::new(dir.join("generated/c/all")).output().unwrap();
    assert_eq!(run.status.code(), Some(0), "8 solutions each");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two targets that would write one file: a diagnostic on the second (naming both), its files
/// not written, the first target's left as they are, and the build fails, again on a rebuild.
#[test]
fn build_reports_two_targets_that_write_one_file() {
    let dir = rx90_project(
        "build-clash",
        "[[robot]]\nfile = \"rx90.symo\"\nmodels = [\"pau\"]\nlanguages = [\"c\"]\n\n\
         [[robot.model]]\nmodel = \"pau\"\nknown = [\"t1\"]\nsatisfy = \"s,n,a,P\"\nlanguages = [\"c\"]\n",
    );
    for run in ["first", "again"] {
        let out = build(&dir, &[]);
        assert_eq!(out.status.code(), Some(2), "{run}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(err.contains("`c/RX90_pau.h` is written by two targets") && err.contains("(line 3) and"), "{err}");
        assert!(err.contains("another `dir`"), "{err}");
        let h = std::fs::read_to_string(dir.join("generated/c/RX90_pau.h")).unwrap();
        assert!(h.contains("Unknowns (6)"), "{run}: the first target's file: {h}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The editor's code lens generates the inverse geometric model as `robotc model --model igm`
/// writes it, byte for byte (the listing and the C files), whichever method the automatic
/// choice takes: Pieper (RX-90; the SR400 with its loop joints), Paul (UR5), the general
/// method (a general 6R).
#[test]
fn the_code_lens_generates_what_robotc_model_writes() {
    use robotc_ide::{AnalysisHost, GenerateCommand, LensCommand};
    let dir = scratch("lens");
    let fixture = "tests/fixtures/igm/robots.symo";
    let cases = [
        (RX90, "RX90", "Pieper's method"),
        ("std/robots/ur5.symo", "UR5", "Paul's method"),
        ("std/robots/sr400.symo", "SR400", "Pieper's method"),
        (fixture, "General6R", ""),
    ];
    for (file, robot, method) in cases {
        let out_dir = dir.join(robot);
        for format in ["listing", "c"] {
            let o = out_dir.to_str().unwrap();
            let out = robotc(&["model", file, "--robot", robot, "--model", "igm", "--format", format, "-o", o]);
            assert_eq!(out.status.code(), Some(0), "{robot} {format}: {}", stderr(&out));
        }
        let mut written: Vec<(String, String)> = std::fs::read_dir(&out_dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (e.file_name().to_string_lossy().into_owned(), std::fs::read_to_string(e.path()).unwrap())
            })
            .collect();
        written.sort();

        let path = repo().join(file).canonicalize().unwrap();
        let mut host = AnalysisHost::new(&repo().canonicalize().unwrap());
        host.set_file_text(&path, std::fs::read_to_string(&path).unwrap());
        let analysis = host.analysis();
        let lens = analysis.code_lenses(&path).unwrap().into_iter().find_map(|l| match l.command {
            Some(LensCommand::Generate(c)) if c.robot == robot && c.model == "igm" => Some((l.title, c)),
            _ => None,
        });
        let (title, command) = lens.unwrap_or_else(|| panic!("{robot}: no inverse geometric model lens"));
        assert!(title.contains(if method.is_empty() { "the general method" } else { method }), "{title}");
        assert_eq!(command, GenerateCommand { file: path.clone(), robot: robot.to_string(), model: "igm".into() });
        let mut generated = analysis.generate(&command).unwrap().unwrap_or_else(|e| panic!("{robot}: {e}"));
        generated.sort();
        let names = |v: &[(String, String)]| v.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
        assert_eq!(names(&generated), names(&written), "{robot}");
        assert!(names(&written).iter().all(|n| n.contains("_igm.")), "named after the model: {:?}", names(&written));
        for ((name, got), (_, want)) in generated.iter().zip(&written) {
            assert!(got == want, "{robot}: {name} differs from `robotc model`'s:\n{got}\n----\n{want}");
        }
        if !method.is_empty() {
            let listing = &written.iter().find(|(n, _)| n.ends_with(".igm")).unwrap().1;
            assert!(listing.contains(method), "{listing}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
