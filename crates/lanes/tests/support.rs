//! Shared helpers: ulp distances and the inputs every test draws from.

use proptest::prelude::*;

/// The distance in units in the last place between two floats of the same
/// sign class (`0` when both are NaN or bit-equal); infinite when exactly one
/// is NaN.
pub fn ulp_distance(a: f64, b: f64) -> f64 {
    if a.is_nan() && b.is_nan() {
        return 0.0;
    }
    if a.is_nan() || b.is_nan() {
        return f64::INFINITY;
    }
    // Map the floats onto a monotone integer line (negatives mirrored).
    let key = |v: f64| {
        let bits = v.to_bits() as i64;
        if bits < 0 { i64::MIN - bits } else { bits }
    };
    (key(a) as i128 - key(b) as i128).unsigned_abs() as f64
}

/// Values that exercise the special cases: signed zeros, subnormals, the
/// extremes, infinities and NaN.
pub const SPECIAL: [f64; 16] = [
    0.0,
    -0.0,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    f64::MAX,
    f64::MIN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    1.0,
    -1.0,
    0.5,
    std::f64::consts::PI,
    -std::f64::consts::FRAC_PI_2,
];

/// Any float: arbitrary bit patterns (all classes) half of the time, the
/// special values and moderate magnitudes otherwise.
pub fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<u64>().prop_map(f64::from_bits),
        proptest::sample::select(SPECIAL.to_vec()),
        -1e3..1e3f64,
        -10.0..10.0f64,
    ]
}

/// A small deterministic generator (SplitMix64) for the sampled comparisons.
#[derive(Debug)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform float in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        lo + (hi - lo) * unit
    }
}
