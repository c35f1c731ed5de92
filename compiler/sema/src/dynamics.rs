//! Lowering of the dynamic parameters (guide 3.2, 5.4.1.2) and the additional parameters
//! (5.4.1.3): links, wrenches, gravity, base placement and motion.

use std::collections::{BTreeSet, HashMap};
use std::ops::{Add, Mul, Sub};

use robotc_ir::{Base, Expr, FrameRole, Link, Sigma};
use robotc_syntax::ast::{self, LinkBody, Stmt};
use robotc_syntax::{Diagnostic, Span};

use crate::expr::{ExprLowerer, Scope, Slot};
use crate::fields::{BASE_FIELDS, LINK_FIELDS, MASS_FORM_FIELDS, WRENCH_FIELDS};
use crate::geometry::Geometry;
use crate::names::did_you_mean;
use crate::physical;
use crate::units::Dim;

/// The lowered dynamic and additional parameters of one robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Dynamics {
    pub links: Vec<Link>,
    pub gravity: [Expr; 3],
    pub base: Base,
    /// Symbols used by the dynamic and additional parameters.
    pub used: BTreeSet<String>,
    pub diagnostics: Vec<Diagnostic>,
}

fn general(prefix: &str, j: usize) -> Expr {
    Expr::sym(format!("{prefix}{j}"))
}

/// The default link of frame j (see docs/language.md, "link").
fn default_link(g: &Geometry, j: usize) -> Link {
    let frame = &g.frames[j - 1];
    let source = &g.sources[j - 1];
    let zero = || Expr::zero();
    if source.massless_virtual {
        return massless(j, &frame.name);
    }
    let inertia = ["XX", "XY", "XZ", "YY", "YZ", "ZZ"].map(|p| general(p, j));
    let ms = ["MX", "MY", "MZ"].map(|p| general(p, j));
    let fixed = frame.sigma == Sigma::Fixed;
    Link {
        j,
        name: frame.name.clone(),
        inertia,
        ms,
        mass: general("M", j),
        ia: if fixed || !frame.mu { zero() } else { general("IA", j) },
        fv: if fixed { zero() } else { general("FV", j) },
        fs: if fixed { zero() } else { general("FS", j) },
        gr: Expr::one(),
        wrench: Default::default(),
        massless: false,
    }
}

fn massless(j: usize, name: &str) -> Link {
    Link {
        j,
        name: name.to_string(),
        inertia: Default::default(),
        ms: Default::default(),
        mass: Expr::zero(),
        ia: Expr::zero(),
        fv: Expr::zero(),
        fs: Expr::zero(),
        gr: Expr::one(),
        wrench: Default::default(),
        massless: true,
    }
}

struct Ctx<'g> {
    g: &'g Geometry,
    /// The index of the first frame of each name (what `Geometry::frame_index` returns), built
    /// once: a lookup per `link` statement over every frame is quadratic in large robots.
    frame_by_name: HashMap<&'g str, usize>,
    /// The numeric values of the parameters, for the physical checks.
    values: HashMap<&'g str, f64>,
    diagnostics: Vec<Diagnostic>,
}

impl Ctx<'_> {
    /// The link j (1 ≤ j ≤ n) a `link` or `wrench` statement names.
    fn target(&mut self, target: &ast::NameRef) -> Option<usize> {
        let index = self.frame_by_name.get(target.text.as_str()).copied();
        match index {
            Some(i) if self.g.frames[i].role == FrameRole::Tree => Some(i + 1),
            Some(i) => {
                let what = if matches!(self.g.frames[i].role, FrameRole::Cut { .. }) {
                    "a cut joint"
                } else {
                    "a closure frame"
                };
                self.diagnostics.push(
                    Diagnostic::error("E0101", target.span.clone(), format!("`{}` is {what}, not a link", target.text))
                        .with_hint("dynamic parameters belong to the links of the tree"),
                );
                None
            }
            None if target.text == "base" => {
                self.diagnostics.push(
                    Diagnostic::error(
                        "E0101",
                        target.span.clone(),
                        "the base (link 0) is not a moving link: it takes no dynamic parameters and no wrench",
                    )
                    .with_hint("name a moving link"),
                );
                None
            }
            None => {
                let names = self.g.frames[..self.g.n_tree].iter().map(|f| f.name.as_str());
                let hint = did_you_mean(&target.text, names).unwrap_or_else(|| "name a joint of the robot".to_string());
                self.diagnostics.push(
                    Diagnostic::error("E0101", target.span.clone(), format!("unknown link `{}`", target.text))
                        .with_hint(hint),
                );
                None
            }
        }
    }

    fn expr_field<'a>(&mut self, field: &'a ast::Field) -> Option<&'a ast::Expr> {
        match &field.value {
            ast::Value::Expr(e) => Some(e),
            ast::Value::Vector(..) => {
                self.diagnostics.push(Diagnostic::error(
                    "E0105",
                    field.value.span(),
                    format!("`{}` takes a number, not a vector", field.name.text),
                ));
                None
            }
        }
    }

    /// A vector of `n` expressions.
    fn vector<'a>(&mut self, value: &'a ast::Value, n: usize, what: &str) -> Option<Vec<&'a ast::Expr>> {
        let ast::Value::Vector(items, span) = value else {
            self.diagnostics.push(
                Diagnostic::error("E0105", value.span(), format!("`{what}` takes a vector of {n} values"))
                    .with_hint(format!("write `[{}]`", vec!["0"; n].join(", "))),
            );
            return None;
        };
        if items.len() != n {
            self.diagnostics.push(Diagnostic::error(
                "E0105",
                span.clone(),
                format!("`{what}` takes {n} values, {} given", items.len()),
            ));
            return None;
        }
        let mut out = Vec::with_capacity(n);
        for item in items {
            match item {
                ast::Value::Expr(e) => out.push(e),
                ast::Value::Vector(_, span) => {
                    self.diagnostics.push(Diagnostic::error(
                        "E0105",
                        span.clone(),
                        format!("`{what}` takes numbers, not nested vectors"),
                    ));
                    return None;
                }
            }
        }
        Some(out)
    }

    fn duplicates(&mut self, block: &ast::Block) -> HashMap<String, Span> {
        let mut seen: HashMap<String, Span> = HashMap::new();
        for field in &block.fields {
            if let Some(first) = seen.get(&field.name.text) {
                self.diagnostics.push(
                    Diagnostic::error(
                        "E0104",
                        field.name.span.clone(),
                        format!("field `{}` given twice", field.name.text),
                    )
                    .with_label(first.clone(), "first given here"),
                );
            } else {
                seen.insert(field.name.text.clone(), field.name.span.clone());
            }
        }
        seen
    }
}

pub fn lower_dynamics(robot: &ast::Robot, g: &Geometry) -> Dynamics {
    let scope: Scope = g.scope();
    let mut lowerer = ExprLowerer::new(&scope);
    let mut frame_by_name: HashMap<&str, usize> = HashMap::with_capacity(g.frames.len());
    for (index, frame) in g.frames.iter().enumerate() {
        frame_by_name.entry(frame.name.as_str()).or_insert(index);
    }
    let mut ctx = Ctx { g, frame_by_name, values: robotc_ir::param_values(&g.params), diagnostics: Vec::new() };
    let mut links: Vec<Link> = (1..=g.n_tree).map(|j| default_link(g, j)).collect();
    let mut link_decl: HashMap<usize, Span> = HashMap::new();
    let mut wrench_decl: HashMap<usize, Span> = HashMap::new();
    let mut gravity = [1, 2, 3].map(|i| Expr::sym(format!("G{i}")));
    let mut gravity_decl: Option<Span> = None;
    let mut base = Base::default();
    let mut base_decl: Option<Span> = None;

    for stmt in &robot.stmts {
        match stmt {
            Stmt::Link(decl) => {
                let Some(j) = ctx.target(&decl.target) else { continue };
                if let Some(first) = link_decl.get(&j) {
                    ctx.diagnostics.push(
                        Diagnostic::error(
                            "E0503",
                            decl.target.span.clone(),
                            format!("link `{}` is declared twice", decl.target.text),
                        )
                        .with_label(first.clone(), "first declared here")
                        .with_hint("merge the two `link` statements"),
                    );
                    continue;
                }
                link_decl.insert(j, decl.target.span.clone());
                let virtual_link = g.sources[j - 1].massless_virtual;
                match &decl.body {
                    LinkBody::Massless(_) => links[j - 1] = massless(j, &g.frames[j - 1].name),
                    LinkBody::General(span) if virtual_link => ctx.diagnostics.push(massless_error(g, j, span.clone())),
                    LinkBody::General(_) => {}
                    LinkBody::Block(block) if virtual_link => {
                        ctx.diagnostics.push(massless_error(g, j, block.span.clone()))
                    }
                    LinkBody::Block(block) => {
                        lower_link_block(&mut ctx, &mut lowerer, block, decl.base.is_some(), &mut links[j - 1])
                    }
                }
            }
            Stmt::Wrench(decl) => {
                let Some(j) = ctx.target(&decl.target) else { continue };
                if let Some(first) = wrench_decl.get(&j) {
                    ctx.diagnostics.push(
                        Diagnostic::error(
                            "E0503",
                            decl.target.span.clone(),
                            format!("the wrench of `{}` is declared twice", decl.target.text),
                        )
                        .with_label(first.clone(), "first declared here"),
                    );
                    continue;
                }
                wrench_decl.insert(j, decl.target.span.clone());
                let link = &mut links[j - 1];
                match &decl.block {
                    None => link.wrench = WRENCH_FIELDS.map(|(name, _)| general(name, j)),
                    Some(block) => {
                        ctx.duplicates(block);
                        for field in &block.fields {
                            let Some(index) = WRENCH_FIELDS.iter().position(|(n, _)| *n == field.name.text) else {
                                let hint = did_you_mean(&field.name.text, WRENCH_FIELDS.iter().map(|(n, _)| *n))
                                    .unwrap_or_else(|| "the components are FX, FY, FZ, CX, CY, CZ".to_string());
                                ctx.diagnostics.push(
                                    Diagnostic::error(
                                        "E0104",
                                        field.name.span.clone(),
                                        format!("unknown wrench component `{}`", field.name.text),
                                    )
                                    .with_hint(hint),
                                );
                                continue;
                            };
                            let Some(e) = ctx.expr_field(field) else { continue };
                            let (name, dim) = WRENCH_FIELDS[index];
                            let default = format!("{name}{j}");
                            let slot =
                                Slot { field: name, dim: Some(dim), angle: false, default_symbol: Some(&default) };
                            link.wrench[index] = lowerer.slot(e, slot);
                        }
                    }
                }
            }
            Stmt::Gravity(decl) => {
                if let Some(first) = &gravity_decl {
                    ctx.diagnostics.push(
                        Diagnostic::error("E0102", decl.span.clone(), "`gravity` is given twice")
                            .with_label(first.clone(), "first given here"),
                    );
                    continue;
                }
                gravity_decl = Some(decl.span.clone());
                if let Some(items) = ctx.vector(&decl.value, 3, "gravity") {
                    for (i, e) in items.into_iter().enumerate() {
                        let default = format!("G{}", i + 1);
                        let slot = Slot {
                            field: "gravity",
                            dim: Some(Dim::ACCELERATION),
                            angle: false,
                            default_symbol: Some(&default),
                        };
                        gravity[i] = lowerer.slot(e, slot);
                    }
                }
            }
            Stmt::Base(decl) => {
                if let Some(first) = &base_decl {
                    ctx.diagnostics.push(
                        Diagnostic::error("E0102", decl.span.clone(), "`base` is given twice")
                            .with_label(first.clone(), "first given here"),
                    );
                    continue;
                }
                base_decl = Some(decl.span.clone());
                if decl.mobile.is_some() {
                    let sym3 = |p: &str| [1, 2, 3].map(|i| Expr::sym(format!("{p}{i}")));
                    base.w = sym3("W");
                    base.wp = sym3("WP");
                    base.v = sym3("V");
                    base.vp = sym3("VP");
                }
                if let Some(block) = &decl.block {
                    lower_base_block(&mut ctx, &mut lowerer, block, &mut base);
                }
            }
            _ => {}
        }
    }
    let mut diagnostics = ctx.diagnostics;
    diagnostics.extend(lowerer.diagnostics);
    Dynamics { links, gravity, base, used: lowerer.used, diagnostics }
}

fn massless_error(g: &Geometry, j: usize, span: Span) -> Diagnostic {
    let frame = &g.frames[j - 1];
    let why = match &frame.composite {
        Some((t, _)) => format!("an inner element of the composite joint `{t}`"),
        None => "declared with `frame`".to_string(),
    };
    Diagnostic::error(
        "E0501",
        span,
        format!("`{}` is a massless virtual link ({why}): it cannot have dynamic parameters (guide 1.2)", frame.name),
    )
    .with_label(g.sources[j - 1].decl.clone(), "declared here")
    .with_hint(match &frame.composite {
        Some(_) => "give the dynamic parameters to the last element, which carries the link".to_string(),
        None => "declare it with `joint NAME fixed on ...` to give it a link with mass".to_string(),
    })
}

/// A link block into `link`; `base_values`: the values are base parameters (`link j2 base
/// { … }`), which the physical checks do not judge.
fn lower_link_block(
    ctx: &mut Ctx<'_>,
    lowerer: &mut ExprLowerer<'_>,
    block: &ast::Block,
    base_values: bool,
    link: &mut Link,
) {
    let j = link.j;
    ctx.duplicates(block);
    let inertia_form: Vec<&ast::Field> =
        block.fields.iter().filter(|f| LINK_FIELDS.iter().take(10).any(|(n, _)| *n == f.name.text)).collect();
    let mass_form: Vec<&ast::Field> =
        block.fields.iter().filter(|f| MASS_FORM_FIELDS.contains(&f.name.text.as_str())).collect();
    if let (Some(a), Some(b)) = (inertia_form.first(), mass_form.first()) {
        ctx.diagnostics.push(
            Diagnostic::error(
                "E0502",
                b.name.span.clone(),
                "the inertia form (XX … M) and the mass form (mass, com, inertia_com) cannot be mixed",
            )
            .with_label(a.name.span.clone(), "inertia form here")
            .with_hint("use one form for the link"),
        );
        return;
    }
    for field in &block.fields {
        let name = field.name.text.as_str();
        if MASS_FORM_FIELDS.contains(&name) {
            continue;
        }
        let Some(index) = LINK_FIELDS.iter().position(|(n, _)| *n == name) else {
            let candidates = LINK_FIELDS.iter().map(|(n, _)| *n).chain(MASS_FORM_FIELDS);
            let hint = did_you_mean(name, candidates).unwrap_or_else(|| {
                "the fields are XX XY XZ YY YZ ZZ MX MY MZ M IA FV FS GR, or mass, com, inertia_com".to_string()
            });
            ctx.diagnostics.push(
                Diagnostic::error("E0104", field.name.span.clone(), format!("unknown link field `{name}`"))
                    .with_hint(hint),
            );
            continue;
        };
        let Some(e) = ctx.expr_field(field) else { continue };
        let (_, dim) = LINK_FIELDS[index];
        let default = format!("{name}{j}");
        let value =
            lowerer.slot(e, Slot { field: LINK_FIELDS[index].0, dim, angle: false, default_symbol: Some(&default) });
        match index {
            0..=5 => link.inertia[index] = value,
            6..=8 => link.ms[index - 6] = value,
            9 => link.mass = value,
            10 => link.ia = value,
            11 => link.fv = value,
            12 => link.fs = value,
            _ => {
                // GR, the transmission ratio: motor speed = GR × joint speed (the partial-loads
                // paper's (54)); a numeric ratio must be positive.
                if let Some(x) = value.eval(&|_| None)
                    && x <= 0.0
                {
                    ctx.diagnostics.push(
                        Diagnostic::error(
                            "E0504",
                            e.span.clone(),
                            format!("the transmission ratio `GR` must be positive, not {x}"),
                        )
                        .with_hint("GR is motor speed / joint speed, e.g. `GR = 120`; 1 for a direct drive"),
                    );
                }
                link.gr = value
            }
        }
    }
    let inertia_com = if mass_form.is_empty() {
        None
    } else {
        match lower_mass_form(ctx, lowerer, block, link) {
            Some(inertia_com) => Some(inertia_com),
            None => return,
        }
    };
    if !base_values {
        let checks = physical::check_link(block, link, inertia_com.as_ref(), &ctx.values);
        ctx.diagnostics.extend(checks);
    }
}

/// The mass form of a link block into `link`; its `inertia_com` (about the centre of mass),
/// or `None` after a diagnostic.
fn lower_mass_form(
    ctx: &mut Ctx<'_>,
    lowerer: &mut ExprLowerer<'_>,
    block: &ast::Block,
    link: &mut Link,
) -> Option<[Expr; 6]> {
    let j = link.j;
    // The mass form, converted exactly: MS = M c; J_O = J_G + M (|c|² I − c cᵀ) with the
    // products of inertia of SYMORO (XY = −∫xy dm), so XY = XYc − M cx cy.
    let mass = block.get("mass").and_then(|f| ctx.expr_field(f)).map(|e| {
        let default = format!("M{j}");
        lowerer.slot(e, Slot { field: "mass", dim: Some(Dim::MASS), angle: false, default_symbol: Some(&default) })
    });
    let Some(mass) = mass else {
        ctx.diagnostics.push(
            Diagnostic::error("E0105", block.span.clone(), "the mass form needs `mass`")
                .with_hint("write `mass = 5 kg` (and `com`, `inertia_com`)"),
        );
        return None;
    };
    let com: [Expr; 3] = match block.get("com") {
        None => Default::default(),
        Some(f) => match ctx.vector(&f.value, 3, "com") {
            Some(items) => {
                let v: Vec<Expr> = items
                    .into_iter()
                    .map(|e| {
                        lowerer
                            .slot(e, Slot { field: "com", dim: Some(Dim::LENGTH), angle: false, default_symbol: None })
                    })
                    .collect();
                [v[0].clone(), v[1].clone(), v[2].clone()]
            }
            None => return None,
        },
    };
    let inertia_com: [Expr; 6] = match block.get("inertia_com") {
        None => Default::default(),
        Some(f) => match ctx.vector(&f.value, 6, "inertia_com") {
            Some(items) => {
                let v: Vec<Expr> = items
                    .into_iter()
                    .map(|e| {
                        lowerer.slot(
                            e,
                            Slot { field: "inertia_com", dim: Some(Dim::INERTIA), angle: false, default_symbol: None },
                        )
                    })
                    .collect();
                std::array::from_fn(|i| v[i].clone())
            }
            None => return None,
        },
    };
    let [cx, cy, cz] = com;
    let sq = |e: &Expr| e.clone().pow(2);
    let m = |e: Expr| mass.clone().mul(e);
    let [ixx, ixy, ixz, iyy, iyz, izz] = inertia_com.clone();
    link.inertia = [
        ixx.add(m(sq(&cy).add(sq(&cz)))),
        ixy.sub(m(cx.clone().mul(cy.clone()))),
        ixz.sub(m(cx.clone().mul(cz.clone()))),
        iyy.add(m(sq(&cx).add(sq(&cz)))),
        iyz.sub(m(cy.clone().mul(cz.clone()))),
        izz.add(m(sq(&cx).add(sq(&cy)))),
    ];
    link.ms = [m(cx), m(cy), m(cz)];
    link.mass = mass;
    Some(inertia_com)
}

fn lower_base_block(ctx: &mut Ctx<'_>, lowerer: &mut ExprLowerer<'_>, block: &ast::Block, base: &mut Base) {
    ctx.duplicates(block);
    for field in &block.fields {
        let name = field.name.text.as_str();
        match name {
            "Z" => {
                let ast::Value::Vector(rows, span) = &field.value else {
                    ctx.diagnostics.push(Diagnostic::error(
                        "E0105",
                        field.value.span(),
                        "`Z` takes a matrix: 3 or 4 rows of 4 values",
                    ));
                    continue;
                };
                if rows.len() != 3 && rows.len() != 4 {
                    ctx.diagnostics.push(Diagnostic::error(
                        "E0105",
                        span.clone(),
                        format!("`Z` takes 3 or 4 rows, {} given", rows.len()),
                    ));
                    continue;
                }
                for (r, row) in rows.iter().enumerate() {
                    let Some(items) = ctx.vector(row, 4, "a row of Z") else { continue };
                    for (c, e) in items.into_iter().enumerate() {
                        let default = format!("Z{}{}", r + 1, c + 1);
                        // The translation column of the 3 rows is a length; the last row of a
                        // 4×4 transform, [0, 0, 0, 1], holds plain numbers.
                        let dim = if c == 3 && r < 3 { Some(Dim::LENGTH) } else { Some(Dim::NONE) };
                        let value =
                            lowerer.slot(e, Slot { field: "Z", dim, angle: false, default_symbol: Some(&default) });
                        if r < 3 {
                            base.z[r][c] = value;
                        } else {
                            let expected = if c == 3 { 1.0 } else { 0.0 };
                            if value.const_value() != Some(expected) {
                                ctx.diagnostics.push(
                                    Diagnostic::error(
                                        "E0105",
                                        e.span.clone(),
                                        "the last row of a homogeneous transform is [0, 0, 0, 1]",
                                    )
                                    .with_hint("give 3 rows, or end with [0, 0, 0, 1]"),
                                );
                            }
                        }
                    }
                }
            }
            "W" | "WP" | "V" | "VP" => {
                let Some(items) = ctx.vector(&field.value, 3, name) else { continue };
                let dim = match name {
                    "W" => Dim::RATE,
                    "WP" => Dim::ANGULAR_ACCELERATION,
                    "V" => Dim::VELOCITY,
                    _ => Dim::ACCELERATION,
                };
                let values: Vec<Expr> = items
                    .into_iter()
                    .enumerate()
                    .map(|(i, e)| {
                        let default = format!("{name}{}", i + 1);
                        lowerer
                            .slot(e, Slot { field: name, dim: Some(dim), angle: false, default_symbol: Some(&default) })
                    })
                    .collect();
                let target = match name {
                    "W" => &mut base.w,
                    "WP" => &mut base.wp,
                    "V" => &mut base.v,
                    _ => &mut base.vp,
                };
                *target = [values[0].clone(), values[1].clone(), values[2].clone()];
            }
            _ => {
                let hint =
                    did_you_mean(name, BASE_FIELDS).unwrap_or_else(|| "the fields are Z, W, WP, V, VP".to_string());
                ctx.diagnostics.push(
                    Diagnostic::error("E0104", field.name.span.clone(), format!("unknown base field `{name}`"))
                        .with_hint(hint),
                );
            }
        }
    }
}
