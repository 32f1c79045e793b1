//! One `act` + `learn` step, in the usual loop (the firing of `s_{t+1}` is reused by
//! the next `act`), on the paper's 3 x 3 grid (27 rules, 8 firing) and 3 inputs x 7
//! sets (343 rules, 8 firing).
//!
//! - `facl_act_learn`: one-step FACL on a fixed cycle of 64 scattered states: `3xN`
//!   with the default update (traces off by the parameters), `one-step/3xN` with
//!   the [`OneStep`] update (no branch on the trace kind at all). The time should
//!   be nearly flat in the number of sets.
//! - `facl_lambda_act_learn`: FACL(lambda) (paper rates, lambda = 0.9) on the same
//!   cycle: the worst case for traces, since the states jump across the grid and
//!   every rule the cycle fires keeps a live trace (all 27, and up to 239 of 343).
//! - `episode_act_learn`: both learners on a smooth 200-step episode (distance
//!   closing from 10 to -10, angles oscillating), the shape of a pursuit episode,
//!   with `start_episode` and a terminal step at the end: the training step of the
//!   application (on average 18 of 27 and 74 of 343 rules live).
//!
//! On a shared machine, compare learners with `benches/interleaved.rs`, which runs
//! them round-robin instead of one after another.

#![allow(
    clippy::disallowed_methods,
    reason = "the benchmark states are made up with std's math"
)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{Facl, FaclParams, FaclValidParams, Learner, OneStep, RuleGrid, TraceKind};
use std::hint::black_box;

#[path = "common/states.rs"]
mod states;
#[path = "common/walk.rs"]
mod walk;

fn grid(sets: usize) -> RuleGrid {
    RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0), (-1.0, 1.0)], sets).expect("valid grid")
}

fn lambda_learner(sets: usize, trace: TraceKind) -> Facl {
    let params = FaclParams::default()
        .with_trace(trace)
        .check()
        .expect("valid");
    Facl::new(grid(sets), params)
}

/// Benchmarks `learner` stepping through its states: with `EPISODES`, repeated
/// smooth episodes (each started, its last step terminal, rewarded `-|d'|` there
/// only; the time is per step), otherwise the scattered cycle round and round
/// (never terminal, rewarded `-0.01 |d'|`). `EPISODES` is a constant, so neither
/// walk pays for the other's branches.
fn walk<const EPISODES: bool, L: Learner>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    mut learner: L,
) where
    L::Error: std::fmt::Debug,
{
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let xs = if EPISODES {
        states::episode()
    } else {
        states::cycle()
    };
    group.bench_function(id, |b| {
        let mut i = 0;
        b.iter(|| black_box(walk::step(&mut learner, &xs, &mut i, EPISODES, &mut rng)));
    });
}

fn bench_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("facl_act_learn");
    for sets in [3usize, 7] {
        let label = format!("3x{sets}");
        let facl = Facl::new(grid(sets), FaclValidParams::default());
        walk::<false, _>(&mut group, BenchmarkId::from_parameter(&label), facl);
        let one_step = Facl::with_update(grid(sets), FaclValidParams::default(), OneStep);
        walk::<false, _>(&mut group, BenchmarkId::new("one-step", &label), one_step);
    }
    group.finish();

    let mut group = c.benchmark_group("facl_lambda_act_learn");
    for sets in [3usize, 7] {
        for (name, trace) in [
            ("accumulating", TraceKind::Accumulating),
            ("replacing", TraceKind::Replacing),
        ] {
            let id = BenchmarkId::new(name, format!("3x{sets}"));
            walk::<false, _>(&mut group, id, lambda_learner(sets, trace));
        }
    }
    group.finish();

    let mut group = c.benchmark_group("episode_act_learn");
    for sets in [3usize, 7] {
        let label = format!("3x{sets}");
        let facl = Facl::new(grid(sets), FaclValidParams::default());
        walk::<true, _>(&mut group, BenchmarkId::new("facl", &label), facl);
        for (name, trace) in [
            ("accumulating", TraceKind::Accumulating),
            ("replacing", TraceKind::Replacing),
        ] {
            let id = BenchmarkId::new(name, &label);
            walk::<true, _>(&mut group, id, lambda_learner(sets, trace));
        }
    }
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
