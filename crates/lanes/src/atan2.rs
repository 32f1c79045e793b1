//! `atan2(y, x)`: `atan` of the ratio of the smaller to the larger magnitude
//! (musl's `atan` kernel on `[0, 1]`), moved to its octant by selects
//! (branches in the scalar function).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use crate::bits::{map2, select};

/// `atan(1/2)`, `atan(1)` in high and low parts.
const ATAN_HALF: (f64, f64) = (
    4.636_476_090_008_060_935_15e-1,
    2.269_877_745_296_168_709_24e-17,
);
const ATAN_ONE: (f64, f64) = (FRAC_PI_4, 3.061_616_997_868_383_017_93e-17);
const PIO2: (f64, f64) = (FRAC_PI_2, 6.123_233_995_736_766_035_87e-17);
const PI: (f64, f64) = (std::f64::consts::PI, 1.224_646_799_147_353_207_2e-16);
const AT: [f64; 11] = [
    3.333_333_333_333_293_180_27e-1,
    -1.999_999_999_987_648_324_76e-1,
    1.428_571_427_250_346_637_11e-1,
    -1.111_111_040_546_235_578_80e-1,
    9.090_887_133_436_506_561_96e-2,
    -7.691_876_205_044_829_994_95e-2,
    6.661_073_137_387_531_206_69e-2,
    -5.833_570_133_790_573_486_45e-2,
    4.976_877_994_615_932_360_17e-2,
    -3.653_157_274_421_691_552_70e-2,
    1.628_582_011_536_578_236_23e-2,
];

/// The angle of the point `(x, y)`, in `[-pi, pi]`.
///
/// Finite arguments: below 2 ulp from the exact value (1.585 ulp measured,
/// libm 1.464; see the README's table). The special values follow C99 (F.9.1.4):
/// NaN in either argument gives NaN; `atan2(±0, +0) = ±0`,
/// `atan2(±0, -0) = ±pi`, `atan2(±0, x < 0) = ±pi`, `atan2(y, ±0) = ±pi/2` for
/// `y != 0`; `atan2(±inf, +inf) = ±pi/4`, `atan2(±inf, -inf) = ±3pi/4`,
/// `atan2(±inf, finite) = ±pi/2`, `atan2(±finite, +inf) = ±0`,
/// `atan2(±finite, -inf) = ±pi`.
///
/// It branches where [`atan2_lanes`] selects, computing only the path taken, with
/// the same operations on it: its bits are those of `atan2_lanes([y], [x])[0]`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    if x.is_nan() || y.is_nan() {
        return f64::NAN;
    }
    let (ax, ay) = (x.abs(), y.abs());
    let swapped = ay > ax;
    let (small, large) = if swapped { (ax, ay) } else { (ay, ax) };
    let ratio = if large == 0.0 {
        0.0
    } else if small == f64::INFINITY {
        1.0
    } else {
        small / large
    };
    let a = if ratio >= 0.6875 {
        atan_reduced((ratio - 1.0) / (ratio + 1.0), ATAN_ONE)
    } else if ratio >= 0.4375 {
        atan_reduced((2.0 * ratio - 1.0) / (2.0 + ratio), ATAN_HALF)
    } else {
        atan_reduced(ratio / 1.0, (0.0, 0.0))
    };
    let negative_x = x.is_sign_negative();
    let angle = if swapped || negative_x {
        let (base, base_lo) = if swapped { PIO2 } else { PI };
        let signed = if swapped != negative_x { -a } else { a };
        base + (base_lo + signed)
    } else {
        a
    };
    angle.copysign(y)
}

/// [`atan2`] lane by lane: bit for bit the scalar result.
#[inline]
pub fn atan2_lanes<const N: usize>(y: [f64; N], x: [f64; N]) -> [f64; N] {
    map2(y, x, atan2_lane)
}

/// The branch-free kernel of one lane.
#[inline(always)]
fn atan2_lane(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swapped = ay > ax;
    let (small, large) = (select(swapped, ax, ay), select(swapped, ay, ax));
    // t = small / large in [0, 1]: 0/0 counts as 0 (the signed zeros below give
    // the octant) and inf/inf as 1.
    let ratio = select(
        large == 0.0,
        0.0,
        select(small == f64::INFINITY, 1.0, small / large),
    );
    let a = atan_unit(ratio);
    // The octant: a, pi/2 - a, pi/2 + a or pi - a, summed as musl does,
    // `base_hi + (base_lo ± a)`.
    let negative_x = x.is_sign_negative();
    let base = select(swapped, PIO2.0, select(negative_x, PI.0, 0.0));
    let base_lo = select(swapped, PIO2.1, select(negative_x, PI.1, 0.0));
    let subtract = swapped != negative_x;
    let signed = select(subtract, -a, a);
    let angle = select(base == 0.0, a, base + (base_lo + signed));
    let result = angle.copysign(y);
    select(x.is_nan() || y.is_nan(), f64::NAN, result)
}

/// musl's `atan` for `t` in `[0, 1]`: below 7/16 the polynomial directly, then
/// `atan(1/2) + atan((2t - 1) / (2 + t))` and `atan(1) + atan((t - 1) / (t + 1))`.
#[inline(always)]
fn atan_unit(t: f64) -> f64 {
    let near_half = t >= 0.4375;
    let near_one = t >= 0.6875;
    let numerator = select(near_one, t - 1.0, select(near_half, 2.0 * t - 1.0, t));
    let denominator = select(near_one, t + 1.0, select(near_half, 2.0 + t, 1.0));
    let (hi, lo) = (
        select(near_one, ATAN_ONE.0, select(near_half, ATAN_HALF.0, 0.0)),
        select(near_one, ATAN_ONE.1, select(near_half, ATAN_HALF.1, 0.0)),
    );
    atan_reduced(numerator / denominator, (hi, lo))
}

/// `atan(hi + lo) + atan(u)` for the reduced argument `u`, `|u| <= 7/16`.
#[inline(always)]
fn atan_reduced(u: f64, (hi, lo): (f64, f64)) -> f64 {
    let z = u * u;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    // With hi = lo = 0 this is u - u (s1 + s2), musl's small-argument case.
    hi - ((u * (s1 + s2) - lo) - u)
}
