//! The shared helpers of the kernels: lane loops, selects and the exact
//! float/integer conversions.

/// `1.5 * 2^52`: adding it to a float of magnitude below `2^51` rounds that float
/// to the nearest integer (ties to even) and leaves the integer in the low bits
/// of the sum.
const MAGIC: f64 = 6_755_399_441_055_744.0;

/// Applies a one-lane kernel to every lane. The loop has a constant trip count
/// and a branch-free body, which the compiler unrolls and vectorises.
#[inline(always)]
pub(crate) fn map1<const N: usize>(x: [f64; N], kernel: impl Fn(f64) -> f64) -> [f64; N] {
    let mut out = [0.0; N];
    for lane in 0..N {
        out[lane] = kernel(x[lane]);
    }
    out
}

/// Applies a one-lane kernel with two results to every lane.
#[inline(always)]
pub(crate) fn map1_pair<const N: usize>(
    x: [f64; N],
    kernel: impl Fn(f64) -> (f64, f64),
) -> ([f64; N], [f64; N]) {
    let (mut first, mut second) = ([0.0; N], [0.0; N]);
    for lane in 0..N {
        (first[lane], second[lane]) = kernel(x[lane]);
    }
    (first, second)
}

/// Applies a two-argument one-lane kernel to every pair of lanes.
#[inline(always)]
pub(crate) fn map2<const N: usize>(
    a: [f64; N],
    b: [f64; N],
    kernel: impl Fn(f64, f64) -> f64,
) -> [f64; N] {
    let mut out = [0.0; N];
    for lane in 0..N {
        out[lane] = kernel(a[lane], b[lane]);
    }
    out
}

/// `if condition { a } else { b }` on values that are both computed already:
/// a select, never a branch once inlined.
#[inline(always)]
pub(crate) fn select(condition: bool, a: f64, b: f64) -> f64 {
    if condition { a } else { b }
}

/// `x` rounded to the nearest integer (ties to even), as a float and as an
/// integer; `|x| < 2^51`.
#[inline(always)]
pub(crate) fn round_to_int(x: f64) -> (f64, i64) {
    let shifted = x + MAGIC;
    let rounded = shifted - MAGIC;
    let integer = shifted.to_bits() as i64 - MAGIC.to_bits() as i64;
    (rounded, integer)
}

/// The integer `k` as a float, exactly; `|k| < 2^51`.
#[inline(always)]
pub(crate) fn int_to_float(k: i64) -> f64 {
    f64::from_bits((MAGIC.to_bits() as i64 + k) as u64) - MAGIC
}

/// `2^k` for `-1022 <= k <= 1023`.
#[inline(always)]
pub(crate) fn pow2(k: i64) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// Defines the public pair of a one-lane kernel: the scalar function, which is
/// the one-lane case, and the lane-wise function over `[f64; N]`. The doc
/// comment given is the scalar function's.
macro_rules! lane_functions {
    ($(#[$doc:meta])* $scalar:ident, $lanes:ident, |$x:ident| $kernel:ident) => {
        $(#[$doc])*
        #[inline]
        pub fn $scalar($x: f64) -> f64 {
            $lanes([$x])[0]
        }

        #[doc = concat!("[`", stringify!($scalar), "`] lane by lane: bit for bit the scalar result.")]
        #[inline]
        pub fn $lanes<const N: usize>($x: [f64; N]) -> [f64; N] {
            $crate::bits::map1($x, $kernel)
        }
    };
    ($(#[$doc:meta])* $scalar:ident, $lanes:ident, |$a:ident, $b:ident| $kernel:ident) => {
        $(#[$doc])*
        #[inline]
        pub fn $scalar($a: f64, $b: f64) -> f64 {
            $lanes([$a], [$b])[0]
        }

        #[doc = concat!("[`", stringify!($scalar), "`] lane by lane: bit for bit the scalar result.")]
        #[inline]
        pub fn $lanes<const N: usize>($a: [f64; N], $b: [f64; N]) -> [f64; N] {
            $crate::bits::map2($a, $b, $kernel)
        }
    };
}
pub(crate) use lane_functions;
