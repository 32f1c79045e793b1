//! Angle wrapping.

use std::f64::consts::{PI, TAU};

/// Wraps an angle in radians to the half-open interval `(-pi, pi]`.
///
/// Angles already in `(-pi, pi]` are returned unchanged (bit for bit), so wrapping
/// twice is the same as wrapping once. `pi` stays `pi` and `-pi` becomes `pi`.
/// Others give the exact remainder of `a` by `2 pi` (the `f64` nearest to it), moved
/// into `(-pi, pi]`: no rounding at all, however large `a` is. Exact multiples of
/// `2 pi` give `0.0`.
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
    // Within (-TAU, 2 TAU) the remainder by TAU is `a`, `a - TAU` or `a + TAU`, each
    // exact (Sterbenz), so the shortcut gives the exact remainder without a call.
    if a > -TAU && a < 2.0 * TAU {
        let r = if a >= TAU { a - TAU } else { a };
        if r > PI {
            r - TAU
        } else if r <= -PI {
            r + TAU
        } else {
            r
        }
    } else {
        remainder_far(a)
    }
}

/// The exact remainder of `a` by `TAU` in `(-pi, pi]`, out of line: kept as a call,
/// the `fmod` is not hoisted out of a caller's loop and evaluated speculatively for
/// angles that never need it. `a % TAU` is exact and lies in `(-TAU, TAU)`; moving
/// it by one `TAU` into `(-pi, pi]` is exact again (Sterbenz). `+ 0.0` turns the
/// `-0.0` of exact negative multiples of `TAU` into `0.0`.
#[cold]
#[inline(never)]
fn remainder_far(a: f64) -> f64 {
    let r = a % TAU;
    let r = if r > PI {
        r - TAU
    } else if r <= -PI {
        r + TAU
    } else {
        r
    };
    r + 0.0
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
    fn results_are_exact_remainders() {
        // Sterbenz: each of these differences is exact, so the wrapped angle is too.
        assert_eq!(wrap_angle(-7.0), -7.0 + TAU);
        assert_eq!(wrap_angle(7.0), 7.0 - TAU);
        assert_eq!(wrap_angle(-TAU).to_bits(), 0.0_f64.to_bits());
        assert_eq!(wrap_angle(-2.0 * TAU).to_bits(), 0.0_f64.to_bits());
        assert_eq!(wrap_angle(2.0 * TAU).to_bits(), 0.0_f64.to_bits());
        // Far away, `a - k TAU` for the nearest representable `k TAU` is exact when the
        // remainder is small: 1000 TAU + 0.5 is represented exactly as computed here.
        let a = 1000.0 * TAU + 0.5;
        assert_eq!(wrap_angle(a), a % TAU);
    }

    #[test]
    fn shortcut_matches_the_general_remainder_bit_for_bit() {
        let reference = |a: f64| {
            let r = a % TAU;
            let r = if r > PI {
                r - TAU
            } else if r <= -PI {
                r + TAU
            } else {
                r
            };
            r + 0.0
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
