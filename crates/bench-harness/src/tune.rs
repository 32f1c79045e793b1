//! A small, deterministic tuning harness: random search over learning rates,
//! exploration, discount, eligibility traces, reward and state features, with the
//! same budget (the same candidate configurations, seeds and episodes) for every
//! method, so that comparisons between methods are fair.
//!
//! [`TuneOptions`] (the search) and [`AblationOptions`] (single-factor ablations
//! around the default) are [`Sweep`]s of one run per candidate and seed
//! ([`TuneKey`], [`AblationKey`]).

use crate::Error;
use crate::run::{RunSpec, Stage};
use crate::sweep::{
    Job, JobKey, Sweep, UnknownKey, at_least_one, canonical, key_as_id, method_name,
    null_as_infinity, strip_one, write_files,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sk_facl::{
    AngleFeature, FeatureParams, LearningConfig, Method, MissMeasure, RewardParams, TraceParams,
};
use skfacl_facl::{FaclParams, TraceKind};
use skfacl_pursuit_game::Scenario;
use std::fmt::Write as _;
use std::path::Path;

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

fn choose<T: Copy>(rng: &mut ChaCha8Rng, options: &[T]) -> T {
    options[rng.random_range(0..options.len())]
}

/// Draws one candidate configuration.
pub fn random_config(rng: &mut ChaCha8Rng) -> LearningConfig {
    let rate = choose(rng, &[0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2]);
    let actor_ratio = choose(rng, &[0.25, 0.5, 1.0]);
    let gamma = choose(rng, &[0.9, 0.95, 0.99, 1.0]);
    let sigma = choose(rng, &[0.01, 0.02, 0.05, 0.1, 0.2]);
    let traces = match rng.random_range(0..4) {
        0 => None,
        _ => Some(TraceParams {
            lambda: choose(rng, &[0.5, 0.8, 0.9, 0.95, 0.99, 1.0]),
            kind: choose(rng, &[TraceKind::Accumulating, TraceKind::Replacing]),
        }),
    };
    let reward = match rng.random_range(0..3) {
        0 => RewardParams::ZemShaping {
            scale: choose(rng, &[0.01, 0.05, 0.2]),
            stop_at_pass: false,
        },
        1 => RewardParams::TerminalMiss {
            scale: choose(rng, &[0.001, 0.01, 0.05]),
            miss: choose(rng, &[MissMeasure::Sampled, MissMeasure::Exact]),
        },
        _ => RewardParams::default(),
    };
    let angle = choose(rng, &[AngleFeature::Heading, AngleFeature::LineOfSight]);
    let mut config = LearningConfig::paper();
    config.facl = FaclParams::paper()
        .with_critic_rate(rate)
        .with_actor_rate(rate * actor_ratio)
        .with_gamma(gamma)
        .with_sigma(sigma);
    config.traces = traces;
    config.reward = reward;
    config.features = FeatureParams {
        angle,
        ..FeatureParams::default()
    };
    config
}

/// The candidates: the paper's configuration, the current default, then `trials`
/// random draws from `seed`.
pub fn candidates(trials: usize, seed: u64) -> Vec<LearningConfig> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = vec![LearningConfig::paper(), LearningConfig::project_default()];
    out.extend((0..trials).map(|_| random_config(&mut rng)));
    out
}

/// One run of the search: a candidate for a method, on one seed; its id is
/// `tune-sk-facl-c3-s1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TuneKey {
    /// The method.
    pub method: Method,
    /// The candidate ([`candidates`]).
    pub candidate: usize,
    /// The learning seed.
    pub seed: u64,
}

impl std::fmt::Display for TuneKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "tune-{}-c{}-s{}",
            self.method.name(),
            self.candidate,
            self.seed
        )
    }
}

impl std::str::FromStr for TuneKey {
    type Err = UnknownKey;

    fn from_str(id: &str) -> Result<Self, UnknownKey> {
        let parse = || -> Option<TuneKey> {
            let rest = id.strip_prefix("tune-")?;
            let (method, rest) = strip_one(rest, &method_name::ALL, |m| m.name(), "-c")?;
            let (candidate, seed) = rest.split_once("-s")?;
            Some(TuneKey {
                method,
                candidate: candidate.parse().ok()?,
                seed: seed.parse().ok()?,
            })
        };
        canonical(id, "tune", parse())
    }
}

key_as_id!(TuneKey);

/// One run of the ablation: an ablation ([`ablations`]) on one seed; its id is
/// `ablation-3-s1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AblationKey {
    /// The ablation's index in [`ablations`].
    pub ablation: usize,
    /// The learning seed.
    pub seed: u64,
}

impl std::fmt::Display for AblationKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ablation-{}-s{}", self.ablation, self.seed)
    }
}

impl std::str::FromStr for AblationKey {
    type Err = UnknownKey;

    fn from_str(id: &str) -> Result<Self, UnknownKey> {
        let parse = || -> Option<AblationKey> {
            let (ablation, seed) = id.strip_prefix("ablation-")?.split_once("-s")?;
            Some(AblationKey {
                ablation: ablation.parse().ok()?,
                seed: seed.parse().ok()?,
            })
        };
        canonical(id, "ablation", parse())
    }
}

key_as_id!(AblationKey);

/// What one seed of a candidate scored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SeedScore {
    /// Training failed (for example a diverged learner): a bad candidate, not a
    /// failed search; it scores infinity.
    Diverged {
        /// Why training stopped.
        reason: String,
    },
    /// The final greedy evaluation, per pursuer.
    Finished {
        /// Per pursuer.
        pursuers: Vec<PursuerScore>,
    },
}

/// One pursuer's part of a [`SeedScore`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PursuerScore {
    /// Final greedy sampled minimum distance.
    pub min_distance: f64,
    /// Final greedy exact closest approach.
    pub min_distance_exact: f64,
    /// The worst sampled minimum distance over the final evaluation and the last
    /// quarter of the periodic ones.
    pub worst_tail: f64,
}

/// The plan of every tuning run: `episodes` of training, evaluated 20 times, then a
/// final greedy evaluation.
fn tuning_job<K>(
    key: K,
    scenario: &Scenario,
    method: Method,
    config: LearningConfig,
    seed: u64,
    episodes: usize,
) -> Job<K> {
    Job {
        key,
        spec: RunSpec::new(scenario.clone(), method, config, seed)
            .trained(episodes, Some((episodes / 20).max(1))),
    }
}

/// Runs one tuning job into its [`SeedScore`].
fn score_run(
    id: String,
    spec: &RunSpec,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SeedScore, Error> {
    let output = match spec.run(progress) {
        Ok(output) => output,
        // A diverged candidate is a bad candidate, not a failed search.
        Err(e) if e.stage == Stage::Train => {
            return Ok(SeedScore::Diverged {
                reason: sk_facl::Report(&e.source).to_string(),
            });
        }
        Err(e) => {
            return Err(Error::Experiment {
                id,
                source: Box::new(e.source),
            });
        }
    };
    let (Some(report), Some(m)) = (&output.report, output.evaluations.first()) else {
        return Err(Error::MissingRun {
            id,
            reason: "a tuning run trains and evaluates",
        });
    };
    let tail = report.evaluations.len() * 3 / 4;
    let pursuers = m
        .pursuers
        .iter()
        .enumerate()
        .map(|(i, p)| PursuerScore {
            min_distance: p.min_distance,
            min_distance_exact: p.min_distance_exact,
            worst_tail: report.evaluations[tail..]
                .iter()
                .filter_map(|e| e.metrics.pursuers.get(i))
                .map(|q| q.min_distance)
                .fold(p.min_distance, f64::max),
        })
        .collect();
    Ok(SeedScore::Finished { pursuers })
}

/// A candidate's [`TuneResult`] from its seeds' scores, in seed order.
fn candidate_result<'a>(
    method: Method,
    candidate: usize,
    config: LearningConfig,
    seeds: impl IntoIterator<Item = &'a SeedScore>,
) -> TuneResult {
    let mut finals = Vec::new();
    let mut finals_exact = Vec::new();
    let mut scores = Vec::new();
    for seed in seeds {
        match seed {
            SeedScore::Diverged { .. } => {
                finals.push(f64::INFINITY);
                finals_exact.push(f64::INFINITY);
                scores.push(f64::INFINITY);
            }
            SeedScore::Finished { pursuers } => {
                for p in pursuers {
                    finals.push(p.min_distance);
                    finals_exact.push(p.min_distance_exact);
                    scores.push(p.worst_tail);
                }
            }
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    TuneResult {
        method,
        candidate,
        config,
        score: mean(&scores),
        mean_final: mean(&finals),
        mean_final_exact: mean(&finals_exact),
        worst_final: finals.iter().copied().fold(0.0, f64::max),
    }
}

/// Groups `rows` (one per job, in job order) into one [`TuneResult`] per
/// candidate: consecutive jobs of the same method and candidate.
fn group<K: Copy>(
    jobs: &[Job<K>],
    rows: &[SeedScore],
    candidate: impl Fn(K) -> (Method, usize),
) -> Vec<TuneResult> {
    let mut results: Vec<TuneResult> = Vec::new();
    let mut start = 0;
    while start < jobs.len() {
        let id = candidate(jobs[start].key);
        let end = start
            + jobs[start..]
                .iter()
                .take_while(|j| candidate(j.key) == id)
                .count();
        results.push(candidate_result(
            id.0,
            id.1,
            jobs[start].spec.config,
            &rows[start..end],
        ));
        start = end;
    }
    results
}

impl JobKey for TuneKey {
    type Row = SeedScore;

    fn run(job: &Job<Self>, progress: &(dyn Fn(u64) + Sync)) -> Result<SeedScore, Error> {
        score_run(job.key.to_string(), &job.spec, progress)
    }

    fn tagged(job: &Job<Self>) -> crate::sweep::AnyJob {
        crate::sweep::AnyJob::Tune(job.clone())
    }
}

impl JobKey for AblationKey {
    type Row = SeedScore;

    fn run(job: &Job<Self>, progress: &(dyn Fn(u64) + Sync)) -> Result<SeedScore, Error> {
        score_run(job.key.to_string(), &job.spec, progress)
    }

    fn tagged(job: &Job<Self>) -> crate::sweep::AnyJob {
        crate::sweep::AnyJob::Ablation(job.clone())
    }
}

impl Sweep for TuneOptions {
    type Key = TuneKey;
    type Output = Vec<TuneResult>;

    /// Every method x candidate x seed, method first.
    fn jobs(&self) -> Result<Vec<Job<TuneKey>>, Error> {
        at_least_one(&[("episodes", self.episodes), ("seeds", self.seeds)])?;
        let configs = candidates(self.trials, self.seed);
        let mut jobs = Vec::new();
        for &method in &self.methods {
            for (candidate, &config) in configs.iter().enumerate() {
                for seed in 0..self.seeds as u64 {
                    let key = TuneKey {
                        method,
                        candidate,
                        seed,
                    };
                    jobs.push(tuning_job(
                        key,
                        &self.scenario,
                        method,
                        config,
                        seed,
                        self.episodes,
                    ));
                }
            }
        }
        Ok(jobs)
    }

    /// Ranks the candidates by score per method and writes `tune.md`, `tune.csv`
    /// and `tune.json`.
    fn assemble(
        &self,
        jobs: &[Job<TuneKey>],
        rows: Vec<SeedScore>,
        out: &Path,
    ) -> Result<Vec<TuneResult>, Error> {
        let mut results = group(jobs, &rows, |k| (k.method, k.candidate));
        results.sort_by(|a, b| {
            a.method
                .name()
                .cmp(b.method.name())
                .then(a.score.total_cmp(&b.score))
                .then(a.candidate.cmp(&b.candidate))
        });
        let candidates = self.trials + 2;
        let mut csv = String::from(
            "method,rank,candidate,score,mean_final,mean_final_exact,worst_final,critic_rate,actor_rate,gamma,sigma,lambda,trace,reward,angle\n",
        );
        let mut md = format!(
            "# Tuning: {} candidates x {} seeds x {} episodes per method\n\nScore: mean over seeds and pursuers of the worst greedy minimum distance over the final evaluation and the last quarter of the periodic evaluations (lower is better).\n",
            candidates, self.seeds, self.episodes
        );
        let mut last_method = None;
        let mut rank = 0;
        for r in &results {
            if last_method != Some(r.method) {
                last_method = Some(r.method);
                rank = 0;
                let _ = write!(
                    md,
                    "\n## {}\n\n| rank | cand. | score | mean final | mean exact | worst | critic rate | actor rate | gamma | sigma | lambda | reward | s2 |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|\n",
                    r.method.name()
                );
            }
            rank += 1;
            let f = &r.config.facl;
            let (lambda, trace) =
                r.config
                    .traces
                    .map_or((String::from("0 (one-step)"), "-"), |t| {
                        (
                            format!("{}", t.lambda),
                            match t.kind {
                                TraceKind::None => "none",
                                TraceKind::Accumulating => "accumulating",
                                TraceKind::Replacing => "replacing",
                            },
                        )
                    });
            let reward = reward_name(&r.config.reward);
            let angle = match r.config.features.angle {
                AngleFeature::Heading => "heading",
                AngleFeature::LineOfSight => "line-of-sight",
            };
            let _ = writeln!(
                csv,
                "{},{rank},{},{},{},{},{},{},{},{},{},{lambda},{trace},{reward},{angle}",
                r.method.name(),
                r.candidate,
                r.score,
                r.mean_final,
                r.mean_final_exact,
                r.worst_final,
                f.critic_rate,
                f.actor_rate,
                f.gamma,
                f.sigma
            );
            if rank <= 15 {
                let _ = writeln!(
                    md,
                    "| {rank} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {} | {} | {} | {lambda} {trace} | {reward} | {angle} |",
                    r.candidate,
                    r.score,
                    r.mean_final,
                    r.mean_final_exact,
                    r.worst_final,
                    f.critic_rate,
                    f.actor_rate,
                    f.gamma,
                    f.sigma
                );
            }
        }
        let json = serde_json::to_vec_pretty(&results).map_err(Error::Json)?;
        write_files(
            out,
            &[
                ("tune.csv", csv.as_bytes()),
                ("tune.md", md.as_bytes()),
                ("tune.json", &json),
            ],
        )?;
        Ok(results)
    }
}

/// The best candidate for `method` in `results` (lowest score; the first of equal
/// scores), as `claims --tuned` picks it from `tune.json`.
pub fn best(results: &[TuneResult], method: Method) -> Option<&TuneResult> {
    results
        .iter()
        .filter(|r| r.method == method)
        .min_by(|a, b| a.score.total_cmp(&b.score))
}

/// Short description of a reward configuration.
pub fn reward_name(reward: &RewardParams) -> String {
    match reward {
        RewardParams::Paper(_) => String::from("eq. 25"),
        RewardParams::TerminalMiss { scale, miss } => format!(
            "terminal miss x{scale} ({})",
            match miss {
                MissMeasure::Sampled => "sampled",
                MissMeasure::Exact => "exact",
            }
        ),
        RewardParams::ZemShaping {
            scale,
            stop_at_pass,
        } => format!(
            "ZEM shaping x{scale}{}",
            if *stop_at_pass { " until the pass" } else { "" }
        ),
        RewardParams::MissPotential { scale, miss } => format!(
            "miss potential x{scale} ({})",
            match miss {
                MissMeasure::Sampled => "sampled",
                MissMeasure::Exact => "exact",
            }
        ),
    }
}

/// Single-factor ablations around the project's default: each row changes one thing.
pub fn ablations() -> Vec<(&'static str, LearningConfig)> {
    let base = LearningConfig::project_default();
    let mut out = vec![("default", base)];
    let mut with = |name: &'static str, change: &dyn Fn(&mut LearningConfig)| {
        let mut c = base;
        change(&mut c);
        out.push((name, c));
    };
    with("s2 = heading difference (paper)", &|c| {
        c.features.angle = AngleFeature::Heading;
    });
    with("reward = eq. 25 (paper)", &|c| {
        c.reward = RewardParams::default()
    });
    with("rates = 0.001 (paper)", &|c| {
        c.facl = c.facl.with_critic_rate(0.001).with_actor_rate(0.001);
    });
    with("sigma = 0.02 (paper)", &|c| {
        c.facl = c.facl.with_sigma(0.02)
    });
    with("gamma = 0.93 (paper)", &|c| {
        c.facl = c.facl.with_gamma(0.93)
    });
    with("traces lambda = 0.9 (accumulating)", &|c| {
        c.traces = Some(TraceParams {
            lambda: 0.9,
            kind: TraceKind::Accumulating,
        });
    });
    with(
        "terminal miss x0.01 + lambda = 0.99 accumulating, gamma = 1",
        &|c| {
            c.reward = RewardParams::TerminalMiss {
                scale: 0.01,
                miss: MissMeasure::Sampled,
            };
            c.facl = c.facl.with_gamma(1.0);
            c.traces = Some(TraceParams {
                lambda: 0.99,
                kind: TraceKind::Accumulating,
            });
        },
    );
    with("terminal miss x0.01, one-step, gamma = 1", &|c| {
        c.reward = RewardParams::TerminalMiss {
            scale: 0.01,
            miss: MissMeasure::Sampled,
        };
        c.facl = c.facl.with_gamma(1.0);
    });
    out
}

/// The ablation sweep: every row of [`ablations`] for SK-FACL, with the same
/// seeds and episodes.
#[derive(Debug, Clone, PartialEq)]
pub struct AblationOptions {
    /// Training episodes per ablation and seed.
    pub episodes: usize,
    /// Learning seeds per ablation.
    pub seeds: usize,
    /// The scenario.
    pub scenario: Scenario,
}

impl Sweep for AblationOptions {
    type Key = AblationKey;
    type Output = Vec<(String, TuneResult)>;

    fn jobs(&self) -> Result<Vec<Job<AblationKey>>, Error> {
        at_least_one(&[("episodes", self.episodes), ("seeds", self.seeds)])?;
        let mut jobs = Vec::new();
        for (ablation, (_, config)) in ablations().into_iter().enumerate() {
            for seed in 0..self.seeds as u64 {
                let key = AblationKey { ablation, seed };
                jobs.push(tuning_job(
                    key,
                    &self.scenario,
                    Method::SkFacl,
                    config,
                    seed,
                    self.episodes,
                ));
            }
        }
        Ok(jobs)
    }

    /// Writes `ablation.md` and `ablation.json`.
    fn assemble(
        &self,
        jobs: &[Job<AblationKey>],
        rows: Vec<SeedScore>,
        out: &Path,
    ) -> Result<Vec<(String, TuneResult)>, Error> {
        let names = ablations();
        let results = group(jobs, &rows, |k| (Method::SkFacl, k.ablation))
            .into_iter()
            .map(|r| match names.get(r.candidate) {
                Some((name, _)) => Ok(((*name).to_owned(), r)),
                None => Err(Error::MissingRun {
                    id: format!("ablation-{}", r.candidate),
                    reason: "there is no such ablation",
                }),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut md = format!(
            "# Ablation around the default configuration (SK-FACL, Case 2, {} seeds x {} episodes)\n\n| change | score | mean final | mean exact | worst |\n|---|---:|---:|---:|---:|\n",
            self.seeds, self.episodes
        );
        for (name, r) in &results {
            let _ = writeln!(
                md,
                "| {name} | {:.1} | {:.1} | {:.1} | {:.1} |",
                r.score, r.mean_final, r.mean_final_exact, r.worst_final
            );
        }
        let json = serde_json::to_vec_pretty(&results).map_err(Error::Json)?;
        write_files(
            out,
            &[("ablation.md", md.as_bytes()), ("ablation.json", &json)],
        )?;
        Ok(results)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options() -> TuneOptions {
        TuneOptions {
            methods: vec![Method::SkFacl, Method::Facl(sk_facl::FaclBase::Absolute)],
            trials: 2,
            episodes: 40,
            seeds: 2,
            seed: 0,
            scenario: Scenario::case2(),
        }
    }

    #[test]
    fn keys_read_back_and_every_candidate_gets_every_seed() {
        let jobs = options().jobs().unwrap();
        assert_eq!(jobs.len(), 2 * 4 * 2);
        for job in &jobs {
            assert_eq!(job.key.to_string().parse::<TuneKey>(), Ok(job.key));
            let t = job.spec.plan.training.unwrap();
            assert_eq!((t.episodes, t.eval_every), (40, Some(2)));
        }
        assert_eq!(jobs[3].key.to_string(), "tune-sk-facl-c1-s1");
        let ablation = AblationOptions {
            episodes: 5,
            seeds: 1,
            scenario: Scenario::case2(),
        };
        for job in ablation.jobs().unwrap() {
            assert_eq!(job.key.to_string().parse::<AblationKey>(), Ok(job.key));
        }
        assert!("tune-kc-c1".parse::<TuneKey>().is_err());
        assert!("ablation-1-s01".parse::<AblationKey>().is_err());
    }

    #[test]
    fn a_diverged_seed_scores_infinity_and_reads_back_from_json() {
        let finished = SeedScore::Finished {
            pursuers: vec![
                PursuerScore {
                    min_distance: 2.0,
                    min_distance_exact: 1.0,
                    worst_tail: 4.0,
                },
                PursuerScore {
                    min_distance: 6.0,
                    min_distance_exact: 3.0,
                    worst_tail: 8.0,
                },
            ],
        };
        let config = LearningConfig::project_default();
        let r = candidate_result(Method::SkFacl, 1, config, [&finished]);
        assert_eq!(
            (r.score, r.mean_final, r.mean_final_exact, r.worst_final),
            (6.0, 4.0, 2.0, 6.0)
        );
        let diverged = SeedScore::Diverged {
            reason: "diverged".into(),
        };
        let bad = candidate_result(Method::SkFacl, 2, config, [&finished, &diverged]);
        assert!(bad.score.is_infinite() && bad.score > 0.0);
        let json = serde_json::to_string(&[&r, &bad]).unwrap();
        assert!(json.contains("\"score\":null"), "{json}");
        let back: Vec<TuneResult> = serde_json::from_str(&json).unwrap();
        assert_eq!(back, vec![r.clone(), bad.clone()]);
        assert_eq!(best(&back, Method::SkFacl), Some(&r));
        assert_eq!(best(&back, Method::KnowledgeControl), None);
    }
}
