//! Guarded training of a batch: each run keeps its own guard (reference,
//! validations, deployment), the training itself is batched.

use super::pursuit::train_pursuit_batch_with_hook;
use super::{Bank, BatchResult, BatchRun};
use crate::Error;
use crate::config::Agent;
use crate::guard::{GuardParams, GuardRun, Guarded, MissScore};
use crate::learners::AnyLearner;
use crate::train::Progress;
use skfacl_pursuit_game::{EpisodeMetrics, PursuitGame};

/// [`train_guarded`](crate::train_guarded) for every run of a batch of the pursuit
/// game, the training batched as in [`train_pursuit_batch`](super::train_pursuit_batch):
/// each run's result has the bits of `train_guarded` on that run alone (tested).
///
/// # Errors
/// [`Unbatchable`](super::Unbatchable) when the learners cannot share lanes (nothing is run then);
/// each run's own errors in its entry.
pub fn train_guarded_pursuit_batch(
    runs: &mut [BatchRun<'_, Agent, PursuitGame>],
    guard: &GuardParams,
    progress: impl FnMut(usize, Progress),
) -> BatchResult<Guarded<EpisodeMetrics, AnyLearner>> {
    // Refused before any validation runs.
    Bank::new(runs)?;
    let mut results: Vec<Option<Result<Guarded<EpisodeMetrics, AnyLearner>, Error>>> =
        runs.iter().map(|_| None).collect();
    let mut guards = Vec::new();
    let mut index = Vec::new();
    for (r, run) in runs.iter_mut().enumerate() {
        match GuardRun::begin(run.agent, run.env, guard, &MissScore) {
            Ok(g) => {
                guards.push(g);
                index.push(r);
            }
            Err(e) => results[r] = Some(Err(e)),
        }
    }
    let episodes: Vec<usize> = index.iter().map(|&r| runs[r].config.episodes).collect();
    let mut live: Vec<BatchRun<'_, Agent, PursuitGame>> = runs
        .iter_mut()
        .enumerate()
        .filter(|(r, _)| results[*r].is_none())
        .map(|(_, run)| BatchRun {
            agent: &mut *run.agent,
            env: &mut *run.env,
            config: run.config,
        })
        .collect();
    let mut progress = progress;
    let reports = {
        let guards = std::cell::RefCell::new(&mut guards);
        train_pursuit_batch_with_hook(
            &mut live,
            |k, p| progress(index[k], p),
            |k, done| guards.borrow()[k].due(done, episodes[k]),
            |k, done, agent, env| guards.borrow_mut()[k].check(done, agent, env, &MissScore),
        )?
    };
    for (((k, report), g), run) in reports.into_iter().enumerate().zip(guards).zip(&mut live) {
        results[index[k]] =
            Some(report.and_then(|report| g.finish(run.agent, run.env, &MissScore, report)));
    }
    // Every run has its result: a failed reference, or its training and deployment.
    Ok(results.into_iter().flatten().collect())
}
