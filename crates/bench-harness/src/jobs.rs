//! The list at the top: a job of any sweep, as `skfacl jobs` prints it and
//! `skfacl run-job` reads it. [`AnyJob`] is the one place that names every
//! experiment's key; the sweep engine ([`crate::sweep`]) below knows none of them.

use crate::Error;
use crate::claims::ClaimsKey;
use crate::common::output::create_dir;
use crate::reproduce::ReproduceKey;
use crate::run::RunSpec;
use crate::study::StudyKey;
use crate::sweep::{Job, JobKey, RUNS_DIR, load, result_path, store};
use crate::tune::{AblationKey, TuneKey};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A job of any sweep, as `skfacl jobs` prints it and `skfacl run-job` reads it:
/// one JSON object tagged with its sweep (`{"sweep":"reproduce","key":...}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "sweep", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum AnyJob {
    /// A run of `skfacl reproduce`.
    Reproduce(Job<ReproduceKey>),
    /// A run of `skfacl study`.
    Study(Job<StudyKey>),
    /// A run of `skfacl tune`.
    Tune(Job<TuneKey>),
    /// A run of `skfacl tune --ablation`.
    Ablation(Job<AblationKey>),
    /// A run of `skfacl claims`.
    Claims(Job<ClaimsKey>),
}

/// What [`AnyJob::run`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Completed {
    /// The result file.
    pub path: PathBuf,
    /// Whether a valid result was already there (with `resume`) and nothing ran.
    pub reused: bool,
}

macro_rules! each_sweep {
    ($any:expr, $job:ident => $body:expr) => {
        match $any {
            AnyJob::Reproduce($job) => $body,
            AnyJob::Study($job) => $body,
            AnyJob::Tune($job) => $body,
            AnyJob::Ablation($job) => $body,
            AnyJob::Claims($job) => $body,
        }
    };
}

impl AnyJob {
    /// Parses one line of `skfacl jobs`.
    ///
    /// # Errors
    /// [`Error::BadJob`] saying what is wrong with it.
    pub fn from_line(line: &str) -> Result<Self, Error> {
        serde_json::from_str(line).map_err(|e| Error::BadJob {
            reason: e.to_string(),
        })
    }

    /// The job as one line of JSON (no newline).
    ///
    /// # Errors
    /// [`Error::Json`] (not expected for a job of this build).
    pub fn to_line(&self) -> Result<String, Error> {
        serde_json::to_string(self).map_err(Error::Json)
    }

    /// The run's id, the stem of its result file.
    pub fn id(&self) -> String {
        each_sweep!(self, job => job.key.to_string())
    }

    /// What the job runs.
    pub fn spec(&self) -> &RunSpec {
        each_sweep!(self, job => &job.spec)
    }

    /// Runs the job and writes its result under `out` (`out/runs/<id>.json`).
    /// With `resume`, a valid result already there is kept and nothing runs.
    ///
    /// # Errors
    /// The run's error, the errors of reading an existing result (with
    /// `resume`) and of writing the new one.
    pub fn run(
        &self,
        out: &Path,
        resume: bool,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Completed, Error> {
        each_sweep!(self, job => run_one(job, out, resume, progress))
    }
}

fn run_one<K: JobKey>(
    job: &Job<K>,
    out: &Path,
    resume: bool,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Completed, Error> {
    create_dir(&out.join(RUNS_DIR))?;
    if resume && load(out, job)?.is_some() {
        return Ok(Completed {
            path: result_path(out, &job.key),
            reused: true,
        });
    }
    let row = K::run(job, progress)?;
    let path = store(out, job, &row)?;
    Ok(Completed {
        path,
        reused: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{Sweep, job_lines};

    /// Every sweep's tag is its variant's: a line of `skfacl jobs` (written by the
    /// engine from [`JobKey::SWEEP`]) reads back as that job, and writes the same
    /// bytes again.
    fn lines_round_trip<S: Sweep>(sweep: &S, wrap: impl Fn(Job<S::Key>) -> AnyJob) {
        let jobs = sweep.jobs().unwrap();
        let lines = job_lines(sweep).unwrap();
        assert_eq!(jobs.len(), lines.len());
        for (job, line) in jobs.into_iter().zip(lines) {
            let any = wrap(job);
            assert_eq!(any.to_line().unwrap(), line);
            assert_eq!(AnyJob::from_line(&line).unwrap(), any);
        }
    }

    #[test]
    fn every_sweep_tags_its_lines_with_its_variant() {
        lines_round_trip(
            &crate::reproduce::ReproduceOptions::quick(),
            AnyJob::Reproduce,
        );
        lines_round_trip(&crate::study::StudyOptions::full(), AnyJob::Study);
        lines_round_trip(&crate::claims::ClaimsOptions::full(), AnyJob::Claims);
        let scenario = skfacl_pursuit_game::Scenario::case2();
        let tune = crate::tune::TuneOptions {
            methods: vec![sk_facl::Method::SkFacl],
            trials: 2,
            episodes: 3,
            seeds: 2,
            seed: 7,
            scenario: scenario.clone(),
        };
        lines_round_trip(&tune, AnyJob::Tune);
        let ablation = crate::tune::AblationOptions {
            episodes: 3,
            seeds: 2,
            scenario,
        };
        lines_round_trip(&ablation, AnyJob::Ablation);
    }
}
