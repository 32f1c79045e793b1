//! The portable standard-normal sampler: draw for draw against `rand_distr`'s, and
//! its distribution.

use rand::SeedableRng;
use rand::distr::Distribution;
use rand_chacha::ChaCha8Rng;
use skfacl_facl::StandardNormal;

/// `x_1` of the ziggurat: draws beyond it come from the tail algorithm (`ln`).
const TAIL: f64 = 3.654_152_885_361_009;

/// Draws per seed, and seeds.
const DRAWS: usize = 1_000_000;
const SEEDS: [u64; 4] = [0, 1, 42, 0x5eed];

/// Against `rand_distr::StandardNormal` on the same generator: every draw consumes
/// the same words (the streams stay aligned), and every draw outside the tail is
/// bit-identical. A tail draw (`|z| > x_1`, `x_1 - ln(u) / x_1`) may differ where
/// `rand_distr`'s `ln` (the platform's C library in this build, see
/// [`StandardNormal`]) rounds differently from `skfacl_lanes::ln`; such draws must
/// be rare and within a few ulps, and are printed.
///
/// Measured on x86_64 Linux, glibc 2.36: 2 of the 4,000,000 draws (1,022 in the
/// tail) differ, each by 1 ulp (also 2 with the `libm` crate's `log`, whose
/// algorithm `skfacl-lanes` runs branch-free). glibc's `log` (ARM's
/// optimized-routines code) and FreeBSD's `e_log.c` disagree in the last bit for
/// about 7 % of arguments, and `x_1 - ln(u) / x_1` rounds most of that away. (The
/// wedge test's `exp` also differs in the last bit for about 10 % of arguments, but
/// changes a comparison only within an ulp of the density: never seen.)
#[test]
fn draws_are_rand_distrs_draw_for_draw() {
    let (mut tails, mut different) = (0usize, Vec::new());
    for seed in SEEDS {
        let mut ours = ChaCha8Rng::seed_from_u64(seed);
        let mut reference = ours.clone();
        for draw in 0..DRAWS {
            let z: f64 = StandardNormal.sample(&mut ours);
            let expected: f64 = rand_distr::StandardNormal.sample(&mut reference);
            assert_eq!(
                ours.get_word_pos(),
                reference.get_word_pos(),
                "seed {seed}, draw {draw}: the streams drifted apart"
            );
            tails += usize::from(expected.abs() > TAIL);
            if z.to_bits() != expected.to_bits() {
                different.push((seed, draw, z, expected));
            }
        }
    }
    // About 2.6e-4 of all draws are tail draws: the comparison covers that path.
    assert!(tails > 500, "only {tails} tail draws");
    for &(seed, draw, z, expected) in &different {
        let ulps = z.to_bits().abs_diff(expected.to_bits());
        assert!(
            expected.abs() > TAIL && ulps <= 4,
            "seed {seed}, draw {draw}: {z} != rand_distr's {expected} ({ulps} ulps)"
        );
    }
    assert!(
        different.len() * 50 <= tails,
        "{} of {tails} tail draws differ: more than rounding",
        different.len()
    );
    println!(
        "{} of {} draws ({tails} in the tail) differ from rand_distr's: {different:?}",
        different.len(),
        SEEDS.len() * DRAWS
    );
}

/// The number of `draws` beyond `k` standard deviations must be within five
/// binomial standard deviations of `n P(|Z| > k)`.
fn assert_tail_fraction(draws: &[f64], k: f64, probability: f64) {
    let n = draws.len() as f64;
    let count = draws.iter().filter(|z| z.abs() > k).count() as f64;
    let expected = n * probability;
    let sd = (n * probability * (1.0 - probability)).sqrt();
    assert!(
        (count - expected).abs() < 5.0 * sd,
        "P(|Z| > {k}): {count} of {n}, expected {expected} +- {sd}"
    );
}

#[test]
fn draws_have_the_moments_and_tails_of_a_standard_normal() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let draws: Vec<f64> = (0..4_000_000)
        .map(|_| StandardNormal.sample(&mut rng))
        .collect();
    let n = draws.len() as f64;
    let mean = draws.iter().sum::<f64>() / n;
    let variance = draws.iter().map(|z| (z - mean) * (z - mean)).sum::<f64>() / (n - 1.0);
    let skewness = draws.iter().map(|z| (z - mean).powi(3)).sum::<f64>() / n;
    let kurtosis = draws.iter().map(|z| (z - mean).powi(4)).sum::<f64>() / n;
    // Standard errors: 1/sqrt(n), sqrt(2/n), sqrt(6/n), sqrt(96/n); five of each.
    assert!(mean.abs() < 5.0 / n.sqrt(), "mean {mean}");
    assert!(
        (variance - 1.0).abs() < 5.0 * (2.0 / n).sqrt(),
        "variance {variance}"
    );
    assert!(
        skewness.abs() < 5.0 * (6.0 / n).sqrt(),
        "skewness {skewness}"
    );
    assert!(
        (kurtosis - 3.0).abs() < 5.0 * (96.0 / n).sqrt(),
        "kurtosis {kurtosis}"
    );
    // Two-sided tail probabilities 2 (1 - Phi(k)); 3.654 is where the tail
    // algorithm takes over, 4 and 4.5 lie entirely inside it.
    for (k, probability) in [
        (1.0, 0.317_310_507_862_914),
        (2.0, 0.045_500_263_896_358),
        (3.0, 0.002_699_796_063_260),
        (TAIL, 2.580_816_581_887e-4),
        (4.0, 6.334_248_366_624e-5),
        (4.5, 6.795_346_249_461e-6),
    ] {
        assert_tail_fraction(&draws, k, probability);
    }
    // Both sides of the tail are used equally.
    let positive = draws.iter().filter(|&&z| z > TAIL).count() as f64;
    let negative = draws.iter().filter(|&&z| z < -TAIL).count() as f64;
    let sd = (positive + negative).sqrt() / 2.0;
    assert!(
        (positive - negative).abs() / 2.0 < 5.0 * sd,
        "{positive} vs {negative}"
    );
    assert!(draws.iter().all(|z| z.is_finite()));
}

#[test]
fn the_same_seed_gives_the_same_draws() {
    let draw = |seed| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..1000)
            .map(|_| StandardNormal.sample(&mut rng))
            .map(f64::to_bits)
            .collect::<Vec<_>>()
    };
    assert_eq!(draw(3), draw(3));
    assert_ne!(draw(3), draw(4));
}
