//! The pursuit-evasion game itself: state, reset, eq. (1) stepping and recording; what
//! a step decides (contacts, captures, arrival) is in `outcome`.

use std::fmt;

use nalgebra::{Point2, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::env::{Environment, Step};
use crate::error::Error;
use crate::evader::EvaderBehaviour;
use crate::metrics::{EpisodeMetrics, EvaderMetrics, PursuerMetrics};
use crate::observation::{AgentState, Observation, PursuerObservation};
use crate::outcome::{Span, StepOutcome, goal_arrival};
use crate::speeds::PursuerSpeeds;
use crate::trajectory::Trajectory;
use crate::valid::ValidScenario;

/// Wraps an angle into `(-pi, pi]`: the workspace's one angle helper, from the
/// geometry crate (angles in range are returned bit for bit).
pub use skfacl_apollonius::wrap_angle;

/// The planar pursuit-evasion game of section 2.1: `n >= 1` pursuers, one evader,
/// constant speeds, headings as actions, eq. (1) stepping.
///
/// Each [`step`](Environment::step) takes one commanded heading per pursuer (rad;
/// any finite value, stored wrapped into `(-pi, pi]`), asks the evader behaviour
/// for its heading from the *same* state at `t_k`, then moves every agent at once:
/// `x(k+1) = x(k) + v dt (cos theta, sin theta)` with `v` the *true* speed. A
/// controlled evader ([`BehaviourSpec::Controlled`](crate::BehaviourSpec::Controlled)) has no behaviour: its heading is
/// one more action, after the pursuers' (PettingZoo's parallel API).
///
/// - A capture (distance `<= capture_distance`, see [`CaptureCheck`]) terminates the
///   episode, and so does the evader reaching its [`Goal`] uncaptured; otherwise the
///   episode runs to the horizon and is truncated there. Stepping after the end is
///   [`Error::EpisodeOver`].
/// - A wrong number of actions is [`Error::ActionCount`]; a NaN or infinite heading
///   is [`Error::NonFiniteAction`] naming the pursuer, or
///   [`Error::NonFiniteEvaderAction`]. A rejected step changes nothing.
/// - [`metrics`](PursuitGame::metrics) tracks sampled and exact minimum distances and
///   capture times; [`set_recording`](PursuitGame::set_recording) records poses.
///
/// ```
/// use skfacl_pursuit_game::{Environment, PursuitGame, Scenario};
///
/// let mut game = PursuitGame::new(Scenario::case2())?;
/// let mut actions = vec![0.0; game.num_actions()];
/// game.reset(7)?;
/// loop {
///     // Pure pursuit: head for the evader's current position.
///     let obs = game.observation();
///     for (a, p) in actions.iter_mut().zip(&obs.pursuers) {
///         let los = obs.evader.position - p.position;
///         *a = los.y.atan2(los.x);
///     }
///     if game.step(&actions)?.done() {
///         break;
///     }
/// }
/// assert_eq!(game.observation().time, 200.0);
/// let m = &game.metrics().pursuers[1];
/// assert!(m.min_distance_exact <= m.min_distance);
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
///
/// [`CaptureCheck`]: crate::CaptureCheck
/// [`Goal`]: crate::Goal
pub struct PursuitGame {
    scenario: ValidScenario,
    num_steps: usize,
    /// `None`: the evader is controlled (its heading is the last action).
    behaviour: Option<Box<dyn EvaderBehaviour>>,
    observation: Observation,
    distances: Vec<f64>,
    metrics: EpisodeMetrics,
    trajectory: Option<Trajectory>,
    ended: bool,
    /// The evader's last heading (its bits) and unit direction: an evader that keeps
    /// its heading costs no `sin_cos` per step.
    evader_direction: Option<(u64, Vector2<f64>)>,
}

impl fmt::Debug for PursuitGame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PursuitGame")
            .field("scenario", &self.scenario)
            .field("num_steps", &self.num_steps)
            .field("observation", &self.observation)
            .field("metrics", &self.metrics)
            .field("recording", &self.trajectory.is_some())
            .field("ended", &self.ended)
            .finish_non_exhaustive()
    }
}

/// Trajectories are pre-sized for a whole episode, but never beyond this many
/// instants up front (longer episodes grow the buffers as usual).
const MAX_PREALLOCATED_INSTANTS: usize = 1 << 16;

impl PursuitGame {
    /// A game for `scenario`, with the evader behaviour built from
    /// `scenario.evader.behaviour`. The game is reset with seed 0, so
    /// [`observation`](PursuitGame::observation) is meaningful at once.
    ///
    /// `scenario` is a [`ValidScenario`], used as it is, or a
    /// [`Scenario`](crate::Scenario), checked here ([`Scenario::check`](crate::Scenario::check)):
    /// either way the scenario is checked exactly once.
    ///
    /// # Errors
    /// The check's error, naming the field.
    pub fn new<S>(scenario: S) -> Result<Self, Error>
    where
        S: TryInto<ValidScenario>,
        Error: From<S::Error>,
    {
        let scenario: ValidScenario = scenario.try_into()?;
        // A controlled evader has no behaviour: `step` takes its heading as the
        // last action.
        let behaviour = scenario.evader.behaviour.build_checked();
        Self::from_valid(scenario, behaviour)
    }

    /// A game with a caller-supplied evader behaviour; `scenario.evader.behaviour` is
    /// ignored (but still checked). `scenario` is taken as by [`PursuitGame::new`].
    /// Reset with seed 0, as for [`PursuitGame::new`].
    ///
    /// If the start drawn for seed 0 is already a capture (possible only with
    /// start noise), the game is returned ended: call `reset` with another seed.
    ///
    /// # Errors
    /// The check's error, naming the field.
    pub fn with_evader_behaviour<S>(
        scenario: S,
        behaviour: Box<dyn EvaderBehaviour>,
    ) -> Result<Self, Error>
    where
        S: TryInto<ValidScenario>,
        Error: From<S::Error>,
    {
        Self::from_valid(scenario.try_into()?, Some(behaviour))
    }

    fn from_valid(
        scenario: ValidScenario,
        behaviour: Option<Box<dyn EvaderBehaviour>>,
    ) -> Result<Self, Error> {
        let speeds = scenario.pursuer_speeds();
        let n = scenario.pursuers.len();
        let num_steps = scenario.num_steps();
        let zero = Point2::origin();
        let mut game = Self {
            observation: Observation {
                step: 0,
                time: 0.0,
                dt: scenario.dt,
                evader: AgentState {
                    position: zero,
                    heading: 0.0,
                    speed: scenario.evader.speed,
                },
                pursuers: speeds
                    .iter()
                    .map(|s| PursuerObservation {
                        position: zero,
                        heading: 0.0,
                        true_speed: s.true_speed,
                        believed_speed: s.believed_speed,
                        believed_evader_speed: s.believed_evader_speed,
                        distance: 0.0,
                    })
                    .collect(),
                goal: scenario.goal,
                evader_controlled: behaviour.is_none(),
                goal_reached: false,
            },
            distances: vec![0.0; n],
            metrics: EpisodeMetrics {
                pursuers: vec![PursuerMetrics::start(0.0); n],
                evader: (behaviour.is_none() || scenario.goal.is_some())
                    .then(|| EvaderMetrics::start(0.0, scenario.goal.is_some())),
            },
            scenario,
            num_steps,
            behaviour,
            trajectory: None,
            ended: false,
            evader_direction: None,
        };
        match game.reset_state(0) {
            Ok(()) | Err(Error::CapturedAtStart { .. } | Error::StartsAtGoal { .. }) => Ok(game),
            Err(e) => Err(e),
        }
    }

    /// The checked scenario the game was built from.
    pub fn scenario(&self) -> &ValidScenario {
        &self.scenario
    }

    /// Resolved true and believed speeds of each pursuer.
    pub fn pursuer_speeds(&self) -> &[PursuerSpeeds] {
        self.scenario.pursuer_speeds()
    }

    /// Number of steps of an episode that runs to the horizon.
    pub fn num_steps(&self) -> usize {
        self.num_steps
    }

    /// The current observation (also returned by `reset` and `step`).
    pub fn observation(&self) -> &Observation {
        &self.observation
    }

    /// Current per-pursuer distances to the evader.
    pub fn distances(&self) -> &[f64] {
        &self.distances
    }

    /// Metrics of the current episode so far.
    pub fn metrics(&self) -> &EpisodeMetrics {
        &self.metrics
    }

    /// Whether the evader is an agent whose heading is the last action of each step.
    pub fn evader_controlled(&self) -> bool {
        self.behaviour.is_none()
    }

    /// Whether the current episode has ended (a further `step` is an error).
    pub fn is_done(&self) -> bool {
        self.ended
    }

    /// Switches trajectory recording on or off. Switching it on mid-episode starts
    /// the record at the current instant; every reset restarts it at `t = 0`.
    /// Switching it off drops the record. Returns the previous setting.
    pub fn set_recording(&mut self, on: bool) -> bool {
        let was = self.trajectory.is_some();
        match (on, was) {
            (true, false) => {
                let instants = (self.num_steps.saturating_add(1)).min(MAX_PREALLOCATED_INSTANTS);
                let mut t = Trajectory::with_capacity(self.observation.pursuers.len(), instants);
                t.push_observation(&self.observation);
                self.trajectory = Some(t);
            }
            (false, true) => self.trajectory = None,
            _ => {}
        }
        was
    }

    /// The recorded trajectory, if recording is on.
    pub fn trajectory(&self) -> Option<&Trajectory> {
        self.trajectory.as_ref()
    }

    /// Takes the recorded trajectory out of the game (recording stays on and restarts
    /// empty from the current instant).
    pub fn take_trajectory(&mut self) -> Option<Trajectory> {
        let taken = self.trajectory.take();
        if taken.is_some() {
            self.set_recording(true);
        }
        taken
    }

    fn reset_state(&mut self, seed: u64) -> Result<(), Error> {
        let scenario = &self.scenario;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // Always drawing three numbers per agent keeps the stream layout fixed.
        let mut perturb = |position: Point2<f64>, heading: f64| match scenario.start_noise {
            Some(noise) => {
                let mut u = || 2.0 * rng.random::<f64>() - 1.0;
                let (dx, dy, dh) = (u(), u(), u());
                (
                    position + Vector2::new(dx, dy) * noise.position,
                    heading + dh * noise.heading,
                )
            }
            None => (position, heading),
        };
        let obs = &mut self.observation;
        obs.step = 0;
        obs.time = 0.0;
        obs.goal_reached = false;
        let (e, eh) = perturb(scenario.evader.position, scenario.evader.heading);
        obs.evader.position = e;
        obs.evader.heading = wrap_angle(eh);
        let mut captured = None;
        for (i, (spec, p)) in scenario.pursuers.iter().zip(&mut obs.pursuers).enumerate() {
            let (position, heading) = perturb(spec.position, spec.heading);
            p.position = position;
            p.heading = wrap_angle(heading);
            p.distance = (position - e).norm();
            self.distances[i] = p.distance;
            self.metrics.pursuers[i] = PursuerMetrics::start(p.distance);
            if let Some(dc) = scenario.capture_distance
                && p.distance <= dc
            {
                self.metrics.pursuers[i].captured_at = Some(0.0);
                captured.get_or_insert(Error::CapturedAtStart {
                    pursuer: i,
                    distance: p.distance,
                    capture_distance: dc,
                });
            }
        }
        if let Some(t) = &mut self.trajectory {
            t.clear();
            t.push_observation(obs);
        }
        if let Some(ev) = &mut self.metrics.evader {
            *ev = EvaderMetrics::start(
                self.metrics
                    .pursuers
                    .iter()
                    .map(|m| m.min_distance)
                    .fold(f64::INFINITY, f64::min),
                scenario.goal.is_some(),
            );
            ev.captured_at = captured.as_ref().map(|_| 0.0);
        }
        if let Some(goal) = &scenario.goal {
            let distance = (e - goal.position).norm();
            if distance <= goal.radius {
                captured.get_or_insert(Error::StartsAtGoal {
                    distance,
                    radius: goal.radius,
                });
            }
        }
        if let Some(behaviour) = &mut self.behaviour {
            let mut behaviour_rng = ChaCha8Rng::seed_from_u64(seed);
            behaviour_rng.set_stream(1);
            behaviour.reset(obs, &mut behaviour_rng);
        }
        self.ended = captured.is_some();
        captured.map_or(Ok(()), Err)
    }

    fn advance(&mut self, actions: &[f64]) -> Result<(bool, bool), Error> {
        let obs = &self.observation;
        if self.ended {
            return Err(Error::EpisodeOver {
                step: obs.step,
                time: obs.time,
            });
        }
        let n = obs.pursuers.len();
        let expected = n + usize::from(self.behaviour.is_none());
        if actions.len() != expected {
            return Err(Error::ActionCount {
                expected,
                got: actions.len(),
            });
        }
        let (actions, evader_action) = actions.split_at(n);
        if let Some((pursuer, &value)) = actions.iter().enumerate().find(|(_, a)| !a.is_finite()) {
            return Err(Error::NonFiniteAction { pursuer, value });
        }
        let evader_heading = match (&mut self.behaviour, evader_action) {
            (Some(behaviour), _) => behaviour.heading(obs),
            (None, &[value]) if value.is_finite() => value,
            (None, other) => {
                return Err(Error::NonFiniteEvaderAction {
                    value: other.first().copied().unwrap_or(f64::NAN),
                });
            }
        };
        if !evader_heading.is_finite() {
            return Err(Error::NonFiniteEvaderHeading {
                step: obs.step,
                value: evader_heading,
            });
        }

        let obs = &mut self.observation;
        let dt = obs.dt;
        let t0 = obs.time;
        let step = obs.step + 1;
        let t1 = step as f64 * dt;
        let evader_heading = wrap_angle(evader_heading);
        let direction = match self.evader_direction {
            Some((bits, direction)) if bits == evader_heading.to_bits() => direction,
            _ => {
                let direction = heading_vector(evader_heading);
                self.evader_direction = Some((evader_heading.to_bits(), direction));
                direction
            }
        };
        let evader_velocity = direction * obs.evader.speed;
        let e0 = obs.evader.position;
        let e1 = e0 + evader_velocity * dt;
        let capture = self.scenario.capture_distance;
        let span = Span { t0, t1, dt };
        let capture_check = self.scenario.capture_check;
        let arrival = self
            .scenario
            .goal
            .and_then(|goal| goal_arrival(&goal, capture_check, e0, e1, evader_velocity, span));
        let mut outcome = StepOutcome::new(capture_check, span, arrival);
        for (((p, &action), distance), m) in obs
            .pursuers
            .iter_mut()
            .zip(actions)
            .zip(&mut self.distances)
            .zip(&mut self.metrics.pursuers)
        {
            let heading = wrap_angle(action);
            let velocity = heading_vector(heading) * p.true_speed;
            let dp = p.position - e0;
            let dv = velocity - evader_velocity;
            let p1 = p.position + velocity * dt;
            let d1 = (p1 - e1).norm();
            outcome.pursuer(m, dp, dv, d1, capture);
            p.position = p1;
            p.heading = heading;
            p.distance = d1;
            *distance = d1;
        }
        obs.evader.position = e1;
        obs.evader.heading = evader_heading;
        obs.step = step;
        obs.time = t1;
        if let Some(t) = &mut self.trajectory {
            t.push_observation(obs);
        }
        obs.goal_reached = outcome.at_goal();
        if let Some(ev) = &mut self.metrics.evader {
            outcome.settle(ev, &self.metrics.pursuers);
        }
        let terminated = outcome.terminated();
        let truncated = !terminated && step >= self.num_steps;
        self.ended = terminated || truncated;
        Ok((terminated, truncated))
    }
}

#[inline]
fn heading_vector(heading: f64) -> Vector2<f64> {
    let (s, c) = skfacl_lanes::sin_cos(heading);
    Vector2::new(c, s)
}

impl Environment for PursuitGame {
    type Observation = Observation;
    type Metrics = EpisodeMetrics;
    type Error = Error;

    fn num_actions(&self) -> usize {
        self.observation.pursuers.len() + usize::from(self.behaviour.is_none())
    }

    /// Starts an episode. With [`Scenario::start_noise`](crate::Scenario::start_noise) set, start positions and
    /// headings are drawn from `ChaCha8Rng::seed_from_u64(seed)`; without it (and
    /// with a deterministic evader behaviour) the episode does not depend on the
    /// seed. Fails with [`Error::CapturedAtStart`] (and leaves the game ended) when a
    /// perturbed start is already within the capture distance.
    fn reset(&mut self, seed: u64) -> Result<&Observation, Error> {
        self.reset_state(seed)?;
        Ok(&self.observation)
    }

    fn step(&mut self, actions: &[f64]) -> Result<Step<'_, Observation>, Error> {
        let (terminated, truncated) = self.advance(actions)?;
        Ok(Step {
            observation: &self.observation,
            terminated,
            truncated,
        })
    }

    fn metrics(&self) -> &EpisodeMetrics {
        &self.metrics
    }

    fn set_recording(&mut self, on: bool) -> bool {
        PursuitGame::set_recording(self, on)
    }
}

#[cfg(test)]
#[allow(
    clippy::disallowed_methods,
    reason = "tests compute expected values with std's math"
)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests;
