//! The per-run result files of a sweep (`OUT/runs/<id>.json`): each row written
//! beside its job, atomically, and read back only for the same job of the same
//! format, version and harness.

use super::{Job, JobKey, RESULTS_FORMAT, RESULTS_VERSION, RUNS_DIR};
use crate::Error;
use crate::atomic::write_atomic;
use crate::run::RunSpec;
use serde::Serialize;
use serde_json::Value;
use std::fmt::Display;
use std::path::{Path, PathBuf};

/// The version of the harness that wrote a result (results of another version
/// may differ in their numbers, so they are not mixed).
const HARNESS_VERSION: &str = env!("CARGO_PKG_VERSION");

/// A job as a line of any sweep: the job's fields after its sweep's name
/// (`{"sweep":"reproduce","key":...,"spec":...}`), the form of the tagged union
/// of every sweep's job that `skfacl run-job` reads back.
#[derive(Serialize)]
pub(crate) struct Tagged<'a, K> {
    sweep: &'static str,
    key: &'a K,
    spec: &'a RunSpec,
}

impl<'a, K: JobKey> Tagged<'a, K> {
    /// `job`, tagged with its sweep.
    pub(crate) fn of(job: &'a Job<K>) -> Self {
        Tagged {
            sweep: K::SWEEP,
            key: &job.key,
            spec: &job.spec,
        }
    }
}

/// The result file of the run `key` under the output folder `out`.
pub fn result_path(out: &Path, key: &impl Display) -> PathBuf {
    out.join(RUNS_DIR).join(format!("{key}.json"))
}

/// The file form of a row: the job beside its result, so a reader can tell which
/// configuration it came from.
#[derive(Serialize)]
struct Record<'a, K, R> {
    format: &'a str,
    version: u32,
    harness: &'a str,
    job: &'a Tagged<'a, K>,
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
    let tagged = Tagged::of(job);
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
    let expected = serde_json::to_value(Tagged::of(job)).map_err(Error::Json)?;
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
}
