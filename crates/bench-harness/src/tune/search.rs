//! The random search: one run per method, candidate and seed ([`TuneKey`]),
//! assembled into `tune.json` and `tune.md`.

use super::score::{SeedScore, group, scored_key, tuning_job};
use super::{TuneOptions, TuneResult, candidates};
use crate::Error;
use crate::common::configs::reward_name;
use crate::common::output::write_files;
use crate::sweep::{
    Job, Sweep, UnknownKey, at_least_one, canonical, key_as_id, method_name, strip_one,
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
        at_least_one(&[("episodes", self.episodes), ("seeds", self.seeds)])?;
        let configs = candidates(self.trials, self.seed);
        let (scenario, episodes) = (&self.scenario, self.episodes);
        let mut jobs = Vec::new();
        for &method in &self.methods {
            for (candidate, &config) in configs.iter().enumerate() {
                for seed in 0..self.seeds as u64 {
                    let key = TuneKey {
                        method,
                        candidate,
                        seed,
                    };
                    jobs.push(tuning_job(key, scenario, method, config, seed, episodes));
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
            // The learning parameters as written: critic and actor rate, gamma, sigma.
            let rates = [f.critic_rate, f.actor_rate, f.gamma, f.sigma].map(|x| x.to_string());
            let _ = writeln!(
                csv,
                "{},{rank},{},{},{},{},{},{},{lambda},{trace},{reward},{angle}",
                r.method.name(),
                r.candidate,
                r.score,
                r.mean_final,
                r.mean_final_exact,
                r.worst_final,
                rates.join(",")
            );
            if rank <= 15 {
                let _ = writeln!(
                    md,
                    "| {rank} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {lambda} {trace} | {reward} | {angle} |",
                    r.candidate,
                    r.score,
                    r.mean_final,
                    r.mean_final_exact,
                    r.worst_final,
                    rates.join(" | ")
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
