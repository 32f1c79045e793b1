//! Population self-play of the two-sided game: fictitious self-play and PSRO.
//!
//! Both keep a population of members per side and add, in every round, one
//! best response per side to the other side's current mixed strategy. They differ
//! in that strategy ([`MetaSolver`]): fictitious self-play mixes the members
//! uniformly; PSRO (Lanctot et al., 2017) plays every pair of members on held-out
//! starts, solves the resulting matrix game ([`MetaGame`]) and mixes the members
//! with its equilibrium weights.

use crate::Error;
use crate::agent::Mode;
use crate::meta::{MetaGame, MetaSolution};
use crate::mixture::Mixture;
use crate::teams::{Entry, Team, train_teams};
use crate::train::{TrainConfig, episode_seed};
use crate::two_sided::{PairEvaluation, evaluate_pair};
use skfacl_pursuit_game::{Environment, EpisodeMetrics};

/// How a population method mixes its members.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MetaSolver {
    /// Every member with the same weight: fictitious self-play.
    #[default]
    Uniform,
    /// The equilibrium of the meta-game between the populations: PSRO.
    Nash,
}

impl MetaSolver {
    /// The method's name: `"fictitious"` or `"psro"`.
    pub fn method_name(self) -> &'static str {
        match self {
            Self::Uniform => "fictitious",
            Self::Nash => "psro",
        }
    }
}

/// How [`population_selfplay`] runs: fictitious self-play or PSRO.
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
    /// How the members are mixed (the method).
    pub solver: MetaSolver,
    /// PSRO: starts of every entry of the meta-game.
    pub meta_starts: usize,
    /// PSRO: seed of the meta-game's starts (apart from the held-out starts, so
    /// that the weights are not fitted to the starts that measure them).
    pub meta_seed: u64,
}

impl Default for FictitiousConfig {
    /// Fictitious self-play: two rounds of 50,000 episodes per side (200,000 in
    /// all), best responses of 50,000 episodes, 100 held-out starts with seed
    /// 1,000,000; for PSRO, a meta-game over 100 starts with seed 2,000,000.
    fn default() -> Self {
        Self {
            rounds: 2,
            episodes: 50_000,
            env_seed: 0,
            best_response_episodes: 50_000,
            starts: 100,
            eval_seed: 1_000_000,
            solver: MetaSolver::Uniform,
            meta_starts: 100,
            meta_seed: 2_000_000,
        }
    }
}

impl FictitiousConfig {
    /// The default configuration of PSRO: as [`Default`], with
    /// [`MetaSolver::Nash`].
    pub fn psro() -> Self {
        Self {
            solver: MetaSolver::Nash,
            ..Self::default()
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

/// One round of [`population_selfplay`]: the pair of mixtures after it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FictitiousRound {
    /// Round index; round 0 is the pair before any training.
    pub round: usize,
    /// Members per side after the round.
    pub members: usize,
    /// The pursuers' weights over their members.
    pub pursuer_weights: Vec<f64>,
    /// The evader's weights over its members.
    pub evader_weights: Vec<f64>,
    /// PSRO: the meta-game's solution (its value and gap on the meta-game's
    /// starts).
    pub meta: Option<MetaSolution>,
    /// The pair's payoff on the held-out starts.
    pub payoff: PairEvaluation,
    /// Its exploitability (when measured).
    pub exploitability: Option<Exploitability>,
}

/// What [`population_selfplay`] returns: the populations, the final
/// weights and every round.
#[derive(Debug, Clone)]
pub struct FictitiousReport<P, V> {
    /// The pursuers' members, in the order they were added (the first untrained).
    pub pursuers: Vec<P>,
    /// The evader's members.
    pub evaders: Vec<V>,
    /// Round 0 (before training) and every round; the last round's weights are
    /// the final strategies.
    pub rounds: Vec<FictitiousRound>,
    /// PSRO: the final meta-game (pursuer members by evader members).
    pub meta_game: Option<MetaGame>,
    /// Environment steps of the members' training episodes (not of the best
    /// responses that measure exploitability).
    pub steps: usize,
}

/// Trains `fresh` for `episodes` against `opponent` (greedy);
/// `learner_is_pursuers` says whether the learner is the first team of the
/// environment (the pursuers).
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

/// The best evaluation of a best response: `play` of the trained `response`, then
/// of a copy of every member in order, keeping the first whose payoff is `better`
/// than the best so far (`better(candidate, best)`).
fn best_of<T: Clone>(
    response: &mut T,
    members: &[T],
    mut play: impl FnMut(&mut T) -> Result<PairEvaluation, Error>,
    better: impl Fn(f64, f64) -> bool,
) -> Result<PairEvaluation, Error> {
    let mut best = play(response)?;
    for member in members {
        let candidate = play(&mut member.clone())?;
        if better(candidate.payoff, best.payoff) {
            best = candidate;
        }
    }
    Ok(best)
}

/// The mixture of the members with a positive weight.
fn mixture_of<T: Clone>(members: &[T], weights: &[f64]) -> Result<Mixture<T>, Error> {
    if weights.iter().all(|&w| w > 0.0) {
        return Mixture::new(members.to_vec(), weights.to_vec());
    }
    let (kept, kept_weights): (Vec<T>, Vec<f64>) = members
        .iter()
        .zip(weights)
        .filter(|(_, w)| **w > 0.0)
        .map(|(m, &w)| (m.clone(), w))
        .unzip();
    Mixture::new(kept, kept_weights)
}

/// The payoffs of the meta-game, extended to `pursuers × evaders` members: the
/// entries already in `payoff` (of the first `rows × cols` members) are kept.
fn extend_meta<E, P, V>(
    eval_env: &mut E,
    payoff: &[f64],
    (rows, cols): (usize, usize),
    pursuers: &[P],
    evaders: &[V],
    config: &FictitiousConfig,
) -> Result<Vec<f64>, Error>
where
    E: Environment<Metrics = EpisodeMetrics>,
    P: Team<E::Observation> + Clone,
    V: Team<E::Observation> + Clone,
{
    let mut out = Vec::with_capacity(pursuers.len() * evaders.len());
    for (i, p) in pursuers.iter().enumerate() {
        for (j, e) in evaders.iter().enumerate() {
            if i < rows && j < cols {
                out.push(payoff[i * cols + j]);
            } else {
                let (mut p, mut e) = (p.clone(), e.clone());
                let pair = evaluate_pair(
                    eval_env,
                    &mut p,
                    &mut e,
                    config.meta_starts,
                    config.meta_seed,
                )?;
                out.push(pair.payoff);
            }
        }
    }
    Ok(out)
}

/// Population self-play, the method chosen by [`FictitiousConfig::solver`]
/// ([`FictitiousConfig::default`] for fictitious self-play,
/// [`FictitiousConfig::psro`] for PSRO).
///
/// Fictitious self-play (Heinrich, Lanctot and Silver, 2015, in its simplest
/// form, [`MetaSolver::Uniform`]): the strategy of each side is the uniform mixture
/// of its members; in every round each side trains one new member, a best response
/// to the other side's current mixture, and adds it. Before round 1 each side has
/// one untrained member (for SK-FACL, its guide alone).
///
/// PSRO, policy-space response oracles (Lanctot et al., 2017,
/// [`MetaSolver::Nash`]): the same, but each side's strategy is the equilibrium of
/// the meta-game: every pursuer member is played against every evader member on
/// [`FictitiousConfig::meta_starts`] starts (seed [`FictitiousConfig::meta_seed`])
/// and the matrix of mean payoffs is solved by [`MetaGame::solve`]. A member an
/// equilibrium does not play gets weight 0 (and may come back in a later round);
/// new members best-respond to the equilibrium mixtures.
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
/// rounds or episodes (or, for PSRO, zero meta-game starts).
#[allow(clippy::too_many_lines)] // one loop, read top to bottom
pub fn population_selfplay<E, P, V>(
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
    let nash = config.solver == MetaSolver::Nash;
    let mut counts = vec![("rounds", config.rounds), ("episodes", config.episodes)];
    if nash {
        counts.push(("meta_starts", config.meta_starts));
    }
    for (field, value) in counts {
        if value == 0 {
            return Err(Error::InvalidParameter {
                field,
                value: 0.0,
                reason: "must be at least 1",
            });
        }
    }
    // A fresh, untrained pair of teams; the k-th pair built gets k, for its seeds.
    let mut built = 0u64;
    let mut fresh = || -> Result<(P, V), Error> {
        let pair = (new_pursuers(built)?, new_evader(built)?);
        built += 1;
        Ok(pair)
    };
    let (first_p, first_e) = fresh()?;
    let mut pursuers = vec![first_p];
    let mut evaders = vec![first_e];
    let mut rounds = Vec::with_capacity(config.rounds + 1);
    let mut steps = 0;
    let shared = config.best_response_episodes == config.episodes;
    // Members trained ahead, as the best responses of the previous round.
    let mut ahead: Option<(P, V)> = None;
    let mut meta_payoff: Vec<f64> = Vec::new();
    let mut meta_shape = (0, 0);
    let mut meta_game = None;
    for round in 0..=config.rounds {
        let (pursuer_weights, evader_weights, meta) = if nash {
            meta_payoff = extend_meta(
                eval_env,
                &meta_payoff,
                meta_shape,
                &pursuers,
                &evaders,
                config,
            )?;
            meta_shape = (pursuers.len(), evaders.len());
            let game = MetaGame::new(pursuers.len(), evaders.len(), meta_payoff.clone())?;
            let solution = game.solve();
            meta_game = Some(game);
            (
                solution.pursuers.clone(),
                solution.evader.clone(),
                Some(solution),
            )
        } else {
            let uniform = |n: usize| vec![1.0 / n as f64; n];
            (uniform(pursuers.len()), uniform(evaders.len()), None)
        };
        let mut p_mix = mixture_of(&pursuers, &pursuer_weights)?;
        let mut e_mix = mixture_of(&evaders, &evader_weights)?;
        let payoff = evaluate_pair(
            eval_env,
            &mut p_mix,
            &mut e_mix,
            config.starts,
            config.eval_seed,
        )?;
        let seed = episode_seed(config.env_seed, round);
        // The best responses to this round's pair: the next members.
        let mut train_pair = |episodes: usize,
                              p_mix: &mut Mixture<P>,
                              e_mix: &mut Mixture<V>,
                              (fresh_p, fresh_e): (P, V)|
         -> Result<(P, V, usize), Error> {
            let (br_e, s1) = best_response(
                env,
                fresh_e,
                p_mix,
                false,
                episodes,
                episode_seed(seed, 1),
                &mut progress,
            )?;
            let (br_p, s2) = best_response(
                env,
                fresh_p,
                e_mix,
                true,
                episodes,
                episode_seed(seed, 0),
                &mut progress,
            )?;
            Ok((br_p, br_e, s1 + s2))
        };
        let mut exploitability = None;
        if config.best_response_episodes > 0 {
            let (mut br_p, mut br_e, s) = train_pair(
                config.best_response_episodes,
                &mut p_mix,
                &mut e_mix,
                fresh()?,
            )?;
            // Any policy's payoff bounds the best response's: the trained one or
            // a member of the population, whichever does best.
            let (starts, eval_seed) = (config.starts, config.eval_seed);
            let best_evader = best_of(
                &mut br_e,
                &evaders,
                |e| evaluate_pair(eval_env, &mut p_mix, e, starts, eval_seed),
                |candidate, best| candidate > best,
            )?;
            let best_pursuers = best_of(
                &mut br_p,
                &pursuers,
                |p| evaluate_pair(eval_env, p, &mut e_mix, starts, eval_seed),
                |candidate, best| candidate < best,
            )?;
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
            pursuer_weights,
            evader_weights,
            meta,
            payoff,
            exploitability,
        });
        if round == config.rounds {
            break;
        }
        let (member_p, member_e) = match ahead.take() {
            Some(pair) => pair,
            None => {
                let (p, e, s) = train_pair(config.episodes, &mut p_mix, &mut e_mix, fresh()?)?;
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
        meta_game,
        steps,
    })
}
