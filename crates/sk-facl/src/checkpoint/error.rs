//! What a checkpoint file is (its format and version) and what cannot be read
//! from, or put back from, one.

use std::path::PathBuf;

/// The `format` of a checkpoint file.
pub const CHECKPOINT_FORMAT: &str = "skfacl-checkpoint";
/// The checkpoint format's version this build reads and writes.
pub const CHECKPOINT_VERSION: u32 = 1;

/// What cannot be read from, or put back from, a checkpoint.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The file cannot be read or written.
    #[error("checkpoint {}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a checkpoint's JSON (truncated, say).
    #[error("checkpoint {source_name} is not a readable checkpoint (truncated or damaged?)")]
    Parse {
        /// The file, or what the bytes came from.
        source_name: String,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// Another format than [`CHECKPOINT_FORMAT`].
    #[error("{source_name} is not a checkpoint: format `{found}`, expected `{CHECKPOINT_FORMAT}`")]
    Format {
        /// The file.
        source_name: String,
        /// The format it names (empty if none).
        found: String,
    },
    /// Another version than [`CHECKPOINT_VERSION`].
    #[error(
        "checkpoint {source_name} has format version {found}; this build reads version {CHECKPOINT_VERSION} only"
    )]
    Version {
        /// The file.
        source_name: String,
        /// Its version.
        found: u64,
    },
    /// The checkpoint is of another run configuration.
    #[error(
        "checkpoint {source_name} is of another run configuration; it differs in {}",
        fields.join(", ")
    )]
    Config {
        /// The file.
        source_name: String,
        /// The fields that differ (dotted paths).
        fields: Vec<String>,
    },
    /// The saved state does not fit the run (another number of agents, learners
    /// that cannot take it, a damaged field).
    #[error("checkpoint {source_name}: {reason}")]
    State {
        /// The file.
        source_name: String,
        /// What does not fit.
        reason: String,
    },
}

pub(super) fn state_error(reason: impl Into<String>) -> CheckpointError {
    CheckpointError::State {
        source_name: String::new(),
        reason: reason.into(),
    }
}

impl CheckpointError {
    /// The error with the file's name where it has none yet.
    #[must_use]
    pub fn named(self, name: &str) -> Self {
        match self {
            CheckpointError::State {
                source_name,
                reason,
            } if source_name.is_empty() => CheckpointError::State {
                source_name: name.to_owned(),
                reason,
            },
            other => other,
        }
    }
}
