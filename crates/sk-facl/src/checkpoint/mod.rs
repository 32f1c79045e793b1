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

mod bits;
mod error;
mod state;

pub use error::{CHECKPOINT_FORMAT, CHECKPOINT_VERSION, CheckpointError};
pub use state::{AgentState, GuardState, LearnerSlot, RunState, SavedCheck};

use crate::config::{LearningConfig, Method};
use crate::guard::GuardParams;
use crate::guide::Guide;
use crate::train::TrainConfig;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use skfacl_pursuit_game::Scenario;
use std::fmt::Write as _;
use std::path::Path;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GuardedTrainer, MissScore, Trainer, apollonius, train_guarded};
    use skfacl_facl::Learner;
    use skfacl_pursuit_game::{EpisodeMetrics, PursuitGame};

    #[test]
    fn every_bit_pattern_comes_back() {
        let values = [
            0.0,
            -0.0,
            1.5,
            f64::MIN_POSITIVE / 4.0,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::from_bits(0x7ff8_0000_0000_0001),
        ];
        let text = bits::encode(&values);
        assert_eq!(text.len(), 16 * values.len());
        let back = bits::decode(&text).unwrap();
        let bits_of = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits_of(&back), bits_of(&values));
        assert_eq!(bits::decode("3ff"), None);
        assert_eq!(bits::decode("zzzzzzzzzzzzzzzz"), None);
    }

    fn spec(seed: u64) -> RunSpec {
        RunSpec {
            scenario_name: "case2".to_owned(),
            scenario: Scenario::case2(),
            method: Method::SkFacl,
            guide: apollonius(),
            learning: LearningConfig::paper(),
            seed,
            eval_every: Some(4),
            guard: Some(GuardParams {
                every: 5,
                episodes: 2,
                ..GuardParams::default()
            }),
        }
    }

    #[test]
    fn a_guarded_run_through_a_checkpoint_is_the_run_made_in_one_go() {
        let spec = spec(3);
        let guard = spec.guard.unwrap();
        let build = || {
            spec.learning
                .build(spec.method, spec.guide, 2, spec.seed)
                .unwrap()
        };
        let mut game = PursuitGame::new(spec.scenario.clone()).unwrap();
        let mut alone = build();
        let expected = train_guarded(
            &mut alone,
            &mut game,
            &spec.train_config(13),
            &guard,
            |_| {},
        )
        .unwrap();

        let config = spec.train_config(13);
        let mut agent = build();
        let mut first =
            GuardedTrainer::new(&mut agent, &mut game, &config, &guard, &MissScore).unwrap();
        first
            .advance(&mut agent, &mut game, 7, &MissScore, |_| {})
            .unwrap();
        let bytes = Checkpoint::new(spec.clone(), first.save(&mut agent).unwrap())
            .to_bytes()
            .unwrap();
        let read = Checkpoint::<EpisodeMetrics>::from_bytes(&bytes, "test", Some(&spec)).unwrap();
        let mut resumed_agent = build();
        let mut resumed =
            GuardedTrainer::restore(&config, &guard, read.state, &mut resumed_agent).unwrap();
        resumed
            .advance(&mut resumed_agent, &mut game, 13, &MissScore, |_| {})
            .unwrap();
        let (report, decision) = resumed
            .finish(&mut resumed_agent, &mut game, &MissScore)
            .unwrap();
        assert_eq!(report, expected.0);
        assert_eq!(decision.deployed_from, expected.1.deployed_from);
        assert_eq!(decision.checks, expected.1.checks);
        assert_eq!(decision.validation_episodes, expected.1.validation_episodes);
        for i in 0..2 {
            assert_eq!(
                resumed_agent.learner(i).unwrap().state(),
                alone.learner(i).unwrap().state()
            );
        }
        // An unguarded trainer does not take a guarded run's state.
        let state = Checkpoint::<EpisodeMetrics>::from_bytes(&bytes, "test", None)
            .unwrap()
            .state;
        let err = Trainer::restore(&config, state, &mut build()).unwrap_err();
        assert!(err.to_string().contains("guarded"), "{err}");
    }

    #[test]
    fn another_configuration_names_the_fields_that_differ() {
        let mut game = PursuitGame::new(Scenario::case2()).unwrap();
        let spec = spec(3);
        let mut agent = spec.learning.build(spec.method, spec.guide, 2, 3).unwrap();
        let trainer = Trainer::new(&mut agent, &mut game, &spec.train_config(1)).unwrap();
        let bytes = Checkpoint::new(spec.clone(), trainer.save(&agent).unwrap())
            .to_bytes()
            .unwrap();
        let mut other = spec.clone();
        other.seed = 4;
        other.eval_every = None;
        let err = Checkpoint::<EpisodeMetrics>::from_bytes(&bytes, "c.json", Some(&other))
            .unwrap_err()
            .to_string();
        assert!(err.contains("c.json"), "{err}");
        assert!(err.contains("eval_every (4 saved, null now)"), "{err}");
        assert!(err.contains("seed (3 saved, 4 now)"), "{err}");
        // An edited specification no longer matches its hash.
        let text = String::from_utf8(bytes)
            .unwrap()
            .replacen("\"seed\":3", "\"seed\":4", 1);
        let err = Checkpoint::<EpisodeMetrics>::from_bytes(text.as_bytes(), "c.json", None)
            .unwrap_err()
            .to_string();
        assert!(err.contains("spec_hash"), "{err}");
    }
}
