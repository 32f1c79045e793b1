//! One full training step for two pursuers: environment step, and for each pursuer
//! guide, features, act, learn and reward. Measured as whole 200-step episodes
//! divided by 200 (criterion reports the episode; the step is the episode / 200).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sk_facl::{LearningConfig, Method, Mode, apollonius};
use skfacl_pursuit_game::{PursuitGame, Scenario};
use std::hint::black_box;

fn bench_training(c: &mut Criterion) {
    let mut group = c.benchmark_group("training_step_2_pursuers");
    let scenario = Scenario::case2();
    let steps = scenario.num_steps() as u64;
    group.throughput(Throughput::Elements(steps));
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
            b.iter(|| black_box(agent.run_episode(&mut game, 0, mode).expect("episode")));
        });
    }
    group.finish();
}

criterion_group!(benches, bench_training);
criterion_main!(benches);
