//! Many training runs in one pass: the runs of a batch play their episodes in
//! lockstep and their learners share one bank of lanes ([`FaclLanes`]), one lane
//! per (run, agent).

use crate::Error;
use crate::learners::AnyLearner;
use crate::train::{
    LearningCurve, Progress, TrainConfig, TrainEnvironment, TrainReport, episode_seed,
};
use skfacl_facl::{Facl, FaclLanes, Learner};

mod guarded;
mod kernels;
mod pursuit;
mod team;
pub use guarded::train_guarded_pursuit_batch;
pub use pursuit::{train_pursuit_batch, train_pursuit_batch_with_hook};
pub use team::BatchTeam;
use team::OnLanes;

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

/// What a batch gives back: one result per run (a [`TrainReport`], or what the
/// guard gives), or why the runs cannot share lanes.
pub type BatchResult<T> = Result<Vec<Result<T, Error>>, Unbatchable>;

/// Trains the runs of `runs` together, as [`train`](crate::train) trains each
/// alone: run `r`'s report, learners and random streams come out with the bits
/// that `train(runs[r].agent, runs[r].env, &runs[r].config, ..)` gives, whatever
/// the other runs (tested). Runs may differ in everything but the learners' rule
/// grid: seeds, schedules, hyperparameters, scenarios, environments of one type.
/// The teams are [`SkFacl`](crate::SkFacl)s whose learners are [`LaneLearner`]s (see
/// [`BatchTeam`]).
///
/// An error stops its run only (the others go on); it is that run's entry of the
/// result. `progress(r, p)` is called after each of run `r`'s episodes.
///
/// # Errors
/// [`Unbatchable`] when the learners cannot share lanes (nothing is trained then).
pub fn train_batch<A: BatchTeam<E>, E: TrainEnvironment>(
    runs: &mut [BatchRun<'_, A, E>],
    progress: impl FnMut(usize, Progress),
) -> BatchResult<TrainReport<E::Metrics>> {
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
pub fn train_batch_with_hook<A: BatchTeam<E>, E: TrainEnvironment>(
    runs: &mut [BatchRun<'_, A, E>],
    progress: impl FnMut(usize, Progress),
    due: impl Fn(usize, usize) -> bool,
    after_episode: impl FnMut(usize, usize, &mut A, &mut E) -> Result<(), Error>,
) -> BatchResult<TrainReport<E::Metrics>> {
    let each = Each(Bank::new(runs)?);
    Ok(drive(each, runs, progress, due, after_episode))
}

/// How a batch plays its runs' episodes between the driver's bookkeeping.
trait Player<A, E> {
    /// The runs' learners on lanes.
    fn bank(&mut self) -> &mut Bank;

    /// Starts run `r`'s episode from `seed`, up to its first actions.
    fn begin(&mut self, r: usize, run: &mut BatchRun<'_, A, E>, seed: u64) -> Result<(), Error>;

    /// One step of every playing run: `ended[r]` tells whether run `r`'s episode
    /// is over; an error stops its run (its phase becomes [`Phase::Over`]).
    fn step(&mut self, runs: &mut [BatchRun<'_, A, E>], at: &mut Runs);

    /// The steps of run `r`'s episode so far.
    fn steps(&self, r: usize, agent: &A) -> usize;
}

/// Where each run of a batch is.
struct Runs {
    phases: Vec<Phase>,
    ended: Vec<bool>,
    errors: Vec<Option<Error>>,
}

impl Runs {
    /// Stops run `r` with `error`.
    fn fail(&mut self, r: usize, error: Error) {
        self.errors[r] = Some(error);
        self.phases[r] = Phase::Over;
    }

    /// Whether run `r` is playing an episode.
    fn playing(&self, r: usize) -> bool {
        self.phases[r] == Phase::Playing
    }
}

/// The episodes of every run, in lockstep: evaluations when due, the episodes'
/// starts, the steps (by `player`), the curves, progress and hooks.
fn drive<A: BatchTeam<E>, E: TrainEnvironment>(
    mut player: impl Player<A, E>,
    runs: &mut [BatchRun<'_, A, E>],
    mut progress: impl FnMut(usize, Progress),
    due: impl Fn(usize, usize) -> bool,
    mut after_episode: impl FnMut(usize, usize, &mut A, &mut E) -> Result<(), Error>,
) -> Vec<Result<TrainReport<E::Metrics>, Error>> {
    let mut reports: Vec<TrainReport<E::Metrics>> = runs
        .iter()
        .map(|run| TrainReport {
            curve: LearningCurve::with_capacity(run.agent.team_size(), run.config.episodes),
            evaluations: Vec::new(),
            steps: 0,
        })
        .collect();
    let mut at = Runs {
        phases: vec![Phase::Idle; runs.len()],
        ended: vec![false; runs.len()],
        errors: runs.iter().map(|_| None).collect(),
    };
    let recordings: Vec<bool> = runs
        .iter_mut()
        .map(|r| r.env.set_recording(false))
        .collect();
    let episodes = runs.iter().map(|r| r.config.episodes).max().unwrap_or(0);
    for k in 0..=episodes {
        for (r, run) in runs.iter_mut().enumerate() {
            if at.phases[r] == Phase::Over || k > run.config.episodes {
                continue;
            }
            let started = player
                .bank()
                .evaluate_due(r, run, k, &mut reports[r])
                .map(|()| k < run.config.episodes)
                .and_then(|play| {
                    if play {
                        let seed = episode_seed(run.config.env_seed, k);
                        player.begin(r, run, seed)?;
                    }
                    Ok(play)
                });
            match started {
                Ok(true) => at.phases[r] = Phase::Playing,
                Ok(false) => at.phases[r] = Phase::Over,
                Err(e) => at.fail(r, e),
            }
        }
        while at.phases.contains(&Phase::Playing) {
            player.step(runs, &mut at);
            for (r, run) in runs.iter_mut().enumerate() {
                if !at.playing(r) || !at.ended[r] {
                    continue;
                }
                reports[r].steps += player.steps(r, run.agent);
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
                at.phases[r] = Phase::Idle;
                if due(r, k + 1)
                    && let Err(e) = player.bank().hook(r, k + 1, run, &mut after_episode)
                {
                    at.fail(r, e);
                }
            }
        }
    }
    for (r, run) in runs.iter_mut().enumerate() {
        if let Err(e) = run.agent.store(player.bank(), r) {
            at.errors[r].get_or_insert(e);
        }
        run.env.set_recording(recordings[r]);
    }
    reports
        .into_iter()
        .zip(at.errors)
        .map(|(report, error)| error.map_or(Ok(report), Err))
        .collect()
}

/// The player of any team and environment: each run's agent steps as it does
/// alone, its learners on the bank's lanes.
struct Each(Bank);

impl<A: BatchTeam<E>, E: TrainEnvironment> Player<A, E> for Each {
    fn bank(&mut self) -> &mut Bank {
        &mut self.0
    }

    fn begin(&mut self, r: usize, run: &mut BatchRun<'_, A, E>, seed: u64) -> Result<(), Error> {
        run.agent.begin(&mut self.0, r, run.env, seed)
    }

    fn step(&mut self, runs: &mut [BatchRun<'_, A, E>], at: &mut Runs) {
        for (r, run) in runs.iter_mut().enumerate() {
            if !at.playing(r) {
                continue;
            }
            match run.agent.step(&mut self.0, r, run.env) {
                Ok(done) => at.ended[r] = done,
                Err(e) => at.fail(r, e),
            }
        }
    }

    fn steps(&self, _: usize, agent: &A) -> usize {
        agent.steps()
    }
}

/// The learners of a batch on lanes: run `r`'s agent `i` is lane `first[r] + i`
/// (public only in name: nothing outside the crate can make or open one).
#[derive(Debug)]
pub struct Bank {
    lanes: FaclLanes,
    first: Vec<usize>,
}

impl Bank {
    fn new<A: OnLanes<E>, E: TrainEnvironment>(
        runs: &[BatchRun<'_, A, E>],
    ) -> Result<Self, Unbatchable> {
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

    /// Calls `hook` on run `r` after its episode `done`, with the run's learners
    /// holding the lanes' policy, and takes back what the hook left in them.
    fn hook<A: OnLanes<E>, E: TrainEnvironment>(
        &mut self,
        r: usize,
        done: usize,
        run: &mut BatchRun<'_, A, E>,
        hook: &mut impl FnMut(usize, usize, &mut A, &mut E) -> Result<(), Error>,
    ) -> Result<(), Error> {
        run.agent.store(self, r)?;
        let result = hook(r, done, run.agent, run.env);
        run.agent.reload(self, r);
        result
    }

    /// The greedy evaluation due before training episode `k` of run `r`, if any,
    /// on the run's own learners (synchronised with the lanes).
    fn evaluate_due<A: OnLanes<E>, E: TrainEnvironment>(
        &mut self,
        r: usize,
        run: &mut BatchRun<'_, A, E>,
        k: usize,
        report: &mut TrainReport<E::Metrics>,
    ) -> Result<(), Error> {
        if !run.config.evaluates_at(k) {
            return Ok(());
        }
        run.agent.store(self, r)?;
        let (agent, env) = (&mut *run.agent, &mut *run.env);
        let result = run
            .config
            .record_evaluation(k, &mut report.evaluations, |seed| agent.evaluate(env, seed));
        run.agent.reload(self, r);
        result
    }
}
