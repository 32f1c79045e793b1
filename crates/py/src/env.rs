//! [`AgentEnv`]: the pursuit game as a learning environment for agents from
//! elsewhere: one observation vector and one normalised action per pursuer (and per
//! controlled evader), rewards from a configured [`Reward`], the guide law's heading
//! for reference.

use crate::error::Error;
use crate::options::NamedScenario;
use sk_facl::{
    AnyReward, EvaderReward, EvaderRewardParams, Guide, Reward, RewardParams, engagement,
    evader_engagement,
};
use skfacl_apollonius::GuideLaw;
use skfacl_pursuit_game::{
    BehaviourSpec, Environment, EpisodeMetrics, Observation, PursuitGame, Scenario, Trajectory,
    wrap_angle,
};
use std::f64::consts::PI;

/// The fields of one pursuer's observation vector, in order.
///
/// Angles are radians, counter-clockwise from +x, in `[-pi, pi]`; lengths, speeds
/// and times in the scenario's units. The believed speeds are the pursuer's
/// knowledge (they differ from the true speed under a speed error, which the
/// pursuer does not observe); `guide_heading` is the configured guide law's heading
/// for this pursuer at this state; `dt` is the time step (constant).
pub const OBSERVATION_FIELDS: [&str; 12] = [
    "x",
    "y",
    "heading",
    "evader_x",
    "evader_y",
    "evader_heading",
    "distance",
    "believed_speed",
    "believed_evader_speed",
    "guide_heading",
    "time",
    "dt",
];

/// Length of one pursuer's observation vector.
pub const OBS_DIM: usize = OBSERVATION_FIELDS.len();

/// The fields of a controlled evader's observation vector for `pursuers` pursuers,
/// in order: its own state (`x`, `y`, `heading`, `speed`: its true speed), its goal
/// (`goal_x`, `goal_y`, `goal_radius`, `goal_distance` from the evader to the goal's
/// centre), `guide_heading` (its goal-seeking guide: the line of sight to the goal),
/// then for every pursuer `i` `pursuer_{i}_x`, `pursuer_{i}_y`, `pursuer_{i}_heading`,
/// `pursuer_{i}_speed` (true speed) and `pursuer_{i}_distance`, and last `time` and
/// `dt`. Units as in [`OBSERVATION_FIELDS`].
pub fn evader_observation_fields(pursuers: usize) -> Vec<String> {
    let own = [
        "x",
        "y",
        "heading",
        "speed",
        "goal_x",
        "goal_y",
        "goal_radius",
        "goal_distance",
        "guide_heading",
    ];
    let mut fields: Vec<String> = own.iter().map(|f| (*f).to_owned()).collect();
    for i in 0..pursuers {
        for f in PURSUER_FIELDS {
            fields.push(format!("pursuer_{i}_{f}"));
        }
    }
    fields.extend(["time".to_owned(), "dt".to_owned()]);
    fields
}

/// Index of `goal_distance` in the evader's observation.
const EVADER_GOAL_DISTANCE: usize = 7;

/// The values of each pursuer in the evader's observation.
const PURSUER_FIELDS: [&str; 5] = ["x", "y", "heading", "speed", "distance"];

/// Length of a controlled evader's observation vector for `pursuers` pursuers.
pub fn evader_obs_dim(pursuers: usize) -> usize {
    11 + PURSUER_FIELDS.len() * pursuers
}

/// The name of agent `i` of a game with `pursuers` pursuers: `pursuer_{i}`, then
/// `evader_0`.
fn agent_name(i: usize, pursuers: usize) -> String {
    if i < pursuers {
        format!("pursuer_{i}")
    } else {
        "evader_0".to_owned()
    }
}

/// How the evader is played.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EvaderMode {
    /// By the scenario's behaviour (the duel's goal-seeking evader). A scenario whose
    /// evader is controlled is played by the evader's guide instead: goal seeking
    /// (straight on without a goal).
    Scripted,
    /// As agent `evader_0`, after the pursuers: one more observation vector
    /// ([`evader_observation_fields`]), action and reward. The scenario must give the
    /// evader a goal.
    Agent {
        /// What its action means, on its goal-seeking guide.
        action: ActionMode,
        /// Its reward (the two-sided game's, [`EvaderReward`]).
        reward: EvaderRewardParams,
    },
}

/// What a normalised action `a` in `[-1, 1]` commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActionMode {
    /// A correction to the guide law's heading: the pursuer flies
    /// `wrap(guide_heading + a * max_correction)` (SK-FACL's action; `a = 0` is the
    /// guide law alone, knowledge control).
    Correction {
        /// Correction at `|a| = 1` (rad), in `(0, pi]`.
        max_correction: f64,
    },
    /// An absolute heading: the pursuer flies `a * pi`.
    Heading,
}

impl ActionMode {
    /// The mode named `correction` or `heading`.
    ///
    /// # Errors
    /// [`Error::Option`] naming `action` or `max_correction`.
    pub fn parse(name: &str, max_correction: Option<f64>) -> Result<Self, Error> {
        Self::parse_named(name, max_correction, ("action", "max_correction"))
    }

    /// As [`ActionMode::parse`], with errors naming `options` (the option of the
    /// name, the option of the maximum correction).
    ///
    /// # Errors
    /// [`Error::Option`] naming one of `options`.
    pub fn parse_named(
        name: &str,
        max_correction: Option<f64>,
        options: (&str, &str),
    ) -> Result<Self, Error> {
        let (action, max) = options;
        match name {
            "correction" => {
                let max_correction = max_correction.unwrap_or(PI);
                if max_correction > 0.0 && max_correction <= PI {
                    Ok(ActionMode::Correction { max_correction })
                } else {
                    Err(Error::option(
                        max,
                        format!("{max_correction} is not in (0, pi]"),
                    ))
                }
            }
            "heading" if max_correction.is_some() => Err(Error::option(
                max,
                format!("only {action}=\"correction\" has a maximum correction"),
            )),
            "heading" => Ok(ActionMode::Heading),
            other => Err(Error::option(
                action,
                format!("unknown action meaning {other:?}; use \"correction\" or \"heading\""),
            )),
        }
    }

    /// The mode's name: `correction` or `heading`.
    pub fn name(self) -> &'static str {
        match self {
            ActionMode::Correction { .. } => "correction",
            ActionMode::Heading => "heading",
        }
    }

    /// The heading commanded by the normalised action `a` (clipped to `[-1, 1]`)
    /// at guide heading `guide`.
    #[inline]
    pub fn heading(self, a: f64, guide: f64) -> f64 {
        let a = a.clamp(-1.0, 1.0);
        match self {
            ActionMode::Correction { max_correction } => wrap_angle(guide + a * max_correction),
            ActionMode::Heading => a * PI,
        }
    }

    /// The normalised action that commands `heading` at guide heading `guide` (the
    /// inverse of [`ActionMode::heading`] up to rounding; a correction beyond
    /// `max_correction` is clipped).
    #[inline]
    pub fn action(self, heading: f64, guide: f64) -> f64 {
        match self {
            ActionMode::Correction { max_correction } => {
                (wrap_angle(heading - guide) / max_correction).clamp(-1.0, 1.0)
            }
            ActionMode::Heading => (wrap_angle(heading) / PI).clamp(-1.0, 1.0),
        }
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

/// Lower and upper bounds of one pursuer's observation vector for a scenario: every
/// value an episode can produce lies within them (positions move at most
/// `speed * horizon` from the start).
pub fn observation_bounds(scenario: &Scenario) -> Result<([f64; OBS_DIM], [f64; OBS_DIM]), Error> {
    let speeds = scenario.pursuer_speeds()?;
    let max_speed = speeds
        .iter()
        .flat_map(|s| [s.true_speed, s.believed_speed, s.believed_evader_speed])
        .chain([scenario.evader.speed])
        .fold(0.0, f64::max);
    let noise = scenario.start_noise.map_or(0.0, |n| n.position);
    let start = scenario
        .pursuers
        .iter()
        .map(|p| p.position)
        .chain([scenario.evader.position])
        .flat_map(|p| [p.x.abs(), p.y.abs()])
        .fold(0.0, f64::max);
    // A margin of 1 % against rounding over many steps.
    let reach = (start + noise + max_speed * scenario.horizon) * 1.01 + 1.0;
    let far = 2.0 * core::f64::consts::SQRT_2 * reach;
    let speed = max_speed * 1.01 + 1.0;
    let time = scenario.horizon + scenario.dt;
    let low = [
        -reach, -reach, -PI, -reach, -reach, -PI, 0.0, 0.0, 0.0, -PI, 0.0, 0.0,
    ];
    let high = [
        reach,
        reach,
        PI,
        reach,
        reach,
        PI,
        far,
        speed,
        speed,
        PI,
        time,
        scenario.dt,
    ];
    Ok((low, high))
}

/// Lower and upper bounds of a controlled evader's observation vector
/// ([`evader_observation_fields`]) for a scenario with a goal, as
/// [`observation_bounds`] for a pursuer's.
///
/// # Errors
/// [`Error::Option`] naming `evader` for a scenario without a goal.
pub fn evader_observation_bounds(scenario: &Scenario) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let goal = scenario
        .goal
        .ok_or_else(|| Error::option("evader", "the scenario gives the evader no goal"))?;
    let (low, high) = observation_bounds(scenario)?;
    let g = goal.position;
    // Every position lies within `high[0]` of the origin; the goal's distance from
    // any of them is bounded through the goal's own coordinates.
    let reach = high[0];
    let far = core::f64::consts::SQRT_2 * (reach + g.x.abs().max(g.y.abs())) * 1.01 + 1.0;
    let (speed, time, dt) = (high[7], high[10], high[11]);
    // The goal's values are constants; their bounds are intervals around them (a
    // box with a zero-width side puzzles some checkers).
    let at = reach.max((g.x.abs().max(g.y.abs()) + 1.0) * 1.01);
    let mut lo = vec![-reach, -reach, -PI, 0.0, -at, -at, 0.0, 0.0, -PI];
    let mut hi = vec![reach, reach, PI, speed, at, at, goal.radius, far, PI];
    for _ in &scenario.pursuers {
        lo.extend([-reach, -reach, -PI, 0.0, 0.0]);
        hi.extend([reach, reach, PI, speed, high[6]]);
    }
    lo.extend([low[10], low[11]]);
    hi.extend([time, dt]);
    Ok((lo, hi))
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

    /// The evader's observation vector ([`evader_observation_fields`]), when it is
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

/// The evader's observation vector ([`evader_observation_fields`]) of `obs`.
fn observe_evader(obs: &Observation, guide_heading: f64, row: &mut [f64]) {
    let e = &obs.evader;
    let (goal, radius) = obs
        .goal
        .map_or((e.position, 0.0), |g| (g.position, g.radius));
    row[..9].copy_from_slice(&[
        e.position.x,
        e.position.y,
        e.heading,
        e.speed,
        goal.x,
        goal.y,
        radius,
        (goal - e.position).norm(),
        wrap_angle(guide_heading),
    ]);
    for (p, out) in obs
        .pursuers
        .iter()
        .zip(row[9..].chunks_exact_mut(PURSUER_FIELDS.len()))
    {
        out.copy_from_slice(&[
            p.position.x,
            p.position.y,
            p.heading,
            p.true_speed,
            p.distance,
        ]);
    }
    let k = row.len() - 2;
    row[k] = obs.time;
    row[k + 1] = obs.dt;
}

#[cfg(test)]
// Exact equality is the property under test: the environment must fly the same
// headings as the Rust agents, bit for bit.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::options::ScenarioOptions;
    use sk_facl::{LearningConfig, Method, Mode, apollonius, evaluate};

    fn env(preset: &str, action: ActionMode, reward: RewardParams) -> AgentEnv {
        AgentEnv::new(EnvConfig {
            scenario: ScenarioOptions {
                preset: Some(preset.into()),
                ..Default::default()
            }
            .load()
            .unwrap(),
            action,
            guide: apollonius(),
            reward,
            evader: EvaderMode::Scripted,
            record: false,
        })
        .unwrap()
    }

    /// The duel with `evader` (pursuers: corrections of up to pi, the default reward).
    fn duel(scenario: Scenario, evader: EvaderMode) -> Result<AgentEnv, Error> {
        AgentEnv::new(EnvConfig {
            scenario: NamedScenario {
                name: "duel".into(),
                scenario,
            },
            action: ActionMode::Correction { max_correction: PI },
            guide: apollonius(),
            reward: LearningConfig::project_default().reward,
            evader,
            record: false,
        })
    }

    fn agent(action: ActionMode) -> EvaderMode {
        EvaderMode::Agent {
            action,
            reward: EvaderRewardParams::default(),
        }
    }

    fn run(env: &mut AgentEnv, mut policy: impl FnMut(&[f64]) -> Vec<f64>) -> (usize, StepEnd) {
        let mut steps = 0;
        loop {
            let actions = policy(env.observations());
            let end = env.step(&actions).unwrap();
            steps += 1;
            if end.terminated || end.truncated {
                return (steps, end);
            }
        }
    }

    #[test]
    fn zero_corrections_are_knowledge_control_bit_for_bit() {
        for preset in ["case1", "case2", "case3"] {
            let mut e = env(
                preset,
                ActionMode::Correction {
                    max_correction: 0.5,
                },
                RewardParams::default(),
            );
            let (steps, end) = run(&mut e, |_| vec![0.0; 2]);
            assert_eq!(steps, 200);
            assert!(end.truncated && !end.terminated);
            let mut game = PursuitGame::new(Scenario::preset(preset).unwrap()).unwrap();
            let mut kc = LearningConfig::paper()
                .build(Method::KnowledgeControl, apollonius(), 2, 0)
                .unwrap();
            let expected = evaluate(&mut kc, &mut game, 0, Mode::Greedy).unwrap();
            assert_eq!(e.metrics(), &expected, "{preset}");
        }
    }

    #[test]
    fn observations_describe_the_state_within_their_bounds() {
        let mut e = env("case2", ActionMode::Heading, RewardParams::default());
        let (low, high) = (*e.observation_bounds().0, *e.observation_bounds().1);
        let mut step = 0;
        run(&mut e, |obs| {
            for row in obs.chunks_exact(OBS_DIM) {
                for (k, v) in row.iter().enumerate() {
                    assert!(
                        low[k] <= *v && *v <= high[k],
                        "{} = {v}",
                        OBSERVATION_FIELDS[k]
                    );
                }
                let (dx, dy) = (row[3] - row[0], row[4] - row[1]);
                assert!(((dx * dx + dy * dy).sqrt() - row[6]).abs() < 1e-9);
                assert_eq!(row[10], step as f64);
                assert_eq!(row[11], 1.0);
                // Case 2: believed speeds are the nominal ones.
                assert_eq!((row[7], row[8]), (45.0, 50.0));
            }
            step += 1;
            // Fly straight up: the pursuers' headings after the step are pi / 2.
            vec![0.5, 0.5]
        });
        assert!(e.headings().iter().all(|&h| h == 0.5 * PI));
        let row = &e.observations()[..OBS_DIM];
        assert_eq!(row[2], 0.5 * PI);
    }

    #[test]
    fn actions_are_clipped_and_checked() {
        let mut e = env("case1", ActionMode::Heading, RewardParams::default());
        e.step(&[7.0, -3.0]).unwrap();
        assert_eq!(e.headings(), &[PI, -PI]);
        let err = e.step(&[0.0]).unwrap_err();
        assert!(
            matches!(&err, Error::Option { option, .. } if option == "actions"),
            "{err}"
        );
        let err = e.step(&[0.0, f64::NAN]).unwrap_err().to_string();
        assert!(err.contains("pursuer_1") && err.contains("NaN"), "{err}");
        // A rejected step changed nothing.
        assert_eq!(e.game().observation().step, 1);
        while !e.is_done() {
            e.step(&[0.0, 0.0]).unwrap();
        }
        assert!(matches!(e.step(&[0.0, 0.0]), Err(Error::State(_))));
    }

    #[test]
    fn action_and_heading_are_inverse() {
        let modes = [
            ActionMode::Heading,
            ActionMode::Correction { max_correction: PI },
            ActionMode::Correction {
                max_correction: 0.25,
            },
        ];
        for mode in modes {
            for k in -20..=20 {
                let a = f64::from(k) / 20.0;
                let guide = 0.3 * f64::from(k);
                let heading = mode.heading(a, guide);
                let back = mode.action(heading, guide);
                assert!(
                    (back - a).abs() < 1e-12 || (a.abs() == 1.0 && back.abs() == 1.0),
                    "{mode:?} {a} -> {heading} -> {back}"
                );
            }
        }
        assert!(matches!(
            ActionMode::parse("correction", Some(4.0)),
            Err(Error::Option { option, .. }) if option == "max_correction"
        ));
        assert!(matches!(
            ActionMode::parse("heading", Some(1.0)),
            Err(Error::Option { option, .. }) if option == "max_correction"
        ));
        assert!(matches!(
            ActionMode::parse("turn", None),
            Err(Error::Option { option, .. }) if option == "action"
        ));
    }

    #[test]
    fn rewards_follow_the_configured_reward() {
        let zem = LearningConfig::project_default().reward;
        let mut e = env("case2", ActionMode::Correction { max_correction: PI }, zem);
        // The trainer's rewards for the same episode, computed independently.
        let mut game = PursuitGame::new(Scenario::case2()).unwrap();
        let mut rewards = vec![zem.check().unwrap(); 2];
        let obs = Environment::reset(&mut game, 0).unwrap();
        for (i, r) in rewards.iter_mut().enumerate() {
            r.start_episode(obs, i);
        }
        let mut total = [0.0; 2];
        loop {
            let end = e.step(&[0.0, 0.0]).unwrap();
            let step = Environment::step(&mut game, e.headings()).unwrap();
            let done = step.done();
            for (i, r) in rewards.iter_mut().enumerate() {
                let expected = r.reward(step.observation, i, done);
                assert_eq!(e.rewards()[i], expected);
                total[i] += expected;
            }
            if end.truncated || end.terminated {
                break;
            }
        }
        assert!(total.iter().all(|t| t.abs() > 0.0), "{total:?}");
    }

    #[test]
    fn a_fresh_reset_replays_the_paper_reward() {
        let mut e = env(
            "case2",
            ActionMode::Correction { max_correction: PI },
            RewardParams::default(),
        );
        let episode = |e: &mut AgentEnv| {
            let mut rewards = Vec::new();
            while !e.is_done() {
                e.step(&[0.1, -0.1]).unwrap();
                rewards.extend_from_slice(e.rewards());
            }
            rewards
        };
        let first = episode(&mut e);
        e.reset(0, false).unwrap();
        let second = episode(&mut e);
        e.reset(0, true).unwrap();
        let replay = episode(&mut e);
        assert_eq!(first, replay);
        // Eq. (25) compares with the previous episode: the second one differs.
        assert_ne!(first, second);
    }

    #[test]
    fn a_goal_seeking_evader_agent_replays_the_scripted_duel_bit_for_bit() {
        // The evader's guide is goal seeking: with no correction it flies the duel's
        // scripted evader, against knowledge control (no pursuer correction).
        let mut e = duel(
            Scenario::duel(),
            agent(ActionMode::Correction {
                max_correction: 0.3,
            }),
        )
        .unwrap();
        assert_eq!(e.num_agents(), 3);
        assert_eq!(e.agent_names(), ["pursuer_0", "pursuer_1", "evader_0"]);
        let (steps, end) = run(&mut e, |_| vec![0.0; 3]);
        let mut game = PursuitGame::new(Scenario::duel()).unwrap();
        let mut kc = LearningConfig::project_default()
            .build(Method::KnowledgeControl, apollonius(), 2, 0)
            .unwrap();
        let expected = evaluate(&mut kc, &mut game, 0, Mode::Greedy).unwrap();
        assert_eq!(e.metrics(), &expected);
        // It reached its goal, which ended the episode.
        let evader = expected.evader.unwrap();
        assert!(end.terminated && evader.reached_goal());
        assert_eq!(evader.reached_goal_at, Some(steps as f64));
        // The scripted evader of the same environment plays the same game.
        let mut scripted = duel(Scenario::duel(), EvaderMode::Scripted).unwrap();
        assert_eq!(scripted.num_agents(), 2);
        assert!(scripted.evader_observation().is_none());
        run(&mut scripted, |_| vec![0.0; 2]);
        assert_eq!(scripted.metrics(), &expected);
        // A scenario whose evader is controlled, played scripted, seeks its goal.
        let controlled = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
        let mut scripted = duel(controlled, EvaderMode::Scripted).unwrap();
        run(&mut scripted, |_| vec![0.0; 2]);
        assert_eq!(scripted.metrics(), &expected);
    }

    #[test]
    fn the_evader_is_rewarded_as_its_trainer_rewards_it() {
        let mut e = duel(Scenario::duel(), agent(ActionMode::Heading)).unwrap();
        // The two-sided trainer's reward for the same episode, computed independently.
        let controlled = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
        let mut game = PursuitGame::new(controlled).unwrap();
        let mut reward = EvaderRewardParams::default().check().unwrap();
        reward.start_episode(Environment::reset(&mut game, 0).unwrap(), 2);
        assert_eq!(e.evader_reward(), Some(0.0));
        let mut total = 0.0;
        for k in 0.. {
            // Away from the goal for a while, then straight at the pursuers.
            let a = if k < 40 { 0.9 } else { -0.1 };
            let end = e.step(&[0.0, 0.0, a]).unwrap();
            assert_eq!(e.headings()[2], a * PI);
            let step = Environment::step(&mut game, e.headings()).unwrap();
            let expected = reward.reward(step.observation, 2, step.done());
            assert_eq!(e.evader_reward(), Some(expected));
            assert_eq!(
                (end.terminated, end.truncated),
                (step.terminated, step.truncated)
            );
            total += expected;
            if step.done() {
                break;
            }
        }
        assert_eq!(e.metrics(), game.metrics());
        // It did not reach its goal: the failure penalty was paid.
        assert!(
            total < -EvaderRewardParams::default().scale * 1000.0,
            "{total}"
        );
    }

    #[test]
    fn the_evader_observes_itself_its_goal_and_the_pursuers_within_bounds() {
        let mut e = duel(Scenario::duel(), agent(ActionMode::Heading)).unwrap();
        let fields = evader_observation_fields(2);
        assert_eq!(fields.len(), evader_obs_dim(2));
        assert_eq!(fields[9], "pursuer_0_x");
        assert_eq!(fields[EVADER_GOAL_DISTANCE], "goal_distance");
        // 160 s at 50 ahead on the start course, up to rounding.
        assert!((e.evader_goal_distance().unwrap() - 8000.0).abs() < 1e-9);
        assert_eq!(fields[fields.len() - 3], "pursuer_1_distance");
        let (low, high) = e
            .evader_observation_bounds()
            .map(|(l, h)| (l.to_vec(), h.to_vec()))
            .unwrap();
        assert_eq!((low.len(), high.len()), (fields.len(), fields.len()));
        let goal = Scenario::duel().goal.unwrap();
        let mut k = 0;
        loop {
            let obs = e.game().observation().clone();
            let row = e.evader_observation().unwrap().to_vec();
            for (i, v) in row.iter().enumerate() {
                assert!(low[i] <= *v && *v <= high[i], "{} = {v}", fields[i]);
            }
            let value = |name: &str| row[fields.iter().position(|f| f == name).unwrap()];
            assert_eq!(
                (value("x"), value("y")),
                (obs.evader.position.x, obs.evader.position.y)
            );
            assert_eq!(
                (value("heading"), value("speed")),
                (obs.evader.heading, 50.0)
            );
            assert_eq!(
                (value("goal_x"), value("goal_y")),
                (goal.position.x, goal.position.y)
            );
            assert_eq!(value("goal_radius"), goal.radius);
            assert_eq!(
                value("goal_distance"),
                (goal.position - obs.evader.position).norm()
            );
            let to_goal = goal.position - obs.evader.position;
            assert_eq!(value("guide_heading"), libm::atan2(to_goal.y, to_goal.x));
            for (i, p) in obs.pursuers.iter().enumerate() {
                assert_eq!(value(&format!("pursuer_{i}_x")), p.position.x);
                assert_eq!(value(&format!("pursuer_{i}_heading")), p.heading);
                // The evader sees the truth: the duel's pursuers move at 70 % of 45.
                let speed = value(&format!("pursuer_{i}_speed"));
                assert!((speed - 31.5).abs() < 1e-12, "{speed}");
                assert_eq!(value(&format!("pursuer_{i}_distance")), p.distance);
            }
            assert_eq!((value("time"), value("dt")), (k as f64, 1.0));
            if e.is_done() {
                break;
            }
            // Fly round in a slow circle, far from the goal.
            e.step(&[0.0, 0.0, f64::from(k % 40) / 20.0 - 1.0]).unwrap();
            k += 1;
        }
        assert!(!e.metrics().evader.unwrap().reached_goal());
    }

    #[test]
    fn evader_actions_are_checked_and_an_evader_agent_needs_a_goal() {
        let mut e = duel(Scenario::duel(), agent(ActionMode::Heading)).unwrap();
        let err = e.step(&[0.0, 0.0]).unwrap_err().to_string();
        assert!(err.contains("2 pursuers and the evader"), "{err}");
        let err = e.step(&[0.0, 0.0, f64::NAN]).unwrap_err().to_string();
        assert!(
            err.starts_with("actions") && err.contains("evader_0"),
            "{err}"
        );
        let err = e
            .step_headings(&[0.0, f64::INFINITY, 0.0])
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("headings") && err.contains("pursuer_1"),
            "{err}"
        );
        assert_eq!(e.game().observation().step, 0);
        let err = duel(Scenario::case2(), agent(ActionMode::Heading)).unwrap_err();
        assert!(
            matches!(&err, Error::Option { option, .. } if option == "evader"),
            "{err}"
        );
        let bad = EvaderMode::Agent {
            action: ActionMode::Heading,
            reward: EvaderRewardParams {
                failure: -1.0,
                ..EvaderRewardParams::default()
            },
        };
        let err = duel(Scenario::duel(), bad).unwrap_err().to_string();
        assert!(
            err.starts_with("evader_reward") && err.contains("failure"),
            "{err}"
        );
    }

    #[test]
    fn a_fresh_reset_replays_the_evaders_rewards() {
        let mut e = duel(
            Scenario::duel(),
            agent(ActionMode::Correction {
                max_correction: 1.0,
            }),
        )
        .unwrap();
        let episode = |e: &mut AgentEnv| {
            let mut rewards = Vec::new();
            let mut k = 0;
            while !e.is_done() {
                e.step(&[0.1, -0.1, f64::from(k % 7) / 7.0 - 0.5]).unwrap();
                rewards.push(e.evader_reward().unwrap());
                k += 1;
            }
            rewards
        };
        let first = episode(&mut e);
        e.reset(0, true).unwrap();
        assert_eq!(episode(&mut e), first);
        e.reset(0, false).unwrap();
        assert_eq!(
            episode(&mut e),
            first,
            "the evader's reward has no memory of episodes"
        );
    }
}
