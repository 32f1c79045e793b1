//! [`BehaviourSpec`]: the serialised choice of a built-in evader behaviour, as
//! scenario files write it, with its check and its sentence for people.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::random_params::RandomEvaderParams;
use super::scripted::{HeadingChange, validate_changes};
use super::smart::SmartEvaderParams;
use crate::error::Error;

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
    /// [`StraightLine`](crate::StraightLine) (Cases 1 and 2).
    #[default]
    Straight,
    /// [`Scripted`](crate::Scripted) heading changes.
    Scripted {
        /// The changes, in increasing time order.
        changes: Vec<HeadingChange>,
    },
    /// [`SmartEvader`](crate::SmartEvader) (Case 3).
    Smart(SmartEvaderParams),
    /// [`GoalSeeking`](crate::GoalSeeking): heads for the scenario's goal (the duel's
    /// scripted evader; the scenario must have a goal).
    GoalSeeking,
    /// No behaviour: the evader is an agent, and its heading is the last action of
    /// every step ([`Environment::num_actions`](crate::Environment::num_actions)
    /// counts it).
    Controlled,
    /// [`RandomEvader`](crate::RandomEvader): a straight line, scripted turns or a
    /// smart evader, drawn per episode from the reset seed.
    Random(RandomEvaderParams),
}

// Unit variants as empty struct variants, as for the turn rule (see there): unknown
// keys of `{ kind = "straight" }` are rejected.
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
#[cfg(test)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests {
    use super::super::smart::TurnRule;
    use super::*;
    use crate::observation::test_observation as obs;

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
