//! The two-sided game measured (`skfacl two-sided`, `docs/two-sided.md`): an evader
//! that learns against knowledge-control pursuers, pursuers retrained against that
//! evader (SK-FACL against pure FACL), alternating self-play with best responses,
//! and a cross table of pursuer and evader policies on held-out starts.
//!
//! Every experiment runs in the duel ([`Scenario::duel`]) and is repeated for
//! [`TwoSidedOptions::seeds`] seeds, in parallel and deterministically: the same
//! options give the same bytes whatever the thread count.

use crate::Error;
use crate::common::figures::tracks;
use crate::common::markdown::{fmt_count_range, fmt_range, table_head};
use crate::common::output::{FigureDir, write_file};
use crate::common::stats::mean_range;
use crate::plot::{Annotation, Figure, GREY, Marker, Panel, Series, trajectory_stages};
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    Agent, Entry, EvaderAgent, EvaderLearningConfig, FaclBase, Guide, LearningConfig, Method, Mode,
    SelfPlayConfig, Side, Team, TeamsReport, TrainConfig, apollonius, evaluate_teams, selfplay,
    train, train_teams,
};
use skfacl_pursuit_game::{
    BehaviourSpec, EpisodeMetrics, EvaderBehaviour, GoalSeeking, Observation, PursuitGame,
    Scenario, SmartEvaderParams, StartNoise, Trajectory,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Sizes of the two-sided study.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoSidedOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Seeds of every learning run.
    pub seeds: usize,
    /// Training episodes of the evader against knowledge-control pursuers.
    pub evader_episodes: usize,
    /// Training episodes of the pursuers (against the learned evader, and against
    /// the straight-flying one).
    pub pursuer_episodes: usize,
    /// Greedy evaluation period of the evader's runs.
    pub evader_eval_every: usize,
    /// Greedy evaluation period of the pursuers' runs (the resolution of the
    /// episodes to the target payoff).
    pub pursuer_eval_every: usize,
    /// Rounds of self-play.
    pub rounds: usize,
    /// Episodes per round of self-play.
    pub round_episodes: usize,
    /// Training episodes of each best response to a final self-play policy.
    pub best_response_episodes: usize,
    /// Held-out starts of the cross table.
    pub held_out: usize,
}

impl TwoSidedOptions {
    /// The documented sizes: 5 seeds; the evader learns for 50,000 episodes, the
    /// pursuers for 20,000; self-play for 10 rounds of 5,000; best responses of
    /// 20,000; 100 held-out starts.
    pub fn full(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            seeds: 5,
            evader_episodes: 50_000,
            pursuer_episodes: 20_000,
            evader_eval_every: 250,
            pursuer_eval_every: 20,
            rounds: 10,
            round_episodes: 5_000,
            best_response_episodes: 20_000,
            held_out: 100,
        }
    }

    /// A first look in seconds: 2 seeds and a few hundred episodes per run.
    pub fn quick(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            seeds: 2,
            evader_episodes: 300,
            pursuer_episodes: 300,
            evader_eval_every: 50,
            pursuer_eval_every: 10,
            rounds: 2,
            round_episodes: 100,
            best_response_episodes: 200,
            held_out: 5,
        }
    }
}

/// Training episodes of the whole study (for a progress bar).
pub fn total_episodes(o: &TwoSidedOptions) -> u64 {
    let per_seed = 2 * o.evader_episodes
        + 4 * o.pursuer_episodes
        + o.rounds * o.round_episodes
        + 2 * o.best_response_episodes;
    (o.seeds * per_seed) as u64
}

/// Position and heading perturbation of the cross table's held-out starts (as the
/// Fig. 17 sweep's).
pub const HELD_OUT_NOISE: StartNoise = StartNoise {
    position: 100.0,
    heading: 0.05,
};
/// Reset seeds of the held-out starts begin here.
pub const HELD_OUT_SEED: u64 = 1_000_000;
/// The learned payoff target of the acceleration measure: this fraction of
/// knowledge control's payoff against the same evader.
pub const TARGET_FRACTION: f64 = 0.7;

/// A greedy evaluation curve: `(episodes trained, payoff)`.
type Curve = Vec<(usize, f64)>;

/// An evader's learning run against knowledge-control pursuers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvaderRun {
    /// Method name (`sk-facl`, `facl-abs`).
    pub method: &'static str,
    /// Greedy payoff during training (in `two_sided_curves.csv`).
    #[serde(skip)]
    pub evaluations: Curve,
    /// Greedy payoff after training.
    pub payoff: f64,
    /// Whether the greedy evader reached its goal uncaptured.
    pub reached_goal: bool,
    /// The first evaluation at which the greedy evader reached its goal (a payoff
    /// above 0), if one did.
    pub first_goal: Option<usize>,
    /// Mean payoff of the last tenth of the training episodes (with exploration).
    pub late_training_payoff: f64,
}

/// The pursuers' learning run against the frozen learned evader.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PursuerRun {
    /// Method name (`sk-facl`, `facl-los`, `facl-abs`).
    pub method: &'static str,
    /// Greedy payoff during training (in `two_sided_curves.csv`).
    #[serde(skip)]
    pub evaluations: Curve,
    /// Greedy payoff after training.
    pub payoff: f64,
    /// How that greedy game ended: `goal`, `captured` or `timed out`.
    pub outcome: &'static str,
    /// First evaluated episode count at which the greedy payoff was at most
    /// [`TARGET_FRACTION`] of knowledge control's, if it got there.
    pub episodes_to_target: Option<usize>,
}

/// A greedy game of self-play: before the first round, or after a round.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Round {
    /// The side that learned in the round (`none` before the first).
    pub side: &'static str,
    /// The payoff.
    pub payoff: f64,
    /// The evader's miss from the nearest pursuer.
    pub miss: f64,
    /// `goal` (reached uncaptured), `captured` or `timed out`.
    pub outcome: &'static str,
}

impl Round {
    fn of(side: &'static str, m: &EpisodeMetrics) -> Self {
        Self {
            side,
            payoff: payoff(m),
            miss: m.evader.map_or(f64::NAN, |e| e.min_distance),
            outcome: outcome(m),
        }
    }
}

/// `goal` (reached uncaptured), `captured` or `timed out`.
fn outcome(m: &EpisodeMetrics) -> &'static str {
    match m.evader {
        Some(e) if e.reached_goal() => "goal",
        Some(e) if e.captured_at.is_some() => "captured",
        _ => "timed out",
    }
}

/// Self-play of one seed, and the best responses to its final policies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SelfPlaySummary {
    /// The game before the first round.
    pub initial: Round,
    /// The game after each round.
    pub rounds: Vec<Round>,
    /// A fresh SK-FACL evader trained against the final pursuers: its payoff (high:
    /// the pursuers can be exploited).
    pub evader_best_response: f64,
    /// Fresh SK-FACL pursuers trained against the final evader: their payoff (low:
    /// the evader can be exploited).
    pub pursuer_best_response: f64,
}

/// Everything measured for one seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedResult {
    /// The seed of every learner of this result.
    pub seed: u64,
    /// The evader learning against knowledge control: SK-FACL, pure FACL.
    pub evader_runs: Vec<EvaderRun>,
    /// Knowledge control's payoff against this seed's learned (SK-FACL) evader.
    pub kc_payoff: f64,
    /// Pursuers retrained against that evader: SK-FACL, FACL (line of sight),
    /// FACL (absolute).
    pub pursuer_runs: Vec<PursuerRun>,
    /// Self-play.
    pub selfplay: SelfPlaySummary,
    /// The cross table: `cross[i][j]` is pursuer policy `i` against evader policy
    /// `j` ([`PURSUER_POLICIES`], [`EVADER_POLICIES`]) on the held-out starts: mean
    /// payoff and the number of starts on which the evader reached its goal.
    pub cross: Vec<Vec<(f64, usize)>>,
    /// Trajectories of the seed's matchups on the duel's own start ([`MATCHUPS`]).
    #[serde(skip)]
    pub trajectories: Vec<Trajectory>,
}

/// The pursuer policies of the cross table.
pub const PURSUER_POLICIES: [&str; 4] = [
    "KC",
    "SK-FACL vs straight",
    "SK-FACL vs learned",
    "self-play",
];
/// The evader policies of the cross table.
pub const EVADER_POLICIES: [&str; 5] = [
    "straight",
    "goal-seeking",
    "smart",
    "learned vs KC",
    "self-play",
];
/// The matchups drawn in the trajectory figure.
pub const MATCHUPS: [&str; 4] = [
    "KC vs goal-seeking",
    "KC vs learned evader",
    "retrained SK-FACL vs learned evader",
    "self-play: final vs final",
];

/// A two-leg detour against knowledge control found by a grid search: the
/// reference for what an evader can get in the duel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Detour {
    /// Heading of the first leg (rad).
    pub heading: f64,
    /// Duration of the first leg (s).
    pub first: f64,
    /// Duration of the mirrored second leg (s), after which it heads for the goal.
    pub second: f64,
    /// Its payoff.
    pub payoff: f64,
}

/// What [`two_sided`] measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TwoSided {
    /// Seeds.
    pub seeds: usize,
    /// Evader training episodes.
    pub evader_episodes: usize,
    /// Pursuer training episodes.
    pub pursuer_episodes: usize,
    /// Greedy evaluation period of the pursuers' runs.
    pub pursuer_eval_every: usize,
    /// Self-play rounds and episodes per round.
    pub rounds: (usize, usize),
    /// Best-response training episodes.
    pub best_response_episodes: usize,
    /// Held-out starts.
    pub held_out: usize,
    /// Knowledge control against the goal-seeking evader: the payoff.
    pub kc_vs_goal_seeking: f64,
    /// The best two-leg detour against knowledge control.
    pub detour: Detour,
    /// Per seed.
    pub results: Vec<SeedResult>,
    /// The files written, relative to the output directory.
    pub files: Vec<String>,
}

fn experiment(id: &str, source: sk_facl::Error) -> Error {
    Error::Experiment {
        id: id.to_owned(),
        source: Box::new(source),
    }
}

fn game(scenario: Scenario) -> Result<PursuitGame, sk_facl::Error> {
    Ok(PursuitGame::new(scenario)?)
}

fn controlled(scenario: &Scenario) -> Scenario {
    scenario
        .clone()
        .with_evader_behaviour(BehaviourSpec::Controlled)
}

fn knowledge_control() -> Result<Agent, sk_facl::Error> {
    LearningConfig::project_default().build(Method::KnowledgeControl, apollonius(), 2, 0)
}

fn pursuers(method: Method, seed: u64) -> Result<Agent, sk_facl::Error> {
    LearningConfig::project_default().build(method, apollonius(), 2, seed)
}

fn evader(method: Method, seed: u64) -> Result<EvaderAgent, sk_facl::Error> {
    // The configuration this study was measured with (goal-seeking guide, the
    // predicted-miss reward, sigma 0.05); `skfacl selfplay` and `train --side evader`
    // use the evader's default.
    Ok(EvaderLearningConfig::predicted_miss()
        .build(method, Guide::PurePursuit, 1, seed)?
        .with_first_agent(2))
}

fn payoff(m: &EpisodeMetrics) -> f64 {
    m.evader.and_then(|e| e.payoff).unwrap_or(f64::NAN)
}

fn reached(m: &EpisodeMetrics) -> bool {
    m.evader.is_some_and(|e| e.reached_goal())
}

fn curve(report: &TeamsReport) -> Curve {
    report
        .evaluations
        .iter()
        .map(|e| (e.episode, payoff(&e.metrics)))
        .collect()
}

/// One side learning against the other, frozen, in the duel with a controlled
/// evader.
fn duel_train(
    pursuer_team: &mut dyn Team<Observation>,
    evader_team: &mut dyn Team<Observation>,
    learner: Side,
    episodes: usize,
    eval_every: usize,
    seed: u64,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<TeamsReport, sk_facl::Error> {
    let mut g = game(controlled(&Scenario::duel()))?;
    let mode = |side: Side| {
        if side == learner {
            Mode::Train
        } else {
            Mode::Greedy
        }
    };
    let mut teams = [
        Entry {
            team: pursuer_team,
            mode: mode(Side::Pursuers),
        },
        Entry {
            team: evader_team,
            mode: mode(Side::Evader),
        },
    ];
    let config = TrainConfig {
        episodes,
        env_seed: seed,
        eval_every: Some(eval_every),
        eval_seed: 0,
    };
    train_teams(&mut g, &mut teams, &config, |_| progress(1))
}

/// One greedy episode of the duel on `scenario` (the evader controlled by
/// `evader_team`, or the scenario's scripted evader), with its trajectory.
fn play(
    scenario: &Scenario,
    pursuer_team: &mut Agent,
    evader_team: Option<&mut EvaderAgent>,
    seed: u64,
) -> Result<(EpisodeMetrics, Trajectory), sk_facl::Error> {
    let (mut g, mut entries) = match evader_team {
        Some(e) => (
            game(controlled(scenario))?,
            vec![
                Entry {
                    team: pursuer_team as &mut dyn Team<Observation>,
                    mode: Mode::Greedy,
                },
                Entry {
                    team: e as &mut dyn Team<Observation>,
                    mode: Mode::Greedy,
                },
            ],
        ),
        None => (
            game(scenario.clone())?,
            vec![Entry {
                team: pursuer_team as &mut dyn Team<Observation>,
                mode: Mode::Greedy,
            }],
        ),
    };
    g.set_recording(true);
    let metrics = evaluate_teams(&mut g, &mut entries, seed)?;
    Ok((metrics, g.take_trajectory().unwrap_or_default()))
}

fn late_mean(values: &[f64]) -> f64 {
    let tail = &values[values.len() - values.len().div_ceil(10).min(values.len())..];
    tail.iter().sum::<f64>() / tail.len().max(1) as f64
}

fn run_seed(
    o: &TwoSidedOptions,
    seed: u64,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SeedResult, Error> {
    let id = |what: &str| format!("two-sided-{what}-s{seed}");
    let duel = Scenario::duel();
    let mut kc = knowledge_control().map_err(|e| experiment(&id("kc"), e))?;

    // The evader learns against knowledge control: SK-FACL, then pure FACL.
    let mut learned = evader(Method::SkFacl, seed).map_err(|e| experiment(&id("evader"), e))?;
    let mut evader_runs = Vec::new();
    for method in [Method::SkFacl, Method::Facl(FaclBase::Absolute)] {
        let tag = id(&format!("evader-{}", method.name()));
        let mut fresh = evader(method, seed).map_err(|e| experiment(&tag, e))?;
        let team = if method == Method::SkFacl {
            &mut learned
        } else {
            &mut fresh
        };
        let report = duel_train(
            &mut kc,
            team,
            Side::Evader,
            o.evader_episodes,
            o.evader_eval_every,
            seed,
            progress,
        )
        .map_err(|e| experiment(&tag, e))?;
        let last = report.evaluations.last().map(|e| &e.metrics);
        let evaluations = curve(&report);
        evader_runs.push(EvaderRun {
            method: method.name(),
            first_goal: evaluations.iter().find(|e| e.1 > 0.0).map(|e| e.0),
            evaluations,
            payoff: last.map_or(f64::NAN, payoff),
            reached_goal: last.is_some_and(reached),
            late_training_payoff: late_mean(&report.payoff),
        });
    }
    let kc_payoff = evader_runs[0].payoff;

    // The pursuers learn against the frozen learned evader.
    let mut pursuer_runs = Vec::new();
    let mut retrained = None;
    for method in [
        Method::SkFacl,
        Method::Facl(FaclBase::LineOfSight),
        Method::Facl(FaclBase::Absolute),
    ] {
        let tag = id(&format!("pursuers-{}", method.name()));
        let mut team = pursuers(method, seed).map_err(|e| experiment(&tag, e))?;
        let report = duel_train(
            &mut team,
            &mut learned,
            Side::Pursuers,
            o.pursuer_episodes,
            o.pursuer_eval_every,
            seed,
            progress,
        )
        .map_err(|e| experiment(&tag, e))?;
        let evaluations = curve(&report);
        let target = TARGET_FRACTION * kc_payoff;
        pursuer_runs.push(PursuerRun {
            method: method.name(),
            outcome: report
                .evaluations
                .last()
                .map_or("timed out", |e| outcome(&e.metrics)),
            payoff: evaluations.last().map_or(f64::NAN, |&(_, p)| p),
            episodes_to_target: evaluations
                .iter()
                .find(|&&(_, p)| p <= target)
                .map(|&(k, _)| k),
            evaluations,
        });
        if method == Method::SkFacl {
            retrained = Some(team);
        }
    }

    // SK-FACL pursuers trained against the straight-flying evader (the scripted
    // duel with a straight evader), for the cross table.
    let mut vs_straight =
        pursuers(Method::SkFacl, seed).map_err(|e| experiment(&id("vs-straight"), e))?;
    {
        let mut g = game(duel.clone().with_evader_behaviour(BehaviourSpec::Straight))
            .map_err(|e| experiment(&id("vs-straight"), e))?;
        let config = TrainConfig {
            episodes: o.pursuer_episodes,
            env_seed: seed,
            eval_every: None,
            eval_seed: 0,
        };
        train(&mut vs_straight, &mut g, &config, |_| progress(1))
            .map_err(|e| experiment(&id("vs-straight"), e))?;
    }

    // Self-play, the evader first, then a best response to each final policy.
    let tag = id("selfplay");
    let mut sp_pursuers = pursuers(Method::SkFacl, seed).map_err(|e| experiment(&tag, e))?;
    let mut sp_evader = evader(Method::SkFacl, seed).map_err(|e| experiment(&tag, e))?;
    let config = SelfPlayConfig {
        rounds: o.rounds,
        episodes: o.round_episodes,
        env_seed: seed,
        eval_seed: 0,
        first: Side::Evader,
        simultaneous: false,
    };
    let report = {
        let mut g = game(controlled(&duel)).map_err(|e| experiment(&tag, e))?;
        selfplay(&mut g, &mut sp_pursuers, &mut sp_evader, &config, |_| {
            progress(1);
        })
        .map_err(|e| experiment(&tag, e))?
    };
    let tag = id("best-response");
    let mut br_evader = evader(Method::SkFacl, seed).map_err(|e| experiment(&tag, e))?;
    let mut frozen = sp_pursuers.clone();
    let evader_br = duel_train(
        &mut frozen,
        &mut br_evader,
        Side::Evader,
        o.best_response_episodes,
        o.best_response_episodes,
        seed,
        progress,
    )
    .map_err(|e| experiment(&tag, e))?;
    let mut br_pursuers = pursuers(Method::SkFacl, seed).map_err(|e| experiment(&tag, e))?;
    let mut frozen = sp_evader.clone();
    let pursuer_br = duel_train(
        &mut br_pursuers,
        &mut frozen,
        Side::Pursuers,
        o.best_response_episodes,
        o.best_response_episodes,
        seed,
        progress,
    )
    .map_err(|e| experiment(&tag, e))?;
    let last_payoff = |r: &TeamsReport| {
        r.evaluations
            .last()
            .map_or(f64::NAN, |e| payoff(&e.metrics))
    };
    let selfplay = SelfPlaySummary {
        initial: Round::of("none", &report.initial),
        rounds: report
            .rounds
            .iter()
            .map(|r| Round::of(r.side.map_or("both", Side::name), &r.metrics))
            .collect(),
        evader_best_response: last_payoff(&evader_br),
        pursuer_best_response: last_payoff(&pursuer_br),
    };

    // The cross table on held-out starts.
    let tag = id("cross");
    let mut retrained = match retrained {
        Some(team) => team,
        None => pursuers(Method::SkFacl, seed).map_err(|e| experiment(&tag, e))?,
    };
    let noisy = duel.clone().with_start_noise(Some(HELD_OUT_NOISE));
    let scripted = [
        BehaviourSpec::Straight,
        BehaviourSpec::GoalSeeking,
        BehaviourSpec::Smart(SmartEvaderParams::case3()),
    ];
    let mut cross = Vec::new();
    {
        let pursuer_teams: [&mut Agent; 4] =
            [&mut kc, &mut vs_straight, &mut retrained, &mut sp_pursuers];
        for team in pursuer_teams {
            let mut row = Vec::new();
            for j in 0..EVADER_POLICIES.len() {
                let (mut sum, mut count) = (0.0, 0);
                for k in 0..o.held_out as u64 {
                    let start = HELD_OUT_SEED + k;
                    let (m, _) = match (scripted.get(j), j) {
                        (Some(behaviour), _) => play(
                            &noisy.clone().with_evader_behaviour(behaviour.clone()),
                            team,
                            None,
                            start,
                        ),
                        (None, 3) => play(&noisy, team, Some(&mut learned), start),
                        (None, _) => play(&noisy, team, Some(&mut sp_evader), start),
                    }
                    .map_err(|e| experiment(&tag, e))?;
                    sum += payoff(&m);
                    count += usize::from(reached(&m));
                }
                row.push((sum / o.held_out.max(1) as f64, count));
            }
            cross.push(row);
        }
    }

    // The matchups of the trajectory figure, on the duel's own start.
    let tag = id("trajectories");
    let trajectories = [
        play(&duel, &mut kc, None, 0),
        play(&duel, &mut kc, Some(&mut learned), 0),
        play(&duel, &mut retrained, Some(&mut learned), 0),
        play(&duel, &mut sp_pursuers, Some(&mut sp_evader), 0),
    ]
    .into_iter()
    .map(|r| r.map(|(_, t)| t))
    .collect::<Result<Vec<_>, _>>()
    .map_err(|e| experiment(&tag, e))?;

    Ok(SeedResult {
        seed,
        evader_runs,
        kc_payoff,
        pursuer_runs,
        selfplay,
        cross,
        trajectories,
    })
}

/// The best two-leg detour against knowledge control: fly `heading` for `first`
/// seconds, the heading mirrored about the goal course for `second` seconds, then
/// head for the goal; headings 0.25 + 0.03 k rad (k = -30..=30), first legs of 0 to
/// 150 s in steps of 5 s, second legs of 0, 20 and 40 s.
fn best_detour() -> Result<Detour, sk_facl::Error> {
    let mut kc = knowledge_control()?;
    let mut best = Detour {
        heading: 0.0,
        first: 0.0,
        second: 0.0,
        payoff: f64::NEG_INFINITY,
    };
    for k in -30..=30 {
        for leg in 0..=30 {
            for second in [0.0, 20.0, 40.0] {
                let heading = 0.25 + f64::from(k) * 0.03;
                let first = f64::from(leg) * 5.0;
                let detour = move |o: &Observation| {
                    let course = GoalSeeking.heading(o);
                    if o.time < first {
                        heading
                    } else if o.time < first + second {
                        2.0 * course - heading
                    } else {
                        course
                    }
                };
                let mut g = PursuitGame::with_evader_behaviour(Scenario::duel(), Box::new(detour))?;
                let m = sk_facl::evaluate(&mut kc, &mut g, 0, Mode::Greedy)?;
                let p = payoff(&m);
                if p > best.payoff {
                    best = Detour {
                        heading,
                        first,
                        second,
                        payoff: p,
                    };
                }
            }
        }
    }
    Ok(best)
}

/// Runs the study (every seed in parallel) and writes `two_sided.md`,
/// `two_sided.json` and the figures under `options.out`; returns the files
/// written.
///
/// # Errors
/// The first failing run, or a file that cannot be written.
pub fn two_sided(
    options: &TwoSidedOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<String>, Error> {
    std::fs::create_dir_all(&options.out).map_err(|source| Error::Io {
        path: options.out.clone(),
        source,
    })?;
    let results = (0..options.seeds as u64)
        .into_par_iter()
        .map(|seed| run_seed(options, seed, progress))
        .collect::<Result<Vec<_>, _>>()?;
    let kc_vs_goal_seeking = knowledge_control()
        .and_then(|mut kc| play(&Scenario::duel(), &mut kc, None, 0))
        .map(|(m, _)| payoff(&m))
        .map_err(|e| experiment("two-sided-kc", e))?;
    let detour = best_detour().map_err(|e| experiment("two-sided-detour", e))?;
    let mut study = TwoSided {
        seeds: options.seeds,
        evader_episodes: options.evader_episodes,
        pursuer_episodes: options.pursuer_episodes,
        pursuer_eval_every: options.pursuer_eval_every,
        rounds: (options.rounds, options.round_episodes),
        best_response_episodes: options.best_response_episodes,
        held_out: options.held_out,
        kc_vs_goal_seeking,
        detour,
        results,
        files: Vec::new(),
    };
    let mut files = write_figures(&study, &options.out)?;
    write_file(
        &options.out.join("two_sided_curves.csv"),
        curves_csv(&study).as_bytes(),
    )?;
    files.push("two_sided_curves.csv".into());
    files.push("two_sided.md".into());
    files.push("two_sided.json".into());
    study.files.clone_from(&files);
    write_file(
        &options.out.join("two_sided.md"),
        markdown(&study).as_bytes(),
    )?;
    let json = serde_json::to_vec_pretty(&study).map_err(Error::Json)?;
    write_file(&options.out.join("two_sided.json"), &json)?;
    Ok(files)
}

/// Every greedy evaluation of the learning runs: `seed,run,episode,payoff`, the run
/// named `evader-<method>` or `pursuers-<method>`.
fn curves_csv(s: &TwoSided) -> String {
    let mut csv = String::from("seed,run,episode,payoff\n");
    for r in &s.results {
        let runs = r
            .evader_runs
            .iter()
            .map(|run| ("evader", run.method, &run.evaluations))
            .chain(
                r.pursuer_runs
                    .iter()
                    .map(|run| ("pursuers", run.method, &run.evaluations)),
            );
        for (side, method, curve) in runs {
            for (episode, payoff) in curve {
                let _ = writeln!(csv, "{},{side}-{method},{episode},{payoff}", r.seed);
            }
        }
    }
    csv
}

/// Mean over seeds of the evaluation curves (same episodes in every seed).
fn mean_curve(curves: &[&Curve]) -> Vec<(f64, f64)> {
    let Some(first) = curves.first() else {
        return Vec::new();
    };
    (0..first.len())
        .map(|i| {
            let values: Vec<f64> = curves
                .iter()
                .filter_map(|c| c.get(i).map(|p| p.1))
                .collect();
            (first[i].0 as f64, mean_range(&values).0)
        })
        .collect()
}

fn flat(label: &str, y: f64, x_max: f64, color: usize) -> Series {
    Series::line(label, vec![(0.0, y), (x_max, y)], color)
}

fn write_figures(study: &TwoSided, out: &Path) -> Result<Vec<String>, Error> {
    let mut figures = FigureDir::create(out)?;
    let seeds = study.results.len();

    // Trajectories of seed 0's matchups, with the goal.
    if let Some(first) = study.results.first() {
        let goal = Scenario::duel().goal;
        let panels = first
            .trajectories
            .iter()
            .zip(MATCHUPS)
            .enumerate()
            .filter_map(|(i, (t, name))| {
                let figure = trajectory_stages(name, &tracks(t, &[]), &[]);
                let mut panel = figure.panels.into_iter().next()?;
                panel.title = format!(
                    "({}) {name}, {:.0} s",
                    char::from(b'a' + i as u8),
                    t.times.last().copied().unwrap_or(0.0)
                );
                if let Some(goal) = goal {
                    let at = (goal.position.x, goal.position.y);
                    panel
                        .annotations
                        .push(Annotation::marker(at, Marker::Square, GREY).with_text("goal"));
                    panel.include.push(at);
                }
                Some(panel)
            })
            .collect();
        figures.emit(
            "duel_trajectories",
            &Figure::new(
                "The duel: trajectories (seed 0, greedy)",
                panels,
                2,
                (600, 480),
            ),
        )?;
    }

    // Learning: the evader against KC, the pursuers against the learned evader.
    let evader_curve = |k: usize| {
        let curves: Vec<&Curve> = study
            .results
            .iter()
            .filter_map(|r| r.evader_runs.get(k).map(|run| &run.evaluations))
            .collect();
        mean_curve(&curves)
    };
    let mut evader_panel = Panel::new("(a) the evader learns against KC", "episode", "payoff");
    let x_max = study.evader_episodes as f64;
    evader_panel.series = vec![
        Series::line("SK-FACL evader", evader_curve(0), 1),
        Series::line("FACL evader (absolute base)", evader_curve(1), 2),
        flat("goal-seeking evader", study.kc_vs_goal_seeking, x_max, GREY),
    ];
    let pursuer_curve = |k: usize| {
        let curves: Vec<&Curve> = study
            .results
            .iter()
            .filter_map(|r| r.pursuer_runs.get(k).map(|run| &run.evaluations))
            .collect();
        mean_curve(&curves)
    };
    let kc_mean = mean_range(
        &study
            .results
            .iter()
            .map(|r| r.kc_payoff)
            .collect::<Vec<_>>(),
    )
    .0;
    let x_max = study.pursuer_episodes as f64;
    let mut pursuer_panel = Panel::new(
        "(b) the pursuers learn against that evader",
        "episode",
        "payoff",
    );
    pursuer_panel.series = vec![
        Series::line("SK-FACL pursuers", pursuer_curve(0), 1),
        Series::line("FACL pursuers (line of sight)", pursuer_curve(1), 2),
        Series::line("FACL pursuers (absolute)", pursuer_curve(2), 3),
        flat("KC", kc_mean, x_max, GREY),
        flat("0.7 x KC", TARGET_FRACTION * kc_mean, x_max, 4),
    ];
    figures.emit(
        "duel_learning",
        &Figure::new(
            format!("The duel: greedy payoff while learning (mean of {seeds} seeds)"),
            vec![evader_panel, pursuer_panel],
            2,
            (640, 460),
        ),
    )?;

    // Self-play: payoff and miss after every round, one line per seed.
    let mut payoffs = Panel::new("(a) payoff", "round (0: before the first)", "payoff");
    let mut misses = Panel::new(
        "(b) the evader's miss from the nearest pursuer",
        "round (0: before the first)",
        "miss",
    );
    for (i, r) in study.results.iter().enumerate() {
        let games = || {
            std::iter::once(&r.selfplay.initial)
                .chain(&r.selfplay.rounds)
                .enumerate()
        };
        let label = format!("seed {}", r.seed);
        payoffs.series.push(
            Series::line(
                label.clone(),
                games().map(|(k, g)| (k as f64, g.payoff)).collect(),
                1 + i,
            )
            .with_marker(Marker::Circle),
        );
        misses.series.push(
            Series::line(
                label,
                games().map(|(k, g)| (k as f64, g.miss)).collect(),
                1 + i,
            )
            .with_marker(Marker::Circle),
        );
    }
    misses.log_y = true;
    figures.emit(
        "duel_selfplay",
        &Figure::new(
            "The duel: self-play, the evader learning in odd rounds, the pursuers in even ones",
            vec![payoffs, misses],
            2,
            (600, 460),
        ),
    )?;
    Ok(figures.into_files())
}

fn markdown(s: &TwoSided) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# The two-sided game: measurements\n\nWritten by `skfacl two-sided`. Preset `duel`; \
         {} seeds. The evader learns for {} episodes, the pursuers for {}; self-play runs {} \
         rounds of {} episodes (the evader first); best responses learn for {} episodes; the \
         cross table plays {} held-out starts (every start position perturbed by up to ±{} per \
         axis, every heading by up to ±{} rad). Payoffs are greedy; ranges are over seeds.\n",
        s.seeds,
        s.evader_episodes,
        s.pursuer_episodes,
        s.rounds.0,
        s.rounds.1,
        s.best_response_episodes,
        s.held_out,
        HELD_OUT_NOISE.position,
        HELD_OUT_NOISE.heading
    );

    let _ = writeln!(
        md,
        "## The evader learns against knowledge-control pursuers\n\n\
         | evader | payoff | × goal-seeking | reached the goal | first reached it (episode) | \
         late training payoff |\n|---|---:|---:|---:|---:|---:|\n\
         | goal-seeking (scripted) | {:.1} | 1.00 | yes | — | — |",
        s.kc_vs_goal_seeking
    );
    for (k, label) in ["SK-FACL", "FACL (absolute base)"].iter().enumerate() {
        let runs: Vec<&EvaderRun> = s
            .results
            .iter()
            .filter_map(|r| r.evader_runs.get(k))
            .collect();
        let payoffs: Vec<f64> = runs.iter().map(|r| r.payoff).collect();
        let late: Vec<f64> = runs.iter().map(|r| r.late_training_payoff).collect();
        let first: Vec<f64> = runs
            .iter()
            .filter_map(|r| r.first_goal.map(|e| e as f64))
            .collect();
        let first = if first.is_empty() {
            format!("never (0/{} seeds)", runs.len())
        } else {
            fmt_count_range(&first, runs.len())
        };
        let _ = writeln!(
            md,
            "| {label} | {} | {:.2} | {}/{} | {first} | {} |",
            fmt_range(&payoffs),
            mean_range(&payoffs).0 / s.kc_vs_goal_seeking,
            runs.iter().filter(|r| r.reached_goal).count(),
            runs.len(),
            fmt_range(&late)
        );
    }
    let d = s.detour;
    let _ = writeln!(
        md,
        "| two-leg detour (grid search, reference) | {:.1} | {:.2} | yes | — | — |\n\n\
         The detour flies {:.2} rad for {:.0} s, the mirrored heading for {:.0} s, then heads \
         for the goal.\n",
        d.payoff,
        d.payoff / s.kc_vs_goal_seeking,
        d.heading,
        d.first,
        d.second
    );

    let _ = writeln!(
        md,
        "## The pursuers learn against that evader\n\nKnowledge control's payoff against each \
         seed's learned (SK-FACL) evader, the learners' final payoff (c: the evader was \
         captured, t: it timed out), and the first evaluation \
         (every {} episodes) at which the payoff was at most {TARGET_FRACTION} × knowledge \
         control's.\n",
        s.pursuer_eval_every
    );
    let _ = write!(md, "| seed | KC |");
    let methods: Vec<&str> = s
        .results
        .first()
        .map(|r| r.pursuer_runs.iter().map(|p| p.method).collect())
        .unwrap_or_default();
    for m in &methods {
        let _ = write!(md, " {m} payoff | {m} episodes to 0.7 × KC |");
    }
    let _ = write!(md, "\n|---|---:|");
    for _ in &methods {
        md.push_str("---:|---:|");
    }
    md.push('\n');
    let episodes =
        |e: Option<usize>| e.map_or_else(|| format!("> {}", s.pursuer_episodes), |k| k.to_string());
    for r in &s.results {
        let _ = write!(md, "| {} | {:.1} |", r.seed, r.kc_payoff);
        for p in &r.pursuer_runs {
            let mark = match p.outcome {
                "captured" => " (c)",
                "timed out" => " (t)",
                _ => "",
            };
            let _ = write!(
                md,
                " {:.1}{mark} | {} |",
                p.payoff,
                episodes(p.episodes_to_target)
            );
        }
        md.push('\n');
    }
    let _ = write!(
        md,
        "| mean | {:.1} |",
        mean_range(&s.results.iter().map(|r| r.kc_payoff).collect::<Vec<_>>()).0
    );
    for k in 0..methods.len() {
        let runs: Vec<&PursuerRun> = s
            .results
            .iter()
            .filter_map(|r| r.pursuer_runs.get(k))
            .collect();
        let payoffs: Vec<f64> = runs.iter().map(|p| p.payoff).collect();
        let reached: Vec<f64> = runs
            .iter()
            .filter_map(|p| p.episodes_to_target.map(|e| e as f64))
            .collect();
        let _ = write!(
            md,
            " {:.1} | {} ({}/{} seeds) |",
            mean_range(&payoffs).0,
            if reached.is_empty() {
                "—".to_owned()
            } else {
                format!("{:.0}", mean_range(&reached).0)
            },
            reached.len(),
            runs.len()
        );
    }
    md.push_str("\n\n");

    let _ = writeln!(
        md,
        "## Self-play\n\nGreedy payoff before the first round and after every round (E: the \
         evader learned, P: the pursuers), then the best responses to the final policies: a \
         fresh SK-FACL evader against the final pursuers, fresh SK-FACL pursuers against the \
         final evader. A payoff of 0 is marked c (captured) or t (timed out: the evader did not \
         reach its goal by the horizon), with the evader's miss from the nearest pursuer.\n"
    );
    let rounds = s.results.first().map_or(0, |r| r.selfplay.rounds.len());
    let _ = write!(md, "| seed | before |");
    for k in 0..rounds {
        let side = s
            .results
            .first()
            .and_then(|r| r.selfplay.rounds.get(k))
            .map_or("?", |r| match r.side {
                "evader" => "E",
                "pursuers" => "P",
                _ => "E+P",
            });
        let _ = write!(md, " {} ({side}) |", k + 1);
    }
    md.push_str(" evader best response | pursuer best response |\n|---|---:|");
    for _ in 0..rounds {
        md.push_str("---:|");
    }
    md.push_str("---:|---:|\n");
    let cell = |g: &Round| match g.outcome {
        "goal" => format!("{:.1}", g.payoff),
        "captured" => format!("0 (c, {:.1})", g.miss),
        _ => format!("0 (t, {:.0})", g.miss),
    };
    for r in &s.results {
        let _ = write!(md, "| {} | {} |", r.seed, cell(&r.selfplay.initial));
        for g in &r.selfplay.rounds {
            let _ = write!(md, " {} |", cell(g));
        }
        let _ = writeln!(
            md,
            " {:.1} | {:.1} |",
            r.selfplay.evader_best_response, r.selfplay.pursuer_best_response
        );
    }
    md.push('\n');

    let _ = writeln!(
        md,
        "## Cross table\n\nMean payoff over the {} held-out starts and {} seeds (each seed's \
         policies), and the share of games in which the evader reached its goal uncaptured.\n",
        s.held_out, s.seeds
    );
    table_head(&mut md, "pursuers \\ evader", &EVADER_POLICIES);
    let games = (s.held_out * s.results.len()).max(1) as f64;
    for (i, p) in PURSUER_POLICIES.iter().enumerate() {
        let _ = write!(md, "| {p} |");
        for j in 0..EVADER_POLICIES.len() {
            let cells: Vec<(f64, usize)> = s
                .results
                .iter()
                .filter_map(|r| r.cross.get(i).and_then(|row| row.get(j)).copied())
                .collect();
            let mean = cells.iter().map(|c| c.0).sum::<f64>() / cells.len().max(1) as f64;
            let reached = cells.iter().map(|c| c.1).sum::<usize>() as f64 / games;
            let _ = write!(md, " {mean:.1} ({:.0} %) |", 100.0 * reached);
        }
        md.push('\n');
    }
    md
}
