//! The reproduction of the paper's section 5: every case, figure and number, run in
//! parallel and deterministically, written to an output directory.
//!
//! [`ReproduceOptions`] is a [`Sweep`]: it lists the independent runs
//! ([`jobs`], each keyed by a [`ReproduceKey`]), and assembles their results
//! ([`RunResult`]s, in job order, so the output is the same whatever the thread
//! count) into `summary.json`, `summary.md`, CSV files and the figures. Run it with
//! [`sweep::execute`](crate::sweep::execute) (`skfacl reproduce`) or assemble it
//! with [`sweep::collect`](crate::sweep::collect) after the runs ran elsewhere.
//!
//! By responsibility: `key` (the case a run belongs to and the key of
//! every run), `result` (what one run leaves behind, and how it
//! runs), `job_list` (the list of runs), `compare` (the paper's
//! numbers beside ours), `figures`, `summary`
//! (the sweep's assembly into `summary.json`, `summary.md` and CSV files), and
//! [`case3`] (Case 3 under both readings of a turning evader).
//!
//! [`Sweep`]: crate::sweep::Sweep

use crate::Error;
use crate::sweep::sizes_at_least_one;

pub mod case3;

mod compare;
mod figures;
mod job_list;
mod key;
mod result;
mod summary;
#[cfg(test)]
mod tests;

pub use crate::run::EvaluationPoint;
pub use compare::compare;
pub use job_list::{SWEEP_DV, SWEEP_HEADING_NOISE, SWEEP_POSITION_NOISE, jobs, perturbed};
pub use key::{Case, ConfigName, ReproduceKey, TurnPolicy, TurnReading};
pub use result::{Comparison, PursuerResult, Reproduction, RunRecord, RunResult};
pub use summary::trajectory_csv;

/// Sizes of a reproduction.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReproduceOptions {
    /// Training episodes per learning run (the paper: 50,000).
    pub episodes: usize,
    /// Learning seeds per method in Case 2.
    pub seeds: usize,
    /// Seeds (perturbed starts) per point of the Fig. 17 sweep.
    pub sweep_seeds: usize,
    /// Greedy evaluations per training run (for the learning curves).
    pub evaluations: usize,
}

impl ReproduceOptions {
    /// The full reproduction: 50,000 episodes, 3 seeds, 3 sweep seeds.
    pub fn full() -> Self {
        Self {
            episodes: 50_000,
            seeds: 3,
            sweep_seeds: 3,
            evaluations: 100,
        }
    }

    /// A quick run for CI and a first look: 400 episodes, 2 seeds.
    pub fn quick() -> Self {
        Self {
            episodes: 400,
            seeds: 2,
            sweep_seeds: 2,
            evaluations: 20,
        }
    }

    /// Refuses sizes that give no reproduction (every figure needs a run).
    ///
    /// # Errors
    /// [`Error::InvalidOption`] naming the size.
    pub fn check(&self) -> Result<(), Error> {
        sizes_at_least_one!(
            self.episodes,
            self.seeds,
            self.sweep_seeds,
            self.evaluations
        )
    }
}
