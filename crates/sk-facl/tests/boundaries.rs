//! The trait boundaries a user plugs into: their errors come back typed and once,
//! bad actions and mismatched dimensions name the agent, and boxed learners can be
//! guarded.

use crate::support::{case2_game, guard_every, random_case2, training};
use rand::RngCore;
use sk_facl::{
    EnvironmentError, Error, GuardParams, LearnerError, LearningConfig, MissScore, Mode, Report,
    SkFacl, apollonius, evaluate, evaluate_with_trajectory, train_guarded, train_guarded_by,
    train_with_hook,
};
use skfacl_apollonius::Engagement;
use skfacl_facl::{Action, Facl, Learner, Transition};
use skfacl_pursuit_game::{
    Environment, EpisodeMetrics, Misses, Observation, PursuitGame, Recording, Step,
};

/// Asserts that the error `err` matches `pattern`, printing it otherwise.
macro_rules! assert_error {
    ($err:expr, $pattern:pat $(,)?) => {
        assert!(matches!($err, $pattern), "{:?}", $err)
    };
}

/// A user learner's own error type.
#[derive(Debug, PartialEq, thiserror::Error)]
enum Tired {
    #[error("tired after {0} actions")]
    After(usize),
}

/// A user learner: flies the guide (or NaN), and tires after `stamina` actions.
#[derive(Debug, Clone)]
struct Scripted {
    acted: usize,
    stamina: usize,
    output: f64,
}

impl Scripted {
    fn new(stamina: usize, output: f64) -> Self {
        Self {
            acted: 0,
            stamina,
            output,
        }
    }
}

impl Learner for Scripted {
    type Error = Tired;

    fn act(&mut self, _state: &[f64], _rng: &mut dyn RngCore) -> Result<Action, Tired> {
        self.acted += 1;
        if self.acted > self.stamina {
            return Err(Tired::After(self.stamina));
        }
        Ok(Action::greedy(self.output))
    }

    fn learn(&mut self, _transition: &Transition<'_>) -> Result<f64, Tired> {
        Ok(0.0)
    }
}

/// A learner of a boxed team whose errors are already erased to `LearnerError`;
/// it fails as a diverged FACL learner would.
#[derive(Debug)]
struct Diverging;

impl Learner for Diverging {
    type Error = LearnerError;

    fn act(&mut self, _state: &[f64], _rng: &mut dyn RngCore) -> Result<Action, LearnerError> {
        Err(LearnerError::new(skfacl_facl::Error::Diverged {
            quantity: skfacl_facl::Quantity::Action,
            index: None,
            value: f64::NAN,
        }))
    }

    fn learn(&mut self, _transition: &Transition<'_>) -> Result<f64, LearnerError> {
        Ok(0.0)
    }
}

fn agent<L: Learner>(learners: Vec<L>) -> SkFacl<sk_facl::Guide, L> {
    let config = LearningConfig::project_default();
    let features = config.features.check().expect("valid");
    let reward = config.reward.check().expect("valid");
    SkFacl::try_new(apollonius(), learners, features, reward, 0).expect("dimensions match")
}

/// The error that ends a greedy case-2 episode of `agent(learners)`.
fn greedy_error<L: Learner>(learners: Vec<L>) -> Error {
    evaluate(&mut agent(learners), &mut case2_game(), 0, Mode::Greedy).unwrap_err()
}

#[test]
fn a_user_learners_error_is_matched_without_a_downcast() {
    let err = greedy_error(vec![Scripted::new(1000, 0.0), Scripted::new(3, 0.0)]);
    match err.learner_error::<Tired>() {
        Some((agent, Tired::After(n))) => assert_eq!((agent, *n), (1, 3)),
        None => panic!("{err:?}"),
    }
    assert!(err.learner_error::<skfacl_facl::Error>().is_none());
}

#[test]
fn a_facl_divergence_in_a_boxed_team_arrives_as_facl() {
    let learners: Vec<Box<dyn Learner<Error = LearnerError>>> = vec![
        Box::new(Scripted::new(1000, 0.0).erased()),
        Box::new(Diverging),
    ];
    let err = greedy_error(learners);
    assert_error!(
        err,
        Error::Learner {
            agent: 1,
            source: LearnerError::Facl(skfacl_facl::Error::Diverged { .. }),
        }
    );
    // The same for environments: a wrapped error is not wrapped again.
    let game_error = EnvironmentError::new(skfacl_pursuit_game::Error::NoPursuers);
    assert!(matches!(
        EnvironmentError::new(game_error),
        EnvironmentError::Game(skfacl_pursuit_game::Error::NoPursuers)
    ));
}

/// Erases a learner's error to `LearnerError`, as a boxed mixed team does.
#[derive(Debug)]
struct Erased<L>(L);

trait Erase: Sized {
    fn erased(self) -> Erased<Self> {
        Erased(self)
    }
}

impl<L: Learner> Erase for L {}

impl<L: Learner> Learner for Erased<L> {
    type Error = LearnerError;

    fn act(&mut self, state: &[f64], rng: &mut dyn RngCore) -> Result<Action, LearnerError> {
        self.0.act(state, rng).map_err(LearnerError::new)
    }

    fn learn(&mut self, transition: &Transition<'_>) -> Result<f64, LearnerError> {
        self.0.learn(transition).map_err(LearnerError::new)
    }
}

#[test]
fn a_user_guide_laws_and_hooks_errors_come_back_typed() {
    #[derive(Debug, thiserror::Error)]
    #[error("no terrain at ({0}, {1})")]
    struct NoTerrain(f64, f64);

    let law = |e: &Engagement| -> Result<f64, skfacl_apollonius::Error> {
        Err(skfacl_apollonius::Error::custom(NoTerrain(
            e.pursuer.x,
            e.pursuer.y,
        )))
    };
    let config = LearningConfig::project_default();
    let mut agent = SkFacl::try_new(
        law,
        vec![Scripted::new(1000, 0.0); 2],
        config.features.check().expect("valid"),
        config.reward.check().expect("valid"),
        0,
    )
    .expect("dimensions match");
    let err = evaluate(&mut agent, &mut case2_game(), 0, Mode::Greedy).unwrap_err();
    let (who, terrain) = err.guide_error::<NoTerrain>().expect("typed");
    assert_eq!(who, 0);
    assert!(terrain.0.is_finite());

    // A training hook's own error has its variant, not the environment's.
    let mut agent = agent_of_scripted();
    let config = training(3, 0);
    let err = train_with_hook(
        &mut agent,
        &mut case2_game(),
        &config,
        |_| {},
        |done, _, _| {
            if done == 2 {
                return Err(Error::hook(Tired::After(done)));
            }
            Ok(())
        },
    )
    .unwrap_err();
    assert_eq!(err.hook_error::<Tired>(), Some(&Tired::After(2)));
    assert_eq!(
        Report(&err).to_string(),
        "training hook: tired after 2 actions"
    );
}

fn agent_of_scripted() -> SkFacl<sk_facl::Guide, Scripted> {
    agent(vec![Scripted::new(usize::MAX, 0.0); 2])
}

#[test]
fn every_cause_is_printed_once_along_the_source_chain() {
    let err = greedy_error(vec![Scripted::new(1000, 0.0), Scripted::new(3, 0.0)]);
    let mut messages = vec![err.to_string()];
    let mut source = std::error::Error::source(&err);
    while let Some(cause) = source {
        messages.push(cause.to_string());
        source = cause.source();
    }
    assert_eq!(messages, ["learner of agent 1", "tired after 3 actions"]);
    assert_eq!(
        Report(&err).to_string(),
        "learner of agent 1: tired after 3 actions"
    );

    // The lower crates follow the same rule.
    let fuzzy = skfacl_facl::Error::State {
        which: "state",
        source: skfacl_fuzzy::Error::NanInput { index: 0 },
    };
    assert_eq!(fuzzy.to_string(), "state could not be fuzzified");
    assert_eq!(
        Report(&fuzzy).to_string(),
        "state could not be fuzzified: input 0 is NaN"
    );
}

#[test]
fn a_nan_action_names_the_agent() {
    let err = greedy_error(vec![
        Scripted::new(1000, 0.0),
        Scripted::new(1000, f64::NAN),
    ]);
    assert_error!(
        err,
        Error::NonFiniteAction {
            agent: 1,
            field: "greedy",
            ..
        }
    );
}

/// A feature map of two features (the paper's grid reads three).
#[derive(Debug, Clone)]
struct Two;

impl sk_facl::FeatureMap<Observation> for Two {
    fn dim(&self) -> usize {
        2
    }

    fn reset(&mut self, _obs: &Observation, _pursuer: usize) {}

    fn features(&mut self, _obs: &Observation, _pursuer: usize, out: &mut [f64]) {
        out.fill(0.0);
    }
}

#[test]
fn a_dimension_mismatch_is_refused_at_composition() {
    let params = LearningConfig::project_default()
        .facl
        .check()
        .expect("valid");
    let learners = vec![Facl::new(Facl::paper_grid(), params); 2];
    let reward = LearningConfig::project_default()
        .reward
        .check()
        .expect("valid");
    let err = SkFacl::try_new(apollonius(), learners.clone(), Two, reward.clone(), 0).unwrap_err();
    assert_error!(
        err,
        Error::DimensionMismatch {
            agent: 0,
            features: 2,
            learner: 3
        }
    );
    assert_eq!(
        err.to_string(),
        "agent 0: the feature map gives 2 features, the learner reads 3 inputs"
    );
    let features = LearningConfig::project_default()
        .features
        .check()
        .expect("valid");
    assert!(SkFacl::try_new(apollonius(), learners, features, reward, 0).is_ok());
}

#[test]
fn a_boxed_team_is_guarded_as_the_unboxed_one() {
    let scenario = random_case2();
    let config = training(60, 4);
    let guard = guard_every(20, 2);
    let params = LearningConfig::project_default()
        .facl
        .check()
        .expect("valid");
    let facl = || Facl::new(Facl::paper_grid(), params);
    let mut game = PursuitGame::new(scenario).expect("valid");

    let mut plain = agent(vec![facl(), facl()]);
    let (plain_report, plain_guard) =
        train_guarded(&mut plain, &mut game, &config, &guard, |_| {}).expect("training");

    let boxed: Vec<Box<dyn Learner<Error = skfacl_facl::Error>>> =
        vec![Box::new(facl()), Box::new(facl())];
    let mut boxed = agent(boxed);
    let (report, decision) =
        train_guarded(&mut boxed, &mut game, &config, &guard, |_| {}).expect("training");
    assert_eq!(report, plain_report);
    assert_eq!(decision.checks, plain_guard.checks);
    assert_eq!(decision.deployed_from, plain_guard.deployed_from);
    assert_eq!(decision.deployed, plain_guard.deployed);
    for i in 0..2 {
        let want = plain.learner(i).expect("learner").actor().to_vec();
        let got = boxed.learner(i).expect("learner").state().expect("state");
        assert_eq!(got.parts()[0], want);
        assert_eq!(
            decision.trained[i].parts()[0],
            plain_guard.trained[i].actor()
        );
    }

    // The score is a parameter: the misses written as a closure decide the same.
    let mut again = agent(vec![facl(), facl()]);
    let misses = |m: &EpisodeMetrics, i: usize| {
        (
            m.miss(i).unwrap_or(f64::NAN),
            m.miss_exact(i).unwrap_or(f64::NAN),
        )
    };
    let (_, by_closure) = train_guarded_by(&mut again, &mut game, &config, &guard, &misses, |_| {})
        .expect("training");
    assert_eq!(by_closure.checks, plain_guard.checks);
    let mut once_more = agent(vec![facl(), facl()]);
    let (_, by_default) = train_guarded_by(
        &mut once_more,
        &mut game,
        &config,
        &guard,
        &MissScore,
        |_| {},
    )
    .expect("training");
    assert_eq!(by_default.deployed, plain_guard.deployed);
}

#[test]
fn a_learner_without_a_state_cannot_be_guarded() {
    let boxed: Vec<Box<dyn Learner<Error = Tired>>> = vec![
        Box::new(Scripted::new(usize::MAX, 0.0)),
        Box::new(Scripted::new(usize::MAX, 0.0)),
    ];
    let mut boxed = agent(boxed);
    let config = training(2, 0);
    let err = train_guarded(
        &mut boxed,
        &mut case2_game(),
        &config,
        &GuardParams::default(),
        |_| {},
    )
    .unwrap_err();
    assert_error!(err, Error::NoSnapshot { agent: 0 });
}

#[test]
fn a_user_fuzzy_systems_error_comes_back_typed() {
    /// A user's fuzzy system's own error.
    #[derive(Debug, thiserror::Error)]
    #[error("the sensor of input {0} is down")]
    struct SensorDown(usize);

    /// A fuzzy system whose first input's sensor is down.
    #[derive(Debug, Clone)]
    struct Blind;

    impl skfacl_fuzzy::FuzzyInference for Blind {
        fn num_inputs(&self) -> usize {
            3
        }

        fn num_rules(&self) -> usize {
            1
        }

        fn fire(
            &self,
            _inputs: &[f64],
            _firing: &mut skfacl_fuzzy::Firing,
        ) -> Result<(), skfacl_fuzzy::Error> {
            Err(skfacl_fuzzy::Error::custom(SensorDown(0)))
        }
    }

    let params = LearningConfig::project_default()
        .facl
        .check()
        .expect("valid");
    let err = greedy_error(vec![Facl::new(Blind, params), Facl::new(Blind, params)]);
    let (who, down) = err.learner_error::<SensorDown>().expect("typed");
    assert_eq!((who, down.0), (0, 0));
}

/// Metrics without a payoff: a one-sided game's.
#[derive(Debug, Clone, PartialEq)]
struct MissesOnly(EpisodeMetrics);

impl Misses for MissesOnly {
    fn num_agents(&self) -> usize {
        self.0.num_agents()
    }

    fn miss(&self, agent: usize) -> Option<f64> {
        self.0.miss(agent)
    }

    fn miss_exact(&self, agent: usize) -> Option<f64> {
        self.0.miss_exact(agent)
    }
}

/// A user's environment: the pursuit game behind its own metrics type, recording
/// trajectories of its own.
#[derive(Debug)]
struct Wrapped {
    game: PursuitGame,
    metrics: MissesOnly,
}

impl Wrapped {
    fn new() -> Self {
        let game = case2_game();
        let metrics = MissesOnly(game.metrics().clone());
        Self { game, metrics }
    }
}

impl Environment for Wrapped {
    type Observation = Observation;
    type Metrics = MissesOnly;
    type Error = skfacl_pursuit_game::Error;

    fn num_actions(&self) -> usize {
        self.game.num_actions()
    }

    fn reset(&mut self, seed: u64) -> Result<&Observation, Self::Error> {
        self.game.reset(seed)?;
        self.metrics = MissesOnly(self.game.metrics().clone());
        Ok(self.game.observation())
    }

    fn step(&mut self, actions: &[f64]) -> Result<Step<'_, Observation>, Self::Error> {
        let (terminated, truncated) = {
            let step = self.game.step(actions)?;
            (step.terminated, step.truncated)
        };
        self.metrics = MissesOnly(self.game.metrics().clone());
        Ok(Step {
            observation: self.game.observation(),
            terminated,
            truncated,
        })
    }

    fn metrics(&self) -> &MissesOnly {
        &self.metrics
    }

    fn set_recording(&mut self, on: bool) -> bool {
        self.game.set_recording(on)
    }
}

impl Recording for Wrapped {
    type Trajectory = skfacl_pursuit_game::Trajectory;

    fn take_trajectory(&mut self) -> Option<Self::Trajectory> {
        self.game.take_trajectory()
    }
}

#[test]
fn any_recording_environment_gives_its_trajectory_and_trains_without_a_payoff() {
    let mut kc = agent(vec![sk_facl::NoLearning; 2]);
    let (metrics, trajectory) =
        evaluate_with_trajectory(&mut kc, &mut case2_game(), 0, Mode::Greedy).expect("episode");
    let mut wrapped = Wrapped::new();
    let (own, own_trajectory) =
        evaluate_with_trajectory(&mut kc, &mut wrapped, 0, Mode::Greedy).expect("episode");
    assert_eq!(own, MissesOnly(metrics));
    assert_eq!(own_trajectory, trajectory);

    // `train_teams` without a payoff: the metrics have none.
    let mut teams = [sk_facl::Entry::new(&mut kc, Mode::Greedy)];
    let config = training(2, 0);
    let report =
        sk_facl::train_teams_with_payoff(&mut wrapped, &mut teams, &config, |_| None, |_| {})
            .expect("training");
    assert!(report.payoff.iter().all(|p| p.is_nan()));
    assert_eq!(report.curves[0].miss[0].len(), 2);
}
