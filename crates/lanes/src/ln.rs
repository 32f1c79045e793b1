//! `ln x`: musl's `log` (the exponent split off, `log(1 + f)` by a Remez
//! polynomial in `s = f / (2 + f)`), branch-free.

use crate::bits::{int_to_float, lane_functions, select};

const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
const LG1: f64 = 6.666_666_666_666_735_130e-1;
const LG2: f64 = 3.999_999_999_940_941_908e-1;
const LG3: f64 = 2.857_142_874_366_239_149e-1;
const LG4: f64 = 2.222_219_843_214_978_396e-1;
const LG5: f64 = 1.818_357_216_161_805_012e-1;
const LG6: f64 = 1.531_383_769_920_937_332e-1;
const LG7: f64 = 1.479_819_860_511_658_591e-1;
/// `2^54`: lifts a subnormal into the normal range before the exponent is read.
const TWO54: f64 = 18_014_398_509_481_984.0;
/// The high word of `sqrt(2) / 2`: mantissas are centred on 1 in
/// `[sqrt(2)/2, sqrt(2))`.
const SQRT_HALF_HIGH: u64 = 0x3fe6_a09e;

lane_functions! {
    /// The natural logarithm.
    ///
    /// Every positive finite `x` (subnormals included): below 1 ulp from the exact
    /// value (0.832 ulp measured, as libm's; see the README's table); `ln(1) = 0`.
    /// `ln(±0) = -inf`, `ln(x < 0) = NaN`, `ln(inf) = inf`, `ln(NaN) = NaN`.
    ln, ln_lanes, |x| ln_lane
}

#[inline(always)]
fn ln_lane(x: f64) -> f64 {
    let subnormal = x < f64::MIN_POSITIVE;
    let normal = select(subnormal, x * TWO54, x);
    // x = 2^k * m, m in [sqrt(2)/2, sqrt(2)): shifting the high word by
    // (1 - sqrt(2)/2) moves the exponent boundary to sqrt(2)/2.
    let bits = normal
        .to_bits()
        .wrapping_add((0x3ff0_0000 - SQRT_HALF_HIGH) << 32);
    let k = (bits >> 52) as i64 - 0x3ff - select_int(subnormal, 54);
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) + (SQRT_HALF_HIGH << 32));
    let f = m - 1.0;
    let hfsq = 0.5 * f * f;
    let s = f / (2.0 + f);
    let z = s * s;
    let w = z * z;
    let t1 = w * (LG2 + w * (LG4 + w * LG6));
    let t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)));
    let r = t2 + t1;
    let dk = int_to_float(k);
    let finite = s * (hfsq + r) + dk * LN2_LO - hfsq + f + dk * LN2_HI;
    let special = select(
        x == 0.0,
        f64::NEG_INFINITY,
        select(x < 0.0 || x.is_nan(), f64::NAN, x),
    );
    select(x > 0.0 && x < f64::INFINITY, finite, special)
}

/// `if condition { value } else { 0 }` for the exponent correction.
#[inline(always)]
fn select_int(condition: bool, value: i64) -> i64 {
    value & -(condition as i64)
}
