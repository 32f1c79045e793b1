//! The diagnosis (`skfacl turning --diagnose`): why learning can end worse than
//! its guide when the evader turns, the ZEM return decomposed along the greedy
//! episodes.

use super::{kc_agent, mean, new_game, range, with_learners, wrap};
use crate::Error;
use crate::common::configs::undiscounted_accumulating;
use crate::common::markdown::{fmt_list, section};
use crate::common::output::write_report;
use crate::common::scenarios::two_turns;
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    GuardParams, LearningConfig, Method, MissMeasure, Mode, Reward, RewardParams, TrainConfig,
    ZemShaping, apollonius, evaluate, evaluate_with_trajectory, train_guarded, zero_effort_miss,
};
use skfacl_pursuit_game::{AgentState, Observation, PursuerObservation, Scenario, Trajectory};
use std::fmt::Write as _;
use std::path::Path;

/// Sizes of the diagnosis (`skfacl turning --diagnose`).
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnoseOptions {
    /// Training episodes per run.
    pub episodes: usize,
    /// Learning seeds per scenario and configuration.
    pub seeds: usize,
}

impl DiagnoseOptions {
    /// 50,000 episodes, 3 seeds.
    pub fn full() -> Self {
        Self {
            episodes: 50_000,
            seeds: 3,
        }
    }
}

/// The configurations the diagnosis trains: the project default's learning
/// parameters with each objective.
pub fn diagnosis_configs() -> Vec<(&'static str, LearningConfig)> {
    let base = LearningConfig::project_default();
    let with = |reward: RewardParams| LearningConfig { reward, ..base };
    let mut traced = with(RewardParams::MissPotential {
        scale: 0.05,
        miss: MissMeasure::Exact,
    });
    undiscounted_accumulating(&mut traced, 0.9);
    vec![
        (
            "ZEM shaping",
            with(RewardParams::ZemShaping {
                scale: 0.05,
                stop_at_pass: false,
            }),
        ),
        (
            "ZEM shaping until the pass",
            with(RewardParams::ZemShaping {
                scale: 0.05,
                stop_at_pass: true,
            }),
        ),
        (
            "miss potential",
            with(RewardParams::MissPotential {
                scale: 0.05,
                miss: MissMeasure::Exact,
            }),
        ),
        ("miss potential, gamma 1, lambda 0.9", traced),
    ]
}

/// The two readings of Case 3 the diagnosis uses.
fn diagnosis_scenarios() -> [(&'static str, Scenario); 2] {
    [
        ("Case 3, smart evader", Scenario::case3()),
        ("Case 3, two scripted turns", two_turns()),
    ]
}

/// One training run of the diagnosis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiagnosisRun {
    /// Scenario.
    pub scenario: &'static str,
    /// Configuration (see [`diagnosis_configs`]).
    pub config: &'static str,
    /// Learning seed.
    pub seed: u64,
    /// Greedy `(sampled, exact)` miss per pursuer of the trained policy.
    pub trained: Vec<(f64, f64)>,
    /// The same with the guard's choice deployed.
    pub guarded: Vec<(f64, f64)>,
    /// Per pursuer, the training episode of the guard's choice (0: the guide).
    pub deployed_from: Vec<usize>,
}

/// Where one pursuer's reward went in one greedy episode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decomposition {
    /// Scenario.
    pub scenario: &'static str,
    /// `knowledge control` or the configuration trained (seed 0).
    pub method: &'static str,
    /// Pursuer.
    pub pursuer: usize,
    /// Sampled miss.
    pub miss: f64,
    /// What the pursuer saw at the evader's turns (its fields stand in place in
    /// JSON).
    #[serde(flatten)]
    pub turns: AtTurns,
    /// Where the ZEM-shaping return went (its fields stand in place in JSON).
    #[serde(flatten)]
    pub split: ReturnSplit,
    /// The distance at the horizon (`ZEM_T` once the evader runs away).
    pub final_distance: f64,
}

/// The evader's turns as one pursuer saw them in a [`Decomposition`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AtTurns {
    /// Start times of the evader's turns (s).
    pub turn_times: Vec<f64>,
    /// The pursuer's distance to the evader at each turn.
    pub distance_at_turns: Vec<f64>,
    /// Its zero-effort miss just before the first turn (the miss it was heading
    /// for had the evader not turned).
    pub zem_before_first_turn: Option<f64>,
}

/// A pursuer's ZEM-shaping return split by when it was earned: the three parts
/// add up to the return (up to rounding).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReturnSplit {
    /// ZEM-shaping reward (scale 0.05) of the two steps at each turn (the jump of
    /// the prediction and the re-aim), summed over the turns.
    pub reward_at_turns: f64,
    /// ZEM-shaping reward of the other steps up to the closest approach.
    pub reward_before_pass: f64,
    /// ZEM-shaping reward of the other steps after the closest approach.
    pub reward_after_pass: f64,
    /// The ZEM-shaping return, `0.05 (ZEM_1 - ZEM_T)`.
    pub zem_return: f64,
}

impl ReturnSplit {
    /// Splits `rewards` (`rewards[k]`: the step that ends at instant `k`;
    /// `rewards[0]` unused) into the steps `turn_steps` and the other steps up to
    /// and after the instant `pass`.
    fn of(rewards: &[f64], turn_steps: &[usize], pass: usize) -> Self {
        let (mut at_turns, mut before, mut after) = (0.0, 0.0, 0.0);
        for (k, &r) in rewards.iter().enumerate().skip(1) {
            if turn_steps.contains(&k) {
                at_turns += r;
            } else if k <= pass {
                before += r;
            } else {
                after += r;
            }
        }
        Self {
            reward_at_turns: at_turns,
            reward_before_pass: before,
            reward_after_pass: after,
            zem_return: rewards.iter().sum(),
        }
    }
}

/// Everything the diagnosis measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    /// Training episodes per run.
    pub episodes: usize,
    /// Knowledge control's `(sampled, exact)` misses per scenario.
    pub kc: Vec<(&'static str, Vec<(f64, f64)>)>,
    /// Every training run.
    pub runs: Vec<DiagnosisRun>,
    /// Reward decompositions: knowledge control and seed 0 of the first and third
    /// configuration, per scenario and pursuer.
    pub decompositions: Vec<Decomposition>,
}

/// The observations a trajectory passed through (speeds left at 0: the rewards
/// read positions and distances only).
pub(super) fn observations(t: &Trajectory, dt: f64) -> Vec<Observation> {
    (0..t.len())
        .map(|k| {
            let evader = t.evader[k];
            Observation {
                step: k,
                time: t.times[k],
                dt,
                evader: AgentState {
                    position: evader.position,
                    heading: evader.heading,
                    speed: 0.0,
                },
                pursuers: t
                    .pursuers
                    .iter()
                    .map(|track| PursuerObservation {
                        position: track[k].position,
                        heading: track[k].heading,
                        true_speed: 0.0,
                        believed_speed: 0.0,
                        believed_evader_speed: 0.0,
                        distance: (track[k].position - evader.position).norm(),
                    })
                    .collect(),
                goal: None,
                evader_controlled: false,
                goal_reached: false,
            }
        })
        .collect()
}

pub(super) fn decompose(
    scenario: &'static str,
    method: &'static str,
    t: &Trajectory,
    dt: f64,
    pursuer: usize,
) -> Decomposition {
    let obs = observations(t, dt);
    let last = obs.len() - 1;
    let mut zem = ZemShaping::new(0.05);
    zem.start_episode(&obs[0], pursuer);
    // rewards[k]: the step that ends at instant k (rewards[0] unused).
    let mut rewards = vec![0.0; obs.len()];
    for k in 1..=last {
        rewards[k] = zem.reward(&obs[k], pursuer, k == last);
    }
    let distance = |k: usize| obs[k].pursuers[pursuer].distance;
    let pass = (0..=last).fold(0, |best, k| {
        if distance(k) < distance(best) {
            k
        } else {
            best
        }
    });
    let turn_times: Vec<f64> = t
        .evader_turn_times()
        .into_iter()
        .filter(|&time| time > 0.0)
        .collect();
    let instant = |time: f64| ((time / dt).round() as usize).min(last);
    let turn_steps: Vec<usize> = turn_times
        .iter()
        .flat_map(|&time| [instant(time) + 1, instant(time) + 2])
        .filter(|&k| k <= last)
        .collect();
    let zem_before_first_turn = turn_times.first().and_then(|&time| {
        let k = instant(time);
        (k >= 1).then(|| {
            let (now, then) = (&obs[k], &obs[k - 1]);
            let vp = now.pursuers[pursuer].position - then.pursuers[pursuer].position;
            let ve = now.evader.position - then.evader.position;
            zero_effort_miss(
                now.pursuers[pursuer].position - now.evader.position,
                (vp - ve) / dt,
            )
        })
    });
    Decomposition {
        scenario,
        method,
        pursuer,
        miss: (0..=last).map(distance).fold(f64::INFINITY, f64::min),
        turns: AtTurns {
            distance_at_turns: turn_times
                .iter()
                .map(|&time| distance(instant(time)))
                .collect(),
            turn_times,
            zem_before_first_turn,
        },
        split: ReturnSplit::of(&rewards, &turn_steps, pass),
        final_distance: distance(last),
    }
}

fn pairs(m: &skfacl_pursuit_game::EpisodeMetrics) -> Vec<(f64, f64)> {
    m.pursuers
        .iter()
        .map(|p| (p.min_distance, p.min_distance_exact))
        .collect()
}

/// Runs the diagnosis and writes `turning_diagnosis.md` and `.json` into `out`.
///
/// # Errors
/// A failing run or an unwritable output.
pub fn diagnose(
    out: &Path,
    options: &DiagnoseOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Diagnosis, Error> {
    let scenarios = diagnosis_scenarios();
    let configs = diagnosis_configs();
    let mut kc = Vec::new();
    let mut decompositions = Vec::new();
    for (name, scenario) in &scenarios {
        let id = format!("turning-diagnose-{name}-kc");
        let mut game = new_game(scenario, &id)?;
        let mut agent = kc_agent(scenario.pursuers.len(), &id)?;
        let (m, t) =
            evaluate_with_trajectory(&mut agent, &mut game, 0, Mode::Greedy).map_err(wrap(&id))?;
        kc.push((*name, pairs(&m)));
        for i in 0..scenario.pursuers.len() {
            decompositions.push(decompose(name, "knowledge control", &t, scenario.dt, i));
        }
    }
    let tasks: Vec<(usize, usize, u64)> = (0..scenarios.len())
        .flat_map(|s| {
            (0..configs.len()).flat_map(move |c| (0..options.seeds as u64).map(move |k| (s, c, k)))
        })
        .collect();
    type Trained = (DiagnosisRun, Option<Vec<Decomposition>>);
    let trained = tasks
        .par_iter()
        .map(|&(s, c, seed)| -> Result<Trained, Error> {
            let (name, scenario) = &scenarios[s];
            let (label, config) = configs[c];
            let id = format!("turning-diagnose-{name}-{label}-s{seed}");
            let mut game = new_game(scenario, &id)?;
            let mut agent = config
                .build(Method::SkFacl, apollonius(), scenario.pursuers.len(), seed)
                .map_err(wrap(&id))?;
            let train_config = TrainConfig {
                episodes: options.episodes,
                env_seed: seed,
                ..TrainConfig::default()
            };
            let (_, guard) = train_guarded(
                &mut agent,
                &mut game,
                &train_config,
                &GuardParams::default(),
                |_| {},
            )
            .map_err(wrap(&id))?;
            progress(options.episodes as u64);
            let mut raw = with_learners(&agent, &guard.trained);
            let (m, t) = evaluate_with_trajectory(&mut raw, &mut game, 0, Mode::Greedy)
                .map_err(wrap(&id))?;
            let guarded = evaluate(&mut agent, &mut game, 0, Mode::Greedy).map_err(wrap(&id))?;
            let parts = (seed == 0 && (c == 0 || c == 2)).then(|| {
                (0..scenario.pursuers.len())
                    .map(|i| decompose(name, label, &t, scenario.dt, i))
                    .collect()
            });
            Ok((
                DiagnosisRun {
                    scenario: name,
                    config: label,
                    seed,
                    trained: pairs(&m),
                    guarded: pairs(&guarded),
                    deployed_from: guard.deployed_from,
                },
                parts,
            ))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut runs = Vec::new();
    for (run, parts) in trained {
        runs.push(run);
        decompositions.extend(parts.into_iter().flatten());
    }
    // Knowledge control first, then the configurations, per scenario and pursuer.
    decompositions.sort_by_key(|d| {
        (
            scenarios.iter().position(|(n, _)| *n == d.scenario),
            d.pursuer,
        )
    });
    let diagnosis = Diagnosis {
        episodes: options.episodes,
        kc,
        runs,
        decompositions,
    };
    let md = diagnosis_markdown(&diagnosis, options);
    write_report(out, "turning_diagnosis", &[("md", &md)], &diagnosis)?;
    Ok(diagnosis)
}

fn diagnosis_markdown(d: &Diagnosis, o: &DiagnoseOptions) -> String {
    let mut s = String::from("# Turning evaders: diagnosis (Delta v = 30 % actuation)\n\n");
    let _ = writeln!(
        s,
        "SK-FACL trained {} episodes on each scenario ({} seeds), greedy sampled (exact) misses; `guarded` deploys the guard's choice (default guard: {} validation episodes every {}).\n",
        o.episodes,
        o.seeds,
        GuardParams::default().episodes,
        GuardParams::default().every
    );
    let _ = writeln!(s, "## Misses\n");
    let _ = writeln!(
        s,
        "| scenario | configuration | P0 trained (mean, range) | P1 trained (mean, range) | P0 guarded | P1 guarded | seeds worse than KC, trained (P0 / P1) |\n|---|---|---|---|---|---|---|"
    );
    for (scenario, kc) in &d.kc {
        let _ = writeln!(
            s,
            "| {scenario} | knowledge control | {:.1} ({:.1}) | {:.1} ({:.1}) | | | |",
            kc[0].0, kc[0].1, kc[1].0, kc[1].1
        );
        let mut labels: Vec<&str> = Vec::new();
        for r in d.runs.iter().filter(|r| r.scenario == *scenario) {
            if !labels.contains(&r.config) {
                labels.push(r.config);
            }
        }
        for label in labels {
            let runs: Vec<&DiagnosisRun> = d
                .runs
                .iter()
                .filter(|r| r.scenario == *scenario && r.config == label)
                .collect();
            let cell = |pick: &dyn Fn(&DiagnosisRun) -> f64| {
                let v: Vec<f64> = runs.iter().map(|r| pick(r)).collect();
                let (lo, hi) = range(&v);
                format!("{:.1} ({:.1}–{:.1})", mean(&v), lo, hi)
            };
            let worse = |i: usize| runs.iter().filter(|r| r.trained[i].0 > kc[i].0).count();
            let _ = writeln!(
                s,
                "| {scenario} | {label} | {} | {} | {} | {} | {} / {} |",
                cell(&|r| r.trained[0].0),
                cell(&|r| r.trained[1].0),
                cell(&|r| r.guarded[0].0),
                cell(&|r| r.guarded[1].0),
                worse(0),
                worse(1)
            );
        }
    }
    section(
        &mut s,
        "Where the reward went (greedy episode, seed 0; ZEM-shaping reward at scale 0.05)",
        "| scenario | pursuer | method | miss | turns at (s) | distance at the turns | ZEM before turn 1 | reward at the turns | other reward before the pass | reward after the pass | ZEM return | distance at 200 s |\n|---|---:|---|---:|---|---|---:|---:|---:|---:|---:|---:|",
    );
    let list = |v: &[f64]| fmt_list(v, 0);
    for p in &d.decompositions {
        let _ = writeln!(
            s,
            "| {} | P{} | {} | {:.1} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} |",
            p.scenario,
            p.pursuer,
            p.method,
            p.miss,
            list(&p.turns.turn_times),
            list(&p.turns.distance_at_turns),
            p.turns
                .zem_before_first_turn
                .map_or(String::from("—"), |z| format!("{z:.1}")),
            p.split.reward_at_turns,
            p.split.reward_before_pass,
            p.split.reward_after_pass,
            p.split.zem_return,
            p.final_distance
        );
    }
    s
}

// ---------------------------------------------------------------------------------
// Tuning search over the behaviour distribution
