//! Durable atomic file replacement, the one writer behind every file the SK-FACL
//! reproduction produces (policies, result tables, summaries, figures).
//!
//! The lowest crate of the workspace next to `skfacl-fuzzy` and
//! `skfacl-apollonius`: it depends on no internal crate, so the figure library
//! (`skfacl-plot`) and the learners (`skfacl-facl`, `sk-facl`) share it without
//! depending on each other; `skfacl-bench-harness` re-exports it as its `atomic`
//! module.
//!
//! [`write_atomic`] and [`write_atomic_with`] (or [`AtomicWrite`] for a file mode
//! other than [`DEFAULT_MODE`]) replace a file in five steps:
//! 1. create a temporary file in the target's own folder (hidden, unique, keeping
//!    the target's extension);
//! 2. fill it, set its mode (Unix; `0o644` unless asked otherwise) and fsync it;
//! 3. rename it over the target, which is atomic within one folder: a reader sees
//!    the old file or the complete new one, never a prefix;
//! 4. fsync the folder (Unix), so the rename itself survives a power loss;
//! 5. on any error before the rename, remove the temporary file.
//!
//! Errors are [`std::io::Error`]s of the failing operation's kind, carrying an
//! [`AtomicWriteError`] that names the [`WriteStep`] and the file or folder involved.
//!
//! ```
//! # fn main() -> std::io::Result<()> {
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("summary.json");
//! skfacl_io::write_atomic(&path, b"{\"ok\": true}")?;
//! skfacl_io::write_atomic(&path, b"{\"ok\": false}")?;
//! assert_eq!(std::fs::read(&path)?, b"{\"ok\": false}");
//! // Only the target is left in the folder.
//! assert_eq!(std::fs::read_dir(dir.path())?.count(), 1);
//!
//! // A missing folder fails at the first step, naming it.
//! let error = skfacl_io::write_atomic(dir.path().join("missing/x.csv"), b"a,b").unwrap_err();
//! assert_eq!(error.kind(), std::io::ErrorKind::NotFound);
//! let step = skfacl_io::AtomicWriteError::of(&error).map(|e| e.step());
//! assert_eq!(step, Some(skfacl_io::WriteStep::CreateTemporary));
//! # Ok(())
//! # }
//! ```

use std::ffi::OsString;
use std::fmt;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

/// The mode of a written file on Unix unless [`AtomicWrite::mode`] says otherwise:
/// owner read-write, everyone else read-only (the temporary file starts as `0o600`).
pub const DEFAULT_MODE: u32 = 0o644;

/// Writes `bytes` to `path` atomically and durably, with mode [`DEFAULT_MODE`].
/// Creates the file or replaces it; the folder must exist.
///
/// # Errors
/// `InvalidInput` if `path` names no file (`""`, `"/"`, `".."`); otherwise the
/// failing step's error, carrying an [`AtomicWriteError`]. The temporary file never
/// survives an error; only a failed [`WriteStep::SyncFolder`] comes after the target was
/// replaced.
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<()> {
    AtomicWrite::new().write(path, bytes)
}

/// Like [`write_atomic`], but `write` produces the file itself: it receives the
/// path of the (existing, empty) temporary file and must fill it, by path. The
/// temporary name keeps `path`'s extension (`.fig.png.<random>.tmp.png`), so
/// encoders that pick the format from the extension work.
///
/// # Errors
/// Whatever `write` returns, unchanged; otherwise as [`write_atomic`].
pub fn write_atomic_with<F>(path: impl AsRef<Path>, write: F) -> io::Result<()>
where
    F: FnOnce(&Path) -> io::Result<()>,
{
    AtomicWrite::new().write_with(path, write)
}

/// An atomic write with options; [`write_atomic`] is `AtomicWrite::new().write`.
///
/// ```
/// # fn main() -> std::io::Result<()> {
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("secret.json");
/// skfacl_io::AtomicWrite::new().mode(0o600).write(&path, b"{}")?;
/// # #[cfg(unix)]
/// # {
/// use std::os::unix::fs::PermissionsExt;
/// assert_eq!(std::fs::metadata(&path)?.permissions().mode() & 0o777, 0o600);
/// # }
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AtomicWrite {
    mode: u32,
}

impl Default for AtomicWrite {
    fn default() -> Self {
        Self::new()
    }
}

impl AtomicWrite {
    /// Mode [`DEFAULT_MODE`].
    #[must_use]
    pub const fn new() -> Self {
        Self { mode: DEFAULT_MODE }
    }

    /// The permission bits of the written file on Unix (the umask does not apply);
    /// ignored on other platforms.
    #[must_use]
    pub const fn mode(self, mode: u32) -> Self {
        Self { mode }
    }

    /// [`write_atomic`] with these options.
    ///
    /// # Errors
    /// As [`write_atomic`].
    pub fn write(&self, path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<()> {
        let target = Target::new(path.as_ref())?;
        let mut temp = target.temporary()?;
        let temp_name = temp.path().to_owned();
        let fail = |step, source| target.fail(step, temp_name.clone(), source);
        temp.write_all(bytes)
            .and_then(|()| temp.flush())
            .map_err(|e| fail(WriteStep::Write, e))?;
        set_mode(temp.as_file(), self.mode).map_err(|e| fail(WriteStep::SetPermissions, e))?;
        temp.as_file()
            .sync_all()
            .map_err(|e| fail(WriteStep::SyncFile, e))?;
        target.persist(temp)
    }

    /// [`write_atomic_with`] with these options.
    ///
    /// # Errors
    /// As [`write_atomic_with`].
    pub fn write_with<F>(&self, path: impl AsRef<Path>, write: F) -> io::Result<()>
    where
        F: FnOnce(&Path) -> io::Result<()>,
    {
        let target = Target::new(path.as_ref())?;
        let temp = target.temporary()?;
        let temp_name = temp.path().to_owned();
        let fail = |step, source| target.fail(step, temp_name.clone(), source);
        write(&temp_name)?;
        // The writer worked by path and may have replaced the file: reopen it
        // rather than trusting our handle.
        let file = OpenOptions::new()
            .write(true)
            .open(&temp_name)
            .map_err(|e| fail(WriteStep::SyncFile, e))?;
        set_mode(&file, self.mode).map_err(|e| fail(WriteStep::SetPermissions, e))?;
        file.sync_all().map_err(|e| fail(WriteStep::SyncFile, e))?;
        drop(file);
        target.persist(temp)
    }
}

/// The step of an atomic write that failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum WriteStep {
    /// Creating the temporary file in the target's folder (a missing or read-only
    /// folder fails here).
    CreateTemporary,
    /// Writing the bytes into the temporary file.
    Write,
    /// Setting the temporary file's mode (Unix).
    SetPermissions,
    /// Flushing the temporary file to disk (`fsync`).
    SyncFile,
    /// Renaming the temporary file over the target.
    Rename,
    /// Flushing the folder to disk after the rename (Unix). The target has
    /// already been replaced when this fails; only its durability is in doubt.
    SyncFolder,
}

impl WriteStep {
    fn describe(self) -> &'static str {
        match self {
            WriteStep::CreateTemporary => "cannot create a temporary file in",
            WriteStep::Write => "cannot write",
            WriteStep::SetPermissions => "cannot set the mode of",
            WriteStep::SyncFile => "cannot sync to disk",
            WriteStep::Rename => "cannot rename over the target",
            WriteStep::SyncFolder => "replaced the target but cannot sync its folder",
        }
    }
}

/// What failed in an atomic write: the [`WriteStep`], the file or folder it acted on,
/// the target, and the operating system's error (its [`source`](std::error::Error::source)).
/// Returned inside an [`io::Error`] of the same kind; [`AtomicWriteError::of`] gets
/// it back.
#[derive(Debug)]
pub struct AtomicWriteError {
    step: WriteStep,
    path: PathBuf,
    target: PathBuf,
    source: io::Error,
}

impl AtomicWriteError {
    /// The step that failed.
    #[must_use]
    pub fn step(&self) -> WriteStep {
        self.step
    }

    /// The file or folder the failing step acted on: the folder for
    /// [`WriteStep::CreateTemporary`] and [`WriteStep::SyncFolder`], else the temporary file.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The file that was to be written.
    #[must_use]
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The [`AtomicWriteError`] inside `error`, if it came from this crate's
    /// steps (not from a caller's writer, nor a path that names no file).
    #[must_use]
    pub fn of(error: &io::Error) -> Option<&Self> {
        error.get_ref().and_then(|inner| inner.downcast_ref())
    }
}

impl fmt::Display for AtomicWriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} `{}` (writing `{}`): {}",
            self.step.describe(),
            self.path.display(),
            self.target.display(),
            self.source
        )
    }
}

impl std::error::Error for AtomicWriteError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.source)
    }
}

/// The target of one write: its path, folder and file name.
struct Target<'a> {
    path: &'a Path,
    folder: &'a Path,
    name: &'a std::ffi::OsStr,
}

impl<'a> Target<'a> {
    fn new(path: &'a Path) -> io::Result<Self> {
        let name = path.file_name().ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("`{}` names no file", path.display()),
            )
        })?;
        let folder = match path.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        };
        Ok(Self { path, folder, name })
    }

    fn fail(&self, step: WriteStep, path: PathBuf, source: io::Error) -> io::Error {
        io::Error::new(
            source.kind(),
            AtomicWriteError {
                step,
                path,
                target: self.path.to_owned(),
                source,
            },
        )
    }

    /// A hidden sibling `.<name>.<random>.tmp[.<extension>]`, created empty.
    fn temporary(&self) -> io::Result<NamedTempFile> {
        let mut prefix = OsString::from(".");
        prefix.push(self.name);
        prefix.push(".");
        let mut suffix = OsString::from(".tmp");
        if let Some(extension) = self.path.extension() {
            suffix.push(".");
            suffix.push(extension);
        }
        tempfile::Builder::new()
            .prefix(&prefix)
            .suffix(&suffix)
            .tempfile_in(self.folder)
            .map_err(|e| self.fail(WriteStep::CreateTemporary, self.folder.to_owned(), e))
    }

    /// Renames `temp` over the target, then syncs the folder.
    fn persist(&self, temp: NamedTempFile) -> io::Result<()> {
        let temp_name = temp.path().to_owned();
        // On failure `temp` comes back inside the error and is removed on drop.
        temp.persist(self.path)
            .map_err(|e| self.fail(WriteStep::Rename, temp_name, e.error))?;
        sync_folder(self.folder)
            .map_err(|e| self.fail(WriteStep::SyncFolder, self.folder.to_owned(), e))
    }
}

#[cfg(unix)]
fn set_mode(file: &File, mode: u32) -> io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    file.set_permissions(fs::Permissions::from_mode(mode))
}

#[cfg(not(unix))]
fn set_mode(_file: &File, _mode: u32) -> io::Result<()> {
    Ok(())
}

/// Makes the rename durable. Unix can open a folder and fsync it; elsewhere
/// (Windows cannot open a folder as a file) the rename is left to the system.
#[cfg(unix)]
fn sync_folder(folder: &Path) -> io::Result<()> {
    File::open(folder)?.sync_all()
}

#[cfg(not(unix))]
fn sync_folder(_folder: &Path) -> io::Result<()> {
    Ok(())
}

/// The names of the entries of `dir`, sorted (lossy for names that are not UTF-8):
/// what the tests of this crate and of `skfacl-plot` compare to show that a failed
/// write leaves no file behind. Test support, not part of the API.
///
/// # Errors
/// Reading the directory or one of its entries.
#[doc(hidden)]
pub fn sorted_entry_names(dir: &Path) -> io::Result<Vec<String>> {
    let mut names = fs::read_dir(dir)?
        .map(|entry| Ok(entry?.file_name().to_string_lossy().into_owned()))
        .collect::<io::Result<Vec<String>>>()?;
    names.sort();
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_without_file_name_is_invalid_input() {
        for bad in ["", "/", ".."] {
            let error = write_atomic(bad, b"x").unwrap_err();
            assert_eq!(error.kind(), io::ErrorKind::InvalidInput, "{bad:?}");
            assert!(AtomicWriteError::of(&error).is_none());
        }
    }

    #[test]
    fn a_bare_name_lives_in_the_current_folder() {
        let target = Target::new(Path::new("summary")).unwrap();
        assert_eq!(target.folder, Path::new("."));
        assert_eq!(target.name, "summary");
    }

    #[test]
    fn the_message_names_step_file_and_target() {
        let error = Target::new(Path::new("out/a.csv")).unwrap().fail(
            WriteStep::Rename,
            PathBuf::from("out/.a.csv.x.tmp.csv"),
            io::Error::from(io::ErrorKind::PermissionDenied),
        );
        assert_eq!(error.kind(), io::ErrorKind::PermissionDenied);
        let message = error.to_string();
        assert!(
            message.starts_with(
                "cannot rename over the target `out/.a.csv.x.tmp.csv` (writing `out/a.csv`): "
            ),
            "{message}"
        );
    }
}
