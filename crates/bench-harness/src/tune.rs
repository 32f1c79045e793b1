//! A small, deterministic tuning harness: random search over learning rates,
//! exploration, discount, eligibility traces, reward and state features, with the
//! same budget (the same candidate configurations, seeds and episodes) for every
//! method, so that comparisons between methods are fair.

use crate::Error;
use crate::atomic::write_atomic;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    AngleFeature, FeatureParams, LearningConfig, Method, MissMeasure, Mode, RewardParams,
    TraceParams, TrainConfig, apollonius, evaluate, train,
};
use skfacl_facl::{FaclParams, TraceKind};
use skfacl_pursuit_game::{PursuitGame, Scenario};
use std::fmt::Write as _;
use std::path::PathBuf;

/// What to search.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneOptions {
    /// Output directory (`tune.md`, `tune.csv`, `tune.json`).
    pub out: PathBuf,
    /// Methods to tune; each gets the same candidates.
    pub methods: Vec<Method>,
    /// Number of random candidates (the paper's and the current default are always
    /// added).
    pub trials: usize,
    /// Training episodes per candidate and seed.
    pub episodes: usize,
    /// Learning seeds per candidate.
    pub seeds: usize,
    /// Seed of the search itself.
    pub seed: u64,
    /// The scenario tuned on.
    pub scenario: Scenario,
}

/// One candidate's result for one method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneResult {
    /// Method name.
    pub method: &'static str,
    /// Candidate index (0 = paper, 1 = current default, then random draws).
    pub candidate: usize,
    /// The configuration.
    pub config: LearningConfig,
    /// Score: mean over seeds and pursuers of the larger of the final greedy miss and
    /// the worst of the last quarter of evaluations (sampled distance) — low is good,
    /// and a configuration that passes through a good region and drifts away scores
    /// badly.
    pub score: f64,
    /// Mean final greedy sampled minimum distance over seeds and pursuers.
    pub mean_final: f64,
    /// Mean final greedy exact closest approach.
    pub mean_final_exact: f64,
    /// Worst final greedy sampled minimum over seeds and pursuers.
    pub worst_final: f64,
}

fn choose<T: Copy>(rng: &mut ChaCha8Rng, options: &[T]) -> T {
    options[rng.random_range(0..options.len())]
}

/// Draws one candidate configuration.
pub fn random_config(rng: &mut ChaCha8Rng) -> LearningConfig {
    let rate = choose(rng, &[0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2]);
    let actor_ratio = choose(rng, &[0.25, 0.5, 1.0]);
    let gamma = choose(rng, &[0.9, 0.95, 0.99, 1.0]);
    let sigma = choose(rng, &[0.01, 0.02, 0.05, 0.1, 0.2]);
    let traces = match rng.random_range(0..4) {
        0 => None,
        _ => Some(TraceParams {
            lambda: choose(rng, &[0.5, 0.8, 0.9, 0.95, 0.99, 1.0]),
            kind: choose(rng, &[TraceKind::Accumulating, TraceKind::Replacing]),
        }),
    };
    let reward = match rng.random_range(0..3) {
        0 => RewardParams::ZemShaping {
            scale: choose(rng, &[0.01, 0.05, 0.2]),
            stop_at_pass: false,
        },
        1 => RewardParams::TerminalMiss {
            scale: choose(rng, &[0.001, 0.01, 0.05]),
            miss: choose(rng, &[MissMeasure::Sampled, MissMeasure::Exact]),
        },
        _ => RewardParams::default(),
    };
    let angle = choose(rng, &[AngleFeature::Heading, AngleFeature::LineOfSight]);
    let mut config = LearningConfig::paper();
    config.facl = FaclParams::paper()
        .with_critic_rate(rate)
        .with_actor_rate(rate * actor_ratio)
        .with_gamma(gamma)
        .with_sigma(sigma);
    config.traces = traces;
    config.reward = reward;
    config.features = FeatureParams {
        angle,
        ..FeatureParams::default()
    };
    config
}

/// The candidates: the paper's configuration, the current default, then `trials`
/// random draws from `seed`.
pub fn candidates(trials: usize, seed: u64) -> Vec<LearningConfig> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = vec![LearningConfig::paper(), LearningConfig::project_default()];
    out.extend((0..trials).map(|_| random_config(&mut rng)));
    out
}

fn evaluate_candidate(
    options: &TuneOptions,
    method: Method,
    index: usize,
    config: LearningConfig,
) -> Result<TuneResult, Error> {
    let wrap = |source: sk_facl::Error| Error::Experiment {
        id: format!("tune-{}-{index}", method.name()),
        source: Box::new(source),
    };
    let mut finals = Vec::new();
    let mut finals_exact = Vec::new();
    let mut scores = Vec::new();
    for seed in 0..options.seeds as u64 {
        let mut game = PursuitGame::new(options.scenario.clone()).map_err(|e| wrap(e.into()))?;
        let pursuers = options.scenario.pursuers.len();
        let mut agent = config
            .build(method, apollonius(), pursuers, seed)
            .map_err(wrap)?;
        let train_config = TrainConfig {
            episodes: options.episodes,
            env_seed: seed,
            eval_every: Some((options.episodes / 20).max(1)),
            eval_seed: 0,
        };
        // A diverged candidate is a bad candidate, not a failed search.
        let report = match train(&mut agent, &mut game, &train_config, |_| {}) {
            Ok(r) => r,
            Err(_) => {
                finals.push(f64::INFINITY);
                finals_exact.push(f64::INFINITY);
                scores.push(f64::INFINITY);
                continue;
            }
        };
        let m = evaluate(&mut agent, &mut game, 0, Mode::Greedy).map_err(wrap)?;
        let tail = report.evaluations.len() * 3 / 4;
        for (i, p) in m.pursuers.iter().enumerate() {
            finals.push(p.min_distance);
            finals_exact.push(p.min_distance_exact);
            let worst_tail = report.evaluations[tail..]
                .iter()
                .map(|e| e.metrics.pursuers[i].min_distance)
                .fold(p.min_distance, f64::max);
            scores.push(worst_tail);
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    Ok(TuneResult {
        method: method.name(),
        candidate: index,
        config,
        score: mean(&scores),
        mean_final: mean(&finals),
        mean_final_exact: mean(&finals_exact),
        worst_final: finals.iter().copied().fold(0.0, f64::max),
    })
}

/// Runs the search (in parallel; results are the same whatever the thread count)
/// and writes `tune.md`, `tune.csv` and `tune.json`, ranked by score per method.
///
/// # Errors
/// A failing run or an output file that cannot be written.
pub fn tune(
    options: &TuneOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<TuneResult>, Error> {
    std::fs::create_dir_all(&options.out).map_err(|source| Error::Io {
        path: options.out.clone(),
        source,
    })?;
    let configs = candidates(options.trials, options.seed);
    let work: Vec<(Method, usize, LearningConfig)> = options
        .methods
        .iter()
        .flat_map(|&m| configs.iter().enumerate().map(move |(i, c)| (m, i, *c)))
        .collect();
    let mut results = work
        .par_iter()
        .map(|&(method, index, config)| {
            let r = evaluate_candidate(options, method, index, config);
            progress((options.episodes * options.seeds) as u64);
            r
        })
        .collect::<Result<Vec<_>, _>>()?;
    results.sort_by(|a, b| {
        a.method
            .cmp(b.method)
            .then(a.score.total_cmp(&b.score))
            .then(a.candidate.cmp(&b.candidate))
    });
    let mut csv = String::from(
        "method,rank,candidate,score,mean_final,mean_final_exact,worst_final,critic_rate,actor_rate,gamma,sigma,lambda,trace,reward,angle\n",
    );
    let mut md = format!(
        "# Tuning: {} candidates x {} seeds x {} episodes per method\n\nScore: mean over seeds and pursuers of the worst greedy minimum distance over the final evaluation and the last quarter of the periodic evaluations (lower is better).\n",
        configs.len(),
        options.seeds,
        options.episodes
    );
    let mut last_method = "";
    let mut rank = 0;
    for r in &results {
        if r.method != last_method {
            last_method = r.method;
            rank = 0;
            let _ = write!(
                md,
                "\n## {}\n\n| rank | cand. | score | mean final | mean exact | worst | critic rate | actor rate | gamma | sigma | lambda | reward | s2 |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|\n",
                r.method
            );
        }
        rank += 1;
        let f = &r.config.facl;
        let (lambda, trace) = r
            .config
            .traces
            .map_or((String::from("0 (one-step)"), "-"), |t| {
                (
                    format!("{}", t.lambda),
                    match t.kind {
                        TraceKind::None => "none",
                        TraceKind::Accumulating => "accumulating",
                        TraceKind::Replacing => "replacing",
                    },
                )
            });
        let reward = reward_name(&r.config.reward);
        let angle = match r.config.features.angle {
            AngleFeature::Heading => "heading",
            AngleFeature::LineOfSight => "line-of-sight",
        };
        let _ = writeln!(
            csv,
            "{},{rank},{},{},{},{},{},{},{},{},{},{lambda},{trace},{reward},{angle}",
            r.method,
            r.candidate,
            r.score,
            r.mean_final,
            r.mean_final_exact,
            r.worst_final,
            f.critic_rate,
            f.actor_rate,
            f.gamma,
            f.sigma
        );
        if rank <= 15 {
            let _ = writeln!(
                md,
                "| {rank} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {} | {} | {} | {lambda} {trace} | {reward} | {angle} |",
                r.candidate,
                r.score,
                r.mean_final,
                r.mean_final_exact,
                r.worst_final,
                f.critic_rate,
                f.actor_rate,
                f.gamma,
                f.sigma
            );
        }
    }
    let write = |name: &str, bytes: &[u8]| {
        let path = options.out.join(name);
        write_atomic(&path, bytes).map_err(|source| Error::Io { path, source })
    };
    write("tune.csv", csv.as_bytes())?;
    write("tune.md", md.as_bytes())?;
    write(
        "tune.json",
        &serde_json::to_vec_pretty(&results).map_err(Error::Json)?,
    )?;
    Ok(results)
}

/// Short description of a reward configuration.
pub fn reward_name(reward: &RewardParams) -> String {
    match reward {
        RewardParams::Paper(_) => String::from("eq. 25"),
        RewardParams::TerminalMiss { scale, miss } => format!(
            "terminal miss x{scale} ({})",
            match miss {
                MissMeasure::Sampled => "sampled",
                MissMeasure::Exact => "exact",
            }
        ),
        RewardParams::ZemShaping {
            scale,
            stop_at_pass,
        } => format!(
            "ZEM shaping x{scale}{}",
            if *stop_at_pass { " until the pass" } else { "" }
        ),
    }
}

/// Single-factor ablations around the project's default: each row changes one thing.
pub fn ablations() -> Vec<(&'static str, LearningConfig)> {
    let base = LearningConfig::project_default();
    let mut out = vec![("default", base)];
    let mut with = |name: &'static str, change: &dyn Fn(&mut LearningConfig)| {
        let mut c = base;
        change(&mut c);
        out.push((name, c));
    };
    with("s2 = heading difference (paper)", &|c| {
        c.features.angle = AngleFeature::Heading;
    });
    with("reward = eq. 25 (paper)", &|c| {
        c.reward = RewardParams::default()
    });
    with("rates = 0.001 (paper)", &|c| {
        c.facl = c.facl.with_critic_rate(0.001).with_actor_rate(0.001);
    });
    with("sigma = 0.02 (paper)", &|c| {
        c.facl = c.facl.with_sigma(0.02)
    });
    with("gamma = 0.93 (paper)", &|c| {
        c.facl = c.facl.with_gamma(0.93)
    });
    with("traces lambda = 0.9 (accumulating)", &|c| {
        c.traces = Some(TraceParams {
            lambda: 0.9,
            kind: TraceKind::Accumulating,
        });
    });
    with(
        "terminal miss x0.01 + lambda = 0.99 accumulating, gamma = 1",
        &|c| {
            c.reward = RewardParams::TerminalMiss {
                scale: 0.01,
                miss: MissMeasure::Sampled,
            };
            c.facl = c.facl.with_gamma(1.0);
            c.traces = Some(TraceParams {
                lambda: 0.99,
                kind: TraceKind::Accumulating,
            });
        },
    );
    with("terminal miss x0.01, one-step, gamma = 1", &|c| {
        c.reward = RewardParams::TerminalMiss {
            scale: 0.01,
            miss: MissMeasure::Sampled,
        };
        c.facl = c.facl.with_gamma(1.0);
    });
    out
}

/// Runs [`ablations`] for SK-FACL and writes `ablation.md` / `ablation.json`.
///
/// # Errors
/// A failing run or an unwritable output.
pub fn ablation(
    options: &TuneOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<(String, TuneResult)>, Error> {
    std::fs::create_dir_all(&options.out).map_err(|source| Error::Io {
        path: options.out.clone(),
        source,
    })?;
    let rows = ablations();
    let results = rows
        .par_iter()
        .enumerate()
        .map(|(i, (name, config))| {
            let r = evaluate_candidate(options, Method::SkFacl, i, *config);
            progress((options.episodes * options.seeds) as u64);
            r.map(|r| ((*name).to_owned(), r))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut md = format!(
        "# Ablation around the default configuration (SK-FACL, Case 2, {} seeds x {} episodes)\n\n| change | score | mean final | mean exact | worst |\n|---|---:|---:|---:|---:|\n",
        options.seeds, options.episodes
    );
    for (name, r) in &results {
        let _ = writeln!(
            md,
            "| {name} | {:.1} | {:.1} | {:.1} | {:.1} |",
            r.score, r.mean_final, r.mean_final_exact, r.worst_final
        );
    }
    let write = |name: &str, bytes: &[u8]| {
        let path = options.out.join(name);
        write_atomic(&path, bytes).map_err(|source| Error::Io { path, source })
    };
    write("ablation.md", md.as_bytes())?;
    write(
        "ablation.json",
        &serde_json::to_vec_pretty(&results).map_err(Error::Json)?,
    )?;
    Ok(results)
}
