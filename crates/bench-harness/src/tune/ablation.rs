//! Single-factor ablations around the project's default: one run per ablation and
//! seed ([`AblationKey`]), assembled into the ablation's table.

use super::TuneResult;
use super::score::{SeedScore, group, scored_key, tuning_jobs};
use crate::Error;
use crate::common::configs::undiscounted_accumulating;
use crate::common::output::write_report;
use crate::sweep::{Job, Sweep, UnknownKey, canonical, key_as_id, sizes_at_least_one};
use sk_facl::{AngleFeature, LearningConfig, Method, MissMeasure, RewardParams, TraceParams};
use skfacl_facl::TraceKind;
use skfacl_pursuit_game::Scenario;
use std::fmt::Write as _;
use std::path::Path;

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

scored_key!(AblationKey, "ablation");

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
            undiscounted_accumulating(c, 0.99);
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
        sizes_at_least_one!(self.episodes, self.seeds)?;
        let (scenario, episodes) = (&self.scenario, self.episodes);
        let mut jobs = Vec::new();
        for (ablation, (_, config)) in ablations().into_iter().enumerate() {
            let key = |seed| AblationKey { ablation, seed };
            let method = Method::SkFacl;
            jobs.extend(tuning_jobs(
                self.seeds, key, scenario, method, config, episodes,
            ));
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
        write_report(out, "ablation", &[("md", &md)], &results)?;
        Ok(results)
    }
}
