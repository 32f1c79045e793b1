//! Training that advances some episodes at a time: [`Trainer`] and
//! [`GuardedTrainer`]. [`train`](crate::train) and
//! [`train_guarded`](crate::train_guarded) are these trainers advanced to the end in
//! one call; between two calls the run can be saved ([`Trainer::state`]) and put back
//! ([`Trainer::from_state`]), so that a run split into parts gives the bits of the
//! run made in one go.

use crate::Error;
use crate::agent::{Mode, SkFacl};
use crate::features::FeatureMap;
use crate::guard::{GuardParams, GuardRun, GuardScore, Guarded, MissScore};
use crate::reward::Reward;
use crate::train::{
    Evaluation, LearningCurve, Progress, TrainConfig, TrainEnvironment, TrainReport, episode_seed,
    evaluate,
};
use skfacl_apollonius::GuideLaw;
use skfacl_facl::{Learner, Snapshot};

/// Trains `agent` for `config.episodes` episodes of `env`, each from
/// `reset(episode_seed(config.env_seed, k))` (for the pursuit game without start
/// noise: the scenario's initial state, section 5.2), and records the learning curve
/// from the environment's [`Misses`](skfacl_pursuit_game::Misses).
///
/// Any [`Environment`](skfacl_pursuit_game::Environment) trains whose observation gives the agents' engagements and
/// whose metrics report their misses; the pursuit game is one. Recording (see
/// [`Environment::set_recording`](skfacl_pursuit_game::Environment::set_recording)) is off while training and restored on every
/// return, errors included. `progress` is called after every episode; the library
/// itself prints nothing.
///
/// # Errors
/// Whatever [`SkFacl::run_episode`] returns; training stops at the first error (for
/// example a diverged learner), naming the agent.
pub fn train<E: TrainEnvironment, G: GuideLaw, L: Learner, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    env: &mut E,
    config: &TrainConfig,
    progress: impl FnMut(Progress),
) -> Result<TrainReport<E::Metrics>, Error>
where
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
{
    train_with_hook(agent, env, config, progress, |_, _, _| Ok(()))
}

/// [`train`], calling `after_episode(done, agent, env)` after training episode
/// `done` (counted from 1) and its progress report: for checkpoints, validation or
/// early stopping. An [`evaluate`] in the hook leaves training as it would have
/// been without it (evaluations draw from their own streams and learn nothing);
/// anything that changes the learners changes the rest of the run. An error of the
/// hook ends the training and is returned.
///
/// # Errors
/// As [`train`], and the hook's errors.
pub fn train_with_hook<E: TrainEnvironment, G: GuideLaw, L: Learner, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    env: &mut E,
    config: &TrainConfig,
    progress: impl FnMut(Progress),
    after_episode: impl FnMut(usize, &mut SkFacl<G, L, F, R>, &mut E) -> Result<(), Error>,
) -> Result<TrainReport<E::Metrics>, Error>
where
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
{
    let mut trainer = Trainer::new(agent, env, config)?;
    trainer.advance_with_hook(agent, env, config.episodes, progress, after_episode)?;
    Ok(trainer.into_report())
}

/// [`train`](crate::train) with a conservative improvement rule: every agent ends
/// with a policy that greedy validation found no worse than the policy training
/// started from, per agent.
///
/// Before training, the policy the agent starts with is validated: its mean greedy
/// miss per agent over [`GuardParams::episodes`] validation episodes is the
/// reference. For an untrained SK-FACL agent every correction is zero, so the
/// reference is the guide alone (knowledge control); for pure FACL, its base. Every
/// [`GuardParams::every`] episodes and at the end, the current policies are
/// validated the same way; an agent whose mean sampled and mean exact miss are
/// both at most the reference's plus the tolerance is accepted and its learner
/// kept as a snapshot. Training itself is not changed (the validations use their
/// own random streams and learn nothing): the report's `trained` learners are those
/// of [`train`](crate::train) with the same arguments, bit for bit.
///
/// At the end every agent gets its last accepted snapshot or its starting policy.
/// Agents can interact through the environment (a smart evader reacts to the
/// nearest pursuer), so a combination of snapshots is validated as a whole: with
/// up to four accepted agents, every subset of them keeps its snapshots in turn
/// (the others fly their starting policy), and the combination in which no agent
/// is worse than the reference and the total of the mean misses is smallest is
/// deployed; with more, agents still worse than the reference go back to their
/// starting policy until none is. So, on the validation episodes, the deployed
/// policy of each agent is no worse than the reference by construction; on other
/// episodes it is what validation predicts.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad guard parameters; otherwise as
/// [`train`](crate::train).
pub fn train_guarded<E: TrainEnvironment, G: GuideLaw, L: Learner + Snapshot, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    env: &mut E,
    config: &TrainConfig,
    guard: &GuardParams,
    progress: impl FnMut(Progress),
) -> Result<Guarded<E::Metrics, L::State>, Error>
where
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
{
    train_guarded_by(agent, env, config, guard, &MissScore, progress)
}

/// [`train_guarded`] with another [`GuardScore`] than the misses: the same rule,
/// each agent judged by the mean of `score` over the validation episodes.
/// [`MissScore`] gives [`train_guarded`], bit for bit.
///
/// # Errors
/// As [`train_guarded`].
pub fn train_guarded_by<E: TrainEnvironment, G: GuideLaw, L: Learner + Snapshot, F, R, S>(
    agent: &mut SkFacl<G, L, F, R>,
    env: &mut E,
    config: &TrainConfig,
    guard: &GuardParams,
    score: &S,
    progress: impl FnMut(Progress),
) -> Result<Guarded<E::Metrics, L::State>, Error>
where
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
    S: GuardScore<E::Metrics> + ?Sized,
{
    let mut trainer = GuardedTrainer::new(agent, env, config, guard, score)?;
    trainer.advance(agent, env, config.episodes, score, progress)?;
    trainer.finish(agent, env, score)
}

/// A training run between two episodes: the configuration, the episodes done and
/// the report so far (learning curve, greedy evaluations, steps).
///
/// What else determines the rest of the run lives in the agent (its learners, their
/// random streams, the rewards' memories of the previous episode); the environment
/// is reset from the episode's seed at every episode. Evaluations draw from their
/// own streams, so evaluating between two calls changes nothing.
///
/// ```
/// use sk_facl::{LearningConfig, Method, TrainConfig, Trainer, apollonius, train};
/// use skfacl_pursuit_game::{PursuitGame, Scenario};
///
/// let config = TrainConfig { episodes: 6, eval_every: Some(2), ..TrainConfig::default() };
/// let build = || LearningConfig::project_default().build(Method::SkFacl, apollonius(), 2, 1);
/// let mut game = PursuitGame::new(Scenario::case2())?;
///
/// let mut agent = build()?;
/// let mut trainer = Trainer::new(&mut agent, &mut game, &config)?;
/// trainer.advance(&mut agent, &mut game, 4, |_| {})?; // episodes 1 to 4
/// trainer.advance(&mut agent, &mut game, 6, |_| {})?; // episodes 5 and 6
///
/// let mut alone = build()?;
/// let report = train(&mut alone, &mut game, &config, |_| {})?;
/// assert_eq!(trainer.report(), &report);
/// # Ok::<(), sk_facl::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Trainer<M> {
    config: TrainConfig,
    done: usize,
    report: TrainReport<M>,
}

impl<M: Clone> Trainer<M> {
    /// Starts a run of `agent` in `env`: runs the greedy evaluation due before
    /// training ([`TrainConfig::eval_every`]). [`TrainConfig::episodes`] is the
    /// planned length: the total of the progress reports and the room reserved for
    /// the curve; [`Trainer::advance`] may go past it.
    ///
    /// # Errors
    /// As [`evaluate`].
    pub fn new<E, G, L, F, R>(
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
        config: &TrainConfig,
    ) -> Result<Self, Error>
    where
        E: TrainEnvironment<Metrics = M>,
        G: GuideLaw,
        L: Learner,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
    {
        let mut trainer = Self {
            config: *config,
            done: 0,
            report: TrainReport {
                curve: LearningCurve::with_capacity(agent.num_agents(), config.episodes),
                evaluations: Vec::new(),
                steps: 0,
            },
        };
        let recording = env.set_recording(false);
        let result = trainer.evaluate_due(agent, env);
        env.set_recording(recording);
        result.map(|()| trainer)
    }

    /// Trains until `until` episodes are done (nothing if they already are), each
    /// from `reset(episode_seed(config.env_seed, k))`, recording the curve and the
    /// evaluations that fall due; `progress` is called after every episode.
    ///
    /// # Errors
    /// As [`SkFacl::run_episode`]; the episodes done before the error stay done.
    pub fn advance<E, G, L, F, R>(
        &mut self,
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
        until: usize,
        progress: impl FnMut(Progress),
    ) -> Result<(), Error>
    where
        E: TrainEnvironment<Metrics = M>,
        G: GuideLaw,
        L: Learner,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
    {
        self.advance_with_hook(agent, env, until, progress, |_, _, _| Ok(()))
    }

    /// [`Trainer::advance`], calling `after_episode(done, agent, env)` after every
    /// episode and its progress report, before the evaluation due then (see
    /// [`train_with_hook`](crate::train_with_hook)).
    ///
    /// # Errors
    /// As [`Trainer::advance`], and the hook's errors.
    pub fn advance_with_hook<E, G, L, F, R>(
        &mut self,
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
        until: usize,
        mut progress: impl FnMut(Progress),
        mut after_episode: impl FnMut(usize, &mut SkFacl<G, L, F, R>, &mut E) -> Result<(), Error>,
    ) -> Result<(), Error>
    where
        E: TrainEnvironment<Metrics = M>,
        G: GuideLaw,
        L: Learner,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
    {
        // Trajectories are not recorded while training (they would grow without end);
        // the caller's setting is restored on every return, errors included.
        let recording = env.set_recording(false);
        let first = agent.first_agent();
        let total = self.config.episodes.max(until);
        let result = (|| -> Result<(), Error> {
            while self.done < until {
                let k = self.done;
                let seed = episode_seed(self.config.env_seed, k);
                let outcome = agent.run_episode(env, seed, Mode::Train)?;
                self.report.steps += outcome.steps;
                self.report.curve.record(env.metrics(), first);
                self.done = k + 1;
                progress(Progress {
                    done: self.done,
                    total,
                });
                after_episode(self.done, agent, env)?;
                self.evaluate_due(agent, env)?;
            }
            Ok(())
        })();
        env.set_recording(recording);
        result
    }

    /// The greedy evaluation due after the episodes done, if any.
    fn evaluate_due<E, G, L, F, R>(
        &mut self,
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
    ) -> Result<(), Error>
    where
        E: TrainEnvironment<Metrics = M>,
        G: GuideLaw,
        L: Learner,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
    {
        self.config
            .record_evaluation(self.done, &mut self.report.evaluations, |seed| {
                evaluate(agent, env, seed, Mode::Greedy)
            })
    }
}

impl<M> Trainer<M> {
    /// Training episodes done.
    pub fn done(&self) -> usize {
        self.done
    }

    /// The configuration.
    pub fn config(&self) -> &TrainConfig {
        &self.config
    }

    /// The report so far: the curve of the episodes done, the evaluations made.
    pub fn report(&self) -> &TrainReport<M> {
        &self.report
    }

    /// The report, ending the run.
    pub fn into_report(self) -> TrainReport<M> {
        self.report
    }

    /// A run that resumes after `report`'s episodes (its curve's length), as a run
    /// with this configuration left it; the agent must be in the state the run left
    /// it in (see `SkFacl::save_state`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `curve` when its agents' curves differ in
    /// length, or an evaluation lies past the episodes done.
    pub fn from_report(config: &TrainConfig, report: TrainReport<M>) -> Result<Self, Error> {
        let done = report.curve.miss.first().map_or(0, Vec::len);
        let lengths_agree = report
            .curve
            .miss
            .iter()
            .chain(&report.curve.miss_exact)
            .all(|c| c.len() == done);
        let evaluations_before = report
            .evaluations
            .iter()
            .all(|e: &Evaluation<M>| e.episode <= done);
        if !(lengths_agree && evaluations_before) {
            return Err(Error::InvalidParameter {
                field: "curve",
                value: done as f64,
                reason: "the curves and evaluations of a saved run do not agree",
            });
        }
        Ok(Self {
            config: *config,
            done,
            report,
        })
    }
}

/// A guarded training run between two episodes ([`train_guarded`](crate::train_guarded)
/// split into parts): a [`Trainer`] and the guard's reference, accepted snapshots
/// and checks so far. `S` is what a snapshot of a learner holds
/// ([`Snapshot::State`]).
///
/// The guard validates every [`GuardParams::every`] episodes as training advances;
/// [`GuardedTrainer::finish`] validates once more after the episodes done (unless a
/// check just did) and deploys its choice, as `train_guarded` does at the end of a
/// run of that many episodes.
#[derive(Debug, Clone)]
pub struct GuardedTrainer<M, S> {
    trainer: Trainer<M>,
    guard: GuardRun<S>,
}

impl<M: Clone, S> GuardedTrainer<M, S> {
    /// Starts a guarded run: validates the starting policy (the reference), then as
    /// [`Trainer::new`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for bad guard parameters; as [`Trainer::new`].
    pub fn new<E, G, L, F, R, Sc>(
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
        config: &TrainConfig,
        guard: &GuardParams,
        score: &Sc,
    ) -> Result<Self, Error>
    where
        E: TrainEnvironment<Metrics = M>,
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
        Sc: GuardScore<M> + ?Sized,
    {
        let guard = GuardRun::begin(agent, env, guard, score)?;
        let trainer = Trainer::new(agent, env, config)?;
        Ok(Self { trainer, guard })
    }

    /// As [`Trainer::advance`], validating every [`GuardParams::every`] episodes.
    ///
    /// # Errors
    /// As [`Trainer::advance`] and [`validate_greedy`](crate::validate_greedy).
    pub fn advance<E, G, L, F, R, Sc>(
        &mut self,
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
        until: usize,
        score: &Sc,
        progress: impl FnMut(Progress),
    ) -> Result<(), Error>
    where
        E: TrainEnvironment<Metrics = M>,
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
        Sc: GuardScore<M> + ?Sized,
    {
        let guard = &mut self.guard;
        self.trainer
            .advance_with_hook(agent, env, until, progress, |done, agent, env| {
                if guard.periodic(done) {
                    guard.check(done, agent, env, score)?;
                }
                Ok(())
            })
    }

    /// Ends the run: the guard's last check after the episodes done (if no periodic
    /// one fell there) and its deployment (see [`train_guarded`](crate::train_guarded)).
    ///
    /// # Errors
    /// As [`validate_greedy`](crate::validate_greedy).
    pub fn finish<E, G, L, F, R, Sc>(
        self,
        agent: &mut SkFacl<G, L, F, R>,
        env: &mut E,
        score: &Sc,
    ) -> Result<Guarded<M, S>, Error>
    where
        E: TrainEnvironment<Metrics = M>,
        G: GuideLaw,
        L: Learner + Snapshot<State = S>,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
        Sc: GuardScore<M> + ?Sized,
    {
        let Self { trainer, mut guard } = self;
        let done = trainer.done();
        if !guard.periodic(done) {
            let recording = env.set_recording(false);
            let checked = guard.check(done, agent, env, score);
            env.set_recording(recording);
            checked?;
        }
        guard.finish(agent, env, score, trainer.into_report())
    }

    /// The training part.
    pub fn trainer(&self) -> &Trainer<M> {
        &self.trainer
    }

    /// The guard's state so far.
    pub(crate) fn guard(&self) -> &GuardRun<S> {
        &self.guard
    }

    /// A guarded run from its parts.
    pub(crate) fn from_parts(trainer: Trainer<M>, guard: GuardRun<S>) -> Self {
        Self { trainer, guard }
    }
}
