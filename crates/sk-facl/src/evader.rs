//! The evader as a learner (the two-sided game, `docs/two-sided.md`): its state
//! features, its rule grid and its reward.
//!
//! The evader is agent `n` of a game with `n` pursuers and a controlled evader. Its
//! guide is goal seeking (any pursuit law on its engagement, see
//! [`evader_engagement`](crate::evader_engagement)); its learner corrects the guide's
//! heading from where the nearest pursuer is, as the pursuers' learners correct
//! theirs from where the evader is.

use crate::Error;
use crate::features::{FeatureMap, check_scales, write_state};
use crate::reward::{Reward, zero_effort_miss};
use skfacl_fuzzy::{Partition, RuleGrid};
use skfacl_pursuit_game::{Observation, Point2, wrap_angle};

/// Scales of the evader's three inputs: the distance of the nearest pursuer, its
/// bearing from the goal course and the change of that bearing over one step.
///
/// As for the pursuers ([`FeatureParams`](crate::FeatureParams)):
/// `s1 = (d - distance_offset) / distance_scale` in `[-10, 10]`,
/// `s2 = bearing / pi` and `s3 = (change of the bearing over one step) / rate_scale`
/// in `[-1, 1]`, each clamped to its universe.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvaderFeatureParams {
    /// Distance of the nearest pursuer mapped to `s1 = 0` ("close" peaks here).
    pub distance_offset: f64,
    /// Distance per unit of `s1`.
    pub distance_scale: f64,
    /// Bearing change per step (rad) mapped to `s3 = 1`.
    pub rate_scale: f64,
}

impl Default for EvaderFeatureParams {
    /// The pursuers' scales: distances from 2000 down to 0 sweep `s1`'s universe,
    /// 0.2 rad per step is `s3 = 1`.
    fn default() -> Self {
        Self {
            distance_offset: 1000.0,
            distance_scale: 100.0,
            rate_scale: 0.2,
        }
    }
}

impl EvaderFeatureParams {
    /// Validates the scales.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite offset or a scale that is not
    /// finite and positive, named as `features.distance_scale` and so on.
    pub fn check(&self) -> Result<EvaderFeatures, Error> {
        check_scales(self.distance_offset, self.distance_scale, self.rate_scale)?;
        Ok(EvaderFeatures {
            params: *self,
            previous_bearing: 0.0,
        })
    }
}

/// The evader's three-input state `[s1, s2, s3]`, with validated scales:
///
/// - `s1`: the distance of the nearest pursuer (true distances; the first on ties);
/// - `s2`: its bearing seen from the evader, relative to the goal course (the line
///   of sight to the goal; without a goal, the evader's heading), wrapped to
///   `(-pi, pi]`: 0 is a pursuer on the course ahead, negative one to the right,
///   `+-pi` one behind;
/// - `s3`: the change of that bearing over the last step. A bearing that does not
///   change while the distance falls is a collision course.
///
/// The `agent` index handed to it must be the evader's (after the pursuers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvaderFeatures {
    params: EvaderFeatureParams,
    previous_bearing: f64,
}

impl Default for EvaderFeatures {
    fn default() -> Self {
        Self {
            params: EvaderFeatureParams::default(),
            previous_bearing: 0.0,
        }
    }
}

impl EvaderFeatures {
    /// The parameters.
    pub fn params(&self) -> &EvaderFeatureParams {
        &self.params
    }

    /// The evader's rule grid: the paper's three triangular sets per input (27
    /// rules), with the evader's names and labels, over the same universes as
    /// [`Facl::paper_grid`](skfacl_facl::Facl::paper_grid).
    pub fn grid() -> RuleGrid {
        let partition = |lo: f64, hi: f64, name: &str, labels: [&str; 3]| {
            Partition::uniform(lo, hi, 3)
                .and_then(|p| p.with_labels(labels))
                .map(|p| p.named(name))
        };
        let grid = partition(-10.0, 10.0, "threat distance", ["contact", "close", "far"])
            .and_then(|distance| {
                Ok(vec![
                    distance,
                    partition(-1.0, 1.0, "threat bearing", ["right", "ahead", "left"])?,
                    partition(
                        -1.0,
                        1.0,
                        "bearing rate",
                        ["clockwise", "steady", "counter-clockwise"],
                    )?,
                ])
            })
            .and_then(RuleGrid::new);
        // Constant, valid arguments (checked by a unit test): this cannot fail.
        grid.expect("the evader's grid is valid")
    }

    /// The bearing of the nearest pursuer from the course, and its distance.
    #[inline]
    fn threat(obs: &Observation, course: Option<f64>) -> (f64, f64) {
        let e = &obs.evader;
        let course = course.unwrap_or_else(|| match &obs.goal {
            Some(goal) if goal.position != e.position => {
                let to_goal = goal.position - e.position;
                skfacl_lanes::atan2(to_goal.y, to_goal.x)
            }
            _ => e.heading,
        });
        match obs.nearest_pursuer() {
            Some((_, p)) => {
                let to_threat = p.position - e.position;
                (
                    wrap_angle(skfacl_lanes::atan2(to_threat.y, to_threat.x) - course),
                    p.distance,
                )
            }
            // No pursuer (not a valid game): nothing ahead, far away.
            None => (0.0, f64::INFINITY),
        }
    }

    fn fill(&mut self, obs: &Observation, course: Option<f64>, out: &mut [f64]) {
        let (bearing, distance) = Self::threat(obs, course);
        let p = &self.params;
        let scales = (p.distance_offset, p.distance_scale, p.rate_scale);
        write_state(scales, distance, bearing, &mut self.previous_bearing, out);
    }
}

impl FeatureMap<Observation> for EvaderFeatures {
    fn dim(&self) -> usize {
        3
    }

    fn reset(&mut self, obs: &Observation, _agent: usize) {
        self.previous_bearing = Self::threat(obs, None).0;
    }

    fn features(&mut self, obs: &Observation, _agent: usize, out: &mut [f64]) {
        self.fill(obs, None, out);
    }

    /// The hint is the line of sight of the evader's engagement, to its goal: the
    /// goal course, the same bits as computing it here.
    fn features_with_line_of_sight(
        &mut self,
        obs: &Observation,
        _agent: usize,
        line_of_sight: Option<f64>,
        out: &mut [f64],
    ) {
        self.fill(obs, line_of_sight.filter(|_| obs.goal.is_some()), out);
    }
}

/// Parameters of the evader's reward ([`EvaderReward`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvaderRewardParams {
    /// Multiplies every term (as the pursuers' ZEM shaping scale).
    pub scale: f64,
    /// Weight of the progress to the goal against the predicted miss (both are
    /// distances).
    pub goal_weight: f64,
    /// Extra penalty (a distance) for failing the goal: captured, or at the horizon.
    pub failure: f64,
    /// Predict the miss from every pursuer's zero-effort miss (true), or read only
    /// the nearest distance so far (false). The prediction pays for a turn at once,
    /// but it jumps with every turn of the evader (a course that misses the
    /// pursuers' straight lines predicts a large miss that the next turn takes
    /// back); the nearest distance so far only falls, so each step's reward is
    /// never larger than its progress to the goal.
    pub predicted: bool,
}

impl Default for EvaderRewardParams {
    /// Scale 0.05 (the pursuers' default ZEM scale), goal weight 1, failure 1000.
    fn default() -> Self {
        Self {
            scale: 0.05,
            goal_weight: 1.0,
            failure: 1000.0,
            predicted: true,
        }
    }
}

impl EvaderRewardParams {
    /// Validates the parameters and builds the reward.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first non-finite parameter (or a
    /// negative goal weight or failure penalty).
    pub fn check(&self) -> Result<EvaderReward, Error> {
        if !self.scale.is_finite() {
            return Err(Error::InvalidParameter {
                field: "reward.scale",
                value: self.scale,
                reason: "must be finite",
            });
        }
        for (field, value) in [
            ("reward.goal_weight", self.goal_weight),
            ("reward.failure", self.failure),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::InvalidParameter {
                    field,
                    value,
                    reason: "must be finite and >= 0",
                });
            }
        }
        Ok(EvaderReward::new(*self))
    }
}

/// The evader's reward: potential-based shaping with its predicted payoff.
///
/// The potential is `Phi = m - w D`, with `m` the predicted miss, the smaller of the
/// nearest distance so far and every pursuer's zero-effort miss (closest approach if
/// everyone kept the velocities observed over the last step; at the start, the
/// distance), `D` the distance to the goal's centre (0 without a goal) and `w`
/// [`EvaderRewardParams::goal_weight`]. Each step pays
/// `scale (Phi_t - Phi_{t-1})`; an episode with a goal that ends without reaching it
/// (a capture, the horizon) also pays `-scale (m_T + failure)` on its last step.
///
/// Summed over an episode this telescopes: once the pursuers have passed, `m` is the
/// episode's miss, so an episode that reaches the goal returns `scale (payoff - m_0 +
/// w (D_0 - D_T))`, and one that fails `scale (-m_0 - failure + w (D_0 - D_T))`: up
/// to constants of the start, the return is the payoff of the two-sided game, and
/// the progress term only spreads it over the steps.
#[derive(Debug, Clone, PartialEq)]
pub struct EvaderReward {
    params: EvaderRewardParams,
    evader: Point2<f64>,
    pursuers: Vec<Point2<f64>>,
    running_min: f64,
    potential: f64,
}

impl EvaderReward {
    /// A reward with the given (already checked) parameters.
    pub fn new(params: EvaderRewardParams) -> Self {
        Self {
            params,
            evader: Point2::origin(),
            pursuers: Vec::new(),
            running_min: f64::INFINITY,
            potential: 0.0,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &EvaderRewardParams {
        &self.params
    }

    fn goal_distance(obs: &Observation) -> f64 {
        obs.goal
            .map_or(0.0, |goal| (goal.position - obs.evader.position).norm())
    }
}

impl Default for EvaderReward {
    fn default() -> Self {
        Self::new(EvaderRewardParams::default())
    }
}

impl Reward<Observation> for EvaderReward {
    fn start_episode(&mut self, obs: &Observation, _agent: usize) {
        self.evader = obs.evader.position;
        self.pursuers.clear();
        self.pursuers
            .extend(obs.pursuers.iter().map(|p| p.position));
        self.running_min = obs
            .pursuers
            .iter()
            .map(|p| p.distance)
            .fold(f64::INFINITY, f64::min);
        self.potential = self.running_min - self.params.goal_weight * Self::goal_distance(obs);
    }

    fn reward(&mut self, obs: &Observation, agent: usize, done: bool) -> f64 {
        if self.pursuers.len() != obs.pursuers.len() {
            self.start_episode(obs, agent);
        }
        let dt = obs.dt;
        let e = obs.evader.position;
        let evader_velocity = (e - self.evader) / dt;
        self.evader = e;
        let mut predicted = self.running_min;
        for (previous, p) in self.pursuers.iter_mut().zip(&obs.pursuers) {
            let velocity = (p.position - *previous) / dt;
            *previous = p.position;
            predicted = predicted.min(p.distance);
            if self.params.predicted {
                predicted =
                    predicted.min(zero_effort_miss(p.position - e, velocity - evader_velocity));
            }
            self.running_min = self.running_min.min(p.distance);
        }
        let p = self.params;
        let potential = predicted - p.goal_weight * Self::goal_distance(obs);
        let mut r = p.scale * (potential - self.potential);
        self.potential = potential;
        if done && obs.goal.is_some() && !obs.goal_reached {
            r -= p.scale * (predicted + p.failure);
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use skfacl_facl::Facl;
    use skfacl_fuzzy::FuzzyInference;

    #[test]
    fn the_evader_grid_is_the_paper_grid_with_its_own_names() {
        let grid = EvaderFeatures::grid();
        let paper = Facl::paper_grid();
        assert_eq!(grid.num_rules(), 27);
        for (mine, theirs) in grid.inputs().iter().zip(paper.inputs()) {
            assert_eq!(mine.peaks(), theirs.peaks());
        }
        assert_eq!(grid.inputs()[0].name(), "threat distance");
        assert_eq!(grid.inputs()[1].labels()[0], "right");
        assert_eq!(grid.inputs()[2].labels()[2], "counter-clockwise");
    }
}
