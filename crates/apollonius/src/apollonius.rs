//! The paper's guide law, eq. (24).

use std::f64::consts::PI;

use nalgebra::Vector2;

use crate::angle::heading_vector;
use crate::angle::wrap_angle;
use crate::error::check_finite_non_negative;
use crate::{Engagement, Error, GuideLaw};

/// The suboptimal guided policy of SK-FACL, eq. (24), with the readings below
/// (see `docs/paper-mapping.md`).
///
/// With `beta = atan2(y_E - y_P, x_E - x_P)` (the line of sight),
/// `alpha = wrap(beta + pi - theta_E)` (signed; the paper's evader heading
/// `beta - alpha + pi`), `zeta = v_p hat / v_e hat` and
/// `alpha_max = asin(zeta)` for `zeta < 1`, `pi` otherwise:
///
/// - **intercept branch**, `|alpha| <= alpha_max` — eq. (21):
///   `theta = beta + asin(sin(alpha) / zeta)`, the constant-bearing course to the
///   point `U` of the Apollonius circle. For `zeta >= 1` the argument
///   `|sin(alpha) / zeta| <= 1` keeps this well defined for every `alpha`; it is
///   evaluated as `v_e sin(alpha) / v_p` (no infinite `1 / zeta` for a stationary
///   evader) and clamped to `[-1, 1]` against rounding.
/// - **escape branch**, otherwise — the geometric form of eq. (23):
///   `theta = beta + atan2(s sin(alpha), d - s cos(alpha))` with `d = |EP|` and
///   `s = v_e hat * lead_time`: head for the point `E'` the evader reaches after
///   `lead_time` (Figure 6). `cot^-1[d / (s sin alpha) - cot alpha]` of eq. (23) is
///   the same angle, but `atan2` picks the right quadrant and survives
///   `sin(alpha) = 0`. `lead_time` defaults to the step `dt` (the paper's
///   `Delta t`); `s = 0` gives pure pursuit.
///
/// Eq. (22) repeats eq. (21) by mistake (its text describes eq. 23), and eq. (24)
/// is discontinuous at `|alpha| = alpha_max` for `zeta < 1`: the intercept branch
/// there is `beta +- pi/2`, the escape branch close to `beta` when `s << d`.
/// For `zeta = 1` and `|alpha| >= pi/2` the intercept branch still applies (this
/// reading's `alpha_max = pi`) and commands the evader's own heading: no intercept
/// exists there, and the distance stays constant.
///
/// Inputs:
/// - coincident positions (`d = 0`): returns the evader's heading (match its
///   direction; nothing else is defined), reported as [`Branch::Coincident`];
/// - `pursuer_speed = 0`: [`Error::ZeroSpeed`], eq. (21) divides by it; any
///   positive speed, however tiny, is accepted;
/// - `evader_speed = 0`: `zeta = inf`, intercept branch, `theta = beta` (pure pursuit
///   of a stationary target);
/// - huge coordinates: only `E - P` is used, so translation does not overflow; a
///   difference beyond `f64::MAX` is [`Error::Overflow`];
/// - NaN / infinite fields: [`Error::NonFinite`] from [`Engagement::check`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Apollonius {
    lead_time: Option<f64>,
}

/// Which branch of eq. (24) produced a heading.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Branch {
    /// `|alpha| <= alpha_max`: eq. (21).
    Intercept,
    /// `|alpha| > alpha_max`: eq. (23), lead point after `lead_time`.
    Escape,
    /// Pursuer and evader coincide: the evader's heading.
    Coincident,
}

/// Everything [`Apollonius::solve`] computed, for logging and plots.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ApolloniusSolution {
    /// Commanded heading, in `(-pi, pi]`.
    pub heading: f64,
    /// Branch of eq. (24) taken.
    pub branch: Branch,
    /// `beta` (0 when coincident).
    pub line_of_sight: f64,
    /// `alpha` (0 when coincident).
    pub alpha: f64,
    /// `alpha_max` of this reading: `asin(zeta)` for `zeta < 1`, else `pi`.
    pub alpha_max: f64,
}

impl Apollonius {
    /// The law with the default lead time (the engagement's `dt`).
    #[must_use]
    pub const fn new() -> Self {
        Self { lead_time: None }
    }

    /// The law with a fixed lead time for the escape branch, independent of `dt`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::Negative`] (`"lead_time"`) unless
    /// `lead_time` is finite and `>= 0`.
    pub fn with_lead_time(lead_time: f64) -> Result<Self, Error> {
        check_finite_non_negative("lead_time", lead_time)?;
        Ok(Self {
            lead_time: Some(lead_time),
        })
    }

    /// The configured lead time; `None` means "use `dt`".
    #[must_use]
    pub fn lead_time(&self) -> Option<f64> {
        self.lead_time
    }

    /// Eq. (24) with its intermediate quantities.
    ///
    /// `heading` and `branch` are those of [`GuideLaw::heading`]; `line_of_sight`,
    /// `alpha` and `alpha_max` are the angles of the type-level documentation,
    /// computed for the report (the law itself works with vectors). Within a few
    /// ulps of the cone's edge the branch may therefore disagree with comparing the
    /// reported `alpha` and `alpha_max`.
    ///
    /// # Errors
    /// See the type-level documentation: [`Error::NonFinite`], [`Error::Negative`],
    /// [`Error::ZeroSpeed`] (`"pursuer_speed"`), [`Error::Overflow`].
    pub fn solve(&self, e: &Engagement) -> Result<ApolloniusSolution, Error> {
        let (heading, branch) = self.course(e)?;
        let (v_p, v_e) = (e.pursuer_speed, e.evader_speed);
        // Eq. (17) for zeta < 1; this reading's pi for zeta >= 1.
        let alpha_max = if v_p < v_e { libm::asin(v_p / v_e) } else { PI };
        let (line_of_sight, alpha) = match e.bearing()? {
            Some(sight) => (sight.beta, wrap_angle(sight.beta + PI - e.evader_heading)),
            None => (0.0, 0.0),
        };
        Ok(ApolloniusSolution {
            heading,
            branch,
            line_of_sight,
            alpha,
            alpha_max,
        })
    }

    /// Eq. (24), heading and branch, evaluated with vectors: one `sin_cos` (the
    /// evader's direction `u`) and one `atan2` (the commanded direction) per call.
    ///
    /// With `l` the unit line of sight and `n` it turned by +90 degrees,
    /// `sin(alpha) = l x u` and `cos(alpha) = -(l . u)`, so the cone test
    /// `|alpha| <= asin(zeta)` (for `zeta < 1`) is `cos(alpha) >= 0` and
    /// `v_e |sin(alpha)| <= v_p`; eq. (21) is the direction
    /// `l cos(phi) + n sin(phi)` with `sin(phi) = v_e sin(alpha) / v_p`, and eq. (23)
    /// the direction of `E' - P = d l + s u`.
    #[inline]
    fn course(&self, e: &Engagement) -> Result<(f64, Branch), Error> {
        self.course_with(e, heading_vector)
    }

    /// [`Apollonius::course`] with the evader's unit direction from `direction`
    /// (given the evader heading), so that a batch can compute it once.
    #[inline(always)]
    fn course_with(
        &self,
        e: &Engagement,
        direction: impl FnOnce(f64) -> Vector2<f64>,
    ) -> Result<(f64, Branch), Error> {
        e.check()?;
        let v_p = e.pursuer_speed;
        let v_e = e.evader_speed;
        if v_p == 0.0 {
            return Err(Error::ZeroSpeed {
                field: "pursuer_speed",
                value: v_p,
            });
        }
        let Some(separation) = e.separation()? else {
            return Ok((wrap_angle(e.evader_heading), Branch::Coincident));
        };
        let (l, d) = (separation.unit, separation.distance);
        let u = direction(e.evader_heading);
        let sin_alpha = l.x * u.y - l.y * u.x;
        let cos_alpha = -(l.x * u.x + l.y * u.y);
        // `|alpha| <= alpha_max`; for zeta >= 1 `alpha_max = pi` holds every `alpha`.
        let intercept = v_p >= v_e || (cos_alpha >= 0.0 && v_e * sin_alpha.abs() <= v_p);
        let (direction, branch) = if intercept {
            // Eq. (21): sin(phi) = sin(alpha) / zeta, phi in [-pi/2, pi/2].
            let sin_phi = (v_e * sin_alpha / v_p).clamp(-1.0, 1.0);
            let cos_phi = ((1.0 - sin_phi) * (1.0 + sin_phi)).sqrt();
            let normal = Vector2::new(-l.y, l.x);
            (l * cos_phi + normal * sin_phi, Branch::Intercept)
        } else {
            // Eq. (23), geometric form: towards E' = E + s u_E, scaled by the larger
            // of d and s so that neither a huge s nor a huge d overflows.
            let s = v_e * self.lead_time.unwrap_or(e.dt);
            let direction = if s <= d {
                l + u * (s / d)
            } else {
                l * (d / s) + u
            };
            (direction, Branch::Escape)
        };
        Ok((
            wrap_angle(skfacl_lanes::atan2(direction.y, direction.x)),
            branch,
        ))
    }
}

impl GuideLaw for Apollonius {
    /// Eq. (24); see [`Apollonius`].
    ///
    /// # Errors
    /// As [`Apollonius::solve`].
    #[inline]
    fn heading(&self, e: &Engagement) -> Result<f64, Error> {
        self.course(e).map(|(heading, _)| heading)
    }

    /// Computes the evader's direction `(cos theta_E, sin theta_E)` once for
    /// consecutive engagements with the same evader heading (bit for bit).
    ///
    /// # Errors
    /// As [`Apollonius::solve`], with the index of the failing engagement.
    fn headings_and_lines_of_sight(
        &self,
        engagements: &[Engagement],
        out: &mut [(f64, Option<f64>)],
    ) -> Result<(), (usize, Error)> {
        let mut cached: Option<(u64, Vector2<f64>)> = None;
        for (i, (e, slot)) in engagements.iter().zip(out.iter_mut()).enumerate() {
            let direction = |heading: f64| match cached {
                Some((bits, u)) if bits == heading.to_bits() => u,
                _ => {
                    let u = heading_vector(heading);
                    cached = Some((heading.to_bits(), u));
                    u
                }
            };
            let (heading, _) = self.course_with(e, direction).map_err(|err| (i, err))?;
            *slot = (heading, None);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    /// P at the origin, E at (d, 0): beta = 0.
    fn on_axis(d: f64, evader_heading: f64, v_p: f64, v_e: f64) -> Engagement {
        Engagement {
            pursuer: Point2::origin(),
            pursuer_heading: 0.0,
            evader: Point2::new(d, 0.0),
            evader_heading,
            pursuer_speed: v_p,
            evader_speed: v_e,
            dt: 0.5,
        }
    }

    #[test]
    fn head_on_evader_gives_alpha_zero_and_heading_beta() {
        // Evader flies along E -> P, i.e. theta_E = beta + pi.
        let beta = 0.8_f64;
        let e = Engagement {
            pursuer: Point2::new(1.0, 2.0),
            pursuer_heading: 0.0,
            evader: Point2::new(1.0 + 100.0 * beta.cos(), 2.0 + 100.0 * beta.sin()),
            evader_heading: beta + PI,
            pursuer_speed: 45.0,
            evader_speed: 50.0,
            dt: 0.1,
        };
        let s = Apollonius::new().solve(&e).unwrap();
        assert!(s.alpha.abs() < 1e-12, "alpha = {}", s.alpha);
        assert_eq!(s.branch, Branch::Intercept);
        assert!((s.heading - beta).abs() < 1e-12);
    }

    #[test]
    fn fleeing_evader_gives_alpha_pi_and_pure_pursuit() {
        let beta = -2.0_f64;
        let e = Engagement {
            pursuer: Point2::new(5.0, 5.0),
            pursuer_heading: 1.0,
            evader: Point2::new(5.0 + 30.0 * beta.cos(), 5.0 + 30.0 * beta.sin()),
            evader_heading: beta,
            pursuer_speed: 45.0,
            evader_speed: 50.0,
            dt: 0.1,
        };
        let s = Apollonius::new().solve(&e).unwrap();
        assert!((s.alpha.abs() - PI).abs() < 1e-12, "alpha = {}", s.alpha);
        assert_eq!(s.branch, Branch::Escape);
        assert!((s.heading - beta).abs() < 1e-12);
    }

    #[test]
    fn intercept_branch_by_hand() {
        // zeta = 0.9, alpha = 0.3 (evader heading pi - 0.3):
        // phi = asin(sin(0.3) / 0.9).
        let e = on_axis(1000.0, PI - 0.3, 45.0, 50.0);
        let s = Apollonius::new().solve(&e).unwrap();
        assert!((s.alpha - 0.3).abs() < 1e-14);
        assert!((s.alpha_max - 0.9_f64.asin()).abs() < 1e-15);
        assert_eq!(s.branch, Branch::Intercept);
        assert!((s.heading - (0.3_f64.sin() / 0.9).asin()).abs() < 1e-14);
    }

    #[test]
    fn escape_branch_by_hand() {
        // alpha = pi/2: evader crossing upward (heading pi/2) at 50, d = 100,
        // dt = 0.5: E' = (100, 25), heading atan2(25, 100).
        let e = on_axis(100.0, PI / 2.0, 45.0, 50.0);
        let s = Apollonius::new().solve(&e).unwrap();
        assert_eq!(s.branch, Branch::Escape);
        assert!((s.heading - 25.0_f64.atan2(100.0)).abs() < 1e-14);
        // Same through eq. (23)'s cot^-1 form: cot(phi) = d / (s sin a) - cot a.
        let (d, sl, a) = (100.0_f64, 25.0_f64, PI / 2.0);
        let cot_phi = d / (sl * a.sin()) - a.cos() / a.sin();
        assert!((s.heading - (1.0 / cot_phi).atan()).abs() < 1e-12);
        // A longer lead time leads more.
        let long = Apollonius::with_lead_time(2.0).unwrap().solve(&e).unwrap();
        assert!((long.heading - 100.0_f64.atan2(100.0)).abs() < 1e-14);
        // dt = 0 and no lead time: pure pursuit.
        let mut still = e;
        still.dt = 0.0;
        assert_eq!(Apollonius::new().heading(&still), Ok(0.0));
    }

    #[test]
    fn eq24_jumps_at_alpha_max() {
        let zeta: f64 = 0.9;
        let amax = zeta.asin();
        let inside = Apollonius::new()
            .solve(&on_axis(1000.0, PI - (amax - 1e-9), 45.0, 50.0))
            .unwrap();
        let outside = Apollonius::new()
            .solve(&on_axis(1000.0, PI - (amax + 1e-9), 45.0, 50.0))
            .unwrap();
        assert_eq!(inside.branch, Branch::Intercept);
        assert_eq!(outside.branch, Branch::Escape);
        assert!((inside.heading - PI / 2.0).abs() < 1e-3);
        assert!(outside.heading < 0.1);
    }

    #[test]
    fn fast_pursuer_always_intercept_branch() {
        for k in 0..64 {
            let theta_e = -PI + f64::from(k) * PI / 32.0;
            let s = Apollonius::new()
                .solve(&on_axis(10.0, theta_e, 60.0, 50.0))
                .unwrap();
            assert_eq!(s.branch, Branch::Intercept);
            assert!(s.heading.is_finite());
        }
    }

    #[test]
    fn equal_speeds_beyond_right_angle_fly_parallel() {
        let theta_e = 0.4; // alpha = pi - 0.4 > pi/2
        let s = Apollonius::new()
            .solve(&on_axis(10.0, theta_e, 50.0, 50.0))
            .unwrap();
        assert_eq!(s.branch, Branch::Intercept);
        assert!((s.heading - theta_e).abs() < 1e-12);
    }

    #[test]
    fn stationary_evader_is_pure_pursuit() {
        let e = on_axis(10.0, 1.0, 5.0, 0.0);
        assert!(Apollonius::new().heading(&e).unwrap().abs() < 1e-15);
    }

    #[test]
    fn zero_pursuer_speed_is_an_error_and_tiny_is_not() {
        let e = on_axis(10.0, 2.0, 0.0, 50.0);
        assert_eq!(
            Apollonius::new().heading(&e),
            Err(Error::ZeroSpeed {
                field: "pursuer_speed",
                value: 0.0
            })
        );
        for v_p in [f64::MIN_POSITIVE, 5e-324, 1e-300] {
            for theta_e in [0.0, 1.0, PI - 1e-3, PI] {
                let h = Apollonius::new()
                    .heading(&on_axis(10.0, theta_e, v_p, 1e10))
                    .unwrap();
                assert!(h.is_finite());
            }
        }
    }

    #[test]
    fn coincident_positions_return_evader_heading() {
        let mut e = on_axis(0.0, 4.0, 45.0, 50.0);
        e.evader = e.pursuer;
        let s = Apollonius::new().solve(&e).unwrap();
        assert_eq!(s.branch, Branch::Coincident);
        assert!((s.heading - wrap_angle(4.0)).abs() < 1e-15);
    }

    #[test]
    fn lead_time_validation() {
        assert!(matches!(
            Apollonius::with_lead_time(-1.0),
            Err(Error::Negative {
                field: "lead_time",
                ..
            })
        ));
        assert!(matches!(
            Apollonius::with_lead_time(f64::NAN),
            Err(Error::NonFinite {
                field: "lead_time",
                ..
            })
        ));
        assert_eq!(Apollonius::default().lead_time(), None);
        assert_eq!(
            Apollonius::with_lead_time(0.0).unwrap().lead_time(),
            Some(0.0)
        );
    }

    /// Eq. (24) evaluated with the angles of the documentation, independently of
    /// the vector form of [`Apollonius::course`]: `beta` by `atan2`, `alpha_max` by
    /// `asin`, `phi` by `asin` or `atan2`.
    fn angle_form(law: &Apollonius, e: &Engagement) -> Result<(f64, Branch), Error> {
        e.check()?;
        let (v_p, v_e) = (e.pursuer_speed, e.evader_speed);
        if v_p == 0.0 {
            return Err(Error::ZeroSpeed {
                field: "pursuer_speed",
                value: v_p,
            });
        }
        let alpha_max = if v_p < v_e { (v_p / v_e).asin() } else { PI };
        let Some(sight) = e.sight()? else {
            return Ok((wrap_angle(e.evader_heading), Branch::Coincident));
        };
        let alpha = wrap_angle(sight.beta + PI - e.evader_heading);
        let (sin_alpha, cos_alpha) = alpha.sin_cos();
        let (phi, branch) = if alpha.abs() <= alpha_max {
            let phi = (v_e * sin_alpha / v_p).clamp(-1.0, 1.0).asin();
            (phi, Branch::Intercept)
        } else {
            let s = v_e * law.lead_time.unwrap_or(e.dt);
            let phi = if s == 0.0 {
                0.0
            } else {
                sin_alpha.atan2(sight.distance / s - cos_alpha)
            };
            (phi, Branch::Escape)
        };
        Ok((wrap_angle(sight.beta + phi), branch))
    }

    #[test]
    fn vector_form_matches_the_angle_form() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let laws = [Apollonius::new(), Apollonius::with_lead_time(4.0).unwrap()];
        let mut branches = [0usize; 3];
        let mut on_edge = 0;
        for k in 0..40_000 {
            let mut e = Engagement {
                pursuer: Point2::new(4000.0 * next(), 4000.0 * next()),
                pursuer_heading: 7.0 * next(),
                evader: Point2::new(4000.0 * next(), 4000.0 * next()),
                evader_heading: 7.0 * next(),
                pursuer_speed: 60.0 * (next() + 0.5),
                evader_speed: 60.0 * (next() + 0.5),
                dt: next() + 0.5,
            };
            let mut edge = false;
            match k % 8 {
                0 => e.evader = e.pursuer,
                1 => e.pursuer_speed = e.evader_speed,
                2 => e.evader_speed = 0.0,
                // On the cone's edge: |alpha| = asin(zeta), where eq. (24) jumps and
                // rounding decides the branch.
                3 if e.pursuer_speed < e.evader_speed => {
                    let edge_angle = (e.pursuer_speed / e.evader_speed).asin();
                    let beta = e.line_of_sight();
                    e.evader_heading = wrap_angle(beta + PI - edge_angle.copysign(next()));
                    edge = true;
                }
                4 => e.pursuer = Point2::new(1e300 * next(), 1e308),
                5 => e.dt *= 1e6 * next().abs(),
                _ => {}
            }
            let law = laws[k % 2];
            let (heading, branch) = law.course(&e).unwrap_or((f64::NAN, Branch::Coincident));
            match angle_form(&law, &e) {
                Err(err) => assert_eq!(law.heading(&e), Err(err)),
                Ok((expected, expected_branch)) if branch == expected_branch => {
                    // sin(phi) carries the rounding of sin(alpha) times v_e / v_p,
                    // and asin amplifies it by 1 / cos(phi) near |sin(phi)| = 1, in
                    // either form.
                    let gain = e.evader_speed / e.pursuer_speed;
                    let sin_phi = gain * e.alpha().sin();
                    let cos_phi = (1.0 - sin_phi * sin_phi).abs().sqrt().max(1e-16);
                    let tolerance = match branch {
                        Branch::Intercept => 1e-10 + 1e-15 * (1.0 + gain) / cos_phi,
                        _ => 1e-10,
                    };
                    let off = wrap_angle(heading - expected).abs();
                    assert!(off <= tolerance, "{off:e} > {tolerance:e} for {e:?}");
                    assert_eq!(law.solve(&e).map(|s| s.heading), Ok(heading));
                    branches[branch as usize] += 1;
                }
                Ok(_) => {
                    assert!(edge, "branches differ off the edge: {e:?}");
                    on_edge += 1;
                }
            }
        }
        assert!(branches.iter().all(|&n| n > 1000), "{branches:?}");
        // Most edge cases still agree; only rounding at the jump may differ.
        assert!(on_edge < 1000, "{on_edge}");
    }
}
