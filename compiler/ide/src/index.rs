//! The names of a file: every declaration ([`Definition`]) and every use of a name
//! ([`Reference`]), resolved syntactically in the scopes of the language:
//!
//! - a file declares robots and joint types; `use` brings joint types of other modules (std
//!   or project files) into it;
//! - a robot declares joints, frames, cut joints, parameters and loops; `on j1`, `link j3`,
//!   `wrench j6`, `between j8 and j3` name its joints and frames (`wrist.pitch`, an element
//!   of a composite joint, names the joint `wrist`); identifiers in expressions name its
//!   parameters; `revolute`/`spherical`/… after a joint's name is its kind, a joint type.
//!
//! Built from the syntax tree that [`robotc_db::queries::parse_file`] caches (absolute spans).

use std::collections::HashMap;
use std::ops::Range;

use robotc_db::{Db, ModuleEntry, SourceFile, module_path_of_use, queries};
use robotc_syntax::ast::{self, Item, JointKind, Stmt, UseImports, Value};

/// What a definition declares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum DefKind {
    Robot,
    Joint,
    /// `frame tool on j6`: a fixed frame.
    Frame,
    /// The cut joint of a loop.
    CutJoint,
    Param,
    Loop,
    JointType,
    /// A module named by a `use` path.
    Module,
}

impl DefKind {
    /// How the kind is written in the language (for hover and outline).
    pub fn label(self) -> &'static str {
        match self {
            DefKind::Robot => "robot",
            DefKind::Joint => "joint",
            DefKind::Frame => "frame",
            DefKind::CutJoint => "cut joint",
            DefKind::Param => "param",
            DefKind::Loop => "loop",
            DefKind::JointType => "joint_type",
            DefKind::Module => "module",
        }
    }
}

/// A declaration.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Definition {
    pub kind: DefKind,
    pub name: String,
    pub file: SourceFile,
    /// The name in the declaration.
    pub name_range: Range<usize>,
    /// The whole declaration.
    pub full_range: Range<usize>,
    /// The robot that declares it (joints, frames, cut joints, params, loops).
    pub robot: Option<String>,
}

/// A use of a name: `range` is the name as written; `target` its declaration if it resolves.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reference {
    pub range: Range<usize>,
    pub target: Option<Definition>,
}

/// The definitions and references of one file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FileIndex {
    pub defs: Vec<Definition>,
    pub refs: Vec<Reference>,
}

impl FileIndex {
    /// The definition whose name, or the reference whose name, contains `offset`
    /// (an offset at the end of a name counts, as an editor's cursor after it).
    pub fn at(&self, offset: usize) -> Option<(Range<usize>, Option<Definition>)> {
        let hit = |r: &Range<usize>| r.start <= offset && offset <= r.end;
        if let Some(d) = self.defs.iter().find(|d| hit(&d.name_range)) {
            return Some((d.name_range.clone(), Some(d.clone())));
        }
        self.refs.iter().find(|r| hit(&r.range)).map(|r| (r.range.clone(), r.target.clone()))
    }
}

/// The index of `file`.
pub fn index(db: &dyn Db, file: SourceFile) -> FileIndex {
    let tree = &queries::parse_file(db, file).file;
    let mut out = FileIndex::default();
    // file scope: robots and joint types declared here, then the imported joint types
    let mut types: HashMap<String, Definition> = HashMap::new();
    for item in &tree.items {
        match item {
            Item::Robot(r) => out.defs.push(def(DefKind::Robot, &r.name, file, r.span.clone(), None)),
            Item::JointType(t) => {
                let d = def(DefKind::JointType, &t.name, file, t.span.clone(), None);
                types.entry(t.name.text.clone()).or_insert_with(|| d.clone());
                out.defs.push(d);
            }
            Item::Use(_) => {}
        }
    }
    for item in &tree.items {
        if let Item::Use(decl) = item {
            use_decl(db, file, decl, &mut types, &mut out);
        }
    }
    for item in &tree.items {
        if let Item::Robot(r) = item {
            robot(file, r, &types, &mut out);
        }
    }
    out
}

fn def(kind: DefKind, name: &ast::Name, file: SourceFile, full: Range<usize>, robot: Option<&str>) -> Definition {
    Definition {
        kind,
        name: name.text.clone(),
        file,
        name_range: name.span.clone(),
        full_range: full,
        robot: robot.map(str::to_string),
    }
}

/// The module file a `use` path names.
pub(crate) fn module_file(db: &dyn Db, path: &str) -> Option<SourceFile> {
    match db.project().modules(db).get(path) {
        Some(ModuleEntry::File(f)) => Some(*f),
        _ => None,
    }
}

fn use_decl(
    db: &dyn Db,
    file: SourceFile,
    decl: &ast::UseDecl,
    types: &mut HashMap<String, Definition>,
    out: &mut FileIndex,
) {
    let path = module_path_of_use(decl);
    let Some(module) = module_file(db, &path).filter(|m| *m != file) else {
        for n in &decl.path {
            out.refs.push(Reference { range: n.span.clone(), target: None });
        }
        return;
    };
    // the path's last segment names the module file
    if let (Some(first), Some(last)) = (decl.path.first(), decl.path.last()) {
        let text = module.text(db);
        let target = Definition {
            kind: DefKind::Module,
            name: path.clone(),
            file: module,
            name_range: 0..0,
            full_range: 0..text.len(),
            robot: None,
        };
        let _ = first;
        out.refs.push(Reference { range: last.span.clone(), target: Some(target) });
    }
    let declared: Vec<Definition> = queries::parse_file(db, module)
        .file
        .items
        .iter()
        .filter_map(|item| match item {
            Item::JointType(t) => Some(def(DefKind::JointType, &t.name, module, t.span.clone(), None)),
            _ => None,
        })
        .collect();
    match &decl.imports {
        UseImports::Glob(_) => {
            for d in declared {
                types.entry(d.name.clone()).or_insert(d);
            }
        }
        UseImports::Names(names) => {
            for n in names {
                let target = declared.iter().find(|d| d.name == n.text).cloned();
                if let Some(d) = &target {
                    types.entry(d.name.clone()).or_insert_with(|| d.clone());
                }
                out.refs.push(Reference { range: n.span.clone(), target });
            }
        }
    }
}

fn robot(file: SourceFile, r: &ast::Robot, types: &HashMap<String, Definition>, out: &mut FileIndex) {
    let robot = r.name.text.as_str();
    let mut joints: HashMap<String, Definition> = HashMap::new();
    let mut params: HashMap<String, Definition> = HashMap::new();
    for s in &r.stmts {
        let (kind, name, full) = match s {
            Stmt::Joint(j) => (if j.is_frame { DefKind::Frame } else { DefKind::Joint }, &j.name, j.span.clone()),
            Stmt::Param(p) => (DefKind::Param, &p.name, p.span.clone()),
            Stmt::Loop(l) => {
                out.defs.push(def(DefKind::Loop, &l.name, file, l.span.clone(), Some(robot)));
                let Some(c) = &l.cut else { continue };
                (DefKind::CutJoint, &c.name, c.span.clone())
            }
            _ => continue,
        };
        let d = def(kind, name, file, full, Some(robot));
        match kind {
            DefKind::Param => {
                params.entry(name.text.clone()).or_insert_with(|| d.clone());
            }
            DefKind::Joint | DefKind::Frame | DefKind::CutJoint => {
                joints.entry(name.text.clone()).or_insert_with(|| d.clone());
            }
            _ => {}
        }
        out.defs.push(d);
    }
    let joint_ref = |n: &ast::NameRef| -> Option<Reference> {
        if n.text == "base" {
            return None;
        }
        // `wrist.pitch` names the joint `wrist`
        let head = n.text.split('.').next().unwrap_or(&n.text);
        let range = n.span.start..n.span.start + head.len();
        Some(Reference { range, target: joints.get(head).cloned() })
    };
    let kind_ref = |k: &ast::Spanned<JointKind>| -> Option<Reference> {
        match &k.value {
            JointKind::Named(name) => Some(Reference { range: k.span.clone(), target: types.get(name).cloned() }),
            JointKind::Elementary(_) => None,
        }
    };
    let mut refs: Vec<Reference> = Vec::new();
    let mut exprs: Vec<&ast::Expr> = Vec::new();
    let mut blocks: Vec<&ast::Block> = Vec::new();
    for s in &r.stmts {
        match s {
            Stmt::Param(p) => exprs.extend(p.value.iter()),
            Stmt::Joint(j) => {
                refs.extend(j.kind.as_ref().and_then(kind_ref));
                refs.extend(joint_ref(&j.antecedent));
                blocks.extend(j.block.iter());
            }
            Stmt::Link(l) => {
                refs.extend(joint_ref(&l.target));
                if let ast::LinkBody::Block(b) = &l.body {
                    blocks.push(b);
                }
            }
            Stmt::Wrench(w) => {
                refs.extend(joint_ref(&w.target));
                blocks.extend(w.block.iter());
            }
            Stmt::Loop(l) => {
                if let Some(c) = &l.cut {
                    refs.extend(kind_ref(&c.kind));
                    refs.extend(joint_ref(&c.from));
                    refs.extend(joint_ref(&c.to));
                    blocks.extend(c.block.iter());
                }
                blocks.extend(l.closure.iter());
            }
            Stmt::Gravity(g) => values(&g.value, &mut exprs),
            Stmt::Base(b) => blocks.extend(b.block.iter()),
        }
    }
    for b in blocks {
        for f in &b.fields {
            values(&f.value, &mut exprs);
        }
    }
    for e in exprs {
        idents(e, &mut |name, span| {
            refs.push(Reference { range: span, target: params.get(name).cloned() });
        });
    }
    out.refs.extend(refs);
}

fn values<'a>(v: &'a Value, out: &mut Vec<&'a ast::Expr>) {
    match v {
        Value::Expr(e) => out.push(e),
        Value::Vector(vs, _) => vs.iter().for_each(|v| values(v, out)),
    }
}

/// Every identifier of an expression (not the function names of calls).
pub(crate) fn idents(e: &ast::Expr, f: &mut dyn FnMut(&str, Range<usize>)) {
    match &e.kind {
        ast::ExprKind::Ident(name) => f(name, e.span.clone()),
        ast::ExprKind::Number { .. } => {}
        ast::ExprKind::Neg(x) | ast::ExprKind::Paren(x) => idents(x, f),
        ast::ExprKind::Binary(_, a, b) => {
            idents(a, f);
            idents(b, f);
        }
        ast::ExprKind::Call(_, args) => args.iter().for_each(|a| idents(a, f)),
    }
}
