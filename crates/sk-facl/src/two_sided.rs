//! Training regimes of the two-sided game: self-play in alternating rounds, or with
//! both sides learning at once (`docs/two-sided.md`).
//!
//! One side learning against the other, frozen, is one call of
//! [`train_teams`](crate::train_teams) with the learning side in [`Mode::Train`] and
//! the other in [`Mode::Greedy`]; [`selfplay`] chains such calls.

use crate::Error;
use crate::agent::Mode;
use crate::policy::Side;
use crate::teams::{Entry, Team, evaluate_teams, train_teams};
use crate::train::{Progress, TrainConfig, episode_seed};
use skfacl_pursuit_game::{Environment, EpisodeMetrics, Misses, Payoff};

/// How [`selfplay`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SelfPlayConfig {
    /// Number of rounds.
    pub rounds: usize,
    /// Training episodes per round.
    pub episodes: usize,
    /// Seed of the environment resets (round `r`, episode `k` resets with
    /// `episode_seed(episode_seed(env_seed, r), k)`).
    pub env_seed: u64,
    /// Environment seed of the greedy evaluation after every round.
    pub eval_seed: u64,
    /// The side that learns in round 0; the sides then take turns.
    pub first: Side,
    /// Both sides learn in every round instead of taking turns.
    pub simultaneous: bool,
}

impl Default for SelfPlayConfig {
    /// Ten rounds of 1000 episodes, the evader first, seeds 0, taking turns.
    fn default() -> Self {
        Self {
            rounds: 10,
            episodes: 1000,
            env_seed: 0,
            eval_seed: 0,
            first: Side::Evader,
            simultaneous: false,
        }
    }
}

impl SelfPlayConfig {
    /// The side that learns in round `round`; `None` when both do.
    pub fn learner(&self, round: usize) -> Option<Side> {
        if self.simultaneous {
            None
        } else if round.is_multiple_of(2) {
            Some(self.first)
        } else {
            Some(self.first.other())
        }
    }
}

/// One round of [`selfplay`].
#[derive(Debug, Clone, PartialEq)]
pub struct SelfPlayRound<M = EpisodeMetrics> {
    /// Round index, from 0.
    pub round: usize,
    /// The side that learned (`None`: both).
    pub side: Option<Side>,
    /// Payoff of the greedy evaluation after the round (NaN where the game has
    /// none).
    pub payoff: f64,
    /// Mean payoff of the round's training episodes (with exploration).
    pub training_payoff: f64,
    /// Metrics of the greedy evaluation after the round.
    pub metrics: M,
}

/// What [`selfplay`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct SelfPlayReport<M = EpisodeMetrics> {
    /// The greedy evaluation before the first round.
    pub initial: M,
    /// Every round, in order.
    pub rounds: Vec<SelfPlayRound<M>>,
    /// Environment steps of the training episodes.
    pub steps: usize,
}

/// Self-play of two teams in one environment: in round `r` the side
/// [`SelfPlayConfig::learner`] names learns for [`SelfPlayConfig::episodes`]
/// episodes against the other's latest policy, frozen (greedy), then both are
/// evaluated greedily. With [`SelfPlayConfig::simultaneous`], both learn in every
/// round.
///
/// Deterministic: the same teams (built from the same seeds) and configuration give
/// the same rounds, bit for bit. `progress` counts the training episodes of every
/// round.
///
/// # Errors
/// As [`train_teams`].
pub fn selfplay<E>(
    env: &mut E,
    pursuers: &mut dyn Team<E::Observation>,
    evader: &mut dyn Team<E::Observation>,
    config: &SelfPlayConfig,
    mut progress: impl FnMut(Progress),
) -> Result<SelfPlayReport<E::Metrics>, Error>
where
    E: Environment,
    E::Metrics: Misses + Payoff + Clone,
{
    let total = config.rounds.saturating_mul(config.episodes);
    let mode = |learns: bool| if learns { Mode::Train } else { Mode::Greedy };
    let mut teams = [
        Entry {
            team: pursuers,
            mode: Mode::Greedy,
        },
        Entry {
            team: evader,
            mode: Mode::Greedy,
        },
    ];
    let initial = evaluate_teams(env, &mut teams, config.eval_seed)?;
    let mut rounds = Vec::with_capacity(config.rounds);
    let mut steps = 0;
    for round in 0..config.rounds {
        let side = config.learner(round);
        teams[0].mode = mode(side != Some(Side::Evader));
        teams[1].mode = mode(side != Some(Side::Pursuers));
        let train = TrainConfig {
            episodes: config.episodes,
            env_seed: episode_seed(config.env_seed, round),
            eval_every: None,
            eval_seed: config.eval_seed,
        };
        let done = round * config.episodes;
        let report = train_teams(env, &mut teams, &train, |p| {
            progress(Progress {
                done: done + p.done,
                total,
            });
        })?;
        steps += report.steps;
        let training_payoff = if report.payoff.is_empty() {
            f64::NAN
        } else {
            report.payoff.iter().sum::<f64>() / report.payoff.len() as f64
        };
        let metrics = evaluate_teams(env, &mut teams, config.eval_seed)?;
        rounds.push(SelfPlayRound {
            round,
            side,
            payoff: metrics.payoff().unwrap_or(f64::NAN),
            training_payoff,
            metrics,
        });
    }
    Ok(SelfPlayReport {
        initial,
        rounds,
        steps,
    })
}
