//! State features: what a pursuer's learner sees (paper section 4.2).

use crate::Error;
use skfacl_pursuit_game::{Observation, wrap_angle};
use std::f64::consts::PI;

/// Maps an observation to one agent's learner state.
///
/// One instance per agent; it may keep what it needs from the previous step (for
/// example, the previous angle for a rate). [`FeatureMap::reset`] is called with the
/// first observation of every episode.
///
/// `O` is the environment's observation type; the built-in [`Features`] read the
/// pursuit game's [`Observation`], and a user's feature map can read any other.
/// The `pursuer` argument is the index of the agent in the observation.
///
/// `O` has no default, so a map that forgets it is refused where it is written
/// (E0107, "missing generics for trait `FeatureMap`"), not later at the trainer:
///
/// ```compile_fail,E0107
/// struct Constant;
///
/// impl sk_facl::FeatureMap for Constant {
///     fn dim(&self) -> usize {
///         1
///     }
///     fn reset(&mut self, _: &skfacl_pursuit_game::Observation, _: usize) {}
///     fn features(&mut self, _: &skfacl_pursuit_game::Observation, _: usize, out: &mut [f64]) {
///         out[0] = 1.0;
///     }
/// }
/// ```
pub trait FeatureMap<O: ?Sized> {
    /// Length of the state vector.
    fn dim(&self) -> usize;
    /// Starts an episode at `obs` for pursuer `pursuer`.
    fn reset(&mut self, obs: &O, pursuer: usize);
    /// Writes pursuer `pursuer`'s state at `obs` into `out` (length [`dim`]).
    ///
    /// [`dim`]: FeatureMap::dim
    fn features(&mut self, obs: &O, pursuer: usize, out: &mut [f64]);

    /// As [`FeatureMap::features`], given the line-of-sight angle
    /// `atan2(y_E - y_P, x_E - x_P)` at `obs` when the guide law already computed it
    /// (see `GuideLaw::heading_and_line_of_sight`). The result must be that of
    /// [`FeatureMap::features`], bit for bit; the default ignores the hint.
    fn features_with_line_of_sight(
        &mut self,
        obs: &O,
        pursuer: usize,
        line_of_sight: Option<f64>,
        out: &mut [f64],
    ) {
        let _ = line_of_sight;
        self.features(obs, pursuer, out);
    }
}

/// Which angle `s2` measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AngleFeature {
    /// The paper's reading: `s2 = wrap(theta_P - theta_E) / pi`, the heading-angle
    /// difference between pursuer and evader. `theta_P` is the heading flown over the
    /// last step, i.e. the action just taken.
    #[default]
    Heading,
    /// Geometry only: `s2 = wrap(beta - theta_E) / pi`, the line-of-sight angle
    /// relative to the evader's heading. It does not contain the pursuer's own last
    /// action.
    LineOfSight,
}

/// Scales of the paper's three inputs.
///
/// The paper fixes the universes (`s1` in `[-10, 10]`, `s2` and `s3` in `[-1, 1]`)
/// but not the scales; these defaults make each input sweep its universe during the
/// Case 2 chase (see `docs/paper-mapping.md`):
/// - `s1 = (d - distance_offset) / distance_scale`: `d` from 2000 down to 0 spans
///   `[10, -10]`; larger distances saturate at "positive far".
/// - `s2 = angle / pi` (already in `[-1, 1]`).
/// - `s3 = (change of the s2 angle over one step) / rate_scale`.
///
/// Values outside the universes are clamped to them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FeatureParams {
    /// Which angle `s2` measures.
    pub angle: AngleFeature,
    /// Distance mapped to `s1 = 0` ("close" peaks here).
    pub distance_offset: f64,
    /// Distance per unit of `s1`.
    pub distance_scale: f64,
    /// Angle change per step (rad) mapped to `s3 = 1`.
    pub rate_scale: f64,
}

impl Default for FeatureParams {
    fn default() -> Self {
        Self {
            angle: AngleFeature::Heading,
            distance_offset: 1000.0,
            distance_scale: 100.0,
            rate_scale: 0.2,
        }
    }
}

impl FeatureParams {
    /// Validates the scales.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite offset or a scale that is not
    /// finite and positive.
    pub fn check(&self) -> Result<Features, Error> {
        check_scales(self.distance_offset, self.distance_scale, self.rate_scale)?;
        Ok(Features {
            params: *self,
            previous_angle: 0.0,
        })
    }
}

/// The checks of a distance offset, a distance scale and a rate scale, named as
/// the fields of a configuration's `features`.
pub(crate) fn check_scales(offset: f64, distance_scale: f64, rate_scale: f64) -> Result<(), Error> {
    if !offset.is_finite() {
        return Err(Error::InvalidParameter {
            field: "features.distance_offset",
            value: offset,
            reason: "must be finite",
        });
    }
    for (field, value) in [
        ("features.distance_scale", distance_scale),
        ("features.rate_scale", rate_scale),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(Error::InvalidParameter {
                field,
                value,
                reason: "must be finite and > 0",
            });
        }
    }
    Ok(())
}

/// Writes a three-input state: a distance, an angle (rad) and its change over one
/// step (rad; from `previous_angle`, which becomes `angle`), each scaled to its
/// universe and clamped to it (section 4.2).
#[inline]
pub(crate) fn write_state(
    (offset, distance_scale, rate_scale): (f64, f64, f64),
    distance: f64,
    angle: f64,
    previous_angle: &mut f64,
    out: &mut [f64],
) {
    let rate = wrap_angle(angle - *previous_angle);
    *previous_angle = angle;
    out[0] = ((distance - offset) / distance_scale).clamp(DISTANCE_UNIVERSE.0, DISTANCE_UNIVERSE.1);
    out[1] = (angle / PI).clamp(ANGLE_UNIVERSE.0, ANGLE_UNIVERSE.1);
    out[2] = (rate / rate_scale).clamp(ANGLE_UNIVERSE.0, ANGLE_UNIVERSE.1);
}

/// The paper's three-input state `[s1, s2, s3]` (section 4.2), with validated scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Features {
    params: FeatureParams,
    previous_angle: f64,
}

impl Default for Features {
    fn default() -> Self {
        Self {
            params: FeatureParams::default(),
            previous_angle: 0.0,
        }
    }
}

/// Universe of `s1`.
pub const DISTANCE_UNIVERSE: (f64, f64) = (-10.0, 10.0);
/// Universe of `s2` and `s3`.
pub const ANGLE_UNIVERSE: (f64, f64) = (-1.0, 1.0);

impl Features {
    /// The parameters.
    pub fn params(&self) -> &FeatureParams {
        &self.params
    }

    /// The angle of `s2` before scaling; `line_of_sight` is `atan2` of `E - P` when
    /// the caller has it (the same bits as computing it here).
    #[inline]
    fn angle(&self, obs: &Observation, pursuer: usize, line_of_sight: Option<f64>) -> f64 {
        let p = &obs.pursuers[pursuer];
        let reference = match self.params.angle {
            AngleFeature::Heading => p.heading,
            AngleFeature::LineOfSight => line_of_sight.unwrap_or_else(|| {
                let los = obs.evader.position - p.position;
                skfacl_lanes::atan2(los.y, los.x)
            }),
        };
        wrap_angle(reference - obs.evader.heading)
    }

    #[inline]
    fn fill(
        &mut self,
        obs: &Observation,
        pursuer: usize,
        line_of_sight: Option<f64>,
        out: &mut [f64],
    ) {
        let p = &self.params;
        let scales = (p.distance_offset, p.distance_scale, p.rate_scale);
        let distance = obs.pursuers[pursuer].distance;
        let angle = self.angle(obs, pursuer, line_of_sight);
        write_state(scales, distance, angle, &mut self.previous_angle, out);
    }
}

impl FeatureMap<Observation> for Features {
    fn dim(&self) -> usize {
        3
    }

    fn reset(&mut self, obs: &Observation, pursuer: usize) {
        self.previous_angle = self.angle(obs, pursuer, None);
    }

    #[inline]
    fn features(&mut self, obs: &Observation, pursuer: usize, out: &mut [f64]) {
        self.fill(obs, pursuer, None, out);
    }

    /// Uses the guide's line of sight instead of a second `atan2`.
    #[inline]
    fn features_with_line_of_sight(
        &mut self,
        obs: &Observation,
        pursuer: usize,
        line_of_sight: Option<f64>,
        out: &mut [f64],
    ) {
        self.fill(obs, pursuer, line_of_sight, out);
    }
}
