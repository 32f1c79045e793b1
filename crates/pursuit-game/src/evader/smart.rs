//! The reactive smart evader of Case 3 (section 5.3): its parameters, its turn rule
//! and the behaviour.

use std::f64::consts::FRAC_PI_3;
use std::fmt;

use rand::RngCore;
use serde::{Deserialize, Serialize};
use skfacl_apollonius::heading_vector;

use super::behaviour::EvaderBehaviour;
use crate::error::Error;
use crate::observation::Observation;
use crate::validate::{non_negative, positive};

/// Which way the smart evader turns when it reacts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "TurnRuleRepr", into = "TurnRuleRepr")]
pub enum TurnRule {
    /// Head straight away from the nearest pursuer (along the line of sight from
    /// the pursuer through the evader).
    Flee,
    /// Rotate the current heading by `angle` (rad, `> 0`) away from the side the
    /// nearest pursuer is on: right if the pursuer is on the evader's left, left
    /// otherwise (also when it is dead ahead or behind).
    Swerve {
        /// Magnitude of the turn (rad).
        angle: f64,
    },
}

/// Parameters of the smart evader of Case 3 (section 5.3): "the evader can change
/// its heading direction twice ... when they see the pursuers getting close".
///
/// At the start of a step the evader turns if (a) it has turned fewer than
/// `max_turns` times, (b) at least `cooldown` seconds have passed since its last turn
/// (or it has not turned yet), and (c) the nearest pursuer is within
/// `trigger_distance`. Otherwise it keeps its heading. The distances it reacts to are
/// the true ones. Every quantity is rotation- and translation-invariant, so a rotated
/// scenario gives a rotated chase.
///
/// In a scenario file every field is optional and defaults to
/// [`SmartEvaderParams::case3`]: `behaviour = { kind = "smart" }` is Case 3's evader.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SmartEvaderParams {
    /// Distance (same unit as positions) at which a pursuer triggers a turn; `> 0`.
    pub trigger_distance: f64,
    /// Maximum number of turns per episode (the paper: twice).
    pub max_turns: usize,
    /// Minimum time (s) between two turns; `>= 0`.
    pub cooldown: f64,
    /// How it turns.
    pub turn: TurnRule,
}

impl SmartEvaderParams {
    /// The Case 3 defaults: trigger at 1000, twice, at least 20 s apart, swerving by
    /// `pi / 3` away from the nearest pursuer.
    ///
    /// The paper gives no numbers ("E_0 can change its heading direction twice").
    /// These are chosen so that both turns happen during the 200 s chase of
    /// [`Scenario::case3`](crate::Scenario::case3): with pure-pursuit pursuers at
    /// `Delta v = 30 %` (actuation) the evader turns at t = 34 s, when P0 closes to
    /// within 1000, and again at t = 54 s, the first step after the cooldown, with a
    /// pursuer still within 1000; an Apollonius-like intercept gives the same turn
    /// times, and `Delta v = 0` gives t = 27 / 47 s (pure pursuit) and 28 / 48 s
    /// (intercept). Both turns also happened in every one of 200 runs with start
    /// noise of +-100 per axis and +-0.1 rad, `Delta v` from 0 to 0.4 and both laws.
    /// A swerve of `pi / 3` keeps the evader inside the chase (fleeing straight
    /// away, or swerving by `pi / 2` or more, often outruns the slower pursuers after
    /// the first turn, so the second never triggers). See the crate's tests and
    /// `examples/smart_evader.rs`.
    pub fn case3() -> Self {
        Self {
            trigger_distance: 1000.0,
            max_turns: 2,
            cooldown: 20.0,
            turn: TurnRule::Swerve { angle: FRAC_PI_3 },
        }
    }

    /// Checks the parameters; errors name the field under `prefix`.
    pub fn validate(&self, prefix: &str) -> Result<(), Error> {
        positive(&format!("{prefix}.trigger_distance"), self.trigger_distance)?;
        non_negative(&format!("{prefix}.cooldown"), self.cooldown)?;
        if let TurnRule::Swerve { angle } = self.turn {
            positive(&format!("{prefix}.turn.angle"), angle)?;
        }
        Ok(())
    }
}

impl Default for SmartEvaderParams {
    fn default() -> Self {
        Self::case3()
    }
}

/// The reactive evader of Case 3; see [`SmartEvaderParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct SmartEvader {
    params: SmartEvaderParams,
    turn_times: Vec<f64>,
}

impl SmartEvader {
    /// A smart evader with checked parameters.
    pub fn new(params: SmartEvaderParams) -> Result<Self, Error> {
        params.validate("params")?;
        Ok(Self::new_unchecked(params))
    }

    /// A smart evader from parameters that passed [`SmartEvaderParams::validate`].
    pub(super) fn new_unchecked(params: SmartEvaderParams) -> Self {
        Self {
            params,
            turn_times: Vec::with_capacity(params.max_turns.min(64)),
        }
    }

    /// Its parameters.
    pub fn params(&self) -> &SmartEvaderParams {
        &self.params
    }

    /// Start times (s) of the steps at which it turned in the current episode.
    pub fn turn_times(&self) -> &[f64] {
        &self.turn_times
    }
}

impl EvaderBehaviour for SmartEvader {
    fn reset(&mut self, _initial: &Observation, _rng: &mut dyn RngCore) {
        self.turn_times.clear();
    }

    fn heading(&mut self, observation: &Observation) -> f64 {
        let current = observation.evader.heading;
        if self.turn_times.len() >= self.params.max_turns {
            return current;
        }
        if let Some(&last) = self.turn_times.last() {
            // Same tolerance as scripted times: k * dt rounding must not skip a step.
            if observation.time - last < self.params.cooldown - 1e-9 * observation.dt {
                return current;
            }
        }
        let Some(nearest) = observation
            .pursuers
            .iter()
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
        else {
            return current;
        };
        if nearest.distance > self.params.trigger_distance {
            return current;
        }
        self.turn_times.push(observation.time);
        let away = observation.evader.position - nearest.position;
        match self.params.turn {
            TurnRule::Flee => skfacl_lanes::atan2(away.y, away.x),
            TurnRule::Swerve { angle } => {
                let u = heading_vector(current);
                let (s, c) = (u.y, u.x);
                // z of heading x (pursuer - evader): > 0 means the pursuer is on the left.
                let side = c * (-away.y) - s * (-away.x);
                if side > 0.0 {
                    current - angle
                } else {
                    current + angle
                }
            }
        }
    }
}

impl fmt::Display for SmartEvaderParams {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let times = if self.max_turns == 1 { "time" } else { "times" };
        write!(
            f,
            "turns when a pursuer is within {}, at most {} {times}, at least {} s apart, ",
            self.trigger_distance, self.max_turns, self.cooldown
        )?;
        match self.turn {
            TurnRule::Flee => f.write_str("fleeing straight away from the nearest pursuer"),
            TurnRule::Swerve { angle } => write!(
                f,
                "swerving by {angle:.3} rad ({:.0} deg) away from the nearest pursuer",
                angle.to_degrees()
            ),
        }
    }
}

// Serde's internally tagged enums ignore unknown keys on *unit* variants even with
// `deny_unknown_fields`; these mirrors use empty struct variants so that
// `{ kind = "straight", wobble = 1 }` is rejected like any other unknown key.
#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum TurnRuleRepr {
    Flee {},
    Swerve { angle: f64 },
}

impl From<TurnRuleRepr> for TurnRule {
    fn from(r: TurnRuleRepr) -> Self {
        match r {
            TurnRuleRepr::Flee {} => Self::Flee,
            TurnRuleRepr::Swerve { angle } => Self::Swerve { angle },
        }
    }
}

impl From<TurnRule> for TurnRuleRepr {
    fn from(r: TurnRule) -> Self {
        match r {
            TurnRule::Flee => Self::Flee {},
            TurnRule::Swerve { angle } => Self::Swerve { angle },
        }
    }
}
#[cfg(test)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::observation::test_observation as obs;

    #[test]
    fn smart_evader_swerves_away_at_most_max_turns_with_cooldown() {
        let params = SmartEvaderParams {
            trigger_distance: 100.0,
            max_turns: 2,
            cooldown: 3.0,
            turn: TurnRule::Swerve { angle: 0.5 },
        };
        let mut e = SmartEvader::new(params).unwrap();
        // Far: keep heading.
        assert_eq!(e.heading(&obs(0.0, (0.0, 0.0, 0.0), &[(500.0, 0.0)])), 0.0);
        // Pursuer ahead-left (y > 0): turn right.
        assert_eq!(
            e.heading(&obs(1.0, (0.0, 0.0, 0.0), &[(50.0, 10.0), (300.0, 0.0)])),
            -0.5
        );
        // Within cooldown: keep.
        assert_eq!(
            e.heading(&obs(3.0, (0.0, 0.0, -0.5), &[(50.0, -10.0)])),
            -0.5
        );
        // Cooldown over, pursuer on the right of heading 0.2: turn left.
        assert_eq!(e.heading(&obs(4.0, (0.0, 0.0, 0.2), &[(50.0, -30.0)])), 0.7);
        assert_eq!(e.turn_times(), &[1.0, 4.0]);
        // Out of turns.
        assert_eq!(e.heading(&obs(10.0, (0.0, 0.0, 0.7), &[(1.0, 1.0)])), 0.7);
    }

    #[test]
    fn smart_evader_flee_points_away_from_the_nearest() {
        let params = SmartEvaderParams {
            trigger_distance: 100.0,
            max_turns: 1,
            cooldown: 0.0,
            turn: TurnRule::Flee,
        };
        let mut e = SmartEvader::new(params).unwrap();
        let h = e.heading(&obs(0.0, (10.0, 10.0, 0.0), &[(200.0, 0.0), (10.0, -40.0)]));
        assert!((h - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
}
