//! The crate's error type.

/// Everything that can go wrong when composing, training or evaluating.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The guide law rejected an engagement.
    #[error("guide law, agent {agent}: {source}")]
    Guide {
        /// Agent whose engagement failed (in the pursuit game, agent `i` is pursuer
        /// `i`).
        agent: usize,
        /// The guide's error.
        #[source]
        source: skfacl_apollonius::Error,
    },
    /// The environment rejected a reset or a step.
    #[error("environment: {0}")]
    Environment(#[source] EnvironmentError),
    /// A learner failed (for example, it diverged).
    #[error("learner of agent {agent}: {source}")]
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
    #[error("invalid learner parameters: {0}")]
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
    /// Any other learner's error.
    #[error(transparent)]
    Other(Box<dyn std::error::Error + Send + Sync>),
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
    /// Any other environment's error.
    #[error(transparent)]
    Other(Box<dyn std::error::Error + Send + Sync>),
}

impl LearnerError {
    /// Wraps a learner's error: a [`skfacl_facl::Error`] becomes
    /// [`LearnerError::Facl`], anything else [`LearnerError::Other`].
    pub fn new<E: std::error::Error + Send + Sync + 'static>(e: E) -> Self {
        let boxed: Box<dyn std::error::Error + Send + Sync> = Box::new(e);
        match boxed.downcast::<skfacl_facl::Error>() {
            Ok(facl) => LearnerError::Facl(*facl),
            Err(other) => LearnerError::Other(other),
        }
    }
}

impl EnvironmentError {
    /// Wraps an environment's error: a [`skfacl_pursuit_game::Error`] becomes
    /// [`EnvironmentError::Game`], anything else [`EnvironmentError::Other`].
    pub fn new<E: std::error::Error + Send + Sync + 'static>(e: E) -> Self {
        let boxed: Box<dyn std::error::Error + Send + Sync> = Box::new(e);
        match boxed.downcast::<skfacl_pursuit_game::Error>() {
            Ok(game) => EnvironmentError::Game(*game),
            Err(other) => EnvironmentError::Other(other),
        }
    }
}

impl From<skfacl_pursuit_game::Error> for Error {
    fn from(e: skfacl_pursuit_game::Error) -> Self {
        Error::env(e)
    }
}

impl Error {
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
