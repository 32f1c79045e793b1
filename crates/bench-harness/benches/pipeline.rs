//! The whole pipeline, piece by piece and end to end (issue 7):
//! fuzzy firing, one guide heading, one environment step, one FACL act + learn, one
//! full two-pursuer SK-FACL training step, and scaling in pursuers (1-16) and sets
//! per input (3-11); and, for scale, the C library's trigonometry of one step.
//! Run: `cargo bench -p skfacl-bench-harness --bench pipeline`.

use criterion::{Bencher, BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sk_facl::{FeatureMap, LearningConfig, Method, Mode, Reward, SkFacl, apollonius, engagement};
use skfacl_apollonius::{Apollonius, GuideLaw};
use skfacl_facl::{Facl, FaclParams, Learner, RuleGrid, Transition};
use skfacl_fuzzy::FuzzyInference;
use skfacl_pursuit_game::{Environment, PursuerSpec, PursuitGame, Scenario};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Times whole training episodes and reports the time **per environment step**:
/// runs episodes until at least `iters` steps are done and scales the time to
/// exactly `iters` steps. Episodes end early on capture, so dividing an episode's
/// time by the horizon would flatter a learner that captures.
fn per_step<G, L, F, R>(b: &mut Bencher<'_>, agent: &mut SkFacl<G, L, F, R>, game: &mut PursuitGame)
where
    G: GuideLaw,
    L: Learner,
    F: FeatureMap<skfacl_pursuit_game::Observation> + Clone,
    R: Reward<skfacl_pursuit_game::Observation> + Clone,
{
    b.iter_custom(|iters| {
        let mut steps = 0u64;
        let start = Instant::now();
        while steps < iters {
            let outcome = agent.run_episode(game, 0, Mode::Train).expect("episode");
            steps += outcome.steps.max(1) as u64;
        }
        let elapsed = start.elapsed();
        Duration::from_secs_f64(elapsed.as_secs_f64() * iters as f64 / steps as f64)
    });
}

fn states() -> Vec<[f64; 3]> {
    (0..64)
        .map(|i| {
            let x = f64::from(i);
            [
                (x * 0.37).sin() * 12.0,
                (x * 0.11).cos(),
                (x * 0.23).sin() * 1.1,
            ]
        })
        .collect()
}

/// The transcendental calls of one two-pursuer step at `(x, y, heading)`: the
/// evader's heading vector, then per pursuer the guide's and the line of sight's
/// atan2 and the flown heading's sin and cos (both implementations inlined alike).
#[inline(always)]
fn two_pursuer_step(
    (x, y, heading): (f64, f64, f64),
    sin_cos: impl Fn(f64) -> (f64, f64),
    atan2: impl Fn(f64, f64) -> f64,
) -> f64 {
    let (ue_s, ue_c) = sin_cos(heading);
    let mut sum = ue_s + ue_c;
    for p in [0.0, 150.0] {
        let (dx, dy) = (x - p, y + p);
        let guide = atan2(dy + 5.0 * ue_s, dx + 5.0 * ue_c);
        let sight = atan2(dy, dx);
        let (s, c) = sin_cos(guide + 0.01);
        sum += sight + s + c;
    }
    sum
}

fn pieces(c: &mut Criterion) {
    let mut g = c.benchmark_group("pieces");
    let grid = Facl::paper_grid();
    let mut firing = grid.new_firing();
    let w: Vec<f64> = (0..grid.num_rules()).map(|l| (l as f64).sin()).collect();
    let xs = states();
    let mut i = 0;
    g.bench_function("fuzzy_fire_tsk_3x3", |b| {
        b.iter(|| {
            i = (i + 1) % xs.len();
            grid.fire(black_box(&xs[i]), &mut firing).expect("fire");
            black_box(firing.output(&w).expect("output"))
        });
    });

    let game = PursuitGame::new(Scenario::case2()).expect("valid");
    let e = engagement(game.observation(), 0);
    let law = Apollonius::default();
    g.bench_function("apollonius_heading", |b| {
        b.iter(|| black_box(law.heading(black_box(&e)).expect("finite")));
    });

    let mut game = PursuitGame::new(Scenario::case2()).expect("valid");
    let actions = [0.3, -2.0];
    g.bench_function("environment_step_2", |b| {
        b.iter(|| {
            if game.is_done() {
                game.reset(0).expect("reset");
            }
            black_box(
                game.step(black_box(&actions))
                    .expect("step")
                    .observation
                    .pursuers[0]
                    .distance,
            )
        });
    });

    let params = FaclParams::paper().check().expect("valid");
    let mut facl = Facl::new(Facl::paper_grid(), params);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut k = 0;
    g.bench_function("facl_act_learn_3x3", |b| {
        b.iter(|| {
            let (s, s2) = (&xs[k], &xs[(k + 1) % xs.len()]);
            k = (k + 1) % xs.len();
            let action = facl.act(s, &mut rng).expect("act");
            let t = Transition::new(s, action, -0.1, s2, false);
            black_box(facl.learn(&t).expect("learn"))
        });
    });

    // The floor set by the math library: the transcendental calls of one two-pursuer
    // Case 2 SK-FACL step, per pursuer: the Apollonius heading (one atan2 of the
    // commanded direction; the evader's sin_cos is shared by the team), the
    // line-of-sight feature (atan2) and the environment's sin/cos of the flown
    // heading. Once through libm, which the crates called when the step was
    // designed, and once through skfacl-lanes, which they call now.
    let mut j = 0;
    let scenes: Vec<(f64, f64, f64)> = (0..64)
        .map(|i| {
            let x = f64::from(i);
            (
                900.0 * libm::cos(0.3 * x),
                700.0 * libm::sin(0.7 * x),
                0.05 * x - 1.6,
            )
        })
        .collect();
    g.bench_function("libm_calls_of_a_two_pursuer_step", |b| {
        b.iter(|| {
            j = (j + 1) & 63;
            black_box(two_pursuer_step(
                black_box(scenes[j]),
                libm::sincos,
                libm::atan2,
            ))
        });
    });
    g.bench_function("lanes_calls_of_a_two_pursuer_step", |b| {
        b.iter(|| {
            j = (j + 1) & 63;
            let scene = black_box(scenes[j]);
            black_box(two_pursuer_step(
                scene,
                skfacl_lanes::sin_cos,
                skfacl_lanes::atan2,
            ))
        });
    });
    g.finish();
}

fn training_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("training_step");
    let scenario = Scenario::case2();
    for (name, config) in [
        ("sk_facl_paper_config", LearningConfig::paper()),
        ("sk_facl_default_config", LearningConfig::project_default()),
    ] {
        let mut game = PursuitGame::new(scenario.clone()).expect("valid");
        let mut agent = config
            .build(Method::SkFacl, apollonius(), 2, 1)
            .expect("valid");
        g.bench_function(name, |b| {
            per_step(b, &mut agent, &mut game);
        });
    }
    g.finish();
}

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("scaling_pursuers");
    for n in [1usize, 2, 4, 8, 16] {
        let mut scenario = Scenario::case2();
        let template = scenario.pursuers[0].clone();
        scenario.pursuers = (0..n)
            .map(|i| PursuerSpec {
                position: template.position
                    + skfacl_pursuit_game::Vector2::new(0.0, 150.0 * i as f64),
                ..template.clone()
            })
            .collect();
        let mut game = PursuitGame::new(scenario).expect("valid");
        let mut agent = LearningConfig::project_default()
            .build(Method::SkFacl, apollonius(), n, 1)
            .expect("valid");
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            per_step(b, &mut agent, &mut game);
        });
    }
    g.finish();

    let mut g = c.benchmark_group("scaling_sets_per_input");
    for sets in [3usize, 5, 7, 11] {
        let scenario = Scenario::case2();
        let config = LearningConfig::project_default();
        let grid =
            RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0), (-1.0, 1.0)], sets).expect("valid");
        let params = config.facl.check().expect("valid");
        let learners = (0..2).map(|_| Facl::new(grid.clone(), params)).collect();
        let mut agent = SkFacl::try_new(
            apollonius(),
            learners,
            config.features.check().expect("valid"),
            config.reward.check().expect("valid"),
            1,
        )
        .expect("dimensions match");
        let mut game = PursuitGame::new(scenario).expect("valid");
        g.bench_with_input(BenchmarkId::from_parameter(sets), &sets, |b, _| {
            per_step(b, &mut agent, &mut game);
        });
    }
    g.finish();
}

criterion_group!(benches, pieces, training_step, scaling);
criterion_main!(benches);
