//! Scripted heading changes: the evader turns to given headings at given times.

use rand::RngCore;
use serde::{Deserialize, Serialize};

use super::behaviour::EvaderBehaviour;
use crate::error::Error;
use crate::observation::Observation;
use crate::validate::{finite, non_negative};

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
        Ok(Self::new_unchecked(changes))
    }

    /// A script from changes that passed [`validate_changes`].
    pub(super) fn new_unchecked(changes: Vec<HeadingChange>) -> Self {
        Self { changes, next: 0 }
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

/// Checks a script: times finite, `>= 0` and strictly increasing, headings finite;
/// errors name the field under `prefix`.
pub(super) fn validate_changes(prefix: &str, changes: &[HeadingChange]) -> Result<(), Error> {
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
#[cfg(test)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::observation::test_observation as obs;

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
}
