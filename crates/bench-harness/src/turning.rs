//! Turning evaders: why learning can end worse than its guide when the evader
//! turns, a tuning search over a distribution of evader behaviours, and the
//! comparison of knowledge control, SK-FACL and pure FACL over held-out turning
//! evaders (`skfacl turning`).
//!
//! The training and test distribution is Case 2's start (Delta v = 30 %, actuation)
//! with a [`RandomEvaderParams::default`] evader: each reset draws a straight line,
//! 1-3 scripted turns or a smart evader from its seed. Held-out behaviours are
//! resets from seeds the training never uses: [`TEST_SEED`]` + k` for the
//! comparison, [`SEARCH_SEED`]` + k` for the search's score, and the guard
//! validates on its own seeds ([`GuardParams::default`]).

use crate::Error;
use crate::atomic::write_atomic;
use crate::common::configs::{choose, random_config, reward_name};
pub use crate::common::scenarios::two_turns;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use sk_facl::{
    Agent, AngleFeature, FaclBase, GuardParams, LearningConfig, Method, MissMeasure, Mode, Reward,
    RewardParams, TraceParams, TrainConfig, ZemShaping, apollonius, evaluate,
    evaluate_with_trajectory, train_guarded, train_with_hook, zero_effort_miss,
};
use skfacl_facl::TraceKind;
use skfacl_pursuit_game::{
    AgentState, BehaviourSpec, Observation, PursuerObservation, PursuitGame, RandomEvaderParams,
    Scenario, Trajectory,
};
use std::fmt::Write as _;
use std::path::Path;

/// Held-out test behaviours of the comparison: resets `TEST_SEED + k`.
pub const TEST_SEED: u64 = 1_000_000;
/// Held-out behaviours that score the tuning search: resets `SEARCH_SEED + k`.
pub const SEARCH_SEED: u64 = 3_000_000;

/// The training and test distribution: Case 2's start with a random evader
/// ([`RandomEvaderParams::default`]).
pub fn behaviours() -> Scenario {
    Scenario::case2().with_evader_behaviour(BehaviourSpec::Random(RandomEvaderParams::default()))
}

/// Which behaviour reset `seed` draws in [`behaviours`]: `straight`, `scripted`
/// or `smart` (what the game draws, stream 1 of the seed; the scenario has no start
/// noise, so the course is its start heading).
pub fn behaviour_kind(seed: u64) -> &'static str {
    let scenario = behaviours();
    let BehaviourSpec::Random(params) = scenario.evader.behaviour else {
        return "straight";
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    match params.draw(scenario.evader.heading, &mut rng) {
        BehaviourSpec::Scripted { .. } => "scripted",
        BehaviourSpec::Smart(_) => "smart",
        _ => "straight",
    }
}

fn wrap(id: &str) -> impl Fn(sk_facl::Error) -> Error + '_ {
    move |source| Error::Experiment {
        id: id.to_owned(),
        source: Box::new(source),
    }
}

fn new_game(scenario: &Scenario, id: &str) -> Result<PursuitGame, Error> {
    PursuitGame::new(scenario.clone()).map_err(|e| wrap(id)(e.into()))
}

/// Misses per pursuer and episode, `[pursuer][episode]`: sampled, then exact.
pub type Misses = (Vec<Vec<f64>>, Vec<Vec<f64>>);

/// Greedy misses of `agent` on the resets `seeds`.
pub fn misses_on(
    agent: &mut Agent,
    game: &mut PursuitGame,
    seeds: &[u64],
) -> Result<Misses, sk_facl::Error> {
    let n = agent.num_pursuers();
    let mut sampled = vec![Vec::with_capacity(seeds.len()); n];
    let mut exact = vec![Vec::with_capacity(seeds.len()); n];
    for &seed in seeds {
        let m = evaluate(agent, game, seed, Mode::Greedy)?;
        for (i, p) in m.pursuers.iter().enumerate().take(n) {
            sampled[i].push(p.min_distance);
            exact[i].push(p.min_distance_exact);
        }
    }
    Ok((sampled, exact))
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn worst(v: &[f64]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

fn range(v: &[f64]) -> (f64, f64) {
    (
        v.iter().copied().fold(f64::INFINITY, f64::min),
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

fn kc_agent(pursuers: usize, id: &str) -> Result<Agent, Error> {
    LearningConfig::paper()
        .build(Method::KnowledgeControl, apollonius(), pursuers, 0)
        .map_err(wrap(id))
}

/// `agent` with the learners training left it (the guard's report keeps them).
fn with_learners(agent: &Agent, learners: &[sk_facl::AnyLearner]) -> Agent {
    let mut raw = agent.clone();
    for (i, l) in learners.iter().enumerate() {
        if let Some(slot) = raw.learner_mut(i) {
            slot.clone_from(l);
        }
    }
    raw
}

fn write_outputs(out: &Path, stem: &str, md: &str, json: &[u8]) -> Result<(), Error> {
    std::fs::create_dir_all(out).map_err(|source| Error::Io {
        path: out.to_owned(),
        source,
    })?;
    for (name, bytes) in [
        (format!("{stem}.md"), md.as_bytes()),
        (format!("{stem}.json"), json),
    ] {
        let path = out.join(name);
        write_atomic(&path, bytes).map_err(|source| Error::Io { path, source })?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------
// Diagnosis
// ---------------------------------------------------------------------------------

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
    traced.facl = traced.facl.with_gamma(1.0);
    traced.traces = Some(TraceParams {
        lambda: 0.9,
        kind: TraceKind::Accumulating,
    });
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
    pub method: String,
    /// Pursuer.
    pub pursuer: usize,
    /// Sampled miss.
    pub miss: f64,
    /// Start times of the evader's turns (s).
    pub turn_times: Vec<f64>,
    /// The pursuer's distance to the evader at each turn.
    pub distance_at_turns: Vec<f64>,
    /// Its zero-effort miss just before the first turn (the miss it was heading
    /// for had the evader not turned).
    pub zem_before_first_turn: Option<f64>,
    /// ZEM-shaping reward (scale 0.05) of the two steps at each turn (the jump of
    /// the prediction and the re-aim), summed over the turns.
    pub reward_at_turns: f64,
    /// ZEM-shaping reward of the other steps up to the closest approach.
    pub reward_before_pass: f64,
    /// ZEM-shaping reward of the other steps after the closest approach.
    pub reward_after_pass: f64,
    /// The ZEM-shaping return, `0.05 (ZEM_1 - ZEM_T)`.
    pub zem_return: f64,
    /// The distance at the horizon (`ZEM_T` once the evader runs away).
    pub final_distance: f64,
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
fn observations(t: &Trajectory, dt: f64) -> Vec<Observation> {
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

fn decompose(
    scenario: &'static str,
    method: &str,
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
        method: method.to_owned(),
        pursuer,
        miss: (0..=last).map(distance).fold(f64::INFINITY, f64::min),
        distance_at_turns: turn_times
            .iter()
            .map(|&time| distance(instant(time)))
            .collect(),
        turn_times,
        zem_before_first_turn,
        reward_at_turns: at_turns,
        reward_before_pass: before,
        reward_after_pass: after,
        zem_return: rewards.iter().sum(),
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
    let json = serde_json::to_vec_pretty(&diagnosis).map_err(Error::Json)?;
    write_outputs(
        out,
        "turning_diagnosis",
        &diagnosis_markdown(&diagnosis, options),
        &json,
    )?;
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
    let _ = writeln!(
        s,
        "\n## Where the reward went (greedy episode, seed 0; ZEM-shaping reward at scale 0.05)\n"
    );
    let _ = writeln!(
        s,
        "| scenario | pursuer | method | miss | turns at (s) | distance at the turns | ZEM before turn 1 | reward at the turns | other reward before the pass | reward after the pass | ZEM return | distance at 200 s |\n|---|---:|---|---:|---|---|---:|---:|---:|---:|---:|---:|"
    );
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.0}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for p in &d.decompositions {
        let _ = writeln!(
            s,
            "| {} | P{} | {} | {:.1} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} |",
            p.scenario,
            p.pursuer,
            p.method,
            p.miss,
            list(&p.turn_times),
            list(&p.distance_at_turns),
            p.zem_before_first_turn
                .map_or(String::from("—"), |z| format!("{z:.1}")),
            p.reward_at_turns,
            p.reward_before_pass,
            p.reward_after_pass,
            p.zem_return,
            p.final_distance
        );
    }
    s
}

// ---------------------------------------------------------------------------------
// Tuning search over the behaviour distribution
// ---------------------------------------------------------------------------------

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
    /// Final mean held-out sampled miss per pursuer, mean over seeds.
    pub mean_final: Vec<f64>,
    /// Final mean held-out exact miss per pursuer, mean over seeds.
    pub mean_final_exact: Vec<f64>,
    /// Worst single held-out sampled miss at the end, over seeds and pursuers.
    pub worst_final: f64,
}

/// The project default's learning parameters with ZEM shaping and with miss
/// potential: the two fixed candidates beside the paper's and the default itself.
fn objective_variants() -> [LearningConfig; 2] {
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
            let result = if scored.len() < runs.len() {
                SearchResult {
                    method: method.name(),
                    candidate: index,
                    config,
                    score: f64::INFINITY,
                    mean_final: vec![f64::INFINITY; n],
                    mean_final_exact: vec![f64::INFINITY; n],
                    worst_final: f64::INFINITY,
                }
            } else {
                let per_pursuer = |pick: &dyn Fn(&Scored) -> &Vec<f64>| -> Vec<f64> {
                    (0..n)
                        .map(|i| mean(&scored.iter().map(|s| pick(s)[i]).collect::<Vec<_>>()))
                        .collect()
                };
                SearchResult {
                    method: method.name(),
                    candidate: index,
                    config,
                    score: mean(&per_pursuer(&|s| &s.score)),
                    mean_final: per_pursuer(&|s| &s.final_sampled),
                    mean_final_exact: per_pursuer(&|s| &s.final_exact),
                    worst_final: scored.iter().map(|s| s.worst).fold(0.0, f64::max),
                }
            };
            Ok(result)
        })
        .collect::<Result<Vec<_>, _>>()?;
    results.sort_by(|a, b| {
        a.method
            .cmp(b.method)
            .then(a.score.total_cmp(&b.score))
            .then(a.candidate.cmp(&b.candidate))
    });
    let (md, csv) = search_tables(&results, &kc, configs.len(), options);
    std::fs::create_dir_all(out).map_err(|source| Error::Io {
        path: out.to_owned(),
        source,
    })?;
    for (name, bytes) in [
        ("turning_tune.md", md.into_bytes()),
        ("turning_tune.csv", csv.into_bytes()),
        (
            "turning_tune.json",
            serde_json::to_vec_pretty(&results).map_err(Error::Json)?,
        ),
    ] {
        let path = out.join(name);
        write_atomic(&path, &bytes).map_err(|source| Error::Io { path, source })?;
    }
    Ok(results)
}

fn config_columns(c: &LearningConfig) -> [String; 7] {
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
    let mut method = "";
    let mut rank = 0;
    for r in results {
        if r.method != method {
            method = r.method;
            rank = 0;
            let _ = write!(
                md,
                "\n## {method}\n\n| rank | cand. | score | final P0 | final P1 | worst | critic rate | actor rate | gamma | sigma | lambda | reward | s2 |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|\n"
            );
        }
        rank += 1;
        let columns = config_columns(&r.config);
        let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(f64::NAN);
        let _ = writeln!(
            csv,
            "{method},{rank},{},{},{},{},{},{},{},{}",
            r.candidate,
            r.score,
            at(&r.mean_final, 0),
            at(&r.mean_final, 1),
            at(&r.mean_final_exact, 0),
            at(&r.mean_final_exact, 1),
            r.worst_final,
            columns.join(",")
        );
        if rank <= 15 {
            let _ = writeln!(
                md,
                "| {rank} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {} |",
                r.candidate,
                r.score,
                at(&r.mean_final, 0),
                at(&r.mean_final, 1),
                r.worst_final,
                columns.join(" | ")
            );
        }
    }
    (md, csv)
}

// ---------------------------------------------------------------------------------
// The comparison over held-out behaviours
// ---------------------------------------------------------------------------------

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

const KINDS: [&str; 3] = ["straight", "scripted", "smart"];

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
    let json = serde_json::to_vec_pretty(&report).map_err(Error::Json)?;
    write_outputs(out, "turning", &turning_markdown(&report, options), &json)?;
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
    let _ = writeln!(
        s,
        "\n## Per pursuer (mean over seeds; range of the per-seed means)\n"
    );
    let _ = writeln!(
        s,
        "| policy | P0 mean | P0 worst | P1 mean | P1 worst | worse than KC (P0 / P1) |\n|---|---|---:|---|---:|---|"
    );
    for (key, label) in POLICIES {
        let runs: Vec<&PolicyResult> = r.policies.iter().filter(|p| p.policy == key).collect();
        if runs.is_empty() {
            continue;
        }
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
    let _ = writeln!(s, "\n## SK-FACL per seed, guarded (unguarded)\n");
    let _ = writeln!(
        s,
        "| policy | seed | P0 mean | P0 worst | P1 mean | P1 worst | deployed from episode (P0 / P1) | checks rejected (P0 / P1) | validation episodes |\n|---|---:|---|---|---|---|---|---|---:|"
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
    for (key, label) in POLICIES {
        let runs: Vec<&PolicyResult> = r.policies.iter().filter(|p| p.policy == key).collect();
        if runs.is_empty() {
            continue;
        }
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
    let _ = writeln!(
        s,
        "\n## The presets, with policies trained on the distribution: sampled miss P0 / P1 (mean over seeds; range)\n"
    );
    let _ = writeln!(
        s,
        "| policy | Case 2 | Case 3, smart evader | Case 3, two scripted turns |\n|---|---|---|---|"
    );
    for (key, label) in POLICIES {
        let runs: Vec<&PolicyResult> = r.policies.iter().filter(|p| p.policy == key).collect();
        if runs.is_empty() {
            continue;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_decomposition_adds_up_to_the_zem_return() {
        let mut game = PursuitGame::new(two_turns()).unwrap();
        let mut kc = kc_agent(2, "test").unwrap();
        let (m, t) = evaluate_with_trajectory(&mut kc, &mut game, 0, Mode::Greedy).unwrap();
        for i in 0..2 {
            let d = decompose("two turns", "kc", &t, 1.0, i);
            assert_eq!(d.turn_times, vec![35.0, 60.0]);
            assert!((d.miss - m.pursuers[i].min_distance).abs() < 1e-9);
            let parts = d.reward_at_turns + d.reward_before_pass + d.reward_after_pass;
            assert!((parts - d.zem_return).abs() < 1e-9, "{d:?}");
            // Receding at the horizon: ZEM_T is the distance there.
            let obs = observations(&t, 1.0);
            let (a, b) = (&obs[1], &obs[0]);
            let v = (a.pursuers[i].position - b.pursuers[i].position)
                - (a.evader.position - b.evader.position);
            let zem_1 = zero_effort_miss(a.pursuers[i].position - a.evader.position, v);
            assert!(
                (d.zem_return - 0.05 * (zem_1 - d.final_distance)).abs() < 1e-6,
                "{d:?}"
            );
        }
    }

    #[test]
    fn held_out_kinds_are_the_draws() {
        let kinds: Vec<&str> = (0..60).map(|k| behaviour_kind(TEST_SEED + k)).collect();
        for kind in KINDS {
            assert!(kinds.contains(&kind), "{kind} missing in {kinds:?}");
        }
        // The same seed, the same kind.
        assert_eq!(behaviour_kind(TEST_SEED + 3), kinds[3]);
    }

    #[test]
    fn candidates_start_with_the_fixed_ones_and_are_reproducible() {
        let a = search_candidates(5, 9);
        assert_eq!(a, search_candidates(5, 9));
        assert_eq!(a[0], LearningConfig::paper());
        assert_eq!(a[1], LearningConfig::project_default());
        assert_eq!(a.len(), 2 + 1 + 5);
        for variant in objective_variants() {
            assert!(a[..3].contains(&variant));
        }
    }
}
