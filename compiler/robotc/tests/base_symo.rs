//! `robotc base --symo`, the base robot written as `.symo` (SYMORO+'s `*base.par`), for every std
//! robot and example: it checks without errors and without missing-unit warnings (W0303), keeps
//! the description's frame names (a composite joint's `j4.1` as `j4_1`) and its parameters'
//! values, and — the base parameters preserve the torques — its inverse dynamic model `dyn`
//! gives the source's torques at random states. Robots whose inertial parameters are symbolic
//! are first given random numeric ones (a variant of the file), so that the base parameters are
//! numbers and both robots can be evaluated.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robotc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robotc")).args(args).current_dir(repo()).output().expect("robotc runs")
}

fn ok(args: &[&str]) -> Output {
    let out = robotc(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

fn json(args: &[&str]) -> Value {
    serde_json::from_slice(&ok(args).stdout).unwrap_or_else(|e| panic!("{args:?}: {e}"))
}

fn descriptions() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["std/robots", "examples", "examples/loads"] {
        for entry in std::fs::read_dir(repo().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "symo") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// A small deterministic generator (the test needs no seed file).
struct Lcg(u64);

impl Lcg {
    /// Uniform in [lo, hi).
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

const UNITS: [(&str, &str); 13] = [
    ("XX", " kg*m^2"),
    ("XY", " kg*m^2"),
    ("XZ", " kg*m^2"),
    ("YY", " kg*m^2"),
    ("YZ", " kg*m^2"),
    ("ZZ", " kg*m^2"),
    ("MX", " kg*m"),
    ("MY", " kg*m"),
    ("MZ", " kg*m"),
    ("M", " kg"),
    ("IA", ""),
    ("FV", ""),
    ("FS", ""),
];

/// Random inertial parameters of a rigid body, keyed as [`UNITS`]: a mass, a centre of mass
/// near the origin and principal moments a + b, a + c, b + c (the triangle inequality holds), moved
/// to the frame origin (XX = Ixx + m(cy² + cz²), XY = −m·cx·cy, MX = m·cx, …), so that the front
/// end's physical checks (E0506) accept them whichever of them the description keeps.
fn random_body(rng: &mut Lcg) -> BTreeMap<&'static str, f64> {
    let m = rng.next(1.0, 2.0);
    let c = [rng.next(-0.05, 0.05), rng.next(-0.05, 0.05), rng.next(-0.05, 0.05)];
    let (a, b, d) = (rng.next(0.3, 0.6), rng.next(0.3, 0.6), rng.next(0.3, 0.6));
    let com = [b + d, a + d, a + b];
    let mut body = BTreeMap::from([
        ("XX", com[0] + m * (c[1] * c[1] + c[2] * c[2])),
        ("YY", com[1] + m * (c[0] * c[0] + c[2] * c[2])),
        ("ZZ", com[2] + m * (c[0] * c[0] + c[1] * c[1])),
        ("XY", -m * c[0] * c[1]),
        ("XZ", -m * c[0] * c[2]),
        ("YZ", -m * c[1] * c[2]),
        ("MX", m * c[0]),
        ("MY", m * c[1]),
        ("MZ", m * c[2]),
        ("M", m),
    ]);
    for key in ["IA", "FV", "FS"] {
        body.insert(key, rng.next(0.05, 1.0));
    }
    body
}

/// The source with random numbers for its parameters without a value and for the general
/// inertial symbols (`XX3`, …) of the links it does not declare itself.
fn numeric_variant(source: &str, table: &Value, rng: &mut Lcg) -> String {
    let mut source: String = source
        .lines()
        .map(|line| {
            let code = line.split("//").next().unwrap_or(line);
            if code.trim_start().starts_with("param ") && !code.contains('=') {
                format!("{} = {:.4}\n", code.trim_end(), rng.next(0.2, 0.8))
            } else {
                format!("{line}\n")
            }
        })
        .collect();
    let mut blocks = String::new();
    for link in table["links"].as_array().unwrap() {
        let (j, name) = (link["j"].as_u64().unwrap(), link["name"].as_str().unwrap());
        if link["massless"].as_bool().unwrap() || name.contains('.') {
            continue;
        }
        let body = random_body(rng);
        let fields: Vec<String> = UNITS
            .iter()
            .filter(|(key, _)| link[key].as_str() == Some(&format!("{key}{j}")))
            .map(|(key, unit)| format!("{key} = {:.9}{unit}", body[key]))
            .collect();
        let declared = format!("link {name} {{");
        if fields.is_empty() {
            continue;
        } else if source.contains(&declared) {
            // the general fields the description left are added to its block
            source = source.replacen(&declared, &format!("{declared} {},", fields.join(", ")), 1);
        } else if !source.contains(&format!("link {name} ")) {
            blocks.push_str(&format!("    link {name} {{ {} }}\n", fields.join(", ")));
        }
    }
    let end = source.rfind('}').expect("a robot");
    format!("{}{blocks}{}", &source[..end], &source[end..])
}

/// Every name a table's cells use (joint variables, parameters without a value, gravity,
/// wrench and base symbols), with a random value, the parameters with a value left out.
fn random_values(table: &Value, rng: &mut Lcg) -> BTreeMap<String, f64> {
    let valued: Vec<&str> = table["params"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| !p["value"].is_null())
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    let mut names = Vec::new();
    collect_names(table, &mut names);
    let mut out = BTreeMap::new();
    for name in names {
        if name != "pi" && !valued.contains(&name.as_str()) {
            let v = rng.next(-1.0, 1.0);
            out.entry(name).or_insert(v);
        }
    }
    out
}

fn collect_names(v: &Value, out: &mut Vec<String>) {
    match v {
        Value::String(s) => {
            for word in s.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
                if word.starts_with(|c: char| c.is_alphabetic()) {
                    out.push(word.to_string());
                }
            }
        }
        Value::Array(items) => items.iter().for_each(|x| collect_names(x, out)),
        Value::Object(map) => {
            for (key, x) in map {
                if !matches!(key.as_str(), "name" | "robot" | "structure" | "type" | "role" | "params") {
                    collect_names(x, out);
                }
            }
        }
        _ => {}
    }
}

fn frame_names(table: &Value) -> Vec<String> {
    table["frames"].as_array().unwrap().iter().map(|f| f["name"].as_str().unwrap().replace('.', "_")).collect()
}

fn params(table: &Value) -> BTreeMap<String, Value> {
    table["params"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["name"].as_str().unwrap().to_string(), p["value"].clone()))
        .collect()
}

/// Writes the base robot of `file` to `out` and checks what the module documentation says of it,
/// but the torques.
fn write_and_check(file: &str, out: &Path) -> Value {
    let out_str = out.to_str().unwrap();
    ok(&["base", file, "--symo", out_str]);
    let diagnostics = robotc(&["check", "--format", "json", out_str]);
    let list: Vec<Value> = serde_json::from_slice(&diagnostics.stdout).expect("json");
    let text = std::fs::read_to_string(out).unwrap();
    for d in &list {
        assert!(d["severity"] != "error" && d["code"] != "W0303", "{file}: {d}\n{text}");
    }
    let (source, written) = (json(&["table", "--format", "json", file]), json(&["table", "--format", "json", out_str]));
    assert_eq!(frame_names(&written), frame_names(&source), "{file}: the frame names\n{text}");
    let kept = params(&written);
    for (name, value) in params(&source).into_iter().filter(|(_, v)| !v.is_null()) {
        assert_eq!(kept.get(&name), Some(&value), "{file}: the value of {name}\n{text}");
    }
    written
}

#[test]
fn written_base_robots_check_keep_names_units_values_and_torques() {
    let dir = std::env::temp_dir().join(format!("robotc-base-symo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut rng = Lcg(0x5EED);
    let mut compared = 0;
    let files = descriptions();
    assert!(files.len() >= 13, "{files:?}");
    for path in files {
        let file = path.strip_prefix(repo()).unwrap_or(&path).to_str().unwrap().to_string();
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        write_and_check(&file, &dir.join(format!("{stem}base.symo")));

        // the torques, on a numeric variant
        let source = std::fs::read_to_string(&path).unwrap();
        let table = json(&["table", "--format", "json", &file]);
        if table["B"].as_u64() != Some(0) {
            continue; // closed loops: --base preserves the active joints' torques, not the tree's
        }
        let variant_path = dir.join(format!("{stem}.symo"));
        std::fs::write(&variant_path, numeric_variant(&source, &table, &mut rng)).unwrap();
        let variant = variant_path.to_str().unwrap();
        let base_path = dir.join(format!("{stem}numericbase.symo"));
        let written = write_and_check(variant, &base_path);
        let unvalued: Vec<&str> = written["params"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p["value"].is_null())
            .map(|p| p["name"].as_str().unwrap())
            .collect();
        let variant_table = json(&["table", "--format", "json", variant]);
        for state in 0..3 {
            let values = random_values(&variant_table, &mut rng);
            let symbolic_base: Vec<&&str> = unvalued.iter().filter(|n| !values.contains_key(**n)).collect();
            assert!(symbolic_base.is_empty(), "{file}: base parameters left symbolic: {symbolic_base:?}");
            let values_path = dir.join(format!("{stem}-{state}.json"));
            std::fs::write(&values_path, serde_json::to_string(&values).unwrap()).unwrap();
            let eval = |f: &str| json(&["eval", f, "--model", "dyn", "--values", values_path.to_str().unwrap()]);
            let (standard, base) = (eval(variant), eval(base_path.to_str().unwrap()));
            for (k, v) in standard.as_object().unwrap().iter().filter(|(k, _)| k.starts_with("GAM")) {
                let (a, b) = (v.as_f64().unwrap(), base[k].as_f64().unwrap_or(f64::NAN));
                assert!(
                    (a - b).abs() <= 1e-9 * (1.0 + a.abs()),
                    "{file}, state {state}: {k} = {a} but {b} with the base parameters"
                );
                compared += 1;
            }
        }
    }
    assert!(compared >= 100, "only {compared} torques compared");
    let _ = std::fs::remove_dir_all(&dir);
}
