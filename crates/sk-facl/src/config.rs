//! The paper's methods as compositions, and learning configurations.

use crate::Error;
use crate::agent::{Replan, SkFacl};
use crate::evader::{EvaderFeatureParams, EvaderFeatures, EvaderReward, EvaderRewardParams};
use crate::features::{FeatureParams, Features};
use crate::guide::Guide;
use crate::learners::{AnyLearner, NoLearning};
use crate::reward::{AnyReward, RewardParams};
use skfacl_apollonius::{Apollonius, Fixed};
use skfacl_facl::{Facl, FaclLambdaParams, FaclParams, FaclValidParams, TraceKind};
use skfacl_fuzzy::RuleGrid;

/// The agent type every built-in method is an instance of.
pub type Agent = SkFacl<Guide, AnyLearner, Features, AnyReward>;

/// The evader's agent in the two-sided game: the same composition with the evader's
/// features and reward ([`EvaderLearningConfig::build`](ValidLearningConfig::build)).
pub type EvaderAgent = SkFacl<Guide, AnyLearner, EvaderFeatures, EvaderReward>;

/// The learning configuration of the evader: the same learner, its own features
/// and reward.
pub type EvaderLearningConfig = LearningConfig<EvaderFeatureParams, EvaderRewardParams>;

/// What a configuration's `features` builds: a side's feature map, and the rule grid
/// its inputs are fuzzified on.
pub trait FeatureSpec {
    /// The feature map.
    type Map: Clone + std::fmt::Debug;
    /// Validates the parameters and builds the map.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field.
    fn check(&self) -> Result<Self::Map, Error>;
    /// The rule grid of the learners that read this map.
    fn grid(&self) -> RuleGrid;
}

/// What a configuration's `reward` builds.
pub trait RewardSpec {
    /// The reward.
    type Reward: Clone + std::fmt::Debug;
    /// Validates the parameters and builds the reward.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field.
    fn check(&self) -> Result<Self::Reward, Error>;
}

/// The pursuers' features, on the paper's grid.
impl FeatureSpec for FeatureParams {
    type Map = Features;

    fn check(&self) -> Result<Features, Error> {
        FeatureParams::check(self)
    }

    fn grid(&self) -> RuleGrid {
        Facl::paper_grid()
    }
}

/// The evader's features, on its grid ([`EvaderFeatures::grid`]).
impl FeatureSpec for EvaderFeatureParams {
    type Map = EvaderFeatures;

    fn check(&self) -> Result<EvaderFeatures, Error> {
        EvaderFeatureParams::check(self)
    }

    fn grid(&self) -> RuleGrid {
        EvaderFeatures::grid()
    }
}

impl RewardSpec for RewardParams {
    type Reward = AnyReward;

    fn check(&self) -> Result<AnyReward, Error> {
        RewardParams::check(self)
    }
}

impl RewardSpec for EvaderRewardParams {
    type Reward = EvaderReward;

    fn check(&self) -> Result<EvaderReward, Error> {
        EvaderRewardParams::check(self)
    }
}

/// What the learner of pure FACL adds its action to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaclBase {
    /// The line of sight (pure pursuit): the actor learns a correction to it. The
    /// default: a base with no model knowledge but the geometry.
    #[default]
    LineOfSight,
    /// Heading 0: the actor commands the absolute heading.
    Absolute,
}

/// The paper's three methods (section 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Knowledge control: the guide law alone.
    KnowledgeControl,
    /// SK-FACL: the guide law plus a FACL correction.
    SkFacl,
    /// Pure FACL over a base with no model knowledge.
    Facl(FaclBase),
}

impl Method {
    /// Short name (`kc`, `sk-facl`, `facl-los`, `facl-abs`).
    pub fn name(&self) -> &'static str {
        match self {
            Method::KnowledgeControl => "kc",
            Method::SkFacl => "sk-facl",
            Method::Facl(FaclBase::LineOfSight) => "facl-los",
            Method::Facl(FaclBase::Absolute) => "facl-abs",
        }
    }

    /// True if the method learns.
    pub fn learns(&self) -> bool {
        !matches!(self, Method::KnowledgeControl)
    }
}

/// Eligibility traces (FACL(lambda)); beyond the paper, which uses one-step TD.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TraceParams {
    /// Trace decay `lambda` in `[0, 1]`.
    pub lambda: f64,
    /// Accumulating or replacing traces.
    pub kind: TraceKind,
}

/// Everything that defines how a learning method learns: the pursuers' by default
/// (`LearningConfig`), the evader's as [`EvaderLearningConfig`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    deny_unknown_fields,
    default,
    bound(deserialize = "Fe: serde::Deserialize<'de> + Default, \
                         Re: serde::Deserialize<'de> + Default")
)]
pub struct LearningConfig<Fe = FeatureParams, Re = RewardParams> {
    /// FACL hyperparameters.
    pub facl: FaclParams,
    /// Eligibility traces; `None` is the paper's one-step FACL.
    pub traces: Option<TraceParams>,
    /// State features.
    pub features: Fe,
    /// Reward.
    pub reward: Re,
    /// Guide replanning.
    pub replan: Replan,
    /// Bootstrap `V` at the horizon instead of treating it as terminal.
    pub bootstrap_truncated: bool,
}

/// The paper's learner (see [`LearningConfig::paper`]) with the default features and
/// reward.
impl<Fe: Default, Re: Default> Default for LearningConfig<Fe, Re> {
    fn default() -> Self {
        Self {
            facl: FaclParams::paper(),
            traces: None,
            features: Fe::default(),
            reward: Re::default(),
            replan: Replan::EveryStep,
            bootstrap_truncated: false,
        }
    }
}

impl EvaderLearningConfig {
    /// The evader's default: the pursuers' default learner
    /// ([`LearningConfig::project_default`]: rates 0.001, `gamma = 0.95`, one-step)
    /// with four times its exploration (`sigma = 0.2` rad), the evader's features,
    /// and its reward on the nearest distance so far
    /// ([`EvaderRewardParams::predicted`] off). Against the duel's
    /// knowledge-control pursuers each change was measured (`docs/two-sided.md`):
    /// with the predicted miss the learner trades the goal for a course that
    /// predicts a large miss; with `sigma = 0.05` it does not find the wide detour
    /// that the payoff rewards; a longer horizon (`gamma` 0.98 to 1, with or
    /// without traces) made it lose the goal in training.
    pub fn evader_default() -> Self {
        let mut config = Self::predicted_miss();
        config.facl = config.facl.with_sigma(0.2);
        config.reward.predicted = false;
        config
    }

    /// The evader's first configuration, kept for the studies measured with it
    /// (`skfacl two-sided`): the pursuers' default learner (`sigma = 0.05`), the
    /// evader's features, and its reward with the predicted miss
    /// ([`EvaderRewardParams::predicted`] on).
    pub fn predicted_miss() -> Self {
        Self {
            facl: LearningConfig::project_default().facl,
            ..Self::default()
        }
    }
}

impl LearningConfig {
    /// The paper's configuration (section 5.2): `alpha_L = beta_L = 0.001`,
    /// `gamma = 0.93`, `sigma = 0.02`, eq. (25) with `v1..v4 = 10, 1, 1.05, 80`
    /// (corrected local term, exponential bonus, global terms every step), guide
    /// replanned every step.
    pub fn paper() -> Self {
        Self {
            facl: FaclParams::paper(),
            traces: None,
            features: FeatureParams::default(),
            reward: RewardParams::default(),
            replan: Replan::EveryStep,
            bootstrap_truncated: false,
        }
    }

    /// The project's default configuration: the best one found by the tuning
    /// harness (see `docs/learning.md` for the search and the reasons).
    pub fn project_default() -> Self {
        Self {
            // The paper's learning rates; a little more exploration and a longer
            // horizon than the paper. With rates of 0.05 the policy reaches the same
            // misses sooner but one pursuer drifts away after ~100k episodes.
            facl: FaclParams::paper()
                .with_critic_rate(0.001)
                .with_actor_rate(0.001)
                .with_gamma(0.95)
                .with_sigma(0.05),
            traces: None,
            features: FeatureParams {
                angle: crate::features::AngleFeature::LineOfSight,
                ..FeatureParams::default()
            },
            reward: RewardParams::ZemShaping {
                scale: 0.05,
                stop_at_pass: false,
            },
            replan: Replan::EveryStep,
            bootstrap_truncated: false,
        }
    }
}

impl<Fe: FeatureSpec + Copy, Re: RewardSpec + Copy> LearningConfig<Fe, Re> {
    /// Checks every part (FACL hyperparameters and traces, features, reward, replan)
    /// and returns the configuration that [`ValidLearningConfig::build`] builds from.
    ///
    /// # Errors
    /// [`Error::InvalidFacl`] for bad hyperparameters or traces (the FACL error names
    /// the field, e.g. `critic_rate` or `lambda`), [`Error::InvalidParameter`] for bad
    /// features, reward or `replan = every(0)`, naming the field.
    pub fn check(&self) -> Result<ValidLearningConfig<Fe, Re>, Error> {
        let learner = match self.traces {
            None => self.facl.check(),
            Some(t) => FaclLambdaParams {
                facl: self.facl,
                lambda: t.lambda,
                trace: t.kind,
            }
            .check(),
        }
        .map_err(Error::InvalidFacl)?;
        let features = self.features.check()?;
        let reward = self.reward.check()?;
        if self.replan == Replan::Every(0) {
            return Err(Error::InvalidParameter {
                field: "replan.every",
                value: 0.0,
                reason: "must be at least 1 step",
            });
        }
        Ok(ValidLearningConfig {
            config: *self,
            learner,
            features,
            reward,
            grid: self.features.grid(),
        })
    }

    /// Builds the agent of `method` for `pursuers` pursuers: [`LearningConfig::check`]
    /// then [`ValidLearningConfig::build`].
    ///
    /// # Errors
    /// As [`LearningConfig::check`].
    pub fn build(
        &self,
        method: Method,
        guide: Guide,
        pursuers: usize,
        seed: u64,
    ) -> Result<SkFacl<Guide, AnyLearner, Fe::Map, Re::Reward>, Error> {
        Ok(self.check()?.build(method, guide, pursuers, seed))
    }
}

/// A [`LearningConfig`] whose every part has been checked ([`LearningConfig::check`]):
/// building an agent from it cannot fail.
#[derive(Debug, Clone)]
pub struct ValidLearningConfig<Fe: FeatureSpec = FeatureParams, Re: RewardSpec = RewardParams> {
    config: LearningConfig<Fe, Re>,
    learner: FaclValidParams,
    features: Fe::Map,
    reward: Re::Reward,
    grid: RuleGrid,
}

impl<Fe: FeatureSpec, Re: RewardSpec> ValidLearningConfig<Fe, Re> {
    /// The configuration as given.
    pub fn config(&self) -> &LearningConfig<Fe, Re> {
        &self.config
    }

    /// The rule grid of the learners ([`FeatureSpec::grid`]).
    pub fn grid(&self) -> &RuleGrid {
        &self.grid
    }

    /// The checked learner parameters (traces included).
    pub fn learner(&self) -> &FaclValidParams {
        &self.learner
    }

    /// Builds the agent of `method` for `pursuers` agents (pursuers, or the one
    /// evader). `guide` is the knowledge controller of KC and SK-FACL (pure FACL
    /// ignores it and uses its base).
    pub fn build(
        &self,
        method: Method,
        guide: Guide,
        pursuers: usize,
        seed: u64,
    ) -> SkFacl<Guide, AnyLearner, Fe::Map, Re::Reward> {
        let guide = match method {
            Method::KnowledgeControl | Method::SkFacl => guide,
            Method::Facl(FaclBase::LineOfSight) => Guide::PurePursuit,
            Method::Facl(FaclBase::Absolute) => Guide::Fixed(Fixed::zero()),
        };
        let learners = (0..pursuers)
            .map(|_| {
                let facl = || Facl::new(self.grid.clone(), self.learner);
                match (method.learns(), self.config.traces.is_some()) {
                    (false, _) => AnyLearner::None(NoLearning),
                    (true, false) => AnyLearner::Facl(facl()),
                    (true, true) => AnyLearner::FaclLambda(facl()),
                }
            })
            .collect();
        SkFacl::new(
            guide,
            learners,
            self.features.clone(),
            self.reward.clone(),
            seed,
        )
        .with_replan(self.config.replan)
        .with_bootstrap_on_truncation(self.config.bootstrap_truncated)
    }
}

/// The paper's knowledge controller: the Apollonius law with the default lead time.
pub fn apollonius() -> Guide {
    Guide::Apollonius(Apollonius::default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_names_the_field_that_failed() {
        let mut config = LearningConfig::project_default();
        config.facl = config.facl.with_critic_rate(1.5);
        let err = config.check().unwrap_err();
        assert!(matches!(err, Error::InvalidFacl(_)), "{err:?}");
        assert!(
            crate::Report(&err).to_string().contains("critic_rate"),
            "{err}"
        );
        // Not blamed on a pursuer: the parameters are shared.
        assert!(
            !crate::Report(&err).to_string().contains("pursuer"),
            "{err}"
        );

        let mut config = LearningConfig::project_default();
        config.traces = Some(TraceParams {
            lambda: 1.5,
            kind: TraceKind::Accumulating,
        });
        let err = config.check().unwrap_err();
        assert!(crate::Report(&err).to_string().contains("lambda"), "{err}");

        let mut config = LearningConfig::project_default();
        config.features.distance_scale = 0.0;
        match config.check().unwrap_err() {
            Error::InvalidParameter { field, .. } => assert_eq!(field, "features.distance_scale"),
            other => panic!("{other:?}"),
        }

        let mut config = LearningConfig::project_default();
        config.replan = Replan::Every(0);
        match config
            .build(Method::SkFacl, apollonius(), 2, 0)
            .unwrap_err()
        {
            Error::InvalidParameter { field, .. } => assert_eq!(field, "replan.every"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_valid_configuration_builds_what_build_builds() {
        let config = LearningConfig::project_default();
        let valid = config.check().unwrap();
        assert_eq!(valid.config(), &config);
        let a = valid.build(Method::SkFacl, apollonius(), 2, 5);
        let b = config.build(Method::SkFacl, apollonius(), 2, 5).unwrap();
        assert_eq!(a.num_agents(), b.num_agents());
        assert_eq!(
            a.learner(0)
                .and_then(AnyLearner::as_facl)
                .map(|f| *f.params()),
            b.learner(0)
                .and_then(AnyLearner::as_facl)
                .map(|f| *f.params())
        );
    }
}
