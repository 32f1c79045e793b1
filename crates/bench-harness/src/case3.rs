//! Case 3 of the reproduction (section 5.3) under both readings of "the evader
//! suddenly turns": the reactive smart evader ([`Scenario::case3`]) and an evader
//! that turns twice at fixed times ([`two_turns`]). Knowledge control, SK-FACL
//! (with and without the guard) and pure FACL with both bases, each trained on the
//! scenario itself as in the paper, with trajectories and figures.

use crate::Error;
use crate::atomic::write_atomic;
use crate::plot::{AgentTrack, Figure, StageOptions, render, trajectory_stages_with};
use crate::reproduce::trajectory_csv;
use crate::turning::two_turns;
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    Agent, FaclBase, GuardParams, LearningConfig, Method, Mode, TrainConfig, apollonius,
    evaluate_with_trajectory, train, train_guarded,
};
use skfacl_pursuit_game::{EpisodeMetrics, PursuitGame, Scenario, Trajectory};
use std::fmt::Write as _;
use std::path::Path;

/// The two readings: tag, description, scenario.
pub fn readings() -> [(&'static str, &'static str, Scenario); 2] {
    [
        ("smart", "smart evader", Scenario::case3()),
        ("scripted", "two scripted turns", two_turns()),
    ]
}

/// The learning methods of Case 3, each with the project default.
const METHODS: [(&str, Method); 3] = [
    ("sk-facl", Method::SkFacl),
    ("facl-los", Method::Facl(FaclBase::LineOfSight)),
    ("facl-abs", Method::Facl(FaclBase::Absolute)),
];

/// Training episodes of [`reproduce_case3`] (for a progress bar).
pub fn total_episodes(episodes: usize, seeds: usize) -> u64 {
    (readings().len() * METHODS.len() * seeds * episodes) as u64
}

/// One policy's greedy result in one reading.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case3Run {
    /// `smart` or `scripted`.
    pub reading: &'static str,
    /// `kc`, `sk-facl` (guarded, the default), `sk-facl-unguarded`, `facl-los`,
    /// `facl-abs`.
    pub policy: &'static str,
    /// Learning seed.
    pub seed: u64,
    /// `(sampled, exact)` miss per pursuer.
    pub misses: Vec<(f64, f64)>,
    /// Start times of the evader's turns (s).
    pub turn_times: Vec<f64>,
    /// SK-FACL: per pursuer, the training episode of the deployed policy (0: the
    /// guide).
    pub deployed_from: Option<Vec<usize>>,
    /// The trajectory (seed 0 only).
    #[serde(skip)]
    pub trajectory: Option<Trajectory>,
}

fn run(
    reading: &'static str,
    policy: &'static str,
    seed: u64,
    metrics: &EpisodeMetrics,
    trajectory: Trajectory,
    deployed_from: Option<Vec<usize>>,
) -> Case3Run {
    Case3Run {
        reading,
        policy,
        seed,
        misses: metrics
            .pursuers
            .iter()
            .map(|p| (p.min_distance, p.min_distance_exact))
            .collect(),
        turn_times: trajectory
            .evader_turn_times()
            .into_iter()
            .filter(|&t| t > 0.0)
            .collect(),
        deployed_from,
        trajectory: (seed == 0).then_some(trajectory),
    }
}

fn one_reading(
    reading: usize,
    method: Option<usize>,
    seed: u64,
    episodes: usize,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<Case3Run>, Error> {
    let (tag, _, scenario) = readings()[reading].clone();
    let name = method.map_or("kc", |m| METHODS[m].0);
    let id = format!("case3-{tag}-{name}-s{seed}");
    let wrap = |source: sk_facl::Error| Error::Experiment {
        id: id.clone(),
        source: Box::new(source),
    };
    let mut game = PursuitGame::new(scenario.clone()).map_err(|e| wrap(e.into()))?;
    let n = scenario.pursuers.len();
    let Some(m) = method else {
        let mut kc = LearningConfig::paper()
            .build(Method::KnowledgeControl, apollonius(), n, 0)
            .map_err(wrap)?;
        let (metrics, t) =
            evaluate_with_trajectory(&mut kc, &mut game, 0, Mode::Greedy).map_err(wrap)?;
        return Ok(vec![run(tag, "kc", 0, &metrics, t, None)]);
    };
    let (policy, method) = METHODS[m];
    let mut agent: Agent = LearningConfig::project_default()
        .build(method, apollonius(), n, seed)
        .map_err(wrap)?;
    let config = TrainConfig {
        episodes,
        env_seed: seed,
        ..TrainConfig::default()
    };
    if method != Method::SkFacl {
        train(&mut agent, &mut game, &config, |_| {}).map_err(wrap)?;
        progress(episodes as u64);
        let (metrics, t) =
            evaluate_with_trajectory(&mut agent, &mut game, 0, Mode::Greedy).map_err(wrap)?;
        return Ok(vec![run(tag, policy, seed, &metrics, t, None)]);
    }
    let (_, guard) = train_guarded(
        &mut agent,
        &mut game,
        &config,
        &GuardParams::default(),
        |_| {},
    )
    .map_err(wrap)?;
    progress(episodes as u64);
    let (metrics, t) =
        evaluate_with_trajectory(&mut agent, &mut game, 0, Mode::Greedy).map_err(wrap)?;
    let guarded = run(
        tag,
        "sk-facl",
        seed,
        &metrics,
        t,
        Some(guard.deployed_from.clone()),
    );
    for (i, learner) in guard.trained.iter().enumerate() {
        if let Some(slot) = agent.learner_mut(i) {
            slot.clone_from(learner);
        }
    }
    let (metrics, t) =
        evaluate_with_trajectory(&mut agent, &mut game, 0, Mode::Greedy).map_err(wrap)?;
    Ok(vec![
        guarded,
        run(tag, "sk-facl-unguarded", seed, &metrics, t, None),
    ])
}

const POLICIES: [(&str, &str); 5] = [
    ("kc", "knowledge control"),
    ("sk-facl", "SK-FACL (guarded: the default)"),
    ("sk-facl-unguarded", "SK-FACL, unguarded"),
    ("facl-los", "FACL, line-of-sight base"),
    ("facl-abs", "FACL, absolute base"),
];

/// The figure's panels: these policies, seed 0.
const FIGURE_POLICIES: [&str; 4] = ["kc", "sk-facl", "sk-facl-unguarded", "facl-los"];

/// Seconds shown in the figures: both turns and every pass of both readings.
const FIGURE_SECONDS: f64 = 100.0;

fn tracks(t: &Trajectory) -> Vec<AgentTrack> {
    let events: Vec<(usize, String)> = t
        .evader_turn_times()
        .iter()
        .filter(|&&time| time > 0.0)
        .enumerate()
        .filter_map(|(k, &time)| {
            t.times
                .iter()
                .position(|&s| s >= time)
                .map(|step| (step, format!("turn {}", k + 1)))
        })
        .collect();
    let mut evader = AgentTrack::new(
        "E0",
        t.evader
            .iter()
            .map(|p| (p.position.x, p.position.y))
            .collect(),
        true,
    );
    evader.events = events;
    let mut out = vec![evader];
    for (i, poses) in t.pursuers.iter().enumerate() {
        out.push(AgentTrack::new(
            format!("P{i}"),
            poses.iter().map(|p| (p.position.x, p.position.y)).collect(),
            false,
        ));
    }
    out
}

/// Runs Case 3 (both readings; knowledge control once, every learning method for
/// `seeds` seeds of `episodes` episodes, in parallel and deterministically) and
/// writes `case3.md`, `case3.json`, `trajectories/case3-*.csv` and
/// `figures/fig16_case3_{smart,scripted}_methods.{svg,png}` under `out`. Returns
/// the files written, relative to `out`.
///
/// # Errors
/// A failing run or an unwritable output.
pub fn reproduce_case3(
    out: &Path,
    episodes: usize,
    seeds: usize,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<String>, Error> {
    let mut tasks: Vec<(usize, Option<usize>, u64)> = Vec::new();
    for reading in 0..readings().len() {
        tasks.push((reading, None, 0));
        for seed in 0..seeds as u64 {
            for m in 0..METHODS.len() {
                tasks.push((reading, Some(m), seed));
            }
        }
    }
    let runs: Vec<Case3Run> = tasks
        .par_iter()
        .map(|&(reading, method, seed)| one_reading(reading, method, seed, episodes, progress))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .flatten()
        .collect();
    let mut files = Vec::new();
    let write = |name: &str, bytes: &[u8]| -> Result<(), Error> {
        let path = out.join(name);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|source| Error::Io {
                path: dir.to_owned(),
                source,
            })?;
        }
        write_atomic(&path, bytes).map_err(|source| Error::Io { path, source })
    };
    for r in runs.iter().filter(|r| r.trajectory.is_some()) {
        if let Some(t) = &r.trajectory {
            let name = format!("trajectories/case3-{}-{}-s0.csv", r.reading, r.policy);
            write(&name, trajectory_csv(t).as_bytes())?;
            files.push(name);
        }
    }
    let dir = out.join("figures");
    std::fs::create_dir_all(&dir).map_err(|source| Error::Io {
        path: dir.clone(),
        source,
    })?;
    for (tag, label, scenario) in readings() {
        let mut panels = Vec::new();
        for policy in FIGURE_POLICIES {
            let Some(t) = runs
                .iter()
                .find(|r| r.reading == tag && r.policy == policy && r.seed == 0)
                .and_then(|r| r.trajectory.as_ref())
            else {
                continue;
            };
            let end = ((FIGURE_SECONDS / scenario.dt) as usize).min(t.len().saturating_sub(1));
            let options = StageOptions {
                dt: scenario.dt,
                ..StageOptions::default()
            };
            let figure = trajectory_stages_with("", &tracks(t), &[end], &options);
            let title = POLICIES
                .iter()
                .find(|(key, _)| *key == policy)
                .map_or(policy, |(_, l)| l);
            for mut panel in figure.panels {
                panel.title = format!("{title}, t = 0-{FIGURE_SECONDS} s");
                panels.push(panel);
            }
        }
        let figure = Figure::new(
            format!("Fig. 16: Case 3, {label}, dv = 30 % (seed 0)"),
            panels,
            2,
            StageOptions::default().panel_size,
        );
        let stem = format!("fig16_case3_{tag}_methods");
        render(&figure, &dir.join(&stem))?;
        files.push(format!("figures/{stem}.svg"));
        files.push(format!("figures/{stem}.png"));
    }
    write(
        "case3.md",
        case3_markdown(&runs, episodes, seeds).as_bytes(),
    )?;
    write(
        "case3.json",
        &serde_json::to_vec_pretty(&runs).map_err(Error::Json)?,
    )?;
    files.push("case3.md".into());
    files.push("case3.json".into());
    Ok(files)
}

fn case3_markdown(runs: &[Case3Run], episodes: usize, seeds: usize) -> String {
    let mut s = String::from("# Case 3: the evader turns (Delta v = 30 % actuation)\n\n");
    let _ = writeln!(
        s,
        "Each learning method trained {episodes} episodes on the scenario itself with the project default, {seeds} seeds; greedy sampled misses (exact in parentheses), mean over seeds and range. `guarded`: the guard's choice (the default of training); `unguarded`: the policy as trained.\n"
    );
    for (tag, label, _) in readings() {
        let _ = writeln!(s, "## {label}\n");
        let _ = writeln!(
            s,
            "| policy | P0 | P1 | P0 range | P1 range | turns at (s, seed 0) |\n|---|---|---|---|---|---|"
        );
        for (key, name) in POLICIES {
            let chosen: Vec<&Case3Run> = runs
                .iter()
                .filter(|r| r.reading == tag && r.policy == key)
                .collect();
            let Some(first) = chosen.iter().find(|r| r.seed == 0) else {
                continue;
            };
            let stat = |i: usize, exact: bool| {
                let v: Vec<f64> = chosen
                    .iter()
                    .map(|r| if exact { r.misses[i].1 } else { r.misses[i].0 })
                    .collect();
                let mean = v.iter().sum::<f64>() / v.len() as f64;
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                (mean, lo, hi)
            };
            let cell = |i: usize| {
                let (m, _, _) = stat(i, false);
                let (x, _, _) = stat(i, true);
                format!("{m:.1} ({x:.1})")
            };
            let span = |i: usize| {
                let (_, lo, hi) = stat(i, false);
                if chosen.len() > 1 {
                    format!("{lo:.1}–{hi:.1}")
                } else {
                    String::from("—")
                }
            };
            let turns: Vec<String> = first.turn_times.iter().map(|t| format!("{t:.0}")).collect();
            let _ = writeln!(
                s,
                "| {name} | {} | {} | {} | {} | {} |",
                cell(0),
                cell(1),
                span(0),
                span(1),
                turns.join(", ")
            );
        }
        let deployed: Vec<String> = runs
            .iter()
            .filter(|r| r.reading == tag && r.policy == "sk-facl")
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
