//! The eq. (25) study: the paper-faithful pipeline (Case 2, Delta v = 30 %
//! actuation, the paper's hyperparameters) under every reading of eq. (25), for
//! knowledge control, SK-FACL and pure FACL (both bases), at several checkpoints and
//! seeds.

use crate::Error;
use crate::atomic::write_atomic;
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    BonusTerm, FaclBase, GlobalTiming, LearningConfig, LocalTerm, Method, Mode, PaperRewardParams,
    RewardParams, TrainConfig, apollonius, evaluate, train,
};
use skfacl_pursuit_game::{PursuitGame, Scenario};
use std::fmt::Write as _;
use std::path::Path;

/// One row: a method under one reading, one seed, one checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRow {
    /// Reading of eq. (25) (`local/bonus/timing`), or `-` for knowledge control.
    pub reading: String,
    /// Method name.
    pub method: &'static str,
    /// Learning seed.
    pub seed: u64,
    /// Training episodes completed.
    pub episode: usize,
    /// Greedy sampled minimum distance per pursuer.
    pub min_distance: Vec<f64>,
    /// Greedy exact closest approach per pursuer.
    pub min_distance_exact: Vec<f64>,
}

/// Every reading of eq. (25): local-term sign x bonus form x timing of the global
/// terms, with the paper's coefficients.
pub fn eq25_readings() -> Vec<PaperRewardParams> {
    let mut out = Vec::new();
    for local in [LocalTerm::Corrected, LocalTerm::Printed] {
        for bonus in [BonusTerm::Exponential, BonusTerm::Printed] {
            for global in [GlobalTiming::EveryStep, GlobalTiming::EpisodeEnd] {
                out.push(PaperRewardParams {
                    local,
                    bonus,
                    global,
                    ..PaperRewardParams::default()
                });
            }
        }
    }
    out
}

/// Short name of a reading.
pub fn reading_name(p: &PaperRewardParams) -> String {
    let local = match p.local {
        LocalTerm::Corrected => "corrected",
        LocalTerm::Printed => "printed",
    };
    let bonus = match p.bonus {
        BonusTerm::Exponential => "exp-bonus",
        BonusTerm::Printed => "linear-bonus",
    };
    let timing = match p.global {
        GlobalTiming::EveryStep => "every-step",
        GlobalTiming::EpisodeEnd => "episode-end",
    };
    format!("{local}/{bonus}/{timing}")
}

/// Runs the study: `checkpoints` are the episode counts at which the greedy policy is
/// evaluated (the largest is the training length). Writes `eq25_study.csv` and
/// `eq25_study.md` into `out`.
///
/// # Errors
/// A failing run or an unwritable output.
pub fn eq25_study(
    out: &Path,
    checkpoints: &[usize],
    seeds: usize,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<StudyRow>, Error> {
    std::fs::create_dir_all(out).map_err(|source| Error::Io {
        path: out.to_owned(),
        source,
    })?;
    let episodes = checkpoints.iter().copied().max().unwrap_or(0);
    let step = checkpoints.iter().copied().fold(episodes, gcd).max(1);
    let scenario = Scenario::case2();
    let methods = [
        Method::SkFacl,
        Method::Facl(FaclBase::LineOfSight),
        Method::Facl(FaclBase::Absolute),
    ];
    let mut work = Vec::new();
    for reading in eq25_readings() {
        for method in methods {
            for seed in 0..seeds as u64 {
                work.push((reading, method, seed));
            }
        }
    }
    let mut rows = Vec::new();
    // Knowledge control does not learn: one row per checkpoint is the same number.
    let mut game = PursuitGame::new(scenario.clone()).map_err(|e| Error::Experiment {
        id: "eq25-kc".into(),
        source: Box::new(e.into()),
    })?;
    let mut kc = LearningConfig::paper()
        .build(Method::KnowledgeControl, apollonius(), 2, 0)
        .map_err(|source| Error::Experiment {
            id: "eq25-kc".into(),
            source: Box::new(source),
        })?;
    let m = evaluate(&mut kc, &mut game, 0, Mode::Greedy).map_err(|source| Error::Experiment {
        id: "eq25-kc".into(),
        source: Box::new(source),
    })?;
    rows.push(StudyRow {
        reading: "-".into(),
        method: Method::KnowledgeControl.name(),
        seed: 0,
        episode: 0,
        min_distance: m.pursuers.iter().map(|p| p.min_distance).collect(),
        min_distance_exact: m.pursuers.iter().map(|p| p.min_distance_exact).collect(),
    });
    let results = work
        .par_iter()
        .map(|&(reading, method, seed)| -> Result<Vec<StudyRow>, Error> {
            let id = format!("eq25-{}-{}-s{seed}", reading_name(&reading), method.name());
            let wrap = |source: sk_facl::Error| Error::Experiment {
                id: id.clone(),
                source: Box::new(source),
            };
            let mut config = LearningConfig::paper();
            config.reward = RewardParams::Paper(reading);
            let mut game = PursuitGame::new(scenario.clone()).map_err(|e| wrap(e.into()))?;
            let mut agent = config.build(method, apollonius(), 2, seed).map_err(wrap)?;
            let train_config = TrainConfig {
                episodes,
                env_seed: seed,
                eval_every: Some(step),
                eval_seed: 0,
            };
            let report = train(&mut agent, &mut game, &train_config, |_| {}).map_err(wrap)?;
            progress(episodes as u64);
            Ok(report
                .evaluations
                .iter()
                .filter(|e| checkpoints.contains(&e.episode))
                .map(|e| StudyRow {
                    reading: reading_name(&reading),
                    method: method.name(),
                    seed,
                    episode: e.episode,
                    min_distance: e.metrics.pursuers.iter().map(|p| p.min_distance).collect(),
                    min_distance_exact: e
                        .metrics
                        .pursuers
                        .iter()
                        .map(|p| p.min_distance_exact)
                        .collect(),
                })
                .collect())
        })
        .collect::<Result<Vec<_>, _>>()?;
    rows.extend(results.into_iter().flatten());

    let mut csv =
        String::from("reading,method,seed,episode,p0_min,p0_min_exact,p1_min,p1_min_exact\n");
    for r in &rows {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            r.reading,
            r.method,
            r.seed,
            r.episode,
            r.min_distance[0],
            r.min_distance_exact[0],
            r.min_distance.get(1).copied().unwrap_or(f64::NAN),
            r.min_distance_exact.get(1).copied().unwrap_or(f64::NAN)
        );
    }
    let mut md = String::from(
        "# Eq. (25) readings, paper hyperparameters, Case 2 (Delta v = 30 % actuation)\n\nGreedy minimum distance, sampled (exact), mean over seeds; per-seed values in eq25_study.csv.\n\n",
    );
    let _ = write!(md, "| reading | method |");
    for c in checkpoints {
        let _ = write!(md, " P0 @ {c} | P1 @ {c} |");
    }
    md.push('\n');
    md.push_str("|---|---|");
    for _ in checkpoints {
        md.push_str("---:|---:|");
    }
    md.push('\n');
    if let Some(kc) = rows.first() {
        let _ = write!(md, "| - | kc |");
        for _ in checkpoints {
            let _ = write!(
                md,
                " {:.1} ({:.1}) | {:.1} ({:.1}) |",
                kc.min_distance[0],
                kc.min_distance_exact[0],
                kc.min_distance[1],
                kc.min_distance_exact[1]
            );
        }
        md.push('\n');
    }
    for reading in eq25_readings() {
        let name = reading_name(&reading);
        for method in methods {
            let _ = write!(md, "| {name} | {} |", method.name());
            for &c in checkpoints {
                let chosen: Vec<&StudyRow> = rows
                    .iter()
                    .filter(|r| r.reading == name && r.method == method.name() && r.episode == c)
                    .collect();
                let n = chosen.len().max(1) as f64;
                for p in 0..2 {
                    let s: f64 = chosen.iter().map(|r| r.min_distance[p]).sum::<f64>() / n;
                    let x: f64 = chosen.iter().map(|r| r.min_distance_exact[p]).sum::<f64>() / n;
                    let _ = write!(md, " {s:.1} ({x:.1}) |");
                }
            }
            md.push('\n');
        }
    }
    for (name, bytes) in [
        ("eq25_study.csv", csv.as_bytes()),
        ("eq25_study.md", md.as_bytes()),
    ] {
        let path = out.join(name);
        write_atomic(&path, bytes).map_err(|source| Error::Io { path, source })?;
    }
    Ok(rows)
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 { a } else { gcd(b, a % b) }
}
