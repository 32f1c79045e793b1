//! The reproduction of the paper's section 5: every case, figure and number, run in
//! parallel and deterministically, written to an output directory.
//!
//! [`ReproduceOptions`] is a [`Sweep`]: it lists the independent runs
//! ([`jobs`], each keyed by a [`ReproduceKey`]), and assembles their results
//! ([`RunResult`]s, in job order, so the output is the same whatever the thread
//! count) into `summary.json`, `summary.md`, CSV files and the figures. Run it with
//! [`sweep::execute`](crate::sweep::execute) (`skfacl reproduce`) or assemble it
//! with [`sweep::collect`](crate::sweep::collect) after the runs ran elsewhere.

use crate::Error;
pub use crate::case3::{TurnPolicy, TurnReading};
use crate::common::figures::tracks;
use crate::common::output::{FigureDir, write_file};
use crate::common::stats::mean_range;
use crate::plot::{Figure, LineStyle, Marker, Panel, Series, learning_curves, trajectory_stages};
use crate::reference::{Measured, PAPER_VALUES, PaperValue};
use crate::run::RunSpec;
use crate::sweep::{
    Job, JobKey, Sweep, UnknownKey, at_least_one, canonical, key_as_id, method_name, strip_one,
};
use serde::{Deserialize, Serialize};
use sk_facl::{FaclBase, LearningConfig, Method};
use skfacl_pursuit_game::{DvReading, EpisodeMetrics, Scenario, Trajectory};
use std::fmt::Write as _;
use std::path::Path;

/// Which learning configuration a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConfigName {
    /// The paper's hyperparameters and eq. (25) ([`LearningConfig::paper`]).
    Paper,
    /// The project's default ([`LearningConfig::project_default`]).
    Default,
}

impl ConfigName {
    /// Both, in the summaries' order.
    pub const ALL: [ConfigName; 2] = [ConfigName::Paper, ConfigName::Default];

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
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReproduceOptions {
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
    pub fn full() -> Self {
        Self {
            episodes: 50_000,
            seeds: 3,
            sweep_seeds: 3,
            evaluations: 100,
        }
    }

    /// A quick run for CI and a first look: 400 episodes, 2 seeds.
    pub fn quick() -> Self {
        Self {
            episodes: 400,
            seeds: 2,
            sweep_seeds: 2,
            evaluations: 20,
        }
    }

    /// Refuses sizes that give no reproduction (every figure needs a run).
    ///
    /// # Errors
    /// [`Error::InvalidOption`] naming the size.
    pub fn check(&self) -> Result<(), Error> {
        at_least_one(&[
            ("episodes", self.episodes),
            ("seeds", self.seeds),
            ("sweep_seeds", self.sweep_seeds),
            ("evaluations", self.evaluations),
        ])
    }
}

/// The case a run belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Case {
    /// Case 1 (Figs. 9, 10): knowledge control.
    Case1,
    /// Case 2 (Figs. 11-15): the straight evader, Delta v = 30 %.
    Case2,
    /// Case 3 (Fig. 16): the smart evader.
    Case3,
    /// The Delta v sweep of Fig. 17.
    Fig17,
}

impl Case {
    /// `case1`, `case2`, `case3` or `fig17`.
    pub fn name(self) -> &'static str {
        match self {
            Case::Case1 => "case1",
            Case::Case2 => "case2",
            Case::Case3 => "case3",
            Case::Fig17 => "fig17",
        }
    }
}

/// One run of the reproduction. Its text form (`case2-actuation-sk-facl-paper-s0`)
/// is the run's id, the stem of its files and its `id` in `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReproduceKey {
    /// Case 1, knowledge control, without the speed error or with Delta v = 30 %.
    Case1Kc {
        /// Delta v = 30 % (actuation).
        speed_error: bool,
    },
    /// Case 2, knowledge control under one Delta v reading.
    Case2Kc {
        /// The reading.
        reading: DvReading,
    },
    /// Case 2, a learning method.
    Case2 {
        /// The Delta v reading.
        reading: DvReading,
        /// The method (SK-FACL or pure FACL).
        method: Method,
        /// The learning configuration.
        config: ConfigName,
        /// The learning seed.
        seed: u64,
    },
    /// Case 3, knowledge control.
    Case3Kc,
    /// Case 3, SK-FACL.
    Case3 {
        /// The learning configuration.
        config: ConfigName,
        /// The learning seed.
        seed: u64,
    },
    /// Case 3 under one reading of the turning evader (see [`crate::case3`]): one
    /// policy, one learning seed.
    Case3Turn {
        /// The smart or the scripted reading.
        reading: TurnReading,
        /// Knowledge control, SK-FACL with or without the guard, or pure FACL.
        policy: TurnPolicy,
        /// The learning seed (0 for knowledge control).
        seed: u64,
    },
    /// Fig. 17, knowledge control at one Delta v from one perturbed start.
    Fig17Kc {
        /// Delta v in percent of v_p.
        dv_percent: u32,
        /// The perturbed start.
        seed: u64,
    },
    /// Fig. 17, SK-FACL at Delta v = 30 % from one perturbed start.
    Fig17SkFacl {
        /// The learning configuration.
        config: ConfigName,
        /// The perturbed start, also the learning seed.
        seed: u64,
    },
}

impl ReproduceKey {
    /// The case the run belongs to.
    pub fn case(self) -> Case {
        match self {
            ReproduceKey::Case1Kc { .. } => Case::Case1,
            ReproduceKey::Case2Kc { .. } | ReproduceKey::Case2 { .. } => Case::Case2,
            ReproduceKey::Case3Kc | ReproduceKey::Case3 { .. } | ReproduceKey::Case3Turn { .. } => {
                Case::Case3
            }
            ReproduceKey::Fig17Kc { .. } | ReproduceKey::Fig17SkFacl { .. } => Case::Fig17,
        }
    }

    /// The learning configuration, for a learning run.
    pub fn config(self) -> Option<ConfigName> {
        match self {
            ReproduceKey::Case2 { config, .. }
            | ReproduceKey::Case3 { config, .. }
            | ReproduceKey::Fig17SkFacl { config, .. } => Some(config),
            ReproduceKey::Case3Turn { policy, .. } => policy.config(),
            _ => None,
        }
    }
}

const READINGS: [DvReading; 3] = [
    DvReading::Actuation,
    DvReading::EstimateOwn,
    DvReading::EstimateEvader,
];

const LEARNING_METHODS: [Method; 3] = [
    Method::SkFacl,
    Method::Facl(FaclBase::LineOfSight),
    Method::Facl(FaclBase::Absolute),
];

impl std::fmt::Display for ReproduceKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            ReproduceKey::Case1Kc { speed_error } => {
                write!(f, "case1-kc-dv{}", if speed_error { 30 } else { 0 })
            }
            ReproduceKey::Case2Kc { reading } => write!(f, "case2-{}-kc", reading_tag(reading)),
            ReproduceKey::Case2 {
                reading,
                method,
                config,
                seed,
            } => write!(
                f,
                "case2-{}-{}-{}-s{seed}",
                reading_tag(reading),
                method.name(),
                config.name()
            ),
            ReproduceKey::Case3Kc => f.write_str("case3-kc"),
            ReproduceKey::Case3 { config, seed } => {
                write!(f, "case3-sk-facl-{}-s{seed}", config.name())
            }
            ReproduceKey::Case3Turn {
                reading,
                policy,
                seed,
            } => write!(f, "case3-{}-{}-s{seed}", reading.name(), policy.name()),
            ReproduceKey::Fig17Kc { dv_percent, seed } => {
                write!(f, "fig17-kc-dv{dv_percent:02}-s{seed}")
            }
            ReproduceKey::Fig17SkFacl { config, seed } => {
                write!(f, "fig17-sk-facl-{}-dv30-s{seed}", config.name())
            }
        }
    }
}

impl std::str::FromStr for ReproduceKey {
    type Err = UnknownKey;

    fn from_str(id: &str) -> Result<Self, UnknownKey> {
        let seed = |s: &str| s.parse::<u64>().ok();
        let config = |s| strip_one(s, &ConfigName::ALL, ConfigName::name, "-");
        let key = match id {
            "case1-kc-dv0" => Some(ReproduceKey::Case1Kc { speed_error: false }),
            "case1-kc-dv30" => Some(ReproduceKey::Case1Kc { speed_error: true }),
            "case3-kc" => Some(ReproduceKey::Case3Kc),
            _ => {
                if let Some(rest) = id.strip_prefix("case2-") {
                    strip_one(rest, &READINGS, reading_tag, "-").and_then(|(reading, rest)| {
                        if rest == "kc" {
                            return Some(ReproduceKey::Case2Kc { reading });
                        }
                        let (method, rest) = strip_one(rest, &LEARNING_METHODS, |m| m.name(), "-")?;
                        let (config, rest) = config(rest)?;
                        Some(ReproduceKey::Case2 {
                            reading,
                            method,
                            config,
                            seed: seed(rest.strip_prefix('s')?)?,
                        })
                    })
                } else if let Some((reading, rest)) = id
                    .strip_prefix("case3-")
                    .and_then(|rest| strip_one(rest, &TurnReading::ALL, TurnReading::name, "-"))
                {
                    strip_one(rest, &TurnPolicy::ALL, TurnPolicy::name, "-").and_then(
                        |(policy, rest)| {
                            Some(ReproduceKey::Case3Turn {
                                reading,
                                policy,
                                seed: seed(rest.strip_prefix('s')?)?,
                            })
                        },
                    )
                } else if let Some(rest) = id.strip_prefix("case3-sk-facl-") {
                    config(rest).and_then(|(config, rest)| {
                        Some(ReproduceKey::Case3 {
                            config,
                            seed: seed(rest.strip_prefix('s')?)?,
                        })
                    })
                } else if let Some(rest) = id.strip_prefix("fig17-kc-dv") {
                    rest.split_once("-s").and_then(|(dv, s)| {
                        Some(ReproduceKey::Fig17Kc {
                            dv_percent: dv.parse().ok()?,
                            seed: seed(s)?,
                        })
                    })
                } else if let Some(rest) = id.strip_prefix("fig17-sk-facl-") {
                    config(rest).and_then(|(config, rest)| {
                        Some(ReproduceKey::Fig17SkFacl {
                            config,
                            seed: seed(rest.strip_prefix("dv30-s")?)?,
                        })
                    })
                } else {
                    None
                }
            }
        };
        // Only the canonical spelling (`dv05`, `s3`): one id per run.
        canonical(id, "reproduce", key)
    }
}

key_as_id!(ReproduceKey);

/// Per-pursuer result of a greedy evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationPoint {
    /// Training episodes completed.
    pub episode: usize,
    /// Sampled minimum distance per pursuer.
    pub min_distance: Vec<f64>,
    /// Exact closest approach per pursuer.
    pub min_distance_exact: Vec<f64>,
}

/// The result of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// The run.
    #[serde(rename = "id")]
    pub key: ReproduceKey,
    /// The run's case.
    pub case: Case,
    /// The method (`kc`, `sk-facl`, `facl-los`, `facl-abs` in JSON).
    #[serde(with = "method_name")]
    pub method: Method,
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
    /// Trained with the guard: per pursuer, the training episode of the policy it
    /// deployed (0: the guide).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deployed_from: Option<Vec<usize>>,
    /// The final greedy trajectory, when recorded (not in `summary.json`; in
    /// `trajectories/<id>.csv` and in the run's result file).
    #[serde(skip)]
    pub trajectory: Option<Trajectory>,
}

/// What one run of the reproduction leaves in `runs/<id>.json`: its result and
/// its trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The result (its `trajectory` left out).
    pub result: RunResult,
    /// The final greedy trajectory, when recorded.
    pub trajectory: Option<Trajectory>,
}

/// Number of points kept of a training curve.
const CURVE_POINTS: usize = 500;

impl JobKey for ReproduceKey {
    type Row = RunRecord;

    fn run(job: &Job<Self>, progress: &(dyn Fn(u64) + Sync)) -> Result<RunRecord, Error> {
        let output = job.spec.run(progress).map_err(|e| Error::Experiment {
            id: job.key.to_string(),
            source: Box::new(e.source),
        })?;
        let metrics = output.evaluations.first().ok_or(Error::MissingRun {
            id: job.key.to_string(),
            reason: "the plan has no evaluation after training",
        })?;
        let episodes = job.spec.plan.episodes();
        let curve_block = (episodes / CURVE_POINTS).max(1);
        // Case 3's turning runs keep no learning curve (no figure shows one).
        let report = output
            .report
            .as_ref()
            .filter(|_| !matches!(job.key, ReproduceKey::Case3Turn { .. }));
        let (evaluations, curve) = match report {
            Some(report) => (
                report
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
                    .collect(),
                report
                    .curve
                    .min_distance
                    .iter()
                    .map(|c| {
                        c.chunks(curve_block)
                            .map(|b| b.iter().sum::<f64>() / b.len() as f64)
                            .collect()
                    })
                    .collect(),
            ),
            None => (
                Vec::new(),
                vec![Vec::new(); job.spec.scenario.pursuers.len()],
            ),
        };
        Ok(RunRecord {
            result: RunResult {
                key: job.key,
                case: job.key.case(),
                method: job.spec.method,
                config: job.key.config(),
                reading: job.spec.scenario.delta_v.reading,
                dv: job.spec.scenario.delta_v.fraction,
                seed: job.spec.seed,
                episodes,
                pursuers: pursuer_results(metrics),
                evaluations,
                curve,
                curve_block,
                deployed_from: output.deployed_from,
                trajectory: None,
            },
            trajectory: output.trajectory,
        })
    }

    const SWEEP: &'static str = "reproduce";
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

/// Delta v in percent, as the keys of Fig. 17 name it.
fn percent(dv: f64) -> u32 {
    (dv * 100.0).round() as u32
}

/// Every job of the reproduction, in a fixed order.
///
/// # Errors
/// [`Error::InvalidOption`] ([`ReproduceOptions::check`]).
pub fn jobs(options: &ReproduceOptions) -> Result<Vec<Job<ReproduceKey>>, Error> {
    options.check()?;
    let episodes = options.episodes;
    let eval_every = Some((episodes / options.evaluations).max(1));
    let mut jobs = Vec::new();
    let kc = |key, scenario, record| Job {
        key,
        spec: RunSpec::new(
            scenario,
            Method::KnowledgeControl,
            LearningConfig::paper(),
            0,
        )
        .with_record(record),
    };
    let learn = |key, scenario, method, config: ConfigName, seed, record| Job {
        key,
        spec: RunSpec::new(scenario, method, config.config(), seed)
            .trained(episodes, eval_every)
            .with_record(record),
    };

    // Case 1 (Figs. 9, 10): knowledge control without and with the speed error.
    for speed_error in [false, true] {
        let scenario = if speed_error {
            Scenario::case1().with_speed_error(DvReading::Actuation, 0.3)
        } else {
            Scenario::case1()
        };
        jobs.push(kc(ReproduceKey::Case1Kc { speed_error }, scenario, true));
    }

    // Case 2 (Figs. 11-15), with every Delta v reading side by side; the learning
    // methods and seeds in full under the actuation reading, SK-FACL on one seed
    // under the others.
    for reading in READINGS {
        let scenario = Scenario::case2().with_speed_error(reading, 0.3);
        jobs.push(kc(
            ReproduceKey::Case2Kc { reading },
            scenario.clone(),
            true,
        ));
        let (methods, seeds): (&[Method], usize) = if reading == DvReading::Actuation {
            (&LEARNING_METHODS, options.seeds)
        } else {
            (&[Method::SkFacl], 1)
        };
        for config in ConfigName::ALL {
            for &method in methods {
                for seed in 0..seeds as u64 {
                    let key = ReproduceKey::Case2 {
                        reading,
                        method,
                        config,
                        seed,
                    };
                    jobs.push(learn(
                        key,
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

    // Case 3 (Fig. 16): the smart evader; then both readings of a turning evader,
    // every method (crate::case3).
    jobs.push(kc(ReproduceKey::Case3Kc, Scenario::case3(), true));
    for config in ConfigName::ALL {
        let key = ReproduceKey::Case3 { config, seed: 0 };
        jobs.push(learn(
            key,
            Scenario::case3(),
            Method::SkFacl,
            config,
            0,
            true,
        ));
    }
    jobs.extend(crate::case3::jobs(episodes, options.seeds));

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
            let key = ReproduceKey::Fig17Kc {
                dv_percent: percent(dv),
                seed,
            };
            jobs.push(kc(key, scenario, false));
        }
        for config in ConfigName::ALL {
            let scenario = start.clone().with_speed_error(DvReading::Actuation, 0.3);
            let key = ReproduceKey::Fig17SkFacl { config, seed };
            jobs.push(learn(key, scenario, Method::SkFacl, config, seed, false));
        }
    }
    Ok(jobs)
}

fn reading_tag(reading: DvReading) -> &'static str {
    match reading {
        DvReading::Actuation => "actuation",
        DvReading::EstimateOwn => "estimate-own",
        DvReading::EstimateEvader => "estimate-evader",
    }
}

/// Everything a reproduction wrote.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// What is compared.
    pub quantity: String,
    /// Where the paper reports it.
    pub source: String,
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

impl Sweep for ReproduceOptions {
    type Key = ReproduceKey;
    type Output = Reproduction;

    fn jobs(&self) -> Result<Vec<Job<ReproduceKey>>, Error> {
        jobs(self)
    }

    /// Writes `summary.json`, `summary.md`, `runs.csv`, `learning_curves.csv`, the
    /// trajectories and the figures.
    fn assemble(
        &self,
        jobs: &[Job<ReproduceKey>],
        rows: Vec<RunRecord>,
        out: &Path,
    ) -> Result<Reproduction, Error> {
        std::fs::create_dir_all(out).map_err(|source| Error::Io {
            path: out.to_owned(),
            source,
        })?;
        let runs = jobs
            .iter()
            .zip(rows)
            .map(|(job, row)| {
                if row.result.key != job.key {
                    return Err(Error::MissingRun {
                        id: job.key.to_string(),
                        reason: "its row is another run's",
                    });
                }
                Ok(RunResult {
                    trajectory: row.trajectory,
                    ..row.result
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let comparison = compare(&runs)?;
        let mut repro = Reproduction {
            episodes: self.episodes,
            seeds: self.seeds,
            sweep_seeds: self.sweep_seeds,
            runs,
            comparison,
            files: Vec::new(),
        };
        let mut files = write_figures(&repro, out)?;
        files.extend(write_tables(&repro, out)?);
        files.extend(crate::case3::write(&repro.runs, out)?);
        files.push("summary.md".into());
        files.push("summary.json".into());
        repro.files = files;
        let json = serde_json::to_vec_pretty(&repro).map_err(Error::Json)?;
        write_file(&out.join("summary.json"), &json)?;
        write_file(&out.join("summary.md"), summary_markdown(&repro).as_bytes())?;
        Ok(repro)
    }
}

/// The run `key`, which the summary needs.
fn need(runs: &[RunResult], key: ReproduceKey) -> Result<&RunResult, Error> {
    runs.iter()
        .find(|r| r.key == key)
        .ok_or_else(|| Error::MissingRun {
            id: key.to_string(),
            reason: "the summary needs it, but the sweep has no such run",
        })
}

/// The runs that `select` picks (at least one), `what` naming them for the error.
fn select<'a>(
    runs: &'a [RunResult],
    what: &str,
    select: impl Fn(ReproduceKey) -> bool,
) -> Result<Vec<&'a RunResult>, Error> {
    let chosen: Vec<&RunResult> = runs.iter().filter(|r| select(r.key)).collect();
    if chosen.is_empty() {
        return Err(Error::MissingRun {
            id: what.to_owned(),
            reason: "the summary needs these runs, but the sweep has none",
        });
    }
    Ok(chosen)
}

/// The seed of a key (0 for the runs without one): with it, "every seed of this
/// run" is an equality of keys.
fn seed_of(key: ReproduceKey) -> u64 {
    match key {
        ReproduceKey::Case2 { seed, .. }
        | ReproduceKey::Case3 { seed, .. }
        | ReproduceKey::Case3Turn { seed, .. }
        | ReproduceKey::Fig17Kc { seed, .. }
        | ReproduceKey::Fig17SkFacl { seed, .. } => seed,
        ReproduceKey::Case1Kc { .. } | ReproduceKey::Case2Kc { .. } | ReproduceKey::Case3Kc => 0,
    }
}

/// Minimum distance of `pursuer` in `run`, sampled and exact; a run with fewer
/// pursuers than the paper's quantity has is an error.
fn distance(run: &RunResult, pursuer: usize) -> Result<(f64, f64), Error> {
    run.pursuers
        .get(pursuer)
        .map(|p| (p.min_distance, p.min_distance_exact))
        .ok_or_else(|| Error::MissingRun {
            id: run.key.to_string(),
            reason: "it has fewer pursuers than the paper's quantity",
        })
}

/// The label of a method in the comparison's quantities.
fn method_label(method: Method) -> &'static str {
    match method {
        Method::KnowledgeControl => "KC",
        Method::SkFacl => "SK-FACL",
        Method::Facl(FaclBase::LineOfSight) => "FACL (line-of-sight base)",
        Method::Facl(FaclBase::Absolute) => "FACL (absolute base)",
    }
}

/// `(mean; paper range 34.0-74.4)`, or nothing.
fn paper_range(value: &PaperValue) -> String {
    value.range.map_or(String::new(), |(lo, hi)| {
        format!(" (mean; paper range {lo:.1}-{hi:.1})")
    })
}

/// The paper's numbers ([`PAPER_VALUES`]) next to ours, in the table's order;
/// Case 2 and Fig. 17's SK-FACL once per configuration.
///
/// # Errors
/// [`Error::MissingRun`] for a paper value without runs to compare with.
pub fn compare(runs: &[RunResult]) -> Result<Vec<Comparison>, Error> {
    let mut out = Vec::new();
    let mut push = |value: &PaperValue,
                    quantity: String,
                    chosen: &[&RunResult],
                    pursuer: usize,
                    reading: String|
     -> Result<(), Error> {
        let distances = chosen
            .iter()
            .map(|r| distance(r, pursuer))
            .collect::<Result<Vec<_>, _>>()?;
        let sampled: Vec<f64> = distances.iter().map(|d| d.0).collect();
        let exact: Vec<f64> = distances.iter().map(|d| d.1).collect();
        let (ours, range) = mean_range(&sampled);
        out.push(Comparison {
            quantity,
            source: value.source.to_owned(),
            paper: value.value,
            ours,
            ours_exact: mean_range(&exact).0,
            ours_range: (chosen.len() > 1).then_some(range),
            reading,
        });
        Ok(())
    };
    for value in &PAPER_VALUES {
        if let Measured::Case1Kc {
            speed_error,
            pursuer,
        } = value.measured
        {
            let run = need(runs, ReproduceKey::Case1Kc { speed_error })?;
            let (setting, reading) = if speed_error {
                ("dv = 30 %", "actuation")
            } else {
                ("no error", "dv = 0")
            };
            push(
                value,
                format!("Case 1, KC, {setting}: min distance P{pursuer}"),
                &[run],
                pursuer,
                reading.to_owned(),
            )?;
        }
    }
    for config in ConfigName::ALL {
        let c = config.name();
        for value in &PAPER_VALUES {
            let Measured::Case2Trained { method, pursuer } = value.measured else {
                continue;
            };
            for &ours in method.ours() {
                let what = format!("case2-actuation-{}-{c}-s*", ours.name());
                let chosen = select(runs, &what, |k| {
                    k == ReproduceKey::Case2 {
                        reading: DvReading::Actuation,
                        method: ours,
                        config,
                        seed: seed_of(k),
                    }
                })?;
                push(
                    value,
                    format!(
                        "Case 2, {} after training: min distance P{pursuer}",
                        method_label(ours)
                    ),
                    &chosen,
                    pursuer,
                    format!("actuation, {c} config"),
                )?;
            }
        }
    }
    for value in &PAPER_VALUES {
        let Measured::Fig17Kc {
            speed_error,
            pursuer,
        } = value.measured
        else {
            continue;
        };
        let dv = if speed_error { 30 } else { 0 };
        let chosen = select(runs, &format!("fig17-kc-dv{dv:02}-s*"), |k| {
            k == ReproduceKey::Fig17Kc {
                dv_percent: dv,
                seed: seed_of(k),
            }
        })?;
        let (setting, reading) = if speed_error {
            ("dv = 30 %", "actuation, perturbed starts")
        } else {
            ("dv = 0", "perturbed starts")
        };
        push(
            value,
            format!(
                "Fig. 17, KC, {setting}: min distance P{pursuer}{}",
                paper_range(value)
            ),
            &chosen,
            pursuer,
            reading.to_owned(),
        )?;
    }
    for config in ConfigName::ALL {
        let c = config.name();
        for value in &PAPER_VALUES {
            let Measured::Fig17SkFacl { pursuer } = value.measured else {
                continue;
            };
            let what = format!("fig17-sk-facl-{c}-dv30-s*");
            let chosen = select(runs, &what, |k| {
                k == ReproduceKey::Fig17SkFacl {
                    config,
                    seed: seed_of(k),
                }
            })?;
            push(
                value,
                format!(
                    "Fig. 17, SK-FACL, dv = 30 %: min distance P{pursuer}{}, {c} config",
                    paper_range(value)
                ),
                &chosen,
                pursuer,
                format!("actuation, perturbed starts, {c} config"),
            )?;
        }
    }
    Ok(out)
}

/// The evader's turns as events of its track: `(step, "turn k")`.
pub(crate) fn turn_events(t: &Trajectory) -> Vec<(usize, String)> {
    t.evader_turn_times()
        .iter()
        .filter(|&&time| time > 0.0)
        .enumerate()
        .filter_map(|(k, &time)| {
            t.times
                .iter()
                .position(|&s| s >= time)
                .map(|step| (step, format!("turn {}", k + 1)))
        })
        .collect()
}

fn stage_ends(t: &Trajectory) -> Vec<usize> {
    let last = t.len().saturating_sub(1);
    (1..=4).map(|k| last * k / 4).collect()
}

/// The length unit of positions and distances on the figures' axes: the paper
/// gives none (speeds of "45/s"), so the axes say so.
pub(crate) const LENGTH_UNIT: &str = "length units";

/// The colour of a method in every figure.
fn method_colour(method: Method) -> usize {
    match method {
        Method::KnowledgeControl => 1,
        Method::SkFacl => 0,
        Method::Facl(FaclBase::LineOfSight) => 2,
        Method::Facl(FaclBase::Absolute) => 3,
    }
}

/// The line style of a pursuer in the learning curves.
fn pursuer_line(pursuer: usize) -> LineStyle {
    [LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted][pursuer % 3]
}

/// The trajectory figures: file stem, run and title.
fn trajectory_figures() -> [(&'static str, ReproduceKey, &'static str); 12] {
    use ConfigName::{Default, Paper};
    let case2 = |method, config| ReproduceKey::Case2 {
        reading: DvReading::Actuation,
        method,
        config,
        seed: 0,
    };
    let los = Method::Facl(FaclBase::LineOfSight);
    let abs = Method::Facl(FaclBase::Absolute);
    [
        (
            "fig09_case1_kc_dv0",
            ReproduceKey::Case1Kc { speed_error: false },
            "Fig. 9: knowledge control, no speed error",
        ),
        (
            "fig10_case1_kc_dv30",
            ReproduceKey::Case1Kc { speed_error: true },
            "Fig. 10: knowledge control, dv = 30 %",
        ),
        (
            "fig11_case2_kc",
            ReproduceKey::Case2Kc {
                reading: DvReading::Actuation,
            },
            "Fig. 11: knowledge control, dv = 30 %",
        ),
        (
            "fig12_case2_sk_facl_paper",
            case2(Method::SkFacl, Paper),
            "Fig. 12: SK-FACL (paper config), dv = 30 %",
        ),
        (
            "fig12_case2_sk_facl_default",
            case2(Method::SkFacl, Default),
            "Fig. 12: SK-FACL (default config), dv = 30 %",
        ),
        (
            "fig13_case2_facl_los_paper",
            case2(los, Paper),
            "Fig. 13: FACL, line-of-sight base (paper config)",
        ),
        (
            "fig13_case2_facl_los_default",
            case2(los, Default),
            "Fig. 13: FACL, line-of-sight base (default config)",
        ),
        (
            "fig13_case2_facl_abs_paper",
            case2(abs, Paper),
            "Fig. 13: FACL, absolute base (paper config)",
        ),
        (
            "fig14_case2_sk_facl_default",
            case2(Method::SkFacl, Default),
            "Fig. 14: SK-FACL (default config), stages of Fig. 13",
        ),
        (
            "fig16_case3_kc",
            ReproduceKey::Case3Kc,
            "Fig. 16 (reference): knowledge control, smart evader",
        ),
        (
            "fig16_case3_sk_facl_paper",
            ReproduceKey::Case3 {
                config: Paper,
                seed: 0,
            },
            "Fig. 16: SK-FACL (paper config), smart evader",
        ),
        (
            "fig16_case3_sk_facl_default",
            ReproduceKey::Case3 {
                config: Default,
                seed: 0,
            },
            "Fig. 16: SK-FACL (default config), smart evader",
        ),
    ]
}

fn write_figures(repro: &Reproduction, out: &Path) -> Result<Vec<String>, Error> {
    let mut figures = FigureDir::create(out)?;
    for (stem, key, title) in trajectory_figures() {
        let t = need(&repro.runs, key)?
            .trajectory
            .as_ref()
            .ok_or(Error::MissingRun {
                id: key.to_string(),
                reason: "its figure needs its trajectory, which it did not record",
            })?;
        let mut figure = trajectory_stages(title, &tracks(t, &turn_events(t)), &stage_ends(t));
        for panel in &mut figure.panels {
            panel.x_label = format!("x ({LENGTH_UNIT})");
            panel.y_label = format!("y ({LENGTH_UNIT})");
        }
        figures.emit(stem, &figure)?;
    }
    for config in ConfigName::ALL {
        let stem = format!("fig15_learning_curves_{}", config.name());
        figures.emit(&stem, &learning_curve_figure(repro, config)?)?;
    }
    figures.emit("fig17_dv_sweep", &sweep_figure(repro)?)?;
    Ok(figures.into_files())
}

/// Fig. 15 for `config`: the greedy evaluations during training of seed 0 of
/// every learning method, and knowledge control's result as a level; one colour
/// per method, one line style per pursuer.
fn learning_curve_figure(repro: &Reproduction, config: ConfigName) -> Result<Figure, Error> {
    let kc = need(
        &repro.runs,
        ReproduceKey::Case2Kc {
            reading: DvReading::Actuation,
        },
    )?;
    let mut curves = Vec::new();
    for method in LEARNING_METHODS {
        let key = ReproduceKey::Case2 {
            reading: DvReading::Actuation,
            method,
            config,
            seed: 0,
        };
        let r = need(&repro.runs, key)?;
        for pursuer in 0..r.pursuers.len() {
            let points = r
                .evaluations
                .iter()
                .filter_map(|e| {
                    let d = e.min_distance.get(pursuer)?;
                    Some((e.episode as f64, d.max(1e-3)))
                })
                .collect();
            curves.push(
                Series::line(
                    format!("{} P{pursuer}", method.name()),
                    points,
                    method_colour(method),
                )
                .with_line_style(pursuer_line(pursuer)),
            );
        }
    }
    for (pursuer, p) in kc.pursuers.iter().enumerate() {
        let y = p.min_distance.max(1e-3);
        let points = vec![(0.0, y), (repro.episodes as f64, y)];
        curves.push(
            Series::line(
                format!("KC P{pursuer}"),
                points,
                method_colour(Method::KnowledgeControl),
            )
            .with_line_style(pursuer_line(pursuer)),
        );
    }
    let title = format!(
        "Fig. 15: greedy minimum distance during training, Case 2 ({} config)",
        config.name()
    );
    let mut figure = learning_curves(&title, &curves);
    for panel in &mut figure.panels {
        panel.x_label = String::from("training episodes");
        panel.y_label = format!("greedy minimum distance ({LENGTH_UNIT})");
    }
    Ok(figure)
}

/// Fig. 17: P1's minimum distance against Delta v, mean and range over the
/// perturbed starts; (a) on a linear axis without the paper configuration's
/// SK-FACL, which sits two orders of magnitude above the rest, (b) every series on
/// a log axis.
fn sweep_figure(repro: &Reproduction) -> Result<Figure, Error> {
    let p1 = |runs: &[&RunResult]| {
        runs.iter()
            .map(|r| distance(r, 1).map(|d| d.0))
            .collect::<Result<Vec<f64>, Error>>()
    };
    let mut kc_points = Vec::new();
    let mut kc_ranges = Vec::new();
    for dv in SWEEP_DV {
        let pct = percent(dv);
        let chosen = select(&repro.runs, &format!("fig17-kc-dv{pct:02}-s*"), |k| {
            k == ReproduceKey::Fig17Kc {
                dv_percent: pct,
                seed: seed_of(k),
            }
        })?;
        let (mean, (lo, hi)) = mean_range(&p1(&chosen)?);
        kc_points.push((dv * 100.0, mean));
        kc_ranges.push((dv * 100.0, lo, hi));
    }
    let kc = Series::line(
        "KC (mean, range)",
        kc_points,
        method_colour(Method::KnowledgeControl),
    )
    .with_marker(Marker::Circle)
    .with_ranges(kc_ranges);
    let mut sk_facl = Vec::new();
    // Beside knowledge control's bar at 30 %: the paper configuration left of it,
    // the default right of it.
    for (config, x, marker) in [
        (ConfigName::Paper, 29.0, Marker::Square),
        (ConfigName::Default, 31.0, Marker::Triangle),
    ] {
        let what = format!("fig17-sk-facl-{}-dv30-s*", config.name());
        let chosen = select(&repro.runs, &what, |key| {
            key == ReproduceKey::Fig17SkFacl {
                config,
                seed: seed_of(key),
            }
        })?;
        let (mean, (lo, hi)) = mean_range(&p1(&chosen)?);
        let series = Series::scatter(
            format!("SK-FACL, {} config (mean, range)", config.name()),
            vec![(x, mean)],
            method_colour(Method::SkFacl),
            marker,
        )
        .with_ranges(vec![(x, lo, hi)]);
        sk_facl.push((config, series));
    }
    let x_label = "Delta v (% of v_p)";
    let y_label = format!("minimum distance of P1 ({LENGTH_UNIT})");
    let mut linear = Panel::new("(a) linear axis", x_label, y_label.as_str());
    linear.series.push(kc.clone());
    linear.series.extend(
        sk_facl
            .iter()
            .filter(|(config, _)| *config == ConfigName::Default)
            .map(|(_, s)| s.clone()),
    );
    let mut log = Panel::new(
        "(b) log axis, with the paper configuration",
        x_label,
        y_label.as_str(),
    );
    log.log_y = true;
    log.series.push(kc);
    log.series.extend(sk_facl.into_iter().map(|(_, s)| s));
    Ok(Figure::new(
        "Fig. 17: minimum distance of P1 against Delta v, over perturbed starts",
        vec![linear, log],
        2,
        (600, 460),
    ))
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
                r.key,
                r.case.name(),
                r.method.name(),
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
                let _ = writeln!(curves, "{},{},{},{},{}", r.key, e.episode, i, d, x);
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
                &dir.join(format!("{}.csv", r.key)),
                trajectory_csv(t).as_bytes(),
            )?;
            files.push(format!("trajectories/{}.csv", r.key));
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
            r.key,
            r.method.name(),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_reads_back_from_its_id_and_ids_are_unique() {
        for options in [ReproduceOptions::full(), ReproduceOptions::quick()] {
            let jobs = jobs(&options).unwrap();
            let mut ids: Vec<String> = jobs.iter().map(|j| j.key.to_string()).collect();
            for (job, id) in jobs.iter().zip(&ids) {
                assert_eq!(id.parse::<ReproduceKey>(), Ok(job.key), "{id}");
            }
            ids.sort();
            ids.dedup();
            assert_eq!(ids.len(), jobs.len());
        }
        // The ids of the committed summaries.
        assert_eq!(
            ReproduceKey::Case2 {
                reading: DvReading::EstimateOwn,
                method: Method::SkFacl,
                config: ConfigName::Default,
                seed: 0
            }
            .to_string(),
            "case2-estimate-own-sk-facl-default-s0"
        );
        assert_eq!(
            ReproduceKey::Fig17Kc {
                dv_percent: 5,
                seed: 2
            }
            .to_string(),
            "fig17-kc-dv05-s2"
        );
        for bad in [
            "case2-actuation-kc-s0",
            "fig17-kc-dv5-s2",
            "case2-actuation-sk-facl-paper-s01",
            "case2-actuation-kc-facl-paper-s0",
            "",
        ] {
            assert!(bad.parse::<ReproduceKey>().is_err(), "{bad}");
        }
    }

    #[test]
    fn the_job_list_follows_the_options() {
        let options = ReproduceOptions {
            episodes: 10,
            seeds: 3,
            sweep_seeds: 2,
            evaluations: 5,
        };
        let jobs = jobs(&options).unwrap();
        // Case 1: 2; Case 2: 3 KC, 2 configs x 3 methods x 3 seeds under actuation
        // and 2 configs x 1 under each estimate reading; Case 3: 3, and per turning
        // reading 1 KC + 4 learning policies x 3 seeds; Fig. 17: 2 starts x (7 KC +
        // 2 SK-FACL).
        assert_eq!(jobs.len(), 2 + 3 + 18 + 4 + 3 + 2 * (1 + 4 * 3) + 18);
        for job in &jobs {
            assert_eq!(job.spec.scenario.pursuers.len(), 2);
            // Case 3's turning runs keep no learning curve.
            let turning = matches!(job.key, ReproduceKey::Case3Turn { .. });
            match job.spec.plan.training {
                Some(t) => {
                    assert!(job.spec.method.learns());
                    assert_eq!(
                        (t.episodes, t.eval_every, t.env_seed),
                        (10, if turning { None } else { Some(2) }, job.spec.seed)
                    );
                }
                None => assert!(!job.spec.method.learns()),
            }
        }
        let mut none = options.clone();
        none.sweep_seeds = 0;
        assert!(matches!(
            super::jobs(&none),
            Err(Error::InvalidOption {
                field: "sweep_seeds",
                ..
            })
        ));
    }

    /// A result for every job of the quick reproduction without running it: the
    /// comparison and the figures depend only on which runs exist and on their
    /// distances (10 + the seed of the key for every pursuer, two greedy
    /// evaluations).
    fn fake_runs() -> Vec<RunResult> {
        jobs(&ReproduceOptions::quick())
            .unwrap()
            .iter()
            .map(|job| RunResult {
                key: job.key,
                case: job.key.case(),
                method: job.spec.method,
                config: job.key.config(),
                reading: job.spec.scenario.delta_v.reading,
                dv: job.spec.scenario.delta_v.fraction,
                seed: job.spec.seed,
                episodes: job.spec.plan.episodes(),
                pursuers: vec![
                    PursuerResult {
                        min_distance: 10.0 + seed_of(job.key) as f64,
                        min_distance_exact: 1.0,
                        time_of_min: 0.0,
                        captured_at: None,
                    };
                    2
                ],
                evaluations: [0, job.spec.plan.episodes()]
                    .into_iter()
                    .map(|episode| EvaluationPoint {
                        episode,
                        min_distance: vec![5.0, 6.0],
                        min_distance_exact: vec![1.0, 2.0],
                    })
                    .collect(),
                curve: Vec::new(),
                curve_block: 1,
                deployed_from: None,
                trajectory: None,
            })
            .collect()
    }

    fn fake_reproduction() -> Reproduction {
        Reproduction {
            episodes: 400,
            seeds: 2,
            sweep_seeds: 2,
            runs: fake_runs(),
            comparison: Vec::new(),
            files: Vec::new(),
        }
    }

    /// Every axis names its unit, in parentheses.
    fn assert_units(figure: &Figure) {
        for panel in &figure.panels {
            for label in [&panel.x_label, &panel.y_label] {
                assert!(label.contains('(') && label.ends_with(')'), "{label:?}");
            }
        }
    }

    #[test]
    fn learning_curves_give_each_method_a_colour_and_each_pursuer_a_line_style() {
        let figure = learning_curve_figure(&fake_reproduction(), ConfigName::Default).unwrap();
        let series = &figure.panels[0].series;
        // Three learning methods and knowledge control, two pursuers each.
        assert_eq!(series.len(), 8);
        let method = |s: &Series| s.label.split(' ').next().map(str::to_owned);
        let pursuer = |s: &Series| s.label.split(' ').nth(1).map(str::to_owned);
        for a in series {
            for b in series {
                assert_eq!(a.color == b.color, method(a) == method(b), "{a:?} {b:?}");
                assert_eq!(a.line_style == b.line_style, pursuer(a) == pursuer(b));
            }
        }
        assert_eq!(figure.panels[0].x_label, "training episodes");
        assert!(figure.panels[0].y_label.ends_with("(length units)"));
    }

    #[test]
    fn the_sweep_figure_keeps_the_paper_configuration_off_its_linear_panel() {
        let figure = sweep_figure(&fake_reproduction()).unwrap();
        assert_units(&figure);
        let [linear, log] = &figure.panels[..] else {
            panic!("two panels: {}", figure.panels.len());
        };
        assert!(!linear.log_y && log.log_y);
        assert!(linear.series.iter().all(|s| !s.label.contains("paper")));
        assert_eq!(log.series.len(), linear.series.len() + 1);
        // Knowledge control's mean and range at every Delta v: seeds 0 and 1.
        let kc = &linear.series[0];
        assert_eq!(kc.ranges.len(), SWEEP_DV.len());
        for (&(x, lo, hi), dv) in kc.ranges.iter().zip(SWEEP_DV) {
            assert_eq!((x, lo, hi), (dv * 100.0, 10.0, 11.0));
        }
        // SK-FACL in its own colour, beside knowledge control's 30 % bar.
        for s in &log.series[1..] {
            assert_eq!(s.color, method_colour(Method::SkFacl));
            assert_ne!(s.color, kc.color);
            let offset = (s.points[0].0 - 30.0).abs();
            assert!((offset - 1.0).abs() < 1e-12, "{:?}", s.points);
        }
    }

    #[test]
    fn every_paper_value_is_compared_and_a_missing_run_is_an_error() {
        let runs = fake_runs();
        let comparison = compare(&runs).unwrap();
        // Per configuration: Case 2 compares SK-FACL with itself and the paper's
        // FACL with both bases; Fig. 17's SK-FACL once.
        let expected: usize = PAPER_VALUES
            .iter()
            .map(|v| match v.measured {
                Measured::Case2Trained { method, .. } => 2 * method.ours().len(),
                Measured::Fig17SkFacl { .. } => 2,
                _ => 1,
            })
            .sum();
        assert_eq!(comparison.len(), expected);
        // Two seeds: the mean of 10 and 11, and their range.
        let sk = comparison
            .iter()
            .find(|c| c.quantity.starts_with("Case 2, SK-FACL") && c.reading.contains("paper"))
            .unwrap();
        assert_eq!((sk.ours, sk.ours_range), (10.5, Some((10.0, 11.0))));
        let without: Vec<RunResult> = runs
            .iter()
            .filter(|r| !matches!(r.key, ReproduceKey::Fig17SkFacl { .. }))
            .cloned()
            .collect();
        assert!(matches!(compare(&without), Err(Error::MissingRun { .. })));
    }
}
