//! The tracked queries, from text to diagnostics and the robot IR.

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use robotc_ir::Robot;
use robotc_sema::{Dynamics, Geometry, JointTypeDef};
use robotc_syntax::ast::{self, Item, UseImports};
use robotc_syntax::{Diagnostic, Rebase, Severity, Span};

use crate::{Db, ModuleEntry, SourceFile};

/// A file's syntax tree and its syntax errors.
#[derive(Clone, Debug, PartialEq)]
pub struct Parsed {
    pub file: ast::File,
    pub diagnostics: Vec<Diagnostic>,
}

#[salsa::tracked(returns(ref))]
pub fn parse_file(db: &dyn Db, file: SourceFile) -> Parsed {
    let (tree, diagnostics) = robotc_syntax::parse(file.text(db));
    Parsed { file: tree, diagnostics }
}

/// A robot, named by its file and name.
#[salsa::interned(debug)]
pub struct RobotLoc<'db> {
    pub file: SourceFile,
    #[returns(ref)]
    pub name: String,
}

/// The robots of a file, in order (the first of duplicate names only).
#[salsa::tracked(returns(ref))]
pub fn file_robots(db: &dyn Db, file: SourceFile) -> Vec<String> {
    let index = robot_items(db, file);
    let mut names: Vec<(usize, String)> = index.iter().map(|(name, i)| (*i, name.clone())).collect();
    names.sort();
    names.into_iter().map(|(_, name)| name).collect()
}

/// The item index of each robot of a file (the first of duplicate names): one pass over the
/// file, so that finding a robot's item costs O(1), not a scan (a file of thousands of robots
/// would otherwise cost O(n²) per edit).
#[salsa::tracked(returns(ref))]
pub fn robot_items(db: &dyn Db, file: SourceFile) -> HashMap<String, usize> {
    let mut index = HashMap::new();
    for (i, item) in parse_file(db, file).file.items.iter().enumerate() {
        if let Item::Robot(r) = item {
            index.entry(r.name.text.clone()).or_insert(i);
        }
    }
    index
}

/// The robot item of `loc`.
fn robot_item<'a>(db: &'a dyn Db, loc: RobotLoc<'_>) -> Option<&'a ast::Robot> {
    let file = *loc.file(db);
    let i = *robot_items(db, file).get(loc.name(db))?;
    match parse_file(db, file).file.items.get(i) {
        Some(Item::Robot(r)) => Some(r),
        _ => None,
    }
}

pub fn robots(db: &dyn Db, file: SourceFile) -> Vec<RobotLoc<'_>> {
    file_robots(db, file).iter().map(|name| RobotLoc::new(db, file, name.clone())).collect()
}

fn robot_span(db: &dyn Db, loc: RobotLoc<'_>) -> Option<Span> {
    robot_item(db, loc).map(|r| r.span.clone())
}

/// Where the robot item starts in its file.
#[salsa::tracked(returns(copy))]
pub fn robot_offset<'db>(db: &'db dyn Db, loc: RobotLoc<'db>) -> Option<usize> {
    robot_span(db, loc).map(|span| span.start)
}

/// The robot's syntax tree with spans relative to its start: taken from the file's tree and
/// rebased, so that it compares equal after an edit elsewhere in the file (even one that moves
/// it) and everything computed from it is reused.
#[salsa::tracked(returns(ref))]
pub fn robot_ast<'db>(db: &'db dyn Db, loc: RobotLoc<'db>) -> Option<RobotSyntax> {
    let parsed = parse_file(db, *loc.file(db));
    let mut robot = robot_item(db, loc)?.clone();
    let span = robot.span.clone();
    let complete = !parsed.diagnostics.iter().any(|d| d.span.start > span.start && d.span.start <= span.end);
    robot.rebase(span.start);
    Some(RobotSyntax { robot, complete })
}

/// A robot's syntax tree, and whether it parsed without error.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSyntax {
    pub robot: ast::Robot,
    /// False when statements were skipped by error recovery: names they declared are
    /// missing, so "unknown name" errors would be noise and are not reported.
    pub complete: bool,
}

/// Drops the unknown-name errors of a robot whose text has syntax errors (see
/// [`RobotSyntax::complete`]).
fn without_follow_on_errors(diagnostics: &mut Vec<Diagnostic>, syntax: &RobotSyntax) {
    if !syntax.complete {
        diagnostics.retain(|d| d.code != "E0101");
    }
}

/// The joint types a file declares, lowered, with their diagnostics.
#[derive(Clone, Debug, PartialEq)]
pub struct ModuleTypes {
    pub types: Vec<JointTypeDef>,
    pub diagnostics: Vec<Diagnostic>,
}

#[salsa::tracked(returns(ref))]
pub fn module_joint_types(db: &dyn Db, file: SourceFile) -> ModuleTypes {
    let mut types: Vec<JointTypeDef> = Vec::new();
    let mut diagnostics = Vec::new();
    let mut first_span: HashMap<String, Span> = HashMap::new();
    for item in &parse_file(db, file).file.items {
        let Item::JointType(decl) = item else { continue };
        if let Some(first) = first_span.get(&decl.name.text) {
            diagnostics.push(
                Diagnostic::error(
                    "E0102",
                    decl.name.span.clone(),
                    format!("duplicate joint type `{}`", decl.name.text),
                )
                .with_label(first.clone(), "first declared here"),
            );
            continue;
        }
        first_span.insert(decl.name.text.clone(), decl.name.span.clone());
        let (def, diags) = robotc_sema::lower_joint_type(decl);
        types.push(def);
        diagnostics.extend(diags);
    }
    ModuleTypes { types, diagnostics }
}

/// The joint types visible in a file (its own and the imported ones), and the diagnostics
/// of its `use` declarations.
#[derive(Clone, Debug, PartialEq)]
pub struct Visible {
    pub types: Arc<HashMap<String, JointTypeDef>>,
    pub diagnostics: Vec<Diagnostic>,
}

#[salsa::tracked(returns(ref))]
pub fn visible_joint_types(db: &dyn Db, file: SourceFile) -> Visible {
    let mut types: HashMap<String, JointTypeDef> =
        module_joint_types(db, file).types.iter().map(|t| (t.name.clone(), t.clone())).collect();
    let mut diagnostics = Vec::new();
    // Where each visible name comes from: a second one of the same name is E0102 (the first stays).
    let local = ("declared in this file", "first declared here");
    let imported = ("imported by an earlier `use`", "first imported here");
    let mut origins: HashMap<String, (Span, (&str, &str))> = HashMap::new();
    for item in &parse_file(db, file).file.items {
        if let Item::JointType(decl) = item {
            origins.entry(decl.name.text.clone()).or_insert((decl.name.span.clone(), local));
        }
    }
    let mut import = |t: &JointTypeDef, span: &Span, diagnostics: &mut Vec<Diagnostic>| match origins.get(&t.name) {
        Some((first, (already, label))) => diagnostics.push(
            Diagnostic::error("E0102", span.clone(), format!("duplicate joint type `{}`: already {already}", t.name))
                .with_label(first.clone(), *label)
                .with_hint(
                    "a joint type has one definition in a file: remove one of the two, or rename the local \
                     joint type (a `use` cannot rename; import the other names one by one instead of `*`)",
                ),
        ),
        None => {
            origins.insert(t.name.clone(), (span.clone(), imported));
            types.insert(t.name.clone(), t.clone());
        }
    };
    let modules: &BTreeMap<String, ModuleEntry> = db.project().modules(db);
    for item in &parse_file(db, file).file.items {
        let Item::Use(decl) = item else { continue };
        let path = crate::module_path_of_use(decl);
        let path_span = match (decl.path.first(), decl.path.last()) {
            (Some(a), Some(b)) => a.span.start..b.span.end,
            _ => decl.span.clone(),
        };
        let module = match modules.get(&path) {
            Some(ModuleEntry::File(f)) => *f,
            Some(ModuleEntry::Missing(reason)) => {
                diagnostics.push(
                    Diagnostic::error("E0103", path_span, format!("cannot use `{path}`: {reason}"))
                        .with_hint(use_hint(&path)),
                );
                continue;
            }
            None => {
                let hint = robotc_sema::did_you_mean(&path, modules.keys().map(String::as_str))
                    .unwrap_or_else(|| use_hint(&path));
                diagnostics
                    .push(Diagnostic::error("E0103", path_span, format!("module `{path}` not found")).with_hint(hint));
                continue;
            }
        };
        if module == file {
            continue;
        }
        if let Some(d) = crate::encoding_diagnostic(module.text(db)) {
            let at = robotc_syntax::LineIndex::new(module.text(db)).line_col(d.span.start);
            let message = format!(
                "cannot use `{path}`: {} is not valid UTF-8 (line {}, column {})",
                module.path(db),
                at.line + 1,
                at.col + 1
            );
            // its joint types are still imported (from the decoded text): no follow-on E0101
            diagnostics.push(Diagnostic { span: path_span.clone(), message, labels: Vec::new(), ..d });
        }
        let available = &module_joint_types(db, module).types;
        match &decl.imports {
            UseImports::Glob(star) => {
                for t in available {
                    import(t, star, &mut diagnostics);
                }
            }
            UseImports::Names(names) => {
                for name in names {
                    match available.iter().find(|t| t.name == name.text) {
                        Some(t) => import(t, &name.span, &mut diagnostics),
                        None => {
                            let hint = robotc_sema::did_you_mean(&name.text, available.iter().map(|t| t.name.as_str()))
                                .unwrap_or_else(|| {
                                    let names: Vec<&str> = available.iter().map(|t| t.name.as_str()).collect();
                                    format!("`{path}` declares: {}", names.join(", "))
                                });
                            diagnostics.push(
                                Diagnostic::error(
                                    "E0103",
                                    name.span.clone(),
                                    format!("no joint type `{}` in `{path}`", name.text),
                                )
                                .with_hint(hint),
                            );
                        }
                    }
                }
            }
        }
    }
    Visible { types: Arc::new(types), diagnostics }
}

fn use_hint(path: &str) -> String {
    if path.starts_with("std") {
        "the std modules are: std::joints".to_string()
    } else {
        let file = path.replace("::", "/");
        format!("a module path names a file under the project root: `{file}.symo`")
    }
}

/// The lowered geometry of a robot.
#[salsa::tracked(returns(ref))]
pub fn robot_geometry<'db>(db: &'db dyn Db, loc: RobotLoc<'db>) -> Option<Geometry> {
    let syntax = robot_ast(db, loc).as_ref()?;
    let visible = visible_joint_types(db, *loc.file(db));
    let mut geometry = robotc_sema::lower_geometry(&syntax.robot, visible.types.as_ref());
    without_follow_on_errors(&mut geometry.diagnostics, syntax);
    Some(geometry)
}

/// The geometric diagnostics of a robot: lowering and the frame-error validation
/// (relative to the robot's start).
#[salsa::tracked(returns(ref))]
pub fn geometry_diagnostics<'db>(db: &'db dyn Db, loc: RobotLoc<'db>) -> Vec<Diagnostic> {
    let Some(g) = robot_geometry(db, loc) else { return Vec::new() };
    let mut out = g.diagnostics.clone();
    out.extend(robotc_sema::validate_geometry(g));
    out
}

/// The lowered dynamic and additional parameters of a robot.
#[salsa::tracked(returns(ref))]
pub fn robot_dynamics<'db>(db: &'db dyn Db, loc: RobotLoc<'db>) -> Option<Dynamics> {
    let syntax = robot_ast(db, loc).as_ref()?;
    let g = robot_geometry(db, loc).as_ref()?;
    let mut dynamics = robotc_sema::lower_dynamics(&syntax.robot, g);
    without_follow_on_errors(&mut dynamics.diagnostics, syntax);
    Some(dynamics)
}

/// The robot IR: what the model generators consume.
#[salsa::tracked(returns(ref))]
pub fn robot_ir<'db>(db: &'db dyn Db, loc: RobotLoc<'db>) -> Option<Robot> {
    let g = robot_geometry(db, loc).as_ref()?;
    let d = robot_dynamics(db, loc).as_ref()?;
    Some(robotc_sema::assemble(g, d))
}

/// The closed-loop diagnostics of a robot (E06xx, W06xx: closure, compatibility, mobility;
/// [`robotc_models::loops::loop_diagnostics`]), relative to the robot's start. Empty, at no
/// cost, for a robot without loops, and for a robot whose geometry has errors (its loops are
/// not what the user meant yet).
#[salsa::tracked(returns(ref))]
pub fn loop_diagnostics<'db>(db: &'db dyn Db, loc: RobotLoc<'db>) -> Vec<Diagnostic> {
    // the geometry first: a robot without loops does not assemble its IR here
    if robot_geometry(db, loc).as_ref().is_none_or(|g| g.loops.is_empty())
        || geometry_diagnostics(db, loc).iter().any(|d| d.severity == Severity::Error)
    {
        return Vec::new();
    }
    let Some(robot) = robot_ir(db, loc) else { return Vec::new() };
    let Some(syntax) = robot_ast(db, loc) else { return Vec::new() };
    let loop_span = |name: &str| {
        syntax.robot.stmts.iter().find_map(|s| match s {
            ast::Stmt::Loop(l) if l.name.text == name => Some(l.name.span.clone()),
            _ => None,
        })
    };
    // a joint of the spec by its frame name (`wrist.1` is declared as `wrist`), or a cut joint
    let joint_span = |name: &str| {
        let decl = name.split('.').next().unwrap_or(name);
        syntax.robot.stmts.iter().find_map(|s| match s {
            ast::Stmt::Joint(j) if j.name.text == decl => Some(j.name.span.clone()),
            ast::Stmt::Loop(l) => l.cut.as_ref().filter(|c| c.name.text == decl).map(|c| c.name.span.clone()),
            _ => None,
        })
    };
    robotc_models::loops::loop_diagnostics(robot)
        .into_iter()
        .map(|p| {
            let span = loop_span(&p.loop_name).unwrap_or_else(|| syntax.robot.name.span.clone());
            let mut d = if p.error {
                Diagnostic::error(p.code, span, p.message)
            } else {
                Diagnostic::warning(p.code, span, p.message)
            };
            for j in &p.joints {
                if let Some(s) = joint_span(j) {
                    d = d.with_label(s, format!("`{j}`"));
                }
            }
            d.with_hint(p.hint)
        })
        .collect()
}

/// Every diagnostic of a robot, relative to its start, sorted.
#[salsa::tracked(returns(ref))]
pub fn robot_diagnostics<'db>(db: &'db dyn Db, loc: RobotLoc<'db>) -> Vec<Diagnostic> {
    let geometric = geometry_diagnostics(db, loc).clone();
    let mut out = match (robot_geometry(db, loc), robot_dynamics(db, loc)) {
        (Some(g), Some(d)) => robotc_sema::robot_diagnostics(geometric, g, d),
        _ => geometric,
    };
    let loops = loop_diagnostics(db, loc);
    if !loops.is_empty() {
        out.extend(loops.iter().cloned());
        out.sort_by_key(|d| (d.span.start, d.code));
    }
    out
}

/// W0001 for a file that parses and declares neither a robot nor a joint type (empty, comments
/// only, or `use` declarations only): nothing to check, nothing another file can use. A file
/// with syntax errors is not warned (the broken text may be the robot).
fn declares_nothing(file: &ast::File, syntax: &[Diagnostic]) -> Option<Diagnostic> {
    let declares = file.items.iter().any(|i| matches!(i, Item::Robot(_) | Item::JointType(_)));
    (!declares && syntax.is_empty()).then(|| {
        Diagnostic::warning("W0001", 0..0, "the file declares no robot").with_hint(
            "declare one: `robot NAME { joint j1 revolute on base }` (or `joint_type NAME { … }` in a module)",
        )
    })
}

/// Every diagnostic of a file, with absolute spans, in source order; only E0003 for a text that
/// was not UTF-8 ([`crate::encoding_diagnostic`]).
#[salsa::tracked(returns(ref))]
pub fn file_diagnostics(db: &dyn Db, file: SourceFile) -> Vec<Diagnostic> {
    // a text that is not what the user wrote is not checked further
    if let Some(d) = crate::encoding_diagnostic(file.text(db)) {
        return vec![d];
    }
    let parsed = parse_file(db, file);
    let mut out = parsed.diagnostics.clone();
    out.extend(declares_nothing(&parsed.file, &parsed.diagnostics));
    out.extend(module_joint_types(db, file).diagnostics.iter().cloned());
    out.extend(visible_joint_types(db, file).diagnostics.iter().cloned());
    let mut seen: HashMap<&str, &ast::Name> = HashMap::new();
    for item in &parsed.file.items {
        let Item::Robot(r) = item else { continue };
        if let Some(first) = seen.get(r.name.text.as_str()) {
            out.push(
                Diagnostic::error("E0102", r.name.span.clone(), format!("duplicate robot `{}`", r.name.text))
                    .with_label(first.span.clone(), "first declared here")
                    .with_hint("give each robot of a file its own name"),
            );
            continue;
        }
        seen.insert(&r.name.text, &r.name);
    }
    for loc in robots(db, file) {
        let Some(offset) = robot_offset(db, loc) else { continue };
        out.extend(robot_diagnostics(db, loc).iter().map(|d| d.clone().shifted(offset)));
    }
    out.sort_by_key(|d| (d.span.start, d.code));
    out.dedup();
    robotc_syntax::cap_diagnostics(&mut out);
    out
}
