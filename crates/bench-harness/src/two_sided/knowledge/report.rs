//! The knowledge study's self-play figure and `duel_knowledge.md`.

use super::{
    EVADER_COLUMNS, EvaderRun, HELD_OUT_SEED, Knowledge, NOISE, PURSUER_ROWS, RoundRow, Rounds,
    SeedResult, VARIANTS,
};
use crate::common::markdown::{fmt_count_range, fmt_list, fmt_range, table_head, table_rows};
use crate::common::stats::{cross_cells, episodes_found, mean_range};
use crate::plot::{Figure, Panel, Series};
use std::fmt::Write as _;

/// Payoff and exploitability per round of both population methods: the mean over
/// seeds with the seeds' range.
pub(super) fn selfplay_figure(s: &Knowledge) -> Figure {
    let series = |label: &str, rows: Rounds, get: fn(&RoundRow) -> f64, color: usize| {
        let rounds = s.results.first().map_or(0, |r| rows(r).len());
        let (points, ranges): (Vec<_>, Vec<_>) = (0..rounds)
            .map(|k| {
                let values: Vec<f64> = s
                    .results
                    .iter()
                    .filter_map(|r| rows(r).get(k).map(get))
                    .collect();
                let (mean, (lo, hi)) = mean_range(&values);
                ((k as f64, mean), (k as f64, lo, hi))
            })
            .unzip();
        Series::line(label, points, color).with_ranges(ranges)
    };
    fn fsp(r: &SeedResult) -> &[RoundRow] {
        &r.rounds
    }
    fn psro(r: &SeedResult) -> &[RoundRow] {
        &r.psro
    }
    let pair_panel = |title: &str, rows: Rounds| {
        let mut panel = Panel::new(title, "round", "payoff (held-out starts)");
        panel.series.push(series("payoff", rows, |r| r.payoff, 0));
        panel
            .series
            .push(series("best-response evader", rows, |r| r.best_evader, 1));
        panel.series.push(series(
            "against best-response pursuers",
            rows,
            |r| r.best_pursuers,
            2,
        ));
        panel
    };
    let mut nash = Panel::new("(c) exploitability", "round", "NashConv");
    nash.series
        .push(series("fictitious self-play", fsp, |r| r.nash_conv, 3));
    nash.series.push(series("PSRO", psro, |r| r.nash_conv, 4));
    Figure::new(
        format!(
            "Population self-play in the duel ({} seeds, mean and range)",
            s.seeds
        ),
        vec![
            pair_panel("(a) fictitious self-play", fsp),
            pair_panel("(b) PSRO", psro),
            nash,
        ],
        3,
        (480, 400),
    )
}

pub(super) fn markdown(s: &Knowledge) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Knowledge for both sides of the duel\n\nWritten by `skfacl two-sided --knowledge`. \
         {} seeds; payoffs of greedy episodes. Held-out: {} starts (positions +-{}, headings \
         +-{} rad, reset seeds from episode_seed({HELD_OUT_SEED}, j)).\n",
        s.seeds, s.starts, NOISE.position, NOISE.heading
    );
    let _ = writeln!(
        md,
        "## The evader's guides alone against knowledge control\n\n| guide | payoff | × \
         goal-seeking | held-out payoff | held-out goal reached |\n|---|---:|---:|---:|---:|"
    );
    for g in &s.guides {
        let _ = writeln!(
            md,
            "| {} | {:.1} | {:.2} | {:.1} | {:.0} % |",
            g.name,
            g.payoff,
            g.payoff / s.goal_seeking,
            g.held_out.payoff,
            100.0 * g.held_out.reached_goal
        );
    }
    let _ = writeln!(
        md,
        "\n## Evaders trained {} episodes against knowledge control\n\nFirst pass: the first \
         evaluation (every {} episodes) with a payoff of at least {:.1} (5 × goal-seeking).\n\n\
         | evader | payoff | goal reached | first pass | best | held-out payoff |\n\
         |---|---:|---:|---:|---:|---:|",
        s.evader_episodes, s.eval_every, s.target
    );
    for (k, name) in VARIANTS.iter().enumerate() {
        let runs: Vec<&EvaderRun> = s.results.iter().filter_map(|r| r.evaders.get(k)).collect();
        let passes = episodes_found(runs.iter().map(|r| r.first_pass));
        let _ = writeln!(
            md,
            "| {name} | {} | {}/{} | {} | {} | {} |",
            fmt_range(&runs.iter().map(|r| r.payoff).collect::<Vec<_>>()),
            runs.iter().filter(|r| r.reached_goal).count(),
            runs.len(),
            if passes.is_empty() {
                "never".to_owned()
            } else {
                fmt_count_range(&passes, runs.len())
            },
            fmt_range(&runs.iter().map(|r| r.best).collect::<Vec<_>>()),
            fmt_range(&runs.iter().map(|r| r.held_out.payoff).collect::<Vec<_>>()),
        );
    }
    let _ = writeln!(md, "\nPer seed (payoff after training):\n");
    let seeds: Vec<String> = s
        .results
        .iter()
        .map(|r| format!("seed {}", r.seed))
        .collect();
    table_head(&mut md, "evader", &seeds);
    for (k, name) in VARIANTS.iter().enumerate() {
        let _ = write!(md, "| {name} |");
        for r in &s.results {
            if let Some(run) = r.evaders.get(k) {
                let _ = write!(md, " {:.1} |", run.payoff);
            }
        }
        md.push('\n');
    }
    let (rounds, episodes, best) = s.fictitious;
    let methods: [(&str, &str, Rounds); 2] = [
        (
            "Fictitious self-play",
            "the other side's uniform mixture",
            |r| &r.rounds,
        ),
        (
            "PSRO",
            "the other side's mixture by the equilibrium of the meta-game (every pair of \
             members played on as many starts from seed 2,000,000, solved by regret matching)",
            |r| &r.psro,
        ),
    ];
    for (title, mixture, rows) in methods {
        let _ = writeln!(
            md,
            "\n## {title}\n\n{rounds} rounds; each round both sides add a fresh SK-FACL \
             member trained {episodes} episodes against {mixture}. Exploitability (NashConv) of \
             the pair after each round: a best-response evader's payoff against the pursuers \
             minus the evader's payoff against best-response pursuers; a best response is the \
             better of a fresh SK-FACL learner trained {best} episodes and every member of its \
             side. On the held-out starts. Weights: of the members, in the order they were \
             added (0: the guide alone).\n\n\
             | seed | round | pursuers' weights | evader's weights | payoff | best-response \
             evader | against best-response pursuers | NashConv |\n\
             |---|---:|---|---|---:|---:|---:|---:|"
        );
        let weights = |w: &[f64]| fmt_list(w, 2);
        for r in &s.results {
            for g in rows(r) {
                let _ = writeln!(
                    md,
                    "| {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} |",
                    r.seed,
                    g.round,
                    weights(&g.pursuer_weights),
                    weights(&g.evader_weights),
                    g.payoff,
                    g.best_evader,
                    g.best_pursuers,
                    g.nash_conv
                );
            }
        }
        let last: Vec<f64> = s
            .results
            .iter()
            .filter_map(|r| rows(r).last().map(|g| g.nash_conv))
            .collect();
        let _ = writeln!(
            md,
            "\nNashConv of the final pair: {} over the seeds.\n",
            fmt_range(&last)
        );
    }
    let _ = writeln!(
        md,
        "## Cross table (held-out starts)\n\nMean payoff over the seeds and the share of games \
         in which the evader reached its goal uncaptured.\n"
    );
    table_head(&mut md, "pursuers \\ evader", &EVADER_COLUMNS);
    table_rows(&mut md, &PURSUER_ROWS, EVADER_COLUMNS.len(), |i, j| {
        let cells = cross_cells(s.results.iter().map(|r| &r.cross), i, j);
        let n = cells.len().max(1) as f64;
        let mean = cells.iter().map(|c| c.0).sum::<f64>() / n;
        let goal = cells.iter().map(|c| c.1).sum::<f64>() / n;
        format!("{mean:.1} ({:.0} %)", 100.0 * goal)
    });
    md
}
