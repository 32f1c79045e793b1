//! The paper's cases in motion: the smart evader's two turns, Delta v readings, noise.

use std::f64::consts::FRAC_PI_3;

use skfacl_pursuit_game::{
    BehaviourSpec, DvReading, Environment, HeadingChange, PursuitGame, Scenario, SmartEvaderParams,
    StartNoise, TurnRule,
};

use crate::strategies::{pure_pursuit, run};

fn wrapped(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// Case 3 as shipped: under pure pursuit with the default Delta v = 30 % the evader
/// turns twice within the 200 s, each time with a pursuer within the trigger
/// distance, the turns at least the cooldown apart and each by pi / 3 away.
#[test]
fn case3_smart_evader_turns_twice_under_pure_pursuit() {
    let scenario = Scenario::case3();
    let BehaviourSpec::Smart(params) = scenario.evader.behaviour.clone() else {
        panic!("case3 has a smart evader");
    };
    assert_eq!(scenario.delta_v.fraction, 0.3);
    assert_eq!(scenario.delta_v.reading, DvReading::Actuation);
    for seed in [0, 1, 2] {
        let mut game = PursuitGame::new(scenario.clone()).unwrap();
        run(&mut game, seed, pure_pursuit);
        let t = game.trajectory().unwrap();
        assert_eq!(*t.times.last().unwrap(), 200.0);
        let turns = t.evader_turn_times();
        assert_eq!(turns.len(), 2, "turns at {turns:?}");
        assert!(turns[1] - turns[0] >= params.cooldown);
        assert!(turns[1] < 200.0);
        for &time in &turns {
            let k = t.times.iter().position(|&x| x == time).unwrap();
            let nearest = t
                .pursuers
                .iter()
                .map(|track| (track[k].position - t.evader[k].position).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest <= params.trigger_distance,
                "t = {time}: nearest {nearest}"
            );
            // One step earlier the evader had not yet had a reason to turn (or was cooling down).
            let turn = wrapped(t.evader[k + 1].heading - t.evader[k].heading);
            assert!((turn.abs() - FRAC_PI_3).abs() < 1e-12, "turn of {turn} rad");
        }
        // Before the first turn no pursuer was within the trigger distance.
        let k0 = t.times.iter().position(|&x| x == turns[0]).unwrap();
        for k in 0..k0 {
            for track in &t.pursuers {
                assert!(
                    (track[k].position - t.evader[k].position).norm() > params.trigger_distance
                );
            }
        }
    }
}

#[test]
fn smart_evader_respects_max_turns_and_cooldown() {
    let params = SmartEvaderParams {
        trigger_distance: 1500.0,
        max_turns: 3,
        cooldown: 7.0,
        turn: TurnRule::Swerve { angle: 0.3 },
    };
    let s = Scenario::case2().with_evader_behaviour(BehaviourSpec::Smart(params));
    let mut game = PursuitGame::new(s).unwrap();
    run(&mut game, 0, pure_pursuit);
    let turns = game.trajectory().unwrap().evader_turn_times();
    assert_eq!(turns.len(), 3, "{turns:?}");
    assert!(turns.windows(2).all(|w| w[1] - w[0] >= 7.0));
}

#[test]
fn scripted_evader_turns_at_its_times() {
    let s = Scenario::case1().with_evader_behaviour(BehaviourSpec::Scripted {
        changes: vec![
            HeadingChange {
                time: 10.0,
                heading: 1.0,
            },
            HeadingChange {
                time: 50.0,
                heading: -2.0,
            },
        ],
    });
    let mut game = PursuitGame::new(s).unwrap();
    run(&mut game, 0, pure_pursuit);
    let t = game.trajectory().unwrap();
    assert_eq!(t.evader_turn_times(), vec![10.0, 50.0]);
    assert_eq!(t.evader[11].heading, 1.0);
    assert_eq!(t.evader[200].heading, -2.0);
    // Reset rewinds the script.
    run(&mut game, 0, pure_pursuit);
    assert_eq!(
        game.trajectory().unwrap().evader_turn_times(),
        vec![10.0, 50.0]
    );
}

/// The three Delta v readings move the pursuers at the documented true speeds and
/// hand them the documented beliefs.
#[test]
fn delta_v_readings_in_motion() {
    for (reading, true_speed, believed, believed_e) in [
        (DvReading::Actuation, 31.5, 45.0, 50.0),
        (DvReading::EstimateOwn, 45.0, 58.5, 50.0),
        (DvReading::EstimateEvader, 45.0, 45.0, 36.5),
    ] {
        let mut game = PursuitGame::new(Scenario::case1().with_speed_error(reading, 0.3)).unwrap();
        let start = game.observation().pursuers[0].position;
        let obs = game.step(&[0.0, 0.0]).unwrap().observation;
        assert!(
            ((obs.pursuers[0].position - start).norm() - true_speed).abs() < 1e-9,
            "{reading:?}"
        );
        assert!((obs.pursuers[1].believed_speed - believed).abs() < 1e-12);
        assert!((obs.pursuers[1].believed_evader_speed - believed_e).abs() < 1e-12);
        assert_eq!(obs.evader.speed, 50.0);
    }
}

/// With an error, pure pursuit ends farther away than without (slower pursuers).
#[test]
fn actuation_error_hurts_pure_pursuit() {
    let min = |s: Scenario| {
        let mut g = PursuitGame::new(s).unwrap();
        run(&mut g, 0, pure_pursuit);
        g.metrics().team_min_distance()
    };
    assert!(min(Scenario::case2()) > min(Scenario::case1()));
}

#[test]
fn start_noise_varies_with_the_seed() {
    let s = Scenario::case1().with_start_noise(Some(StartNoise {
        position: 100.0,
        heading: 0.2,
    }));
    let mut game = PursuitGame::new(s).unwrap();
    let a = game.reset(1).unwrap().clone();
    let b = game.reset(2).unwrap().clone();
    let a2 = game.reset(1).unwrap().clone();
    assert_ne!(a.evader.position, b.evader.position);
    assert_ne!(a.pursuers[1].heading, b.pursuers[1].heading);
    assert_eq!(a, a2);
}

#[test]
fn capture_at_a_noisy_start_is_reported() {
    // Capture distance just above P0's nominal start distance minus the noise box:
    // some seeds start inside it.
    let d0 = (10f64).sqrt() * 1000.0;
    let s = Scenario::case1()
        .with_capture_distance(Some(d0 - 50.0))
        .with_start_noise(Some(StartNoise {
            position: 400.0,
            heading: 0.0,
        }));
    let mut game = PursuitGame::new(s).unwrap();
    let mut seen = false;
    for seed in 0..50 {
        if let Err(e) = game.reset(seed) {
            assert!(
                matches!(e, skfacl_pursuit_game::Error::CapturedAtStart { .. }),
                "{e}"
            );
            assert!(game.is_done());
            assert!(game.step(&[0.0, 0.0]).is_err());
            seen = true;
        }
    }
    assert!(seen);
}

#[test]
fn any_number_of_pursuers() {
    for n in [1usize, 3, 16] {
        let mut s = Scenario::case2();
        let p = s.pursuers[0].clone();
        s.pursuers = (0..n)
            .map(|i| {
                let mut q = p.clone();
                q.position.y += 100.0 * i as f64;
                q
            })
            .collect();
        let mut game = PursuitGame::new(s).unwrap();
        assert_eq!(game.num_actions(), n);
        let step = game.step(&vec![0.0; n]).unwrap();
        assert_eq!(step.observation.pursuers.len(), n);
        assert_eq!(game.metrics().pursuers.len(), n);
    }
}

/// The observation, the distances and the trajectory buffers are reused in place:
/// their addresses and capacities do not change over an episode. (A counting global
/// allocator would need `unsafe`, which the workspace forbids.)
#[test]
fn buffers_are_reused_in_place() {
    let mut game = PursuitGame::new(Scenario::case3()).unwrap();
    game.set_recording(true);
    game.reset(0).unwrap();
    let observation = game.observation() as *const _;
    let pursuers = game.observation().pursuers.as_ptr();
    let distances = game.distances().as_ptr();
    let capacity = game.trajectory().unwrap().times.capacity();
    let mut actions = vec![0.0; game.num_actions()];
    loop {
        pure_pursuit(game.observation(), &mut actions);
        let step = game.step(&actions).unwrap();
        assert!(std::ptr::eq(step.observation, observation));
        assert_eq!(step.observation.pursuers.as_ptr(), pursuers);
        let done = step.done();
        assert_eq!(game.distances().as_ptr(), distances);
        if done {
            break;
        }
    }
    let t = game.trajectory().unwrap();
    assert_eq!(t.times.capacity(), capacity);
    assert!(t.pursuers.iter().all(|p| p.capacity() == capacity));
    assert!(capacity >= 201);
}
