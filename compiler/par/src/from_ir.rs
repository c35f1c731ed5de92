//! Export: the robot IR as a `.par` robot (the inverse of `to_symo` + lowering).

use robotc_ir::{Expr, Robot};

use crate::ParRobot;

fn s(e: &Expr) -> String {
    e.symo()
}

/// The `.par` robot of a lowered robot. Parameters keep their names (the `.par` format has
/// no declarations), and those with a value are its constants (in SI, as the IR holds them).
pub fn from_robot(robot: &Robot) -> ParRobot {
    let nl = robot.n_links();
    let nj = robot.n_joints();
    let mut par = ParRobot::new(robot.name.clone(), nl, nj);
    par.nf = robot.n_frames();
    par.structure = robot.structure.code();
    par.ant = robot.frames.iter().map(|f| f.ant).collect();
    par.sigma = robot.frames.iter().map(|f| f.sigma.code()).collect();
    par.mu = robot.frames.iter().map(|f| u8::from(f.mu)).collect();
    par.gamma = robot.frames.iter().map(|f| s(&f.gamma)).collect();
    par.b = robot.frames.iter().map(|f| s(&f.b)).collect();
    par.alpha = robot.frames.iter().map(|f| s(&f.alpha)).collect();
    par.d = robot.frames.iter().map(|f| s(&f.d)).collect();
    par.theta = robot.frames.iter().map(|f| s(&f.theta)).collect();
    par.r = robot.frames.iter().map(|f| s(&f.r)).collect();
    let joints = &robot.frames[..nj.min(robot.frames.len())];
    if joints.iter().any(|f| f.stiffness.is_some()) {
        par.eta = joints.iter().map(|f| u8::from(f.stiffness.is_some())).collect();
        par.k = joints.iter().map(|f| f.stiffness.as_ref().map(s).unwrap_or_else(|| "0".to_string())).collect();
    }
    // q̇ and q̈ of a fixed frame are 0 (5.4.1.3); only joints carry a variable.
    let rate = |pick: fn(&robotc_ir::JointVar) -> &String| -> Vec<String> {
        joints.iter().map(|f| f.joint.as_ref().map_or_else(|| "0".to_string(), |v| pick(v).clone())).collect()
    };
    par.qp = rate(|v| &v.qp);
    par.qdp = rate(|v| &v.qdp);
    for (index, key) in robotc_ir::Link::PARAM_NAMES.iter().enumerate() {
        par.dynamic.insert(key.to_string(), robot.links.iter().map(|l| s(l.params()[index])).collect());
    }
    for (index, key) in robotc_ir::Link::WRENCH_NAMES.iter().enumerate() {
        par.dynamic.insert(key.to_string(), robot.links.iter().map(|l| s(&l.wrench[index])).collect());
    }
    let vector = |v: &[Expr; 3]| [s(&v[0]), s(&v[1]), s(&v[2])];
    par.w0 = vector(&robot.base.w);
    par.wp0 = vector(&robot.base.wp);
    par.v0 = vector(&robot.base.v);
    par.vp0 = vector(&robot.base.vp);
    par.g = vector(&robot.gravity);
    par.constants = robot.params.iter().filter_map(|p| Some((p.name.clone(), s(p.value.as_ref()?)))).collect();
    par.limits = robot
        .frames
        .iter()
        .filter(|f| !f.limits.is_empty())
        .map(|f| (f.name.clone(), f.limits.values().map(|v| v.map(s))))
        .collect();
    par.z = std::array::from_fn(|i| match i / 4 {
        3 => if i == 15 { "1" } else { "0" }.to_string(),
        row => s(&robot.base.z[row][i % 4]),
    });
    par
}
