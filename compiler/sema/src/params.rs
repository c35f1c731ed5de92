//! Lowering of the declared parameters: unique names, values lowered to SI, dimensions
//! propagated through the parameters a value uses, cycles of definitions (E0107), and the
//! values checked for what a number may be (E0203–E0207, `numeric`).
//!
//! Invariant: linear in the parameters and the size of their values. Each value is lowered
//! once, after the values it uses (the strongly connected components of the definitions, in
//! the order of Tarjan's algorithm: a component after those it uses), so a chain
//! `p_i = p_(i-1) + 1 m` costs one lowering a parameter, and a cycle is one component, reported
//! once.

use std::collections::{BTreeSet, HashMap, VecDeque};

use robotc_ir::Param;
use robotc_syntax::ast::{self, ExprKind, Stmt};
use robotc_syntax::{Diagnostic, Span};

use crate::expr::{DimInfo, ExprLowerer, ParamInfo, Scope};

/// The lowered parameters, in declaration order (the first of duplicates): the IR's parameters,
/// their name spans, what expressions see of them, the symbols their values use, diagnostics.
pub(crate) type ParamsLowered = (Vec<Param>, Vec<Span>, Vec<(String, ParamInfo)>, BTreeSet<String>, Vec<Diagnostic>);

/// How many members of a cycle E0107 names.
const CYCLE_NAMES_SHOWN: usize = 4;

pub(crate) fn lower_params(robot: &ast::Robot) -> ParamsLowered {
    let mut diagnostics = Vec::new();
    let mut decls: Vec<&ast::ParamDecl> = Vec::new();
    let mut index_of: HashMap<&str, usize> = HashMap::new();
    for stmt in &robot.stmts {
        let Stmt::Param(p) = stmt else { continue };
        if p.name.text == "pi" {
            diagnostics.push(Diagnostic::error(
                "E0102",
                p.name.span.clone(),
                "`pi` is reserved and cannot be a parameter",
            ));
            continue;
        }
        if let Some(&first) = index_of.get(p.name.text.as_str()) {
            diagnostics.push(
                Diagnostic::error("E0102", p.name.span.clone(), format!("duplicate parameter `{}`", p.name.text))
                    .with_label(decls[first].name.span.clone(), "first declared here"),
            );
            continue;
        }
        index_of.insert(&p.name.text, decls.len());
        decls.push(p);
    }

    let mut scope = Scope {
        params: decls
            .iter()
            .map(|p| (p.name.text.clone(), ParamInfo { dim: DimInfo::Unknown, bare_literal: bare_literal(p) }))
            .collect(),
        ..Scope::default()
    };
    let deps: Vec<Vec<usize>> = decls.iter().map(|p| uses(p.value.as_ref(), &index_of)).collect();
    let components = components(&deps);

    // Each value once, after the values it uses: their dimensions are final when it is
    // lowered (within a cycle, a member not yet lowered counts as of unknown dimension).
    let mut values = vec![None; decls.len()];
    let mut value_diagnostics = vec![Vec::new(); decls.len()];
    let mut used = BTreeSet::new();
    for component in &components {
        for &index in component {
            let p = decls[index];
            let Some(value) = &p.value else { continue };
            let mut lowerer = ExprLowerer::new(&scope);
            let (expr, dim) = lowerer.value(value);
            used.extend(std::mem::take(&mut lowerer.used));
            value_diagnostics[index] = lowerer.diagnostics;
            values[index] = Some(expr);
            scope.params.get_mut(&p.name.text).expect("declared").dim = dim;
        }
    }
    diagnostics.extend(value_diagnostics.into_iter().flatten());

    let component_of = {
        let mut of = vec![0; decls.len()];
        for (c, component) in components.iter().enumerate() {
            for &index in component {
                of[index] = c;
            }
        }
        of
    };
    for component in &components {
        let first = component[0];
        if component.len() > 1 || deps[first].contains(&first) {
            diagnostics.push(cycle_error(first, component, &deps, &component_of, &decls));
        }
    }

    let params: Vec<Param> =
        decls.iter().zip(values).map(|(p, value)| Param { name: p.name.text.clone(), value }).collect();
    let numeric_values = crate::numeric::param_values(&params);
    for value in decls.iter().filter_map(|p| p.value.as_ref()) {
        crate::numeric::check(value, &numeric_values, &mut diagnostics);
    }
    let spans = decls.iter().map(|p| p.name.span.clone()).collect();
    let info = decls.iter().map(|p| (p.name.text.clone(), scope.params[&p.name.text].clone())).collect();
    (params, spans, info, used, diagnostics)
}

/// The span of a parameter's value when it is a bare literal (`param L = 0.45`), for the
/// missing-unit warning where it is used.
fn bare_literal(p: &ast::ParamDecl) -> Option<Span> {
    match p.value.as_ref().map(|v| &v.kind) {
        Some(ExprKind::Number { text, unit: None }) if text.bytes().any(|b| b.is_ascii_digit() && b != b'0') => {
            p.value.as_ref().map(|v| v.span.clone())
        }
        Some(ExprKind::Neg(x)) if matches!(&x.kind, ExprKind::Number { unit: None, .. }) => Some(x.span.clone()),
        _ => None,
    }
}

/// The declared parameters a value names, each once, in order of appearance (a walk with its
/// own stack: a value may be deeply nested).
fn uses(value: Option<&ast::Expr>, index_of: &HashMap<&str, usize>) -> Vec<usize> {
    let mut out = Vec::new();
    let mut seen = BTreeSet::new();
    let mut stack: Vec<&ast::Expr> = value.into_iter().collect();
    while let Some(e) = stack.pop() {
        match &e.kind {
            ExprKind::Number { .. } => {}
            ExprKind::Ident(name) => {
                if let Some(&index) = index_of.get(name.as_str())
                    && seen.insert(index)
                {
                    out.push(index);
                }
            }
            ExprKind::Neg(x) | ExprKind::Paren(x) => stack.push(x),
            ExprKind::Binary(_, a, b) => {
                stack.push(b);
                stack.push(a);
            }
            ExprKind::Call(_, args) => stack.extend(args.iter().rev()),
        }
    }
    out
}

/// The strongly connected components of the graph in which node `i` uses the nodes `deps[i]`,
/// each sorted, every component after the components it uses (Tarjan's algorithm, with an
/// explicit stack).
fn components(deps: &[Vec<usize>]) -> Vec<Vec<usize>> {
    let mut t = Tarjan {
        order: vec![None; deps.len()],
        low: vec![0; deps.len()],
        on_stack: vec![false; deps.len()],
        stack: Vec::new(),
        walk: Vec::new(),
        next: 0,
    };
    let mut out = Vec::new();
    for root in 0..deps.len() {
        if t.order[root].is_some() {
            continue;
        }
        t.enter(root);
        while let Some((v, edge)) = t.walk.pop() {
            if let Some(&w) = deps[v].get(edge) {
                t.walk.push((v, edge + 1));
                match t.order[w] {
                    None => t.enter(w),
                    Some(order) if t.on_stack[w] => t.low[v] = t.low[v].min(order),
                    Some(_) => {}
                }
                continue;
            }
            if let Some(&(parent, _)) = t.walk.last() {
                t.low[parent] = t.low[parent].min(t.low[v]);
            }
            if Some(t.low[v]) == t.order[v] {
                let mut component = Vec::new();
                while let Some(w) = t.stack.pop() {
                    t.on_stack[w] = false;
                    component.push(w);
                    if w == v {
                        break;
                    }
                }
                component.sort_unstable();
                out.push(component);
            }
        }
    }
    out
}

/// The state of [`components`].
struct Tarjan {
    /// The order in which nodes were reached.
    order: Vec<Option<usize>>,
    /// The least order reachable from a node through its subtree and one back edge.
    low: Vec<usize>,
    on_stack: Vec<bool>,
    stack: Vec<usize>,
    /// The depth-first walk: a node and the index of its next edge.
    walk: Vec<(usize, usize)>,
    next: usize,
}

impl Tarjan {
    fn enter(&mut self, v: usize) {
        self.order[v] = Some(self.next);
        self.low[v] = self.next;
        self.next += 1;
        self.stack.push(v);
        self.on_stack[v] = true;
        self.walk.push((v, 0));
    }
}

/// One E0107 for a cycle of definitions, at its first declared member, naming a shortest
/// cycle through it (a breadth-first walk inside the component).
fn cycle_error(
    first: usize,
    component: &[usize],
    deps: &[Vec<usize>],
    component_of: &[usize],
    decls: &[&ast::ParamDecl],
) -> Diagnostic {
    let inside = |w: usize| component_of[w] == component_of[first];
    let mut came_from: HashMap<usize, usize> = HashMap::new();
    let mut queue = VecDeque::from([first]);
    let mut last = first;
    'search: while let Some(v) = queue.pop_front() {
        for &w in deps[v].iter().filter(|&&w| inside(w)) {
            if w == first {
                last = v;
                break 'search;
            }
            if let std::collections::hash_map::Entry::Vacant(e) = came_from.entry(w) {
                e.insert(v);
                queue.push_back(w);
            }
        }
    }
    // first → … → last → first
    let mut path = vec![last];
    while let Some(&v) = came_from.get(path.last().expect("non-empty")) {
        path.push(v);
    }
    path.reverse();
    let name = |i: usize| format!("`{}`", decls[i].name.text);
    let through: Vec<usize> = path[1..].to_vec();
    let mut message = format!("parameter {} is defined in terms of itself", name(first));
    if !through.is_empty() {
        let shown: Vec<String> = if through.len() <= CYCLE_NAMES_SHOWN {
            through.iter().map(|&i| name(i)).collect()
        } else {
            let head = through[..CYCLE_NAMES_SHOWN - 1].iter().map(|&i| name(i));
            head.chain(["…".to_string(), name(*through.last().expect("long"))]).collect()
        };
        message.push_str(&format!(", through {}", shown.join(", ")));
    }
    if component.len() > CYCLE_NAMES_SHOWN {
        message.push_str(&format!(" ({} parameters are defined in terms of each other)", component.len()));
    }
    let mut d = Diagnostic::error("E0107", decls[first].name.span.clone(), message)
        .with_hint("give one parameter of the cycle a value, or leave it symbolic");
    let labelled =
        through.iter().take(CYCLE_NAMES_SHOWN - 1).chain(through.last().filter(|_| through.len() >= CYCLE_NAMES_SHOWN));
    for &i in labelled {
        d = d.with_label(decls[i].name.span.clone(), "in the cycle");
    }
    d
}
