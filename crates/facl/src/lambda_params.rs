//! [`FaclLambdaParams`], the nested form FACL(lambda)'s hyperparameters had before
//! traces became part of [`FaclParams`].

use serde::{Deserialize, Serialize};

use crate::setters::setters;
use crate::{Error, FaclParams, FaclValidParams, TraceKind};

/// FACL(lambda)'s hyperparameters in their earlier, nested form: the one-step
/// [`FaclParams`], then `lambda` and the [`TraceKind`]. Kept so that code and
/// JSON written for it (`{"facl": {...}, "lambda": 0.9, "trace": "replacing"}`)
/// still work; [`FaclLambdaParams::check`] gives the same [`FaclValidParams`] as the
/// flat [`FaclParams`] with [`FaclParams::with_lambda`] and
/// [`FaclParams::with_trace`].
///
/// Defaults: the paper's [`FaclParams`], `lambda = 0.9`, accumulating traces (the
/// earlier defaults). Missing fields take their defaults when deserialised; unknown
/// fields are rejected. Any `lambda` or `trace` inside `facl` is replaced by the
/// outer ones.
///
/// ```
/// use skfacl_facl::{FaclLambdaParams, FaclParams, TraceKind};
/// let nested: FaclLambdaParams =
///     serde_json::from_str(r#"{"facl": {"gamma": 0.99}, "lambda": 0.95, "trace": "replacing"}"#)?;
/// let flat = FaclParams::default()
///     .with_gamma(0.99)
///     .with_lambda(0.95)
///     .with_trace(TraceKind::Replacing);
/// assert_eq!(nested.check()?, flat.check()?);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FaclLambdaParams {
    /// Rates, discount and exploration.
    pub facl: FaclParams,
    /// `lambda`, the trace decay, in `[0, 1]`.
    pub lambda: f64,
    /// The trace kind (accumulating by default).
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

impl From<FaclLambdaParams> for FaclParams {
    fn from(nested: FaclLambdaParams) -> Self {
        nested
            .facl
            .with_lambda(nested.lambda)
            .with_trace(nested.trace)
    }
}

impl FaclLambdaParams {
    setters! {
        /// Sets the one-step hyperparameters (rates, `gamma`, `sigma`, strict mode).
        with_facl => facl: FaclParams;
        /// Sets the trace decay `lambda`.
        with_lambda => lambda: f64;
        /// Sets the trace kind.
        with_trace => trace: TraceKind;
    }

    /// Validates the parameters as the flat [`FaclParams`] they stand for.
    ///
    /// # Errors
    /// As [`FaclParams::check`]: the one-step fields first, then `lambda`.
    pub fn check(&self) -> Result<FaclValidParams, Error> {
        FaclParams::from(*self).check()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_earlier_ones() {
        let p = FaclLambdaParams::default();
        assert_eq!(p.facl, FaclParams::paper());
        assert_eq!(p.lambda.to_bits(), 0.9f64.to_bits());
        assert_eq!(p.trace, TraceKind::Accumulating);
        let valid = p.check().unwrap();
        assert_eq!(valid.trace(), TraceKind::Accumulating);
        assert_eq!(
            valid,
            FaclParams::default()
                .with_trace(TraceKind::Accumulating)
                .check()
                .unwrap()
        );
    }

    #[test]
    fn check_reports_the_one_step_fields_first_then_lambda() {
        let field = |p: FaclLambdaParams| match p.check() {
            Err(Error::InvalidParam { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let bad_gamma = FaclParams::default().with_gamma(1.5);
        let p = FaclLambdaParams::default().with_facl(bad_gamma);
        assert_eq!(field(p.with_lambda(f64::NAN)), "gamma");
        assert_eq!(
            field(FaclLambdaParams::default().with_lambda(2.0)),
            "lambda"
        );
    }

    #[test]
    fn the_nested_json_form_still_reads() {
        // As FaclLambdaValidParams used to write it.
        let old = r#"{"facl":{"critic_rate":0.001,"actor_rate":0.001,"gamma":0.99,
            "sigma":0.05,"strict":false},"lambda":0.97,"trace":"replacing"}"#;
        let nested: FaclLambdaParams = serde_json::from_str(old).unwrap();
        let valid = nested.check().unwrap();
        assert_eq!(valid.trace(), TraceKind::Replacing);
        assert_eq!(valid.lambda().to_bits(), 0.97f64.to_bits());
        assert_eq!(valid.gamma().to_bits(), 0.99f64.to_bits());
        assert_eq!(valid.sigma().to_bits(), 0.05f64.to_bits());
        // Missing fields default, nested ones too.
        let partial: FaclLambdaParams =
            serde_json::from_str(r#"{"lambda": 0.5, "facl": {"sigma": 0.1}}"#).unwrap();
        assert_eq!(
            partial,
            FaclLambdaParams::default()
                .with_lambda(0.5)
                .with_facl(FaclParams::default().with_sigma(0.1))
        );
        let round_trip: FaclLambdaParams =
            serde_json::from_str(&serde_json::to_string(&nested).unwrap()).unwrap();
        assert_eq!(round_trip, nested);
        assert!(serde_json::from_str::<FaclLambdaParams>(r#"{"lamda": 0.5}"#).is_err());
        assert!(serde_json::from_str::<FaclLambdaParams>(r#"{"trace": "dutch"}"#).is_err());
    }
}
