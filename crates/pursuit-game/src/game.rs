//! The pursuit-evasion game itself: state, eq. (1) stepping, metrics and recording.

use std::fmt;

use nalgebra::{Point2, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::env::{Environment, Step};
use crate::error::Error;
use crate::evader::EvaderBehaviour;
use crate::metrics::{
    EpisodeMetrics, EvaderMetrics, PursuerMetrics, closest_approach, first_contact,
};
use crate::scenario::{CaptureCheck, Goal, PursuerSpeeds, ValidScenario};
use crate::trajectory::{Pose, Trajectory};

/// Wraps an angle into `(-pi, pi]`: the workspace's one angle helper, from the
/// geometry crate (angles in range are returned bit for bit).
pub use skfacl_apollonius::wrap_angle;

/// Position, heading and (true) speed of an agent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AgentState {
    /// Position.
    pub position: Point2<f64>,
    /// Heading (rad, in `(-pi, pi]`): the one flown over the last step, or the start
    /// heading right after a reset.
    pub heading: f64,
    /// Constant true speed.
    pub speed: f64,
}

/// What one pursuer knows: its own state, its true and believed speeds, its belief
/// about the evader's speed, and its distance to the evader.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PursuerObservation {
    /// Position.
    pub position: Point2<f64>,
    /// Heading (rad, in `(-pi, pi]`), as for [`AgentState::heading`].
    pub heading: f64,
    /// The speed the simulation really moves it at (truth; not for the guide law
    /// when modelling error, but handy for analysis).
    pub true_speed: f64,
    /// The speed it believes it has (knowledge: `\hat V_p` of section 4.2).
    pub believed_speed: f64,
    /// The speed it believes the evader has (knowledge: `\hat V_e`).
    pub believed_evader_speed: f64,
    /// True distance to the evader.
    pub distance: f64,
}

/// The observation after a reset or a step: the full state of the game plus each
/// pursuer's knowledge. The paper's pursuers see the evader's position at every step
/// (section 2.1, assumption 1), so there is one shared observation.
///
/// A game keeps one `Observation` and updates it in place; nothing is allocated
/// per step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    /// Step index `k` (0 after a reset).
    pub step: usize,
    /// Time `t_k = k dt` (s).
    pub time: f64,
    /// Time step (s).
    pub dt: f64,
    /// The evader (true state).
    pub evader: AgentState,
    /// One entry per pursuer, in scenario order.
    pub pursuers: Vec<PursuerObservation>,
    /// The evader's goal, if the scenario gives it one (constant over the game).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<Goal>,
    /// Whether the evader is an agent: its heading is then the last action of every
    /// step, after the pursuers' ([`BehaviourSpec::Controlled`](crate::BehaviourSpec::Controlled)).
    #[serde(default)]
    pub evader_controlled: bool,
    /// Set on the observation of the step at which the evader reached its goal
    /// uncaptured (which ends the episode); false otherwise.
    #[serde(default)]
    pub goal_reached: bool,
}

impl Observation {
    /// Number of pursuers.
    pub fn num_pursuers(&self) -> usize {
        self.pursuers.len()
    }

    /// Index and entry of the pursuer nearest to the evader (the first on ties).
    pub fn nearest_pursuer(&self) -> Option<(usize, &PursuerObservation)> {
        self.pursuers
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.distance.total_cmp(&b.1.distance))
    }
}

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
                push_pose(&mut t, &self.observation);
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
            push_pose(t, obs);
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
        let capture_check = self.scenario.capture_check;
        let mut any_capture = false;
        // Earliest capture of the step.
        let mut first_capture = f64::INFINITY;
        // The evader's arrival at its goal during this step, if any; a contact later
        // in the step never happens, one at the same instant or earlier wins.
        let arrival = self.scenario.goal.and_then(|goal| {
            let at_end = ((e1 - goal.position).norm() <= goal.radius).then_some(t1);
            match capture_check {
                CaptureCheck::Sampled => at_end,
                CaptureCheck::Continuous => {
                    first_contact(e0 - goal.position, evader_velocity, dt, goal.radius)
                        .map(|s| (t0 + s).min(t1))
                        .or(at_end)
                }
            }
        });
        // Under the continuous check, the exact miss up to the arrival.
        let mut miss_to_arrival = f64::INFINITY;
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

            // Moving apart (or level) over the step, `dp . dv >= 0`: the segment is
            // closest at its start, `|dp|`, which is the previous sample bit for bit
            // (the same difference) and so not below the running minimum. The
            // division and the square root are only needed when closing.
            if dp.dot(&dv) < 0.0 {
                let (s, d_segment) = closest_approach(dp, dv, dt);
                if d_segment < m.min_distance_exact {
                    m.min_distance_exact = d_segment;
                    // `t0 + dt` may round above `t1 = (k + 1) dt`.
                    m.time_of_min_exact = (t0 + s).min(t1);
                }
            }
            // The end point is part of the segment; taking it from the sampled value
            // too keeps `exact <= sampled` even under rounding.
            if d1 < m.min_distance_exact {
                m.min_distance_exact = d1;
                m.time_of_min_exact = t1;
            }
            if d1 < m.min_distance {
                m.min_distance = d1;
                m.time_of_min = t1;
            }
            if let Some(arrived) = arrival
                && capture_check == CaptureCheck::Continuous
            {
                miss_to_arrival = miss_to_arrival.min(closest_approach(dp, dv, arrived - t0).1);
            }
            if let Some(dc) = capture {
                let contact = match capture_check {
                    CaptureCheck::Sampled => (d1 <= dc).then_some(t1),
                    CaptureCheck::Continuous => first_contact(dp, dv, dt, dc)
                        .map(|s| (t0 + s).min(t1))
                        .or((d1 <= dc).then_some(t1)),
                };
                if let Some(t) = contact.filter(|&t| arrival.is_none_or(|arrived| t <= arrived)) {
                    m.captured_at.get_or_insert(t);
                    any_capture = true;
                    first_capture = first_capture.min(t);
                }
            }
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
            push_pose(t, obs);
        }
        // The evader must arrive uncaptured.
        let at_goal = arrival.is_some() && !any_capture;
        obs.goal_reached = at_goal;
        if let Some(ev) = &mut self.metrics.evader {
            let pursuers = &self.metrics.pursuers;
            let exact_before = ev.min_distance_exact;
            ev.min_distance = pursuers
                .iter()
                .map(|m| m.min_distance)
                .fold(f64::INFINITY, f64::min);
            ev.min_distance_exact = pursuers
                .iter()
                .map(|m| m.min_distance_exact)
                .fold(f64::INFINITY, f64::min);
            if any_capture {
                ev.captured_at = Some(first_capture);
            }
            if at_goal {
                ev.reached_goal_at = arrival;
                ev.payoff = Some(match capture_check {
                    CaptureCheck::Sampled => ev.min_distance,
                    CaptureCheck::Continuous => exact_before.min(miss_to_arrival),
                });
            }
        }
        let terminated = any_capture || at_goal;
        let truncated = !terminated && step >= self.num_steps;
        self.ended = terminated || truncated;
        Ok((terminated, truncated))
    }
}

#[inline]
fn heading_vector(heading: f64) -> Vector2<f64> {
    let (s, c) = libm::sincos(heading);
    Vector2::new(c, s)
}

fn push_pose(t: &mut Trajectory, obs: &Observation) {
    t.times.push(obs.time);
    t.evader.push(Pose {
        position: obs.evader.position,
        heading: obs.evader.heading,
    });
    for (track, p) in t.pursuers.iter_mut().zip(&obs.pursuers) {
        track.push(Pose {
            position: p.position,
            heading: p.heading,
        });
    }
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
mod tests {
    use super::*;
    use crate::evader::BehaviourSpec;
    use crate::scenario::{EvaderSpec, PursuerSpec, Scenario};
    use std::f64::consts::{PI, TAU};

    fn head_on(capture: Option<f64>, check: CaptureCheck) -> Scenario {
        // Pursuer at (100, 0) flying -x at 10, evader at (0, 0) flying +x at 20:
        // closing at 30 per second.
        Scenario {
            dt: 1.0,
            horizon: 10.0,
            capture_distance: capture,
            capture_check: check,
            goal: None,
            delta_v: Default::default(),
            start_noise: None,
            evader: EvaderSpec {
                position: Point2::new(0.0, 0.0),
                heading: 0.0,
                speed: 20.0,
                behaviour: BehaviourSpec::Straight,
            },
            pursuers: vec![PursuerSpec {
                position: Point2::new(100.0, 0.0),
                heading: PI,
                speed: 10.0,
                model_error: None,
            }],
        }
    }

    #[test]
    fn games_can_move_between_threads() {
        fn send_sync<T: Send + Sync>() {}
        send_sync::<PursuitGame>();
        send_sync::<Box<dyn EvaderBehaviour>>();
    }

    #[test]
    fn wrap_angle_is_idempotent_and_in_range() {
        for a in [-10.0, -PI, -3.0, 0.0, 1.0, PI, 3.5, 7.0, 100.0, -PI - 1e-12] {
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert_eq!(wrap_angle(w).to_bits(), w.to_bits());
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-12);
        }
        assert_eq!(wrap_angle(-PI), PI);
    }

    #[test]
    fn evader_turns_are_flown_at_once() {
        // The evader's direction is cached between steps; a new heading must not
        // reuse the old one.
        let mut g = PursuitGame::with_evader_behaviour(
            head_on(None, CaptureCheck::Sampled),
            Box::new(|o: &Observation| if o.step < 2 { 0.0 } else { PI / 2.0 }),
        )
        .unwrap();
        for _ in 0..4 {
            g.step(&[PI]).unwrap();
        }
        // Two steps along +x at 20, then two along +y.
        let e = g.observation().evader.position;
        assert!(
            (e.x - 40.0).abs() < 1e-12 && (e.y - 40.0).abs() < 1e-12,
            "{e:?}"
        );
        g.reset(0).unwrap();
        g.step(&[PI]).unwrap();
        assert_eq!(g.observation().evader.position, Point2::new(20.0, 0.0));
    }

    #[test]
    fn sampled_and_exact_minima_by_hand() {
        let mut g = PursuitGame::new(head_on(None, CaptureCheck::Sampled)).unwrap();
        let actions = [PI];
        let mut last = None;
        for _ in 0..10 {
            let s = g.step(&actions).unwrap();
            last = Some((s.terminated, s.truncated));
        }
        assert_eq!(last, Some((false, true)));
        let m = g.metrics().pursuers[0];
        // Gap 100 - 30 t: 10 at t = 3, 20 at t = 4 (sampled |.|), 0 at t = 10/3.
        assert!((m.min_distance - 10.0).abs() < 1e-9, "{m:?}");
        assert_eq!(m.time_of_min, 3.0);
        assert!(m.min_distance_exact < 1e-9, "{m:?}");
        assert!((m.time_of_min_exact - 10.0 / 3.0).abs() < 1e-9);
        assert_eq!(m.captured_at, None);
        assert!(matches!(
            g.step(&actions),
            Err(Error::EpisodeOver { step: 10, .. })
        ));
    }

    #[test]
    fn capture_terminates_sampled_and_continuous() {
        // Sampled, d_c = 15: distance 40 at t = 2, 10 at t = 3 -> captured at 3.
        let mut g = PursuitGame::new(head_on(Some(15.0), CaptureCheck::Sampled)).unwrap();
        for k in 1..=3 {
            let s = g.step(&[PI]).unwrap();
            assert_eq!((s.terminated, s.truncated), (k == 3, false));
        }
        assert_eq!(g.metrics().pursuers[0].captured_at, Some(3.0));
        assert!(g.step(&[PI]).is_err());
        // Continuous: 100 - 30 t = 15 at t = 17/6.
        let mut g = PursuitGame::new(head_on(Some(15.0), CaptureCheck::Continuous)).unwrap();
        let mut steps = 0;
        while !g.step(&[PI]).unwrap().done() {
            steps += 1;
        }
        assert_eq!(steps, 2);
        let t = g.metrics().pursuers[0].captured_at.unwrap();
        assert!((t - 17.0 / 6.0).abs() < 1e-12, "{t}");
        // A tiny d_c that the samples jump over is still caught continuously.
        let mut g = PursuitGame::new(head_on(Some(1.0), CaptureCheck::Continuous)).unwrap();
        while !g.step(&[PI]).unwrap().done() {}
        assert!(g.metrics().pursuers[0].captured_at.is_some());
        let mut g = PursuitGame::new(head_on(Some(1.0), CaptureCheck::Sampled)).unwrap();
        while !g.step(&[PI]).unwrap().truncated {}
        assert_eq!(g.metrics().first_capture(), None);
    }

    #[test]
    fn bad_actions_are_errors_and_change_nothing() {
        let mut g = PursuitGame::new(Scenario::case1()).unwrap();
        let before = g.observation().clone();
        assert!(matches!(
            g.step(&[0.0]),
            Err(Error::ActionCount {
                expected: 2,
                got: 1
            })
        ));
        assert!(matches!(
            g.step(&[0.0, 0.0, 0.0]),
            Err(Error::ActionCount {
                expected: 2,
                got: 3
            })
        ));
        let err = g.step(&[0.0, f64::NAN]).unwrap_err();
        assert!(
            matches!(err, Error::NonFiniteAction { pursuer: 1, .. }),
            "{err}"
        );
        assert_eq!(
            err.to_string(),
            "action for pursuer 1 = NaN: a heading must be finite"
        );
        assert!(matches!(
            g.step(&[f64::NEG_INFINITY, 0.0]),
            Err(Error::NonFiniteAction { pursuer: 0, .. })
        ));
        assert_eq!(g.observation(), &before);
    }

    #[test]
    fn nan_evader_heading_is_an_error() {
        let mut g = PursuitGame::with_evader_behaviour(
            Scenario::case1(),
            Box::new(|o: &Observation| if o.step == 2 { f64::NAN } else { 0.0 }),
        )
        .unwrap();
        g.step(&[0.0, 0.0]).unwrap();
        g.step(&[0.0, 0.0]).unwrap();
        assert!(matches!(
            g.step(&[0.0, 0.0]),
            Err(Error::NonFiniteEvaderHeading { step: 2, .. })
        ));
    }

    #[test]
    fn observation_carries_knowledge_and_truth() {
        let g = PursuitGame::new(Scenario::case2()).unwrap();
        let o = g.observation();
        assert_eq!(o.num_pursuers(), 2);
        for p in &o.pursuers {
            assert!((p.true_speed - 31.5).abs() < 1e-12);
            assert_eq!(p.believed_speed, 45.0);
            assert_eq!(p.believed_evader_speed, 50.0);
        }
        assert_eq!(o.evader.speed, 50.0);
        assert_eq!(o.evader.heading, 0.25);
        assert_eq!(o.pursuers[1].heading, 3.0);
        // Initial distances: |(3000, -1000)| and |(3700, 3000)|.
        assert!((o.pursuers[0].distance - 10f64.sqrt() * 1000.0).abs() < 1e-9);
        assert!((g.distances()[1] - (3700f64.powi(2) + 9e6).sqrt()).abs() < 1e-9);
        assert_eq!(o.nearest_pursuer().map(|(i, _)| i), Some(0));
    }

    #[test]
    fn recording_follows_the_switch() {
        let mut g = PursuitGame::new(Scenario::case1()).unwrap();
        assert!(g.trajectory().is_none());
        g.step(&[0.0, 1.0]).unwrap();
        g.set_recording(true);
        g.step(&[0.5, 1.0]).unwrap();
        let t = g.trajectory().unwrap();
        assert_eq!(t.times, vec![1.0, 2.0]);
        assert_eq!(t.pursuers[0][1].heading, 0.5);
        g.reset(3).unwrap();
        assert_eq!(g.trajectory().unwrap().times, vec![0.0]);
        let taken = g.take_trajectory().unwrap();
        assert_eq!(taken.len(), 1);
        assert_eq!(g.trajectory().unwrap().len(), 1);
        g.set_recording(false);
        assert!(g.trajectory().is_none());
    }
}
