//! `robotc`: the command-line driver.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
mod base;
mod build;
mod identify;
mod init;
mod loads;
mod manifest;
mod model;

use robotc::render;
use robotc_db::{RobotLoc, RootDatabase, SourceFile, Workspace, queries};
use robotc_ir::Robot;
use robotc_models::geometric::FrameId;
use robotc_syntax::Severity;

#[derive(Parser)]
#[command(name = "robotc", version, about = "Robot descriptions in, verified models out")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum Format {
    Text,
    Json,
}

#[derive(Subcommand)]
enum Command {
    /// Check robot descriptions: syntax, names, units and frame errors.
    Check {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Colour the output (default: when writing to a terminal).
        #[arg(long)]
        color: Option<bool>,
    },
    /// Print a robot's parameter tables as the SYMORO+ guide prints them.
    Table {
        file: PathBuf,
        #[arg(long)]
        robot: Option<String>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Translate a SYMORO+ or OpenSYMORO robot file (`.par`) to `.symo`.
    Import {
        #[command(subcommand)]
        from: ImportFrom,
    },
    /// Write a robot as a SYMORO+ robot file (`.par`).
    Export {
        #[command(subcommand)]
        to: ExportTo,
    },
    /// Generate a model of a robot (guide chapter 5 names: trm, fgm, mpi) in a language.
    Model {
        #[command(flatten)]
        model: ModelArgs,
        #[arg(long, value_enum, default_value_t = model::Emit::Listing)]
        format: model::Emit,
        /// A directory to write the files into (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Evaluate a model numerically: values from a flat JSON object, outputs as a flat JSON object.
    Eval {
        #[command(flatten)]
        model: ModelArgs,
        /// `{"t1": 0.1, "t2": …}`: symbol names as in the spec.
        #[arg(long)]
        values: PathBuf,
    },
    /// Format files in the canonical style (comments are kept).
    Fmt {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Do not write: exit 1 if a file is not formatted.
        #[arg(long)]
        check: bool,
    },
    /// Identify the dynamic parameters from measurements (guide 3.6.3, 5.8.3, 5.8.4): a CSV of
    /// t, q, q̇, q̈ (or q only with `--model fdi`) and GAMj; weighted least squares on the
    /// identifiable parameters (docs/models/identification.md).
    Identify {
        file: PathBuf,
        #[arg(long)]
        robot: Option<String>,
        /// The CSV: header `t,<q names>,<q̇ names>,<q̈ names>,GAM<j>…` (description's names).
        #[arg(long)]
        data: PathBuf,
        #[arg(long, value_enum, default_value_t = identify::IdModel::Dim)]
        model: identify::IdModel,
        /// Start from the base parameters (`robotc base`) instead of the standard ones.
        #[arg(long)]
        base: bool,
        /// `{"G3": -9.81, …}`: values of constants the description leaves symbolic (gravity is
        /// the acceleration of gravity in frame 0: -9.81 along z0 pointing up).
        #[arg(long)]
        values: Option<PathBuf>,
        /// Terms not to identify: `friction`, `rotor-inertia`.
        #[arg(long, value_enum, value_delimiter = ',')]
        without: Vec<model::TermArg>,
        /// `fdi`: the filter's a, in rad/s (F(s) = a²/(s+a)²).
        #[arg(long, default_value_t = 30.0)]
        cutoff: f64,
        /// Warn that the data do not excite the parameters when the condition number of the
        /// weighted observation matrix (SI units) is above this.
        #[arg(long, default_value_t = identify::DEFAULT_MAX_CONDITION)]
        max_condition: f64,
        /// Exit with code 1 when there is a warning (poor excitation, physically inconsistent
        /// estimates); the report is still printed.
        #[arg(long)]
        strict: bool,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// The base inertial parameters (guide 3.5.2, 4.5, 5.8.1): symbolic, checked numerically
    /// with `--numeric` (appendix 3).
    Base {
        file: PathBuf,
        #[arg(long)]
        robot: Option<String>,
        /// Also run the numerical method and report what the symbolic rules left.
        #[arg(long)]
        numeric: bool,
        /// `{"D3": 0.45, …}`: values of constants the description leaves symbolic (the
        /// numerical method needs the geometry and gravity numeric).
        #[arg(long)]
        values: Option<PathBuf>,
        /// Write the regrouping relations (SYMORO+'s `*.regp`).
        #[arg(long)]
        regp: Option<PathBuf>,
        /// Write the robot with its base parameters as `.symo` (SYMORO+'s `*base.par`).
        #[arg(long)]
        symo: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// The load decomposition along a trajectory (docs/models/loads.md): total, resultant and
    /// partial torques on the motor shafts, energies, and plots.
    Loads(LoadsArgs),
    /// Run the language server on standard input and output.
    Lsp,
    /// Generate every model `robotc.toml` asks for (docs/build.md): deterministic,
    /// incremental, atomic; files robotc did not write are left alone.
    Build {
        /// The manifest (default: `robotc.toml` here or in a parent directory).
        #[arg(long)]
        manifest: Option<PathBuf>,
        /// Write nothing: exit 1, listing them, if generated files are stale or missing.
        #[arg(long)]
        check: bool,
        /// No progress bar, no summary table (errors and out-of-date files are still printed).
        #[arg(long, short)]
        quiet: bool,
    },
    /// Write a starter project: a `robotc.toml`, one example robot, a README line.
    Init {
        /// The project directory (default: the current one).
        #[arg(default_value = ".")]
        dir: PathBuf,
    },
}

/// `robotc loads FILE (--trajectory T.csv | --waypoints W.csv) [--values V.json] [--out DIR]`.
#[derive(clap::Args)]
struct LoadsArgs {
    file: PathBuf,
    #[arg(long)]
    robot: Option<String>,
    /// A CSV `t,<q…>,<qp…>,<qdp…>` with the robot's joint symbols (t1, QP1, QDP1, …).
    #[arg(long, conflicts_with = "waypoints", required_unless_present = "waypoints")]
    trajectory: Option<PathBuf>,
    /// A CSV `duration,accel,decel,<q…>`: via points joined by trapezoidal velocity profiles.
    #[arg(long)]
    waypoints: Option<PathBuf>,
    /// The sampling step of `--waypoints`, in seconds.
    #[arg(long, default_value_t = 0.005)]
    dt: f64,
    /// `{"M2": 10.5, …}`: values of the parameters the description leaves symbolic.
    #[arg(long)]
    values: Option<PathBuf>,
    /// The directory to write into.
    #[arg(long, default_value = "loads")]
    out: PathBuf,
    #[arg(long, value_enum, default_value_t = loads::DataFormat::Csv)]
    format: loads::DataFormat,
    /// Also draw the SVG plots (loads.svg, loads-gravity.svg, loads-coriolis.svg, loads-inertial.svg).
    #[arg(long)]
    plot: bool,
    /// `friction`, `rotor-inertia`, `wrench`: terms left out.
    #[arg(long, value_enum, value_delimiter = ',')]
    without: Vec<model::TermArg>,
}

/// Which model of which robot: shared by `model` and `eval`.
#[derive(clap::Args)]
struct ModelArgs {
    file: PathBuf,
    #[arg(long)]
    robot: Option<String>,
    #[arg(long, value_enum)]
    model: model::Model,
    /// Frame pairs `i:j,…` (-1 is the world frame through Z). Default: 0:n.
    #[arg(long)]
    frames: Option<String>,
    /// Outputs to keep, by name or prefix: `T0T6*`, `T0T614,T0T624`, `*` (default).
    #[arg(long)]
    outputs: Option<String>,
    /// Jacobian models: the link r whose Jacobian is taken (default: the last frame of the tree).
    #[arg(long)]
    link: Option<FrameId>,
    /// Jacobian models: the frame i the Jacobian is projected in (default 0).
    #[arg(long)]
    projection: Option<FrameId>,
    /// Jacobian models: the intermediate frame j (default: the projection frame).
    #[arg(long)]
    via: Option<FrameId>,
    /// `det`, `inv`: 1-based rows of the Jacobian to remove (`4,5,6`: the position part).
    #[arg(long, value_delimiter = ',')]
    remove_rows: Vec<usize>,
    /// `det`, `inv`: 1-based columns to remove.
    #[arg(long, value_delimiter = ',')]
    remove_cols: Vec<usize>,
    /// Sines and cosines of sums of angles across parallel axes: `contracted` (C23 =
    /// cos(t2 + t3), the guide's customized form) or `expanded` (C2·C3 − S2·S3).
    #[arg(long, value_enum, default_value_t = model::AngleSumsArg::Contracted)]
    angle_sums: model::AngleSumsArg,
    /// Dynamic models: optional terms of the dynamic table to leave out (taken as 0):
    /// `friction`, `rotor-inertia`, `wrench`.
    #[arg(long, value_enum, value_delimiter = ',')]
    without: Vec<model::TermArg>,
    /// Dynamic models: use the base inertial parameters (`robotc base`) in place of the
    /// standard ones: same torques, fewer operations.
    #[arg(long)]
    base: bool,
}

#[derive(Subcommand)]
enum ImportFrom {
    /// A `.par` file (SYMORO+ native or OpenSYMORO), UTF-8 or Latin-1.
    Par {
        file: PathBuf,
        /// The `.symo` file to write (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum ExportTo {
    /// A SYMORO+ `.par` file.
    Par {
        file: PathBuf,
        #[arg(long)]
        robot: Option<String>,
        /// The `.par` file to write (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    // `robotc model … | head` closes standard output early: end quietly, as Unix tools do,
    // instead of panicking on the failed write
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Check { files, format, color } => {
            check(&files, format, color.unwrap_or_else(|| std::io::stderr().is_terminal()))
        }
        Command::Table { file, robot, format } => table(&file, robot.as_deref(), format),
        Command::Fmt { files, check } => fmt(&files, check),
        Command::Base { file, robot, numeric, values, regp, symo, format } => {
            let options = base::Options {
                numeric,
                values: values.as_deref(),
                regp: regp.as_deref(),
                symo: symo.as_deref(),
                json: format == Format::Json,
            };
            load(&file).and_then(|(ws, source)| {
                checked_ir(&ws.db, source, &file, robot.as_deref()).and_then(|ir| base::run(ir, &options))
            })
        }
        Command::Loads(args) => loads_command(&args),
        Command::Identify {
            file,
            robot,
            data,
            model,
            base,
            values,
            without,
            cutoff,
            max_condition,
            strict,
            format,
        } => {
            let options = identify::Options {
                data: &data,
                model,
                base,
                values: values.as_deref(),
                terms: robotc_models::dynamic::Terms { wrench: false, ..model::terms_without(&without) },
                cutoff,
                json: format == Format::Json,
                max_condition,
                strict,
            };
            load(&file).and_then(|(ws, source)| {
                checked_ir(&ws.db, source, &file, robot.as_deref()).and_then(|ir| identify::run(ir, &options))
            })
        }
        Command::Lsp => {
            robotc_lsp::run_stdio();
            Ok(ExitCode::SUCCESS)
        }
        Command::Model { model, format, output } => generate(&model, format, output.as_deref()),
        Command::Eval { model, values } => eval(&model, &values),
        Command::Build { manifest, check, quiet } => build::run(&build::Options { manifest, check, quiet }),
        Command::Init { dir } => init::run(&dir),
        Command::Import { from: ImportFrom::Par { file, output } } => import_par(&file, output.as_deref()),
        Command::Export { to: ExportTo::Par { file, robot, output } } => {
            export_par(&file, robot.as_deref(), output.as_deref())
        }
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

fn load(path: &Path) -> Result<(Workspace, SourceFile), String> {
    let mut ws = Workspace::for_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let file = ws.load(path, &path.display().to_string()).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((ws, file))
}

fn check(files: &[PathBuf], format: Format, color: bool) -> Result<ExitCode, String> {
    let mut errors = 0;
    let mut warnings = 0;
    let mut json = Vec::new();
    for path in files {
        let (ws, _) = load(path)?;
        for file in ws.files().collect::<Vec<_>>() {
            let db: &RootDatabase = &ws.db;
            let text = file.text(db);
            let display = file.path(db);
            for d in queries::file_diagnostics(db, file) {
                match d.severity {
                    Severity::Error => errors += 1,
                    Severity::Warning => warnings += 1,
                    Severity::Hint => {}
                }
                match format {
                    Format::Text => eprint!("{}", render::report(display, text, d, color)),
                    Format::Json => json.push(render::json(display, text, d)),
                }
            }
        }
    }
    if format == Format::Json {
        println!("{}", serde_json::to_string_pretty(&json).expect("serializable"));
    } else if errors + warnings > 0 {
        eprintln!("{errors} error(s), {warnings} warning(s)");
    }
    Ok(if errors > 0 { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

/// The robot of a file to act on: the one named, or the only one.
fn select_robot<'db>(
    db: &'db RootDatabase,
    file: SourceFile,
    path: &Path,
    robot: Option<&str>,
) -> Result<RobotLoc<'db>, String> {
    let robots = queries::robots(db, file);
    let names = || robots.iter().map(|l| l.name(db).as_str()).collect::<Vec<_>>().join(", ");
    match robot {
        Some(name) => robots
            .iter()
            .find(|l| l.name(db) == name)
            .copied()
            .ok_or_else(|| format!("no robot `{name}` in {} (robots: {})", path.display(), names())),
        None => match robots.as_slice() {
            [one] => Ok(*one),
            [] => Err(format!("{} declares no robot", path.display())),
            _ => Err(format!("{} declares several robots: choose one with --robot ({})", path.display(), names())),
        },
    }
}

/// The IR of a robot that checks without errors; the errors are printed otherwise.
fn checked_ir<'db>(
    db: &'db RootDatabase,
    file: SourceFile,
    path: &Path,
    robot: Option<&str>,
) -> Result<&'db Robot, String> {
    let loc = select_robot(db, file, path, robot)?;
    let errors: Vec<_> = queries::file_diagnostics(db, file).iter().filter(|d| d.severity == Severity::Error).collect();
    if !errors.is_empty() {
        for d in &errors {
            eprint!("{}", render::report(file.path(db), file.text(db), d, std::io::stderr().is_terminal()));
        }
        return Err(format!("{} has errors: fix them first", path.display()));
    }
    queries::robot_ir(db, loc).as_ref().ok_or_else(|| "the robot could not be lowered".to_string())
}

fn table(path: &Path, robot: Option<&str>, format: Format) -> Result<ExitCode, String> {
    let (ws, file) = load(path)?;
    let ir = checked_ir(&ws.db, file, path, robot)?;
    match format {
        Format::Text => print!("{}", robotc_ir::table::render_text(ir)),
        Format::Json => {
            println!("{}", serde_json::to_string_pretty(&robotc_ir::table::render_json(ir)).expect("serializable"))
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn write_output(output: Option<&Path>, text: &str) -> Result<(), String> {
    match output {
        Some(path) => std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display())),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

fn import_par(path: &Path, output: Option<&Path>) -> Result<ExitCode, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    match robotc_par::read_par(&bytes) {
        Ok(robot) => {
            write_output(output, &robotc_par::to_symo(&robot))?;
            Ok(ExitCode::SUCCESS)
        }
        Err(errors) => {
            for e in &errors {
                eprintln!("{}:{}: error: {}", path.display(), e.line, e.message);
                if let Some(hint) = &e.hint {
                    eprintln!("  help: {hint}");
                }
            }
            eprintln!("{} error(s)", errors.len());
            Ok(ExitCode::FAILURE)
        }
    }
}

fn export_par(path: &Path, robot: Option<&str>, output: Option<&Path>) -> Result<ExitCode, String> {
    let (ws, file) = load(path)?;
    let ir = checked_ir(&ws.db, file, path, robot)?;
    let mut text = robotc_par::write_par(&robotc_par::from_robot(ir));
    let values: Vec<String> =
        ir.params.iter().filter_map(|p| Some(format!("{} = {}", p.name, p.value.as_ref()?.guide()))).collect();
    if !values.is_empty() {
        text.push_str(&format!("(* Parameter values (SI): {} *)\n", values.join(", ")));
    }
    // a .par has no column for the transmission ratios of the load decomposition
    let ratios: Vec<String> = ir
        .links
        .iter()
        .filter(|l| l.gr != robotc_ir::Expr::one())
        .map(|l| format!("{} = {}", l.name, l.gr.guide()))
        .collect();
    if !ratios.is_empty() {
        text.push_str(&format!("(* Gear ratios GR (not a SYMORO+ column): {} *)\n", ratios.join(", ")));
    }
    write_output(output, &text)?;
    Ok(ExitCode::SUCCESS)
}

/// Loads, checks and lowers the robot, builds the model, and hands both to `then`.
fn with_model<T>(
    args: &ModelArgs,
    then: impl FnOnce(&Robot, &robotc_models::ModelListing) -> Result<T, String>,
) -> Result<T, String> {
    let (ws, file) = load(&args.file)?;
    let ir = checked_ir(&ws.db, file, &args.file, args.robot.as_deref())?;
    let options = robotc_models::ModelOptions { angle_sums: args.angle_sums.into() };
    let request = model::Request {
        frames: args.frames.as_deref(),
        outputs: args.outputs.as_deref(),
        link: args.link,
        projection: args.projection,
        via: args.via,
        remove_rows: args.remove_rows.clone(),
        remove_cols: args.remove_cols.clone(),
        terms: model::terms_without(&args.without),
        base: args.base,
    };
    let listing = model::build(ir, args.model, &request, &options)?;
    if let Some(note) = model::note(ir, args.model, &request, &options) {
        eprintln!("note: {note}");
    }
    then(ir, &listing)
}

fn generate(args: &ModelArgs, format: model::Emit, output: Option<&Path>) -> Result<ExitCode, String> {
    model::check_format(args.model, format)?;
    let files = with_model(args, |ir, listing| Ok(model::emit(ir, args.model, listing, format)))?;
    match output {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            for (name, text) in &files {
                let target = dir.join(name);
                std::fs::write(&target, text).map_err(|e| format!("{}: {e}", target.display()))?;
                eprintln!("wrote {}", target.display());
            }
        }
        None => {
            for (_, text) in &files {
                print!("{text}");
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn loads_command(args: &LoadsArgs) -> Result<ExitCode, String> {
    let (ws, file) = load(&args.file)?;
    let ir = checked_ir(&ws.db, file, &args.file, args.robot.as_deref())?;
    let options = loads::Options {
        trajectory: args.trajectory.as_deref(),
        waypoints: args.waypoints.as_deref(),
        values: args.values.as_deref(),
        out: &args.out,
        format: args.format,
        plot: args.plot,
        dt: args.dt,
        terms: model::terms_without(&args.without),
    };
    print!("{}", loads::run(ir, &options)?);
    Ok(ExitCode::SUCCESS)
}

fn eval(args: &ModelArgs, values: &Path) -> Result<ExitCode, String> {
    let result = with_model(args, |_, listing| model::evaluate(listing, values))?;
    println!("{}", serde_json::to_string_pretty(&result).expect("serializable"));
    Ok(ExitCode::SUCCESS)
}

fn fmt(files: &[PathBuf], check: bool) -> Result<ExitCode, String> {
    let mut unformatted = false;
    for path in files {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let Some(formatted) = robotc_syntax::fmt::format(&text) else {
            return Err(format!("{} has syntax errors: run `robotc check` first", path.display()));
        };
        if formatted != text {
            unformatted = true;
            if check {
                println!("{} is not formatted", path.display());
            } else {
                std::fs::write(path, formatted).map_err(|e| format!("{}: {e}", path.display()))?;
            }
        }
    }
    Ok(if check && unformatted { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}
