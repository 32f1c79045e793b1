//! Serde shapes of the validated types: deserialising goes through the same
//! constructors as code does, so an invalid file is a typed error, not a bad value.
//!
//! Each validated type is written as its spec and read back through `TryFrom`
//! (`serde_through_spec!`, serde's `into` / `try_from` written out once); the
//! specs are private, so they are no part of the API.

use nalgebra::Point2;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::{
    Apollonius, ApolloniusCircle, ApolloniusEvasion, CaptureCone, Error, Fixed,
    ProportionalNavigation,
};

/// `Apollonius` on disk: `{ "lead_time": null | seconds }`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ApolloniusSpec {
    #[serde(default)]
    lead_time: Option<f64>,
}

impl TryFrom<ApolloniusSpec> for Apollonius {
    type Error = Error;
    fn try_from(spec: ApolloniusSpec) -> Result<Self, Error> {
        spec.lead_time.map_or(Ok(Self::new()), Self::with_lead_time)
    }
}

impl From<Apollonius> for ApolloniusSpec {
    fn from(law: Apollonius) -> Self {
        Self {
            lead_time: law.lead_time(),
        }
    }
}

/// A validated type stored on disk as its one `f64` field, `{ "<field>": value }`,
/// and checked again by its `new` on load.
macro_rules! one_field_spec {
    ($(#[$doc:meta])* $spec:ident for $value:ident { $field:ident: $getter:ident }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $spec {
            $field: f64,
        }

        impl TryFrom<$spec> for $value {
            type Error = Error;
            fn try_from(spec: $spec) -> Result<Self, Error> {
                Self::new(spec.$field)
            }
        }

        impl From<$value> for $spec {
            fn from(value: $value) -> Self {
                Self {
                    $field: value.$getter(),
                }
            }
        }
    };
}

one_field_spec! {
    /// `ProportionalNavigation` on disk: `{ "gain": N }`.
    ProportionalNavigationSpec for ProportionalNavigation { gain: gain }
}

one_field_spec! {
    /// `Fixed` on disk: `{ "heading": radians }`.
    FixedSpec for Fixed { heading: angle }
}

one_field_spec! {
    /// `CaptureCone` on disk: `{ "zeta": ratio }`.
    ConeSpec for CaptureCone { zeta: zeta }
}

one_field_spec! {
    /// `ApolloniusEvasion` on disk: `{ "margin": distance }` (the deadline is not
    /// stored).
    EvasionSpec for ApolloniusEvasion { margin: margin }
}

/// `ApolloniusCircle` on disk: its inputs; the locus is recomputed on load.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    pursuer: Point2<f64>,
    evader: Point2<f64>,
    zeta: f64,
}

impl TryFrom<CircleSpec> for ApolloniusCircle {
    type Error = Error;
    fn try_from(spec: CircleSpec) -> Result<Self, Error> {
        Self::new(spec.pursuer, spec.evader, spec.zeta)
    }
}

impl From<ApolloniusCircle> for CircleSpec {
    fn from(circle: ApolloniusCircle) -> Self {
        Self {
            pursuer: circle.pursuer(),
            evader: circle.evader(),
            zeta: circle.zeta(),
        }
    }
}

/// Implements `Serialize` and `Deserialize` for each validated type through its spec:
/// written as the spec, read as the spec and checked by the spec's `TryFrom` (what
/// serde's `#[serde(into = "Spec", try_from = "Spec")]` generates, in one place).
macro_rules! serde_through_spec {
    ($($value:ty => $spec:ty),* $(,)?) => {
        $(
            impl Serialize for $value {
                fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                    <$spec>::from(*self).serialize(serializer)
                }
            }

            impl<'de> Deserialize<'de> for $value {
                fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                    let spec = <$spec>::deserialize(deserializer)?;
                    Self::try_from(spec).map_err(serde::de::Error::custom)
                }
            }
        )*
    };
}

serde_through_spec! {
    Apollonius => ApolloniusSpec,
    ApolloniusCircle => CircleSpec,
    ApolloniusEvasion => EvasionSpec,
    CaptureCone => ConeSpec,
    Fixed => FixedSpec,
    ProportionalNavigation => ProportionalNavigationSpec,
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::value::{Error as ValueError, MapDeserializer};

    fn from_pairs<T: for<'de> Deserialize<'de>>(
        pairs: Vec<(&'static str, f64)>,
    ) -> Result<T, ValueError> {
        T::deserialize(MapDeserializer::new(pairs.into_iter()))
    }

    #[test]
    fn laws_are_validated_on_load() {
        let pn: ProportionalNavigation = from_pairs(vec![("gain", 3.0)]).unwrap();
        assert_eq!(pn.gain(), 3.0);
        let err = from_pairs::<ProportionalNavigation>(vec![("gain", -3.0)]).unwrap_err();
        assert!(
            err.to_string().contains("gain N must be finite and > 0"),
            "{err}"
        );

        let fixed: Fixed = from_pairs(vec![("heading", 1.0)]).unwrap();
        assert_eq!(fixed.angle(), 1.0);
        assert!(from_pairs::<Fixed>(vec![("heading", f64::NAN)]).is_err());

        // serde's value deserializers cannot feed an Option field, so the optional
        // lead time is checked through the same TryFrom `Deserialize` calls.
        let law = Apollonius::try_from(ApolloniusSpec {
            lead_time: Some(2.0),
        })
        .unwrap();
        assert_eq!(law.lead_time(), Some(2.0));
        let err = Apollonius::try_from(ApolloniusSpec {
            lead_time: Some(-2.0),
        })
        .unwrap_err();
        assert!(err.to_string().contains("lead_time"), "{err}");
        let default: Apollonius = from_pairs(vec![]).unwrap();
        assert_eq!(default.lead_time(), None);

        let cone: CaptureCone = from_pairs(vec![("zeta", 0.5)]).unwrap();
        assert_eq!(cone.zeta(), 0.5);
        assert!(from_pairs::<CaptureCone>(vec![("zeta", -0.5)]).is_err());
        assert!(from_pairs::<Fixed>(vec![("heading", 1.0), ("extra", 2.0)]).is_err());
    }

    #[test]
    fn specs_round_trip_through_into() {
        let spec = ProportionalNavigationSpec::from(ProportionalNavigation::new(4.0).unwrap());
        let back = ProportionalNavigation::try_from(spec).unwrap();
        assert_eq!(back.gain(), 4.0);
        let circle =
            ApolloniusCircle::new(Point2::new(1.0, 2.0), Point2::new(-3.0, 0.5), 0.8).unwrap();
        let again = ApolloniusCircle::try_from(CircleSpec::from(circle)).unwrap();
        assert_eq!(again, circle);
    }
}
