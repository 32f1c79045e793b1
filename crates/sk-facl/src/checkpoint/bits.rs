//! Serde of `f64` values as the hexadecimal of their bits: exact for every value
//! (NaN payloads, signed zeros and infinities included).

use serde::{Deserialize, Deserializer, Serializer, de::Error as _};

/// The two hexadecimal digits of every byte.
const DIGITS: [[u8; 2]; 256] = {
    const HEX: &[u8; 16] = b"0123456789abcdef";
    let mut table = [[0u8; 2]; 256];
    let mut i = 0;
    while i < 256 {
        table[i] = [HEX[i >> 4], HEX[i & 15]];
        i += 1;
    }
    table
};

pub(crate) fn encode(values: &[f64]) -> String {
    let mut s = Vec::with_capacity(16 * values.len());
    for v in values {
        for byte in v.to_bits().to_be_bytes() {
            s.extend_from_slice(&DIGITS[usize::from(byte)]);
        }
    }
    // Only ASCII digits were written.
    String::from_utf8(s).unwrap_or_default()
}

pub(crate) fn decode(s: &str) -> Option<Vec<f64>> {
    if !s.len().is_multiple_of(16) || !s.is_ascii() {
        return None;
    }
    (0..s.len() / 16)
        .map(|i| {
            u64::from_str_radix(&s[16 * i..16 * i + 16], 16)
                .ok()
                .map(f64::from_bits)
        })
        .collect()
}

pub(crate) mod vec {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&encode(v))
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let s = String::deserialize(d)?;
        decode(&s).ok_or_else(|| D::Error::custom("not a list of 16-digit hexadecimal bits"))
    }
}

pub(crate) mod vecs {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(v: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|x| encode(x)))
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<f64>>, D::Error> {
        let v = Vec::<String>::deserialize(d)?;
        v.iter()
            .map(|s| {
                decode(s).ok_or_else(|| D::Error::custom("not a list of 16-digit hexadecimal bits"))
            })
            .collect()
    }
}

/// An optional list of values.
pub(crate) mod opt {
    use serde::{Deserialize, Deserializer, Serializer, de::Error as _};

    #[allow(clippy::ref_option, reason = "serde's `with` passes a reference")]
    pub(crate) fn serialize<S: Serializer>(v: &Option<Vec<f64>>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => s.serialize_some(&super::encode(v)),
            None => s.serialize_none(),
        }
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<Vec<f64>>, D::Error> {
        Option::<String>::deserialize(d)?
            .map(|s| {
                super::decode(&s)
                    .ok_or_else(|| D::Error::custom("not a list of 16-digit hexadecimal bits"))
            })
            .transpose()
    }
}

/// A list of optional lists of values.
pub(crate) mod opt_vecs {
    use serde::{Deserialize, Deserializer, Serializer, de::Error as _};

    pub(crate) fn serialize<S: Serializer>(
        v: &[Option<Vec<f64>>],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|x| x.as_deref().map(super::encode)))
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<Option<Vec<f64>>>, D::Error> {
        Vec::<Option<String>>::deserialize(d)?
            .iter()
            .map(|x| {
                x.as_deref()
                    .map(|s| {
                        super::decode(s)
                            .ok_or_else(|| D::Error::custom("not a list of hexadecimal bits"))
                    })
                    .transpose()
            })
            .collect()
    }
}
