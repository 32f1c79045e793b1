//! The viewer's errors: each names the file (or source) and, for a malformed file,
//! the line and field.

use std::path::PathBuf;

/// What went wrong while reading an input or drawing a frame.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file or folder could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A trajectory CSV is malformed at a line.
    #[error("{}: line {line}: {message}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The line (1 = the header).
        line: usize,
        /// What is wrong, naming the field.
        message: String,
    },
    /// An episode JSON file does not parse.
    #[error("{}: line {line}, column {column}: {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// The column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// An episode's values are inconsistent or not finite.
    #[error("{source_name}: field {field}: {message}")]
    Invalid {
        /// The file or source.
        source_name: String,
        /// The field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// An input is neither a trajectory CSV, an episode JSON file nor a folder of
    /// results.
    #[error("{}: {message}", path.display())]
    Input {
        /// The input.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Drawing or encoding an animation frame failed.
    #[error("animation: {0}")]
    Animation(String),
}
