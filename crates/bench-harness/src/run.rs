//! One run, the unit of every sweep: build the game and the agent, train,
//! evaluate.
//!
//! A [`RunSpec`] says everything a run needs (scenario, method, guide law,
//! learning configuration, seed and a [`Plan`]) and serialises, so a run can be
//! written out as one line (`skfacl jobs`), run elsewhere (`skfacl run-job`) and
//! checked against the configuration that asked for it (`--resume`).
//! [`RunSpec::run`] builds the built-in agent of its method; [`run_agent`] runs the
//! same plan for an agent built by hand, with any guide law, learner, features
//! and reward, for any number of pursuers.
//!
//! ```
//! use sk_facl::{LearningConfig, Method};
//! use skfacl_bench_harness::run::RunSpec;
//! use skfacl_pursuit_game::Scenario;
//!
//! // SK-FACL with the default configuration, 20 training episodes evaluated
//! // every 10, then one recorded greedy episode.
//! let config = LearningConfig::project_default();
//! let spec = RunSpec::new(Scenario::case2(), Method::SkFacl, config, 0)
//!     .trained(20, Some(10))
//!     .with_record(true);
//! let output = spec.run(&|_| {})?;
//! assert_eq!(output.report.as_ref().map(|r| r.evaluations.len()), Some(3));
//! assert_eq!(output.evaluations[0].pursuers.len(), 2);
//! assert_eq!(output.trajectory.as_ref().map(|t| t.len()), Some(201));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use serde::{Deserialize, Serialize};
use sk_facl::{
    FeatureMap, GuardParams, Guide, LearningConfig, Method, Mode, Progress, Reward, SkFacl,
    TrainConfig, TrainReport, evaluate, evaluate_with_trajectory, train, train_guarded,
};
use skfacl_apollonius::GuideLaw;
use skfacl_facl::Learner;
use skfacl_pursuit_game::{EpisodeMetrics, Observation, PursuitGame, Scenario, Trajectory};

/// What a run does with its agent: train, then evaluate greedily.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// Training; `None` evaluates the agent as built (knowledge control, or a
    /// learner's initial policy).
    pub training: Option<TrainConfig>,
    /// Environment seeds of the greedy evaluations after training, in order (for
    /// the paper's fixed start any seed gives the same episode; with random starts
    /// each seed is one start).
    pub evaluations: Vec<u64>,
    /// Record the trajectory of the first of those evaluations.
    pub record: bool,
    /// Train with this guard ([`sk_facl::train_guarded`]): the evaluations are then
    /// of the policy it deploys. `None` (the default) trains plainly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard: Option<GuardParams>,
}

impl Plan {
    /// Training episodes (0 without training).
    pub fn episodes(&self) -> usize {
        self.training.map_or(0, |t| t.episodes)
    }

    /// Episodes simulated in all: training, the periodic evaluations during it, the
    /// guard's validations (its planned checks and two more for the final
    /// combination) and the evaluations after it.
    pub fn simulated_episodes(&self) -> u128 {
        let (episodes, periodic, guarded) = self.training.map_or((0, 0, 0), |t| {
            let episodes = t.episodes as u128;
            let periodic = t
                .eval_every
                .filter(|&k| k > 0)
                .map_or(0, |k| episodes / k as u128 + 1);
            let guarded = self.guard.map_or(0, |g| {
                (g.planned_episodes(t.episodes) as u128)
                    .saturating_add(2u128.saturating_mul(g.episodes as u128))
            });
            (episodes, periodic, guarded)
        });
        episodes
            .saturating_add(periodic)
            .saturating_add(guarded)
            .saturating_add(self.evaluations.len() as u128)
    }
}

/// The `with_*` methods of [`RunSpec`], one per field of its [`Plan`], each with
/// its own docs: `name(argument: Type) sets field;` writes a `#[must_use]` method
/// that returns the spec with `plan.field` replaced by `argument`.
macro_rules! plan_setters {
    ($($(#[$doc:meta])+ $name:ident($arg:ident: $type:ty) sets $field:ident;)+) => {
        $(
            $(#[$doc])+
            #[must_use]
            pub fn $name(mut self, $arg: $type) -> Self {
                self.plan.$field = $arg;
                self
            }
        )+
    };
}

/// Everything one run needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// The scenario, its pursuer count included.
    pub scenario: Scenario,
    /// The method.
    pub method: Method,
    /// The knowledge controller of knowledge control and SK-FACL (pure FACL steers
    /// with its base instead).
    pub guide: Guide,
    /// The learning configuration (knowledge control learns nothing; the harness
    /// gives it the paper's).
    pub config: LearningConfig,
    /// Seed of the learners' exploration.
    pub seed: u64,
    /// Training and evaluations.
    pub plan: Plan,
}

impl RunSpec {
    /// `method` on `scenario` with `config` (the paper's for knowledge control,
    /// [`config_for`]), the paper's Apollonius guide and learning seed `seed`; the
    /// plan: no training, one greedy evaluation (environment seed 0), nothing
    /// recorded. The `with_*` methods change the plan.
    pub fn new(scenario: Scenario, method: Method, config: LearningConfig, seed: u64) -> Self {
        Self {
            scenario,
            method,
            guide: sk_facl::apollonius(),
            config: config_for(method, config),
            seed,
            plan: Plan {
                training: None,
                evaluations: vec![0],
                record: false,
                guard: None,
            },
        }
    }

    /// This run trained for `episodes` episodes from environment seed `seed` (the
    /// learning seed), greedy evaluations every `eval_every` episodes (at
    /// environment seed 0) during training.
    #[must_use]
    pub fn trained(mut self, episodes: usize, eval_every: Option<usize>) -> Self {
        self.plan.training = Some(TrainConfig {
            episodes,
            env_seed: self.seed,
            eval_every,
            eval_seed: 0,
        });
        self
    }

    plan_setters! {
        /// This run with `training` (none: evaluate the agent as built).
        with_training(training: Option<TrainConfig>) sets training;
        /// This run evaluated greedily after training at each of `seeds`.
        with_evaluations(seeds: Vec<u64>) sets evaluations;
        /// This run recording the first evaluation's trajectory, if `record`.
        with_record(record: bool) sets record;
        /// This run trained with `guard` (none: trained plainly).
        with_guard(guard: Option<GuardParams>) sets guard;
    }

    /// Builds the agent of [`RunSpec::method`] for the scenario's pursuers and runs
    /// [`RunSpec::plan`] ([`run_agent`]).
    ///
    /// `progress` is called with the number of training episodes just finished
    /// (in steps of about 1 % of the training).
    ///
    /// # Errors
    /// A [`RunError`] naming the stage that failed.
    pub fn run(&self, progress: &(dyn Fn(u64) + Sync)) -> Result<RunOutput, RunError> {
        let mut agent = self
            .config
            .build(
                self.method,
                self.guide,
                self.scenario.pursuers.len(),
                self.seed,
            )
            .map_err(|source| RunError {
                stage: Stage::Build,
                source,
            })?;
        run_agent(&mut agent, &self.scenario, &self.plan, progress)
    }
}

/// What a run returns.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// The training report (learning curve and periodic greedy evaluations), when
    /// the plan trains.
    pub report: Option<TrainReport>,
    /// The greedy evaluations after training, one per seed of [`Plan::evaluations`].
    pub evaluations: Vec<EpisodeMetrics>,
    /// The first evaluation's trajectory, when [`Plan::record`] is set.
    pub trajectory: Option<Trajectory>,
    /// With [`Plan::guard`]: per pursuer, the training episode of the policy the
    /// guard deployed (0: the policy training started from).
    pub deployed_from: Option<Vec<usize>>,
}

/// The stage of a run that failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Building the game or the agent (an invalid scenario or configuration).
    Build,
    /// Training (for example a diverged learner).
    Train,
    /// A greedy evaluation after training.
    Evaluate,
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stage::Build => "building the game and agent",
            Stage::Train => "training",
            Stage::Evaluate => "evaluating",
        })
    }
}

/// A failed run: the stage (its message) and the reason (its `source()`).
#[derive(Debug, thiserror::Error)]
#[error("{stage}")]
pub struct RunError {
    /// Where it failed.
    pub stage: Stage,
    /// Why.
    #[source]
    pub source: sk_facl::Error,
}

/// Runs `plan` for `agent` on a fresh game of `scenario`: trains (if the plan
/// says so), then evaluates greedily at every seed of [`Plan::evaluations`],
/// recording the first trajectory if asked. The same game carries the training
/// and the evaluations, as `skfacl train` does.
///
/// Any agent the library can train runs here: a guide law of the user's, another
/// learner, features or reward, and any number of pursuers (the agent must have
/// one learner per pursuer of the scenario).
///
/// # Errors
/// A [`RunError`]: [`Stage::Build`] for a scenario the game refuses,
/// [`Stage::Train`] and [`Stage::Evaluate`] for the first failing episode.
pub fn run_agent<G, L, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    scenario: &Scenario,
    plan: &Plan,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<RunOutput, RunError>
where
    G: GuideLaw,
    L: Learner + Clone,
    F: FeatureMap<Observation> + Clone,
    R: Reward<Observation> + Clone,
{
    let fail = |stage| move |source| RunError { stage, source };
    let mut game = PursuitGame::new(scenario.clone())
        .map_err(|e| fail(Stage::Build)(sk_facl::Error::from(e)))?;
    let mut deployed_from = None;
    let report = match plan.training {
        Some(config) if config.episodes > 0 => {
            let report_every = (config.episodes / 100).max(1);
            let show = |p: Progress| {
                if p.done.is_multiple_of(report_every) {
                    progress(report_every as u64);
                } else if p.done == p.total {
                    progress((p.done % report_every) as u64);
                }
            };
            let report = match &plan.guard {
                Some(guard) => {
                    let (report, decision) = train_guarded(agent, &mut game, &config, guard, show)
                        .map_err(fail(Stage::Train))?;
                    deployed_from = Some(decision.deployed_from);
                    report
                }
                None => train(agent, &mut game, &config, show).map_err(fail(Stage::Train))?,
            };
            Some(report)
        }
        _ => None,
    };
    let mut evaluations = Vec::with_capacity(plan.evaluations.len());
    let mut trajectory = None;
    for (k, &seed) in plan.evaluations.iter().enumerate() {
        let metrics = if k == 0 && plan.record {
            let (metrics, recorded) =
                evaluate_with_trajectory(agent, &mut game, seed, Mode::Greedy)
                    .map_err(fail(Stage::Evaluate))?;
            trajectory = Some(recorded);
            metrics
        } else {
            evaluate(agent, &mut game, seed, Mode::Greedy).map_err(fail(Stage::Evaluate))?
        };
        evaluations.push(metrics);
    }
    Ok(RunOutput {
        report,
        evaluations,
        trajectory,
        deployed_from,
    })
}

/// A greedy evaluation during training: what the reproduction's learning curves
/// and the eq. (25) study's rows hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationPoint {
    /// Training episodes completed.
    pub episode: usize,
    /// Sampled minimum distance per pursuer.
    pub min_distance: Vec<f64>,
    /// Exact closest approach per pursuer.
    pub min_distance_exact: Vec<f64>,
}

impl EvaluationPoint {
    /// The greedy episode `metrics` after `episode` training episodes.
    pub fn of(episode: usize, metrics: &EpisodeMetrics) -> Self {
        let (min_distance, min_distance_exact) = misses(metrics);
        Self {
            episode,
            min_distance,
            min_distance_exact,
        }
    }
}

/// `(sampled, exact)` minimum distance per pursuer of one episode.
pub fn misses(metrics: &EpisodeMetrics) -> (Vec<f64>, Vec<f64>) {
    (
        metrics.pursuers.iter().map(|p| p.min_distance).collect(),
        metrics
            .pursuers
            .iter()
            .map(|p| p.min_distance_exact)
            .collect(),
    )
}

/// The learning configuration of a method in the harness: `config` for a
/// learning method, the paper's for knowledge control (which learns nothing; a
/// fixed value keeps its runs' configurations equal whatever the sweep's).
pub fn config_for(method: Method, config: LearningConfig) -> LearningConfig {
    if method.learns() {
        config
    } else {
        LearningConfig::paper()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sk_facl::{FeatureParams, RewardParams, apollonius};
    use skfacl_apollonius::{Engagement, Error as GuideError};
    use skfacl_facl::{Facl, FaclParams};

    fn plan(episodes: usize) -> Plan {
        Plan {
            training: Some(TrainConfig {
                episodes,
                env_seed: 3,
                eval_every: Some(5),
                eval_seed: 0,
            }),
            evaluations: vec![0, 1],
            record: true,
            guard: None,
        }
    }

    #[test]
    fn run_is_train_then_evaluate() {
        let spec = RunSpec {
            scenario: Scenario::case2(),
            method: Method::SkFacl,
            guide: apollonius(),
            config: LearningConfig::project_default(),
            seed: 4,
            plan: plan(10),
        };
        let output = spec.run(&|_| {}).unwrap();
        // The same by hand, with the library's own functions.
        let mut game = PursuitGame::new(Scenario::case2()).unwrap();
        let mut agent = LearningConfig::project_default()
            .build(Method::SkFacl, apollonius(), 2, 4)
            .unwrap();
        let config = plan(10).training.unwrap();
        let report = train(&mut agent, &mut game, &config, |_| {}).unwrap();
        let (first, trajectory) =
            evaluate_with_trajectory(&mut agent, &mut game, 0, Mode::Greedy).unwrap();
        let second = evaluate(&mut agent, &mut game, 1, Mode::Greedy).unwrap();
        assert_eq!(output.report, Some(report));
        assert_eq!(output.evaluations, vec![first, second]);
        assert_eq!(output.trajectory, Some(trajectory));
        assert_eq!(spec.plan.simulated_episodes(), 10 + 3 + 2);
    }

    #[test]
    fn progress_adds_up_to_the_training_episodes() {
        let total = std::sync::atomic::AtomicU64::new(0);
        let spec = RunSpec {
            scenario: Scenario::case2(),
            method: Method::SkFacl,
            guide: apollonius(),
            config: LearningConfig::project_default(),
            seed: 0,
            plan: plan(250),
        };
        spec.run(&|n| {
            total.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
        assert_eq!(total.into_inner(), 250);
    }

    #[test]
    fn a_hand_built_agent_with_its_own_guide_law_and_three_pursuers_runs() {
        // A guide law of the user's (a closure: head at the evader) and a third
        // pursuer: nothing of the harness assumes the built-in laws or two pursuers.
        let law = |e: &Engagement| -> Result<f64, GuideError> {
            let d = e.evader - e.pursuer;
            Ok(libm::atan2(d.y, d.x))
        };
        let mut scenario = Scenario::case2();
        let mut extra = scenario.pursuers[0].clone();
        extra.position.y += 500.0;
        scenario.pursuers.push(extra);
        let learners = (0..3)
            .map(|_| Facl::new(Facl::paper_grid(), FaclParams::paper().check().unwrap()))
            .collect();
        let mut agent = SkFacl::try_new(
            law,
            learners,
            FeatureParams::default().check().unwrap(),
            RewardParams::default().check().unwrap(),
            0,
        )
        .unwrap();
        let output = run_agent(&mut agent, &scenario, &plan(6), &|_| {}).unwrap();
        assert_eq!(output.evaluations[0].pursuers.len(), 3);
        assert_eq!(output.trajectory.map(|t| t.pursuers.len()), Some(3));
    }

    #[test]
    fn failures_name_their_stage() {
        let mut spec = RunSpec {
            scenario: Scenario::case2(),
            method: Method::SkFacl,
            guide: apollonius(),
            config: LearningConfig::project_default(),
            seed: 0,
            plan: plan(2),
        };
        spec.config.facl = spec.config.facl.with_critic_rate(-1.0);
        let error = spec.run(&|_| {}).unwrap_err();
        assert_eq!(error.stage, Stage::Build);
        assert!(
            sk_facl::Report(&error).to_string().contains("critic_rate"),
            "{error}"
        );
        spec.config = LearningConfig::project_default();
        spec.scenario.dt = 0.0;
        assert_eq!(spec.run(&|_| {}).unwrap_err().stage, Stage::Build);
        // One learner for Case 2's two pursuers: the first training episode fails.
        let mut agent = LearningConfig::project_default()
            .build(Method::SkFacl, apollonius(), 1, 0)
            .unwrap();
        let error = run_agent(&mut agent, &Scenario::case2(), &plan(2), &|_| {}).unwrap_err();
        assert_eq!(error.stage, Stage::Train);
    }
}
