//! The two-sided game: the evader's engagement, features and reward, its policy
//! files, the multi-team trainer and self-play.

use crate::support::{training, two};
use sk_facl::{
    Engagements, Entry, Error, EvaderFeatureParams, EvaderLearningConfig, EvaderPolicy,
    EvaderRewardParams, FaclBase, FeatureMap, Guide, LearningConfig, Method, Mode, PolicyError,
    Reward, SelfPlayConfig, Side, TeamPolicy, TrainConfig, apollonius, evaluate_teams, selfplay,
    train, train_teams,
};
use skfacl_apollonius::{Apollonius, GuideLaw, PurePursuit};
use skfacl_pursuit_game::{
    BehaviourSpec, Environment, Observation, Payoff, Point2, PursuitGame, Scenario,
};

fn controlled_duel() -> PursuitGame {
    PursuitGame::new(Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled))
        .expect("valid")
}

fn kc() -> sk_facl::Agent {
    LearningConfig::project_default()
        .build(Method::KnowledgeControl, apollonius(), 2, 0)
        .expect("valid")
}

fn evader(method: Method, seed: u64) -> sk_facl::EvaderAgent {
    EvaderLearningConfig::evader_default()
        .build(method, Guide::PurePursuit, 1, seed)
        .expect("valid")
        .with_first_agent(2)
}

#[test]
fn the_evaders_engagement_seeks_its_goal() {
    let game = controlled_duel();
    let obs = game.observation();
    assert_eq!(obs.num_agents(), 3);
    let e = obs.engagement(2);
    assert_eq!(e.pursuer, obs.evader.position);
    let goal = obs.goal.unwrap().position;
    assert_eq!(e.evader, goal);
    assert_eq!((e.pursuer_speed, e.evader_speed), (50.0, 0.0));
    let to_goal = goal - obs.evader.position;
    let bearing = to_goal.y.atan2(to_goal.x);
    assert!((PurePursuit.heading(&e).unwrap() - bearing).abs() < 1e-12);
    assert!((Apollonius::default().heading(&e).unwrap() - bearing).abs() < 1e-12);
    // Pursuer i is still pursuer i, and a scripted duel has only the pursuers.
    assert_eq!(obs.engagement(1), sk_facl::engagement(obs, 1));
    let scripted = PursuitGame::new(Scenario::duel()).unwrap();
    assert_eq!(scripted.observation().num_agents(), 2);
}

#[test]
fn an_untrained_evader_flies_the_scripted_goal_seeker() {
    // Zero consequents: SK-FACL is its guide, goal seeking.
    let mut game = controlled_duel();
    let mut pursuers = kc();
    let mut e = evader(Method::SkFacl, 3);
    let mut teams = two((&mut pursuers, Mode::Greedy), (&mut e, Mode::Greedy));
    let learned = evaluate_teams(&mut game, &mut teams, 0).unwrap();
    let mut scripted = PursuitGame::new(Scenario::duel()).unwrap();
    let mut alone = kc();
    let reference = sk_facl::evaluate(&mut alone, &mut scripted, 0, Mode::Greedy).unwrap();
    let (a, b) = (learned.evader.unwrap(), reference.evader.unwrap());
    assert_eq!(a.reached_goal_at, b.reached_goal_at);
    assert!(
        (a.payoff.unwrap() - b.payoff.unwrap()).abs() < 1e-9,
        "{a:?} {b:?}"
    );
}

fn observation(evader: (f64, f64), goal: (f64, f64), pursuer: (f64, f64)) -> Observation {
    let mut game = controlled_duel();
    let mut obs = game.reset(0).unwrap().clone();
    obs.evader.position = Point2::new(evader.0, evader.1);
    obs.goal.as_mut().unwrap().position = Point2::new(goal.0, goal.1);
    obs.pursuers.truncate(1);
    let p = &mut obs.pursuers[0];
    p.position = Point2::new(pursuer.0, pursuer.1);
    p.distance = (p.position - obs.evader.position).norm();
    obs
}

#[test]
fn evader_features_by_hand() {
    let mut features = EvaderFeatureParams::default().check().unwrap();
    let mut out = [0.0; 3];
    // Goal along +x, the pursuer 500 away on the left (+y): bearing pi/2.
    let start = observation((0.0, 0.0), (1000.0, 0.0), (0.0, 500.0));
    features.reset(&start, 1);
    features.features(&start, 1, &mut out);
    assert!((out[0] + 5.0).abs() < 1e-12, "{out:?}"); // (500 - 1000) / 100
    assert!((out[1] - 0.5).abs() < 1e-12, "{out:?}");
    assert_eq!(out[2], 0.0);
    // It moves ahead: the bearing grows by atan2(500, -100) - pi/2 in one step.
    let next = observation((0.0, 0.0), (1000.0, 0.0), (-100.0, 500.0));
    features.features(&next, 1, &mut out);
    let change = 500f64.atan2(-100.0) - std::f64::consts::FRAC_PI_2;
    assert!((out[2] - change / 0.2).abs() < 1e-12, "{out:?}");
    // A pursuer on the right is a negative bearing; far away saturates s1.
    let right = observation((0.0, 0.0), (1000.0, 0.0), (3000.0, -3000.0));
    features.features(&right, 1, &mut out);
    assert_eq!(out[0], 10.0);
    assert!((out[1] + 0.25).abs() < 1e-12, "{out:?}");
    // The guide's line of sight gives the same bits.
    let mut hinted = [0.0; 3];
    let mut again = EvaderFeatureParams::default().check().unwrap();
    again.reset(&start, 1);
    again.features_with_line_of_sight(&start, 1, Some(0.0), &mut hinted);
    let mut plain = EvaderFeatureParams::default().check().unwrap();
    plain.reset(&start, 1);
    plain.features(&start, 1, &mut out);
    assert_eq!(hinted.map(f64::to_bits), out.map(f64::to_bits));
}

/// Sums the evader's reward over a greedy episode of knowledge control against the
/// scripted goal-seeking evader; returns the sum, the metrics and the first and last
/// observations.
fn rewarded_episode(
    scenario: Scenario,
) -> (
    f64,
    skfacl_pursuit_game::EpisodeMetrics,
    Observation,
    Observation,
) {
    let mut game = PursuitGame::new(scenario).unwrap();
    let mut reward = EvaderRewardParams::default().check().unwrap();
    let mut pursuers = kc();
    let first = game.reset(0).unwrap().clone();
    reward.start_episode(&first, 2);
    pursuers.begin_episode(&first, 0, Mode::Greedy).unwrap();
    let mut sum = 0.0;
    loop {
        let step = game.step(pursuers.headings()).unwrap();
        let done = step.done();
        let obs = step.observation.clone();
        sum += reward.reward(&obs, 2, done);
        pursuers.after_step(&step, Mode::Greedy).unwrap();
        if done {
            return (sum, game.metrics().clone(), first, obs);
        }
    }
}

#[test]
fn the_evaders_return_telescopes_to_the_payoff() {
    let scale = EvaderRewardParams::default().scale;
    let failure = EvaderRewardParams::default().failure;
    let nearest = |o: &Observation| {
        o.pursuers
            .iter()
            .map(|p| p.distance)
            .fold(f64::INFINITY, f64::min)
    };
    let goal = |o: &Observation| (o.goal.unwrap().position - o.evader.position).norm();
    // Reached: scale (payoff - m_0 + D_0 - D_T).
    let (sum, metrics, first, last) = rewarded_episode(Scenario::duel());
    assert!(last.goal_reached);
    let payoff = metrics.payoff().unwrap();
    let expected = scale * (payoff - nearest(&first) + goal(&first) - goal(&last));
    assert!((sum - expected).abs() < 1e-6, "{sum} vs {expected}");
    // Out of time: scale (-m_0 - failure + D_0 - D_T).
    let (sum, metrics, first, last) = rewarded_episode(Scenario::duel().with_horizon(100.0));
    assert_eq!(metrics.payoff(), Some(0.0));
    let expected = scale * (-nearest(&first) - failure + goal(&first) - goal(&last));
    assert!((sum - expected).abs() < 1e-6, "{sum} vs {expected}");
}

#[test]
fn bad_evader_parameters_are_rejected_naming_the_field() {
    let mut config = EvaderLearningConfig::evader_default();
    config.reward.scale = f64::NAN;
    let err = config.check().unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidParameter {
                field: "reward.scale",
                ..
            }
        ),
        "{err}"
    );
    let mut config = EvaderLearningConfig::evader_default();
    config.reward.failure = -1.0;
    assert!(
        config
            .check()
            .unwrap_err()
            .to_string()
            .contains("reward.failure")
    );
    let mut config = EvaderLearningConfig::evader_default();
    config.features.distance_scale = 0.0;
    assert!(
        config
            .check()
            .unwrap_err()
            .to_string()
            .contains("features.distance_scale")
    );
    let mut config = EvaderLearningConfig::evader_default();
    config.facl = config.facl.with_sigma(f64::NAN);
    assert!(matches!(config.check(), Err(Error::InvalidFacl(_))));
}

/// Asserts that `err` refuses a policy file of side `found` where one of side
/// `expected` was asked for.
fn assert_wrong_side(err: &PolicyError, found: Side, expected: Side) {
    assert!(
        matches!(
            err,
            PolicyError::WrongSide { found: f, expected: e, .. } if *f == found && *e == expected
        ),
        "{err}"
    );
}

#[test]
fn evader_policies_round_trip_and_sides_are_checked() {
    let dir = std::env::temp_dir().join(format!("sk-facl-two-sided-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut game = controlled_duel();
    let mut pursuers = kc();
    let mut e = evader(Method::SkFacl, 1);
    let mut teams = two((&mut pursuers, Mode::Greedy), (&mut e, Mode::Train));
    let config = training(5, 0);
    train_teams(&mut game, &mut teams, &config, |_| {}).unwrap();
    let path = dir.join("evader.json");
    let policy =
        EvaderPolicy::of(&e, Method::SkFacl, EvaderLearningConfig::evader_default()).unwrap();
    policy.save(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\"side\": \"evader\""), "{text}");
    let loaded = EvaderPolicy::load(&path).unwrap();
    assert_eq!(loaded, policy);
    let agent = loaded.into_agent(2, 1, &path).unwrap();
    assert_eq!(agent.first_agent(), 2);
    let (a, b) = (
        agent.learner(0).and_then(|l| l.as_facl()).unwrap(),
        e.learner(0).and_then(|l| l.as_facl()).unwrap(),
    );
    assert_eq!(a.actor(), b.actor());
    assert_eq!(a.critic(), b.critic());
    // A pursuers' file is not an evader's, and the other way round.
    let err = TeamPolicy::load(&path).unwrap_err();
    assert_wrong_side(&err, Side::Evader, Side::Pursuers);
    assert!(
        err.to_string()
            .contains("the evader's policy, not the pursuers'"),
        "{err}"
    );
    let team_path = dir.join("team.json");
    let mut sk = LearningConfig::project_default()
        .build(Method::SkFacl, apollonius(), 2, 0)
        .unwrap();
    let mut case2 = PursuitGame::new(Scenario::case2().with_horizon(10.0)).unwrap();
    train(&mut sk, &mut case2, &config, |_| {}).unwrap();
    TeamPolicy::of(&sk, Method::SkFacl, LearningConfig::project_default())
        .unwrap()
        .save(&team_path)
        .unwrap();
    let err = EvaderPolicy::load(&team_path).unwrap_err();
    assert_wrong_side(&err, Side::Pursuers, Side::Evader);
    // A NaN consequent is rejected, naming the learner.
    let nan = text.replacen("\"actor\": [\n", "\"actor\": [\n      NaN,\n", 1);
    assert_ne!(nan, text);
    std::fs::write(&path, nan).unwrap();
    assert!(matches!(
        EvaderPolicy::load(&path),
        Err(PolicyError::Json { .. })
    ));
    // Knowledge control has nothing to save.
    let kc_evader = evader(Method::KnowledgeControl, 0);
    assert!(matches!(
        EvaderPolicy::of(
            &kc_evader,
            Method::KnowledgeControl,
            EvaderLearningConfig::evader_default()
        ),
        Err(PolicyError::NothingToSave { .. })
    ));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn one_team_trains_as_train_does() {
    let config = TrainConfig {
        episodes: 6,
        eval_every: Some(3),
        ..TrainConfig::default()
    };
    let build = || {
        LearningConfig::project_default()
            .build(Method::SkFacl, apollonius(), 2, 9)
            .unwrap()
    };
    let mut game = PursuitGame::new(Scenario::case2()).unwrap();
    let mut alone = build();
    let single = train(&mut alone, &mut game, &config, |_| {}).unwrap();
    let mut team = build();
    let mut teams = [Entry::new(&mut team, Mode::Train)];
    let multi = train_teams(&mut game, &mut teams, &config, |_| {}).unwrap();
    assert_eq!(multi.curves[0], single.curve);
    assert_eq!(multi.steps, single.steps);
    assert_eq!(multi.evaluations, single.evaluations);
    // Case 2 has no goal: no payoff.
    assert!(multi.payoff.iter().all(|p| p.is_nan()));
}

#[test]
fn selfplay_is_deterministic_for_a_seed_and_takes_turns() {
    let run = |seed: u64, simultaneous: bool| {
        let mut game = controlled_duel();
        let mut pursuers = LearningConfig::project_default()
            .build(Method::SkFacl, apollonius(), 2, seed)
            .unwrap();
        let mut e = evader(Method::SkFacl, seed);
        let config = SelfPlayConfig {
            rounds: 3,
            episodes: 20,
            env_seed: seed,
            eval_seed: 0,
            first: Side::Evader,
            simultaneous,
        };
        selfplay(&mut game, &mut pursuers, &mut e, &config, |_| {}).unwrap()
    };
    let a = run(4, false);
    let b = run(4, false);
    assert_eq!(a, b);
    let sides: Vec<Option<Side>> = a.rounds.iter().map(|r| r.side).collect();
    assert_eq!(
        sides,
        [Some(Side::Evader), Some(Side::Pursuers), Some(Side::Evader)]
    );
    assert_eq!(a.rounds[0].payoff.to_bits(), b.rounds[0].payoff.to_bits());
    // Before any learning both sides are their guides: KC against goal seeking.
    let mut scripted = PursuitGame::new(Scenario::duel()).unwrap();
    let reference = sk_facl::evaluate(&mut kc(), &mut scripted, 0, Mode::Greedy).unwrap();
    assert!((a.initial.payoff().unwrap() - reference.payoff().unwrap()).abs() < 1e-9);
    let both = run(4, true);
    assert!(both.rounds.iter().all(|r| r.side.is_none()));
    assert_ne!(both, a);
}

#[test]
fn pure_facl_for_the_evader_flies_its_absolute_base() {
    // Zero consequents over the absolute base: heading 0, which misses the goal.
    let mut game = controlled_duel();
    let mut pursuers = kc();
    let mut e = evader(Method::Facl(FaclBase::Absolute), 0);
    let mut teams = two((&mut pursuers, Mode::Greedy), (&mut e, Mode::Greedy));
    game.set_recording(true);
    let m = evaluate_teams(&mut game, &mut teams, 0).unwrap();
    let t = game.trajectory().unwrap();
    assert!(t.evader[1..].iter().all(|p| p.heading == 0.0));
    assert_eq!(m.payoff(), Some(0.0));
    assert!(!m.evader.unwrap().reached_goal());
}
