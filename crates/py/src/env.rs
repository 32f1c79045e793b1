//! [`AgentEnv`]: the pursuit game as a learning environment for agents from
//! elsewhere: one observation vector and one normalised action per pursuer (and per
//! controlled evader), rewards from a configured [`Reward`], the guide law's heading
//! for reference.

use crate::error::Error;
use crate::modes::{ActionMode, EvaderMode};
use crate::observation::{
    EVADER_GOAL_DISTANCE, OBS_DIM, evader_observation_bounds, observation_bounds, observe_evader,
};
use crate::options::NamedScenario;
use sk_facl::{
    AnyReward, EvaderReward, Guide, Reward, RewardParams, engagement, evader_engagement,
};
use skfacl_apollonius::GuideLaw;
use skfacl_pursuit_game::{
    BehaviourSpec, Environment, EpisodeMetrics, Observation, PursuitGame, Scenario, Trajectory,
    wrap_angle,
};

/// The name of agent `i` of a game with `pursuers` pursuers: `pursuer_{i}`, then
/// `evader_0`.
fn agent_name(i: usize, pursuers: usize) -> String {
    if i < pursuers {
        format!("pursuer_{i}")
    } else {
        "evader_0".to_owned()
    }
}

/// Everything an [`AgentEnv`] is built from.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvConfig {
    /// The scenario and its name.
    pub scenario: NamedScenario,
    /// What an action means.
    pub action: ActionMode,
    /// The guide law of `guide_heading` and of correction actions.
    pub guide: Guide,
    /// The reward of every pursuer.
    pub reward: RewardParams,
    /// How the evader is played.
    pub evader: EvaderMode,
    /// Record the trajectory (for frames).
    pub record: bool,
}

/// One finite value per agent, or an error naming `option`.
fn check_values(option: &str, values: &[f64], agents: usize, pursuers: usize) -> Result<(), Error> {
    if values.len() != agents {
        let who = if agents > pursuers {
            format!("{pursuers} pursuers and the evader")
        } else {
            format!("{pursuers} pursuers")
        };
        return Err(Error::option(
            option,
            format!("{} values for {who}", values.len()),
        ));
    }
    match values.iter().position(|a| !a.is_finite()) {
        Some(i) => Err(Error::option(
            option,
            format!("the value for {} is {}", agent_name(i, pursuers), values[i]),
        )),
        None => Ok(()),
    }
}

/// The result of [`AgentEnv::step`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepEnd {
    /// A capture ended the episode.
    pub terminated: bool,
    /// The horizon ended it.
    pub truncated: bool,
}

/// The pursuit game with observation vectors, normalised actions and rewards.
///
/// Each pursuer is one agent. [`AgentEnv::reset`] and [`AgentEnv::step`] fill
/// [`AgentEnv::observations`] (`num_pursuers x OBS_DIM`, row-major) and
/// [`AgentEnv::rewards`] in place: nothing is allocated per step.
///
/// Rewards: each pursuer has its own copy of the configured reward, started at
/// every reset and asked after every step (as the trainer does). A reward that ends
/// a pursuer's learning episode early (`stop_at_pass`) pays 0 from then on. A reset
/// with `fresh = true` also restarts the rewards' memory (eq. 25 compares with the
/// previous episode), so that a seeded reset replays an episode exactly.
///
/// With [`EvaderMode::Agent`] the evader is one more agent, after the pursuers: its
/// action is the last of [`AgentEnv::step`], its observation vector
/// [`AgentEnv::evader_observation`] and its reward [`AgentEnv::evader_reward`] (the
/// two-sided game's [`EvaderReward`], as `skfacl train --side evader` pays it).
pub struct AgentEnv {
    name: String,
    game: PursuitGame,
    guide: Guide,
    action: ActionMode,
    reward: AnyReward,
    rewards_of: Vec<AnyReward>,
    learning: Vec<bool>,
    guide_headings: Vec<f64>,
    headings: Vec<f64>,
    observations: Vec<f64>,
    rewards: Vec<f64>,
    low: [f64; OBS_DIM],
    high: [f64; OBS_DIM],
    evader: Option<EvaderSlot>,
}

/// The evader's guide: goal seeking, pure pursuit of its goal on its engagement
/// (`evader_engagement`), as the command line's evader learners use it.
const EVADER_GUIDE: Guide = Guide::PurePursuit;

/// A controlled evader as an agent of an [`AgentEnv`].
#[derive(Debug)]
struct EvaderSlot {
    action: ActionMode,
    /// The reward as configured (a fresh reset starts from it).
    template: EvaderReward,
    reward: EvaderReward,
    /// The reward of the last step.
    value: f64,
    guide_heading: f64,
    observation: Vec<f64>,
    low: Vec<f64>,
    high: Vec<f64>,
}

/// The scenario the evader mode plays: a controlled evader becomes an agent, or,
/// scripted, flies its guide (goal seeking; straight on without a goal).
fn scenario_for(scenario: Scenario, evader: &EvaderMode) -> Result<Scenario, Error> {
    let has_goal = scenario.goal.is_some();
    Ok(match evader {
        EvaderMode::Agent { .. } if !has_goal => {
            return Err(Error::option(
                "evader",
                "the scenario gives the evader no goal, so it cannot be an agent \
                 (use preset \"duel\", set goal = { position = [x, y] } in the \
                 scenario file, or evader=\"scripted\")",
            ));
        }
        EvaderMode::Agent { .. } => scenario.with_evader_behaviour(BehaviourSpec::Controlled),
        EvaderMode::Scripted if scenario.evader.behaviour == BehaviourSpec::Controlled => {
            let guide = if has_goal {
                BehaviourSpec::GoalSeeking
            } else {
                BehaviourSpec::Straight
            };
            scenario.with_evader_behaviour(guide)
        }
        EvaderMode::Scripted => scenario,
    })
}

impl std::fmt::Debug for AgentEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AgentEnv")
            .field("name", &self.name)
            .field("guide", &self.guide)
            .field("action", &self.action)
            .field("observations", &self.observations)
            .finish_non_exhaustive()
    }
}

impl AgentEnv {
    /// An environment for `config`, reset with seed 0.
    ///
    /// # Errors
    /// A bad reward, or a guide law that fails at the start state.
    pub fn new(config: EnvConfig) -> Result<Self, Error> {
        let EnvConfig {
            scenario: NamedScenario { name, scenario },
            action,
            guide,
            reward,
            evader,
            record,
        } = config;
        let reward = reward
            .check()
            .map_err(|e| Error::option("reward", e.to_string()))?;
        let scenario = scenario_for(scenario, &evader)?;
        let (low, high) = observation_bounds(&scenario)?;
        let n = scenario.pursuers.len();
        let evader = match evader {
            EvaderMode::Scripted => None,
            EvaderMode::Agent { action, reward } => {
                let reward = reward
                    .check()
                    .map_err(|e| Error::option("evader_reward", e.to_string()))?;
                let (low, high) = evader_observation_bounds(&scenario)?;
                Some(EvaderSlot {
                    action,
                    template: reward.clone(),
                    reward,
                    value: 0.0,
                    guide_heading: 0.0,
                    observation: vec![0.0; low.len()],
                    low,
                    high,
                })
            }
        };
        let agents = n + usize::from(evader.is_some());
        let mut game = PursuitGame::new(scenario)?;
        game.set_recording(record);
        let mut env = Self {
            name,
            game,
            guide,
            action,
            rewards_of: vec![reward.clone(); n],
            reward,
            learning: vec![true; n],
            guide_headings: vec![0.0; n],
            headings: vec![0.0; agents],
            observations: vec![0.0; n * OBS_DIM],
            rewards: vec![0.0; n],
            low,
            high,
            evader,
        };
        env.reset(0, true)?;
        Ok(env)
    }

    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The game underneath.
    pub fn game(&self) -> &PursuitGame {
        &self.game
    }

    /// The guide law.
    pub fn guide(&self) -> &Guide {
        &self.guide
    }

    /// What an action means.
    pub fn action_mode(&self) -> ActionMode {
        self.action
    }

    /// Number of pursuers.
    pub fn num_pursuers(&self) -> usize {
        self.rewards.len()
    }

    /// Number of agents: the pursuers, and the evader when it is one.
    pub fn num_agents(&self) -> usize {
        self.headings.len()
    }

    /// The agents' names, in action order: `pursuer_0`, `pursuer_1`, ..., then
    /// `evader_0` when the evader is an agent.
    pub fn agent_names(&self) -> Vec<String> {
        let n = self.num_pursuers();
        (0..self.num_agents()).map(|i| agent_name(i, n)).collect()
    }

    /// What the evader's action means, when it is an agent.
    pub fn evader_action_mode(&self) -> Option<ActionMode> {
        self.evader.as_ref().map(|e| e.action)
    }

    /// The evader's observation vector
    /// ([`evader_observation_fields`](crate::evader_observation_fields)), when it is
    /// an agent.
    pub fn evader_observation(&self) -> Option<&[f64]> {
        self.evader.as_ref().map(|e| e.observation.as_slice())
    }

    /// Bounds of the evader's observation vector, when it is an agent.
    pub fn evader_observation_bounds(&self) -> Option<(&[f64], &[f64])> {
        self.evader
            .as_ref()
            .map(|e| (e.low.as_slice(), e.high.as_slice()))
    }

    /// The evader's distance to its goal's centre, when it is an agent.
    pub fn evader_goal_distance(&self) -> Option<f64> {
        self.evader
            .as_ref()
            .map(|e| e.observation[EVADER_GOAL_DISTANCE])
    }

    /// The evader's reward for the last step (0 after a reset), when it is an agent.
    pub fn evader_reward(&self) -> Option<f64> {
        self.evader.as_ref().map(|e| e.value)
    }

    /// Bounds of one pursuer's observation vector.
    pub fn observation_bounds(&self) -> (&[f64; OBS_DIM], &[f64; OBS_DIM]) {
        (&self.low, &self.high)
    }

    /// The observation vectors, `num_pursuers x OBS_DIM`, row-major.
    pub fn observations(&self) -> &[f64] {
        &self.observations
    }

    /// Each pursuer's reward for the last step (0 after a reset).
    pub fn rewards(&self) -> &[f64] {
        &self.rewards
    }

    /// The headings flown over the last step, one per agent.
    pub fn headings(&self) -> &[f64] {
        &self.headings
    }

    /// The episode's metrics so far (minimum distances, capture times).
    pub fn metrics(&self) -> &EpisodeMetrics {
        self.game.metrics()
    }

    /// The episode has ended (a capture or the horizon).
    pub fn is_done(&self) -> bool {
        self.game.is_done()
    }

    /// The recorded trajectory, when recording.
    pub fn trajectory(&self) -> Option<&Trajectory> {
        self.game.trajectory()
    }

    /// Starts an episode from `seed` (which draws the start under start noise;
    /// the same seed as `skfacl simulate --seed`). `fresh` also restarts the
    /// rewards' memory of the previous episode.
    ///
    /// # Errors
    /// A start that is already a capture, or a guide law that fails.
    pub fn reset(&mut self, seed: u64, fresh: bool) -> Result<(), Error> {
        if fresh {
            for r in &mut self.rewards_of {
                r.clone_from(&self.reward);
            }
        }
        let obs = Environment::reset(&mut self.game, seed)?;
        for (i, r) in self.rewards_of.iter_mut().enumerate() {
            r.start_episode(obs, i);
        }
        self.learning.fill(true);
        self.rewards.fill(0.0);
        for (h, p) in self.headings.iter_mut().zip(&obs.pursuers) {
            *h = p.heading;
        }
        if let Some(ev) = &mut self.evader {
            if fresh {
                ev.reward.clone_from(&ev.template);
            }
            let n = obs.pursuers.len();
            ev.reward.start_episode(obs, n);
            ev.value = 0.0;
            self.headings[n] = obs.evader.heading;
        }
        self.observe()
    }

    /// Applies one normalised action per agent (clipped to `[-1, 1]`; the pursuers'
    /// first, then the evader's when it is an agent) and advances one step.
    ///
    /// # Errors
    /// [`Error::Option`] naming `actions` for a wrong count or a NaN;
    /// [`Error::State`] after the end of the episode; a failing guide law.
    pub fn step(&mut self, actions: &[f64]) -> Result<StepEnd, Error> {
        let n = self.num_pursuers();
        check_values("actions", actions, self.num_agents(), n)?;
        for ((h, &a), &g) in self
            .headings
            .iter_mut()
            .zip(actions)
            .zip(&self.guide_headings)
        {
            *h = self.action.heading(a, g);
        }
        if let Some(ev) = &self.evader {
            self.headings[n] = ev.action.heading(actions[n], ev.guide_heading);
        }
        self.advance()
    }

    /// Flies one heading (rad, any finite value) per agent for one step, whatever
    /// the action meaning: exact replays of headings computed elsewhere.
    ///
    /// # Errors
    /// As [`AgentEnv::step`], naming `headings`.
    pub fn step_headings(&mut self, headings: &[f64]) -> Result<StepEnd, Error> {
        check_values("headings", headings, self.num_agents(), self.num_pursuers())?;
        self.headings.copy_from_slice(headings);
        self.advance()
    }

    fn advance(&mut self) -> Result<StepEnd, Error> {
        if self.game.is_done() {
            return Err(Error::State(
                "the episode is over: reset the environment before stepping".to_owned(),
            ));
        }
        let step = Environment::step(&mut self.game, &self.headings)?;
        let end = StepEnd {
            terminated: step.terminated,
            truncated: step.truncated,
        };
        let done = step.done();
        let obs = step.observation;
        for (i, ((r, learning), out)) in self
            .rewards_of
            .iter_mut()
            .zip(&mut self.learning)
            .zip(&mut self.rewards)
            .enumerate()
        {
            *out = if *learning {
                let value = r.reward(obs, i, done);
                *learning = !r.learning_over();
                value
            } else {
                0.0
            };
        }
        if let Some(ev) = &mut self.evader {
            ev.value = ev.reward.reward(obs, obs.pursuers.len(), done);
        }
        self.observe()?;
        Ok(end)
    }

    /// Guide headings and observation vectors at the game's current state.
    fn observe(&mut self) -> Result<(), Error> {
        let obs: &Observation = self.game.observation();
        for (i, (g, row)) in self
            .guide_headings
            .iter_mut()
            .zip(self.observations.chunks_exact_mut(OBS_DIM))
            .enumerate()
        {
            *g = self
                .guide
                .heading(&engagement(obs, i))
                .map_err(|source| Error::engine(sk_facl::Error::Guide { agent: i, source }))?;
            let p = &obs.pursuers[i];
            row.copy_from_slice(&[
                p.position.x,
                p.position.y,
                p.heading,
                obs.evader.position.x,
                obs.evader.position.y,
                obs.evader.heading,
                p.distance,
                p.believed_speed,
                p.believed_evader_speed,
                wrap_angle(*g),
                obs.time,
                obs.dt,
            ]);
        }
        if let Some(ev) = &mut self.evader {
            let n = obs.pursuers.len();
            ev.guide_heading = EVADER_GUIDE
                .heading(&evader_engagement(obs))
                .map_err(|source| Error::engine(sk_facl::Error::Guide { agent: n, source }))?;
            observe_evader(obs, ev.guide_heading, &mut ev.observation);
        }
        Ok(())
    }
}

#[cfg(test)]
// Exact equality is the property under test: the environment must fly the same
// headings as the Rust agents, bit for bit.
#[allow(clippy::float_cmp)]
mod tests;
