//! `sqrt(x^2 + y^2)` without undue overflow or underflow: both scaled by a
//! power of two picked from the larger one, the squares summed exactly split
//! (Dekker) as musl's `hypot` does.

use crate::bits::{lane_functions, select};

/// `2^600` and its inverse: the rescaling of very large or very small inputs.
const BIG: f64 = f64::from_bits((1023 + 600) << 52);
const SMALL: f64 = f64::from_bits((1023 - 600) << 52);
/// Dekker's splitting constant `2^27 + 1`.
const SPLIT: f64 = 134_217_729.0;
/// Beyond `2^±450` a square could leave the normal range (or a sum overflow).
const HUGE: f64 = f64::from_bits((1023 + 450) << 52);
const TINY: f64 = f64::from_bits((1023 - 450) << 52);

lane_functions! {
    /// `sqrt(x^2 + y^2)`.
    ///
    /// Finite arguments: about 1 ulp from the exact value at most (1.002 ulp
    /// measured, as libm's; see the README's table), with no intermediate overflow or
    /// underflow.
    /// `hypot(±inf, anything) = inf` (NaN included), otherwise NaN in either
    /// argument gives NaN.
    hypot, hypot_lanes, |x, y| hypot_lane
}

#[inline(always)]
fn hypot_lane(x: f64, y: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (large, small) = (ax.max(ay), ax.min(ay));
    // Large inputs are scaled down, small ones up, so that both squares stay
    // normal and finite; powers of two scale exactly.
    let scale = select(large > HUGE, SMALL, select(large < TINY, BIG, 1.0));
    // musl's order of the sum: the small square's parts first.
    let (h_large, l_large) = square(large * scale);
    let (h_small, l_small) = square(small * scale);
    let finite = (l_small + l_large + h_small + h_large).sqrt() / scale;
    let infinite = ax == f64::INFINITY || ay == f64::INFINITY;
    select(
        infinite,
        f64::INFINITY,
        select(x.is_nan() || y.is_nan(), f64::NAN, finite),
    )
}

/// `v^2 = hi + lo` exactly (Dekker's product without a fused multiply-add).
#[inline(always)]
fn square(v: f64) -> (f64, f64) {
    let c = v * SPLIT;
    let v_hi = v - c + c;
    let v_lo = v - v_hi;
    let hi = v * v;
    let lo = v_hi * v_hi - hi + 2.0 * v_hi * v_lo + v_lo * v_lo;
    (hi, lo)
}
