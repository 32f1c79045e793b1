//! Knowledge for both sides of the duel, measured (`skfacl two-sided --knowledge`,
//! `docs/two-sided.md`): the evader's Apollonius evasion guide alone and with
//! SK-FACL against knowledge-control pursuers, the learner's configuration changes
//! one at a time, and the two population methods, fictitious self-play and PSRO,
//! with their exploitability per round.
//!
//! Every run is the command line's (`skfacl train --side evader ...`,
//! `skfacl selfplay ...`, `skfacl evaluate ...`) with the same seeds, so each
//! number here is also what that command prints. Seeds run in parallel and
//! deterministically.
//!
//! The options, runs and results are here; `report` writes the figure and
//! `duel_knowledge.md`.

use super::duel::{entries, knowledge_control, payoff, reached};
use crate::Error;
use crate::common::output::create_dir;
use crate::common::output::{FigureDir, write_report};
use rayon::prelude::*;
use report::{markdown, selfplay_figure};
use serde::Serialize;
use sk_facl::{
    Agent, EvaderAgent, EvaderLearningConfig, FaclBase, FictitiousConfig, FictitiousReport, Guide,
    LearningConfig, MetaSolver, Method, Mixture, Mode, PairEvaluation, Team, TrainConfig,
    apollonius, episode_seed, evaluate_pair, evaluate_teams, population_selfplay, train_teams,
};
use skfacl_apollonius::ApolloniusEvasion;
use skfacl_pursuit_game::{BehaviourSpec, Observation, PursuitGame, Scenario, StartNoise};
use std::path::PathBuf;

mod report;
#[cfg(test)]
mod tests;

/// Sizes of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct KnowledgeOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Seeds of every learning run.
    pub seeds: usize,
    /// Training episodes of each evader against knowledge-control pursuers.
    pub evader_episodes: usize,
    /// Greedy evaluation period of those runs (the resolution of the first pass).
    pub eval_every: usize,
    /// Fictitious self-play and PSRO: rounds, episodes per member, best-response
    /// episodes.
    pub fictitious: (usize, usize, usize),
    /// Held-out starts of every payoff on held-out starts.
    pub starts: usize,
}

impl KnowledgeOptions {
    /// The documented sizes: 5 seeds, evaders of 50,000 episodes evaluated every
    /// 100, fictitious self-play's defaults (2 rounds of 50,000 episodes per side,
    /// best responses of 50,000), 100 held-out starts.
    pub fn full(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            seeds: 5,
            evader_episodes: 50_000,
            eval_every: 100,
            fictitious: (2, 50_000, 50_000),
            starts: 100,
        }
    }

    /// A first look in seconds.
    pub fn quick(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            seeds: 2,
            evader_episodes: 300,
            eval_every: 50,
            fictitious: (1, 100, 100),
            starts: 5,
        }
    }
}

/// Training episodes of the whole study (for a progress bar).
pub fn knowledge_episodes(o: &KnowledgeOptions) -> u64 {
    let (rounds, episodes, best) = o.fictitious;
    let fictitious = 2 * rounds * episodes
        + if best == episodes {
            2 * best
        } else {
            2 * (rounds + 1) * best
        };
    // Fictitious self-play and PSRO train as much.
    (o.seeds * (VARIANTS.len() * o.evader_episodes + 2 * fictitious)) as u64
}

/// Held-out starts: the cross table's perturbation, seeds from 1,000,000.
const NOISE: StartNoise = StartNoise {
    position: 100.0,
    heading: 0.05,
};
const HELD_OUT_SEED: u64 = 1_000_000;

/// The evader's learning variants: a name and how it differs from the default.
const VARIANTS: [&str; 6] = [
    "SK-FACL (evasion guide)",
    "SK-FACL (goal-seeking guide)",
    "pure FACL (absolute base)",
    "SK-FACL (evasion), predicted miss in the reward",
    "SK-FACL (evasion), sigma 0.05",
    "SK-FACL (evasion), gamma 0.99",
];

fn variant(k: usize, seed: u64) -> Result<EvaderAgent, sk_facl::Error> {
    let mut config = EvaderLearningConfig::evader_default();
    let evasion = Guide::Evasion(ApolloniusEvasion::default());
    let (method, guide) = match k {
        1 => (Method::SkFacl, Guide::PurePursuit),
        2 => (Method::Facl(FaclBase::Absolute), evasion),
        _ => (Method::SkFacl, evasion),
    };
    match k {
        3 => config.reward.predicted = true,
        4 => config.facl = config.facl.with_sigma(0.05),
        5 => config.facl = config.facl.with_gamma(0.99),
        _ => {}
    }
    Ok(config.build(method, guide, 1, seed)?.with_first_agent(2))
}

fn guide_alone(guide: Guide) -> Result<EvaderAgent, sk_facl::Error> {
    Ok(EvaderLearningConfig::evader_default()
        .build(Method::KnowledgeControl, guide, 1, 0)?
        .with_first_agent(2))
}

/// A guide flown alone against knowledge control.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GuideRow {
    /// The guide.
    pub name: &'static str,
    /// Payoff from the duel's start.
    pub payoff: f64,
    /// On the held-out starts.
    pub held_out: PairEvaluation,
}

/// An evader's learning run against knowledge control.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvaderRun {
    /// The variant.
    pub name: &'static str,
    /// Greedy payoff from the duel's start after training.
    pub payoff: f64,
    /// Whether that episode reached the goal.
    pub reached_goal: bool,
    /// First evaluation (episodes trained) at or above the target payoff.
    pub first_pass: Option<usize>,
    /// The best evaluation.
    pub best: f64,
    /// The trained evader on the held-out starts.
    pub held_out: PairEvaluation,
}

/// One round of fictitious self-play or PSRO.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoundRow {
    /// Round (0: before training).
    pub round: usize,
    /// The pursuers' weights over their members.
    pub pursuer_weights: Vec<f64>,
    /// The evader's weights over its members.
    pub evader_weights: Vec<f64>,
    /// The pair's payoff on the held-out starts.
    pub payoff: f64,
    /// Best-response evader against the pursuers.
    pub best_evader: f64,
    /// The evader against best-response pursuers.
    pub best_pursuers: f64,
    /// Exploitability (NashConv).
    pub nash_conv: f64,
}

/// Everything measured for one seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedResult {
    /// The seed.
    pub seed: u64,
    /// One run per variant, in the order of the variants.
    pub evaders: Vec<EvaderRun>,
    /// Fictitious self-play, round by round.
    pub rounds: Vec<RoundRow>,
    /// PSRO, round by round.
    pub psro: Vec<RoundRow>,
    /// Cross table: rows KC, the fictitious and the PSRO pursuers; columns the
    /// goal-seeking guide, the evasion guide, the SK-FACL evader trained against
    /// KC, the fictitious and the PSRO evader. Payoff and the share reaching the
    /// goal.
    pub cross: Vec<Vec<(f64, f64)>>,
}

/// The study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Knowledge {
    /// Seeds.
    pub seeds: usize,
    /// Evader training episodes.
    pub evader_episodes: usize,
    /// Evaluation period.
    pub eval_every: usize,
    /// Fictitious self-play sizes.
    pub fictitious: (usize, usize, usize),
    /// Held-out starts.
    pub starts: usize,
    /// Knowledge control's payoff against the goal-seeking evader.
    pub goal_seeking: f64,
    /// The target of the first pass (5 x goal-seeking).
    pub target: f64,
    /// The guides alone.
    pub guides: Vec<GuideRow>,
    /// Per seed.
    pub results: Vec<SeedResult>,
}

const PURSUER_ROWS: [&str; 3] = ["KC", "fictitious self-play", "PSRO"];
const EVADER_COLUMNS: [&str; 5] = [
    "goal-seeking guide",
    "evasion guide",
    "SK-FACL vs KC",
    "fictitious self-play",
    "PSRO",
];

/// The rounds of one population method in a seed's result.
pub(super) type Rounds = fn(&SeedResult) -> &[RoundRow];

/// As `skfacl selfplay --preset duel --method M --seed S`.
fn population(
    o: &KnowledgeOptions,
    seed: u64,
    solver: MetaSolver,
    game: &mut PursuitGame,
    eval: &mut PursuitGame,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<FictitiousReport<Agent, EvaderAgent>, sk_facl::Error> {
    let (rounds, episodes, best) = o.fictitious;
    let config = FictitiousConfig {
        rounds,
        episodes,
        env_seed: seed,
        best_response_episodes: best,
        starts: o.starts,
        eval_seed: HELD_OUT_SEED,
        solver,
        meta_starts: o.starts,
        ..FictitiousConfig::default()
    };
    let pursuer_config = LearningConfig::project_default();
    let evader_config = EvaderLearningConfig::evader_default();
    population_selfplay(
        game,
        eval,
        |k| {
            pursuer_config.build(
                Method::SkFacl,
                apollonius(),
                2,
                episode_seed(seed, 2 * k as usize),
            )
        },
        |k| {
            Ok(evader_config
                .build(
                    Method::SkFacl,
                    Guide::Evasion(ApolloniusEvasion::default()),
                    1,
                    episode_seed(seed, 2 * k as usize + 1),
                )?
                .with_first_agent(2))
        },
        &config,
        |n| progress(n as u64),
    )
}

fn round_rows<P, V>(report: &FictitiousReport<P, V>) -> Vec<RoundRow> {
    report
        .rounds
        .iter()
        .map(|r| {
            let x = r.exploitability;
            RoundRow {
                round: r.round,
                pursuer_weights: r.pursuer_weights.clone(),
                evader_weights: r.evader_weights.clone(),
                payoff: r.payoff.payoff,
                best_evader: x.map_or(f64::NAN, |x| x.best_evader.payoff),
                best_pursuers: x.map_or(f64::NAN, |x| x.best_pursuers.payoff),
                nash_conv: x.map_or(f64::NAN, |x| x.nash_conv),
            }
        })
        .collect()
}

/// The final mixtures of a population method.
fn final_mixtures(
    report: &FictitiousReport<Agent, EvaderAgent>,
) -> Result<(Mixture<Agent>, Mixture<EvaderAgent>), sk_facl::Error> {
    let (p, e) = report.rounds.last().map_or_else(
        || (Vec::new(), Vec::new()),
        |r| (r.pursuer_weights.clone(), r.evader_weights.clone()),
    );
    Ok((
        Mixture::new(report.pursuers.clone(), p)?,
        Mixture::new(report.evaders.clone(), e)?,
    ))
}

/// The duel's game and its held-out evaluation game (start noise).
fn games() -> Result<(PursuitGame, PursuitGame), sk_facl::Error> {
    let duel = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
    Ok((
        PursuitGame::new(duel.clone())?,
        PursuitGame::new(duel.with_start_noise(Some(NOISE)))?,
    ))
}

/// Learning variant `k` of seed `seed`: as `skfacl train --side evader --seed S
/// --eval-every N`, then its greedy payoff and held-out evaluation.
fn run_variant(
    o: &KnowledgeOptions,
    seed: u64,
    k: usize,
    target: f64,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(EvaderRun, EvaderAgent), sk_facl::Error> {
    let (mut game, mut eval) = games()?;
    let mut kc = knowledge_control()?;
    let mut evader = variant(k, seed)?;
    let config = TrainConfig {
        episodes: o.evader_episodes,
        env_seed: seed,
        eval_every: Some(o.eval_every),
        eval_seed: seed,
    };
    let mut teams = entries(&mut kc, Mode::Greedy, &mut evader, Mode::Train);
    let mut last = 0;
    let report = train_teams(&mut game, &mut teams, &config, |p| {
        if p.done % 1000 == 0 || p.done == p.total {
            progress((p.done - last) as u64);
            last = p.done;
        }
    })?;
    let metrics = evaluate_teams(&mut game, &mut teams, seed)?;
    let curve: Vec<(usize, f64)> = report
        .evaluations
        .iter()
        .map(|e| (e.episode, payoff(&e.metrics)))
        .collect();
    let held_out = evaluate_pair(&mut eval, &mut kc, &mut evader, o.starts, HELD_OUT_SEED)?;
    let run = EvaderRun {
        name: VARIANTS[k],
        payoff: payoff(&metrics),
        reached_goal: reached(&metrics),
        first_pass: curve.iter().find(|(_, p)| *p >= target).map(|c| c.0),
        best: curve.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max),
        held_out,
    };
    Ok((run, evader))
}

/// A seed's result from its trained variants (in order) and population methods:
/// the cross table on the held-out starts.
fn finish_seed(
    o: &KnowledgeOptions,
    seed: u64,
    variants: Vec<(EvaderRun, EvaderAgent)>,
    fictitious: &FictitiousReport<Agent, EvaderAgent>,
    psro: &FictitiousReport<Agent, EvaderAgent>,
) -> Result<SeedResult, sk_facl::Error> {
    let (evaders, mut trained): (Vec<EvaderRun>, Vec<EvaderAgent>) = variants.into_iter().unzip();
    let (fsp_p, fsp_e) = final_mixtures(fictitious)?;
    let (psro_p, psro_e) = final_mixtures(psro)?;
    let (_, mut eval) = games()?;

    // Cross table on the held-out starts.
    let mut p_rows: Vec<Box<dyn Team<Observation>>> = vec![
        Box::new(knowledge_control()?),
        Box::new(fsp_p),
        Box::new(psro_p),
    ];
    let mut e_columns: Vec<Box<dyn Team<Observation>>> = vec![
        Box::new(guide_alone(Guide::PurePursuit)?),
        Box::new(guide_alone(Guide::Evasion(ApolloniusEvasion::default()))?),
        Box::new(trained.swap_remove(0)),
        Box::new(fsp_e),
        Box::new(psro_e),
    ];
    let mut cross = Vec::with_capacity(p_rows.len());
    for p in &mut p_rows {
        let mut row = Vec::with_capacity(e_columns.len());
        for e in &mut e_columns {
            let r = evaluate_pair(&mut eval, p.as_mut(), e.as_mut(), o.starts, HELD_OUT_SEED)?;
            row.push((r.payoff, r.reached_goal));
        }
        cross.push(row);
    }
    Ok(SeedResult {
        seed,
        evaders,
        rounds: round_rows(fictitious),
        psro: round_rows(psro),
        cross,
    })
}

/// Every seed's runs in parallel: each run starts its own games and learners
/// from its seed, so runs give the bits they have one after the other, on any
/// thread. The population methods (the longest) first, then the variants; then
/// each seed's result, in seed order (its first error as the sequential study
/// met it: the variants in order, fictitious self-play, PSRO).
fn run_seeds(
    o: &KnowledgeOptions,
    target: f64,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<SeedResult>, Error> {
    let seeds = 0..o.seeds as u64;
    let population_of = |seed, solver| {
        let (mut game, mut eval) = games()?;
        population(o, seed, solver, &mut game, &mut eval, progress)
    };
    let populations: Vec<_> = seeds
        .clone()
        .into_par_iter()
        .map(|seed| {
            rayon::join(
                || population_of(seed, MetaSolver::Uniform),
                || population_of(seed, MetaSolver::Nash),
            )
        })
        .collect();
    let variants: Vec<Vec<_>> = seeds
        .clone()
        .into_par_iter()
        .map(|seed| {
            (0..VARIANTS.len())
                .into_par_iter()
                .map(|k| run_variant(o, seed, k, target, progress))
                .collect()
        })
        .collect();
    seeds
        .zip(variants)
        .zip(populations)
        .map(|((seed, trained), (fictitious, psro))| {
            trained
                .into_iter()
                .collect::<Result<Vec<_>, _>>()
                .and_then(|trained| finish_seed(o, seed, trained, &fictitious?, &psro?))
                .map_err(|e| Error::experiment(format!("knowledge-seed-{seed}"), e))
        })
        .collect()
}

/// Runs the study and writes `duel_knowledge.md`, `duel_knowledge.json` and the
/// figure `duel_knowledge_selfplay` under `options.out`; returns the files written.
///
/// # Errors
/// The first failing run, or a file that cannot be written.
pub fn knowledge(
    options: &KnowledgeOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<String>, Error> {
    create_dir(&options.out)?;
    let duel = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
    let alone = |guide: Guide, name: &'static str| -> Result<GuideRow, sk_facl::Error> {
        let mut game = PursuitGame::new(duel.clone())?;
        let mut eval = PursuitGame::new(duel.clone().with_start_noise(Some(NOISE)))?;
        let mut kc = knowledge_control()?;
        let mut evader = guide_alone(guide)?;
        let mut teams = entries(&mut kc, Mode::Greedy, &mut evader, Mode::Greedy);
        let metrics = evaluate_teams(&mut game, &mut teams, 0)?;
        let held_out = evaluate_pair(
            &mut eval,
            &mut kc,
            &mut evader,
            options.starts,
            HELD_OUT_SEED,
        )?;
        Ok(GuideRow {
            name,
            payoff: payoff(&metrics),
            held_out,
        })
    };
    let guides = vec![
        alone(Guide::PurePursuit, "goal-seeking")
            .map_err(|e| Error::experiment("knowledge-guide", e))?,
        alone(Guide::Evasion(ApolloniusEvasion::default()), "evasion")
            .map_err(|e| Error::experiment("knowledge-guide", e))?,
    ];
    let goal_seeking = guides[0].payoff;
    let target = 5.0 * goal_seeking;
    let results = run_seeds(options, target, progress)?;
    let study = Knowledge {
        seeds: options.seeds,
        evader_episodes: options.evader_episodes,
        eval_every: options.eval_every,
        fictitious: options.fictitious,
        starts: options.starts,
        goal_seeking,
        target,
        guides,
        results,
    };
    let mut figures = FigureDir::create(&options.out)?;
    figures.emit("duel_knowledge_selfplay", &selfplay_figure(&study))?;
    let mut files = figures.into_files();
    let md = markdown(&study);
    write_report(&options.out, "duel_knowledge", &[("md", &md)], &study)?;
    files.push("duel_knowledge.md".into());
    files.push("duel_knowledge.json".into());
    Ok(files)
}
