//! Sweeps: lists of independent runs whose results are kept, one file per run, in
//! the output folder as they complete, then assembled into summaries and figures.
//!
//! The engine names no experiment: the experiments name it. It is split by
//! responsibility: the traits and the scheduling here, [`store`](mod@self::store)
//! (the per-run result files) and [`keys`] (helpers of the keys' text forms).
//!
//! Every sweep of the harness ([`reproduce`](crate::reproduce),
//! [`study`](crate::study), [`tune`](crate::tune) and its ablation,
//! [`claims`](crate::claims)) is a [`Sweep`]: options that list their [`Job`]s,
//! each a typed key (the sweep's own enum or struct, so that a misspelt run is a
//! compile error) and a [`RunSpec`], and that assemble the jobs' rows, in job
//! order, into the sweep's files. [`execute`] runs the jobs in parallel and writes
//! each row to `OUT/runs/<id>.json` (atomically) as soon as it is done; with
//! `resume` it first reads the rows already there and runs only the others.
//! [`collect`] assembles from the folder alone, after the jobs ran elsewhere
//! (one JSON line per job, tagged with its sweep's [`JobKey::SWEEP`]: `skfacl jobs`,
//! `skfacl run-job`, whose tagged union of every sweep's job, `AnyJob`, is
//! [`crate::jobs`], above the experiments).
//!
//! A stored row is used only if its file says the same results format
//! ([`RESULTS_FORMAT`], [`RESULTS_VERSION`]), the same harness version and the
//! same job, field for field; otherwise reading it is an error that names the
//! first field that differs. Every row is read back once as it is written, so a
//! row read from the folder is the row the run produced, bit for bit, and a
//! resumed or collected sweep writes the same bytes as an uninterrupted one.
//!
//! ```
//! use skfacl_bench_harness::reproduce::ReproduceOptions;
//! use skfacl_bench_harness::sweep::{collect, execute};
//!
//! let mut options = ReproduceOptions::quick();
//! options.episodes = 4;
//! let dir = tempfile::tempdir()?;
//! let first = execute(&options, dir.path(), false, &|_| {})?;
//! let summary = std::fs::read(dir.path().join("summary.json"))?;
//! // Lose a run, as a killed sweep would; resuming reruns only that one.
//! std::fs::remove_file(dir.path().join("runs/case3-kc.json"))?;
//! let resumed = execute(&options, dir.path(), true, &|_| {})?;
//! assert_eq!(resumed, first);
//! assert_eq!(std::fs::read(dir.path().join("summary.json"))?, summary);
//! // Every run is in the folder now: the summary can be assembled from it alone.
//! assert_eq!(collect(&options, dir.path())?, first);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::Error;
use crate::common::output::create_dir;
use crate::run::{RunOutput, RunSpec};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::fmt::Display;
use std::path::Path;
use std::str::FromStr;

pub mod keys;
pub mod store;

pub use keys::UnknownKey;
pub(crate) use keys::key_as_id;
pub(crate) use keys::{canonical, method_name, null_as_infinity, strip_one};
pub(crate) use store::Tagged;
pub use store::{load, result_path, store};

/// The `format` of a per-run result file.
pub const RESULTS_FORMAT: &str = "skfacl-run-result";

/// The version of the per-run result files this build writes and reads; it
/// changes whenever a sweep's row or job changes shape or meaning.
pub const RESULTS_VERSION: u32 = 1;

/// The folder, under a sweep's output folder, of the per-run result files.
pub const RUNS_DIR: &str = "runs";

/// One independent run of a sweep: its key and everything it needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Job<K> {
    /// The run's key within its sweep; its text form is the run's id and the stem
    /// of its result file.
    pub key: K,
    /// What to run.
    pub spec: RunSpec,
}

impl<K: Display> Job<K> {
    /// Runs the job's [`RunSpec`], as most [`JobKey::run`]s start.
    ///
    /// # Errors
    /// [`Error::Experiment`] naming the job.
    pub(crate) fn run_spec(&self, progress: &(dyn Fn(u64) + Sync)) -> Result<RunOutput, Error> {
        self.spec
            .run(progress)
            .map_err(|e| Error::experiment(self.key.to_string(), e.source))
    }
}

/// The key type of a sweep's jobs, and how one job runs into one row.
pub trait JobKey:
    Copy + PartialEq + Display + FromStr + Serialize + DeserializeOwned + Send + Sync + 'static
{
    /// What one job leaves behind: the part of its run the sweep's summary needs.
    type Row: Serialize + DeserializeOwned + PartialEq + Send + Sync;

    /// Runs `job` and reduces its output to a row.
    ///
    /// # Errors
    /// [`Error::Experiment`] naming the job.
    fn run(job: &Job<Self>, progress: &(dyn Fn(u64) + Sync)) -> Result<Self::Row, Error>;

    /// The sweep's name: the tag of its jobs' lines and result files
    /// (`{"sweep":"reproduce","key":...}`), as `skfacl jobs` prints them.
    const SWEEP: &'static str;
}

/// A sweep: options that list the jobs and assemble their rows.
pub trait Sweep: Sync {
    /// The key of the jobs.
    type Key: JobKey;
    /// What the assembled sweep returns.
    type Output;

    /// Every job, in the order their rows are assembled.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for options that give no valid sweep.
    fn jobs(&self) -> Result<Vec<Job<Self::Key>>, Error>;

    /// Assembles the rows of [`Sweep::jobs`] (one per job, in job order) and writes
    /// the sweep's files under `out`.
    ///
    /// # Errors
    /// A file that cannot be written, or rows that do not fit the jobs.
    fn assemble(
        &self,
        jobs: &[Job<Self::Key>],
        rows: Vec<<Self::Key as JobKey>::Row>,
        out: &Path,
    ) -> Result<Self::Output, Error>;
}

/// Runs `sweep` into `out`: every job in parallel (rows collected in job order,
/// so the result does not depend on the thread count), each row written to
/// `out/runs/<id>.json` as it completes, then the summary assembled. With
/// `resume`, rows already in the folder are checked and reused and only the
/// missing runs are run.
///
/// `progress` is called with the number of training episodes done (reused runs
/// count at once).
///
/// # Errors
/// A failing run (the rows finished before it stay in the folder), a stored row
/// that does not belong to this sweep ([`Error::StaleResult`],
/// [`Error::BadResult`]), or a file that cannot be written.
pub fn execute<S: Sweep>(
    sweep: &S,
    out: &Path,
    resume: bool,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<S::Output, Error> {
    let jobs = sweep.jobs()?;
    create_dir(&out.join(RUNS_DIR))?;
    // Every stored row is checked before any run starts: a folder of another
    // configuration fails at once, not after the first long run.
    let stored = if resume {
        jobs.iter()
            .map(|job| load(out, job))
            .collect::<Result<Vec<_>, _>>()?
    } else {
        jobs.iter().map(|_| None).collect()
    };
    let rows = jobs
        .par_iter()
        .zip(stored.into_par_iter())
        .map(|(job, stored)| match stored {
            Some(row) => {
                progress(job.spec.plan.episodes() as u64);
                Ok(row)
            }
            None => {
                let row = S::Key::run(job, progress)?;
                store(out, job, &row)?;
                Ok(row)
            }
        })
        .collect::<Result<Vec<_>, Error>>()?;
    sweep.assemble(&jobs, rows, out)
}

/// Assembles `sweep` from the rows in `out/runs` alone (after `skfacl run-job`
/// ran its jobs, anywhere), writing the same files as [`execute`].
///
/// # Errors
/// [`Error::MissingResults`] if a job has no row yet, and the errors of reading
/// a row ([`Error::StaleResult`], [`Error::BadResult`]) or writing the files.
pub fn collect<S: Sweep>(sweep: &S, out: &Path) -> Result<S::Output, Error> {
    let jobs = sweep.jobs()?;
    let mut rows = Vec::with_capacity(jobs.len());
    let mut missing = Vec::new();
    for job in &jobs {
        match load(out, job)? {
            Some(row) => rows.push(row),
            None => missing.push(job.key.to_string()),
        }
    }
    if !missing.is_empty() {
        let mut first: Vec<String> = missing.iter().take(3).cloned().collect();
        if missing.len() > 3 {
            first.push("...".into());
        }
        return Err(Error::MissingResults {
            dir: out.join(RUNS_DIR),
            missing: missing.len(),
            total: jobs.len(),
            first: first.join(", "),
        });
    }
    sweep.assemble(&jobs, rows, out)
}

/// Every job of `sweep` as one line of JSON (tagged with [`JobKey::SWEEP`]), in job
/// order.
///
/// # Errors
/// As [`Sweep::jobs`].
pub fn job_lines<S: Sweep>(sweep: &S) -> Result<Vec<String>, Error> {
    sweep
        .jobs()?
        .iter()
        .map(|job| serde_json::to_string(&Tagged::of(job)).map_err(Error::Json))
        .collect()
}

/// Training episodes of a list of jobs (for a progress bar).
pub fn total_episodes<K>(jobs: &[Job<K>]) -> u64 {
    jobs.iter().map(|j| j.spec.plan.episodes() as u64).sum()
}

/// Refuses a size of 0 among `sizes` (option name, value).
///
/// Called through [`sizes_at_least_one!`], which names each size after its field.
pub(crate) fn at_least_one(sizes: &[(&'static str, usize)]) -> Result<(), Error> {
    match sizes.iter().find(|(_, value)| *value == 0) {
        Some(&(field, value)) => Err(Error::InvalidOption {
            field,
            value: value.to_string(),
            reason: "must be at least 1",
        }),
        None => Ok(()),
    }
}

/// [`at_least_one`] over fields, each named in the error as it is spelled:
/// `sizes_at_least_one!(self.episodes, self.seeds)`.
macro_rules! sizes_at_least_one {
    ($($owner:ident . $field:ident),+ $(,)?) => {
        $crate::sweep::at_least_one(&[$((stringify!($field), $owner.$field)),+])
    };
}
pub(crate) use sizes_at_least_one;
