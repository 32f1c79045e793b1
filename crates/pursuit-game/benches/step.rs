//! Cost of one environment step (eq. 1 update, metrics, capture test) with 2 and 16
//! pursuers, trajectory recording off and on. The pursuers fly fixed headings so
//! only the environment is timed; an ended episode is reset inside the loop.
#![allow(
    clippy::disallowed_methods,
    reason = "inputs are generated with std's math; the code measured uses skfacl-lanes"
)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use skfacl_pursuit_game::{Environment, Point2, PursuerSpec, PursuitGame, Scenario, StartNoise};
use std::hint::black_box;

/// Case 2 with `n` pursuers spread on a ring around the evader's path.
fn scenario(n: usize) -> Scenario {
    let mut s = Scenario::case2().with_capture_distance(None);
    s.pursuers = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            PursuerSpec {
                position: Point2::new(3000.0 * a.cos(), 3000.0 * a.sin()),
                heading: a + 3.0,
                speed: 45.0,
                model_error: None,
            }
        })
        .collect();
    s.start_noise = Some(StartNoise {
        position: 10.0,
        heading: 0.1,
    });
    s
}

fn bench_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    for n in [2usize, 16] {
        for recording in [false, true] {
            let mut game = PursuitGame::new(scenario(n)).expect("valid scenario");
            game.set_recording(recording);
            let actions: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
            let mut seed = 0;
            game.reset(seed).expect("reset");
            let id = if recording { "recording" } else { "plain" };
            group.bench_with_input(BenchmarkId::new(id, n), &n, |b, _| {
                b.iter(|| {
                    if game.is_done() {
                        seed += 1;
                        game.reset(seed).expect("reset");
                    }
                    let step = game.step(black_box(&actions)).expect("step");
                    black_box(step.observation.pursuers[0].distance)
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
