//! One `act` + `learn` step of the fuzzy actor–critic learner, in the usual loop
//! (the firing of `s_{t+1}` is reused by the next `act`): the paper's 3 x 3 grid
//! (27 rules, 8 firing) and 3 inputs x 7 sets (343 rules, 8 firing). The time should
//! be nearly flat in the number of sets.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{Facl, FaclValidParams, Learner, RuleGrid, Transition};
use std::hint::black_box;

/// A fixed cycle of varied states inside (and a little outside) the paper's ranges.
fn states() -> Vec<[f64; 3]> {
    (0..64)
        .map(|i| {
            let x = i as f64 * 0.7;
            [11.0 * x.sin(), 1.1 * (1.3 * x).cos(), 1.1 * (0.7 * x).sin()]
        })
        .collect()
}

fn bench_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("facl_act_learn");
    for sets in [3usize, 7] {
        let grid = RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0), (-1.0, 1.0)], sets)
            .expect("valid grid");
        let mut facl = Facl::new(grid, FaclValidParams::default());
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let xs = states();
        let label = format!("3x{sets}");
        group.bench_with_input(BenchmarkId::from_parameter(&label), &sets, |b, _| {
            let mut i = 0;
            b.iter(|| {
                let (s, next) = (&xs[i], &xs[(i + 1) % xs.len()]);
                i = (i + 1) % xs.len();
                let action = facl.act(black_box(s), &mut rng).expect("act");
                let reward = -0.01 * next[0].abs();
                black_box(
                    facl.learn(&Transition::new(s, action, reward, black_box(next), false))
                        .expect("learn"),
                )
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
