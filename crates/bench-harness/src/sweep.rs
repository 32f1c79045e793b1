//! Sweeps: lists of independent runs whose results are kept, one file per run, in
//! the output folder as they complete, then assembled into summaries and figures.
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
//! ([`AnyJob`], one JSON line per job: `skfacl jobs`, `skfacl run-job`).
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
use crate::atomic::write_atomic;
use crate::claims::ClaimsKey;
use crate::reproduce::ReproduceKey;
use crate::run::RunSpec;
use crate::study::StudyKey;
use crate::tune::{AblationKey, TuneKey};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::fmt::Display;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The `format` of a per-run result file.
pub const RESULTS_FORMAT: &str = "skfacl-run-result";

/// The version of the per-run result files this build writes and reads; it
/// changes whenever a sweep's row or job changes shape or meaning.
pub const RESULTS_VERSION: u32 = 1;

/// The folder, under a sweep's output folder, of the per-run result files.
pub const RUNS_DIR: &str = "runs";

/// The version of the harness that wrote a result (results of another version
/// may differ in their numbers, so they are not mixed).
const HARNESS_VERSION: &str = env!("CARGO_PKG_VERSION");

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

    /// `job` as a line of any sweep (tagged with this sweep's name).
    fn tagged(job: &Job<Self>) -> AnyJob;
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

/// Every job of `sweep` as one line of JSON ([`AnyJob`]), in job order.
///
/// # Errors
/// As [`Sweep::jobs`].
pub fn job_lines<S: Sweep>(sweep: &S) -> Result<Vec<String>, Error> {
    sweep
        .jobs()?
        .iter()
        .map(|job| serde_json::to_string(&S::Key::tagged(job)).map_err(Error::Json))
        .collect()
}

/// Training episodes of a list of jobs (for a progress bar).
pub fn total_episodes<K>(jobs: &[Job<K>]) -> u64 {
    jobs.iter().map(|j| j.spec.plan.episodes() as u64).sum()
}

/// The result file of the run `key` under the output folder `out`.
pub fn result_path(out: &Path, key: &impl Display) -> PathBuf {
    out.join(RUNS_DIR).join(format!("{key}.json"))
}

/// The file form of a row: the job beside its result, so a reader can tell which
/// configuration it came from.
#[derive(Serialize)]
struct Record<'a, R> {
    format: &'a str,
    version: u32,
    harness: &'a str,
    job: &'a AnyJob,
    result: &'a R,
}

/// Writes `row`, the result of `job`, atomically to its result file and returns
/// the file's path.
///
/// # Errors
/// [`Error::NotStorable`] if the row does not read back as itself (a number JSON
/// cannot hold, such as NaN), and [`Error::Io`].
pub fn store<K: JobKey>(out: &Path, job: &Job<K>, row: &K::Row) -> Result<PathBuf, Error> {
    let path = result_path(out, &job.key);
    let tagged = K::tagged(job);
    let record = Record {
        format: RESULTS_FORMAT,
        version: RESULTS_VERSION,
        harness: HARNESS_VERSION,
        job: &tagged,
        result: row,
    };
    let mut bytes = serde_json::to_vec(&record).map_err(Error::Json)?;
    bytes.push(b'\n');
    let back = serde_json::from_slice::<Value>(&bytes)
        .ok()
        .and_then(|mut v| serde_json::from_value::<K::Row>(v["result"].take()).ok());
    if back.as_ref() != Some(row) {
        return Err(Error::NotStorable {
            id: job.key.to_string(),
        });
    }
    write_atomic(&path, &bytes).map_err(|source| Error::Io {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

/// Reads the stored row of `job`, if there is one.
///
/// # Errors
/// [`Error::BadResult`] for a file that is not a result of this format, version
/// and harness, [`Error::StaleResult`] for the result of another job (another
/// configuration), [`Error::Read`] for an unreadable file.
pub fn load<K: JobKey>(out: &Path, job: &Job<K>) -> Result<Option<K::Row>, Error> {
    let path = result_path(out, &job.key);
    let bytes = match std::fs::read(&path) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => return Err(Error::Read { path, source }),
    };
    let bad = |reason: String| Error::BadResult {
        path: path.clone(),
        reason,
    };
    let mut record: Value =
        serde_json::from_slice(&bytes).map_err(|e| bad(format!("not JSON ({e})")))?;
    if record["format"] != RESULTS_FORMAT {
        return Err(bad(format!(
            "not a run result (format {}, expected \"{RESULTS_FORMAT}\")",
            shown(&record["format"])
        )));
    }
    if record["version"] != RESULTS_VERSION {
        return Err(bad(format!(
            "results format version {}; this build reads version {RESULTS_VERSION}",
            shown(&record["version"])
        )));
    }
    if record["harness"] != HARNESS_VERSION {
        return Err(bad(format!(
            "written by skfacl {}; this is skfacl {HARNESS_VERSION}",
            shown(&record["harness"])
        )));
    }
    let expected = serde_json::to_value(K::tagged(job)).map_err(Error::Json)?;
    if let Some((field, found, wanted)) = first_difference(&record["job"], &expected, "job") {
        return Err(Error::StaleResult {
            path,
            field,
            found,
            expected: wanted,
        });
    }
    let row = serde_json::from_value(record["result"].take())
        .map_err(|e| bad(format!("unreadable result ({e})")))?;
    Ok(Some(row))
}

/// A JSON value for a message: compact, at most about 60 characters.
fn shown(value: &Value) -> String {
    let text = if value.is_null() {
        String::from("missing")
    } else {
        value.to_string()
    };
    match text.char_indices().nth(60) {
        Some((cut, _)) => format!("{}...", &text[..cut]),
        None => text,
    }
}

/// The first place where `found` and `expected` differ: its path (`job.spec.seed`)
/// and both values, shown.
fn first_difference(
    found: &Value,
    expected: &Value,
    path: &str,
) -> Option<(String, String, String)> {
    match (found, expected) {
        (Value::Object(f), Value::Object(e)) => {
            for (key, wanted) in e {
                let here = format!("{path}.{key}");
                match f.get(key) {
                    Some(got) => {
                        if let Some(d) = first_difference(got, wanted, &here) {
                            return Some(d);
                        }
                    }
                    None => return Some((here, "missing".into(), shown(wanted))),
                }
            }
            f.iter()
                .find(|(key, _)| !e.contains_key(*key))
                .map(|(key, got)| (format!("{path}.{key}"), shown(got), "missing".into()))
        }
        (Value::Array(f), Value::Array(e)) if f.len() == e.len() => {
            f.iter().zip(e).enumerate().find_map(|(i, (got, wanted))| {
                first_difference(got, wanted, &format!("{path}[{i}]"))
            })
        }
        _ if found == expected => None,
        _ => Some((path.to_owned(), shown(found), shown(expected))),
    }
}

/// Writes `files` (name, bytes) atomically into the folder `out`, creating it:
/// the summaries of a sweep.
pub(crate) fn write_files(out: &Path, files: &[(&str, &[u8])]) -> Result<(), Error> {
    create_dir(out)?;
    for (name, bytes) in files {
        let path = out.join(name);
        write_atomic(&path, bytes).map_err(|source| Error::Io { path, source })?;
    }
    Ok(())
}

/// Refuses a size of 0 among `sizes` (option name, value).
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

fn create_dir(dir: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_owned(),
        source,
    })
}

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

/// The text of a key that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{id}` is not a run of {sweep}")]
pub struct UnknownKey {
    /// The text.
    pub id: String,
    /// The sweep it was read for.
    pub sweep: &'static str,
}

/// The key read from `id`, if it writes `id` back exactly: the common end of the
/// keys' `FromStr`, so that every run has one id (`dv05`, `s3`; not `dv5`, `s03`).
pub(crate) fn canonical<K: std::fmt::Display>(
    id: &str,
    sweep: &'static str,
    parsed: Option<K>,
) -> Result<K, UnknownKey> {
    parsed
        .filter(|k| k.to_string() == id)
        .ok_or_else(|| UnknownKey {
            id: id.to_owned(),
            sweep,
        })
}

/// Serialises a key as its id (`Display`) and reads it back with `FromStr`.
macro_rules! key_as_id {
    ($key:ty) => {
        impl serde::Serialize for $key {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_str(self)
            }
        }

        impl<'de> serde::Deserialize<'de> for $key {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let id = String::deserialize(d)?;
                id.parse().map_err(serde::de::Error::custom)
            }
        }
    };
}
pub(crate) use key_as_id;

/// `rest` after `prefix`, where `prefix` is one of `options` (named by `name`)
/// followed by `separator`: the parsing step of the keys' `FromStr`.
pub(crate) fn strip_one<'a, T: Copy>(
    text: &'a str,
    options: &[T],
    name: impl Fn(T) -> &'static str,
    separator: &str,
) -> Option<(T, &'a str)> {
    options.iter().find_map(|&option| {
        text.strip_prefix(name(option))
            .and_then(|rest| rest.strip_prefix(separator))
            .map(|rest| (option, rest))
    })
}

/// Serialises a [`Method`](sk_facl::Method) as its short name (`kc`, `sk-facl`,
/// `facl-los`, `facl-abs`), as the summaries show it.
pub(crate) mod method_name {
    use serde::{Deserialize, Deserializer, Serializer};
    use sk_facl::{FaclBase, Method};

    /// Every method, in the summaries' order.
    pub(crate) const ALL: [Method; 4] = [
        Method::KnowledgeControl,
        Method::SkFacl,
        Method::Facl(FaclBase::LineOfSight),
        Method::Facl(FaclBase::Absolute),
    ];

    /// The method of a short name.
    pub(crate) fn parse(name: &str) -> Option<Method> {
        ALL.into_iter().find(|m| m.name() == name)
    }

    pub(crate) fn serialize<S: Serializer>(method: &Method, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(method.name())
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Method, D::Error> {
        let name = String::deserialize(d)?;
        parse(&name).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown method `{name}`; expected kc, sk-facl, facl-los or facl-abs"
            ))
        })
    }
}

/// Serialises an `f64` as JSON does (a non-finite number as `null`) and reads
/// `null` back as infinity: the scores of a candidate that diverged.
pub(crate) mod null_as_infinity {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub(crate) fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        x.serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_first_difference_is_named_with_its_path() {
        let expected = json!({"key": "a", "spec": {"seed": 1, "plan": {"evaluations": [0, 1]}}});
        assert_eq!(first_difference(&expected, &expected, "job"), None);
        let found = json!({"key": "a", "spec": {"seed": 2, "plan": {"evaluations": [0, 1]}}});
        assert_eq!(
            first_difference(&found, &expected, "job"),
            Some(("job.spec.seed".into(), "2".into(), "1".into()))
        );
        let found = json!({"key": "a", "spec": {"seed": 1, "plan": {"evaluations": [0, 2]}}});
        assert_eq!(
            first_difference(&found, &expected, "job").map(|d| d.0),
            Some("job.spec.plan.evaluations[1]".into())
        );
        let found = json!({"key": "a", "spec": {"seed": 1, "plan": {"evaluations": [0]}}});
        assert_eq!(
            first_difference(&found, &expected, "job"),
            Some((
                "job.spec.plan.evaluations".into(),
                "[0]".into(),
                "[0,1]".into()
            ))
        );
        let found = json!({"key": "a", "extra": true, "spec": {"seed": 1, "plan": {"evaluations": [0, 1]}}});
        assert_eq!(
            first_difference(&found, &expected, "job"),
            Some(("job.extra".into(), "true".into(), "missing".into()))
        );
        let long = Value::String("x".repeat(100));
        assert_eq!(shown(&long).chars().count(), 63);
    }

    #[test]
    fn method_names_round_trip() {
        for method in method_name::ALL {
            assert_eq!(method_name::parse(method.name()), Some(method));
        }
        assert_eq!(method_name::parse("facl"), None);
    }
}
