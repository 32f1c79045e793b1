//! The claims of SK-FACL measured with a learning configuration (by default the
//! project's): convergence and stability (50k and 200k episodes, 5 seeds),
//! acceleration against pure FACL, no harm at Delta v = 0, generalisation to
//! held-out starts.
//!
//! [`ClaimsOptions`] is a [`Sweep`] of knowledge-control references, learning runs
//! and generalisation runs ([`ClaimsKey`]); it writes `claims.md` and
//! `claims.json`.
//!
//! The options are here; `key` holds the runs' keys, `result` the records and
//! what `claims.json` holds, `runs` how a job runs and the sweep (the job list and
//! its assembly), `report` `claims.md`.
//!
//! [`Sweep`]: crate::sweep::Sweep

use crate::Error;
use crate::run::config_for;
use crate::sweep::sizes_at_least_one;
use sk_facl::{FaclBase, LearningConfig, Method};

mod key;
mod report;
mod result;
mod runs;
#[cfg(test)]
mod tests;

pub use key::{ClaimsKey, Experiment};
pub use result::{ClaimRun, Claims, ClaimsRow, Generalisation};

/// Sizes of the claims study.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimsOptions {
    /// Seeds per method.
    pub seeds: usize,
    /// Episodes of the convergence check (the paper's 50,000).
    pub episodes: usize,
    /// Episodes of the stability check (200,000).
    pub long_episodes: usize,
    /// Greedy evaluation period; it divides both episode counts.
    pub eval_every: usize,
    /// Held-out starts of the generalisation check.
    pub held_out: usize,
    /// Configuration of SK-FACL.
    pub sk_config: LearningConfig,
    /// Configuration of pure FACL with the line-of-sight base.
    pub facl_los_config: LearningConfig,
    /// Configuration of pure FACL with the absolute base.
    pub facl_abs_config: LearningConfig,
}

impl ClaimsOptions {
    /// The full sizes (`skfacl claims`), every method with the project's default
    /// configuration.
    pub fn full() -> Self {
        let c = LearningConfig::project_default();
        Self {
            seeds: 5,
            episodes: 50_000,
            long_episodes: 200_000,
            eval_every: 500,
            held_out: 100,
            sk_config: c,
            facl_los_config: c,
            facl_abs_config: c,
        }
    }

    /// The configuration of `method` (the paper's for knowledge control, which
    /// learns nothing).
    pub fn config(&self, method: Method) -> LearningConfig {
        match method {
            Method::KnowledgeControl => config_for(method, self.sk_config),
            Method::SkFacl => self.sk_config,
            Method::Facl(FaclBase::LineOfSight) => self.facl_los_config,
            Method::Facl(FaclBase::Absolute) => self.facl_abs_config,
        }
    }

    /// Refuses sizes that give no study.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] naming the size.
    pub fn check(&self) -> Result<(), Error> {
        sizes_at_least_one!(
            self.seeds,
            self.episodes,
            self.long_episodes,
            self.eval_every
        )?;
        if !self.episodes.is_multiple_of(self.eval_every)
            || !self.long_episodes.is_multiple_of(self.eval_every)
        {
            return Err(Error::InvalidOption {
                field: "eval_every",
                value: self.eval_every.to_string(),
                reason: "must divide episodes and long_episodes",
            });
        }
        Ok(())
    }
}
