use std::path::PathBuf;

/// Everything that can go wrong in this crate. Each variant names the offending
/// field or path and its value.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A figure could not be rendered or written (see [`skfacl_plot::Error`]).
    #[error(transparent)]
    Plot(#[from] skfacl_plot::Error),
    /// A file could not be written (missing or read-only directory, full disk...).
    /// No partial file remains at `path`.
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The file that was to be written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A run of the reproduction failed.
    #[error("run `{id}`: {source}")]
    Experiment {
        /// The run's id.
        id: String,
        /// Why it failed (boxed: a run's error is large and rare).
        #[source]
        source: Box<sk_facl::Error>,
    },
    /// A result could not be serialised to JSON.
    #[error("serialising results to JSON: {0}")]
    Json(#[source] serde_json::Error),
}
