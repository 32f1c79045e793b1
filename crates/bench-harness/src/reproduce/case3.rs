//! Case 3 of the reproduction (section 5.3) under both readings of "the evader
//! suddenly turns": the reactive smart evader ([`Scenario::case3`]) and an evader
//! that turns twice at fixed times ([`two_turns`]). Knowledge control, SK-FACL
//! (with and without the guard) and pure FACL with both bases, each trained on the
//! scenario itself as in the paper, with the project default.
//!
//! The runs are jobs of the `reproduce` sweep ([`ReproduceKey::Case3Turn`]):
//! [`jobs()`] lists them, and [`write()`] turns their rows into `case3.md`,
//! `case3.json` and one figure per reading (their trajectories are written with
//! the others, `trajectories/case3-*.csv`).
//!
//! [`Scenario::case3`]: skfacl_pursuit_game::Scenario::case3
//! [`two_turns`]: crate::turning::two_turns

use super::key::{ConfigName, ReproduceKey};
pub use super::key::{TurnPolicy, TurnReading};
use super::result::RunResult;
use crate::Error;
use crate::common::figures::{LENGTH_UNIT, tracks, turn_events};
use crate::common::output::{FigureDir, write_report};
use crate::common::stats::mean_range;
use crate::plot::{Figure, StageOptions, trajectory_stages_with};
use crate::run::RunSpec;
use crate::sweep::Job;
use serde::Serialize;
use sk_facl::{GuardParams, LearningConfig};
use std::fmt::Write as _;
use std::path::Path;

/// Case 3's turning runs: per reading, knowledge control once and every learning
/// policy for `seeds` seeds of `episodes` episodes; seed 0 records its
/// trajectory.
pub fn jobs(episodes: usize, seeds: usize) -> Vec<Job<ReproduceKey>> {
    let mut jobs = Vec::new();
    for reading in TurnReading::ALL {
        for policy in TurnPolicy::ALL {
            let runs = if policy.method().learns() { seeds } else { 1 };
            for seed in 0..runs as u64 {
                let config = policy
                    .config()
                    .map_or_else(LearningConfig::paper, ConfigName::config);
                let mut spec = RunSpec::new(reading.scenario(), policy.method(), config, seed)
                    .with_record(seed == 0);
                if policy.method().learns() {
                    spec = spec.trained(episodes, None);
                }
                if policy == TurnPolicy::SkFaclGuarded {
                    spec = spec.with_guard(Some(GuardParams::default()));
                }
                jobs.push(Job {
                    key: ReproduceKey::Case3Turn {
                        reading,
                        policy,
                        seed,
                    },
                    spec,
                });
            }
        }
    }
    jobs
}

/// The policies of the figures: seed 0 of each.
const FIGURE_POLICIES: [TurnPolicy; 4] = [
    TurnPolicy::Kc,
    TurnPolicy::SkFaclGuarded,
    TurnPolicy::SkFacl,
    TurnPolicy::FaclLos,
];

/// Seconds shown in the figures: both turns and every pass of both readings.
const FIGURE_SECONDS: f64 = 100.0;

/// One run of Case 3's turning readings, as `case3.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TurnRun {
    /// The reading.
    pub reading: TurnReading,
    /// The policy.
    pub policy: TurnPolicy,
    /// The learning seed.
    pub seed: u64,
    /// `(sampled, exact)` miss per pursuer.
    pub misses: Vec<(f64, f64)>,
    /// With the guard: per pursuer, the training episode of the deployed policy
    /// (0: the guide).
    pub deployed_from: Option<Vec<usize>>,
    /// Start times of the evader's turns (s), when the trajectory was recorded.
    pub turn_times: Option<Vec<f64>>,
}

fn turn_runs(runs: &[RunResult]) -> Vec<(TurnRun, &RunResult)> {
    runs.iter()
        .filter_map(|r| match r.key {
            ReproduceKey::Case3Turn {
                reading,
                policy,
                seed,
            } => Some((
                TurnRun {
                    reading,
                    policy,
                    seed,
                    misses: r
                        .pursuers
                        .iter()
                        .map(|p| (p.min_distance, p.min_distance_exact))
                        .collect(),
                    deployed_from: r.deployed_from.clone(),
                    turn_times: r.trajectory.as_ref().map(|t| {
                        t.evader_turn_times()
                            .into_iter()
                            .filter(|&time| time > 0.0)
                            .collect()
                    }),
                },
                r,
            )),
            _ => None,
        })
        .collect()
}

/// Writes `case3.md`, `case3.json` and `figures/fig16_case3_{smart,scripted}_methods`
/// from the reproduction's runs under `out`; returns the files written, relative
/// to `out`. Without Case 3's turning runs, nothing.
///
/// # Errors
/// A figure or a file that cannot be written.
pub fn write(runs: &[RunResult], out: &Path) -> Result<Vec<String>, Error> {
    let turns = turn_runs(runs);
    if turns.is_empty() {
        return Ok(Vec::new());
    }
    let mut figures = FigureDir::create(out)?;
    for reading in TurnReading::ALL {
        let dt = reading.scenario().dt;
        let mut panels = Vec::new();
        for policy in FIGURE_POLICIES {
            let Some(t) = turns
                .iter()
                .find(|(r, _)| r.reading == reading && r.policy == policy && r.seed == 0)
                .and_then(|(_, run)| run.trajectory.as_ref())
            else {
                continue;
            };
            let end = ((FIGURE_SECONDS / dt) as usize).min(t.len().saturating_sub(1));
            let options = StageOptions {
                dt,
                ..StageOptions::default()
            };
            let figure = trajectory_stages_with("", &tracks(t, &turn_events(t)), &[end], &options);
            for mut panel in figure.panels {
                panel.title = format!("{}, t = 0-{FIGURE_SECONDS} s", policy.label());
                panel.x_label = format!("x ({LENGTH_UNIT})");
                panel.y_label = format!("y ({LENGTH_UNIT})");
                panels.push(panel);
            }
        }
        let figure = Figure::new(
            format!("Fig. 16: Case 3, {}, dv = 30 % (seed 0)", reading.label()),
            panels,
            2,
            StageOptions::default().panel_size,
        );
        let stem = format!("fig16_case3_{}_methods", reading.name());
        figures.emit(&stem, &figure)?;
    }
    let mut files = figures.into_files();
    let listed: Vec<&TurnRun> = turns.iter().map(|(r, _)| r).collect();
    let episodes = turns.iter().map(|(_, run)| run.episodes).max().unwrap_or(0);
    let md = case3_markdown(&listed, episodes);
    write_report(out, "case3", &[("md", &md)], &listed)?;
    files.push("case3.md".into());
    files.push("case3.json".into());
    Ok(files)
}

fn case3_markdown(runs: &[&TurnRun], episodes: usize) -> String {
    let mut s = String::from("# Case 3: the evader turns (Delta v = 30 % actuation)\n\n");
    let seeds = runs
        .iter()
        .filter(|r| r.policy == TurnPolicy::SkFacl)
        .count()
        / TurnReading::ALL.len();
    let _ = writeln!(
        s,
        "Each learning method trained {episodes} episodes on the scenario itself with the project default, {seeds} seeds; greedy sampled misses (exact in parentheses), mean over seeds and range. `guarded`: SK-FACL trained with the default guard, which deploys per pursuer the last policy no worse than the guide on validation; `unguarded`: the policy as trained (the same training).\n"
    );
    for reading in TurnReading::ALL {
        let _ = writeln!(s, "## {}\n", reading.label());
        let _ = writeln!(
            s,
            "| policy | P0 | P1 | P0 range | P1 range | turns at (s, seed 0) |\n|---|---|---|---|---|---|"
        );
        for policy in TurnPolicy::ALL {
            let chosen: Vec<&&TurnRun> = runs
                .iter()
                .filter(|r| r.reading == reading && r.policy == policy)
                .collect();
            let Some(first) = chosen.iter().find(|r| r.seed == 0) else {
                continue;
            };
            let values = |i: usize, exact: bool| -> Vec<f64> {
                chosen
                    .iter()
                    .map(|r| if exact { r.misses[i].1 } else { r.misses[i].0 })
                    .collect()
            };
            let cell = |i: usize| {
                let (m, _) = mean_range(&values(i, false));
                let (x, _) = mean_range(&values(i, true));
                format!("{m:.1} ({x:.1})")
            };
            let span = |i: usize| {
                let (_, (lo, hi)) = mean_range(&values(i, false));
                if chosen.len() > 1 {
                    format!("{lo:.1}–{hi:.1}")
                } else {
                    String::from("—")
                }
            };
            let turns: Vec<String> = first
                .turn_times
                .iter()
                .flatten()
                .map(|t| format!("{t:.0}"))
                .collect();
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} |",
                policy.label(),
                cell(0),
                cell(1),
                span(0),
                span(1),
                turns.join(", ")
            );
        }
        let deployed: Vec<String> = runs
            .iter()
            .filter(|r| r.reading == reading && r.policy == TurnPolicy::SkFaclGuarded)
            .filter_map(|r| {
                r.deployed_from.as_ref().map(|d| {
                    let from: Vec<String> = d
                        .iter()
                        .map(|&e| {
                            if e == 0 {
                                String::from("the guide")
                            } else {
                                format!("episode {e}")
                            }
                        })
                        .collect();
                    format!("seed {}: {}", r.seed, from.join(" / "))
                })
            })
            .collect();
        let _ = writeln!(
            s,
            "\nThe guard deployed (P0 / P1): {}.\n",
            deployed.join("; ")
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_turn_key_reads_back_from_its_id() {
        for job in jobs(10, 2) {
            let id = job.key.to_string();
            let back: ReproduceKey = id.parse().unwrap_or_else(|e| panic!("{id}: {e}"));
            assert_eq!(back, job.key, "{id}");
            assert!(id.starts_with("case3-smart-") || id.starts_with("case3-scripted-"));
        }
        // Per reading: knowledge control once, four learning policies twice.
        assert_eq!(jobs(10, 2).len(), 2 * (1 + 4 * 2));
        let guarded = jobs(10, 1)
            .into_iter()
            .filter(|j| j.spec.plan.guard.is_some())
            .count();
        assert_eq!(guarded, 2);
    }
}
