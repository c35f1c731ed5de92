//! Writing a `.par` file in SYMORO+'s native layout (guide 5.4.1.3): capitalised keys, bare
//! comma lists, Mathematica values (`Pi`, `Sin[x]`, `1.5*^-3`), `(* comments *)`.

use std::fmt::Write as _;

use crate::ParRobot;
use crate::expr::{Style, parse_value};
use crate::keys::Key;
use crate::robot::DYNAMIC_KEYS;

/// Lists longer than this are continued on the next line after a comma.
const LINE_WIDTH: usize = 100;

/// Writes `robot` as a SYMORO+ `.par` file. OpenSYMORO's extras are written only when they are
/// set: `is_mobile = True`, `is_floating = True`, `eta` and `k` when not empty, and the base's
/// dynamic parameters (as a first value of each list) for mobile or floating robots; the
/// constants' values as `name = value;` lines before the end.
///
/// The robot is trusted: a list whose length does not match the counts is written as it is, and
/// [`crate::read_par`] will report it.
pub fn write_par(robot: &ParRobot) -> String {
    let name: String = robot.name.replace("(*", "( *").replace("*)", "* )").replace(['\'', '\n', '\r'], "_");
    let mut out = String::new();
    let file = if name.is_empty() { "robot" } else { name.as_str() };
    let _ = writeln!(out, "(* File {file}.par *)");
    out.push_str("(* General parameters *)\n");
    let _ = writeln!(out, "(* Robotname = '{name}' *)");
    let _ = writeln!(out, "NF = {}", robot.nf);
    let _ = writeln!(out, "NL = {}", robot.nl);
    let _ = writeln!(out, "NJ = {}", robot.nj);
    let _ = writeln!(out, "Type = {} (* Simple or Tree or Closed structure respectively *)", robot.structure);
    if robot.is_mobile {
        out.push_str("is_mobile = True\n");
    }
    if robot.is_floating {
        out.push_str("is_floating = True\n");
    }

    out.push_str("\n(* Geometric parameters *)\n");
    let numbers = |v: &[u8]| v.iter().map(u8::to_string).collect::<Vec<_>>();
    list(&mut out, "Ant", &robot.ant.iter().map(usize::to_string).collect::<Vec<_>>());
    list(&mut out, "Sigma", &numbers(&robot.sigma));
    values(&mut out, "B", &robot.b);
    values(&mut out, "d", &robot.d);
    values(&mut out, "R", &robot.r);
    values(&mut out, "gamma", &robot.gamma);
    values(&mut out, "Alpha", &robot.alpha);
    list(&mut out, "Mu", &numbers(&robot.mu));
    values(&mut out, "Theta", &robot.theta);

    out.push_str("\n(* Dynamic parameters and external forces *)\n");
    let with_base = robot.is_mobile || robot.is_floating;
    for key in DYNAMIC_KEYS {
        let mut items: Vec<String> = match robot.dynamic.get(key) {
            Some(v) => v.clone(),
            None => (1..=robot.nl).map(|j| format!("{key}{j}")).collect(),
        };
        if let Some(base) = robot.base_dynamic.get(key).filter(|_| with_base) {
            items.insert(0, base.clone());
        }
        values(&mut out, key, &items);
    }

    out.push_str("\n(* Joints velocity and acceleration *)\n");
    values(&mut out, "QP", &robot.qp);
    values(&mut out, "QDP", &robot.qdp);
    if !robot.eta.is_empty() || !robot.k.is_empty() {
        out.push_str("\n(* Elastic joints (OpenSYMORO): eta = 1 for an elastic joint, k its stiffness *)\n");
        if !robot.eta.is_empty() {
            list(&mut out, "eta", &numbers(&robot.eta));
        }
        if !robot.k.is_empty() {
            values(&mut out, "k", &robot.k);
        }
    }

    out.push_str("\n(* Speed and acceleration of the base *)\n");
    values(&mut out, "W0", &robot.w0);
    values(&mut out, "WP0", &robot.wp0);
    values(&mut out, "V0", &robot.v0);
    values(&mut out, "VP0", &robot.vp0);
    out.push_str("\n(* Matrix Z *)\n");
    values(&mut out, "Z", &robot.z);
    out.push_str("\n(* Acceleration of gravity *)\n");
    values(&mut out, "G", &robot.g);
    constants(&mut out, &robot.constants);
    limits(&mut out, &robot.limits);
    out.push_str("\n(* End of definition *)\n");
    out
}

/// The constants, `D3 = 0.45;` (the form of SYMORO+'s `.cons` file). A symbol named like a key
/// (`d`, `M`, `k`) cannot be written so: its value stays in a comment.
fn constants(out: &mut String, constants: &[(String, String)]) {
    let (as_keys, written): (Vec<_>, Vec<_>) = constants.iter().partition(|(name, _)| Key::lookup(name).is_some());
    if !written.is_empty() {
        out.push_str("\n(* Numerical values of the constants, in SI: m, kg, rad *)\n");
        for (name, value) in written {
            let _ = writeln!(out, "{name} = {};", mathematica(value));
        }
    }
    if !as_keys.is_empty() {
        let list: Vec<String> = as_keys.iter().map(|(n, v)| format!("{n} = {}", mathematica(v))).collect();
        let _ = writeln!(out, "(* Values of symbols named like keys (not read back): {} *)", list.join(", "));
    }
}

/// The joint limits, one comment a joint (`.par` has no key for them; the reader skips
/// comments): `(* limits j2: lower = -17*Pi/18, upper = 17*Pi/18, velocity = 3.15 *)`.
fn limits(out: &mut String, limits: &[(String, [Option<String>; 4])]) {
    if limits.is_empty() {
        return;
    }
    out.push_str("\n(* Joint limits (not read back), in SI: rad or m, rad/s or m/s, N*m or N *)\n");
    for (joint, values) in limits {
        let given: Vec<String> = robotc_ir::JointLimits::NAMES
            .iter()
            .zip(values)
            .filter_map(|(name, value)| Some(format!("{name} = {}", mathematica(value.as_deref()?))))
            .collect();
        let _ = writeln!(out, "(* limits {joint}: {} *)", given.join(", "));
    }
}

/// A value string in Mathematica (`Pi`, `Sin[x]`), or as it is when it does not parse.
fn mathematica(v: &str) -> String {
    parse_value(v).map_or_else(|_| v.trim().to_string(), |e| e.print(Style::Mathematica, &|_| None))
}

/// A list of value strings, in Mathematica.
fn values(out: &mut String, key: &str, items: &[String]) {
    let items: Vec<String> = items.iter().map(|v| mathematica(v)).collect();
    list(out, key, &items);
}

/// `key = a,b,c`, continued after a comma when the line grows long.
fn list(out: &mut String, key: &str, items: &[String]) {
    let mut line = format!("{key} = ");
    for (i, item) in items.iter().enumerate() {
        if i > 0 {
            line.push(',');
            if line.len() + item.len() > LINE_WIDTH {
                out.push_str(&line);
                out.push('\n');
                line = "  ".to_string();
            }
        }
        line.push_str(item);
    }
    out.push_str(&line);
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn native_layout() {
        let mut robot = ParRobot::new("RP", 2, 2);
        robot.sigma[1] = 1;
        robot.alpha[1] = "-pi/2".to_string();
        robot.theta[1] = "0".to_string();
        robot.r[1] = "r2".to_string();
        robot.g = ["0".to_string(), "0".to_string(), "-9.81".to_string()];
        let text = write_par(&robot);
        for line in [
            "(* Robotname = 'RP' *)",
            "NF = 2\nNL = 2\nNJ = 2\nType = 0",
            "Ant = 0,1\nSigma = 0,1\nB = 0,0\nd = 0,0\nR = 0,r2\ngamma = 0,0\nAlpha = 0,-Pi/2\nMu = 1,1\nTheta = t1,0\n",
            "XX = XX1,XX2\n",
            "QP = QP1,QP2\nQDP = QDP1,QDP2\n",
            "Z = 1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1\n",
            "G = 0,0,-9.81\n",
        ] {
            assert!(text.contains(line), "{line:?} not in\n{text}");
        }
        assert!(!text.contains("\neta =") && !text.contains("is_mobile"), "{text}");
        assert_eq!(crate::read_par(text.as_bytes()).unwrap(), robot);
    }

    #[test]
    fn constants_are_read_back_and_keys_are_not_constants() {
        let mut robot = ParRobot::new("R", 1, 1);
        robot.d[0] = "D1".to_string();
        robot.constants = vec![("D1".to_string(), "0.45".to_string()), ("A".to_string(), "pi/2".to_string())];
        let text = write_par(&robot);
        assert!(text.contains("\nD1 = 0.45;\nA = Pi/2;\n"), "{text}");
        assert_eq!(crate::read_par(text.as_bytes()).unwrap(), robot);

        robot.constants.push(("d".to_string(), "0.1".to_string()));
        let text = write_par(&robot);
        assert!(text.contains("(* Values of symbols named like keys (not read back): d = 0.1 *)"), "{text}");
        robot.constants.pop();
        assert_eq!(crate::read_par(text.as_bytes()).unwrap(), robot);
    }

    #[test]
    fn long_lists_continue_after_a_comma() {
        let robot = ParRobot::new("Long", 40, 40);
        let text = write_par(&robot);
        let xx: Vec<&str> = text.lines().skip_while(|l| !l.starts_with("XX =")).take(3).collect();
        assert!(xx[0].len() <= LINE_WIDTH + 8 && xx[0].ends_with(','), "{xx:?}");
        assert!(xx[1].starts_with("  XX"), "{xx:?}");
        assert_eq!(crate::read_par(text.as_bytes()).unwrap(), robot);
    }
}
