//! Hover: what the item under the cursor is, in the guide's notation.
//!
//! - joints, frames and cut joints: their frame numbers, σ, μ, the six parameters with units,
//!   the joint variable and the transform a(j)Tj by (1.3) (every frame of a composite joint);
//! - robots: structure, numbers of links, joints, loops, DOF, the operation count of every
//!   model of [`crate::models::MODEL_KINDS`], and the inverse geometric model's method and
//!   number of solutions ([`crate::models::IGM`]);
//! - links: the inertial parameters of the dynamic table;
//! - params: the value as declared and in SI, and where it is used;
//! - loops: the cut joint, the passive joints and the constraint equations;
//! - joint types and `use` paths: the elements, the module and what it declares.
//!
//! The helpers shared with inlay hints and code lenses (finding a robot's IR, building a model
//! without letting a generator's panic through) live here too.

use std::fmt::Write as _;
use std::ops::Range;
use std::path::Path;

use robotc_db::{Db, ModuleEntry, RobotLoc, SourceFile, module_path_of_use, queries};
use robotc_ir::{Expr, Frame, FrameRole, Robot, Sigma};
use robotc_models::ModelListing;
use robotc_models::geometric::{self, FrameId};
use robotc_symbolic::{Graph, budget};
use robotc_syntax::ast::{self, Item, LinkBody, Stmt, Value};

use crate::index::{DefKind, Definition, index, module_file};
use crate::live::{
    Built, IgmLive, LIVE_MODEL_BUDGET, MODEL_FRAME_CAP, TOO_LARGE, build_model, catch_generator, igm_live,
};
use crate::models::{IGM, MODEL_KINDS};
use crate::{Analysis, Cancellable};

/// A hover: markdown for the item under the cursor and the range it covers.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hover {
    pub range: Range<usize>,
    pub markdown: String,
}

impl Analysis {
    /// The hover at `offset`.
    pub fn hover(&self, path: &Path, offset: usize) -> Cancellable<Option<Hover>> {
        let Some(file) = self.file(path) else { return Ok(None) };
        let limit = self.live_budget;
        self.with_db(|db| hover_at(db, file, offset, limit))
    }
}

/// The hover at `offset`; a model shown is built under `limit` operations.
fn hover_at(db: &dyn Db, file: SourceFile, offset: usize, limit: u64) -> Option<Hover> {
    let tree = &queries::parse_file(db, file).file;
    // `use` paths first: only their last segment is a reference in the index
    for item in tree.items.iter() {
        if let Item::Use(decl) = item
            && let Some(seg) = decl.path.iter().find(|n| n.span.start <= offset && offset <= n.span.end)
        {
            return Some(Hover { range: seg.span.clone(), markdown: module_markdown(db, file, decl) });
        }
    }
    // a link statement's target (or its keyword, or a field name of its block)
    for item in tree.items.iter() {
        let Item::Robot(r) = item else { continue };
        if !(r.span.start <= offset && offset <= r.span.end) {
            continue;
        }
        for s in &r.stmts {
            let Stmt::Link(l) = s else { continue };
            let on_target = l.target.span.start <= offset && offset <= l.target.span.end;
            let on_keyword = l.span.start <= offset && offset <= l.span.start + 4;
            let on_field = match &l.body {
                LinkBody::Block(b) => {
                    b.fields.iter().find(|f| f.name.span.start <= offset && offset <= f.name.span.end)
                }
                _ => None,
            };
            if on_target || on_keyword || on_field.is_some() {
                let range = match on_field {
                    Some(f) => f.name.span.clone(),
                    None if on_keyword => l.span.start..l.span.start + 4,
                    None => l.target.span.clone(),
                };
                let markdown = link_markdown(db, file, &r.name.text, l)?;
                return Some(Hover { range, markdown });
            }
        }
    }
    let (range, def) = index(db, file).at(offset)?;
    let def = def?;
    let markdown = match def.kind {
        DefKind::Joint | DefKind::Frame | DefKind::CutJoint => joint_markdown(db, &def)?,
        DefKind::Robot => robot_markdown(db, def.file, &def.name, limit)?,
        DefKind::Param => param_markdown(db, &def)?,
        DefKind::Loop => loop_markdown(db, &def)?,
        DefKind::JointType => joint_type_markdown(db, file, &def)?,
        DefKind::Module => return None,
    };
    Some(Hover { range, markdown })
}

// ---------------------------------------------------------------------------------------------
// shared helpers

/// The robot named `name` of `file`.
pub(crate) fn robot_loc<'db>(db: &'db dyn Db, file: SourceFile, name: &str) -> Option<RobotLoc<'db>> {
    queries::robot_items(db, file).contains_key(name).then(|| RobotLoc::new(db, file, name.to_string()))
}

/// The IR of a robot and whether its tree is valid (models can be built from it).
pub(crate) fn robot_ir(db: &dyn Db, file: SourceFile, name: &str) -> Option<(Robot, bool)> {
    let loc = robot_loc(db, file, name)?;
    let valid = queries::robot_geometry(db, loc).as_ref().is_some_and(|g| g.tree_valid);
    queries::robot_ir(db, loc).clone().map(|r| (r, valid))
}

/// The number of base inertial parameters (guide 3.5.2, `robotc base`) and the cost of the
/// inverse dynamic model written with them (`dyn --base`); `None` if the robot has no joint
/// or the method fails.
fn base_parameters_line(robot: &Robot, limit: u64) -> Option<String> {
    use robotc_models::dynamic::closed_loop::{ClosedLoopModel, closed_loop_model};
    use robotc_models::dynamic::{Terms, newton_euler};
    use robotc_models::identification::base_symbolic::{base_parameters, base_robot};
    if robot.n_tree_joints() == 0 {
        return None;
    }
    // pure computations, as in `build_model`, under the live budget; with loops the base
    // parameters keep the torques of the active joints (4.39), so the model shown is `dyn-closed`
    let closed = !robot.loops.is_empty();
    let built = catch_generator(|| {
        budget::limited(limit, || {
            let base = base_parameters(robot);
            let reduced = base_robot(robot, &base);
            let options = robotc_models::ModelOptions::default();
            let listing = if closed {
                closed_loop_model(&reduced, ClosedLoopModel::InverseDynamics, Terms::default(), &["GAM*"], &options)
                    .ok()
            } else {
                Some(newton_euler::inverse_dynamic_model(&reduced, Terms::default(), &["GAM*"], &options))
            };
            (base.base.len(), listing)
        })
    })?;
    let Ok((count, listing)) = built else {
        return Some(format!("- base inertial parameters (`robotc base`): {TOO_LARGE}"));
    };
    let model = if closed { "dyn-closed --base" } else { "dyn --base" };
    Some(match listing {
        Some(l) => format!(
            "- base inertial parameters (`robotc base`): {count}; with them, the inverse dynamic model (`{model}`): `{}`",
            op_count_line(&l)
        ),
        None => format!("- base inertial parameters (`robotc base`): {count}"),
    })
}

/// The inverse geometric model's line: the method chosen and the number of solutions in
/// general (guide 2.3), or why there is none.
fn igm_line(db: &dyn Db, file: SourceFile, name: &str, limit: u64) -> Option<String> {
    let text = match igm_live(db, robot_loc(db, file, name)?, limit).as_ref()? {
        IgmLive::Summary(s) => s.text(),
        IgmLive::TooLarge => format!("{TOO_LARGE} (use `robotc model --model {}`)", IGM.id),
        IgmLive::Failed => format!("not built live (use `robotc model --model {}`)", IGM.id),
    };
    Some(format!("- {} (`{}`): {text}", IGM.title, IGM.id))
}

/// `Number of operations : A '+' or '-', M '*' or '/'`, as SYMORO+ prints it (then, for a
/// model ending with a numeric solve, `; plus a numeric LU solve …`).
pub(crate) fn op_count_line(listing: &ModelListing) -> String {
    let line = format!("Number of operations : {} '+' or '-', {} '*' or '/'", listing.after.add, listing.after.mul);
    match &listing.solve {
        Some(s) => format!("{line}; {}", s.summary()),
        None => line,
    }
}

/// The frames of a joint declared as `name`: one, or every frame of a composite joint
/// (`name.1`, `name.2`, …, `name`), in order.
pub(crate) fn joint_frames<'r>(robot: &'r Robot, name: &str) -> Vec<&'r Frame> {
    let prefix = format!("{name}.");
    let composite: Vec<&Frame> = robot
        .frames
        .iter()
        .filter(|f| f.composite.is_some() && (f.name == name || f.name.starts_with(&prefix)))
        .collect();
    if !composite.is_empty() {
        return composite;
    }
    robot.frame_by_name(name).into_iter().collect()
}

/// The name of frame `j` (`base` for 0).
pub(crate) fn frame_name(robot: &Robot, j: usize) -> String {
    if j == 0 { "base".to_string() } else { robot.frame(j).map(|f| f.name.clone()).unwrap_or_else(|| j.to_string()) }
}

/// σ as the guide writes it, with its meaning.
pub(crate) fn sigma_text(sigma: Sigma) -> &'static str {
    match sigma {
        Sigma::Revolute => "σ = 0 (revolute)",
        Sigma::Prismatic => "σ = 1 (prismatic)",
        Sigma::Fixed => "σ = 2 (fixed)",
    }
}

/// Degrees, with at most 4 decimals and no trailing zeros.
pub(crate) fn degrees(rad: f64) -> String {
    let deg = rad.to_degrees();
    let mut s = format!("{deg:.4}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s == "-0" { "0".to_string() } else { s }
}

fn value_of(robot: &Robot) -> impl Fn(&str) -> Option<f64> + '_ {
    move |name: &str| {
        let p = robot.params.iter().find(|p| p.name == name)?;
        p.value.as_ref()?.eval(&|n| robot.params.iter().find(|q| q.name == n)?.value.as_ref()?.const_value())
    }
}

fn number(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".to_string() } else { s.to_string() }
}

/// A geometric parameter with its unit: lengths in m, angles as multiples of π with degrees.
fn param_cell(robot: &Robot, e: &Expr, angle: bool) -> String {
    let text = e.guide();
    if e.is_zero() {
        return "0".to_string();
    }
    let lookup = value_of(robot);
    if angle {
        if e.symbols().iter().any(|s| robot.frames.iter().any(|f| f.joint.as_ref().is_some_and(|v| v.q == *s))) {
            return format!("{text} (joint variable, rad)");
        }
        return match e.eval(&lookup) {
            Some(v) => format!("{text} (= {}°)", degrees(v)),
            None => format!("{text} rad"),
        };
    }
    match e.eval(&lookup) {
        Some(_) if e.is_constant() => format!("{text} m"),
        Some(v) => format!("{text} (= {} m)", number(v)),
        None => format!("{text} (m)"),
    }
}

// ---------------------------------------------------------------------------------------------
// joints and frames

fn joint_markdown(db: &dyn Db, def: &Definition) -> Option<String> {
    let robot_name = def.robot.as_deref()?;
    let (robot, valid) = robot_ir(db, def.file, robot_name)?;
    let frames = joint_frames(&robot, &def.name);
    let mut out = String::new();
    let label = def.kind.label();
    let composite = frames.first().and_then(|f| f.composite.clone());
    match (&composite, frames.as_slice()) {
        (_, []) => {
            let _ = writeln!(
                out,
                "**{label}** `{}` of robot `{robot_name}`\n\nnot numbered: the robot's frames have errors",
                def.name
            );
            return Some(out);
        }
        (Some((ty, _)), fs) if fs.len() > 1 || def.kind == DefKind::Joint => {
            let (first, last) = (fs[0].j, fs[fs.len() - 1].j);
            let _ = writeln!(
                out,
                "**{label}** `{}` of robot `{robot_name}`: composite joint `{ty}`, frames {first}…{last}\n",
                def.name
            );
        }
        (_, [f]) => {
            let _ = writeln!(out, "**{label}** `{}` of robot `{robot_name}`: frame {}\n", def.name, f.j);
        }
        _ => {}
    }
    for (i, f) in frames.iter().enumerate() {
        if frames.len() > 1 {
            let _ = writeln!(out, "\n---\n\n**frame {}** `{}` (element {} of {})\n", f.j, f.name, i + 1, frames.len());
        }
        frame_section(&robot, f, valid, &mut out);
    }
    if def.kind == DefKind::CutJoint
        && let Some(f) = frames.first()
        && let FrameRole::Cut { loop_index } = f.role
        && let Some(l) = robot.loops.get(loop_index)
    {
        let _ = writeln!(
            out,
            "\ncut joint of loop `{}`: between link {} (`{}`) and link {} (`{}`), closure frame {}",
            l.name,
            l.i,
            frame_name(&robot, l.i),
            l.j,
            frame_name(&robot, l.j),
            l.closure
        );
    }
    Some(out)
}

fn frame_section(robot: &Robot, f: &Frame, valid: bool, out: &mut String) {
    let mu = if f.mu { "μ = 1 (active)" } else { "μ = 0 (passive)" };
    let _ = writeln!(out, "- j = {}, a(j) = {} (`{}`)", f.j, f.ant, frame_name(robot, f.ant));
    let _ = writeln!(out, "- {}, {mu}", sigma_text(f.sigma));
    let names = ["γ", "b", "α", "d", "θ", "r"];
    for (k, (name, e)) in names.iter().zip(f.params()).enumerate() {
        let angle = matches!(k, 0 | 2 | 4);
        let _ = writeln!(out, "- {name} = {}", param_cell(robot, e, angle));
    }
    match &f.joint {
        Some(v) => {
            let _ = writeln!(out, "- joint variable: `{}` (velocity `{}`, acceleration `{}`)", v.q, v.qp, v.qdp);
        }
        None => {
            let _ = writeln!(out, "- no joint variable (fixed frame)");
        }
    }
    if let Some(k) = &f.stiffness {
        let _ = writeln!(out, "- elastic: stiffness K = {}", k.guide());
    }
    if !f.limits.is_empty() {
        let units = robotc_ir::table::limit_units(f.sigma);
        let given: Vec<String> = robotc_ir::JointLimits::NAMES
            .iter()
            .zip(f.limits.values())
            .zip(units)
            .filter_map(|((name, e), unit)| Some(format!("{name} = {} {unit}", e?.guide())))
            .collect();
        let _ = writeln!(out, "- limits (SI): {}", given.join(", "));
    }
    if !valid {
        return;
    }
    let Some(Ok(matrix)) = catch_generator(|| {
        budget::limited(LIVE_MODEL_BUDGET, || {
            let mut g = Graph::new();
            let m = geometric::transform(robot, &mut g, f.j as FrameId);
            let mut cells: Vec<Vec<String>> = (0..3).map(|r| (0..4).map(|s| g.print(m.get(r, s))).collect()).collect();
            cells.push(["0", "0", "0", "1"].map(str::to_string).to_vec());
            cells
        })
    }) else {
        return;
    };
    let _ = writeln!(out, "\n{}T{} (1.3):\n", f.ant, f.j);
    out.push_str(&matrix_block(&matrix));
}

/// A 4×4 matrix in a code block, columns aligned.
fn matrix_block(cells: &[Vec<String>]) -> String {
    let mut widths = [0usize; 4];
    for row in cells {
        for (w, c) in widths.iter_mut().zip(row) {
            *w = (*w).max(c.chars().count());
        }
    }
    let mut out = String::from("```text\n");
    for row in cells {
        let line: Vec<String> = row.iter().zip(widths).map(|(c, w)| format!("{c:<w$}")).collect();
        let _ = writeln!(out, "[ {} ]", line.join("  "));
    }
    out.push_str("```\n");
    out
}

// ---------------------------------------------------------------------------------------------
// robots

fn robot_markdown(db: &dyn Db, file: SourceFile, name: &str, limit: u64) -> Option<String> {
    let (robot, valid) = robot_ir(db, file, name)?;
    let mobile = robot_loc(db, file, name)
        .and_then(|loc| queries::robot_ast(db, loc).as_ref())
        .is_some_and(|s| s.robot.stmts.iter().any(|s| matches!(s, Stmt::Base(b) if b.mobile.is_some())));
    let mut out = String::new();
    let _ = writeln!(out, "**robot** `{}`: {}\n", robot.name, robot.structure.describe());
    let joints = robot.frames.iter().filter(|f| f.joint.is_some()).count();
    let active = robot.n_active();
    let fixed = robot.frames.iter().filter(|f| f.role == FrameRole::Tree && f.sigma == Sigma::Fixed).count();
    let _ = writeln!(out, "- links: n = {} moving links, {} frames", robot.n_links(), robot.n_frames());
    let _ = writeln!(out, "- joints: {joints} ({active} active, {} passive)", joints - active.min(joints));
    if fixed > 0 {
        let _ = writeln!(out, "- fixed frames: {fixed}");
    }
    let _ = writeln!(out, "- loops: B = {}", robot.n_loops());
    if mobile {
        let _ = writeln!(out, "- DOF: {active} (active joints), plus the 6 of the mobile base");
    } else {
        let _ = writeln!(out, "- DOF: {active} (active joints)");
    }
    if !valid {
        let _ = writeln!(out, "\nmodels: not available (the frames have errors)");
        return Some(out);
    }
    if robot.n_frames() > MODEL_FRAME_CAP {
        let _ = writeln!(
            out,
            "\nmodels: not computed on hover for robots of more than {MODEL_FRAME_CAP} frames (use `robotc model`)"
        );
        return Some(out);
    }
    let mut models = String::new();
    for kind in MODEL_KINDS {
        match build_model(kind, &robot, limit) {
            Built::Model(listing) => {
                let _ = writeln!(models, "- {} (`{}`): `{}`", kind.title, kind.id, op_count_line(&listing));
            }
            Built::TooLarge => {
                let _ = writeln!(models, "- {} (`{}`): {TOO_LARGE} (use `robotc model`)", kind.title, kind.id);
            }
            Built::NotApplicable => {}
        }
    }
    if let Some(line) = igm_line(db, file, name, limit) {
        let _ = writeln!(models, "{line}");
    }
    if let Some(line) = base_parameters_line(&robot, limit) {
        let _ = writeln!(models, "{line}");
    }
    if !models.is_empty() {
        let _ = writeln!(out, "\nmodels:\n\n{models}");
    }
    Some(out.trim_end().to_string() + "\n")
}

// ---------------------------------------------------------------------------------------------
// links

fn link_markdown(db: &dyn Db, file: SourceFile, robot_name: &str, l: &ast::LinkDecl) -> Option<String> {
    let (robot, _) = robot_ir(db, file, robot_name)?;
    let head = l.target.text.split('.').next().unwrap_or(&l.target.text);
    let link = robot
        .links
        .iter()
        .find(|k| k.name == l.target.text)
        .or_else(|| {
            // a composite joint's link is carried by its last element
            let frames = joint_frames(&robot, head);
            let j = frames.last()?.j;
            robot.links.iter().find(|k| k.j == j)
        })
        .or_else(|| robot.links.iter().find(|k| k.name == head))?;
    let mut out = String::new();
    let _ = writeln!(out, "**link** {} (`{}`) of robot `{robot_name}`\n", link.j, link.name);
    if link.massless {
        let _ = writeln!(out, "massless: every inertial parameter is 0\n");
    }
    let cells: Vec<(String, String)> = robotc_ir::Link::PARAM_NAMES
        .iter()
        .zip(link.params())
        .map(|(n, e)| {
            // a constant gets its SI unit (FV and FS have none: their units depend on σ)
            let unit = match *n {
                _ if e.is_zero() || !e.is_constant() => "",
                "XX" | "XY" | "XZ" | "YY" | "YZ" | "ZZ" | "IA" => " kg·m²",
                "MX" | "MY" | "MZ" => " kg·m",
                "M" => " kg",
                _ => "",
            };
            (n.to_string(), format!("{}{unit}", e.guide()))
        })
        .collect();
    let mut cells = cells;
    if link.gr != robotc_ir::Expr::one() {
        // the transmission ratio, shown only when the description gives one (default 1)
        cells.push(("GR".to_string(), link.gr.guide()));
    }
    let width = cells.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    out.push_str("```text\n");
    for (n, v) in &cells {
        let _ = writeln!(out, "{n:<width$} = {v}");
    }
    out.push_str("```\n");
    Some(out)
}

// ---------------------------------------------------------------------------------------------
// params

fn robot_syntax<'db>(db: &'db dyn Db, file: SourceFile, name: &str) -> Option<&'db ast::Robot> {
    queries::parse_file(db, file).file.items.iter().find_map(|item| match item {
        Item::Robot(r) if r.name.text == name => Some(r),
        _ => None,
    })
}

/// The SI unit of a unit as written: `mm` → `m`, `deg` → `rad`, `g` → `kg`.
fn si_unit(unit: &str) -> String {
    let mut out = String::new();
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        let si = match word.as_str() {
            "mm" | "cm" => "m",
            "deg" => "rad",
            "g" => "kg",
            w => w,
        };
        out.push_str(si);
        word.clear();
    };
    for c in unit.chars() {
        if c.is_alphabetic() {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

fn literal_unit(e: &ast::Expr) -> Option<&str> {
    match &e.kind {
        ast::ExprKind::Number { unit, .. } => unit.as_ref().map(|u| u.text.as_str()),
        ast::ExprKind::Neg(x) | ast::ExprKind::Paren(x) => literal_unit(x),
        ast::ExprKind::Binary(_, a, b) => literal_unit(a).or_else(|| literal_unit(b)),
        _ => None,
    }
}

fn param_markdown(db: &dyn Db, def: &Definition) -> Option<String> {
    let robot_name = def.robot.as_deref()?;
    let r = robot_syntax(db, def.file, robot_name)?;
    let decl = r.stmts.iter().find_map(|s| match s {
        Stmt::Param(p) if p.name.text == def.name => Some(p),
        _ => None,
    })?;
    let text = def.file.text(db);
    let mut out = String::new();
    let _ = writeln!(out, "**param** `{}` of robot `{robot_name}`\n", def.name);
    match &decl.value {
        Some(v) => {
            let written = text.get(v.span.clone()).unwrap_or("").trim();
            let _ = writeln!(out, "- value: `{written}` (as declared)");
            let si = robot_ir(db, def.file, robot_name)
                .and_then(|(robot, _)| robot.params.iter().find(|p| p.name == def.name)?.value.clone());
            if let Some(si) = si {
                let unit = literal_unit(v).map(si_unit).map(|u| format!(" {u}")).unwrap_or_default();
                let numeric = si.const_value().filter(|_| !matches!(si, Expr::Num(_))).map(number);
                match numeric {
                    Some(n) => {
                        let _ = writeln!(out, "- in SI: `{}{unit}` (= {n}{unit})", si.guide());
                    }
                    None => {
                        let _ = writeln!(out, "- in SI: `{}{unit}`", si.guide());
                    }
                }
            }
        }
        None => {
            let _ = writeln!(out, "- symbolic: no numeric value");
        }
    }
    let idx = index(db, def.file);
    let uses: Vec<String> =
        idx.refs.iter().filter(|rf| rf.target.as_ref() == Some(def)).map(|rf| use_site(r, rf.range.start)).collect();
    match uses.len() {
        0 => {
            let _ = writeln!(out, "- not used");
        }
        n => {
            let s = if n == 1 { "" } else { "s" };
            let _ = writeln!(out, "- used {n} time{s}: {}", uses.join(", "));
        }
    }
    Some(out)
}

fn field_at(block: &ast::Block, offset: usize) -> Option<&str> {
    block.fields.iter().find(|f| f.span.start <= offset && offset <= f.span.end).map(|f| f.name.text.as_str())
}

fn within(span: &Range<usize>, offset: usize) -> bool {
    span.start <= offset && offset <= span.end
}

/// Where a reference at `offset` is in a robot: `joint j3 (d)`, `param L`, `gravity`.
fn use_site(r: &ast::Robot, offset: usize) -> String {
    let in_block = |b: &Option<ast::Block>| b.as_ref().and_then(|b| field_at(b, offset)).map(|f| format!(" ({f})"));
    for s in &r.stmts {
        if !within(&s.span(), offset) {
            continue;
        }
        return match s {
            Stmt::Param(p) => format!("param `{}`", p.name.text),
            Stmt::Joint(j) => {
                let kw = if j.is_frame { "frame" } else { "joint" };
                format!("{kw} `{}`{}", j.name.text, in_block(&j.block).unwrap_or_default())
            }
            Stmt::Link(l) => {
                let f = match &l.body {
                    LinkBody::Block(b) => field_at(b, offset).map(|f| format!(" ({f})")),
                    _ => None,
                };
                format!("link `{}`{}", l.target.text, f.unwrap_or_default())
            }
            Stmt::Wrench(w) => format!("wrench `{}`{}", w.target.text, in_block(&w.block).unwrap_or_default()),
            Stmt::Loop(l) => match &l.cut {
                Some(c) if within(&c.span, offset) => {
                    format!("cut joint `{}`{}", c.name.text, in_block(&c.block).unwrap_or_default())
                }
                _ => format!("closure of loop `{}`{}", l.name.text, in_block(&l.closure).unwrap_or_default()),
            },
            Stmt::Gravity(_) => "gravity".to_string(),
            Stmt::Base(b) => format!("base{}", in_block(&b.block).unwrap_or_default()),
        };
    }
    "robot".to_string()
}

// ---------------------------------------------------------------------------------------------
// loops

fn loop_markdown(db: &dyn Db, def: &Definition) -> Option<String> {
    let robot_name = def.robot.as_deref()?;
    let (robot, _) = robot_ir(db, def.file, robot_name)?;
    let l = robot.loops.iter().find(|l| l.name == def.name)?;
    let mut out = String::new();
    let _ = writeln!(out, "**loop** `{}` of robot `{robot_name}`\n", l.name);
    let _ = writeln!(
        out,
        "- cut joint: `{}` (frame k = {}), between link {} (`{}`) and link {} (`{}`)",
        frame_name(&robot, l.cut),
        l.cut,
        l.i,
        frame_name(&robot, l.i),
        l.j,
        frame_name(&robot, l.j)
    );
    let _ = writeln!(out, "- closure frame: k+B = {}, fixed on link {}", l.closure, l.j);
    let _ = writeln!(out, "- common ancestor of the branches: link {} (`{}`)", l.root, frame_name(&robot, l.root));
    let frames = loop_frames(&robot, l);
    let passive: Vec<&Frame> = frames.iter().copied().filter(|f| f.joint.is_some() && !f.mu).collect();
    let names: Vec<String> = passive.iter().map(|f| format!("`{}` ({})", f.name, f.j)).collect();
    let _ = writeln!(out, "- passive joints: {}", if names.is_empty() { "none".to_string() } else { names.join(", ") });
    let (equations, why) = if planar_loop(&robot, l, &frames) {
        (3, "planar loop: its joint axes are parallel")
    } else {
        (6, "spatial loop")
    };
    let _ = writeln!(out, "- {} passive joints for {equations} constraint equations ({why})", passive.len());
    // the rank of Wp (2.36) of the robot's loops, closed from every joint at 0
    if let Some((rank, p)) = robotc_models::loops::nominal_wp_rank(&robot) {
        let verdict = if rank == p { "compatible" } else { "not compatible" };
        let _ = writeln!(
            out,
            "- rank of Wp at the nominal configuration: {rank}, p = {p} passive joints besides the cut joints ({verdict})"
        );
    }
    // the explicit solution of its passive joints, where it exists (Appendix 3)
    let vars: Vec<&str> = frames.iter().filter_map(|f| f.joint.as_ref()).map(|v| v.q.as_str()).collect();
    let explicit: Vec<String> = robotc_models::loops::explicit_solution(&robot)
        .into_iter()
        .filter(|(q, _)| vars.contains(&q.as_str()))
        .map(|(q, e)| format!("{q} = {}", e.guide()))
        .collect();
    if !explicit.is_empty() {
        let _ = writeln!(out, "\nexplicit solution:\n\n```text\n{}\n```", explicit.join("\n"));
    }
    Some(out)
}

/// The frames of a loop: both branches from the cut's ends down to (not including) their
/// common ancestor, then the cut frame and the closure frame.
fn loop_frames<'r>(robot: &'r Robot, l: &robotc_ir::Loop) -> Vec<&'r Frame> {
    let mut out: Vec<&Frame> = Vec::new();
    for end in [l.i, l.j] {
        for j in robot.path_to_base(end) {
            if j == l.root || j == 0 {
                break;
            }
            if let Some(f) = robot.frame(j)
                && !out.iter().any(|g| g.j == j)
            {
                out.push(f);
            }
        }
    }
    out.extend(robot.frame(l.cut));
    out.extend(robot.frame(l.closure));
    out
}

/// Whether every joint axis of the loop is parallel: α ≡ 0 (mod π) on every frame but those
/// on the common ancestor, whose axes (by γ and α) must coincide.
fn planar_loop(robot: &Robot, l: &robotc_ir::Loop, frames: &[&Frame]) -> bool {
    let lookup = value_of(robot);
    let mut first_axes: Vec<[f64; 3]> = Vec::new();
    for f in frames {
        let (Some(alpha), Some(gamma)) = (f.alpha.eval(&lookup), f.gamma.eval(&lookup)) else { return false };
        if f.ant == l.root {
            first_axes.push([gamma.sin() * alpha.sin(), -gamma.cos() * alpha.sin(), alpha.cos()]);
        } else if alpha.sin().abs() > 1e-9 {
            return false;
        }
    }
    let Some(first) = first_axes.first() else { return true };
    first_axes.iter().all(|a| {
        let dot: f64 = a.iter().zip(first).map(|(x, y)| x * y).sum();
        (dot.abs() - 1.0).abs() < 1e-9
    })
}

// ---------------------------------------------------------------------------------------------
// joint types and modules

/// The module path that names `file` (`std::joints`), if a `use` can name it.
fn module_name(db: &dyn Db, file: SourceFile) -> Option<String> {
    db.project().modules(db).iter().find_map(|(path, entry)| match entry {
        ModuleEntry::File(f) if *f == file => Some(path.clone()),
        _ => None,
    })
}

/// The `///` lines just above `offset`.
fn doc_comment(text: &str, offset: usize) -> String {
    let before = &text[..offset.min(text.len())];
    let mut lines: Vec<&str> = Vec::new();
    for line in before.lines().rev().skip(usize::from(!before.ends_with('\n'))) {
        let t = line.trim();
        match t.strip_prefix("///") {
            Some(doc) => lines.push(doc.strip_prefix(' ').unwrap_or(doc)),
            None => break,
        }
    }
    lines.reverse();
    lines.join("\n")
}

/// An element of a joint type as written, on one line.
pub(crate) fn element_text(text: &str, e: &ast::Element) -> String {
    let raw = text.get(e.span.clone()).unwrap_or(e.kind.value.keyword());
    raw.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn joint_type_markdown(db: &dyn Db, from: SourceFile, def: &Definition) -> Option<String> {
    let decl = queries::parse_file(db, def.file).file.items.iter().find_map(|item| match item {
        Item::JointType(t) if t.name.text == def.name => Some(t),
        _ => None,
    })?;
    let text = def.file.text(db);
    let mut out = String::new();
    let origin = match module_name(db, def.file) {
        Some(m) if def.file != from => format!("from module `{m}`"),
        _ => "declared in this file".to_string(),
    };
    let dof = decl.elements.iter().filter(|e| e.kind.value != ast::ElementaryKind::Fixed).count();
    let _ = writeln!(out, "**joint_type** `{}`: {} elements, {dof} DOF, {origin}\n", def.name, decl.elements.len());
    let doc = doc_comment(text, decl.span.start);
    if !doc.is_empty() {
        let _ = writeln!(out, "{doc}\n");
    }
    out.push_str("```text\n");
    let texts: Vec<String> = decl.elements.iter().map(|e| element_text(text, e)).collect();
    let width = texts.iter().map(|t| t.chars().count()).max().unwrap_or(0);
    for (i, (e, written)) in decl.elements.iter().zip(&texts).enumerate() {
        let sigma = match e.kind.value {
            ast::ElementaryKind::Revolute => 0,
            ast::ElementaryKind::Prismatic => 1,
            ast::ElementaryKind::Fixed => 2,
        };
        let _ = writeln!(out, "{}. {written:<width$}  σ = {sigma}", i + 1);
    }
    out.push_str("```\n");
    let _ =
        writeln!(out, "\nthe use site's fields are added to the first element's; the last element carries the link");
    Some(out)
}

fn module_markdown(db: &dyn Db, file: SourceFile, decl: &ast::UseDecl) -> String {
    let path = module_path_of_use(decl);
    let Some(module) = module_file(db, &path).filter(|m| *m != file) else {
        return format!("**module** `{path}`: not found\n");
    };
    let types: Vec<String> = queries::parse_file(db, module)
        .file
        .items
        .iter()
        .filter_map(|item| match item {
            Item::JointType(t) => {
                let dof = t.elements.iter().filter(|e| e.kind.value != ast::ElementaryKind::Fixed).count();
                Some(format!("- `{}` ({dof} DOF)", t.name.text))
            }
            _ => None,
        })
        .collect();
    let mut out = format!("**module** `{path}`\n\n");
    if types.is_empty() {
        out.push_str("declares no joint type\n");
    } else {
        let _ = writeln!(out, "joint types:\n\n{}", types.join("\n"));
    }
    out
}

/// Every `Value` expression of a block (for the angle-literal hints).
pub(crate) fn block_exprs<'a>(b: &'a ast::Block, out: &mut Vec<(&'a str, &'a ast::Expr)>) {
    fn values<'a>(name: &'a str, v: &'a Value, out: &mut Vec<(&'a str, &'a ast::Expr)>) {
        match v {
            Value::Expr(e) => out.push((name, e)),
            Value::Vector(vs, _) => vs.iter().for_each(|v| values(name, v, out)),
        }
    }
    for f in &b.fields {
        values(&f.name.text, &f.value, out);
    }
}
