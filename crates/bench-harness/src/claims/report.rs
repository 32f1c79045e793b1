//! `claims.md`: the claims, measured, as Markdown tables.

use super::ClaimsOptions;
use super::key::Experiment;
use super::result::{ClaimRun, Claims};
use sk_facl::{FaclBase, Method};
use std::fmt::Write as _;

fn at(run: &ClaimRun, episode: usize) -> Option<&(usize, Vec<f64>, Vec<f64>)> {
    run.evaluations.iter().find(|e| e.0 == episode)
}

/// `P0 a, P1 b`: each pursuer's name and `cell` of its value.
fn per_pursuer<T>(values: &[T], cell: impl Fn(&T) -> String) -> String {
    values
        .iter()
        .enumerate()
        .map(|(i, v)| format!("P{i} {}", cell(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

pub(super) fn claims_markdown(c: &Claims, o: &ClaimsOptions) -> String {
    let mut s = String::from("# SK-FACL claims, Case 2 (Delta v = 30 % actuation)\n\n");
    let kc = per_pursuer(&c.kc, |(s, x)| format!("{s:.1} ({x:.1} exact)"));
    let _ = writeln!(
        s,
        "Knowledge control: {kc}. Target: at most half of it, sampled and exact, for each pursuer.\n"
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
    let kc_dv0 = per_pursuer(&c.kc_dv0, |(s, _)| format!("{s:.1}"));
    let _ = writeln!(
        s,
        "\n## Delta v = 0: SK-FACL against knowledge control ({kc_dv0})\n"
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
