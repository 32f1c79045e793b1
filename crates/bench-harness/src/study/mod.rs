//! The eq. (25) study: the paper-faithful pipeline (Case 2, Delta v = 30 %
//! actuation, the paper's hyperparameters) under every reading of eq. (25), for
//! knowledge control, SK-FACL and pure FACL (both bases), at several checkpoints and
//! seeds.
//!
//! [`StudyOptions`] is a [`Sweep`] of one knowledge-control run and one run per
//! reading, method and seed ([`StudyKey`]); it writes `eq25_study.csv` and
//! `eq25_study.md`.
//!
//! The options and the result row are here; `reading` holds the readings of
//! eq. (25), `key` the runs' keys, `runs` how a job runs and the sweep, `report`
//! `eq25_study.md`.
//!
//! [`Sweep`]: crate::sweep::Sweep

use crate::run::EvaluationPoint;
use crate::sweep::method_name;
use serde::{Deserialize, Serialize};
use sk_facl::Method;

mod key;
mod reading;
mod report;
mod runs;
#[cfg(test)]
mod tests;

pub use key::StudyKey;
pub use reading::{Eq25Reading, eq25_readings};

/// One row: a method under one reading, one seed, one checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRow {
    /// Reading of eq. (25); none for knowledge control (`-` in the tables).
    pub reading: Option<Eq25Reading>,
    /// Method.
    #[serde(with = "method_name")]
    pub method: Method,
    /// Learning seed.
    pub seed: u64,
    /// The greedy evaluation: training episodes completed, sampled minimum
    /// distance and exact closest approach per pursuer (its fields stand in place
    /// in JSON).
    #[serde(flatten)]
    pub point: EvaluationPoint,
}

impl StudyRow {
    /// The reading's name, `-` for knowledge control.
    pub fn reading_name(&self) -> String {
        self.reading
            .map_or_else(|| String::from("-"), Eq25Reading::name)
    }
}

/// What the study measures.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StudyOptions {
    /// Episode counts at which the greedy policy is evaluated; the largest is the
    /// training length.
    pub checkpoints: Vec<usize>,
    /// Learning seeds per reading and method.
    pub seeds: usize,
}

impl StudyOptions {
    /// The study of `docs/learning.md`: checkpoints 1000, 5000, 10,000 and 50,000
    /// episodes, 3 seeds.
    pub fn full() -> Self {
        Self {
            checkpoints: vec![1000, 5000, 10_000, 50_000],
            seeds: 3,
        }
    }
}
