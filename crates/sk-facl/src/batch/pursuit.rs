//! The pursuit game's batch: the teams' guide, features, rewards and learners as
//! structure-of-arrays lanes, one lane per (run, pursuer), with the games
//! themselves stepped as they are.

use super::kernels::{self, Isa, Kernel, Scratch, Seen, Shaping};
use super::{Bank, BatchResult, BatchRun, Each, Player, Runs, drive};
use crate::Error;
use crate::agent::Replan;
use crate::config::Agent;
use crate::features::AngleFeature;
use crate::guide::{Engagements, Guide};
use crate::reward::AnyReward;
use crate::train::{Progress, TrainReport};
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
pub fn train_pursuit_batch(
    runs: &mut [BatchRun<'_, Agent, PursuitGame>],
    progress: impl FnMut(usize, Progress),
) -> BatchResult<TrainReport<EpisodeMetrics>> {
    train_pursuit_batch_with_hook(runs, progress, |_, _| false, |_, _, _, _| Ok(()))
}

/// [`train_pursuit_batch`] with a hook, as [`train_batch_with_hook`](crate::train_batch_with_hook).
///
/// # Errors
/// As [`train_batch`](crate::train_batch).
pub fn train_pursuit_batch_with_hook(
    runs: &mut [BatchRun<'_, Agent, PursuitGame>],
    progress: impl FnMut(usize, Progress),
    due: impl Fn(usize, usize) -> bool,
    after_episode: impl FnMut(usize, usize, &mut Agent, &mut PursuitGame) -> Result<(), Error>,
) -> BatchResult<TrainReport<EpisodeMetrics>> {
    let bank = Bank::new(runs)?;
    Ok(match Lanes::new(runs, bank) {
        Ok(lanes) => drive(lanes, runs, progress, due, after_episode),
        Err(bank) => drive(Each(bank), runs, progress, due, after_episode),
    })
}

/// Per-lane state of the composition (lane `j` is run `run[j]`'s pursuer
/// `j - first[run[j]]`).
pub(super) struct Lanes {
    bank: Bank,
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
    /// The lanes of `runs` beside their learners' `bank`, or the bank back when a
    /// team is not the composition this path knows.
    #[allow(
        clippy::result_large_err,
        reason = "the bank goes back to the general path, once per batch"
    )]
    fn new(runs: &[BatchRun<'_, Agent, PursuitGame>], bank: Bank) -> Result<Self, Bank> {
        let (mut first, mut size, mut run_of) = (Vec::new(), Vec::new(), Vec::new());
        let (mut laws, mut lead, mut line_of_sight, mut scales) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut shaping = Shaping::default();
        for (r, run) in runs.iter().enumerate() {
            let agent = &*run.agent;
            let Guide::Apollonius(law) = agent.guide() else {
                return Err(bank);
            };
            if agent.replan() != Replan::EveryStep || agent.first_agent() != 0 {
                return Err(bank);
            }
            first.push(laws.len());
            size.push(agent.num_agents());
            for a in &agent.agents {
                let AnyReward::Zem(zem) = &a.reward else {
                    return Err(bank);
                };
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
        Ok(Self {
            bank,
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

    /// Run `r`'s actions from its lanes (as `SkFacl::act` in training).
    fn act(&mut self, r: usize, agent: &mut Agent) -> Result<(), Error> {
        let (n, first) = (self.size[r], self.first[r]);
        for i in 0..n {
            let j = first + i;
            let action = self
                .bank
                .lanes
                .act(
                    self.bank.first[r] + i,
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

impl Player<Agent, PursuitGame> for Lanes {
    fn bank(&mut self) -> &mut Bank {
        &mut self.bank
    }

    /// Starts run `r`'s episode from `seed` (as `SkFacl::begin_episode`).
    fn begin(
        &mut self,
        r: usize,
        run: &mut BatchRun<'_, Agent, PursuitGame>,
        seed: u64,
    ) -> Result<(), Error> {
        let n = self.size[r];
        let first = self.first[r];
        let expected = run.env.num_actions();
        let obs = run.env.reset(seed).map_err(Error::env)?;
        run.agent.check_start(obs.num_agents(), expected)?;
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
            self.bank.lanes.start_episode(self.bank.first[r] + i);
        }
        self.act(r, run.agent)
    }

    /// One step of every playing run (as `SkFacl::after_step` in training).
    fn step(&mut self, runs: &mut [BatchRun<'_, Agent, PursuitGame>], at: &mut Runs) {
        let m = self.laws.len();
        for (r, run) in runs.iter_mut().enumerate() {
            let lanes = self.first[r]..self.first[r] + self.size[r];
            if !at.playing(r) {
                for j in lanes {
                    self.guided[j] = false;
                    self.learns[j] = false;
                }
                continue;
            }
            match run.env.step(&self.headings[lanes.clone()]) {
                Ok(step) => {
                    let done = step.terminated || step.truncated;
                    at.ended[r] = done;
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
                    at.fail(r, Error::env(e));
                    for j in lanes {
                        self.guided[j] = false;
                        self.learns[j] = false;
                    }
                }
            }
        }
        let isa = self.isa;
        isa.run(Observe { lanes: self, at });
        for j in 0..m {
            let r = self.run[j];
            if !at.playing(r) {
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
                if let Err(e) = self.bank.lanes.learn(self.bank.first[r] + i, &transition) {
                    at.fail(r, Error::learner(i, e));
                }
            }
        }
        std::mem::swap(&mut self.state, &mut self.next_state);
        for (r, run) in runs.iter_mut().enumerate() {
            if at.playing(r)
                && !at.ended[r]
                && let Err(e) = self.act(r, run.agent)
            {
                at.fail(r, e);
            }
        }
    }

    fn steps(&self, r: usize, _: &Agent) -> usize {
        self.steps[r]
    }
}

/// The arithmetic of a step between the games and the learners: features,
/// rewards, transitions' ends, guide headings.
struct Observe<'a> {
    lanes: &'a mut Lanes,
    at: &'a mut Runs,
}

impl Kernel for Observe<'_> {
    type Output = ();

    #[inline(always)]
    fn run(self) {
        let (l, at) = (self.lanes, self.at);
        let m = l.laws.len();
        kernels::features(
            0..m,
            &l.seen,
            &l.line_of_sight,
            &l.scales,
            &mut l.previous_angle,
            &mut l.scratch,
            &mut l.next_state,
        );
        l.shaping.rewards(0..m, &l.seen, &l.learns, &mut l.reward);
        for j in 0..m {
            l.pending[j] = None;
            if l.learns[j] {
                let over = l.shaping.passed[j];
                l.learning[j] = !over;
                l.pending[j] = Some((l.reward[j], l.terminal[l.run[j]] || over));
            }
        }
        let (run, first) = (&l.run, &l.first);
        kernels::apollonius(
            0..m,
            &l.seen,
            &l.laws,
            &l.lead,
            &l.guided,
            &mut l.scratch,
            &mut l.guide_heading,
            |j, source| {
                let r = run[j];
                if at.errors[r].is_none() {
                    at.fail(
                        r,
                        Error::Guide {
                            agent: j - first[r],
                            source,
                        },
                    );
                }
            },
        );
    }
}
