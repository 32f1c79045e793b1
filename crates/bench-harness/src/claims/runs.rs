//! The claims study as a sweep: how one job runs into its row, the list of
//! jobs, and their assembly into `claims.md` and `claims.json`.

use super::ClaimsOptions;
use super::key::{ClaimsKey, Experiment};
use super::report::claims_markdown;
use super::result::{ClaimRun, Claims, ClaimsRow, Generalisation};
use crate::Error;
use crate::common::output::write_report;
use crate::run::{RunSpec, misses};
use crate::sweep::{Job, JobKey, Sweep, method_name};
use sk_facl::{FaclBase, Method, TrainConfig};
use skfacl_pursuit_game::{DvReading, Scenario, StartNoise};
use std::path::Path;

impl JobKey for ClaimsKey {
    type Row = ClaimsRow;

    fn run(job: &Job<Self>, progress: &(dyn Fn(u64) + Sync)) -> Result<ClaimsRow, Error> {
        let output = job.run_spec(progress)?;
        let evaluations = output.report.map_or_else(Vec::new, |report| {
            report
                .evaluations
                .iter()
                .map(|e| {
                    let (s, x) = misses(&e.metrics);
                    (e.episode, s, x)
                })
                .collect()
        });
        Ok(ClaimsRow {
            evaluations,
            finals: output.evaluations.iter().map(misses).collect(),
        })
    }

    const SWEEP: &'static str = "claims";
}

/// Case 2 at Delta v = 0 (the no-harm check).
pub(super) fn dv0() -> Scenario {
    Scenario::case2().with_speed_error(DvReading::Actuation, 0.0)
}

impl Sweep for ClaimsOptions {
    type Key = ClaimsKey;
    type Output = Claims;

    /// The two knowledge-control references, then per seed the stability run,
    /// both acceleration runs and the Delta v = 0 run, then one generalisation run
    /// per method.
    fn jobs(&self) -> Result<Vec<Job<ClaimsKey>>, Error> {
        self.check()?;
        let spec =
            |scenario, method, seed| RunSpec::new(scenario, method, self.config(method), seed);
        // A learning run, evaluated every `eval_every` episodes and not after.
        let learning = |key, scenario, method, seed, episodes| Job {
            key,
            spec: spec(scenario, method, seed)
                .trained(episodes, Some(self.eval_every))
                .with_evaluations(Vec::new()),
        };
        let kc = Method::KnowledgeControl;
        let mut jobs = vec![
            Job {
                key: ClaimsKey::Kc { speed_error: true },
                spec: spec(Scenario::case2(), kc, 0),
            },
            Job {
                key: ClaimsKey::Kc { speed_error: false },
                spec: spec(dv0(), kc, 0),
            },
        ];
        for seed in 0..self.seeds as u64 {
            let key = ClaimsKey::Stability { seed };
            jobs.push(learning(
                key,
                Scenario::case2(),
                Method::SkFacl,
                seed,
                self.long_episodes,
            ));
            for base in [FaclBase::LineOfSight, FaclBase::Absolute] {
                let key = ClaimsKey::Acceleration { base, seed };
                jobs.push(learning(
                    key,
                    Scenario::case2(),
                    Method::Facl(base),
                    seed,
                    self.episodes,
                ));
            }
            let key = ClaimsKey::Dv0 { seed };
            jobs.push(learning(key, dv0(), Method::SkFacl, seed, self.episodes));
        }
        // Generalisation: train on random starts around Case 2, test on held-out ones.
        let noisy = Scenario::case2().with_start_noise(Some(StartNoise {
            position: 500.0,
            heading: 0.3,
        }));
        let held_out: Vec<u64> = (0..self.held_out as u64).map(|k| 1_000_000 + k).collect();
        for method in method_name::ALL {
            let training = method.learns().then_some(TrainConfig {
                episodes: self.episodes,
                env_seed: 7,
                eval_every: None,
                eval_seed: 0,
            });
            jobs.push(Job {
                key: ClaimsKey::Generalisation { method },
                spec: spec(noisy.clone(), method, 0)
                    .with_training(training)
                    .with_evaluations(held_out.clone()),
            });
        }
        Ok(jobs)
    }

    fn assemble(
        &self,
        jobs: &[Job<ClaimsKey>],
        rows: Vec<ClaimsRow>,
        out: &Path,
    ) -> Result<Claims, Error> {
        let reference = |speed_error: bool| -> Result<Vec<(f64, f64)>, Error> {
            let key = ClaimsKey::Kc { speed_error };
            let missing = Error::MissingRun {
                id: key.to_string(),
                reason: "the targets need knowledge control's result",
            };
            let (sampled, exact) = jobs
                .iter()
                .zip(&rows)
                .find(|(job, _)| job.key == key)
                .and_then(|(_, row)| row.finals.first())
                .ok_or(missing)?;
            Ok(sampled.iter().copied().zip(exact.iter().copied()).collect())
        };
        let kc = reference(true)?;
        let kc_dv0 = reference(false)?;
        let half: Vec<(f64, f64)> = kc.iter().map(|&(s, x)| (s / 2.0, x / 2.0)).collect();
        // "Does not make KC worse (within 5 units)".
        let near_kc: Vec<(f64, f64)> = kc_dv0.iter().map(|&(s, x)| (s + 5.0, x + 5.0)).collect();
        let mut runs = Vec::new();
        let mut generalisation = Vec::new();
        for (job, row) in jobs.iter().zip(rows) {
            if let Some((experiment, method, seed)) = job.key.learning() {
                let target = if experiment == Experiment::Dv0 {
                    &near_kc
                } else {
                    &half
                };
                let at_target = |s: &[f64], x: &[f64]| {
                    target.iter().enumerate().all(|(i, &(ts, tx))| {
                        s.get(i).is_some_and(|&v| v <= ts) && x.get(i).is_some_and(|&v| v <= tx)
                    })
                };
                let evaluations = row.evaluations;
                let first = evaluations.iter().position(|(_, s, x)| at_target(s, x));
                let stays =
                    first.is_some_and(|k| evaluations[k..].iter().all(|(_, s, x)| at_target(s, x)));
                runs.push(ClaimRun {
                    experiment,
                    method,
                    seed,
                    episodes: job.spec.plan.episodes(),
                    first_at_target: first.map(|k| evaluations[k].0),
                    stays_at_target: stays,
                    evaluations,
                });
            } else if let ClaimsKey::Generalisation { method } = job.key {
                let sampled: Vec<f64> = row
                    .finals
                    .iter()
                    .flat_map(|f| f.0.iter().copied())
                    .collect();
                let exact: Vec<f64> = row
                    .finals
                    .iter()
                    .flat_map(|f| f.1.iter().copied())
                    .collect();
                let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
                let worst = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
                generalisation.push(Generalisation {
                    method,
                    mean: mean(&sampled),
                    worst: worst(&sampled),
                    mean_exact: mean(&exact),
                    worst_exact: worst(&exact),
                });
            }
        }
        let claims = Claims {
            kc,
            kc_dv0,
            runs,
            generalisation,
        };
        write_report(
            out,
            "claims",
            &[("md", &claims_markdown(&claims, self))],
            &claims,
        )?;
        Ok(claims)
    }
}
