//! Classical guidance: parallel navigation and proportional navigation.

use nalgebra::Vector2;

use crate::angle::heading_vector;
use crate::angle::wrap_angle;
use crate::error::check_overflow;
use crate::{Engagement, Error, GuideLaw};

/// Parallel navigation: the constant-bearing collision course.
///
/// Derived in line-of-sight coordinates, independently of eq. (21): with `l` the
/// unit vector `P -> E` and `n` it turned by +90 degrees, split the evader velocity
/// into `e_l = v_E . l` and `e_n = v_E . n`. The line of sight does not rotate when
/// the pursuer's normal component matches, `p_n = e_n`; of the two headings that do,
/// the one with `p_l = +sqrt(v_p^2 - e_n^2)` closes faster. Then
/// `theta = beta + atan2(p_n, p_l)`.
///
/// Where no collision course exists, the law takes the heading that brings the
/// relative velocity `v_E - v_P` closest to the line of sight in the sense of the
/// smallest normal component, i.e. the smallest line-of-sight rate
/// `|lambda_dot| = |e_n - p_n| / d`, ties broken by the larger closing speed:
/// - `|e_n| > v_p` (the evader outruns the pursuer across the line of sight):
///   `p_n = sign(e_n) v_p`, `theta = beta +- pi/2`;
/// - `|e_n| <= v_p` but the evader opens the range along the line of sight: the
///   constant-bearing heading above, which keeps the bearing and loses the least.
///
/// The heading is continuous in the evader's heading (unlike eq. 24). Wherever an
/// intercept exists it equals [`Apollonius`](crate::Apollonius)'s eq. (21) heading
/// and the bearing to the intercept point (tested).
///
/// Inputs: `pursuer_speed = 0` is [`Error::ZeroSpeed`] (the ratio `e_n / v_p` is
/// undefined); a stationary evader gives pure pursuit; coincident positions return
/// the evader's heading (the collision course degenerates to matching velocity);
/// velocities are scaled by `max(v_p, v_e)` before squaring, so huge speeds do not
/// overflow; errors of [`Engagement::check`] and [`Error::Overflow`] for `E - P`
/// as usual.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ParallelNavigation;

impl GuideLaw for ParallelNavigation {
    /// # Errors
    /// See [`ParallelNavigation`].
    fn heading(&self, e: &Engagement) -> Result<f64, Error> {
        e.check()?;
        if e.pursuer_speed == 0.0 {
            return Err(Error::ZeroSpeed {
                field: "pursuer_speed",
                value: e.pursuer_speed,
            });
        }
        let Some(sight) = e.sight()? else {
            return Ok(wrap_angle(e.evader_heading));
        };
        let v = e.pursuer_speed.max(e.evader_speed);
        let q_p = e.pursuer_speed / v;
        let evader = heading_vector(e.evader_heading) * (e.evader_speed / v);
        let l = sight.unit;
        let n = Vector2::new(-l.y, l.x);
        let e_n = evader.dot(&n);
        let (p_n, p_l) = if e_n.abs() <= q_p {
            (e_n, ((q_p - e_n.abs()) * (q_p + e_n.abs())).sqrt())
        } else {
            (q_p.copysign(e_n), 0.0)
        };
        Ok(wrap_angle(sight.beta + skfacl_lanes::atan2(p_n, p_l)))
    }
}

/// Proportional navigation: turn at `N` times the line-of-sight rate,
/// `theta = pursuer_heading + N * lambda_dot * dt`.
///
/// `lambda_dot = (r x (v_E - v_P)) / |r|^2` comes from the *current* relative
/// velocity (pursuer velocity from `pursuer_heading` and `pursuer_speed`), so the
/// law keeps no state between calls; see [`Engagement::line_of_sight_rate`].
///
/// Inputs: any speeds `>= 0` (nothing divides by them; a zero pursuer speed is fine);
/// `dt = 0` holds the heading; coincident positions hold the heading (the
/// line-of-sight rate is undefined and taken as 0); [`Error::Overflow`] when the
/// turn `N lambda_dot dt` or the new heading overflows; errors of
/// [`Engagement::check`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProportionalNavigation {
    gain: f64,
}

impl ProportionalNavigation {
    /// PN with navigation gain `N` (typically 3 to 5).
    ///
    /// # Errors
    /// [`Error::InvalidGain`] unless `gain` is finite and `> 0`.
    pub fn new(gain: f64) -> Result<Self, Error> {
        if gain.is_finite() && gain > 0.0 {
            Ok(Self { gain })
        } else {
            Err(Error::InvalidGain { value: gain })
        }
    }

    /// The gain `N`.
    #[must_use]
    pub fn gain(&self) -> f64 {
        self.gain
    }
}

impl GuideLaw for ProportionalNavigation {
    /// # Errors
    /// See [`ProportionalNavigation`].
    fn heading(&self, e: &Engagement) -> Result<f64, Error> {
        e.check()?;
        let Some(sight) = e.sight()? else {
            return Ok(wrap_angle(e.pursuer_heading));
        };
        let v_rel = e.evader_velocity() - e.pursuer_velocity();
        let l = sight.unit;
        // (l x v_rel) / d, split so that huge speeds and tiny distances overflow
        // into the check below rather than into NaN.
        let normal_speed = l.x * v_rel.y - l.y * v_rel.x;
        let turn = self.gain * (normal_speed / sight.distance) * e.dt;
        check_overflow("N * lambda_dot * dt", turn)?;
        let heading = e.pursuer_heading + turn;
        check_overflow("pursuer_heading + N * lambda_dot * dt", heading)?;
        Ok(wrap_angle(heading))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn on_axis(evader_heading: f64, v_p: f64, v_e: f64) -> Engagement {
        Engagement {
            pursuer: Point2::origin(),
            pursuer_heading: 0.2,
            evader: Point2::new(100.0, 0.0),
            evader_heading,
            pursuer_speed: v_p,
            evader_speed: v_e,
            dt: 0.1,
        }
    }

    #[test]
    fn collision_course_by_hand() {
        // Evader crossing upward at 30, pursuer at 50: p_n = 30, p_l = 40.
        let h = ParallelNavigation
            .heading(&on_axis(FRAC_PI_2, 50.0, 30.0))
            .unwrap();
        assert!((h - 30.0_f64.atan2(40.0)).abs() < 1e-14);
    }

    #[test]
    fn outrun_across_the_line_flies_perpendicular() {
        let h = ParallelNavigation
            .heading(&on_axis(FRAC_PI_2, 30.0, 50.0))
            .unwrap();
        assert!((h - FRAC_PI_2).abs() < 1e-15);
        let h = ParallelNavigation
            .heading(&on_axis(-FRAC_PI_2, 30.0, 50.0))
            .unwrap();
        assert!((h + FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn faster_fleeing_evader_keeps_the_bearing() {
        // Straight away: pure pursuit. Slightly off: still nulls the LOS rate.
        let h = ParallelNavigation
            .heading(&on_axis(0.0, 30.0, 50.0))
            .unwrap();
        assert!(h.abs() < 1e-15);
        let e = on_axis(0.2, 30.0, 50.0);
        let h = ParallelNavigation.heading(&e).unwrap();
        let mut flown = e;
        flown.pursuer_heading = h;
        assert!(flown.line_of_sight_rate().abs() < 1e-15);
    }

    #[test]
    fn continuous_across_the_cone_boundary() {
        let amax = (0.6_f64).asin();
        let a = ParallelNavigation
            .heading(&on_axis(PI - (amax - 1e-12), 30.0, 50.0))
            .unwrap();
        let b = ParallelNavigation
            .heading(&on_axis(PI - (amax + 1e-12), 30.0, 50.0))
            .unwrap();
        assert!((a - b).abs() < 1e-5, "{a} vs {b}");
    }

    #[test]
    fn parallel_navigation_needs_a_pursuer_speed() {
        assert_eq!(
            ParallelNavigation.heading(&on_axis(1.0, 0.0, 5.0)),
            Err(Error::ZeroSpeed {
                field: "pursuer_speed",
                value: 0.0
            })
        );
        // Stationary evader: pure pursuit.
        assert!(
            ParallelNavigation
                .heading(&on_axis(1.0, 5.0, 0.0))
                .unwrap()
                .abs()
                < 1e-15
        );
    }

    #[test]
    fn pn_by_hand() {
        // Pursuer heading 0.2 at 10, evader crossing upward at 20, d = 100:
        // v_rel = (-10 cos 0.2, 20 - 10 sin 0.2), lambda_dot = v_rel.y / 100.
        let pn = ProportionalNavigation::new(3.0).unwrap();
        let e = on_axis(FRAC_PI_2, 10.0, 20.0);
        let lambda_dot = (20.0 - 10.0 * 0.2_f64.sin()) / 100.0;
        let expected = 0.2 + 3.0 * lambda_dot * 0.1;
        assert!((pn.heading(&e).unwrap() - expected).abs() < 1e-14);
        assert!((e.line_of_sight_rate() - lambda_dot).abs() < 1e-15);
    }

    #[test]
    fn pn_holds_heading_when_degenerate() {
        let pn = ProportionalNavigation::new(4.0).unwrap();
        let mut e = on_axis(1.0, 10.0, 20.0);
        e.dt = 0.0;
        assert_eq!(pn.heading(&e), Ok(0.2));
        e.dt = 0.1;
        e.evader = e.pursuer;
        assert_eq!(pn.heading(&e), Ok(0.2));
        e.pursuer_speed = 0.0;
        e.evader = Point2::new(1.0, 1.0);
        assert!(pn.heading(&e).unwrap().is_finite());
    }

    #[test]
    fn pn_gain_validation() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                ProportionalNavigation::new(bad),
                Err(Error::InvalidGain { .. })
            ));
        }
        assert_eq!(ProportionalNavigation::new(3.0).unwrap().gain(), 3.0);
    }

    #[test]
    fn pn_overflow_is_typed() {
        let pn = ProportionalNavigation::new(1e300).unwrap();
        let mut e = on_axis(FRAC_PI_2, 10.0, 1e300);
        e.dt = 1e300;
        e.evader = Point2::new(1e-300, 0.0);
        assert!(matches!(pn.heading(&e), Err(Error::Overflow { .. })));
    }
}
