//! `skfacl turning`: learning against turning evaders (the diagnosis on Case 3, a
//! tuning search over random evader behaviours, and the held-out comparison of
//! knowledge control, SK-FACL and pure FACL).

use crate::limits::{Work, curve_bytes, product};
use crate::output::{Failure, check_output_folder, out, progress_bar, wrote};
use clap::Args;
use serde_json::Value;
use sk_facl::{FaclBase, GuardParams, LearningConfig, Method};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Args)]
pub(crate) struct TurningArgs {
    /// Output directory (turning.md and .json; turning_diagnosis.* with --diagnose;
    /// turning_tune.* with --tune).
    #[arg(long, default_value = "results/turning")]
    out: PathBuf,
    /// Train SK-FACL on both readings of Case 3 under several objectives and show
    /// where the reward goes around the turns, per pursuer.
    #[arg(long, conflicts_with = "tune")]
    diagnose: bool,
    /// The tuning search over random evader behaviours: the same candidates, seeds
    /// and episodes for SK-FACL and both pure FACL bases, scored on held-out
    /// behaviours.
    #[arg(long)]
    tune: bool,
    /// Training episodes per run [default: 50000; 3000 with --tune] (every run
    /// together within the limit of 10^10 simulated steps per command).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    episodes: Option<u64>,
    /// Learning seeds per method [default: 5; 3 with --diagnose; 2 with --tune].
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100))]
    seeds: Option<u64>,
    /// Held-out evader behaviours [default: 100; 20 with --tune].
    #[arg(long, conflicts_with = "diagnose", value_parser = clap::value_parser!(u64).range(1..=100_000))]
    held_out: Option<u64>,
    /// Random candidates of --tune (the paper's, the default and the default's
    /// parameters with the other objective are added).
    #[arg(long, requires = "tune", default_value_t = 24, value_parser = clap::value_parser!(u64).range(0..=10_000))]
    trials: u64,
    /// `turning_tune.json` of `skfacl turning --tune`: each method then uses its best
    /// configuration from that search; otherwise every method uses the default.
    #[arg(long, conflicts_with_all = ["diagnose", "tune"])]
    tuned: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

impl TurningArgs {
    /// Sets the sizes the flags give (the others keep the mode's defaults).
    fn sizes(
        &self,
        episodes: &mut usize,
        seeds: &mut usize,
        held_out: Option<&mut usize>,
    ) -> Result<(), Failure> {
        if let Some(e) = self.episodes {
            *episodes = usize::try_from(e)?;
        }
        if let Some(s) = self.seeds {
            *seeds = usize::try_from(s)?;
        }
        if let (Some(h), Some(slot)) = (self.held_out, held_out) {
            *slot = usize::try_from(h)?;
        }
        Ok(())
    }
}

/// The lowest-scoring configuration of `method` in a `tune.json` or
/// `turning_tune.json` (`path`, the value of `option`).
fn best_of(option: &str, path: &Path, method: Method) -> Result<LearningConfig, Failure> {
    let name = method.name();
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{option} {}: cannot read: {e}", path.display()))?;
    let results: Value = serde_json::from_str(&text)
        .map_err(|e| format!("{option} {}: not JSON: {e}", path.display()))?;
    let score = |r: &Value| r["score"].as_f64().unwrap_or(f64::INFINITY);
    let chosen = results
        .as_array()
        .into_iter()
        .flatten()
        .filter(|r| r["method"] == name)
        .min_by(|x, y| score(x).total_cmp(&score(y)))
        .ok_or_else(|| format!("{option} {}: no result for {name}", path.display()))?;
    serde_json::from_value(chosen["config"].clone())
        .map_err(|e| format!("{option} {}: bad config for {name}: {e}", path.display()).into())
}

pub(crate) fn run_turning(a: &TurningArgs) -> Result<(), Failure> {
    use skfacl_bench_harness::turning::{self, DiagnoseOptions, SearchOptions, TurningOptions};
    check_output_folder("--out", &a.out)?;
    let scenario = turning::behaviours();
    let (steps, pursuers) = (scenario.num_steps() as u128, scenario.pursuers.len());
    let what = "--episodes, --seeds, --held-out and --trials";
    let start = Instant::now();
    let (summary, file) = if a.diagnose {
        let mut options = DiagnoseOptions::full();
        a.sizes(&mut options.episodes, &mut options.seeds, None)?;
        let runs = (2 * turning::diagnosis_configs().len() * options.seeds) as u128;
        let episodes = options.episodes as u128;
        let guard = GuardParams::default().planned_episodes(options.episodes) as u128;
        Work {
            steps: product(&[runs, episodes + guard + 2 * pursuers as u128 + 20, steps]),
            bytes: product(&[runs, episodes, curve_bytes(pursuers, false)]),
        }
        .check(what)?;
        let total = (runs * episodes) as u64;
        let bar = progress_bar(total, a.quiet, "turning --diagnose");
        let d = turning::diagnose(&a.out, &options, &|n| bar.inc(n))?;
        bar.finish_and_clear();
        (format!("{} runs", d.runs.len()), "turning_diagnosis.md")
    } else if a.tune {
        let mut options = SearchOptions::full();
        options.trials = usize::try_from(a.trials)?;
        a.sizes(
            &mut options.episodes,
            &mut options.seeds,
            Some(&mut options.held_out),
        )?;
        let candidates = turning::search_candidates(0, 0).len() as u128 + u128::from(a.trials);
        let runs = product(&[candidates, 3, options.seeds as u128]);
        let episodes = options.episodes as u128;
        // Six evaluations in the last quarter of training, the last included.
        let evaluated = 6 * options.held_out as u128;
        Work {
            steps: product(&[runs, episodes + evaluated, steps])
                .saturating_add(product(&[options.held_out as u128, steps])),
            bytes: product(&[runs, episodes, curve_bytes(pursuers, false)]),
        }
        .check(what)?;
        let total = u64::try_from(product(&[runs, episodes]))?;
        let bar = progress_bar(total, a.quiet, "turning --tune");
        let results = turning::search(&a.out, &options, &|n| bar.inc(n))?;
        bar.finish_and_clear();
        (format!("{} results", results.len()), "turning_tune.md")
    } else {
        let mut options = TurningOptions::full();
        a.sizes(
            &mut options.episodes,
            &mut options.seeds,
            Some(&mut options.held_out),
        )?;
        if let Some(path) = &a.tuned {
            options.sk_config = best_of("--tuned", path, Method::SkFacl)?;
            options.facl_los_config =
                best_of("--tuned", path, Method::Facl(FaclBase::LineOfSight))?;
            options.facl_abs_config = best_of("--tuned", path, Method::Facl(FaclBase::Absolute))?;
        }
        let seeds = options.seeds as u128;
        let episodes = options.episodes as u128;
        let guard = options.guard.planned_episodes(options.episodes) as u128
            + (pursuers * options.guard.episodes) as u128;
        // Knowledge control, then per seed four policies, on the held-out
        // behaviours and three presets.
        let evaluated = product(&[4 * seeds + 1, options.held_out as u128 + 3]);
        Work {
            steps: product(&[
                product(&[3 * seeds, episodes])
                    .saturating_add(product(&[seeds, guard]))
                    .saturating_add(evaluated),
                steps,
            ]),
            bytes: product(&[3 * seeds, episodes, curve_bytes(pursuers, false)]),
        }
        .check(what)?;
        let total = u64::try_from(product(&[3 * seeds, episodes]))?;
        let bar = progress_bar(total, a.quiet, "turning");
        let report = turning::turning(&a.out, &options, &|n| bar.inc(n))?;
        bar.finish_and_clear();
        (format!("{} policies", report.policies.len()), "turning.md")
    };
    wrote(&a.out);
    out(&format!(
        "{summary} in {:.1} s: {}\n",
        start.elapsed().as_secs_f64(),
        a.out.join(file).display()
    ))
}
