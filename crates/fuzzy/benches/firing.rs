//! Firing + TSK output cost: 3 inputs with 3, 5, 7 and 11 sets, and 1 to 6 inputs
//! with 3 sets. The time should stay flat in the number of sets (only 2^k rules fire).
#![allow(
    clippy::disallowed_methods,
    reason = "inputs are generated with std's math; the code measured uses libm"
)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use skfacl_fuzzy::{FuzzyInference, RuleGrid};
use std::hint::black_box;

fn states(k: usize) -> Vec<Vec<f64>> {
    // A fixed, varied set of states: interior points, peaks and out-of-range values.
    (0..64)
        .map(|i| {
            (0..k)
                .map(|j| (((i * 7 + j * 13) % 41) as f64 / 20.0 - 1.0) * 1.2)
                .collect()
        })
        .collect()
}

/// Benchmarks firing `grid` on its 64 states and reading the TSK output of
/// consequents `w`, under the id `param`.
fn fire_and_output(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    param: usize,
    grid: &RuleGrid,
    w: &[f64],
) {
    let mut firing = grid.new_firing();
    let xs = states(grid.num_inputs());
    group.bench_with_input(BenchmarkId::from_parameter(param), &param, |b, _| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 63; // 64 states: a mask, not a division
            grid.fire(black_box(&xs[i]), &mut firing).expect("fire");
            black_box(firing.output(w).expect("output"))
        });
    });
}

fn bench_sets(c: &mut Criterion) {
    let mut group = c.benchmark_group("fire_tsk_3_inputs");
    for n in [3usize, 5, 7, 11] {
        let grid = RuleGrid::uniform(&[(-1.0, 1.0); 3], n).expect("valid grid");
        let w: Vec<f64> = (0..grid.num_rules()).map(|l| (l as f64).sin()).collect();
        fire_and_output(&mut group, n, &grid, &w);
    }
    group.finish();
}

fn bench_inputs(c: &mut Criterion) {
    let mut group = c.benchmark_group("fire_tsk_3_sets");
    for k in 1usize..=6 {
        let grid = RuleGrid::uniform(&vec![(-1.0, 1.0); k], 3).expect("valid grid");
        let w: Vec<f64> = (0..grid.num_rules()).map(|l| (l as f64).cos()).collect();
        fire_and_output(&mut group, k, &grid, &w);
    }
    group.finish();
}

criterion_group!(benches, bench_sets, bench_inputs);
criterion_main!(benches);
