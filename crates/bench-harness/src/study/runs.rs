//! The study as a sweep: how one job runs into its rows, the list of jobs, and
//! their assembly into `eq25_study.csv` and `eq25_study.md`.

use super::key::{METHODS, StudyKey};
use super::reading::eq25_readings;
use super::report::{gcd, markdown};
use super::{StudyOptions, StudyRow};
use crate::Error;
use crate::common::output::write_files;
use crate::run::{EvaluationPoint, RunSpec};
use crate::sweep::{Job, JobKey, Sweep};
use sk_facl::{LearningConfig, Method, RewardParams};
use skfacl_pursuit_game::Scenario;
use std::fmt::Write as _;
use std::path::Path;

impl JobKey for StudyKey {
    type Row = Vec<StudyRow>;

    /// Every greedy evaluation of the run, as rows (one for knowledge control).
    fn run(job: &Job<Self>, progress: &(dyn Fn(u64) + Sync)) -> Result<Vec<StudyRow>, Error> {
        let output = job.spec.run(progress).map_err(|e| Error::Experiment {
            id: job.key.to_string(),
            source: Box::new(e.source),
        })?;
        let row = |reading, episode, metrics| StudyRow {
            reading,
            method: job.spec.method,
            seed: job.spec.seed,
            point: EvaluationPoint::of(episode, metrics),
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
            .filter(|r| r.reading.is_none() || self.checkpoints.contains(&r.point.episode))
            .collect();
        let pursuers = rows
            .iter()
            .map(|r| r.point.min_distance.len())
            .max()
            .unwrap_or(0);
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
                r.point.episode
            );
            for p in 0..pursuers {
                let _ = write!(
                    csv,
                    ",{},{}",
                    r.point.min_distance.get(p).copied().unwrap_or(f64::NAN),
                    r.point
                        .min_distance_exact
                        .get(p)
                        .copied()
                        .unwrap_or(f64::NAN)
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
