//! A fuzzy system of its own for the facade's `Facl` learner: each input has two
//! sets, "low" and "high", ramps over `[-1, 1]`; the rules are every combination.

use skfacl::fuzzy::{Error as FuzzyError, Firing, FuzzyInference};

/// Why [`RampFis`] could not fuzzify an input vector.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FisError {
    /// Not one value per input.
    #[error("expected {expected} inputs, got {got}")]
    Arity {
        /// Inputs of the system.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// An input is NaN (infinities are clamped like any value off the ramp).
    #[error("input {index} is NaN")]
    NotANumber {
        /// Its position.
        index: usize,
    },
}

/// The system's error as the fuzzy crate's, typed: a caller reads it back with
/// `Error::custom_ref::<FisError>()`, and inside the facade's `Facl` it arrives in
/// the learner's `skfacl::facl::Error::State` (through the trainer,
/// `learner_error::<FisError>()`).
impl From<FisError> for FuzzyError {
    fn from(e: FisError) -> Self {
        FuzzyError::custom(e)
    }
}

/// `2^inputs` rules; rule `r` takes input `i`'s "high" set where bit `i` of `r` is
/// set. A firing strength is the product of the memberships, which sum to 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RampFis {
    inputs: usize,
}

impl RampFis {
    /// A system of `inputs` inputs (at most 16, so that the rules fit a buffer).
    pub fn new(inputs: usize) -> Self {
        Self {
            inputs: inputs.min(16),
        }
    }

    /// The "high" membership of every input, failing with the system's own error.
    ///
    /// # Errors
    /// [`FisError`].
    pub fn highs(&self, inputs: &[f64]) -> Result<Vec<f64>, FisError> {
        if inputs.len() != self.inputs {
            return Err(FisError::Arity {
                expected: self.inputs,
                got: inputs.len(),
            });
        }
        inputs
            .iter()
            .enumerate()
            .map(|(index, &x)| {
                if x.is_nan() {
                    Err(FisError::NotANumber { index })
                } else {
                    Ok(((x + 1.0) / 2.0).clamp(0.0, 1.0))
                }
            })
            .collect()
    }
}

impl FuzzyInference for RampFis {
    fn num_inputs(&self) -> usize {
        self.inputs
    }

    fn num_rules(&self) -> usize {
        1 << self.inputs
    }

    fn fire(&self, inputs: &[f64], firing: &mut Firing) -> Result<(), FuzzyError> {
        let highs = self.highs(inputs)?;
        firing.reset(self.num_rules());
        for rule in 0..self.num_rules() {
            let strength: f64 = highs
                .iter()
                .enumerate()
                .map(|(i, &high)| if rule >> i & 1 == 1 { high } else { 1.0 - high })
                .product();
            if strength > 0.0 {
                firing.push(rule, strength)?;
            }
        }
        Ok(())
    }
}
