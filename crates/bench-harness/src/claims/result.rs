//! The claims study's records: one learning run's, the generalisation's, and the
//! whole study as `claims.json` holds it.

use super::key::Experiment;
use crate::sweep::method_name;
use serde::{Deserialize, Serialize};
use sk_facl::Method;

/// One learning run's record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimRun {
    /// What the run is for.
    pub experiment: Experiment,
    /// The method (its short name in JSON).
    #[serde(with = "method_name")]
    pub method: Method,
    /// Learning seed.
    pub seed: u64,
    /// Training episodes.
    pub episodes: usize,
    /// `(episode, [sampled min per pursuer], [exact min per pursuer])` greedy
    /// evaluations.
    pub evaluations: Vec<(usize, Vec<f64>, Vec<f64>)>,
    /// First evaluated episode at which every pursuer is at or below its target
    /// (half of knowledge control's miss, sampled and exact), if any.
    pub first_at_target: Option<usize>,
    /// Whether every evaluation from `first_at_target` on stays at the target.
    pub stays_at_target: bool,
}

/// A method's misses on the held-out starts (JSON: `[method, mean, worst, mean
/// exact, worst exact]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Generalisation {
    /// The method.
    pub method: Method,
    /// Mean sampled miss over starts and pursuers.
    pub mean: f64,
    /// Worst sampled miss.
    pub worst: f64,
    /// Mean exact closest approach.
    pub mean_exact: f64,
    /// Worst exact closest approach.
    pub worst_exact: f64,
}

impl Serialize for Generalisation {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        (
            self.method.name(),
            self.mean,
            self.worst,
            self.mean_exact,
            self.worst_exact,
        )
            .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Generalisation {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (name, mean, worst, mean_exact, worst_exact) =
            <(String, f64, f64, f64, f64)>::deserialize(d)?;
        let method = method_name::parse(&name)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown method `{name}`")))?;
        Ok(Self {
            method,
            mean,
            worst,
            mean_exact,
            worst_exact,
        })
    }
}

/// The whole study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claims {
    /// Knowledge control's greedy misses (sampled, exact) per pursuer, Case 2.
    pub kc: Vec<(f64, f64)>,
    /// Knowledge control at Delta v = 0.
    pub kc_dv0: Vec<(f64, f64)>,
    /// Every learning run.
    pub runs: Vec<ClaimRun>,
    /// Generalisation over held-out starts, per method.
    pub generalisation: Vec<Generalisation>,
}

/// What one run of the study leaves: its periodic greedy evaluations and its
/// evaluations after training, as `(sampled, exact)` misses per pursuer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimsRow {
    /// `(episode, sampled, exact)` during training.
    pub evaluations: Vec<(usize, Vec<f64>, Vec<f64>)>,
    /// `(sampled, exact)` after training, one per evaluation seed.
    pub finals: Vec<(Vec<f64>, Vec<f64>)>,
}
