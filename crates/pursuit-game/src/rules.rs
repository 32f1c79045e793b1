//! The rules of an episode that scenarios, observations and the game share: the
//! default time step and horizon, the step limit, how a capture is tested, the
//! evader's goal and the start noise. A leaf: it imports no sibling module.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// Default time step (s): the paper's 200 s chase is 200 steps of eq. (1).
pub const DEFAULT_DT: f64 = 1.0;
/// Default horizon (s): section 5.1, "the simulated time was set to 200 s".
pub const DEFAULT_HORIZON: f64 = 200.0;
/// At most this many steps per episode (`horizon / dt`), checked by
/// [`Scenario::check`]: 50,000 times the paper's 200 steps, a few seconds of one
/// episode and 0.8 GB of its recorded trajectory. Beyond it an episode would run for
/// hours and its trajectory would not fit in memory.
///
/// [`Scenario::check`]: crate::Scenario::check
pub const MAX_EPISODE_STEPS: usize = 10_000_000;

/// When a capture is detected (only used when a capture distance is set).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaptureCheck {
    /// The paper's reading (section 2.1): capture when the distance at a step instant
    /// `t_k` is `<= d_c`; the capture time is that instant.
    #[default]
    Sampled,
    /// Capture when the straight-line segment between two step instants comes within
    /// `d_c`; the capture time is the first contact inside the step. The positions
    /// reported are still those at the end of the step.
    Continuous,
}

/// Uniform perturbation of the start state, drawn by
/// [`reset(seed)`](crate::Environment::reset) from
/// `ChaCha8Rng::seed_from_u64(seed)`.
///
/// For each agent in the order evader, pursuer 0, pursuer 1, ..., the draws are
/// `dx`, `dy` in `[-position, position)` and `dheading` in `[-heading, heading)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartNoise {
    /// Half-width of the uniform offset per axis (same unit as positions), `>= 0`.
    #[serde(default)]
    pub position: f64,
    /// Half-width of the uniform heading offset (rad), `>= 0`.
    #[serde(default)]
    pub heading: f64,
}

/// Default goal radius of the duel (same unit as positions).
pub const DEFAULT_GOAL_RADIUS: f64 = 100.0;

fn default_goal_radius() -> f64 {
    DEFAULT_GOAL_RADIUS
}

/// The evader's mission in the two-sided game: reach the disc of `radius` around
/// `position` before the horizon without being captured.
///
/// With a goal, an episode also ends when the evader reaches it: at the first step
/// instant within `radius` ([`CaptureCheck::Sampled`]), or at the first contact of
/// its straight segment with the disc ([`CaptureCheck::Continuous`]). A capture at
/// the same instant or earlier wins: the evader must arrive uncaptured. The game's
/// [`EvaderMetrics::payoff`](crate::EvaderMetrics::payoff) is then the evader's miss
/// from the nearest pursuer, 0 otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Goal {
    /// Centre of the goal disc, written `[x, y]` in TOML.
    pub position: Point2<f64>,
    /// Radius of the disc, `> 0`; default [`DEFAULT_GOAL_RADIUS`].
    #[serde(default = "default_goal_radius")]
    pub radius: f64,
}
