//! The reproduction of the paper's section 5: every case, figure and number, run in
//! parallel and deterministically, written to an output directory.
//!
//! [`reproduce`] builds a list of independent runs ([`Job`]s), runs them with rayon
//! (each run is fixed by its own seed, and results are collected in list order, so
//! the output is the same whatever the thread count), then writes `summary.json`,
//! `summary.md`, CSV files and the figures.

use crate::Error;
use crate::atomic::write_atomic;
use crate::plot::{
    AgentTrack, Marker, Series, learning_curves, render, sweep_plot, trajectory_stages,
};
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    FaclBase, LearningConfig, Method, Mode, TrainConfig, apollonius, evaluate_with_trajectory,
    train,
};
use skfacl_pursuit_game::{DvReading, EpisodeMetrics, PursuitGame, Scenario, Trajectory};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Which learning configuration a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConfigName {
    /// The paper's hyperparameters and eq. (25) ([`LearningConfig::paper`]).
    Paper,
    /// The project's default ([`LearningConfig::project_default`]).
    Default,
}

impl ConfigName {
    /// The configuration.
    pub fn config(self) -> LearningConfig {
        match self {
            ConfigName::Paper => LearningConfig::paper(),
            ConfigName::Default => LearningConfig::project_default(),
        }
    }

    /// `paper` or `default`.
    pub fn name(self) -> &'static str {
        match self {
            ConfigName::Paper => "paper",
            ConfigName::Default => "default",
        }
    }
}

/// Sizes of a reproduction.
#[derive(Debug, Clone, PartialEq)]
pub struct ReproduceOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Training episodes per learning run (the paper: 50,000).
    pub episodes: usize,
    /// Learning seeds per method in Case 2.
    pub seeds: usize,
    /// Seeds (perturbed starts) per point of the Fig. 17 sweep.
    pub sweep_seeds: usize,
    /// Greedy evaluations per training run (for the learning curves).
    pub evaluations: usize,
}

impl ReproduceOptions {
    /// The full reproduction: 50,000 episodes, 3 seeds, 3 sweep seeds.
    pub fn full(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            episodes: 50_000,
            seeds: 3,
            sweep_seeds: 3,
            evaluations: 100,
        }
    }

    /// A quick run for CI and a first look: 400 episodes, 2 seeds.
    pub fn quick(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            episodes: 400,
            seeds: 2,
            sweep_seeds: 2,
            evaluations: 20,
        }
    }
}

/// One independent run of the reproduction.
#[derive(Debug, Clone)]
pub struct Job {
    /// Unique id, also the stem of its files.
    pub id: String,
    /// `case1`, `case2`, `case3` or `fig17`.
    pub case: &'static str,
    /// The scenario (speed error included).
    pub scenario: Scenario,
    /// The method.
    pub method: Method,
    /// Learning configuration (`None` for knowledge control).
    pub config: Option<ConfigName>,
    /// Learning seed.
    pub seed: u64,
    /// Training episodes (0 for knowledge control).
    pub episodes: usize,
    /// Greedy evaluation period during training.
    pub eval_every: Option<usize>,
    /// Keep the final greedy trajectory.
    pub record: bool,
}

/// Per-pursuer result of a greedy evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PursuerResult {
    /// Sampled minimum distance (at the step instants).
    pub min_distance: f64,
    /// Exact closest approach between the step instants.
    pub min_distance_exact: f64,
    /// Time of the sampled minimum (s).
    pub time_of_min: f64,
    /// Capture time, if a capture distance was set and reached.
    pub captured_at: Option<f64>,
}

fn pursuer_results(m: &EpisodeMetrics) -> Vec<PursuerResult> {
    m.pursuers
        .iter()
        .map(|p| PursuerResult {
            min_distance: p.min_distance,
            min_distance_exact: p.min_distance_exact,
            time_of_min: p.time_of_min,
            captured_at: p.captured_at,
        })
        .collect()
}

/// A greedy evaluation during training.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvaluationPoint {
    /// Training episodes completed.
    pub episode: usize,
    /// Sampled minimum distance per pursuer.
    pub min_distance: Vec<f64>,
    /// Exact closest approach per pursuer.
    pub min_distance_exact: Vec<f64>,
}

/// The result of one [`Job`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    /// The job's id.
    pub id: String,
    /// The job's case.
    pub case: &'static str,
    /// Method name (`kc`, `sk-facl`, `facl-los`, `facl-abs`).
    pub method: &'static str,
    /// Configuration name, for learning methods.
    pub config: Option<ConfigName>,
    /// Delta v reading.
    pub reading: DvReading,
    /// Delta v fraction.
    pub dv: f64,
    /// Learning seed.
    pub seed: u64,
    /// Training episodes.
    pub episodes: usize,
    /// Greedy evaluation after training.
    pub pursuers: Vec<PursuerResult>,
    /// Greedy evaluations during training.
    pub evaluations: Vec<EvaluationPoint>,
    /// Training-episode minimum distance per pursuer, averaged over blocks of
    /// `curve_block` episodes.
    pub curve: Vec<Vec<f64>>,
    /// Episodes per block of `curve`.
    pub curve_block: usize,
    /// The final greedy trajectory, when recorded.
    #[serde(skip)]
    pub trajectory: Option<Trajectory>,
}

/// Number of points kept of a training curve.
const CURVE_POINTS: usize = 500;

/// Runs one job; `progress` is called with the number of episodes just finished.
///
/// # Errors
/// [`Error::Experiment`] naming the job.
pub fn run_job(job: &Job, progress: &(dyn Fn(u64) + Sync)) -> Result<RunResult, Error> {
    let wrap = |source: sk_facl::Error| Error::Experiment {
        id: job.id.clone(),
        source: Box::new(source),
    };
    let mut game = PursuitGame::new(job.scenario.clone()).map_err(|e| wrap(e.into()))?;
    let config = job.config.unwrap_or(ConfigName::Paper).config();
    let pursuers = job.scenario.pursuers.len();
    let mut agent = config
        .build(job.method, apollonius(), pursuers, job.seed)
        .map_err(wrap)?;
    let mut evaluations = Vec::new();
    let mut curve = vec![Vec::new(); pursuers];
    let curve_block = (job.episodes / CURVE_POINTS).max(1);
    if job.method.learns() && job.episodes > 0 {
        let train_config = TrainConfig {
            episodes: job.episodes,
            env_seed: job.seed,
            eval_every: job.eval_every,
            eval_seed: 0,
        };
        let report_every = (job.episodes / 100).max(1);
        let report = train(&mut agent, &mut game, &train_config, |p| {
            if p.done % report_every == 0 || p.done == p.total {
                let chunk = if p.done % report_every == 0 {
                    report_every
                } else {
                    p.done % report_every
                };
                progress(chunk as u64);
            }
        })
        .map_err(wrap)?;
        evaluations = report
            .evaluations
            .iter()
            .map(|e| EvaluationPoint {
                episode: e.episode,
                min_distance: e.metrics.pursuers.iter().map(|p| p.min_distance).collect(),
                min_distance_exact: e
                    .metrics
                    .pursuers
                    .iter()
                    .map(|p| p.min_distance_exact)
                    .collect(),
            })
            .collect();
        for (i, c) in report.curve.min_distance.iter().enumerate() {
            curve[i] = c
                .chunks(curve_block)
                .map(|b| b.iter().sum::<f64>() / b.len() as f64)
                .collect();
        }
    }
    let (metrics, trajectory) =
        evaluate_with_trajectory(&mut agent, &mut game, 0, Mode::Greedy).map_err(wrap)?;
    Ok(RunResult {
        id: job.id.clone(),
        case: job.case,
        method: job.method.name(),
        config: job
            .method
            .learns()
            .then_some(job.config.unwrap_or(ConfigName::Paper)),
        reading: job.scenario.delta_v.reading,
        dv: job.scenario.delta_v.fraction,
        seed: job.seed,
        episodes: if job.method.learns() { job.episodes } else { 0 },
        pursuers: pursuer_results(&metrics),
        evaluations,
        curve,
        curve_block,
        trajectory: job.record.then_some(trajectory),
    })
}

/// Deterministic perturbation of every start position (uniform in `+-position`) and
/// heading (`+-heading` rad) from `seed` (SplitMix64): what varies between the seeds
/// of the Fig. 17 sweep.
pub fn perturbed(scenario: &Scenario, seed: u64, position: f64, heading: f64) -> Scenario {
    let mut state = seed ^ 0xA076_1D64_78BD_642F;
    let mut uniform = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        // 53 random bits -> [-1, 1).
        2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    };
    let mut s = scenario.clone();
    s.evader.position.x += position * uniform();
    s.evader.position.y += position * uniform();
    s.evader.heading += heading * uniform();
    for p in &mut s.pursuers {
        p.position.x += position * uniform();
        p.position.y += position * uniform();
        p.heading += heading * uniform();
    }
    s
}

/// Position perturbation of the Fig. 17 seeds (per axis).
pub const SWEEP_POSITION_NOISE: f64 = 100.0;
/// Heading perturbation of the Fig. 17 seeds (rad).
pub const SWEEP_HEADING_NOISE: f64 = 0.05;
/// Delta v values of the Fig. 17 sweep.
pub const SWEEP_DV: [f64; 7] = [0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30];

/// Every job of the reproduction, in a fixed order.
pub fn jobs(options: &ReproduceOptions) -> Vec<Job> {
    let episodes = options.episodes;
    let eval_every = Some((episodes / options.evaluations.max(1)).max(1));
    let mut jobs = Vec::new();
    let kc = |id: &str, case: &'static str, scenario: Scenario, record: bool| Job {
        id: id.to_owned(),
        case,
        scenario,
        method: Method::KnowledgeControl,
        config: None,
        seed: 0,
        episodes: 0,
        eval_every: None,
        record,
    };
    let learn =
        |id: String, case: &'static str, scenario: Scenario, method, config, seed, record| Job {
            id,
            case,
            scenario,
            method,
            config: Some(config),
            seed,
            episodes,
            eval_every,
            record,
        };
    let configs = [ConfigName::Paper, ConfigName::Default];
    let learning_methods = [
        Method::SkFacl,
        Method::Facl(FaclBase::LineOfSight),
        Method::Facl(FaclBase::Absolute),
    ];

    // Case 1 (Figs. 9, 10): knowledge control without and with the speed error.
    jobs.push(kc("case1-kc-dv0", "case1", Scenario::case1(), true));
    jobs.push(kc(
        "case1-kc-dv30",
        "case1",
        Scenario::case1().with_speed_error(DvReading::Actuation, 0.3),
        true,
    ));

    // Case 2 (Figs. 11-15), with every Delta v reading side by side.
    for reading in [
        DvReading::Actuation,
        DvReading::EstimateOwn,
        DvReading::EstimateEvader,
    ] {
        let scenario = Scenario::case2().with_speed_error(reading, 0.3);
        let tag = reading_tag(reading);
        jobs.push(kc(
            &format!("case2-{tag}-kc"),
            "case2",
            scenario.clone(),
            true,
        ));
        for config in configs {
            let methods: &[Method] = if reading == DvReading::Actuation {
                &learning_methods
            } else {
                &[Method::SkFacl]
            };
            for &method in methods {
                let seeds = if reading == DvReading::Actuation {
                    options.seeds
                } else {
                    1
                };
                for seed in 0..seeds as u64 {
                    let id = format!("case2-{tag}-{}-{}-s{seed}", method.name(), config.name());
                    jobs.push(learn(
                        id,
                        "case2",
                        scenario.clone(),
                        method,
                        config,
                        seed,
                        seed == 0,
                    ));
                }
            }
        }
    }

    // Case 3 (Fig. 16): the smart evader.
    jobs.push(kc("case3-kc", "case3", Scenario::case3(), true));
    for config in configs {
        let id = format!("case3-sk-facl-{}-s0", config.name());
        jobs.push(learn(
            id,
            "case3",
            Scenario::case3(),
            Method::SkFacl,
            config,
            0,
            true,
        ));
    }

    // Fig. 17: P1's minimum distance against Delta v, over perturbed starts.
    for seed in 0..options.sweep_seeds as u64 {
        let start = perturbed(
            &Scenario::case2(),
            seed,
            SWEEP_POSITION_NOISE,
            SWEEP_HEADING_NOISE,
        );
        for dv in SWEEP_DV {
            let scenario = start.clone().with_speed_error(DvReading::Actuation, dv);
            jobs.push(kc(
                &format!("fig17-kc-dv{:02}-s{seed}", (dv * 100.0).round()),
                "fig17",
                scenario,
                false,
            ));
        }
        for config in configs {
            let scenario = start.clone().with_speed_error(DvReading::Actuation, 0.3);
            let id = format!("fig17-sk-facl-{}-dv30-s{seed}", config.name());
            jobs.push(learn(
                id,
                "fig17",
                scenario,
                Method::SkFacl,
                config,
                seed,
                false,
            ));
        }
    }
    jobs
}

fn reading_tag(reading: DvReading) -> &'static str {
    match reading {
        DvReading::Actuation => "actuation",
        DvReading::EstimateOwn => "estimate-own",
        DvReading::EstimateEvader => "estimate-evader",
    }
}

/// Total training episodes of a job list (for a progress bar).
pub fn total_episodes(jobs: &[Job]) -> u64 {
    jobs.iter()
        .filter(|j| j.method.learns())
        .map(|j| j.episodes as u64)
        .sum()
}

/// Everything a reproduction wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reproduction {
    /// Episodes per learning run.
    pub episodes: usize,
    /// Learning seeds in Case 2.
    pub seeds: usize,
    /// Seeds per Fig. 17 point.
    pub sweep_seeds: usize,
    /// Every run, in job order.
    pub runs: Vec<RunResult>,
    /// The paper's numbers next to ours.
    pub comparison: Vec<Comparison>,
    /// Files written (relative to the output directory).
    pub files: Vec<String>,
}

/// One number the paper reports, and ours.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// What is compared.
    pub quantity: String,
    /// Where the paper reports it.
    pub source: &'static str,
    /// The paper's value.
    pub paper: f64,
    /// Ours, sampled at the step instants (mean over seeds where there are several).
    pub ours: f64,
    /// Ours, exact closest approach.
    pub ours_exact: f64,
    /// Range of ours over seeds, where there are several.
    pub ours_range: Option<(f64, f64)>,
    /// The readings behind ours.
    pub reading: String,
}

/// Runs every job (in parallel) and writes the results under `options.out`.
///
/// # Errors
/// The first failing run, or a file that cannot be written.
pub fn reproduce(
    options: &ReproduceOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Reproduction, Error> {
    std::fs::create_dir_all(&options.out).map_err(|source| Error::Io {
        path: options.out.clone(),
        source,
    })?;
    let jobs = jobs(options);
    let runs = jobs
        .par_iter()
        .map(|job| run_job(job, progress))
        .collect::<Result<Vec<_>, _>>()?;
    let comparison = compare(&runs);
    let mut repro = Reproduction {
        episodes: options.episodes,
        seeds: options.seeds,
        sweep_seeds: options.sweep_seeds,
        runs,
        comparison,
        files: Vec::new(),
    };
    let mut files = write_figures(&repro, &options.out)?;
    files.extend(write_tables(&repro, &options.out)?);
    files.push("summary.md".into());
    files.push("summary.json".into());
    repro.files = files;
    let json = serde_json::to_vec_pretty(&repro).map_err(Error::Json)?;
    write_file(&options.out.join("summary.json"), &json)?;
    write_file(
        &options.out.join("summary.md"),
        summary_markdown(&repro).as_bytes(),
    )?;
    Ok(repro)
}

pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_atomic(path, bytes).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })
}

fn find<'a>(runs: &'a [RunResult], id: &str) -> Option<&'a RunResult> {
    runs.iter().find(|r| r.id == id)
}

pub(crate) fn mean_range(values: &[f64]) -> (f64, (f64, f64)) {
    let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean, (lo, hi))
}

/// The paper's numbers (section 5) next to ours.
pub fn compare(runs: &[RunResult]) -> Vec<Comparison> {
    let mut out = Vec::new();
    let mut single = |quantity: &str,
                      source: &'static str,
                      paper: f64,
                      id: &str,
                      pursuer: usize,
                      reading: &str| {
        if let Some(r) = find(runs, id) {
            out.push(Comparison {
                quantity: quantity.to_owned(),
                source,
                paper,
                ours: r.pursuers[pursuer].min_distance,
                ours_exact: r.pursuers[pursuer].min_distance_exact,
                ours_range: None,
                reading: reading.to_owned(),
            });
        }
    };
    single(
        "Case 1, KC, no error: min distance P0",
        "Fig. 9d",
        12.4,
        "case1-kc-dv0",
        0,
        "dv = 0",
    );
    single(
        "Case 1, KC, no error: min distance P1",
        "Fig. 9d",
        23.0,
        "case1-kc-dv0",
        1,
        "dv = 0",
    );
    single(
        "Case 1, KC, dv = 30 %: min distance P0",
        "Fig. 10d",
        155.6,
        "case1-kc-dv30",
        0,
        "actuation",
    );
    single(
        "Case 1, KC, dv = 30 %: min distance P1",
        "Fig. 10d",
        112.7,
        "case1-kc-dv30",
        1,
        "actuation",
    );
    let mut seeded = |quantity: String,
                      source: &'static str,
                      paper: f64,
                      prefix: &str,
                      pursuer: usize,
                      reading: &str| {
        let chosen: Vec<&RunResult> = runs.iter().filter(|r| r.id.starts_with(prefix)).collect();
        if chosen.is_empty() {
            return;
        }
        let sampled: Vec<f64> = chosen
            .iter()
            .map(|r| r.pursuers[pursuer].min_distance)
            .collect();
        let exact: Vec<f64> = chosen
            .iter()
            .map(|r| r.pursuers[pursuer].min_distance_exact)
            .collect();
        let (mean, range) = mean_range(&sampled);
        out.push(Comparison {
            quantity,
            source,
            paper,
            ours: mean,
            ours_exact: mean_range(&exact).0,
            ours_range: (chosen.len() > 1).then_some(range),
            reading: reading.to_owned(),
        });
    };
    for config in [ConfigName::Paper, ConfigName::Default] {
        let c = config.name();
        for (pursuer, sk, facl) in [(0, 23.0, 285.1), (1, 34.5, 123.3)] {
            seeded(
                format!("Case 2, SK-FACL after training: min distance P{pursuer}"),
                "Fig. 15 / text",
                sk,
                &format!("case2-actuation-sk-facl-{c}-"),
                pursuer,
                &format!("actuation, {c} config"),
            );
            seeded(
                format!(
                    "Case 2, FACL (line-of-sight base) after training: min distance P{pursuer}"
                ),
                "Fig. 15 / text",
                facl,
                &format!("case2-actuation-facl-los-{c}-"),
                pursuer,
                &format!("actuation, {c} config"),
            );
            seeded(
                format!("Case 2, FACL (absolute base) after training: min distance P{pursuer}"),
                "Fig. 15 / text",
                facl,
                &format!("case2-actuation-facl-abs-{c}-"),
                pursuer,
                &format!("actuation, {c} config"),
            );
        }
    }
    seeded(
        "Fig. 17, KC, dv = 0: min distance P1 (mean; paper range 34.0-74.4)".into(),
        "Fig. 17",
        34.0,
        "fig17-kc-dv00-",
        1,
        "perturbed starts",
    );
    seeded(
        "Fig. 17, KC, dv = 30 %: min distance P1 (mean; paper range 220.6-256.0)".into(),
        "Fig. 17",
        220.6,
        "fig17-kc-dv30-",
        1,
        "actuation, perturbed starts",
    );
    for config in [ConfigName::Paper, ConfigName::Default] {
        let c = config.name();
        seeded(
            format!(
                "Fig. 17, SK-FACL, dv = 30 %: min distance P1 (mean; paper range 1.1-63.7), {c} config"
            ),
            "Fig. 17",
            31.8,
            &format!("fig17-sk-facl-{c}-dv30-"),
            1,
            &format!("actuation, perturbed starts, {c} config"),
        );
    }
    out
}

pub(crate) fn tracks(t: &Trajectory, evader_events: &[(usize, String)]) -> Vec<AgentTrack> {
    let mut out = Vec::new();
    let mut evader = AgentTrack::new(
        "E0",
        t.evader
            .iter()
            .map(|p| (p.position.x, p.position.y))
            .collect(),
        true,
    );
    evader.events = evader_events.to_vec();
    out.push(evader);
    for (i, poses) in t.pursuers.iter().enumerate() {
        out.push(AgentTrack::new(
            format!("P{i}"),
            poses.iter().map(|p| (p.position.x, p.position.y)).collect(),
            false,
        ));
    }
    out
}

fn stage_ends(t: &Trajectory) -> Vec<usize> {
    let last = t.len().saturating_sub(1);
    (1..=4).map(|k| last * k / 4).collect()
}

fn write_figures(repro: &Reproduction, out: &Path) -> Result<Vec<String>, Error> {
    let dir = out.join("figures");
    std::fs::create_dir_all(&dir).map_err(|source| Error::Io {
        path: dir.clone(),
        source,
    })?;
    let mut files = Vec::new();
    let mut emit = |stem: &str, figure: crate::plot::Figure| -> Result<(), Error> {
        render(&figure, &dir.join(stem))?;
        files.push(format!("figures/{stem}.svg"));
        files.push(format!("figures/{stem}.png"));
        Ok(())
    };
    let traj_figures: [(&str, &str, &str); 12] = [
        (
            "fig09_case1_kc_dv0",
            "case1-kc-dv0",
            "Fig. 9: knowledge control, no speed error",
        ),
        (
            "fig10_case1_kc_dv30",
            "case1-kc-dv30",
            "Fig. 10: knowledge control, dv = 30 %",
        ),
        (
            "fig11_case2_kc",
            "case2-actuation-kc",
            "Fig. 11: knowledge control, dv = 30 %",
        ),
        (
            "fig12_case2_sk_facl_paper",
            "case2-actuation-sk-facl-paper-s0",
            "Fig. 12: SK-FACL (paper config), dv = 30 %",
        ),
        (
            "fig12_case2_sk_facl_default",
            "case2-actuation-sk-facl-default-s0",
            "Fig. 12: SK-FACL (default config), dv = 30 %",
        ),
        (
            "fig13_case2_facl_los_paper",
            "case2-actuation-facl-los-paper-s0",
            "Fig. 13: FACL, line-of-sight base (paper config)",
        ),
        (
            "fig13_case2_facl_los_default",
            "case2-actuation-facl-los-default-s0",
            "Fig. 13: FACL, line-of-sight base (default config)",
        ),
        (
            "fig13_case2_facl_abs_paper",
            "case2-actuation-facl-abs-paper-s0",
            "Fig. 13: FACL, absolute base (paper config)",
        ),
        (
            "fig14_case2_sk_facl_default",
            "case2-actuation-sk-facl-default-s0",
            "Fig. 14: SK-FACL (default config), stages of Fig. 13",
        ),
        (
            "fig16_case3_kc",
            "case3-kc",
            "Fig. 16 (reference): knowledge control, smart evader",
        ),
        (
            "fig16_case3_sk_facl_paper",
            "case3-sk-facl-paper-s0",
            "Fig. 16: SK-FACL (paper config), smart evader",
        ),
        (
            "fig16_case3_sk_facl_default",
            "case3-sk-facl-default-s0",
            "Fig. 16: SK-FACL (default config), smart evader",
        ),
    ];
    for (stem, id, title) in traj_figures {
        let Some(t) = find(&repro.runs, id).and_then(|r| r.trajectory.as_ref()) else {
            continue;
        };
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
        emit(
            stem,
            trajectory_stages(title, &tracks(t, &events), &stage_ends(t)),
        )?;
    }
    // Fig. 15: learning curves (greedy evaluations), one figure per configuration.
    for config in [ConfigName::Paper, ConfigName::Default] {
        let mut curves = Vec::new();
        for (k, method) in ["sk-facl", "facl-los", "facl-abs"].iter().enumerate() {
            let id = format!("case2-actuation-{method}-{}-s0", config.name());
            let Some(r) = find(&repro.runs, &id) else {
                continue;
            };
            for pursuer in 0..r.pursuers.len() {
                let points = r
                    .evaluations
                    .iter()
                    .map(|e| (e.episode as f64, e.min_distance[pursuer].max(1e-3)))
                    .collect();
                curves.push(Series::line(
                    format!("{method} P{pursuer}"),
                    points,
                    1 + 2 * k + pursuer,
                ));
            }
        }
        if let Some(kc) = find(&repro.runs, "case2-actuation-kc") {
            for pursuer in 0..kc.pursuers.len() {
                let y = kc.pursuers[pursuer].min_distance.max(1e-3);
                let points = vec![(0.0, y), (repro.episodes as f64, y)];
                curves.push(Series::line(format!("KC P{pursuer}"), points, 7 + pursuer));
            }
        }
        let stem = format!("fig15_learning_curves_{}", config.name());
        let title = format!(
            "Fig. 15: greedy minimum distance during training, Case 2 ({} config)",
            config.name()
        );
        emit(&stem, learning_curves(&title, &curves))?;
    }
    // Fig. 17: P1's minimum distance against Delta v.
    let mut kc_points = Vec::new();
    let mut kc_ranges = Vec::new();
    for dv in SWEEP_DV {
        let prefix = format!("fig17-kc-dv{:02}-", (dv * 100.0).round());
        let values: Vec<f64> = repro
            .runs
            .iter()
            .filter(|r| r.id.starts_with(&prefix))
            .map(|r| r.pursuers[1].min_distance)
            .collect();
        if values.is_empty() {
            continue;
        }
        let (mean, (lo, hi)) = mean_range(&values);
        kc_points.push((dv * 100.0, mean));
        kc_ranges.push((dv * 100.0, lo, hi));
    }
    let mut series = vec![
        Series::line("KC (mean, range)", kc_points, 1)
            .with_marker(Marker::Circle)
            .with_ranges(kc_ranges),
    ];
    for (k, config) in [ConfigName::Paper, ConfigName::Default].iter().enumerate() {
        let prefix = format!("fig17-sk-facl-{}-dv30-", config.name());
        let values: Vec<f64> = repro
            .runs
            .iter()
            .filter(|r| r.id.starts_with(&prefix))
            .map(|r| r.pursuers[1].min_distance)
            .collect();
        if values.is_empty() {
            continue;
        }
        let (mean, (lo, hi)) = mean_range(&values);
        series.push(
            Series::scatter(
                format!("SK-FACL, {} config", config.name()),
                vec![(30.0 + k as f64, mean)],
                3 + 2 * k,
                Marker::Triangle,
            )
            .with_ranges(vec![(30.0 + k as f64, lo, hi)]),
        );
    }
    emit(
        "fig17_dv_sweep",
        sweep_plot(
            "Fig. 17: minimum distance of P1 against Delta v",
            "Delta v (% of v_p)",
            "minimum distance P1",
            &series,
        ),
    )?;
    Ok(files)
}

fn write_tables(repro: &Reproduction, out: &Path) -> Result<Vec<String>, Error> {
    let mut files = Vec::new();
    let mut runs_csv = String::from(
        "id,case,method,config,reading,dv,seed,episodes,pursuer,min_distance,min_distance_exact,time_of_min\n",
    );
    for r in &repro.runs {
        for (i, p) in r.pursuers.iter().enumerate() {
            let _ = writeln!(
                runs_csv,
                "{},{},{},{},{},{},{},{},{},{},{},{}",
                r.id,
                r.case,
                r.method,
                r.config.map_or("", |c| c.name()),
                reading_tag(r.reading),
                r.dv,
                r.seed,
                r.episodes,
                i,
                p.min_distance,
                p.min_distance_exact,
                p.time_of_min
            );
        }
    }
    write_file(&out.join("runs.csv"), runs_csv.as_bytes())?;
    files.push("runs.csv".into());

    let mut curves =
        String::from("id,episode,pursuer,greedy_min_distance,greedy_min_distance_exact\n");
    for r in &repro.runs {
        for e in &r.evaluations {
            for (i, (d, x)) in e.min_distance.iter().zip(&e.min_distance_exact).enumerate() {
                let _ = writeln!(curves, "{},{},{},{},{}", r.id, e.episode, i, d, x);
            }
        }
    }
    write_file(&out.join("learning_curves.csv"), curves.as_bytes())?;
    files.push("learning_curves.csv".into());

    let dir = out.join("trajectories");
    std::fs::create_dir_all(&dir).map_err(|source| Error::Io {
        path: dir.clone(),
        source,
    })?;
    for r in &repro.runs {
        if let Some(t) = &r.trajectory {
            write_file(
                &dir.join(format!("{}.csv", r.id)),
                trajectory_csv(t).as_bytes(),
            )?;
            files.push(format!("trajectories/{}.csv", r.id));
        }
    }
    Ok(files)
}

/// A trajectory as CSV: `t, evader x, y, heading`, then `x, y, heading` per pursuer.
pub fn trajectory_csv(t: &Trajectory) -> String {
    let mut s = String::from("t,evader_x,evader_y,evader_heading");
    for i in 0..t.pursuers.len() {
        let _ = write!(s, ",p{i}_x,p{i}_y,p{i}_heading");
    }
    s.push('\n');
    for (k, time) in t.times.iter().enumerate() {
        let e = &t.evader[k];
        let _ = write!(s, "{time},{},{},{}", e.position.x, e.position.y, e.heading);
        for p in &t.pursuers {
            let q = &p[k];
            let _ = write!(s, ",{},{},{}", q.position.x, q.position.y, q.heading);
        }
        s.push('\n');
    }
    s
}

fn summary_markdown(repro: &Reproduction) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# SK-FACL reproduction summary\n");
    let _ = writeln!(
        s,
        "{} training episodes per learning run; {} learning seeds in Case 2; {} perturbed starts per Fig. 17 point.\n",
        repro.episodes, repro.seeds, repro.sweep_seeds
    );
    let _ = writeln!(
        s,
        "Readings: Delta v = 30 % read as an actuation error (pursuers believe v_p = 45, move at 31.5) unless stated; distances sampled at the step instants (dt = 1 s) and, beside them, the exact closest approach between samples; greedy evaluation (no exploration) after training. `paper` = the paper's hyperparameters and eq. (25); `default` = the project's default configuration (docs/learning.md).\n"
    );
    let _ = writeln!(s, "## The paper's numbers and ours\n");
    let _ = writeln!(
        s,
        "| quantity | source | paper | ours (sampled) | ours (exact) | range over seeds | reading |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---|---|");
    for c in &repro.comparison {
        let range = c
            .ours_range
            .map_or(String::from("—"), |(lo, hi)| format!("{lo:.1} – {hi:.1}"));
        let _ = writeln!(
            s,
            "| {} | {} | {:.1} | {:.1} | {:.1} | {} | {} |",
            c.quantity, c.source, c.paper, c.ours, c.ours_exact, range, c.reading
        );
    }
    let _ = writeln!(s, "\n## Every run (greedy evaluation after training)\n");
    let _ = writeln!(
        s,
        "| run | method | config | reading | dv | seed | episodes | P0 min (exact) | P1 min (exact) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---:|---:|---:|---:|---:|");
    for r in &repro.runs {
        let p = |i: usize| {
            r.pursuers.get(i).map_or(String::from("—"), |p| {
                format!("{:.1} ({:.1})", p.min_distance, p.min_distance_exact)
            })
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.2} | {} | {} | {} | {} |",
            r.id,
            r.method,
            r.config.map_or("—", |c| c.name()),
            reading_tag(r.reading),
            r.dv,
            r.seed,
            r.episodes,
            p(0),
            p(1)
        );
    }
    let _ = writeln!(s, "\n## Files\n");
    for f in &repro.files {
        let _ = writeln!(s, "- `{f}`");
    }
    s
}
