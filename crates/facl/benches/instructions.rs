//! A fixed number of `act` + `learn` steps of `step.rs`'s loops, for counting
//! instructions with callgrind rather than timing (counts do not depend on the
//! load of a shared machine):
//!
//! ```text
//! cargo bench -p skfacl-facl --bench instructions --no-run
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/deps/instructions-<hash> <learner> <sets> <loop> <steps>
//! ```
//!
//! `<learner>` is `facl` (the default update, no traces), `one-step` (the same with
//! the [`OneStep`] update, which has no branch on the trace kind), `accumulating` or
//! `replacing` (lambda = 0.9, paper rates),
//! `<sets>` the sets per input (3 or 7), `<loop>` `cycle` (the 64 scattered states)
//! or `episode` (the smooth 200-step episode). The instructions of one step are the
//! difference between two step counts divided by the difference (which removes the
//! set-up). Without arguments (as `cargo bench` runs it) it takes a few steps of
//! each learner and exits.

#![allow(
    clippy::disallowed_methods,
    reason = "the benchmark states are made up with std's math"
)]

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{Facl, FaclParams, FaclValidParams, Learner, OneStep, RuleGrid, TraceKind};
use std::hint::black_box;

#[path = "common/states.rs"]
mod states;
#[path = "common/walk.rs"]
mod walk;
use states::{cycle, episode};

/// `steps` steps of `learner` over `states` (episodes with a terminal last step
/// when `episodic`), as `step.rs` runs them.
#[inline(never)]
fn run<L: Learner>(mut learner: L, states: &[[f64; 3]], episodic: bool, steps: usize)
where
    L::Error: std::fmt::Debug,
{
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut i = 0;
    for _ in 0..steps {
        black_box(walk::step(&mut learner, states, &mut i, episodic, &mut rng));
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    // `cargo bench` passes `--bench`: a smoke run of every combination.
    if args.len() != 4 {
        for learner in ["facl", "one-step", "accumulating", "replacing"] {
            for sets in [3, 7] {
                for states in ["cycle", "episode"] {
                    select(learner, sets, states, 1_000);
                }
            }
        }
        return;
    }
    let sets: usize = args[1].parse().expect("<sets> is a number");
    let steps: usize = args[3].parse().expect("<steps> is a number");
    select(&args[0], sets, &args[2], steps);
}

fn select(learner: &str, sets: usize, states: &str, steps: usize) {
    let grid =
        RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0), (-1.0, 1.0)], sets).expect("valid grid");
    let (states, episodic) = match states {
        "cycle" => (cycle(), false),
        "episode" => (episode(), true),
        other => panic!("unknown loop {other:?}: cycle or episode"),
    };
    let traced = |trace| {
        let params = FaclParams::default().with_trace(trace).check();
        Facl::new(grid.clone(), params.expect("valid"))
    };
    match learner {
        "facl" => run(
            Facl::new(grid.clone(), FaclValidParams::default()),
            &states,
            episodic,
            steps,
        ),
        "one-step" => run(
            Facl::with_update(grid.clone(), FaclValidParams::default(), OneStep),
            &states,
            episodic,
            steps,
        ),
        "accumulating" => run(traced(TraceKind::Accumulating), &states, episodic, steps),
        "replacing" => run(traced(TraceKind::Replacing), &states, episodic, steps),
        other => panic!("unknown learner {other:?}: facl, one-step, accumulating or replacing"),
    }
}
