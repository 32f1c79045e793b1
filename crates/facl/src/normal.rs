//! A portable standard-normal sampler: the exploration noise of eq. (8).

use rand::Rng;
use rand::distr::Distribution;

use crate::ziggurat_tables::{ZIG_NORM_F, ZIG_NORM_R, ZIG_NORM_X};

/// The standard normal distribution `N(0, 1)`, sampled by the ZIGNOR variant of the
/// ziggurat method (Doornik 2005, "An Improved Ziggurat Method to Generate Normal
/// Random Samples") with [`skfacl_lanes`]' pure-Rust `exp` and `ln`, so a seed
/// gives the same draws on every platform (and in every lane of a lockstep batch).
///
/// **Ported from `rand_distr` 0.5.1** (`StandardNormal` in `src/normal.rs` and the
/// `ziggurat` helper in `src/utils.rs`; Copyright 2018 Developers of the Rand
/// project, Copyright 2013 The Rust Project Developers; MIT or Apache-2.0): the
/// same algorithm, the same tables, and the same use of the generator, word for
/// word. `rand_distr` evaluates `exp` (the wedge test) and `ln` (the tail) through
/// `num_traits::Float`, which is the platform's C library (glibc, macOS's libm,
/// the Windows CRT) whenever any crate in the build enables `num-traits/std`, and
/// the `libm` crate otherwise; those differ in the last bit for some arguments, so
/// the same seed could give different draws on different systems, or in different
/// builds on one system. Here both always come from [`skfacl_lanes`] (musl's
/// algorithms, branch-free, with bits fixed for every lane width and instruction
/// set).
///
/// Per draw: one `u64` from the generator (8 bits choose the layer, the top 52 the
/// uniform in `[-1, 1)`), accepted at once about 99 % of the time; the rejected
/// wedge tests take one more `u64`, the tail two per attempt (`P(|z| > 3.654)` is
/// about `2.6e-4`). Each `act` of [`Facl`](crate::Facl) takes exactly one draw.
///
/// ```
/// use rand::{SeedableRng, distr::Distribution};
/// use rand_chacha::ChaCha8Rng;
/// use skfacl_facl::StandardNormal;
///
/// let mut rng = ChaCha8Rng::seed_from_u64(1);
/// let z: Vec<f64> = (0..10_000).map(|_| StandardNormal.sample(&mut rng)).collect();
/// let mean = z.iter().sum::<f64>() / z.len() as f64;
/// assert!(mean.abs() < 0.05);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StandardNormal;

impl Distribution<f64> for StandardNormal {
    #[inline]
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        loop {
            // rand_distr's `ziggurat(rng, symmetric = true, ...)`: the low 8 bits pick
            // the layer, the high 52 make `u` in [-1, 1) (a float in [2, 4) minus 3).
            let bits = rng.next_u64();
            let i = (bits & 0xff) as usize;
            let u = float_with_exponent(bits >> 12, 1) - 3.0;
            let x = u * ZIG_NORM_X[i];
            if x.abs() < ZIG_NORM_X[i + 1] {
                return x;
            }
            if i == 0 {
                return tail(rng, u);
            }
            // `f_{i+1} + U (f_i - f_{i+1}) < pdf(x)` with `U = rng.random::<f64>()`.
            let uniform = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
            let f = ZIG_NORM_F[i + 1] + (ZIG_NORM_F[i] - ZIG_NORM_F[i + 1]) * uniform;
            if f < skfacl_lanes::exp(-x * x / 2.0) {
                return x;
            }
        }
    }
}

/// The float with mantissa bits `fraction` (52 bits) and unbiased exponent
/// `exponent`: `rand`'s `into_float_with_exponent`.
#[inline]
fn float_with_exponent(fraction: u64, exponent: u64) -> f64 {
    f64::from_bits(fraction | ((1023 + exponent) << 52))
}

/// `rand`'s `Open01` for `f64`: 52 random bits as a float in `(0, 1)`.
#[inline]
fn open01<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    float_with_exponent(rng.next_u64() >> 12, 0) - (1.0 - f64::EPSILON / 2.0)
}

/// Marsaglia's tail method beyond `R = x_1`, on the side of `u`'s sign
/// (rand_distr's `zero_case`, with the same initial values and loop test).
#[cold]
#[inline(never)]
fn tail<R: Rng + ?Sized>(rng: &mut R, u: f64) -> f64 {
    let (mut x, mut y) = (1.0f64, 0.0f64);
    while -2.0 * y < x * x {
        let (x_uniform, y_uniform) = (open01(rng), open01(rng));
        x = skfacl_lanes::ln(x_uniform) / ZIG_NORM_R;
        y = skfacl_lanes::ln(y_uniform);
    }
    if u < 0.0 {
        x - ZIG_NORM_R
    } else {
        ZIG_NORM_R - x
    }
}

#[cfg(test)]
#[allow(
    clippy::float_cmp,
    reason = "the table edges and conversions are exact"
)]
mod tests {
    use super::*;
    use rand::RngCore;

    /// A generator that returns the given words, in order.
    struct Words {
        words: Vec<u64>,
        next: usize,
    }

    impl Words {
        fn remaining(&self) -> usize {
            self.words.len() - self.next
        }
    }

    impl RngCore for Words {
        fn next_u32(&mut self) -> u32 {
            self.next_u64() as u32
        }
        fn next_u64(&mut self) -> u64 {
            self.next += 1;
            self.words[self.next - 1]
        }
        fn fill_bytes(&mut self, _: &mut [u8]) {
            unreachable!("the sampler reads whole words")
        }
    }

    fn words(w: &[u64]) -> Words {
        Words {
            words: w.to_vec(),
            next: 0,
        }
    }

    #[test]
    fn the_conversions_are_rands() {
        // [2, 4) - 3 spans [-1, 1); Open01 spans (0, 1).
        assert_eq!(float_with_exponent(0, 1) - 3.0, -1.0);
        assert_eq!(
            float_with_exponent((1 << 52) - 1, 1) - 3.0,
            1.0 - 2.0 * f64::EPSILON
        );
        assert_eq!(open01(&mut words(&[0])), f64::EPSILON / 2.0);
        assert_eq!(open01(&mut words(&[u64::MAX])), 1.0 - f64::EPSILON / 2.0);
    }

    #[test]
    fn a_word_in_a_layer_is_one_draw() {
        // Layer 5, u = 0.5 (3.5 in [2, 4): mantissa 3 * 2^50): accepted, 0.5 x_5.
        let bits = (3u64 << 50 << 12) | 5;
        let mut rng = words(&[bits]);
        assert_eq!(StandardNormal.sample(&mut rng), 0.5 * ZIG_NORM_X[5]);
        assert_eq!(rng.remaining(), 0);
    }

    #[test]
    fn the_base_strip_beyond_r_goes_to_the_tail_on_u_sign() {
        // Layer 0 with u = -1: |x| = x_0 > x_1, the tail on the negative side. Its
        // uniforms: open01(2^63) = 0.5 + eps/2 for x, and open01(0) = eps/2 for y,
        // so -2y = -2 ln(eps/2) exceeds x^2 at once.
        let mut rng = words(&[0, 1 << 63, 0]);
        let z = StandardNormal.sample(&mut rng);
        let x = skfacl_lanes::ln(0.5 + f64::EPSILON / 2.0) / ZIG_NORM_R;
        assert_eq!(z, x - ZIG_NORM_R);
        assert!(z < -ZIG_NORM_R);
        assert_eq!(rng.remaining(), 0);
        // Layer 0 with u = 1 - 2 eps (all 52 bits set): the positive side.
        let mut rng = words(&[!0xff, 1 << 63, 0]);
        assert_eq!(StandardNormal.sample(&mut rng), ZIG_NORM_R - x);
    }
}
