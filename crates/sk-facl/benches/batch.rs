//! Training runs alone and in batches: time per pursuer-step (one pursuer's
//! guide, features, act, learn and reward, and its share of the environment).
//! Case 2, the default configuration; whole episodes, scaled to the steps done.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
mod common;

use common::team;
use sk_facl::{Agent, BatchRun, TrainConfig, train, train_batch, train_pursuit_batch};
use skfacl_pursuit_game::PursuitGame;
use std::time::{Duration, Instant};

const EPISODES: usize = 4;

fn bench_batch(c: &mut Criterion) {
    let mut group = c.benchmark_group("pursuer_step");
    let config = TrainConfig {
        episodes: EPISODES,
        ..TrainConfig::default()
    };
    group.bench_function("alone", |b| {
        let (mut agent, mut game) = team(1);
        b.iter_custom(|iters| {
            let (mut steps, mut elapsed) = (0u64, 0.0);
            while steps < iters {
                let start = Instant::now();
                let report = train(&mut agent, &mut game, &config, |_| {}).expect("training");
                elapsed += start.elapsed().as_secs_f64();
                steps += 2 * report.steps as u64;
            }
            Duration::from_secs_f64(elapsed * iters as f64 / steps as f64)
        });
    });
    for (name, fast) in [("batch", false), ("pursuit_batch", true)] {
        for width in [1usize, 2, 8, 16] {
            group.bench_with_input(BenchmarkId::new(name, width), &width, |b, &width| {
                let mut teams: Vec<(Agent, PursuitGame)> = (0..width as u64).map(team).collect();
                b.iter_custom(|iters| {
                    let (mut steps, mut elapsed) = (0u64, 0.0);
                    while steps < iters {
                        let mut runs: Vec<BatchRun<'_, Agent, PursuitGame>> = teams
                            .iter_mut()
                            .map(|(agent, env)| BatchRun { agent, env, config })
                            .collect();
                        let start = Instant::now();
                        let reports = if fast {
                            train_pursuit_batch(&mut runs, |_, _| {})
                        } else {
                            train_batch(&mut runs, |_, _| {})
                        }
                        .expect("batchable");
                        elapsed += start.elapsed().as_secs_f64();
                        for report in reports {
                            steps += 2 * report.expect("training").steps as u64;
                        }
                    }
                    Duration::from_secs_f64(elapsed * iters as f64 / steps as f64)
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_batch);
criterion_main!(benches);
