//! Parameters of the randomised evader: which behaviours it draws, how often and
//! from which ranges, with their check and their sentence for people.

use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::validate::{non_negative, positive};

/// At most this many scripted turns per episode: the draw layout is fixed by
/// [`RandomEvaderParams::turns`], so it is bounded.
pub const MAX_RANDOM_TURNS: usize = 64;

/// Parameters of [`RandomEvader`]: which behaviours it draws, how often, and from
/// which ranges.
///
/// Every reset draws one behaviour, with probabilities proportional to the weights
/// `straight`, `scripted` and `smart`:
/// - a straight line ([`StraightLine`](crate::StraightLine));
/// - `turns[0]..=turns[1]` scripted turns ([`Scripted`]) at times drawn uniformly in
///   `turn_window`, each to a heading drawn uniformly within `max_deviation` of the
///   start heading (the course);
/// - a smart evader ([`SmartEvader`]) that swerves away from the nearest pursuer,
///   `smart_turns` times at least `cooldown` apart, with a trigger distance and a
///   swerve angle drawn uniformly from `trigger_distance` and `swerve_angle`.
///
/// The defaults are the training and test distribution of the turning-evader study
/// (`skfacl turning`, `docs/learning.md`): the three kinds equally likely, 1-3 turns
/// between 15 s and 90 s (before the pursuers' passes of Case 2, at about 50-70 s,
/// and a little after them), headings within 1.2 rad of the course, smart swerves of
/// 0.5-1.5 rad triggered at 700-1300 (Case 3's evader, 1000 and pi / 3, lies inside).
///
/// [`RandomEvader`]: crate::RandomEvader
/// [`Scripted`]: crate::Scripted
/// [`SmartEvader`]: crate::SmartEvader
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RandomEvaderParams {
    /// Weight of the straight line; `>= 0`.
    pub straight: f64,
    /// Weight of scripted turns; `>= 0`.
    pub scripted: f64,
    /// Weight of the smart evader; `>= 0`. The three weights must not all be 0.
    pub smart: f64,
    /// Fewest and most scripted turns, `1 <= turns[0] <= turns[1] <= 64`.
    pub turns: [usize; 2],
    /// Earliest and latest time (s) of a scripted turn, `0 <= turn_window[0] <=
    /// turn_window[1]`.
    pub turn_window: [f64; 2],
    /// Largest difference (rad) between a scripted turn's new heading and the start
    /// heading; `>= 0`.
    pub max_deviation: f64,
    /// Range of the smart evader's trigger distance, `0 < low <= high`.
    pub trigger_distance: [f64; 2],
    /// Range of the smart evader's swerve angle (rad), `0 < low <= high`.
    pub swerve_angle: [f64; 2],
    /// Turns of the smart evader per episode.
    pub smart_turns: usize,
    /// Minimum time (s) between two turns of the smart evader; `>= 0`.
    pub cooldown: f64,
}

impl Default for RandomEvaderParams {
    fn default() -> Self {
        Self {
            straight: 1.0,
            scripted: 1.0,
            smart: 1.0,
            turns: [1, 3],
            turn_window: [15.0, 90.0],
            max_deviation: 1.2,
            trigger_distance: [700.0, 1300.0],
            swerve_angle: [0.5, 1.5],
            smart_turns: 2,
            cooldown: 20.0,
        }
    }
}

fn ordered(field: &str, range: [f64; 2]) -> Result<(), Error> {
    if range[1] < range[0] {
        return Err(Error::NotIncreasing {
            field: format!("{field}[1]"),
            value: range[1],
            previous: range[0],
        });
    }
    Ok(())
}

impl RandomEvaderParams {
    /// Checks the parameters; errors name the field under `prefix`
    /// (e.g. `evader.behaviour.turn_window[1]`).
    pub fn validate(&self, prefix: &str) -> Result<(), Error> {
        for (name, weight) in [
            ("straight", self.straight),
            ("scripted", self.scripted),
            ("smart", self.smart),
        ] {
            non_negative(&format!("{prefix}.{name}"), weight)?;
        }
        if self.straight + self.scripted + self.smart <= 0.0 {
            return Err(Error::NotPositive {
                field: format!("{prefix}.straight + scripted + smart"),
                value: 0.0,
            });
        }
        let [fewest, most] = self.turns;
        if fewest == 0 {
            return Err(Error::NotPositive {
                field: format!("{prefix}.turns[0]"),
                value: 0.0,
            });
        }
        if most < fewest || most > MAX_RANDOM_TURNS {
            return Err(Error::OutOfRange {
                field: format!("{prefix}.turns[1]"),
                value: most as f64,
                range: "[turns[0], 64]",
            });
        }
        for (i, &t) in self.turn_window.iter().enumerate() {
            non_negative(&format!("{prefix}.turn_window[{i}]"), t)?;
        }
        ordered(&format!("{prefix}.turn_window"), self.turn_window)?;
        non_negative(&format!("{prefix}.max_deviation"), self.max_deviation)?;
        for (name, range) in [
            ("trigger_distance", self.trigger_distance),
            ("swerve_angle", self.swerve_angle),
        ] {
            for (i, &v) in range.iter().enumerate() {
                positive(&format!("{prefix}.{name}[{i}]"), v)?;
            }
            ordered(&format!("{prefix}.{name}"), range)?;
        }
        non_negative(&format!("{prefix}.cooldown"), self.cooldown)
    }
}

/// `per episode, one of: a straight line (weight 1), 1-3 scripted turns ...`.
impl std::fmt::Display for RandomEvaderParams {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [fewest, most] = self.turns;
        let [early, late] = self.turn_window;
        let [near, far] = self.trigger_distance;
        let [small, large] = self.swerve_angle;
        write!(
            f,
            "per episode, one of: a straight line (weight {}), {fewest}-{most} scripted turns \
             between {early} and {late} s to headings within {} rad of the course (weight {}), \
             a smart evader that swerves by {small}-{large} rad when a pursuer is within \
             {near}-{far}, at most {} times, at least {} s apart (weight {})",
            self.straight,
            self.max_deviation,
            self.scripted,
            self.smart_turns,
            self.cooldown,
            self.smart
        )
    }
}
