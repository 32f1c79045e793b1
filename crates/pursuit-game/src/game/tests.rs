//! Unit tests of the game: stepping by hand, captures, bad actions, recording.

use super::*;
use crate::evader::BehaviourSpec;
use crate::rules::CaptureCheck;
use crate::scenario::{EvaderSpec, PursuerSpec, Scenario};
use std::f64::consts::{PI, TAU};

fn head_on(capture: Option<f64>, check: CaptureCheck) -> Scenario {
    // Pursuer at (100, 0) flying -x at 10, evader at (0, 0) flying +x at 20:
    // closing at 30 per second.
    Scenario {
        dt: 1.0,
        horizon: 10.0,
        capture_distance: capture,
        capture_check: check,
        goal: None,
        delta_v: Default::default(),
        start_noise: None,
        evader: EvaderSpec {
            position: Point2::new(0.0, 0.0),
            heading: 0.0,
            speed: 20.0,
            behaviour: BehaviourSpec::Straight,
        },
        pursuers: vec![PursuerSpec {
            position: Point2::new(100.0, 0.0),
            heading: PI,
            speed: 10.0,
            model_error: None,
        }],
    }
}

#[test]
fn games_can_move_between_threads() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<PursuitGame>();
    send_sync::<Box<dyn EvaderBehaviour>>();
}

#[test]
fn wrap_angle_is_idempotent_and_in_range() {
    for a in [-10.0, -PI, -3.0, 0.0, 1.0, PI, 3.5, 7.0, 100.0, -PI - 1e-12] {
        let w = wrap_angle(a);
        assert!(w > -PI && w <= PI, "{a} -> {w}");
        assert_eq!(wrap_angle(w).to_bits(), w.to_bits());
        assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-12);
    }
    assert_eq!(wrap_angle(-PI), PI);
}

#[test]
fn evader_turns_are_flown_at_once() {
    // The evader's direction is cached between steps; a new heading must not
    // reuse the old one.
    let mut g = PursuitGame::with_evader_behaviour(
        head_on(None, CaptureCheck::Sampled),
        Box::new(|o: &Observation| if o.step < 2 { 0.0 } else { PI / 2.0 }),
    )
    .unwrap();
    for _ in 0..4 {
        g.step(&[PI]).unwrap();
    }
    // Two steps along +x at 20, then two along +y.
    let e = g.observation().evader.position;
    assert!(
        (e.x - 40.0).abs() < 1e-12 && (e.y - 40.0).abs() < 1e-12,
        "{e:?}"
    );
    g.reset(0).unwrap();
    g.step(&[PI]).unwrap();
    assert_eq!(g.observation().evader.position, Point2::new(20.0, 0.0));
}

#[test]
fn sampled_and_exact_minima_by_hand() {
    let mut g = PursuitGame::new(head_on(None, CaptureCheck::Sampled)).unwrap();
    let actions = [PI];
    let mut last = None;
    for _ in 0..10 {
        let s = g.step(&actions).unwrap();
        last = Some((s.terminated, s.truncated));
    }
    assert_eq!(last, Some((false, true)));
    let m = g.metrics().pursuers[0];
    // Gap 100 - 30 t: 10 at t = 3, 20 at t = 4 (sampled |.|), 0 at t = 10/3.
    assert!((m.min_distance - 10.0).abs() < 1e-9, "{m:?}");
    assert_eq!(m.time_of_min, 3.0);
    assert!(m.min_distance_exact < 1e-9, "{m:?}");
    assert!((m.time_of_min_exact - 10.0 / 3.0).abs() < 1e-9);
    assert_eq!(m.captured_at, None);
    assert!(matches!(
        g.step(&actions),
        Err(Error::EpisodeOver { step: 10, .. })
    ));
}

#[test]
fn capture_terminates_sampled_and_continuous() {
    // Sampled, d_c = 15: distance 40 at t = 2, 10 at t = 3 -> captured at 3.
    let mut g = PursuitGame::new(head_on(Some(15.0), CaptureCheck::Sampled)).unwrap();
    for k in 1..=3 {
        let s = g.step(&[PI]).unwrap();
        assert_eq!((s.terminated, s.truncated), (k == 3, false));
    }
    assert_eq!(g.metrics().pursuers[0].captured_at, Some(3.0));
    assert!(g.step(&[PI]).is_err());
    // Continuous: 100 - 30 t = 15 at t = 17/6.
    let mut g = PursuitGame::new(head_on(Some(15.0), CaptureCheck::Continuous)).unwrap();
    let mut steps = 0;
    while !g.step(&[PI]).unwrap().done() {
        steps += 1;
    }
    assert_eq!(steps, 2);
    let t = g.metrics().pursuers[0].captured_at.unwrap();
    assert!((t - 17.0 / 6.0).abs() < 1e-12, "{t}");
    // A tiny d_c that the samples jump over is still caught continuously.
    let mut g = PursuitGame::new(head_on(Some(1.0), CaptureCheck::Continuous)).unwrap();
    while !g.step(&[PI]).unwrap().done() {}
    assert!(g.metrics().pursuers[0].captured_at.is_some());
    let mut g = PursuitGame::new(head_on(Some(1.0), CaptureCheck::Sampled)).unwrap();
    while !g.step(&[PI]).unwrap().truncated {}
    assert_eq!(g.metrics().first_capture(), None);
}

#[test]
fn bad_actions_are_errors_and_change_nothing() {
    let mut g = PursuitGame::new(Scenario::case1()).unwrap();
    let before = g.observation().clone();
    assert!(matches!(
        g.step(&[0.0]),
        Err(Error::ActionCount {
            expected: 2,
            got: 1
        })
    ));
    assert!(matches!(
        g.step(&[0.0, 0.0, 0.0]),
        Err(Error::ActionCount {
            expected: 2,
            got: 3
        })
    ));
    let err = g.step(&[0.0, f64::NAN]).unwrap_err();
    assert!(
        matches!(err, Error::NonFiniteAction { pursuer: 1, .. }),
        "{err}"
    );
    assert_eq!(
        err.to_string(),
        "action for pursuer 1 = NaN: a heading must be finite"
    );
    assert!(matches!(
        g.step(&[f64::NEG_INFINITY, 0.0]),
        Err(Error::NonFiniteAction { pursuer: 0, .. })
    ));
    assert_eq!(g.observation(), &before);
}

#[test]
fn nan_evader_heading_is_an_error() {
    let mut g = PursuitGame::with_evader_behaviour(
        Scenario::case1(),
        Box::new(|o: &Observation| if o.step == 2 { f64::NAN } else { 0.0 }),
    )
    .unwrap();
    g.step(&[0.0, 0.0]).unwrap();
    g.step(&[0.0, 0.0]).unwrap();
    assert!(matches!(
        g.step(&[0.0, 0.0]),
        Err(Error::NonFiniteEvaderHeading { step: 2, .. })
    ));
}

#[test]
fn observation_carries_knowledge_and_truth() {
    let g = PursuitGame::new(Scenario::case2()).unwrap();
    let o = g.observation();
    assert_eq!(o.num_pursuers(), 2);
    for p in &o.pursuers {
        assert!((p.true_speed - 31.5).abs() < 1e-12);
        assert_eq!(p.believed_speed, 45.0);
        assert_eq!(p.believed_evader_speed, 50.0);
    }
    assert_eq!(o.evader.speed, 50.0);
    assert_eq!(o.evader.heading, 0.25);
    assert_eq!(o.pursuers[1].heading, 3.0);
    // Initial distances: |(3000, -1000)| and |(3700, 3000)|.
    assert!((o.pursuers[0].distance - 10f64.sqrt() * 1000.0).abs() < 1e-9);
    assert!((g.distances()[1] - (3700f64.powi(2) + 9e6).sqrt()).abs() < 1e-9);
    assert_eq!(o.nearest_pursuer().map(|(i, _)| i), Some(0));
}

#[test]
fn recording_follows_the_switch() {
    let mut g = PursuitGame::new(Scenario::case1()).unwrap();
    assert!(g.trajectory().is_none());
    g.step(&[0.0, 1.0]).unwrap();
    g.set_recording(true);
    g.step(&[0.5, 1.0]).unwrap();
    let t = g.trajectory().unwrap();
    assert_eq!(t.times, vec![1.0, 2.0]);
    assert_eq!(t.pursuers[0][1].heading, 0.5);
    g.reset(3).unwrap();
    assert_eq!(g.trajectory().unwrap().times, vec![0.0]);
    let taken = g.take_trajectory().unwrap();
    assert_eq!(taken.len(), 1);
    assert_eq!(g.trajectory().unwrap().len(), 1);
    g.set_recording(false);
    assert!(g.trajectory().is_none());
}
