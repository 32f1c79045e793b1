//! The crate's error type.

/// Everything that can go wrong when building or evaluating a fuzzy system.
///
/// Every variant names the offending field and value, so a message can be shown to a
/// user as is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input value is NaN.
    #[error("input {index} is NaN")]
    NanInput {
        /// Position of the input in the input vector.
        index: usize,
    },
    /// The input vector has the wrong length.
    #[error("expected {expected} inputs, got {got}")]
    InputCount {
        /// Number of inputs of the rule grid.
        expected: usize,
        /// Length of the slice that was passed.
        got: usize,
    },
    /// A partition's interval is empty, reversed or not finite.
    #[error("invalid interval: lo = {lo}, hi = {hi} (need finite lo < hi)")]
    InvalidRange {
        /// Lower bound that was given.
        lo: f64,
        /// Upper bound that was given.
        hi: f64,
    },
    /// A partition was asked for fewer than two sets.
    #[error("a partition needs at least 2 sets, got n = {n}")]
    TooFewSets {
        /// Number of sets that was asked for.
        n: usize,
    },
    /// The peaks of a partition are not finite and strictly increasing.
    #[error("peak {index} = {value} is not finite or not strictly above the previous peak")]
    InvalidPeak {
        /// Index of the first offending peak.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A triangle's corners are out of order or NaN.
    #[error(
        "triangle corners must satisfy left < peak < right with a finite peak \
         (left may be -inf, right +inf): left = {left}, peak = {peak}, right = {right}"
    )]
    InvalidTriangle {
        /// Left foot.
        left: f64,
        /// Peak.
        peak: f64,
        /// Right foot.
        right: f64,
    },
    /// The number of labels does not match the number of sets.
    #[error("expected {expected} labels, got {got}")]
    LabelCount {
        /// Number of sets of the partition.
        expected: usize,
        /// Number of labels given.
        got: usize,
    },
    /// A rule grid was built without inputs.
    #[error("a rule grid needs at least one input")]
    NoInputs,
    /// The rule grid would have more rules than `usize` can index.
    #[error("the rule grid would have more than usize::MAX rules")]
    TooManyRules,
    /// A consequent vector does not have one entry per rule.
    #[error("consequent vector has {got} entries, the rule grid has {expected} rules")]
    ConsequentLength {
        /// Number of rules of the grid.
        expected: usize,
        /// Length of the vector that was passed.
        got: usize,
    },
    /// A rule index is out of range.
    #[error("rule index {index} is out of range (the grid has {rules} rules)")]
    RuleIndex {
        /// Rule index that was asked for.
        index: usize,
        /// Number of rules of the grid.
        rules: usize,
    },
    /// A set index is out of range for its input.
    #[error("set index {set} is out of range for input {input} ({sets} sets)")]
    SetIndex {
        /// Input position.
        input: usize,
        /// Set index that was asked for.
        set: usize,
        /// Number of sets of that input.
        sets: usize,
    },
    /// A firing buffer filled by one rule grid was used with another one.
    #[error("the firing buffer holds no firing (call `fire` first)")]
    EmptyFiring,
    /// The own error of a fuzzy inference system defined outside this crate, typed: made with
    /// [`Error::custom`], read back with [`Error::custom_ref`] (no downcast on the
    /// caller's side).
    #[error(transparent)]
    Custom(CustomError),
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
    /// Wraps the own error of a fuzzy inference system defined outside this crate as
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
