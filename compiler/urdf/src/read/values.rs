//! Attribute values: strings and numbers, each error placed at the value (or at the number
//! inside it) when the value is there, at the element when it is missing.
//!
//! After an error the readers return a default value and carry on, so that every independent
//! error is found; the document is then rejected as a whole, so a default never reaches a
//! caller.

use roxmltree::{Attribute, Node};

use super::context::Ctx;
use crate::model::Pos;

/// The attribute `name` without a namespace.
pub(super) fn attribute<'a, 'input>(node: Node<'a, 'input>, name: &str) -> Option<Attribute<'a, 'input>> {
    node.attributes().find(|a| a.namespace().is_none() && a.name() == name)
}

/// The first child element named `name`.
pub(super) fn child<'a, 'input>(node: Node<'a, 'input>, name: &str) -> Option<Node<'a, 'input>> {
    node.children().find(|n| n.is_element() && n.tag_name().name() == name)
}

/// The whitespace-separated tokens of `s` with their byte offsets.
fn tokens(s: &str) -> impl Iterator<Item = (usize, &str)> {
    s.split(|c: char| c.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
        .map(move |t| (t.as_ptr() as usize - s.as_ptr() as usize, t))
}

impl<'a, 'input> Ctx<'a, 'input> {
    /// Where the value of an attribute starts; `offset` bytes into it when the value is
    /// written as it reads (no entity, no line break), else its first character.
    fn value_pos(&self, attr: &Attribute, offset: usize) -> Pos {
        let range = attr.range_value();
        let raw = self.text().get(range.clone());
        if raw == Some(attr.value()) && offset <= attr.value().len() {
            self.pos_at(range.start + offset)
        } else {
            self.pos_at(range.start)
        }
    }

    /// Where the value of attribute `name` of `node` starts (the element when it is absent).
    pub fn attribute_pos(&self, node: Node, name: &str) -> Pos {
        match attribute(node, name) {
            Some(attr) => self.value_pos(&attr, 0),
            None => self.node_pos(node),
        }
    }

    /// A required, non-empty string attribute.
    pub fn required_str<'n>(&mut self, node: Node<'n, '_>, name: &str) -> Option<&'n str> {
        let tag = node.tag_name().name();
        match attribute(node, name) {
            None => {
                self.error(self.node_pos(node), format!("`<{tag}>` has no `{name}` attribute"), None);
                None
            }
            Some(attr) if attr.value().trim().is_empty() => {
                self.error(self.value_pos(&attr, 0), format!("the `{name}` of `<{tag}>` is empty"), None);
                None
            }
            Some(attr) => Some(attr.value()),
        }
    }

    /// Exactly `N` finite numbers, or an error (`None`): the first token that is not a finite
    /// number, else the count.
    fn parse_numbers<const N: usize>(&mut self, node: Node, attr: &Attribute) -> Option<[f64; N]> {
        let tag = node.tag_name().name();
        let name = attr.name();
        let mut out = [0.0; N];
        let mut count = 0;
        for (offset, token) in tokens(attr.value()) {
            match token.parse::<f64>() {
                Ok(x) if x.is_finite() => {
                    if count < N {
                        out[count] = x;
                    }
                }
                Ok(_) => {
                    let pos = self.value_pos(attr, offset);
                    self.error(pos, format!("`{name}` of `<{tag}>`: `{token}` is not a finite number"), None);
                    return None;
                }
                Err(_) => {
                    let pos = self.value_pos(attr, offset);
                    let hint = if token.contains(',') {
                        "separate the numbers with spaces, not commas".to_string()
                    } else if token.contains("${") || token.contains("$(") {
                        "this is a xacro expression: expand the file first: `xacro in.xacro > out.urdf`".to_string()
                    } else {
                        "write a decimal number such as `0.25` or `-1.5e-3` (in SI units: m, rad, kg)".to_string()
                    };
                    self.error(pos, format!("`{name}` of `<{tag}>`: `{token}` is not a number"), Some(hint));
                    return None;
                }
            }
            count += 1;
        }
        if count != N {
            let pos = self.value_pos(attr, 0);
            let needs = if N == 1 { "one number".to_string() } else { format!("{N} numbers") };
            let hint = if N == 1 { None } else { Some(format!("write {N} numbers separated by spaces")) };
            self.error(pos, format!("`{name}` of `<{tag}>` needs {needs}, found {count}"), hint);
            return None;
        }
        Some(out)
    }

    /// `N` numbers, or `None` when the attribute is absent or wrong (an error then).
    pub fn opt_numbers<const N: usize>(&mut self, node: Node, name: &str) -> Option<[f64; N]> {
        let attr = attribute(node, name)?;
        self.parse_numbers(node, &attr)
    }

    /// `N` numbers, `default` when the attribute is absent.
    pub fn numbers_or<const N: usize>(&mut self, node: Node, name: &str, default: [f64; N]) -> [f64; N] {
        self.opt_numbers(node, name).unwrap_or(default)
    }

    /// One optional number.
    pub fn opt_number(&mut self, node: Node, name: &str) -> Option<f64> {
        self.opt_numbers::<1>(node, name).map(|[x]| x)
    }

    /// One number, `default` when the attribute is absent.
    pub fn number_or(&mut self, node: Node, name: &str, default: f64) -> f64 {
        self.opt_number(node, name).unwrap_or(default)
    }

    /// `N` required numbers (an error when the attribute is absent, with `why` as the hint).
    pub fn required_numbers<const N: usize>(
        &mut self,
        node: Node,
        name: &str,
        why: Option<String>,
    ) -> Option<[f64; N]> {
        if attribute(node, name).is_none() {
            let tag = node.tag_name().name();
            self.error(self.node_pos(node), format!("`<{tag}>` has no `{name}` attribute"), why);
            return None;
        }
        self.opt_numbers(node, name)
    }

    /// One required number.
    pub fn required_number(&mut self, node: Node, name: &str, why: Option<String>) -> Option<f64> {
        self.required_numbers::<1>(node, name, why).map(|[x]| x)
    }
}
