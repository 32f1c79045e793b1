//! A small, deterministic tuning harness: random search over learning rates,
//! exploration, discount, eligibility traces, reward and state features, with the
//! same budget (the same candidate configurations, seeds and episodes) for every
//! method, so that comparisons between methods are fair.
//!
//! [`TuneOptions`] (the search) and [`AblationOptions`] (single-factor ablations
//! around the default) are [`Sweep`]s of one run per candidate and seed
//! ([`TuneKey`], [`AblationKey`]).
//!
//! `search` holds the search's key and sweep, `ablation` the ablation's, and
//! `score` what both score a run by; the options, the result row and the
//! candidates are here.
//!
//! [`Sweep`]: crate::sweep::Sweep

pub use crate::common::configs::{random_config, reward_name};
use crate::sweep::{method_name, null_as_infinity};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sk_facl::{LearningConfig, Method};
use skfacl_pursuit_game::Scenario;

mod ablation;
mod score;
mod search;
#[cfg(test)]
mod tests;

pub use ablation::{AblationKey, AblationOptions, ablations};
pub use score::{PursuerScore, SeedScore};
pub use search::{TuneKey, best};

/// What to search.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneOptions {
    /// Methods to tune; each gets the same candidates.
    pub methods: Vec<Method>,
    /// Number of random candidates (the paper's and the current default are always
    /// added).
    pub trials: usize,
    /// Training episodes per candidate and seed.
    pub episodes: usize,
    /// Learning seeds per candidate.
    pub seeds: usize,
    /// Seed of the search itself.
    pub seed: u64,
    /// The scenario tuned on.
    pub scenario: Scenario,
}

/// One candidate's result for one method, as `tune.json` holds it.
///
/// A candidate that diverged on a seed scores infinity, which JSON writes as
/// `null`; `null` reads back as infinity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuneResult {
    /// The method (its short name in JSON).
    #[serde(with = "method_name")]
    pub method: Method,
    /// Candidate index (0 = paper, 1 = current default, then random draws).
    pub candidate: usize,
    /// The configuration.
    pub config: LearningConfig,
    /// Score: mean over seeds and pursuers of the larger of the final greedy miss and
    /// the worst of the last quarter of evaluations (sampled distance) — low is good,
    /// and a configuration that passes through a good region and drifts away scores
    /// badly.
    #[serde(with = "null_as_infinity")]
    pub score: f64,
    /// Mean final greedy sampled minimum distance over seeds and pursuers.
    #[serde(with = "null_as_infinity")]
    pub mean_final: f64,
    /// Mean final greedy exact closest approach.
    #[serde(with = "null_as_infinity")]
    pub mean_final_exact: f64,
    /// Worst final greedy sampled minimum over seeds and pursuers.
    #[serde(with = "null_as_infinity")]
    pub worst_final: f64,
}

/// The candidates: the paper's configuration, the current default, then `trials`
/// random draws from `seed`.
pub fn candidates(trials: usize, seed: u64) -> Vec<LearningConfig> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = vec![LearningConfig::paper(), LearningConfig::project_default()];
    out.extend((0..trials).map(|_| random_config(&mut rng)));
    out
}
