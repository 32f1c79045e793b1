//! `sin x` and `cos x` together: musl's medium-range reduction by `pi/2`
//! (three Cody-Waite rounds, always all three) and its `__sin`/`__cos` kernels
//! on `[-pi/4, pi/4]`, the quadrant applied by selects (branches in the
//! scalar function).

use crate::bits::{map1_pair, round_to_int, select};

/// The largest `|x|` that [`sin_cos`] reduces accurately: `2^20`. The
/// quadrant count `n = round(x * 2/pi)` then has at most 20 bits, so each
/// `n * PIO2_i` below is exact (the pieces have 33 bits) and the reduced
/// argument is good to about 118 bits. Beyond it (and for infinities and NaN)
/// both results are NaN: a Payne-Hanek reduction would be needed and the
/// workspace's angles never come close (headings and bearings are wrapped to
/// `(-pi, pi]`).
pub const SIN_COS_MAX: f64 = 1_048_576.0;

const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)`.
///
/// For `|x| <= SIN_COS_MAX` each is below 1 ulp from the exact value (0.789
/// and 0.779 ulp measured, as libm's; see the README's table); `sin(±0) = ±0`,
/// `cos(±0) = 1`.
/// Beyond [`SIN_COS_MAX`], and for infinities and NaN, both are NaN.
///
/// It branches where [`sin_cos_lanes`] selects, computing only the path taken,
/// with the same operations on it: its bits are those of `sin_cos_lanes([x])`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // Also false for NaN.
    let in_range = x.abs() <= SIN_COS_MAX;
    if !in_range {
        return (f64::NAN, f64::NAN);
    }
    let (y0, y1, n) = if x.abs() < NO_REDUCTION {
        // The reduction would compute n = 0, y0 = x and y1 = +0 exactly.
        (x, 0.0, 0)
    } else {
        let second = reduce_second(x);
        if needs_third(x, second.y) {
            finish(reduce_third(second), second.n)
        } else {
            finish(second, second.n)
        }
    };
    quadrant(sin_kernel(y0, y1), cos_kernel(y0, y1), n)
}

/// [`sin_cos`] of every lane: bit for bit the scalar results.
#[inline]
pub fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    map1_pair(x, sin_cos_lane)
}

/// Below this `|x|` (a little under `pi/4`) the reduction is the identity:
/// `x * 2/pi` is below `1/2` in magnitude and rounds to `n = +0`, so every
/// product with `n` is `±0`, `r1 = r2 = y2 = x`, the correction `w2` is `+0`,
/// the third round is not chosen (the exponents are equal) and
/// `y1 = (x - x) - 0 = +0`.
const NO_REDUCTION: f64 = 0.78;

/// The branch-free kernel of one lane.
#[inline(always)]
fn sin_cos_lane(x: f64) -> (f64, f64) {
    let in_range = x.abs() <= SIN_COS_MAX;
    let reducible = select(in_range, x, 0.0);
    let (y0, y1, n) = reduce(reducible);
    let (sin_q, cos_q) = quadrant(sin_kernel(y0, y1), cos_kernel(y0, y1), n);
    (
        select(in_range, sin_q, f64::NAN),
        select(in_range, cos_q, f64::NAN),
    )
}

/// `sin` and `cos` of the reduced argument moved to quadrant `n mod 4`:
/// `(s, c)`, `(c, -s)`, `(-s, -c)`, `(-c, s)`.
#[inline(always)]
fn quadrant(sin: f64, cos: f64, n: i64) -> (f64, f64) {
    let odd = n & 1 != 0;
    let (sin_q, cos_q) = (select(odd, cos, sin), select(odd, sin, cos));
    let sin_q = select(n & 2 != 0, -sin_q, sin_q);
    let cos_q = select((n + 1) & 2 != 0, -cos_q, cos_q);
    (sin_q, cos_q)
}

/// One Cody-Waite round's result: `x - n pi/2 ~ y`, with the remainder `r`
/// before and the correction `w` subtracted to get `y`.
#[derive(Clone, Copy)]
struct Round {
    nf: f64,
    n: i64,
    r: f64,
    w: f64,
    y: f64,
}

/// `x - n pi/2 = y0 + y1` with `|y0 + y1| <= pi/4` (a hair more near the
/// boundaries), `|x| <= SIN_COS_MAX`.
///
/// musl's medium case: its first round is subsumed by the second (good to 118
/// bits), which is always done; the third (151 bits) is computed always and
/// chosen, as musl chooses it, when the second lost more than 49 bits to
/// cancellation (then the second's subtraction was exact).
#[inline(always)]
fn reduce(x: f64) -> (f64, f64, i64) {
    let second = reduce_second(x);
    let third = reduce_third(second);
    let use_third = needs_third(x, second.y);
    let chosen = Round {
        r: select(use_third, third.r, second.r),
        w: select(use_third, third.w, second.w),
        y: select(use_third, third.y, second.y),
        ..second
    };
    finish(chosen, second.n)
}

/// The first two rounds: `n = round(x * 2/pi)`, `y = x - n (PIO2_1 + PIO2_2)`.
#[inline(always)]
fn reduce_second(x: f64) -> Round {
    let (nf, n) = round_to_int(x * INV_PIO2);
    let r1 = x - nf * PIO2_1;
    let w = nf * PIO2_2;
    let r = r1 - w;
    let w = nf * PIO2_2T - ((r1 - r) - w);
    let y = r - w;
    Round { nf, n, r, w, y }
}

/// The third round, from the second's remainder.
#[inline(always)]
fn reduce_third(second: Round) -> Round {
    let nf = second.nf;
    let w = nf * PIO2_3;
    let r = second.r - w;
    let w = nf * PIO2_3T - ((second.r - r) - w);
    let y = r - w;
    Round { r, w, y, ..second }
}

/// Whether the second round lost more than 49 bits of `x` to cancellation.
#[inline(always)]
fn needs_third(x: f64, y2: f64) -> bool {
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    exponent(x) - exponent(y2) > 49
}

/// `(y0, y1, n)` from the chosen round: `y1 = (r - y0) - w`.
#[inline(always)]
fn finish(round: Round, n: i64) -> (f64, f64, i64) {
    let y1 = (round.r - round.y) - round.w;
    (round.y, y1, n)
}

/// musl's `__sin(x, y, 1)`: `sin(x + y)` for `|x| <= pi/4`, `|y|` tiny.
#[inline(always)]
fn sin_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// musl's `__cos(x, y)`: `cos(x + y)` for `|x| <= pi/4`, `|y|` tiny.
#[inline(always)]
fn cos_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    one_minus + (((1.0 - one_minus) - hz) + (z * r - x * y))
}
