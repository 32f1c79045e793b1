//! The two-sided game measured (`skfacl two-sided`, `docs/two-sided.md`): an evader
//! that learns against knowledge-control pursuers, pursuers retrained against that
//! evader (SK-FACL against pure FACL), alternating self-play with best responses,
//! and a cross table of pursuer and evader policies on held-out starts.
//!
//! Every experiment runs in the duel ([`Scenario::duel`]) and is repeated for
//! [`TwoSidedOptions::seeds`] seeds, in parallel and deterministically: the same
//! options give the same bytes whatever the thread count.
//!
//! By responsibility: `result` (the result types, as `two_sided.json` holds
//! them), `duel` (the game, the agents and one training or greedy episode, shared
//! with [`knowledge`]), `measure` (one seed's experiments and the whole study),
//! `figures` and `report` (`two_sided.md`); [`knowledge`] is the companion study
//! of what each side knows (`skfacl two-sided --knowledge`).
//!
//! [`Scenario::duel`]: skfacl_pursuit_game::Scenario::duel

use skfacl_pursuit_game::StartNoise;
use std::path::PathBuf;

pub mod knowledge;

mod duel;
mod figures;
mod measure;
mod report;
mod result;

pub use measure::two_sided;
pub use result::{
    Detour, EVADER_POLICIES, EvaderRun, MATCHUPS, PURSUER_POLICIES, PursuerRun, Round, SeedResult,
    SelfPlaySummary, TwoSided,
};

/// Sizes of the two-sided study.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoSidedOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Seeds of every learning run.
    pub seeds: usize,
    /// Training episodes of the evader against knowledge-control pursuers.
    pub evader_episodes: usize,
    /// Training episodes of the pursuers (against the learned evader, and against
    /// the straight-flying one).
    pub pursuer_episodes: usize,
    /// Greedy evaluation period of the evader's runs.
    pub evader_eval_every: usize,
    /// Greedy evaluation period of the pursuers' runs (the resolution of the
    /// episodes to the target payoff).
    pub pursuer_eval_every: usize,
    /// Rounds of self-play.
    pub rounds: usize,
    /// Episodes per round of self-play.
    pub round_episodes: usize,
    /// Training episodes of each best response to a final self-play policy.
    pub best_response_episodes: usize,
    /// Held-out starts of the cross table.
    pub held_out: usize,
}

impl TwoSidedOptions {
    /// The documented sizes: 5 seeds; the evader learns for 50,000 episodes, the
    /// pursuers for 20,000; self-play for 10 rounds of 5,000; best responses of
    /// 20,000; 100 held-out starts.
    pub fn full(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            seeds: 5,
            evader_episodes: 50_000,
            pursuer_episodes: 20_000,
            evader_eval_every: 250,
            pursuer_eval_every: 20,
            rounds: 10,
            round_episodes: 5_000,
            best_response_episodes: 20_000,
            held_out: 100,
        }
    }

    /// A first look in seconds: 2 seeds and a few hundred episodes per run.
    pub fn quick(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            seeds: 2,
            evader_episodes: 300,
            pursuer_episodes: 300,
            evader_eval_every: 50,
            pursuer_eval_every: 10,
            rounds: 2,
            round_episodes: 100,
            best_response_episodes: 200,
            held_out: 5,
        }
    }
}

/// Training episodes of the whole study (for a progress bar).
pub fn total_episodes(o: &TwoSidedOptions) -> u64 {
    let per_seed = 2 * o.evader_episodes
        + 4 * o.pursuer_episodes
        + o.rounds * o.round_episodes
        + 2 * o.best_response_episodes;
    (o.seeds * per_seed) as u64
}

/// Position and heading perturbation of the cross table's held-out starts (as the
/// Fig. 17 sweep's).
pub const HELD_OUT_NOISE: StartNoise = StartNoise {
    position: 100.0,
    heading: 0.05,
};
/// Reset seeds of the held-out starts begin here.
pub const HELD_OUT_SEED: u64 = 1_000_000;
/// The learned payoff target of the acceleration measure: this fraction of
/// knowledge control's payoff against the same evader.
pub const TARGET_FRACTION: f64 = 0.7;
