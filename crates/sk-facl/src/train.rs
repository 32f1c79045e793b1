//! Training over many episodes (the learning curves of Fig. 15) and evaluation.

use crate::Error;
use crate::agent::{Mode, SkFacl};
use crate::features::FeatureMap;
use crate::guide::Engagements;
use crate::reward::Reward;
use skfacl_apollonius::GuideLaw;
use skfacl_facl::Learner;
use skfacl_pursuit_game::{Environment, EpisodeMetrics, Misses, Recording};

/// The environments an [`SkFacl`] is evaluated in: observations that carry the
/// engagements ([`Engagements`]), metrics that can be kept. A named set of bounds,
/// implemented for every such environment; a bound `E: EvalEnvironment` gives the
/// bounds on `E::Observation` and `E::Metrics` to its users.
pub trait EvalEnvironment: Environment<Observation: Engagements, Metrics: Clone> {}

impl<E> EvalEnvironment for E where E: Environment<Observation: Engagements, Metrics: Clone> + ?Sized
{}

/// The environments an [`SkFacl`] is trained in: an [`EvalEnvironment`] whose
/// metrics report the misses of the learning curve ([`Misses`]). Implemented for
/// every such environment.
pub trait TrainEnvironment: EvalEnvironment<Metrics: Misses> {}

impl<E> TrainEnvironment for E where E: EvalEnvironment<Metrics: Misses> + ?Sized {}

/// How to train.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainConfig {
    /// Number of training episodes `K`.
    pub episodes: usize,
    /// Seed of the environment resets (matters only when the scenario draws random
    /// starts; the paper restarts every episode from the same state).
    pub env_seed: u64,
    /// Greedy evaluation every this many episodes (and once before training), if set.
    pub eval_every: Option<usize>,
    /// Environment seed of those evaluations.
    pub eval_seed: u64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            episodes: 1000,
            env_seed: 0,
            eval_every: None,
            eval_seed: 0,
        }
    }
}

/// Per-episode, per-agent minimum distances of the training episodes (with
/// exploration), as the environment's [`Misses`] report them: the learning curve of
/// Fig. 15.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LearningCurve {
    /// `miss[i][k]`: the sampled miss of learner `i`'s agent in episode `k`
    /// ([`Misses::miss`]; for a pursuit game, its minimum distance).
    pub miss: Vec<Vec<f64>>,
    /// `miss_exact[i][k]`: the exact miss ([`Misses::miss_exact`]; for a pursuit
    /// game, its closest approach).
    pub miss_exact: Vec<Vec<f64>>,
}

impl TrainConfig {
    /// Whether a greedy evaluation is due after `done` training episodes.
    pub(crate) fn evaluates_at(&self, done: usize) -> bool {
        self.eval_every
            .is_some_and(|every| every > 0 && done.is_multiple_of(every))
    }

    /// Runs the greedy evaluation scheduled after `done` training episodes, if any,
    /// and appends it to `evaluations`; `evaluate` runs one episode from the given
    /// environment seed (always [`eval_seed`](Self::eval_seed)).
    pub(crate) fn record_evaluation<M>(
        &self,
        done: usize,
        evaluations: &mut Vec<Evaluation<M>>,
        evaluate: impl FnOnce(u64) -> Result<M, Error>,
    ) -> Result<(), Error> {
        if self.evaluates_at(done) {
            let metrics = evaluate(self.eval_seed)?;
            evaluations.push(Evaluation {
                episode: done,
                metrics,
            });
        }
        Ok(())
    }
}

impl LearningCurve {
    /// An empty curve of `agents` agents, with room for `episodes` episodes.
    pub(crate) fn with_capacity(agents: usize, episodes: usize) -> Self {
        Self {
            miss: vec![Vec::with_capacity(episodes); agents],
            miss_exact: vec![Vec::with_capacity(episodes); agents],
        }
    }

    /// Appends one episode: the misses of agents `first, first + 1, ...` (NaN where
    /// the metrics have none).
    pub(crate) fn record(&mut self, metrics: &impl Misses, first: usize) {
        let curves = self.miss.iter_mut().zip(&mut self.miss_exact);
        for (i, (sampled, exact)) in curves.enumerate() {
            sampled.push(metrics.miss(first + i).unwrap_or(f64::NAN));
            exact.push(metrics.miss_exact(first + i).unwrap_or(f64::NAN));
        }
    }
}

/// A greedy evaluation made during training.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation<M = EpisodeMetrics> {
    /// Training episodes completed before this evaluation.
    pub episode: usize,
    /// The greedy episode's metrics.
    pub metrics: M,
}

/// What [`train`](crate::train) returns; `M` is the environment's metrics type.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainReport<M = EpisodeMetrics> {
    /// Training-episode learning curve.
    pub curve: LearningCurve,
    /// Greedy evaluations (when [`TrainConfig::eval_every`] is set).
    pub evaluations: Vec<Evaluation<M>>,
    /// Environment steps taken by the training episodes (not the evaluations); each
    /// step moves every pursuer once.
    pub steps: usize,
}

/// Progress of a training run, for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Episodes done.
    pub done: usize,
    /// Episodes in all.
    pub total: usize,
}

/// The environment reset seed of training episode `k` (SplitMix64 of `seed + k`), so
/// that random starts differ between episodes but are fixed by the seed.
pub fn episode_seed(seed: u64, episode: usize) -> u64 {
    let mut z = seed.wrapping_add((episode as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Runs one evaluation episode (greedy, or with exploration noise) and returns its
/// metrics. Nothing is learned and the rewards' memories are left alone.
///
/// # Errors
/// As [`SkFacl::run_episode`].
pub fn evaluate<E: EvalEnvironment, G: GuideLaw, L: Learner, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    env: &mut E,
    env_seed: u64,
    mode: Mode,
) -> Result<E::Metrics, Error>
where
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
{
    let mode = if mode == Mode::Train {
        Mode::Greedy
    } else {
        mode
    };
    agent.run_episode(env, env_seed, mode)?;
    Ok(env.metrics().clone())
}

/// As [`evaluate`], also returning the recorded trajectory: for any environment
/// that records one ([`Recording`]; the pursuit game's is a
/// [`Trajectory`](skfacl_pursuit_game::Trajectory)).
///
/// # Errors
/// As [`SkFacl::run_episode`].
pub fn evaluate_with_trajectory<E: Recording + EvalEnvironment, G: GuideLaw, L: Learner, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    env: &mut E,
    env_seed: u64,
    mode: Mode,
) -> Result<(E::Metrics, E::Trajectory), Error>
where
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
{
    let recording = env.set_recording(true);
    let result = evaluate(agent, env, env_seed, mode);
    let trajectory = env.take_trajectory().unwrap_or_default();
    env.set_recording(recording);
    Ok((result?, trajectory))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LearningConfig, Method, apollonius, train};
    use skfacl_pursuit_game::{PursuitGame, Scenario};

    #[test]
    fn a_failed_training_restores_trajectory_recording() {
        let mut game = PursuitGame::new(Scenario::case2()).unwrap();
        game.set_recording(true);
        // One learner for Case 2's two pursuers: the first episode fails.
        let mut agent = LearningConfig::project_default()
            .build(Method::SkFacl, apollonius(), 1, 0)
            .unwrap();
        let config = TrainConfig {
            episodes: 3,
            ..TrainConfig::default()
        };
        let result = train(&mut agent, &mut game, &config, |_| {});
        assert!(
            matches!(
                result,
                Err(Error::LearnerCount {
                    learners: 1,
                    first: 0,
                    agents: 2
                })
            ),
            "{result:?}"
        );
        assert!(game.trajectory().is_some(), "recording was left off");
    }
}
