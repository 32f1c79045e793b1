//! The eq. (25) study: the paper-faithful pipeline (Case 2, Delta v = 30 %
//! actuation, the paper's hyperparameters) under every reading of eq. (25), for
//! knowledge control, SK-FACL and pure FACL (both bases), at several checkpoints and
//! seeds.
//!
//! [`StudyOptions`] is a [`Sweep`] of one knowledge-control run and one run per
//! reading, method and seed ([`StudyKey`]); it writes `eq25_study.csv` and
//! `eq25_study.md`.

use crate::Error;
use crate::run::{RunSpec, misses};
use crate::sweep::{
    Job, JobKey, Sweep, UnknownKey, canonical, key_as_id, method_name, strip_one, write_files,
};
use serde::{Deserialize, Serialize};
use sk_facl::{
    BonusTerm, FaclBase, GlobalTiming, LearningConfig, LocalTerm, Method, PaperRewardParams,
    RewardParams,
};
use skfacl_pursuit_game::Scenario;
use std::fmt::Write as _;
use std::path::Path;

/// One reading of eq. (25): the sign of the local term, the form of the bonus and
/// when the global terms enter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Eq25Reading {
    /// The local term.
    pub local: LocalTerm,
    /// The bonus.
    pub bonus: BonusTerm,
    /// The timing of the global terms.
    pub global: GlobalTiming,
}

const LOCAL_TERMS: [LocalTerm; 2] = [LocalTerm::Corrected, LocalTerm::Printed];
const BONUS_TERMS: [BonusTerm; 2] = [BonusTerm::Exponential, BonusTerm::Printed];
const TIMINGS: [GlobalTiming; 2] = [GlobalTiming::EveryStep, GlobalTiming::EpisodeEnd];

fn local_name(local: LocalTerm) -> &'static str {
    match local {
        LocalTerm::Corrected => "corrected",
        LocalTerm::Printed => "printed",
    }
}

fn bonus_name(bonus: BonusTerm) -> &'static str {
    match bonus {
        BonusTerm::Exponential => "exp-bonus",
        BonusTerm::Printed => "linear-bonus",
    }
}

fn timing_name(timing: GlobalTiming) -> &'static str {
    match timing {
        GlobalTiming::EveryStep => "every-step",
        GlobalTiming::EpisodeEnd => "episode-end",
    }
}

impl Eq25Reading {
    /// The reward of this reading, with the paper's coefficients.
    pub fn params(self) -> PaperRewardParams {
        PaperRewardParams {
            local: self.local,
            bonus: self.bonus,
            global: self.global,
            ..PaperRewardParams::default()
        }
    }

    /// `corrected/exp-bonus/every-step`, as the tables show it.
    pub fn name(self) -> String {
        format!(
            "{}/{}/{}",
            local_name(self.local),
            bonus_name(self.bonus),
            timing_name(self.global)
        )
    }
}

/// Every reading of eq. (25): local-term sign x bonus form x timing of the global
/// terms.
pub fn eq25_readings() -> Vec<Eq25Reading> {
    let mut out = Vec::new();
    for local in LOCAL_TERMS {
        for bonus in BONUS_TERMS {
            for global in TIMINGS {
                out.push(Eq25Reading {
                    local,
                    bonus,
                    global,
                });
            }
        }
    }
    out
}

/// The methods of the study that learn.
const METHODS: [Method; 3] = [
    Method::SkFacl,
    Method::Facl(FaclBase::LineOfSight),
    Method::Facl(FaclBase::Absolute),
];

/// One run of the study; its id is `eq25-kc` or
/// `eq25-corrected-exp-bonus-every-step-sk-facl-s0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StudyKey {
    /// Knowledge control (which does not learn: one run for every checkpoint).
    Kc,
    /// A learning method under one reading.
    Learn {
        /// The reading of eq. (25).
        reading: Eq25Reading,
        /// The method.
        method: Method,
        /// The learning seed.
        seed: u64,
    },
}

impl std::fmt::Display for StudyKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            StudyKey::Kc => f.write_str("eq25-kc"),
            StudyKey::Learn {
                reading,
                method,
                seed,
            } => write!(
                f,
                "eq25-{}-{}-{}-{}-s{seed}",
                local_name(reading.local),
                bonus_name(reading.bonus),
                timing_name(reading.global),
                method.name()
            ),
        }
    }
}

impl std::str::FromStr for StudyKey {
    type Err = UnknownKey;

    fn from_str(id: &str) -> Result<Self, UnknownKey> {
        let parse = || -> Option<StudyKey> {
            if id == "eq25-kc" {
                return Some(StudyKey::Kc);
            }
            let rest = id.strip_prefix("eq25-")?;
            let (local, rest) = strip_one(rest, &LOCAL_TERMS, local_name, "-")?;
            let (bonus, rest) = strip_one(rest, &BONUS_TERMS, bonus_name, "-")?;
            let (global, rest) = strip_one(rest, &TIMINGS, timing_name, "-")?;
            let (method, rest) = strip_one(rest, &METHODS, |m| m.name(), "-s")?;
            Some(StudyKey::Learn {
                reading: Eq25Reading {
                    local,
                    bonus,
                    global,
                },
                method,
                seed: rest.parse().ok()?,
            })
        };
        canonical(id, "study", parse())
    }
}

key_as_id!(StudyKey);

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
    /// Training episodes completed.
    pub episode: usize,
    /// Greedy sampled minimum distance per pursuer.
    pub min_distance: Vec<f64>,
    /// Greedy exact closest approach per pursuer.
    pub min_distance_exact: Vec<f64>,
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

impl JobKey for StudyKey {
    type Row = Vec<StudyRow>;

    /// Every greedy evaluation of the run, as rows (one for knowledge control).
    fn run(job: &Job<Self>, progress: &(dyn Fn(u64) + Sync)) -> Result<Vec<StudyRow>, Error> {
        let output = job.spec.run(progress).map_err(|e| Error::Experiment {
            id: job.key.to_string(),
            source: Box::new(e.source),
        })?;
        let row = |reading, episode, metrics| {
            let (min_distance, min_distance_exact) = misses(metrics);
            StudyRow {
                reading,
                method: job.spec.method,
                seed: job.spec.seed,
                episode,
                min_distance,
                min_distance_exact,
            }
        };
        Ok(match (job.key, &output.report) {
            (StudyKey::Learn { reading, .. }, Some(report)) => report
                .evaluations
                .iter()
                .map(|e| row(Some(reading), e.episode, &e.metrics))
                .collect(),
            _ => output.evaluations.iter().map(|m| row(None, 0, m)).collect(),
        })
    }

    const SWEEP: &'static str = "study";
}

impl Sweep for StudyOptions {
    type Key = StudyKey;
    type Output = Vec<StudyRow>;

    /// Knowledge control, then every reading x method x seed, trained to the last
    /// checkpoint and evaluated at every multiple of the checkpoints' greatest
    /// common divisor.
    fn jobs(&self) -> Result<Vec<Job<StudyKey>>, Error> {
        if self.checkpoints.is_empty() || self.checkpoints.contains(&0) {
            return Err(Error::InvalidOption {
                field: "checkpoints",
                value: format!("{:?}", self.checkpoints),
                reason: "give positive episode counts",
            });
        }
        let episodes = self.checkpoints.iter().copied().max().unwrap_or(0);
        let step = self.checkpoints.iter().copied().fold(episodes, gcd).max(1);
        let scenario = Scenario::case2();
        let mut jobs = vec![Job {
            key: StudyKey::Kc,
            spec: RunSpec::new(
                scenario.clone(),
                Method::KnowledgeControl,
                LearningConfig::paper(),
                0,
            ),
        }];
        for reading in eq25_readings() {
            for method in METHODS {
                for seed in 0..self.seeds as u64 {
                    let mut config = LearningConfig::paper();
                    config.reward = RewardParams::Paper(reading.params());
                    jobs.push(Job {
                        key: StudyKey::Learn {
                            reading,
                            method,
                            seed,
                        },
                        spec: RunSpec::new(scenario.clone(), method, config, seed)
                            .trained(episodes, Some(step))
                            .with_evaluations(Vec::new()),
                    });
                }
            }
        }
        Ok(jobs)
    }

    /// Keeps the rows at the checkpoints and writes `eq25_study.csv` and
    /// `eq25_study.md`.
    fn assemble(
        &self,
        _jobs: &[Job<StudyKey>],
        rows: Vec<Vec<StudyRow>>,
        out: &Path,
    ) -> Result<Vec<StudyRow>, Error> {
        let rows: Vec<StudyRow> = rows
            .into_iter()
            .flatten()
            .filter(|r| r.reading.is_none() || self.checkpoints.contains(&r.episode))
            .collect();
        let pursuers = rows.iter().map(|r| r.min_distance.len()).max().unwrap_or(0);
        let mut csv = String::from("reading,method,seed,episode");
        for p in 0..pursuers {
            let _ = write!(csv, ",p{p}_min,p{p}_min_exact");
        }
        csv.push('\n');
        for r in &rows {
            let _ = write!(
                csv,
                "{},{},{},{}",
                r.reading_name(),
                r.method.name(),
                r.seed,
                r.episode
            );
            for p in 0..pursuers {
                let _ = write!(
                    csv,
                    ",{},{}",
                    r.min_distance.get(p).copied().unwrap_or(f64::NAN),
                    r.min_distance_exact.get(p).copied().unwrap_or(f64::NAN)
                );
            }
            csv.push('\n');
        }
        let md = markdown(&self.checkpoints, &rows, pursuers);
        write_files(
            out,
            &[
                ("eq25_study.csv", csv.as_bytes()),
                ("eq25_study.md", md.as_bytes()),
            ],
        )?;
        Ok(rows)
    }
}

fn markdown(checkpoints: &[usize], rows: &[StudyRow], pursuers: usize) -> String {
    let mut md = String::from(
        "# Eq. (25) readings, paper hyperparameters, Case 2 (Delta v = 30 % actuation)\n\nGreedy minimum distance, sampled (exact), mean over seeds; per-seed values in eq25_study.csv.\n\n",
    );
    let _ = write!(md, "| reading | method |");
    for c in checkpoints {
        for p in 0..pursuers {
            let _ = write!(md, " P{p} @ {c} |");
        }
    }
    md.push('\n');
    md.push_str("|---|---|");
    for _ in 0..checkpoints.len() * pursuers {
        md.push_str("---:|");
    }
    md.push('\n');
    let cell = |chosen: &[&StudyRow], p: usize| {
        let n = chosen.len().max(1) as f64;
        let s: f64 = chosen.iter().map(|r| r.min_distance[p]).sum::<f64>() / n;
        let x: f64 = chosen.iter().map(|r| r.min_distance_exact[p]).sum::<f64>() / n;
        format!(" {s:.1} ({x:.1}) |")
    };
    if let Some(kc) = rows.iter().find(|r| r.reading.is_none()) {
        let _ = write!(md, "| - | {} |", kc.method.name());
        for _ in checkpoints {
            for p in 0..pursuers.min(kc.min_distance.len()) {
                md.push_str(&cell(&[kc], p));
            }
        }
        md.push('\n');
    }
    for reading in eq25_readings() {
        for method in METHODS {
            let _ = write!(md, "| {} | {} |", reading.name(), method.name());
            for &c in checkpoints {
                let chosen: Vec<&StudyRow> = rows
                    .iter()
                    .filter(|r| r.reading == Some(reading) && r.method == method && r.episode == c)
                    .collect();
                for p in 0..pursuers {
                    let present: Vec<&StudyRow> = chosen
                        .iter()
                        .copied()
                        .filter(|r| p < r.min_distance.len())
                        .collect();
                    md.push_str(&cell(&present, p));
                }
            }
            md.push('\n');
        }
    }
    md
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 { a } else { gcd(b, a % b) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_read_back_and_follow_the_options() {
        let options = StudyOptions {
            checkpoints: vec![4, 6],
            seeds: 2,
        };
        let jobs = options.jobs().unwrap();
        assert_eq!(jobs.len(), 1 + 8 * 3 * 2);
        for job in &jobs {
            assert_eq!(job.key.to_string().parse::<StudyKey>(), Ok(job.key));
            if let Some(t) = job.spec.plan.training {
                // Trained to the last checkpoint, evaluated at every multiple of 2.
                assert_eq!((t.episodes, t.eval_every), (6, Some(2)));
            }
        }
        assert_eq!(
            jobs[1].key.to_string(),
            "eq25-corrected-exp-bonus-every-step-sk-facl-s0"
        );
        assert_eq!(
            eq25_readings()[7].name(),
            "printed/linear-bonus/episode-end"
        );
        assert!("eq25-corrected-sk-facl-s0".parse::<StudyKey>().is_err());
        let none = StudyOptions {
            checkpoints: vec![0],
            seeds: 1,
        };
        assert!(matches!(
            none.jobs(),
            Err(Error::InvalidOption {
                field: "checkpoints",
                ..
            })
        ));
    }
}
