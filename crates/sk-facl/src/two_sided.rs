//! Training regimes of the two-sided game: self-play in alternating rounds, or with
//! both sides learning at once (`docs/two-sided.md`).
//!
//! One side learning against the other, frozen, is one call of
//! [`train_teams`](crate::train_teams) with the learning side in [`Mode::Train`] and
//! the other in [`Mode::Greedy`]; [`selfplay`] chains such calls.

use crate::Error;
use crate::agent::Mode;
use crate::mixture::Mixture;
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
        Entry {
            team: pursuers,
            mode: Mode::Greedy,
        },
        Entry {
            team: evader,
            mode: Mode::Greedy,
        },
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

/// How [`fictitious_selfplay`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FictitiousConfig {
    /// Rounds; in each, both sides train one new member.
    pub rounds: usize,
    /// Training episodes of each new member (a best response).
    pub episodes: usize,
    /// Seed of the training resets (member of round `r` on side `s` trains with
    /// `episode_seed(episode_seed(env_seed, r), s)`).
    pub env_seed: u64,
    /// Training episodes of the fresh best responses that measure exploitability;
    /// 0 measures none.
    pub best_response_episodes: usize,
    /// Held-out starts of every payoff ([`evaluate_pair`]).
    pub starts: usize,
    /// Seed of the held-out starts.
    pub eval_seed: u64,
}

impl Default for FictitiousConfig {
    /// Two rounds of 50,000 episodes per side (200,000 in all), best responses of
    /// 50,000 episodes, 100 held-out starts with seed 1,000,000.
    fn default() -> Self {
        Self {
            rounds: 2,
            episodes: 50_000,
            env_seed: 0,
            best_response_episodes: 50_000,
            starts: 100,
            eval_seed: 1_000_000,
        }
    }
}

/// The exploitability of a pair of mixed strategies (NashConv of a two-player
/// zero-sum game): what a best-response evader gets against the pursuers, minus
/// what the evader gets against best-response pursuers; 0 at an equilibrium (for
/// exact best responses). A best response is the better of a fresh learner trained
/// against the pair's other side and every member of its own side's population (any
/// policy's payoff bounds the best response's), so the figure is a lower bound of
/// the true one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Exploitability {
    /// A best-response evader against the pursuers.
    pub best_evader: PairEvaluation,
    /// The evader against best-response pursuers.
    pub best_pursuers: PairEvaluation,
    /// `best_evader.payoff - best_pursuers.payoff`.
    pub nash_conv: f64,
}

/// One round of [`fictitious_selfplay`]: the pair of mixtures after it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FictitiousRound {
    /// Round index; round 0 is the pair before any training.
    pub round: usize,
    /// Members per side after the round.
    pub members: usize,
    /// The pair's payoff on the held-out starts.
    pub payoff: PairEvaluation,
    /// Its exploitability (when measured).
    pub exploitability: Option<Exploitability>,
}

/// What [`fictitious_selfplay`] returns: the populations (uniform mixtures are the
/// final strategies) and every round.
#[derive(Debug, Clone)]
pub struct FictitiousReport<P, V> {
    /// The pursuers' members, in the order they were added (the first untrained).
    pub pursuers: Vec<P>,
    /// The evader's members.
    pub evaders: Vec<V>,
    /// Round 0 (before training) and every round.
    pub rounds: Vec<FictitiousRound>,
    /// Environment steps of the members' training episodes (not of the best
    /// responses that measure exploitability).
    pub steps: usize,
}

/// Trains `fresh` for `episodes` against `opponent` (greedy); `learner_first`
/// says whether the learner is the first team of the environment (the pursuers).
fn best_response<E, T>(
    env: &mut E,
    mut fresh: T,
    opponent: &mut dyn Team<E::Observation>,
    learner_is_pursuers: bool,
    episodes: usize,
    env_seed: u64,
    progress: &mut dyn FnMut(usize),
) -> Result<(T, usize), Error>
where
    E: Environment<Metrics = EpisodeMetrics>,
    T: Team<E::Observation>,
{
    let config = TrainConfig {
        episodes,
        env_seed,
        eval_every: None,
        eval_seed: 0,
    };
    let mut last = 0;
    let report = {
        let learner = Entry {
            team: &mut fresh as &mut dyn Team<E::Observation>,
            mode: Mode::Train,
        };
        let frozen = Entry {
            team: opponent,
            mode: Mode::Greedy,
        };
        let mut teams = if learner_is_pursuers {
            [learner, frozen]
        } else {
            [frozen, learner]
        };
        train_teams(env, &mut teams, &config, |p| {
            progress(p.done - last);
            last = p.done;
        })?
    };
    Ok((fresh, report.steps))
}

/// Fictitious self-play (Heinrich, Lanctot and Silver, 2015, in its simplest
/// form): the strategy of each side is the uniform mixture of its members; in every
/// round each side trains one new member, a best response to the other side's
/// current mixture, and adds it. Before round 1 each side has one untrained member
/// (for SK-FACL, its guide alone).
///
/// After round 0 (the untrained pair) and after every round, the pair is played on
/// [`FictitiousConfig::starts`] held-out starts of `eval_env` (an environment with
/// start noise) and, with [`FictitiousConfig::best_response_episodes`] > 0, its
/// [`Exploitability`] is measured with fresh best responses trained in `env`. When
/// the best responses' budget equals the members' (the default), the best
/// responses measuring round `r` are the members of round `r + 1`, trained once.
///
/// `new_pursuers(k)` and `new_evader(k)` build fresh, untrained teams (`k` counts
/// the teams built, for seeds); `progress` counts training episodes.
///
/// # Errors
/// As [`train_teams`] and [`evaluate_pair`]; [`Error::InvalidParameter`] for zero
/// rounds or episodes.
#[allow(clippy::too_many_lines)] // one loop, read top to bottom
pub fn fictitious_selfplay<E, P, V>(
    env: &mut E,
    eval_env: &mut E,
    mut new_pursuers: impl FnMut(u64) -> Result<P, Error>,
    mut new_evader: impl FnMut(u64) -> Result<V, Error>,
    config: &FictitiousConfig,
    mut progress: impl FnMut(usize),
) -> Result<FictitiousReport<P, V>, Error>
where
    E: Environment<Metrics = EpisodeMetrics>,
    P: Team<E::Observation> + Clone,
    V: Team<E::Observation> + Clone,
{
    for (field, value) in [("rounds", config.rounds), ("episodes", config.episodes)] {
        if value == 0 {
            return Err(Error::InvalidParameter {
                field,
                value: 0.0,
                reason: "must be at least 1",
            });
        }
    }
    let mut built = 0u64;
    let mut pursuers = vec![new_pursuers(built)?];
    let mut evaders = vec![new_evader(built)?];
    built += 1;
    let mut rounds = Vec::with_capacity(config.rounds + 1);
    let mut steps = 0;
    let shared = config.best_response_episodes == config.episodes;
    // Members trained ahead, as the best responses of the previous round.
    let mut ahead: Option<(P, V)> = None;
    for round in 0..=config.rounds {
        let mut p_mix = Mixture::uniform(pursuers.clone())?;
        let mut e_mix = Mixture::uniform(evaders.clone())?;
        let payoff = evaluate_pair(
            eval_env,
            &mut p_mix,
            &mut e_mix,
            config.starts,
            config.eval_seed,
        )?;
        let seed = episode_seed(config.env_seed, round);
        // The best responses to this round's pair: the next members.
        let train_pair = |episodes: usize,
                          env: &mut E,
                          p_mix: &mut Mixture<P>,
                          e_mix: &mut Mixture<V>,
                          fresh_p: P,
                          fresh_e: V,
                          progress: &mut dyn FnMut(usize)|
         -> Result<(P, V, usize), Error> {
            let (br_e, s1) = best_response(
                env,
                fresh_e,
                p_mix,
                false,
                episodes,
                episode_seed(seed, 1),
                progress,
            )?;
            let (br_p, s2) = best_response(
                env,
                fresh_p,
                e_mix,
                true,
                episodes,
                episode_seed(seed, 0),
                progress,
            )?;
            Ok((br_p, br_e, s1 + s2))
        };
        let mut exploitability = None;
        if config.best_response_episodes > 0 {
            let (fresh_p, fresh_e) = (new_pursuers(built)?, new_evader(built)?);
            built += 1;
            let (mut br_p, mut br_e, s) = train_pair(
                config.best_response_episodes,
                env,
                &mut p_mix,
                &mut e_mix,
                fresh_p,
                fresh_e,
                &mut progress,
            )?;
            // Any policy's payoff bounds the best response's: the trained one or
            // a member of the population, whichever does best.
            let (starts, eval_seed) = (config.starts, config.eval_seed);
            let mut best_evader =
                evaluate_pair(eval_env, &mut p_mix, &mut br_e, starts, eval_seed)?;
            for member in &evaders {
                let mut member = member.clone();
                let candidate =
                    evaluate_pair(eval_env, &mut p_mix, &mut member, starts, eval_seed)?;
                if candidate.payoff > best_evader.payoff {
                    best_evader = candidate;
                }
            }
            let mut best_pursuers =
                evaluate_pair(eval_env, &mut br_p, &mut e_mix, starts, eval_seed)?;
            for member in &pursuers {
                let mut member = member.clone();
                let candidate =
                    evaluate_pair(eval_env, &mut member, &mut e_mix, starts, eval_seed)?;
                if candidate.payoff < best_pursuers.payoff {
                    best_pursuers = candidate;
                }
            }
            exploitability = Some(Exploitability {
                best_evader,
                best_pursuers,
                nash_conv: best_evader.payoff - best_pursuers.payoff,
            });
            if shared && round < config.rounds {
                steps += s;
                ahead = Some((br_p, br_e));
            }
        }
        rounds.push(FictitiousRound {
            round,
            members: pursuers.len(),
            payoff,
            exploitability,
        });
        if round == config.rounds {
            break;
        }
        let (member_p, member_e) = match ahead.take() {
            Some(pair) => pair,
            None => {
                let (fresh_p, fresh_e) = (new_pursuers(built)?, new_evader(built)?);
                built += 1;
                let (p, e, s) = train_pair(
                    config.episodes,
                    env,
                    &mut p_mix,
                    &mut e_mix,
                    fresh_p,
                    fresh_e,
                    &mut progress,
                )?;
                steps += s;
                (p, e)
            }
        };
        pursuers.push(member_p);
        evaders.push(member_e);
    }
    Ok(FictitiousReport {
        pursuers,
        evaders,
        rounds,
        steps,
    })
}
