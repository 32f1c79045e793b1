//! Checkpoints of a training run: everything that determines the rest of a run of
//! [`Trainer`] or [`GuardedTrainer`] between two episodes, in one versioned JSON file
//! written atomically.
//!
//! A run between episodes is: the learners' learned values (eligibility traces are
//! cleared at every episode's start, so there are none to keep), the position of
//! each learner's exploration stream, the rewards' memory of the previous episode
//! (eq. 25 compares with it), the learning curve, evaluations and steps so far, and
//! for a guarded run the guard's reference, accepted snapshots and checks. Every
//! number is stored as the hexadecimal of its bits, so it comes back exactly (NaN
//! and infinities included).

use crate::Error;
use crate::agent::SkFacl;
use crate::config::{LearningConfig, Method};
use crate::guard::{GuardCheck, GuardParams, GuardRun};
use crate::guide::Guide;
use crate::reward::AnyReward;
use crate::train::{Evaluation, LearningCurve, TrainConfig, TrainReport};
use crate::trainer::{GuardedTrainer, Trainer};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use skfacl_apollonius::GuideLaw;
use skfacl_facl::{Learner, LearnerState, Snapshot};
use skfacl_pursuit_game::Scenario;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The `format` of a checkpoint file.
pub const CHECKPOINT_FORMAT: &str = "skfacl-checkpoint";
/// The checkpoint format's version this build reads and writes.
pub const CHECKPOINT_VERSION: u32 = 1;

/// What cannot be read from, or put back from, a checkpoint.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The file cannot be read or written.
    #[error("checkpoint {}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a checkpoint's JSON (truncated, say).
    #[error("checkpoint {source_name} is not a readable checkpoint (truncated or damaged?)")]
    Parse {
        /// The file, or what the bytes came from.
        source_name: String,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// Another format than [`CHECKPOINT_FORMAT`].
    #[error("{source_name} is not a checkpoint: format `{found}`, expected `{CHECKPOINT_FORMAT}`")]
    Format {
        /// The file.
        source_name: String,
        /// The format it names (empty if none).
        found: String,
    },
    /// Another version than [`CHECKPOINT_VERSION`].
    #[error(
        "checkpoint {source_name} has format version {found}; this build reads version {CHECKPOINT_VERSION} only"
    )]
    Version {
        /// The file.
        source_name: String,
        /// Its version.
        found: u64,
    },
    /// The checkpoint is of another run configuration.
    #[error(
        "checkpoint {source_name} is of another run configuration; it differs in {}",
        fields.join(", ")
    )]
    Config {
        /// The file.
        source_name: String,
        /// The fields that differ (dotted paths).
        fields: Vec<String>,
    },
    /// The saved state does not fit the run (another number of agents, learners
    /// that cannot take it, a damaged field).
    #[error("checkpoint {source_name}: {reason}")]
    State {
        /// The file.
        source_name: String,
        /// What does not fit.
        reason: String,
    },
}

/// Serde of `f64` values as the hexadecimal of their bits: exact for every value.
mod bits {
    use serde::{Deserialize, Deserializer, Serializer, de::Error as _};
    use std::fmt::Write as _;

    pub(super) fn encode(values: &[f64]) -> String {
        let mut s = String::with_capacity(16 * values.len());
        for v in values {
            let _ = write!(s, "{:016x}", v.to_bits());
        }
        s
    }

    pub(super) fn decode(s: &str) -> Option<Vec<f64>> {
        if !s.len().is_multiple_of(16) || !s.is_ascii() {
            return None;
        }
        (0..s.len() / 16)
            .map(|i| {
                u64::from_str_radix(&s[16 * i..16 * i + 16], 16)
                    .ok()
                    .map(f64::from_bits)
            })
            .collect()
    }

    pub(super) mod vec {
        use super::*;

        pub(crate) fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
            s.serialize_str(&encode(v))
        }

        pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
            let s = String::deserialize(d)?;
            decode(&s).ok_or_else(|| D::Error::custom("not a list of 16-digit hexadecimal bits"))
        }
    }

    pub(super) mod vecs {
        use super::*;

        pub(crate) fn serialize<S: Serializer>(v: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
            s.collect_seq(v.iter().map(|x| encode(x)))
        }

        pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
            d: D,
        ) -> Result<Vec<Vec<f64>>, D::Error> {
            let v = Vec::<String>::deserialize(d)?;
            v.iter()
                .map(|s| {
                    decode(s)
                        .ok_or_else(|| D::Error::custom("not a list of 16-digit hexadecimal bits"))
                })
                .collect()
        }
    }
}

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
    #[serde(default, skip_serializing_if = "Option::is_none", with = "opt_bits")]
    pub previous_episode: Option<Vec<f64>>,
    /// ... and their minimum (bits).
    #[serde(default, skip_serializing_if = "Option::is_none", with = "opt_bits")]
    pub previous_min: Option<Vec<f64>>,
}

mod opt_bits {
    use serde::{Deserialize, Deserializer, Serializer, de::Error as _};

    #[allow(clippy::ref_option, reason = "serde's `with` passes a reference")]
    pub(crate) fn serialize<S: Serializer>(v: &Option<Vec<f64>>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => s.serialize_some(&super::bits::encode(v)),
            None => s.serialize_none(),
        }
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<Vec<f64>>, D::Error> {
        Option::<String>::deserialize(d)?
            .map(|s| {
                super::bits::decode(&s)
                    .ok_or_else(|| D::Error::custom("not a list of 16-digit hexadecimal bits"))
            })
            .transpose()
    }
}

/// What an agent carries from one episode to the next (see the module's text).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentState {
    /// One per learning agent, in order.
    pub agents: Vec<LearnerSlot>,
}

fn state_error(reason: impl Into<String>) -> CheckpointError {
    CheckpointError::State {
        source_name: String::new(),
        reason: reason.into(),
    }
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
    #[serde(with = "opt_vecs")]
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

mod opt_vecs {
    use serde::{Deserialize, Deserializer, Serializer, de::Error as _};

    pub(crate) fn serialize<S: Serializer>(
        v: &[Option<Vec<f64>>],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|x| x.as_deref().map(super::bits::encode)))
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<Option<Vec<f64>>>, D::Error> {
        Vec::<Option<String>>::deserialize(d)?
            .iter()
            .map(|x| {
                x.as_deref()
                    .map(|s| {
                        super::bits::decode(s)
                            .ok_or_else(|| D::Error::custom("not a list of hexadecimal bits"))
                    })
                    .transpose()
            })
            .collect()
    }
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

/// What a training run is: everything that, with the episodes done, fixes its bits.
/// A checkpoint is resumed only by a run of the same specification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// The scenario's name (a preset, or the file it came from).
    pub scenario_name: String,
    /// The scenario.
    pub scenario: Scenario,
    /// The method.
    pub method: Method,
    /// Its guide law.
    pub guide: Guide,
    /// The learning configuration.
    pub learning: LearningConfig,
    /// Seed of the exploration, the resets and the evaluations.
    pub seed: u64,
    /// Greedy evaluation every this many episodes.
    pub eval_every: Option<usize>,
    /// The guard, for a guarded run.
    pub guard: Option<GuardParams>,
}

impl RunSpec {
    /// The training configuration of a run of `episodes` episodes (the command
    /// line's: the seed is the resets' and the evaluations' seed too).
    pub fn train_config(&self, episodes: usize) -> TrainConfig {
        TrainConfig {
            episodes,
            env_seed: self.seed,
            eval_every: self.eval_every,
            eval_seed: self.seed,
        }
    }

    /// A 64-bit FNV-1a hash of the specification's JSON, in hexadecimal.
    pub fn hash(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        });
        format!("{hash:016x}")
    }
}

/// The dotted paths at which `a` and `b` differ (at most 8).
fn differences(a: &Value, b: &Value, path: &str, out: &mut Vec<String>) {
    if out.len() >= 8 || a == b {
        return;
    }
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let sub = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                differences(
                    x.get(k).unwrap_or(&Value::Null),
                    y.get(k).unwrap_or(&Value::Null),
                    &sub,
                    out,
                );
            }
        }
        _ => {
            let mut s = if path.is_empty() {
                "the run".to_owned()
            } else {
                path.to_owned()
            };
            let _ = write!(s, " ({} saved, {} now)", short(a), short(b));
            out.push(s);
        }
    }
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 40 {
        format!(
            "{}...",
            &s[..s.char_indices().nth(37).map_or(s.len(), |(i, _)| i)]
        )
    } else {
        s
    }
}

/// A checkpoint file: the run's specification (and its hash) and its state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint<M> {
    /// [`CHECKPOINT_FORMAT`].
    pub format: String,
    /// [`CHECKPOINT_VERSION`].
    pub version: u32,
    /// [`RunSpec::hash`] of `spec`.
    pub spec_hash: String,
    /// What the run is.
    pub spec: RunSpec,
    /// Where it is.
    pub state: RunState<M>,
}

impl<M: Serialize + DeserializeOwned> Checkpoint<M> {
    /// A checkpoint of `state`, a run of `spec`.
    pub fn new(spec: RunSpec, state: RunState<M>) -> Self {
        Self {
            format: CHECKPOINT_FORMAT.to_owned(),
            version: CHECKPOINT_VERSION,
            spec_hash: spec.hash(),
            spec,
            state,
        }
    }

    /// The file's bytes (compact JSON).
    ///
    /// # Errors
    /// [`CheckpointError::Parse`] if the state cannot be written as JSON (a metric
    /// that is not finite).
    pub fn to_bytes(&self) -> Result<Vec<u8>, CheckpointError> {
        serde_json::to_vec(self).map_err(|source| CheckpointError::Parse {
            source_name: "(being written)".to_owned(),
            source,
        })
    }

    /// Writes the file atomically (a reader or a kill never sees half of it).
    ///
    /// # Errors
    /// [`CheckpointError::Io`] naming the file.
    pub fn save(&self, path: &Path) -> Result<(), CheckpointError> {
        let bytes = self.to_bytes()?;
        skfacl_io::write_atomic(path, &bytes).map_err(|source| CheckpointError::Io {
            path: path.to_owned(),
            source,
        })
    }

    /// Reads a checkpoint from `bytes` (named `source_name` in errors); with
    /// `expected`, refuses one of another specification, naming the fields that
    /// differ. The format and version are checked before anything else is read.
    ///
    /// # Errors
    /// [`CheckpointError`]: not JSON, another format or version, another
    /// configuration, a damaged state.
    pub fn from_bytes(
        bytes: &[u8],
        source_name: &str,
        expected: Option<&RunSpec>,
    ) -> Result<Self, CheckpointError> {
        let parse = |source| CheckpointError::Parse {
            source_name: source_name.to_owned(),
            source,
        };
        let value: Value = serde_json::from_slice(bytes).map_err(parse)?;
        let found = value.get("format").and_then(Value::as_str).unwrap_or("");
        if found != CHECKPOINT_FORMAT {
            return Err(CheckpointError::Format {
                source_name: source_name.to_owned(),
                found: found.to_owned(),
            });
        }
        let version = value.get("version").and_then(Value::as_u64).unwrap_or(0);
        if version != u64::from(CHECKPOINT_VERSION) {
            return Err(CheckpointError::Version {
                source_name: source_name.to_owned(),
                found: version,
            });
        }
        if let Some(expected) = expected {
            let now = serde_json::to_value(expected).map_err(parse)?;
            let saved = value.get("spec").unwrap_or(&Value::Null);
            let mut fields = Vec::new();
            differences(saved, &now, "", &mut fields);
            if !fields.is_empty() {
                return Err(CheckpointError::Config {
                    source_name: source_name.to_owned(),
                    fields,
                });
            }
        }
        let checkpoint: Self = serde_json::from_value(value).map_err(parse)?;
        if checkpoint.spec_hash != checkpoint.spec.hash() {
            return Err(CheckpointError::State {
                source_name: source_name.to_owned(),
                reason: "spec_hash does not match spec (the file was edited or damaged)".to_owned(),
            });
        }
        Ok(checkpoint)
    }

    /// Reads a checkpoint file (see [`Checkpoint::from_bytes`]).
    ///
    /// # Errors
    /// [`CheckpointError::Io`] naming the file; as [`Checkpoint::from_bytes`].
    pub fn load(path: &Path, expected: Option<&RunSpec>) -> Result<Self, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_bytes(&bytes, &path.display().to_string(), expected)
    }
}

impl CheckpointError {
    /// The error with the file's name where it has none yet.
    #[must_use]
    pub fn named(self, name: &str) -> Self {
        match self {
            CheckpointError::State {
                source_name,
                reason,
            } if source_name.is_empty() => CheckpointError::State {
                source_name: name.to_owned(),
                reason,
            },
            other => other,
        }
    }
}
