use crate::Span;

/// How serious a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    Error,
    Warning,
    /// Advice that does not make the spec wrong (for example a better loop cut).
    Hint,
}

impl Severity {
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Hint => "hint",
        }
    }
}

/// A secondary location with a message ("antecedent declared here").
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Label {
    pub span: Span,
    pub message: String,
}

/// A problem found in a source text, with a stable code, a primary span, a message that cites
/// the rule, and an optional hint that says how to fix it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Diagnostic {
    pub code: &'static str,
    pub severity: Severity,
    pub span: Span,
    pub message: String,
    pub labels: Vec<Label>,
    pub hint: Option<String>,
}

impl Diagnostic {
    pub fn error(code: &'static str, span: Span, message: impl Into<String>) -> Self {
        Self::new(code, Severity::Error, span, message)
    }

    pub fn warning(code: &'static str, span: Span, message: impl Into<String>) -> Self {
        Self::new(code, Severity::Warning, span, message)
    }

    pub fn hint_only(code: &'static str, span: Span, message: impl Into<String>) -> Self {
        Self::new(code, Severity::Hint, span, message)
    }

    fn new(code: &'static str, severity: Severity, span: Span, message: impl Into<String>) -> Self {
        Diagnostic { code, severity, span, message: message.into(), labels: Vec::new(), hint: None }
    }

    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label { span, message: message.into() });
        self
    }

    /// The same diagnostic with every span moved by `offset` bytes.
    pub fn shifted(mut self, offset: usize) -> Self {
        self.span = self.span.start + offset..self.span.end + offset;
        for label in &mut self.labels {
            label.span = label.span.start + offset..label.span.end + offset;
        }
        self
    }
}

/// The most diagnostics reported for one file (see `docs/language.md`, "Limits"): past it, one
/// more (E0006) says how many were left out. A file with more is broken throughout, and
/// rendering and sending each one would cost more than reading the file.
pub const MAX_DIAGNOSTICS: usize = 200;

/// Keeps the first [`MAX_DIAGNOSTICS`] of diagnostics in source order, and adds one that
/// counts the others, as serious as the most serious of them, at the last kept one.
pub fn cap_diagnostics(diagnostics: &mut Vec<Diagnostic>) {
    if diagnostics.len() <= MAX_DIAGNOSTICS {
        return;
    }
    let left_out = diagnostics.split_off(MAX_DIAGNOSTICS);
    let severity = left_out.iter().map(|d| d.severity).min().unwrap_or(Severity::Error);
    let span = diagnostics.last().map_or(0..0, |d| d.span.clone());
    diagnostics.push(
        Diagnostic::new(
            "E0006",
            severity,
            span,
            format!("… and {} more diagnostics (only the first {MAX_DIAGNOSTICS} are reported)", left_out.len()),
        )
        .with_hint("fix the ones above first: one mistake early in a file often causes many"),
    );
}
