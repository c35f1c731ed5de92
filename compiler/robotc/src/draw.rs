//! `robotc draw`: an SVG drawing of a robot at a configuration (docs/draw.md), through
//! [`robotc_draw::draw`].

use std::collections::HashMap;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::builder::PossibleValuesParser;
use robotc_draw::View;

use crate::report::Reporter;
use crate::values;

/// `robotc draw FILE [--robot R] [--values V.json] [--q t2=0.5,…] [--view V] [-o robot.svg]`.
#[derive(clap::Args)]
pub struct DrawArgs {
    /// The robot description (`.symo`).
    file: PathBuf,
    /// The robot to draw, when the file declares several.
    #[arg(long)]
    robot: Option<String>,
    /// `{"d3": 0.45, "t2": 0.5, …}`: values of the parameters the description leaves symbolic
    /// (a drawing needs every geometric one) and of joint variables (rad, m).
    #[arg(long)]
    values: Option<PathBuf>,
    /// Joint values `t2=0.5,r3=0.1` in rad and m (over those of `--values`); the others are 0.
    /// The passive and cut joints of closed loops are solved from the active ones.
    #[arg(long, value_delimiter = ',')]
    q: Vec<String>,
    /// `iso` (from (1, 1, 1)), `front` (from -y0), `side` (from +x0), `top` (from +z0).
    #[arg(long, default_value = "iso", value_parser = PossibleValuesParser::new(View::ALL.map(View::name)))]
    view: String,
    /// Draw closed loops at the given passive and cut joint values (0 by default) instead of
    /// closing them.
    #[arg(long)]
    open_loops: bool,
    /// The SVG file to write (default: standard output).
    #[arg(short, long)]
    output: Option<PathBuf>,
}

/// The joint values of `--q`: `name=value` each, names that are joint variables of the robot.
fn joint_values(q: &[String], joints: &[String]) -> Result<HashMap<String, f64>, String> {
    let mut out = HashMap::new();
    for item in q {
        let Some((name, value)) = item.split_once('=') else {
            return Err(format!("--q `{item}`: expected NAME=VALUE (`t2=0.5`)"));
        };
        let name = name.trim();
        if !joints.iter().any(|j| j == name) {
            let near = values::suggestions(name, joints);
            let hint =
                if near.is_empty() { String::new() } else { format!(" (did you mean `{}`?)", near.join("`, `")) };
            return Err(format!("--q: `{name}` is not a joint variable; the joints are {}{hint}", joints.join(", ")));
        }
        let x: f64 = value.trim().parse().ok().filter(|x: &f64| x.is_finite()).ok_or_else(|| {
            format!("--q: the value of `{name}` is not a finite number: `{}` (rad or m, no unit)", value.trim())
        })?;
        out.insert(name.to_string(), x);
    }
    Ok(out)
}

pub fn run(args: &DrawArgs, out: &Reporter) -> Result<ExitCode, String> {
    let (ws, file) = crate::load(&args.file)?;
    let ir = crate::checked_ir(&ws.db, file, &args.file, args.robot.as_deref(), out)?;
    let mut given: HashMap<String, f64> = HashMap::new();
    if let Some(path) = &args.values {
        // read once: `--values` may be a pipe
        let read = crate::model::read_values(path)?;
        values::warn_unknown(out, path, &read, &ir.name, &values::robot_symbols(ir));
        given.extend(read);
    }
    let joints: Vec<String> = ir.frames.iter().filter_map(|f| f.joint.as_ref().map(|v| v.q.clone())).collect();
    given.extend(joint_values(&args.q, &joints)?);
    let view = View::from_name(&args.view).expect("clap accepts the views only");
    let options = robotc_draw::Options { view, close_loops: !args.open_loops };
    let drawing = match robotc_draw::draw(ir, &given, &options) {
        Ok(d) => d,
        Err(e) => {
            out.error_with_hint(&format!("{}: cannot draw {}: {e}", args.file.display(), ir.name), e.hint().as_deref());
            return Ok(ExitCode::FAILURE);
        }
    };
    for w in &drawing.warnings {
        out.warning(w, Some("give the passive joints values near a closed configuration with --q"));
    }
    crate::write_output(args.output.as_deref(), &drawing.svg)?;
    if let Some(path) = &args.output {
        out.info(&format!("wrote {}", path.display()));
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_values_are_names_of_joints_with_numbers() {
        let joints = vec!["t1".to_string(), "r2".to_string()];
        let q = |items: &[&str]| joint_values(&items.iter().map(|s| s.to_string()).collect::<Vec<_>>(), &joints);
        assert_eq!(q(&["t1=0.5", " r2 = -1e-1"]).unwrap(), [("t1".into(), 0.5), ("r2".into(), -0.1)].into());
        assert!(q(&["t1"]).unwrap_err().contains("NAME=VALUE"));
        let e = q(&["T1=0.1"]).unwrap_err();
        assert!(e.contains("not a joint variable") && e.contains("did you mean `t1`"), "{e}");
        assert!(q(&["t1=inf"]).unwrap_err().contains("not a finite number"));
        assert!(q(&["t1=90deg"]).unwrap_err().contains("no unit"));
    }
}
