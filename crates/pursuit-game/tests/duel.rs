//! The two-sided game: the duel preset, the goal and capture rules, the payoff, and
//! the evader's action path when it is controlled.

use std::f64::consts::{FRAC_PI_2, PI};

use skfacl_pursuit_game::{
    BehaviourSpec, CaptureCheck, CheckConfig, DeltaV, Environment, Error, EvaderSpec, Goal, Misses,
    Payoff, Point2, PursuerSpec, PursuitGame, Scenario, check_env,
};

/// One evader at the origin flying +x at 10, a goal at (1000, 0) of radius 55 (the
/// evader is 60 away at t = 94 and 50 away at t = 95), and one pursuer at `pursuer`
/// with `heading` and speed `speed`.
fn race(pursuer: (f64, f64), heading: f64, speed: f64, check: CaptureCheck) -> Scenario {
    Scenario {
        dt: 1.0,
        horizon: 120.0,
        capture_distance: Some(10.0),
        capture_check: check,
        goal: Some(Goal {
            position: Point2::new(1000.0, 0.0),
            radius: 55.0,
        }),
        delta_v: DeltaV::NONE,
        start_noise: None,
        evader: EvaderSpec {
            position: Point2::new(0.0, 0.0),
            heading: 0.0,
            speed: 10.0,
            behaviour: BehaviourSpec::GoalSeeking,
        },
        pursuers: vec![PursuerSpec {
            position: Point2::new(pursuer.0, pursuer.1),
            heading,
            speed,
            model_error: None,
        }],
    }
}

/// Steps with every pursuer holding its start heading until the episode ends;
/// returns the number of steps and whether it terminated.
fn run_holding(game: &mut PursuitGame, extra: &[f64]) -> (usize, bool) {
    let mut actions: Vec<f64> = game.scenario().pursuers.iter().map(|p| p.heading).collect();
    actions.extend_from_slice(extra);
    let mut steps = 0;
    loop {
        let step = game.step(&actions).expect("valid actions");
        steps += 1;
        if step.done() {
            return (steps, step.terminated);
        }
    }
}

#[test]
fn the_duel_preset_is_case_2_with_a_goal_160_s_down_the_straight_course() {
    let duel = Scenario::duel();
    let case2 = Scenario::case2();
    assert_eq!(duel.pursuers, case2.pursuers);
    assert_eq!(duel.delta_v, case2.delta_v);
    assert_eq!(duel.evader.position, case2.evader.position);
    assert_eq!(duel.horizon, 200.0);
    assert_eq!(duel.capture_distance, Some(10.0));
    assert_eq!(duel.capture_check, CaptureCheck::Sampled);
    assert_eq!(duel.evader.behaviour, BehaviourSpec::GoalSeeking);
    let goal = duel.goal.expect("a goal");
    let expected = Point2::new(
        -500.0 + 8000.0 * 0.25f64.cos(),
        -500.0 + 8000.0 * 0.25f64.sin(),
    );
    assert!((goal.position - expected).norm() < 1e-9, "{goal:?}");
    assert_eq!(goal.radius, 100.0);
    assert_eq!(Scenario::preset("duel").unwrap(), duel);
    duel.check().unwrap();
}

#[test]
fn reaching_the_goal_uncaptured_ends_the_episode_and_pays_the_miss() {
    // The pursuer at (0, 500) flies away along +y at 1: the closest it ever is, is
    // its start, 500 away.
    let mut game =
        PursuitGame::new(race((0.0, 500.0), FRAC_PI_2, 1.0, CaptureCheck::Sampled)).unwrap();
    assert_eq!(game.metrics().payoff(), Some(0.0));
    let (steps, terminated) = run_holding(&mut game, &[]);
    assert_eq!((steps, terminated), (95, true));
    assert!(game.observation().goal_reached);
    let ev = game.metrics().evader.expect("evader metrics with a goal");
    assert_eq!(ev.reached_goal_at, Some(95.0));
    assert_eq!(ev.captured_at, None);
    assert_eq!(ev.min_distance, 500.0);
    assert_eq!(game.metrics().payoff(), Some(500.0));
    assert!(matches!(game.step(&[0.0]), Err(Error::EpisodeOver { .. })));
}

#[test]
fn the_horizon_or_a_capture_pays_nothing() {
    // Horizon: the goal is out of reach in 90 s.
    let mut game = PursuitGame::new(
        race((0.0, 500.0), FRAC_PI_2, 1.0, CaptureCheck::Sampled).with_horizon(90.0),
    )
    .unwrap();
    assert_eq!(run_holding(&mut game, &[]), (90, false));
    let ev = game.metrics().evader.unwrap();
    assert_eq!((ev.reached_goal_at, ev.payoff), (None, Some(0.0)));
    // A pursuer waiting at (975, 0): 25 away when the evader arrives at (950, 0) at
    // t = 95, never within 10: it arrives uncaptured, with a miss of 25.
    let mut game = PursuitGame::new(race((975.0, 0.0), 0.0, 1e-9, CaptureCheck::Sampled)).unwrap();
    assert_eq!(run_holding(&mut game, &[]), (95, true));
    let ev = game.metrics().evader.unwrap();
    assert_eq!(ev.reached_goal_at, Some(95.0));
    assert!((ev.payoff.unwrap() - 25.0).abs() < 1e-6, "{ev:?}");
    // A pursuer sitting at (960, 0) catches the evader at t = 95 (10 away), the
    // instant it arrives: the capture wins.
    let mut game = PursuitGame::new(race((960.0, 0.0), PI, 1e-9, CaptureCheck::Sampled)).unwrap();
    assert_eq!(run_holding(&mut game, &[]), (95, true));
    let ev = game.metrics().evader.unwrap();
    assert_eq!(ev.captured_at, Some(95.0));
    assert_eq!(ev.reached_goal_at, None);
    assert!(!game.observation().goal_reached);
    assert_eq!(ev.payoff, Some(0.0));
    assert_eq!(game.metrics().first_capture(), Some(95.0));
}

#[test]
fn continuously_the_earlier_of_arrival_and_contact_wins() {
    // Arrival: the segment from (940, 0) to (950, 0) touches the disc at x = 945,
    // t = 94.5. A pursuer at (958, 0) is touched (distance 10) at x = 948, t = 94.8:
    // later, so it never happened.
    let mut game =
        PursuitGame::new(race((958.0, 0.0), 0.0, 1e-9, CaptureCheck::Continuous)).unwrap();
    assert_eq!(run_holding(&mut game, &[]), (95, true));
    let ev = game.metrics().evader.unwrap();
    let arrival = ev.reached_goal_at.expect("arrived");
    assert!((arrival - 94.5).abs() < 1e-9, "{arrival}");
    assert_eq!(ev.captured_at, None);
    assert_eq!(game.metrics().pursuers[0].captured_at, None);
    // Continuous payoff: the exact miss up to the arrival, 13 at x = 945 (the
    // metrics run to the end of the step, where the distance is 8).
    assert!((ev.payoff.unwrap() - 13.0).abs() < 1e-6, "{ev:?}");
    assert!((ev.min_distance_exact - 8.0).abs() < 1e-6, "{ev:?}");
    // A pursuer at (953, 0) is touched at x = 943, t = 94.3, before the arrival.
    let mut game =
        PursuitGame::new(race((953.0, 0.0), 0.0, 1e-9, CaptureCheck::Continuous)).unwrap();
    run_holding(&mut game, &[]);
    let ev = game.metrics().evader.unwrap();
    assert!((ev.captured_at.unwrap() - 94.3).abs() < 1e-6, "{ev:?}");
    assert_eq!((ev.reached_goal_at, ev.payoff), (None, Some(0.0)));
}

#[test]
fn a_controlled_evader_flies_the_last_action() {
    let scenario = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
    let mut game = PursuitGame::new(scenario).unwrap();
    assert!(game.evader_controlled());
    assert!(game.observation().evader_controlled);
    assert_eq!(game.num_actions(), 3);
    let before = game.observation().clone();
    // Two actions are the pursuers' only: an error that changes nothing.
    let err = game.step(&[0.0, 0.0]).unwrap_err();
    assert!(
        matches!(
            err,
            Error::ActionCount {
                expected: 3,
                got: 2
            }
        ),
        "{err}"
    );
    let err = game.step(&[0.0, 0.0, f64::NAN]).unwrap_err();
    assert!(matches!(err, Error::NonFiniteEvaderAction { .. }), "{err}");
    assert_eq!(
        err.to_string(),
        "action for the evader = NaN: a heading must be finite"
    );
    let err = game.step(&[f64::INFINITY, 0.0, 0.0]).unwrap_err();
    assert!(
        matches!(err, Error::NonFiniteAction { pursuer: 0, .. }),
        "{err}"
    );
    assert_eq!(game.observation(), &before);
    // Heading +y at 50 for one step.
    game.step(&[0.0, 3.0, FRAC_PI_2]).unwrap();
    let e = game.observation().evader;
    assert!((e.position.x - before.evader.position.x).abs() < 1e-12);
    assert!((e.position.y - before.evader.position.y - 50.0).abs() < 1e-12);
    assert_eq!(e.heading, FRAC_PI_2);
    // Headings are wrapped like the pursuers'.
    game.step(&[0.0, 3.0, 3.0 * PI]).unwrap();
    assert_eq!(game.observation().evader.heading, PI);
}

#[test]
fn a_controlled_evader_flying_the_goal_seeking_course_is_the_scripted_duel() {
    let mut scripted = PursuitGame::new(Scenario::duel()).unwrap();
    let mut controlled =
        PursuitGame::new(Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled))
            .unwrap();
    scripted.reset(0).unwrap();
    controlled.reset(0).unwrap();
    loop {
        let obs = controlled.observation();
        let to_goal = obs.goal.unwrap().position - obs.evader.position;
        let heading = to_goal.y.atan2(to_goal.x);
        let a = scripted.step(&[0.5, 2.5]).unwrap();
        let done = a.done();
        let b = controlled.step(&[0.5, 2.5, heading]).unwrap();
        assert_eq!(b.done(), done);
        assert!(
            (scripted.observation().evader.position - controlled.observation().evader.position)
                .norm()
                < 1e-9
        );
        if done {
            break;
        }
    }
    let (a, b) = (scripted.metrics(), controlled.metrics());
    assert!(a.evader.unwrap().reached_goal(), "{a:?}");
    assert_eq!(
        a.evader.unwrap().reached_goal_at,
        b.evader.unwrap().reached_goal_at
    );
}

#[test]
fn the_evaders_miss_is_agent_n_when_the_game_keeps_it() {
    let mut game =
        PursuitGame::new(Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled))
            .unwrap();
    game.reset(0).unwrap();
    for _ in 0..30 {
        game.step(&[0.3, 2.8, 0.25]).unwrap();
    }
    let m = game.metrics();
    assert_eq!(m.num_agents(), 3);
    let nearest = m.pursuers[0].min_distance.min(m.pursuers[1].min_distance);
    assert_eq!(m.miss(2), Some(nearest));
    assert_eq!(m.miss_exact(2), Some(m.team_min_distance_exact()));
    assert_eq!(m.miss(3), None);
    // The paper's cases keep no evader metrics: two agents, no payoff.
    let plain = PursuitGame::new(Scenario::case2()).unwrap();
    assert_eq!(plain.metrics().num_agents(), 2);
    assert_eq!(plain.metrics().evader, None);
    assert_eq!(plain.metrics().payoff(), None);
    assert!(!plain.observation().evader_controlled);
    assert_eq!(plain.observation().goal, None);
}

#[test]
fn the_duel_conforms_scripted_and_controlled() {
    for scenario in [
        Scenario::duel(),
        Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled),
        race((0.0, 500.0), FRAC_PI_2, 1.0, CaptureCheck::Continuous)
            .with_evader_behaviour(BehaviourSpec::Controlled),
    ] {
        let mut game = PursuitGame::new(scenario).unwrap();
        let report = check_env(&mut game, &CheckConfig::default()).expect("conforms");
        assert_eq!(report.episodes, 9);
    }
}

#[test]
fn goal_rules_are_validated_naming_the_field() {
    let mut s = Scenario::duel();
    s.goal = None;
    assert!(matches!(s.check(), Err(Error::NoGoal)));
    // Without a goal a controlled evader is fine (a plain chase).
    s.evader.behaviour = BehaviourSpec::Controlled;
    s.check().unwrap();
    let with_goal = |goal: Goal| Scenario::duel().with_goal(Some(goal)).check();
    let position = Scenario::duel().goal.unwrap().position;
    let err = with_goal(Goal {
        position,
        radius: 0.0,
    })
    .unwrap_err();
    assert_eq!(err.to_string(), "goal.radius = 0: must be positive");
    let err = with_goal(Goal {
        position: Point2::new(f64::NAN, 0.0),
        radius: 100.0,
    })
    .unwrap_err();
    assert_eq!(err.to_string(), "goal.position.x = NaN: must be finite");
    let err = with_goal(Goal {
        position: Point2::new(-450.0, -500.0),
        radius: 100.0,
    })
    .unwrap_err();
    assert!(matches!(err, Error::StartsAtGoal { .. }), "{err}");
    // A controlled evader has no behaviour to build.
    assert!(matches!(
        BehaviourSpec::Controlled.build(),
        Err(Error::ControlledEvader)
    ));
}

#[test]
fn the_duel_round_trips_through_toml() {
    let duel = Scenario::duel();
    let text = duel.to_toml().unwrap();
    assert!(text.contains("goal_seeking"), "{text}");
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), duel);
    let controlled = duel.with_evader_behaviour(BehaviourSpec::Controlled);
    let text = controlled.to_toml().unwrap();
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), controlled);
    // The radius has a default; unknown keys are rejected.
    let edited = text.replace("radius = 100.0\n", "");
    assert_ne!(edited, text);
    assert_eq!(
        Scenario::from_toml_str(&edited)
            .unwrap()
            .goal
            .unwrap()
            .radius,
        100.0
    );
    let err = Scenario::from_toml_str(&text.replace("radius = 100.0", "radius = 100.0\nsize = 2"))
        .unwrap_err();
    assert!(crate::chain(&err).contains("size"), "{err}");
    // The paper's cases write no goal.
    assert!(!Scenario::case2().to_toml().unwrap().contains("goal"));
}
