//! Signature help inside the `{ … }` block of a joint, a cut joint, a frame or a closure: the
//! fields the block accepts (an elementary joint) or the elements of its joint type (a
//! composite joint), with the field being written as the active parameter.
//!
//! Read from the text (not the syntax tree), so that it works while the block is being typed
//! (`alpha = |` does not parse yet).

use std::ops::Range;
use std::path::Path;

use robotc_db::{Db, SourceFile, module_path_of_use, queries};
use robotc_sema::fields::{GEOMETRIC_FIELDS, JOINT_EXTRA_FIELDS, LIMIT_FIELDS};
use robotc_syntax::ast::{self, Item, UseImports};

use crate::hover::element_text;
use crate::index::module_file;
use crate::{Analysis, Cancellable};

/// The signature of a joint type (or an elementary joint) at the cursor.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SignatureHelp {
    pub label: String,
    pub documentation: Option<String>,
    /// The parameters, as byte ranges of `label`.
    pub parameters: Vec<Range<usize>>,
    pub active_parameter: Option<usize>,
}

/// The other fields of an elementary joint's block: `JOINT_EXTRA_FIELDS` but `vars`, which
/// only a composite joint accepts, and the limits.
fn elementary_extra_fields() -> impl Iterator<Item = &'static &'static str> {
    JOINT_EXTRA_FIELDS.iter().filter(|f| **f != "vars").chain(LIMIT_FIELDS.iter())
}

/// The fields of a closure block.
const CLOSURE_FIELDS: [&str; 4] = ["gamma", "b", "alpha", "d"];

impl Analysis {
    /// The signature help at `offset`.
    pub fn signature_help(&self, path: &Path, offset: usize) -> Cancellable<Option<SignatureHelp>> {
        let Some(file) = self.file(path) else { return Ok(None) };
        self.with_db(|db| help_at(db, file, offset))
    }
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The offset of the `{` of the block that encloses `offset` (not closed before it).
fn open_brace(text: &str, offset: usize) -> Option<usize> {
    let mut depth = 0usize;
    for (i, c) in text[..offset].char_indices().rev() {
        match c {
            '}' => depth += 1,
            '{' if depth == 0 => return Some(i),
            '{' => depth -= 1,
            _ => {}
        }
    }
    None
}

/// The field being written at `offset` in the block text `block` (from after `{` to the
/// cursor), given the identifier under the cursor.
fn current_field(text: &str, open: usize, offset: usize) -> Option<String> {
    // the name under the cursor
    let start = text[..offset].char_indices().rev().take_while(|(_, c)| is_ident(*c)).last().map(|(i, _)| i);
    let end = text[offset..].char_indices().find(|(_, c)| !is_ident(*c)).map_or(text.len(), |(i, _)| offset + i);
    let word = &text[start.unwrap_or(offset)..end];
    let after_word = text[end..].trim_start();
    let before_word = text[open + 1..start.unwrap_or(offset)].trim_end();
    let starts_field = before_word.is_empty() || before_word.ends_with(',');
    if !word.is_empty() && (after_word.starts_with('=') || starts_field) {
        return Some(word.to_string());
    }
    // the last `name =` before the cursor, with no `,` since
    let before = &text[open + 1..offset];
    let eq = before.rfind('=')?;
    if before[eq..].contains(',') {
        return None;
    }
    let name: String = before[..eq].trim_end().chars().rev().take_while(|c| is_ident(*c)).collect();
    (!name.is_empty()).then(|| name.chars().rev().collect())
}

/// A label of the form `head{sep}p1, p2, …{close}` with the ranges of the parameters.
fn signature(head: &str, open: &str, params: &[String], close: &str) -> (String, Vec<Range<usize>>) {
    let mut label = format!("{head}{open}");
    let mut ranges = Vec::new();
    for (i, p) in params.iter().enumerate() {
        if i > 0 {
            label.push_str(", ");
        }
        ranges.push(label.len()..label.len() + p.len());
        label.push_str(p);
    }
    label.push_str(close);
    (label, ranges)
}

fn help_at(db: &dyn Db, file: SourceFile, offset: usize) -> Option<SignatureHelp> {
    let text = file.text(db);
    if offset > text.len() || !text.is_char_boundary(offset) {
        return None;
    }
    let open = open_brace(text, offset)?;
    let header_start = text[..open].rfind(['{', '}', ';', '\n']).map_or(0, |i| i + 1);
    // the words of the block's header, comments left out
    let header = &text[header_start..open];
    let words: Vec<&str> =
        robotc_syntax::lex(header).into_iter().filter(|(t, _)| !t.is_trivia()).map(|(_, span)| &header[span]).collect();
    let field = current_field(text, open, offset);
    let (kind, what) = match words.as_slice() {
        ["joint", _, kind, ..] => (*kind, "joint"),
        ["cut", _, kind, ..] => (*kind, "cut joint"),
        ["frame", ..] => ("frame", "frame"),
        ["closure", ..] => ("closure", "closure"),
        _ => return None,
    };
    let elementary = |fields: Vec<&str>, doc: &str| {
        let params: Vec<String> = fields.iter().map(|f| f.to_string()).collect();
        let (label, parameters) = signature(kind, " { ", &params, " }");
        let active_parameter = field.as_deref().and_then(|f| fields.iter().position(|x| *x == f));
        Some(SignatureHelp { label, documentation: Some(doc.to_string()), parameters, active_parameter })
    };
    let joint_fields = || GEOMETRIC_FIELDS.iter().chain(elementary_extra_fields()).copied().collect::<Vec<_>>();
    match kind {
        "revolute" => {
            elementary(joint_fields(), &format!("revolute {what} (σ = 0): a rotation about z, its variable is θ"))
        }
        "prismatic" => {
            elementary(joint_fields(), &format!("prismatic {what} (σ = 1): a translation along z, its variable is r"))
        }
        "fixed" => elementary(GEOMETRIC_FIELDS.to_vec(), &format!("fixed {what} (σ = 2): no joint variable")),
        "frame" => elementary(GEOMETRIC_FIELDS.to_vec(), "a fixed frame (σ = 2, μ = 0) on a massless link"),
        "closure" => elementary(
            CLOSURE_FIELDS.to_vec(),
            "the closure frame k+B of the loop: fixed (σ = 2) on the cut joint's second link",
        ),
        name => {
            let (decl, module, decl_text) = find_joint_type(db, file, name)?;
            let params: Vec<String> = decl.elements.iter().map(|e| element_text(&decl_text, e)).collect();
            let (label, parameters) = signature(name, "(", &params, ")");
            // the block's geometric fields are added to the first element's
            let active_parameter = field.as_deref().filter(|f| GEOMETRIC_FIELDS.contains(f)).map(|_| 0);
            let origin = module.map(|m| format!(" from `{m}`")).unwrap_or_default();
            let documentation = format!(
                "composite joint{origin}: {} elementary joints; the block's fields go to the first, `vars` names their variables",
                decl.elements.len()
            );
            Some(SignatureHelp { label, documentation: Some(documentation), parameters, active_parameter })
        }
    }
}

/// The declaration of the joint type `name` visible in `file`, the module it comes from (for
/// an imported one) and the text of its file.
fn find_joint_type(db: &dyn Db, file: SourceFile, name: &str) -> Option<(ast::JointTypeDecl, Option<String>, String)> {
    let find = |f: SourceFile| {
        queries::parse_file(db, f).file.items.iter().find_map(|item| match item {
            Item::JointType(t) if t.name.text == name => Some(t.clone()),
            _ => None,
        })
    };
    if let Some(t) = find(file) {
        return Some((t, None, file.text(db).clone()));
    }
    for item in &queries::parse_file(db, file).file.items {
        let Item::Use(decl) = item else { continue };
        let imported = match &decl.imports {
            UseImports::Glob(_) => true,
            UseImports::Names(names) => names.iter().any(|n| n.text == name),
        };
        if !imported {
            continue;
        }
        let path = module_path_of_use(decl);
        if let Some(module) = module_file(db, &path).filter(|m| *m != file)
            && let Some(t) = find(module)
        {
            return Some((t, Some(path), module.text(db).clone()));
        }
    }
    None
}
