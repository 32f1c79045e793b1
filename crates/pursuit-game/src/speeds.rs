//! Truth versus knowledge of the pursuers' speeds: the paper's named speed error
//! ([`DeltaV`], [`DvReading`]), the general [`ModelError`] and the resolved
//! [`PursuerSpeeds`]. A leaf: it imports no sibling module.

use serde::{Deserialize, Serialize};

/// Which quantity the paper's "`Delta v = 30 % v_p`" perturbs (section 5.1).
///
/// Every reading makes the pursuer *optimistic*: it acts as if it were relatively
/// faster than it is, so its Apollonius circle is too large.
///
/// Scenario files spell the readings `actuation`, `estimate_own` and
/// `estimate_evader` (what [`Scenario::to_toml`] writes); the command line's
/// spellings `estimate-own` and `estimate-evader` are accepted too.
///
/// [`Scenario::to_toml`]: crate::Scenario::to_toml
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DvReading {
    /// Actuation error (the default): the pursuer believes `v_p` and knows `v_e`, but
    /// really moves at `(1 - dv) v_p` (31.5 for `v_p = 45`, `dv = 0.3`).
    #[default]
    Actuation,
    /// Own-speed estimate error: it moves at `v_p` but believes `(1 + dv) v_p`.
    #[serde(alias = "estimate-own")]
    EstimateOwn,
    /// Evader-speed estimate error: it moves at and believes `v_p`, but believes the
    /// evader's speed is `v_e - dv * v_p`.
    #[serde(alias = "estimate-evader")]
    EstimateEvader,
}

/// The paper's named speed error: a [`DvReading`] and the fraction `dv` of `v_p`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeltaV {
    /// Which quantity is perturbed; default [`DvReading::Actuation`].
    #[serde(default)]
    pub reading: DvReading,
    /// `dv` as a fraction of the pursuer's nominal speed, in `[0, 1)`; 0 is Case 1's
    /// "no velocity estimation error", 0.3 is Cases 2 and 3.
    #[serde(default)]
    pub fraction: f64,
}

impl DeltaV {
    /// No speed error (Case 1).
    pub const NONE: Self = Self {
        reading: DvReading::Actuation,
        fraction: 0.0,
    };

    /// The general [`ModelError`] this named error amounts to for a pursuer of
    /// nominal speed `nominal_speed`.
    pub fn model_error(&self, nominal_speed: f64) -> ModelError {
        let dv = self.fraction;
        let mut error = ModelError::default();
        match self.reading {
            DvReading::Actuation => error.actuation.factor = 1.0 - dv,
            DvReading::EstimateOwn => error.own_estimate.factor = 1.0 + dv,
            DvReading::EstimateEvader => error.evader_estimate.offset = -dv * nominal_speed,
        }
        error
    }
}

/// An affine distortion `factor * x + offset` of a speed: `factor` is a
/// multiplicative error, `offset` an additive one. The identity is `factor = 1`,
/// `offset = 0` (the defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedDistortion {
    /// Multiplicative error; default 1.
    #[serde(default = "one")]
    pub factor: f64,
    /// Additive error (same unit as speed); default 0.
    #[serde(default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

impl Default for SpeedDistortion {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl SpeedDistortion {
    /// No distortion.
    pub const IDENTITY: Self = Self {
        factor: 1.0,
        offset: 0.0,
    };

    /// `factor * speed + offset`.
    pub fn apply(&self, speed: f64) -> f64 {
        self.factor * speed + self.offset
    }
}

/// General model error of one pursuer: truth (actuation) and knowledge (estimates)
/// distorted separately.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelError {
    /// True speed = `actuation.apply(v_p)`: what the simulation moves it at.
    #[serde(default)]
    pub actuation: SpeedDistortion,
    /// Believed own speed = `own_estimate.apply(v_p)`.
    #[serde(default)]
    pub own_estimate: SpeedDistortion,
    /// Believed evader speed = `evader_estimate.apply(v_e)`.
    #[serde(default)]
    pub evader_estimate: SpeedDistortion,
}

/// The resolved truth and knowledge of one pursuer's speeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PursuerSpeeds {
    /// Speed the simulation moves the pursuer at.
    pub true_speed: f64,
    /// Speed the pursuer believes it has (hand this to a guide law).
    pub believed_speed: f64,
    /// Speed the pursuer believes the evader has (hand this to a guide law).
    pub believed_evader_speed: f64,
}
