//! Hyperparameters of FACL(lambda): [`TraceKind`], the plain [`FaclLambdaParams`]
//! and the validated [`FaclLambdaValidParams`].

use serde::{Deserialize, Serialize};

use crate::{Error, FaclParams, FaclValidParams};

/// How a rule's eligibility traces take in a new firing (see
/// [`FaclLambda`](crate::FaclLambda) for the exact rules).
///
/// Serialised in kebab case: `"accumulating"`, `"replacing"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TraceKind {
    /// `z = gamma lambda z + phi` (critic) and `z = gamma lambda z + eps phi` (actor):
    /// every visit adds its eligibility (Sutton and Barto, 2nd ed., §12.1 and §13.5).
    #[default]
    Accumulating,
    /// Max replacing: a rule's traces are those of its single most eligible visit,
    /// `z_c = max(gamma lambda z_c, phi)`, and the actor trace follows the visit that
    /// wins (for binary features this is the classic replacing trace, `z = 1`).
    Replacing,
}

/// Hyperparameters of [`FaclLambda`](crate::FaclLambda), unchecked: the one-step
/// learner's [`FaclParams`] (rates, `gamma`, `sigma`), the trace decay `lambda` and
/// the [`TraceKind`]. Beyond the paper, which uses one-step TD.
///
/// Defaults: the paper's [`FaclParams`], `lambda = 0.9`, accumulating traces. Missing
/// fields take their defaults when deserialised; unknown fields are rejected.
///
/// ```
/// use skfacl_facl::{FaclLambdaParams, FaclParams, TraceKind};
/// let params = FaclLambdaParams::default()
///     .with_facl(FaclParams::default().with_gamma(0.99))
///     .with_lambda(0.95)
///     .with_trace(TraceKind::Replacing)
///     .check()?;
/// assert_eq!(params.lambda(), 0.95);
/// assert_eq!(params.facl().gamma(), 0.99);
/// # Ok::<(), skfacl_facl::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FaclLambdaParams {
    /// Rates, discount and exploration, as for [`Facl`](crate::Facl).
    pub facl: FaclParams,
    /// `lambda`, the trace decay, in `[0, 1]`: 0 is one-step FACL, 1 credits every
    /// earlier step of the episode with weight `gamma^k`.
    pub lambda: f64,
    /// Accumulating (default) or replacing traces.
    pub trace: TraceKind,
}

impl Default for FaclLambdaParams {
    fn default() -> Self {
        Self {
            facl: FaclParams::default(),
            lambda: 0.9,
            trace: TraceKind::Accumulating,
        }
    }
}

impl FaclLambdaParams {
    /// Sets the one-step hyperparameters (rates, `gamma`, `sigma`, strict mode).
    #[must_use]
    pub fn with_facl(mut self, facl: FaclParams) -> Self {
        self.facl = facl;
        self
    }

    /// Sets the trace decay `lambda`.
    #[must_use]
    pub fn with_lambda(mut self, lambda: f64) -> Self {
        self.lambda = lambda;
        self
    }

    /// Sets the trace kind.
    #[must_use]
    pub fn with_trace(mut self, trace: TraceKind) -> Self {
        self.trace = trace;
        self
    }

    /// Validates the parameters.
    ///
    /// # Errors
    /// Whatever [`FaclParams::check`] reports for `facl`, then
    /// [`Error::InvalidParam`] with field `"lambda"` if `lambda` is outside `[0, 1]`
    /// or NaN.
    pub fn check(&self) -> Result<FaclLambdaValidParams, Error> {
        let facl = self.facl.check()?;
        if !(0.0..=1.0).contains(&self.lambda) {
            return Err(Error::InvalidParam {
                field: "lambda",
                value: self.lambda,
                expected: "a number in the closed interval [0, 1]",
            });
        }
        Ok(FaclLambdaValidParams {
            facl,
            lambda: self.lambda,
            trace: self.trace,
        })
    }
}

/// Hyperparameters that passed [`FaclLambdaParams::check`]; the only kind
/// [`FaclLambda`](crate::FaclLambda) accepts.
///
/// Serialises as [`FaclLambdaParams`] and is validated again when deserialised.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "FaclLambdaParams", into = "FaclLambdaParams")]
pub struct FaclLambdaValidParams {
    facl: FaclValidParams,
    lambda: f64,
    trace: TraceKind,
}

impl Default for FaclLambdaValidParams {
    /// The defaults of [`FaclLambdaParams`], known to be valid.
    fn default() -> Self {
        Self {
            facl: FaclValidParams::default(),
            lambda: FaclLambdaParams::default().lambda,
            trace: TraceKind::default(),
        }
    }
}

impl TryFrom<FaclLambdaParams> for FaclLambdaValidParams {
    type Error = Error;
    fn try_from(params: FaclLambdaParams) -> Result<Self, Error> {
        params.check()
    }
}

impl From<FaclLambdaValidParams> for FaclLambdaParams {
    fn from(valid: FaclLambdaValidParams) -> Self {
        Self {
            facl: *valid.facl.params(),
            lambda: valid.lambda,
            trace: valid.trace,
        }
    }
}

impl FaclLambdaValidParams {
    /// Validated parameters from validated one-step ones, a `lambda` and a kind.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for `lambda` outside `[0, 1]` or NaN.
    pub fn new(facl: FaclValidParams, lambda: f64, trace: TraceKind) -> Result<Self, Error> {
        FaclLambdaParams {
            facl: *facl.params(),
            lambda,
            trace,
        }
        .check()
    }

    /// The unchecked parameters these were built from.
    pub fn params(&self) -> FaclLambdaParams {
        (*self).into()
    }

    /// The one-step hyperparameters (rates, `gamma`, `sigma`).
    pub fn facl(&self) -> FaclValidParams {
        self.facl
    }

    /// The trace decay `lambda`.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// The trace kind.
    pub fn trace(&self) -> TraceKind {
        self.trace
    }

    /// The discount factor `gamma` (of [`FaclLambdaValidParams::facl`]).
    pub fn gamma(&self) -> f64 {
        self.facl.gamma()
    }

    /// `gamma lambda`, the factor by which every trace decays per step.
    pub fn decay(&self) -> f64 {
        self.facl.gamma() * self.lambda
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers_with_lambda_0_9_accumulating() {
        let p = FaclLambdaParams::default();
        assert_eq!(p.facl, FaclParams::paper());
        assert_eq!(p.lambda.to_bits(), 0.9f64.to_bits());
        assert_eq!(p.trace, TraceKind::Accumulating);
        assert_eq!(p.check().unwrap(), FaclLambdaValidParams::default());
    }

    #[test]
    fn a_bad_lambda_is_named_with_its_value() {
        for value in [
            -0.1,
            1.0 + 1e-12,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let err = FaclLambdaParams::default()
                .with_lambda(value)
                .check()
                .unwrap_err();
            let msg = err.to_string();
            assert!(msg.contains("lambda"), "{msg}");
            assert!(msg.contains(&value.to_string()), "{msg}");
            match err {
                Error::InvalidParam {
                    field, value: v, ..
                } => {
                    assert_eq!(field, "lambda");
                    assert_eq!(v.to_bits(), value.to_bits());
                }
                other => panic!("{other:?}"),
            }
        }
        for value in [0.0, 0.5, 1.0] {
            assert!(
                FaclLambdaParams::default()
                    .with_lambda(value)
                    .check()
                    .is_ok()
            );
        }
        let one_step = FaclValidParams::default();
        assert!(FaclLambdaValidParams::new(one_step, 2.0, TraceKind::Replacing).is_err());
    }

    #[test]
    fn a_bad_one_step_field_is_reported_first() {
        let params = FaclLambdaParams::default()
            .with_facl(FaclParams::default().with_gamma(1.5))
            .with_lambda(f64::NAN);
        match params.check() {
            Err(Error::InvalidParam { field, .. }) => assert_eq!(field, "gamma"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn getters_give_back_what_was_checked() {
        let facl = FaclParams::default().with_gamma(0.5).with_sigma(0.1);
        let valid = FaclLambdaParams::default()
            .with_facl(facl)
            .with_lambda(0.25)
            .with_trace(TraceKind::Replacing)
            .check()
            .unwrap();
        assert_eq!(valid.facl(), facl.check().unwrap());
        assert_eq!(valid.trace(), TraceKind::Replacing);
        assert_eq!(valid.lambda().to_bits(), 0.25f64.to_bits());
        assert_eq!(valid.gamma().to_bits(), 0.5f64.to_bits());
        assert_eq!(valid.decay().to_bits(), 0.125f64.to_bits());
        assert_eq!(valid.params().facl, facl);
        let again = FaclLambdaValidParams::new(valid.facl(), 0.25, TraceKind::Replacing).unwrap();
        assert_eq!(again, valid);
    }

    #[test]
    fn serde_round_trip_and_validation_on_load() {
        let valid = FaclLambdaParams::default()
            .with_facl(FaclParams::default().with_gamma(0.99).with_sigma(0.05))
            .with_lambda(0.97)
            .with_trace(TraceKind::Replacing)
            .check()
            .unwrap();
        let json = serde_json::to_string(&valid).unwrap();
        assert!(json.contains(r#""trace":"replacing""#), "{json}");
        let back: FaclLambdaValidParams = serde_json::from_str(&json).unwrap();
        assert_eq!(back, valid);
        let plain: FaclLambdaParams = serde_json::from_str(&json).unwrap();
        assert_eq!(plain, valid.params());

        // Missing fields default, nested ones too.
        let partial: FaclLambdaParams =
            serde_json::from_str(r#"{"lambda": 0.5, "facl": {"sigma": 0.1}}"#).unwrap();
        assert_eq!(
            partial,
            FaclLambdaParams::default()
                .with_lambda(0.5)
                .with_facl(FaclParams::default().with_sigma(0.1))
        );
        let accumulating: FaclLambdaParams =
            serde_json::from_str(r#"{"trace": "accumulating"}"#).unwrap();
        assert_eq!(accumulating, FaclLambdaParams::default());

        // Validation on load, unknown fields and unknown kinds rejected.
        let bad = serde_json::from_str::<FaclLambdaValidParams>(r#"{"lambda": 1.5}"#);
        assert!(bad.unwrap_err().to_string().contains("lambda"));
        let bad_gamma =
            serde_json::from_str::<FaclLambdaValidParams>(r#"{"facl": {"gamma": -1.0}}"#);
        assert!(bad_gamma.unwrap_err().to_string().contains("gamma"));
        assert!(serde_json::from_str::<FaclLambdaParams>(r#"{"lamda": 0.5}"#).is_err());
        assert!(serde_json::from_str::<FaclLambdaParams>(r#"{"trace": "dutch"}"#).is_err());
    }
}
