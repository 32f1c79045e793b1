//! What one run of the reproduction leaves behind, and how a job runs into it.

use super::key::{Case, ConfigName, ReproduceKey, seed_of};
use crate::Error;
use crate::run::EvaluationPoint;
use crate::sweep::{Job, JobKey, method_name};
use serde::{Deserialize, Serialize};
use sk_facl::Method;
use skfacl_pursuit_game::{DvReading, EpisodeMetrics, Trajectory};

/// Per-pursuer result of a greedy evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PursuerResult {
    /// Sampled minimum distance (at the step instants).
    pub min_distance: f64,
    /// Exact closest approach between the step instants.
    pub min_distance_exact: f64,
    /// Time of the sampled minimum (s).
    pub time_of_min: f64,
    /// Capture time, if a capture distance was set and reached.
    pub captured_at: Option<f64>,
}

fn pursuer_results(m: &EpisodeMetrics) -> Vec<PursuerResult> {
    m.pursuers
        .iter()
        .map(|p| PursuerResult {
            min_distance: p.min_distance,
            min_distance_exact: p.min_distance_exact,
            time_of_min: p.time_of_min,
            captured_at: p.captured_at,
        })
        .collect()
}

/// The result of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// The run.
    #[serde(rename = "id")]
    pub key: ReproduceKey,
    /// The run's case.
    pub case: Case,
    /// The method (`kc`, `sk-facl`, `facl-los`, `facl-abs` in JSON).
    #[serde(with = "method_name")]
    pub method: Method,
    /// Configuration name, for learning methods.
    pub config: Option<ConfigName>,
    /// Delta v reading.
    pub reading: DvReading,
    /// Delta v fraction.
    pub dv: f64,
    /// Learning seed.
    pub seed: u64,
    /// Training episodes.
    pub episodes: usize,
    /// Greedy evaluation after training.
    pub pursuers: Vec<PursuerResult>,
    /// Greedy evaluations during training.
    pub evaluations: Vec<EvaluationPoint>,
    /// Training-episode minimum distance per pursuer, averaged over blocks of
    /// `curve_block` episodes.
    pub curve: Vec<Vec<f64>>,
    /// Episodes per block of `curve`.
    pub curve_block: usize,
    /// Trained with the guard: per pursuer, the training episode of the policy it
    /// deployed (0: the guide).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deployed_from: Option<Vec<usize>>,
    /// The final greedy trajectory, when recorded (not in `summary.json`; in
    /// `trajectories/<id>.csv` and in the run's result file).
    #[serde(skip)]
    pub trajectory: Option<Trajectory>,
}

impl RunResult {
    /// What `job` says of its result before it runs (its key, case, method,
    /// configuration, reading, speed error and seed), with nothing measured: no
    /// episodes, pursuers, evaluations, curve or trajectory.
    pub(super) fn of_job(job: &Job<ReproduceKey>) -> Self {
        RunResult {
            key: job.key,
            case: job.key.case(),
            method: job.spec.method,
            config: job.key.config(),
            reading: job.spec.scenario.delta_v.reading,
            dv: job.spec.scenario.delta_v.fraction,
            seed: job.spec.seed,
            episodes: 0,
            pursuers: Vec::new(),
            evaluations: Vec::new(),
            curve: Vec::new(),
            curve_block: 1,
            deployed_from: None,
            trajectory: None,
        }
    }
}

/// What one run of the reproduction leaves in `runs/<id>.json`: its result and
/// its trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The result (its `trajectory` left out).
    pub result: RunResult,
    /// The final greedy trajectory, when recorded.
    pub trajectory: Option<Trajectory>,
}

/// Number of points kept of a training curve.
const CURVE_POINTS: usize = 500;

impl JobKey for ReproduceKey {
    type Row = RunRecord;

    fn run(job: &Job<Self>, progress: &(dyn Fn(u64) + Sync)) -> Result<RunRecord, Error> {
        let output = job.run_spec(progress)?;
        let metrics = output.evaluations.first().ok_or(Error::MissingRun {
            id: job.key.to_string(),
            reason: "the plan has no evaluation after training",
        })?;
        let episodes = job.spec.plan.episodes();
        let curve_block = (episodes / CURVE_POINTS).max(1);
        // Case 3's turning runs keep no learning curve (no figure shows one).
        let report = output
            .report
            .as_ref()
            .filter(|_| !matches!(job.key, ReproduceKey::Case3Turn { .. }));
        let (evaluations, curve) = match report {
            Some(report) => (
                report
                    .evaluations
                    .iter()
                    .map(|e| EvaluationPoint::of(e.episode, &e.metrics))
                    .collect(),
                report
                    .curve
                    .miss
                    .iter()
                    .map(|c| {
                        c.chunks(curve_block)
                            .map(|b| b.iter().sum::<f64>() / b.len() as f64)
                            .collect()
                    })
                    .collect(),
            ),
            None => (
                Vec::new(),
                vec![Vec::new(); job.spec.scenario.pursuers.len()],
            ),
        };
        Ok(RunRecord {
            result: RunResult {
                episodes,
                pursuers: pursuer_results(metrics),
                evaluations,
                curve,
                curve_block,
                deployed_from: output.deployed_from,
                ..RunResult::of_job(job)
            },
            trajectory: output.trajectory,
        })
    }

    const SWEEP: &'static str = "reproduce";
}

/// One number the paper reports, and ours.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// What is compared.
    pub quantity: String,
    /// Where the paper reports it.
    pub source: String,
    /// The paper's value.
    pub paper: f64,
    /// Ours, sampled at the step instants (mean over seeds where there are several).
    pub ours: f64,
    /// Ours, exact closest approach.
    pub ours_exact: f64,
    /// Range of ours over seeds, where there are several.
    pub ours_range: Option<(f64, f64)>,
    /// The readings behind ours.
    pub reading: String,
}

/// Minimum distance of `pursuer` in `run`, sampled and exact; a run with fewer
/// pursuers than the paper's quantity has is an error.
pub(super) fn distance(run: &RunResult, pursuer: usize) -> Result<(f64, f64), Error> {
    run.pursuers
        .get(pursuer)
        .map(|p| (p.min_distance, p.min_distance_exact))
        .ok_or_else(|| Error::MissingRun {
            id: run.key.to_string(),
            reason: "it has fewer pursuers than the paper's quantity",
        })
}

/// Everything a reproduction wrote.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reproduction {
    /// Episodes per learning run.
    pub episodes: usize,
    /// Learning seeds in Case 2.
    pub seeds: usize,
    /// Seeds per Fig. 17 point.
    pub sweep_seeds: usize,
    /// Every run, in job order.
    pub runs: Vec<RunResult>,
    /// The paper's numbers next to ours.
    pub comparison: Vec<Comparison>,
    /// Files written (relative to the output directory).
    pub files: Vec<String>,
}

/// The run `key`, which the summary needs.
pub(super) fn need(runs: &[RunResult], key: ReproduceKey) -> Result<&RunResult, Error> {
    runs.iter()
        .find(|r| r.key == key)
        .ok_or_else(|| Error::MissingRun {
            id: key.to_string(),
            reason: "the summary needs it, but the sweep has no such run",
        })
}

/// The runs of every seed of one run (at least one): those whose key is
/// `of_seed(seed)` for their seed ([`seed_of`]), `what` naming them for the error.
pub(super) fn every_seed<'a>(
    runs: &'a [RunResult],
    what: &str,
    of_seed: impl Fn(u64) -> ReproduceKey,
) -> Result<Vec<&'a RunResult>, Error> {
    let chosen: Vec<&RunResult> = runs
        .iter()
        .filter(|r| r.key == of_seed(seed_of(r.key)))
        .collect();
    if chosen.is_empty() {
        return Err(Error::MissingRun {
            id: what.to_owned(),
            reason: "the summary needs these runs, but the sweep has none",
        });
    }
    Ok(chosen)
}
