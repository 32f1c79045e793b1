//! Hyperparameters: [`TraceKind`], the plain [`FaclParams`] and the validated
//! [`FaclValidParams`].

use serde::{Deserialize, Serialize};

use crate::Error;
use crate::setters::setters;

/// Whether and how the learner keeps eligibility traces (see
/// [`Traces`](crate::Traces) for the exact rules). Beyond the paper, which uses
/// one-step TD (eq. 12): [`TraceKind::None`].
///
/// Serialised in kebab case: `"none"`, `"accumulating"`, `"replacing"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TraceKind {
    /// No traces: the paper's one-step update, eq. (12). `lambda` is not used.
    #[default]
    None,
    /// `z = gamma lambda z + phi` (critic) and `z = gamma lambda z + eps phi` (actor):
    /// every visit adds its eligibility (Sutton and Barto, 2nd ed., §12.1 and §13.5).
    Accumulating,
    /// Max replacing: a rule's traces are those of its single most eligible visit,
    /// `z_c = max(gamma lambda z_c, phi)`, and the actor trace follows the visit that
    /// wins (for binary features this is the classic replacing trace, `z = 1`).
    Replacing,
}

/// The default trace decay, used once traces are switched on.
const DEFAULT_LAMBDA: f64 = 0.9;

/// Hyperparameters of the fuzzy actor–critic learner, unchecked.
///
/// Defaults are the paper's (section 5.2): `alpha_L = 0.001`, `beta_L = 0.001`,
/// `gamma = 0.93`, `sigma = 0.02`, and no eligibility traces. Turn them into
/// [`FaclValidParams`] with [`FaclParams::check`]; only validated parameters reach
/// the learner.
///
/// FACL(lambda) (beyond the paper) is the same learner with `trace` set to
/// [`TraceKind::Accumulating`] or [`TraceKind::Replacing`]; `lambda` (default 0.9)
/// is its decay.
///
/// Missing fields take their defaults when deserialised, so files written before
/// `lambda` and `trace` existed read as one-step FACL; unknown fields are rejected.
/// `lambda` and `trace` are written only when traces are on (or `lambda` is not
/// its default), so one-step parameters serialise exactly as they always have.
///
/// ```
/// use skfacl_facl::{FaclParams, TraceKind};
/// let params = FaclParams::default().with_sigma(0.1).check()?;
/// assert_eq!(params.sigma(), 0.1);
/// assert_eq!(params.gamma(), 0.93);
/// assert_eq!(params.trace(), TraceKind::None);
///
/// let traced = FaclParams::default()
///     .with_trace(TraceKind::Replacing)
///     .with_lambda(0.95)
///     .check()?;
/// assert_eq!(traced.decay(), 0.93 * 0.95);
/// # Ok::<(), skfacl_facl::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields, into = "FaclParamsWire")]
pub struct FaclParams {
    /// `alpha_L`, the critic's learning rate (eq. 11), in `(0, 1)`.
    pub critic_rate: f64,
    /// `beta_L`, the actor's learning rate (eq. 9), in `(0, 1)`.
    pub actor_rate: f64,
    /// `gamma`, the discount factor (eq. 2), in `[0, 1]`.
    pub gamma: f64,
    /// `sigma`, the standard deviation of the exploration noise (eq. 8), `>= 0`.
    /// `sigma = 0` gives `eps = 0` exactly: the actor then never moves.
    pub sigma: f64,
    /// Enforce the paper's `beta_L < alpha_L` (section 2.2, "to prevent instability
    /// in the actor"), relaxed to `beta_L <= alpha_L` because the paper's own
    /// experiments use `beta_L = alpha_L = 0.001`. Off by default: without it any
    /// rates in `(0, 1)` are accepted.
    pub strict: bool,
    /// `lambda`, the trace decay, in `[0, 1]` (checked even without traces): 0 is
    /// one-step FACL, 1 credits every earlier step of the episode with weight
    /// `gamma^k`. Only read when `trace` is not [`TraceKind::None`].
    pub lambda: f64,
    /// No traces (default, the paper), accumulating or replacing traces.
    pub trace: TraceKind,
}

/// How [`FaclParams`] is written: the trace fields only when they say something.
#[derive(Serialize)]
struct FaclParamsWire {
    critic_rate: f64,
    actor_rate: f64,
    gamma: f64,
    sigma: f64,
    strict: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    lambda: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    trace: Option<TraceKind>,
}

impl From<FaclParams> for FaclParamsWire {
    fn from(p: FaclParams) -> Self {
        let traced = p.trace != TraceKind::None;
        Self {
            critic_rate: p.critic_rate,
            actor_rate: p.actor_rate,
            gamma: p.gamma,
            sigma: p.sigma,
            strict: p.strict,
            lambda: (traced || p.lambda.to_bits() != DEFAULT_LAMBDA.to_bits()).then_some(p.lambda),
            trace: traced.then_some(p.trace),
        }
    }
}

impl Default for FaclParams {
    fn default() -> Self {
        Self {
            critic_rate: 0.001,
            actor_rate: 0.001,
            gamma: 0.93,
            sigma: 0.02,
            strict: false,
            lambda: DEFAULT_LAMBDA,
            trace: TraceKind::None,
        }
    }
}

impl FaclParams {
    /// The paper's values (the same as [`Default`]): one-step FACL.
    pub fn paper() -> Self {
        Self::default()
    }

    setters! {
        /// Sets `alpha_L`, the critic's learning rate.
        with_critic_rate => critic_rate: f64;
        /// Sets `beta_L`, the actor's learning rate.
        with_actor_rate => actor_rate: f64;
        /// Sets the discount factor `gamma`.
        with_gamma => gamma: f64;
        /// Sets the exploration standard deviation `sigma`.
        with_sigma => sigma: f64;
        /// Turns strict mode (`beta_L <= alpha_L`) on or off.
        with_strict => strict: bool;
        /// Sets the trace decay `lambda` (read once traces are on).
        with_lambda => lambda: f64;
        /// Sets the trace kind ([`TraceKind::None`] for the paper's one-step FACL).
        with_trace => trace: TraceKind;
    }

    /// Validates the parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] naming the first bad field: a learning rate outside the
    /// open interval `(0, 1)`, `gamma` outside `[0, 1]`, `sigma` negative or infinite,
    /// any NaN. In strict mode, [`Error::ActorFasterThanCritic`] if
    /// `actor_rate > critic_rate`. Then `lambda` outside `[0, 1]` or NaN.
    pub fn check(&self) -> Result<FaclValidParams, Error> {
        let open_unit = |field, value: f64| {
            if value > 0.0 && value < 1.0 {
                Ok(())
            } else {
                Err(Error::InvalidParam {
                    field,
                    value,
                    expected: "a number in the open interval (0, 1)",
                })
            }
        };
        open_unit("critic_rate", self.critic_rate)?;
        open_unit("actor_rate", self.actor_rate)?;
        if !(0.0..=1.0).contains(&self.gamma) {
            return Err(Error::InvalidParam {
                field: "gamma",
                value: self.gamma,
                expected: "a number in the closed interval [0, 1]",
            });
        }
        if !(self.sigma >= 0.0 && self.sigma.is_finite()) {
            return Err(Error::InvalidParam {
                field: "sigma",
                value: self.sigma,
                expected: "a finite number >= 0",
            });
        }
        if self.strict && self.actor_rate > self.critic_rate {
            return Err(Error::ActorFasterThanCritic {
                actor_rate: self.actor_rate,
                critic_rate: self.critic_rate,
            });
        }
        if !(0.0..=1.0).contains(&self.lambda) {
            return Err(Error::InvalidParam {
                field: "lambda",
                value: self.lambda,
                expected: "a number in the closed interval [0, 1]",
            });
        }
        Ok(FaclValidParams(*self))
    }
}

/// Hyperparameters that passed [`FaclParams::check`]; the only kind the learner
/// accepts.
///
/// Serialises as [`FaclParams`] and is validated again when deserialised.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "FaclParams", into = "FaclParams")]
pub struct FaclValidParams(FaclParams);

impl Default for FaclValidParams {
    /// The paper's values, known to be valid.
    fn default() -> Self {
        Self(FaclParams::default())
    }
}

impl TryFrom<FaclParams> for FaclValidParams {
    type Error = Error;
    fn try_from(params: FaclParams) -> Result<Self, Error> {
        params.check()
    }
}

impl From<FaclValidParams> for FaclParams {
    fn from(valid: FaclValidParams) -> Self {
        valid.0
    }
}

impl FaclValidParams {
    /// The unchecked parameters these were built from.
    pub fn params(&self) -> &FaclParams {
        &self.0
    }

    /// `alpha_L`, the critic's learning rate.
    pub fn critic_rate(&self) -> f64 {
        self.0.critic_rate
    }

    /// `beta_L`, the actor's learning rate.
    pub fn actor_rate(&self) -> f64 {
        self.0.actor_rate
    }

    /// The discount factor `gamma`.
    pub fn gamma(&self) -> f64 {
        self.0.gamma
    }

    /// The exploration standard deviation `sigma`.
    pub fn sigma(&self) -> f64 {
        self.0.sigma
    }

    /// Whether strict mode was asked for.
    pub fn strict(&self) -> bool {
        self.0.strict
    }

    /// The trace decay `lambda` (read only with traces).
    pub fn lambda(&self) -> f64 {
        self.0.lambda
    }

    /// The trace kind.
    pub fn trace(&self) -> TraceKind {
        self.0.trace
    }

    /// `gamma lambda`, the factor by which every trace decays per step.
    pub fn decay(&self) -> f64 {
        self.0.gamma * self.0.lambda
    }

    /// The same parameters without traces ([`TraceKind::None`], the default
    /// `lambda`): what one-step FACL with these rates, `gamma` and `sigma` is given.
    #[must_use]
    pub fn without_traces(&self) -> Self {
        Self(FaclParams {
            lambda: DEFAULT_LAMBDA,
            trace: TraceKind::None,
            ..self.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(err: Error) -> &'static str {
        match err {
            Error::InvalidParam { field, .. } => field,
            other => panic!("expected InvalidParam, got {other:?}"),
        }
    }

    #[test]
    fn defaults_are_the_papers_and_valid() {
        let p = FaclParams::default();
        assert_eq!(
            (p.critic_rate, p.actor_rate, p.gamma, p.sigma, p.strict),
            (0.001, 0.001, 0.93, 0.02, false)
        );
        assert_eq!((p.lambda, p.trace), (0.9, TraceKind::None));
        assert_eq!(p.check().unwrap(), FaclValidParams::default());
        // Equal rates pass strict mode too: only beta_L > alpha_L is rejected.
        assert!(p.with_strict(true).check().is_ok());
    }

    #[test]
    fn each_bad_field_is_named_with_its_value() {
        let base = FaclParams::default();
        for (params, field, value) in [
            (base.with_critic_rate(0.0), "critic_rate", 0.0),
            (base.with_critic_rate(1.0), "critic_rate", 1.0),
            (base.with_critic_rate(f64::NAN), "critic_rate", f64::NAN),
            (base.with_actor_rate(-0.1), "actor_rate", -0.1),
            (
                base.with_actor_rate(f64::INFINITY),
                "actor_rate",
                f64::INFINITY,
            ),
            (base.with_gamma(1.5), "gamma", 1.5),
            (base.with_gamma(-1e-9), "gamma", -1e-9),
            (base.with_gamma(f64::NAN), "gamma", f64::NAN),
            (base.with_sigma(-0.01), "sigma", -0.01),
            (base.with_sigma(f64::INFINITY), "sigma", f64::INFINITY),
            (base.with_sigma(f64::NAN), "sigma", f64::NAN),
            (base.with_lambda(-0.1), "lambda", -0.1),
            (base.with_lambda(1.0 + 1e-12), "lambda", 1.0 + 1e-12),
            (base.with_lambda(f64::NAN), "lambda", f64::NAN),
            (
                base.with_lambda(f64::INFINITY)
                    .with_trace(TraceKind::Replacing),
                "lambda",
                f64::INFINITY,
            ),
        ] {
            let err = params.check().unwrap_err();
            let msg = err.to_string();
            assert!(msg.contains(field), "{msg}");
            assert!(msg.contains(&value.to_string()), "{msg}");
            assert_eq!(field_of(err), field);
        }
    }

    #[test]
    fn boundary_values_are_accepted() {
        let base = FaclParams::default();
        assert!(base.with_gamma(0.0).check().is_ok());
        assert!(base.with_gamma(1.0).check().is_ok());
        assert!(base.with_sigma(0.0).check().is_ok());
        assert!(base.with_critic_rate(0.999_999).check().is_ok());
        for lambda in [0.0, 0.5, 1.0] {
            assert!(base.with_lambda(lambda).check().is_ok());
        }
    }

    #[test]
    fn a_bad_one_step_field_is_reported_before_lambda() {
        let params = FaclParams::default().with_gamma(1.5).with_lambda(f64::NAN);
        assert_eq!(field_of(params.check().unwrap_err()), "gamma");
    }

    #[test]
    fn getters_give_back_what_was_checked() {
        let valid = FaclParams::default()
            .with_gamma(0.5)
            .with_sigma(0.1)
            .with_lambda(0.25)
            .with_trace(TraceKind::Replacing)
            .check()
            .unwrap();
        assert_eq!(valid.trace(), TraceKind::Replacing);
        assert_eq!(valid.lambda().to_bits(), 0.25f64.to_bits());
        assert_eq!(valid.gamma().to_bits(), 0.5f64.to_bits());
        assert_eq!(valid.decay().to_bits(), 0.125f64.to_bits());
        let one_step = valid.without_traces();
        assert_eq!(one_step.trace(), TraceKind::None);
        assert_eq!(
            *one_step.params(),
            FaclParams::default().with_gamma(0.5).with_sigma(0.1)
        );
    }

    #[test]
    fn strict_mode_rejects_a_faster_actor_only() {
        let fast_actor = FaclParams::default()
            .with_actor_rate(0.01)
            .with_critic_rate(0.001);
        assert!(fast_actor.check().is_ok());
        match fast_actor.with_strict(true).check() {
            Err(Error::ActorFasterThanCritic {
                actor_rate,
                critic_rate,
            }) => assert_eq!((actor_rate, critic_rate), (0.01, 0.001)),
            other => panic!("{other:?}"),
        }
        let slow_actor = fast_actor.with_actor_rate(0.0001).with_strict(true);
        assert!(slow_actor.check().is_ok());
    }

    #[test]
    fn serde_round_trip_and_validation_on_load() {
        let valid = FaclParams::default().with_gamma(0.5).check().unwrap();
        let json = serde_json::to_string(&valid).unwrap();
        let back: FaclValidParams = serde_json::from_str(&json).unwrap();
        assert_eq!(back, valid);
        let partial: FaclParams = serde_json::from_str(r#"{"sigma": 0.5}"#).unwrap();
        assert_eq!(partial, FaclParams::default().with_sigma(0.5));
        let bad = serde_json::from_str::<FaclValidParams>(r#"{"gamma": 2.0}"#);
        assert!(bad.unwrap_err().to_string().contains("gamma"));
        let bad = serde_json::from_str::<FaclValidParams>(r#"{"lambda": 1.5}"#);
        assert!(bad.unwrap_err().to_string().contains("lambda"));
        assert!(serde_json::from_str::<FaclParams>(r#"{"gama": 0.5}"#).is_err());
        assert!(serde_json::from_str::<FaclParams>(r#"{"trace": "dutch"}"#).is_err());
    }

    #[test]
    fn one_step_params_serialise_as_before_traces_existed() {
        // The form written before `lambda` and `trace` existed, field for field.
        let old =
            r#"{"critic_rate":0.001,"actor_rate":0.001,"gamma":0.93,"sigma":0.02,"strict":false}"#;
        assert_eq!(serde_json::to_string(&FaclParams::paper()).unwrap(), old);
        let back: FaclValidParams = serde_json::from_str(old).unwrap();
        assert_eq!(back, FaclValidParams::default());
        assert_eq!(back.trace(), TraceKind::None);
    }

    #[test]
    fn traced_params_round_trip_with_their_trace_fields() {
        for params in [
            FaclParams::default()
                .with_trace(TraceKind::Replacing)
                .with_lambda(0.97),
            FaclParams::default().with_trace(TraceKind::Accumulating),
            // Without traces, a lambda that is not the default is kept too.
            FaclParams::default().with_lambda(0.3),
        ] {
            let valid = params.check().unwrap();
            let json = serde_json::to_string(&valid).unwrap();
            assert!(json.contains("lambda"), "{json}");
            assert_eq!(json.contains("trace"), params.trace != TraceKind::None);
            let back: FaclValidParams = serde_json::from_str(&json).unwrap();
            assert_eq!(back, valid);
        }
        let json = serde_json::to_string(
            &FaclParams::default()
                .with_trace(TraceKind::Replacing)
                .with_lambda(0.97),
        )
        .unwrap();
        assert!(
            json.ends_with(r#""lambda":0.97,"trace":"replacing"}"#),
            "{json}"
        );
    }
}
