//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong when building, loading or stepping a pursuit game.
///
/// Every variant names the offending field (as a path such as `pursuers[1].speed`)
/// or the offending agent, and the value, so a message can be shown to a user as is:
/// `pursuers[1].speed = -3: must be positive`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A number that must be finite is NaN or infinite.
    #[error("{field} = {value}: must be finite")]
    NotFinite {
        /// Path of the field, e.g. `pursuers[0].position.x`.
        field: String,
        /// The value that was given.
        value: f64,
    },
    /// A number that must be strictly positive is zero, negative or NaN.
    #[error("{field} = {value}: must be positive")]
    NotPositive {
        /// Path of the field, e.g. `pursuers[1].speed`.
        field: String,
        /// The value that was given (or derived, for speeds after model error).
        value: f64,
    },
    /// A number that must be zero or positive is negative or NaN.
    #[error("{field} = {value}: must be >= 0")]
    Negative {
        /// Path of the field.
        field: String,
        /// The value that was given.
        value: f64,
    },
    /// A number lies outside its allowed interval.
    #[error("{field} = {value}: must lie in {range}")]
    OutOfRange {
        /// Path of the field, e.g. `delta_v.fraction`.
        field: String,
        /// The value that was given.
        value: f64,
        /// The allowed interval, e.g. `[0, 1)`.
        range: &'static str,
    },
    /// The horizon is shorter than one time step.
    #[error("horizon = {horizon} is shorter than dt = {dt}: need horizon >= dt")]
    HorizonShorterThanStep {
        /// The horizon that was given (s).
        horizon: f64,
        /// The time step that was given (s).
        dt: f64,
    },
    /// An episode would last more than the limit of steps (`horizon / dt`), see
    /// `MAX_EPISODE_STEPS`.
    #[error(
        "horizon = {horizon} s at dt = {dt} s is {steps:.1e} steps per episode (horizon / dt); \
         the limit is {limit_steps:.0e}",
        limit_steps = *limit as f64
    )]
    TooManySteps {
        /// The horizon that was given (s).
        horizon: f64,
        /// The time step that was given (s).
        dt: f64,
        /// `horizon / dt`.
        steps: f64,
        /// The limit, `MAX_EPISODE_STEPS`.
        limit: usize,
    },
    /// The scenario has no pursuer.
    #[error("pursuers = []: a scenario needs at least one pursuer")]
    NoPursuers,
    /// A list of scripted times is not strictly increasing.
    #[error("{field} = {value}: must be greater than the previous time {previous}")]
    NotIncreasing {
        /// Path of the field, e.g. `evader.behaviour.changes[2].time`.
        field: String,
        /// The value that was given.
        value: f64,
        /// The previous entry's value.
        previous: f64,
    },
    /// A pursuer starts within the capture distance of the evader.
    #[error(
        "pursuer {pursuer} starts {distance} from the evader, within capture_distance = \
         {capture_distance}"
    )]
    CapturedAtStart {
        /// Index of the pursuer.
        pursuer: usize,
        /// Its starting distance to the evader.
        distance: f64,
        /// The scenario's capture distance.
        capture_distance: f64,
    },
    /// The evader starts inside its goal.
    #[error("the evader starts {distance} from the goal, within goal.radius = {radius}")]
    StartsAtGoal {
        /// Its starting distance to the goal's centre.
        distance: f64,
        /// The goal's radius.
        radius: f64,
    },
    /// A goal-seeking evader in a scenario without a goal.
    #[error("evader.behaviour = goal_seeking needs a goal: set goal = {{ position = [x, y] }}")]
    NoGoal,
    /// `BehaviourSpec::Controlled` has no behaviour to build: its heading is an action.
    #[error(
        "evader.behaviour = controlled: the evader's heading is the last action of each \
         step, there is no behaviour to build"
    )]
    ControlledEvader,
    /// `Scenario::preset` was given a name it does not know.
    #[error("preset = {name:?} is unknown (known presets: {known})")]
    UnknownPreset {
        /// The name that was asked for.
        name: String,
        /// The known names, comma separated.
        known: String,
    },
    /// A scenario file is not valid TOML or does not match the scenario schema
    /// (unknown keys included; the message names the key).
    #[error("scenario TOML")]
    TomlParse(#[from] toml::de::Error),
    /// A scenario could not be written as TOML.
    #[error("scenario TOML")]
    TomlWrite(#[from] toml::ser::Error),
    /// Reading or writing a scenario file failed.
    #[error("{path}")]
    Io {
        /// The file (or, for the temporary file of an atomic write, its directory).
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// `step` was given a number of actions other than the number of controlled
    /// agents (the pursuers, then the evader when it is controlled).
    #[error(
        "expected {expected} actions (one heading per pursuer, then the evader's when it \
         is controlled), got {got}"
    )]
    ActionCount {
        /// Number of pursuers.
        expected: usize,
        /// Length of the action slice.
        got: usize,
    },
    /// A commanded heading is NaN or infinite.
    #[error("action for pursuer {pursuer} = {value}: a heading must be finite")]
    NonFiniteAction {
        /// Index of the pursuer whose heading is not finite.
        pursuer: usize,
        /// The value that was given.
        value: f64,
    },
    /// The commanded heading of a controlled evader is NaN or infinite.
    #[error("action for the evader = {value}: a heading must be finite")]
    NonFiniteEvaderAction {
        /// The value that was given.
        value: f64,
    },
    /// The evader behaviour returned a NaN or infinite heading.
    #[error("evader behaviour returned heading = {value} at step {step}: must be finite")]
    NonFiniteEvaderHeading {
        /// Step index at which the heading was asked for.
        step: usize,
        /// The value that was returned.
        value: f64,
    },
    /// `step` was called after the episode ended (capture or horizon); call `reset`.
    #[error("step {step} (t = {time}): the episode has ended, call reset first")]
    EpisodeOver {
        /// Step index at which the episode ended.
        step: usize,
        /// Time at which it ended (s).
        time: f64,
    },
}

/// A [`ValidScenario`](crate::ValidScenario) converts to itself without a check;
/// this lets [`PursuitGame::new`](crate::PursuitGame::new) take either kind.
impl From<std::convert::Infallible> for Error {
    fn from(never: std::convert::Infallible) -> Self {
        match never {}
    }
}
