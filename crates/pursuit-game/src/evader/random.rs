//! A randomised evader: each episode draws a straight line, scripted turns or a smart
//! evader from the reset seed. For training and testing against many turning evaders.

use rand::{Rng, RngCore};

use super::behaviour::EvaderBehaviour;
use super::random_params::RandomEvaderParams;
use super::scripted::{HeadingChange, Scripted};
use super::smart::{SmartEvader, SmartEvaderParams, TurnRule};
use super::spec::BehaviourSpec;
use crate::error::Error;
use crate::observation::Observation;

fn uniform(rng: &mut dyn RngCore, range: [f64; 2]) -> f64 {
    let u: f64 = rng.random();
    range[0] + u * (range[1] - range[0])
}
impl RandomEvaderParams {
    /// Draws one episode's behaviour for an evader whose start heading is `course`.
    ///
    /// The draws always follow the same layout (the kind, the number of turns, a
    /// time and a heading for each of `turns[1]` possible turns, a trigger distance
    /// and a swerve angle), so the same generator state gives the same behaviour.
    /// [`PursuitGame`](crate::PursuitGame) calls it on every reset with stream 1 of
    /// `ChaCha8Rng::seed_from_u64(seed)`; the same call outside the game tells which
    /// behaviour a seed draws. The parameters must be valid.
    pub fn draw(&self, course: f64, rng: &mut dyn RngCore) -> BehaviourSpec {
        let total = self.straight + self.scripted + self.smart;
        let kind: f64 = rng.random::<f64>() * total;
        let [fewest, most] = self.turns;
        let count = fewest + ((rng.random::<f64>() * (most - fewest + 1) as f64) as usize);
        let count = count.min(most);
        let mut changes: Vec<HeadingChange> = (0..most)
            .map(|_| {
                let time = uniform(rng, self.turn_window);
                let heading = course + uniform(rng, [-self.max_deviation, self.max_deviation]);
                HeadingChange { time, heading }
            })
            .collect();
        let trigger_distance = uniform(rng, self.trigger_distance);
        let angle = uniform(rng, self.swerve_angle);
        if kind < self.straight {
            return BehaviourSpec::Straight;
        }
        if kind < self.straight + self.scripted {
            changes.truncate(count);
            changes.sort_by(|a, b| a.time.total_cmp(&b.time));
            // Two equal times would be one turn: keep the first.
            changes.dedup_by(|later, earlier| later.time <= earlier.time);
            return BehaviourSpec::Scripted { changes };
        }
        BehaviourSpec::Smart(SmartEvaderParams {
            trigger_distance,
            max_turns: self.smart_turns,
            cooldown: self.cooldown,
            turn: TurnRule::Swerve { angle },
        })
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Active {
    Straight,
    Scripted(Scripted),
    Smart(SmartEvader),
}

/// The randomised evader; see [`RandomEvaderParams`]. Deterministic for a reset
/// seed: the behaviour of an episode depends on the seed only.
///
/// ```
/// use skfacl_pursuit_game::{BehaviourSpec, Environment, PursuitGame, RandomEvaderParams, Scenario};
///
/// let scenario = Scenario::case2()
///     .with_evader_behaviour(BehaviourSpec::Random(RandomEvaderParams::default()));
/// let mut game = PursuitGame::new(scenario)?;
/// let mut turns = Vec::new();
/// for seed in [3, 4, 3] {
///     game.set_recording(true);
///     game.reset(seed)?;
///     while !game.step(&[0.0, 3.0])?.done() {}
///     turns.push(game.trajectory().unwrap().evader_turn_times());
/// }
/// assert_eq!(turns[0], turns[2]); // the same seed, the same evader
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RandomEvader {
    params: RandomEvaderParams,
    current: BehaviourSpec,
    active: Active,
}

impl RandomEvader {
    /// A random evader with checked parameters; it flies straight until the first
    /// reset draws a behaviour.
    pub fn new(params: RandomEvaderParams) -> Result<Self, Error> {
        params.validate("params")?;
        Ok(Self::new_unchecked(params))
    }

    /// A random evader from parameters that passed [`RandomEvaderParams::validate`].
    pub(super) fn new_unchecked(params: RandomEvaderParams) -> Self {
        Self {
            params,
            current: BehaviourSpec::Straight,
            active: Active::Straight,
        }
    }

    /// Its parameters.
    pub fn params(&self) -> &RandomEvaderParams {
        &self.params
    }

    /// The behaviour drawn by the last reset.
    pub fn current(&self) -> &BehaviourSpec {
        &self.current
    }
}

impl EvaderBehaviour for RandomEvader {
    fn reset(&mut self, initial: &Observation, rng: &mut dyn RngCore) {
        self.current = self.params.draw(initial.evader.heading, rng);
        self.active = match &self.current {
            BehaviourSpec::Scripted { changes } => {
                Active::Scripted(Scripted::new_unchecked(changes.clone()))
            }
            BehaviourSpec::Smart(params) => Active::Smart(SmartEvader::new_unchecked(*params)),
            _ => Active::Straight,
        };
    }

    fn heading(&mut self, observation: &Observation) -> f64 {
        match &mut self.active {
            Active::Straight => observation.evader.heading,
            Active::Scripted(s) => s.heading(observation),
            Active::Smart(s) => s.heading(observation),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The default parameters with these weights of straight, scripted and smart.
    fn weighted(straight: f64, scripted: f64, smart: f64) -> RandomEvaderParams {
        RandomEvaderParams {
            straight,
            scripted,
            smart,
            ..RandomEvaderParams::default()
        }
    }

    fn draws(params: &RandomEvaderParams, n: u64) -> Vec<BehaviourSpec> {
        (0..n)
            .map(|seed| params.draw(0.25, &mut ChaCha8Rng::seed_from_u64(seed)))
            .collect()
    }

    #[test]
    fn draws_stay_in_their_ranges() {
        let params = RandomEvaderParams::default();
        let mut kinds = [0usize; 3];
        for spec in draws(&params, 300) {
            spec.validate("b").unwrap();
            match spec {
                BehaviourSpec::Straight => kinds[0] += 1,
                BehaviourSpec::Scripted { changes } => {
                    kinds[1] += 1;
                    assert!((1..=3).contains(&changes.len()), "{changes:?}");
                    for c in &changes {
                        assert!((15.0..=90.0).contains(&c.time), "{c:?}");
                        assert!((c.heading - 0.25).abs() <= 1.2, "{c:?}");
                    }
                }
                BehaviourSpec::Smart(p) => {
                    kinds[2] += 1;
                    assert!((700.0..=1300.0).contains(&p.trigger_distance));
                    assert_eq!((p.max_turns, p.cooldown), (2, 20.0));
                    let TurnRule::Swerve { angle } = p.turn else {
                        panic!("{p:?}")
                    };
                    assert!((0.5..=1.5).contains(&angle));
                }
                other => panic!("{other:?}"),
            }
        }
        // Equal weights: each kind about a third of 300 draws.
        assert!(kinds.iter().all(|&k| (70..=130).contains(&k)), "{kinds:?}");
    }

    #[test]
    fn weights_select_the_kinds() {
        let only_smart = weighted(0.0, 0.0, 1.0);
        assert!(
            draws(&only_smart, 50)
                .iter()
                .all(|s| matches!(s, BehaviourSpec::Smart(_)))
        );
        let three_turns = RandomEvaderParams {
            turns: [3, 3],
            ..weighted(0.0, 1.0, 0.0)
        };
        for spec in draws(&three_turns, 50) {
            let BehaviourSpec::Scripted { changes } = spec else {
                panic!("{spec:?}")
            };
            assert_eq!(changes.len(), 3);
        }
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let check = |params: RandomEvaderParams| params.validate("b").unwrap_err().to_string();
        let p = RandomEvaderParams::default();
        assert!(check(RandomEvaderParams { smart: -1.0, ..p }).starts_with("b.smart = -1"));
        assert!(check(weighted(0.0, 0.0, 0.0)).starts_with("b.straight + scripted + smart"));
        assert!(check(RandomEvaderParams { turns: [0, 2], ..p }).starts_with("b.turns[0]"));
        assert!(check(RandomEvaderParams { turns: [3, 2], ..p }).starts_with("b.turns[1]"));
        assert!(
            check(RandomEvaderParams {
                turn_window: [50.0, 10.0],
                ..p
            })
            .starts_with("b.turn_window[1] = 10")
        );
        assert!(
            check(RandomEvaderParams {
                swerve_angle: [f64::NAN, 1.0],
                ..p
            })
            .starts_with("b.swerve_angle[0] = NaN")
        );
        assert!(
            RandomEvader::new(RandomEvaderParams {
                cooldown: -1.0,
                ..p
            })
            .is_err()
        );
    }

    #[test]
    fn scenario_files_take_the_random_kind() {
        let text = crate::Scenario::case2()
            .to_toml()
            .unwrap()
            .replace("kind = \"straight\"", "kind = \"random\"\nturns = [2, 2]");
        let s = crate::Scenario::from_toml_str(&text).unwrap();
        let expected = RandomEvaderParams {
            turns: [2, 2],
            ..RandomEvaderParams::default()
        };
        assert_eq!(s.evader.behaviour, BehaviourSpec::Random(expected));
        let bad = text.replace("turns = [2, 2]", "wobble = 1");
        assert!(crate::Scenario::from_toml_str(&bad).is_err());
    }

    #[test]
    fn the_game_flies_what_stream_1_of_the_seed_draws() {
        use crate::{Environment, PursuitGame, Scenario};
        let params = weighted(0.0, 1.0, 0.0);
        let mut game = PursuitGame::new(
            Scenario::case2().with_evader_behaviour(BehaviourSpec::Random(params)),
        )
        .unwrap();
        for seed in 0..5 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(1);
            let BehaviourSpec::Scripted { changes } = params.draw(0.25, &mut rng) else {
                panic!("only scripted turns have weight")
            };
            game.set_recording(true);
            game.reset(seed).unwrap();
            while !game.step(&[0.0, 3.0]).unwrap().done() {}
            // dt = 1: a change at time tau is flown from the step that starts at ceil(tau).
            let expected: Vec<f64> = changes.iter().map(|c| c.time.ceil()).collect();
            assert_eq!(game.trajectory().unwrap().evader_turn_times(), expected);
        }
    }
}
