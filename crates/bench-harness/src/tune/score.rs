//! What one run of a tuning sweep scores, and the scores of a candidate over its
//! seeds and pursuers.

use super::TuneResult;
use crate::Error;
use crate::run::{RunSpec, Stage};
use crate::sweep::Job;
use serde::{Deserialize, Serialize};
use sk_facl::{LearningConfig, Method};
use skfacl_pursuit_game::Scenario;

/// What one seed of a candidate scored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SeedScore {
    /// Training failed (for example a diverged learner): a bad candidate, not a
    /// failed search; it scores infinity.
    Diverged {
        /// Why training stopped.
        reason: String,
    },
    /// The final greedy evaluation, per pursuer.
    Finished {
        /// Per pursuer.
        pursuers: Vec<PursuerScore>,
    },
}

/// One pursuer's part of a [`SeedScore`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PursuerScore {
    /// Final greedy sampled minimum distance.
    pub min_distance: f64,
    /// Final greedy exact closest approach.
    pub min_distance_exact: f64,
    /// The worst sampled minimum distance over the final evaluation and the last
    /// quarter of the periodic ones.
    pub worst_tail: f64,
}

/// The jobs of one tuning candidate, `method` with `config` on `scenario`, at the
/// learning seeds `0..seeds` (keyed `key(seed)`), in seed order. The plan of every
/// tuning run: `episodes` of training, evaluated 20 times, then a final greedy
/// evaluation.
pub(super) fn tuning_jobs<'a, K>(
    seeds: usize,
    key: impl Fn(u64) -> K + 'a,
    scenario: &'a Scenario,
    method: Method,
    config: LearningConfig,
    episodes: usize,
) -> impl Iterator<Item = Job<K>> + 'a {
    (0..seeds as u64).map(move |seed| Job {
        key: key(seed),
        spec: RunSpec::new(scenario.clone(), method, config, seed)
            .trained(episodes, Some((episodes / 20).max(1))),
    })
}

/// Runs one tuning job into its [`SeedScore`].
pub(super) fn score_run(
    id: String,
    spec: &RunSpec,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SeedScore, Error> {
    let output = match spec.run(progress) {
        Ok(output) => output,
        // A diverged candidate is a bad candidate, not a failed search.
        Err(e) if e.stage == Stage::Train => {
            return Ok(SeedScore::Diverged {
                reason: sk_facl::Report(&e.source).to_string(),
            });
        }
        Err(e) => {
            return Err(Error::experiment(id, e.source));
        }
    };
    let (Some(report), Some(m)) = (&output.report, output.evaluations.first()) else {
        return Err(Error::MissingRun {
            id,
            reason: "a tuning run trains and evaluates",
        });
    };
    let tail = report.evaluations.len() * 3 / 4;
    let pursuers = m
        .pursuers
        .iter()
        .enumerate()
        .map(|(i, p)| PursuerScore {
            min_distance: p.min_distance,
            min_distance_exact: p.min_distance_exact,
            worst_tail: report.evaluations[tail..]
                .iter()
                .filter_map(|e| e.metrics.pursuers.get(i))
                .map(|q| q.min_distance)
                .fold(p.min_distance, f64::max),
        })
        .collect();
    Ok(SeedScore::Finished { pursuers })
}

/// A candidate's [`TuneResult`] from its seeds' scores, in seed order.
pub(super) fn candidate_result<'a>(
    method: Method,
    candidate: usize,
    config: LearningConfig,
    seeds: impl IntoIterator<Item = &'a SeedScore>,
) -> TuneResult {
    let mut finals = Vec::new();
    let mut finals_exact = Vec::new();
    let mut scores = Vec::new();
    for seed in seeds {
        match seed {
            SeedScore::Diverged { .. } => {
                finals.push(f64::INFINITY);
                finals_exact.push(f64::INFINITY);
                scores.push(f64::INFINITY);
            }
            SeedScore::Finished { pursuers } => {
                for p in pursuers {
                    finals.push(p.min_distance);
                    finals_exact.push(p.min_distance_exact);
                    scores.push(p.worst_tail);
                }
            }
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    TuneResult {
        method,
        candidate,
        config,
        score: mean(&scores),
        mean_final: mean(&finals),
        mean_final_exact: mean(&finals_exact),
        worst_final: finals.iter().copied().fold(0.0, f64::max),
    }
}

/// Groups `rows` (one per job, in job order) into one [`TuneResult`] per
/// candidate: consecutive jobs of the same method and candidate.
pub(super) fn group<K: Copy>(
    jobs: &[Job<K>],
    rows: &[SeedScore],
    candidate: impl Fn(K) -> (Method, usize),
) -> Vec<TuneResult> {
    let mut results: Vec<TuneResult> = Vec::new();
    let mut start = 0;
    while start < jobs.len() {
        let id = candidate(jobs[start].key);
        let end = start
            + jobs[start..]
                .iter()
                .take_while(|j| candidate(j.key) == id)
                .count();
        results.push(candidate_result(
            id.0,
            id.1,
            jobs[start].spec.config,
            &rows[start..end],
        ));
        start = end;
    }
    results
}

/// Implements [`JobKey`](crate::sweep::JobKey) for the key of a tuning sweep
/// named `$sweep`: every run is scored by [`score_run`], into a [`SeedScore`].
macro_rules! scored_key {
    ($key:ty, $sweep:literal) => {
        impl $crate::sweep::JobKey for $key {
            type Row = $crate::tune::score::SeedScore;

            fn run(
                job: &$crate::sweep::Job<Self>,
                progress: &(dyn Fn(u64) + Sync),
            ) -> Result<Self::Row, $crate::Error> {
                $crate::tune::score::score_run(job.key.to_string(), &job.spec, progress)
            }

            const SWEEP: &'static str = $sweep;
        }
    };
}
pub(super) use scored_key;
