//! The crate's error type.

use std::fmt;
use std::path::PathBuf;

/// Which learned quantity became non-finite (see [`Error::Diverged`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Quantity {
    /// The TD error `delta` of eq. (4).
    TdError,
    /// An actor consequent `w_l` (eq. 12, first line).
    ActorConsequent,
    /// A critic consequent `theta_l` (eq. 12, second line).
    CriticConsequent,
    /// The greedy or explored action (eqs. 5 and 8).
    Action,
    /// An actor eligibility trace of [`Traces`](crate::Traces).
    ActorTrace,
    /// A critic eligibility trace of [`Traces`](crate::Traces).
    CriticTrace,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Quantity::TdError => "TD error",
            Quantity::ActorConsequent => "actor consequent",
            Quantity::CriticConsequent => "critic consequent",
            Quantity::Action => "action",
            Quantity::ActorTrace => "actor trace",
            Quantity::CriticTrace => "critic trace",
        })
    }
}

/// Formats an optional rule index for [`Error::Diverged`].
fn at_rule(index: &Option<usize>) -> String {
    match index {
        Some(rule) => format!(" of rule {rule}"),
        None => String::new(),
    }
}

/// Everything that can go wrong when configuring, running, saving or loading a
/// fuzzy actor–critic learner.
///
/// Every variant names the offending field and value, so a message can be shown to a
/// user as is.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A hyperparameter is outside its admissible range (or NaN / infinite).
    #[error("{field} = {value} is invalid: expected {expected}")]
    InvalidParam {
        /// Field name in [`FaclParams`](crate::FaclParams).
        field: &'static str,
        /// Value that was given.
        value: f64,
        /// The admissible range, in words.
        expected: &'static str,
    },
    /// Strict mode: the actor learns faster than the critic (paper section 2.2 asks
    /// for `beta_L < alpha_L`; equality is accepted, see
    /// [`FaclParams::strict`](crate::FaclParams::strict)).
    #[error(
        "actor_rate = {actor_rate} exceeds critic_rate = {critic_rate} \
         (strict mode requires beta_L <= alpha_L)"
    )]
    ActorFasterThanCritic {
        /// `beta_L` that was given.
        actor_rate: f64,
        /// `alpha_L` that was given.
        critic_rate: f64,
    },
    /// A learned quantity would have become NaN or infinite. The update that would
    /// have produced it was not applied: the parameters are as before the call.
    #[error(
        "learning diverged: the {quantity}{} would become {value}; \
         the update was not applied",
        at_rule(index)
    )]
    Diverged {
        /// What became non-finite.
        quantity: Quantity,
        /// Rule index for a consequent or a trace; `None` for the TD error or the
        /// action.
        index: Option<usize>,
        /// The non-finite value.
        value: f64,
    },
    /// The reward of a transition is NaN or infinite.
    #[error("reward = {value} is not finite")]
    InvalidReward {
        /// The reward that was passed.
        value: f64,
    },
    /// A component of a transition's action is NaN or infinite.
    #[error("action.{field} = {value} is not finite")]
    InvalidAction {
        /// `"greedy"` or `"explored"`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A state could not be fuzzified (wrong length, NaN component, ...).
    #[error("{which} could not be fuzzified")]
    State {
        /// `"state"` or `"next_state"`.
        which: &'static str,
        /// What the fuzzy inference system reported.
        #[source]
        source: skfacl_fuzzy::Error,
    },
    /// A consequent vector has the wrong length for the rule grid.
    #[error("{what} has {got} consequents, the rule grid has {expected} rules")]
    ConsequentLength {
        /// `"actor"` or `"critic"`.
        what: &'static str,
        /// Number of rules.
        expected: usize,
        /// Length that was given.
        got: usize,
    },
    /// A consequent given to the learner is NaN or infinite.
    #[error("{what} consequent {index} = {value} is not finite")]
    NonFiniteConsequent {
        /// `"actor"` or `"critic"`.
        what: &'static str,
        /// Rule index.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// An error of the fuzzy layer.
    #[error(transparent)]
    Fuzzy(#[from] skfacl_fuzzy::Error),
    /// Reading or writing a policy file failed.
    #[error("policy file {}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A policy file is not valid JSON of the expected shape (this includes a rule
    /// grid or parameters that fail validation).
    #[error("policy file {}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A policy file's `format` tag is not [`POLICY_FORMAT`](crate::POLICY_FORMAT).
    #[error("policy file {}: format = {found:?}, expected {expected:?}", path.display())]
    PolicyFormat {
        /// The file.
        path: PathBuf,
        /// Tag found in the file.
        found: String,
        /// Tag this version writes.
        expected: &'static str,
    },
    /// A policy file's `version` is not one this crate reads.
    #[error("policy file {}: version = {found}, this build reads version {supported}", path.display())]
    PolicyVersion {
        /// The file.
        path: PathBuf,
        /// Version found in the file.
        found: u32,
        /// The version this crate reads and writes.
        supported: u32,
    },
    /// The rule grid stored in a policy file differs from the expected one.
    #[error(
        "policy file {}: rule grid differs from the expected one at {field}: \
         expected {expected}, found {found}",
        path.display()
    )]
    GridMismatch {
        /// The file.
        path: PathBuf,
        /// Where it differs, e.g. `inputs[1].peaks`.
        field: String,
        /// The expected value, formatted.
        expected: String,
        /// The stored value, formatted.
        found: String,
    },
}

impl Error {
    /// The fuzzy inference system's error inside, if any ([`Error::State`] or
    /// [`Error::Fuzzy`]): where a user's system's own error
    /// ([`skfacl_fuzzy::Error::custom`]) is found.
    #[must_use]
    pub fn fuzzy(&self) -> Option<&skfacl_fuzzy::Error> {
        match self {
            Error::State { source, .. } | Error::Fuzzy(source) => Some(source),
            _ => None,
        }
    }
}
