//! # sk-facl
//!
//! SK-FACL (paper sections 3 and 4.2): each pursuer flies
//! `theta_SK = theta_guide + a'`, the heading of a guide law computed from its
//! (possibly wrong) beliefs plus the explored action of its own fuzzy actor–critic
//! learner. This crate composes the lower crates:
//!
//! - a [`GuideLaw`](skfacl_apollonius::GuideLaw) from `skfacl-apollonius`,
//! - a [`Learner`](skfacl_facl::Learner) from `skfacl-facl`,
//! - the [`PursuitGame`](skfacl_pursuit_game::PursuitGame) environment,
//!
//! with the paper's state ([`Features`], section 4.2), its reward ([`PaperReward`],
//! eq. 25, with every reading selectable) and objective-aligned alternatives
//! ([`TerminalMiss`], [`ZemShaping`], [`MissPotential`]), a [`train`]er that records
//! learning curves, a guarded trainer ([`train_guarded`]) that deploys a learned
//! correction only where validation finds it no worse than the guide, and an
//! [`evaluate`] function.
//!
//! Knowledge control, SK-FACL and pure FACL are one type, [`SkFacl`], with different
//! parts ([`Method`]).
//!
//! The two-sided game (`docs/two-sided.md`): in a game with a controlled evader the
//! evader is one more agent, and the same composition learns for it, with its own
//! features and reward ([`EvaderFeatures`], [`EvaderReward`],
//! [`EvaderLearningConfig`]) over a goal-seeking guide ([`evader_engagement`]).
//! [`run_teams`] and [`train_teams`] step several teams in one environment, each in
//! its own [`Mode`]; [`selfplay`] alternates the learning side; [`EvaderPolicy`] files
//! are marked with their [`Side`].
//!
//! ```
//! use sk_facl::{LearningConfig, Method, Mode, TrainConfig, apollonius, evaluate, train};
//! use skfacl_pursuit_game::{PursuitGame, Scenario};
//!
//! let mut game = PursuitGame::new(Scenario::case2())?; // Delta v = 30 %
//! let config = LearningConfig::paper();
//!
//! let mut kc = config.build(Method::KnowledgeControl, apollonius(), 2, 0)?;
//! let kc_metrics = evaluate(&mut kc, &mut game, 0, Mode::Greedy)?;
//!
//! let mut sk = config.build(Method::SkFacl, apollonius(), 2, 7)?;
//! let report = train(&mut sk, &mut game, &TrainConfig { episodes: 20, ..Default::default() }, |_| {})?;
//! assert_eq!(report.curve.miss[0].len(), 20);
//! let sk_metrics = evaluate(&mut sk, &mut game, 0, Mode::Greedy)?;
//! println!("KC {:.1} vs SK-FACL {:.1}", kc_metrics.pursuers[0].min_distance, sk_metrics.pursuers[0].min_distance);
//! # Ok::<(), sk_facl::Error>(())
//! ```

mod agent;
mod batch;
mod checkpoint;
mod config;
mod error;
mod evader;
mod features;
mod guard;
mod guide;
mod learners;
mod meta;
mod mixture;
mod policy;
mod population;
mod record;
mod reward;
mod rules;
mod teams;
mod train;
mod trainer;
mod two_sided;

/// Hand-built observations for the unit tests, shared with the integration tests.
#[cfg(test)]
#[path = "../tests/support/observation.rs"]
mod test_observation;

pub use agent::{EpisodeOutcome, Mode, Replan, SkFacl};
pub use batch::{
    BatchResult, BatchRun, BatchTeam, LaneLearner, Unbatchable, train_batch, train_batch_with_hook,
    train_guarded_pursuit_batch, train_pursuit_batch, train_pursuit_batch_with_hook,
};
pub use checkpoint::{
    AgentState, CHECKPOINT_FORMAT, CHECKPOINT_VERSION, Checkpoint, CheckpointError, GuardState,
    LearnerSlot, RunSpec, RunState, SavedCheck,
};
pub use config::{
    Agent, EvaderAgent, EvaderLearningConfig, FaclBase, FeatureSpec, LearningConfig, Method,
    RewardSpec, TraceParams, ValidLearningConfig, apollonius,
};
pub use error::{EnvironmentError, Error, LearnerError, Report};
pub use evader::{EvaderFeatureParams, EvaderFeatures, EvaderReward, EvaderRewardParams};
pub use features::{
    ANGLE_UNIVERSE, AngleFeature, DISTANCE_UNIVERSE, FeatureMap, FeatureParams, Features,
};
pub use guard::{
    GuardCheck, GuardParams, GuardReport, GuardScore, Guarded, MissScore, validate_greedy,
};
pub use guide::{Engagements, Guide, engagement, evader_engagement, evader_threats};
pub use learners::{AnyLearner, NoLearning};
pub use meta::{META_ITERATIONS, META_PRUNE, MetaGame, MetaSolution};
pub use mixture::{
    LoadedPolicy, MIXTURE_FORMAT, MIXTURE_VERSION, Mixture, MixtureMember, MixturePolicy,
    is_mixture, load_evader, load_pursuers,
};
pub use policy::{
    EvaderPolicy, PolicyError, Side, TEAM_POLICY_FORMAT, TEAM_POLICY_VERSION, TeamPolicy,
};
pub use population::{
    Exploitability, FictitiousConfig, FictitiousReport, FictitiousRound, MetaSolver,
    population_selfplay,
};
pub use record::{StepRecord, evaluate_with_steps};
pub use reward::{
    AnyReward, BonusTerm, GlobalTiming, LocalTerm, MissMeasure, MissPotential, PaperReward,
    PaperRewardParams, Reward, RewardParams, TerminalMiss, ZemShaping, zero_effort_miss,
};
pub use rules::{InputMeaning, describe_inputs, input_meanings, rule_table};
pub use teams::{
    Entry, Team, TeamsReport, evaluate_teams, run_teams, train_teams, train_teams_with_payoff,
};
pub use train::{
    EvalEnvironment, Evaluation, LearningCurve, Progress, TrainConfig, TrainEnvironment,
    TrainReport, episode_seed, evaluate, evaluate_with_trajectory,
};
pub use trainer::{
    GuardedTrainer, Trainer, train, train_guarded, train_guarded_by, train_with_hook,
};
pub use two_sided::{
    PairEvaluation, SelfPlayConfig, SelfPlayReport, SelfPlayRound, evaluate_pair, evaluate_starts,
    selfplay, start_seed,
};
