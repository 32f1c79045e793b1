//! Several teams of agents in one environment: pursuers and a controlled evader,
//! each with its own guide, learners and mode (one learns, the other is frozen).

use crate::Error;
use crate::agent::{EpisodeOutcome, Mode, SkFacl};
use crate::features::FeatureMap;
use crate::guide::Engagements;
use crate::reward::Reward;
use crate::train::{Evaluation, LearningCurve, Progress, TrainConfig, episode_seed};
use skfacl_apollonius::GuideLaw;
use skfacl_facl::Learner;
use skfacl_pursuit_game::{Environment, EpisodeMetrics, Misses, Payoff, Step};

/// A group of consecutive agents acting in an environment beside other groups: what
/// [`run_teams`] steps. [`SkFacl`] is a team; any other controller implements the
/// five methods (the actions of agents `first_agent()..first_agent() + num_agents()`).
pub trait Team<O: ?Sized> {
    /// Index of the team's first agent in the observation and the action vector.
    fn first_agent(&self) -> usize;
    /// Number of agents in the team.
    fn num_agents(&self) -> usize;
    /// Starts an episode at its first observation and chooses the first actions.
    ///
    /// # Errors
    /// The team's own errors (guide, learners), naming the agent.
    fn begin_episode(&mut self, obs: &O, env_seed: u64, mode: Mode) -> Result<(), Error>;
    /// The actions chosen for the coming step, one per agent of the team.
    fn actions(&self) -> &[f64];
    /// Learns from `step`, the step that led to its observation (when training), and,
    /// unless the episode ended, chooses the next actions.
    ///
    /// # Errors
    /// The team's own errors, naming the agent.
    fn after_step(&mut self, step: &Step<'_, O>, mode: Mode) -> Result<(), Error>;
}

impl<O, G, L, F, R> Team<O> for SkFacl<G, L, F, R>
where
    O: Engagements + ?Sized,
    G: GuideLaw,
    L: Learner,
    F: FeatureMap<O>,
    R: Reward<O>,
{
    fn first_agent(&self) -> usize {
        SkFacl::first_agent(self)
    }

    fn num_agents(&self) -> usize {
        SkFacl::num_agents(self)
    }

    fn begin_episode(&mut self, obs: &O, env_seed: u64, mode: Mode) -> Result<(), Error> {
        SkFacl::begin_episode(self, obs, env_seed, mode)
    }

    fn actions(&self) -> &[f64] {
        self.headings()
    }

    fn after_step(&mut self, step: &Step<'_, O>, mode: Mode) -> Result<(), Error> {
        SkFacl::after_step(self, step, mode)
    }
}

/// One team and the mode it runs in for an episode of [`run_teams`].
pub struct Entry<'a, O: ?Sized> {
    /// The team.
    pub team: &'a mut dyn Team<O>,
    /// Train (explore and learn), greedy or explore.
    pub mode: Mode,
}

impl<'a, O: ?Sized> Entry<'a, O> {
    /// `team`, running in `mode`.
    pub fn new(team: &'a mut dyn Team<O>, mode: Mode) -> Self {
        Self { team, mode }
    }
}

impl<O: ?Sized> std::fmt::Debug for Entry<'_, O> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Entry")
            .field("first_agent", &self.team.first_agent())
            .field("num_agents", &self.team.num_agents())
            .field("mode", &self.mode)
            .finish()
    }
}

/// Runs one episode of `env` from `reset(env_seed)` with several teams, each
/// controlling its own agents in its own mode; their actions are gathered into one
/// action vector per step (PettingZoo's parallel API).
///
/// The teams must cover the environment's actions exactly once:
/// `[0, num_actions())` split into the teams' consecutive ranges, in any order.
///
/// # Errors
/// [`Error::ActionCount`] if the teams do not cover the actions exactly once
/// ([`Error::LearnerCount`] if a team reaches past the observation's agents); the
/// environment's and the teams' errors.
pub fn run_teams<E>(
    env: &mut E,
    teams: &mut [Entry<'_, E::Observation>],
    env_seed: u64,
) -> Result<EpisodeOutcome, Error>
where
    E: Environment,
{
    let n = env.num_actions();
    let mut covered = vec![0_usize; n];
    let mut total = 0;
    for entry in teams.iter() {
        let (first, count) = (entry.team.first_agent(), entry.team.num_agents());
        total += count;
        for slot in covered.iter_mut().skip(first).take(count) {
            *slot += 1;
        }
        if first + count > n {
            total = usize::MAX;
        }
    }
    if total != n || covered.iter().any(|&c| c != 1) {
        return Err(Error::ActionCount {
            expected: n,
            agents: teams.iter().map(|e| e.team.num_agents()).sum(),
        });
    }
    let mut actions = vec![0.0; n];
    let obs = env.reset(env_seed).map_err(Error::env)?;
    for entry in teams.iter_mut() {
        entry.team.begin_episode(obs, env_seed, entry.mode)?;
    }
    let mut steps = 0;
    loop {
        for entry in teams.iter() {
            let (first, count) = (entry.team.first_agent(), entry.team.num_agents());
            let chosen = entry.team.actions();
            if chosen.len() != count {
                return Err(Error::ActionCount {
                    expected: count,
                    agents: chosen.len(),
                });
            }
            actions[first..first + count].copy_from_slice(chosen);
        }
        let step = env.step(&actions).map_err(Error::env)?;
        steps += 1;
        let (terminated, truncated) = (step.terminated, step.truncated);
        for entry in teams.iter_mut() {
            entry.team.after_step(&step, entry.mode)?;
        }
        if terminated || truncated {
            return Ok(EpisodeOutcome { steps, terminated });
        }
    }
}

/// What [`train_teams`] returns; `M` is the environment's metrics type.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TeamsReport<M = EpisodeMetrics> {
    /// One learning curve per team, in the order of the entries: the misses of the
    /// team's agents in every training episode ([`Misses`] of agents
    /// `first_agent()..`), whether the team learned or not.
    pub curves: Vec<LearningCurve>,
    /// The payoff of every training episode ([`Payoff`]; NaN where the game has
    /// none).
    pub payoff: Vec<f64>,
    /// Evaluations with every team greedy (when [`TrainConfig::eval_every`] is set).
    pub evaluations: Vec<Evaluation<M>>,
    /// Environment steps taken by the training episodes.
    pub steps: usize,
}

/// Runs one episode of [`run_teams`] with every team greedy, whatever its entry's
/// mode (the modes are restored), and returns the episode's metrics. Nothing is
/// learned, and no training stream is drawn from.
///
/// # Errors
/// As [`run_teams`].
pub fn evaluate_teams<E>(
    env: &mut E,
    teams: &mut [Entry<'_, E::Observation>],
    env_seed: u64,
) -> Result<E::Metrics, Error>
where
    E: Environment,
    E::Metrics: Clone,
{
    let modes: Vec<Mode> = teams.iter().map(|e| e.mode).collect();
    for entry in teams.iter_mut() {
        entry.mode = Mode::Greedy;
    }
    let result = run_teams(env, teams, env_seed);
    for (entry, mode) in teams.iter_mut().zip(modes) {
        entry.mode = mode;
    }
    result.map(|_| env.metrics().clone())
}

/// Trains several teams in one environment for `config.episodes` episodes, each from
/// `reset(episode_seed(config.env_seed, k))`: every team in its entry's mode (one
/// side learning against a frozen other, [`Mode::Train`] and [`Mode::Greedy`], or
/// both learning at once). Records each team's learning curve and the payoff of
/// every episode; with [`TrainConfig::eval_every`], evaluates every team greedily
/// ([`evaluate_teams`]) before the first episode and every so many episodes.
///
/// Recording is off while training and restored on every return, as for
/// [`train`](crate::train). For one team this is [`train`](crate::train): the same
/// episodes, the same learning, bit for bit.
///
/// An evader learning against frozen knowledge-control pursuers in the duel:
///
/// ```
/// use sk_facl::{
///     Entry, EvaderLearningConfig, Guide, LearningConfig, Method, Mode, TrainConfig,
///     apollonius, train_teams,
/// };
/// use skfacl_pursuit_game::{BehaviourSpec, PursuitGame, Scenario};
///
/// let duel = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
/// let mut game = PursuitGame::new(duel)?;
/// let mut pursuers = LearningConfig::project_default()
///     .build(Method::KnowledgeControl, apollonius(), 2, 0)?;
/// let mut evader = EvaderLearningConfig::evader_default()
///     .build(Method::SkFacl, Guide::PurePursuit, 1, 7)?
///     .with_first_agent(2); // after the two pursuers
/// let mut teams = [
///     Entry { team: &mut pursuers, mode: Mode::Greedy },
///     Entry { team: &mut evader, mode: Mode::Train },
/// ];
/// let config = TrainConfig { episodes: 5, ..TrainConfig::default() };
/// let report = train_teams(&mut game, &mut teams, &config, |_| {})?;
/// assert_eq!(report.payoff.len(), 5);
/// assert_eq!(report.curves[1].miss.len(), 1); // the evader's miss
/// # Ok::<(), sk_facl::Error>(())
/// ```
///
/// # Errors
/// As [`run_teams`]; training stops at the first error.
pub fn train_teams<E>(
    env: &mut E,
    teams: &mut [Entry<'_, E::Observation>],
    config: &TrainConfig,
    progress: impl FnMut(Progress),
) -> Result<TeamsReport<E::Metrics>, Error>
where
    E: Environment,
    E::Metrics: Misses + Payoff + Clone,
{
    train_teams_with_payoff(env, teams, config, Payoff::payoff, progress)
}

/// [`train_teams`] for any metrics, with the payoff read by `payoff` (NaN where it
/// returns `None`): a one-sided game whose metrics have no [`Payoff`] passes
/// `|_| None`. With [`Payoff::payoff`] this is [`train_teams`].
///
/// # Errors
/// As [`train_teams`].
pub fn train_teams_with_payoff<E>(
    env: &mut E,
    teams: &mut [Entry<'_, E::Observation>],
    config: &TrainConfig,
    mut payoff: impl FnMut(&E::Metrics) -> Option<f64>,
    mut progress: impl FnMut(Progress),
) -> Result<TeamsReport<E::Metrics>, Error>
where
    E: Environment,
    E::Metrics: Misses + Clone,
{
    let mut report = TeamsReport {
        curves: teams
            .iter()
            .map(|e| LearningCurve::with_capacity(e.team.num_agents(), config.episodes))
            .collect(),
        payoff: Vec::with_capacity(config.episodes),
        evaluations: Vec::new(),
        steps: 0,
    };
    let recording = env.set_recording(false);
    let result = (|| -> Result<(), Error> {
        for k in 0..config.episodes {
            config.record_evaluation(k, &mut report.evaluations, |seed| {
                evaluate_teams(env, teams, seed)
            })?;
            let outcome = run_teams(env, teams, episode_seed(config.env_seed, k))?;
            report.steps += outcome.steps;
            let metrics = env.metrics();
            for (entry, curve) in teams.iter().zip(&mut report.curves) {
                curve.record(metrics, entry.team.first_agent());
            }
            report.payoff.push(payoff(metrics).unwrap_or(f64::NAN));
            progress(Progress {
                done: k + 1,
                total: config.episodes,
            });
        }
        config.record_evaluation(config.episodes, &mut report.evaluations, |seed| {
            evaluate_teams(env, teams, seed)
        })?;
        Ok(())
    })();
    env.set_recording(recording);
    result.map(|()| report)
}
