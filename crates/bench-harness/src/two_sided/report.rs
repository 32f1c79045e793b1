//! `two_sided.md`: the two-sided study's measurements as Markdown tables.

use super::result::{EVADER_POLICIES, PURSUER_POLICIES, Round, TwoSided};
use super::{HELD_OUT_NOISE, TARGET_FRACTION};
use crate::common::markdown::{fmt_count_range, fmt_range, table_head, table_rows};
use crate::common::stats::{cross_cells, episodes_found, mean_range};
use std::fmt::Write as _;

pub(super) fn markdown(s: &TwoSided) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# The two-sided game: measurements\n\nWritten by `skfacl two-sided`. Preset `duel`; \
         {} seeds. The evader learns for {} episodes, the pursuers for {}; self-play runs {} \
         rounds of {} episodes (the evader first); best responses learn for {} episodes; the \
         cross table plays {} held-out starts (every start position perturbed by up to ±{} per \
         axis, every heading by up to ±{} rad). Payoffs are greedy; ranges are over seeds.\n",
        s.seeds,
        s.evader_episodes,
        s.pursuer_episodes,
        s.rounds.0,
        s.rounds.1,
        s.best_response_episodes,
        s.held_out,
        HELD_OUT_NOISE.position,
        HELD_OUT_NOISE.heading
    );

    let _ = writeln!(
        md,
        "## The evader learns against knowledge-control pursuers\n\n\
         | evader | payoff | × goal-seeking | reached the goal | first reached it (episode) | \
         late training payoff |\n|---|---:|---:|---:|---:|---:|\n\
         | goal-seeking (scripted) | {:.1} | 1.00 | yes | — | — |",
        s.kc_vs_goal_seeking
    );
    for (k, label) in ["SK-FACL", "FACL (absolute base)"].iter().enumerate() {
        let runs = s.evader_runs(k);
        let payoffs: Vec<f64> = runs.iter().map(|r| r.payoff).collect();
        let late: Vec<f64> = runs.iter().map(|r| r.late_training_payoff).collect();
        let first = episodes_found(runs.iter().map(|r| r.first_goal));
        let first = if first.is_empty() {
            format!("never (0/{} seeds)", runs.len())
        } else {
            fmt_count_range(&first, runs.len())
        };
        let _ = writeln!(
            md,
            "| {label} | {} | {:.2} | {}/{} | {first} | {} |",
            fmt_range(&payoffs),
            mean_range(&payoffs).0 / s.kc_vs_goal_seeking,
            runs.iter().filter(|r| r.reached_goal).count(),
            runs.len(),
            fmt_range(&late)
        );
    }
    let d = s.detour;
    let _ = writeln!(
        md,
        "| two-leg detour (grid search, reference) | {:.1} | {:.2} | yes | — | — |\n\n\
         The detour flies {:.2} rad for {:.0} s, the mirrored heading for {:.0} s, then heads \
         for the goal.\n",
        d.payoff,
        d.payoff / s.kc_vs_goal_seeking,
        d.heading,
        d.first,
        d.second
    );

    let _ = writeln!(
        md,
        "## The pursuers learn against that evader\n\nKnowledge control's payoff against each \
         seed's learned (SK-FACL) evader, the learners' final payoff (c: the evader was \
         captured, t: it timed out), and the first evaluation \
         (every {} episodes) at which the payoff was at most {TARGET_FRACTION} × knowledge \
         control's.\n",
        s.pursuer_eval_every
    );
    let _ = write!(md, "| seed | KC |");
    let methods: Vec<&str> = s
        .results
        .first()
        .map(|r| r.pursuer_runs.iter().map(|p| p.method).collect())
        .unwrap_or_default();
    for m in &methods {
        let _ = write!(md, " {m} payoff | {m} episodes to 0.7 × KC |");
    }
    let _ = write!(md, "\n|---|---:|");
    for _ in &methods {
        md.push_str("---:|---:|");
    }
    md.push('\n');
    let episodes =
        |e: Option<usize>| e.map_or_else(|| format!("> {}", s.pursuer_episodes), |k| k.to_string());
    for r in &s.results {
        let _ = write!(md, "| {} | {:.1} |", r.seed, r.kc_payoff);
        for p in &r.pursuer_runs {
            let mark = match p.outcome {
                "captured" => " (c)",
                "timed out" => " (t)",
                _ => "",
            };
            let _ = write!(
                md,
                " {:.1}{mark} | {} |",
                p.payoff,
                episodes(p.episodes_to_target)
            );
        }
        md.push('\n');
    }
    let _ = write!(
        md,
        "| mean | {:.1} |",
        mean_range(&s.results.iter().map(|r| r.kc_payoff).collect::<Vec<_>>()).0
    );
    for k in 0..methods.len() {
        let runs = s.pursuer_runs(k);
        let payoffs: Vec<f64> = runs.iter().map(|p| p.payoff).collect();
        let reached = episodes_found(runs.iter().map(|p| p.episodes_to_target));
        let _ = write!(
            md,
            " {:.1} | {} ({}/{} seeds) |",
            mean_range(&payoffs).0,
            if reached.is_empty() {
                "—".to_owned()
            } else {
                format!("{:.0}", mean_range(&reached).0)
            },
            reached.len(),
            runs.len()
        );
    }
    md.push_str("\n\n");

    let _ = writeln!(
        md,
        "## Self-play\n\nGreedy payoff before the first round and after every round (E: the \
         evader learned, P: the pursuers), then the best responses to the final policies: a \
         fresh SK-FACL evader against the final pursuers, fresh SK-FACL pursuers against the \
         final evader. A payoff of 0 is marked c (captured) or t (timed out: the evader did not \
         reach its goal by the horizon), with the evader's miss from the nearest pursuer.\n"
    );
    let rounds = s.results.first().map_or(0, |r| r.selfplay.rounds.len());
    let _ = write!(md, "| seed | before |");
    for k in 0..rounds {
        let side = s
            .results
            .first()
            .and_then(|r| r.selfplay.rounds.get(k))
            .map_or("?", |r| match r.side {
                "evader" => "E",
                "pursuers" => "P",
                _ => "E+P",
            });
        let _ = write!(md, " {} ({side}) |", k + 1);
    }
    md.push_str(" evader best response | pursuer best response |\n|---|---:|");
    for _ in 0..rounds {
        md.push_str("---:|");
    }
    md.push_str("---:|---:|\n");
    let cell = |g: &Round| match g.outcome {
        "goal" => format!("{:.1}", g.payoff),
        "captured" => format!("0 (c, {:.1})", g.miss),
        _ => format!("0 (t, {:.0})", g.miss),
    };
    for r in &s.results {
        let _ = write!(md, "| {} | {} |", r.seed, cell(&r.selfplay.initial));
        for g in &r.selfplay.rounds {
            let _ = write!(md, " {} |", cell(g));
        }
        let _ = writeln!(
            md,
            " {:.1} | {:.1} |",
            r.selfplay.evader_best_response, r.selfplay.pursuer_best_response
        );
    }
    md.push('\n');

    let _ = writeln!(
        md,
        "## Cross table\n\nMean payoff over the {} held-out starts and {} seeds (each seed's \
         policies), and the share of games in which the evader reached its goal uncaptured.\n",
        s.held_out, s.seeds
    );
    table_head(&mut md, "pursuers \\ evader", &EVADER_POLICIES);
    let games = (s.held_out * s.results.len()).max(1) as f64;
    table_rows(&mut md, &PURSUER_POLICIES, EVADER_POLICIES.len(), |i, j| {
        let cells = cross_cells(s.results.iter().map(|r| &r.cross), i, j);
        let mean = cells.iter().map(|c| c.0).sum::<f64>() / cells.len().max(1) as f64;
        let reached = cells.iter().map(|c| c.1).sum::<usize>() as f64 / games;
        format!("{mean:.1} ({:.0} %)", 100.0 * reached)
    });
    md
}
