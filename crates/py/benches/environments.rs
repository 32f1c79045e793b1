//! Steps of the Python layer's environments, without Python: one `AgentEnv`
//! step (two pursuers, the guide law, the rewards, the observation vectors), and
//! one step of a `VectorEnv` of 32 and 256 environments, on the caller's thread and
//! on two threads.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sk_facl::{LearningConfig, apollonius};
use skfacl_py::{ActionMode, AgentEnv, EnvConfig, EvaderMode, ScenarioOptions, VectorEnv};
use std::hint::black_box;

fn config() -> EnvConfig {
    EnvConfig {
        scenario: ScenarioOptions::default().load().expect("case2"),
        action: ActionMode::Correction {
            max_correction: std::f64::consts::PI,
        },
        guide: apollonius(),
        reward: LearningConfig::project_default().reward,
        evader: EvaderMode::Scripted,
        record: false,
    }
}

fn environments(c: &mut Criterion) {
    let mut group = c.benchmark_group("python_layer");
    group.throughput(Throughput::Elements(200));
    group.bench_function("agent_env_episode_200_steps", |b| {
        let mut env = AgentEnv::new(config()).expect("env");
        b.iter(|| {
            env.reset(0, true).expect("reset");
            for k in 0..200 {
                let a = f64::from(k % 7) / 7.0 - 0.5;
                black_box(env.step(&[a, -a]).expect("step"));
            }
        });
    });
    for (envs, threads) in [(32, 1), (256, 1), (256, 2)] {
        group.throughput(Throughput::Elements(envs as u64));
        group.bench_function(format!("vector_env_{envs}_step_{threads}_threads"), |b| {
            let mut vector = VectorEnv::new(&config(), envs, threads).expect("vector");
            let actions: Vec<f64> = (0..2 * envs).map(|k| (k % 9) as f64 / 9.0 - 0.4).collect();
            b.iter(|| vector.step(black_box(&actions)).expect("step"));
        });
    }
    group.finish();
}

criterion_group!(benches, environments);
criterion_main!(benches);
