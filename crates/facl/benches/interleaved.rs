//! FACL(lambda) against one-step FACL, interleaved: the same `act` + `learn` loops
//! as `step.rs`, run round-robin in chunks of 5,000 steps, keeping each learner's
//! fastest chunk (nanoseconds per step) and the ratios. `facl` is the default
//! update with traces off, `one-step` the [`OneStep`] update (no branch on the
//! trace kind): their ratio is what optional traces cost when they are off.
//!
//! Criterion measures one benchmark after another, so on a shared machine two
//! medians can see different loads; here every learner sees the same moments, and
//! the minimum over 300 chunks of about a millisecond is a chunk that ran without
//! preemption. Run with `cargo bench -p skfacl-facl --bench interleaved`.

#![allow(
    clippy::disallowed_methods,
    reason = "the benchmark states are made up with std's math"
)]

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{Facl, FaclParams, FaclValidParams, Learner, OneStep, RuleGrid, TraceKind};
use std::hint::black_box;
use std::time::Instant;

#[path = "common/states.rs"]
mod states;
#[path = "common/walk.rs"]
mod walk;
use states::{cycle, episode};

const CHUNK: usize = 5_000;
const ROUNDS: usize = 300;

/// A learner in the middle of its loop over `states`.
struct Loop<L> {
    learner: L,
    rng: ChaCha8Rng,
    next: usize,
}

impl<L: Learner> Loop<L>
where
    L::Error: std::fmt::Debug,
{
    fn new(learner: L) -> Self {
        Self {
            learner,
            rng: ChaCha8Rng::seed_from_u64(1),
            next: 0,
        }
    }

    /// `CHUNK` steps; returns nanoseconds per step.
    fn chunk(&mut self, states: &[[f64; 3]], episodic: bool) -> f64 {
        let start = Instant::now();
        for _ in 0..CHUNK {
            black_box(walk::step(
                &mut self.learner,
                states,
                &mut self.next,
                episodic,
                &mut self.rng,
            ));
        }
        start.elapsed().as_nanos() as f64 / CHUNK as f64
    }
}

fn main() {
    println!("ns per act + learn step, fastest of {ROUNDS} interleaved chunks of {CHUNK}");
    for (name, states, episodic) in [("cycle", cycle(), false), ("episode", episode(), true)] {
        for sets in [3usize, 7] {
            let grid = RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0), (-1.0, 1.0)], sets)
                .expect("valid grid");
            let traced = |trace| {
                let params = FaclParams::default().with_trace(trace).check();
                Facl::new(grid.clone(), params.expect("valid"))
            };
            let one_step_params = FaclValidParams::default();
            let mut facl = Loop::new(Facl::new(grid.clone(), one_step_params));
            let mut one_step = Loop::new(Facl::with_update(grid.clone(), one_step_params, OneStep));
            let mut accumulating = Loop::new(traced(TraceKind::Accumulating));
            let mut replacing = Loop::new(traced(TraceKind::Replacing));
            let mut best = [f64::INFINITY; 4];
            for _ in 0..ROUNDS {
                best[0] = best[0].min(facl.chunk(&states, episodic));
                best[1] = best[1].min(one_step.chunk(&states, episodic));
                best[2] = best[2].min(accumulating.chunk(&states, episodic));
                best[3] = best[3].min(replacing.chunk(&states, episodic));
            }
            println!(
                "{name:7} 3x{sets}: facl {:6.1}  one-step {:6.1} ({:.2}x)  \
                 accumulating {:6.1} ({:.2}x)  replacing {:6.1} ({:.2}x)",
                best[0],
                best[1],
                best[1] / best[0],
                best[2],
                best[2] / best[0],
                best[3],
                best[3] / best[0]
            );
        }
    }
}
