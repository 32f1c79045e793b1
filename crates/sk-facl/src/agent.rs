//! `SkFacl<G, L>`: a guide law plus one learner per pursuer (paper sections 3, 4.2).

use crate::Error;
use crate::features::{FeatureMap, Features};
use crate::guide::Engagements;
use crate::reward::{AnyReward, Reward};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use skfacl_apollonius::{Context, Engagement, GuideLaw};
use skfacl_facl::{Action, Learner, Transition};
use skfacl_pursuit_game::{Environment, Step, wrap_angle};

/// How often the guide heading is recomputed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Replan {
    /// Every step, from the current beliefs (section 3: the guide "is updated in real
    /// time"). The default.
    #[default]
    EveryStep,
    /// Every `n` steps (`n >= 1`); the last guide heading is held in between.
    Every(usize),
    /// Once, at the start of the episode: Algorithm 1 read literally (line 7 sits
    /// outside the step loop).
    OncePerEpisode,
}

impl Replan {
    fn due(self, step: usize) -> bool {
        match self {
            Replan::EveryStep => true,
            Replan::Every(n) => step.is_multiple_of(n.max(1)),
            Replan::OncePerEpisode => step == 0,
        }
    }
}

/// What an episode is run for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Explore (`a' = a + eps`), compute rewards and learn.
    Train,
    /// Apply the greedy action `a`; no reward, no learning.
    Greedy,
    /// Apply the explored action `a'`; no reward, no learning.
    Explore,
}

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EpisodeOutcome {
    /// Steps taken.
    pub steps: usize,
    /// True if it ended by a capture, false if by the horizon.
    pub terminated: bool,
}

#[derive(Debug, Clone)]
pub(crate) struct PursuerAgent<L, F, R> {
    pub(crate) learner: L,
    pub(crate) features: F,
    pub(crate) reward: R,
    pub(crate) rng: ChaCha8Rng,
    eval_rng: ChaCha8Rng,
    pub(crate) state: Vec<f64>,
    pub(crate) next_state: Vec<f64>,
    pub(crate) guide_heading: f64,
    /// The guide's line of sight at the current observation, if it computed one.
    line_of_sight: Option<f64>,
    pub(crate) action: Action,
    /// Still learning in this episode (see [`Reward::learning_over`]).
    learning: bool,
    /// The reward of the last step and whether it ends the transition, when the
    /// learner is to learn from it.
    pub(crate) pending: Option<(f64, bool)>,
}

/// The SK-FACL composition: pursuer `i` flies `theta_SK = theta_guide + a'`
/// (Algorithm 1, line 11), with `theta_guide` from the guide law `G` on the pursuer's
/// beliefs and `a'` from its own learner `L`, trained independently (section 3).
///
/// The paper's three methods are compositions of this one type:
/// - knowledge control: `SkFacl<Apollonius, NoLearning>` (the guide alone);
/// - SK-FACL: `SkFacl<Apollonius, Facl>`;
/// - pure FACL: `SkFacl<PurePursuit, Facl>` (line-of-sight base) or
///   `SkFacl<Fixed, Facl>` with `Fixed::zero()` (absolute base).
///
/// Randomness: pursuer `i` draws its exploration noise from ChaCha8 stream `i` of the
/// agent's seed, so a seed fixes a training run bit for bit. Evaluation episodes use
/// separate streams seeded from the evaluation seed, so evaluating does not change
/// what training does next.
#[derive(Debug, Clone)]
pub struct SkFacl<G, L, F = Features, R = AnyReward> {
    guide: G,
    pub(crate) agents: Vec<PursuerAgent<L, F, R>>,
    first_agent: usize,
    replan: Replan,
    pub(crate) bootstrap_truncated: bool,
    headings: Vec<f64>,
    /// Scratch for the guide's batch: one engagement and one result per pursuer.
    engagements: Vec<Engagement>,
    guided: Vec<(f64, Option<f64>)>,
    /// Scratch for the threats of laws that read them.
    threats: Vec<Engagement>,
    /// Steps of the current episode.
    steps: usize,
    /// Seed of the exploration noise.
    seed: u64,
}

fn stream(seed: u64, pursuer: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(pursuer as u64);
    rng
}

impl<G, L, F, R> SkFacl<G, L, F, R>
where
    G: GuideLaw,
    L: Learner,
{
    /// The unchecked constructor: one learner per pursuer (in scenario order), the
    /// guide law, a feature map and a reward (each cloned per pursuer), and the seed
    /// of the exploration noise.
    ///
    /// Nothing is checked here: a learner whose input count differs from the feature
    /// map's dimension is accepted and fails only at its first action. For parts a
    /// user gives, use [`SkFacl::try_new`], which refuses such a mismatch up front
    /// ([`Error::DimensionMismatch`]); `new` is for parts known to fit (built
    /// together from one checked configuration) or for tests of the unchecked path.
    pub fn new(guide: G, learners: Vec<L>, features: F, reward: R, seed: u64) -> Self
    where
        F: Clone,
        R: Clone,
    {
        let agents = learners
            .into_iter()
            .enumerate()
            .map(|(i, learner)| PursuerAgent {
                learner,
                features: features.clone(),
                reward: reward.clone(),
                rng: stream(seed, i),
                eval_rng: stream(seed, i),
                state: Vec::new(),
                next_state: Vec::new(),
                guide_heading: 0.0,
                line_of_sight: None,
                action: Action::greedy(0.0),
                learning: true,
                pending: None,
            })
            .collect::<Vec<_>>();
        let n = agents.len();
        Self {
            guide,
            agents,
            first_agent: 0,
            replan: Replan::EveryStep,
            bootstrap_truncated: false,
            headings: vec![0.0; n],
            engagements: Vec::with_capacity(n),
            guided: vec![(0.0, None); n],
            threats: Vec::new(),
            steps: 0,
            seed,
        }
    }

    /// As [`SkFacl::new`], checking first that every learner reads as many inputs
    /// as the feature map writes (where the learner knows its input count,
    /// [`Learner::num_inputs`]), so that a mismatch is refused here rather than at
    /// the first action. `O` is the observation the feature map reads; it is
    /// inferred when the feature map reads one kind only.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] naming the first mismatched learner (its index)
    /// and both dimensions.
    pub fn try_new<O: ?Sized>(
        guide: G,
        learners: Vec<L>,
        features: F,
        reward: R,
        seed: u64,
    ) -> Result<Self, Error>
    where
        F: FeatureMap<O> + Clone,
        R: Clone,
    {
        let dim = features.dim();
        for (agent, learner) in learners.iter().enumerate() {
            match learner.num_inputs() {
                Some(inputs) if inputs != dim => {
                    return Err(Error::DimensionMismatch {
                        agent,
                        features: dim,
                        learner: inputs,
                    });
                }
                _ => {}
            }
        }
        Ok(Self::new(guide, learners, features, reward, seed))
    }

    /// Sets how often the guide is recomputed.
    #[must_use]
    pub fn with_replan(mut self, replan: Replan) -> Self {
        self.replan = replan;
        self
    }

    /// If true, the horizon is treated as a time limit (`V(s_T)` is bootstrapped);
    /// if false (the default), the episode's last state is terminal (`V = 0`), as in
    /// an episodic task of fixed length.
    #[must_use]
    pub fn with_bootstrap_on_truncation(mut self, bootstrap: bool) -> Self {
        self.bootstrap_truncated = bootstrap;
        self
    }

    /// Makes the learners control agents `first, first + 1, ...` of the
    /// environment (default 0): the observation's engagements, the features, the
    /// rewards and the action slots of those agents. With several teams in one
    /// environment (pursuers and a controlled evader, say), each team is an `SkFacl`
    /// with its own first agent, run together by [`run_teams`](crate::run_teams).
    ///
    /// Learner `i` draws its exploration noise from stream `first + i` of the seed,
    /// so a team split in two draws what it drew as one.
    #[must_use]
    pub fn with_first_agent(mut self, first: usize) -> Self {
        self.first_agent = first;
        for (i, a) in self.agents.iter_mut().enumerate() {
            a.rng = stream(self.seed, first + i);
        }
        self
    }

    /// The guide law.
    pub fn guide(&self) -> &G {
        &self.guide
    }

    /// The replanning rule.
    pub fn replan(&self) -> Replan {
        self.replan
    }

    /// Number of agents (learners).
    pub fn num_agents(&self) -> usize {
        self.agents.len()
    }

    /// The first agent of the environment that the learners control.
    pub fn first_agent(&self) -> usize {
        self.first_agent
    }

    /// Learner `i` (agent `first_agent() + i`).
    pub fn learner(&self, i: usize) -> Option<&L> {
        self.agents.get(i).map(|a| &a.learner)
    }

    /// Learner `i`, mutably (to load a policy, say).
    pub fn learner_mut(&mut self, i: usize) -> Option<&mut L> {
        self.agents.get_mut(i).map(|a| &mut a.learner)
    }

    /// The headings commanded for the coming step (after a reset or a step), one per
    /// learner.
    pub fn headings(&self) -> &[f64] {
        &self.headings
    }

    /// Runs one episode of `env` from `reset(env_seed)`; the learners control every
    /// action of the environment.
    ///
    /// Any [`Environment`] works whose observation gives each agent's engagement
    /// ([`Engagements`]) and that the feature map and the reward read.
    ///
    /// # Errors
    /// [`Error::LearnerCount`] if the observation has another number of agents,
    /// [`Error::ActionCount`] if the environment expects another number of actions;
    /// the environment's, the guide's and the learners' errors, naming the agent.
    pub fn run_episode<E>(
        &mut self,
        env: &mut E,
        env_seed: u64,
        mode: Mode,
    ) -> Result<EpisodeOutcome, Error>
    where
        E: Environment,
        E::Observation: Engagements,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
    {
        self.reset_episode(env, env_seed, mode)?;
        self.act(mode)?;
        loop {
            let step = env.step(&self.headings).map_err(Error::env)?;
            let (terminated, truncated) = (step.terminated, step.truncated);
            self.after_step(&step, mode)?;
            if terminated || truncated {
                return Ok(EpisodeOutcome {
                    steps: self.steps,
                    terminated,
                });
            }
        }
    }

    /// Resets `env` from `env_seed` and prepares the episode (guide, features,
    /// rewards), checking that the environment has the agents and actions this
    /// team expects; the first actions are still to be chosen.
    pub(crate) fn reset_episode<E>(
        &mut self,
        env: &mut E,
        env_seed: u64,
        mode: Mode,
    ) -> Result<(), Error>
    where
        E: Environment + ?Sized,
        E::Observation: Engagements,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
    {
        let expected = env.num_actions();
        let obs = env.reset(env_seed).map_err(Error::env)?;
        self.check_start(obs.num_agents(), expected)?;
        self.prepare_episode(obs, env_seed, mode)
    }

    /// Checks that an environment whose observations hold `agents` agents and whose
    /// steps take `expected` actions is this team's: one action per learner, the
    /// learners the last agents.
    pub(crate) fn check_start(&self, agents: usize, expected: usize) -> Result<(), Error> {
        let n = self.agents.len();
        if agents != self.first_agent + n {
            return Err(self.learner_count(agents));
        }
        if expected != n {
            return Err(Error::ActionCount {
                expected,
                agents: n,
            });
        }
        Ok(())
    }

    /// [`Error::LearnerCount`] for an observation of `agents` agents.
    fn learner_count(&self, agents: usize) -> Error {
        Error::LearnerCount {
            learners: self.agents.len(),
            first: self.first_agent,
            agents,
        }
    }

    /// Starts an episode at its first observation: guide, features, rewards and the
    /// first actions (then in [`SkFacl::headings`]). The building block of
    /// [`SkFacl::run_episode`] and [`run_teams`](crate::run_teams).
    ///
    /// # Errors
    /// [`Error::LearnerCount`] if the observation has fewer agents than
    /// `first_agent() + learners`; the guide's and the learners' errors.
    pub fn begin_episode<O>(&mut self, obs: &O, env_seed: u64, mode: Mode) -> Result<(), Error>
    where
        O: Engagements + ?Sized,
        F: FeatureMap<O>,
        R: Reward<O>,
    {
        self.prepare_episode(obs, env_seed, mode)?;
        self.act(mode)
    }

    /// [`SkFacl::begin_episode`] but the first actions: guide, features, rewards.
    pub(crate) fn prepare_episode<O>(
        &mut self,
        obs: &O,
        env_seed: u64,
        mode: Mode,
    ) -> Result<(), Error>
    where
        O: Engagements + ?Sized,
        F: FeatureMap<O>,
        R: Reward<O>,
    {
        if self.first_agent + self.agents.len() > obs.num_agents() {
            return Err(self.learner_count(obs.num_agents()));
        }
        self.steps = 0;
        // The guide runs before the features, so that they can reuse its line of sight.
        self.run_guide(obs, 0)?;
        let first = self.first_agent;
        for (i, a) in self.agents.iter_mut().enumerate() {
            let dim = a.features.dim();
            a.state.resize(dim, 0.0);
            a.next_state.resize(dim, 0.0);
            a.features.reset(obs, first + i);
            a.features
                .features_with_line_of_sight(obs, first + i, a.line_of_sight, &mut a.state);
            if mode == Mode::Train {
                a.reward.start_episode(obs, first + i);
            } else {
                a.eval_rng = stream(env_seed, first + i);
            }
            a.learner.start_episode();
            a.learning = true;
            a.pending = None;
        }
        Ok(())
    }

    /// Learns from `step`, the step that led to its observation (in [`Mode::Train`]),
    /// and, unless the episode ended, chooses the next actions (then in
    /// [`SkFacl::headings`]).
    ///
    /// # Errors
    /// The guide's and the learners' errors, naming the agent.
    pub fn after_step<O>(&mut self, step: &Step<'_, O>, mode: Mode) -> Result<(), Error>
    where
        O: Engagements + ?Sized,
        F: FeatureMap<O>,
        R: Reward<O>,
    {
        let done = self.observe(step, mode)?;
        self.learn_pending(|_, learner, transition| learner.learn(transition))?;
        self.finish_step(done, mode)
    }

    /// Hands each agent's pending transition (kept by [`SkFacl::observe`]) to
    /// `learn(i, learner, transition)`; an error names the agent.
    pub(crate) fn learn_pending<E>(
        &mut self,
        mut learn: impl FnMut(usize, &mut L, &Transition<'_>) -> Result<f64, E>,
    ) -> Result<(), Error>
    where
        E: std::error::Error + Send + Sync + 'static,
    {
        let first = self.first_agent;
        for (i, a) in self.agents.iter_mut().enumerate() {
            if let Some((reward, terminal)) = a.pending {
                let transition = Transition {
                    state: &a.state,
                    action: a.action,
                    reward,
                    next_state: &a.next_state,
                    terminal,
                };
                learn(i, &mut a.learner, &transition).map_err(|e| Error::learner(first + i, e))?;
            }
        }
        Ok(())
    }

    /// The first half of [`SkFacl::after_step`]: the guide for the next step, the
    /// features of the new observation and, in training, each learning agent's
    /// reward and transition end (kept until its learner learns); returns whether
    /// the episode is over.
    pub(crate) fn observe<O>(&mut self, step: &Step<'_, O>, mode: Mode) -> Result<bool, Error>
    where
        O: Engagements + ?Sized,
        F: FeatureMap<O>,
        R: Reward<O>,
    {
        let &Step {
            observation: obs,
            terminated,
            truncated,
        } = step;
        self.steps += 1;
        let done = terminated || truncated;
        let terminal = terminated || (truncated && !self.bootstrap_truncated);
        if !done {
            self.run_guide(obs, self.steps)?;
        }
        let first = self.first_agent;
        for (i, a) in self.agents.iter_mut().enumerate() {
            let line_of_sight = if done { None } else { a.line_of_sight };
            a.features.features_with_line_of_sight(
                obs,
                first + i,
                line_of_sight,
                &mut a.next_state,
            );
            a.pending = None;
            if mode == Mode::Train && a.learning {
                let reward = a.reward.reward(obs, first + i, done);
                let over = a.reward.learning_over();
                a.learning = !over;
                a.pending = Some((reward, terminal || over));
            }
        }
        Ok(done)
    }

    /// The second half of [`SkFacl::after_step`], after the learners learned: the
    /// new states become the current ones and, unless the episode is over, the
    /// next actions are chosen.
    pub(crate) fn finish_step(&mut self, done: bool, mode: Mode) -> Result<(), Error> {
        self.swap_states();
        if done { Ok(()) } else { self.act(mode) }
    }

    /// The new states become the current ones.
    pub(crate) fn swap_states(&mut self) {
        for a in &mut self.agents {
            std::mem::swap(&mut a.state, &mut a.next_state);
        }
    }

    /// Steps taken in the current (or last) episode.
    pub(crate) fn steps(&self) -> usize {
        self.steps
    }

    #[inline]
    fn run_guide<O: Engagements + ?Sized>(&mut self, obs: &O, step: usize) -> Result<(), Error> {
        if !self.replan.due(step) {
            for a in &mut self.agents {
                a.line_of_sight = None;
            }
            return Ok(());
        }
        // One batch, so that the guide can share work between the agents.
        // Slots are overwritten in place (no growth checks in the loop).
        let n = self.agents.len();
        let first = self.first_agent;
        if self.engagements.len() != n {
            self.engagements.resize(n, obs.engagement(first));
            self.guided.resize(n, (0.0, None));
        }
        for (i, slot) in self.engagements.iter_mut().enumerate() {
            *slot = obs.engagement(first + i);
        }
        if self.guide.reads_context() {
            // Agent by agent, each with the threats it sees.
            let time = obs.time();
            for (i, (own, slot)) in self.engagements.iter().zip(&mut self.guided).enumerate() {
                obs.threats(first + i, &mut self.threats);
                *slot = self
                    .guide
                    .heading_in_context(own, &Context::new(&self.threats, time))
                    .map_err(|source| Error::Guide {
                        agent: first + i,
                        source,
                    })?;
            }
        } else {
            self.guide
                .headings_and_lines_of_sight(&self.engagements, &mut self.guided)
                .map_err(|(i, source)| Error::Guide {
                    agent: first + i,
                    source,
                })?;
        }
        for (a, &(heading, line_of_sight)) in self.agents.iter_mut().zip(&self.guided) {
            a.guide_heading = heading;
            a.line_of_sight = line_of_sight;
        }
        Ok(())
    }

    /// Learner action of every agent and the commanded headings (guide heading plus
    /// correction), into `self.headings`.
    #[inline]
    pub(crate) fn act(&mut self, mode: Mode) -> Result<(), Error> {
        let first = self.first_agent;
        for i in 0..self.agents.len() {
            let a = &mut self.agents[i];
            let rng = if mode == Mode::Train {
                &mut a.rng
            } else {
                &mut a.eval_rng
            };
            let action = a
                .learner
                .act(&a.state, rng)
                .map_err(|e| Error::learner(first + i, e))?;
            self.set_action(i, action, mode)?;
        }
        Ok(())
    }

    /// Takes agent `i`'s action: its heading is the guide's plus the greedy
    /// (greedy mode) or explored correction.
    #[inline]
    pub(crate) fn set_action(&mut self, i: usize, action: Action, mode: Mode) -> Result<(), Error> {
        let a = &mut self.agents[i];
        a.action = action;
        // A user's learner may return NaN: name the agent here, before the
        // environment refuses an anonymous heading.
        for (field, value) in [("greedy", action.greedy), ("explored", action.explored)] {
            if !value.is_finite() {
                return Err(Error::NonFiniteAction {
                    agent: self.first_agent + i,
                    field,
                    value,
                });
            }
        }
        let correction = match mode {
            Mode::Greedy => action.greedy,
            Mode::Train | Mode::Explore => action.explored,
        };
        self.headings[i] = wrap_angle(a.guide_heading + correction);
        Ok(())
    }
}
