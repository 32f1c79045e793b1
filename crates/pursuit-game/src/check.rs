//! A conformance checker for [`Environment`] implementations, in the spirit of
//! Gymnasium's `check_env`.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::env::{Environment, Misses};
use crate::observation::Observation;

/// An observation that can be written out as a flat list of numbers, so the
/// checker can test it for finiteness and compare two of them bit for bit.
pub trait Flatten {
    /// Appends every number of the observation to `out`, in a fixed order.
    fn flatten_into(&self, out: &mut Vec<f64>);

    /// A human-readable name for entry `index` of the flattened list (used in
    /// error messages). Default: `value[index]`.
    fn value_name(&self, index: usize) -> String {
        format!("value[{index}]")
    }
}

const EVADER_FIELDS: [&str; 4] = ["position.x", "position.y", "heading", "speed"];
const PURSUER_FIELDS: [&str; 7] = [
    "position.x",
    "position.y",
    "heading",
    "true_speed",
    "believed_speed",
    "believed_evader_speed",
    "distance",
];

impl Flatten for Observation {
    fn flatten_into(&self, out: &mut Vec<f64>) {
        out.extend([self.step as f64, self.time, self.dt]);
        let e = &self.evader;
        out.extend([e.position.x, e.position.y, e.heading, e.speed]);
        for p in &self.pursuers {
            out.extend([
                p.position.x,
                p.position.y,
                p.heading,
                p.true_speed,
                p.believed_speed,
                p.believed_evader_speed,
                p.distance,
            ]);
        }
    }

    fn value_name(&self, index: usize) -> String {
        match index {
            0 => "step".into(),
            1 => "time".into(),
            2 => "dt".into(),
            3..=6 => format!("evader.{}", EVADER_FIELDS[index - 3]),
            _ => {
                let j = index - 7;
                let field = PURSUER_FIELDS[j % PURSUER_FIELDS.len()];
                format!("pursuers[{}].{field}", j / PURSUER_FIELDS.len())
            }
        }
    }
}

impl Flatten for Vec<f64> {
    fn flatten_into(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self);
    }
}

/// What [`check_env`] exercises.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckConfig {
    /// Reset seeds to check, one full episode (three passes) each.
    pub seeds: Vec<u64>,
    /// An episode that has not ended after this many steps fails the check.
    pub max_steps: usize,
    /// How many steps of each episode are replayed and compared bit for bit.
    pub replay_steps: usize,
    /// Actions are drawn uniformly from `[action_low, action_high)`.
    pub action_low: f64,
    /// See [`CheckConfig::action_low`].
    pub action_high: f64,
    /// Seed of the checker's own action generator.
    pub action_seed: u64,
    /// Also require a NaN action to be rejected.
    pub expect_nan_rejected: bool,
}

impl Default for CheckConfig {
    /// Seeds 0, 1 and 42; up to 100 000 steps per episode, the first 1000
    /// replayed; headings in `[-pi, pi)`; NaN actions must be rejected.
    fn default() -> Self {
        Self {
            seeds: vec![0, 1, 42],
            max_steps: 100_000,
            replay_steps: 1000,
            action_low: -std::f64::consts::PI,
            action_high: std::f64::consts::PI,
            action_seed: 0x5eed,
            expect_nan_rejected: true,
        }
    }
}

/// What a passing [`check_env`] run did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConformanceReport {
    /// Episodes run (three per seed: record, replay, rejected-input replay).
    pub episodes: usize,
    /// Steps taken over all episodes.
    pub steps: usize,
    /// Names of the properties that were checked.
    pub checks: Vec<&'static str>,
}

/// Boxed error of the environment under test.
pub type BoxError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Why an environment failed the conformance check. This is a verdict about the
/// environment under test, kept apart from the crate's operational
/// [`Error`](crate::Error).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ConformanceError {
    /// `reset` returned an error.
    #[error("reset(seed = {seed}) failed")]
    ResetFailed {
        /// The seed.
        seed: u64,
        /// The environment's error.
        source: BoxError,
    },
    /// `step` with valid actions returned an error before the episode ended.
    #[error("seed {seed}: step {step} with valid actions failed")]
    StepFailed {
        /// The reset seed.
        seed: u64,
        /// Number of steps taken before.
        step: usize,
        /// The environment's error.
        source: BoxError,
    },
    /// Two resets with the same seed gave different observations.
    #[error("seed {seed}: reset is not deterministic: {value} = {first}, then {second}")]
    NonDeterministicReset {
        /// The seed.
        seed: u64,
        /// Name of the first differing observation entry.
        value: String,
        /// Its value after the first reset.
        first: f64,
        /// Its value after the second reset.
        second: f64,
    },
    /// Replaying the same actions after the same reset gave a different episode.
    #[error("seed {seed}: step {step} is not reproducible: {value} = {first}, then {second}")]
    NonDeterministicStep {
        /// The seed.
        seed: u64,
        /// Number of steps taken before.
        step: usize,
        /// Name of the first differing quantity.
        value: String,
        /// Its value in the first run.
        first: f64,
        /// Its value in the replay.
        second: f64,
    },
    /// An observation entry is NaN or infinite.
    #[error("seed {seed}, step {step}: observation {value} = {got} is not finite")]
    NonFiniteObservation {
        /// The seed.
        seed: u64,
        /// Step count (0 = right after reset).
        step: usize,
        /// Name of the entry.
        value: String,
        /// The value.
        got: f64,
    },
    /// A miss distance of the metrics is negative or not finite.
    #[error(
        "seed {seed}, step {step}: agent {agent}'s {which} miss = {got} is not finite and >= 0"
    )]
    InvalidMiss {
        /// The seed.
        seed: u64,
        /// Step count.
        step: usize,
        /// The agent.
        agent: usize,
        /// `"sampled"` ([`Misses::miss`]) or `"exact"` ([`Misses::miss_exact`]).
        which: &'static str,
        /// The value.
        got: f64,
    },
    /// `step` accepted a slice whose length is not `num_actions()`.
    #[error("seed {seed}: step accepted {got} actions, num_actions() = {expected}")]
    WrongActionCountAccepted {
        /// The seed.
        seed: u64,
        /// `num_actions()`.
        expected: usize,
        /// Length that was accepted.
        got: usize,
    },
    /// `step` accepted a NaN action.
    #[error("seed {seed}: step accepted a NaN for action {index}")]
    NanActionAccepted {
        /// The seed.
        seed: u64,
        /// Index of the NaN in the action slice.
        index: usize,
    },
    /// A rejected step changed the state: the replay after it diverged.
    #[error(
        "seed {seed}: a rejected step changed the state: at step {step}, {value} = {first} \
         in the clean run, {second} after the rejected inputs"
    )]
    RejectedStepChangedState {
        /// The seed.
        seed: u64,
        /// Step count at which the divergence was seen.
        step: usize,
        /// Name of the first differing quantity.
        value: String,
        /// Its value in the clean run.
        first: f64,
        /// Its value after the rejected inputs.
        second: f64,
    },
    /// The episode did not end within `max_steps`.
    #[error("seed {seed}: the episode did not end within max_steps = {max_steps}")]
    NeverEnded {
        /// The seed.
        seed: u64,
        /// The limit.
        max_steps: usize,
    },
    /// `step` was accepted after the episode ended.
    #[error("seed {seed}: step accepted after the episode ended at step {step}")]
    StepAfterEndAccepted {
        /// The seed.
        seed: u64,
        /// Step count at which the episode had ended.
        step: usize,
    },
}

/// One recorded step of the first pass.
struct Record {
    actions: Vec<f64>,
    observation: Vec<f64>,
    misses: Vec<f64>,
    terminated: bool,
    truncated: bool,
}

/// A difference between two recorded quantities: `(name, first, second)`.
type Difference = (String, f64, f64);

fn first_difference<O: Flatten>(obs: &O, a: &[f64], b: &[f64]) -> Option<Difference> {
    if a.len() != b.len() {
        return Some(("observation length".into(), a.len() as f64, b.len() as f64));
    }
    a.iter()
        .zip(b)
        .position(|(x, y)| x.to_bits() != y.to_bits())
        .map(|i| (obs.value_name(i), a[i], b[i]))
}

/// Runs the conformance checks on `env`; `Ok` lists what was checked.
///
/// For each seed of `config`:
/// 1. reset, then step with random valid actions until the episode ends, checking
///    that observations are finite and the metrics' misses finite and `>= 0`, and that it
///    ends within `max_steps`; then check that one more step is an error;
/// 2. reset with the same seed: the observation must be bit-identical, and
///    replaying the recorded actions must reproduce observations, misses and
///    flags bit for bit;
/// 3. reset again and offer rejected inputs first (`num_actions() +- 1` and 0
///    actions, and a NaN action if `expect_nan_rejected`): each must be an error,
///    and the replay that follows must still match, so a rejected step changed
///    nothing.
///
/// ```
/// use skfacl_pursuit_game::{CheckConfig, PursuitGame, Scenario, check_env};
///
/// let mut game = PursuitGame::new(Scenario::case3())?;
/// let report = check_env(&mut game, &CheckConfig::default()).expect("conforms");
/// assert_eq!(report.episodes, 9);
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
pub fn check_env<E>(
    env: &mut E,
    config: &CheckConfig,
) -> Result<ConformanceReport, ConformanceError>
where
    E: Environment,
    E::Observation: Flatten,
    E::Metrics: Misses,
{
    let mut report = ConformanceReport {
        episodes: 0,
        steps: 0,
        checks: vec![
            "observations finite",
            "misses finite and non-negative",
            "episode ends within max_steps",
            "step after the end is an error",
            "reset is deterministic for a seed",
            "episode is reproducible for a seed and actions",
            "wrong action count is an error",
            "a rejected step changes nothing",
        ],
    };
    if config.expect_nan_rejected {
        report.checks.push("NaN action is an error");
    }
    let n = env.num_actions();
    let mut wrong_counts = vec![n + 1, 0];
    if n > 1 {
        wrong_counts.push(n - 1);
    }
    wrong_counts.retain(|&c| c != n);

    for &seed in &config.seeds {
        let mut rng = ChaCha8Rng::seed_from_u64(config.action_seed ^ seed.rotate_left(17));
        let draw = |rng: &mut ChaCha8Rng| -> Vec<f64> {
            (0..n)
                .map(|_| {
                    let u: f64 = rng.random();
                    config.action_low + u * (config.action_high - config.action_low)
                })
                .collect()
        };
        let boxed = |e: E::Error| -> BoxError { Box::new(e) };

        // Pass 1: record an episode.
        let initial = {
            let obs = reset(env, seed)?;
            let mut flat = Vec::new();
            obs.flatten_into(&mut flat);
            check_finite(obs, &flat, seed, 0)?;
            flat
        };
        report.episodes += 1;
        let mut records = Vec::new();
        let mut ended_at = None;
        for k in 0..config.max_steps {
            let actions = draw(&mut rng);
            let step = env
                .step(&actions)
                .map_err(|e| ConformanceError::StepFailed {
                    seed,
                    step: k,
                    source: boxed(e),
                })?;
            report.steps += 1;
            let mut flat = Vec::new();
            step.observation.flatten_into(&mut flat);
            check_finite(step.observation, &flat, seed, k + 1)?;
            let (terminated, truncated) = (step.terminated, step.truncated);
            let misses = misses(env.metrics());
            if let Some((index, &got)) = misses
                .iter()
                .enumerate()
                .find(|(_, d)| !(d.is_finite() && **d >= 0.0))
            {
                return Err(ConformanceError::InvalidMiss {
                    seed,
                    step: k + 1,
                    agent: index / 2,
                    which: if index % 2 == 0 { "sampled" } else { "exact" },
                    got,
                });
            }
            let done = terminated || truncated;
            if k < config.replay_steps {
                records.push(Record {
                    actions,
                    observation: flat,
                    misses,
                    terminated,
                    truncated,
                });
            }
            if done {
                ended_at = Some(k + 1);
                break;
            }
        }
        let Some(ended_at) = ended_at else {
            return Err(ConformanceError::NeverEnded {
                seed,
                max_steps: config.max_steps,
            });
        };
        if env.step(&draw(&mut rng)).is_ok() {
            return Err(ConformanceError::StepAfterEndAccepted {
                seed,
                step: ended_at,
            });
        }

        // Pass 2: same seed, same actions, same episode.
        {
            let obs = reset(env, seed)?;
            let mut flat = Vec::new();
            obs.flatten_into(&mut flat);
            if let Some((value, first, second)) = first_difference(obs, &initial, &flat) {
                return Err(ConformanceError::NonDeterministicReset {
                    seed,
                    value,
                    first,
                    second,
                });
            }
        }
        report.episodes += 1;
        replay(env, &records, &mut report.steps).map_err(|(step, (value, first, second))| {
            ConformanceError::NonDeterministicStep {
                seed,
                step,
                value,
                first,
                second,
            }
        })?;

        // Pass 3: rejected inputs first, then the replay must still match.
        reset(env, seed)?;
        report.episodes += 1;
        for &count in &wrong_counts {
            let mut actions = draw(&mut rng);
            actions.resize(count, 0.0);
            if env.step(&actions).is_ok() {
                return Err(ConformanceError::WrongActionCountAccepted {
                    seed,
                    expected: n,
                    got: count,
                });
            }
        }
        if config.expect_nan_rejected && n > 0 {
            let mut actions = draw(&mut rng);
            let index = n - 1;
            actions[index] = f64::NAN;
            if env.step(&actions).is_ok() {
                return Err(ConformanceError::NanActionAccepted { seed, index });
            }
        }
        replay(env, &records, &mut report.steps).map_err(|(step, (value, first, second))| {
            ConformanceError::RejectedStepChangedState {
                seed,
                step,
                value,
                first,
                second,
            }
        })?;
    }
    Ok(report)
}

/// `env.reset(seed)`, its failure as [`ConformanceError::ResetFailed`].
fn reset<E: Environment>(env: &mut E, seed: u64) -> Result<&E::Observation, ConformanceError> {
    env.reset(seed).map_err(|e| ConformanceError::ResetFailed {
        seed,
        source: Box::new(e),
    })
}

/// Every agent's sampled and exact miss, in that order per agent.
fn misses<M: Misses>(metrics: &M) -> Vec<f64> {
    (0..metrics.num_agents())
        .flat_map(|i| [metrics.miss(i), metrics.miss_exact(i)])
        .map(|d| d.unwrap_or(f64::NAN))
        .collect()
}

fn check_finite<O: Flatten>(
    obs: &O,
    flat: &[f64],
    seed: u64,
    step: usize,
) -> Result<(), ConformanceError> {
    match flat.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(ConformanceError::NonFiniteObservation {
            seed,
            step,
            value: obs.value_name(i),
            got: flat[i],
        }),
        None => Ok(()),
    }
}

/// Replays recorded actions and compares; on a mismatch returns the step count and
/// the difference. A step that fails outright is reported as a difference in
/// `step result` (1 = ok in the first run, 0 = error in the replay).
fn replay<E>(env: &mut E, records: &[Record], steps: &mut usize) -> Result<(), (usize, Difference)>
where
    E: Environment,
    E::Observation: Flatten,
    E::Metrics: Misses,
{
    let mut flat = Vec::new();
    for (k, r) in records.iter().enumerate() {
        let Ok(step) = env.step(&r.actions) else {
            return Err((k, ("step result".into(), 1.0, 0.0)));
        };
        *steps += 1;
        flat.clear();
        step.observation.flatten_into(&mut flat);
        if let Some(d) = first_difference(step.observation, &r.observation, &flat) {
            return Err((k + 1, d));
        }
        let flags = [
            ("terminated", r.terminated, step.terminated),
            ("truncated", r.truncated, step.truncated),
        ];
        for (name, a, b) in flags {
            if a != b {
                return Err((
                    k + 1,
                    (name.into(), f64::from(u8::from(a)), f64::from(u8::from(b))),
                ));
            }
        }
        let misses = misses(env.metrics());
        if let Some(i) = (0..r.misses.len().max(misses.len()))
            .find(|&i| r.misses.get(i).map(|d| d.to_bits()) != misses.get(i).map(|d| d.to_bits()))
        {
            let get = |d: &[f64]| d.get(i).copied().unwrap_or(f64::NAN);
            return Err((
                k + 1,
                (
                    format!(
                        "agent {}'s {} miss",
                        i / 2,
                        if i % 2 == 0 { "sampled" } else { "exact" }
                    ),
                    get(&r.misses),
                    get(&misses),
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::{PursuitGame, Scenario};

    #[test]
    fn value_names_cover_the_layout() {
        let game = PursuitGame::new(Scenario::case1()).unwrap();
        let obs = game.observation();
        let mut flat = Vec::new();
        obs.flatten_into(&mut flat);
        assert_eq!(flat.len(), 3 + 4 + 7 * 2);
        assert_eq!(obs.value_name(0), "step");
        assert_eq!(obs.value_name(4), "evader.position.y");
        assert_eq!(flat[4], -500.0);
        assert_eq!(obs.value_name(7 + 7 + 2), "pursuers[1].heading");
        assert_eq!(flat[7 + 7 + 2], 3.0);
        assert_eq!(obs.value_name(7 + 6), "pursuers[0].distance");
    }
}
