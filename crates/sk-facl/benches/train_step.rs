//! One full training step for two pursuers: environment step, and for each pursuer
//! guide, features, act, learn and reward. Measured over whole episodes and reported
//! per step actually taken (episodes end early on capture).

use criterion::{Criterion, criterion_group, criterion_main};
use sk_facl::{LearningConfig, Method, Mode, apollonius};
use skfacl_pursuit_game::{PursuitGame, Scenario};
use std::time::{Duration, Instant};

fn bench_training(c: &mut Criterion) {
    let mut group = c.benchmark_group("training_step_2_pursuers");
    let scenario = Scenario::case2();
    for method in [Method::KnowledgeControl, Method::SkFacl] {
        let mut game = PursuitGame::new(scenario.clone()).expect("valid scenario");
        let mut agent = LearningConfig::paper()
            .build(method, apollonius(), 2, 1)
            .expect("valid config");
        let mode = if method.learns() {
            Mode::Train
        } else {
            Mode::Greedy
        };
        group.bench_function(method.name(), |b| {
            // Whole episodes until `iters` steps are done, scaled to exactly `iters`.
            b.iter_custom(|iters| {
                let mut steps = 0u64;
                let start = Instant::now();
                while steps < iters {
                    let outcome = agent.run_episode(&mut game, 0, mode).expect("episode");
                    steps += outcome.steps.max(1) as u64;
                }
                let elapsed = start.elapsed().as_secs_f64();
                Duration::from_secs_f64(elapsed * iters as f64 / steps as f64)
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench_training);
criterion_main!(benches);
