//! A batch of training runs gives every run the bits it has alone.

use sk_facl::{
    Agent, AnyLearner, BatchRun, FaclBase, GuardParams, GuardReport, LearningConfig, Method, Mode,
    TrainConfig, TrainReport, Unbatchable, apollonius, evaluate, train, train_batch, train_guarded,
    train_guarded_pursuit_batch, train_pursuit_batch,
};
use skfacl_pursuit_game::{EpisodeMetrics, PursuitGame, Scenario};

/// One run's setup: what it learns, in which scenario, from which seed.
#[derive(Debug, Clone)]
struct Setup {
    method: Method,
    config: LearningConfig,
    scenario: Scenario,
    seed: u64,
    train: TrainConfig,
}

impl Setup {
    fn new(method: Method, config: LearningConfig, seed: u64, episodes: usize) -> Self {
        Self {
            method,
            config,
            scenario: Scenario::case2(),
            seed,
            train: TrainConfig {
                episodes,
                env_seed: seed,
                eval_every: None,
                eval_seed: seed,
            },
        }
    }

    fn build(&self) -> (Agent, PursuitGame) {
        let game = PursuitGame::new(self.scenario.clone()).unwrap();
        let pursuers = self.scenario.pursuers.len();
        let agent = self
            .config
            .build(self.method, apollonius(), pursuers, self.seed)
            .unwrap();
        (agent, game)
    }
}

/// Everything a run leaves that the rest of a program can see, as bits: the
/// report, the learners' consequents, and what one more episode of training and
/// one explored evaluation give (so the random streams count too).
fn fingerprint(
    report: &TrainReport<EpisodeMetrics>,
    agent: &mut Agent,
    game: &mut PursuitGame,
) -> String {
    let mut out = format!(
        "{:?}|{:?}|{}",
        report.curve, report.evaluations, report.steps
    );
    for i in 0..agent.num_agents() {
        let facl = agent.learner(i).unwrap().as_facl().unwrap();
        let bits: Vec<u64> = facl
            .actor()
            .iter()
            .chain(facl.critic())
            .map(|v| v.to_bits())
            .collect();
        out.push_str(&format!("|{bits:?}"));
    }
    let one_more = TrainConfig {
        episodes: 1,
        ..TrainConfig::default()
    };
    let again = train(agent, game, &one_more, |_| {}).unwrap();
    let explored = evaluate(agent, game, 99, Mode::Explore).unwrap();
    out.push_str(&format!("|{:?}|{explored:?}", again.curve));
    out
}

fn alone(setup: &Setup) -> String {
    let (mut agent, mut game) = setup.build();
    let report = train(&mut agent, &mut game, &setup.train, |_| {}).unwrap();
    fingerprint(&report, &mut agent, &mut game)
}

/// How a batch is trained.
type Trainer = fn(
    &mut [BatchRun<'_, Agent, PursuitGame>],
) -> Result<Vec<Result<TrainReport<EpisodeMetrics>, sk_facl::Error>>, Unbatchable>;

fn general(
    runs: &mut [BatchRun<'_, Agent, PursuitGame>],
) -> Result<Vec<Result<TrainReport<EpisodeMetrics>, sk_facl::Error>>, Unbatchable> {
    train_batch(runs, |_, _| {})
}

fn pursuit(
    runs: &mut [BatchRun<'_, Agent, PursuitGame>],
) -> Result<Vec<Result<TrainReport<EpisodeMetrics>, sk_facl::Error>>, Unbatchable> {
    train_pursuit_batch(runs, |_, _| {})
}

fn batched(setups: &[Setup]) -> Vec<String> {
    batched_by(general, setups)
}

fn batched_by(trainer: Trainer, setups: &[Setup]) -> Vec<String> {
    let mut built: Vec<(Agent, PursuitGame)> = setups.iter().map(Setup::build).collect();
    let mut runs: Vec<BatchRun<'_, Agent, PursuitGame>> = built
        .iter_mut()
        .zip(setups)
        .map(|((agent, env), s)| BatchRun {
            agent,
            env,
            config: s.train,
        })
        .collect();
    let reports = trainer(&mut runs).unwrap();
    drop(runs);
    reports
        .into_iter()
        .zip(&mut built)
        .map(|(report, (agent, game))| fingerprint(&report.unwrap(), agent, game))
        .collect()
}

/// A run evaluated every 10 episodes (seed 3, 25 episodes) and `default` with
/// truncated episodes bootstrapped.
fn evaluated_and_bootstrapped(default: LearningConfig) -> (Setup, LearningConfig) {
    let mut evaluated = Setup::new(Method::SkFacl, default, 3, 25);
    evaluated.train.eval_every = Some(10);
    let mut bootstrapped = default;
    bootstrapped.bootstrap_truncated = true;
    (evaluated, bootstrapped)
}

/// Asserts that run `k` of a batch gave `batch[k]`, what it gives alone.
fn assert_each_alone(setups: &[Setup], batch: &[String]) {
    assert_eq!(setups.len(), batch.len());
    for (k, (setup, got)) in setups.iter().zip(batch).enumerate() {
        assert_eq!(
            got,
            &alone(setup),
            "run {k} ({:?}, seed {})",
            setup.method,
            setup.seed
        );
    }
}

#[test]
fn every_run_of_a_batch_has_the_bits_it_has_alone() {
    let default = LearningConfig::project_default();
    let (evaluated, bootstrapped) = evaluated_and_bootstrapped(default);
    let mut case1 = Setup::new(Method::SkFacl, LearningConfig::paper(), 4, 12);
    case1.scenario = Scenario::case1();
    let setups = vec![
        Setup::new(Method::SkFacl, default, 1, 20),
        Setup::new(Method::SkFacl, default, 2, 20),
        evaluated,
        Setup::new(Method::Facl(FaclBase::LineOfSight), default, 5, 15),
        Setup::new(Method::Facl(FaclBase::Absolute), bootstrapped, 6, 18),
        case1,
    ];
    assert_each_alone(&setups, &batched(&setups));
}

#[test]
fn the_pursuit_batch_gives_every_run_its_bits() {
    let default = LearningConfig::project_default();
    let (evaluated, bootstrapped) = evaluated_and_bootstrapped(default);
    let mut heading = default;
    heading.features.angle = sk_facl::AngleFeature::Heading;
    heading.facl = heading.facl.with_sigma(0.3).with_actor_rate(0.01);
    let mut stopping = default;
    stopping.reward = sk_facl::RewardParams::ZemShaping {
        scale: 0.2,
        stop_at_pass: true,
    };
    let mut case1 = Setup::new(Method::SkFacl, stopping, 4, 12);
    case1.scenario = Scenario::case1();
    let setups = vec![
        Setup::new(Method::SkFacl, default, 1, 20),
        evaluated,
        Setup::new(Method::SkFacl, bootstrapped, 6, 18),
        Setup::new(Method::SkFacl, heading, 7, 16),
        case1,
    ];
    assert_each_alone(&setups, &batched_by(pursuit, &setups));
    // A team the fast path does not know sends the batch down the general path.
    let mixed = [
        setups[0].clone(),
        Setup::new(Method::Facl(FaclBase::LineOfSight), default, 5, 9),
    ];
    assert_each_alone(&mixed, &batched_by(pursuit, &mixed));
}

#[test]
fn a_run_has_the_same_bits_in_batches_of_any_width() {
    let default = LearningConfig::project_default();
    let setups: Vec<Setup> = (0..8)
        .map(|s| Setup::new(Method::SkFacl, default, 10 + s, 6))
        .collect();
    let wide = batched(&setups);
    let narrow: Vec<String> = setups.chunks(3).flat_map(batched).collect();
    let single: Vec<String> = setups.chunks(1).flat_map(batched).collect();
    assert_eq!(wide, narrow);
    assert_eq!(wide, single);
    let fast: Vec<String> = setups
        .chunks(5)
        .flat_map(|c| batched_by(pursuit, c))
        .collect();
    assert_eq!(wide, fast);
}

#[test]
fn learners_that_cannot_share_lanes_are_refused_before_any_work() {
    let kc = Setup::new(
        Method::KnowledgeControl,
        LearningConfig::project_default(),
        1,
        5,
    );
    let (mut agent, mut env) = kc.build();
    let mut runs = vec![BatchRun {
        agent: &mut agent,
        env: &mut env,
        config: kc.train,
    }];
    let result = train_batch(&mut runs, |_, _| {});
    assert_eq!(
        result.unwrap_err(),
        Unbatchable::Learner { run: 0, agent: 0 }
    );
    let mut none: Vec<BatchRun<'_, Agent, PursuitGame>> = Vec::new();
    assert_eq!(
        train_batch(&mut none, |_, _| {}).unwrap_err(),
        Unbatchable::Empty
    );
}

/// A guard's decision as bits: its validations, what it deployed, and the
/// trained learners' consequents (not their caches, which are no result).
fn decided(d: &GuardReport<AnyLearner>) -> String {
    let trained: Vec<Vec<u64>> = d
        .trained
        .iter()
        .map(|l| {
            let facl = l.as_facl().unwrap();
            facl.actor()
                .iter()
                .chain(facl.critic())
                .map(|v| v.to_bits())
                .collect()
        })
        .collect();
    format!(
        "{:?}|{:?}|{:?}|{:?}|{}|{trained:?}",
        d.reference, d.checks, d.deployed_from, d.deployed, d.validation_episodes
    )
}

#[test]
fn a_guarded_batch_gives_every_run_what_the_guard_gives_it_alone() {
    let mut guard = GuardParams::default();
    (guard.every, guard.episodes) = (7, 3);
    let default = LearningConfig::project_default();
    let mut paper = Setup::new(Method::SkFacl, LearningConfig::paper(), 4, 15);
    paper.scenario = Scenario::case1();
    let setups = [
        Setup::new(Method::SkFacl, default, 1, 16),
        Setup::new(Method::SkFacl, default, 2, 21),
        paper,
    ];
    let alone: Vec<String> = setups
        .iter()
        .map(|s| {
            let (mut agent, mut game) = s.build();
            let (report, decision) =
                train_guarded(&mut agent, &mut game, &s.train, &guard, |_| {}).unwrap();
            format!(
                "{}|{}",
                decided(&decision),
                fingerprint(&report, &mut agent, &mut game)
            )
        })
        .collect();
    let mut built: Vec<(Agent, PursuitGame)> = setups.iter().map(Setup::build).collect();
    let mut runs: Vec<BatchRun<'_, Agent, PursuitGame>> = built
        .iter_mut()
        .zip(&setups)
        .map(|((agent, env), s)| BatchRun {
            agent,
            env,
            config: s.train,
        })
        .collect();
    let results = train_guarded_pursuit_batch(&mut runs, &guard, |_, _| {}).unwrap();
    drop(runs);
    let batched: Vec<String> = results
        .into_iter()
        .zip(&mut built)
        .map(|(result, (agent, game))| {
            let (report, decision) = result.unwrap();
            format!(
                "{}|{}",
                decided(&decision),
                fingerprint(&report, agent, game)
            )
        })
        .collect();
    assert_eq!(batched, alone);
}
