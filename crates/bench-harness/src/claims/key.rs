//! What each run of the claims study is for, and its key.

use crate::sweep::{UnknownKey, canonical, key_as_id, method_name, strip_one};
use serde::{Deserialize, Serialize};
use sk_facl::{FaclBase, Method};

/// What a learning run of the study is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Experiment {
    /// SK-FACL for the long run: does it converge and stay?
    Stability,
    /// Pure FACL for the convergence length: how much later does it get there?
    Acceleration,
    /// SK-FACL at Delta v = 0: does it leave knowledge control's result alone?
    Dv0,
}

impl Experiment {
    /// `stability`, `acceleration` or `dv0`.
    pub fn name(self) -> &'static str {
        match self {
            Experiment::Stability => "stability",
            Experiment::Acceleration => "acceleration",
            Experiment::Dv0 => "dv0",
        }
    }
}

/// One run of the claims study; its id is `claims-kc`, `claims-kc-dv0`,
/// `claims-stability-sk-facl-s0`, `claims-acceleration-facl-los-s0`,
/// `claims-dv0-sk-facl-s0` or `claims-generalisation-sk-facl`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClaimsKey {
    /// Knowledge control on Case 2 (the targets' reference), or at Delta v = 0.
    Kc {
        /// Delta v = 30 % (Case 2); otherwise 0.
        speed_error: bool,
    },
    /// SK-FACL, long run.
    Stability {
        /// The learning seed.
        seed: u64,
    },
    /// Pure FACL over `base`.
    Acceleration {
        /// The base.
        base: FaclBase,
        /// The learning seed.
        seed: u64,
    },
    /// SK-FACL at Delta v = 0.
    Dv0 {
        /// The learning seed.
        seed: u64,
    },
    /// Trained on random starts, evaluated on held-out ones.
    Generalisation {
        /// The method.
        method: Method,
    },
}

impl ClaimsKey {
    /// The experiment and method of a learning run.
    pub fn learning(self) -> Option<(Experiment, Method, u64)> {
        match self {
            ClaimsKey::Stability { seed } => Some((Experiment::Stability, Method::SkFacl, seed)),
            ClaimsKey::Acceleration { base, seed } => {
                Some((Experiment::Acceleration, Method::Facl(base), seed))
            }
            ClaimsKey::Dv0 { seed } => Some((Experiment::Dv0, Method::SkFacl, seed)),
            ClaimsKey::Kc { .. } | ClaimsKey::Generalisation { .. } => None,
        }
    }
}

const EXPERIMENTS: [Experiment; 3] = [
    Experiment::Stability,
    Experiment::Acceleration,
    Experiment::Dv0,
];

impl std::fmt::Display for ClaimsKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            ClaimsKey::Kc { speed_error: true } => f.write_str("claims-kc"),
            ClaimsKey::Kc { speed_error: false } => f.write_str("claims-kc-dv0"),
            ClaimsKey::Generalisation { method } => {
                write!(f, "claims-generalisation-{}", method.name())
            }
            key => match key.learning() {
                Some((experiment, method, seed)) => {
                    write!(f, "claims-{}-{}-s{seed}", experiment.name(), method.name())
                }
                None => Ok(()),
            },
        }
    }
}

impl std::str::FromStr for ClaimsKey {
    type Err = UnknownKey;

    fn from_str(id: &str) -> Result<Self, UnknownKey> {
        let parse = || -> Option<ClaimsKey> {
            match id {
                "claims-kc" => return Some(ClaimsKey::Kc { speed_error: true }),
                "claims-kc-dv0" => return Some(ClaimsKey::Kc { speed_error: false }),
                _ => {}
            }
            let rest = id.strip_prefix("claims-")?;
            if let Some(name) = rest.strip_prefix("generalisation-") {
                return Some(ClaimsKey::Generalisation {
                    method: method_name::parse(name)?,
                });
            }
            let (experiment, rest) = strip_one(rest, &EXPERIMENTS, Experiment::name, "-")?;
            let (method, seed) = strip_one(rest, &method_name::ALL, |m| m.name(), "-s")?;
            let seed = seed.parse().ok()?;
            match (experiment, method) {
                (Experiment::Stability, Method::SkFacl) => Some(ClaimsKey::Stability { seed }),
                (Experiment::Acceleration, Method::Facl(base)) => {
                    Some(ClaimsKey::Acceleration { base, seed })
                }
                (Experiment::Dv0, Method::SkFacl) => Some(ClaimsKey::Dv0 { seed }),
                _ => None,
            }
        };
        canonical(id, "claims", parse())
    }
}

key_as_id!(ClaimsKey);
