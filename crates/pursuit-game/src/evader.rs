//! Evader behaviours: straight line, scripted heading changes, and the smart evader.

use std::f64::consts::FRAC_PI_3;
use std::fmt;

use rand::RngCore;
use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::game::Observation;
use crate::scenario::{finite, non_negative, positive};

mod random;
pub use random::{MAX_RANDOM_TURNS, RandomEvader, RandomEvaderParams};

/// How the evader picks its heading for each step.
///
/// [`heading`](EvaderBehaviour::heading) is asked once per step with the observation
/// at step `k` (the state *before* anyone moves, eq. 1's simultaneous update) and
/// returns the heading the evader flies during `[t_k, t_k + dt]`. Returning
/// `observation.evader.heading` keeps the current heading. A non-finite heading makes
/// [`step`](crate::Environment::step) fail with
/// [`Error::NonFiniteEvaderHeading`].
///
/// The trait is object safe (a game holds a `Box<dyn EvaderBehaviour>`) and requires
/// `Send + Sync` so games can run in parallel. Any
/// `FnMut(&Observation) -> f64 + Send + Sync` closure is a behaviour:
///
/// ```
/// use skfacl_pursuit_game::{Observation, PursuitGame, Scenario};
///
/// // An evader that always flees along +y.
/// let flee_north = |_: &Observation| std::f64::consts::FRAC_PI_2;
/// let game = PursuitGame::with_evader_behaviour(Scenario::case1(), Box::new(flee_north))?;
/// # let _ = game;
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
pub trait EvaderBehaviour: Send + Sync {
    /// Called by every reset with the initial observation. `rng` is a generator
    /// derived from the reset seed (stream 1 of `ChaCha8Rng::seed_from_u64(seed)`,
    /// independent of the start-noise draws) for stochastic behaviours; the
    /// built-in behaviours ignore it. Default: nothing.
    fn reset(&mut self, initial: &Observation, rng: &mut dyn RngCore) {
        let _ = (initial, rng);
    }

    /// The evader's heading (rad) for the step that starts at `observation`.
    fn heading(&mut self, observation: &Observation) -> f64;
}

impl<F> EvaderBehaviour for F
where
    F: FnMut(&Observation) -> f64 + Send + Sync,
{
    fn heading(&mut self, observation: &Observation) -> f64 {
        self(observation)
    }
}

/// Cases 1 and 2: the evader keeps its start heading.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StraightLine;

impl EvaderBehaviour for StraightLine {
    fn heading(&mut self, observation: &Observation) -> f64 {
        observation.evader.heading
    }
}

/// The duel's scripted evader: every step it heads straight for the centre of the
/// observation's [`Goal`](crate::Goal) (the line of sight to it), whatever the
/// pursuers do. Without a goal, or on the goal's centre, it keeps its heading.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GoalSeeking;

impl EvaderBehaviour for GoalSeeking {
    fn heading(&mut self, observation: &Observation) -> f64 {
        match &observation.goal {
            Some(goal) if goal.position != observation.evader.position => {
                let to_goal = goal.position - observation.evader.position;
                libm::atan2(to_goal.y, to_goal.x)
            }
            _ => observation.evader.heading,
        }
    }
}

/// One scripted heading change.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadingChange {
    /// Time (s) from which the new heading applies; `>= 0`.
    pub time: f64,
    /// The new absolute heading (rad).
    pub heading: f64,
}

/// Heading changes at given times.
///
/// A change at time `tau` applies from the first step whose start instant
/// `t_k >= tau - 1e-9 dt` (the tolerance absorbs `k * dt` rounding); between changes
/// the evader flies straight.
#[derive(Debug, Clone, PartialEq)]
pub struct Scripted {
    changes: Vec<HeadingChange>,
    next: usize,
}

impl Scripted {
    /// A script; `changes` must have finite, non-negative, strictly increasing times
    /// and finite headings.
    pub fn new(changes: Vec<HeadingChange>) -> Result<Self, Error> {
        validate_changes("changes", &changes)?;
        Ok(Self { changes, next: 0 })
    }

    /// The script.
    pub fn changes(&self) -> &[HeadingChange] {
        &self.changes
    }
}

impl EvaderBehaviour for Scripted {
    fn reset(&mut self, _initial: &Observation, _rng: &mut dyn RngCore) {
        self.next = 0;
    }

    fn heading(&mut self, observation: &Observation) -> f64 {
        let mut heading = observation.evader.heading;
        let threshold = observation.time + 1e-9 * observation.dt;
        while let Some(change) = self.changes.get(self.next) {
            if change.time > threshold {
                break;
            }
            heading = change.heading;
            self.next += 1;
        }
        heading
    }
}

fn validate_changes(prefix: &str, changes: &[HeadingChange]) -> Result<(), Error> {
    let mut previous: Option<f64> = None;
    for (i, c) in changes.iter().enumerate() {
        let field = format!("{prefix}[{i}].time");
        non_negative(&field, c.time)?;
        if let Some(prev) = previous
            && c.time <= prev
        {
            return Err(Error::NotIncreasing {
                field,
                value: c.time,
                previous: prev,
            });
        }
        previous = Some(c.time);
        finite(&format!("{prefix}[{i}].heading"), c.heading)?;
    }
    Ok(())
}

/// Which way the smart evader turns when it reacts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "TurnRuleRepr", into = "TurnRuleRepr")]
pub enum TurnRule {
    /// Head straight away from the nearest pursuer (along the line of sight from
    /// the pursuer through the evader).
    Flee,
    /// Rotate the current heading by `angle` (rad, `> 0`) away from the side the
    /// nearest pursuer is on: right if the pursuer is on the evader's left, left
    /// otherwise (also when it is dead ahead or behind).
    Swerve {
        /// Magnitude of the turn (rad).
        angle: f64,
    },
}

/// Parameters of the smart evader of Case 3 (section 5.3): "the evader can change
/// its heading direction twice ... when they see the pursuers getting close".
///
/// At the start of a step the evader turns if (a) it has turned fewer than
/// `max_turns` times, (b) at least `cooldown` seconds have passed since its last turn
/// (or it has not turned yet), and (c) the nearest pursuer is within
/// `trigger_distance`. Otherwise it keeps its heading. The distances it reacts to are
/// the true ones. Every quantity is rotation- and translation-invariant, so a rotated
/// scenario gives a rotated chase.
///
/// In a scenario file every field is optional and defaults to
/// [`SmartEvaderParams::case3`]: `behaviour = { kind = "smart" }` is Case 3's evader.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SmartEvaderParams {
    /// Distance (same unit as positions) at which a pursuer triggers a turn; `> 0`.
    pub trigger_distance: f64,
    /// Maximum number of turns per episode (the paper: twice).
    pub max_turns: usize,
    /// Minimum time (s) between two turns; `>= 0`.
    pub cooldown: f64,
    /// How it turns.
    pub turn: TurnRule,
}

impl SmartEvaderParams {
    /// The Case 3 defaults: trigger at 1000, twice, at least 20 s apart, swerving by
    /// `pi / 3` away from the nearest pursuer.
    ///
    /// The paper gives no numbers ("E_0 can change its heading direction twice").
    /// These are chosen so that both turns happen during the 200 s chase of
    /// [`Scenario::case3`](crate::Scenario::case3): with pure-pursuit pursuers at
    /// `Delta v = 30 %` (actuation) the evader turns at t = 34 s, when P0 closes to
    /// within 1000, and again at t = 54 s, the first step after the cooldown, with a
    /// pursuer still within 1000; an Apollonius-like intercept gives the same turn
    /// times, and `Delta v = 0` gives t = 27 / 47 s (pure pursuit) and 28 / 48 s
    /// (intercept). Both turns also happened in every one of 200 runs with start
    /// noise of +-100 per axis and +-0.1 rad, `Delta v` from 0 to 0.4 and both laws.
    /// A swerve of `pi / 3` keeps the evader inside the chase (fleeing straight
    /// away, or swerving by `pi / 2` or more, often outruns the slower pursuers after
    /// the first turn, so the second never triggers). See the crate's tests and
    /// `examples/smart_evader.rs`.
    pub fn case3() -> Self {
        Self {
            trigger_distance: 1000.0,
            max_turns: 2,
            cooldown: 20.0,
            turn: TurnRule::Swerve { angle: FRAC_PI_3 },
        }
    }

    /// Checks the parameters; errors name the field under `prefix`.
    pub fn validate(&self, prefix: &str) -> Result<(), Error> {
        positive(&format!("{prefix}.trigger_distance"), self.trigger_distance)?;
        non_negative(&format!("{prefix}.cooldown"), self.cooldown)?;
        if let TurnRule::Swerve { angle } = self.turn {
            positive(&format!("{prefix}.turn.angle"), angle)?;
        }
        Ok(())
    }
}

impl Default for SmartEvaderParams {
    fn default() -> Self {
        Self::case3()
    }
}

/// The reactive evader of Case 3; see [`SmartEvaderParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct SmartEvader {
    params: SmartEvaderParams,
    turn_times: Vec<f64>,
}

impl SmartEvader {
    /// A smart evader with checked parameters.
    pub fn new(params: SmartEvaderParams) -> Result<Self, Error> {
        params.validate("params")?;
        Ok(Self {
            params,
            turn_times: Vec::with_capacity(params.max_turns.min(64)),
        })
    }

    /// Its parameters.
    pub fn params(&self) -> &SmartEvaderParams {
        &self.params
    }

    /// Start times (s) of the steps at which it turned in the current episode.
    pub fn turn_times(&self) -> &[f64] {
        &self.turn_times
    }
}

impl EvaderBehaviour for SmartEvader {
    fn reset(&mut self, _initial: &Observation, _rng: &mut dyn RngCore) {
        self.turn_times.clear();
    }

    fn heading(&mut self, observation: &Observation) -> f64 {
        let current = observation.evader.heading;
        if self.turn_times.len() >= self.params.max_turns {
            return current;
        }
        if let Some(&last) = self.turn_times.last() {
            // Same tolerance as scripted times: k * dt rounding must not skip a step.
            if observation.time - last < self.params.cooldown - 1e-9 * observation.dt {
                return current;
            }
        }
        let Some(nearest) = observation
            .pursuers
            .iter()
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
        else {
            return current;
        };
        if nearest.distance > self.params.trigger_distance {
            return current;
        }
        self.turn_times.push(observation.time);
        let away = observation.evader.position - nearest.position;
        match self.params.turn {
            TurnRule::Flee => libm::atan2(away.y, away.x),
            TurnRule::Swerve { angle } => {
                let (s, c) = libm::sincos(current);
                // z of heading x (pursuer - evader): > 0 means the pursuer is on the left.
                let side = c * (-away.y) - s * (-away.x);
                if side > 0.0 {
                    current - angle
                } else {
                    current + angle
                }
            }
        }
    }
}

/// Serde description of the built-in behaviours, for scenario files.
///
/// In TOML: `behaviour = { kind = "straight" }`, `{ kind = "goal_seeking" }`,
/// `{ kind = "controlled" }`,
/// `{ kind = "scripted", changes = [{ time = 50.0, heading = 1.2 }] }` or
/// `{ kind = "smart", trigger_distance = 1000.0, max_turns = 2, cooldown = 20.0,
/// turn = { kind = "swerve", angle = 1.5708 } }`; `{ kind = "random" }` draws one of
/// them per episode ([`RandomEvaderParams`] lists its optional keys).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(from = "BehaviourRepr", into = "BehaviourRepr")]
pub enum BehaviourSpec {
    /// [`StraightLine`] (Cases 1 and 2).
    #[default]
    Straight,
    /// [`Scripted`] heading changes.
    Scripted {
        /// The changes, in increasing time order.
        changes: Vec<HeadingChange>,
    },
    /// [`SmartEvader`] (Case 3).
    Smart(SmartEvaderParams),
    /// [`GoalSeeking`]: heads for the scenario's goal (the duel's scripted evader;
    /// the scenario must have a goal).
    GoalSeeking,
    /// No behaviour: the evader is an agent, and its heading is the last action of
    /// every step ([`Environment::num_actions`](crate::Environment::num_actions)
    /// counts it).
    Controlled,
    /// [`RandomEvader`]: a straight line, scripted turns or a smart evader, drawn
    /// per episode from the reset seed.
    Random(RandomEvaderParams),
}

// Serde's internally tagged enums ignore unknown keys on *unit* variants even with
// `deny_unknown_fields`; these mirrors use empty struct variants so that
// `{ kind = "straight", wobble = 1 }` is rejected like any other unknown key.
#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum TurnRuleRepr {
    Flee {},
    Swerve { angle: f64 },
}

impl From<TurnRuleRepr> for TurnRule {
    fn from(r: TurnRuleRepr) -> Self {
        match r {
            TurnRuleRepr::Flee {} => Self::Flee,
            TurnRuleRepr::Swerve { angle } => Self::Swerve { angle },
        }
    }
}

impl From<TurnRule> for TurnRuleRepr {
    fn from(r: TurnRule) -> Self {
        match r {
            TurnRule::Flee => Self::Flee {},
            TurnRule::Swerve { angle } => Self::Swerve { angle },
        }
    }
}

#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum BehaviourRepr {
    Straight {},
    Scripted { changes: Vec<HeadingChange> },
    Smart(SmartEvaderParams),
    GoalSeeking {},
    Controlled {},
    Random(RandomEvaderParams),
}

impl From<BehaviourRepr> for BehaviourSpec {
    fn from(r: BehaviourRepr) -> Self {
        match r {
            BehaviourRepr::Straight {} => Self::Straight,
            BehaviourRepr::Scripted { changes } => Self::Scripted { changes },
            BehaviourRepr::Smart(p) => Self::Smart(p),
            BehaviourRepr::GoalSeeking {} => Self::GoalSeeking,
            BehaviourRepr::Controlled {} => Self::Controlled,
            BehaviourRepr::Random(p) => Self::Random(p),
        }
    }
}

impl From<BehaviourSpec> for BehaviourRepr {
    fn from(r: BehaviourSpec) -> Self {
        match r {
            BehaviourSpec::Straight => Self::Straight {},
            BehaviourSpec::Scripted { changes } => Self::Scripted { changes },
            BehaviourSpec::Smart(p) => Self::Smart(p),
            BehaviourSpec::GoalSeeking => Self::GoalSeeking {},
            BehaviourSpec::Controlled => Self::Controlled {},
            BehaviourSpec::Random(p) => Self::Random(p),
        }
    }
}

impl BehaviourSpec {
    /// Checks the spec; errors name the field under `prefix`
    /// (e.g. `evader.behaviour.changes[1].time`).
    pub fn validate(&self, prefix: &str) -> Result<(), Error> {
        match self {
            Self::Straight | Self::GoalSeeking | Self::Controlled => Ok(()),
            Self::Scripted { changes } => validate_changes(&format!("{prefix}.changes"), changes),
            Self::Smart(params) => params.validate(prefix),
            Self::Random(params) => params.validate(prefix),
        }
    }

    /// Builds the behaviour; [`BehaviourSpec::Controlled`] has none
    /// ([`Error::ControlledEvader`]).
    ///
    /// # Errors
    /// As [`BehaviourSpec::validate`], naming the field under `behaviour`.
    pub fn build(&self) -> Result<Box<dyn EvaderBehaviour>, Error> {
        self.validate("behaviour")?;
        self.build_checked().ok_or(Error::ControlledEvader)
    }

    /// Builds a behaviour whose spec has been validated (as part of a
    /// [`Scenario::check`](crate::Scenario::check)); `None` for
    /// [`BehaviourSpec::Controlled`], whose heading is an action.
    pub(crate) fn build_checked(&self) -> Option<Box<dyn EvaderBehaviour>> {
        Some(match self {
            Self::Straight => Box::new(StraightLine),
            Self::GoalSeeking => Box::new(GoalSeeking),
            Self::Controlled => return None,
            Self::Scripted { changes } => Box::new(Scripted {
                changes: changes.clone(),
                next: 0,
            }),
            Self::Smart(params) => Box::new(SmartEvader {
                params: *params,
                turn_times: Vec::with_capacity(params.max_turns.min(64)),
            }),
            Self::Random(params) => Box::new(RandomEvader::new_unchecked(*params)),
        })
    }
}

/// A sentence for people: `straight line`, `2 scripted heading changes (t = 5 s:
/// 0.5 rad, ...)`, `smart: turns when a pursuer is within 1000, at most 2 times, at
/// least 20 s apart, swerving by 1.047 rad (60 deg) away from the nearest pursuer`.
impl fmt::Display for BehaviourSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Straight => f.write_str("straight line"),
            Self::Scripted { changes } => {
                write!(f, "{} scripted heading change", changes.len())?;
                if changes.len() != 1 {
                    f.write_str("s")?;
                }
                for (i, c) in changes.iter().enumerate() {
                    let lead = if i == 0 { " (" } else { ", " };
                    write!(f, "{lead}t = {} s: {} rad", c.time, c.heading)?;
                }
                if changes.is_empty() {
                    Ok(())
                } else {
                    f.write_str(")")
                }
            }
            Self::Smart(p) => write!(f, "smart: {p}"),
            Self::GoalSeeking => f.write_str("goal seeking: heads straight for the goal"),
            Self::Controlled => {
                f.write_str("controlled: its heading is the last action of each step")
            }
            Self::Random(p) => write!(f, "random: {p}"),
        }
    }
}

impl fmt::Display for SmartEvaderParams {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let times = if self.max_turns == 1 { "time" } else { "times" };
        write!(
            f,
            "turns when a pursuer is within {}, at most {} {times}, at least {} s apart, ",
            self.trigger_distance, self.max_turns, self.cooldown
        )?;
        match self.turn {
            TurnRule::Flee => f.write_str("fleeing straight away from the nearest pursuer"),
            TurnRule::Swerve { angle } => write!(
                f,
                "swerving by {angle:.3} rad ({:.0} deg) away from the nearest pursuer",
                angle.to_degrees()
            ),
        }
    }
}

#[cfg(test)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::game::{AgentState, PursuerObservation};
    use nalgebra::Point2;

    fn obs(time: f64, evader: (f64, f64, f64), pursuers: &[(f64, f64)]) -> Observation {
        let e = Point2::new(evader.0, evader.1);
        Observation {
            step: time as usize,
            time,
            dt: 1.0,
            evader: AgentState {
                position: e,
                heading: evader.2,
                speed: 50.0,
            },
            pursuers: pursuers
                .iter()
                .map(|&(x, y)| {
                    let p = Point2::new(x, y);
                    PursuerObservation {
                        position: p,
                        heading: 0.0,
                        true_speed: 45.0,
                        believed_speed: 45.0,
                        believed_evader_speed: 50.0,
                        distance: (p - e).norm(),
                    }
                })
                .collect(),
            goal: None,
            evader_controlled: false,
            goal_reached: false,
        }
    }

    #[test]
    fn scripted_changes_apply_from_their_time() {
        let mut s = Scripted::new(vec![
            HeadingChange {
                time: 2.0,
                heading: 1.0,
            },
            HeadingChange {
                time: 2.5,
                heading: 2.0,
            },
            HeadingChange {
                time: 4.0,
                heading: -1.0,
            },
        ])
        .unwrap();
        let got: Vec<f64> = (0..6)
            .map(|k| s.heading(&obs(k as f64, (0.0, 0.0, 0.5), &[])))
            .collect();
        // t = 2: only the 2.0 change is due; t = 3: the 2.5 one; t = 4: the last one.
        // The behaviour returns the observation's heading otherwise (0.5 here).
        assert_eq!(got, vec![0.5, 0.5, 1.0, 2.0, -1.0, 0.5]);
        assert!(matches!(
            Scripted::new(vec![
                HeadingChange { time: 2.0, heading: 1.0 },
                HeadingChange { time: 2.0, heading: 1.0 },
            ]),
            Err(Error::NotIncreasing { field, .. }) if field == "changes[1].time"
        ));
    }

    #[test]
    fn smart_evader_swerves_away_at_most_max_turns_with_cooldown() {
        let params = SmartEvaderParams {
            trigger_distance: 100.0,
            max_turns: 2,
            cooldown: 3.0,
            turn: TurnRule::Swerve { angle: 0.5 },
        };
        let mut e = SmartEvader::new(params).unwrap();
        // Far: keep heading.
        assert_eq!(e.heading(&obs(0.0, (0.0, 0.0, 0.0), &[(500.0, 0.0)])), 0.0);
        // Pursuer ahead-left (y > 0): turn right.
        assert_eq!(
            e.heading(&obs(1.0, (0.0, 0.0, 0.0), &[(50.0, 10.0), (300.0, 0.0)])),
            -0.5
        );
        // Within cooldown: keep.
        assert_eq!(
            e.heading(&obs(3.0, (0.0, 0.0, -0.5), &[(50.0, -10.0)])),
            -0.5
        );
        // Cooldown over, pursuer on the right of heading 0.2: turn left.
        assert_eq!(e.heading(&obs(4.0, (0.0, 0.0, 0.2), &[(50.0, -30.0)])), 0.7);
        assert_eq!(e.turn_times(), &[1.0, 4.0]);
        // Out of turns.
        assert_eq!(e.heading(&obs(10.0, (0.0, 0.0, 0.7), &[(1.0, 1.0)])), 0.7);
    }

    #[test]
    fn smart_evader_flee_points_away_from_the_nearest() {
        let params = SmartEvaderParams {
            trigger_distance: 100.0,
            max_turns: 1,
            cooldown: 0.0,
            turn: TurnRule::Flee,
        };
        let mut e = SmartEvader::new(params).unwrap();
        let h = e.heading(&obs(0.0, (10.0, 10.0, 0.0), &[(200.0, 0.0), (10.0, -40.0)]));
        assert!((h - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn specs_validate_and_build() {
        let bad = BehaviourSpec::Smart(SmartEvaderParams {
            trigger_distance: f64::NAN,
            ..SmartEvaderParams::case3()
        });
        assert!(matches!(
            bad.validate("evader.behaviour"),
            Err(Error::NotFinite { field, .. }) if field == "evader.behaviour.trigger_distance"
        ));
        assert!(bad.build().is_err());
        let swerve0 = BehaviourSpec::Smart(SmartEvaderParams {
            turn: TurnRule::Swerve { angle: 0.0 },
            ..SmartEvaderParams::case3()
        });
        assert!(matches!(
            swerve0.validate("b"),
            Err(Error::NotPositive { field, .. }) if field == "b.turn.angle"
        ));
        let mut straight = BehaviourSpec::Straight.build().unwrap();
        assert_eq!(
            straight.heading(&obs(0.0, (0.0, 0.0, 1.25), &[(1.0, 0.0)])),
            1.25
        );
    }

    #[test]
    fn behaviours_read_as_sentences() {
        assert_eq!(BehaviourSpec::Straight.to_string(), "straight line");
        let scripted = BehaviourSpec::Scripted {
            changes: vec![
                HeadingChange {
                    time: 5.0,
                    heading: 0.5,
                },
                HeadingChange {
                    time: 7.5,
                    heading: -1.0,
                },
            ],
        };
        assert_eq!(
            scripted.to_string(),
            "2 scripted heading changes (t = 5 s: 0.5 rad, t = 7.5 s: -1 rad)"
        );
        assert_eq!(
            BehaviourSpec::Smart(SmartEvaderParams::case3()).to_string(),
            "smart: turns when a pursuer is within 1000, at most 2 times, at least 20 s \
             apart, swerving by 1.047 rad (60 deg) away from the nearest pursuer"
        );
        let flee = SmartEvaderParams {
            max_turns: 1,
            turn: TurnRule::Flee,
            ..SmartEvaderParams::case3()
        };
        assert!(
            flee.to_string()
                .ends_with("at most 1 time, at least 20 s apart, fleeing straight away from the nearest pursuer"),
            "{flee}"
        );
    }
}
