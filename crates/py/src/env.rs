//! [`AgentEnv`]: the pursuit game as a learning environment for agents from
//! elsewhere: one observation vector and one normalised action per pursuer,
//! rewards from a configured [`Reward`], the guide law's heading for reference.

use crate::error::Error;
use crate::options::NamedScenario;
use sk_facl::{AnyReward, Guide, Reward, RewardParams, engagement};
use skfacl_apollonius::GuideLaw;
use skfacl_pursuit_game::{
    Environment, EpisodeMetrics, Observation, PursuitGame, Scenario, Trajectory, wrap_angle,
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
        match name {
            "correction" => {
                let max_correction = max_correction.unwrap_or(PI);
                if max_correction > 0.0 && max_correction <= PI {
                    Ok(ActionMode::Correction { max_correction })
                } else {
                    Err(Error::option(
                        "max_correction",
                        format!("{max_correction} is not in (0, pi]"),
                    ))
                }
            }
            "heading" if max_correction.is_some() => Err(Error::option(
                "max_correction",
                "only action=\"correction\" has a maximum correction",
            )),
            "heading" => Ok(ActionMode::Heading),
            other => Err(Error::option(
                "action",
                format!("unknown action meaning {other:?}; use \"correction\" or \"heading\""),
            )),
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

/// One finite value per pursuer, or an error naming `option`.
fn check_values(option: &str, values: &[f64], pursuers: usize) -> Result<(), Error> {
    if values.len() != pursuers {
        return Err(Error::option(
            option,
            format!("{} values for {pursuers} pursuers", values.len()),
        ));
    }
    match values.iter().position(|a| !a.is_finite()) {
        Some(i) => Err(Error::option(
            option,
            format!("the value for pursuer_{i} is {}", values[i]),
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
            record,
        } = config;
        let reward = reward
            .check()
            .map_err(|e| Error::option("reward", e.to_string()))?;
        let (low, high) = observation_bounds(&scenario)?;
        let n = scenario.pursuers.len();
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
            headings: vec![0.0; n],
            observations: vec![0.0; n * OBS_DIM],
            rewards: vec![0.0; n],
            low,
            high,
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

    /// Number of pursuers (agents).
    pub fn num_pursuers(&self) -> usize {
        self.rewards.len()
    }

    /// The agents' names, in action order: `pursuer_0`, `pursuer_1`, ...
    pub fn agent_names(&self) -> Vec<String> {
        (0..self.num_pursuers())
            .map(|i| format!("pursuer_{i}"))
            .collect()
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

    /// The headings flown over the last step.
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
        self.observe()
    }

    /// Applies one normalised action per pursuer (clipped to `[-1, 1]`) and
    /// advances one step.
    ///
    /// # Errors
    /// [`Error::Option`] naming `actions` for a wrong count or a NaN;
    /// [`Error::State`] after the end of the episode; a failing guide law.
    pub fn step(&mut self, actions: &[f64]) -> Result<StepEnd, Error> {
        check_values("actions", actions, self.num_pursuers())?;
        for ((h, &a), &g) in self
            .headings
            .iter_mut()
            .zip(actions)
            .zip(&self.guide_headings)
        {
            *h = self.action.heading(a, g);
        }
        self.advance()
    }

    /// Flies one heading (rad, any finite value) per pursuer for one step, whatever
    /// the action meaning: exact replays of headings computed elsewhere.
    ///
    /// # Errors
    /// As [`AgentEnv::step`], naming `headings`.
    pub fn step_headings(&mut self, headings: &[f64]) -> Result<StepEnd, Error> {
        check_values("headings", headings, self.num_pursuers())?;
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
        Ok(())
    }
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
            record: false,
        })
        .unwrap()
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
}
