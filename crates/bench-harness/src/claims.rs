//! The claims of SK-FACL measured with a learning configuration (by default the
//! project's): convergence and stability (50k and 200k episodes, 5 seeds),
//! acceleration against pure FACL, no harm at Delta v = 0, generalisation to
//! held-out starts.
//!
//! [`ClaimsOptions`] is a [`Sweep`] of knowledge-control references, learning runs
//! and generalisation runs ([`ClaimsKey`]); it writes `claims.md` and
//! `claims.json`.

use crate::Error;
use crate::run::{RunSpec, config_for, misses};
use crate::sweep::{
    Job, JobKey, Sweep, UnknownKey, at_least_one, canonical, key_as_id, method_name, strip_one,
    write_files,
};
use serde::{Deserialize, Serialize};
use sk_facl::{FaclBase, LearningConfig, Method, TrainConfig};
use skfacl_pursuit_game::{DvReading, Scenario, StartNoise};
use std::fmt::Write as _;
use std::path::Path;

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
        at_least_one(&[
            ("seeds", self.seeds),
            ("episodes", self.episodes),
            ("long_episodes", self.long_episodes),
            ("eval_every", self.eval_every),
        ])?;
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

/// What a learning run of the study is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Experiment {
    /// SK-FACL for the long run: does it converge and stay?
    Stability,
    /// Pure FACL for the convergence length: how much later does it get there?
    Acceleration,
    /// SK-FACL at Delta v = 0: does it leave knowledge control's result alone?
    Dv0,
}

impl Experiment {
    /// `stability`, `acceleration` or `dv0`.
    pub fn name(self) -> &'static str {
        match self {
            Experiment::Stability => "stability",
            Experiment::Acceleration => "acceleration",
            Experiment::Dv0 => "dv0",
        }
    }
}

/// One run of the claims study; its id is `claims-kc`, `claims-kc-dv0`,
/// `claims-stability-sk-facl-s0`, `claims-acceleration-facl-los-s0`,
/// `claims-dv0-sk-facl-s0` or `claims-generalisation-sk-facl`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClaimsKey {
    /// Knowledge control on Case 2 (the targets' reference), or at Delta v = 0.
    Kc {
        /// Delta v = 30 % (Case 2); otherwise 0.
        speed_error: bool,
    },
    /// SK-FACL, long run.
    Stability {
        /// The learning seed.
        seed: u64,
    },
    /// Pure FACL over `base`.
    Acceleration {
        /// The base.
        base: FaclBase,
        /// The learning seed.
        seed: u64,
    },
    /// SK-FACL at Delta v = 0.
    Dv0 {
        /// The learning seed.
        seed: u64,
    },
    /// Trained on random starts, evaluated on held-out ones.
    Generalisation {
        /// The method.
        method: Method,
    },
}

impl ClaimsKey {
    /// The experiment and method of a learning run.
    pub fn learning(self) -> Option<(Experiment, Method, u64)> {
        match self {
            ClaimsKey::Stability { seed } => Some((Experiment::Stability, Method::SkFacl, seed)),
            ClaimsKey::Acceleration { base, seed } => {
                Some((Experiment::Acceleration, Method::Facl(base), seed))
            }
            ClaimsKey::Dv0 { seed } => Some((Experiment::Dv0, Method::SkFacl, seed)),
            ClaimsKey::Kc { .. } | ClaimsKey::Generalisation { .. } => None,
        }
    }
}

const EXPERIMENTS: [Experiment; 3] = [
    Experiment::Stability,
    Experiment::Acceleration,
    Experiment::Dv0,
];

impl std::fmt::Display for ClaimsKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            ClaimsKey::Kc { speed_error: true } => f.write_str("claims-kc"),
            ClaimsKey::Kc { speed_error: false } => f.write_str("claims-kc-dv0"),
            ClaimsKey::Generalisation { method } => {
                write!(f, "claims-generalisation-{}", method.name())
            }
            key => match key.learning() {
                Some((experiment, method, seed)) => {
                    write!(f, "claims-{}-{}-s{seed}", experiment.name(), method.name())
                }
                None => Ok(()),
            },
        }
    }
}

impl std::str::FromStr for ClaimsKey {
    type Err = UnknownKey;

    fn from_str(id: &str) -> Result<Self, UnknownKey> {
        let parse = || -> Option<ClaimsKey> {
            match id {
                "claims-kc" => return Some(ClaimsKey::Kc { speed_error: true }),
                "claims-kc-dv0" => return Some(ClaimsKey::Kc { speed_error: false }),
                _ => {}
            }
            let rest = id.strip_prefix("claims-")?;
            if let Some(name) = rest.strip_prefix("generalisation-") {
                return Some(ClaimsKey::Generalisation {
                    method: method_name::parse(name)?,
                });
            }
            let (experiment, rest) = strip_one(rest, &EXPERIMENTS, Experiment::name, "-")?;
            let (method, seed) = strip_one(rest, &method_name::ALL, |m| m.name(), "-s")?;
            let seed = seed.parse().ok()?;
            match (experiment, method) {
                (Experiment::Stability, Method::SkFacl) => Some(ClaimsKey::Stability { seed }),
                (Experiment::Acceleration, Method::Facl(base)) => {
                    Some(ClaimsKey::Acceleration { base, seed })
                }
                (Experiment::Dv0, Method::SkFacl) => Some(ClaimsKey::Dv0 { seed }),
                _ => None,
            }
        };
        canonical(id, "claims", parse())
    }
}

key_as_id!(ClaimsKey);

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

impl JobKey for ClaimsKey {
    type Row = ClaimsRow;

    fn run(job: &Job<Self>, progress: &(dyn Fn(u64) + Sync)) -> Result<ClaimsRow, Error> {
        let output = job.spec.run(progress).map_err(|e| Error::Experiment {
            id: job.key.to_string(),
            source: Box::new(e.source),
        })?;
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
fn dv0() -> Scenario {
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
        let json = serde_json::to_vec_pretty(&claims).map_err(Error::Json)?;
        let md = claims_markdown(&claims, self);
        write_files(out, &[("claims.json", &json), ("claims.md", md.as_bytes())])?;
        Ok(claims)
    }
}

fn at(run: &ClaimRun, episode: usize) -> Option<&(usize, Vec<f64>, Vec<f64>)> {
    run.evaluations.iter().find(|e| e.0 == episode)
}

fn claims_markdown(c: &Claims, o: &ClaimsOptions) -> String {
    let mut s = String::from("# SK-FACL claims, Case 2 (Delta v = 30 % actuation)\n\n");
    let kc: Vec<String> =
        c.kc.iter()
            .enumerate()
            .map(|(i, (s, x))| format!("P{i} {s:.1} ({x:.1} exact)"))
            .collect();
    let _ = writeln!(
        s,
        "Knowledge control: {}. Target: at most half of it, sampled and exact, for each pursuer.\n",
        kc.join(", ")
    );
    // `P0 / P1`, and the misses in that order.
    let pursuers: Vec<String> = (0..c.kc.len()).map(|i| format!("P{i}")).collect();
    let pursuers = pursuers.join(" / ");
    let fmt = |e: Option<&(usize, Vec<f64>, Vec<f64>)>| {
        e.map_or(String::from("—"), |(_, s, x)| {
            let cells: Vec<String> = s
                .iter()
                .zip(x)
                .map(|(s, x)| format!("{s:.1} ({x:.1})"))
                .collect();
            cells.join(" / ")
        })
    };
    let _ = writeln!(s, "## Stability: SK-FACL, {} episodes\n", o.long_episodes);
    let _ = writeln!(
        s,
        "| seed | {pursuers} at {} | {pursuers} at {} | first at target | stays there |\n|---:|---|---|---:|---|",
        o.episodes, o.long_episodes
    );
    for r in c
        .runs
        .iter()
        .filter(|r| r.experiment == Experiment::Stability)
    {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            r.seed,
            fmt(at(r, o.episodes)),
            fmt(at(r, o.long_episodes)),
            r.first_at_target
                .map_or(String::from("never"), |k| k.to_string()),
            if r.stays_at_target { "yes" } else { "no" }
        );
    }
    let _ = writeln!(
        s,
        "\n## Acceleration: first greedy evaluation (every {} episodes) at the target\n",
        o.eval_every
    );
    let _ = writeln!(
        s,
        "| method | seeds | first at target (per seed) | median |\n|---|---:|---|---:|"
    );
    for (exp, method) in [
        (Experiment::Stability, Method::SkFacl),
        (
            Experiment::Acceleration,
            Method::Facl(FaclBase::LineOfSight),
        ),
        (Experiment::Acceleration, Method::Facl(FaclBase::Absolute)),
    ] {
        let label = method.name();
        let mut firsts: Vec<Option<usize>> = c
            .runs
            .iter()
            .filter(|r| r.experiment == exp && r.method == method)
            .map(|r| r.first_at_target.filter(|&k| k <= o.episodes))
            .collect();
        let shown: Vec<String> = firsts
            .iter()
            .map(|f| f.map_or(String::from("never"), |k| k.to_string()))
            .collect();
        firsts.sort_by_key(|f| f.unwrap_or(usize::MAX));
        let median = firsts
            .get(firsts.len() / 2)
            .copied()
            .flatten()
            .map_or(String::from("never"), |k| k.to_string());
        let _ = writeln!(
            s,
            "| {label} | {} | {} | {median} |",
            firsts.len(),
            shown.join(", ")
        );
    }
    let kc_dv0: Vec<String> = c
        .kc_dv0
        .iter()
        .enumerate()
        .map(|(i, (s, _))| format!("P{i} {s:.1}"))
        .collect();
    let _ = writeln!(
        s,
        "\n## Delta v = 0: SK-FACL against knowledge control ({})\n",
        kc_dv0.join(", ")
    );
    let _ = writeln!(
        s,
        "| seed | {pursuers} at {} | within 5 of KC from the end of training |\n|---:|---|---|",
        o.episodes
    );
    for r in c.runs.iter().filter(|r| r.experiment == Experiment::Dv0) {
        let last = r.evaluations.last();
        let ok = last.is_some_and(|(_, sm, x)| {
            c.kc_dv0.iter().enumerate().all(|(i, &(ks, kx))| {
                sm.get(i).is_some_and(|&v| v <= ks + 5.0)
                    && x.get(i).is_some_and(|&v| v <= kx + 5.0)
            })
        });
        let _ = writeln!(
            s,
            "| {} | {} | {} |",
            r.seed,
            fmt(last),
            if ok { "yes" } else { "no" }
        );
    }
    let _ = writeln!(
        s,
        "\n## Generalisation: trained on random starts (±500 per axis, ±0.3 rad), {} held-out starts\n",
        o.held_out
    );
    let _ = writeln!(
        s,
        "| method | mean miss | worst miss | mean exact | worst exact |\n|---|---:|---:|---:|---:|"
    );
    for g in &c.generalisation {
        let _ = writeln!(
            s,
            "| {} | {:.1} | {:.1} | {:.1} | {:.1} |",
            g.method.name(),
            g.mean,
            g.worst,
            g.mean_exact,
            g.worst_exact
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_read_back_and_the_job_list_follows_the_options() {
        let options = ClaimsOptions {
            seeds: 2,
            episodes: 10,
            long_episodes: 20,
            eval_every: 5,
            held_out: 3,
            ..ClaimsOptions::full()
        };
        let jobs = options.jobs().unwrap();
        assert_eq!(jobs.len(), 2 + 2 * 4 + 4);
        for job in &jobs {
            assert_eq!(job.key.to_string().parse::<ClaimsKey>(), Ok(job.key));
        }
        assert_eq!(jobs[3].key.to_string(), "claims-acceleration-facl-los-s0");
        let last = &jobs[jobs.len() - 1].spec;
        assert_eq!(last.plan.evaluations, vec![1_000_000, 1_000_001, 1_000_002]);
        assert!("claims-stability-facl-los-s0".parse::<ClaimsKey>().is_err());
        let bad = ClaimsOptions {
            eval_every: 3,
            ..options
        };
        assert!(matches!(
            bad.jobs(),
            Err(Error::InvalidOption {
                field: "eval_every",
                ..
            })
        ));
    }

    #[test]
    fn generalisation_reads_back_from_its_json_array() {
        let g = Generalisation {
            method: Method::Facl(FaclBase::Absolute),
            mean: 1.5,
            worst: 3.0,
            mean_exact: 0.5,
            worst_exact: 1.0,
        };
        let json = serde_json::to_string(&g).unwrap();
        assert_eq!(json, r#"["facl-abs",1.5,3.0,0.5,1.0]"#);
        assert_eq!(serde_json::from_str::<Generalisation>(&json).unwrap(), g);
    }
}
