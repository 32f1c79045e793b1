//! The comparison of knowledge control, SK-FACL and pure FACL over held-out
//! turning evaders (`skfacl turning`).

use super::search::config_columns;
use super::{
    TEST_SEED, behaviour_kind, behaviours, kc_agent, mean, misses_on, new_game, range,
    with_learners, worst, wrap,
};
use crate::Error;
use crate::common::markdown::section;
use crate::common::output::write_report;
use crate::common::scenarios::two_turns;
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    Agent, FaclBase, GuardParams, LearningConfig, Method, Mode, TrainConfig, apollonius, evaluate,
    train_guarded,
};
use skfacl_pursuit_game::Scenario;
use std::fmt::Write as _;
use std::path::Path;

/// Sizes and configurations of the comparison (`skfacl turning`).
#[derive(Debug, Clone, PartialEq)]
pub struct TurningOptions {
    /// Training episodes per run.
    pub episodes: usize,
    /// Learning seeds per method.
    pub seeds: usize,
    /// Held-out behaviours.
    pub held_out: usize,
    /// Configuration of SK-FACL.
    pub sk_config: LearningConfig,
    /// Configuration of pure FACL with the line-of-sight base.
    pub facl_los_config: LearningConfig,
    /// Configuration of pure FACL with the absolute base.
    pub facl_abs_config: LearningConfig,
    /// The guard of SK-FACL's training.
    pub guard: GuardParams,
}

impl TurningOptions {
    /// 50,000 episodes, 5 seeds, 100 held-out behaviours, every method with the
    /// project default, the default guard.
    pub fn full() -> Self {
        let c = LearningConfig::project_default();
        Self {
            episodes: 50_000,
            seeds: 5,
            held_out: 100,
            sk_config: c,
            facl_los_config: c,
            facl_abs_config: c,
            guard: GuardParams::default(),
        }
    }
}

/// One pursuer's misses over the held-out behaviours.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HeldOutMisses {
    /// Mean sampled miss.
    pub mean: f64,
    /// Worst sampled miss.
    pub worst: f64,
    /// Mean exact miss.
    pub mean_exact: f64,
    /// Worst exact miss.
    pub worst_exact: f64,
    /// Behaviours on which it misses by more than knowledge control plus one unit
    /// (sampled).
    pub worse_than_kc: usize,
}

/// One policy's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolicyResult {
    /// `kc`, `sk-facl` (guarded: what training deploys by default),
    /// `sk-facl-unguarded` (the policy as trained), `facl-los`, `facl-abs`.
    pub policy: &'static str,
    /// Learning seed (0 for knowledge control).
    pub seed: u64,
    /// Per pursuer, over the held-out behaviours.
    pub held_out: Vec<HeldOutMisses>,
    /// Per behaviour kind (`straight`, `scripted`, `smart`).
    pub by_kind: Vec<KindMisses>,
    /// Greedy sampled misses per pursuer on Case 2, Case 3 (smart) and Case 3
    /// (two scripted turns).
    pub presets: Vec<(&'static str, Vec<f64>)>,
}

/// One policy's misses on the held-out behaviours of one kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KindMisses {
    /// `straight`, `scripted` or `smart`.
    pub kind: &'static str,
    /// Mean sampled miss per pursuer.
    pub mean: Vec<f64>,
    /// Per pursuer, behaviours on which it misses by more than knowledge control
    /// plus one unit.
    pub worse_than_kc: Vec<usize>,
}

/// What the guard did in one SK-FACL run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GuardSummary {
    /// The guarded policy (`sk-facl`, or `sk-facl-default` beside a tuned one).
    pub policy: &'static str,
    /// Learning seed.
    pub seed: u64,
    /// Per pursuer, the training episode of the deployed policy (0: the guide).
    pub deployed_from: Vec<usize>,
    /// Checks at which each pursuer's policy was rejected.
    pub rejected: Vec<usize>,
    /// Checks in all.
    pub checks: usize,
    /// Validation episodes run (the guard's cost).
    pub validation_episodes: usize,
}

/// The comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TurningReport {
    /// Training episodes per run.
    pub episodes: usize,
    /// Held-out behaviours.
    pub held_out: usize,
    /// How many held-out behaviours of each kind.
    pub kinds: Vec<(&'static str, usize)>,
    /// Every policy (knowledge control first).
    pub policies: Vec<PolicyResult>,
    /// The guard's decisions.
    pub guard: Vec<GuardSummary>,
}

pub(super) const KINDS: [&str; 3] = ["straight", "scripted", "smart"];

fn presets() -> [(&'static str, Scenario); 3] {
    [
        ("Case 2", Scenario::case2()),
        ("Case 3, smart evader", Scenario::case3()),
        ("Case 3, two scripted turns", two_turns()),
    ]
}

/// Evaluates one policy on the held-out behaviours and the presets; `kc` gives
/// knowledge control's sampled misses `[pursuer][episode]` (none for itself).
fn policy_result(
    policy: &'static str,
    seed: u64,
    agent: &mut Agent,
    seeds: &[u64],
    kc: Option<&[Vec<f64>]>,
    id: &str,
) -> Result<(PolicyResult, Vec<Vec<f64>>), Error> {
    let mut game = new_game(&behaviours(), id)?;
    let (sampled, exact) = misses_on(agent, &mut game, seeds).map_err(wrap(id))?;
    let kinds: Vec<&str> = seeds.iter().map(|&s| behaviour_kind(s)).collect();
    let held_out = sampled
        .iter()
        .zip(&exact)
        .enumerate()
        .map(|(i, (s, x))| HeldOutMisses {
            mean: mean(s),
            worst: worst(s),
            mean_exact: mean(x),
            worst_exact: worst(x),
            worse_than_kc: kc.map_or(0, |kc| {
                s.iter()
                    .zip(&kc[i])
                    .filter(|(a, b)| **a > **b + 1.0)
                    .count()
            }),
        })
        .collect();
    let worse = |i: usize, j: usize| kc.is_some_and(|kc| sampled[i][j] > kc[i][j] + 1.0);
    let by_kind = KINDS
        .iter()
        .map(|&kind| {
            let of_kind: Vec<usize> = (0..seeds.len()).filter(|&j| kinds[j] == kind).collect();
            KindMisses {
                kind,
                mean: (0..sampled.len())
                    .map(|i| mean(&of_kind.iter().map(|&j| sampled[i][j]).collect::<Vec<_>>()))
                    .collect(),
                worse_than_kc: (0..sampled.len())
                    .map(|i| of_kind.iter().filter(|&&j| worse(i, j)).count())
                    .collect(),
            }
        })
        .collect();
    let mut on_presets = Vec::new();
    for (name, scenario) in presets() {
        let mut game = new_game(&scenario, id)?;
        let m = evaluate(agent, &mut game, 0, Mode::Greedy).map_err(wrap(id))?;
        on_presets.push((name, m.pursuers.iter().map(|p| p.min_distance).collect()));
    }
    Ok((
        PolicyResult {
            policy,
            seed,
            held_out,
            by_kind,
            presets: on_presets,
        },
        sampled,
    ))
}

/// Runs the comparison and writes `turning.md` and `turning.json` into `out`.
///
/// # Errors
/// A failing run or an unwritable output.
pub fn turning(
    out: &Path,
    options: &TurningOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<TurningReport, Error> {
    options
        .guard
        .check()
        .map_err(|e| wrap("turning-guard")(e))?;
    let seeds: Vec<u64> = (0..options.held_out as u64)
        .map(|k| TEST_SEED + k)
        .collect();
    let scenario = behaviours();
    let n = scenario.pursuers.len();
    let mut kc = kc_agent(n, "turning-kc")?;
    let (kc_result, kc_misses) = policy_result("kc", 0, &mut kc, &seeds, None, "turning-kc")?;
    let mut methods = vec![
        (
            "sk-facl",
            "sk-facl-unguarded",
            Method::SkFacl,
            options.sk_config,
        ),
        (
            "facl-los",
            "",
            Method::Facl(FaclBase::LineOfSight),
            options.facl_los_config,
        ),
        (
            "facl-abs",
            "",
            Method::Facl(FaclBase::Absolute),
            options.facl_abs_config,
        ),
    ];
    // A tuned SK-FACL is shown beside the default one.
    let default = LearningConfig::project_default();
    if options.sk_config != default {
        methods.push((
            "sk-facl-default",
            "sk-facl-default-unguarded",
            Method::SkFacl,
            default,
        ));
    }
    let tasks: Vec<(usize, u64)> = (0..options.seeds as u64)
        .flat_map(|seed| (0..methods.len()).map(move |m| (m, seed)))
        .collect();
    type Run = (Vec<PolicyResult>, Option<GuardSummary>);
    let runs = tasks
        .par_iter()
        .map(|&(m, seed)| -> Result<Run, Error> {
            let (name, unguarded_name, method, config) = methods[m];
            let id = format!("turning-{name}-s{seed}");
            let mut game = new_game(&scenario, &id)?;
            let mut agent = config
                .build(method, apollonius(), n, seed)
                .map_err(wrap(&id))?;
            let train_config = TrainConfig {
                episodes: options.episodes,
                env_seed: seed,
                ..TrainConfig::default()
            };
            let kc = Some(kc_misses.as_slice());
            if method != Method::SkFacl {
                sk_facl::train(&mut agent, &mut game, &train_config, |_| {}).map_err(wrap(&id))?;
                progress(options.episodes as u64);
                let (result, _) = policy_result(name, seed, &mut agent, &seeds, kc, &id)?;
                return Ok((vec![result], None));
            }
            let (_, guard) =
                train_guarded(&mut agent, &mut game, &train_config, &options.guard, |_| {})
                    .map_err(wrap(&id))?;
            progress(options.episodes as u64);
            let mut raw = with_learners(&agent, &guard.trained);
            let (guarded, _) = policy_result(name, seed, &mut agent, &seeds, kc, &id)?;
            let (unguarded, _) = policy_result(unguarded_name, seed, &mut raw, &seeds, kc, &id)?;
            let summary = GuardSummary {
                policy: name,
                seed,
                rejected: (0..n)
                    .map(|i| guard.checks.iter().filter(|c| !c.accepted[i]).count())
                    .collect(),
                checks: guard.checks.len(),
                deployed_from: guard.deployed_from,
                validation_episodes: guard.validation_episodes,
            };
            Ok((vec![guarded, unguarded], Some(summary)))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut policies = vec![kc_result];
    let mut guard = Vec::new();
    for (results, summary) in runs {
        policies.extend(results);
        guard.extend(summary);
    }
    let kinds = KINDS
        .iter()
        .map(|&kind| {
            (
                kind,
                seeds.iter().filter(|&&s| behaviour_kind(s) == kind).count(),
            )
        })
        .collect();
    let report = TurningReport {
        episodes: options.episodes,
        held_out: options.held_out,
        kinds,
        policies,
        guard,
    };
    write_report(
        out,
        "turning",
        &[("md", &turning_markdown(&report, options))],
        &report,
    )?;
    Ok(report)
}

const POLICIES: [(&str, &str); 7] = [
    ("kc", "knowledge control"),
    ("sk-facl", "SK-FACL, guarded"),
    ("sk-facl-unguarded", "SK-FACL, unguarded"),
    ("sk-facl-default", "SK-FACL, default configuration, guarded"),
    (
        "sk-facl-default-unguarded",
        "SK-FACL, default configuration, unguarded",
    ),
    ("facl-los", "FACL, line-of-sight base"),
    ("facl-abs", "FACL, absolute base"),
];

/// Each policy of [`POLICIES`] that `r` ran, in that order: its label and its runs
/// (one per seed).
fn policy_runs(r: &TurningReport) -> impl Iterator<Item = (&'static str, Vec<&PolicyResult>)> {
    POLICIES.into_iter().filter_map(|(key, label)| {
        let runs: Vec<&PolicyResult> = r.policies.iter().filter(|p| p.policy == key).collect();
        (!runs.is_empty()).then_some((label, runs))
    })
}

fn turning_markdown(r: &TurningReport, o: &TurningOptions) -> String {
    let mut s = String::from(
        "# Turning evaders: knowledge control, SK-FACL and pure FACL over held-out behaviours\n\n",
    );
    let kinds: Vec<String> = r.kinds.iter().map(|(k, c)| format!("{c} {k}")).collect();
    let _ = writeln!(
        s,
        "Trained {} episodes on Case 2's start (Delta v = 30 % actuation) with a random evader; tested greedily on {} held-out behaviours ({}), {} learning seeds. Sampled misses; exact in the JSON. `worse than KC`: behaviours on which a pursuer misses by more than knowledge control plus one unit, mean over seeds. Guard: {} validation episodes every {} training episodes.\n",
        r.episodes,
        r.held_out,
        kinds.join(", "),
        o.seeds,
        o.guard.episodes,
        o.guard.every
    );
    let _ = writeln!(
        s,
        "Configurations (critic rate, actor rate, gamma, sigma, lambda, reward, s2):\n"
    );
    let default = LearningConfig::project_default();
    let mut configs = vec![
        ("SK-FACL", o.sk_config),
        ("FACL, line-of-sight base", o.facl_los_config),
        ("FACL, absolute base", o.facl_abs_config),
    ];
    if o.sk_config != default {
        configs.insert(1, ("SK-FACL, default configuration", default));
    }
    for (label, config) in configs {
        let _ = writeln!(s, "- {label}: {}", config_columns(&config).join(", "));
    }
    section(
        &mut s,
        "Per pursuer (mean over seeds; range of the per-seed means)",
        "| policy | P0 mean | P0 worst | P1 mean | P1 worst | worse than KC (P0 / P1) |\n|---|---|---:|---|---:|---|",
    );
    for (label, runs) in policy_runs(r) {
        let cell = |i: usize| {
            let means: Vec<f64> = runs.iter().map(|p| p.held_out[i].mean).collect();
            let (lo, hi) = range(&means);
            if runs.len() > 1 {
                format!("{:.1} ({:.1}–{:.1})", mean(&means), lo, hi)
            } else {
                format!("{:.1}", mean(&means))
            }
        };
        let worst_of =
            |i: usize| mean(&runs.iter().map(|p| p.held_out[i].worst).collect::<Vec<_>>());
        let worse = |i: usize| {
            mean(
                &runs
                    .iter()
                    .map(|p| p.held_out[i].worse_than_kc as f64)
                    .collect::<Vec<_>>(),
            )
        };
        let _ = writeln!(
            s,
            "| {label} | {} | {:.1} | {} | {:.1} | {:.1} / {:.1} |",
            cell(0),
            worst_of(0),
            cell(1),
            worst_of(1),
            worse(0),
            worse(1)
        );
    }
    section(
        &mut s,
        "SK-FACL per seed, guarded (unguarded)",
        "| policy | seed | P0 mean | P0 worst | P1 mean | P1 worst | deployed from episode (P0 / P1) | checks rejected (P0 / P1) | validation episodes |\n|---|---:|---|---|---|---|---|---|---:|",
    );
    for g in &r.guard {
        let find = |key: &str| {
            r.policies
                .iter()
                .find(|p| p.policy == key && p.seed == g.seed)
        };
        let unguarded = format!("{}-unguarded", g.policy);
        let (Some(on), Some(off)) = (find(g.policy), find(&unguarded)) else {
            continue;
        };
        let label = POLICIES
            .iter()
            .find(|(key, _)| *key == g.policy)
            .map_or(g.policy, |(_, l)| l);
        let pair = |f: &dyn Fn(&HeldOutMisses) -> f64, i: usize| {
            format!("{:.1} ({:.1})", f(&on.held_out[i]), f(&off.held_out[i]))
        };
        let _ = writeln!(
            s,
            "| {label} | {} | {} | {} | {} | {} | {} / {} | {} / {} of {} | {} |",
            g.seed,
            pair(&|h| h.mean, 0),
            pair(&|h| h.worst, 0),
            pair(&|h| h.mean, 1),
            pair(&|h| h.worst, 1),
            g.deployed_from[0],
            g.deployed_from[1],
            g.rejected[0],
            g.rejected[1],
            g.checks,
            g.validation_episodes
        );
    }
    let _ = writeln!(
        s,
        "\n## By behaviour kind: mean sampled miss P0 / P1, and behaviours worse than KC (mean over seeds)\n"
    );
    let _ = write!(s, "| policy |");
    for (kind, count) in &r.kinds {
        let _ = write!(s, " {kind} ({count}) |");
    }
    let _ = writeln!(s, "\n|---|---|---|---|");
    for (label, runs) in policy_runs(r) {
        let _ = write!(s, "| {label} |");
        for (k, _) in KINDS.iter().enumerate() {
            let per = |i: usize| {
                mean(
                    &runs
                        .iter()
                        .map(|p| p.by_kind[k].mean[i])
                        .collect::<Vec<_>>(),
                )
            };
            let worse = |i: usize| {
                mean(
                    &runs
                        .iter()
                        .map(|p| p.by_kind[k].worse_than_kc[i] as f64)
                        .collect::<Vec<_>>(),
                )
            };
            let _ = write!(
                s,
                " {:.1} / {:.1} ({:.1} / {:.1}) |",
                per(0),
                per(1),
                worse(0),
                worse(1)
            );
        }
        s.push('\n');
    }
    section(
        &mut s,
        "The presets, with policies trained on the distribution: sampled miss P0 / P1 (mean over seeds; range)",
        "| policy | Case 2 | Case 3, smart evader | Case 3, two scripted turns |\n|---|---|---|---|",
    );
    for (label, runs) in policy_runs(r) {
        let _ = write!(s, "| {label} |");
        for (k, _) in presets().iter().enumerate() {
            let cell = |i: usize| {
                let v: Vec<f64> = runs.iter().map(|p| p.presets[k].1[i]).collect();
                let (lo, hi) = range(&v);
                if runs.len() > 1 {
                    format!("{:.1} ({:.1}–{:.1})", mean(&v), lo, hi)
                } else {
                    format!("{:.1}", mean(&v))
                }
            };
            let _ = write!(s, " {} / {} |", cell(0), cell(1));
        }
        s.push('\n');
    }
    s
}
