//! Many training runs in one pass: the runs of a batch play their episodes in
//! lockstep and their learners share one bank of lanes ([`FaclLanes`]), one lane
//! per (run, agent).

use crate::Error;
use crate::agent::{Mode, SkFacl};
use crate::features::FeatureMap;
use crate::learners::AnyLearner;
use crate::reward::Reward;
use crate::train::{
    LearningCurve, Progress, TrainConfig, TrainEnvironment, TrainReport, episode_seed, evaluate,
};
use skfacl_apollonius::GuideLaw;
use skfacl_facl::{Facl, FaclLanes, Learner, Transition};

mod guarded;
mod kernels;
mod pursuit;
pub use guarded::train_guarded_pursuit_batch;
pub use pursuit::{train_pursuit_batch, train_pursuit_batch_with_hook};

/// Learners a batch can put on lanes: the one-step FACL (a [`Facl`] without
/// eligibility traces).
pub trait LaneLearner: Learner<Error = skfacl_facl::Error> {
    /// The FACL learner, if this learner is one.
    fn lane(&self) -> Option<&Facl>;
    /// The FACL learner, mutably.
    fn lane_mut(&mut self) -> Option<&mut Facl>;
}

impl LaneLearner for Facl {
    fn lane(&self) -> Option<&Facl> {
        Some(self)
    }

    fn lane_mut(&mut self) -> Option<&mut Facl> {
        Some(self)
    }
}

impl LaneLearner for AnyLearner {
    fn lane(&self) -> Option<&Facl> {
        match self {
            AnyLearner::Facl(facl) => Some(facl),
            AnyLearner::None(_) | AnyLearner::FaclLambda(_) => None,
        }
    }

    fn lane_mut(&mut self) -> Option<&mut Facl> {
        match self {
            AnyLearner::Facl(facl) => Some(facl),
            AnyLearner::None(_) | AnyLearner::FaclLambda(_) => None,
        }
    }
}

/// One run of a batch: a team, its environment and how to train it.
#[derive(Debug)]
pub struct BatchRun<'a, A, E> {
    /// The team that learns.
    pub agent: &'a mut A,
    /// Its environment (its own: runs share nothing).
    pub env: &'a mut E,
    /// Its training schedule.
    pub config: TrainConfig,
}

/// Why runs cannot share lanes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Unbatchable {
    /// An empty batch.
    #[error("a batch needs at least one run")]
    Empty,
    /// A learner that is not a one-step FACL (knowledge control, traces, a user's
    /// learner).
    #[error("run {run}, agent {agent}: only one-step FACL learners share lanes")]
    Learner {
        /// The run.
        run: usize,
        /// The agent in the run.
        agent: usize,
    },
    /// Learners of different rule grids.
    #[error("run {run}, agent {agent}: its rule grid differs from the first learner's")]
    Grid {
        /// The run.
        run: usize,
        /// The agent in the run.
        agent: usize,
    },
}

/// Where a run is in the batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Between episodes.
    Idle,
    /// Playing an episode.
    Playing,
    /// Done: all its episodes, or stopped by an error.
    Over,
}

/// Trains the runs of `runs` together, as [`train`](crate::train) trains each
/// alone: run `r`'s report, learners and random streams come out with the bits
/// that `train(runs[r].agent, runs[r].env, &runs[r].config, ..)` gives, whatever
/// the other runs (tested). Runs may differ in everything but the learners' rule
/// grid: seeds, schedules, hyperparameters, scenarios, environments of one type.
///
/// An error stops its run only (the others go on); it is that run's entry of the
/// result. `progress(r, p)` is called after each of run `r`'s episodes.
///
/// # Errors
/// [`Unbatchable`] when the learners cannot share lanes (nothing is trained then).
#[allow(
    clippy::type_complexity,
    reason = "one result per run, inside the batch's own result"
)]
pub fn train_batch<E, G, L, F, R>(
    runs: &mut [BatchRun<'_, SkFacl<G, L, F, R>, E>],
    progress: impl FnMut(usize, Progress),
) -> Result<Vec<Result<TrainReport<E::Metrics>, Error>>, Unbatchable>
where
    E: TrainEnvironment,
    G: GuideLaw,
    L: LaneLearner,
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
{
    train_batch_with_hook(runs, progress, |_, _| false, |_, _, _, _| Ok(()))
}

/// [`train_batch`], calling `after_episode(r, done, agent, env)` after run `r`'s
/// training episode `done` (counted from 1) when `due(r, done)`, as
/// [`train_with_hook`](crate::train_with_hook) does for one run: the agent's
/// learners hold the run's current policy during the call, and what the hook
/// changes in them is what the run goes on with. A hook's error stops its run.
///
/// # Errors
/// As [`train_batch`].
#[allow(
    clippy::type_complexity,
    reason = "one result per run, inside the batch's own result"
)]
pub fn train_batch_with_hook<E, G, L, F, R>(
    runs: &mut [BatchRun<'_, SkFacl<G, L, F, R>, E>],
    mut progress: impl FnMut(usize, Progress),
    due: impl Fn(usize, usize) -> bool,
    mut after_episode: impl FnMut(usize, usize, &mut SkFacl<G, L, F, R>, &mut E) -> Result<(), Error>,
) -> Result<Vec<Result<TrainReport<E::Metrics>, Error>>, Unbatchable>
where
    E: TrainEnvironment,
    G: GuideLaw,
    L: LaneLearner,
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
{
    let mut bank = Bank::new(runs)?;
    let mut reports: Vec<TrainReport<E::Metrics>> = runs
        .iter()
        .map(|run| TrainReport {
            curve: LearningCurve::with_capacity(run.agent.num_agents(), run.config.episodes),
            evaluations: Vec::new(),
            steps: 0,
        })
        .collect();
    let mut errors: Vec<Option<Error>> = runs.iter().map(|_| None).collect();
    let mut phases = vec![Phase::Idle; runs.len()];
    let recordings: Vec<bool> = runs
        .iter_mut()
        .map(|r| r.env.set_recording(false))
        .collect();
    let episodes = runs.iter().map(|r| r.config.episodes).max().unwrap_or(0);
    for k in 0..=episodes {
        for (r, run) in runs.iter_mut().enumerate() {
            if phases[r] == Phase::Over || k > run.config.episodes {
                continue;
            }
            if let Err(e) = bank.evaluate_due(r, run, k, &mut reports[r]) {
                errors[r] = Some(e);
                phases[r] = Phase::Over;
                continue;
            }
            if k == run.config.episodes {
                phases[r] = Phase::Over;
                continue;
            }
            let seed = episode_seed(run.config.env_seed, k);
            match bank.begin(r, run, seed) {
                Ok(()) => phases[r] = Phase::Playing,
                Err(e) => {
                    errors[r] = Some(e);
                    phases[r] = Phase::Over;
                }
            }
        }
        while phases.contains(&Phase::Playing) {
            for (r, run) in runs.iter_mut().enumerate() {
                if phases[r] != Phase::Playing {
                    continue;
                }
                match bank.step(r, run) {
                    Ok(false) => {}
                    Ok(true) => {
                        reports[r].steps += run.agent.steps();
                        reports[r]
                            .curve
                            .record(run.env.metrics(), run.agent.first_agent());
                        progress(
                            r,
                            Progress {
                                done: k + 1,
                                total: run.config.episodes,
                            },
                        );
                        phases[r] = Phase::Idle;
                        if due(r, k + 1)
                            && let Err(e) = bank.hook(r, k + 1, run, &mut after_episode)
                        {
                            errors[r] = Some(e);
                            phases[r] = Phase::Over;
                        }
                    }
                    Err(e) => {
                        errors[r] = Some(e);
                        phases[r] = Phase::Over;
                    }
                }
            }
        }
    }
    for (r, run) in runs.iter_mut().enumerate() {
        if let Err(e) = bank.store(r, run.agent) {
            errors[r].get_or_insert(e);
        }
        run.env.set_recording(recordings[r]);
    }
    Ok(reports
        .into_iter()
        .zip(errors)
        .map(|(report, error)| error.map_or(Ok(report), Err))
        .collect())
}

/// The learners of a batch on lanes: run `r`'s agent `i` is lane `first[r] + i`.
struct Bank {
    lanes: FaclLanes,
    first: Vec<usize>,
}

impl Bank {
    fn new<A: Teamed, E>(runs: &[BatchRun<'_, A, E>]) -> Result<Self, Unbatchable> {
        let mut learners = Vec::new();
        let mut first = Vec::with_capacity(runs.len());
        for (r, run) in runs.iter().enumerate() {
            first.push(learners.len());
            for i in 0..run.agent.team_size() {
                let facl = run
                    .agent
                    .lane_learner(i)
                    .ok_or(Unbatchable::Learner { run: r, agent: i })?;
                if learners
                    .first()
                    .is_some_and(|f: &&Facl| f.fis() != facl.fis())
                {
                    return Err(Unbatchable::Grid { run: r, agent: i });
                }
                learners.push(facl);
            }
        }
        let lanes = FaclLanes::from_learners(&learners).ok_or(Unbatchable::Empty)?;
        Ok(Self { lanes, first })
    }

    /// Writes run `r`'s lanes back into its learners.
    fn store<G: GuideLaw, L: LaneLearner, F, R>(
        &self,
        r: usize,
        agent: &mut SkFacl<G, L, F, R>,
    ) -> Result<(), Error> {
        let first = agent.first_agent();
        for (i, a) in agent.agents.iter_mut().enumerate() {
            if let Some(facl) = a.learner.lane_mut() {
                self.lanes
                    .store(self.first[r] + i, facl)
                    .map_err(|e| Error::learner(first + i, e))?;
            }
        }
        Ok(())
    }

    /// Reads run `r`'s learners into its lanes again (after anything outside the
    /// batch may have changed them).
    fn reload<G: GuideLaw, L: LaneLearner, F, R>(&mut self, r: usize, agent: &SkFacl<G, L, F, R>) {
        for (i, a) in agent.agents.iter().enumerate() {
            if let Some(facl) = a.learner.lane() {
                self.lanes.reload(self.first[r] + i, facl);
            }
        }
    }

    /// Calls `hook` on run `r` after its episode `done`, with the run's learners
    /// holding the lanes' policy, and takes back what the hook left in them.
    fn hook<A: Synced, E>(
        &mut self,
        r: usize,
        done: usize,
        run: &mut BatchRun<'_, A, E>,
        hook: &mut impl FnMut(usize, usize, &mut A, &mut E) -> Result<(), Error>,
    ) -> Result<(), Error> {
        run.agent.store_from(self, r)?;
        let result = hook(r, done, run.agent, run.env);
        run.agent.reload_into(self, r);
        result
    }

    /// The greedy evaluation due before training episode `k` of run `r`, if any,
    /// on the run's own learners (synchronised with the lanes).
    fn evaluate_due<E, G, L, F, R>(
        &mut self,
        r: usize,
        run: &mut BatchRun<'_, SkFacl<G, L, F, R>, E>,
        k: usize,
        report: &mut TrainReport<E::Metrics>,
    ) -> Result<(), Error>
    where
        E: TrainEnvironment,
        G: GuideLaw,
        L: LaneLearner,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
    {
        if !run.config.evaluates_at(k) {
            return Ok(());
        }
        self.store(r, run.agent)?;
        let (agent, env) = (&mut *run.agent, &mut *run.env);
        let result = run
            .config
            .record_evaluation(k, &mut report.evaluations, |seed| {
                evaluate(agent, env, seed, Mode::Greedy)
            });
        self.reload(r, run.agent);
        result
    }

    /// Starts run `r`'s episode from `seed`: reset, guide, features, rewards and
    /// the first actions.
    fn begin<E, G, L, F, R>(
        &mut self,
        r: usize,
        run: &mut BatchRun<'_, SkFacl<G, L, F, R>, E>,
        seed: u64,
    ) -> Result<(), Error>
    where
        E: TrainEnvironment,
        G: GuideLaw,
        L: LaneLearner,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
    {
        run.agent.reset_episode(run.env, seed, Mode::Train)?;
        for i in 0..run.agent.num_agents() {
            self.lanes.start_episode(self.first[r] + i);
        }
        self.act(r, run.agent)
    }

    /// One step of run `r`: the environment moves, the learners learn, the next
    /// actions are chosen; true when the episode is over.
    fn step<E, G, L, F, R>(
        &mut self,
        r: usize,
        run: &mut BatchRun<'_, SkFacl<G, L, F, R>, E>,
    ) -> Result<bool, Error>
    where
        E: TrainEnvironment,
        G: GuideLaw,
        L: LaneLearner,
        F: FeatureMap<E::Observation>,
        R: Reward<E::Observation>,
    {
        let agent = &mut *run.agent;
        let step = run.env.step(agent.headings()).map_err(Error::env)?;
        let done = agent.observe(&step, Mode::Train)?;
        let first = agent.first_agent();
        for (i, a) in agent.agents.iter_mut().enumerate() {
            if let Some((reward, terminal)) = a.pending {
                let transition = Transition {
                    state: &a.state,
                    action: a.action,
                    reward,
                    next_state: &a.next_state,
                    terminal,
                };
                self.lanes
                    .learn(self.first[r] + i, &transition)
                    .map_err(|e| Error::learner(first + i, e))?;
            }
        }
        if done {
            agent.finish_step(true, Mode::Train)?;
        } else {
            agent.swap_states();
            self.act(r, agent)?;
        }
        Ok(done)
    }

    /// Run `r`'s actions from its lanes.
    fn act<G: GuideLaw, L: LaneLearner, F, R>(
        &mut self,
        r: usize,
        agent: &mut SkFacl<G, L, F, R>,
    ) -> Result<(), Error> {
        let first = agent.first_agent();
        for i in 0..agent.agents.len() {
            let a = &mut agent.agents[i];
            let action = self
                .lanes
                .act(self.first[r] + i, &a.state, &mut a.rng)
                .map_err(|e| Error::learner(first + i, e))?;
            agent.set_action(i, action, Mode::Train)?;
        }
        Ok(())
    }
}

/// A team whose learners a bank writes and reads back.
trait Synced {
    fn store_from(&mut self, bank: &Bank, r: usize) -> Result<(), Error>;
    fn reload_into(&self, bank: &mut Bank, r: usize);
}

impl<G: GuideLaw, L: LaneLearner, F, R> Synced for SkFacl<G, L, F, R> {
    fn store_from(&mut self, bank: &Bank, r: usize) -> Result<(), Error> {
        bank.store(r, self)
    }

    fn reload_into(&self, bank: &mut Bank, r: usize) {
        bank.reload(r, self);
    }
}

/// What a batch reads of a team to put it on lanes.
trait Teamed {
    fn team_size(&self) -> usize;
    fn lane_learner(&self, i: usize) -> Option<&Facl>;
}

impl<G: GuideLaw, L: LaneLearner, F, R> Teamed for SkFacl<G, L, F, R> {
    fn team_size(&self) -> usize {
        self.num_agents()
    }

    fn lane_learner(&self, i: usize) -> Option<&Facl> {
        self.agents[i].learner.lane()
    }
}
