//! The claims of SK-FACL measured with a learning configuration (by default the
//! project's): convergence and stability (50k and 200k episodes, 5 seeds),
//! acceleration against pure FACL, no harm at Delta v = 0, generalisation to
//! held-out starts.

use crate::Error;
use crate::atomic::write_atomic;
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{FaclBase, LearningConfig, Method, Mode, TrainConfig, apollonius, evaluate, train};
use skfacl_pursuit_game::{DvReading, EpisodeMetrics, PursuitGame, Scenario, StartNoise};
use std::fmt::Write as _;
use std::path::Path;

/// Sizes of the claims study.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimsOptions {
    /// Seeds per method.
    pub seeds: usize,
    /// Episodes of the convergence check (the paper's 50,000).
    pub episodes: usize,
    /// Episodes of the stability check (200,000).
    pub long_episodes: usize,
    /// Greedy evaluation period.
    pub eval_every: usize,
    /// Held-out starts of the generalisation check.
    pub held_out: usize,
    /// Configuration of SK-FACL.
    pub sk_config: LearningConfig,
    /// Configuration of pure FACL with the line-of-sight base.
    pub facl_los_config: LearningConfig,
    /// Configuration of pure FACL with the absolute base.
    pub facl_abs_config: LearningConfig,
}

impl ClaimsOptions {
    /// The full sizes (`skfacl claims`), every method with the project's default
    /// configuration.
    pub fn full() -> Self {
        let c = LearningConfig::project_default();
        Self {
            seeds: 5,
            episodes: 50_000,
            long_episodes: 200_000,
            eval_every: 500,
            held_out: 100,
            sk_config: c,
            facl_los_config: c,
            facl_abs_config: c,
        }
    }
}

/// One learning run's record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimRun {
    /// What the run is for.
    pub experiment: &'static str,
    /// Method name.
    pub method: &'static str,
    /// Learning seed.
    pub seed: u64,
    /// Training episodes.
    pub episodes: usize,
    /// `(episode, [sampled min per pursuer], [exact min per pursuer])` greedy
    /// evaluations.
    pub evaluations: Vec<(usize, Vec<f64>, Vec<f64>)>,
    /// First evaluated episode at which every pursuer is at or below its target
    /// (half of knowledge control's miss, sampled and exact), if any.
    pub first_at_target: Option<usize>,
    /// Whether every evaluation from `first_at_target` on stays at the target.
    pub stays_at_target: bool,
}

/// The whole study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claims {
    /// Knowledge control's greedy misses (sampled, exact) per pursuer, Case 2.
    pub kc: Vec<(f64, f64)>,
    /// Knowledge control at Delta v = 0.
    pub kc_dv0: Vec<(f64, f64)>,
    /// Every learning run.
    pub runs: Vec<ClaimRun>,
    /// Generalisation: `(method, mean miss, worst miss)` over held-out starts, sampled.
    pub generalisation: Vec<(String, f64, f64, f64, f64)>,
}

fn misses(m: &EpisodeMetrics) -> (Vec<f64>, Vec<f64>) {
    (
        m.pursuers.iter().map(|p| p.min_distance).collect(),
        m.pursuers.iter().map(|p| p.min_distance_exact).collect(),
    )
}

fn kc_misses(scenario: &Scenario) -> Result<Vec<(f64, f64)>, Error> {
    let wrap = |source: sk_facl::Error| Error::Experiment {
        id: "claims-kc".into(),
        source: Box::new(source),
    };
    let mut game = PursuitGame::new(scenario.clone()).map_err(|e| wrap(e.into()))?;
    let mut kc = LearningConfig::paper()
        .build(
            Method::KnowledgeControl,
            apollonius(),
            scenario.pursuers.len(),
            0,
        )
        .map_err(wrap)?;
    let m = evaluate(&mut kc, &mut game, 0, Mode::Greedy).map_err(wrap)?;
    Ok(m.pursuers
        .iter()
        .map(|p| (p.min_distance, p.min_distance_exact))
        .collect())
}

struct Task {
    experiment: &'static str,
    method: Method,
    config: LearningConfig,
    scenario: Scenario,
    seed: u64,
    episodes: usize,
    target: Vec<(f64, f64)>,
}

fn run_task(t: &Task, eval_every: usize) -> Result<ClaimRun, Error> {
    let id = format!("claims-{}-{}-s{}", t.experiment, t.method.name(), t.seed);
    let wrap = |source: sk_facl::Error| Error::Experiment {
        id: id.clone(),
        source: Box::new(source),
    };
    let mut game = PursuitGame::new(t.scenario.clone()).map_err(|e| wrap(e.into()))?;
    let mut agent = t
        .config
        .build(t.method, apollonius(), t.scenario.pursuers.len(), t.seed)
        .map_err(wrap)?;
    let train_config = TrainConfig {
        episodes: t.episodes,
        env_seed: t.seed,
        eval_every: Some(eval_every),
        eval_seed: 0,
    };
    let report = train(&mut agent, &mut game, &train_config, |_| {}).map_err(wrap)?;
    let evaluations: Vec<(usize, Vec<f64>, Vec<f64>)> = report
        .evaluations
        .iter()
        .map(|e| {
            let (s, x) = misses(&e.metrics);
            (e.episode, s, x)
        })
        .collect();
    let at_target = |s: &[f64], x: &[f64]| {
        t.target
            .iter()
            .enumerate()
            .all(|(i, &(ts, tx))| s[i] <= ts && x[i] <= tx)
    };
    let first = evaluations.iter().position(|(_, s, x)| at_target(s, x));
    let stays = first.is_some_and(|k| evaluations[k..].iter().all(|(_, s, x)| at_target(s, x)));
    Ok(ClaimRun {
        experiment: t.experiment,
        method: t.method.name(),
        seed: t.seed,
        episodes: t.episodes,
        first_at_target: first.map(|k| evaluations[k].0),
        stays_at_target: stays,
        evaluations,
    })
}

/// Runs the study and writes `claims.md` and `claims.json` into `out`.
///
/// # Errors
/// A failing run or an unwritable output.
pub fn claims(
    out: &Path,
    options: &ClaimsOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Claims, Error> {
    std::fs::create_dir_all(out).map_err(|source| Error::Io {
        path: out.to_owned(),
        source,
    })?;
    let case2 = Scenario::case2();
    let dv0 = Scenario::case2().with_speed_error(DvReading::Actuation, 0.0);
    let kc = kc_misses(&case2)?;
    let kc_dv0 = kc_misses(&dv0)?;
    let half: Vec<(f64, f64)> = kc.iter().map(|&(s, x)| (s / 2.0, x / 2.0)).collect();
    let mut tasks = Vec::new();
    for seed in 0..options.seeds as u64 {
        tasks.push(Task {
            experiment: "stability",
            method: Method::SkFacl,
            config: options.sk_config,
            scenario: case2.clone(),
            seed,
            episodes: options.long_episodes,
            target: half.clone(),
        });
        for (method, config) in [
            (Method::Facl(FaclBase::LineOfSight), options.facl_los_config),
            (Method::Facl(FaclBase::Absolute), options.facl_abs_config),
        ] {
            tasks.push(Task {
                experiment: "acceleration",
                method,
                config,
                scenario: case2.clone(),
                seed,
                episodes: options.episodes,
                target: half.clone(),
            });
        }
        tasks.push(Task {
            experiment: "dv0",
            method: Method::SkFacl,
            config: options.sk_config,
            scenario: dv0.clone(),
            seed,
            episodes: options.episodes,
            // "Does not make KC worse (within 5 units)".
            target: kc_dv0.iter().map(|&(s, x)| (s + 5.0, x + 5.0)).collect(),
        });
    }
    let runs = tasks
        .par_iter()
        .map(|t| {
            let r = run_task(t, options.eval_every);
            progress(t.episodes as u64);
            r
        })
        .collect::<Result<Vec<_>, _>>()?;

    // Generalisation: train on random starts around Case 2, test on held-out ones.
    let noisy = Scenario::case2().with_start_noise(Some(StartNoise {
        position: 500.0,
        heading: 0.3,
    }));
    let held_out: Vec<u64> = (0..options.held_out as u64)
        .map(|k| 1_000_000 + k)
        .collect();
    let methods = [
        ("kc", Method::KnowledgeControl, LearningConfig::paper()),
        ("sk-facl", Method::SkFacl, options.sk_config),
        (
            "facl-los",
            Method::Facl(FaclBase::LineOfSight),
            options.facl_los_config,
        ),
        (
            "facl-abs",
            Method::Facl(FaclBase::Absolute),
            options.facl_abs_config,
        ),
    ];
    let generalisation = methods
        .par_iter()
        .map(
            |&(name, method, config)| -> Result<(String, f64, f64, f64, f64), Error> {
                let wrap = |source: sk_facl::Error| Error::Experiment {
                    id: format!("claims-generalisation-{name}"),
                    source: Box::new(source),
                };
                let mut game = PursuitGame::new(noisy.clone()).map_err(|e| wrap(e.into()))?;
                let mut agent = config.build(method, apollonius(), 2, 0).map_err(wrap)?;
                if method.learns() {
                    let tc = TrainConfig {
                        episodes: options.episodes,
                        env_seed: 7,
                        eval_every: None,
                        eval_seed: 0,
                    };
                    train(&mut agent, &mut game, &tc, |_| {}).map_err(wrap)?;
                    progress(options.episodes as u64);
                }
                let mut sampled = Vec::new();
                let mut exact = Vec::new();
                for &seed in &held_out {
                    let m = evaluate(&mut agent, &mut game, seed, Mode::Greedy).map_err(wrap)?;
                    for p in &m.pursuers {
                        sampled.push(p.min_distance);
                        exact.push(p.min_distance_exact);
                    }
                }
                let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
                let worst = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
                Ok((
                    name.to_owned(),
                    mean(&sampled),
                    worst(&sampled),
                    mean(&exact),
                    worst(&exact),
                ))
            },
        )
        .collect::<Result<Vec<_>, _>>()?;

    let claims = Claims {
        kc,
        kc_dv0,
        runs,
        generalisation,
    };
    let json = serde_json::to_vec_pretty(&claims).map_err(Error::Json)?;
    let md = claims_markdown(&claims, options);
    for (name, bytes) in [
        ("claims.json", json.as_slice()),
        ("claims.md", md.as_bytes()),
    ] {
        let path = out.join(name);
        write_atomic(&path, bytes).map_err(|source| Error::Io { path, source })?;
    }
    Ok(claims)
}

fn at(run: &ClaimRun, episode: usize) -> Option<&(usize, Vec<f64>, Vec<f64>)> {
    run.evaluations.iter().find(|e| e.0 == episode)
}

fn claims_markdown(c: &Claims, o: &ClaimsOptions) -> String {
    let mut s = String::from("# SK-FACL claims, Case 2 (Delta v = 30 % actuation)\n\n");
    let _ = writeln!(
        s,
        "Knowledge control: P0 {:.1} ({:.1} exact), P1 {:.1} ({:.1} exact). Target: at most half of it, sampled and exact, for each pursuer.\n",
        c.kc[0].0, c.kc[0].1, c.kc[1].0, c.kc[1].1
    );
    let fmt = |e: Option<&(usize, Vec<f64>, Vec<f64>)>| {
        e.map_or(String::from("—"), |(_, s, x)| {
            format!("{:.1} ({:.1}) / {:.1} ({:.1})", s[0], x[0], s[1], x[1])
        })
    };
    let _ = writeln!(s, "## Stability: SK-FACL, {} episodes\n", o.long_episodes);
    let _ = writeln!(
        s,
        "| seed | P0 / P1 at {} | P0 / P1 at {} | first at target | stays there |\n|---:|---|---|---:|---|",
        o.episodes, o.long_episodes
    );
    for r in c.runs.iter().filter(|r| r.experiment == "stability") {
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
    for (label, exp, method) in [
        ("sk-facl", "stability", "sk-facl"),
        ("facl-los", "acceleration", "facl-los"),
        ("facl-abs", "acceleration", "facl-abs"),
    ] {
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
    let _ = writeln!(
        s,
        "\n## Delta v = 0: SK-FACL against knowledge control (P0 {:.1}, P1 {:.1})\n",
        c.kc_dv0[0].0, c.kc_dv0[1].0
    );
    let _ = writeln!(
        s,
        "| seed | P0 / P1 at {} | within 5 of KC from the end of training |\n|---:|---|---|",
        o.episodes
    );
    for r in c.runs.iter().filter(|r| r.experiment == "dv0") {
        let last = r.evaluations.last();
        let ok = last.is_some_and(|(_, sm, x)| {
            c.kc_dv0
                .iter()
                .enumerate()
                .all(|(i, &(ks, kx))| sm[i] <= ks + 5.0 && x[i] <= kx + 5.0)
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
    for (name, mean, worst, mean_x, worst_x) in &c.generalisation {
        let _ = writeln!(
            s,
            "| {name} | {mean:.1} | {worst:.1} | {mean_x:.1} | {worst_x:.1} |"
        );
    }
    s
}
