//! The text forms of the sweeps' keys: a key is its id (`dv05`, `s3`), read back
//! only if it writes the same id, and serialised as that id; the short names of
//! methods and the scores that may be infinite.

/// The text of a key that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{id}` is not a run of {sweep}")]
pub struct UnknownKey {
    /// The text.
    pub id: String,
    /// The sweep it was read for.
    pub sweep: &'static str,
}

/// The key read from `id`, if it writes `id` back exactly: the common end of the
/// keys' `FromStr`, so that every run has one id (`dv05`, `s3`; not `dv5`, `s03`).
pub(crate) fn canonical<K: std::fmt::Display>(
    id: &str,
    sweep: &'static str,
    parsed: Option<K>,
) -> Result<K, UnknownKey> {
    parsed
        .filter(|k| k.to_string() == id)
        .ok_or_else(|| UnknownKey {
            id: id.to_owned(),
            sweep,
        })
}

/// Serialises a key as its id (`Display`) and reads it back with `FromStr`.
macro_rules! key_as_id {
    ($key:ty) => {
        impl serde::Serialize for $key {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_str(self)
            }
        }

        impl<'de> serde::Deserialize<'de> for $key {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let id = String::deserialize(d)?;
                id.parse().map_err(serde::de::Error::custom)
            }
        }
    };
}
pub(crate) use key_as_id;

/// `rest` after `prefix`, where `prefix` is one of `options` (named by `name`)
/// followed by `separator`: the parsing step of the keys' `FromStr`.
pub(crate) fn strip_one<'a, T: Copy>(
    text: &'a str,
    options: &[T],
    name: impl Fn(T) -> &'static str,
    separator: &str,
) -> Option<(T, &'a str)> {
    options.iter().find_map(|&option| {
        text.strip_prefix(name(option))
            .and_then(|rest| rest.strip_prefix(separator))
            .map(|rest| (option, rest))
    })
}

/// Serialises a [`Method`](sk_facl::Method) as its short name (`kc`, `sk-facl`,
/// `facl-los`, `facl-abs`), as the summaries show it.
pub(crate) mod method_name {
    use serde::{Deserialize, Deserializer, Serializer};
    use sk_facl::{FaclBase, Method};

    /// Every method, in the summaries' order.
    pub(crate) const ALL: [Method; 4] = [
        Method::KnowledgeControl,
        Method::SkFacl,
        Method::Facl(FaclBase::LineOfSight),
        Method::Facl(FaclBase::Absolute),
    ];

    /// The method of a short name.
    pub(crate) fn parse(name: &str) -> Option<Method> {
        ALL.into_iter().find(|m| m.name() == name)
    }

    pub(crate) fn serialize<S: Serializer>(method: &Method, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(method.name())
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Method, D::Error> {
        let name = String::deserialize(d)?;
        parse(&name).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown method `{name}`; expected kc, sk-facl, facl-los or facl-abs"
            ))
        })
    }
}

/// Serialises an `f64` as JSON does (a non-finite number as `null`) and reads
/// `null` back as infinity: the scores of a candidate that diverged.
pub(crate) mod null_as_infinity {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub(crate) fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        x.serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_names_round_trip() {
        for method in method_name::ALL {
            assert_eq!(method_name::parse(method.name()), Some(method));
        }
        assert_eq!(method_name::parse("facl"), None);
    }
}
