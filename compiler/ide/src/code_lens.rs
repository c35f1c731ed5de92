//! Code lenses: over each robot's name, one lens per model of [`crate::models::MODEL_KINDS`]
//! marked `lens`, with its operation count and a command that generates it (the files
//! `robotc model` writes for the listing format and for C); then the inverse geometric
//! model's lens ([`crate::models::IGM`]): the method and its number of solutions, and the
//! command that generates it as `robotc model --model igm` does.
//!
//! A robot that the project manifest (`robotc.toml`) lists gets one lens instead, `build: N
//! targets (models → languages)`, whose command is `robotc build` of that manifest: the
//! manifest says what to generate and where, and the build keeps its invariants (headers,
//! hashes, atomic writes, incremental).

use std::ops::Range;
use std::path::{Path, PathBuf};

use robotc_codegen::Format;
use robotc_db::queries;
use robotc_syntax::ast::Item;

use crate::hover::{robot_ir, robot_loc};
use crate::live::{IgmLive, LensCount, TOO_LARGE, catch_generator, igm_live, lens_counts};
use crate::models::{IGM, IgmSummary, igm_files, method_title, model_kind};
use crate::{Analysis, Cancellable};
use robotc_models::inverse_geometric::Method;

/// The command of a code lens: generate a model of a robot.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GenerateCommand {
    /// The file that declares the robot.
    pub file: PathBuf,
    pub robot: String,
    /// A model id of [`crate::models::MODEL_KINDS`].
    pub model: String,
}

/// The command of a code lens: build the targets the manifest lists for a robot
/// (`robotc build --manifest MANIFEST`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BuildCommand {
    /// The project manifest, `robotc.toml`.
    pub manifest: PathBuf,
    /// The file that declares the robot.
    pub file: PathBuf,
    pub robot: String,
    /// The number of targets (model × language) of the robot.
    pub targets: usize,
}

/// What a code lens does when clicked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LensCommand {
    /// Generate one model of a robot (a robot the manifest does not list).
    Generate(GenerateCommand),
    /// Build a robot's targets through the manifest.
    Build(BuildCommand),
}

/// A code lens over a robot.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodeLens {
    pub range: Range<usize>,
    pub title: String,
    pub command: Option<LensCommand>,
}

/// `fgm, dyn → c, rust`: the distinct models, then the distinct languages, in manifest order.
fn targets_summary(targets: &[robotc_project::TargetName]) -> String {
    let mut models: Vec<&str> = Vec::new();
    let mut languages: Vec<&str> = Vec::new();
    for t in targets {
        if !models.contains(&t.model.as_str()) {
            models.push(&t.model);
        }
        if !languages.contains(&t.language.as_str()) {
            languages.push(&t.language);
        }
    }
    format!("{} → {}", models.join(", "), languages.join(", "))
}

impl Analysis {
    /// The code lenses of the file.
    pub fn code_lenses(&self, path: &Path) -> Cancellable<Vec<CodeLens>> {
        let Some(file) = self.file(path) else { return Ok(Vec::new()) };
        let robots: Vec<(Range<usize>, String)> = self.with_db(|db| {
            let items = &queries::parse_file(db, file).file.items;
            let index = queries::robot_items(db, file);
            queries::file_robots(db, file)
                .iter()
                .filter_map(|name| match items.get(*index.get(name)?) {
                    Some(Item::Robot(r)) => Some((r.name.span.clone(), name.clone())),
                    _ => None,
                })
                .collect()
        })?;
        let file_path = self.path(file);
        let project = self.manifest.as_ref().and_then(|m| m.checked().as_ref().ok().map(|p| (m.path.clone(), p)));
        let mut lenses = Vec::new();
        for (range, name) in robots {
            if let Some((manifest, project)) = &project {
                let targets = project.targets_of(&file_path, &name);
                if !targets.is_empty() {
                    let n = targets.len();
                    lenses.push(CodeLens {
                        range: range.clone(),
                        title: format!(
                            "build: {n} target{} ({})",
                            if n == 1 { "" } else { "s" },
                            targets_summary(&targets)
                        ),
                        command: Some(LensCommand::Build(BuildCommand {
                            manifest: manifest.clone(),
                            file: file_path.clone(),
                            robot: name.clone(),
                            targets: n,
                        })),
                    });
                    continue;
                }
            }
            // built (or reused) per robot, under the live budget
            let limit = self.live_budget;
            let counts = self.with_db(|db| {
                robot_loc(db, file, &name).map(|loc| lens_counts(db, loc, limit).clone()).unwrap_or_default()
            })?;
            for (id, count) in counts {
                let Some(kind) = model_kind(id) else { continue };
                let (title, command) = match count {
                    LensCount::Ops { mul, add } => (
                        format!("{}: {mul} mult, {add} add · generate", kind.title),
                        Some(LensCommand::Generate(GenerateCommand {
                            file: file_path.clone(),
                            robot: name.clone(),
                            model: kind.id.to_string(),
                        })),
                    ),
                    // the command line builds it: no command that would build it here
                    LensCount::TooLarge => (format!("{}: {TOO_LARGE} (use `robotc model`)", kind.title), None),
                };
                lenses.push(CodeLens { range: range.clone(), title, command });
            }
            let igm = self.with_db(|db| robot_loc(db, file, &name).and_then(|loc| igm_live(db, loc, limit).clone()))?;
            let command = GenerateCommand { file: file_path.clone(), robot: name.clone(), model: IGM.id.to_string() };
            if let Some(lens) = igm_lens(range, igm, command) {
                lenses.push(lens);
            }
        }
        Ok(lenses)
    }

    /// Runs a code lens command: the generated files `(file name, text)`, for the client to
    /// write into its output directory.
    pub fn generate(&self, command: &GenerateCommand) -> Cancellable<Result<Vec<(String, String)>, String>> {
        let igm = command.model == IGM.id;
        let kind = model_kind(&command.model);
        if kind.is_none() && !igm {
            return Ok(Err(format!("unknown model `{}`", command.model)));
        }
        let Some(file) = self.file(&command.file) else {
            return Ok(Err(format!("{}: unknown file", command.file.display())));
        };
        let name = command.robot.clone();
        let found = self.with_db(move |db| robot_ir(db, file, &name))?;
        let Some((robot, valid)) = found else {
            return Ok(Err(format!("no robot `{}` in {}", command.robot, command.file.display())));
        };
        if !valid {
            return Ok(Err(format!("robot `{}` does not lower: fix its frame errors first", command.robot)));
        }
        // the command builds in full, as `robotc model` does
        let Some(kind) = kind else {
            let built = self.with_db(|_| catch_generator(|| igm_files(&robot)))?;
            return Ok(built.unwrap_or_else(|| Err(format!("the {} failed on robot `{}`", IGM.title, command.robot))));
        };
        let built = self.with_db(|_| catch_generator(|| (kind.build)(&robot)))?;
        let Some(Some(listing)) = built else {
            return Ok(Err(format!("the {} does not apply to robot `{}`", kind.title, command.robot)));
        };
        let formats = [Format::Listing, Format::C];
        Ok(Ok(robotc_generate::listing::files(&robot, kind.id, &listing, &formats)))
    }
}

/// The inverse geometric model's lens: the method and the number of solutions in general, and
/// the command that generates it ([`crate::models::igm_files`]); none for a robot no method
/// solves (its hover says why).
fn igm_lens(range: Range<usize>, igm: Option<IgmLive>, command: GenerateCommand) -> Option<CodeLens> {
    let what = match igm? {
        IgmLive::Summary(IgmSummary::ClosedForm { method, solutions }) => {
            let s = if solutions == 1 { "" } else { "s" };
            format!("{}, {solutions} solution{s}", method_title(method))
        }
        IgmLive::Summary(IgmSummary::General) => method_title(Method::General).to_string(),
        IgmLive::Summary(IgmSummary::Refused(_)) | IgmLive::Failed => return None,
        // the command line builds it: no command that would build it here
        IgmLive::TooLarge => {
            let title = format!("{}: {TOO_LARGE} (use `robotc model --model {}`)", IGM.title, IGM.id);
            return Some(CodeLens { range, title, command: None });
        }
    };
    let title = format!("{}: {what} · generate", IGM.title);
    Some(CodeLens { range, title, command: Some(LensCommand::Generate(command)) })
}
