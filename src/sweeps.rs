//! The sweep commands: `reproduce`, `study`, `tune`, `claims`, and the three that
//! split a sweep for an external scheduler, `jobs`, `run-job` and `collect`.
//!
//! Each sweep's options are one set of flags ([`ReproduceSweep`], ...) shared by
//! the sweep's own command, by `jobs <sweep>` and by `collect <sweep>`, so the
//! three always mean the same runs. The work a sweep asks for is checked against
//! the limits before any job is listed.

use crate::limits::{Work, curve_bytes, evaluation_bytes, evaluations, product, trajectory_bytes};
use crate::output::{Failure, check_output_folder, out, progress_bar, wrote};
use crate::pool::on_threads;
use crate::scenarios::episode_steps;
use clap::{Args, Subcommand};
use sk_facl::{FaclBase, Method};
use skfacl_bench_harness::claims::ClaimsOptions;
use skfacl_bench_harness::jobs::AnyJob;
use skfacl_bench_harness::reproduce::ReproduceOptions;
use skfacl_bench_harness::run::RunSpec;
use skfacl_bench_harness::study::{StudyOptions, eq25_readings};
use skfacl_bench_harness::sweep::{self, Sweep};
use skfacl_bench_harness::tune::{self, AblationOptions, TuneOptions, TuneResult};
use skfacl_pursuit_game::Scenario;
use std::io::{BufRead, Read as _};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Flags of every command that runs a sweep in this process.
#[derive(Debug, Args)]
pub(crate) struct RunFlags {
    /// Reuse the results of runs already in the output folder (`OUT/runs/`, written
    /// as each run completes) and run only the others; a result of another
    /// configuration or version is an error. The summary is the same, byte for
    /// byte, as that of an uninterrupted run.
    #[arg(long)]
    resume: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// The runs of `skfacl reproduce`.
#[derive(Debug, Args)]
pub(crate) struct ReproduceSweep {
    /// Fewer episodes and seeds (a first look; what CI runs).
    #[arg(long)]
    quick: bool,
    /// Training episodes per learning run (default: 50000, or 400 with --quick; every
    /// run together within the limit of 10^10 simulated steps per command).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    episodes: Option<u64>,
    /// Learning seeds per method in Case 2 (default: 3, or 2 with --quick).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100))]
    seeds: Option<u64>,
}

#[derive(Debug, Args)]
pub(crate) struct ReproduceArgs {
    #[command(flatten)]
    sweep: ReproduceSweep,
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
    threads: Option<u64>,
    #[command(flatten)]
    run: RunFlags,
}

/// The runs of `skfacl study`.
#[derive(Debug, Args)]
pub(crate) struct StudySweep {
    /// Checkpoints (training episodes) at which the greedy policy is evaluated (every
    /// run together within the limit of 10^10 simulated steps per command).
    #[arg(long, value_delimiter = ',', default_value = "1000,5000,10000,50000")]
    checkpoints: Vec<usize>,
    /// Learning seeds per reading and method.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=100))]
    seeds: u64,
}

#[derive(Debug, Args)]
pub(crate) struct StudyArgs {
    #[command(flatten)]
    sweep: StudySweep,
    /// Output directory (eq25_study.md, eq25_study.csv).
    #[arg(long, default_value = "results/study")]
    out: PathBuf,
    #[command(flatten)]
    run: RunFlags,
}

/// The runs of `skfacl tune`.
#[derive(Debug, Args)]
pub(crate) struct TuneSweep {
    /// Random candidates (the paper's and the default configuration are added).
    #[arg(long, default_value_t = 24)]
    trials: usize,
    /// Training episodes per candidate and seed (all of trials x methods x seeds x
    /// episodes within the limit of 10^10 simulated steps per command).
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..))]
    episodes: u64,
    /// Seeds per candidate.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..=100))]
    seeds: u64,
    /// Seed of the search.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Run the single-factor ablations around the default instead of the search.
    #[arg(long)]
    ablation: bool,
}

#[derive(Debug, Args)]
pub(crate) struct TuneArgs {
    #[command(flatten)]
    sweep: TuneSweep,
    /// Output directory (tune.md, tune.csv, tune.json; ablation.md, ablation.json).
    #[arg(long, default_value = "results/tune")]
    out: PathBuf,
    #[command(flatten)]
    run: RunFlags,
}

/// The runs of `skfacl claims`.
#[derive(Debug, Args)]
pub(crate) struct ClaimsSweep {
    /// Seeds per method.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=100))]
    seeds: u64,
    /// Episodes of the convergence check.
    #[arg(long, default_value_t = 50_000, value_parser = clap::value_parser!(u64).range(1..))]
    episodes: u64,
    /// Episodes of the stability check (every check together within the limit of
    /// 10^10 simulated steps per command).
    #[arg(long, default_value_t = 200_000, value_parser = clap::value_parser!(u64).range(1..))]
    long_episodes: u64,
    /// Greedy evaluation period (must divide both episode counts).
    #[arg(long, default_value_t = 500, value_parser = clap::value_parser!(u64).range(1..))]
    eval_every: u64,
    /// Held-out starts of the generalisation check.
    #[arg(long, default_value_t = 100)]
    held_out: usize,
    /// `tune.json` of `skfacl tune`: each method then uses its best configuration
    /// from that search (the same budget for every method); otherwise every method
    /// uses the default configuration.
    #[arg(long)]
    tuned: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub(crate) struct ClaimsArgs {
    #[command(flatten)]
    sweep: ClaimsSweep,
    /// Output directory (claims.md, claims.json).
    #[arg(long, default_value = "results/claims")]
    out: PathBuf,
    #[command(flatten)]
    run: RunFlags,
}

/// A sweep and its options, for `jobs` and `collect`.
#[derive(Debug, Subcommand)]
pub(crate) enum SweepChoice {
    /// The runs of `skfacl reproduce` (same options).
    Reproduce(ReproduceSweep),
    /// The runs of `skfacl study` (same options).
    Study(StudySweep),
    /// The runs of `skfacl tune` (same options; `--ablation` for the ablation).
    Tune(TuneSweep),
    /// The runs of `skfacl claims` (same options).
    Claims(ClaimsSweep),
}

#[derive(Debug, Args)]
#[command(subcommand_value_name = "SWEEP", subcommand_help_heading = "Sweeps")]
pub(crate) struct JobsArgs {
    #[command(subcommand)]
    sweep: SweepChoice,
}

#[derive(Debug, Args)]
pub(crate) struct RunJobArgs {
    /// The sweep's output folder; the result goes to `OUT/runs/<id>.json`
    /// (atomically, so concurrent jobs and a kill never leave a partial file).
    #[arg(long)]
    out: PathBuf,
    /// Keep a valid result already there instead of running the job again.
    #[arg(long)]
    resume: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Debug, Args)]
#[command(subcommand_value_name = "SWEEP", subcommand_help_heading = "Sweeps")]
pub(crate) struct CollectArgs {
    #[command(subcommand)]
    sweep: SweepChoice,
    /// The sweep's output folder, holding every run's result in `OUT/runs/`
    /// (default: the sweep command's default folder).
    #[arg(long, global = true)]
    out: Option<PathBuf>,
}

/// The sweep's options from its flags, after the work they ask for is checked.
enum Options {
    Reproduce(ReproduceOptions),
    Study(StudyOptions),
    Tune(TuneOptions),
    Ablation(AblationOptions),
    Claims(Box<ClaimsOptions>),
}

impl SweepChoice {
    fn options(&self) -> Result<Options, Failure> {
        Ok(match self {
            SweepChoice::Reproduce(s) => Options::Reproduce(reproduce_options(s)?),
            SweepChoice::Study(s) => Options::Study(study_options(s)?),
            SweepChoice::Tune(s) => tune_options(s)?,
            SweepChoice::Claims(s) => Options::Claims(Box::new(claims_options(s)?)),
        })
    }

    fn default_out(&self) -> &'static str {
        match self {
            SweepChoice::Reproduce(_) => "results",
            SweepChoice::Study(_) => "results/study",
            SweepChoice::Tune(_) => "results/tune",
            SweepChoice::Claims(_) => "results/claims",
        }
    }
}

fn reproduce_options(s: &ReproduceSweep) -> Result<ReproduceOptions, Failure> {
    let mut options = if s.quick {
        ReproduceOptions::quick()
    } else {
        ReproduceOptions::full()
    };
    if let Some(e) = s.episodes {
        options.episodes = usize::try_from(e)?;
    }
    if let Some(seeds) = s.seeds {
        options.seeds = usize::try_from(seeds)?;
    }
    let mut work = Work::default();
    for job in skfacl_bench_harness::reproduce::jobs(&options)? {
        work.add_run(&job.spec, true);
    }
    work.check(&format!(
        "--episodes {} with --seeds {}",
        options.episodes, options.seeds
    ))?;
    Ok(options)
}

fn study_options(s: &StudySweep) -> Result<StudyOptions, Failure> {
    if s.checkpoints.is_empty() || s.checkpoints.contains(&0) {
        return Err("--checkpoints: give positive episode counts, e.g. 1000,5000".into());
    }
    let episodes = s.checkpoints.iter().copied().max().unwrap_or(0) as u64;
    let runs = eq25_readings().len() as u64 * 3 * s.seeds;
    // Each run evaluates at every multiple of the checkpoints' greatest common divisor.
    let period = s.checkpoints.iter().fold(0, |g, &c| gcd(g, c as u128));
    let evals = evaluations(u128::from(episodes), Some(period));
    let case2 = Scenario::case2();
    let (steps, pursuers) = (case2.num_steps() as u128, case2.pursuers.len());
    Work {
        steps: product(&[u128::from(runs), u128::from(episodes) + evals, steps])
            .saturating_add(steps),
        bytes: product(&[
            u128::from(runs),
            product(&[u128::from(episodes), curve_bytes(pursuers, false)])
                .saturating_add(product(&[evals, evaluation_bytes(pursuers, false)])),
        ]),
    }
    .check(&format!(
        "--checkpoints {} with --seeds {}",
        episodes, s.seeds
    ))?;
    Ok(StudyOptions {
        checkpoints: s.checkpoints.clone(),
        seeds: usize::try_from(s.seeds)?,
    })
}

fn gcd(a: u128, b: u128) -> u128 {
    if b == 0 { a } else { gcd(b, a % b) }
}

fn tune_options(s: &TuneSweep) -> Result<Options, Failure> {
    // Search: every candidate (the trials, the paper's, the default) for three
    // methods; ablation: one SK-FACL run per ablation. Each over every seed.
    let (candidates, what) = if s.ablation {
        (
            tune::ablations().len() as u128,
            format!(
                "--ablation with --seeds {} --episodes {}",
                s.seeds, s.episodes
            ),
        )
    } else {
        (
            3 * (s.trials as u128 + 2),
            format!(
                "--trials {} with --seeds {} --episodes {}",
                s.trials, s.seeds, s.episodes
            ),
        )
    };
    let case2 = Scenario::case2();
    let (steps, pursuers) = (case2.num_steps() as u128, case2.pursuers.len());
    let episodes = u128::from(s.episodes);
    let evals = evaluations(episodes, Some((episodes / 20).max(1)));
    let runs = product(&[candidates, u128::from(s.seeds)]);
    Work {
        steps: product(&[runs, episodes + evals + 1, steps]),
        // Each result also becomes a CSV line, a JSON object and a table row.
        bytes: product(&[
            runs,
            product(&[episodes, curve_bytes(pursuers, false)])
                .saturating_add(product(&[evals, evaluation_bytes(pursuers, false)])),
        ])
        .saturating_add(product(&[
            candidates,
            std::mem::size_of::<TuneResult>() as u128 + 4096,
        ])),
    }
    .check(&what)?;
    let (episodes, seeds) = (usize::try_from(s.episodes)?, usize::try_from(s.seeds)?);
    Ok(if s.ablation {
        Options::Ablation(AblationOptions {
            episodes,
            seeds,
            scenario: Scenario::case2(),
        })
    } else {
        Options::Tune(TuneOptions {
            methods: vec![
                Method::SkFacl,
                Method::Facl(FaclBase::LineOfSight),
                Method::Facl(FaclBase::Absolute),
            ],
            trials: s.trials,
            episodes,
            seeds,
            seed: s.seed,
            scenario: Scenario::case2(),
        })
    })
}

fn claims_options(s: &ClaimsSweep) -> Result<ClaimsOptions, Failure> {
    if !s.episodes.is_multiple_of(s.eval_every) || !s.long_episodes.is_multiple_of(s.eval_every) {
        return Err(format!(
            "--eval-every {} must divide --episodes {} and --long-episodes {}",
            s.eval_every, s.episodes, s.long_episodes
        )
        .into());
    }
    let case2 = Scenario::case2();
    let (steps, pursuers) = (case2.num_steps() as u128, case2.pursuers.len());
    let (episodes, long) = (u128::from(s.episodes), u128::from(s.long_episodes));
    let every = Some(u128::from(s.eval_every));
    let (evals, long_evals) = (evaluations(episodes, every), evaluations(long, every));
    let seeds = u128::from(s.seeds);
    // Per seed: one long stability run and three runs of --episodes, evaluated
    // periodically; then three generalisation runs of --episodes, four methods on
    // --held-out starts, and two knowledge-control references.
    let trained = product(&[seeds, long + 3 * episodes]).saturating_add(3 * episodes);
    let evaluated = product(&[seeds, long_evals + 3 * evals]);
    let held_out = product(&[4, s.held_out as u128]);
    Work {
        steps: product(&[
            trained
                .saturating_add(evaluated)
                .saturating_add(held_out)
                .saturating_add(2),
            steps,
        ]),
        bytes: product(&[trained, curve_bytes(pursuers, false)])
            .saturating_add(product(&[evaluated, evaluation_bytes(pursuers, true)]))
            .saturating_add(product(&[held_out, curve_bytes(pursuers, false)])),
    }
    .check(&format!(
        "--episodes {} with --long-episodes {} --seeds {} --eval-every {} --held-out {}",
        s.episodes, s.long_episodes, s.seeds, s.eval_every, s.held_out
    ))?;
    let defaults = ClaimsOptions::full();
    let (sk_config, facl_los_config, facl_abs_config) = match &s.tuned {
        None => (
            defaults.sk_config,
            defaults.facl_los_config,
            defaults.facl_abs_config,
        ),
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("--tuned: cannot read `{}`: {e}", path.display()))?;
            let results: Vec<TuneResult> = serde_json::from_str(&text).map_err(|e| {
                format!(
                    "--tuned: `{}` is not the tune.json of `skfacl tune`: {e}",
                    path.display()
                )
            })?;
            let best = |method: Method| {
                tune::best(&results, method)
                    .map(|r| r.config)
                    .ok_or_else(|| {
                        format!(
                            "--tuned: `{}` has no result for {}",
                            path.display(),
                            method.name()
                        )
                    })
            };
            (
                best(Method::SkFacl)?,
                best(Method::Facl(FaclBase::LineOfSight))?,
                best(Method::Facl(FaclBase::Absolute))?,
            )
        }
    };
    Ok(ClaimsOptions {
        sk_config,
        facl_los_config,
        facl_abs_config,
        seeds: usize::try_from(s.seeds)?,
        episodes: usize::try_from(s.episodes)?,
        long_episodes: usize::try_from(s.long_episodes)?,
        eval_every: usize::try_from(s.eval_every)?,
        held_out: s.held_out,
    })
}

impl Work {
    /// Adds one run: its episodes, and what it records (a trajectory, the curve,
    /// the periodic evaluations as JSON when `json`).
    fn add_run(&mut self, spec: &RunSpec, json: bool) {
        let steps = spec.scenario.num_steps() as u128;
        let pursuers = spec.scenario.pursuers.len();
        let plan = &spec.plan;
        let (episodes, evals) = plan.training.map_or((0, 0), |t| {
            let episodes = t.episodes as u128;
            (
                episodes,
                evaluations(episodes, t.eval_every.map(|k| k as u128)),
            )
        });
        self.add(
            product(&[plan.simulated_episodes(), steps]),
            product(&[episodes, curve_bytes(pursuers, false)])
                .saturating_add(product(&[evals, evaluation_bytes(pursuers, json)]))
                .saturating_add(trajectory_bytes(steps + 1, pursuers, plan.record)),
        );
    }
}

/// What a sweep command does with its options.
#[derive(Debug, Clone, Copy)]
enum How {
    /// Run every job here (reusing stored results with `resume`).
    Run { resume: bool, quiet: bool },
    /// Assemble from the stored results alone.
    Collect,
}

/// Runs or collects `options` into `out`; returns the output and the seconds taken.
fn drive<S: Sweep>(
    options: &S,
    out: &Path,
    how: How,
    what: &str,
) -> Result<(S::Output, f64), Failure> {
    let start = Instant::now();
    let output = match how {
        How::Run { resume, quiet } => {
            let total = sweep::total_episodes(&options.jobs()?);
            let bar = progress_bar(total, quiet, what);
            let output = sweep::execute(options, out, resume, &|n| bar.inc(n))?;
            bar.finish_and_clear();
            output
        }
        How::Collect => sweep::collect(options, out)?,
    };
    wrote(out);
    Ok((output, start.elapsed().as_secs_f64()))
}

/// The report of a sweep that writes one table: `4 rows in 1.2 s: out/table.md`.
fn table_line(count: usize, what: &str, seconds: f64, table: &Path) -> String {
    format!("{count} {what} in {seconds:.1} s: {}\n", table.display())
}

/// Runs or collects a sweep and prints its one-line report.
fn report(options: &Options, out: &Path, how: How) -> Result<(), Failure> {
    let line = match options {
        Options::Reproduce(o) => {
            let (repro, seconds) = drive(o, out, how, "reproduce")?;
            format!(
                "wrote {} files to {} in {seconds:.1} s ({} runs)\n{}\n",
                repro.files.len(),
                out.display(),
                repro.runs.len(),
                out.join("summary.md").display()
            )
        }
        Options::Study(o) => {
            let (rows, seconds) = drive(o, out, how, "eq. 25 study")?;
            table_line(rows.len(), "rows", seconds, &out.join("eq25_study.md"))
        }
        Options::Tune(o) => {
            let (results, seconds) = drive(o, out, how, "tune")?;
            table_line(results.len(), "results", seconds, &out.join("tune.md"))
        }
        Options::Ablation(o) => {
            let (rows, seconds) = drive(o, out, how, "ablation")?;
            table_line(rows.len(), "ablations", seconds, &out.join("ablation.md"))
        }
        Options::Claims(o) => {
            let (_, seconds) = drive(o.as_ref(), out, how, "claims")?;
            format!(
                "done in {seconds:.1} s: {}\n",
                out.join("claims.md").display()
            )
        }
    };
    super::out(&line)
}

impl RunFlags {
    fn how(&self) -> How {
        How::Run {
            resume: self.resume,
            quiet: self.quiet,
        }
    }
}

pub(crate) fn run_reproduce(a: &ReproduceArgs) -> Result<(), Failure> {
    check_output_folder("--out", &a.out)?;
    let options = Options::Reproduce(reproduce_options(&a.sweep)?);
    let how = a.run.how();
    on_threads(a.threads, || report(&options, &a.out, how))?
}

pub(crate) fn run_study(a: &StudyArgs) -> Result<(), Failure> {
    check_output_folder("--out", &a.out)?;
    report(
        &Options::Study(study_options(&a.sweep)?),
        &a.out,
        a.run.how(),
    )
}

pub(crate) fn run_tune(a: &TuneArgs) -> Result<(), Failure> {
    check_output_folder("--out", &a.out)?;
    report(&tune_options(&a.sweep)?, &a.out, a.run.how())
}

pub(crate) fn run_claims(a: &ClaimsArgs) -> Result<(), Failure> {
    check_output_folder("--out", &a.out)?;
    let options = Options::Claims(Box::new(claims_options(&a.sweep)?));
    report(&options, &a.out, a.run.how())
}

/// `skfacl jobs <sweep>`: every run of the sweep as one JSON line.
pub(crate) fn run_jobs(a: &JobsArgs) -> Result<(), Failure> {
    let lines = match a.sweep.options()? {
        Options::Reproduce(o) => sweep::job_lines(&o)?,
        Options::Study(o) => sweep::job_lines(&o)?,
        Options::Tune(o) => sweep::job_lines(&o)?,
        Options::Ablation(o) => sweep::job_lines(&o)?,
        Options::Claims(o) => sweep::job_lines(o.as_ref())?,
    };
    let mut text = String::new();
    for line in lines {
        // Every line is a JSON object (`{"sweep":...}`): the version goes first.
        let fields = line
            .strip_prefix('{')
            .ok_or_else(|| format!("internal error: a job line that is not an object: {line}"))?;
        text.push_str(&format!("{{\"{VERSION_FIELD}\":\"{VERSION}\",{fields}\n"));
    }
    out(&text)
}

/// The field of a job line that names the version of skfacl that listed it.
const VERSION_FIELD: &str = "skfacl";

/// The version of this build, which `jobs` writes into each line and `run-job`
/// requires: the same line may mean another run, or other numbers, in another
/// version.
const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Reads one job line of `skfacl jobs`, refusing a line of another version (or of
/// none) with a message that says which.
fn job_of_this_version(text: &str) -> Result<AnyJob, String> {
    let mut fields: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(text).map_err(|e| format!("not a job line of `skfacl jobs` ({e})"))?;
    match fields.remove(VERSION_FIELD) {
        Some(serde_json::Value::String(v)) if v == VERSION => {}
        Some(other) => {
            return Err(format!(
                "a job of skfacl {other} (field \"{VERSION_FIELD}\"); this is skfacl {VERSION}: \
                 list the jobs again with this version's `skfacl jobs`, or run them with that version"
            ));
        }
        None => {
            return Err(format!(
                "no field \"{VERSION_FIELD}\" (the version of skfacl that listed the job); \
                 this is skfacl {VERSION}: list the jobs with `skfacl jobs`, whose lines carry \
                 \"{VERSION_FIELD}\":\"{VERSION}\""
            ));
        }
    }
    let rest = serde_json::to_string(&fields).map_err(|e| e.to_string())?;
    AnyJob::from_line(&rest).map_err(|e| e.to_string())
}

/// `skfacl collect <sweep> --out DIR`: the sweep's files from its stored results.
pub(crate) fn run_collect(a: &CollectArgs) -> Result<(), Failure> {
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(a.sweep.default_out()));
    let options = a.sweep.options()?;
    report(&options, &dir, How::Collect)
}

/// At most this many bytes per line of `run-job`'s input (a job line is a few KB).
const MAX_JOB_LINE: usize = 16 << 20;

/// `skfacl run-job --out DIR`: runs each job line on standard input.
pub(crate) fn run_run_job(a: &RunJobArgs) -> Result<(), Failure> {
    check_output_folder("--out", &a.out)?;
    let mut input = std::io::stdin().lock();
    let mut line = Vec::new();
    let mut ran = 0;
    for number in 1.. {
        line.clear();
        let read = (&mut input)
            .take(MAX_JOB_LINE as u64 + 1)
            .read_until(b'\n', &mut line)
            .map_err(|e| format!("cannot read standard input: {e}"))?;
        if read == 0 {
            break;
        }
        if line.len() > MAX_JOB_LINE {
            return Err(format!(
                "standard input, line {number}: longer than {} MiB; give one line of `skfacl jobs`",
                MAX_JOB_LINE >> 20
            )
            .into());
        }
        let text = String::from_utf8_lossy(&line);
        if text.trim().is_empty() {
            continue;
        }
        let job = job_of_this_version(text.trim())
            .map_err(|e| format!("standard input, line {number}: {e}"))?;
        let id = job.id();
        check_job(job.spec(), &format!("job {id}"))?;
        let bar = progress_bar(job.spec().plan.episodes() as u64, a.quiet, &id);
        let start = Instant::now();
        let done = job.run(&a.out, a.resume, &|n| bar.inc(n))?;
        bar.finish_and_clear();
        ran += 1;
        if done.reused {
            out(&format!("{id}: kept {}\n", done.path.display()))?;
        } else {
            wrote(&done.path);
            out(&format!(
                "{id} in {:.1} s: {}\n",
                start.elapsed().as_secs_f64(),
                done.path.display()
            ))?;
        }
    }
    if ran == 0 {
        return Err(
            "no job on standard input; pipe in a line of `skfacl jobs <sweep>`, e.g. \
             `skfacl jobs reproduce --quick | head -1 | skfacl run-job --out results`"
                .into(),
        );
    }
    Ok(())
}

/// The limits for one job line, which may come from anywhere.
fn check_job(spec: &RunSpec, what: &str) -> Result<(), Failure> {
    // The scenario's own check, its steps-per-episode limit included.
    episode_steps(&spec.scenario, what)?;
    let mut work = Work::default();
    work.add_run(spec, true);
    work.check(what)
}
