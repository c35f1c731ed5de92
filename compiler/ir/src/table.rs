//! The parameter tables of a robot, as the SYMORO+ guide prints them (chapter 1, tables
//! 1.1–1.6; section 5.4.1), in text and as JSON.

use serde_json::{Value, json};

use crate::{Expr, Frame, JointLimits, Robot, Sigma};

/// The columns of the geometric table, in the guide's order.
pub const GEOMETRIC_COLUMNS: [&str; 10] = ["j", "ant", "mu", "sigma", "gamma", "b", "alpha", "d", "theta", "r"];

/// The geometric table as rows of cells (`GEOMETRIC_COLUMNS`), the text the guide prints.
pub fn geometric_rows(robot: &Robot) -> Vec<[String; 10]> {
    robot
        .frames
        .iter()
        .map(|f| {
            let [gamma, b, alpha, d, theta, r] = f.params().map(Expr::guide);
            [
                f.j.to_string(),
                f.ant.to_string(),
                u8::from(f.mu).to_string(),
                f.sigma.code().to_string(),
                gamma,
                b,
                alpha,
                d,
                theta,
                r,
            ]
        })
        .collect()
}

fn render_table(out: &mut String, header: &[&str], rows: &[Vec<String>]) {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut line = |cells: &mut dyn Iterator<Item = &str>| {
        let text: Vec<String> = cells.zip(&widths).map(|(c, w)| format!("{c:<w$}", w = *w)).collect();
        out.push_str(text.join("  ").trim_end());
        out.push('\n');
    };
    line(&mut header.iter().copied());
    for row in rows {
        line(&mut row.iter().map(String::as_str));
    }
}

/// The SI units of a joint's lower and upper limits, velocity and effort.
pub fn limit_units(sigma: Sigma) -> [&'static str; 4] {
    if sigma == Sigma::Prismatic { ["m", "m", "m/s", "N"] } else { ["rad", "rad", "rad/s", "N*m"] }
}

/// A row of the joint limits table: j, name, then each limit with its SI unit, `-` when absent.
fn limit_row(f: &Frame) -> Vec<String> {
    let cells = f.limits.values().into_iter().zip(limit_units(f.sigma)).map(|(value, unit)| match value {
        Some(e) => format!("{} {unit}", e.guide()),
        None => "-".to_string(),
    });
    [f.j.to_string(), f.name.clone()].into_iter().chain(cells).collect()
}

/// The limits of a frame as JSON: each limit a number (SI) when it is constant, else its
/// expression, `null` when absent.
fn limits_json(limits: &JointLimits) -> Value {
    let mut obj = serde_json::Map::new();
    for (name, value) in JointLimits::NAMES.iter().zip(limits.values()) {
        let cell = match value {
            None => Value::Null,
            Some(e) => e.const_value().map_or_else(|| expr_json(e), |x| json!(x)),
        };
        obj.insert((*name).into(), cell);
    }
    Value::Object(obj)
}

fn vector(v: &[Expr]) -> String {
    let cells: Vec<String> = v.iter().map(Expr::guide).collect();
    format!("[{}]", cells.join(", "))
}

/// The tables in text, as `robotc table` prints them.
pub fn render_text(robot: &Robot) -> String {
    let mut out = String::new();
    out.push_str(&format!("Robot {}: {}\n", robot.name, robot.structure.describe()));
    out.push_str(&format!(
        "NF = {} frames, NL = {} moving links, NJ = {} joints, B = {} loops, N = {} active joints\n",
        robot.n_frames(),
        robot.n_links(),
        robot.n_joints(),
        robot.n_loops(),
        robot.n_active()
    ));

    out.push_str("\nGeometric parameters\n");
    let header = ["j", "a(j)", "mu", "sigma", "gamma", "b", "alpha", "d", "theta", "r", "name"];
    let rows: Vec<Vec<String>> = geometric_rows(robot)
        .into_iter()
        .zip(&robot.frames)
        .map(|(row, f)| row.into_iter().chain([f.name.clone()]).collect())
        .collect();
    render_table(&mut out, &header, &rows);

    if robot.frames.iter().any(|f| !f.limits.is_empty()) {
        out.push_str("\nJoint limits (SI)\n");
        let rows: Vec<Vec<String>> = robot.frames.iter().filter(|f| !f.limits.is_empty()).map(limit_row).collect();
        let mut header = vec!["j", "name"];
        header.extend(JointLimits::NAMES);
        render_table(&mut out, &header, &rows);
    }

    out.push_str("\nJoint variables\n");
    let rows: Vec<Vec<String>> = robot
        .frames
        .iter()
        .filter_map(|f| {
            let var = f.joint.as_ref()?;
            let kind = match (f.stiffness.as_ref(), f.mu) {
                (Some(_), _) => "elastic",
                (None, true) => "active",
                (None, false) => "passive",
            };
            Some(vec![
                f.j.to_string(),
                var.q.clone(),
                var.qp.clone(),
                var.qdp.clone(),
                kind.to_string(),
                f.stiffness.as_ref().map(Expr::guide).unwrap_or_default(),
            ])
        })
        .collect();
    render_table(&mut out, &["j", "q", "QP", "QDP", "kind", "K"], &rows);

    if !robot.loops.is_empty() {
        out.push_str("\nLoops\n");
        let rows: Vec<Vec<String>> = robot
            .loops
            .iter()
            .map(|l| {
                vec![
                    l.name.clone(),
                    l.cut.to_string(),
                    l.closure.to_string(),
                    l.i.to_string(),
                    l.j.to_string(),
                    l.root.to_string(),
                ]
            })
            .collect();
        render_table(&mut out, &["loop", "k", "k+B", "i=a(k)", "j=a(k+B)", "root"], &rows);
    }

    out.push_str("\nDynamic parameters\n");
    let mut header = vec!["j"];
    header.extend(crate::Link::PARAM_NAMES);
    let rows: Vec<Vec<String>> = robot
        .links
        .iter()
        .map(|l| std::iter::once(l.j.to_string()).chain(l.params().map(Expr::guide)).collect())
        .collect();
    render_table(&mut out, &header, &rows);

    let wrenches: Vec<Vec<String>> = robot
        .links
        .iter()
        .filter(|l| l.wrench.iter().any(|e| !e.is_zero()))
        .map(|l| std::iter::once(l.j.to_string()).chain(l.wrench.iter().map(Expr::guide)).collect())
        .collect();
    if !wrenches.is_empty() {
        out.push_str("\nExternal wrenches\n");
        let mut header = vec!["j"];
        header.extend(crate::Link::WRENCH_NAMES);
        render_table(&mut out, &header, &wrenches);
    }

    out.push_str("\nAdditional parameters\n");
    out.push_str(&format!("G = {}\n", vector(&robot.gravity)));
    let base = &robot.base;
    out.push_str(&format!("W0 = {}  WP0 = {}\n", vector(&base.w), vector(&base.wp)));
    out.push_str(&format!("V0 = {}  VP0 = {}\n", vector(&base.v), vector(&base.vp)));
    let z: Vec<String> = base.z.iter().map(|row| vector(row)).collect();
    out.push_str(&format!("Z = [{}, [0, 0, 0, 1]]\n", z.join(", ")));

    if !robot.params.is_empty() {
        out.push_str("\nParameters\n");
        for p in &robot.params {
            match &p.value {
                Some(v) => out.push_str(&format!("{} = {}\n", p.name, v.guide())),
                None => out.push_str(&format!("{} (symbolic)\n", p.name)),
            }
        }
    }
    out
}

fn expr_json(e: &Expr) -> Value {
    Value::String(e.guide())
}

fn vector_json(v: &[Expr]) -> Value {
    Value::Array(v.iter().map(expr_json).collect())
}

/// The tables as JSON, for tools (`robotc table --format json`).
pub fn render_json(robot: &Robot) -> Value {
    let frames: Vec<Value> = robot
        .frames
        .iter()
        .map(|f| {
            json!({
                "j": f.j,
                "name": f.name,
                "ant": f.ant,
                "mu": u8::from(f.mu),
                "sigma": f.sigma.code(),
                "role": match f.role {
                    crate::FrameRole::Tree => "tree",
                    crate::FrameRole::Cut { .. } => "cut",
                    crate::FrameRole::Closure { .. } => "closure",
                },
                "gamma": expr_json(&f.gamma),
                "b": expr_json(&f.b),
                "alpha": expr_json(&f.alpha),
                "d": expr_json(&f.d),
                "theta": expr_json(&f.theta),
                "r": expr_json(&f.r),
                "q": f.joint.as_ref().map(|v| v.q.clone()),
                "qp": f.joint.as_ref().map(|v| v.qp.clone()),
                "qdp": f.joint.as_ref().map(|v| v.qdp.clone()),
                "elastic": f.stiffness.is_some(),
                "stiffness": f.stiffness.as_ref().map(Expr::guide),
                "composite": f.composite.as_ref().map(|(t, i)| json!({"type": t, "element": i})),
                "limits": limits_json(&f.limits),
            })
        })
        .collect();
    let links: Vec<Value> = robot
        .links
        .iter()
        .map(|l| {
            let mut obj = serde_json::Map::new();
            obj.insert("j".into(), json!(l.j));
            obj.insert("name".into(), json!(l.name));
            obj.insert("massless".into(), json!(l.massless));
            for (name, value) in crate::Link::PARAM_NAMES.iter().zip(l.params()) {
                obj.insert((*name).into(), expr_json(value));
            }
            for (name, value) in crate::Link::WRENCH_NAMES.iter().zip(&l.wrench) {
                obj.insert((*name).into(), expr_json(value));
            }
            Value::Object(obj)
        })
        .collect();
    let loops: Vec<Value> = robot
        .loops
        .iter()
        .map(|l| json!({"name": l.name, "cut": l.cut, "closure": l.closure, "i": l.i, "j": l.j, "root": l.root}))
        .collect();
    let params: Vec<Value> =
        robot.params.iter().map(|p| json!({"name": p.name, "value": p.value.as_ref().map(Expr::guide)})).collect();
    json!({
        "robot": robot.name,
        "structure": robot.structure.describe(),
        "type": robot.structure.code(),
        "NF": robot.n_frames(),
        "NL": robot.n_links(),
        "NJ": robot.n_joints(),
        "B": robot.n_loops(),
        "active": robot.n_active(),
        "frames": frames,
        "links": links,
        "loops": loops,
        "params": params,
        "gravity": vector_json(&robot.gravity),
        "base": {
            "Z": robot.base.z.iter().map(|row| vector_json(row)).collect::<Vec<_>>(),
            "W0": vector_json(&robot.base.w),
            "WP0": vector_json(&robot.base.wp),
            "V0": vector_json(&robot.base.v),
            "VP0": vector_json(&robot.base.vp),
        },
    })
}
