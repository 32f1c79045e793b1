//! Tests of [`AgentEnv`](super::AgentEnv): knowledge control bit for bit, observations
//! within their bounds, actions checked, rewards as the trainers pay them.

use super::*;
use crate::observation::{OBSERVATION_FIELDS, evader_obs_dim, evader_observation_fields};
use crate::options::ScenarioOptions;
use sk_facl::{EvaderRewardParams, LearningConfig, Method, Mode, apollonius, evaluate};
use std::f64::consts::PI;

fn env(preset: &str, action: ActionMode, reward: RewardParams) -> AgentEnv {
    AgentEnv::new(EnvConfig {
        scenario: ScenarioOptions {
            preset: Some(preset.into()),
            ..Default::default()
        }
        .load()
        .unwrap(),
        action,
        guide: apollonius(),
        reward,
        evader: EvaderMode::Scripted,
        record: false,
    })
    .unwrap()
}

/// The duel with `evader` (pursuers: corrections of up to pi, the default reward).
fn duel(scenario: Scenario, evader: EvaderMode) -> Result<AgentEnv, Error> {
    AgentEnv::new(EnvConfig {
        scenario: NamedScenario {
            name: "duel".into(),
            scenario,
        },
        action: ActionMode::Correction { max_correction: PI },
        guide: apollonius(),
        reward: LearningConfig::project_default().reward,
        evader,
        record: false,
    })
}

fn agent(action: ActionMode) -> EvaderMode {
    EvaderMode::Agent {
        action,
        reward: EvaderRewardParams::default(),
    }
}

fn run(env: &mut AgentEnv, mut policy: impl FnMut(&[f64]) -> Vec<f64>) -> (usize, StepEnd) {
    let mut steps = 0;
    loop {
        let actions = policy(env.observations());
        let end = env.step(&actions).unwrap();
        steps += 1;
        if end.terminated || end.truncated {
            return (steps, end);
        }
    }
}

#[test]
fn zero_corrections_are_knowledge_control_bit_for_bit() {
    for preset in ["case1", "case2", "case3"] {
        let mut e = env(
            preset,
            ActionMode::Correction {
                max_correction: 0.5,
            },
            RewardParams::default(),
        );
        let (steps, end) = run(&mut e, |_| vec![0.0; 2]);
        assert_eq!(steps, 200);
        assert!(end.truncated && !end.terminated);
        let mut game = PursuitGame::new(Scenario::preset(preset).unwrap()).unwrap();
        let mut kc = LearningConfig::paper()
            .build(Method::KnowledgeControl, apollonius(), 2, 0)
            .unwrap();
        let expected = evaluate(&mut kc, &mut game, 0, Mode::Greedy).unwrap();
        assert_eq!(e.metrics(), &expected, "{preset}");
    }
}

#[test]
fn observations_describe_the_state_within_their_bounds() {
    let mut e = env("case2", ActionMode::Heading, RewardParams::default());
    let (low, high) = (*e.observation_bounds().0, *e.observation_bounds().1);
    let mut step = 0;
    run(&mut e, |obs| {
        for row in obs.chunks_exact(OBS_DIM) {
            for (k, v) in row.iter().enumerate() {
                assert!(
                    low[k] <= *v && *v <= high[k],
                    "{} = {v}",
                    OBSERVATION_FIELDS[k]
                );
            }
            let (dx, dy) = (row[3] - row[0], row[4] - row[1]);
            assert!(((dx * dx + dy * dy).sqrt() - row[6]).abs() < 1e-9);
            assert_eq!(row[10], step as f64);
            assert_eq!(row[11], 1.0);
            // Case 2: believed speeds are the nominal ones.
            assert_eq!((row[7], row[8]), (45.0, 50.0));
        }
        step += 1;
        // Fly straight up: the pursuers' headings after the step are pi / 2.
        vec![0.5, 0.5]
    });
    assert!(e.headings().iter().all(|&h| h == 0.5 * PI));
    let row = &e.observations()[..OBS_DIM];
    assert_eq!(row[2], 0.5 * PI);
}

#[test]
fn actions_are_clipped_and_checked() {
    let mut e = env("case1", ActionMode::Heading, RewardParams::default());
    e.step(&[7.0, -3.0]).unwrap();
    assert_eq!(e.headings(), &[PI, -PI]);
    let err = e.step(&[0.0]).unwrap_err();
    assert!(
        matches!(&err, Error::Option { option, .. } if option == "actions"),
        "{err}"
    );
    let err = e.step(&[0.0, f64::NAN]).unwrap_err().to_string();
    assert!(err.contains("pursuer_1") && err.contains("NaN"), "{err}");
    // A rejected step changed nothing.
    assert_eq!(e.game().observation().step, 1);
    while !e.is_done() {
        e.step(&[0.0, 0.0]).unwrap();
    }
    assert!(matches!(e.step(&[0.0, 0.0]), Err(Error::State(_))));
}

#[test]
fn rewards_follow_the_configured_reward() {
    let zem = LearningConfig::project_default().reward;
    let mut e = env("case2", ActionMode::Correction { max_correction: PI }, zem);
    // The trainer's rewards for the same episode, computed independently.
    let mut game = PursuitGame::new(Scenario::case2()).unwrap();
    let mut rewards = vec![zem.check().unwrap(); 2];
    let obs = Environment::reset(&mut game, 0).unwrap();
    for (i, r) in rewards.iter_mut().enumerate() {
        r.start_episode(obs, i);
    }
    let mut total = [0.0; 2];
    loop {
        let end = e.step(&[0.0, 0.0]).unwrap();
        let step = Environment::step(&mut game, e.headings()).unwrap();
        let done = step.done();
        for (i, r) in rewards.iter_mut().enumerate() {
            let expected = r.reward(step.observation, i, done);
            assert_eq!(e.rewards()[i], expected);
            total[i] += expected;
        }
        if end.truncated || end.terminated {
            break;
        }
    }
    assert!(total.iter().all(|t| t.abs() > 0.0), "{total:?}");
}

#[test]
fn a_fresh_reset_replays_the_paper_reward() {
    let mut e = env(
        "case2",
        ActionMode::Correction { max_correction: PI },
        RewardParams::default(),
    );
    let episode = |e: &mut AgentEnv| {
        let mut rewards = Vec::new();
        while !e.is_done() {
            e.step(&[0.1, -0.1]).unwrap();
            rewards.extend_from_slice(e.rewards());
        }
        rewards
    };
    let first = episode(&mut e);
    e.reset(0, false).unwrap();
    let second = episode(&mut e);
    e.reset(0, true).unwrap();
    let replay = episode(&mut e);
    assert_eq!(first, replay);
    // Eq. (25) compares with the previous episode: the second one differs.
    assert_ne!(first, second);
}

#[test]
fn a_goal_seeking_evader_agent_replays_the_scripted_duel_bit_for_bit() {
    // The evader's guide is goal seeking: with no correction it flies the duel's
    // scripted evader, against knowledge control (no pursuer correction).
    let mut e = duel(
        Scenario::duel(),
        agent(ActionMode::Correction {
            max_correction: 0.3,
        }),
    )
    .unwrap();
    assert_eq!(e.num_agents(), 3);
    assert_eq!(e.agent_names(), ["pursuer_0", "pursuer_1", "evader_0"]);
    let (steps, end) = run(&mut e, |_| vec![0.0; 3]);
    let mut game = PursuitGame::new(Scenario::duel()).unwrap();
    let mut kc = LearningConfig::project_default()
        .build(Method::KnowledgeControl, apollonius(), 2, 0)
        .unwrap();
    let expected = evaluate(&mut kc, &mut game, 0, Mode::Greedy).unwrap();
    assert_eq!(e.metrics(), &expected);
    // It reached its goal, which ended the episode.
    let evader = expected.evader.unwrap();
    assert!(end.terminated && evader.reached_goal());
    assert_eq!(evader.reached_goal_at, Some(steps as f64));
    // The scripted evader of the same environment plays the same game.
    let mut scripted = duel(Scenario::duel(), EvaderMode::Scripted).unwrap();
    assert_eq!(scripted.num_agents(), 2);
    assert!(scripted.evader_observation().is_none());
    run(&mut scripted, |_| vec![0.0; 2]);
    assert_eq!(scripted.metrics(), &expected);
    // A scenario whose evader is controlled, played scripted, seeks its goal.
    let controlled = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
    let mut scripted = duel(controlled, EvaderMode::Scripted).unwrap();
    run(&mut scripted, |_| vec![0.0; 2]);
    assert_eq!(scripted.metrics(), &expected);
}

#[test]
fn the_evader_is_rewarded_as_its_trainer_rewards_it() {
    let mut e = duel(Scenario::duel(), agent(ActionMode::Heading)).unwrap();
    // The two-sided trainer's reward for the same episode, computed independently.
    let controlled = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
    let mut game = PursuitGame::new(controlled).unwrap();
    let mut reward = EvaderRewardParams::default().check().unwrap();
    reward.start_episode(Environment::reset(&mut game, 0).unwrap(), 2);
    assert_eq!(e.evader_reward(), Some(0.0));
    let mut total = 0.0;
    for k in 0.. {
        // Away from the goal for a while, then straight at the pursuers.
        let a = if k < 40 { 0.9 } else { -0.1 };
        let end = e.step(&[0.0, 0.0, a]).unwrap();
        assert_eq!(e.headings()[2], a * PI);
        let step = Environment::step(&mut game, e.headings()).unwrap();
        let expected = reward.reward(step.observation, 2, step.done());
        assert_eq!(e.evader_reward(), Some(expected));
        assert_eq!(
            (end.terminated, end.truncated),
            (step.terminated, step.truncated)
        );
        total += expected;
        if step.done() {
            break;
        }
    }
    assert_eq!(e.metrics(), game.metrics());
    // It did not reach its goal: the failure penalty was paid.
    assert!(
        total < -EvaderRewardParams::default().scale * 1000.0,
        "{total}"
    );
}

#[test]
fn the_evader_observes_itself_its_goal_and_the_pursuers_within_bounds() {
    let mut e = duel(Scenario::duel(), agent(ActionMode::Heading)).unwrap();
    let fields = evader_observation_fields(2);
    assert_eq!(fields.len(), evader_obs_dim(2));
    assert_eq!(fields[9], "pursuer_0_x");
    assert_eq!(fields[EVADER_GOAL_DISTANCE], "goal_distance");
    // 160 s at 50 ahead on the start course, up to rounding.
    assert!((e.evader_goal_distance().unwrap() - 8000.0).abs() < 1e-9);
    assert_eq!(fields[fields.len() - 3], "pursuer_1_distance");
    let (low, high) = e
        .evader_observation_bounds()
        .map(|(l, h)| (l.to_vec(), h.to_vec()))
        .unwrap();
    assert_eq!((low.len(), high.len()), (fields.len(), fields.len()));
    let goal = Scenario::duel().goal.unwrap();
    let mut k = 0;
    loop {
        let obs = e.game().observation().clone();
        let row = e.evader_observation().unwrap().to_vec();
        for (i, v) in row.iter().enumerate() {
            assert!(low[i] <= *v && *v <= high[i], "{} = {v}", fields[i]);
        }
        let value = |name: &str| row[fields.iter().position(|f| f == name).unwrap()];
        assert_eq!(
            (value("x"), value("y")),
            (obs.evader.position.x, obs.evader.position.y)
        );
        assert_eq!(
            (value("heading"), value("speed")),
            (obs.evader.heading, 50.0)
        );
        assert_eq!(
            (value("goal_x"), value("goal_y")),
            (goal.position.x, goal.position.y)
        );
        assert_eq!(value("goal_radius"), goal.radius);
        assert_eq!(
            value("goal_distance"),
            (goal.position - obs.evader.position).norm()
        );
        let to_goal = goal.position - obs.evader.position;
        assert_eq!(
            value("guide_heading"),
            skfacl_lanes::atan2(to_goal.y, to_goal.x)
        );
        for (i, p) in obs.pursuers.iter().enumerate() {
            assert_eq!(value(&format!("pursuer_{i}_x")), p.position.x);
            assert_eq!(value(&format!("pursuer_{i}_heading")), p.heading);
            // The evader sees the truth: the duel's pursuers move at 70 % of 45.
            let speed = value(&format!("pursuer_{i}_speed"));
            assert!((speed - 31.5).abs() < 1e-12, "{speed}");
            assert_eq!(value(&format!("pursuer_{i}_distance")), p.distance);
        }
        assert_eq!((value("time"), value("dt")), (k as f64, 1.0));
        if e.is_done() {
            break;
        }
        // Fly round in a slow circle, far from the goal.
        e.step(&[0.0, 0.0, f64::from(k % 40) / 20.0 - 1.0]).unwrap();
        k += 1;
    }
    assert!(!e.metrics().evader.unwrap().reached_goal());
}

#[test]
fn evader_actions_are_checked_and_an_evader_agent_needs_a_goal() {
    let mut e = duel(Scenario::duel(), agent(ActionMode::Heading)).unwrap();
    let err = e.step(&[0.0, 0.0]).unwrap_err().to_string();
    assert!(err.contains("2 pursuers and the evader"), "{err}");
    let err = e.step(&[0.0, 0.0, f64::NAN]).unwrap_err().to_string();
    assert!(
        err.starts_with("actions") && err.contains("evader_0"),
        "{err}"
    );
    let err = e
        .step_headings(&[0.0, f64::INFINITY, 0.0])
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("headings") && err.contains("pursuer_1"),
        "{err}"
    );
    assert_eq!(e.game().observation().step, 0);
    let err = duel(Scenario::case2(), agent(ActionMode::Heading)).unwrap_err();
    assert!(
        matches!(&err, Error::Option { option, .. } if option == "evader"),
        "{err}"
    );
    let bad = EvaderMode::Agent {
        action: ActionMode::Heading,
        reward: EvaderRewardParams {
            failure: -1.0,
            ..EvaderRewardParams::default()
        },
    };
    let err = duel(Scenario::duel(), bad).unwrap_err().to_string();
    assert!(
        err.starts_with("evader_reward") && err.contains("failure"),
        "{err}"
    );
}

#[test]
fn a_fresh_reset_replays_the_evaders_rewards() {
    let mut e = duel(
        Scenario::duel(),
        agent(ActionMode::Correction {
            max_correction: 1.0,
        }),
    )
    .unwrap();
    let episode = |e: &mut AgentEnv| {
        let mut rewards = Vec::new();
        let mut k = 0;
        while !e.is_done() {
            e.step(&[0.1, -0.1, f64::from(k % 7) / 7.0 - 0.5]).unwrap();
            rewards.push(e.evader_reward().unwrap());
            k += 1;
        }
        rewards
    };
    let first = episode(&mut e);
    e.reset(0, true).unwrap();
    assert_eq!(episode(&mut e), first);
    e.reset(0, false).unwrap();
    assert_eq!(
        episode(&mut e),
        first,
        "the evader's reward has no memory of episodes"
    );
}
