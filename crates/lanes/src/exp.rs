//! `e^x`: musl's `exp` (Cody-Waite reduction by `ln 2` and a Remez rational
//! approximation), branch-free.

use crate::bits::{lane_functions, pow2, round_to_int, select};

const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
const INV_LN2: f64 = std::f64::consts::LOG2_E;
const P1: f64 = 1.666_666_666_666_660_190_37e-1;
const P2: f64 = -2.777_777_777_701_559_338_42e-3;
const P3: f64 = 6.613_756_321_437_934_361_17e-5;
const P4: f64 = -1.653_390_220_546_525_153_90e-6;
const P5: f64 = 4.138_136_797_057_238_460_39e-8;
/// Beyond `±CLAMP` the result is `inf` or `0` already; clamping keeps the
/// reduction's integer small.
const CLAMP: f64 = 800.0;

lane_functions! {
    /// `e^x`.
    ///
    /// Every finite `x`: below 1 ulp from the exact value (0.878 ulp measured, as
    /// libm's; see the README's table), subnormal results included (rounded once).
    /// `exp(NaN)` is NaN, `exp(inf) = inf`, `exp(-inf) = 0`, overflow gives `inf`
    /// (`x > 709.78`) and underflow `0` (`x < -745.13`).
    exp, exp_lanes, |x| exp_lane
}

#[inline(always)]
fn exp_lane(x: f64) -> f64 {
    // NaN is reduced as 0 (and returned at the end), so that the integer part
    // stays small whatever the payload.
    let clamped = select(x.is_nan(), 0.0, x.clamp(-CLAMP, CLAMP));
    // x = k ln2 + r, |r| <= ln2 / 2; `k * LN2_HI` is exact (LN2_HI has 32 bits).
    let (kf, k) = round_to_int(clamped * INV_LN2);
    let hi = clamped - kf * LN2_HI;
    let lo = kf * LN2_LO;
    let r = hi - lo;
    let rr = r * r;
    let c = r - rr * (P1 + rr * (P2 + rr * (P3 + rr * (P4 + rr * P5))));
    let y = 1.0 + (r * c / (2.0 - c) - lo + hi);
    // 2^k in two normal factors (|k| <= 1155): the first product is exact, the
    // second rounds once, also into the subnormals.
    let k_half = k >> 1;
    let scaled = y * pow2(k_half) * pow2(k - k_half);
    select(x.is_nan(), x, scaled)
}
