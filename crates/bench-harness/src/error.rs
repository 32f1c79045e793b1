use std::path::PathBuf;

/// Everything that can go wrong in this crate. Each variant names the offending
/// field or path and its value.
///
/// A variant that wraps a cause returns it from `source()` and does not repeat it
/// in its own message (the workspace's convention): print the whole chain with a
/// reporter such as [`sk_facl::Report`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A figure could not be rendered or written (see [`skfacl_plot::Error`]).
    #[error(transparent)]
    Plot(#[from] skfacl_plot::Error),
    /// A file could not be written (missing or read-only directory, full disk...).
    /// No partial file remains at `path`.
    #[error("cannot write `{}`", path.display())]
    Io {
        /// The file that was to be written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A run of the reproduction failed.
    #[error("run `{id}`")]
    Experiment {
        /// The run's id.
        id: String,
        /// Why it failed (boxed: a run's error is large and rare).
        #[source]
        source: Box<sk_facl::Error>,
    },
    /// A result could not be serialised to JSON.
    #[error("serialising results to JSON")]
    Json(#[source] serde_json::Error),
    /// Options that give no valid sweep.
    #[error("{field} = {value}: {reason}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value.
        value: String,
        /// What it must be.
        reason: &'static str,
    },
    /// A file could not be read.
    #[error("cannot read `{}`", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A per-run result file that this build cannot use: not JSON, not a run
    /// result, or of another results format or harness version.
    #[error("`{}`: {reason}; rerun without --resume to replace it, or use another output folder", path.display())]
    BadResult {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// A per-run result file written for another configuration than the sweep's.
    #[error(
        "`{}` was run with another configuration ({field} is {found} there, {expected} now); rerun without --resume to replace it, or use another output folder",
        path.display()
    )]
    StaleResult {
        /// The file.
        path: PathBuf,
        /// The first field that differs (`job.spec.plan.training.episodes`).
        field: String,
        /// Its value in the file.
        found: String,
        /// Its value in the sweep.
        expected: String,
    },
    /// Runs of a sweep that have no result yet (`collect`).
    #[error("{missing} of {total} runs have no result in `{}` ({first}); run them first (`skfacl run-job`)", dir.display())]
    MissingResults {
        /// The results folder.
        dir: PathBuf,
        /// How many runs are missing.
        missing: usize,
        /// How many runs the sweep has.
        total: usize,
        /// The first missing runs' ids.
        first: String,
    },
    /// A run's result that JSON cannot hold exactly (a NaN), so that it could not
    /// be read back as it was.
    #[error("run `{id}`: its result holds a number JSON cannot store (NaN or infinity)")]
    NotStorable {
        /// The run's id.
        id: String,
    },
    /// A line that is not a job of `skfacl jobs`.
    #[error("not a job: {reason}")]
    BadJob {
        /// Why.
        reason: String,
    },
    /// The rows given to a sweep's assembly do not fit its jobs (a run the
    /// summary needs is missing, or a row of the wrong kind).
    #[error("run `{id}`: {reason}")]
    MissingRun {
        /// The run's id.
        id: String,
        /// What is missing.
        reason: &'static str,
    },
}

impl Error {
    /// [`Error::Experiment`]: the run `id` failed with `source`.
    pub(crate) fn experiment(id: impl Into<String>, source: sk_facl::Error) -> Self {
        Error::Experiment {
            id: id.into(),
            source: Box::new(source),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Error;

    #[test]
    fn a_reporter_prints_each_cause_once() {
        let error = Error::Io {
            path: "out/x.json".into(),
            source: std::io::Error::other("disk full"),
        };
        assert_eq!(
            sk_facl::Report(&error).to_string(),
            "cannot write `out/x.json`: disk full"
        );
    }
}
