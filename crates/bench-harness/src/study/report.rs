//! `eq25_study.md`: the study's rows as Markdown tables.

use super::StudyRow;
use super::key::METHODS;
use super::reading::eq25_readings;
use std::fmt::Write as _;

pub(super) fn markdown(checkpoints: &[usize], rows: &[StudyRow], pursuers: usize) -> String {
    let mut md = String::from(
        "# Eq. (25) readings, paper hyperparameters, Case 2 (Delta v = 30 % actuation)\n\nGreedy minimum distance, sampled (exact), mean over seeds; per-seed values in eq25_study.csv.\n\n",
    );
    let _ = write!(md, "| reading | method |");
    for c in checkpoints {
        for p in 0..pursuers {
            let _ = write!(md, " P{p} @ {c} |");
        }
    }
    md.push('\n');
    md.push_str("|---|---|");
    for _ in 0..checkpoints.len() * pursuers {
        md.push_str("---:|");
    }
    md.push('\n');
    let cell = |chosen: &[&StudyRow], p: usize| {
        let n = chosen.len().max(1) as f64;
        let s: f64 = chosen.iter().map(|r| r.point.min_distance[p]).sum::<f64>() / n;
        let x: f64 = chosen
            .iter()
            .map(|r| r.point.min_distance_exact[p])
            .sum::<f64>()
            / n;
        format!(" {s:.1} ({x:.1}) |")
    };
    if let Some(kc) = rows.iter().find(|r| r.reading.is_none()) {
        let _ = write!(md, "| - | {} |", kc.method.name());
        for _ in checkpoints {
            for p in 0..pursuers.min(kc.point.min_distance.len()) {
                md.push_str(&cell(&[kc], p));
            }
        }
        md.push('\n');
    }
    for reading in eq25_readings() {
        for method in METHODS {
            let _ = write!(md, "| {} | {} |", reading.name(), method.name());
            for &c in checkpoints {
                let chosen: Vec<&StudyRow> = rows
                    .iter()
                    .filter(|r| {
                        r.reading == Some(reading) && r.method == method && r.point.episode == c
                    })
                    .collect();
                for p in 0..pursuers {
                    let present: Vec<&StudyRow> = chosen
                        .iter()
                        .copied()
                        .filter(|r| p < r.point.min_distance.len())
                        .collect();
                    md.push_str(&cell(&present, p));
                }
            }
            md.push('\n');
        }
    }
    md
}

pub(super) fn gcd(a: usize, b: usize) -> usize {
    if b == 0 { a } else { gcd(b, a % b) }
}
