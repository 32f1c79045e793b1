//! The methods are compositions: knowledge control is the guide alone, an untrained
//! learner changes nothing, and a seed fixes a run bit for bit.

use crate::support::{case2_game, project_agent, training, two};
use sk_facl::{
    Agent, FaclBase, LearningConfig, Method, Mode, TrainConfig, apollonius, engagement, evaluate,
    train,
};
use skfacl_apollonius::{Apollonius, GuideLaw, PurePursuit};
use skfacl_pursuit_game::{Environment, EpisodeMetrics, PursuitGame, Scenario};

/// Flies `law` directly on the game, without any of this crate's machinery.
fn fly(law: &impl GuideLaw, scenario: Scenario) -> EpisodeMetrics {
    let mut game = PursuitGame::new(scenario).expect("valid");
    let mut headings = vec![0.0; game.num_actions()];
    let mut obs = game.reset(0).expect("reset").clone();
    loop {
        for (i, h) in headings.iter_mut().enumerate() {
            *h = law.heading(&engagement(&obs, i)).expect("finite");
        }
        let step = game.step(&headings).expect("step");
        let done = step.terminated || step.truncated;
        obs = step.observation.clone();
        if done {
            return game.metrics().clone();
        }
    }
}

#[test]
fn knowledge_control_is_the_guide_alone() {
    for scenario in [Scenario::case1(), Scenario::case2(), Scenario::case3()] {
        let expected = fly(&Apollonius::default(), scenario.clone());
        let mut game = PursuitGame::new(scenario).expect("valid");
        let mut kc = LearningConfig::paper()
            .build(Method::KnowledgeControl, apollonius(), 2, 3)
            .expect("valid");
        let got = evaluate(&mut kc, &mut game, 0, Mode::Greedy).expect("episode");
        assert_eq!(got, expected);
    }
}

#[test]
fn untrained_learners_reproduce_their_base_law() {
    let config = LearningConfig::paper();
    let cases = [
        (
            Method::SkFacl,
            fly(&Apollonius::default(), Scenario::case2()),
        ),
        (
            Method::Facl(FaclBase::LineOfSight),
            fly(&PurePursuit, Scenario::case2()),
        ),
    ];
    for (method, expected) in cases {
        let mut game = case2_game();
        let mut agent = config.build(method, apollonius(), 2, 9).expect("valid");
        let got = evaluate(&mut agent, &mut game, 0, Mode::Greedy).expect("episode");
        assert_eq!(got, expected, "{}", method.name());
    }
}

#[test]
fn training_is_deterministic_and_the_seed_matters() {
    let run = |seed: u64| {
        let mut game = case2_game();
        let mut agent = LearningConfig::paper()
            .build(Method::SkFacl, apollonius(), 2, seed)
            .expect("valid");
        let config = TrainConfig {
            episodes: 30,
            eval_every: Some(10),
            ..TrainConfig::default()
        };
        let report = train(&mut agent, &mut game, &config, |_| {}).expect("train");
        let actors: Vec<Vec<f64>> = (0..2)
            .map(|i| {
                agent
                    .learner(i)
                    .and_then(|l| l.as_facl())
                    .expect("facl")
                    .actor()
                    .to_vec()
            })
            .collect();
        (report, actors)
    };
    let (a, actors_a) = run(5);
    let (b, actors_b) = run(5);
    let (_, actors_c) = run(6);
    assert_eq!(a, b);
    assert_eq!(actors_a, actors_b);
    assert_ne!(actors_a, actors_c);
    assert_eq!(a.curve.miss[1].len(), 30);
    let eval_episodes: Vec<usize> = a.evaluations.iter().map(|e| e.episode).collect();
    assert_eq!(eval_episodes, [0, 10, 20, 30]);
}

#[test]
fn evaluation_does_not_change_training() {
    // Same seed, with and without interleaved evaluations: same learned actor.
    let actor = |eval_every: Option<usize>| {
        let mut game = case2_game();
        let mut agent = LearningConfig::paper()
            .build(Method::SkFacl, apollonius(), 2, 11)
            .expect("valid");
        let config = TrainConfig {
            episodes: 12,
            eval_every,
            ..TrainConfig::default()
        };
        train(&mut agent, &mut game, &config, |_| {}).expect("train");
        agent
            .learner(0)
            .and_then(|l| l.as_facl())
            .expect("facl")
            .actor()
            .to_vec()
    };
    assert_eq!(actor(None), actor(Some(3)));
}

/// SK-FACL for `pursuers` pursuers with the paper's configuration, seed 0.
fn paper_sk_facl(pursuers: usize) -> Agent {
    LearningConfig::paper()
        .build(Method::SkFacl, apollonius(), pursuers, 0)
        .expect("valid")
}

#[test]
fn progress_is_reported_every_episode() {
    let mut game = PursuitGame::new(Scenario::case1()).expect("valid");
    let mut agent = paper_sk_facl(2);
    let mut seen = Vec::new();
    let config = training(5, 0);
    train(&mut agent, &mut game, &config, |p| {
        seen.push((p.done, p.total))
    })
    .expect("train");
    assert_eq!(seen, [(1, 5), (2, 5), (3, 5), (4, 5), (5, 5)]);
}

#[test]
fn a_wrong_number_of_learners_is_an_error() {
    let mut game = case2_game();
    let mut agent = paper_sk_facl(3);
    let err = evaluate(&mut agent, &mut game, 0, Mode::Greedy).expect_err("3 vs 2");
    assert!(
        matches!(
            err,
            sk_facl::Error::LearnerCount {
                learners: 3,
                first: 0,
                agents: 2
            }
        ),
        "{err:?}"
    );
    assert!(
        err.to_string()
            .contains("3 learners (agents 0 on) for an observation of 2 agents"),
        "{err}"
    );
}

#[test]
fn learning_changes_the_actor_only_in_training() {
    let mut game = case2_game();
    let mut agent = paper_sk_facl(2);
    evaluate(&mut agent, &mut game, 0, Mode::Explore).expect("episode");
    let facl = agent.learner(0).and_then(|l| l.as_facl()).expect("facl");
    assert!(facl.actor().iter().all(|&w| w == 0.0));
    // Two episodes: eq. (25) pays nothing in the first one here (no predecessor to
    // compare with, and the minimum stays above v4), so nothing is learned before the
    // second.
    let config = training(2, 0);
    train(&mut agent, &mut game, &config, |_| {}).expect("train");
    let facl = agent.learner(0).and_then(|l| l.as_facl()).expect("facl");
    assert!(facl.actor().iter().any(|&w| w != 0.0));
}

/// Trains SK-FACL with `learners` (project default features and reward, seed 11)
/// for 40 episodes of case 2, then evaluates it greedily.
fn train_then_evaluate<L: skfacl_facl::Learner>(
    learners: Vec<L>,
) -> (sk_facl::LearningCurve, EpisodeMetrics) {
    let config = LearningConfig::project_default();
    let features = config.features.check().expect("valid");
    let reward = config.reward.check().expect("valid");
    let mut game = case2_game();
    let mut agent = sk_facl::SkFacl::try_new(apollonius(), learners, features, reward, 11)
        .expect("dimensions match");
    let report = train(&mut agent, &mut game, &training(40, 0), |_| {}).expect("train");
    let metrics = evaluate(&mut agent, &mut game, 0, Mode::Greedy).expect("evaluate");
    (report.curve, metrics)
}

/// A learner chosen at run time behind `Box<dyn Learner>` (no closed enum) trains
/// exactly as the concrete type does: the same seed gives the same bits.
#[test]
fn boxed_learners_train_like_concrete_ones() {
    use skfacl_facl::{Facl, Learner};

    let params = LearningConfig::project_default()
        .facl
        .check()
        .expect("valid");
    let facl = || Facl::new(Facl::paper_grid(), params);
    let boxed: Vec<Box<dyn Learner<Error = skfacl_facl::Error>>> =
        (0..2).map(|_| Box::new(facl()) as Box<_>).collect();
    let (boxed_curve, boxed_metrics) = train_then_evaluate(boxed);
    let (curve, metrics) = train_then_evaluate((0..2).map(|_| facl()).collect());
    let bits = |c: &sk_facl::LearningCurve| {
        c.miss_exact
            .iter()
            .flatten()
            .map(|d| d.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&boxed_curve), bits(&curve));
    assert_eq!(boxed_metrics, metrics);
}

/// Two teams of one pursuer each, stepped together by `run_teams`, train exactly as
/// one agent with two learners: the action vector is assembled from the teams'
/// slots and each learner keeps its noise stream.
#[test]
fn two_teams_train_as_one_agent() {
    use sk_facl::{episode_seed, run_teams};
    let mut game = case2_game();
    let mut whole = project_agent(Method::SkFacl, 2, 7);
    let episodes = 20;
    train(&mut whole, &mut game, &training(episodes, 0), |_| {}).expect("train");
    let expected = evaluate(&mut whole, &mut game, 0, Mode::Greedy).expect("evaluate");

    let mut first = project_agent(Method::SkFacl, 1, 7);
    let mut second = project_agent(Method::SkFacl, 1, 7).with_first_agent(1);
    for k in 0..episodes {
        run_teams(
            &mut game,
            &mut two((&mut second, Mode::Train), (&mut first, Mode::Train)),
            episode_seed(0, k),
        )
        .expect("episode");
    }
    let untrained = project_agent(Method::SkFacl, 1, 7);
    let untrained = untrained
        .learner(0)
        .and_then(|l| l.as_facl())
        .expect("facl");
    let bits = |xs: &[f64]| xs.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (i, team) in [&first, &second].into_iter().enumerate() {
        let got = team.learner(0).and_then(|l| l.as_facl()).expect("facl");
        let want = whole.learner(i).and_then(|l| l.as_facl()).expect("facl");
        assert_ne!(
            bits(got.actor()),
            bits(untrained.actor()),
            "pursuer {i} learned"
        );
        assert_eq!(bits(got.actor()), bits(want.actor()), "pursuer {i}");
        assert_eq!(bits(got.critic()), bits(want.critic()), "pursuer {i}");
    }
    let outcome = run_teams(
        &mut game,
        &mut two((&mut first, Mode::Greedy), (&mut second, Mode::Greedy)),
        0,
    )
    .expect("greedy");
    assert!(outcome.steps > 0);
    assert_eq!(game.metrics(), &expected);
}

/// Teams that leave an action uncovered, or cover one twice, are an error before
/// anything runs.
#[test]
fn teams_must_cover_every_action_once() {
    use sk_facl::{Entry, Error, run_teams};
    let mut game = case2_game();
    let mut a = project_agent(Method::KnowledgeControl, 1, 0);
    let mut b = project_agent(Method::KnowledgeControl, 1, 0);
    let err = run_teams(
        &mut game,
        &mut two((&mut a, Mode::Greedy), (&mut b, Mode::Greedy)),
        0,
    )
    .expect_err("both at agent 0");
    assert!(
        matches!(
            err,
            Error::ActionCount {
                expected: 2,
                agents: 2
            }
        ),
        "{err:?}"
    );
    let err =
        run_teams(&mut game, &mut [Entry::new(&mut a, Mode::Greedy)], 0).expect_err("one of two");
    assert!(matches!(err, Error::ActionCount { .. }), "{err:?}");
}
