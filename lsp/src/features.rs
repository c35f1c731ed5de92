//! The IDE layer's answers in LSP terms. Every function runs on a snapshot (on a blocking
//! thread, see [`crate::dispatch::read`]).

use std::collections::HashMap;
use std::path::Path;

use robotc_ide::{
    ActionKind, Cancellable, CompletionKind, DefKind, FoldKind, InlayKind, LensCommand, SourceChange, TokenKind,
    modifiers,
};
use tower_lsp_server::ls_types as lsp;
use tower_lsp_server::ls_types::{
    CodeActionKind, CompletionItemKind, Location, Position, SemanticTokenModifier, SemanticTokenType, SymbolKind, Uri,
};

use crate::session::Snapshot;

/// The command of the generate code lens.
pub const GENERATE_COMMAND: &str = "robotc.generate";
/// The command of the build code lens (a robot the manifest lists): `robotc build`.
pub const BUILD_COMMAND: &str = "robotc.build";

/// The LSP name of a token kind (the legend).
pub fn token_type(kind: TokenKind) -> SemanticTokenType {
    match kind {
        TokenKind::Keyword => SemanticTokenType::KEYWORD,
        TokenKind::Comment => SemanticTokenType::COMMENT,
        TokenKind::Number => SemanticTokenType::NUMBER,
        TokenKind::Unit => SemanticTokenType::TYPE,
        TokenKind::Operator => SemanticTokenType::OPERATOR,
        TokenKind::Robot => SemanticTokenType::CLASS,
        TokenKind::Joint => SemanticTokenType::VARIABLE,
        TokenKind::Frame => SemanticTokenType::ENUM_MEMBER,
        TokenKind::Param => SemanticTokenType::PARAMETER,
        TokenKind::JointType => SemanticTokenType::STRUCT,
        TokenKind::Loop => SemanticTokenType::EVENT,
        TokenKind::Field => SemanticTokenType::PROPERTY,
        TokenKind::Function => SemanticTokenType::FUNCTION,
        TokenKind::Module => SemanticTokenType::NAMESPACE,
    }
}

pub fn legend() -> lsp::SemanticTokensLegend {
    lsp::SemanticTokensLegend {
        token_types: TokenKind::ALL.iter().map(|k| token_type(*k)).collect(),
        token_modifiers: modifiers::NAMES.iter().map(|n| SemanticTokenModifier::new(n)).collect(),
    }
}

fn location(snap: &Snapshot, file: &Path, range: std::ops::Range<usize>) -> Cancellable<Option<Location>> {
    let (Some(uri), Some(text)) = (snap.uri(file), snap.text(file)?) else { return Ok(None) };
    Ok(Some(Location { uri, range: text.range(snap.encoding, range) }))
}

/// The byte offset of a position in a file (`None` for an unknown file).
pub fn offset(snap: &Snapshot, file: &Path, pos: Position) -> Cancellable<Option<usize>> {
    Ok(snap.text(file)?.map(|t| t.offset(snap.encoding, pos)))
}

pub fn hover(snap: &Snapshot, file: &Path, pos: Position) -> Cancellable<Option<lsp::Hover>> {
    let Some(text) = snap.text(file)? else { return Ok(None) };
    let Some(h) = snap.analysis.hover(file, text.offset(snap.encoding, pos))? else { return Ok(None) };
    Ok(Some(lsp::Hover {
        contents: lsp::HoverContents::Markup(lsp::MarkupContent { kind: lsp::MarkupKind::Markdown, value: h.markdown }),
        range: Some(text.range(snap.encoding, h.range)),
    }))
}

fn completion_kind(kind: CompletionKind) -> CompletionItemKind {
    match kind {
        CompletionKind::Keyword => CompletionItemKind::KEYWORD,
        CompletionKind::Field => CompletionItemKind::FIELD,
        CompletionKind::Robot => CompletionItemKind::CLASS,
        CompletionKind::Joint => CompletionItemKind::VARIABLE,
        CompletionKind::Param => CompletionItemKind::CONSTANT,
        CompletionKind::JointType => CompletionItemKind::STRUCT,
        CompletionKind::Unit => CompletionItemKind::UNIT,
        CompletionKind::Module => CompletionItemKind::MODULE,
        CompletionKind::Snippet => CompletionItemKind::SNIPPET,
    }
}

pub fn completion(snap: &Snapshot, file: &Path, pos: Position) -> Cancellable<Option<lsp::CompletionResponse>> {
    let Some(text) = snap.text(file)? else { return Ok(None) };
    let items = snap.analysis.completions(file, text.offset(snap.encoding, pos))?;
    let items = items
        .into_iter()
        .map(|c| {
            let new_text = c.insert_text.clone().unwrap_or_else(|| c.label.clone());
            lsp::CompletionItem {
                kind: Some(completion_kind(c.kind)),
                detail: c.detail,
                documentation: c.documentation.map(|d| {
                    lsp::Documentation::MarkupContent(lsp::MarkupContent { kind: lsp::MarkupKind::Markdown, value: d })
                }),
                insert_text_format: Some(if c.is_snippet {
                    lsp::InsertTextFormat::SNIPPET
                } else {
                    lsp::InsertTextFormat::PLAIN_TEXT
                }),
                text_edit: c.replace.map(|r| {
                    lsp::CompletionTextEdit::Edit(lsp::TextEdit {
                        range: text.range(snap.encoding, r),
                        new_text: new_text.clone(),
                    })
                }),
                insert_text: Some(new_text),
                label: c.label,
                ..Default::default()
            }
        })
        .collect();
    Ok(Some(lsp::CompletionResponse::Array(items)))
}

pub fn definition(snap: &Snapshot, file: &Path, pos: Position) -> Cancellable<Option<lsp::GotoDefinitionResponse>> {
    let Some(off) = offset(snap, file, pos)? else { return Ok(None) };
    let Some(nav) = snap.analysis.goto_definition(file, off)? else { return Ok(None) };
    Ok(location(snap, &nav.file, nav.focus_range)?.map(lsp::GotoDefinitionResponse::Scalar))
}

pub fn references(snap: &Snapshot, file: &Path, pos: Position, decl: bool) -> Cancellable<Option<Vec<Location>>> {
    let Some(off) = offset(snap, file, pos)? else { return Ok(None) };
    let mut out = Vec::new();
    for r in snap.analysis.references(file, off, decl)? {
        out.extend(location(snap, &r.file, r.range)?);
    }
    Ok(Some(out))
}

/// A source change as a `WorkspaceEdit` with `changes`.
pub fn workspace_edit(snap: &Snapshot, change: &SourceChange) -> Cancellable<lsp::WorkspaceEdit> {
    let mut changes: HashMap<Uri, Vec<lsp::TextEdit>> = HashMap::new();
    for (file, edits) in &change.edits {
        let (Some(uri), Some(text)) = (snap.uri(file), snap.text(file)?) else { continue };
        let edits = edits
            .iter()
            .map(|e| lsp::TextEdit { range: text.range(snap.encoding, e.range.clone()), new_text: e.new_text.clone() })
            .collect();
        changes.insert(uri, edits);
    }
    Ok(lsp::WorkspaceEdit { changes: Some(changes), ..Default::default() })
}

pub fn prepare_rename(
    snap: &Snapshot,
    file: &Path,
    pos: Position,
) -> Cancellable<Result<Option<lsp::PrepareRenameResponse>, String>> {
    let Some(text) = snap.text(file)? else { return Ok(Ok(None)) };
    Ok(snap
        .analysis
        .prepare_rename(file, text.offset(snap.encoding, pos))?
        .map(|r| Some(lsp::PrepareRenameResponse::Range(text.range(snap.encoding, r)))))
}

pub fn rename(
    snap: &Snapshot,
    file: &Path,
    pos: Position,
    new_name: &str,
) -> Cancellable<Result<Option<lsp::WorkspaceEdit>, String>> {
    let Some(off) = offset(snap, file, pos)? else { return Ok(Ok(None)) };
    match snap.analysis.rename(file, off, new_name)? {
        Ok(change) => Ok(Ok(Some(workspace_edit(snap, &change)?))),
        Err(e) => Ok(Err(e)),
    }
}

fn symbol_kind(kind: DefKind) -> SymbolKind {
    match kind {
        DefKind::Robot => SymbolKind::CLASS,
        DefKind::Joint => SymbolKind::FIELD,
        DefKind::Frame => SymbolKind::ENUM_MEMBER,
        DefKind::CutJoint => SymbolKind::FIELD,
        DefKind::Param => SymbolKind::CONSTANT,
        DefKind::Loop => SymbolKind::EVENT,
        DefKind::JointType => SymbolKind::STRUCT,
        DefKind::Module => SymbolKind::MODULE,
    }
}

pub fn document_symbols(snap: &Snapshot, file: &Path) -> Cancellable<Option<lsp::DocumentSymbolResponse>> {
    let Some(text) = snap.text(file)? else { return Ok(None) };
    #[allow(deprecated)]
    fn convert(snap: &Snapshot, text: &crate::convert::Text, s: robotc_ide::DocumentSymbol) -> lsp::DocumentSymbol {
        let range = text.range(snap.encoding, s.full_range);
        let mut selection_range = text.range(snap.encoding, s.focus_range);
        if selection_range.start < range.start || selection_range.end > range.end {
            selection_range = range; // the client requires the selection inside the range
        }
        lsp::DocumentSymbol {
            name: if s.name.is_empty() { "?".to_string() } else { s.name },
            detail: s.detail,
            kind: symbol_kind(s.kind),
            tags: None,
            deprecated: None,
            range,
            selection_range,
            children: Some(s.children.into_iter().map(|c| convert(snap, text, c)).collect()),
        }
    }
    let symbols = snap.analysis.document_symbols(file)?;
    Ok(Some(lsp::DocumentSymbolResponse::Nested(symbols.into_iter().map(|s| convert(snap, &text, s)).collect())))
}

pub fn semantic_tokens(snap: &Snapshot, file: &Path) -> Cancellable<Option<lsp::SemanticTokensResult>> {
    let Some(text) = snap.text(file)? else { return Ok(None) };
    let tokens = snap.analysis.semantic_tokens(file)?;
    let mut data = Vec::with_capacity(tokens.len());
    let (mut prev_line, mut prev_start) = (0u32, 0u32);
    for t in tokens {
        let Some(s) = text.text.get(t.range.clone()) else { continue };
        // a token never spans lines: cut at a line break, defensively
        let s = s.split(['\n', '\r']).next().unwrap_or("");
        if s.is_empty() {
            continue;
        }
        let pos = text.position(snap.encoding, t.range.start);
        if (pos.line, pos.character) < (prev_line, prev_start) {
            continue; // out of order: the encoding would be wrong
        }
        let delta_line = pos.line - prev_line;
        let delta_start = if delta_line == 0 { pos.character - prev_start } else { pos.character };
        let token_type = TokenKind::ALL.iter().position(|k| *k == t.kind).unwrap_or(0) as u32;
        data.push(lsp::SemanticToken {
            delta_line,
            delta_start,
            length: snap.encoding.len(s),
            token_type,
            token_modifiers_bitset: t.modifiers,
        });
        (prev_line, prev_start) = (pos.line, pos.character);
    }
    Ok(Some(lsp::SemanticTokensResult::Tokens(lsp::SemanticTokens { result_id: None, data })))
}

pub fn folding(snap: &Snapshot, file: &Path) -> Cancellable<Option<Vec<lsp::FoldingRange>>> {
    let Some(text) = snap.text(file)? else { return Ok(None) };
    let folds = snap.analysis.folding_ranges(file)?;
    Ok(Some(
        folds
            .into_iter()
            .filter_map(|f| {
                let r = text.range(snap.encoding, f.range);
                (r.end.line > r.start.line).then_some(lsp::FoldingRange {
                    start_line: r.start.line,
                    start_character: Some(r.start.character),
                    end_line: r.end.line,
                    end_character: Some(r.end.character),
                    kind: Some(match f.kind {
                        FoldKind::Region => lsp::FoldingRangeKind::Region,
                        FoldKind::Comment => lsp::FoldingRangeKind::Comment,
                        FoldKind::Imports => lsp::FoldingRangeKind::Imports,
                    }),
                    collapsed_text: None,
                })
            })
            .collect(),
    ))
}

pub fn formatting(snap: &Snapshot, file: &Path) -> Cancellable<Option<Vec<lsp::TextEdit>>> {
    let Some(text) = snap.text(file)? else { return Ok(None) };
    let edit = snap.analysis.format(file)?;
    Ok(Some(
        edit.into_iter()
            .map(|e| lsp::TextEdit { range: text.range(snap.encoding, e.range), new_text: e.new_text })
            .collect(),
    ))
}

pub fn signature_help(snap: &Snapshot, file: &Path, pos: Position) -> Cancellable<Option<lsp::SignatureHelp>> {
    let Some(off) = offset(snap, file, pos)? else { return Ok(None) };
    let Some(sig) = snap.analysis.signature_help(file, off)? else { return Ok(None) };
    let enc = snap.encoding;
    let units = |b: usize| sig.label.get(..b).map(|s| enc.len(s)).unwrap_or_else(|| enc.len(&sig.label));
    let parameters = sig
        .parameters
        .iter()
        .map(|r| lsp::ParameterInformation {
            label: lsp::ParameterLabel::LabelOffsets([units(r.start), units(r.end)]),
            documentation: None,
        })
        .collect();
    Ok(Some(lsp::SignatureHelp {
        signatures: vec![lsp::SignatureInformation {
            label: sig.label.clone(),
            documentation: sig.documentation.clone().map(|d| {
                lsp::Documentation::MarkupContent(lsp::MarkupContent { kind: lsp::MarkupKind::Markdown, value: d })
            }),
            parameters: Some(parameters),
            active_parameter: sig.active_parameter.map(|a| a as u32),
        }],
        active_signature: Some(0),
        active_parameter: sig.active_parameter.map(|a| a as u32),
    }))
}

pub fn code_lenses(snap: &Snapshot, file: &Path) -> Cancellable<Option<Vec<lsp::CodeLens>>> {
    let Some(text) = snap.text(file)? else { return Ok(None) };
    let lenses = snap.analysis.code_lenses(file)?;
    let mut out = Vec::new();
    for l in lenses {
        let uri = |p: &Path| serde_json::Value::String(snap.uri(p).map(|u| u.as_str().to_string()).unwrap_or_default());
        let command = match &l.command {
            Some(LensCommand::Generate(c)) => lsp::Command {
                title: l.title.clone(),
                command: GENERATE_COMMAND.to_string(),
                arguments: Some(vec![
                    uri(&c.file),
                    serde_json::Value::String(c.robot.clone()),
                    serde_json::Value::String(c.model.clone()),
                ]),
            },
            Some(LensCommand::Build(c)) => lsp::Command {
                title: l.title.clone(),
                command: BUILD_COMMAND.to_string(),
                arguments: Some(vec![uri(&c.manifest), uri(&c.file), serde_json::Value::String(c.robot.clone())]),
            },
            None => lsp::Command { title: l.title.clone(), command: String::new(), arguments: None },
        };
        out.push(lsp::CodeLens { range: text.range(snap.encoding, l.range), command: Some(command), data: None });
    }
    Ok(Some(out))
}

pub fn inlay_hints(snap: &Snapshot, file: &Path, range: lsp::Range) -> Cancellable<Option<Vec<lsp::InlayHint>>> {
    let Some(text) = snap.text(file)? else { return Ok(None) };
    let hints = snap.analysis.inlay_hints(file, Some(text.byte_range(snap.encoding, range)))?;
    Ok(Some(
        hints
            .into_iter()
            .map(|h| lsp::InlayHint {
                position: text.position(snap.encoding, h.offset),
                label: lsp::InlayHintLabel::String(h.label),
                kind: match h.kind {
                    InlayKind::Frame => Some(lsp::InlayHintKind::PARAMETER),
                    InlayKind::Type | InlayKind::Value => Some(lsp::InlayHintKind::TYPE),
                },
                text_edits: None,
                tooltip: h.tooltip.map(lsp::InlayHintTooltip::String),
                padding_left: Some(true),
                padding_right: None,
                data: None,
            })
            .collect(),
    ))
}

pub fn code_actions(
    snap: &Snapshot,
    file: &Path,
    range: lsp::Range,
    diagnostics: &[lsp::Diagnostic],
) -> Cancellable<Option<lsp::CodeActionResponse>> {
    let Some(text) = snap.text(file)? else { return Ok(None) };
    let actions = snap.analysis.code_actions(file, text.byte_range(snap.encoding, range))?;
    let overlaps = |a: &lsp::Range, b: &lsp::Range| {
        (a.start.line, a.start.character) <= (b.end.line, b.end.character)
            && (b.start.line, b.start.character) <= (a.end.line, a.end.character)
    };
    let mut out = Vec::new();
    for a in actions {
        let attached: Vec<lsp::Diagnostic> = diagnostics
            .iter()
            .filter(|d| {
                a.diagnostic_code.is_some_and(|code| d.code == Some(lsp::NumberOrString::String(code.to_string())))
                    && overlaps(&d.range, &range)
            })
            .cloned()
            .collect();
        out.push(lsp::CodeActionOrCommand::CodeAction(lsp::CodeAction {
            title: a.title.clone(),
            kind: Some(match a.kind {
                ActionKind::QuickFix => CodeActionKind::QUICKFIX,
                ActionKind::Refactor => CodeActionKind::REFACTOR,
            }),
            diagnostics: (!attached.is_empty()).then_some(attached),
            edit: Some(workspace_edit(snap, &a.edit)?),
            command: None,
            is_preferred: a.is_preferred.then_some(true),
            disabled: None,
            data: None,
        }));
    }
    Ok(Some(out))
}
