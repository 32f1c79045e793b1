//! The branching scalar `sin_cos` and `atan2` against the branch-free lane
//! kernel, bit for bit, on a deterministic sweep of every input class.
//!
//! Ten million inputs per function in an optimised build (`cargo test
//! --release`, well under a second each); an unoptimised build checks the first
//! 500,000 of the same stream.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use skfacl_lanes::{SIN_COS_MAX, atan2, atan2_lanes, sin_cos, sin_cos_lanes};

use crate::support::{SPECIAL, SplitMix};

/// Inputs per function.
const COUNT: usize = if cfg!(debug_assertions) {
    500_000
} else {
    10_000_000
};

/// `x` moved by `steps` units in the last place (through zero and into the
/// infinities, as the bit patterns go).
fn ulps_away(x: f64, steps: i64) -> f64 {
    let bits = x.to_bits() as i64;
    let moved = if x.is_sign_negative() {
        bits - steps
    } else {
        bits + steps
    };
    f64::from_bits(moved as u64)
}

/// `x` or `-x`, by the lowest bit of `coin`.
fn signed(x: f64, coin: u64) -> f64 {
    if coin & 1 == 0 { x } else { -x }
}

/// `±2^e * m` with `e` uniform in `[lo, hi)`, `m` in `[1, 2)`.
fn log_uniform(rng: &mut SplitMix, lo: f64, hi: f64) -> f64 {
    let magnitude = rng.uniform(lo, hi).exp2() * rng.uniform(1.0, 2.0);
    signed(magnitude, rng.next_u64())
}

/// A few ulps around `x`.
fn near(rng: &mut SplitMix, x: f64) -> f64 {
    ulps_away(x, (rng.next_u64() % 65) as i64 - 32)
}

/// The `i`-th argument of `sin_cos`, cycling through the input classes.
fn sin_cos_input(rng: &mut SplitMix, i: usize) -> f64 {
    match i % 12 {
        0 => rng.uniform(-PI, PI),
        1 => rng.uniform(-1e5, 1e5),
        2 => rng.uniform(-SIN_COS_MAX, SIN_COS_MAX),
        // Arbitrary bit patterns: subnormals, huge values, NaN payloads, both signs.
        3 => f64::from_bits(rng.next_u64()),
        // Near multiples of pi/4: where the quadrant count rounds the other way.
        4 => {
            let k = (rng.next_u64() % 4096) as f64 - 2048.0;
            near(rng, k * FRAC_PI_4)
        }
        // Near multiples of pi/2: the cancellation that picks the third round.
        5 => {
            let k = (rng.next_u64() % (1 << 20)) as f64 - (1 << 19) as f64;
            near(rng, k * FRAC_PI_2)
        }
        // Around the end of the unreduced range and the range limit.
        6 => signed(near(rng, 0.78), rng.next_u64()),
        7 => signed(near(rng, SIN_COS_MAX), rng.next_u64()),
        8 => log_uniform(rng, -1074.0, 20.0),
        9 => rng.uniform(-0.78, 0.78),
        10 => signed(f64::from_bits(rng.next_u64() % (1 << 52)), rng.next_u64()),
        _ => SPECIAL[(rng.next_u64() % SPECIAL.len() as u64) as usize],
    }
}

/// The `i`-th argument pair `(y, x)` of `atan2`, cycling through the classes.
fn atan2_input(rng: &mut SplitMix, i: usize) -> (f64, f64) {
    match i % 12 {
        0 => (rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3)),
        1 => (
            log_uniform(rng, -600.0, 600.0),
            log_uniform(rng, -600.0, 600.0),
        ),
        2 => (
            f64::from_bits(rng.next_u64()),
            f64::from_bits(rng.next_u64()),
        ),
        // |y / x| tiny and huge, into the subnormals and to overflow.
        3 | 4 => {
            let x = rng.uniform(-1e3, 1e3);
            let y = log_uniform(rng, -1100.0, -20.0) * x;
            if i % 12 == 3 { (y, x) } else { (x, y) }
        }
        // The ratio near the kernel's thresholds 7/16 and 11/16 and near 1.
        5 => {
            let x = log_uniform(rng, -30.0, 30.0);
            let t = [0.4375, 0.6875, 1.0][(rng.next_u64() % 3) as usize];
            let y = signed(near(rng, t * x.abs()), rng.next_u64());
            if rng.next_u64() & 1 == 0 {
                (y, x)
            } else {
                (x, y)
            }
        }
        // The axes: one argument a signed zero.
        6 => {
            let zero = signed(0.0, rng.next_u64());
            let other = log_uniform(rng, -1074.0, 1023.0);
            if rng.next_u64() & 1 == 0 {
                (zero, other)
            } else {
                (other, zero)
            }
        }
        // One argument infinite.
        7 => {
            let inf = signed(f64::INFINITY, rng.next_u64());
            let other = f64::from_bits(rng.next_u64());
            if rng.next_u64() & 1 == 0 {
                (inf, other)
            } else {
                (other, inf)
            }
        }
        // Subnormal pairs.
        8 => (
            signed(f64::from_bits(rng.next_u64() % (1 << 52)), rng.next_u64()),
            signed(f64::from_bits(rng.next_u64() % (1 << 52)), rng.next_u64()),
        ),
        9 => {
            let x = rng.uniform(-10.0, 10.0);
            (signed(x, rng.next_u64()), x)
        }
        10 => (rng.uniform(-PI, PI), rng.uniform(-1.0, 1.0)),
        _ => {
            let pick =
                |rng: &mut SplitMix| SPECIAL[(rng.next_u64() % SPECIAL.len() as u64) as usize];
            (pick(rng), pick(rng))
        }
    }
}

#[test]
fn scalar_sin_cos_matches_the_lane_kernel() {
    let mut rng = SplitMix(0x5eed_51c0);
    for chunk in 0..COUNT / 4 {
        let x: [f64; 4] = std::array::from_fn(|lane| sin_cos_input(&mut rng, 4 * chunk + lane));
        let (s, c) = sin_cos_lanes(x);
        for lane in 0..4 {
            let (sin, cos) = sin_cos(x[lane]);
            assert_eq!(
                (sin.to_bits(), cos.to_bits()),
                (s[lane].to_bits(), c[lane].to_bits()),
                "sin_cos({:e}) (bits {:#x})",
                x[lane],
                x[lane].to_bits()
            );
        }
    }
}

#[test]
fn scalar_atan2_matches_the_lane_kernel() {
    let mut rng = SplitMix(0x5eed_a7a2);
    for chunk in 0..COUNT / 4 {
        let pairs: [(f64, f64); 4] =
            std::array::from_fn(|lane| atan2_input(&mut rng, 4 * chunk + lane));
        let (y, x) = (pairs.map(|p| p.0), pairs.map(|p| p.1));
        let lanes = atan2_lanes(y, x);
        for lane in 0..4 {
            assert_eq!(
                atan2(y[lane], x[lane]).to_bits(),
                lanes[lane].to_bits(),
                "atan2({:e}, {:e}) (bits {:#x}, {:#x})",
                y[lane],
                x[lane],
                y[lane].to_bits(),
                x[lane].to_bits()
            );
        }
    }
}
