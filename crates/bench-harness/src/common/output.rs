//! Where a sweep's outputs go: a file written atomically, and the folder of its
//! figures.

use crate::Error;
use crate::atomic::write_atomic;
use crate::plot::{Figure, render};
use std::path::{Path, PathBuf};

/// Creates the folder `dir` and its parents, if they do not exist.
pub(crate) fn create_dir(dir: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_owned(),
        source,
    })
}

/// Writes `files` (name, bytes) atomically into the folder `out`, creating it:
/// the summaries of a sweep or a study.
pub(crate) fn write_files(out: &Path, files: &[(&str, &[u8])]) -> Result<(), Error> {
    create_dir(out)?;
    for (name, bytes) in files {
        let path = out.join(name);
        write_atomic(&path, bytes).map_err(|source| Error::Io { path, source })?;
    }
    Ok(())
}

/// Writes a report and its numbers into the folder `out`, creating it:
/// `STEM.EXT` for each of `texts` (extension, text), then `STEM.json` (`value`,
/// pretty-printed). Nothing is written if `value` cannot be serialised.
pub(crate) fn write_report(
    out: &Path,
    stem: &str,
    texts: &[(&str, &str)],
    value: &impl serde::Serialize,
) -> Result<(), Error> {
    let json = serde_json::to_vec_pretty(value).map_err(Error::Json)?;
    create_dir(out)?;
    for (extension, text) in texts {
        write_file(&out.join(format!("{stem}.{extension}")), text.as_bytes())?;
    }
    write_file(&out.join(format!("{stem}.json")), &json)
}

/// Writes `bytes` to `path` atomically.
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_atomic(path, bytes).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })
}

/// `OUT/figures`, and the files written into it (as `figures/STEM.svg` and
/// `.png`, relative to `OUT`), for the sweeps' lists of written files.
pub(crate) struct FigureDir {
    dir: PathBuf,
    files: Vec<String>,
}

impl FigureDir {
    /// Creates `out/figures` if it does not exist.
    pub(crate) fn create(out: &Path) -> Result<Self, Error> {
        let dir = out.join("figures");
        create_dir(&dir)?;
        Ok(Self {
            dir,
            files: Vec::new(),
        })
    }

    /// Renders `figure` as `STEM.svg` and `STEM.png`.
    pub(crate) fn emit(&mut self, stem: &str, figure: &Figure) -> Result<(), Error> {
        render(figure, &self.dir.join(stem))?;
        self.files.push(format!("figures/{stem}.svg"));
        self.files.push(format!("figures/{stem}.png"));
        Ok(())
    }

    /// The files written, in order.
    pub(crate) fn into_files(self) -> Vec<String> {
        self.files
    }
}
