//! Shared proptest strategies and helpers.

use proptest::prelude::*;
use skfacl_pursuit_game::{
    BehaviourSpec, CaptureCheck, DeltaV, DvReading, Environment, EvaderSpec, ModelError,
    Observation, Point2, PursuerSpec, PursuitGame, Scenario, SmartEvaderParams, SpeedDistortion,
    StartNoise, TurnRule,
};

/// Pure pursuit, computed here (independently of the crate): head for the evader.
pub fn pure_pursuit(obs: &Observation, actions: &mut [f64]) {
    for (a, p) in actions.iter_mut().zip(&obs.pursuers) {
        let los = obs.evader.position - p.position;
        *a = los.y.atan2(los.x);
    }
}

/// Runs an episode to its end under `law`, recording the trajectory.
pub fn run(game: &mut PursuitGame, seed: u64, law: impl Fn(&Observation, &mut [f64])) {
    game.set_recording(true);
    game.reset(seed).unwrap();
    let mut actions = vec![0.0; game.num_actions()];
    loop {
        law(game.observation(), &mut actions);
        if game.step(&actions).unwrap().done() {
            break;
        }
    }
}

pub fn point(range: f64) -> impl Strategy<Value = Point2<f64>> {
    (-range..range, -range..range).prop_map(|(x, y)| Point2::new(x, y))
}

pub fn pursuer() -> impl Strategy<Value = PursuerSpec> {
    (point(5000.0), -10.0..10.0f64, 1.0..100.0f64).prop_map(|(position, heading, speed)| {
        PursuerSpec {
            position,
            heading,
            speed,
            model_error: None,
        }
    })
}

pub fn delta_v() -> impl Strategy<Value = DeltaV> {
    (
        prop_oneof![
            Just(DvReading::Actuation),
            Just(DvReading::EstimateOwn),
            Just(DvReading::EstimateEvader)
        ],
        0.0..0.9f64,
    )
        .prop_map(|(reading, fraction)| DeltaV { reading, fraction })
}

/// Rotation-invariant evader behaviours: straight line and the smart evader.
pub fn invariant_behaviour() -> impl Strategy<Value = BehaviourSpec> {
    prop_oneof![
        Just(BehaviourSpec::Straight),
        (
            100.0..3000.0f64,
            0usize..4,
            0.0..30.0f64,
            0.1..3.0f64,
            any::<bool>()
        )
            .prop_map(|(trigger_distance, max_turns, cooldown, angle, flee)| {
                BehaviourSpec::Smart(SmartEvaderParams {
                    trigger_distance,
                    max_turns,
                    cooldown,
                    turn: if flee {
                        TurnRule::Flee
                    } else {
                        TurnRule::Swerve { angle }
                    },
                })
            }),
    ]
}

/// A valid scenario: 1-6 pursuers, any speeds (faster pursuers too), any Delta v,
/// a short horizon so properties stay cheap, optional start noise.
pub fn scenario() -> impl Strategy<Value = Scenario> {
    (
        prop::collection::vec(pursuer(), 1..=6),
        point(5000.0),
        -10.0..10.0f64,
        20.0..80.0f64,
        invariant_behaviour(),
        delta_v(),
        0.05..3.0f64,
        5usize..40,
        prop::option::of((0.0..200.0f64, 0.0..0.5f64)),
    )
        .prop_map(
            |(pursuers, e, eh, ev, behaviour, delta_v, dt, steps, noise)| Scenario {
                dt,
                horizon: dt * steps as f64,
                capture_distance: None,
                capture_check: Default::default(),
                goal: None,
                delta_v,
                start_noise: noise.map(|(position, heading)| StartNoise { position, heading }),
                evader: EvaderSpec {
                    position: e,
                    heading: eh,
                    speed: ev,
                    behaviour,
                },
                pursuers,
            },
        )
        // EstimateEvader with a fast pursuer can make the believed evader speed <= 0.
        .prop_filter("valid scenario", |s| s.check().is_ok())
}

/// A scenario with every optional part set: Case 3's smart evader, a capture
/// distance under the continuous check, start noise, an evader-speed error, a finer
/// step and a pursuer with its own model error.
pub fn rich() -> Scenario {
    let mut s = Scenario::case3()
        .with_capture_distance(Some(12.5))
        .with_start_noise(Some(StartNoise {
            position: 30.0,
            heading: 0.05,
        }))
        .with_speed_error(DvReading::EstimateEvader, 0.2)
        .with_dt(0.5)
        .with_horizon(150.0);
    s.capture_check = CaptureCheck::Continuous;
    s.pursuers[1].model_error = Some(ModelError {
        actuation: SpeedDistortion {
            factor: 0.8,
            offset: -1.0,
        },
        own_estimate: SpeedDistortion::IDENTITY,
        evader_estimate: SpeedDistortion {
            factor: 1.0,
            offset: 3.0,
        },
    });
    s
}
