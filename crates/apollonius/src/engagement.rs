//! The engagement: what a guide law sees.

use std::f64::consts::PI;

use nalgebra::{Point2, Vector2};

use crate::Error;
use crate::angle::{heading_vector, wrap_angle};
use crate::error::{check_overflow, check_overflow_xy};
use crate::geometry::{ApolloniusCircle, CaptureCone, Intercept};

/// What a guide law sees: the engagement as the pursuer believes it.
///
/// Positions are in any consistent length unit, headings in radians measured
/// counter-clockwise from the +x axis (the paper's `theta`), speeds in length per
/// time and `dt` in time. The speeds are the pursuer's *beliefs* (`v_p hat`,
/// `v_e hat` of section 4.2), not necessarily the true ones.
///
/// The helper methods without `Result` ([`distance`](Self::distance),
/// [`line_of_sight`](Self::line_of_sight), [`alpha`](Self::alpha), ...) are plain
/// arithmetic: NaN in, NaN out. Call [`check`](Self::check) first when the values
/// come from a user; every [`GuideLaw`](crate::GuideLaw) in this crate does.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Engagement {
    /// Pursuer position `(x_P, y_P)`.
    pub pursuer: Point2<f64>,
    /// Pursuer's current heading (needed by proportional navigation).
    pub pursuer_heading: f64,
    /// Evader position `(x_E, y_E)`.
    pub evader: Point2<f64>,
    /// Evader heading `theta_E`.
    pub evader_heading: f64,
    /// Believed own speed `v_p hat`.
    pub pursuer_speed: f64,
    /// Believed evader speed `v_e hat`.
    pub evader_speed: f64,
    /// Time step `dt` (the paper's `Delta t`).
    pub dt: f64,
}

/// The line of sight of a checked engagement with distinct positions.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sight {
    /// Unit vector from pursuer to evader.
    pub unit: Vector2<f64>,
    /// `|PE|`, finite and > 0.
    pub distance: f64,
    /// `beta`, the angle of `unit`.
    pub beta: f64,
}

impl Engagement {
    /// Checks that every field is finite, that both speeds and `dt` are `>= 0`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming the first non-finite field (`"pursuer.x"`,
    /// `"pursuer.y"`, `"pursuer_heading"`, `"evader.x"`, `"evader.y"`,
    /// `"evader_heading"`, `"pursuer_speed"`, `"evader_speed"`, `"dt"`), then
    /// [`Error::Negative`] for a negative speed or `dt`.
    #[inline]
    pub fn check(&self) -> Result<(), Error> {
        // One test for the common case: `v * 0` is `+-0` for a finite `v` and NaN for
        // NaN or an infinity, so the sum is zero exactly when every field is finite
        // (NaN fails every comparison below as well). The field-by-field pass only
        // runs to name the offending field.
        let probe = (self.pursuer.x * 0.0 + self.pursuer.y * 0.0)
            + (self.pursuer_heading * 0.0 + self.evader.x * 0.0)
            + (self.evader.y * 0.0 + self.evader_heading * 0.0)
            + (self.pursuer_speed * 0.0 + self.evader_speed * 0.0)
            + self.dt * 0.0;
        if probe == 0.0 && self.pursuer_speed >= 0.0 && self.evader_speed >= 0.0 && self.dt >= 0.0 {
            return Ok(());
        }
        self.check_fields()
    }

    /// [`check`](Self::check), one field at a time, in the documented order.
    #[cold]
    fn check_fields(&self) -> Result<(), Error> {
        let fields = [
            ("pursuer.x", self.pursuer.x),
            ("pursuer.y", self.pursuer.y),
            ("pursuer_heading", self.pursuer_heading),
            ("evader.x", self.evader.x),
            ("evader.y", self.evader.y),
            ("evader_heading", self.evader_heading),
            ("pursuer_speed", self.pursuer_speed),
            ("evader_speed", self.evader_speed),
            ("dt", self.dt),
        ];
        for (field, value) in fields {
            if !value.is_finite() {
                return Err(Error::NonFinite { field, value });
            }
        }
        for (field, value) in [
            ("pursuer_speed", self.pursuer_speed),
            ("evader_speed", self.evader_speed),
            ("dt", self.dt),
        ] {
            if value < 0.0 {
                return Err(Error::Negative { field, value });
            }
        }
        Ok(())
    }

    /// `E - P`, the line-of-sight vector.
    #[inline]
    #[must_use]
    pub fn relative_position(&self) -> Vector2<f64> {
        self.evader - self.pursuer
    }

    /// `d = |EP|`, computed with `hypot` so it does not overflow before the result
    /// does.
    #[must_use]
    pub fn distance(&self) -> f64 {
        let r = self.relative_position();
        skfacl_lanes::hypot(r.x, r.y)
    }

    /// `beta = atan2(y_E - y_P, x_E - x_P)`, the line-of-sight angle (section 4.1).
    /// Wrapped to `(-pi, pi]`. For coincident positions this is `atan2(0, 0) = 0`,
    /// which means nothing.
    #[must_use]
    pub fn line_of_sight(&self) -> f64 {
        let r = self.relative_position();
        wrap_angle(skfacl_lanes::atan2(r.y, r.x))
    }

    /// `alpha = wrap(beta + pi - theta_E)`, signed, in `(-pi, pi]`: the angle at the
    /// evader between the direction `E -> P` and the evader's heading. The paper
    /// writes the evader heading as `beta - alpha + pi` (section 4.1); `alpha = 0`
    /// is an evader flying straight at the pursuer, `|alpha| = pi` one flying
    /// directly away.
    #[must_use]
    pub fn alpha(&self) -> f64 {
        wrap_angle(self.line_of_sight() + PI - self.evader_heading)
    }

    /// `zeta = v_p hat / v_e hat` (eq. 13). `+inf` for a stationary evader, NaN when
    /// both speeds are zero.
    #[must_use]
    pub fn speed_ratio(&self) -> f64 {
        self.pursuer_speed / self.evader_speed
    }

    /// The pursuer's velocity vector from `pursuer_heading` and `pursuer_speed`.
    #[must_use]
    pub fn pursuer_velocity(&self) -> Vector2<f64> {
        heading_vector(self.pursuer_heading) * self.pursuer_speed
    }

    /// The evader's velocity vector from `evader_heading` and `evader_speed`.
    #[must_use]
    pub fn evader_velocity(&self) -> Vector2<f64> {
        heading_vector(self.evader_heading) * self.evader_speed
    }

    /// `lambda_dot = (r x v_rel) / |r|^2`, the line-of-sight rate from the *current*
    /// relative velocity `v_rel = v_E - v_P` (pursuer velocity from
    /// `pursuer_heading`). NaN for coincident positions.
    #[must_use]
    pub fn line_of_sight_rate(&self) -> f64 {
        let r = self.relative_position();
        let d = skfacl_lanes::hypot(r.x, r.y);
        let unit = r / d;
        let v_rel = self.evader_velocity() - self.pursuer_velocity();
        (unit.x * v_rel.y - unit.y * v_rel.x) / d
    }

    /// The capture cone for the believed speeds (eqs. 17-18).
    ///
    /// # Errors
    /// As [`check`](Self::check); [`Error::ZeroSpeed`] (`"evader_speed"`) when both
    /// speeds are zero, so that `zeta` is undefined.
    pub fn capture_cone(&self) -> Result<CaptureCone, Error> {
        self.check()?;
        CaptureCone::from_speeds(self.pursuer_speed, self.evader_speed)
    }

    /// Whether the evader's heading lies in the capture cone, i.e. whether a
    /// straight-line intercept exists. Coincident positions count as captured.
    ///
    /// # Errors
    /// As [`capture_cone`](Self::capture_cone), plus [`Error::Overflow`] when
    /// `E - P` overflows.
    pub fn can_intercept(&self) -> Result<bool, Error> {
        let cone = self.capture_cone()?;
        Ok(match self.bearing()? {
            None => true,
            Some(sight) => cone.contains_alpha(wrap_angle(sight.beta + PI - self.evader_heading)),
        })
    }

    /// The earliest point `U` where a pursuer flying straight at `pursuer_speed`
    /// meets the evader flying straight at `evader_speed` along `evader_heading`,
    /// with the time to get there; `None` when no such point exists.
    ///
    /// Closed form: `|E + v_e t u_E - P| = v_p t` is the quadratic
    /// `(v_e^2 - v_p^2) t^2 + 2 (r . v_E) t + |r|^2 = 0` with `r = E - P`. It is
    /// solved in units scaled by `|r|` and `max(v_p, v_e)` (so huge coordinates and
    /// speeds do not overflow) and with the cancellation-free form of the root. This
    /// derivation uses vectors only, not the angles of eq. 21, so the two check each
    /// other. Coincident positions give `U = E` at time 0.
    ///
    /// # Errors
    /// As [`check`](Self::check); [`Error::Overflow`] when `E - P`, the time or the
    /// point does not fit in an `f64`.
    pub fn intercept(&self) -> Result<Option<Intercept>, Error> {
        self.check()?;
        let Some(sight) = self.sight()? else {
            return Ok(Some(Intercept {
                point: self.evader,
                time: 0.0,
            }));
        };
        let v = self.pursuer_speed.max(self.evader_speed);
        if v == 0.0 {
            return Ok(None);
        }
        let q_e = self.evader_speed / v;
        let q_p = self.pursuer_speed / v;
        let w = heading_vector(self.evader_heading) * q_e;
        // Time in units of d / v: (q_e^2 - q_p^2) tau^2 + 2 hb tau + 1 = 0.
        let a = (q_e - q_p) * (q_e + q_p);
        let hb = sight.unit.dot(&w);
        let disc = hb * hb - a;
        if disc < 0.0 {
            return Ok(None);
        }
        let root = disc.sqrt();
        let tau = if hb <= 0.0 {
            // Earliest positive root, written as 1 / (...) so nothing cancels.
            let den = root - hb;
            if den <= 0.0 {
                return Ok(None);
            }
            1.0 / den
        } else if a < 0.0 {
            // The evader moves away but is slower: the one positive root.
            (hb + root) / -a
        } else {
            return Ok(None);
        };
        let reach = tau * sight.distance;
        let time = reach / v;
        let point = self.evader + w * reach;
        check_overflow("intercept time", time)?;
        check_overflow_xy("intercept point", point.x, point.y)?;
        Ok(Some(Intercept { point, time }))
    }

    /// The Apollonius circle of this pursuer and evader for `zeta = v_p hat / v_e hat`.
    ///
    /// # Errors
    /// As [`check`](Self::check); [`Error::ZeroSpeed`] when `evader_speed` is zero
    /// (`zeta` would be infinite); otherwise as [`ApolloniusCircle::new`].
    pub fn apollonius_circle(&self) -> Result<ApolloniusCircle, Error> {
        self.check()?;
        if self.evader_speed == 0.0 {
            return Err(Error::ZeroSpeed {
                field: "evader_speed",
                value: self.evader_speed,
            });
        }
        ApolloniusCircle::new(self.pursuer, self.evader, self.speed_ratio())
    }

    /// The line of sight of a checked engagement; `None` when the positions coincide.
    pub(crate) fn sight(&self) -> Result<Option<Sight>, Error> {
        Ok(self.bearing()?.map(|bearing| {
            let distance = bearing.distance();
            Sight {
                unit: bearing.relative / distance,
                distance,
                beta: bearing.beta,
            }
        }))
    }

    /// `E - P` when both components are finite and not both zero; `None` when the
    /// positions coincide (for finite components, the distance is 0 exactly then).
    #[inline]
    fn distinct_relative_position(&self) -> Result<Option<Vector2<f64>>, Error> {
        let r = self.relative_position();
        check_overflow("evader.x - pursuer.x", r.x)?;
        check_overflow("evader.y - pursuer.y", r.y)?;
        Ok((r.x != 0.0 || r.y != 0.0).then_some(r))
    }

    /// As [`sight`](Self::sight), without the angle: the unit vector and the distance,
    /// which is `sqrt(x^2 + y^2)` where that can neither overflow nor lose precision
    /// to underflow (components up to `1e150` in size, the larger at least `1e-150`),
    /// and `hypot` otherwise. The same errors.
    #[inline]
    pub(crate) fn separation(&self) -> Result<Option<Separation>, Error> {
        let Some(r) = self.distinct_relative_position()? else {
            return Ok(None);
        };
        let larger = r.x.abs().max(r.y.abs());
        let distance = if (1e-150..=1e150).contains(&larger) {
            (r.x * r.x + r.y * r.y).sqrt()
        } else {
            skfacl_lanes::hypot(r.x, r.y)
        };
        check_overflow("|evader - pursuer|", distance)?;
        Ok(Some(Separation {
            unit: r / distance,
            distance,
        }))
    }

    /// As [`sight`](Self::sight), without the distance and the unit vector (and so
    /// without `hypot` unless the distance may overflow); the same errors.
    #[inline]
    pub(crate) fn bearing(&self) -> Result<Option<Bearing>, Error> {
        let Some(r) = self.distinct_relative_position()? else {
            return Ok(None);
        };
        // Below `f64::MAX / 2` per component the norm is at most `0.71 f64::MAX`.
        if r.x.abs().max(r.y.abs()) > f64::MAX / 2.0 {
            let distance = skfacl_lanes::hypot(r.x, r.y);
            check_overflow("|evader - pursuer|", distance)?;
        }
        let raw_beta = skfacl_lanes::atan2(r.y, r.x);
        Ok(Some(Bearing {
            relative: r,
            // atan2 can return -pi itself (y = -0 or y/x below the rounding of pi).
            beta: wrap_angle(raw_beta),
            raw_beta,
        }))
    }
}

/// The unit line of sight and the distance of a checked engagement with distinct
/// positions.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Separation {
    /// Unit vector from pursuer to evader.
    pub unit: Vector2<f64>,
    /// `|PE|`, finite and > 0.
    pub distance: f64,
}

/// The line of sight of a checked engagement with distinct positions whose distance
/// fits in an `f64`, before the distance is computed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bearing {
    /// `E - P`, finite and not zero.
    pub relative: Vector2<f64>,
    /// `beta`, the angle of `relative`, in `(-pi, pi]`.
    pub beta: f64,
    /// `atan2` itself, which may be `-pi` (what `heading_and_line_of_sight` reports).
    pub raw_beta: f64,
}

impl Bearing {
    /// `|PE|`, finite and > 0 (`hypot`, as [`Engagement::distance`]).
    #[inline]
    pub fn distance(&self) -> f64 {
        skfacl_lanes::hypot(self.relative.x, self.relative.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Engagement {
        Engagement {
            pursuer: Point2::new(0.0, 0.0),
            pursuer_heading: 0.0,
            evader: Point2::new(3.0, 4.0),
            evader_heading: 1.0,
            pursuer_speed: 45.0,
            evader_speed: 50.0,
            dt: 0.1,
        }
    }

    /// A pursuer at the origin and an evader at `(100, 0)` flying `evader_heading`.
    fn on_x_axis(evader_heading: f64, pursuer_speed: f64, evader_speed: f64) -> Engagement {
        Engagement {
            pursuer: Point2::origin(),
            pursuer_heading: 0.0,
            evader: Point2::new(100.0, 0.0),
            evader_heading,
            pursuer_speed,
            evader_speed,
            dt: 0.1,
        }
    }

    #[test]
    fn check_names_the_first_bad_field() {
        let mut e = sample();
        e.evader.y = f64::NAN;
        match e.check() {
            Err(Error::NonFinite { field, value }) => {
                assert_eq!(field, "evader.y");
                assert!(value.is_nan());
            }
            other => panic!("{other:?}"),
        }
        let mut e = sample();
        e.dt = f64::INFINITY;
        assert_eq!(
            e.check(),
            Err(Error::NonFinite {
                field: "dt",
                value: f64::INFINITY
            })
        );
        let mut e = sample();
        e.pursuer_speed = -1.0;
        assert_eq!(
            e.check(),
            Err(Error::Negative {
                field: "pursuer_speed",
                value: -1.0
            })
        );
        assert_eq!(sample().check(), Ok(()));
    }

    #[test]
    fn check_names_every_field() {
        type Field = (&'static str, fn(&mut Engagement) -> &mut f64);
        let fields: [Field; 9] = [
            ("pursuer.x", |e| &mut e.pursuer.x),
            ("pursuer.y", |e| &mut e.pursuer.y),
            ("pursuer_heading", |e| &mut e.pursuer_heading),
            ("evader.x", |e| &mut e.evader.x),
            ("evader.y", |e| &mut e.evader.y),
            ("evader_heading", |e| &mut e.evader_heading),
            ("pursuer_speed", |e| &mut e.pursuer_speed),
            ("evader_speed", |e| &mut e.evader_speed),
            ("dt", |e| &mut e.dt),
        ];
        for (name, field) in fields {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut e = sample();
                *field(&mut e) = bad;
                match e.check() {
                    Err(Error::NonFinite { field, value }) => {
                        assert_eq!(field, name);
                        assert_eq!(value.to_bits(), bad.to_bits());
                    }
                    other => panic!("{name} = {bad}: {other:?}"),
                }
            }
            // Huge and negative finite values.
            let mut e = sample();
            *field(&mut e) = -f64::MAX;
            let signed = ["pursuer_speed", "evader_speed", "dt"].contains(&name);
            assert_eq!(e.check().is_err(), signed, "{name} = -MAX: {:?}", e.check());
            *field(&mut e) = -0.0;
            assert_eq!(e.check(), Ok(()), "{name} = -0");
        }
        // A NaN before a negative speed is reported first, as documented.
        let mut e = sample();
        e.pursuer_speed = -1.0;
        e.dt = f64::NAN;
        assert!(matches!(
            e.check(),
            Err(Error::NonFinite { field: "dt", .. })
        ));
    }

    #[test]
    fn helpers_match_hand_values() {
        let e = sample();
        assert!((e.distance() - 5.0).abs() < 1e-12);
        assert!((e.line_of_sight() - 4.0_f64.atan2(3.0)).abs() < 1e-15);
        assert!((e.speed_ratio() - 0.9).abs() < 1e-15);
        let expected_alpha = wrap_angle(4.0_f64.atan2(3.0) + PI - 1.0);
        assert!((e.alpha() - expected_alpha).abs() < 1e-15);
    }

    #[test]
    fn los_rate_of_a_crossing_target() {
        // Evader at (10, 0) moving +y at 2, pursuer still: lambda_dot = 2 / 10.
        let e = Engagement {
            pursuer: Point2::origin(),
            pursuer_heading: 0.0,
            evader: Point2::new(10.0, 0.0),
            evader_heading: PI / 2.0,
            pursuer_speed: 0.0,
            evader_speed: 2.0,
            dt: 0.1,
        };
        assert!((e.line_of_sight_rate() - 0.2).abs() < 1e-15);
    }

    #[test]
    fn sight_rejects_overflowing_difference() {
        let mut e = sample();
        e.pursuer = Point2::new(-f64::MAX, 0.0);
        e.evader = Point2::new(f64::MAX, 0.0);
        assert!(matches!(e.sight(), Err(Error::Overflow { .. })));
        // Finite components whose norm overflows are caught too.
        e.pursuer = Point2::new(-f64::MAX / 2.0, -f64::MAX / 2.0);
        e.evader = Point2::new(f64::MAX / 2.0, f64::MAX / 2.0);
        assert!(matches!(e.sight(), Err(Error::Overflow { .. })));
    }

    #[test]
    fn intercept_head_on_by_hand() {
        // P at 0, E at (100, 0) flying -x at 30, pursuer speed 20: they close at 50,
        // meet after 2 at x = 40.
        let e = on_x_axis(PI, 20.0, 30.0);
        let hit = e.intercept().unwrap().unwrap();
        assert!((hit.time - 2.0).abs() < 1e-12);
        assert!((hit.point.x - 40.0).abs() < 1e-10);
        assert!(hit.point.y.abs() < 1e-10);
    }

    #[test]
    fn intercept_of_a_slower_fleeing_evader() {
        // E at (100, 0) flying +x at 10, pursuer at 30: closes at 20, t = 5, x = 150.
        let e = on_x_axis(0.0, 30.0, 10.0);
        let hit = e.intercept().unwrap().unwrap();
        assert!((hit.time - 5.0).abs() < 1e-12);
        assert!((hit.point.x - 150.0).abs() < 1e-10);
    }

    #[test]
    fn no_intercept_of_a_faster_fleeing_evader_or_equal_speed_runner() {
        let mut e = on_x_axis(0.0, 30.0, 40.0);
        assert_eq!(e.intercept(), Ok(None));
        e.evader_speed = 30.0;
        assert_eq!(e.intercept(), Ok(None));
        // Equal speeds, evader crossing at right angles: never closes.
        e.evader_heading = PI / 2.0;
        assert_eq!(e.intercept(), Ok(None));
        // Nobody moves.
        e.pursuer_speed = 0.0;
        e.evader_speed = 0.0;
        assert_eq!(e.intercept(), Ok(None));
    }

    #[test]
    fn intercept_at_coincidence_is_immediate() {
        let mut e = sample();
        e.evader = e.pursuer;
        let hit = e.intercept().unwrap().unwrap();
        assert_eq!(hit.time, 0.0);
        assert_eq!(hit.point, e.pursuer);
        assert_eq!(e.can_intercept(), Ok(true));
    }
}
