//! The check that turns a [`Scenario`] into a [`ValidScenario`]: every rule once,
//! with errors that name the field and its value.

use std::ops::Deref;

use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::evader::BehaviourSpec;
use crate::rules::MAX_EPISODE_STEPS;
use crate::scenario::Scenario;
use crate::speeds::PursuerSpeeds;
use crate::validate::{finite, non_negative, point, positive};

impl Scenario {
    /// Checks every field once and returns the scenario a
    /// [`PursuitGame`](crate::PursuitGame) runs; the error names the first
    /// offending field and its value (`pursuers[1].speed = -3: must be positive`).
    ///
    /// Rules: finite positions and headings; positive finite speeds (a pursuer faster
    /// than the evader is allowed); `dt > 0`; `horizon >= dt` and at most
    /// [`MAX_EPISODE_STEPS`] steps per episode; capture distance, if set, positive;
    /// `delta_v.fraction` in `[0, 1)`; model-error factors and offsets finite and
    /// the resolved speeds positive; start noise finite and `>= 0`; at least one
    /// pursuer; a valid evader behaviour; no pursuer already within the capture
    /// distance at the (unperturbed) start; and, with a [`Goal`](crate::Goal), a finite centre, a
    /// positive radius and an evader that starts outside it (a goal-seeking evader
    /// needs a goal). NaN fails every rule.
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::NotPositive`], [`Error::Negative`],
    /// [`Error::OutOfRange`] or [`Error::NotIncreasing`] naming the field;
    /// [`Error::HorizonShorterThanStep`], [`Error::TooManySteps`],
    /// [`Error::NoPursuers`] or [`Error::CapturedAtStart`].
    pub fn check(&self) -> Result<ValidScenario, Error> {
        let speeds = self.checked_speeds()?;
        Ok(ValidScenario {
            scenario: self.clone(),
            speeds,
            num_steps: self.num_steps(),
        })
    }

    /// The rules of [`Scenario::check`]; on success, the resolved speeds.
    pub(crate) fn checked_speeds(&self) -> Result<Vec<PursuerSpeeds>, Error> {
        positive("dt", self.dt)?;
        positive("horizon", self.horizon)?;
        if self.horizon < self.dt {
            return Err(Error::HorizonShorterThanStep {
                horizon: self.horizon,
                dt: self.dt,
            });
        }
        let steps = self.horizon / self.dt;
        if steps > MAX_EPISODE_STEPS as f64 {
            return Err(Error::TooManySteps {
                horizon: self.horizon,
                dt: self.dt,
                steps,
                limit: MAX_EPISODE_STEPS,
            });
        }
        if let Some(dc) = self.capture_distance {
            positive("capture_distance", dc)?;
        }
        let dv = self.delta_v.fraction;
        if !(0.0..1.0).contains(&dv) {
            return Err(Error::OutOfRange {
                field: "delta_v.fraction".into(),
                value: dv,
                range: "[0, 1)",
            });
        }
        if let Some(noise) = &self.start_noise {
            non_negative("start_noise.position", noise.position)?;
            non_negative("start_noise.heading", noise.heading)?;
        }
        point("evader.position", &self.evader.position)?;
        finite("evader.heading", self.evader.heading)?;
        positive("evader.speed", self.evader.speed)?;
        self.evader.behaviour.validate("evader.behaviour")?;
        if self.pursuers.is_empty() {
            return Err(Error::NoPursuers);
        }
        let mut speeds = Vec::with_capacity(self.pursuers.len());
        for (i, p) in self.pursuers.iter().enumerate() {
            let prefix = format!("pursuers[{i}]");
            point(&format!("{prefix}.position"), &p.position)?;
            finite(&format!("{prefix}.heading"), p.heading)?;
            positive(&format!("{prefix}.speed"), p.speed)?;
            if let Some(error) = &p.model_error {
                for (name, d) in [
                    ("actuation", &error.actuation),
                    ("own_estimate", &error.own_estimate),
                    ("evader_estimate", &error.evader_estimate),
                ] {
                    finite(&format!("{prefix}.model_error.{name}.factor"), d.factor)?;
                    finite(&format!("{prefix}.model_error.{name}.offset"), d.offset)?;
                }
            }
            speeds.push(self.resolve_speeds(i, p)?);
        }
        if let Some(dc) = self.capture_distance {
            for (i, p) in self.pursuers.iter().enumerate() {
                let distance = (p.position - self.evader.position).norm();
                if distance <= dc {
                    return Err(Error::CapturedAtStart {
                        pursuer: i,
                        distance,
                        capture_distance: dc,
                    });
                }
            }
        }
        self.validate_goal()?;
        Ok(speeds)
    }

    /// The goal's rules: a finite centre, a positive radius, an evader that does not
    /// start inside it, and a goal for a goal-seeking evader.
    fn validate_goal(&self) -> Result<(), Error> {
        let Some(goal) = &self.goal else {
            if self.evader.behaviour == BehaviourSpec::GoalSeeking {
                return Err(Error::NoGoal);
            }
            return Ok(());
        };
        point("goal.position", &goal.position)?;
        positive("goal.radius", goal.radius)?;
        let distance = (self.evader.position - goal.position).norm();
        if distance <= goal.radius {
            return Err(Error::StartsAtGoal {
                distance,
                radius: goal.radius,
            });
        }
        Ok(())
    }
}

/// A [`Scenario`] that passed [`Scenario::check`], with the pursuers' resolved
/// speeds and the episode length: the only kind a
/// [`PursuitGame`](crate::PursuitGame) is built from.
///
/// It reads like the scenario it wraps (`valid.pursuers`, through `Deref`) but
/// cannot be changed; [`ValidScenario::into_inner`] gives the scenario back for
/// editing, and a further check. Serialises as [`Scenario`] and is checked again
/// when deserialised.
///
/// ```
/// use skfacl_pursuit_game::{PursuitGame, Scenario};
///
/// let valid = Scenario::case2().check()?;
/// assert_eq!(valid.num_steps(), 200);
/// assert!((valid.pursuer_speeds()[0].true_speed - 31.5).abs() < 1e-12);
/// let game = PursuitGame::new(valid)?; // not checked again
/// # let _ = game;
/// let bad = Scenario::case2().with_dt(0.0).check().unwrap_err();
/// assert_eq!(bad.to_string(), "dt = 0: must be positive");
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Scenario", into = "Scenario")]
pub struct ValidScenario {
    scenario: Scenario,
    speeds: Vec<PursuerSpeeds>,
    num_steps: usize,
}

impl ValidScenario {
    /// The checked scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The scenario, to edit (and check again).
    pub fn into_inner(self) -> Scenario {
        self.scenario
    }

    /// Every pursuer's resolved true and believed speeds, in scenario order (see
    /// [`Scenario::pursuer_speeds`]).
    pub fn pursuer_speeds(&self) -> &[PursuerSpeeds] {
        &self.speeds
    }

    /// Steps of an episode that is not ended early by a capture, at most
    /// [`MAX_EPISODE_STEPS`] (see [`Scenario::num_steps`]).
    pub fn num_steps(&self) -> usize {
        self.num_steps
    }
}

impl Deref for ValidScenario {
    type Target = Scenario;

    fn deref(&self) -> &Scenario {
        &self.scenario
    }
}

impl TryFrom<Scenario> for ValidScenario {
    type Error = Error;

    fn try_from(scenario: Scenario) -> Result<Self, Error> {
        let speeds = scenario.checked_speeds()?;
        let num_steps = scenario.num_steps();
        Ok(Self {
            scenario,
            speeds,
            num_steps,
        })
    }
}

impl From<ValidScenario> for Scenario {
    fn from(valid: ValidScenario) -> Self {
        valid.scenario
    }
}

#[cfg(test)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::rules::StartNoise;
    use crate::speeds::{DeltaV, DvReading, ModelError, SpeedDistortion};

    fn field_of(e: Error) -> String {
        match e {
            Error::NotFinite { field, .. }
            | Error::NotPositive { field, .. }
            | Error::Negative { field, .. }
            | Error::OutOfRange { field, .. }
            | Error::NotIncreasing { field, .. } => field,
            other => format!("{other:?}"),
        }
    }

    #[test]
    fn validation_names_the_field() {
        let bad = |f: &dyn Fn(&mut Scenario)| {
            let mut s = Scenario::case3();
            f(&mut s);
            field_of(s.check().unwrap_err())
        };
        assert_eq!(bad(&|s| s.pursuers[1].speed = -3.0), "pursuers[1].speed");
        assert_eq!(
            bad(&|s| s.pursuers[0].position.y = f64::NAN),
            "pursuers[0].position.y"
        );
        assert_eq!(
            bad(&|s| s.evader.position.x = f64::INFINITY),
            "evader.position.x"
        );
        assert_eq!(bad(&|s| s.evader.heading = f64::NAN), "evader.heading");
        assert_eq!(bad(&|s| s.evader.speed = 0.0), "evader.speed");
        assert_eq!(bad(&|s| s.dt = 0.0), "dt");
        assert_eq!(bad(&|s| s.dt = f64::NAN), "dt");
        assert_eq!(
            bad(&|s| s.capture_distance = Some(-1.0)),
            "capture_distance"
        );
        assert_eq!(bad(&|s| s.delta_v.fraction = 1.0), "delta_v.fraction");
        assert_eq!(bad(&|s| s.delta_v.fraction = -0.1), "delta_v.fraction");
        assert_eq!(bad(&|s| s.delta_v.fraction = f64::NAN), "delta_v.fraction");
        assert_eq!(
            bad(&|s| s.start_noise = Some(StartNoise {
                position: -1.0,
                heading: 0.0
            })),
            "start_noise.position"
        );
        assert_eq!(
            bad(&|s| s.pursuers[1].model_error = Some(ModelError {
                actuation: SpeedDistortion {
                    factor: -1.0,
                    offset: 0.0
                },
                ..ModelError::default()
            })),
            "pursuers[1].true_speed"
        );
        assert_eq!(
            bad(&|s| s.pursuers[0].model_error = Some(ModelError {
                own_estimate: SpeedDistortion {
                    factor: f64::NAN,
                    offset: 0.0
                },
                ..ModelError::default()
            })),
            "pursuers[0].model_error.own_estimate.factor"
        );
        // EstimateEvader with a pursuer so fast that the believed evader speed is <= 0.
        assert_eq!(
            bad(&|s| {
                s.pursuers[0].speed = 200.0;
                s.delta_v = DeltaV {
                    reading: DvReading::EstimateEvader,
                    fraction: 0.5,
                };
            }),
            "pursuers[0].believed_evader_speed"
        );
        let mut s = Scenario::case1();
        s.horizon = 0.5;
        assert!(matches!(
            s.check(),
            Err(Error::HorizonShorterThanStep { horizon, dt }) if horizon == 0.5 && dt == 1.0
        ));
        s.pursuers.clear();
        s.horizon = 10.0;
        assert!(matches!(s.check(), Err(Error::NoPursuers)));
        let near = Scenario::case1().with_capture_distance(Some(3200.0));
        assert!(matches!(
            near.check(),
            Err(Error::CapturedAtStart { pursuer: 0, .. })
        ));
        // A pursuer faster than the evader is fine.
        let mut fast = Scenario::case1();
        fast.pursuers[0].speed = 80.0;
        fast.check().unwrap();
    }

    #[test]
    fn error_message_reads_like_the_brief() {
        let mut s = Scenario::case1();
        s.pursuers[1].speed = -3.0;
        assert_eq!(
            s.check().unwrap_err().to_string(),
            "pursuers[1].speed = -3: must be positive"
        );
    }
}
