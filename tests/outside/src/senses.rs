//! What a tug's learner sees ([`RangeBearing`]) and how it is rewarded
//! ([`Closing`]).

use crate::harbour::{CAPTURE, Sight};
use skfacl::game::wrap_angle;
use skfacl::sk::{FeatureMap, Reward};
use std::f64::consts::PI;

/// `[range / 15 - 1, bearing of the buoy off the tug's heading / pi, the buoy's
/// heading off the line of sight / pi]`, each about in `[-1, 1]`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RangeBearing;

impl FeatureMap<Sight> for RangeBearing {
    fn dim(&self) -> usize {
        3
    }

    fn reset(&mut self, _obs: &Sight, _tug: usize) {}

    fn features(&mut self, obs: &Sight, tug: usize, out: &mut [f64]) {
        let d = obs.buoy - obs.tugs[tug];
        let line_of_sight = d.y.atan2(d.x);
        out.copy_from_slice(&[
            obs.distances[tug] / 15.0 - 1.0,
            wrap_angle(line_of_sight - obs.headings[tug]) / PI,
            wrap_angle(obs.buoy_heading - line_of_sight) / PI,
        ]);
    }
}

/// Metres closed in the step, and 10 for the catch.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Closing {
    last: f64,
}

impl Reward<Sight> for Closing {
    fn start_episode(&mut self, obs: &Sight, tug: usize) {
        self.last = obs.distances[tug];
    }

    fn reward(&mut self, obs: &Sight, tug: usize, done: bool) -> f64 {
        let now = obs.distances[tug];
        let closed = self.last - now;
        self.last = now;
        if done && now < CAPTURE {
            closed + 10.0
        } else {
            closed
        }
    }
}
