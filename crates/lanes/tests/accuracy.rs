//! The lane functions stay within a few ulp of `libm` (itself within 1 ulp of
//! the exact values) on a modest sample; the full measurement against a
//! high-precision reference is `examples/accuracy.rs`.

use skfacl_lanes::{atan2, exp, hypot, ln, sin_cos};

use crate::support::{SplitMix, ulp_distance};

const SAMPLES: usize = 20_000;

/// The largest ulp distance between `ours` and `reference` over `SAMPLES`
/// inputs drawn by `draw`.
fn max_ulp(
    seed: u64,
    draw: impl Fn(&mut SplitMix) -> (f64, f64),
    ours: impl Fn(f64, f64) -> f64,
    reference: impl Fn(f64, f64) -> f64,
) -> f64 {
    let mut rng = SplitMix(seed);
    (0..SAMPLES)
        .map(|_| {
            let (a, b) = draw(&mut rng);
            ulp_distance(ours(a, b), reference(a, b))
        })
        .fold(0.0, f64::max)
}

/// A float with a uniform exponent in `2^[lo, hi)` and a random mantissa.
fn log_uniform(rng: &mut SplitMix, lo: f64, hi: f64) -> f64 {
    rng.uniform(lo, hi).exp2() * rng.uniform(1.0, 2.0)
}

#[test]
fn exp_is_within_two_ulp_of_libm() {
    let draw = |rng: &mut SplitMix| (rng.uniform(-745.0, 709.7), 0.0);
    let worst = max_ulp(1, draw, |x, _| exp(x), |x, _| libm::exp(x));
    assert!(worst <= 2.0, "exp: {worst} ulp");
}

#[test]
fn ln_is_within_two_ulp_of_libm() {
    let draw = |rng: &mut SplitMix| (log_uniform(rng, -1074.0, 1023.0), 0.0);
    let worst = max_ulp(2, draw, |x, _| ln(x), |x, _| libm::log(x));
    assert!(worst <= 2.0, "ln: {worst} ulp");
    let near_one = |rng: &mut SplitMix| (rng.uniform(0.5, 2.0), 0.0);
    let worst = max_ulp(3, near_one, |x, _| ln(x), |x, _| libm::log(x));
    assert!(worst <= 2.0, "ln near 1: {worst} ulp");
}

#[test]
fn sin_cos_are_within_two_ulp_of_libm() {
    for (seed, range) in [(4, 4.0), (5, 1e5), (6, skfacl_lanes::SIN_COS_MAX)] {
        let draw = |rng: &mut SplitMix| (rng.uniform(-range, range), 0.0);
        let sin = max_ulp(seed, draw, |x, _| sin_cos(x).0, |x, _| libm::sin(x));
        let cos = max_ulp(seed, draw, |x, _| sin_cos(x).1, |x, _| libm::cos(x));
        assert!(
            sin <= 2.0 && cos <= 2.0,
            "|x| < {range}: sin {sin}, cos {cos} ulp"
        );
    }
}

#[test]
fn atan2_is_within_two_ulp_of_libm() {
    let draw = |rng: &mut SplitMix| (rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3));
    let worst = max_ulp(7, draw, atan2, libm::atan2);
    assert!(worst <= 2.0, "atan2: {worst} ulp");
    let wide = |rng: &mut SplitMix| {
        let sign = |rng: &mut SplitMix| if rng.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
        (
            sign(rng) * log_uniform(rng, -600.0, 600.0),
            sign(rng) * log_uniform(rng, -600.0, 600.0),
        )
    };
    let worst = max_ulp(8, wide, atan2, libm::atan2);
    assert!(worst <= 2.0, "atan2 (wide): {worst} ulp");
}

#[test]
fn hypot_is_within_two_ulp_of_libm() {
    let draw = |rng: &mut SplitMix| {
        (
            log_uniform(rng, -1074.0, 1023.0),
            log_uniform(rng, -1074.0, 1023.0),
        )
    };
    let worst = max_ulp(9, draw, hypot, libm::hypot);
    assert!(worst <= 2.0, "hypot: {worst} ulp");
    let close = |rng: &mut SplitMix| {
        let x = rng.uniform(-1e3, 1e3);
        (x, x * rng.uniform(0.0, 1.0))
    };
    let worst = max_ulp(10, close, hypot, libm::hypot);
    assert!(worst <= 2.0, "hypot (similar magnitudes): {worst} ulp");
}
