//! A conservative improvement rule for training: a learned correction is deployed
//! only where greedy validation shows it no worse than the policy training started
//! from — for an untrained agent, whose corrections are all zero, the guide alone.

use crate::Error;
use crate::agent::{Mode, SkFacl};
use crate::features::FeatureMap;
use crate::reward::Reward;
use crate::train::{EvalEnvironment, TrainEnvironment, TrainReport, evaluate};
use skfacl_apollonius::GuideLaw;
use skfacl_facl::{Learner, Snapshot};
use skfacl_pursuit_game::Misses;

/// What the guard compares per agent: a `(first, second)` pair of which lower is
/// better, averaged over the validation episodes; an agent's policy is accepted
/// when both means are at most the reference's plus the tolerance.
///
/// The default is [`MissScore`], the sampled and exact miss. A closure
/// `Fn(&M, usize) -> (f64, f64)` (metrics, agent) is a score.
pub trait GuardScore<M> {
    /// The score of agent `agent` in an episode that ended with `metrics`.
    fn score(&self, metrics: &M, agent: usize) -> (f64, f64);
}

/// The guard's default score: the agent's sampled and exact miss
/// ([`Misses::miss`], [`Misses::miss_exact`]; NaN where the metrics have none).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MissScore;

impl<M: Misses> GuardScore<M> for MissScore {
    fn score(&self, metrics: &M, agent: usize) -> (f64, f64) {
        (
            metrics.miss(agent).unwrap_or(f64::NAN),
            metrics.miss_exact(agent).unwrap_or(f64::NAN),
        )
    }
}

impl<M, S: Fn(&M, usize) -> (f64, f64)> GuardScore<M> for S {
    fn score(&self, metrics: &M, agent: usize) -> (f64, f64) {
        self(metrics, agent)
    }
}

/// How the guard validates (see [`train_guarded`](crate::train_guarded)).
///
/// The default validates every 2000 training episodes on 100 greedy episodes, from
/// resets `2_000_000 + j` (`j < 100`): over 50,000 training episodes that is 2,600
/// validation episodes (5.2 % of the training), and at most 200 more for the final
/// combination of two pursuers. Fewer validation episodes make the decisions noisy:
/// against random evaders, 20 of them disagreed with 100 held-out ones on which
/// pursuer had improved.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GuardParams {
    /// Validate every this many training episodes, and once more at the end; `>= 1`.
    pub every: usize,
    /// Greedy validation episodes per check; `>= 1`.
    pub episodes: usize,
    /// Validation episode `j` starts from `reset(seed + j)`. Keep these seeds apart
    /// from the ones a policy is tested on.
    pub seed: u64,
    /// A pursuer's policy is accepted when its mean sampled and mean exact miss over
    /// the validation episodes are at most the reference's plus this (distance
    /// units, `>= 0`).
    pub tolerance: f64,
}

impl Default for GuardParams {
    fn default() -> Self {
        Self {
            every: 2000,
            episodes: 100,
            seed: 2_000_000,
            tolerance: 0.0,
        }
    }
}

impl GuardParams {
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `guard.every`, `guard.episodes` or
    /// `guard.tolerance`.
    pub fn check(&self) -> Result<(), Error> {
        for (field, value) in [
            ("guard.every", self.every),
            ("guard.episodes", self.episodes),
        ] {
            if value == 0 {
                return Err(Error::InvalidParameter {
                    field,
                    value: 0.0,
                    reason: "must be at least 1",
                });
            }
        }
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return Err(Error::InvalidParameter {
                field: "guard.tolerance",
                value: self.tolerance,
                reason: "must be finite and >= 0",
            });
        }
        Ok(())
    }

    /// Validation episodes of a guarded training run of `episodes` episodes when no
    /// final check is needed: the reference, one check every [`GuardParams::every`]
    /// episodes and one at the end. [`GuardReport::validation_episodes`] gives the
    /// exact count of a run.
    pub fn planned_episodes(&self, episodes: usize) -> usize {
        let every = self.every.max(1);
        let checks = 1 + episodes / every + usize::from(!episodes.is_multiple_of(every));
        checks * self.episodes
    }

    /// At most this many validation episodes in a guarded run of `episodes` training
    /// episodes with `agents` learning agents: the planned checks
    /// ([`GuardParams::planned_episodes`]) and the final choice of a combination. For
    /// limits on the work a run may ask for; [`GuardReport::validation_episodes`] gives
    /// the exact count of a run.
    pub fn max_validation_episodes(&self, episodes: usize, agents: usize) -> u128 {
        let every = self.every.max(1) as u128;
        let episodes = episodes as u128;
        let checks = 2 + episodes / every;
        let combinations = if agents <= EXHAUSTIVE_AGENTS {
            1u128 << agents
        } else {
            agents as u128 + 1
        };
        checks
            .saturating_add(combinations)
            .saturating_mul(self.episodes as u128)
    }
}

/// What a guarded training run returns: the training's report (metrics `M`) and
/// the guard's (snapshots `S`).
pub type Guarded<M, S> = (TrainReport<M>, GuardReport<S>);

/// One validation during a guarded training run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GuardCheck {
    /// Training episodes done before it.
    pub episode: usize,
    /// Mean greedy `(sampled, exact)` miss per agent over the validation episodes.
    pub misses: Vec<(f64, f64)>,
    /// Per agent: whether its policy was accepted (no worse than the reference).
    pub accepted: Vec<bool>,
}

/// What the guard decided; `S` is what a snapshot of a learner holds
/// ([`Snapshot::State`]: the learner itself for a `Clone` learner).
#[derive(Debug, Clone)]
pub struct GuardReport<S> {
    /// Mean greedy `(sampled, exact)` miss per agent of the policy training started
    /// from.
    pub reference: Vec<(f64, f64)>,
    /// Every check, in order (the reference is not among them).
    pub checks: Vec<GuardCheck>,
    /// Per agent: the training episode of the deployed policy (0: the policy
    /// training started from).
    pub deployed_from: Vec<usize>,
    /// Mean greedy `(sampled, exact)` miss per agent of the deployed policies on the
    /// validation episodes: at most the reference plus the tolerance, per agent.
    pub deployed: Vec<(f64, f64)>,
    /// Validation episodes run: the cost of the guard, beside the training's
    /// episodes.
    pub validation_episodes: usize,
    /// Snapshots of the learners as training left them, before the guard deployed
    /// its choice (for a `Clone` learner, the learners themselves).
    pub trained: Vec<S>,
}

/// The guard's validation: the mean score per agent (for [`MissScore`], the mean
/// greedy `(sampled, exact)` miss) over [`GuardParams::episodes`] greedy episodes
/// from resets `guard.seed + j`. Nothing is learned, and no training stream is drawn
/// from.
///
/// # Errors
/// As [`evaluate`].
pub fn validate_greedy<E: EvalEnvironment, G: GuideLaw, L: Learner, F, R, S>(
    agent: &mut SkFacl<G, L, F, R>,
    env: &mut E,
    guard: &GuardParams,
    score: &S,
) -> Result<Vec<(f64, f64)>, Error>
where
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
    S: GuardScore<E::Metrics> + ?Sized,
{
    let (n, first) = (agent.num_agents(), agent.first_agent());
    let mut sums = vec![(0.0, 0.0); n];
    for j in 0..guard.episodes {
        let metrics = evaluate(agent, env, guard.seed.wrapping_add(j as u64), Mode::Greedy)?;
        for (i, sum) in sums.iter_mut().enumerate() {
            let (a, b) = score.score(&metrics, first + i);
            sum.0 += a;
            sum.1 += b;
        }
    }
    let k = guard.episodes as f64;
    Ok(sums.into_iter().map(|(s, x)| (s / k, x / k)).collect())
}

/// Up to this many agents with an accepted policy, the final combination is chosen
/// among all subsets of them (at most 2^4 - 2 extra validations).
const EXHAUSTIVE_AGENTS: usize = 4;

fn no_worse(miss: (f64, f64), reference: (f64, f64), tolerance: f64) -> bool {
    miss.0 <= reference.0 + tolerance && miss.1 <= reference.1 + tolerance
}

/// Puts a snapshot back into learner `i`.
fn set_learner<G, L, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    i: usize,
    state: &L::State,
) -> Result<(), Error>
where
    G: GuideLaw,
    L: Learner + Snapshot,
{
    let first = agent.first_agent();
    match agent.learner_mut(i).map(|slot| slot.restore(state)) {
        Some(false) => Err(Error::NoSnapshot { agent: first + i }),
        _ => Ok(()),
    }
}

/// Snapshots of every learner, in order.
fn snapshots<G, L, F, R>(agent: &SkFacl<G, L, F, R>) -> Result<Vec<L::State>, Error>
where
    G: GuideLaw,
    L: Learner + Snapshot,
{
    (0..agent.num_agents())
        .filter_map(|i| agent.learner(i).map(|l| (i, l)))
        .map(|(i, l)| {
            l.snapshot().ok_or(Error::NoSnapshot {
                agent: agent.first_agent() + i,
            })
        })
        .collect()
}

/// A guarded training run between its validations: what [`train_guarded_by`]
/// keeps while the training runs (its reference, the accepted snapshots, the
/// checks so far), so that a batch of runs can be guarded run by run.
#[derive(Debug, Clone)]
pub(crate) struct GuardRun<S> {
    guard: GuardParams,
    pub(crate) start: Vec<S>,
    pub(crate) reference: Vec<(f64, f64)>,
    pub(crate) accepted: Vec<Option<S>>,
    pub(crate) deployed_from: Vec<usize>,
    pub(crate) checks: Vec<GuardCheck>,
    pub(crate) count: usize,
}

impl<S> GuardRun<S> {
    /// A run from its saved parts (a checkpoint's).
    pub(crate) fn from_saved(
        guard: GuardParams,
        start: Vec<S>,
        reference: Vec<(f64, f64)>,
        accepted: Vec<Option<S>>,
        deployed_from: Vec<usize>,
        checks: Vec<GuardCheck>,
        count: usize,
    ) -> Self {
        Self {
            guard,
            start,
            reference,
            accepted,
            deployed_from,
            checks,
            count,
        }
    }

    /// Checks the parameters, snapshots the starting policy and validates it (the
    /// reference).
    pub(crate) fn begin<E, G, L, F, R, Sc>(
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
        guard: &GuardParams,
        score: &Sc,
    ) -> Result<Self, Error>
    where
        E: TrainEnvironment,
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
        Sc: GuardScore<E::Metrics> + ?Sized,
    {
        guard.check()?;
        let n = agent.num_agents();
        let start = snapshots(agent)?;
        let recording = env.set_recording(false);
        let reference = validate_greedy(agent, env, guard, score);
        env.set_recording(recording);
        Ok(Self {
            guard: *guard,
            start,
            reference: reference?,
            accepted: (0..n).map(|_| None).collect(),
            deployed_from: vec![0; n],
            checks: Vec::new(),
            count: guard.episodes,
        })
    }

    /// Whether a periodic validation ([`GuardParams::every`]) falls after `done`
    /// training episodes.
    pub(crate) fn periodic(&self, done: usize) -> bool {
        done.is_multiple_of(self.guard.every)
    }

    /// Whether a validation is due after `done` of `episodes` training episodes.
    pub(crate) fn due(&self, done: usize, episodes: usize) -> bool {
        self.periodic(done) || done == episodes
    }

    /// The validation after `done` training episodes: accepts, per agent, the
    /// policy if it is no worse than the reference.
    pub(crate) fn check<E, G, L, F, R, Sc>(
        &mut self,
        done: usize,
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
        score: &Sc,
    ) -> Result<(), Error>
    where
        E: TrainEnvironment,
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
        Sc: GuardScore<E::Metrics> + ?Sized,
    {
        self.count += self.guard.episodes;
        let misses = validate_greedy(agent, env, &self.guard, score)?;
        let verdicts: Vec<bool> = misses
            .iter()
            .zip(&self.reference)
            .map(|(&m, &r)| no_worse(m, r, self.guard.tolerance))
            .collect();
        for (i, &ok) in verdicts.iter().enumerate() {
            if let (true, Some(learner)) = (ok, agent.learner(i)) {
                self.accepted[i] = Some(learner.snapshot().ok_or(Error::NoSnapshot {
                    agent: agent.first_agent() + i,
                })?);
                self.deployed_from[i] = done;
            }
        }
        self.checks.push(GuardCheck {
            episode: done,
            misses,
            accepted: verdicts,
        });
        Ok(())
    }

    /// After the training: deploys, per agent, the best combination of accepted
    /// snapshots (see [`train_guarded`]).
    pub(crate) fn finish<E, G, L, F, R, Sc>(
        self,
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
        score: &Sc,
        report: TrainReport<E::Metrics>,
    ) -> Result<Guarded<E::Metrics, S>, Error>
    where
        E: TrainEnvironment,
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
        Sc: GuardScore<E::Metrics> + ?Sized,
    {
        let Self {
            guard,
            start,
            reference,
            accepted,
            mut deployed_from,
            checks,
            mut count,
        } = self;
        let guard = &guard;
        let n = agent.num_agents();
        let mut validate = |agent: &mut SkFacl<G, L, F, R>, env: &mut E| {
            count += guard.episodes;
            validate_greedy(agent, env, guard, score)
        };
        let trained = snapshots(agent)?;
        // The misses of a combination: known when every agent's policy comes from one
        // validation (the start counts as one), measured otherwise.
        let validated = |from: &[usize]| -> Option<Vec<(f64, f64)>> {
            let episode = *from.first()?;
            if from.iter().any(|&e| e != episode) {
                return None;
            }
            if episode == 0 {
                return Some(reference.clone());
            }
            checks
                .iter()
                .rev()
                .find(|c| c.episode == episode)
                .map(|c| c.misses.clone())
        };
        let passes = |misses: &[(f64, f64)]| {
            (0..n).all(|i| no_worse(misses[i], reference[i], guard.tolerance))
        };
        let learned: Vec<usize> = (0..n).filter(|&i| deployed_from[i] != 0).collect();
        let recording = env.set_recording(false);
        let deployed = (|| -> Result<Vec<(f64, f64)>, Error> {
            let snapshot_from = deployed_from.clone();
            let install = |agent: &mut SkFacl<G, L, F, R>, keep: &[bool]| {
                (0..n)
                    .map(|i| {
                        let (state, from) = match (keep[i], &accepted[i]) {
                            (true, Some(state)) => (state, snapshot_from[i]),
                            _ => (&start[i], 0),
                        };
                        set_learner(agent, i, state).map(|()| from)
                    })
                    .collect::<Result<Vec<usize>, Error>>()
            };
            if learned.len() <= EXHAUSTIVE_AGENTS {
                // Every subset of the accepted agents, the full one first: the passing
                // combination with the smallest total miss (the empty one, the
                // reference, always passes).
                let (mut best_total, mut best_keep, mut best_misses) =
                    (f64::INFINITY, vec![false; n], reference.clone());
                for mask in (0..1usize << learned.len()).rev() {
                    let mut keep = vec![false; n];
                    for (bit, &i) in learned.iter().enumerate() {
                        keep[i] = mask & (1 << bit) != 0;
                    }
                    let from = install(agent, &keep)?;
                    let misses = match validated(&from) {
                        Some(m) => m,
                        None => validate(agent, env)?,
                    };
                    let total: f64 = misses.iter().map(|m| m.0 + m.1).sum();
                    if passes(&misses) && total < best_total {
                        (best_total, best_keep, best_misses) = (total, keep, misses);
                    }
                }
                deployed_from = install(agent, &best_keep)?;
                return Ok(best_misses);
            }
            // Many agents: revert the worse ones until none is; if they already fly
            // their starting policy, the others' changes made them worse: revert those.
            let mut keep: Vec<bool> = (0..n).map(|i| deployed_from[i] != 0).collect();
            loop {
                let from = install(agent, &keep)?;
                let misses = match validated(&from) {
                    Some(m) => m,
                    None => validate(agent, env)?,
                };
                let worse: Vec<usize> = (0..n)
                    .filter(|&i| !no_worse(misses[i], reference[i], guard.tolerance))
                    .collect();
                let mut revert: Vec<usize> = worse.iter().copied().filter(|&i| keep[i]).collect();
                if revert.is_empty() {
                    revert = (0..n).filter(|&i| keep[i]).collect();
                }
                if worse.is_empty() || revert.is_empty() {
                    // No agent worse; or everyone flies the starting policy, and these
                    // are the reference's misses.
                    deployed_from = from;
                    return Ok(misses);
                }
                for i in revert {
                    keep[i] = false;
                }
            }
        })();
        env.set_recording(recording);
        Ok((
            report,
            GuardReport {
                reference,
                checks,
                deployed_from,
                deployed: deployed?,
                validation_episodes: count,
                trained,
            },
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_parameters_name_the_field() {
        let field = |g: GuardParams| match g.check() {
            Err(Error::InvalidParameter { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let g = GuardParams::default();
        assert_eq!(field(GuardParams { every: 0, ..g }), "guard.every");
        assert_eq!(field(GuardParams { episodes: 0, ..g }), "guard.episodes");
        assert_eq!(
            field(GuardParams {
                tolerance: f64::NAN,
                ..g
            }),
            "guard.tolerance"
        );
        assert!(g.check().is_ok());
    }

    #[test]
    fn planned_episodes_count_the_reference_and_the_end() {
        let g = GuardParams {
            every: 1000,
            episodes: 20,
            ..GuardParams::default()
        };
        // Reference, 50 periodic checks (the last at the end).
        assert_eq!(g.planned_episodes(50_000), 51 * 20);
        // Reference, 2 periodic checks, one at the end.
        assert_eq!(g.planned_episodes(2500), 4 * 20);
    }
}
