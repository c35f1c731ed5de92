//! What robotc tells the user besides its results, on standard error: the diagnostics of a
//! file, errors, warnings and notes. In colour or not (`--color`, `NO_COLOR`), as text or, when
//! the command was asked for JSON (`--format json`), as one JSON object a line.

use std::ffi::OsStr;
use std::io::IsTerminal;

use clap::ValueEnum;
use robotc::render::FileText;
use robotc_syntax::Diagnostic;
use serde_json::json;

/// `--color`: when to colour what robotc writes on standard error.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ColorChoice {
    /// When standard error is a terminal and `NO_COLOR` is unset or empty.
    Auto,
    /// Always, `NO_COLOR` notwithstanding (`true`, the old `check --color true`, is an alias).
    #[value(alias = "true")]
    Always,
    /// Never (alias `false`).
    #[value(alias = "false")]
    Never,
}

/// Whether to colour: `always` and `never` decide; `auto` colours a terminal unless `NO_COLOR`
/// holds a non-empty value (no-color.org).
pub fn use_color(choice: ColorChoice, no_color: Option<&OsStr>, terminal: bool) -> bool {
    match choice {
        ColorChoice::Always => true,
        ColorChoice::Never => false,
        ColorChoice::Auto => terminal && no_color.is_none_or(OsStr::is_empty),
    }
}

/// The kinds of message besides diagnostics.
#[derive(Clone, Copy)]
enum Level {
    Error,
    Warning,
    Note,
    /// A line of progress (`wrote FILE`): no prefix in text.
    Info,
}

impl Level {
    fn name(self) -> &'static str {
        match self {
            Level::Error => "error",
            Level::Warning => "warning",
            Level::Note => "note",
            Level::Info => "info",
        }
    }

    /// The ANSI colour of the prefix (bold red, bold yellow, bold cyan).
    fn ansi(self) -> &'static str {
        match self {
            Level::Error => "\x1b[1;31m",
            Level::Warning => "\x1b[1;33m",
            Level::Note | Level::Info => "\x1b[1;36m",
        }
    }
}

/// How to write on standard error: the one place that decides colour and JSON.
#[derive(Clone, Copy, Debug)]
pub struct Reporter {
    pub color: bool,
    pub json: bool,
}

impl Reporter {
    /// The reporter of this process: `--color` against the environment and the terminal.
    pub fn new(choice: ColorChoice, json: bool) -> Reporter {
        let color = use_color(choice, std::env::var_os("NO_COLOR").as_deref(), std::io::stderr().is_terminal());
        Reporter { color, json }
    }

    /// A diagnostic of a source file: an ariadne report, or the JSON of `robotc check --format json`.
    pub fn diagnostic(&self, path: &str, text: &str, d: &Diagnostic) {
        self.diagnostic_in(&FileText::new(path, text), d);
    }

    /// A diagnostic of a file whose lines are found once for all of them.
    pub fn diagnostic_in(&self, file: &FileText<'_>, d: &Diagnostic) {
        if self.json {
            eprintln!("{}", file.json(d));
        } else {
            eprint!("{}", file.report(d, self.color));
        }
    }

    pub fn error(&self, message: &str) {
        self.message(Level::Error, message, None);
    }

    pub fn error_with_hint(&self, message: &str, hint: Option<&str>) {
        self.message(Level::Error, message, hint);
    }

    /// A warning, with a hint (`did you mean …`) when there is one.
    pub fn warning(&self, message: &str, hint: Option<&str>) {
        self.message(Level::Warning, message, hint);
    }

    pub fn note(&self, message: &str) {
        self.message(Level::Note, message, None);
    }

    pub fn info(&self, message: &str) {
        self.message(Level::Info, message, None);
    }

    fn message(&self, level: Level, message: &str, hint: Option<&str>) {
        if self.json {
            eprintln!("{}", json!({"severity": level.name(), "message": message, "hint": hint}));
            return;
        }
        let prefix = match (level, self.color) {
            (Level::Info, _) => String::new(),
            (_, true) => format!("{}{}\x1b[0m: ", level.ansi(), level.name()),
            (_, false) => format!("{}: ", level.name()),
        };
        eprintln!("{prefix}{message}");
        if let Some(hint) = hint {
            eprintln!("  help: {hint}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_color_turns_auto_off_but_not_always() {
        let set = Some(OsStr::new("1"));
        let empty = Some(OsStr::new(""));
        assert!(use_color(ColorChoice::Auto, None, true));
        assert!(use_color(ColorChoice::Auto, empty, true), "an empty NO_COLOR is unset");
        assert!(!use_color(ColorChoice::Auto, set, true));
        assert!(!use_color(ColorChoice::Auto, None, false), "auto colours terminals only");
        assert!(use_color(ColorChoice::Always, set, false));
        assert!(!use_color(ColorChoice::Never, None, true));
    }
}
