//! The two-sided study's figures and its CSV of learning curves.

use super::TARGET_FRACTION;
use super::duel::Curve;
use super::result::{MATCHUPS, TwoSided};
use crate::Error;
use crate::common::figures::tracks;
use crate::common::output::FigureDir;
use crate::common::stats::mean_range;
use crate::plot::{Annotation, Figure, GREY, Marker, Panel, Series, trajectory_stages};
use skfacl_pursuit_game::Scenario;
use std::fmt::Write as _;
use std::path::Path;

/// Every greedy evaluation of the learning runs: `seed,run,episode,payoff`, the run
/// named `evader-<method>` or `pursuers-<method>`.
pub(super) fn curves_csv(s: &TwoSided) -> String {
    let mut csv = String::from("seed,run,episode,payoff\n");
    for r in &s.results {
        let runs = r
            .evader_runs
            .iter()
            .map(|run| ("evader", run.method, &run.evaluations))
            .chain(
                r.pursuer_runs
                    .iter()
                    .map(|run| ("pursuers", run.method, &run.evaluations)),
            );
        for (side, method, curve) in runs {
            for (episode, payoff) in curve {
                let _ = writeln!(csv, "{},{side}-{method},{episode},{payoff}", r.seed);
            }
        }
    }
    csv
}

/// Mean over seeds of the evaluation curves (same episodes in every seed).
fn mean_curve<'a>(curves: impl IntoIterator<Item = &'a Curve>) -> Vec<(f64, f64)> {
    let curves: Vec<&Curve> = curves.into_iter().collect();
    let Some(first) = curves.first() else {
        return Vec::new();
    };
    (0..first.len())
        .map(|i| {
            let values: Vec<f64> = curves
                .iter()
                .filter_map(|c| c.get(i).map(|p| p.1))
                .collect();
            (first[i].0 as f64, mean_range(&values).0)
        })
        .collect()
}

fn flat(label: &str, y: f64, x_max: f64, color: usize) -> Series {
    Series::line(label, vec![(0.0, y), (x_max, y)], color)
}

pub(super) fn write_figures(study: &TwoSided, out: &Path) -> Result<Vec<String>, Error> {
    let mut figures = FigureDir::create(out)?;
    let seeds = study.results.len();

    // Trajectories of seed 0's matchups, with the goal.
    if let Some(first) = study.results.first() {
        let goal = Scenario::duel().goal;
        let panels = first
            .trajectories
            .iter()
            .zip(MATCHUPS)
            .enumerate()
            .filter_map(|(i, (t, name))| {
                let figure = trajectory_stages(name, &tracks(t, &[]), &[]);
                let mut panel = figure.panels.into_iter().next()?;
                panel.title = format!(
                    "({}) {name}, {:.0} s",
                    char::from(b'a' + i as u8),
                    t.times.last().copied().unwrap_or(0.0)
                );
                if let Some(goal) = goal {
                    let at = (goal.position.x, goal.position.y);
                    panel
                        .annotations
                        .push(Annotation::marker(at, Marker::Square, GREY).with_text("goal"));
                    panel.include.push(at);
                }
                Some(panel)
            })
            .collect();
        figures.emit(
            "duel_trajectories",
            &Figure::new(
                "The duel: trajectories (seed 0, greedy)",
                panels,
                2,
                (600, 480),
            ),
        )?;
    }

    // Learning: the evader against KC, the pursuers against the learned evader.
    let evader_curve =
        |k: usize| mean_curve(study.evader_runs(k).into_iter().map(|run| &run.evaluations));
    let mut evader_panel = Panel::new("(a) the evader learns against KC", "episode", "payoff");
    let x_max = study.evader_episodes as f64;
    evader_panel.series = vec![
        Series::line("SK-FACL evader", evader_curve(0), 1),
        Series::line("FACL evader (absolute base)", evader_curve(1), 2),
        flat("goal-seeking evader", study.kc_vs_goal_seeking, x_max, GREY),
    ];
    let pursuer_curve = |k: usize| {
        mean_curve(
            study
                .pursuer_runs(k)
                .into_iter()
                .map(|run| &run.evaluations),
        )
    };
    let kc_mean = mean_range(
        &study
            .results
            .iter()
            .map(|r| r.kc_payoff)
            .collect::<Vec<_>>(),
    )
    .0;
    let x_max = study.pursuer_episodes as f64;
    let mut pursuer_panel = Panel::new(
        "(b) the pursuers learn against that evader",
        "episode",
        "payoff",
    );
    pursuer_panel.series = vec![
        Series::line("SK-FACL pursuers", pursuer_curve(0), 1),
        Series::line("FACL pursuers (line of sight)", pursuer_curve(1), 2),
        Series::line("FACL pursuers (absolute)", pursuer_curve(2), 3),
        flat("KC", kc_mean, x_max, GREY),
        flat("0.7 x KC", TARGET_FRACTION * kc_mean, x_max, 4),
    ];
    figures.emit(
        "duel_learning",
        &Figure::new(
            format!("The duel: greedy payoff while learning (mean of {seeds} seeds)"),
            vec![evader_panel, pursuer_panel],
            2,
            (640, 460),
        ),
    )?;

    // Self-play: payoff and miss after every round, one line per seed.
    let mut payoffs = Panel::new("(a) payoff", "round (0: before the first)", "payoff");
    let mut misses = Panel::new(
        "(b) the evader's miss from the nearest pursuer",
        "round (0: before the first)",
        "miss",
    );
    for (i, r) in study.results.iter().enumerate() {
        let games = || {
            std::iter::once(&r.selfplay.initial)
                .chain(&r.selfplay.rounds)
                .enumerate()
        };
        let label = format!("seed {}", r.seed);
        payoffs.series.push(
            Series::line(
                label.clone(),
                games().map(|(k, g)| (k as f64, g.payoff)).collect(),
                1 + i,
            )
            .with_marker(Marker::Circle),
        );
        misses.series.push(
            Series::line(
                label,
                games().map(|(k, g)| (k as f64, g.miss)).collect(),
                1 + i,
            )
            .with_marker(Marker::Circle),
        );
    }
    misses.log_y = true;
    figures.emit(
        "duel_selfplay",
        &Figure::new(
            "The duel: self-play, the evader learning in odd rounds, the pursuers in even ones",
            vec![payoffs, misses],
            2,
            (600, 460),
        ),
    )?;
    Ok(figures.into_files())
}
