//! Errors of the Python layer: a bad option (Python's `ValueError`), or a failure
//! of the engine below (`RuntimeError`).

/// Why a call failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An option has a bad value; the message names the option and the value.
    #[error("{option}: {message}")]
    Option {
        /// The option as the caller spells it (`dt`, `reward.scale`, `actions`).
        option: String,
        /// What is wrong and what is accepted.
        message: String,
    },
    /// The call does not fit the environment's state (a step after the end).
    #[error("{0}")]
    State(String),
    /// The engine failed (the game, a guide law or a learner).
    #[error(transparent)]
    Engine(Box<dyn std::error::Error + Send + Sync>),
}

impl Error {
    /// A bad value of `option`.
    pub fn option(option: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Option {
            option: option.into(),
            message: message.into(),
        }
    }

    /// A failure of the engine.
    pub fn engine<E: std::error::Error + Send + Sync + 'static>(e: E) -> Self {
        Error::Engine(Box::new(e))
    }
}

impl From<skfacl_pursuit_game::Error> for Error {
    fn from(e: skfacl_pursuit_game::Error) -> Self {
        Error::engine(e)
    }
}

impl From<sk_facl::Error> for Error {
    fn from(e: sk_facl::Error) -> Self {
        Error::engine(e)
    }
}

impl From<sk_facl::PolicyError> for Error {
    fn from(e: sk_facl::PolicyError) -> Self {
        Error::engine(e)
    }
}
