//! Optional trajectory recording.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::observation::Observation;

/// Position and heading of one agent at one step instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position.
    pub position: Point2<f64>,
    /// Heading (rad, in `(-pi, pi]`): the one flown over the step that ended at this
    /// instant, or the start heading at `t = 0`.
    pub heading: f64,
}

/// Poses of every agent at every step instant of an episode, `t_0 = 0` included.
///
/// Recorded only when switched on with
/// [`PursuitGame::set_recording`](crate::PursuitGame::set_recording); with recording
/// off the game does no extra work.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Trajectory {
    /// Step instants `t_k = k dt` (s).
    pub times: Vec<f64>,
    /// Evader pose at each instant.
    pub evader: Vec<Pose>,
    /// `pursuers[i][k]`: pose of pursuer `i` at instant `k`.
    pub pursuers: Vec<Vec<Pose>>,
}

impl Trajectory {
    pub(crate) fn with_capacity(num_pursuers: usize, instants: usize) -> Self {
        Self {
            times: Vec::with_capacity(instants),
            evader: Vec::with_capacity(instants),
            pursuers: (0..num_pursuers)
                .map(|_| Vec::with_capacity(instants))
                .collect(),
        }
    }

    pub(crate) fn clear(&mut self) {
        self.times.clear();
        self.evader.clear();
        for p in &mut self.pursuers {
            p.clear();
        }
    }

    /// Appends the poses of `obs`, at its instant.
    pub(crate) fn push_observation(&mut self, obs: &Observation) {
        self.times.push(obs.time);
        self.evader.push(Pose {
            position: obs.evader.position,
            heading: obs.evader.heading,
        });
        for (track, p) in self.pursuers.iter_mut().zip(&obs.pursuers) {
            track.push(Pose {
                position: p.position,
                heading: p.heading,
            });
        }
    }

    /// Number of recorded instants.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether nothing is recorded.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Start times of the steps during which the evader flew a heading different from
    /// the one before (its start heading, for the first step): its turns.
    pub fn evader_turn_times(&self) -> Vec<f64> {
        self.evader
            .windows(2)
            .zip(&self.times)
            .filter(|(pair, _)| pair[0].heading.to_bits() != pair[1].heading.to_bits())
            .map(|(_, &t)| t)
            .collect()
    }
}
