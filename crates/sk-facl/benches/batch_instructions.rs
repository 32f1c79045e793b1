//! A fixed amount of training, alone or in a batch, for counting instructions
//! with callgrind rather than timing (counts do not depend on the load of a shared
//! machine):
//!
//! ```text
//! cargo bench -p sk-facl --bench batch_instructions --no-run
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/deps/batch_instructions-<hash> <path> <runs> <episodes>
//! ```
//!
//! `<path>` is `alone` (each run by `train`, one after the other), `batch`
//! (`train_batch`) or `pursuit` (`train_pursuit_batch`); Case 2, the default
//! configuration, seeds 1..=runs. The instructions of a pursuer-step are the
//! difference between two episode counts divided by the difference in
//! pursuer-steps (printed), which removes the set-up. Without arguments (as
//! `cargo bench` runs it) it trains one episode of each path and exits.

mod common;

use common::team;
use sk_facl::{Agent, BatchRun, TrainConfig, train, train_batch, train_pursuit_batch};
use skfacl_pursuit_game::PursuitGame;

/// Trains `runs` runs of `episodes` episodes along `path`; returns the
/// pursuer-steps taken.
fn trained(path: &str, runs: u64, episodes: usize) -> usize {
    let config = TrainConfig {
        episodes,
        ..TrainConfig::default()
    };
    let mut teams: Vec<(Agent, PursuitGame)> = (1..=runs).map(team).collect();
    if path == "alone" {
        return teams
            .iter_mut()
            .map(|(agent, game)| 2 * train(agent, game, &config, |_| {}).expect("training").steps)
            .sum();
    }
    let mut batch: Vec<BatchRun<'_, Agent, PursuitGame>> = teams
        .iter_mut()
        .map(|(agent, env)| BatchRun { agent, env, config })
        .collect();
    let reports = if path == "batch" {
        train_batch(&mut batch, |_, _| {})
    } else {
        train_pursuit_batch(&mut batch, |_, _| {})
    }
    .expect("batchable");
    reports
        .into_iter()
        .map(|r| 2 * r.expect("training").steps)
        .sum()
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    match args.as_slice() {
        [path, runs, episodes] => {
            let (runs, episodes) = (
                runs.parse().expect("runs"),
                episodes.parse().expect("episodes"),
            );
            println!("{}", trained(path, runs, episodes));
        }
        _ => {
            for path in ["alone", "batch", "pursuit"] {
                trained(path, 2, 1);
            }
        }
    }
}
