//! Angle wrapping.

use std::f64::consts::{PI, TAU};

/// Wraps an angle in radians to the half-open interval `(-pi, pi]`.
///
/// Angles already in `(-pi, pi]` are returned unchanged (bit for bit), so wrapping
/// twice is the same as wrapping once. `pi` stays `pi` and `-pi` becomes `pi`.
/// Any finite input gives a finite output; NaN and infinities give NaN (there is no
/// meaningful direction to return), so callers that accept user angles check
/// finiteness first, as every law in this crate does.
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
    // rem_euclid lies in [0, TAU] (it may round up to TAU itself), which maps to
    // (-pi, pi] below; TAU maps to 0.
    let r = if a > -TAU && a < 2.0 * TAU {
        // What `rem_euclid` computes, without the `fmod` call: the remainder of `a`
        // by TAU is `a` (for |a| < TAU) or `a - TAU` (for TAU <= a < 2 TAU, exact by
        // Sterbenz), then a negative remainder gets TAU added, rounded as there.
        if a >= TAU {
            a - TAU
        } else if a < 0.0 {
            a + TAU
        } else {
            a
        }
    } else {
        remainder_far(a)
    };
    if r > PI { r - TAU } else { r }
}

/// `a.rem_euclid(TAU)`, out of line: kept as a call, the `fmod` is not hoisted out
/// of a caller's loop and evaluated speculatively for angles that never need it.
#[cold]
#[inline(never)]
fn remainder_far(a: f64) -> f64 {
    a.rem_euclid(TAU)
}

/// Signed difference `a - b` wrapped to `(-pi, pi]`: how far to turn from `b` to `a`.
#[must_use]
pub fn angle_difference(a: f64, b: f64) -> f64 {
    wrap_angle(a - b)
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values by construction are compared exactly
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
    fn shortcut_matches_rem_euclid_bit_for_bit() {
        let reference = |a: f64| {
            let r = a.rem_euclid(TAU);
            if r > PI { r - TAU } else { r }
        };
        let mut points = vec![-2.0 * TAU, -TAU, -PI, PI, TAU, 2.0 * TAU, 3.0 * PI];
        for k in -400..=400 {
            points.push(f64::from(k) * 0.037);
        }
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
}
