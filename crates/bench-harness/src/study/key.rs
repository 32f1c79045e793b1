//! The study's runs: their methods and keys.

use super::reading::{
    BONUS_TERMS, Eq25Reading, LOCAL_TERMS, TIMINGS, bonus_name, local_name, timing_name,
};
use crate::sweep::{UnknownKey, canonical, key_as_id, strip_one};
use sk_facl::{FaclBase, Method};

/// The methods of the study that learn.
pub(super) const METHODS: [Method; 3] = [
    Method::SkFacl,
    Method::Facl(FaclBase::LineOfSight),
    Method::Facl(FaclBase::Absolute),
];

/// One run of the study; its id is `eq25-kc` or
/// `eq25-corrected-exp-bonus-every-step-sk-facl-s0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StudyKey {
    /// Knowledge control (which does not learn: one run for every checkpoint).
    Kc,
    /// A learning method under one reading.
    Learn {
        /// The reading of eq. (25).
        reading: Eq25Reading,
        /// The method.
        method: Method,
        /// The learning seed.
        seed: u64,
    },
}

impl std::fmt::Display for StudyKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            StudyKey::Kc => f.write_str("eq25-kc"),
            StudyKey::Learn {
                reading,
                method,
                seed,
            } => write!(
                f,
                "eq25-{}-{}-{}-{}-s{seed}",
                local_name(reading.local),
                bonus_name(reading.bonus),
                timing_name(reading.global),
                method.name()
            ),
        }
    }
}

impl std::str::FromStr for StudyKey {
    type Err = UnknownKey;

    fn from_str(id: &str) -> Result<Self, UnknownKey> {
        let parse = || -> Option<StudyKey> {
            if id == "eq25-kc" {
                return Some(StudyKey::Kc);
            }
            let rest = id.strip_prefix("eq25-")?;
            let (local, rest) = strip_one(rest, &LOCAL_TERMS, local_name, "-")?;
            let (bonus, rest) = strip_one(rest, &BONUS_TERMS, bonus_name, "-")?;
            let (global, rest) = strip_one(rest, &TIMINGS, timing_name, "-")?;
            let (method, rest) = strip_one(rest, &METHODS, |m| m.name(), "-s")?;
            Some(StudyKey::Learn {
                reading: Eq25Reading {
                    local,
                    bonus,
                    global,
                },
                method,
                seed: rest.parse().ok()?,
            })
        };
        canonical(id, "study", parse())
    }
}

key_as_id!(StudyKey);
