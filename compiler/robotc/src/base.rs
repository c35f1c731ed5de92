//! `robotc base`: the base inertial parameters (guide 3.5.2, 4.5, appendix 3, 5.8.1), by the
//! symbolic method, checked by the numerical one with `--numeric`.

use std::collections::BTreeMap;
use std::path::Path;

use robotc_ir::Robot;
use robotc_models::identification::base_symbolic::{BaseParameters, base_parameters, base_robot};
use robotc_models::identification::parameters::{Extra, Parameter, standard_parameters};

/// What `robotc base` prints and writes.
pub struct Options<'a> {
    /// Also run the numerical method (appendix 3) and compare.
    pub numeric: bool,
    /// Values of constant symbols the description leaves symbolic (numerical method).
    pub values: Option<&'a Path>,
    /// Write the regrouping relations (`*.regp`) here.
    pub regp: Option<&'a Path>,
    /// Write the robot with its base parameters (`*base.par`, as `.symo`) here.
    pub symo: Option<&'a Path>,
    /// JSON instead of text.
    pub json: bool,
}

/// The numerical method's result, compared with the symbolic one.
struct Comparison {
    rank: usize,
    samples: usize,
    /// Base parameters of the symbolic method that the numerical one finds grouped or without
    /// effect: what the symbolic rules left.
    leftovers: Vec<(Parameter, String)>,
    /// Parameters the symbolic method grouped that the numerical one keeps (a rule applied where
    /// it should not: never expected).
    disagreements: Vec<Parameter>,
}

fn compare(robot: &Robot, symbolic: &BaseParameters, values: &BTreeMap<String, f64>) -> Result<Comparison, String> {
    use robotc_models::identification::base_numeric::numeric_base_parameters;
    let params = standard_parameters(robot, Extra { rotor_inertia: true, friction: false });
    let numeric = numeric_base_parameters(robot, &params, &|s| values.get(s).copied(), 1)?;
    let mut leftovers = Vec::new();
    for b in &symbolic.base {
        if numeric.base.contains(&b.param) {
            continue;
        }
        let why = if numeric.no_effect.contains(&b.param) {
            "has no effect".to_string()
        } else {
            let terms = numeric
                .grouped
                .iter()
                .find(|(p, _)| *p == b.param)
                .map(|(_, t)| t.iter().map(|(q, c)| format!("{c:+.6} {}", q.name())).collect::<Vec<_>>().join(" "))
                .unwrap_or_default();
            format!("groups: h = {terms}")
        };
        leftovers.push((b.param, why));
    }
    let disagreements = numeric.base.iter().filter(|q| !symbolic.is_base(**q) && params.contains(q)).copied().collect();
    Ok(Comparison { rank: numeric.rank, samples: numeric.samples, leftovers, disagreements })
}

/// The `.symo` text of the robot with its base parameters.
pub fn base_symo(robot: &Robot, base: &BaseParameters) -> String {
    let robot = base_robot(robot, base);
    let mut text = String::new();
    text.push_str(&format!(
        "// {}: the base inertial parameters in place of the standard ones (robotc base; SYMORO+'s *base.par).\n",
        robot.name
    ));
    for b in base.base.iter().filter(|b| b.name != b.param.name()) {
        text.push_str(&format!("// {}\n", b.relation_text(&base.graph)));
    }
    // the table form of the robot; the parameters keep their values (a .par has none)
    // and the gear ratios (neither has a column in a .par)
    let table = robotc_par::to_symo(&robotc_par::from_robot(&robot));
    let mut ratios: Vec<(&str, String)> =
        robot.links.iter().filter(|l| l.gr != robotc_ir::Expr::one()).map(|l| (l.name.as_str(), l.gr.symo())).collect();
    let lines: Vec<&str> = table.lines().filter(|l| !l.starts_with("// ")).collect();
    for (k, line) in lines.iter().enumerate() {
        let declared = line.trim().strip_prefix("param ").map(str::trim);
        let link = line.trim().strip_prefix("link ").and_then(|l| l.split_whitespace().next());
        if let Some(value) =
            declared.and_then(|name| robot.params.iter().find(|p| p.name == name)).and_then(|p| p.value.as_ref())
        {
            text.push_str(&format!("{line} = {}", value.symo()));
        } else if let Some(name) = link {
            // the values are base parameters, not a body's: `base` exempts them from the
            // physical checks (docs/language.md)
            let line = line.replacen(&format!("link {name} {{"), &format!("link {name} base {{"), 1);
            match ratios.iter().position(|(n, _)| *n == name) {
                Some(at) => {
                    let (_, gr) = ratios.remove(at);
                    text.push_str(&format!("{}, GR = {gr} }}", line.trim_end().trim_end_matches('}').trim_end()));
                }
                None => text.push_str(&line),
            }
        } else {
            if k + 1 == lines.len() {
                for (name, gr) in ratios.drain(..) {
                    text.push_str(&format!("    link {name} {{ GR = {gr} }}\n"));
                }
            }
            text.push_str(line);
        }
        text.push('\n');
    }
    text
}

pub fn run(robot: &Robot, options: &Options<'_>) -> Result<std::process::ExitCode, String> {
    let symbolic = base_parameters(robot);
    if let Some(path) = options.regp {
        std::fs::write(path, symbolic.regp()).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if let Some(path) = options.symo {
        std::fs::write(path, base_symo(robot, &symbolic)).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let comparison = if options.numeric {
        let values = match options.values {
            Some(path) => crate::model::read_values(path)?,
            None => BTreeMap::new(),
        };
        Some(compare(robot, &symbolic, &values).map_err(|e| format!("{e}: give them with --values"))?)
    } else {
        None
    };
    let g = &symbolic.graph;
    if options.json {
        let base: Vec<serde_json::Value> = symbolic
            .base
            .iter()
            .map(|b| {
                serde_json::json!({
                    "name": b.name, "parameter": b.param.name(), "relation": b.relation_text(g)
                })
            })
            .collect();
        let no_effect: Vec<serde_json::Value> = symbolic
            .no_effect
            .iter()
            .map(|(p, r)| serde_json::json!({"parameter": p.name(), "rule": r.describe()}))
            .collect();
        let grouped: Vec<serde_json::Value> = symbolic
            .grouped
            .iter()
            .map(|(p, r, _)| serde_json::json!({"parameter": p.name(), "rule": r.describe()}))
            .collect();
        let mut out = serde_json::json!({
            "robot": robot.name, "count": symbolic.base.len(), "base": base,
            "no_effect": no_effect, "grouped": grouped,
        });
        if let Some(c) = &comparison {
            out["numeric"] = serde_json::json!({
                "rank": c.rank, "samples": c.samples,
                "leftovers": c.leftovers.iter().map(|(p, why)| serde_json::json!({"parameter": p.name(), "numeric": why})).collect::<Vec<_>>(),
                "disagreements": c.disagreements.iter().map(|p| p.name()).collect::<Vec<_>>(),
            });
        }
        println!("{}", serde_json::to_string_pretty(&out).expect("serializable"));
    } else {
        println!("Base inertial parameters of {} (symbolic method): {}", robot.name, symbolic.base.len());
        for b in &symbolic.base {
            if b.name == b.param.name() {
                println!("  {}", b.name);
            } else {
                println!("  {}", b.relation_text(g));
            }
        }
        let list = |v: Vec<String>| v.join(" ");
        println!("No effect: {}", list(symbolic.no_effect.iter().map(|(p, _)| p.name()).collect()));
        println!("Grouped: {}", list(symbolic.grouped.iter().map(|(p, _, _)| p.name()).collect()));
        if let Some(c) = &comparison {
            println!("Numerical method (appendix 3): rank {} from {} samples", c.rank, c.samples);
            if c.leftovers.is_empty() && c.disagreements.is_empty() {
                println!("  it agrees: the symbolic method left nothing to group");
            }
            for (p, why) in &c.leftovers {
                println!("  the symbolic method left {} ungrouped: numerically it {why}", p.name());
            }
            for p in &c.disagreements {
                println!("  the symbolic method grouped {} but numerically it is a base parameter", p.name());
            }
        }
    }
    let bad = comparison.is_some_and(|c| !c.disagreements.is_empty());
    Ok(if bad { std::process::ExitCode::FAILURE } else { std::process::ExitCode::SUCCESS })
}
