//! Per-pursuer episode metrics: sampled and exact minimum distances, capture times.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Closest approach of two agents that both move in straight lines for `dt`.
///
/// With relative position `dp = P - E` at the start of the step and relative
/// velocity `dv = v_P - v_E`, the distance at time `s` into the step is
/// `|dp + s dv|`; its minimum over `s in [0, dt]` is at
/// `s* = clamp(-dp.dv / |dv|^2, 0, dt)` (`s* = 0` when `dv = 0`). Returns
/// `(s*, |dp + s* dv|)`.
///
/// ```
/// use nalgebra::Vector2;
/// use skfacl_pursuit_game::closest_approach;
///
/// // Head-on, 10 apart, closing at 4 per second: they meet after 2.5 s.
/// let (s, d) = closest_approach(Vector2::new(10.0, 0.0), Vector2::new(-4.0, 0.0), 5.0);
/// assert_eq!((s, d), (2.5, 0.0));
/// ```
#[inline]
pub fn closest_approach(dp: Vector2<f64>, dv: Vector2<f64>, dt: f64) -> (f64, f64) {
    let speed2 = dv.norm_squared();
    let s = if speed2 > 0.0 {
        (-dp.dot(&dv) / speed2).clamp(0.0, dt)
    } else {
        0.0
    };
    (s, (dp + dv * s).norm())
}

/// First time `s in [0, dt]` at which `|dp + s dv| <= radius`, if any (the smaller
/// root of `|dv|^2 s^2 + 2 dp.dv s + |dp|^2 - radius^2 = 0`, or 0 when already
/// within `radius`).
#[inline]
pub fn first_contact(dp: Vector2<f64>, dv: Vector2<f64>, dt: f64, radius: f64) -> Option<f64> {
    let c = dp.norm_squared() - radius * radius;
    if c <= 0.0 {
        return Some(0.0);
    }
    let a = dv.norm_squared();
    let b = dp.dot(&dv);
    if a == 0.0 || b >= 0.0 {
        return None; // not closing
    }
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    // Smaller root -(b + sqrt(disc)) / a, written as c / (-b + sqrt(disc)) so it
    // stays accurate when the roots are far apart (b < 0 here).
    let s = c / (-b + disc.sqrt());
    (s <= dt).then_some(s)
}

/// What happened to one pursuer during the current episode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PursuerMetrics {
    /// Minimum distance to the evader over the step instants `t_0 = 0, t_1, ...`
    /// (the quantity the paper reports; at `dt = 1` it is a sampling artefact).
    pub min_distance: f64,
    /// Time of [`PursuerMetrics::min_distance`] (the first instant, on ties).
    pub time_of_min: f64,
    /// Exact closest approach along the straight segments flown between step
    /// instants ([`closest_approach`]); never larger than `min_distance`.
    pub min_distance_exact: f64,
    /// Time of [`PursuerMetrics::min_distance_exact`].
    pub time_of_min_exact: f64,
    /// Capture time (s), if this pursuer came within the capture distance.
    pub captured_at: Option<f64>,
}

impl PursuerMetrics {
    pub(crate) fn start(distance: f64) -> Self {
        Self {
            min_distance: distance,
            time_of_min: 0.0,
            min_distance_exact: distance,
            time_of_min_exact: 0.0,
            captured_at: None,
        }
    }
}

/// What happened to the evader during the current episode: kept when it is an agent
/// (a controlled evader) or has a mission (a scenario with a goal).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EvaderMetrics {
    /// Its miss: the smallest sampled distance to the nearest pursuer so far (the
    /// smallest [`PursuerMetrics::min_distance`]).
    pub min_distance: f64,
    /// The exact closest approach of the nearest pursuer so far (the smallest
    /// [`PursuerMetrics::min_distance_exact`]).
    pub min_distance_exact: f64,
    /// First capture time (s), if a pursuer came within the capture distance.
    pub captured_at: Option<f64>,
    /// Time (s) at which it reached its goal uncaptured, if it did.
    pub reached_goal_at: Option<f64>,
    /// The zero-sum payoff of the two-sided game, with a goal: once the episode has
    /// ended with the evader at its goal uncaptured, its miss (sampled, or exact under
    /// [`CaptureCheck::Continuous`](crate::CaptureCheck)); 0 before that and after a
    /// capture or the horizon. `None` without a goal.
    pub payoff: Option<f64>,
}

impl EvaderMetrics {
    pub(crate) fn start(distance: f64, has_goal: bool) -> Self {
        Self {
            min_distance: distance,
            min_distance_exact: distance,
            captured_at: None,
            reached_goal_at: None,
            payoff: has_goal.then_some(0.0),
        }
    }

    /// Whether it reached its goal uncaptured.
    pub fn reached_goal(&self) -> bool {
        self.reached_goal_at.is_some()
    }
}

/// Metrics of the current episode, one entry per pursuer (reset by `reset`), and the
/// evader's when the game keeps them.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EpisodeMetrics {
    /// Per pursuer, in scenario order.
    pub pursuers: Vec<PursuerMetrics>,
    /// The evader's, when it is controlled or has a goal ([`EvaderMetrics`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evader: Option<EvaderMetrics>,
}

impl EpisodeMetrics {
    /// Earliest capture time over all pursuers, if any.
    pub fn first_capture(&self) -> Option<f64> {
        self.pursuers
            .iter()
            .filter_map(|p| p.captured_at)
            .min_by(f64::total_cmp)
    }

    /// Smallest sampled minimum distance over all pursuers.
    pub fn team_min_distance(&self) -> f64 {
        self.pursuers
            .iter()
            .map(|p| p.min_distance)
            .fold(f64::INFINITY, f64::min)
    }

    /// Smallest exact closest approach over all pursuers.
    pub fn team_min_distance_exact(&self) -> f64 {
        self.pursuers
            .iter()
            .map(|p| p.min_distance_exact)
            .fold(f64::INFINITY, f64::min)
    }
}

/// The two-sided game's payoff so far ([`EvaderMetrics::payoff`]); `None` without a
/// goal.
impl crate::env::Payoff for EpisodeMetrics {
    fn payoff(&self) -> Option<f64> {
        self.evader.and_then(|e| e.payoff)
    }
}

/// Pursuer `i`'s sampled and exact minimum distances to the evader; when the game
/// keeps the evader's metrics, agent `n` (after the `n` pursuers) is the evader, and
/// its miss is its distance from the nearest pursuer.
impl crate::env::Misses for EpisodeMetrics {
    fn num_agents(&self) -> usize {
        self.pursuers.len() + usize::from(self.evader.is_some())
    }

    fn miss(&self, agent: usize) -> Option<f64> {
        match self.pursuers.get(agent) {
            Some(p) => Some(p.min_distance),
            None if agent == self.pursuers.len() => self.evader.map(|e| e.min_distance),
            None => None,
        }
    }

    fn miss_exact(&self, agent: usize) -> Option<f64> {
        match self.pursuers.get(agent) {
            Some(p) => Some(p.min_distance_exact),
            None if agent == self.pursuers.len() => self.evader.map(|e| e.min_distance_exact),
            None => None,
        }
    }
}

#[cfg(test)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn closest_approach_by_hand() {
        // Perpendicular pass: dp = (0, 3), dv = (1, 0): distance 3 at s = 0, stays >= 3.
        assert_eq!(
            closest_approach(Vector2::new(0.0, 3.0), Vector2::new(1.0, 0.0), 2.0),
            (0.0, 3.0)
        );
        // dp = (-4, 3), dv = (2, 0): closest at s = 2 with distance 3.
        assert_eq!(
            closest_approach(Vector2::new(-4.0, 3.0), Vector2::new(2.0, 0.0), 5.0),
            (2.0, 3.0)
        );
        // Same, but the step ends at s = 1: clamped, distance |(-2, 3)|.
        let (s, d) = closest_approach(Vector2::new(-4.0, 3.0), Vector2::new(2.0, 0.0), 1.0);
        assert_eq!(s, 1.0);
        assert!((d - 13f64.sqrt()).abs() < 1e-15);
        // Moving apart: the start is closest.
        assert_eq!(
            closest_approach(Vector2::new(4.0, 3.0), Vector2::new(2.0, 0.0), 1.0),
            (0.0, 5.0)
        );
        // No relative motion.
        assert_eq!(
            closest_approach(Vector2::new(4.0, 3.0), Vector2::zeros(), 1.0),
            (0.0, 5.0)
        );
    }

    #[test]
    fn first_contact_by_hand() {
        // dp = (-10, 0), dv = (2, 0), radius 4: |-10 + 2 s| = 4 at s = 3.
        let s = first_contact(Vector2::new(-10.0, 0.0), Vector2::new(2.0, 0.0), 5.0, 4.0);
        assert!((s.unwrap() - 3.0).abs() < 1e-12);
        // Too short a step.
        assert_eq!(
            first_contact(Vector2::new(-10.0, 0.0), Vector2::new(2.0, 0.0), 2.0, 4.0),
            None
        );
        // Passing by at distance 5 never touches radius 4.
        assert_eq!(
            first_contact(Vector2::new(-10.0, 5.0), Vector2::new(2.0, 0.0), 100.0, 4.0),
            None
        );
        // dp = (-10, 3), dv = (1, 0), radius 5: x = -4 at contact, s = 6.
        let s = first_contact(Vector2::new(-10.0, 3.0), Vector2::new(1.0, 0.0), 10.0, 5.0);
        assert!((s.unwrap() - 6.0).abs() < 1e-12);
        // Already inside.
        assert_eq!(
            first_contact(Vector2::new(1.0, 0.0), Vector2::new(1.0, 0.0), 1.0, 2.0),
            Some(0.0)
        );
    }
}
