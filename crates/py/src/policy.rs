//! [`PolicyActor`]: a saved team policy acting on observation vectors, as the
//! agent it was trained as would act in the same states.

use crate::env::{ActionMode, OBS_DIM};
use crate::error::Error;
use crate::options::NamedScenario;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::Value;
use sk_facl::{
    AnyLearner, FeatureMap, Features, Guide, Method, Mode, Replan, TeamPolicy, engagement,
    evaluate_with_trajectory,
};
use skfacl_apollonius::GuideLaw;
use skfacl_facl::Learner;
use skfacl_pursuit_game::{
    AgentState, Observation, Point2, PursuerObservation, PursuitGame, wrap_angle,
};
use std::path::{Path, PathBuf};

/// One pursuer's memory in one environment of a batch.
#[derive(Debug, Clone)]
struct Slot {
    features: Features,
    state: Vec<f64>,
    guide_heading: f64,
}

/// A saved team policy (`skfacl train --save`) that maps observation vectors to
/// headings and actions.
///
/// Each pursuer steers as the trained agent does in greedy evaluation: the guide
/// law's heading (replanned as configured) plus its learner's greedy correction,
/// from the paper's features of the observation. The features remember the
/// previous step's angle, so the actor keeps one memory per pursuer and per row of
/// a batch; an observation at time 0 starts a new episode for its row.
#[derive(Debug, Clone)]
pub struct PolicyActor {
    policy: TeamPolicy,
    path: PathBuf,
    guide: Guide,
    replan: Replan,
    learners: Vec<AnyLearner>,
    template: Features,
    slots: Vec<Slot>,
    scratch: Observation,
    rng: ChaCha8Rng,
}

impl PolicyActor {
    /// Reads a team policy file.
    ///
    /// # Errors
    /// [`Error::Option`] naming `path` for a file that is not a valid team policy.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let policy = TeamPolicy::load(path).map_err(|e| Error::option("path", e.to_string()))?;
        Self::new(policy, path)
    }

    /// An actor for `policy`; `path` names it in errors.
    ///
    /// # Errors
    /// [`Error::Option`] naming `path` for learners that do not fit the paper's grid.
    pub fn new(policy: TeamPolicy, path: &Path) -> Result<Self, Error> {
        let n = policy.pursuers.len();
        let template = policy
            .config
            .features
            .check()
            .map_err(|e| Error::option("path", e.to_string()))?;
        let agent = policy
            .clone()
            .into_agent(n, 0, path)
            .map_err(|e| Error::option("path", e.to_string()))?;
        let learners = (0..n).filter_map(|i| agent.learner(i).cloned()).collect();
        let zero = Point2::origin();
        let pursuer = PursuerObservation {
            position: zero,
            heading: 0.0,
            true_speed: 0.0,
            believed_speed: 0.0,
            believed_evader_speed: 0.0,
            distance: 0.0,
        };
        Ok(Self {
            guide: *agent.guide(),
            replan: policy.config.replan,
            policy,
            path: path.to_owned(),
            learners,
            template,
            slots: Vec::new(),
            scratch: Observation {
                step: 0,
                time: 0.0,
                dt: 0.0,
                evader: AgentState {
                    position: zero,
                    heading: 0.0,
                    speed: 0.0,
                },
                pursuers: vec![pursuer; n],
                goal: None,
                evader_controlled: false,
                goal_reached: false,
            },
            rng: ChaCha8Rng::seed_from_u64(0),
        })
    }

    /// The policy as read.
    pub fn policy(&self) -> &TeamPolicy {
        &self.policy
    }

    /// The method it was trained as.
    pub fn method(&self) -> Method {
        self.policy.method
    }

    /// Number of pursuers it steers.
    pub fn num_pursuers(&self) -> usize {
        self.learners.len()
    }

    /// Forgets every row's memory (the next observations start episodes).
    pub fn reset(&mut self) {
        self.slots.clear();
    }

    /// The headings of every pursuer of every row of `obs` (`rows x num_pursuers x
    /// OBS_DIM`, row-major) into `out` (`rows x num_pursuers`).
    ///
    /// # Errors
    /// [`Error::Option`] naming `obs` for a length that is not a whole number of
    /// rows; a failing guide law or learner.
    pub fn headings(&mut self, obs: &[f64], out: &mut Vec<f64>) -> Result<(), Error> {
        let n = self.num_pursuers();
        let row_len = n * OBS_DIM;
        if obs.is_empty() || !obs.len().is_multiple_of(row_len) {
            return Err(Error::option(
                "obs",
                format!(
                    "{} values are not whole rows of {n} pursuers x {OBS_DIM} fields",
                    obs.len()
                ),
            ));
        }
        let rows = obs.len() / row_len;
        if self.slots.len() != rows * n {
            let slot = Slot {
                features: self.template,
                state: vec![0.0; self.template.dim()],
                guide_heading: 0.0,
            };
            self.slots = vec![slot; rows * n];
        }
        out.clear();
        for (b, row) in obs.chunks_exact(row_len).enumerate() {
            self.fill_scratch(row);
            let obs = &self.scratch;
            let start = obs.time == 0.0;
            let step = if obs.dt > 0.0 {
                (obs.time / obs.dt).round() as usize
            } else {
                0
            };
            let due = match self.replan {
                Replan::EveryStep => true,
                Replan::Every(k) => step.is_multiple_of(k.max(1)),
                Replan::OncePerEpisode => step == 0,
            };
            for (i, learner) in self.learners.iter_mut().enumerate() {
                let slot = &mut self.slots[b * n + i];
                let mut line_of_sight = None;
                if due || start {
                    let (heading, los) = self
                        .guide
                        .heading_and_line_of_sight(&engagement(obs, i))
                        .map_err(|source| {
                            Error::engine(sk_facl::Error::Guide { agent: i, source })
                        })?;
                    slot.guide_heading = heading;
                    line_of_sight = los;
                }
                if start {
                    slot.features.reset(obs, i);
                }
                slot.features
                    .features_with_line_of_sight(obs, i, line_of_sight, &mut slot.state);
                let action = learner.act(&slot.state, &mut self.rng).map_err(|e| {
                    Error::engine(sk_facl::Error::Learner {
                        agent: i,
                        source: sk_facl::LearnerError::new(e),
                    })
                })?;
                out.push(wrap_angle(slot.guide_heading + action.greedy));
            }
        }
        Ok(())
    }

    /// As [`PolicyActor::headings`], as normalised actions of `mode` (for an
    /// environment whose guide heading is in the observation).
    ///
    /// # Errors
    /// As [`PolicyActor::headings`].
    pub fn actions(
        &mut self,
        obs: &[f64],
        mode: ActionMode,
        out: &mut Vec<f64>,
    ) -> Result<(), Error> {
        self.headings(obs, out)?;
        for (a, row) in out.iter_mut().zip(obs.chunks_exact(OBS_DIM)) {
            *a = mode.action(*a, row[9]);
        }
        Ok(())
    }

    /// The greedy episode of `skfacl simulate --policy FILE --seed SEED --json` on
    /// `scenario`: the same object.
    ///
    /// # Errors
    /// A scenario with another number of pursuers ([`Error::Option`] naming
    /// `preset`), or a failure of the episode.
    pub fn simulate(&self, scenario: &NamedScenario, seed: u64) -> Result<Value, Error> {
        let pursuers = scenario.scenario.pursuers.len();
        let mut agent = self
            .policy
            .clone()
            .into_agent(pursuers, seed, &self.path)
            .map_err(|e| Error::option("preset", e.to_string()))?;
        let mut game = PursuitGame::new(scenario.scenario.clone())?;
        let (metrics, _) = evaluate_with_trajectory(&mut agent, &mut game, seed, Mode::Greedy)?;
        Ok(skfacl::report::simulate_json(
            &scenario.name,
            self.policy.method,
            &self.policy.guide,
            &metrics,
        ))
    }

    fn fill_scratch(&mut self, row: &[f64]) {
        let o = &mut self.scratch;
        let first = &row[..OBS_DIM];
        o.time = first[10];
        o.dt = first[11];
        o.step = if o.dt > 0.0 {
            (o.time / o.dt).round() as usize
        } else {
            0
        };
        o.evader.position = Point2::new(first[3], first[4]);
        o.evader.heading = first[5];
        o.evader.speed = first[8];
        for (p, f) in o.pursuers.iter_mut().zip(row.chunks_exact(OBS_DIM)) {
            p.position = Point2::new(f[0], f[1]);
            p.heading = f[2];
            p.distance = f[6];
            p.true_speed = f[7];
            p.believed_speed = f[7];
            p.believed_evader_speed = f[8];
        }
    }
}
