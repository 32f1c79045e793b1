//! The environment: two tugs (the agents) chase a buoy that drifts on a slow circle.

use skfacl::apollonius::Engagement;
use skfacl::game::{Environment, Misses, Point2, Step, Vector2};
use skfacl::sk::Engagements;

/// Number of tugs, one agent each.
pub const TUGS: usize = 2;
/// Time step (s).
pub const DT: f64 = 1.0;
/// Speed of a tug (m/s).
pub const TUG_SPEED: f64 = 1.5;
/// Speed of the buoy (m/s).
pub const BUOY_SPEED: f64 = 1.0;
/// How fast the buoy's heading turns (rad/s): a circle, so straight-line lead is
/// wrong.
pub const BUOY_TURN: f64 = 0.03;
/// A tug this close (m) has caught the buoy.
pub const CAPTURE: f64 = 2.0;
/// Steps per episode at most.
pub const HORIZON: usize = 40;

/// Why a reset or step was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HarbourError {
    /// Not one heading per tug.
    #[error("expected {expected} headings, got {got}")]
    ActionCount {
        /// Tugs.
        expected: usize,
        /// Headings given.
        got: usize,
    },
    /// A heading is NaN or infinite.
    #[error("tug {tug}: heading {value} is not finite")]
    Heading {
        /// The tug.
        tug: usize,
        /// Its heading.
        value: f64,
    },
    /// A step after the end of the episode.
    #[error("the episode has ended; reset first")]
    Ended,
    /// The harbour closed (see [`Harbour::with_storm_at`]).
    #[error("a storm closed the harbour at step {step}")]
    Storm {
        /// The step refused.
        step: usize,
    },
}

/// What every tug sees: all poses, and each tug's distance to the buoy.
#[derive(Debug, Clone)]
pub struct Sight {
    /// Tug positions (m).
    pub tugs: [Point2<f64>; TUGS],
    /// Tug headings (rad).
    pub headings: [f64; TUGS],
    /// Buoy position (m).
    pub buoy: Point2<f64>,
    /// Buoy heading (rad).
    pub buoy_heading: f64,
    /// Each tug's distance to the buoy (m).
    pub distances: [f64; TUGS],
    /// Steps taken in the episode.
    pub step: usize,
}

impl Sight {
    fn new() -> Self {
        Self {
            tugs: [Point2::origin(); TUGS],
            headings: [0.0; TUGS],
            buoy: Point2::origin(),
            buoy_heading: 0.0,
            distances: [0.0; TUGS],
            step: 0,
        }
    }

    fn measure(&mut self) {
        for (distance, tug) in self.distances.iter_mut().zip(&self.tugs) {
            *distance = (self.buoy - tug).norm();
        }
    }
}

impl Engagements for Sight {
    fn num_agents(&self) -> usize {
        TUGS
    }

    fn engagement(&self, agent: usize) -> Engagement {
        Engagement {
            pursuer: self.tugs[agent],
            pursuer_heading: self.headings[agent],
            evader: self.buoy,
            evader_heading: self.buoy_heading,
            pursuer_speed: TUG_SPEED,
            evader_speed: BUOY_SPEED,
            dt: DT,
        }
    }
}

/// Each tug's closest approach in the episode so far.
#[derive(Debug, Clone, PartialEq)]
pub struct Closest {
    /// One distance per tug (m).
    pub distances: [f64; TUGS],
}

impl Misses for Closest {
    fn num_agents(&self) -> usize {
        TUGS
    }

    fn miss(&self, agent: usize) -> Option<f64> {
        self.distances.get(agent).copied()
    }
}

/// The harbour: tugs start west of the buoy, one north and one south; the seed
/// shifts the buoy's start a little.
#[derive(Debug, Clone)]
pub struct Harbour {
    sight: Sight,
    closest: Closest,
    ended: bool,
    storm_at: Option<usize>,
}

impl Default for Harbour {
    fn default() -> Self {
        Self::new()
    }
}

impl Harbour {
    /// A harbour before its first reset.
    pub fn new() -> Self {
        Self {
            sight: Sight::new(),
            closest: Closest {
                distances: [f64::INFINITY; TUGS],
            },
            ended: true,
            storm_at: None,
        }
    }

    /// A harbour whose every episode is cut by [`HarbourError::Storm`] at step `step`.
    pub fn with_storm_at(mut self, step: usize) -> Self {
        self.storm_at = Some(step);
        self
    }
}

impl Harbour {
    /// Moves the buoy one step on its circle and updates the distances.
    fn drift(&mut self) {
        let sight = &mut self.sight;
        sight.buoy +=
            Vector2::new(sight.buoy_heading.cos(), sight.buoy_heading.sin()) * BUOY_SPEED * DT;
        sight.buoy_heading += BUOY_TURN * DT;
        sight.step += 1;
        sight.measure();
        for (closest, &now) in self.closest.distances.iter_mut().zip(&sight.distances) {
            *closest = closest.min(now);
        }
    }

    /// The step's outcome: a catch ends the episode, else the horizon cuts it.
    fn finish(&mut self) -> Step<'_, Sight> {
        let caught = self.sight.distances.iter().any(|&d| d < CAPTURE);
        let out_of_time = !caught && self.sight.step >= HORIZON;
        self.ended = caught || out_of_time;
        Step {
            observation: &self.sight,
            terminated: caught,
            truncated: out_of_time,
        }
    }
}

impl Environment for Harbour {
    type Observation = Sight;
    type Metrics = Closest;
    type Error = HarbourError;

    fn num_actions(&self) -> usize {
        TUGS
    }

    fn reset(&mut self, seed: u64) -> Result<&Sight, HarbourError> {
        let shift = (seed % 5) as f64 - 2.0;
        self.sight.tugs = [Point2::new(0.0, -10.0), Point2::new(0.0, 10.0)];
        self.sight.headings = [0.0; TUGS];
        self.sight.buoy = Point2::new(25.0, shift);
        self.sight.buoy_heading = std::f64::consts::FRAC_PI_2;
        self.sight.step = 0;
        self.sight.measure();
        self.closest.distances = self.sight.distances;
        self.ended = false;
        Ok(&self.sight)
    }

    fn step(&mut self, actions: &[f64]) -> Result<Step<'_, Sight>, HarbourError> {
        if self.ended {
            return Err(HarbourError::Ended);
        }
        if actions.len() != TUGS {
            return Err(HarbourError::ActionCount {
                expected: TUGS,
                got: actions.len(),
            });
        }
        if let Some((tug, &value)) = actions.iter().enumerate().find(|(_, a)| !a.is_finite()) {
            return Err(HarbourError::Heading { tug, value });
        }
        if self.storm_at == Some(self.sight.step) {
            return Err(HarbourError::Storm {
                step: self.sight.step,
            });
        }
        for ((tug, heading), &action) in self
            .sight
            .tugs
            .iter_mut()
            .zip(&mut self.sight.headings)
            .zip(actions)
        {
            *tug += Vector2::new(action.cos(), action.sin()) * TUG_SPEED * DT;
            *heading = action;
        }
        self.drift();
        Ok(self.finish())
    }

    fn metrics(&self) -> &Closest {
        &self.closest
    }
}
