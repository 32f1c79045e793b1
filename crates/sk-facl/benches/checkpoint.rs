//! What a checkpoint costs against the training it saves: writing one (the state,
//! its JSON, the atomic replacement with fsync) for a Case 2 run halfway through
//! 50,000 episodes (a curve of 25,000 episodes, the mean over the run's
//! checkpoints), and training 1000 episodes of the run (guarded as `skfacl train`
//! is, the validation of the starting policy included). The checkpoints' share of
//! the run is `write / (train × 10)` at the command line's default interval of
//! 10,000 episodes (`docs/performance.md`).

use criterion::{Criterion, criterion_group, criterion_main};
use sk_facl::{
    Checkpoint, GuardParams, GuardedTrainer, LearningConfig, LearningCurve, Method, MissScore,
    RunSpec, TrainReport, Trainer, apollonius,
};
use skfacl_pursuit_game::{EpisodeMetrics, PursuitGame, Scenario};

/// Episodes of the training measured.
const INTERVAL: usize = 1000;

fn spec() -> RunSpec {
    RunSpec {
        scenario_name: "case2".to_owned(),
        scenario: Scenario::case2(),
        method: Method::SkFacl,
        guide: apollonius(),
        learning: LearningConfig::project_default(),
        seed: 1,
        eval_every: None,
        guard: Some(GuardParams::default()),
    }
}

fn bench_checkpoint(c: &mut Criterion) {
    let spec = spec();
    let mut group = c.benchmark_group("checkpoint");
    group.sample_size(10);

    // Training between two checkpoints.
    group.bench_function("train_1000_episodes", |b| {
        b.iter(|| {
            let mut game = PursuitGame::new(spec.scenario.clone()).expect("valid scenario");
            let mut agent = spec
                .learning
                .build(spec.method, spec.guide, 2, spec.seed)
                .expect("valid config");
            let config = spec.train_config(INTERVAL);
            let guard = spec.guard.expect("guarded");
            let mut trainer =
                GuardedTrainer::new(&mut agent, &mut game, &config, &guard, &MissScore)
                    .expect("reference");
            trainer
                .advance(&mut agent, &mut game, INTERVAL, &MissScore, |_| {})
                .expect("training");
            trainer.trainer().done()
        });
    });

    // One checkpoint halfway through 50,000 episodes.
    let mut game = PursuitGame::new(spec.scenario.clone()).expect("valid scenario");
    let mut agent = spec
        .learning
        .build(spec.method, spec.guide, 2, spec.seed)
        .expect("valid config");
    let mut trained = Trainer::new(&mut agent, &mut game, &spec.train_config(200)).expect("start");
    trained
        .advance(&mut agent, &mut game, 200, |_| {})
        .expect("training");
    // A curve of 25,000 episodes of the misses actually trained (repeated).
    let curve = |c: &[Vec<f64>]| -> Vec<Vec<f64>> {
        c.iter()
            .map(|x| x.iter().copied().cycle().take(25_000).collect())
            .collect()
    };
    let report: TrainReport<EpisodeMetrics> = TrainReport {
        curve: LearningCurve {
            miss: curve(&trained.report().curve.miss),
            miss_exact: curve(&trained.report().curve.miss_exact),
        },
        evaluations: Vec::new(),
        steps: trained.report().steps * 125,
    };
    let halfway =
        Trainer::from_report(&spec.train_config(50_000), report).expect("a consistent report");
    let path = std::env::temp_dir().join(format!(
        "skfacl-bench-checkpoint-{}.json",
        std::process::id()
    ));
    group.bench_function("json_at_25000_episodes", |b| {
        b.iter(|| {
            let state = halfway.save(&agent).expect("state");
            Checkpoint::new(spec.clone(), state)
                .to_bytes()
                .expect("JSON")
                .len()
        });
    });
    group.bench_function("write_at_25000_episodes", |b| {
        b.iter(|| {
            let state = halfway.save(&agent).expect("state");
            Checkpoint::new(spec.clone(), state)
                .save(&path)
                .expect("written");
        });
    });
    group.finish();
    let _ = std::fs::remove_file(&path);
}

criterion_group!(benches, bench_checkpoint);
criterion_main!(benches);
