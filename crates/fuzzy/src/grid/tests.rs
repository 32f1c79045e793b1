//! Unit tests of the rule grid: the unrolled firing against the general loop,
//! exact reciprocals, and peaks and ends.

#![allow(
    clippy::disallowed_methods,
    reason = "tests compute expected values with std's math"
)]

use super::axis::exact_reciprocal;
use super::*;
use proptest::prelude::*;

/// The firing of the straightforward doubling loop, for a grid of any size.
fn general(grid: &RuleGrid, x: &[f64]) -> Vec<(u64, u64)> {
    let mut buf = vec![(0, 0.0); 1 << grid.num_inputs()];
    let len = grid.fire_any(x, &mut buf);
    buf[..len]
        .iter()
        .map(|&(l, s)| (l as u64, s.to_bits()))
        .collect()
}

fn fired(grid: &RuleGrid, x: &[f64]) -> Vec<(u64, u64)> {
    let mut firing = grid.new_firing();
    grid.fire(x, &mut firing).unwrap();
    firing
        .rules()
        .iter()
        .map(|&(l, s)| (l as u64, s.to_bits()))
        .collect()
}

/// An input value that often sits on a peak, an end, or just beside one.
fn input(p: &Partition) -> impl Strategy<Value = f64> + use<> {
    let peaks = p.peaks().to_vec();
    let (lo, hi) = (p.lo(), p.hi());
    prop_oneof![
        (0..peaks.len()).prop_map(move |i| peaks[i]),
        (lo - 1.0)..(hi + 1.0),
        prop_oneof![Just(lo), Just(hi), Just(f64::INFINITY), Just(f64::MIN)],
    ]
}

fn partition() -> impl Strategy<Value = Partition> {
    prop_oneof![
        (-5.0..5.0f64, 0.1..10.0f64, 2usize..=6).prop_map(|(lo, w, n)| Partition::uniform(
            lo,
            lo + w,
            n
        )
        .unwrap()),
        prop::collection::vec(0.1..3.0f64, 1..5).prop_map(|gaps| {
            let peaks = gaps
                .iter()
                .scan(0.0, |at, g| {
                    *at += g;
                    Some(*at)
                })
                .collect::<Vec<_>>();
            Partition::from_peaks([vec![0.0], peaks].concat()).unwrap()
        }),
    ]
}

fn grid_and_input() -> impl Strategy<Value = (RuleGrid, Vec<f64>)> {
    prop::collection::vec(partition(), 1..=4).prop_flat_map(|parts| {
        let inputs: Vec<_> = parts.iter().map(input).collect();
        (Just(RuleGrid::new(parts).unwrap()), inputs)
    })
}

proptest! {
    #[test]
    fn small_grids_fire_exactly_as_the_general_loop((grid, x) in grid_and_input()) {
        prop_assert_eq!(fired(&grid, &x), general(&grid, &x));
    }
}

proptest! {
    /// The multiplication that replaces the division for power-of-two steps is
    /// exact: the same bits as `offset / step`, over the whole exponent range.
    #[test]
    fn power_of_two_steps_multiply_exactly(
        exponent in -1000i32..1000,
        offset in prop_oneof![-1e3..1e3f64, any::<f64>().prop_filter("finite", |x| x.is_finite())],
    ) {
        let step = 2f64.powi(exponent);
        prop_assert!(exact_reciprocal(step));
        prop_assert_eq!((offset * (1.0 / step)).to_bits(), (offset / step).to_bits());
    }
}

#[test]
fn only_powers_of_two_with_normal_reciprocals_skip_the_division() {
    for step in [1.0, 0.5, 2.0, 1024.0, 2f64.powi(-1000), 2f64.powi(1000)] {
        assert!(exact_reciprocal(step), "{step}");
    }
    for step in [
        10.0,
        0.1,
        3.0,
        1.5,
        f64::MIN_POSITIVE / 2.0,
        2f64.powi(1023),
        f64::INFINITY,
    ] {
        assert!(!exact_reciprocal(step), "{step}");
    }
    // The paper's grid: s1 (step 10) divides, s2 and s3 (step 1) multiply.
    let grid = RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0), (-1.0, 1.0)], 3).unwrap();
    let pow2: Vec<bool> = grid.axes.iter().map(|a| a.pow2).collect();
    assert_eq!(pow2, [false, true, true]);
}

#[test]
fn peaks_and_ends_fire_one_set() {
    let grid = RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0), (-1.0, 1.0)], 3).unwrap();
    // Upper end, interior peak, lower end: one rule, the (2, 1, 0) corner.
    let one = fired(&grid, &[10.0, 0.0, -1.0]);
    assert_eq!(one, vec![(21, 1.0f64.to_bits())]);
    assert_eq!(one, general(&grid, &[10.0, 0.0, -1.0]));
    // Saturated beyond the ends too.
    assert_eq!(fired(&grid, &[1e300, 0.0, -7.0]), one);
    // One input between sets: two rules, lower set first.
    let two = fired(&grid, &[10.0, 0.25, -1.0]);
    assert_eq!(two, vec![(21, 0.75f64.to_bits()), (24, 0.25f64.to_bits())]);
}
