//! A run between two episodes as a checkpoint holds it: the agent's state
//! ([`AgentState`]), the guard's ([`GuardState`]) and the trainer's ([`RunState`]),
//! and how [`Trainer`] and [`GuardedTrainer`] save and restore them.

use super::bits;
use super::error::{CheckpointError, state_error};
use crate::Error;
use crate::agent::SkFacl;
use crate::guard::{GuardCheck, GuardParams, GuardRun};
use crate::reward::AnyReward;
use crate::train::{Evaluation, LearningCurve, TrainConfig, TrainReport};
use crate::trainer::{GuardedTrainer, Trainer};
use serde::{Deserialize, Serialize};
use skfacl_apollonius::GuideLaw;
use skfacl_facl::{Learner, LearnerState, Snapshot};

/// One agent's state between episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearnerSlot {
    /// The learner's saved values ([`Learner::state`]), in their order.
    #[serde(with = "bits::vecs")]
    pub learned: Vec<Vec<f64>>,
    /// Position (32-bit words) of its exploration stream, in decimal.
    pub stream_position: String,
    /// Eq. (25)'s memory of the previous episode: its sampled distances (bits)...
    #[serde(default, skip_serializing_if = "Option::is_none", with = "bits::opt")]
    pub previous_episode: Option<Vec<f64>>,
    /// ... and their minimum (bits).
    #[serde(default, skip_serializing_if = "Option::is_none", with = "bits::opt")]
    pub previous_min: Option<Vec<f64>>,
}

/// What an agent carries from one episode to the next (see the module's text).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentState {
    /// One per learning agent, in order.
    pub agents: Vec<LearnerSlot>,
}

impl<G: GuideLaw, L: Learner, F> SkFacl<G, L, F, AnyReward> {
    /// What the agent carries to its next episode: learned values, positions of the
    /// exploration streams, the rewards' memories. Call between episodes.
    ///
    /// # Errors
    /// [`CheckpointError::State`] when a learner cannot save its state.
    pub fn save_state(&self) -> Result<AgentState, CheckpointError> {
        let agents = self
            .agents
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let learned = a.learner.state().ok_or_else(|| {
                    state_error(format!("the learner of agent {i} cannot save its state"))
                })?;
                let memory = match &a.reward {
                    AnyReward::Paper(r) => r.memory(),
                    _ => None,
                };
                Ok(LearnerSlot {
                    learned: learned.parts().to_vec(),
                    stream_position: a.rng.get_word_pos().to_string(),
                    previous_episode: memory.map(|(previous, _)| previous.to_vec()),
                    previous_min: memory.map(|(_, min)| vec![min]),
                })
            })
            .collect::<Result<_, CheckpointError>>()?;
        Ok(AgentState { agents })
    }

    /// Puts back a state of [`SkFacl::save_state`] into an agent built from the same
    /// configuration and seed.
    ///
    /// # Errors
    /// [`CheckpointError::State`] naming what does not fit; the agent is then
    /// unusable for resuming.
    pub fn restore_state(&mut self, state: &AgentState) -> Result<(), CheckpointError> {
        if state.agents.len() != self.agents.len() {
            return Err(state_error(format!(
                "{} agents saved, the run has {}",
                state.agents.len(),
                self.agents.len()
            )));
        }
        for (i, (a, saved)) in self.agents.iter_mut().zip(&state.agents).enumerate() {
            if !a
                .learner
                .set_state(&LearnerState::new(saved.learned.clone()))
            {
                return Err(state_error(format!(
                    "the learner of agent {i} does not take the saved values"
                )));
            }
            let position: u128 = saved.stream_position.parse().map_err(|_| {
                state_error(format!(
                    "agents[{i}].stream_position = `{}`: not a position",
                    saved.stream_position
                ))
            })?;
            a.rng.set_word_pos(position);
            let memory = match (&saved.previous_episode, saved.previous_min.as_deref()) {
                (Some(previous), Some(&[min])) => Some((previous.clone(), min)),
                (None, None) => None,
                _ => {
                    return Err(state_error(format!(
                        "agents[{i}]: previous_episode and previous_min go together"
                    )));
                }
            };
            match &mut a.reward {
                AnyReward::Paper(r) => r.set_memory(memory),
                _ if memory.is_some() => {
                    return Err(state_error(format!(
                        "agents[{i}]: a memory of the previous episode for a reward without one"
                    )));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// A guard check as saved (numbers as bits).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SavedCheck {
    /// Training episodes done before it.
    pub episode: usize,
    /// Mean `(sampled, exact)` miss per agent, flattened.
    #[serde(with = "bits::vec")]
    pub misses: Vec<f64>,
    /// Per agent: accepted.
    pub accepted: Vec<bool>,
}

/// The guard's state between episodes ([`GuardedTrainer`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardState {
    /// The learners' values training started from.
    #[serde(with = "bits::vecs")]
    pub start: Vec<Vec<f64>>,
    /// How many parts each of those has (the flattening of `start`).
    pub start_parts: Vec<Vec<usize>>,
    /// Mean `(sampled, exact)` miss per agent of the starting policy, flattened.
    #[serde(with = "bits::vec")]
    pub reference: Vec<f64>,
    /// Per agent: its last accepted values (flattened, with `accepted_parts`).
    #[serde(with = "bits::opt_vecs")]
    pub accepted: Vec<Option<Vec<f64>>>,
    /// Part lengths of `accepted`.
    pub accepted_parts: Vec<Option<Vec<usize>>>,
    /// Per agent: episode of the accepted policy (0: the start).
    pub deployed_from: Vec<usize>,
    /// The checks so far.
    pub checks: Vec<SavedCheck>,
    /// Validation episodes run so far.
    pub validation_episodes: usize,
}

fn flatten(state: &LearnerState) -> (Vec<f64>, Vec<usize>) {
    let parts = state.parts();
    (
        parts.iter().flatten().copied().collect(),
        parts.iter().map(Vec::len).collect(),
    )
}

fn unflatten(values: &[f64], lengths: &[usize]) -> Option<LearnerState> {
    if lengths.iter().sum::<usize>() != values.len() {
        return None;
    }
    let mut rest = values;
    let mut parts = Vec::with_capacity(lengths.len());
    for &n in lengths {
        let (part, tail) = rest.split_at(n);
        parts.push(part.to_vec());
        rest = tail;
    }
    Some(LearnerState::new(parts))
}

fn pairs(v: &[(f64, f64)]) -> Vec<f64> {
    v.iter().flat_map(|&(a, b)| [a, b]).collect()
}

fn unpairs(v: &[f64]) -> Vec<(f64, f64)> {
    v.chunks_exact(2).map(|c| (c[0], c[1])).collect()
}

/// The values of snapshot `s` through learner `i` of `agent` (put in, read out,
/// and the learner put back as it was).
fn snapshot_values<G, L, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    i: usize,
    s: &L::State,
) -> Result<LearnerState, CheckpointError>
where
    G: GuideLaw,
    L: Learner + Snapshot,
{
    let fail = || state_error(format!("the learner of agent {i} cannot save its state"));
    let learner = agent.learner_mut(i).ok_or_else(fail)?;
    let now = learner.snapshot().ok_or_else(fail)?;
    let ok = learner.restore(s);
    let values = learner.state();
    learner.restore(&now);
    match (ok, values) {
        (true, Some(v)) => Ok(v),
        _ => Err(fail()),
    }
}

/// The snapshot of learner `i` holding `values` (the learner put back as it was).
fn snapshot_of<G, L, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    i: usize,
    values: &LearnerState,
) -> Result<L::State, CheckpointError>
where
    G: GuideLaw,
    L: Learner + Snapshot,
{
    let fail = || {
        state_error(format!(
            "the learner of agent {i} does not take the saved values"
        ))
    };
    let learner = agent.learner_mut(i).ok_or_else(fail)?;
    let now = learner.snapshot().ok_or_else(fail)?;
    let ok = learner.set_state(values);
    let snapshot = learner.snapshot();
    learner.restore(&now);
    match (ok, snapshot) {
        (true, Some(s)) => Ok(s),
        _ => Err(fail()),
    }
}

impl<S> GuardRun<S> {
    fn save<G, L, F, R>(
        &self,
        agent: &mut SkFacl<G, L, F, R>,
    ) -> Result<GuardState, CheckpointError>
    where
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
    {
        let (start, start_parts) = self
            .start
            .iter()
            .enumerate()
            .map(|(i, s)| snapshot_values(agent, i, s).map(|v| flatten(&v)))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .unzip();
        let (accepted, accepted_parts) = self
            .accepted
            .iter()
            .enumerate()
            .map(|(i, s)| match s {
                Some(s) => snapshot_values(agent, i, s).map(|v| {
                    let (values, parts) = flatten(&v);
                    (Some(values), Some(parts))
                }),
                None => Ok((None, None)),
            })
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .unzip();
        Ok(GuardState {
            start,
            start_parts,
            reference: pairs(&self.reference),
            accepted,
            accepted_parts,
            deployed_from: self.deployed_from.clone(),
            checks: self
                .checks
                .iter()
                .map(|c| SavedCheck {
                    episode: c.episode,
                    misses: pairs(&c.misses),
                    accepted: c.accepted.clone(),
                })
                .collect(),
            validation_episodes: self.count,
        })
    }

    fn restore<G, L, F, R>(
        state: &GuardState,
        guard: &GuardParams,
        agent: &mut SkFacl<G, L, F, R>,
    ) -> Result<Self, CheckpointError>
    where
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
    {
        let n = agent.num_agents();
        let lengths = [
            state.start.len(),
            state.start_parts.len(),
            state.reference.len() / 2,
            state.accepted.len(),
            state.accepted_parts.len(),
            state.deployed_from.len(),
        ];
        if lengths.iter().any(|&l| l != n) || state.reference.len() != 2 * n {
            return Err(state_error(format!("guard: not a state of {n} agents")));
        }
        let bad = |what: &str| state_error(format!("guard: damaged {what}"));
        let start = (0..n)
            .map(|i| {
                let values = unflatten(&state.start[i], &state.start_parts[i])
                    .ok_or_else(|| bad("start"))?;
                snapshot_of(agent, i, &values)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let accepted = (0..n)
            .map(|i| match (&state.accepted[i], &state.accepted_parts[i]) {
                (Some(v), Some(p)) => {
                    let values = unflatten(v, p).ok_or_else(|| bad("accepted"))?;
                    snapshot_of(agent, i, &values).map(Some)
                }
                (None, None) => Ok(None),
                _ => Err(bad("accepted")),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let checks = state
            .checks
            .iter()
            .map(|c| {
                if c.misses.len() == 2 * n && c.accepted.len() == n {
                    Ok(GuardCheck {
                        episode: c.episode,
                        misses: unpairs(&c.misses),
                        accepted: c.accepted.clone(),
                    })
                } else {
                    Err(bad("checks"))
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(GuardRun::from_saved(
            *guard,
            start,
            unpairs(&state.reference),
            accepted,
            state.deployed_from.clone(),
            checks,
            state.validation_episodes,
        ))
    }
}

/// A training run between two episodes, as a checkpoint holds it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunState<M> {
    /// Training episodes done.
    pub episodes_done: usize,
    /// Environment steps of those episodes.
    pub steps: usize,
    /// The learning curve, sampled misses: one bits string per agent.
    #[serde(with = "bits::vecs")]
    pub miss: Vec<Vec<f64>>,
    /// The learning curve, exact misses.
    #[serde(with = "bits::vecs")]
    pub miss_exact: Vec<Vec<f64>>,
    /// The greedy evaluations so far: `(episode, metrics)`.
    pub evaluations: Vec<(usize, M)>,
    /// The agent's state.
    pub agent: AgentState,
    /// The guard's state, for a guarded run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard: Option<GuardState>,
}

fn run_state<M: Clone>(trainer: &Trainer<M>, agent: AgentState) -> RunState<M> {
    let report = trainer.report();
    RunState {
        episodes_done: trainer.done(),
        steps: report.steps,
        miss: report.curve.miss.clone(),
        miss_exact: report.curve.miss_exact.clone(),
        evaluations: report
            .evaluations
            .iter()
            .map(|e| (e.episode, e.metrics.clone()))
            .collect(),
        agent,
        guard: None,
    }
}

fn trainer_of<M>(config: &TrainConfig, state: RunState<M>) -> Result<Trainer<M>, CheckpointError> {
    let report = TrainReport {
        curve: LearningCurve {
            miss: state.miss,
            miss_exact: state.miss_exact,
        },
        evaluations: state
            .evaluations
            .into_iter()
            .map(|(episode, metrics)| Evaluation { episode, metrics })
            .collect(),
        steps: state.steps,
    };
    let trainer =
        Trainer::from_report(config, report).map_err(|e: Error| state_error(e.to_string()))?;
    if trainer.done() != state.episodes_done {
        return Err(state_error(format!(
            "episodes_done = {} but the curve has {} episodes",
            state.episodes_done,
            trainer.done()
        )));
    }
    Ok(trainer)
}

impl<M: Clone> Trainer<M> {
    /// The run and `agent` (the agent this trainer trains) as a checkpoint holds them.
    ///
    /// # Errors
    /// As [`SkFacl::save_state`].
    pub fn save<G: GuideLaw, L: Learner, F>(
        &self,
        agent: &SkFacl<G, L, F, AnyReward>,
    ) -> Result<RunState<M>, CheckpointError> {
        Ok(run_state(self, agent.save_state()?))
    }

    /// Resumes a run saved by [`Trainer::save`]: puts the agent's state into `agent`
    /// (built from the same configuration and seed) and returns the trainer.
    ///
    /// # Errors
    /// [`CheckpointError::State`] when the state does not fit (a guarded run's
    /// state, another number of agents, a damaged field).
    pub fn restore<G: GuideLaw, L: Learner, F>(
        config: &TrainConfig,
        state: RunState<M>,
        agent: &mut SkFacl<G, L, F, AnyReward>,
    ) -> Result<Self, CheckpointError> {
        if state.guard.is_some() {
            return Err(state_error(
                "the state of a guarded run (resume it guarded)",
            ));
        }
        agent.restore_state(&state.agent)?;
        trainer_of(config, state)
    }
}

impl<M: Clone, S> GuardedTrainer<M, S> {
    /// As [`Trainer::save`], with the guard's state.
    ///
    /// # Errors
    /// As [`Trainer::save`].
    pub fn save<G, L, F>(
        &self,
        agent: &mut SkFacl<G, L, F, AnyReward>,
    ) -> Result<RunState<M>, CheckpointError>
    where
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
    {
        let guard = self.guard().save(agent)?;
        let mut state = run_state(self.trainer(), agent.save_state()?);
        state.guard = Some(guard);
        Ok(state)
    }

    /// As [`Trainer::restore`], for a guarded run.
    ///
    /// # Errors
    /// As [`Trainer::restore`]; a state without the guard's.
    pub fn restore<G, L, F>(
        config: &TrainConfig,
        guard: &GuardParams,
        mut state: RunState<M>,
        agent: &mut SkFacl<G, L, F, AnyReward>,
    ) -> Result<Self, CheckpointError>
    where
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
    {
        guard.check().map_err(|e| state_error(e.to_string()))?;
        let saved = state
            .guard
            .take()
            .ok_or_else(|| state_error("the state of an unguarded run (resume it unguarded)"))?;
        // The guard's snapshots go through the learners before the agent's own state
        // is put back.
        let run = GuardRun::restore(&saved, guard, agent)?;
        agent.restore_state(&state.agent)?;
        Ok(Self::from_parts(trainer_of(config, state)?, run))
    }
}
