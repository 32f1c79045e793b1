//! [`PolicyActor`]: a saved team policy acting on observation vectors, as the
//! agent it was trained as would act in the same states.

use crate::error::Error;
use crate::modes::ActionMode;
use crate::observation::OBS_DIM;
use crate::options::NamedScenario;
use serde_json::Value;
use sk_facl::{Agent, Method, Mode, TeamPolicy, evaluate_with_trajectory};
use skfacl_pursuit_game::{AgentState, Observation, Point2, PursuerObservation, PursuitGame, Step};
use std::path::{Path, PathBuf};

/// The trained agent of one row of a batch, and whether it has begun an episode.
#[derive(Debug, Clone)]
struct Row {
    agent: Agent,
    started: bool,
}

/// A saved team policy (`skfacl train --save`) that maps observation vectors to
/// headings and actions.
///
/// Each row of a batch is played by its own copy of the trained agent, stepped in
/// greedy mode as evaluation steps it (`SkFacl::begin_episode`, then
/// `SkFacl::after_step` for every later observation): the guide law's heading
/// (replanned as configured) plus its learner's greedy correction, from the
/// paper's features of the observation. The features remember the previous step's
/// angle, so each row keeps its memory; an observation at time 0, or the first one a
/// row sees, starts a new episode for that row.
#[derive(Debug, Clone)]
pub struct PolicyActor {
    policy: TeamPolicy,
    path: PathBuf,
    agent: Agent,
    rows: Vec<Row>,
    scratch: Observation,
}

impl PolicyActor {
    /// Reads a team policy file.
    ///
    /// # Errors
    /// [`Error::Option`] naming `path` for a file that is not a valid team policy.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let policy = TeamPolicy::load(path)
            .map_err(|e| Error::option("path", sk_facl::Report(&e).to_string()))?;
        Self::new(policy, path)
    }

    /// An actor for `policy`; `path` names it in errors.
    ///
    /// # Errors
    /// [`Error::Option`] naming `path` for learners that do not fit the paper's grid.
    pub fn new(policy: TeamPolicy, path: &Path) -> Result<Self, Error> {
        let n = policy.pursuers.len();
        let agent = policy
            .clone()
            .into_agent(n, 0, path)
            .map_err(|e| Error::option("path", sk_facl::Report(&e).to_string()))?;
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
            policy,
            path: path.to_owned(),
            agent,
            rows: Vec::new(),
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
        self.agent.num_agents()
    }

    /// Forgets every row's memory (the next observations start episodes).
    pub fn reset(&mut self) {
        self.rows.clear();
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
        if self.rows.len() != rows {
            let row = Row {
                agent: self.agent.clone(),
                started: false,
            };
            self.rows = vec![row; rows];
        }
        out.clear();
        for (row, values) in self.rows.iter_mut().zip(obs.chunks_exact(row_len)) {
            fill_observation(&mut self.scratch, values);
            if !row.started || self.scratch.time == 0.0 {
                row.agent.begin_episode(&self.scratch, 0, Mode::Greedy)
            } else {
                let step = Step {
                    observation: &self.scratch,
                    terminated: false,
                    truncated: false,
                };
                row.agent.after_step(&step, Mode::Greedy)
            }
            .map_err(Error::engine)?;
            row.started = true;
            out.extend_from_slice(row.agent.headings());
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
}

/// The observation of one row of values (`num_pursuers x OBS_DIM`) into `o`: what
/// the trained agent reads of it.
fn fill_observation(o: &mut Observation, row: &[f64]) {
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
