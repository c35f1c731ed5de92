//! Lowering of the geometric description: parameters, joints and frames, composite joints,
//! loops; numbering of the frames (a(j) < j, cut joints n+1…n+B, closure frames
//! n+B+1…n+2B; guide 1.4, 1.5; the inner elements of composite cut joints are frames of the
//! tree, numbered after the declared ones) and the frame errors found while lowering.

use std::collections::{BTreeSet, HashMap};
use std::ops::Add;

use robotc_ir::{Expr, Frame, FrameRole, JointVar, Loop, Param, Sigma};
use robotc_syntax::ast::{self, JointKind, Modifier, Stmt};
use robotc_syntax::{Diagnostic, Span};

use crate::expr::{ExprLowerer, ParamInfo, Scope, Slot};
use crate::fields::{GEOMETRIC_FIELDS, JOINT_EXTRA_FIELDS, LIMIT_FIELDS, denavit_hartenberg, geometric_slot};
use crate::joint_type::{JointTypes, sigma_of};
use crate::limits::{Carrier, LimitFields};
use crate::names::did_you_mean;
use crate::numeric;
use crate::params::lower_params;
use crate::units::Dim;

/// The joint types of `std/joints.symo`, for hints.
const STD_JOINT_TYPES: [&str; 6] = ["spherical", "universal", "cylindrical", "planar", "planar_base", "floating_base"];

/// Where a frame was declared, for diagnostics and the IDE.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FrameSource {
    /// The whole statement.
    pub decl: Span,
    pub name: Span,
    pub antecedent: Option<Span>,
    /// The spans of the fields written, by name.
    pub fields: Vec<(String, Span)>,
    /// A virtual link: a `frame`, or an inner element of a composite joint.
    pub massless_virtual: bool,
    /// Declared with `joint … fixed` (a fixed frame with a link of its own).
    pub fixed_joint: bool,
}

impl FrameSource {
    pub fn field(&self, name: &str) -> Option<&Span> {
        self.fields.iter().find(|(n, _)| n == name).map(|(_, s)| s)
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoopSource {
    pub decl: Span,
    pub name: Span,
    pub cut_name: Option<Span>,
    pub from: Option<Span>,
    pub to: Option<Span>,
}

/// The lowered geometry of one robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    pub name: String,
    pub frames: Vec<Frame>,
    pub sources: Vec<FrameSource>,
    pub loops: Vec<Loop>,
    pub loop_sources: Vec<LoopSource>,
    /// n: the frames of the equivalent tree.
    pub n_tree: usize,
    pub params: Vec<Param>,
    pub param_spans: Vec<Span>,
    pub param_info: Vec<(String, ParamInfo)>,
    /// Symbols used by the geometry (and by parameter values).
    pub used: BTreeSet<String>,
    /// The antecedents form a valid tree (no unknown antecedent, no cycle, a(j) < j).
    pub tree_valid: bool,
    pub diagnostics: Vec<Diagnostic>,
}

impl Geometry {
    /// The names visible in the robot's expressions.
    pub fn scope(&self) -> Scope {
        let mut scope = Scope {
            params: self.param_info.iter().cloned().collect(),
            values: numeric::param_values(&self.params),
            ..Scope::default()
        };
        for f in &self.frames {
            if let Some(var) = &f.joint {
                let dim = if f.sigma == Sigma::Prismatic { Dim::LENGTH } else { Dim::NONE };
                scope.joint_vars.insert(var.q.clone(), dim);
            }
        }
        scope
    }

    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }
}

/// The antecedent of a frame before resolution.
enum AntRef<'a> {
    Name(&'a ast::NameRef),
    /// The previous element of the same composite joint (a frame index).
    Previous(usize),
}

/// A frame before numbering and lowering of its fields.
struct Proto<'a> {
    name: String,
    name_span: Span,
    decl: Span,
    sigma: Sigma,
    role: FrameRole,
    modifiers: &'a [ast::Spanned<Modifier>],
    ant: AntRef<'a>,
    /// The block written at the use site (first element of a composite only).
    block: Option<&'a ast::Block>,
    /// The constant fields from the joint type.
    type_fields: [Expr; 6],
    composite: Option<(String, usize, usize)>,
    /// Its index among the variables of its composite joint.
    var_index: usize,
    /// The use-site block of a composite (for `vars`), on every element.
    composite_block: Option<&'a ast::Block>,
    massless_virtual: bool,
    fixed_joint: bool,
    /// An inner element of a composite cut joint: a passive frame of the tree (μ = 0).
    cut_element: bool,
}

pub fn lower_geometry(robot: &ast::Robot, types: &dyn JointTypes) -> Geometry {
    let mut diagnostics = Vec::new();
    let (params, param_spans, param_info, param_used, param_diagnostics) = lower_params(robot);
    diagnostics.extend(param_diagnostics);

    let mut protos = tree_protos(robot, types, &mut diagnostics);
    let loop_decls: Vec<&ast::LoopDecl> = robot
        .stmts
        .iter()
        .filter_map(|s| match s {
            Stmt::Loop(l) => Some(l),
            _ => None,
        })
        .collect();
    let loop_protos = loop_protos(&loop_decls, types, &mut diagnostics);
    let b = loop_protos.len();
    // The inner elements of composite cut joints are frames of the tree (massless virtual
    // links on the i branch), numbered after the declared ones: n counts them.
    let mut cut_elements: Vec<Vec<usize>> = Vec::with_capacity(b);
    let mut cuts = Vec::with_capacity(b);
    let mut closures = Vec::with_capacity(b);
    for (inner, mut cut, closure) in loop_protos {
        let first = protos.len();
        let count = inner.len();
        for (e, mut proto) in inner.into_iter().enumerate() {
            if e > 0 {
                proto.ant = AntRef::Previous(first + e - 1);
            }
            protos.push(proto);
        }
        if count > 0 {
            cut.ant = AntRef::Previous(first + count - 1);
        }
        cut_elements.push((first + 1..=first + count).collect());
        cuts.push(cut);
        closures.push(closure);
    }
    let n_tree = protos.len();
    protos.extend(cuts);
    protos.extend(closures);

    // Names of frames: unique in the robot.
    // One error per declaration: a composite joint has several frames (`w.1`, `w.2`, `w`), a
    // loop a closure frame (`loop.closure`), and the message names what the user wrote.
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    let mut reported: BTreeSet<usize> = BTreeSet::new();
    for (index, proto) in protos.iter().enumerate() {
        if let Some(&first) = by_name.get(proto.name.as_str()) {
            if !reported.insert(proto.name_span.start) {
                continue;
            }
            let written = proto.name.split('.').next().unwrap_or(&proto.name);
            let (message, hint) = match proto.role {
                FrameRole::Closure { .. } => (format!("duplicate loop `{written}`"), "give every loop its own name"),
                _ => (format!("duplicate name `{written}`"), "give every joint, frame and cut joint its own name"),
            };
            diagnostics.push(
                Diagnostic::error("E0102", proto.name_span.clone(), message)
                    .with_label(protos[first].name_span.clone(), "first declared here")
                    .with_hint(hint),
            );
        } else {
            by_name.insert(&proto.name, index);
        }
    }

    // Joint variables: t<j> / r<j> unless renamed.
    let vars = joint_vars(&protos, &params, &param_spans, &mut diagnostics);

    let mut scope = Scope {
        params: param_info.iter().cloned().collect(),
        values: numeric::param_values(&params),
        ..Scope::default()
    };
    for (proto, var) in protos.iter().zip(&vars) {
        if let Some(var) = var {
            let dim = if proto.sigma == Sigma::Prismatic { Dim::LENGTH } else { Dim::NONE };
            scope.joint_vars.insert(var.q.clone(), dim);
        }
    }

    // Antecedents.
    let mut ants: Vec<Option<usize>> = Vec::with_capacity(protos.len());
    for (index, proto) in protos.iter().enumerate() {
        let ant = match &proto.ant {
            AntRef::Previous(previous) => Some(previous + 1),
            AntRef::Name(name_ref) => resolve_link(name_ref, &by_name, &protos, n_tree, index, &mut diagnostics),
        };
        ants.push(ant);
    }
    let tree_valid = check_order(&protos, &ants, n_tree, &mut diagnostics);

    // Fields.
    let mut lowerer = ExprLowerer::new(&scope);
    let mut frames = Vec::with_capacity(protos.len());
    let mut sources = Vec::with_capacity(protos.len());
    for (index, proto) in protos.iter().enumerate() {
        let j = index + 1;
        let (frame, source) =
            lower_frame(j, proto, ants[index].unwrap_or(0), vars[index].clone(), &mut lowerer, &mut diagnostics);
        frames.push(frame);
        sources.push(source);
    }
    let mut used = lowerer.used;
    used.extend(param_used);
    diagnostics.extend(lowerer.diagnostics);

    // Loops.
    let mut loops = Vec::new();
    let mut loop_sources = Vec::new();
    let mut loop_index = 0;
    for decl in &loop_decls {
        loop_sources.push(LoopSource {
            decl: decl.span.clone(),
            name: decl.name.span.clone(),
            cut_name: decl.cut.as_ref().map(|c| c.name.span.clone()),
            from: decl.cut.as_ref().map(|c| c.from.span.clone()),
            to: decl.cut.as_ref().map(|c| c.to.span.clone()),
        });
        let Some(cut) = &decl.cut else { continue };
        let k = n_tree + loop_index + 1;
        let closure = k + b;
        let elements = std::mem::take(&mut cut_elements[loop_index]);
        let i = ants[k - 1];
        // the link the cut joint is declared on (a composite cut: the antecedent of its first
        // element)
        let from = elements.first().map_or(i, |&e| ants[e - 1]);
        let jl = ants[closure - 1];
        loop_index += 1;
        let (Some(i), Some(from), Some(jl)) = (i, from, jl) else { continue };
        if from == jl {
            diagnostics.push(
                Diagnostic::error(
                    "E0403",
                    cut.to.span.clone(),
                    format!(
                        "loop `{}` joins link `{}` to itself: its two branches do not meet",
                        decl.name.text, cut.to.text
                    ),
                )
                .with_label(cut.from.span.clone(), "the same link")
                .with_hint("a cut joint joins two different links of the tree"),
            );
            continue;
        }
        // On a valid tree both ends reach the base, so the branches always meet (at the base
        // at worst); on an invalid one the cycle or order error is already reported.
        if tree_valid && let Some(root) = loop_root(&frames, n_tree, i, jl) {
            loops.push(Loop { name: decl.name.text.clone(), cut: k, closure, i, j: jl, root, cut_elements: elements });
        }
    }

    Geometry {
        name: robot.name.text.clone(),
        frames,
        sources,
        loops,
        loop_sources,
        n_tree,
        params,
        param_spans,
        param_info,
        used,
        tree_valid,
        diagnostics,
    }
}

/// The frames of the tree in declaration order, composite joints expanded in place.
fn tree_protos<'a>(robot: &'a ast::Robot, types: &dyn JointTypes, diagnostics: &mut Vec<Diagnostic>) -> Vec<Proto<'a>> {
    let mut protos: Vec<Proto<'a>> = Vec::new();
    for stmt in &robot.stmts {
        let Stmt::Joint(joint) = stmt else { continue };
        let base = |sigma: Sigma, name: String, name_span: Span| Proto {
            name,
            name_span,
            decl: joint.span.clone(),
            sigma,
            role: FrameRole::Tree,
            modifiers: &joint.modifiers,
            ant: AntRef::Name(&joint.antecedent),
            block: joint.block.as_ref(),
            type_fields: Default::default(),
            composite: None,
            var_index: 0,
            composite_block: None,
            massless_virtual: joint.is_frame,
            fixed_joint: false,
            cut_element: false,
        };
        let kind = joint.kind.as_ref();
        match kind.map(|k| &k.value) {
            None => protos.push(base(Sigma::Fixed, joint.name.text.clone(), joint.name.span.clone())),
            Some(JointKind::Elementary(k)) => {
                let mut proto = base(sigma_of(*k), joint.name.text.clone(), joint.name.span.clone());
                proto.fixed_joint = proto.sigma == Sigma::Fixed;
                protos.push(proto);
            }
            Some(JointKind::Named(type_name)) => {
                let Some(def) = types.get(type_name) else {
                    let span = kind.map(|k| k.span.clone()).unwrap_or(joint.span.clone());
                    let hint = if STD_JOINT_TYPES.contains(&type_name.as_str()) {
                        format!("add `use std::joints::{type_name};` at the top of the file")
                    } else {
                        did_you_mean(type_name, types.names().into_iter().chain(["revolute", "prismatic", "fixed"]))
                            .unwrap_or_else(|| {
                                format!("declare it with `joint_type {type_name} {{ ... }}` or import it with `use`")
                            })
                    };
                    diagnostics.push(
                        Diagnostic::error("E0101", span, format!("unknown joint type `{type_name}`")).with_hint(hint),
                    );
                    protos.push(base(Sigma::Revolute, joint.name.text.clone(), joint.name.span.clone()));
                    continue;
                };
                let count = def.elements.len();
                let mut var_index = 0;
                for (e, element) in def.elements.iter().enumerate() {
                    let last = e + 1 == count;
                    let name = if last {
                        joint.name.text.clone()
                    } else {
                        match &element.local_name {
                            Some(local) => format!("{}.{local}", joint.name.text),
                            None => format!("{}.{}", joint.name.text, e + 1),
                        }
                    };
                    let mut proto = base(element.sigma, name, joint.name.span.clone());
                    proto.type_fields = element.fields.clone();
                    proto.composite = Some((def.name.clone(), e + 1, count));
                    proto.var_index = var_index;
                    proto.composite_block = joint.block.as_ref();
                    proto.massless_virtual = !last;
                    if e > 0 {
                        proto.ant = AntRef::Previous(protos.len() - 1);
                        proto.block = None;
                    }
                    if element.sigma != Sigma::Fixed {
                        var_index += 1;
                    }
                    protos.push(proto);
                }
            }
        }
    }
    protos
}

/// The frames of a loop before numbering: the inner elements of a composite cut joint (tree
/// frames), the cut frame k and the closure frame k+B.
type LoopProtos<'a> = (Vec<Proto<'a>>, Proto<'a>, Proto<'a>);

/// The frames of each loop: a composite cut joint of m elements between links i and j gives
/// m − 1 element frames on i (the first placed by the block's fields, massless, passive),
/// then its last element as the cut frame k (guide 2.6, remark 1), the closure frame k+B on j.
fn loop_protos<'a>(
    decls: &[&'a ast::LoopDecl],
    types: &dyn JointTypes,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<LoopProtos<'a>> {
    let mut out = Vec::new();
    for decl in decls {
        let Some(cut) = &decl.cut else {
            diagnostics.push(
                Diagnostic::error(
                    "E0405",
                    decl.name.span.clone(),
                    format!("loop `{}` has no cut joint", decl.name.text),
                )
                .with_hint("declare it: `cut NAME revolute between LINK_I and LINK_J { ... }`"),
            );
            continue;
        };
        let loop_index = out.len();
        let base = |sigma: Sigma, name: String| Proto {
            name,
            name_span: cut.name.span.clone(),
            decl: cut.span.clone(),
            sigma,
            role: FrameRole::Cut { loop_index },
            modifiers: &cut.modifiers,
            ant: AntRef::Name(&cut.from),
            block: cut.block.as_ref(),
            type_fields: Default::default(),
            composite: None,
            var_index: 0,
            composite_block: None,
            massless_virtual: false,
            fixed_joint: false,
            cut_element: false,
        };
        let mut inner = Vec::new();
        let cut_proto = match &cut.kind.value {
            JointKind::Elementary(k) => base(sigma_of(*k), cut.name.text.clone()),
            JointKind::Named(type_name) => match types.get(type_name) {
                None => {
                    let hint = if STD_JOINT_TYPES.contains(&type_name.as_str()) {
                        format!("add `use std::joints::{type_name};` at the top of the file")
                    } else {
                        did_you_mean(type_name, types.names().into_iter().chain(["revolute", "prismatic"]))
                            .unwrap_or_else(|| {
                                format!("declare it with `joint_type {type_name} {{ ... }}` or import it with `use`")
                            })
                    };
                    diagnostics.push(
                        Diagnostic::error("E0101", cut.kind.span.clone(), format!("unknown joint type `{type_name}`"))
                            .with_hint(hint),
                    );
                    base(Sigma::Revolute, cut.name.text.clone())
                }
                Some(def) => {
                    let count = def.elements.len();
                    let mut var_index = 0;
                    let mut last = None;
                    for (e, element) in def.elements.iter().enumerate() {
                        let is_last = e + 1 == count;
                        let name = if is_last {
                            cut.name.text.clone()
                        } else {
                            match &element.local_name {
                                Some(local) => format!("{}.{local}", cut.name.text),
                                None => format!("{}.{}", cut.name.text, e + 1),
                            }
                        };
                        let mut proto = base(element.sigma, name);
                        proto.type_fields = element.fields.clone();
                        proto.composite = Some((def.name.clone(), e + 1, count));
                        proto.var_index = var_index;
                        proto.composite_block = cut.block.as_ref();
                        if e > 0 {
                            // the antecedent is the previous element (set when numbering)
                            proto.block = None;
                        }
                        if element.sigma != Sigma::Fixed {
                            var_index += 1;
                        }
                        if is_last {
                            last = Some(proto);
                        } else {
                            proto.role = FrameRole::Tree;
                            proto.modifiers = &[];
                            proto.massless_virtual = true;
                            proto.cut_element = true;
                            inner.push(proto);
                        }
                    }
                    last.unwrap_or_else(|| base(Sigma::Revolute, cut.name.text.clone()))
                }
            },
        };
        if cut_proto.sigma == Sigma::Fixed {
            diagnostics.push(
                Diagnostic::error("E0307", cut.kind.span.clone(), "a cut joint cannot be fixed")
                    .with_hint("cut the loop at a passive revolute or prismatic joint (guide 1.5a)"),
            );
        }
        let closure_proto = Proto {
            name: format!("{}.closure", decl.name.text),
            name_span: decl.name.span.clone(),
            decl: decl.closure.as_ref().map(|c| c.span.clone()).unwrap_or(decl.span.clone()),
            sigma: Sigma::Fixed,
            role: FrameRole::Closure { loop_index },
            modifiers: &[],
            ant: AntRef::Name(&cut.to),
            block: decl.closure.as_ref(),
            type_fields: Default::default(),
            composite: None,
            var_index: 0,
            composite_block: None,
            massless_virtual: false,
            fixed_joint: false,
            cut_element: false,
        };
        out.push((inner, cut_proto, closure_proto));
    }
    out
}

fn expr_name(value: &ast::Value) -> Option<(&str, Span)> {
    match value {
        ast::Value::Expr(ast::Expr { kind: ast::ExprKind::Ident(name), span }) => Some((name, span.clone())),
        _ => None,
    }
}

/// Names the joint variables and their rates.
fn joint_vars(
    protos: &[Proto<'_>],
    params: &[Param],
    param_spans: &[Span],
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<Option<JointVar>> {
    // Every symbol has one meaning: a parameter and a joint variable cannot share a name.
    let mut taken: HashMap<String, (Span, &str)> = params
        .iter()
        .zip(param_spans)
        .map(|(p, span)| (p.name.clone(), (span.clone(), "declared here as a parameter")))
        .collect();
    let mut out = Vec::with_capacity(protos.len());
    for (index, proto) in protos.iter().enumerate() {
        let j = index + 1;
        if proto.sigma == Sigma::Fixed {
            out.push(None);
            continue;
        }
        let default = match proto.sigma {
            Sigma::Prismatic => format!("r{j}"),
            _ => format!("t{j}"),
        };
        let mut q = (default, proto.name_span.clone());
        let mut qp = (format!("QP{j}"), proto.name_span.clone());
        let mut qdp = (format!("QDP{j}"), proto.name_span.clone());
        let own_block = if proto.composite.is_some() { None } else { proto.block };
        if let Some(block) = own_block {
            for (field, slot) in [("var", &mut q), ("qp", &mut qp), ("qdp", &mut qdp)] {
                if let Some(f) = block.get(field) {
                    match expr_name(&f.value) {
                        Some((name, span)) => *slot = (name.to_string(), span),
                        None => diagnostics.push(
                            Diagnostic::error("E0105", f.value.span(), format!("`{field}` must be a name"))
                                .with_hint(format!("write `{field} = q{j}`")),
                        ),
                    }
                }
            }
        }
        if let Some(block) = proto.composite_block
            && let Some(f) = block.get("vars")
        {
            match &f.value {
                ast::Value::Vector(items, vector_span) => {
                    // Checked once per composite joint, at its first variable.
                    let dof = protos
                        .iter()
                        .filter(|p| p.decl == proto.decl && p.composite.is_some() && p.sigma != Sigma::Fixed)
                        .count();
                    if proto.var_index == 0 && items.len() != dof {
                        let type_name = proto.composite.as_ref().map(|(t, _, _)| t.as_str()).unwrap_or_default();
                        diagnostics.push(
                            Diagnostic::error(
                                "E0105",
                                vector_span.clone(),
                                format!(
                                    "`vars` takes {dof} names (`{type_name}` has {dof} joint variables), {} given",
                                    items.len()
                                ),
                            )
                            .with_hint(format!("name every variable of the joint, in order: {dof} names")),
                        );
                    }
                    if let Some(item) = items.get(proto.var_index) {
                        match expr_name(item) {
                            Some((name, span)) => q = (name.to_string(), span),
                            None => diagnostics.push(Diagnostic::error("E0105", item.span(), "`vars` must list names")),
                        }
                    }
                }
                other => diagnostics.push(
                    Diagnostic::error("E0105", other.span(), "`vars` must be a list of names")
                        .with_hint("write `vars = [q4, q5, q6]`"),
                ),
            }
        }
        for (name, span) in [&q, &qp, &qdp] {
            if let Some(first) = taken.get(name) {
                let mut d = Diagnostic::error(
                    "E0102",
                    span.clone(),
                    format!("the symbol `{name}` of frame {j} is already used"),
                )
                .with_hint("rename the joint variable with `var = ...` (or `qp`, `qdp`)");
                d = d.with_label(first.0.clone(), first.1);
                diagnostics.push(d);
            } else {
                taken.insert(name.clone(), (span.clone(), "first used here"));
            }
        }
        out.push(Some(JointVar { q: q.0, qp: qp.0, qdp: qdp.0 }));
    }
    out
}

/// Resolves the name of a link: `base` is 0; tree frames and cut frames are links;
/// closure frames are not.
fn resolve_link(
    name_ref: &ast::NameRef,
    by_name: &HashMap<&str, usize>,
    protos: &[Proto<'_>],
    n_tree: usize,
    position: usize,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<usize> {
    if name_ref.text == "base" {
        return Some(0);
    }
    match by_name.get(name_ref.text.as_str()) {
        Some(&index) if index < n_tree => Some(index + 1),
        Some(&index) => {
            diagnostics.push(
                Diagnostic::error(
                    "E0101",
                    name_ref.span.clone(),
                    format!("`{}` is a cut joint of a loop, not a link of the tree", name_ref.text),
                )
                .with_label(protos[index].name_span.clone(), "declared here")
                .with_hint("a joint is placed on a link of the tree: name the link the cut joint is on"),
            );
            None
        }
        None => {
            // Only the frames declared before this one can be its antecedent (a(j) < j): never
            // suggest itself (a cycle) or a later frame.
            let candidates = protos[..position.min(n_tree)].iter().map(|p| p.name.as_str()).chain(["base"]);
            let hint = did_you_mean(&name_ref.text, candidates)
                .unwrap_or_else(|| "declare the antecedent joint, or use `base`".to_string());
            diagnostics.push(
                Diagnostic::error("E0101", name_ref.span.clone(), format!("unknown link `{}`", name_ref.text))
                    .with_hint(hint),
            );
            None
        }
    }
}

/// a(j) < j for every frame of the tree, and no cycle (guide 1.4). Returns whether the tree
/// is valid.
fn check_order(protos: &[Proto<'_>], ants: &[Option<usize>], n_tree: usize, diagnostics: &mut Vec<Diagnostic>) -> bool {
    let mut valid = ants.iter().all(Option::is_some);
    let mut in_cycle = vec![false; n_tree];
    for start in 0..n_tree {
        // Walk the antecedents from `start`; a cycle returns to a visited frame.
        let mut path = Vec::new();
        let mut current = start;
        loop {
            if let Some(pos) = path.iter().position(|&p| p == current) {
                let cycle: Vec<usize> = path[pos..].to_vec();
                if cycle.iter().all(|&c| !in_cycle[c]) {
                    let first = *cycle.iter().min().expect("non-empty");
                    let names: Vec<String> = cycle.iter().map(|&c| format!("`{}`", protos[c].name)).collect();
                    let mut d = Diagnostic::error(
                        "E0302",
                        protos[first].name_span.clone(),
                        if cycle.len() == 1 {
                            format!(
                                "the antecedents form a cycle: {} is its own antecedent and has no path to the base",
                                names[0]
                            )
                        } else {
                            format!("the antecedents form a cycle: {} have no path to the base", names.join(", "))
                        },
                    )
                    .with_hint("a tree has no cycle: to close a loop, declare it with `loop` and a cut joint");
                    for &c in &cycle {
                        if c != first
                            && let AntRef::Name(n) = &protos[c].ant
                        {
                            d = d.with_label(n.span.clone(), "antecedent in the cycle");
                        }
                    }
                    diagnostics.push(d);
                }
                for c in cycle {
                    in_cycle[c] = true;
                }
                valid = false;
                break;
            }
            path.push(current);
            match ants[current] {
                Some(a) if a > 0 && a - 1 < n_tree => current = a - 1,
                _ => break,
            }
        }
    }
    for j in 0..n_tree {
        let Some(a) = ants[j] else { continue };
        if a > j && !in_cycle[j] {
            valid = false;
            if let AntRef::Name(name_ref) = &protos[j].ant {
                diagnostics.push(
                    Diagnostic::error(
                        "E0301",
                        name_ref.span.clone(),
                        format!(
                            "a({}) = {} is not less than {}: `{}` is declared after `{}` (guide 1.4: a(j) < j)",
                            j + 1,
                            a,
                            j + 1,
                            name_ref.text,
                            protos[j].name
                        ),
                    )
                    .with_label(protos[a - 1].name_span.clone(), "antecedent declared here")
                    .with_hint(format!("declare `{}` before `{}`", name_ref.text, protos[j].name)),
                );
            }
        }
    }
    valid
}

/// The index of a geometric field in γ, b, α, d, θ, r.
fn geometric_index(name: &str) -> Option<usize> {
    GEOMETRIC_FIELDS.iter().position(|f| *f == name)
}

/// Lowers the fields of one frame and checks them against its kind.
fn lower_frame(
    j: usize,
    proto: &Proto<'_>,
    ant: usize,
    var: Option<JointVar>,
    lowerer: &mut ExprLowerer<'_>,
    diagnostics: &mut Vec<Diagnostic>,
) -> (Frame, FrameSource) {
    let mut values = proto.type_fields.clone();
    let mut field_spans = Vec::new();
    let is_closure = matches!(proto.role, FrameRole::Closure { .. });
    let is_cut = matches!(proto.role, FrameRole::Cut { .. });
    let mut stiffness_field: Option<(Expr, Span)> = None;
    let mut limits = LimitFields::default();
    let carrier = match (&proto.composite, proto.sigma) {
        _ if is_closure => Carrier::Closure,
        (Some((type_name, _, _)), _) => Carrier::Composite(type_name),
        (None, Sigma::Fixed) if proto.massless_virtual => Carrier::Frame,
        (None, Sigma::Fixed) => Carrier::Fixed,
        (None, sigma) => Carrier::Joint(sigma),
    };

    let blocks: Vec<&ast::Block> = proto.block.into_iter().collect();
    for block in &blocks {
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for field in &block.fields {
            let name = field.name.text.as_str();
            if let Some(first) = seen.get(name) {
                diagnostics.push(
                    Diagnostic::error("E0104", field.name.span.clone(), format!("field `{name}` given twice"))
                        .with_label(first.clone(), "first given here"),
                );
                continue;
            }
            seen.insert(name, field.name.span.clone());
            field_spans.push((name.to_string(), field.span.clone()));
            if let Some(index) = geometric_index(name) {
                let ast::Value::Expr(e) = &field.value else {
                    diagnostics.push(Diagnostic::error(
                        "E0105",
                        field.value.span(),
                        format!("`{name}` takes a number, not a vector"),
                    ));
                    continue;
                };
                let slot: Slot<'_> = geometric_slot(GEOMETRIC_FIELDS[index], proto.sigma);
                let value = lowerer.slot(e, slot);
                values[index] = values[index].clone().add(value);
                continue;
            }
            if LIMIT_FIELDS.contains(&name) {
                limits.lower(field, carrier, lowerer, diagnostics);
                continue;
            }
            let allowed: &[&str] = if is_closure {
                &[]
            } else if proto.composite.is_some() {
                &["vars"]
            } else {
                &JOINT_EXTRA_FIELDS[..4]
            };
            if allowed.contains(&name) {
                if name == "k"
                    && let ast::Value::Expr(e) = &field.value
                {
                    let default = format!("K{j}");
                    let slot = Slot { field: "k", dim: None, angle: false, default_symbol: Some(&default) };
                    stiffness_field = Some((lowerer.slot(e, slot), field.span.clone()));
                }
                if matches!(name, "var" | "qp" | "qdp" | "k") && proto.sigma == Sigma::Fixed {
                    diagnostics.push(
                        Diagnostic::error(
                            "E0303",
                            field.span.clone(),
                            format!("`{name}` on a fixed frame: a fixed frame (σ = 2) has no joint variable"),
                        )
                        .with_hint("remove the field, or make the joint revolute or prismatic"),
                    );
                }
                continue;
            }
            let (message, hint) = if is_closure && matches!(name, "var" | "qp" | "qdp" | "k" | "vars") {
                (
                    format!("`{name}` on the closure frame: the closure frame k+B is fixed (σ = 2)"),
                    "the closure frame takes gamma, b, alpha, d only".to_string(),
                )
            } else if JOINT_EXTRA_FIELDS.contains(&name) {
                let why = if proto.composite.is_some() {
                    "a composite joint names its variables with `vars = [..]`"
                } else {
                    "`vars` is for composite joints; an elementary joint uses `var`"
                };
                (format!("`{name}` does not apply here"), why.to_string())
            } else {
                let candidates =
                    GEOMETRIC_FIELDS.iter().chain(JOINT_EXTRA_FIELDS.iter()).chain(LIMIT_FIELDS.iter()).copied();
                match denavit_hartenberg(name) {
                    Some((why, hint)) => (format!("unknown field `{name}`: {why}"), hint.to_string()),
                    None => (
                        format!("unknown field `{name}`"),
                        did_you_mean(name, candidates).unwrap_or_else(|| {
                            let fields: Vec<&str> = GEOMETRIC_FIELDS
                                .iter()
                                .chain(&JOINT_EXTRA_FIELDS[..4])
                                .chain(&LIMIT_FIELDS)
                                .copied()
                                .collect();
                            format!("the fields are {}", fields.join(", "))
                        }),
                    ),
                }
            };
            diagnostics.push(
                Diagnostic::error(
                    if message.starts_with("unknown") { "E0104" } else { "E0307" },
                    field.name.span.clone(),
                    message,
                )
                .with_hint(hint),
            );
        }
    }

    let field_span = |name: &str| field_spans.iter().find(|(n, _)| n == name).map(|(_, s)| s.clone());
    let q = var.as_ref().map(|v| v.q.clone());

    // The joint variable goes into θ (revolute) or r (prismatic): (1.1), qj = σ̄j θj + σj rj.
    let (var_index, other_index) = match proto.sigma {
        Sigma::Revolute => (Some(4), Some(5)),
        Sigma::Prismatic => (Some(5), Some(4)),
        Sigma::Fixed => (None, None),
    };
    if let (Some(vi), Some(q)) = (var_index, &q) {
        let field = GEOMETRIC_FIELDS[vi];
        match field_span(field) {
            Some(span) if !values[vi].uses(q) => {
                let kind = if proto.sigma == Sigma::Revolute { "revolute" } else { "prismatic" };
                diagnostics.push(
                    Diagnostic::error(
                        "E0304",
                        span,
                        format!("{field} is constant on the {kind} joint `{}`: its joint variable `{q}` is {field}", proto.name),
                    )
                    .with_hint(format!(
                        "write an offset with the variable (`{field} = {q} + ...`), rename it with `var`, or make the joint fixed"
                    )),
                );
            }
            Some(span) if !is_variable_plus_offset(&values[vi], q) => {
                diagnostics.push(
                    Diagnostic::error(
                        "E0309",
                        span,
                        format!(
                            "`{field} = {}` on `{}`: the joint variable `{q}` must enter as `{q} + offset`, since the models move {field} at the rate q̇ (qj = σ̄j θj + σj rj, (1.1))",
                            values[vi].symo(),
                            proto.name
                        ),
                    )
                    .with_hint(format!(
                        "write `{field} = {q} + ...`; a joint counted the other way has its z axis reversed (turn frame {} by 180 deg about x: alpha + 180 deg), not a negated variable",
                        proto.name
                    )),
                );
            }
            Some(_) => {}
            None => values[vi] = values[vi].clone().add(Expr::sym(q.clone())),
        }
        if let Some(oi) = other_index
            && values[oi].uses(q)
        {
            let span = field_span(GEOMETRIC_FIELDS[oi]).unwrap_or(proto.name_span.clone());
            diagnostics.push(
                Diagnostic::error(
                    "E0305",
                    span,
                    format!(
                        "the joint variable `{q}` is used in `{}`, but it is `{}`",
                        GEOMETRIC_FIELDS[oi], GEOMETRIC_FIELDS[vi]
                    ),
                )
                .with_hint(if proto.sigma == Sigma::Revolute {
                    "a revolute joint moves θ; for a sliding joint use `prismatic`"
                } else {
                    "a prismatic joint moves r; for a rotating joint use `revolute`"
                }),
            );
        }
    }
    // No joint variable of any other frame in any field.
    for (index, value) in values.iter().enumerate() {
        let foreign: Vec<&str> = value
            .symbols()
            .into_iter()
            .filter(|s| lowerer.scope.joint_vars.contains_key(*s) && Some(*s) != q.as_deref())
            .collect();
        if foreign.is_empty() {
            continue;
        }
        let span = field_span(GEOMETRIC_FIELDS[index]).unwrap_or(proto.name_span.clone());
        if proto.sigma == Sigma::Fixed {
            diagnostics.push(
                Diagnostic::error(
                    "E0303",
                    span,
                    format!(
                        "the fixed frame `{}` uses the joint variable `{}`: a constant frame cannot carry one",
                        proto.name, foreign[0]
                    ),
                )
                .with_hint("a fixed frame's parameters are constants; make it a joint to give it a variable"),
            );
        } else {
            diagnostics.push(
                Diagnostic::error(
                    "E0305",
                    span,
                    format!("`{}` uses `{}`, the variable of another joint", GEOMETRIC_FIELDS[index], foreign[0]),
                )
                .with_hint("each frame depends on its own joint variable only; couplings belong to loops"),
            );
        }
    }

    // The closure frame k+B is aligned with k: θ = r = 0 (guide 1.5c).
    if is_closure {
        for index in [4, 5] {
            if !values[index].is_zero() {
                let span = field_span(GEOMETRIC_FIELDS[index]).unwrap_or(proto.decl.clone());
                diagnostics.push(
                    Diagnostic::error(
                        "E0402",
                        span,
                        format!(
                            "{} of the closure frame is not 0: frame k+B is aligned with the cut frame k, so θ = r = 0",
                            GEOMETRIC_FIELDS[index]
                        ),
                    )
                    .with_hint("move the offset into the cut joint's fields, and keep gamma, b, alpha, d here"),
                );
            }
        }
    }

    // Modifiers and actuation μ.
    let mut active = None::<Span>;
    let mut passive = None::<Span>;
    let mut elastic = None::<Span>;
    for m in proto.modifiers {
        let slot = match m.value {
            Modifier::Active => &mut active,
            Modifier::Passive => &mut passive,
            Modifier::Elastic => &mut elastic,
        };
        if slot.is_some() {
            diagnostics.push(Diagnostic::error(
                "E0306",
                m.span.clone(),
                format!("`{}` given twice", m.value.keyword()),
            ));
        }
        *slot = Some(m.span.clone());
    }
    if let (Some(a), Some(p)) = (&active, &passive) {
        diagnostics.push(
            Diagnostic::error("E0306", p.clone(), "a joint cannot be both active and passive")
                .with_label(a.clone(), "active here")
                .with_hint("keep one of them"),
        );
    }
    if proto.sigma == Sigma::Fixed {
        for span in [&active, &elastic].into_iter().flatten() {
            diagnostics.push(
                Diagnostic::error("E0306", span.clone(), "a fixed frame cannot be active or elastic: it has no joint")
                    .with_hint("make the joint revolute or prismatic"),
            );
        }
    }
    if let (Some(e), Some(_)) = (&elastic, &passive) {
        diagnostics.push(
            Diagnostic::error(
                "E0306",
                e.clone(),
                "an elastic joint is modelled as motorized (μ = 1, torque −Kj qj): it cannot be passive",
            )
            .with_hint("remove `passive`"),
        );
    }
    if is_cut {
        if let Some(a) = &active {
            diagnostics.push(
                Diagnostic::error(
                    "E0401",
                    a.clone(),
                    format!("the cut joint `{}` is active: loops are cut at passive joints (guide 1.5a)", proto.name),
                )
                .with_hint("remove `active`, and cut the loop at one of its passive joints"),
            );
        }
        if let Some(e) = &elastic {
            diagnostics.push(
                Diagnostic::error("E0306", e.clone(), "a cut joint cannot be elastic")
                    .with_hint("cut the loop at a rigid passive joint"),
            );
        }
    }
    let mu = match proto.role {
        FrameRole::Closure { .. } => false,
        FrameRole::Cut { .. } => active.is_some(),
        FrameRole::Tree => proto.sigma != Sigma::Fixed && passive.is_none() && !proto.cut_element,
    };
    let stiffness = match (&elastic, proto.sigma) {
        (Some(_), Sigma::Revolute | Sigma::Prismatic) => {
            Some(stiffness_field.map(|(e, _)| e).unwrap_or(Expr::sym(format!("K{j}"))))
        }
        _ => {
            if let Some((_, span)) = stiffness_field
                && proto.sigma != Sigma::Fixed
            {
                diagnostics.push(
                    Diagnostic::error("E0307", span, "`k` is the stiffness of an elastic joint")
                        .with_hint(format!("add `elastic`: `joint {} revolute elastic on ...`", proto.name)),
                );
            }
            None
        }
    };
    let scope = lowerer.scope;
    let limits =
        limits.finish(&proto.name, proto.sigma, &|s| scope.joint_vars.contains_key(s), &scope.values, diagnostics);
    let [gamma, b, alpha, d, theta, r] = values;
    let frame = Frame {
        j,
        name: proto.name.clone(),
        ant,
        sigma: proto.sigma,
        mu,
        role: proto.role,
        gamma,
        b,
        alpha,
        d,
        theta,
        r,
        joint: var,
        stiffness,
        composite: proto.composite.as_ref().map(|(t, e, _)| (t.clone(), *e)),
        limits,
    };
    let antecedent = match &proto.ant {
        AntRef::Name(n) => Some(n.span.clone()),
        AntRef::Previous(_) => None,
    };
    let source = FrameSource {
        decl: proto.decl.clone(),
        name: proto.name_span.clone(),
        antecedent,
        fields: field_spans,
        massless_virtual: proto.massless_virtual,
        fixed_joint: proto.fixed_joint,
    };
    (frame, source)
}

/// The root of a loop: the first common link of the paths from i and j to the base.
fn loop_root(frames: &[Frame], n_tree: usize, i: usize, j: usize) -> Option<usize> {
    let path = |mut k: usize| {
        let mut p = vec![k];
        while k != 0 {
            if k > n_tree {
                return None;
            }
            k = frames[k - 1].ant;
            p.push(k);
        }
        Some(p)
    };
    let (pi, pj) = (path(i)?, path(j)?);
    pi.into_iter().find(|k| pj.contains(k))
}

/// Whether `e` is `q + c` or `q - c` with c free of `q` (in any order of the sum): the joint
/// variable with coefficient 1, as (1.1) requires of θj (revolute) and rj (prismatic).
fn is_variable_plus_offset(e: &Expr, q: &str) -> bool {
    match e {
        Expr::Sym(s) => s == q,
        Expr::Add(a, b) => {
            (is_variable_plus_offset(a, q) && !b.uses(q)) || (is_variable_plus_offset(b, q) && !a.uses(q))
        }
        Expr::Sub(a, b) => is_variable_plus_offset(a, q) && !b.uses(q),
        _ => false,
    }
}
