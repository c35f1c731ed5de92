//! `robotc export urdf`: a robot as URDF (`robotc_urdf::export`), with the values of
//! `--values` for its symbols (docs/urdf.md, "Export").

use std::path::Path;
use std::process::ExitCode;

use robotc_ir::Robot;

use crate::report::Reporter;

/// Writes the URDF of `robot` (from `source`) to `output` or standard output; the warnings and
/// errors go to the reporter.
pub fn run(
    robot: &Robot,
    source: &Path,
    values: Option<&Path>,
    output: Option<&Path>,
    out: &Reporter,
) -> Result<ExitCode, String> {
    let given = match values {
        Some(path) => crate::model::read_values(path)?,
        None => Default::default(),
    };
    if let Some(path) = values {
        crate::values::warn_unknown(out, path, &given, &robot.name, &crate::values::robot_symbols(robot));
    }
    let options = robotc_urdf::ExportOptions {
        source: Some(source.display().to_string()),
        values_source: values.map(|p| p.display().to_string()),
    };
    match robotc_urdf::export(robot, &given, &options) {
        Ok(exported) => {
            for w in &exported.warnings {
                out.warning(&w.message, w.hint.as_deref());
            }
            crate::write_output(output, &exported.urdf)?;
            Ok(ExitCode::SUCCESS)
        }
        Err(errors) => {
            for e in &errors {
                out.error_with_hint(&format!("{}: {}", source.display(), e.message), e.hint.as_deref());
            }
            Ok(ExitCode::FAILURE)
        }
    }
}
