//! The tuning search over the distribution of evader behaviours (`skfacl turning
//! --tune`): candidates scored on held-out behaviours.

use super::{SEARCH_SEED, behaviours, kc_agent, mean, misses_on, new_game, worst, wrap};
use crate::Error;
use crate::common::configs::{choose, random_config, reward_name};
use crate::common::markdown::ranked_tables;
use crate::common::output::write_report;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    AngleFeature, FaclBase, LearningConfig, Method, MissMeasure, RewardParams, TrainConfig,
    apollonius, train_with_hook,
};
use skfacl_facl::TraceKind;
use std::fmt::Write as _;
use std::path::Path;

/// Sizes of the search (`skfacl turning --tune`).
#[derive(Debug, Clone, PartialEq)]
pub struct SearchOptions {
    /// Methods searched; each gets the same candidates, seeds and episodes.
    pub methods: Vec<Method>,
    /// Random candidates (the fixed ones are added).
    pub trials: usize,
    /// Training episodes per candidate and seed.
    pub episodes: usize,
    /// Learning seeds per candidate.
    pub seeds: usize,
    /// Seed of the candidate draws.
    pub seed: u64,
    /// Held-out behaviours per evaluation.
    pub held_out: usize,
}

impl SearchOptions {
    /// The budget of `skfacl tune` (24 random candidates, 2 seeds, 3000 episodes),
    /// scored on 20 held-out behaviours.
    pub fn full() -> Self {
        Self {
            methods: vec![
                Method::SkFacl,
                Method::Facl(FaclBase::LineOfSight),
                Method::Facl(FaclBase::Absolute),
            ],
            trials: 24,
            episodes: 3000,
            seeds: 2,
            seed: 0,
            held_out: 20,
        }
    }
}

/// One candidate's result for one method. `method`, `score` and `config` are what
/// `skfacl turning --tuned` reads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchResult {
    /// Method name.
    pub method: &'static str,
    /// Candidate index (see [`search_candidates`]).
    pub candidate: usize,
    /// The configuration.
    pub config: LearningConfig,
    /// Score: mean over seeds and pursuers of the worst, over the evaluations of
    /// the last quarter of training (the final one included), of the mean sampled
    /// miss over the held-out behaviours. Lower is better.
    pub score: f64,
    /// The held-out misses at the end of training (its fields stand in place in
    /// JSON).
    #[serde(flatten)]
    pub finals: FinalMisses,
}

/// A candidate's held-out misses at the end of training.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FinalMisses {
    /// Final mean held-out sampled miss per pursuer, mean over seeds.
    pub mean_final: Vec<f64>,
    /// Final mean held-out exact miss per pursuer, mean over seeds.
    pub mean_final_exact: Vec<f64>,
    /// Worst single held-out sampled miss at the end, over seeds and pursuers.
    pub worst_final: f64,
}

impl FinalMisses {
    /// Those of a candidate that diverged on a seed, for `n` pursuers: infinite.
    fn diverged(n: usize) -> Self {
        Self {
            mean_final: vec![f64::INFINITY; n],
            mean_final_exact: vec![f64::INFINITY; n],
            worst_final: f64::INFINITY,
        }
    }
}

/// The project default's learning parameters with ZEM shaping and with miss
/// potential: the two fixed candidates beside the paper's and the default itself.
pub(super) fn objective_variants() -> [LearningConfig; 2] {
    let base = LearningConfig::project_default();
    [
        LearningConfig {
            reward: RewardParams::ZemShaping {
                scale: 0.05,
                stop_at_pass: false,
            },
            ..base
        },
        LearningConfig {
            reward: RewardParams::MissPotential {
                scale: 0.05,
                miss: MissMeasure::Exact,
            },
            ..base
        },
    ]
}

/// One random candidate: [`random_config`]'s
/// space with the reward drawn from every objective, the miss-based ones
/// included.
pub fn search_config(rng: &mut ChaCha8Rng) -> LearningConfig {
    let mut config = random_config(rng);
    let scale = choose(rng, &[0.01, 0.05, 0.2]);
    let miss = choose(rng, &[MissMeasure::Sampled, MissMeasure::Exact]);
    config.reward = match rng.random_range(0..5) {
        0 => RewardParams::ZemShaping {
            scale,
            stop_at_pass: false,
        },
        1 => RewardParams::ZemShaping {
            scale,
            stop_at_pass: true,
        },
        2 => RewardParams::MissPotential { scale, miss },
        3 => RewardParams::TerminalMiss {
            scale: scale / 5.0,
            miss,
        },
        _ => RewardParams::default(),
    };
    config
}

/// The candidates: the paper's configuration, the project default, the default's
/// learning parameters with ZEM shaping and with miss potential (where they differ
/// from the default), then `trials` draws of [`search_config`] from `seed`.
pub fn search_candidates(trials: usize, seed: u64) -> Vec<LearningConfig> {
    let mut out = vec![LearningConfig::paper(), LearningConfig::project_default()];
    for variant in objective_variants() {
        if !out.contains(&variant) {
            out.push(variant);
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    out.extend((0..trials).map(|_| search_config(&mut rng)));
    out
}

struct Scored {
    score: Vec<f64>,
    final_sampled: Vec<f64>,
    final_exact: Vec<f64>,
    worst: f64,
}

fn score_candidate(
    options: &SearchOptions,
    method: Method,
    index: usize,
    config: LearningConfig,
    seed: u64,
) -> Result<Option<Scored>, Error> {
    let id = format!("turning-tune-{}-{index}-s{seed}", method.name());
    let scenario = behaviours();
    let mut game = new_game(&scenario, &id)?;
    let n = scenario.pursuers.len();
    let mut agent = config
        .build(method, apollonius(), n, seed)
        .map_err(wrap(&id))?;
    let seeds: Vec<u64> = (0..options.held_out as u64)
        .map(|k| SEARCH_SEED + k)
        .collect();
    let every = (options.episodes / 20).max(1);
    let tail = options.episodes * 3 / 4;
    let mut score = vec![0.0f64; n];
    let mut last = None;
    let train_config = TrainConfig {
        episodes: options.episodes,
        env_seed: seed,
        ..TrainConfig::default()
    };
    let trained = train_with_hook(
        &mut agent,
        &mut game,
        &train_config,
        |_| {},
        |done, agent, env| {
            if done == options.episodes || (done >= tail && done.is_multiple_of(every)) {
                let misses = misses_on(agent, env, &seeds)?;
                for (s, m) in score.iter_mut().zip(&misses.0) {
                    *s = s.max(mean(m));
                }
                last = Some(misses);
            }
            Ok(())
        },
    );
    // A diverged candidate is a bad candidate, not a failed search.
    let (Ok(_), Some((sampled, exact))) = (trained, last) else {
        return Ok(None);
    };
    Ok(Some(Scored {
        score,
        final_sampled: sampled.iter().map(|v| mean(v)).collect(),
        final_exact: exact.iter().map(|v| mean(v)).collect(),
        worst: sampled.iter().map(|v| worst(v)).fold(0.0, f64::max),
    }))
}

/// Knowledge control's mean held-out `(sampled, exact)` miss per pursuer on
/// `count` resets from `first`.
pub fn kc_held_out(first: u64, count: usize) -> Result<Vec<(f64, f64)>, Error> {
    let id = "turning-kc";
    let scenario = behaviours();
    let mut game = new_game(&scenario, id)?;
    let mut kc = kc_agent(scenario.pursuers.len(), id)?;
    let seeds: Vec<u64> = (0..count as u64).map(|k| first + k).collect();
    let (sampled, exact) = misses_on(&mut kc, &mut game, &seeds).map_err(wrap(id))?;
    Ok(sampled
        .iter()
        .zip(&exact)
        .map(|(s, x)| (mean(s), mean(x)))
        .collect())
}

/// Runs the search (in parallel; the same results whatever the thread count) and
/// writes `turning_tune.md`, `turning_tune.csv` and `turning_tune.json` into `out`,
/// ranked by score per method.
///
/// # Errors
/// A failing run or an unwritable output.
pub fn search(
    out: &Path,
    options: &SearchOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<SearchResult>, Error> {
    let kc = kc_held_out(SEARCH_SEED, options.held_out)?;
    let configs = search_candidates(options.trials, options.seed);
    let work: Vec<(Method, usize, LearningConfig)> = options
        .methods
        .iter()
        .flat_map(|&m| configs.iter().enumerate().map(move |(i, c)| (m, i, *c)))
        .collect();
    let mut results = work
        .par_iter()
        .map(|&(method, index, config)| -> Result<SearchResult, Error> {
            let mut runs = Vec::new();
            for seed in 0..options.seeds as u64 {
                runs.push(score_candidate(options, method, index, config, seed)?);
            }
            progress((options.episodes * options.seeds) as u64);
            let n = kc.len();
            let scored: Vec<&Scored> = runs.iter().flatten().collect();
            let (score, finals) = if scored.len() < runs.len() {
                (f64::INFINITY, FinalMisses::diverged(n))
            } else {
                let per_pursuer = |pick: &dyn Fn(&Scored) -> &Vec<f64>| -> Vec<f64> {
                    (0..n)
                        .map(|i| mean(&scored.iter().map(|s| pick(s)[i]).collect::<Vec<_>>()))
                        .collect()
                };
                (
                    mean(&per_pursuer(&|s| &s.score)),
                    FinalMisses {
                        mean_final: per_pursuer(&|s| &s.final_sampled),
                        mean_final_exact: per_pursuer(&|s| &s.final_exact),
                        worst_final: scored.iter().map(|s| s.worst).fold(0.0, f64::max),
                    },
                )
            };
            Ok(SearchResult {
                method: method.name(),
                candidate: index,
                config,
                score,
                finals,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    results.sort_by(|a, b| {
        a.method
            .cmp(b.method)
            .then(a.score.total_cmp(&b.score))
            .then(a.candidate.cmp(&b.candidate))
    });
    let (md, csv) = search_tables(&results, &kc, configs.len(), options);
    write_report(out, "turning_tune", &[("md", &md), ("csv", &csv)], &results)?;
    Ok(results)
}

pub(super) fn config_columns(c: &LearningConfig) -> [String; 7] {
    let f = &c.facl;
    let traces = c.traces.map_or(String::from("0 (one-step)"), |t| {
        let kind = match t.kind {
            TraceKind::None => "none",
            TraceKind::Accumulating => "accumulating",
            TraceKind::Replacing => "replacing",
        };
        format!("{} {kind}", t.lambda)
    });
    let angle = match c.features.angle {
        AngleFeature::Heading => "heading",
        AngleFeature::LineOfSight => "line-of-sight",
    };
    [
        f.critic_rate.to_string(),
        f.actor_rate.to_string(),
        f.gamma.to_string(),
        f.sigma.to_string(),
        traces,
        reward_name(&c.reward),
        angle.to_owned(),
    ]
}

fn search_tables(
    results: &[SearchResult],
    kc: &[(f64, f64)],
    candidates: usize,
    o: &SearchOptions,
) -> (String, String) {
    let mut md = format!(
        "# Tuning over turning evaders: {candidates} candidates x {} seeds x {} episodes per method\n\nTraining: Case 2's start with a random evader (straight, 1-3 scripted turns, or smart swerves, drawn per episode). Score: mean over seeds and pursuers of the worst, over the evaluations of the last quarter of training, of the mean greedy sampled miss over {} held-out behaviours (lower is better). Knowledge control on the same behaviours: P0 {:.1}, P1 {:.1} (mean {:.1}).\n",
        o.seeds,
        o.episodes,
        o.held_out,
        kc[0].0,
        kc[1].0,
        mean(&kc.iter().map(|k| k.0).collect::<Vec<_>>())
    );
    let mut csv = String::from(
        "method,rank,candidate,score,final_p0,final_p1,final_exact_p0,final_exact_p1,worst_final,critic_rate,actor_rate,gamma,sigma,traces,reward,angle\n",
    );
    let header = |md: &mut String, r: &SearchResult| {
        let _ = write!(
            md,
            "\n## {}\n\n| rank | cand. | score | final P0 | final P1 | worst | critic rate | actor rate | gamma | sigma | lambda | reward | s2 |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|\n",
            r.method
        );
    };
    ranked_tables(
        results,
        (&mut md, &mut csv),
        |r| r.method,
        header,
        |rank, r| {
            let columns = config_columns(&r.config);
            let f = &r.finals;
            let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(f64::NAN);
            let (final_p0, final_p1) = (at(&f.mean_final, 0), at(&f.mean_final, 1));
            let csv_line = format!(
                "{},{rank},{},{},{final_p0},{final_p1},{},{},{},{}",
                r.method,
                r.candidate,
                r.score,
                at(&f.mean_final_exact, 0),
                at(&f.mean_final_exact, 1),
                f.worst_final,
                columns.join(",")
            );
            let md_line = format!(
                "| {rank} | {} | {:.1} | {final_p0:.1} | {final_p1:.1} | {:.1} | {} |",
                r.candidate,
                r.score,
                f.worst_final,
                columns.join(" | ")
            );
            (csv_line, md_line)
        },
    );
    (md, csv)
}

// ---------------------------------------------------------------------------------
// The comparison over held-out behaviours
