//! Writing what a command produces: stdout (a closed pipe ends the command quietly),
//! files written atomically, and the checks of output paths before any work.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use skfacl_bench_harness::atomic::{AtomicWriteError, write_atomic};
use skfacl_bench_harness::reproduce;
use skfacl_pursuit_game::EpisodeMetrics;
use skfacl_pursuit_game::Trajectory;
use std::error::Error as StdError;
use std::fmt::Write as _;
use std::io::{ErrorKind, IsTerminal, Write as _};
use std::path::Path;

pub(crate) type Failure = Box<dyn StdError + Send + Sync>;

/// Standard output, or a pipe named as an output file, was closed by its reader
/// (`skfacl rules ... | head`): the command ends quietly with status 0.
#[derive(Debug)]
pub(crate) struct OutputClosed;

impl std::fmt::Display for OutputClosed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("output closed by its reader")
    }
}

impl StdError for OutputClosed {}

/// A failed write: [`OutputClosed`] for a broken pipe, otherwise a message naming
/// `target`.
pub(crate) fn write_failure(e: &std::io::Error, target: &str) -> Failure {
    if e.kind() == ErrorKind::BrokenPipe {
        Box::new(OutputClosed)
    } else {
        format!("cannot write to {target}: {e}").into()
    }
}

/// Writes `text` to standard output. Unlike `print!`, a closed pipe does not panic:
/// it ends the command quietly through [`OutputClosed`].
pub(crate) fn out(text: &str) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(|e| write_failure(&e, "standard output"))
}

pub(crate) fn progress_bar(total: u64, quiet: bool, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(total);
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    if let Ok(style) = ProgressStyle::with_template(
        "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} episodes (eta {eta})",
    ) {
        bar.set_style(style);
    }
    bar.set_message(what.to_owned());
    bar
}

/// Writes `simulate --trajectory`'s CSV of a greedy episode, if it was asked for.
pub(crate) fn write_trajectory(
    path: Option<&Path>,
    trajectory: &Trajectory,
) -> Result<(), Failure> {
    match path {
        Some(path) => write_text("--trajectory", path, &reproduce::trajectory_csv(trajectory)),
        None => Ok(()),
    }
}

/// Writes `text` to `path`, the value of `option`, and reports it on stderr.
pub(crate) fn write_text(option: &str, path: &Path, text: &str) -> Result<(), Failure> {
    write_bytes(option, path, text.as_bytes())
}

/// Writes `bytes` to `path`, the value of `option`, and reports it on stderr.
pub(crate) fn write_bytes(option: &str, path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    // A pipe, a terminal or a device (`--trajectory /dev/stdout`) is written in
    // place: an atomic replacement would rename a regular file over it (or fail to
    // create its temporary file in /dev).
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .and_then(|mut f| f.write_all(bytes))
            .map_err(|e| write_error(option, path, &e))?;
    } else {
        write_atomic(path, bytes).map_err(|e| write_error(option, path, &e))?;
    }
    wrote(path);
    Ok(())
}

/// A failed write of `path`, the value of `option`: [`OutputClosed`] for a broken
/// pipe, otherwise a message naming the option and the user's path with the
/// operating system's reason, never the atomic writer's temporary file.
pub(crate) fn write_error(option: &str, path: &Path, error: &(dyn StdError + 'static)) -> Failure {
    let mut cause = Some(error);
    while let Some(c) = cause {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            if io.kind() == ErrorKind::BrokenPipe {
                return Box::new(OutputClosed);
            }
            let reason = match AtomicWriteError::of(io).and_then(StdError::source) {
                Some(os) => os.to_string(),
                None => io.to_string(),
            };
            return format!("{option} {}: cannot write: {reason}", path.display()).into();
        }
        cause = c.source();
    }
    format!("{option} {}: cannot write: {error}", path.display()).into()
}

/// Reports a written file or folder on stderr (stdout stays the command's result).
pub(crate) fn wrote(path: &Path) {
    let _ = writeln!(std::io::stderr().lock(), "wrote {}", path.display());
}

/// A one-line warning on stderr: a flag that changes nothing, or a result that is
/// not what the flags may suggest.
pub(crate) fn warn(message: &str) {
    let _ = writeln!(std::io::stderr().lock(), "warning: {message}");
}

/// Checks, before any work, that the atomic writer can create `path`, the value of
/// `option`: its folder exists and is writable (probed with a file created and
/// removed at once). A pipe or device is written in place and not probed.
pub(crate) fn check_output_file(option: &str, path: &Path) -> Result<(), Failure> {
    let shown = path.display();
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => return Err(format!("{option} {shown}: is a folder").into()),
        Ok(m) if !m.is_file() => return Ok(()),
        _ => {}
    }
    if path.file_name().is_none() {
        return Err(format!("{option} {shown}: names no file").into());
    }
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    match std::fs::metadata(folder) {
        Ok(m) if m.is_dir() => probe_folder(option, path, folder),
        Ok(_) => Err(format!("{option} {shown}: {} is not a folder", folder.display()).into()),
        Err(e) if e.kind() == ErrorKind::NotFound => Err(format!(
            "{option} {shown}: the folder {} does not exist (create it first)",
            folder.display()
        )
        .into()),
        Err(e) => Err(format!("{option} {shown}: {}: {e}", folder.display()).into()),
    }
}

/// Checks, before any work, that the folder `dir`, the value of `option`, exists
/// and is writable, or can be created: its nearest existing ancestor is a writable
/// folder. Nothing is created here, so a refused command leaves nothing behind.
pub(crate) fn check_output_folder(option: &str, dir: &Path) -> Result<(), Failure> {
    for ancestor in dir.ancestors() {
        let ancestor = if ancestor.as_os_str().is_empty() {
            Path::new(".")
        } else {
            ancestor
        };
        match std::fs::metadata(ancestor) {
            Ok(m) if m.is_dir() => return probe_folder(option, dir, ancestor),
            Ok(_) => {
                return Err(format!(
                    "{option} {}: {} is a file, not a folder",
                    dir.display(),
                    ancestor.display()
                )
                .into());
            }
            Err(_) => {}
        }
    }
    Ok(())
}

/// Creates and removes a probe file in `folder` for the output `path` of `option`.
pub(crate) fn probe_folder(option: &str, path: &Path, folder: &Path) -> Result<(), Failure> {
    let probe = folder.join(format!(".skfacl-write-check-{}.tmp", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(file) => {
            drop(file);
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) if e.kind() == ErrorKind::AlreadyExists => Ok(()),
        Err(e) => Err(format!(
            "{option} {}: cannot write in {}: {e}",
            path.display(),
            folder.display()
        )
        .into()),
    }
}

pub(crate) fn metrics_text(m: &EpisodeMetrics) -> String {
    let mut text = String::new();
    for (i, p) in m.pursuers.iter().enumerate() {
        let capture = p
            .captured_at
            .map_or(String::new(), |t| format!(", captured at {t:.1} s"));
        let _ = writeln!(
            text,
            "P{i}: min distance {:.1} at t = {:.1} s (exact closest approach {:.1} at {:.2} s){capture}",
            p.min_distance, p.time_of_min, p.min_distance_exact, p.time_of_min_exact
        );
    }
    text
}
