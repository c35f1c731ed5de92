//! `robotc.toml`: the project manifest `robotc build` reads (docs/build.md).
//!
//! Parsing and validation are `robotc_project`'s (shared with the IDE): every error, from an
//! unknown key to a glob that matches nothing, points at its place in the manifest. This module
//! only converts the checked [`Project`](robotc_project::Project) into a [`Plan`] of the CLI's
//! types: the robot files and, per file, the targets (model, options, language, directory) to
//! build, in manifest order.

use std::ops::Range;
use std::path::{Path, PathBuf};

use clap::ValueEnum;

pub use robotc_project::{ManifestError, check_relative};

use crate::model::{AngleSumsArg, Emit, FrameRef, Model, TermArg};

/// One model of one robot in one language: what `robotc model --format` would write.
#[derive(Clone, Debug)]
pub struct Target {
    pub model: Model,
    pub frames: Option<String>,
    pub outputs: Option<String>,
    pub link: Option<FrameRef>,
    pub projection: Option<FrameRef>,
    pub via: Option<FrameRef>,
    pub remove_rows: Vec<usize>,
    pub remove_cols: Vec<usize>,
    pub without: Vec<TermArg>,
    /// The base inertial parameters (`--base`).
    pub base: bool,
    pub angle_sums: AngleSumsArg,
    /// The inverse geometric models: joints held known (`--known`).
    pub known: Vec<String>,
    /// The inverse geometric models: `s,n,a,P` to satisfy (`--satisfy`).
    pub satisfy: Option<String>,
    /// The symbolic general method: where it stops (`--stop`).
    pub stop: Option<String>,
    pub language: Emit,
    /// The directory template inside the output directory (`{language}`, `{robot}`, `{model}`).
    pub dir: String,
    /// Where the target was asked for, for errors found later (a model that does not apply).
    pub span: Range<usize>,
}

impl Target {
    /// The options, as a stable text for the content hash and the index key.
    pub fn options_key(&self) -> String {
        // `base`, `known`, `satisfy`, `stop` only when set: the keys (and hashes) of the other targets
        // stay as they were
        let mut base = if self.base { ";base=true".to_string() } else { String::new() };
        if !self.known.is_empty() {
            base.push_str(&format!(";known={:?}", self.known));
        }
        if let Some(satisfy) = &self.satisfy {
            base.push_str(&format!(";satisfy={satisfy:?}"));
        }
        if let Some(stop) = &self.stop {
            base.push_str(&format!(";stop={stop:?}"));
        }
        format!(
            "frames={:?};outputs={:?};link={};projection={};via={};remove-rows={:?};remove-cols={:?};\
             without={:?};angle-sums={:?}{base}",
            self.frames,
            self.outputs,
            frame_key(&self.link),
            frame_key(&self.projection),
            frame_key(&self.via),
            self.remove_rows,
            self.remove_cols,
            self.without,
            self.angle_sums,
        )
    }
}

/// The robots of one spec file and what to build of them.
#[derive(Debug)]
pub struct RobotFile {
    /// The file, relative to the manifest's directory (`/`-separated), as the header names it.
    pub relative: String,
    pub path: PathBuf,
    /// The robot of the file to build (none: every robot of the file).
    pub name: Option<String>,
    pub targets: Vec<Target>,
    /// The span of `file = …`.
    pub span: Range<usize>,
}

/// A checked manifest.
#[derive(Debug)]
pub struct Plan {
    /// The directory of the manifest: relative paths start there.
    pub root: PathBuf,
    /// The output directory (absolute): nothing is written outside it.
    pub output: PathBuf,
    pub robots: Vec<RobotFile>,
}

/// A name of one of robotc_project's lists as the CLI's value; the lists are the value names
/// (the tests below), so an error here is a bug.
fn value<T: ValueEnum>(name: &str, span: &Range<usize>) -> Result<T, ManifestError> {
    T::from_str(name, false).map_err(|e| robotc_project::err(span.clone(), format!("internal: `{name}`: {e}")))
}

/// A frame option as the options key writes it: `Some(6)` for a number, as before frames had
/// names (so the hashes of existing builds stay), `Some("tool")` for a name.
fn frame_key(frame: &Option<FrameRef>) -> String {
    match frame {
        None => "None".to_string(),
        Some(FrameRef::Number(j)) => format!("Some({j})"),
        Some(FrameRef::Name(name)) => format!("Some({name:?})"),
    }
}

/// The command line's frame for the manifest's.
fn frame_ref(frame: robotc_project::raw::Frame) -> FrameRef {
    match frame {
        robotc_project::raw::Frame::Number(j) => FrameRef::Number(j),
        robotc_project::raw::Frame::Name(name) => FrameRef::Name(name),
    }
}

fn target(t: robotc_project::Target) -> Result<Target, ManifestError> {
    let span = &t.span;
    Ok(Target {
        model: value(&t.model, span)?,
        without: t.without.iter().map(|w| value(w, span)).collect::<Result<_, _>>()?,
        base: t.base,
        angle_sums: match &t.angle_sums {
            Some(a) => value(a, span)?,
            None => AngleSumsArg::Contracted,
        },
        language: value(&t.language, span)?,
        frames: t.frames,
        outputs: t.outputs,
        link: t.link.map(frame_ref),
        projection: t.projection.map(frame_ref),
        via: t.via.map(frame_ref),
        remove_rows: t.remove_rows,
        remove_cols: t.remove_cols,
        known: t.known,
        satisfy: t.satisfy,
        stop: t.stop,
        dir: t.dir,
        span: t.span,
    })
}

/// Reads and checks the manifest `text` of the file at `path` ([`robotc_project::check`]).
pub fn parse(path: &Path, text: &str) -> Result<Plan, ManifestError> {
    let project = robotc_project::check(path, text, env!("CARGO_PKG_VERSION"))?;
    let robots = project
        .robots
        .into_iter()
        .map(|r| {
            Ok(RobotFile {
                relative: r.relative,
                path: r.path,
                name: r.name,
                targets: r.targets.into_iter().map(target).collect::<Result<_, _>>()?,
                span: r.span,
            })
        })
        .collect::<Result<_, ManifestError>>()?;
    Ok(Plan { root: project.root, output: project.output, robots })
}

/// The directory of a target: its template with the placeholders filled in.
/// A controller module's `{language}` is its language (`rust-controller` → `rust`).
pub fn fill_dir(template: &str, language: Emit, robot: &str, model: Model) -> String {
    let language = match language {
        Emit::RustController => Emit::Rust,
        Emit::RustControllerNoStd => Emit::RustNoStd,
        Emit::CController => Emit::C,
        Emit::PythonController => Emit::Python,
        other => other,
    };
    let language = language.to_possible_value().map(|p| p.get_name().to_string()).unwrap_or_default();
    template
        .replace("{language}", &language)
        .replace("{robot}", &robot.to_lowercase())
        .replace("{model}", model.extension())
}

/// robotc_project's name lists (models, languages, terms, angle-sums forms, controller kinds and
/// formats) are the `--model`, `--format`, `--without` and `--angle-sums` values of `robotc
/// model`: robotc_project cannot depend on the CLI's enums, so these tests keep them equal.
#[cfg(test)]
mod tests {
    use super::*;

    fn names<T: ValueEnum>() -> Vec<String> {
        T::value_variants().iter().map(name).collect()
    }

    fn name<T: ValueEnum>(v: &T) -> String {
        v.to_possible_value().map(|p| p.get_name().to_string()).unwrap_or_default()
    }

    #[test]
    fn numbered_frames_keep_their_options_key() {
        // the hashes of the projects built before frames had names do not change
        assert_eq!(frame_key(&Some(FrameRef::Number(6))), format!("{:?}", Some(6i64)));
        assert_eq!(frame_key(&None), format!("{:?}", None::<i64>));
        assert_eq!(frame_key(&Some(FrameRef::Name("tool".into()))), "Some(\"tool\")");
    }

    #[test]
    fn models_are_the_model_values() {
        assert_eq!(robotc_project::MODELS, names::<Model>());
        let laws: Vec<String> = Model::value_variants().iter().filter(|m| m.is_control_law()).map(name).collect();
        assert_eq!(robotc_project::CONTROL_LAWS, laws);
        for m in robotc_project::DEFAULT_MODELS {
            assert!(Model::from_str(m, false).is_ok(), "{m}");
        }
        // the models only `robotc eval` takes: the ones `crate::igm::generate` refuses
        for m in robotc_project::EVALUATION_ONLY {
            assert_eq!(Model::from_str(m, false), Ok(Model::Ragn), "{m}");
        }
        for (kind, model) in robotc_project::CONTROLLER_KINDS {
            let model = Model::from_str(model, false).unwrap_or_else(|e| panic!("{kind}: {e}"));
            assert!(model.is_control_law(), "{kind}");
        }
    }

    #[test]
    fn languages_are_the_format_values() {
        assert_eq!(robotc_project::LANGUAGES, names::<Emit>());
        for l in robotc_project::DEFAULT_LANGUAGES {
            assert!(Emit::from_str(l, false).is_ok(), "{l}");
        }
        for e in Emit::value_variants() {
            let project = robotc_project::controller_format(&name(e)).map(String::from);
            assert_eq!(project, e.controller().map(|c| name(&c)), "{}", name(e));
            assert_eq!(project.as_deref() == Some(name(e).as_str()), e.is_controller(), "{}", name(e));
        }
    }

    #[test]
    fn terms_and_angle_sums_are_their_values() {
        assert_eq!(robotc_project::TERMS, names::<TermArg>());
        assert_eq!(robotc_project::ANGLE_SUMS, names::<AngleSumsArg>());
    }
}
