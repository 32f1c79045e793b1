//! Knowledge for both sides of the duel, measured (`skfacl two-sided --knowledge`,
//! `docs/two-sided.md`): the evader's Apollonius evasion guide alone and with
//! SK-FACL against knowledge-control pursuers, the learner's configuration changes
//! one at a time, and fictitious self-play with its exploitability per round.
//!
//! Every run is the command line's (`skfacl train --side evader ...`,
//! `skfacl selfplay ...`, `skfacl evaluate ...`) with the same seeds, so each
//! number here is also what that command prints. Seeds run in parallel and
//! deterministically.

use crate::Error;
use crate::common::markdown::{fmt_count_range, fmt_range, table_head};
use crate::common::output::{FigureDir, write_file};
use crate::common::stats::mean_range;
use crate::plot::{Figure, Panel, Series};
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    Agent, Entry, EvaderAgent, EvaderLearningConfig, FaclBase, FictitiousConfig, Guide,
    LearningConfig, Method, Mixture, Mode, PairEvaluation, Team, TrainConfig, apollonius,
    episode_seed, evaluate_pair, evaluate_teams, fictitious_selfplay, train_teams,
};
use skfacl_apollonius::ApolloniusEvasion;
use skfacl_pursuit_game::{
    BehaviourSpec, EpisodeMetrics, Observation, PursuitGame, Scenario, StartNoise,
};
use std::fmt::Write as _;
use std::path::PathBuf;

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
    /// Fictitious self-play: rounds, episodes per member, best-response episodes.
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
    (o.seeds * (VARIANTS.len() * o.evader_episodes + fictitious)) as u64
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

fn knowledge_control() -> Result<Agent, sk_facl::Error> {
    LearningConfig::project_default().build(Method::KnowledgeControl, apollonius(), 2, 0)
}

fn guide_alone(guide: Guide) -> Result<EvaderAgent, sk_facl::Error> {
    Ok(EvaderLearningConfig::evader_default()
        .build(Method::KnowledgeControl, guide, 1, 0)?
        .with_first_agent(2))
}

fn experiment(id: &str, source: sk_facl::Error) -> Error {
    Error::Experiment {
        id: id.to_owned(),
        source: Box::new(source),
    }
}

fn payoff(m: &EpisodeMetrics) -> f64 {
    m.evader.and_then(|e| e.payoff).unwrap_or(f64::NAN)
}

fn reached(m: &EpisodeMetrics) -> bool {
    m.evader.is_some_and(|e| e.reached_goal())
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

/// One round of fictitious self-play.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoundRow {
    /// Round (0: before training).
    pub round: usize,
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
    /// Cross table: rows KC and the fictitious pursuers; columns the goal-seeking
    /// guide, the evasion guide, the SK-FACL evader trained against KC, the
    /// fictitious evader. Payoff and the share reaching the goal.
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

const PURSUER_ROWS: [&str; 2] = ["KC", "fictitious self-play"];
const EVADER_COLUMNS: [&str; 4] = [
    "goal-seeking guide",
    "evasion guide",
    "SK-FACL vs KC",
    "fictitious self-play",
];

fn run_seed(
    o: &KnowledgeOptions,
    seed: u64,
    target: f64,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SeedResult, sk_facl::Error> {
    let duel = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
    let mut game = PursuitGame::new(duel.clone())?;
    let mut eval = PursuitGame::new(duel.with_start_noise(Some(NOISE)))?;
    let mut evaders = Vec::with_capacity(VARIANTS.len());
    let mut trained = Vec::with_capacity(VARIANTS.len());
    for (k, name) in VARIANTS.iter().enumerate() {
        let mut kc = knowledge_control()?;
        let mut evader = variant(k, seed)?;
        // As `skfacl train --side evader --seed S --eval-every N`.
        let config = TrainConfig {
            episodes: o.evader_episodes,
            env_seed: seed,
            eval_every: Some(o.eval_every),
            eval_seed: seed,
        };
        let mut teams = [
            Entry {
                team: &mut kc as &mut dyn Team<Observation>,
                mode: Mode::Greedy,
            },
            Entry {
                team: &mut evader,
                mode: Mode::Train,
            },
        ];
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
        evaders.push(EvaderRun {
            name,
            payoff: payoff(&metrics),
            reached_goal: reached(&metrics),
            first_pass: curve.iter().find(|(_, p)| *p >= target).map(|c| c.0),
            best: curve.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max),
            held_out,
        });
        trained.push(evader);
    }

    // As `skfacl selfplay --preset duel --seed S` (fictitious).
    let (rounds, episodes, best) = o.fictitious;
    let config = FictitiousConfig {
        rounds,
        episodes,
        env_seed: seed,
        best_response_episodes: best,
        starts: o.starts,
        eval_seed: HELD_OUT_SEED,
    };
    let pursuer_config = LearningConfig::project_default();
    let evader_config = EvaderLearningConfig::evader_default();
    let report = fictitious_selfplay(
        &mut game,
        &mut eval,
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
    )?;
    let round_rows = report
        .rounds
        .iter()
        .map(|r| {
            let x = r.exploitability;
            RoundRow {
                round: r.round,
                payoff: r.payoff.payoff,
                best_evader: x.map_or(f64::NAN, |x| x.best_evader.payoff),
                best_pursuers: x.map_or(f64::NAN, |x| x.best_pursuers.payoff),
                nash_conv: x.map_or(f64::NAN, |x| x.nash_conv),
            }
        })
        .collect();

    // Cross table on the held-out starts.
    let mut p_rows: Vec<Box<dyn Team<Observation>>> = vec![
        Box::new(knowledge_control()?),
        Box::new(Mixture::uniform(report.pursuers.clone())?),
    ];
    let mut e_columns: Vec<Box<dyn Team<Observation>>> = vec![
        Box::new(guide_alone(Guide::PurePursuit)?),
        Box::new(guide_alone(Guide::Evasion(ApolloniusEvasion::default()))?),
        Box::new(trained.swap_remove(0)),
        Box::new(Mixture::uniform(report.evaders.clone())?),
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
        rounds: round_rows,
        cross,
    })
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
    std::fs::create_dir_all(&options.out).map_err(|source| Error::Io {
        path: options.out.clone(),
        source,
    })?;
    let duel = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
    let alone = |guide: Guide, name: &'static str| -> Result<GuideRow, sk_facl::Error> {
        let mut game = PursuitGame::new(duel.clone())?;
        let mut eval = PursuitGame::new(duel.clone().with_start_noise(Some(NOISE)))?;
        let mut kc = knowledge_control()?;
        let mut evader = guide_alone(guide)?;
        let mut teams = [
            Entry {
                team: &mut kc as &mut dyn Team<Observation>,
                mode: Mode::Greedy,
            },
            Entry {
                team: &mut evader,
                mode: Mode::Greedy,
            },
        ];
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
        alone(Guide::PurePursuit, "goal-seeking").map_err(|e| experiment("knowledge-guide", e))?,
        alone(Guide::Evasion(ApolloniusEvasion::default()), "evasion")
            .map_err(|e| experiment("knowledge-guide", e))?,
    ];
    let goal_seeking = guides[0].payoff;
    let target = 5.0 * goal_seeking;
    let results = (0..options.seeds as u64)
        .into_par_iter()
        .map(|seed| {
            run_seed(options, seed, target, progress)
                .map_err(|e| experiment(&format!("knowledge-seed-{seed}"), e))
        })
        .collect::<Result<Vec<_>, _>>()?;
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
    write_file(
        &options.out.join("duel_knowledge.md"),
        markdown(&study).as_bytes(),
    )?;
    let json = serde_json::to_vec_pretty(&study).map_err(Error::Json)?;
    write_file(&options.out.join("duel_knowledge.json"), &json)?;
    files.push("duel_knowledge.md".into());
    files.push("duel_knowledge.json".into());
    Ok(files)
}

/// Payoff and exploitability per round: the mean over seeds with the seeds' range.
fn selfplay_figure(s: &Knowledge) -> Figure {
    let rounds = s.results.first().map_or(0, |r| r.rounds.len());
    let series = |label: &str, get: fn(&RoundRow) -> f64, color: usize| {
        let (points, ranges): (Vec<_>, Vec<_>) = (0..rounds)
            .map(|k| {
                let values: Vec<f64> = s
                    .results
                    .iter()
                    .filter_map(|r| r.rounds.get(k).map(get))
                    .collect();
                let (mean, (lo, hi)) = mean_range(&values);
                ((k as f64, mean), (k as f64, lo, hi))
            })
            .unzip();
        Series::line(label, points, color).with_ranges(ranges)
    };
    let mut payoff = Panel::new(
        "(a) payoff of the pair",
        "round",
        "payoff (held-out starts)",
    );
    payoff.series.push(series("payoff", |r| r.payoff, 0));
    payoff
        .series
        .push(series("best-response evader", |r| r.best_evader, 1));
    payoff.series.push(series(
        "against best-response pursuers",
        |r| r.best_pursuers,
        2,
    ));
    let mut nash = Panel::new("(b) exploitability", "round", "NashConv");
    nash.series.push(series("NashConv", |r| r.nash_conv, 3));
    Figure::new(
        format!(
            "Fictitious self-play in the duel ({} seeds, mean and range)",
            s.seeds
        ),
        vec![payoff, nash],
        2,
        (560, 420),
    )
}

fn markdown(s: &Knowledge) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Knowledge for both sides of the duel\n\nWritten by `skfacl two-sided --knowledge`. \
         {} seeds; payoffs of greedy episodes. Held-out: {} starts (positions +-{}, headings \
         +-{} rad, reset seeds from episode_seed({HELD_OUT_SEED}, j)).\n",
        s.seeds, s.starts, NOISE.position, NOISE.heading
    );
    let _ = writeln!(
        md,
        "## The evader's guides alone against knowledge control\n\n| guide | payoff | × \
         goal-seeking | held-out payoff | held-out goal reached |\n|---|---:|---:|---:|---:|"
    );
    for g in &s.guides {
        let _ = writeln!(
            md,
            "| {} | {:.1} | {:.2} | {:.1} | {:.0} % |",
            g.name,
            g.payoff,
            g.payoff / s.goal_seeking,
            g.held_out.payoff,
            100.0 * g.held_out.reached_goal
        );
    }
    let _ = writeln!(
        md,
        "\n## Evaders trained {} episodes against knowledge control\n\nFirst pass: the first \
         evaluation (every {} episodes) with a payoff of at least {:.1} (5 × goal-seeking).\n\n\
         | evader | payoff | goal reached | first pass | best | held-out payoff |\n\
         |---|---:|---:|---:|---:|---:|",
        s.evader_episodes, s.eval_every, s.target
    );
    for (k, name) in VARIANTS.iter().enumerate() {
        let runs: Vec<&EvaderRun> = s.results.iter().filter_map(|r| r.evaders.get(k)).collect();
        let passes: Vec<f64> = runs
            .iter()
            .filter_map(|r| r.first_pass.map(|e| e as f64))
            .collect();
        let _ = writeln!(
            md,
            "| {name} | {} | {}/{} | {} | {} | {} |",
            fmt_range(&runs.iter().map(|r| r.payoff).collect::<Vec<_>>()),
            runs.iter().filter(|r| r.reached_goal).count(),
            runs.len(),
            if passes.is_empty() {
                "never".to_owned()
            } else {
                fmt_count_range(&passes, runs.len())
            },
            fmt_range(&runs.iter().map(|r| r.best).collect::<Vec<_>>()),
            fmt_range(&runs.iter().map(|r| r.held_out.payoff).collect::<Vec<_>>()),
        );
    }
    let _ = writeln!(md, "\nPer seed (payoff after training):\n");
    let seeds: Vec<String> = s
        .results
        .iter()
        .map(|r| format!("seed {}", r.seed))
        .collect();
    table_head(&mut md, "evader", &seeds);
    for (k, name) in VARIANTS.iter().enumerate() {
        let _ = write!(md, "| {name} |");
        for r in &s.results {
            if let Some(run) = r.evaders.get(k) {
                let _ = write!(md, " {:.1} |", run.payoff);
            }
        }
        md.push('\n');
    }
    let (rounds, episodes, best) = s.fictitious;
    let _ = writeln!(
        md,
        "\n## Fictitious self-play\n\n{rounds} rounds; each round both sides add a fresh SK-FACL \
         member trained {episodes} episodes against the other side's uniform mixture. \
         Exploitability (NashConv) of the pair after each round: a best-response evader's \
         payoff against the pursuers minus the evader's payoff against best-response pursuers; \
         a best response is the better of a fresh SK-FACL learner trained {best} episodes and \
         every member of its side. On the held-out starts.\n\n\
         | seed | round | payoff | best-response evader | against best-response pursuers | \
         NashConv |\n|---|---:|---:|---:|---:|---:|"
    );
    for r in &s.results {
        for g in &r.rounds {
            let _ = writeln!(
                md,
                "| {} | {} | {:.1} | {:.1} | {:.1} | {:.1} |",
                r.seed, g.round, g.payoff, g.best_evader, g.best_pursuers, g.nash_conv
            );
        }
    }
    let last: Vec<f64> = s
        .results
        .iter()
        .filter_map(|r| r.rounds.last().map(|g| g.nash_conv))
        .collect();
    let _ = writeln!(
        md,
        "\nNashConv of the final pair: {} over the seeds.\n",
        fmt_range(&last)
    );
    let _ = writeln!(
        md,
        "## Cross table (held-out starts)\n\nMean payoff over the seeds and the share of games \
         in which the evader reached its goal uncaptured.\n"
    );
    table_head(&mut md, "pursuers \\ evader", &EVADER_COLUMNS);
    for (i, p) in PURSUER_ROWS.iter().enumerate() {
        let _ = write!(md, "| {p} |");
        for j in 0..EVADER_COLUMNS.len() {
            let cells: Vec<(f64, f64)> = s
                .results
                .iter()
                .filter_map(|r| r.cross.get(i).and_then(|row| row.get(j)).copied())
                .collect();
            let n = cells.len().max(1) as f64;
            let mean = cells.iter().map(|c| c.0).sum::<f64>() / n;
            let goal = cells.iter().map(|c| c.1).sum::<f64>() / n;
            let _ = write!(md, " {mean:.1} ({:.0} %) |", 100.0 * goal);
        }
        md.push('\n');
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quick_study_writes_its_files_and_is_deterministic() {
        let dir = tempfile::tempdir().expect("temp dir");
        let options = KnowledgeOptions::quick(dir.path().join("a"));
        let files = knowledge(&options, &|_| {}).expect("study");
        assert!(files.iter().any(|f| f == "duel_knowledge.md"));
        let a = std::fs::read(dir.path().join("a/duel_knowledge.json")).expect("json");
        let options = KnowledgeOptions::quick(dir.path().join("b"));
        knowledge(&options, &|_| {}).expect("study");
        let b = std::fs::read(dir.path().join("b/duel_knowledge.json")).expect("json");
        assert_eq!(a, b);
        let study: serde_json::Value = serde_json::from_slice(&a).expect("json");
        // The target is five times the goal-seeking evader's payoff.
        let goal = study["goal_seeking"].as_f64().expect("goal");
        assert!((study["target"].as_f64().expect("target") - 5.0 * goal).abs() < 1e-9);
        let rounds = study["results"][0]["rounds"].as_array().expect("rounds");
        assert_eq!(rounds.len(), options.fictitious.0 + 1);
        for r in rounds {
            let x = r["nash_conv"].as_f64().expect("nash_conv");
            let e = r["best_evader"].as_f64().expect("best evader");
            let p = r["best_pursuers"].as_f64().expect("best pursuers");
            assert!((x - (e - p)).abs() < 1e-9);
        }
    }
}
