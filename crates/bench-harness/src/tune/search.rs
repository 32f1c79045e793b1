//! The random search: one run per method, candidate and seed ([`TuneKey`]),
//! assembled into `tune.json` and `tune.md`.

use super::score::{SeedScore, group, scored_key, tuning_jobs};
use super::{TuneOptions, TuneResult, candidates};
use crate::Error;
use crate::common::configs::reward_name;
use crate::common::markdown::ranked_tables;
use crate::common::output::write_report;
use crate::sweep::{
    Job, Sweep, UnknownKey, canonical, key_as_id, method_name, sizes_at_least_one, strip_one,
};
use sk_facl::{AngleFeature, Method};
use skfacl_facl::TraceKind;
use std::fmt::Write as _;
use std::path::Path;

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

scored_key!(TuneKey, "tune");

impl Sweep for TuneOptions {
    type Key = TuneKey;
    type Output = Vec<TuneResult>;

    /// Every method x candidate x seed, method first.
    fn jobs(&self) -> Result<Vec<Job<TuneKey>>, Error> {
        sizes_at_least_one!(self.episodes, self.seeds)?;
        let configs = candidates(self.trials, self.seed);
        let (scenario, episodes) = (&self.scenario, self.episodes);
        let mut jobs = Vec::new();
        for &method in &self.methods {
            for (candidate, &config) in configs.iter().enumerate() {
                let key = |seed| TuneKey {
                    method,
                    candidate,
                    seed,
                };
                jobs.extend(tuning_jobs(
                    self.seeds, key, scenario, method, config, episodes,
                ));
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
        let header = |md: &mut String, r: &TuneResult| {
            let _ = write!(
                md,
                "\n## {}\n\n| rank | cand. | score | mean final | mean exact | worst | critic rate | actor rate | gamma | sigma | lambda | reward | s2 |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|\n",
                r.method.name()
            );
        };
        ranked_tables(
            &results,
            (&mut md, &mut csv),
            |r| r.method,
            header,
            |rank, r| {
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
                // The score and the final misses, and the learning parameters (critic and
                // actor rate, gamma, sigma), as written.
                let scores = [r.score, r.mean_final, r.mean_final_exact, r.worst_final];
                let rates = [f.critic_rate, f.actor_rate, f.gamma, f.sigma].map(|x| x.to_string());
                let csv_line = format!(
                    "{},{rank},{},{},{},{lambda},{trace},{reward},{angle}",
                    r.method.name(),
                    r.candidate,
                    scores.map(|x| x.to_string()).join(","),
                    rates.join(",")
                );
                let md_line = format!(
                    "| {rank} | {} | {} | {} | {lambda} {trace} | {reward} | {angle} |",
                    r.candidate,
                    scores.map(|x| format!("{x:.1}")).join(" | "),
                    rates.join(" | ")
                );
                (csv_line, md_line)
            },
        );
        write_report(out, "tune", &[("csv", &csv), ("md", &md)], &results)?;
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
