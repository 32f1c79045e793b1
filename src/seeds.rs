//! `train --seeds LIST`: one training run per seed, in parallel, reported in the
//! order of the list. Each seed's run returns what it produced ([`SeedRun`]); the
//! single `--seed` run writes and prints one, a batch writes every seed's files and
//! prints their reports together, so that a batch's bytes are those of its single
//! runs whatever the thread count.

use crate::limits::Work;
use crate::options::TrainArgs;
use crate::output::{
    Failure, check_output_file, check_output_folder, out, progress_bar, warn, write_error,
    write_text, wrote,
};
use crate::pool::on_threads;
use crate::seed_list::SeedList;
use indicatif::ProgressBar;
use rayon::prelude::*;
use serde_json::Value;
use sk_facl::{EvaderPolicy, PolicyError, TeamPolicy};
use std::fmt;
use std::path::{Path, PathBuf};

/// A learned policy to save.
#[derive(Debug)]
pub(crate) enum Learned {
    Pursuers(TeamPolicy),
    Evader(EvaderPolicy),
}

impl Learned {
    fn save(&self, path: &Path) -> Result<(), PolicyError> {
        match self {
            Learned::Pursuers(p) => p.save(path),
            Learned::Evader(p) => p.save(path),
        }
    }
}

/// What one seed's training produced: the report it prints, the curve and the
/// policy it writes when asked to.
#[derive(Debug)]
pub(crate) struct SeedRun {
    /// The `--json` object, or the text block.
    pub(crate) report: Report,
    /// The training curve as CSV, with `--curve`.
    pub(crate) curve: Option<String>,
    /// The policy, with `--save`.
    pub(crate) policy: Option<Learned>,
}

/// A seed's report on standard output.
#[derive(Debug)]
pub(crate) enum Report {
    Json(Value),
    Text(String),
}

/// Where seed `seed` writes the output `path` of an option: the path itself for a
/// single `--seed`, `path/seed-K.<extension>` with `--seeds`.
pub(crate) fn output_path(a: &TrainArgs, path: &Path, seed: u64, extension: &str) -> PathBuf {
    match a.seeds {
        Some(_) => path.join(format!("seed-{seed}.{extension}")),
        None => path.to_owned(),
    }
}

/// The options `--save` and `--curve` with their values and the extension of the
/// files they write per seed with `--seeds`.
fn outputs(a: &TrainArgs) -> [(&'static str, Option<&PathBuf>, &'static str); 3] {
    [
        ("--save", a.save.as_ref(), "json"),
        ("--curve", a.curve.as_ref(), "csv"),
        ("--checkpoint", a.checkpoint.as_ref(), "json"),
    ]
}

/// Checks the output files (with `--seeds`, folders) before the training, which may
/// run for minutes, so that a run is not lost to a folder that does not exist
/// (`--save`, then `--curve`); warns that `--eval-every` is reported only with
/// `--json`.
pub(crate) fn check_outputs(a: &TrainArgs) -> Result<(), Failure> {
    match &a.seeds {
        Some(seeds) => check_output_folders(a, seeds)?,
        None => {
            for (option, path, _) in outputs(a) {
                if let Some(path) = path {
                    check_output_file(option, path)?;
                }
            }
        }
    }
    if a.eval_every.is_some() && !a.json {
        warn("--eval-every: the periodic evaluations are reported only with --json");
    }
    Ok(())
}

/// Checks, before any work, the folders `--save` and `--curve` name with `--seeds`:
/// an existing folder, or a path ending in `/` that can be created; no file in it
/// that a seed writes is a folder. Nothing is created here.
fn check_output_folders(a: &TrainArgs, seeds: &SeedList) -> Result<(), Failure> {
    for (option, dir, extension) in outputs(a) {
        let Some(dir) = dir else { continue };
        let shown = dir.display();
        match std::fs::metadata(dir) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => {
                return Err(format!(
                    "{option} {shown}: with --seeds, {option} names a folder for one file \
                     per seed, not a file"
                )
                .into());
            }
            Err(_) if dir.to_string_lossy().ends_with(std::path::is_separator) => {}
            Err(_) => {
                return Err(format!(
                    "{option} {shown}: with --seeds, {option} names a folder for one file \
                     per seed: an existing folder, or end the path with / to create it"
                )
                .into());
            }
        }
        check_output_folder(option, dir)?;
        for seed in seeds.seeds() {
            let path = output_path(a, dir, seed, extension);
            if path.is_dir() {
                return Err(format!("{option} {}: is a folder", path.display()).into());
            }
        }
    }
    Ok(())
}

/// `what` (the options of the single run's work, such as `--episodes 30 (preset
/// case2)`) for the whole command: prefixed by `--seeds LIST with` for a batch.
fn work_of(a: &TrainArgs, what: &str) -> String {
    match &a.seeds {
        Some(seeds) => format!("--seeds {seeds} with {what}"),
        None => what.to_owned(),
    }
}

/// Checks a run's `work` against the limits: that of one seed, times the number of
/// seeds with `--seeds`.
pub(crate) fn check_work(a: &TrainArgs, work: Work, what: &str) -> Result<(), Failure> {
    let count = a.seeds.as_ref().map_or(1, SeedList::count);
    let mut total = Work::default();
    total.add(
        work.steps.saturating_mul(count),
        work.bytes.saturating_mul(count),
    );
    total.check(&work_of(a, what))
}

/// Seeds of a batch failed: names every one, with the first one's error as the
/// cause.
#[derive(Debug)]
struct SeedsFailed {
    list: String,
    first_seed: u64,
    first: Failure,
    others: Vec<u64>,
}

impl fmt::Display for SeedsFailed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (list, seed) = (&self.list, self.first_seed);
        if self.others.is_empty() {
            return write!(f, "--seeds {list}: seed {seed} failed");
        }
        let others: String = self.others.iter().map(|s| format!(", {s}")).collect();
        write!(
            f,
            "--seeds {list}: seeds {seed}{others} failed; seed {seed}"
        )
    }
}

impl std::error::Error for SeedsFailed {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&*self.first)
    }
}

/// Every seed's result, in the order of the list.
type SeedResults<T> = Vec<(u64, Result<T, Failure>)>;

/// Splits the results of a batch: the runs that finished, and the error naming
/// every seed that failed (the first one's error as its cause) if any did.
fn finished<T>(list: &SeedList, results: SeedResults<T>) -> (Vec<(u64, T)>, Option<Failure>) {
    let mut done = Vec::new();
    let mut failed: Option<SeedsFailed> = None;
    for (seed, result) in results {
        match (result, &mut failed) {
            (Ok(run), _) => done.push((seed, run)),
            (Err(_), Some(failed)) => failed.others.push(seed),
            (Err(first), None) => {
                failed = Some(SeedsFailed {
                    list: list.to_string(),
                    first_seed: seed,
                    first,
                    others: Vec::new(),
                });
            }
        }
    }
    (done, failed.map(|f| -> Failure { Box::new(f) }))
}

/// Writes a seed's `--curve` and `--save` files (the curve first).
fn write_files(a: &TrainArgs, seed: u64, run: &SeedRun) -> Result<(), Failure> {
    if let (Some(path), Some(csv)) = (&a.curve, &run.curve) {
        write_text("--curve", &output_path(a, path, seed, "csv"), csv)?;
    }
    if let (Some(path), Some(policy)) = (&a.save, &run.policy) {
        let path = output_path(a, path, seed, "json");
        policy
            .save(&path)
            .map_err(|e| write_error("--save", &path, &e))?;
        wrote(&path);
    }
    Ok(())
}

/// Trains the seed of `--seed`, or every seed of `--seeds`, then writes the files
/// and prints the reports. `prepare` builds a seed's learners and game; it runs for
/// the first seed before any training, so that what it refuses is refused before
/// the first episode. `train` trains one prepared seed, counting its episodes on
/// the bar.
pub(crate) fn train_seeds<P: Send>(
    a: &TrainArgs,
    prepare: impl Fn(u64) -> Result<P, Failure> + Sync + Send,
    train: impl Fn(u64, P, &ProgressBar) -> Result<SeedRun, Failure> + Sync + Send,
) -> Result<(), Failure> {
    train_seed_batches(a, prepare, |batch, bar| {
        batch
            .into_iter()
            .map(|(seed, prepared)| train(seed, prepared, bar))
            .collect()
    })
}

/// [`train_seeds`] where `train` takes a batch of prepared seeds at once and
/// returns their runs in order: the seeds are split into one batch per worker
/// thread (contiguous parts of the list), a single `--seed` is a batch of one.
/// The bytes do not depend on the split: `train` must give each seed what it
/// gives that seed alone.
pub(crate) fn train_seed_batches<P: Send>(
    a: &TrainArgs,
    prepare: impl Fn(u64) -> Result<P, Failure> + Sync + Send,
    train: impl Fn(Vec<(u64, P)>, &ProgressBar) -> Vec<Result<SeedRun, Failure>> + Sync + Send,
) -> Result<(), Failure> {
    let Some(list) = &a.seeds else {
        if a.threads.is_some() {
            warn("--threads: one --seed trains on one thread; --threads applies to --seeds");
        }
        let prepared = prepare(a.seed)?;
        let bar = progress_bar(a.episodes, a.quiet, "train");
        let run = train(vec![(a.seed, prepared)], &bar)
            .pop()
            .unwrap_or_else(|| Err("the training returned no run".into()))?;
        bar.finish_and_clear();
        write_files(a, a.seed, &run)?;
        return out(&match run.report {
            Report::Json(object) => format!("{object}\n"),
            Report::Text(text) => text,
        });
    };
    let seeds: Vec<u64> = list.seeds().collect();
    if let Some(&first) = seeds.first() {
        prepare(first)?;
    }
    let total = u64::try_from(seeds.len())
        .unwrap_or(u64::MAX)
        .saturating_mul(a.episodes);
    let bar = progress_bar(total, a.quiet, "train");
    let results = map_batches(seeds, a.threads, |batch| {
        let mut results: Vec<Option<Result<SeedRun, Failure>>> = Vec::new();
        let mut ready = Vec::new();
        for &seed in batch {
            match prepare(seed) {
                Ok(p) => {
                    ready.push((seed, p));
                    results.push(None);
                }
                Err(e) => results.push(Some(Err(e))),
            }
        }
        let mut trained = train(ready, &bar).into_iter();
        results
            .into_iter()
            .map(|r| {
                r.or_else(|| trained.next())
                    .unwrap_or_else(|| Err("the training returned no run".into()))
            })
            .collect()
    })?;
    bar.finish_and_clear();
    let (done, error) = finished(list, results);
    for (option, dir, _) in outputs(a) {
        if let Some(dir) = dir
            && !done.is_empty()
        {
            std::fs::create_dir_all(dir).map_err(|e| write_error(option, dir, &e))?;
        }
    }
    for (seed, run) in &done {
        write_files(a, *seed, run)?;
    }
    if let Some(error) = error {
        return Err(error);
    }
    let mut json = Vec::new();
    let mut text = String::new();
    for (_, run) in done {
        match run.report {
            Report::Json(object) => json.push(object.to_string()),
            Report::Text(block) => text.push_str(&block),
        }
    }
    if a.json {
        out(&format!("[{}]\n", json.join(",")))
    } else {
        out(&text)
    }
}

/// Splits `seeds` into one contiguous batch per worker thread of a pool of
/// `threads` (default: all cores), runs `train` on the batches in parallel and
/// returns every seed's result in the order of `seeds`.
fn map_batches<T: Send>(
    seeds: Vec<u64>,
    threads: Option<u64>,
    train: impl Fn(&[u64]) -> Vec<Result<T, Failure>> + Sync + Send,
) -> Result<SeedResults<T>, Failure> {
    on_threads(threads, || {
        let size = seeds
            .len()
            .div_ceil(rayon::current_num_threads().max(1))
            .max(1);
        let batches: Vec<Vec<(u64, Result<T, Failure>)>> = seeds
            .par_chunks(size)
            .map(|batch| batch.iter().copied().zip(train(batch)).collect())
            .collect();
        batches.into_iter().flatten().collect()
    })
}

/// A progress callback for one seed's training on a bar shared by the batch: it
/// advances the bar by the episodes done since its last call, every 100 episodes
/// and at the end.
pub(crate) fn progress(bar: &ProgressBar) -> impl FnMut(sk_facl::Progress) + '_ {
    let mut shown = 0;
    move |p: sk_facl::Progress| {
        if p.done.is_multiple_of(100) || p.done == p.total {
            bar.inc((p.done - shown) as u64);
            shown = p.done;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed_list::parse_seed_list;
    use clap::Parser;
    use sk_facl::{LearningConfig, Method, apollonius};

    #[derive(Debug, Parser)]
    struct Train {
        #[command(flatten)]
        args: TrainArgs,
    }

    /// `train --episodes 3 --seeds` followed by `rest`, parsed.
    fn three_episodes(rest: &[&str]) -> Train {
        let head = ["train", "--episodes", "3", "--seeds"];
        Train::try_parse_from(head.iter().chain(rest)).expect("valid flags")
    }

    #[test]
    fn the_files_of_the_seeds_that_finished_are_written_and_nothing_else() {
        let dir = tempfile::tempdir().expect("temp dir");
        let out = dir.path().join("runs");
        let folder = format!("{}/", out.display());
        let train = three_episodes(&["1-4", "--save", &folder, "--curve", &folder, "--quiet"]);
        let config = LearningConfig::project_default();
        let error = train_seeds(
            &train.args,
            |seed| Ok(config.build(Method::SkFacl, apollonius(), 2, seed)?),
            |seed, agent, _| {
                if seed == 2 || seed == 3 {
                    return Err(format!("seed {seed} diverged").into());
                }
                Ok(SeedRun {
                    report: Report::Text(format!("seed {seed}\n")),
                    curve: Some(format!("curve of {seed}\n")),
                    policy: Some(Learned::Pursuers(TeamPolicy::of(
                        &agent,
                        Method::SkFacl,
                        config,
                    )?)),
                })
            },
        )
        .expect_err("seeds 2 and 3 failed");
        assert_eq!(error.to_string(), "--seeds 1-4: seeds 2, 3 failed; seed 2");
        assert_eq!(std::fs::read_dir(&out).expect("the folder").count(), 4);
        for name in ["seed-1.csv", "seed-1.json", "seed-4.csv", "seed-4.json"] {
            assert!(out.join(name).is_file(), "{name}");
        }
        let curve = std::fs::read_to_string(out.join("seed-4.csv")).expect("a curve");
        assert_eq!(curve, "curve of 4\n");
        assert!(TeamPolicy::load(out.join("seed-1.json")).is_ok());
        // No seed finished: the folder is not created.
        let none = dir.path().join("none");
        let folder = format!("{}/", none.display());
        let train = three_episodes(&["5,7", "--save", &folder]);
        let error = train_seeds(
            &train.args,
            |_| Ok(()),
            |seed, (), _| Err(format!("seed {seed} diverged").into()),
        )
        .expect_err("every seed failed");
        assert_eq!(error.to_string(), "--seeds 5,7: seeds 5, 7 failed; seed 5");
        assert!(!none.exists());
    }

    #[test]
    fn a_failed_seed_is_named_and_the_others_finish() {
        let list = parse_seed_list("1-6").expect("a list");
        for threads in [1, 3] {
            let results = map_batches(list.seeds().collect(), Some(threads), |batch| {
                batch
                    .iter()
                    .map(|&seed| {
                        if seed % 3 == 0 {
                            Err(format!("diverged at {}", seed * 10).into())
                        } else {
                            Ok(seed * 10)
                        }
                    })
                    .collect()
            })
            .expect("a pool");
            let (done, error) = finished(&list, results);
            assert_eq!(done, vec![(1, 10), (2, 20), (4, 40), (5, 50)]);
            let error = error.expect("two seeds failed");
            assert_eq!(error.to_string(), "--seeds 1-6: seeds 3, 6 failed; seed 3");
            assert_eq!(
                error.source().map(ToString::to_string).as_deref(),
                Some("diverged at 30")
            );
        }
        let results = map_batches(vec![4], None, |batch| -> Vec<Result<(), Failure>> {
            batch.iter().map(|_| Err("no".into())).collect()
        })
        .expect("the global pool");
        let (done, error) = finished(&parse_seed_list("4").expect("a list"), results);
        assert!(done.is_empty());
        assert_eq!(
            error.map(|e| e.to_string()).as_deref(),
            Some("--seeds 4: seed 4 failed")
        );
    }
}
