//! Composite joint types (`joint_type spherical { ... }`): sequences of elementary joints
//! with massless links of zero length between them (guide 1.2).

use robotc_ir::{Expr, Sigma};
use robotc_syntax::Diagnostic;
use robotc_syntax::ast::{self, ElementaryKind};

use crate::expr::{ExprLowerer, Scope, Slot};
use crate::fields::{GEOMETRIC_FIELDS, denavit_hartenberg, geometric_slot};

/// One elementary joint of a composite type, with its constant placement.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementDef {
    pub sigma: Sigma,
    pub local_name: Option<String>,
    /// γ, b, α, d, θ, r of the element relative to the previous one.
    pub fields: [Expr; 6],
}

#[derive(Clone, Debug, PartialEq)]
pub struct JointTypeDef {
    pub name: String,
    pub elements: Vec<ElementDef>,
}

impl JointTypeDef {
    /// The number of joint variables (elements that are not fixed).
    pub fn dof(&self) -> usize {
        self.elements.iter().filter(|e| e.sigma != Sigma::Fixed).count()
    }
}

/// The joint types visible from a robot, by name.
pub trait JointTypes {
    fn get(&self, name: &str) -> Option<&JointTypeDef>;
    fn names(&self) -> Vec<&str>;
}

impl JointTypes for std::collections::HashMap<String, JointTypeDef> {
    fn get(&self, name: &str) -> Option<&JointTypeDef> {
        std::collections::HashMap::get(self, name)
    }

    fn names(&self) -> Vec<&str> {
        self.keys().map(String::as_str).collect()
    }
}

pub fn sigma_of(kind: ElementaryKind) -> Sigma {
    match kind {
        ElementaryKind::Revolute => Sigma::Revolute,
        ElementaryKind::Prismatic => Sigma::Prismatic,
        ElementaryKind::Fixed => Sigma::Fixed,
    }
}

/// Lowers a joint type declaration. Its fields are constants: a joint type sees no parameter
/// of any robot.
pub fn lower_joint_type(decl: &ast::JointTypeDecl) -> (JointTypeDef, Vec<Diagnostic>) {
    let scope = Scope::default();
    let mut lowerer = ExprLowerer::new(&scope);
    let mut diagnostics = Vec::new();
    let mut elements = Vec::new();
    if decl.elements.is_empty() {
        diagnostics.push(
            Diagnostic::error(
                "E0105",
                decl.name.span.clone(),
                format!("joint type `{}` has no elements", decl.name.text),
            )
            .with_hint("list its elementary joints: `revolute`, `prismatic` or `fixed`"),
        );
    }
    for element in &decl.elements {
        let mut fields: [Expr; 6] = Default::default();
        if let Some(block) = &element.block {
            let mut seen = std::collections::HashSet::new();
            for field in &block.fields {
                let Some(index) = GEOMETRIC_FIELDS.iter().position(|f| *f == field.name.text) else {
                    let name = &field.name.text;
                    let (message, hint) = match denavit_hartenberg(name) {
                        Some((why, hint)) => (format!("unknown field `{name}` in a joint type element: {why}"), hint),
                        None => (
                            format!("unknown field `{name}` in a joint type element"),
                            "an element takes the geometric fields gamma, b, alpha, d, theta, r",
                        ),
                    };
                    diagnostics.push(Diagnostic::error("E0104", field.name.span.clone(), message).with_hint(hint));
                    continue;
                };
                if !seen.insert(index) {
                    diagnostics.push(Diagnostic::error(
                        "E0104",
                        field.name.span.clone(),
                        format!("field `{}` given twice", field.name.text),
                    ));
                    continue;
                }
                let ast::Value::Expr(e) = &field.value else {
                    diagnostics.push(Diagnostic::error(
                        "E0105",
                        field.value.span(),
                        "expected a number, found a vector",
                    ));
                    continue;
                };
                let slot: Slot<'_> = geometric_slot(GEOMETRIC_FIELDS[index], sigma_of(element.kind.value));
                fields[index] = lowerer.slot(e, slot);
            }
        }
        elements.push(ElementDef {
            sigma: sigma_of(element.kind.value),
            local_name: element.name.as_ref().map(|n| n.text.clone()),
            fields,
        });
    }
    diagnostics.extend(lowerer.diagnostics);
    (JointTypeDef { name: decl.name.text.clone(), elements }, diagnostics)
}
