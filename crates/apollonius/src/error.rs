//! The crate's error type.

/// Everything that can go wrong when building geometry or evaluating a guide law.
///
/// Every variant names the offending field (or derived quantity) and its value, so a
/// message can be shown to a user as is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input is NaN or infinite.
    #[error("{field} must be finite, got {value}")]
    NonFinite {
        /// Name of the field, e.g. `"evader_heading"` or `"pursuer.x"`.
        field: &'static str,
        /// The value that was passed.
        value: f64,
    },
    /// A speed, duration or ratio that must be non-negative is negative.
    #[error("{field} must be >= 0, got {value}")]
    Negative {
        /// Name of the field, e.g. `"pursuer_speed"`, `"dt"`, `"lead_time"`, `"zeta"`.
        field: &'static str,
        /// The value that was passed.
        value: f64,
    },
    /// A law or construction divides by a speed that is zero.
    #[error("{field} must be > 0 here (it is divided by), got {value}")]
    ZeroSpeed {
        /// `"pursuer_speed"` or `"evader_speed"`.
        field: &'static str,
        /// The value that was passed (`0.0` or `-0.0`).
        value: f64,
    },
    /// The proportional-navigation gain is not finite and positive.
    #[error("gain N must be finite and > 0, got {value}")]
    InvalidGain {
        /// The gain that was passed.
        value: f64,
    },
    /// Pursuer and evader coincide where the construction needs a line of sight
    /// (the zeta = 1 bisector of two equal points is the whole plane).
    #[error("pursuer and evader coincide at ({x}, {y}); the construction needs distinct points")]
    CoincidentPositions {
        /// Shared x coordinate.
        x: f64,
        /// Shared y coordinate.
        y: f64,
    },
    /// Finite inputs produced a quantity that overflows `f64` (for example the
    /// difference of two positions near `f64::MAX`).
    #[error("{quantity} overflows f64 (got {value}) for these finite inputs")]
    Overflow {
        /// Name of the derived quantity, e.g. `"evader - pursuer"`.
        quantity: &'static str,
        /// The non-finite value it came out as.
        value: f64,
    },
    /// A failure of a guide law defined outside this crate, in its own words (see
    /// [`Error::law`]).
    #[error("guide law {law}: {message}")]
    Law {
        /// Name of the law, e.g. `"terrain-aware pursuit"`.
        law: &'static str,
        /// What went wrong, for a user.
        message: String,
    },
    /// The own error of a guide law defined outside this crate, typed: made with
    /// [`Error::custom`], read back with [`Error::custom_ref`] (no downcast on the
    /// caller's side).
    #[error(transparent)]
    Custom(CustomError),
}

impl Error {
    /// The error of a user-defined guide law: `law` names it, `message` says what
    /// went wrong.
    ///
    /// ```
    /// use skfacl_apollonius::{Engagement, Error, GuideLaw, Point2};
    ///
    /// // A law that only works east of the evader.
    /// let east_only = |e: &Engagement| -> Result<f64, Error> {
    ///     if e.pursuer.x < e.evader.x {
    ///         return Err(Error::law("east only", format!("pursuer at x = {}", e.pursuer.x)));
    ///     }
    ///     Ok(std::f64::consts::PI)
    /// };
    /// let e = Engagement {
    ///     pursuer: Point2::new(-1.0, 0.0),
    ///     pursuer_heading: 0.0,
    ///     evader: Point2::new(0.0, 0.0),
    ///     evader_heading: 0.0,
    ///     pursuer_speed: 1.0,
    ///     evader_speed: 2.0,
    ///     dt: 0.1,
    /// };
    /// let err = east_only.heading(&e).unwrap_err();
    /// assert_eq!(err.to_string(), "guide law east only: pursuer at x = -1");
    /// ```
    pub fn law(law: &'static str, message: impl Into<String>) -> Self {
        Error::Law {
            law,
            message: message.into(),
        }
    }
}

/// `Ok(())` when `value` is finite, else [`Error::Overflow`] naming `quantity`:
/// finite inputs gave a derived quantity that does not fit in an `f64`.
#[inline]
pub(crate) fn check_overflow(quantity: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::Overflow { quantity, value })
    }
}

/// `Ok(())` when `value` is finite and `>= 0`, else [`Error::NonFinite`] or
/// [`Error::Negative`] naming `field`.
#[inline]
pub(crate) fn check_finite_non_negative(field: &'static str, value: f64) -> Result<(), Error> {
    if !value.is_finite() {
        return Err(Error::NonFinite { field, value });
    }
    if value < 0.0 {
        return Err(Error::Negative { field, value });
    }
    Ok(())
}

/// [`check_overflow`] for a point or vector `(x, y)`: the error carries the first
/// coordinate that is not finite.
#[inline]
pub(crate) fn check_overflow_xy(quantity: &'static str, x: f64, y: f64) -> Result<(), Error> {
    if x.is_finite() && y.is_finite() {
        Ok(())
    } else {
        Err(Error::Overflow {
            quantity,
            value: if x.is_finite() { y } else { x },
        })
    }
}

/// A user's own error inside [`Error::Custom`]. Shared, so that [`Error`] stays
/// `Clone`; two are equal when they are the same error (one allocation).
#[derive(Debug, Clone, thiserror::Error)]
#[error(transparent)]
pub struct CustomError(std::sync::Arc<dyn std::error::Error + Send + Sync>);

impl PartialEq for CustomError {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

impl Error {
    /// Wraps the own error of a guide law defined outside this crate as
    /// [`Error::Custom`].
    pub fn custom<E: std::error::Error + Send + Sync + 'static>(error: E) -> Self {
        Error::Custom(CustomError(std::sync::Arc::new(error)))
    }

    /// The user's error inside [`Error::Custom`], if it is an `E`.
    #[must_use]
    pub fn custom_ref<E: std::error::Error + 'static>(&self) -> Option<&E> {
        match self {
            Error::Custom(CustomError(error)) => error.downcast_ref::<E>(),
            _ => None,
        }
    }
}
