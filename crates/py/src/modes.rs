//! What the agents' actions mean ([`ActionMode`]) and how the evader is played
//! ([`EvaderMode`]): the value types shared by the environment and the options, in a
//! leaf module that imports none of its siblings but the error.

use crate::error::Error;
use sk_facl::EvaderRewardParams;
use skfacl_pursuit_game::wrap_angle;
use std::f64::consts::PI;

/// How the evader is played.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EvaderMode {
    /// By the scenario's behaviour (the duel's goal-seeking evader). A scenario whose
    /// evader is controlled is played by the evader's guide instead: goal seeking
    /// (straight on without a goal).
    Scripted,
    /// As agent `evader_0`, after the pursuers: one more observation vector
    /// ([`evader_observation_fields`](crate::evader_observation_fields)), action
    /// and reward. The scenario must give the evader a goal.
    Agent {
        /// What its action means, on its goal-seeking guide.
        action: ActionMode,
        /// Its reward (the two-sided game's, [`EvaderReward`](sk_facl::EvaderReward)).
        reward: EvaderRewardParams,
    },
}

/// What a normalised action `a` in `[-1, 1]` commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActionMode {
    /// A correction to the guide law's heading: the pursuer flies
    /// `wrap(guide_heading + a * max_correction)` (SK-FACL's action; `a = 0` is the
    /// guide law alone, knowledge control).
    Correction {
        /// Correction at `|a| = 1` (rad), in `(0, pi]`.
        max_correction: f64,
    },
    /// An absolute heading: the pursuer flies `a * pi`.
    Heading,
}

impl ActionMode {
    /// The mode named `correction` or `heading`.
    ///
    /// # Errors
    /// [`Error::Option`] naming `action` or `max_correction`.
    pub fn parse(name: &str, max_correction: Option<f64>) -> Result<Self, Error> {
        Self::parse_named(name, max_correction, ("action", "max_correction"))
    }

    /// As [`ActionMode::parse`], with errors naming `options` (the option of the
    /// name, the option of the maximum correction).
    ///
    /// # Errors
    /// [`Error::Option`] naming one of `options`.
    pub fn parse_named(
        name: &str,
        max_correction: Option<f64>,
        options: (&str, &str),
    ) -> Result<Self, Error> {
        let (action, max) = options;
        match name {
            "correction" => {
                let max_correction = max_correction.unwrap_or(PI);
                if max_correction > 0.0 && max_correction <= PI {
                    Ok(ActionMode::Correction { max_correction })
                } else {
                    Err(Error::option(
                        max,
                        format!("{max_correction} is not in (0, pi]"),
                    ))
                }
            }
            "heading" if max_correction.is_some() => Err(Error::option(
                max,
                format!("only {action}=\"correction\" has a maximum correction"),
            )),
            "heading" => Ok(ActionMode::Heading),
            other => Err(Error::option(
                action,
                format!("unknown action meaning {other:?}; use \"correction\" or \"heading\""),
            )),
        }
    }

    /// The mode's name: `correction` or `heading`.
    pub fn name(self) -> &'static str {
        match self {
            ActionMode::Correction { .. } => "correction",
            ActionMode::Heading => "heading",
        }
    }

    /// The heading commanded by the normalised action `a` (clipped to `[-1, 1]`)
    /// at guide heading `guide`.
    #[inline]
    pub fn heading(self, a: f64, guide: f64) -> f64 {
        let a = a.clamp(-1.0, 1.0);
        match self {
            ActionMode::Correction { max_correction } => wrap_angle(guide + a * max_correction),
            ActionMode::Heading => a * PI,
        }
    }

    /// The normalised action that commands `heading` at guide heading `guide` (the
    /// inverse of [`ActionMode::heading`] up to rounding; a correction beyond
    /// `max_correction` is clipped).
    #[inline]
    pub fn action(self, heading: f64, guide: f64) -> f64 {
        match self {
            ActionMode::Correction { max_correction } => {
                (wrap_angle(heading - guide) / max_correction).clamp(-1.0, 1.0)
            }
            ActionMode::Heading => (wrap_angle(heading) / PI).clamp(-1.0, 1.0),
        }
    }
}

#[cfg(test)]
// The clipped ends are compared exactly: a clipped action is exactly -1 or 1.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn action_and_heading_are_inverse() {
        let modes = [
            ActionMode::Heading,
            ActionMode::Correction { max_correction: PI },
            ActionMode::Correction {
                max_correction: 0.25,
            },
        ];
        for mode in modes {
            for k in -20..=20 {
                let a = f64::from(k) / 20.0;
                let guide = 0.3 * f64::from(k);
                let heading = mode.heading(a, guide);
                let back = mode.action(heading, guide);
                assert!(
                    (back - a).abs() < 1e-12 || (a.abs() == 1.0 && back.abs() == 1.0),
                    "{mode:?} {a} -> {heading} -> {back}"
                );
            }
        }
        assert!(matches!(
            ActionMode::parse("correction", Some(4.0)),
            Err(Error::Option { option, .. }) if option == "max_correction"
        ));
        assert!(matches!(
            ActionMode::parse("heading", Some(1.0)),
            Err(Error::Option { option, .. }) if option == "max_correction"
        ));
        assert!(matches!(
            ActionMode::parse("turn", None),
            Err(Error::Option { option, .. }) if option == "action"
        ));
    }
}
