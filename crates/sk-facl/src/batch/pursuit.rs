//! The pursuit game's batch: the teams' guide, features, rewards and learners as
//! structure-of-arrays lanes, one lane per (run, pursuer), with the games
//! themselves stepped as they are.

use super::kernels::{self, Isa, Kernel, Scratch, Seen, Shaping};
use super::{Bank, BatchRun, LaneLearner, Phase, Unbatchable, train_batch_with_hook};
use crate::Error;
use crate::agent::Replan;
use crate::config::Agent;
use crate::features::AngleFeature;
use crate::guide::{Engagements, Guide};
use crate::reward::AnyReward;
use crate::train::{LearningCurve, Progress, TrainReport, episode_seed};
use skfacl_facl::{Action, Transition};
use skfacl_pursuit_game::{Environment, EpisodeMetrics, Observation, PursuitGame, wrap_angle};

/// Trains runs of the pursuit game together, as [`train_batch`](crate::train_batch)
/// does; when every team is the paper's composition (the Apollonius guide
/// replanned every step, the default features, ZEM shaping and one-step FACL
/// learners) the features, rewards and guide headings of all lanes are computed
/// in loops over arrays between the games' steps. Other teams go through
/// `train_batch`. Each run gives the bits it has alone (tested).
///
/// # Errors
/// As [`train_batch`](crate::train_batch).
#[allow(
    clippy::type_complexity,
    reason = "one result per run, inside the batch's own result"
)]
pub fn train_pursuit_batch(
    runs: &mut [BatchRun<'_, Agent, PursuitGame>],
    progress: impl FnMut(usize, Progress),
) -> Result<Vec<Result<TrainReport<EpisodeMetrics>, Error>>, Unbatchable> {
    train_pursuit_batch_with_hook(runs, progress, |_, _| false, |_, _, _, _| Ok(()))
}

/// [`train_pursuit_batch`] with a hook, as [`train_batch_with_hook`](crate::train_batch_with_hook).
///
/// # Errors
/// As [`train_batch`](crate::train_batch).
#[allow(
    clippy::type_complexity,
    reason = "one result per run, inside the batch's own result"
)]
pub fn train_pursuit_batch_with_hook(
    runs: &mut [BatchRun<'_, Agent, PursuitGame>],
    progress: impl FnMut(usize, Progress),
    due: impl Fn(usize, usize) -> bool,
    after_episode: impl FnMut(usize, usize, &mut Agent, &mut PursuitGame) -> Result<(), Error>,
) -> Result<Vec<Result<TrainReport<EpisodeMetrics>, Error>>, Unbatchable> {
    match Lanes::new(runs) {
        Some(lanes) => {
            let bank = Bank::new(runs)?;
            Ok(lanes.train(bank, runs, progress, due, after_episode))
        }
        None => train_batch_with_hook(runs, progress, due, after_episode),
    }
}

/// Per-lane state of the composition (lane `j` is run `run[j]`'s pursuer
/// `j - first[run[j]]`).
pub(super) struct Lanes {
    first: Vec<usize>,
    size: Vec<usize>,
    run: Vec<usize>,
    laws: Vec<Guide>,
    lead: Vec<Option<f64>>,
    line_of_sight: Vec<bool>,
    scales: Vec<(f64, f64, f64)>,
    previous_angle: Vec<f64>,
    state: Vec<f64>,
    next_state: Vec<f64>,
    shaping: Shaping,
    learning: Vec<bool>,
    /// Learning this step (a playing run's learning lane).
    learns: Vec<bool>,
    /// The guide is due this step (a playing run's lane, episode not over).
    guided: Vec<bool>,
    reward: Vec<f64>,
    pending: Vec<Option<(f64, bool)>>,
    action: Vec<Action>,
    guide_heading: Vec<f64>,
    headings: Vec<f64>,
    seen: Seen,
    scratch: Scratch,
    steps: Vec<usize>,
    /// Per run: whether this step's transition is terminal.
    terminal: Vec<bool>,
    isa: Isa,
}

const DIM: usize = 3;

impl Lanes {
    /// The lanes of `runs`, or `None` when a team is not the composition this
    /// path knows.
    pub(super) fn new(runs: &[BatchRun<'_, Agent, PursuitGame>]) -> Option<Self> {
        let (mut first, mut size, mut run_of) = (Vec::new(), Vec::new(), Vec::new());
        let (mut laws, mut lead, mut line_of_sight, mut scales) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut shaping = Shaping::default();
        for (r, run) in runs.iter().enumerate() {
            let agent = &*run.agent;
            let Guide::Apollonius(law) = agent.guide() else {
                return None;
            };
            if agent.replan() != Replan::EveryStep || agent.first_agent() != 0 {
                return None;
            }
            first.push(laws.len());
            size.push(agent.num_agents());
            for a in &agent.agents {
                let AnyReward::Zem(zem) = &a.reward else {
                    return None;
                };
                a.learner.lane()?;
                let p = a.features.params();
                run_of.push(r);
                laws.push(*agent.guide());
                lead.push(law.lead_time());
                line_of_sight.push(p.angle == AngleFeature::LineOfSight);
                scales.push((p.distance_offset, p.distance_scale, p.rate_scale));
                let (scale, stop_at_pass) = zem.shape();
                shaping.scale.push(scale);
                shaping.stop_at_pass.push(stop_at_pass);
            }
        }
        let m = laws.len();
        shaping.tracked = vec![(0.0, 0.0, 0.0, 0.0); m];
        shaping.previous_zem = vec![None; m];
        shaping.start_distance = vec![0.0; m];
        shaping.previous_distance = vec![0.0; m];
        shaping.passed = vec![false; m];
        Some(Self {
            steps: vec![0; first.len()],
            terminal: vec![false; first.len()],
            isa: Isa::detect(),
            first,
            size,
            run: run_of,
            laws,
            lead,
            line_of_sight,
            scales,
            previous_angle: vec![0.0; m],
            state: vec![0.0; m * DIM],
            next_state: vec![0.0; m * DIM],
            shaping,
            learning: vec![true; m],
            learns: vec![false; m],
            guided: vec![false; m],
            reward: vec![0.0; m],
            pending: vec![None; m],
            action: vec![Action::greedy(0.0); m],
            guide_heading: vec![0.0; m],
            headings: vec![0.0; m],
            seen: Seen::with_lanes(m),
            scratch: Scratch::with_lanes(m),
        })
    }

    fn train(
        mut self,
        mut bank: Bank,
        runs: &mut [BatchRun<'_, Agent, PursuitGame>],
        mut progress: impl FnMut(usize, Progress),
        due: impl Fn(usize, usize) -> bool,
        mut after_episode: impl FnMut(usize, usize, &mut Agent, &mut PursuitGame) -> Result<(), Error>,
    ) -> Vec<Result<TrainReport<EpisodeMetrics>, Error>> {
        let mut reports: Vec<TrainReport<EpisodeMetrics>> = runs
            .iter()
            .map(|run| TrainReport {
                curve: LearningCurve::with_capacity(run.agent.num_agents(), run.config.episodes),
                evaluations: Vec::new(),
                steps: 0,
            })
            .collect();
        let mut errors: Vec<Option<Error>> = runs.iter().map(|_| None).collect();
        let mut phases = vec![Phase::Idle; runs.len()];
        let mut ended = vec![false; runs.len()];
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
                let started = bank
                    .evaluate_due(r, run, k, &mut reports[r])
                    .map(|()| k < run.config.episodes)
                    .and_then(|play| {
                        if play {
                            self.begin(&mut bank, r, run, episode_seed(run.config.env_seed, k))?;
                        }
                        Ok(play)
                    });
                phases[r] = match started {
                    Ok(true) => Phase::Playing,
                    Ok(false) => Phase::Over,
                    Err(e) => {
                        errors[r] = Some(e);
                        Phase::Over
                    }
                };
            }
            while phases.contains(&Phase::Playing) {
                self.step(&mut bank, runs, &mut phases, &mut ended, &mut errors);
                for (r, run) in runs.iter_mut().enumerate() {
                    if phases[r] != Phase::Playing || !ended[r] {
                        continue;
                    }
                    reports[r].steps += self.steps[r];
                    reports[r].curve.record(run.env.metrics(), 0);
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
            }
        }
        for (r, run) in runs.iter_mut().enumerate() {
            if let Err(e) = bank.store(r, run.agent) {
                errors[r].get_or_insert(e);
            }
            run.env.set_recording(recordings[r]);
        }
        reports
            .into_iter()
            .zip(errors)
            .map(|(report, error)| error.map_or(Ok(report), Err))
            .collect()
    }

    /// Copies run `r`'s observation into its lanes.
    fn see(&mut self, r: usize, obs: &Observation) {
        let first = self.first[r];
        let seen = &mut self.seen;
        for (i, p) in obs.pursuers.iter().enumerate() {
            let j = first + i;
            seen.px[j] = p.position.x;
            seen.py[j] = p.position.y;
            seen.heading[j] = p.heading;
            seen.distance[j] = p.distance;
            seen.speed[j] = p.believed_speed;
            seen.evader_speed[j] = p.believed_evader_speed;
            seen.ex[j] = obs.evader.position.x;
            seen.ey[j] = obs.evader.position.y;
            seen.evader_heading[j] = obs.evader.heading;
            seen.dt[j] = obs.dt;
        }
    }

    /// Starts run `r`'s episode from `seed` (as `SkFacl::begin_episode`).
    fn begin(
        &mut self,
        bank: &mut Bank,
        r: usize,
        run: &mut BatchRun<'_, Agent, PursuitGame>,
        seed: u64,
    ) -> Result<(), Error> {
        let n = self.size[r];
        let first = self.first[r];
        let expected = run.env.num_actions();
        let obs = run.env.reset(seed).map_err(Error::env)?;
        if obs.num_agents() != n {
            return Err(Error::LearnerCount {
                learners: n,
                first: 0,
                agents: obs.num_agents(),
            });
        }
        if expected != n {
            return Err(Error::ActionCount {
                expected,
                agents: n,
            });
        }
        self.see(r, obs);
        self.steps[r] = 0;
        let lanes = first..first + n;
        for j in lanes.clone() {
            self.guided[j] = true;
        }
        self.guide(r)?;
        // The features' reset (the angle becomes the previous one), then the
        // features.
        for _ in 0..2 {
            kernels::features(
                lanes.clone(),
                &self.seen,
                &self.line_of_sight,
                &self.scales,
                &mut self.previous_angle,
                &mut self.scratch,
                &mut self.state,
            );
        }
        for (i, j) in lanes.enumerate() {
            self.shaping.start(&self.seen, j);
            self.learning[j] = true;
            self.pending[j] = None;
            bank.lanes.start_episode(bank.first[r] + i);
        }
        self.act(bank, r, run.agent)
    }

    /// Run `r`'s guide headings at its lanes' observation.
    fn guide(&mut self, r: usize) -> Result<(), Error> {
        let first = self.first[r];
        let mut error = None;
        kernels::apollonius(
            first..first + self.size[r],
            &self.seen,
            &self.laws,
            &self.lead,
            &self.guided,
            &mut self.scratch,
            &mut self.guide_heading,
            |j, source| {
                error.get_or_insert(Error::Guide {
                    agent: j - first,
                    source,
                });
            },
        );
        error.map_or(Ok(()), Err)
    }

    /// One step of every playing run (as `SkFacl::after_step` in training);
    /// `ended[r]` tells whether run `r`'s episode is over, an error stops its run.
    fn step(
        &mut self,
        bank: &mut Bank,
        runs: &mut [BatchRun<'_, Agent, PursuitGame>],
        phases: &mut [Phase],
        ended: &mut [bool],
        errors: &mut [Option<Error>],
    ) {
        let m = self.laws.len();
        for (r, run) in runs.iter_mut().enumerate() {
            let lanes = self.first[r]..self.first[r] + self.size[r];
            if phases[r] != Phase::Playing {
                for j in lanes {
                    self.guided[j] = false;
                    self.learns[j] = false;
                }
                continue;
            }
            match run.env.step(&self.headings[lanes.clone()]) {
                Ok(step) => {
                    let done = step.terminated || step.truncated;
                    ended[r] = done;
                    self.terminal[r] =
                        step.terminated || (step.truncated && !run.agent.bootstrap_truncated);
                    self.see(r, step.observation);
                    self.steps[r] += 1;
                    for j in lanes {
                        self.guided[j] = !done;
                        self.learns[j] = self.learning[j];
                    }
                }
                Err(e) => {
                    errors[r] = Some(Error::env(e));
                    phases[r] = Phase::Over;
                    for j in lanes {
                        self.guided[j] = false;
                        self.learns[j] = false;
                    }
                }
            }
        }
        let isa = self.isa;
        let Self {
            first,
            run,
            seen,
            line_of_sight,
            scales,
            previous_angle,
            scratch,
            next_state,
            shaping,
            learns,
            reward,
            pending,
            learning,
            terminal,
            laws,
            lead,
            guided,
            guide_heading,
            ..
        } = self;
        isa.run(Observe {
            first,
            run,
            seen,
            line_of_sight,
            scales,
            previous_angle,
            scratch,
            next_state,
            shaping,
            learns,
            reward,
            pending,
            learning,
            terminal,
            laws,
            lead,
            guided,
            guide_heading,
            phases,
            errors,
        });
        for j in 0..m {
            let r = self.run[j];
            if phases[r] != Phase::Playing {
                continue;
            }
            if let Some((reward, terminal)) = self.pending[j] {
                let transition = Transition {
                    state: &self.state[j * DIM..(j + 1) * DIM],
                    action: self.action[j],
                    reward,
                    next_state: &self.next_state[j * DIM..(j + 1) * DIM],
                    terminal,
                };
                let i = j - self.first[r];
                if let Err(e) = bank.lanes.learn(bank.first[r] + i, &transition) {
                    errors[r] = Some(Error::learner(i, e));
                    phases[r] = Phase::Over;
                }
            }
        }
        std::mem::swap(&mut self.state, &mut self.next_state);
        for (r, run) in runs.iter_mut().enumerate() {
            if phases[r] == Phase::Playing
                && !ended[r]
                && let Err(e) = self.act(bank, r, run.agent)
            {
                errors[r] = Some(e);
                phases[r] = Phase::Over;
            }
        }
    }

    /// Run `r`'s actions from its lanes (as `SkFacl::act` in training).
    fn act(&mut self, bank: &mut Bank, r: usize, agent: &mut Agent) -> Result<(), Error> {
        let (n, first) = (self.size[r], self.first[r]);
        for i in 0..n {
            let j = first + i;
            let action = bank
                .lanes
                .act(
                    bank.first[r] + i,
                    &self.state[j * DIM..(j + 1) * DIM],
                    &mut agent.agents[i].rng,
                )
                .map_err(|e| Error::learner(i, e))?;
            self.action[j] = action;
            for (field, value) in [("greedy", action.greedy), ("explored", action.explored)] {
                if !value.is_finite() {
                    return Err(Error::NonFiniteAction {
                        agent: i,
                        field,
                        value,
                    });
                }
            }
            self.headings[j] = wrap_angle(self.guide_heading[j] + action.explored);
        }
        Ok(())
    }
}

/// The arithmetic of a step between the games and the learners: features,
/// rewards, transitions' ends, guide headings.
struct Observe<'a> {
    first: &'a [usize],
    run: &'a [usize],
    seen: &'a Seen,
    line_of_sight: &'a [bool],
    scales: &'a [(f64, f64, f64)],
    previous_angle: &'a mut [f64],
    scratch: &'a mut Scratch,
    next_state: &'a mut [f64],
    shaping: &'a mut Shaping,
    learns: &'a [bool],
    reward: &'a mut [f64],
    pending: &'a mut [Option<(f64, bool)>],
    learning: &'a mut [bool],
    terminal: &'a [bool],
    laws: &'a [Guide],
    lead: &'a [Option<f64>],
    guided: &'a [bool],
    guide_heading: &'a mut [f64],
    phases: &'a mut [Phase],
    errors: &'a mut [Option<Error>],
}

impl Kernel for Observe<'_> {
    type Output = ();

    #[inline(always)]
    fn run(self) {
        let m = self.laws.len();
        kernels::features(
            0..m,
            self.seen,
            self.line_of_sight,
            self.scales,
            self.previous_angle,
            self.scratch,
            self.next_state,
        );
        self.shaping
            .rewards(0..m, self.seen, self.learns, self.reward);
        for j in 0..m {
            self.pending[j] = None;
            if self.learns[j] {
                let over = self.shaping.passed[j];
                self.learning[j] = !over;
                self.pending[j] = Some((self.reward[j], self.terminal[self.run[j]] || over));
            }
        }
        let (run, first, errors, phases) = (self.run, self.first, self.errors, self.phases);
        kernels::apollonius(
            0..m,
            self.seen,
            self.laws,
            self.lead,
            self.guided,
            self.scratch,
            self.guide_heading,
            |j, source| {
                let r = run[j];
                if errors[r].is_none() {
                    errors[r] = Some(Error::Guide {
                        agent: j - first[r],
                        source,
                    });
                    phases[r] = Phase::Over;
                }
            },
        );
    }
}
