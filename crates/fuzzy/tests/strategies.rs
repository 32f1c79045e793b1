//! Shared proptest strategies.

use proptest::prelude::*;
use skfacl_fuzzy::{Partition, RuleGrid};

/// A finite input, inside or far outside typical ranges.
pub fn finite_input() -> impl Strategy<Value = f64> {
    prop_oneof![
        -20.0..20.0f64,
        -1e6..1e6f64,
        Just(0.0),
        Just(-10.0),
        Just(10.0),
        Just(f64::MAX),
        Just(f64::MIN),
    ]
}

/// A uniform partition with random bounds and 2..=12 sets.
pub fn uniform_partition() -> impl Strategy<Value = Partition> {
    (-100.0..100.0f64, 0.01..200.0f64, 2usize..=12)
        .prop_map(|(lo, width, n)| Partition::uniform(lo, lo + width, n).expect("valid"))
}

/// A partition with random, strictly increasing peaks (exercises the search path).
pub fn irregular_partition() -> impl Strategy<Value = Partition> {
    (-50.0..50.0f64, prop::collection::vec(0.05..10.0f64, 1..8)).prop_map(|(start, gaps)| {
        let mut peaks = vec![start];
        for g in gaps {
            let last = *peaks.last().expect("non-empty");
            peaks.push(last + g);
        }
        Partition::from_peaks(peaks).expect("increasing")
    })
}

/// Either kind of partition.
pub fn partition() -> impl Strategy<Value = Partition> {
    prop_oneof![uniform_partition(), irregular_partition()]
}

/// A grid of 1..=5 inputs with its input vector.
pub fn grid_and_inputs() -> impl Strategy<Value = (RuleGrid, Vec<f64>)> {
    prop::collection::vec(partition(), 1..=5).prop_flat_map(|parts| {
        let k = parts.len();
        (
            Just(RuleGrid::new(parts).expect("valid grid")),
            prop::collection::vec(finite_input(), k),
        )
    })
}
