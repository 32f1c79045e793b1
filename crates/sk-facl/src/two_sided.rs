//! Training regimes of the two-sided game: self-play in alternating rounds, or with
//! both sides learning at once (`docs/two-sided.md`).
//!
//! One side learning against the other, frozen, is one call of
//! [`train_teams`](crate::train_teams) with the learning side in [`Mode::Train`] and
//! the other in [`Mode::Greedy`]; [`selfplay`] chains such calls. The population
//! methods are fictitious self-play and PSRO, both run by
//! [`population_selfplay`](crate::population_selfplay); they measure every payoff
//! with [`evaluate_pair`].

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
        Entry::new(pursuers, Mode::Greedy),
        Entry::new(evader, Mode::Greedy),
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

/// The greedy payoff of a pair of teams over several starts ([`evaluate_pair`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PairEvaluation {
    /// Mean payoff over the starts.
    pub payoff: f64,
    /// Fraction of the starts at which the evader reached its goal uncaptured.
    pub reached_goal: f64,
    /// Fraction of the starts that ended in a capture.
    pub captured: f64,
    /// Mean of the evader's miss (nearest distance of any pursuer) over the starts.
    pub min_distance: f64,
    /// Number of starts.
    pub starts: usize,
}

/// The reset seed of start `j` of an evaluation with seed `seed`:
/// `episode_seed(seed, j)`, so that the same seed gives the same starts (an
/// environment with start noise draws each start from its reset seed).
pub fn start_seed(seed: u64, j: usize) -> u64 {
    episode_seed(seed, j)
}

/// Plays `starts` greedy episodes of `pursuers` against `evader`, from
/// `reset(start_seed(seed, j))`, `j < starts`, and averages the payoff.
///
/// # Errors
/// As [`evaluate_starts`].
pub fn evaluate_pair<E>(
    env: &mut E,
    pursuers: &mut dyn Team<E::Observation>,
    evader: &mut dyn Team<E::Observation>,
    starts: usize,
    seed: u64,
) -> Result<PairEvaluation, Error>
where
    E: Environment<Metrics = EpisodeMetrics>,
{
    let mut teams = [
        Entry::new(pursuers, Mode::Greedy),
        Entry::new(evader, Mode::Greedy),
    ];
    evaluate_starts(env, &mut teams, starts, seed)
}

/// [`evaluate_pair`] for any teams that cover the environment's actions (the
/// pursuers alone, say, against a scripted evader).
///
/// # Errors
/// As [`evaluate_teams`]; [`Error::InvalidParameter`] (`starts`) for zero starts.
pub fn evaluate_starts<E>(
    env: &mut E,
    teams: &mut [Entry<'_, E::Observation>],
    starts: usize,
    seed: u64,
) -> Result<PairEvaluation, Error>
where
    E: Environment<Metrics = EpisodeMetrics>,
{
    if starts == 0 {
        return Err(Error::InvalidParameter {
            field: "starts",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    let (mut payoff, mut reached, mut captured, mut miss) = (0.0, 0usize, 0usize, 0.0);
    for j in 0..starts {
        let metrics = evaluate_teams(env, teams, start_seed(seed, j))?;
        if let Some(ev) = metrics.evader {
            payoff += ev.payoff.unwrap_or(0.0);
            reached += usize::from(ev.reached_goal());
            captured += usize::from(ev.captured_at.is_some());
            miss += ev.min_distance;
        }
    }
    let n = starts as f64;
    Ok(PairEvaluation {
        payoff: payoff / n,
        reached_goal: reached as f64 / n,
        captured: captured as f64 / n,
        min_distance: miss / n,
        starts,
    })
}
