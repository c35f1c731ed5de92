//! Where `robotc build` writes (docs/build.md, "Incremental, atomic, deterministic"): the
//! directories of the targets, kept inside the output directory and the project root through
//! their symbolic links; atomic writes through temporary files; and the removal of the
//! temporary files an interrupted build (`kill -9`) left behind.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::manifest;

/// The environment variable that makes the writer fail after writing a temporary file (for the
/// tests of atomicity).
const FAIL_AFTER_TEMP: &str = "ROBOTC_TEST_FAIL_AFTER_TEMP";

/// The end of a temporary file's name: `.NAME.PID.robotc-tmp`.
const TEMP_SUFFIX: &str = ".robotc-tmp";

/// Where a platform cannot tell whether a process runs: how old a temporary file of another
/// process must be to count as left behind (a write holds its temporary file for the time of one
/// write and rename).
#[cfg(not(unix))]
const STALE_TEMP_AGE: std::time::Duration = std::time::Duration::from_secs(3600);

/// The temporary file of `name` for this process.
fn temp_name(name: &str) -> String {
    format!(".{name}.{}{TEMP_SUFFIX}", std::process::id())
}

/// The process id in a temporary file's name of robotc's naming (`.NAME.PID.robotc-tmp`, NAME
/// not empty), none for any other name.
fn temp_pid(file_name: &str) -> Option<u32> {
    let inner = file_name.strip_prefix('.')?.strip_suffix(TEMP_SUFFIX)?;
    let (name, pid) = inner.rsplit_once('.')?;
    if name.is_empty() || pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    pid.parse().ok().filter(|&p| p > 0 && p <= i32::MAX as u32)
}

/// Whether the process `pid` runs (signal 0 checks without sending; `EPERM`: it runs, as
/// another user).
#[cfg(unix)]
fn left_behind(_path: &Path, pid: u32) -> bool {
    // SAFETY: kill with signal 0 sends nothing; `pid` is positive, so it names one process.
    let status = unsafe { libc::kill(pid as libc::pid_t, 0) };
    status != 0 && std::io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH)
}

#[cfg(not(unix))]
fn left_behind(path: &Path, _pid: u32) -> bool {
    std::fs::symlink_metadata(path)
        .and_then(|m| m.modified())
        .is_ok_and(|t| t.elapsed().is_ok_and(|age| age > STALE_TEMP_AGE))
}

/// Removes the temporary files of robotc's naming in `dir` whose process is not running (never
/// this one's, never a file of another name, never a link or a directory); returns how many.
pub fn remove_stale_temps(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else { return 0 };
    let mut removed = 0;
    for entry in entries.flatten() {
        let Some(pid) = temp_pid(&entry.file_name().to_string_lossy()) else { continue };
        let path = entry.path();
        let regular = entry.file_type().is_ok_and(|t| t.is_file());
        if regular && pid != std::process::id() && left_behind(&path, pid) && std::fs::remove_file(&path).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// Writes `bytes` to `path` through a temporary file of the same directory and a rename (which
/// replaces `path` itself: it never writes through a link there).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temp = dir.join(temp_name(&name));
    // ours from a process of the same id, or planted: `create_new` refuses to follow a link
    if std::fs::symlink_metadata(&temp).is_ok() {
        std::fs::remove_file(&temp)?;
    }
    let result = (|| {
        let mut f = std::fs::OpenOptions::new().write(true).create_new(true).open(&temp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        if std::env::var_os(FAIL_AFTER_TEMP).is_some() {
            return Err(std::io::Error::other(format!("{FAIL_AFTER_TEMP} is set: failing before the rename")));
        }
        std::fs::rename(&temp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

/// The output directory, made (unless `check`) and resolved: where its targets' directories
/// must stay.
pub struct Output {
    pub path: PathBuf,
    root: PathBuf,
    check: bool,
}

impl Output {
    pub fn new(root: &Path, path: &Path, check: bool) -> Output {
        Output { path: path.to_path_buf(), root: root.to_path_buf(), check }
    }

    /// The directory `relative` inside the output directory, checked to stay inside it and
    /// the output directory inside the project root (symbolic links included, before and after
    /// they are made), and created unless `check`.
    pub fn dir(&self, relative: &str) -> Result<PathBuf, String> {
        manifest::check_relative(relative, "directory")?;
        let dir = self.path.join(relative);
        let output = || {
            let shown = self.path.display().to_string();
            robotc_project::check_inside(&self.root, "the project root", &self.path, "the output directory", &shown)
        };
        let inside = || {
            let shown = dir.display().to_string();
            robotc_project::check_inside(&self.path, "the output directory", &dir, "the directory", &shown)
        };
        output()?;
        if !self.check {
            std::fs::create_dir_all(&self.path).map_err(|e| format!("{}: {e}", self.path.display()))?;
            output()?;
        }
        if self.path.exists() {
            inside()?;
        }
        if !self.check {
            std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            inside()?;
        }
        Ok(dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_robotc_temporary_names_carry_a_process() {
        assert_eq!(temp_pid(&temp_name("RX90_fgm.h")), Some(std::process::id()));
        assert_eq!(temp_pid(".RX90_fgm.h.123.robotc-tmp"), Some(123));
        for other in [
            "RX90_fgm.h.123.robotc-tmp",
            ".RX90_fgm.h.robotc-tmp",
            "..123.robotc-tmp",
            ".a.12x.robotc-tmp",
            ".a.0.robotc-tmp",
            ".a.99999999999.robotc-tmp",
            ".a.123.robotc-tmp~",
            ".a.123.tmp",
        ] {
            assert_eq!(temp_pid(other), None, "{other}");
        }
    }
}
