//! Scenarios: the serialised description of a game (start states, speeds, model
//! error, horizon, evader behaviour) and the speeds it resolves. Presets live in
//! `presets`, the check in `valid`, files in `file`.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::evader::BehaviourSpec;
use crate::rules::{CaptureCheck, DEFAULT_DT, DEFAULT_HORIZON, Goal, StartNoise};
use crate::speeds::{DeltaV, DvReading, ModelError, PursuerSpeeds};
use crate::validate::positive;

mod xy;

fn default_dt() -> f64 {
    DEFAULT_DT
}
fn default_horizon() -> f64 {
    DEFAULT_HORIZON
}

/// A complete description of one pursuit-evasion game (paper section 2.1).
///
/// A scenario is plain data: it is (de)serialised with serde (TOML files through
/// [`Scenario::load`], [`Scenario::save`], [`Scenario::from_toml_str`] and
/// [`Scenario::to_toml`]; unknown keys are rejected) and checked by
/// [`Scenario::check`], which returns the [`ValidScenario`](crate::ValidScenario) a
/// [`PursuitGame`](crate::PursuitGame) runs. Loading only parses, so a scenario read
/// from a file can still be edited before its one check.
///
/// Truth and knowledge are kept apart. `speed` of a pursuer is its *nominal* speed
/// `v_p`, the number the paper quotes; what the simulation really moves it at and
/// what it believes about itself and the evader follow from [`Scenario::delta_v`]
/// (the paper's named speed error) or from its own [`PursuerSpec::model_error`]; see
/// [`Scenario::pursuer_speeds`].
///
/// ```
/// use skfacl_pursuit_game::{DvReading, Scenario};
///
/// let s = Scenario::case1().with_speed_error(DvReading::EstimateOwn, 0.3);
/// let valid = s.clone().check()?;
/// let speeds = valid.pursuer_speeds();
/// assert_eq!(speeds[0].true_speed, 45.0);
/// assert!((speeds[0].believed_speed - 58.5).abs() < 1e-12); // (1 + 0.3) * 45
/// let back = Scenario::from_toml_str(&s.to_toml()?)?;
/// assert_eq!(back, s);
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Time step `dt` (s) of eq. (1); default 1.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Episode length (s); default 200. The episode lasts `floor(horizon / dt)` steps
    /// (with a 1e-9 step tolerance, so 200 / 1 and 20 / 0.1 both give whole steps).
    #[serde(default = "default_horizon")]
    pub horizon: f64,
    /// Capture distance `d_c` (section 2.1). `None` (the default) runs every episode
    /// to the horizon, as the paper's minimum-distance results do.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capture_distance: Option<f64>,
    /// How capture is tested when [`Scenario::capture_distance`] is set.
    #[serde(default)]
    pub capture_check: CaptureCheck,
    /// The evader's mission (the duel's rules, see [`Goal`]): reaching the goal ends
    /// the episode and pays the evader its miss. `None` (the default): no goal, as in
    /// the paper's cases.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<Goal>,
    /// The paper's named speed error `Delta v`, applied to every pursuer that has no
    /// [`PursuerSpec::model_error`] of its own. Default: no error.
    #[serde(default)]
    pub delta_v: DeltaV,
    /// Optional random perturbation of the start state, drawn by `reset(seed)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_noise: Option<StartNoise>,
    /// The evader `E_0`.
    pub evader: EvaderSpec,
    /// The pursuers `P_0, P_1, ...` (at least one).
    pub pursuers: Vec<PursuerSpec>,
}

/// Start state and behaviour of the evader.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaderSpec {
    /// Start position `(x_E0, y_E0)`, written `[x, y]` in TOML.
    #[serde(with = "xy")]
    pub position: Point2<f64>,
    /// Start heading `theta_E0` (rad, counter-clockwise from +x).
    pub heading: f64,
    /// Constant speed `v_e` (the truth; every pursuer measures it, section 2.1
    /// assumption 2, unless its model error says otherwise).
    pub speed: f64,
    /// How the evader picks its heading; default a straight line.
    #[serde(default)]
    pub behaviour: BehaviourSpec,
}

/// Start state, nominal speed and optional model error of one pursuer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PursuerSpec {
    /// Start position `(x_Pi, y_Pi)`, written `[x, y]` in TOML.
    #[serde(with = "xy")]
    pub position: Point2<f64>,
    /// Start heading `theta_Pi` (rad).
    pub heading: f64,
    /// Nominal speed `v_p`: the paper's constant pursuer speed.
    pub speed: f64,
    /// This pursuer's own model error. When set it *replaces* the scenario-wide
    /// [`Scenario::delta_v`] for this pursuer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model_error: Option<ModelError>,
}

/// Builder setters that each set one field of `self` and return it: `name(arg:
/// Type) => field.path;`, each with its own docs.
macro_rules! field_setters {
    ($($(#[$doc:meta])* $name:ident($arg:ident: $ty:ty) => $($field:ident).+;)*) => {$(
        $(#[$doc])*
        #[must_use]
        pub fn $name(mut self, $arg: $ty) -> Self {
            self.$($field).+ = $arg;
            self
        }
    )*};
}

impl Scenario {
    /// Sets the scenario-wide named speed error (`reading`, fraction `dv`). Checked
    /// by [`Scenario::check`], not here.
    #[must_use]
    pub fn with_speed_error(mut self, reading: DvReading, fraction: f64) -> Self {
        self.delta_v = DeltaV { reading, fraction };
        self
    }

    field_setters! {
        /// Sets (or clears) the capture distance.
        with_capture_distance(capture_distance: Option<f64>) => capture_distance;
        /// Sets (or clears) the start perturbation.
        with_start_noise(start_noise: Option<StartNoise>) => start_noise;
        /// Sets the time step (s).
        with_dt(dt: f64) => dt;
        /// Sets the horizon (s).
        with_horizon(horizon: f64) => horizon;
        /// Sets the evader's behaviour.
        with_evader_behaviour(behaviour: BehaviourSpec) => evader.behaviour;
        /// Sets (or clears) the evader's goal.
        with_goal(goal: Option<Goal>) => goal;
    }

    /// Number of steps of an episode that is not ended early by a capture:
    /// `floor(horizon / dt)` with a tolerance of 1e-9 step. Meaningful for a valid
    /// scenario only ([`ValidScenario::num_steps`](crate::ValidScenario::num_steps)).
    pub fn num_steps(&self) -> usize {
        // Saturating float-to-int cast: an absurd ratio gives usize::MAX, not UB.
        (self.horizon / self.dt + 1e-9).floor() as usize
    }

    /// Resolves every pursuer's true and believed speeds (truth versus knowledge).
    ///
    /// A pursuer with its own [`PursuerSpec::model_error`] uses it; the others use
    /// [`DeltaV::model_error`] of [`Scenario::delta_v`]. Fails when a resolved speed
    /// is not positive, naming it (`pursuers[0].believed_evader_speed = -1`).
    pub fn pursuer_speeds(&self) -> Result<Vec<PursuerSpeeds>, Error> {
        self.pursuers
            .iter()
            .enumerate()
            .map(|(i, p)| self.resolve_speeds(i, p))
            .collect()
    }

    pub(crate) fn resolve_speeds(
        &self,
        index: usize,
        pursuer: &PursuerSpec,
    ) -> Result<PursuerSpeeds, Error> {
        let error = pursuer
            .model_error
            .unwrap_or_else(|| self.delta_v.model_error(pursuer.speed));
        let speeds = PursuerSpeeds {
            true_speed: error.actuation.apply(pursuer.speed),
            believed_speed: error.own_estimate.apply(pursuer.speed),
            believed_evader_speed: error.evader_estimate.apply(self.evader.speed),
        };
        let prefix = format!("pursuers[{index}]");
        positive(&format!("{prefix}.true_speed"), speeds.true_speed)?;
        positive(&format!("{prefix}.believed_speed"), speeds.believed_speed)?;
        positive(
            &format!("{prefix}.believed_evader_speed"),
            speeds.believed_evader_speed,
        )?;
        Ok(speeds)
    }
}

#[cfg(test)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::speeds::SpeedDistortion;

    #[test]
    fn dv_readings_give_the_documented_speeds() {
        // Hand values for v_p = 45, v_e = 50, dv = 0.3.
        let cases = [
            (DvReading::Actuation, [31.5, 45.0, 50.0]),
            (DvReading::EstimateOwn, [45.0, 58.5, 50.0]),
            (DvReading::EstimateEvader, [45.0, 45.0, 36.5]),
        ];
        for (reading, [t, b, e]) in cases {
            let speeds = Scenario::case1()
                .with_speed_error(reading, 0.3)
                .pursuer_speeds()
                .unwrap();
            for s in speeds {
                assert!((s.true_speed - t).abs() < 1e-12, "{reading:?} {s:?}");
                assert!((s.believed_speed - b).abs() < 1e-12, "{reading:?} {s:?}");
                assert!(
                    (s.believed_evader_speed - e).abs() < 1e-12,
                    "{reading:?} {s:?}"
                );
                // Every reading is optimistic: believed ratio v_p/v_e above the true one.
                assert!(s.believed_speed / s.believed_evader_speed >= s.true_speed / 50.0);
            }
        }
        // dv = 0: truth equals knowledge whatever the reading.
        for reading in [
            DvReading::Actuation,
            DvReading::EstimateOwn,
            DvReading::EstimateEvader,
        ] {
            let s = Scenario::case1()
                .with_speed_error(reading, 0.0)
                .pursuer_speeds()
                .unwrap();
            assert_eq!(
                s[1],
                PursuerSpeeds {
                    true_speed: 45.0,
                    believed_speed: 45.0,
                    believed_evader_speed: 50.0
                }
            );
        }
    }

    #[test]
    fn own_model_error_replaces_delta_v() {
        let mut s = Scenario::case2();
        s.pursuers[1].model_error = Some(ModelError {
            actuation: SpeedDistortion {
                factor: 1.0,
                offset: -5.0,
            },
            own_estimate: SpeedDistortion::IDENTITY,
            evader_estimate: SpeedDistortion {
                factor: 1.1,
                offset: 0.0,
            },
        });
        let speeds = s.pursuer_speeds().unwrap();
        assert!((speeds[0].true_speed - 31.5).abs() < 1e-12);
        assert_eq!(speeds[1].true_speed, 40.0);
        assert_eq!(speeds[1].believed_speed, 45.0);
        assert!((speeds[1].believed_evader_speed - 55.0).abs() < 1e-12);
    }

    #[test]
    fn step_count_absorbs_rounding() {
        let s = Scenario::case1().with_dt(0.1).with_horizon(20.0);
        assert_eq!(s.num_steps(), 200);
        assert_eq!(
            Scenario::case1()
                .with_dt(3.0)
                .with_horizon(10.0)
                .num_steps(),
            3
        );
        assert_eq!(
            Scenario::case1().with_dt(1.0).with_horizon(1.0).num_steps(),
            1
        );
    }
}
