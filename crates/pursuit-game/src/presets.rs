//! The paper's scenarios by name: Cases 1-3 (section 5) and the two-sided duel.

use nalgebra::Point2;

use crate::error::Error;
use crate::evader::{BehaviourSpec, SmartEvaderParams};
use crate::rules::{CaptureCheck, DEFAULT_DT, DEFAULT_GOAL_RADIUS, DEFAULT_HORIZON, Goal};
use crate::scenario::{EvaderSpec, PursuerSpec, Scenario};
use crate::speeds::{DeltaV, DvReading};

/// Capture distance of [`Scenario::duel`].
pub const DUEL_CAPTURE_DISTANCE: f64 = 10.0;
/// Time (s) at which the straight course of [`Scenario::duel`]'s evader reaches its
/// goal.
pub const DUEL_GOAL_TIME: f64 = 160.0;

/// Names accepted by [`Scenario::preset`].
pub const PRESETS: [&str; 4] = ["case1", "case2", "case3", "duel"];

impl Scenario {
    /// Paper Case 1 (section 5.1, Fig. 9): `P0 = (2500, -1500)` heading 0,
    /// `P1 = (3200, 2500)` heading 3 rad, `E0 = (-500, -500)` heading 0.25 rad,
    /// `v_p = 45`, `v_e = 50`, 200 s, straight-line evader, no speed error.
    pub fn case1() -> Self {
        Self {
            dt: DEFAULT_DT,
            horizon: DEFAULT_HORIZON,
            capture_distance: None,
            capture_check: CaptureCheck::Sampled,
            goal: None,
            delta_v: DeltaV::NONE,
            start_noise: None,
            evader: EvaderSpec {
                position: Point2::new(-500.0, -500.0),
                heading: 0.25,
                speed: 50.0,
                behaviour: BehaviourSpec::Straight,
            },
            pursuers: vec![
                PursuerSpec {
                    position: Point2::new(2500.0, -1500.0),
                    heading: 0.0,
                    speed: 45.0,
                    model_error: None,
                },
                PursuerSpec {
                    position: Point2::new(3200.0, 2500.0),
                    heading: 3.0,
                    speed: 45.0,
                    model_error: None,
                },
            ],
        }
    }

    /// Paper Case 2 (sections 5.1 Fig. 10 and 5.2): Case 1 with
    /// `Delta v = 30 % v_p`, actuation reading (see [`DvReading`]).
    pub fn case2() -> Self {
        Self::case1().with_speed_error(DvReading::Actuation, 0.3)
    }

    /// Paper Case 3 (section 5.3, Fig. 16): Case 2 with a smart evader that turns
    /// away twice (see [`SmartEvaderParams::case3`](crate::SmartEvaderParams::case3)
    /// for the chosen trigger distance, cooldown and turn rule).
    pub fn case3() -> Self {
        let mut s = Self::case2();
        s.evader.behaviour = BehaviourSpec::Smart(SmartEvaderParams::case3());
        s
    }

    /// The two-sided game (`docs/two-sided.md`): Case 2's start, speeds and
    /// `Delta v = 30 %` actuation error, with a mission for the evader. Its goal is
    /// the point its straight course reaches at t = 160 s (40 s of slack for detours
    /// within the 200 s horizon), with radius [`DEFAULT_GOAL_RADIUS`]; capture
    /// distance 10 (sampled). The scripted evader heads straight for the goal
    /// ([`BehaviourSpec::GoalSeeking`]); a learning evader is
    /// [`BehaviourSpec::Controlled`].
    pub fn duel() -> Self {
        let mut s = Self::case2().with_capture_distance(Some(DUEL_CAPTURE_DISTANCE));
        let (sin, cos) = skfacl_lanes::sin_cos(s.evader.heading);
        let reach = DUEL_GOAL_TIME * s.evader.speed;
        s.goal = Some(Goal {
            position: s.evader.position + nalgebra::Vector2::new(cos, sin) * reach,
            radius: DEFAULT_GOAL_RADIUS,
        });
        s.evader.behaviour = BehaviourSpec::GoalSeeking;
        s
    }

    /// A preset by name: one of [`PRESETS`] (`"case1"`, `"case2"`, `"case3"`,
    /// `"duel"`).
    pub fn preset(name: &str) -> Result<Self, Error> {
        match name {
            "case1" => Ok(Self::case1()),
            "case2" => Ok(Self::case2()),
            "case3" => Ok(Self::case3()),
            "duel" => Ok(Self::duel()),
            _ => Err(Error::UnknownPreset {
                name: name.to_owned(),
                known: PRESETS.join(", "),
            }),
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
    fn presets_match_section_5_1() {
        let c1 = Scenario::case1();
        assert_eq!(c1.pursuers.len(), 2);
        assert_eq!(c1.pursuers[0].position, Point2::new(2500.0, -1500.0));
        assert_eq!(c1.pursuers[1].position, Point2::new(3200.0, 2500.0));
        assert_eq!(c1.evader.position, Point2::new(-500.0, -500.0));
        assert_eq!(
            [
                c1.pursuers[0].heading,
                c1.pursuers[1].heading,
                c1.evader.heading
            ],
            [0.0, 3.0, 0.25]
        );
        assert_eq!(c1.evader.speed, 50.0);
        assert!(c1.pursuers.iter().all(|p| p.speed == 45.0));
        assert_eq!(c1.num_steps(), 200);
        assert_eq!(c1.delta_v.fraction, 0.0);
        let c2 = Scenario::case2();
        assert_eq!(c2.delta_v.reading, DvReading::Actuation);
        assert_eq!(c2.delta_v.fraction, 0.3);
        assert_eq!(c2.evader.behaviour, BehaviourSpec::Straight);
        assert!(matches!(
            Scenario::case3().evader.behaviour,
            BehaviourSpec::Smart(_)
        ));
        for name in PRESETS {
            Scenario::preset(name).unwrap().check().unwrap();
        }
        assert!(matches!(
            Scenario::preset("case4"),
            Err(Error::UnknownPreset { name, .. }) if name == "case4"
        ));
    }
}
