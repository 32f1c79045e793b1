//! The crate's error type, and the wrappers of the learners' and environments'
//! errors ([`LearnerError`], [`EnvironmentError`]).
//!
//! Convention (workspace-wide): a variant that wraps a cause returns it from
//! `source()` and does not repeat it in its own message; a pure wrapper is
//! `#[error(transparent)]`. A reporter walks the `source()` chain (the command line
//! joins the messages with `": "`), so each cause is printed once.

type BoxError = Box<dyn std::error::Error + Send + Sync>;

/// `error` as an `E`, if it is one (the typed accessors' one downcast).
fn typed<'a, E: std::error::Error + 'static>(
    error: &'a (dyn std::error::Error + 'static),
) -> Option<&'a E> {
    error.downcast_ref::<E>()
}

/// Everything that can go wrong when composing, training or evaluating.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The guide law rejected an engagement.
    #[error("guide law, agent {agent}")]
    Guide {
        /// Agent whose engagement failed (in the pursuit game, agent `i` is pursuer
        /// `i`).
        agent: usize,
        /// The guide's error.
        #[source]
        source: skfacl_apollonius::Error,
    },
    /// The environment rejected a reset or a step.
    #[error("environment")]
    Environment(#[source] EnvironmentError),
    /// A learner failed (for example, it diverged).
    #[error("learner of agent {agent}")]
    Learner {
        /// Agent whose learner failed.
        agent: usize,
        /// The learner's error.
        #[source]
        source: LearnerError,
    },
    /// The learners do not match the agents of the observation.
    #[error(
        "{learners} learners (agents {first} on) for an observation of {agents} agents \
         (need one learner per agent)"
    )]
    LearnerCount {
        /// Learners given.
        learners: usize,
        /// Index of the first agent they control.
        first: usize,
        /// Agents in the observation.
        agents: usize,
    },
    /// FACL hyperparameters or traces of a configuration are invalid (the source
    /// names the field).
    #[error("invalid learner parameters")]
    InvalidFacl(#[source] skfacl_facl::Error),
    /// A configuration value is out of range.
    #[error("invalid {field} = {value}: {reason}")]
    InvalidParameter {
        /// Name of the field, e.g. `features.distance_scale`.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What is expected.
        reason: &'static str,
    },
    /// The environment expects another number of actions than the agent gives.
    #[error("the environment expects {expected} actions, the agent controls {agents} agents")]
    ActionCount {
        /// `Environment::num_actions()`.
        expected: usize,
        /// Agents the agent controls.
        agents: usize,
    },
    /// A learner returned a NaN or infinite action (checked before it reaches the
    /// environment).
    #[error("learner of agent {agent} returned action.{field} = {value}: an action must be finite")]
    NonFiniteAction {
        /// Agent whose learner returned it.
        agent: usize,
        /// `"greedy"` or `"explored"`.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A learner reads another number of inputs than its feature map writes
    /// (refused when the agent is composed).
    #[error(
        "agent {agent}: the feature map gives {features} features, the learner reads \
         {learner} inputs"
    )]
    DimensionMismatch {
        /// Agent of the learner.
        agent: usize,
        /// `FeatureMap::dim()`.
        features: usize,
        /// `Learner::num_inputs()`.
        learner: usize,
    },
    /// A learner cannot save its state (`Learner::state`), which a guarded trainer
    /// needs.
    #[error("the learner of agent {agent} cannot save its state for the guard")]
    NoSnapshot {
        /// Agent of the learner.
        agent: usize,
    },
    /// A training hook's own error (see [`Error::hook`] and [`Error::hook_error`]).
    #[error("training hook")]
    Hook(#[source] BoxError),
}

/// A learner's error, typed for the built-in learners.
///
/// Every learner of this workspace fails with [`skfacl_facl::Error`], which arrives
/// here as [`LearnerError::Facl`], so a divergence is matched without a downcast:
///
/// ```
/// use sk_facl::{Error, LearnerError};
///
/// fn diverged(e: &Error) -> Option<usize> {
///     match e {
///         Error::Learner {
///             agent,
///             source: LearnerError::Facl(skfacl_facl::Error::Diverged { .. }),
///         } => Some(*agent),
///         _ => None,
///     }
/// }
/// # let _ = diverged;
/// ```
///
/// A user's learner with its own error type arrives as [`LearnerError::Other`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LearnerError {
    /// A FACL learner's error.
    #[error(transparent)]
    Facl(skfacl_facl::Error),
    /// Any other learner's error (typed access: [`LearnerError::get`]).
    #[error(transparent)]
    Other(BoxError),
}

/// An environment's error, typed for the pursuit game.
///
/// [`PursuitGame`](skfacl_pursuit_game::PursuitGame)'s errors arrive as
/// [`EnvironmentError::Game`]; a user's environment's as [`EnvironmentError::Other`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EnvironmentError {
    /// The pursuit game's error.
    #[error(transparent)]
    Game(skfacl_pursuit_game::Error),
    /// Any other environment's error (typed access: [`EnvironmentError::get`]).
    #[error(transparent)]
    Other(BoxError),
}

/// `boxed` as it is if it is a `W` already, else as `typed` of a `T`, else as
/// `other`: the one rule of [`LearnerError::new`] and [`EnvironmentError::new`].
fn rewrap<W, T>(boxed: BoxError, typed: impl FnOnce(T) -> W, other: impl FnOnce(BoxError) -> W) -> W
where
    W: std::error::Error + 'static,
    T: std::error::Error + 'static,
{
    match boxed.downcast::<W>() {
        Ok(already) => *already,
        Err(boxed) => match boxed.downcast::<T>() {
            Ok(known) => typed(*known),
            Err(boxed) => other(boxed),
        },
    }
}

impl LearnerError {
    /// Wraps a learner's error: a [`skfacl_facl::Error`] becomes
    /// [`LearnerError::Facl`], a `LearnerError` (a boxed team's learners may already
    /// fail with one) stays as it is, anything else becomes [`LearnerError::Other`].
    pub fn new<E: std::error::Error + Send + Sync + 'static>(e: E) -> Self {
        rewrap(Box::new(e), LearnerError::Facl, LearnerError::Other)
    }

    /// The learner's own error, typed: `Some` if it is an `E` (a user's learner's
    /// error type, or [`skfacl_facl::Error`]), or, for a FACL learner, the own error
    /// of a user's fuzzy system ([`skfacl_fuzzy::Error::custom`]).
    pub fn get<E: std::error::Error + 'static>(&self) -> Option<&E> {
        match self {
            LearnerError::Facl(e) => typed(e).or_else(|| e.fuzzy()?.custom_ref()),
            LearnerError::Other(e) => typed(e.as_ref()),
        }
    }
}

impl EnvironmentError {
    /// Wraps an environment's error: a [`skfacl_pursuit_game::Error`] becomes
    /// [`EnvironmentError::Game`], an `EnvironmentError` stays as it is, anything
    /// else becomes [`EnvironmentError::Other`].
    pub fn new<E: std::error::Error + Send + Sync + 'static>(e: E) -> Self {
        rewrap(Box::new(e), EnvironmentError::Game, EnvironmentError::Other)
    }

    /// The environment's own error, typed: `Some` if it is an `E` (a user's
    /// environment's error type, or [`skfacl_pursuit_game::Error`]).
    pub fn get<E: std::error::Error + 'static>(&self) -> Option<&E> {
        match self {
            EnvironmentError::Game(e) => typed(e),
            EnvironmentError::Other(e) => typed(e.as_ref()),
        }
    }
}

/// An error and its sources, joined by `": "`: the whole story on one line, each
/// cause once (how the command line prints an error).
///
/// ```
/// use sk_facl::{Error, Report};
///
/// let game = skfacl_pursuit_game::Error::NoPursuers;
/// let e = Error::from(game);
/// assert_eq!(e.to_string(), "environment");
/// assert_eq!(
///     Report(&e).to_string(),
///     "environment: pursuers = []: a scenario needs at least one pursuer"
/// );
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Report<'a>(pub &'a (dyn std::error::Error + 'static));

impl std::fmt::Display for Report<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)?;
        let mut source = self.0.source();
        while let Some(cause) = source {
            write!(f, ": {cause}")?;
            source = cause.source();
        }
        Ok(())
    }
}

impl From<skfacl_pursuit_game::Error> for Error {
    fn from(e: skfacl_pursuit_game::Error) -> Self {
        Error::env(e)
    }
}

impl Error {
    /// Wraps the error of a training hook (the `after_episode` of
    /// [`train_with_hook`](crate::train_with_hook)) as [`Error::Hook`]; an `Error`
    /// stays as it is.
    pub fn hook<E: std::error::Error + Send + Sync + 'static>(e: E) -> Self {
        let boxed: BoxError = Box::new(e);
        match boxed.downcast::<Error>() {
            Ok(already) => *already,
            Err(other) => Error::Hook(other),
        }
    }

    /// A learner's own error, typed, with its agent: `Some((agent, e))` for an
    /// [`Error::Learner`] whose learner failed with an `E`.
    ///
    /// ```
    /// use sk_facl::{Error, LearnerError};
    ///
    /// #[derive(Debug, thiserror::Error)]
    /// enum Tired {
    ///     #[error("too tired after {0} steps")]
    ///     Steps(usize),
    /// }
    ///
    /// let e = Error::Learner { agent: 1, source: LearnerError::new(Tired::Steps(3)) };
    /// match e.learner_error::<Tired>() {
    ///     Some((agent, Tired::Steps(n))) => assert_eq!((agent, *n), (1, 3)),
    ///     None => unreachable!(),
    /// }
    /// ```
    pub fn learner_error<E: std::error::Error + 'static>(&self) -> Option<(usize, &E)> {
        match self {
            Error::Learner { agent, source } => source.get().map(|e| (*agent, e)),
            _ => None,
        }
    }

    /// An environment's own error, typed: `Some(e)` for an [`Error::Environment`]
    /// whose environment failed with an `E`.
    pub fn environment_error<E: std::error::Error + 'static>(&self) -> Option<&E> {
        match self {
            Error::Environment(source) => source.get(),
            _ => None,
        }
    }

    /// A user's guide law's own error, typed, with its agent: `Some((agent, e))` for
    /// an [`Error::Guide`] carrying an `E` made with
    /// [`skfacl_apollonius::Error::custom`].
    pub fn guide_error<E: std::error::Error + 'static>(&self) -> Option<(usize, &E)> {
        match self {
            Error::Guide { agent, source } => source.custom_ref().map(|e| (*agent, e)),
            _ => None,
        }
    }

    /// A training hook's own error, typed: `Some(e)` for an [`Error::Hook`] holding
    /// an `E`.
    pub fn hook_error<E: std::error::Error + 'static>(&self) -> Option<&E> {
        match self {
            Error::Hook(source) => typed(source.as_ref()),
            _ => None,
        }
    }

    pub(crate) fn env<E: std::error::Error + Send + Sync + 'static>(e: E) -> Self {
        Error::Environment(EnvironmentError::new(e))
    }

    pub(crate) fn learner<E: std::error::Error + Send + Sync + 'static>(
        agent: usize,
        e: E,
    ) -> Self {
        Error::Learner {
            agent,
            source: LearnerError::new(e),
        }
    }
}
