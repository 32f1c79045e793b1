//! Angles: wrapping, differences, and the unit vector of a heading.

use nalgebra::Vector2;
use std::f64::consts::{PI, TAU};

/// Wraps an angle in radians to the half-open interval `(-pi, pi]`: the workspace's
/// one angle helper (`skfacl_pursuit_game::wrap_angle` is this function).
///
/// Angles already in `(-pi, pi]` are returned unchanged (bit for bit), so wrapping
/// twice is the same as wrapping once. `pi` stays `pi` and `-pi` becomes `pi`.
/// Otherwise the result is `a - TAU * round(a / TAU)`, moved by one more `TAU` if
/// rounding left it on the wrong side of `±pi`; the error is that of one rounded
/// product, well below `1e-12` rad for any heading a controller produces. Beyond
/// `2^50` rad, where that product could miss by more than a turn, the exact remainder
/// (`rem_euclid`) is used instead. Any finite input gives a finite output; NaN and
/// infinities give NaN (there is no meaningful direction to return), so callers that
/// accept user angles check finiteness first, as every law in this crate does.
///
/// ```
/// use skfacl_apollonius::wrap_angle;
/// use std::f64::consts::PI;
///
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// assert!(wrap_angle(f64::NAN).is_nan());
/// ```
#[inline]
#[must_use]
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    // Within 2.5 pi of zero, `(a / TAU).round()` is +-1 (`|a / TAU|` lies in
    // [0.5, 1.25]), so the `round` call is skipped; the arithmetic is the same.
    if a > PI && a <= 2.5 * PI {
        fold(a - TAU)
    } else if (-2.5 * PI..=-PI).contains(&a) {
        fold(a + TAU)
    } else {
        wrap_far(a)
    }
}

/// Where [`wrap_angle`] switches from the rounding formula to the exact remainder.
const ROUNDING_LIMIT: f64 = 1_125_899_906_842_624.0; // 2^50

/// Moves a value within one turn of `(-pi, pi]` into it.
#[inline]
fn fold(w: f64) -> f64 {
    if w <= -PI {
        w + TAU
    } else if w > PI {
        w - TAU
    } else {
        w
    }
}

/// Beyond 2.5 pi, out of line: kept as a call, the `round` is not hoisted out of a
/// caller's loop and evaluated speculatively for angles that never need it.
#[cold]
#[inline(never)]
fn wrap_far(a: f64) -> f64 {
    // Below 2^50 one ulp of `a` is at most 1/4, so `a - TAU * round(a / TAU)` lies
    // within a quarter of (-pi, pi] and one fold brings it in.
    if a.abs() < ROUNDING_LIMIT {
        fold(a - TAU * (a / TAU).round())
    } else {
        // NaN and infinities give NaN here; rem_euclid lies in [0, TAU] (it may round
        // up to TAU itself, which maps to 0).
        let r = a.rem_euclid(TAU);
        if r > PI { r - TAU } else { r }
    }
}

/// Signed difference `a - b` wrapped to `(-pi, pi]`: how far to turn from `b` to `a`.
#[must_use]
pub fn angle_difference(a: f64, b: f64) -> f64 {
    wrap_angle(a - b)
}

/// The unit vector `(cos theta, sin theta)`, from [`skfacl_lanes::sin_cos`].
///
/// Every finite `theta` gives a finite unit vector: an angle beyond
/// [`skfacl_lanes::SIN_COS_MAX`] (`2^20` rad, where `sin_cos` gives NaN) is
/// wrapped with [`wrap_angle`](crate::wrap_angle) first; angles up to it, every
/// heading of a game among them, go to `sin_cos` unchanged. Infinities and NaN
/// give NaN.
///
/// ```
/// use skfacl_apollonius::heading_vector;
///
/// let v = heading_vector(0.5);
/// assert_eq!((v.y, v.x), skfacl_lanes::sin_cos(0.5));
/// let far = heading_vector(1e12);
/// assert!(far.x.is_finite() && far.y.is_finite());
/// assert!((far.norm() - 1.0).abs() < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn heading_vector(theta: f64) -> Vector2<f64> {
    let theta = if theta.abs() <= skfacl_lanes::SIN_COS_MAX {
        theta
    } else {
        wrap_angle(theta)
    };
    let (s, c) = skfacl_lanes::sin_cos(theta);
    Vector2::new(c, s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_range_values_are_untouched() {
        for a in [0.0, 1.0, -1.0, PI, -PI + 1e-15, 3.0, -3.0] {
            assert_eq!(wrap_angle(a).to_bits(), a.to_bits());
        }
    }

    #[test]
    fn boundaries_map_into_half_open_interval() {
        assert_eq!(wrap_angle(-PI), PI);
        assert_eq!(wrap_angle(TAU), 0.0);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-3.0 * PI) - PI).abs() < 1e-12);
        // Tiny negative multiples of TAU must not come back as -pi or TAU.
        let w = wrap_angle(-TAU - 1e-17);
        assert!(w > -PI && w <= PI, "{w}");
    }

    #[test]
    fn wraps_by_whole_turns() {
        for k in -50..50 {
            let base = 0.7;
            let a = base + f64::from(k) * TAU;
            assert!((wrap_angle(a) - base).abs() < 1e-12, "k = {k}");
        }
    }

    #[test]
    fn huge_finite_inputs_stay_in_range() {
        for a in [1e20, -1e20, f64::MAX, f64::MIN, 1e300] {
            let w = wrap_angle(a);
            assert!(w.is_finite() && w > -PI && w <= PI, "{a} -> {w}");
        }
    }

    #[test]
    fn non_finite_inputs_give_nan() {
        assert!(wrap_angle(f64::NAN).is_nan());
        assert!(wrap_angle(f64::INFINITY).is_nan());
        assert!(wrap_angle(f64::NEG_INFINITY).is_nan());
    }

    #[test]
    fn difference_is_shortest_turn() {
        assert!((angle_difference(PI - 0.1, -PI + 0.1) + 0.2).abs() < 1e-12);
        assert!((angle_difference(0.3, 0.1) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn shortcut_is_the_rounding_formula_bit_for_bit() {
        let reference = |a: f64| fold(a - TAU * (a / TAU).round());
        let mut points = vec![
            -2.0 * TAU,
            -TAU,
            -PI,
            PI,
            TAU,
            2.0 * TAU,
            2.5 * PI,
            -2.5 * PI,
        ];
        points.extend((-400..=400).map(|k| f64::from(k) * 0.037));
        for p in points.clone() {
            let (mut up, mut down) = (p, p);
            for _ in 0..8 {
                up = up.next_up();
                down = down.next_down();
                points.extend([up, down]);
            }
        }
        for a in points {
            if a > -PI && a <= PI {
                continue;
            }
            assert_eq!(wrap_angle(a).to_bits(), reference(a).to_bits(), "{a}");
        }
    }

    #[test]
    fn within_one_rounding_of_the_exact_remainder() {
        // The exact remainder by TAU (the same f64 TAU), mapped to (-pi, pi].
        let exact = |a: f64| {
            let r = a.rem_euclid(TAU);
            if r > PI { r - TAU } else { r }
        };
        for k in -2000..=2000 {
            let a = f64::from(k) * 0.731 + 0.1;
            let (w, e) = (wrap_angle(a), exact(a));
            let d = (w - e).abs().min(TAU - (w - e).abs());
            assert!(
                d <= 4.0 * f64::EPSILON * a.abs().max(1.0),
                "{a}: {w} vs {e}"
            );
        }
        // On both sides of the switch to the exact remainder.
        for a in [
            ROUNDING_LIMIT.next_down(),
            ROUNDING_LIMIT,
            -ROUNDING_LIMIT,
            1e20,
        ] {
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
        }
    }
}
