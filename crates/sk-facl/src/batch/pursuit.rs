//! The pursuit game's batch: the teams' guide, features, rewards and learners as
//! structure-of-arrays lanes, one lane per (run, pursuer), with the games
//! themselves stepped as they are.

use super::{Bank, BatchRun, LaneLearner, Phase, Unbatchable, train_batch_with_hook};
use crate::agent::Replan;
use crate::config::Agent;
use crate::features::{AngleFeature, write_state};
use crate::guide::{Guide, engagement};
use crate::reward::{AnyReward, zero_effort_miss};
use crate::train::{LearningCurve, Progress, TrainReport, episode_seed};
use crate::{Error, guide::Engagements};
use skfacl_apollonius::{Engagement, GuideLaw};
use skfacl_facl::{Action, Transition};
use skfacl_pursuit_game::{
    Environment, EpisodeMetrics, Observation, Point2, PursuitGame, Vector2, wrap_angle,
};

/// Trains runs of the pursuit game together, as [`train_batch`] does, faster when
/// every team is the paper's composition: the Apollonius guide replanned every
/// step, the default features, ZEM shaping and one-step FACL learners. Other
/// teams go through [`train_batch`]. Each run gives the bits it has alone
/// (tested).
///
/// # Errors
/// As [`train_batch`].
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

/// [`train_pursuit_batch`] with a hook, as [`train_batch_with_hook`].
///
/// # Errors
/// As [`train_batch`].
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
    guide: Vec<Guide>,
    // Features.
    angle: Vec<AngleFeature>,
    scales: Vec<(f64, f64, f64)>,
    previous_angle: Vec<f64>,
    state: Vec<f64>,
    next_state: Vec<f64>,
    // ZEM shaping.
    shaping: Vec<(f64, bool)>,
    tracked: Vec<(Point2<f64>, Point2<f64>)>,
    previous_zem: Vec<Option<f64>>,
    start_distance: Vec<f64>,
    previous_distance: Vec<f64>,
    passed: Vec<bool>,
    // Steps.
    learning: Vec<bool>,
    pending: Vec<Option<(f64, bool)>>,
    action: Vec<Action>,
    guided: Vec<(f64, Option<f64>)>,
    engagements: Vec<Engagement>,
    headings: Vec<f64>,
    steps: Vec<usize>,
}

const DIM: usize = 3;

impl Lanes {
    /// The lanes of `runs`, or `None` when a team is not the composition this
    /// path knows.
    pub(super) fn new(runs: &[BatchRun<'_, Agent, PursuitGame>]) -> Option<Self> {
        let mut this = Self {
            first: Vec::new(),
            size: Vec::new(),
            guide: Vec::new(),
            angle: Vec::new(),
            scales: Vec::new(),
            previous_angle: Vec::new(),
            state: Vec::new(),
            next_state: Vec::new(),
            shaping: Vec::new(),
            tracked: Vec::new(),
            previous_zem: Vec::new(),
            start_distance: Vec::new(),
            previous_distance: Vec::new(),
            passed: Vec::new(),
            learning: Vec::new(),
            pending: Vec::new(),
            action: Vec::new(),
            guided: Vec::new(),
            engagements: Vec::new(),
            headings: Vec::new(),
            steps: Vec::new(),
        };
        for run in runs {
            let agent = &*run.agent;
            let apollonius = matches!(agent.guide(), Guide::Apollonius(_));
            if !apollonius || agent.replan() != Replan::EveryStep || agent.first_agent() != 0 {
                return None;
            }
            this.first.push(this.guide.len());
            this.size.push(agent.num_agents());
            this.steps.push(0);
            for a in &agent.agents {
                let AnyReward::Zem(zem) = &a.reward else {
                    return None;
                };
                a.learner.lane()?;
                let p = a.features.params();
                this.guide.push(*agent.guide());
                this.angle.push(p.angle);
                this.scales
                    .push((p.distance_offset, p.distance_scale, p.rate_scale));
                this.shaping.push(zem.shape());
            }
        }
        let m = this.guide.len();
        this.previous_angle = vec![0.0; m];
        this.state = vec![0.0; m * DIM];
        this.next_state = vec![0.0; m * DIM];
        this.tracked = vec![(Point2::origin(), Point2::origin()); m];
        this.previous_zem = vec![None; m];
        this.start_distance = vec![0.0; m];
        this.previous_distance = vec![0.0; m];
        this.passed = vec![false; m];
        this.learning = vec![true; m];
        this.pending = vec![None; m];
        this.action = vec![Action::greedy(0.0); m];
        this.guided = vec![(0.0, None); m];
        this.engagements = Vec::with_capacity(m);
        this.headings = vec![0.0; m];
        Some(this)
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
                for (r, run) in runs.iter_mut().enumerate() {
                    if phases[r] != Phase::Playing {
                        continue;
                    }
                    match self.step(&mut bank, r, run) {
                        Ok(false) => {}
                        Ok(true) => {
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
        reports
            .into_iter()
            .zip(errors)
            .map(|(report, error)| error.map_or(Ok(report), Err))
            .collect()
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
        self.steps[r] = 0;
        self.guide(r, obs)?;
        for i in 0..n {
            let j = first + i;
            self.previous_angle[j] = self.feature_angle(j, obs, i);
            self.features(j, obs, i, false);
            let p = &obs.pursuers[i];
            self.tracked[j] = (p.position, obs.evader.position);
            self.previous_zem[j] = None;
            self.start_distance[j] = p.distance;
            self.previous_distance[j] = p.distance;
            self.passed[j] = false;
            self.learning[j] = true;
            self.pending[j] = None;
            bank.lanes.start_episode(bank.first[r] + i);
        }
        self.act(bank, r, run.agent)
    }

    /// One step of run `r` (as `SkFacl::after_step` in training); true when the
    /// episode is over.
    fn step(
        &mut self,
        bank: &mut Bank,
        r: usize,
        run: &mut BatchRun<'_, Agent, PursuitGame>,
    ) -> Result<bool, Error> {
        let (n, first) = (self.size[r], self.first[r]);
        let step = run
            .env
            .step(&self.headings[first..first + n])
            .map_err(Error::env)?;
        let obs = step.observation;
        self.steps[r] += 1;
        let done = step.terminated || step.truncated;
        let terminal = step.terminated || (step.truncated && !run.agent.bootstrap_truncated);
        if !done {
            self.guide(r, obs)?;
        }
        for i in 0..n {
            let j = first + i;
            self.features(j, obs, i, true);
            self.pending[j] = None;
            if self.learning[j] {
                let reward = self.zem_reward(j, obs, i);
                let over = self.passed[j];
                self.learning[j] = !over;
                self.pending[j] = Some((reward, terminal || over));
            }
        }
        for i in 0..n {
            let j = first + i;
            if let Some((reward, terminal)) = self.pending[j] {
                let transition = Transition {
                    state: &self.state[j * DIM..(j + 1) * DIM],
                    action: self.action[j],
                    reward,
                    next_state: &self.next_state[j * DIM..(j + 1) * DIM],
                    terminal,
                };
                bank.lanes
                    .learn(bank.first[r] + i, &transition)
                    .map_err(|e| Error::learner(i, e))?;
            }
        }
        self.state[first * DIM..(first + n) * DIM]
            .swap_with_slice(&mut self.next_state[first * DIM..(first + n) * DIM]);
        if !done {
            self.act(bank, r, run.agent)?;
        }
        Ok(done)
    }

    /// The guide's headings for run `r`'s pursuers at `obs`.
    fn guide(&mut self, r: usize, obs: &Observation) -> Result<(), Error> {
        let (n, first) = (self.size[r], self.first[r]);
        self.engagements.clear();
        self.engagements.extend((0..n).map(|i| engagement(obs, i)));
        self.guide[first]
            .headings_and_lines_of_sight(&self.engagements, &mut self.guided[first..first + n])
            .map_err(|(i, source)| Error::Guide { agent: i, source })
    }

    /// The angle feature's reference minus the evader's heading (the line of
    /// sight is the features' own: the Apollonius guide gives none).
    #[inline]
    fn feature_angle(&self, j: usize, obs: &Observation, i: usize) -> f64 {
        let p = &obs.pursuers[i];
        let reference = match self.angle[j] {
            AngleFeature::Heading => p.heading,
            AngleFeature::LineOfSight => {
                let los = obs.evader.position - p.position;
                libm::atan2(los.y, los.x)
            }
        };
        wrap_angle(reference - obs.evader.heading)
    }

    /// Lane `j`'s features at `obs`, into its next state (`next`) or its state.
    #[inline]
    fn features(&mut self, j: usize, obs: &Observation, i: usize, next: bool) {
        let angle = self.feature_angle(j, obs, i);
        let out = if next {
            &mut self.next_state[j * DIM..(j + 1) * DIM]
        } else {
            &mut self.state[j * DIM..(j + 1) * DIM]
        };
        write_state(
            self.scales[j],
            obs.pursuers[i].distance,
            angle,
            &mut self.previous_angle[j],
            out,
        );
    }

    /// Lane `j`'s ZEM-shaping reward at `obs` (as `ZemShaping::reward`).
    #[inline]
    fn zem_reward(&mut self, j: usize, obs: &Observation, i: usize) -> f64 {
        let p = &obs.pursuers[i];
        let (tracked_p, tracked_e) = self.tracked[j];
        let moved_p: Vector2<f64> = p.position - tracked_p;
        let moved_e: Vector2<f64> = obs.evader.position - tracked_e;
        let dt = obs.dt;
        self.tracked[j] = (p.position, obs.evader.position);
        let (vp, ve) = (moved_p / dt, moved_e / dt);
        let zem = zero_effort_miss(p.position - obs.evader.position, vp - ve);
        let (scale, stop_at_pass) = self.shaping[j];
        let reward = self.previous_zem[j].map_or(0.0, |before| scale * (before - zem));
        self.previous_zem[j] = Some(zem);
        let distance = p.distance;
        if stop_at_pass
            && distance > self.previous_distance[j]
            && self.previous_distance[j] < 0.5 * self.start_distance[j]
        {
            self.passed[j] = true;
        }
        self.previous_distance[j] = distance;
        reward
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
            self.headings[j] = wrap_angle(self.guided[j].0 + action.explored);
        }
        Ok(())
    }
}
