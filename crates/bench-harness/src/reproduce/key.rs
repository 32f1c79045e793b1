//! The case a run of the reproduction belongs to, and the key of every run (its
//! id, as `runs/<id>.json` names it).

use crate::common::scenarios::two_turns;
use crate::sweep::{UnknownKey, canonical, key_as_id, strip_one};
use serde::{Deserialize, Serialize};
use sk_facl::{FaclBase, LearningConfig, Method};
use skfacl_pursuit_game::{DvReading, Scenario};

/// The case a run belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Case {
    /// Case 1 (Figs. 9, 10): knowledge control.
    Case1,
    /// Case 2 (Figs. 11-15): the straight evader, Delta v = 30 %.
    Case2,
    /// Case 3 (Fig. 16): the smart evader.
    Case3,
    /// The Delta v sweep of Fig. 17.
    Fig17,
}

impl Case {
    /// `case1`, `case2`, `case3` or `fig17`.
    pub fn name(self) -> &'static str {
        match self {
            Case::Case1 => "case1",
            Case::Case2 => "case2",
            Case::Case3 => "case3",
            Case::Fig17 => "fig17",
        }
    }
}

/// One run of the reproduction. Its text form (`case2-actuation-sk-facl-paper-s0`)
/// is the run's id, the stem of its files and its `id` in `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReproduceKey {
    /// Case 1, knowledge control, without the speed error or with Delta v = 30 %.
    Case1Kc {
        /// Delta v = 30 % (actuation).
        speed_error: bool,
    },
    /// Case 2, knowledge control under one Delta v reading.
    Case2Kc {
        /// The reading.
        reading: DvReading,
    },
    /// Case 2, a learning method.
    Case2 {
        /// The Delta v reading.
        reading: DvReading,
        /// The method (SK-FACL or pure FACL).
        method: Method,
        /// The learning configuration.
        config: ConfigName,
        /// The learning seed.
        seed: u64,
    },
    /// Case 3, knowledge control.
    Case3Kc,
    /// Case 3, SK-FACL.
    Case3 {
        /// The learning configuration.
        config: ConfigName,
        /// The learning seed.
        seed: u64,
    },
    /// Case 3 under one reading of the turning evader (see [`crate::case3`]): one
    /// policy, one learning seed.
    Case3Turn {
        /// The smart or the scripted reading.
        reading: TurnReading,
        /// Knowledge control, SK-FACL with or without the guard, or pure FACL.
        policy: TurnPolicy,
        /// The learning seed (0 for knowledge control).
        seed: u64,
    },
    /// Fig. 17, knowledge control at one Delta v from one perturbed start.
    Fig17Kc {
        /// Delta v in percent of v_p.
        dv_percent: u32,
        /// The perturbed start.
        seed: u64,
    },
    /// Fig. 17, SK-FACL at Delta v = 30 % from one perturbed start.
    Fig17SkFacl {
        /// The learning configuration.
        config: ConfigName,
        /// The perturbed start, also the learning seed.
        seed: u64,
    },
}

impl ReproduceKey {
    /// The case the run belongs to.
    pub fn case(self) -> Case {
        match self {
            ReproduceKey::Case1Kc { .. } => Case::Case1,
            ReproduceKey::Case2Kc { .. } | ReproduceKey::Case2 { .. } => Case::Case2,
            ReproduceKey::Case3Kc | ReproduceKey::Case3 { .. } | ReproduceKey::Case3Turn { .. } => {
                Case::Case3
            }
            ReproduceKey::Fig17Kc { .. } | ReproduceKey::Fig17SkFacl { .. } => Case::Fig17,
        }
    }

    /// The learning configuration, for a learning run.
    pub fn config(self) -> Option<ConfigName> {
        match self {
            ReproduceKey::Case2 { config, .. }
            | ReproduceKey::Case3 { config, .. }
            | ReproduceKey::Fig17SkFacl { config, .. } => Some(config),
            ReproduceKey::Case3Turn { policy, .. } => policy.config(),
            _ => None,
        }
    }
}

pub(super) const READINGS: [DvReading; 3] = [
    DvReading::Actuation,
    DvReading::EstimateOwn,
    DvReading::EstimateEvader,
];

pub(super) const LEARNING_METHODS: [Method; 3] = [
    Method::SkFacl,
    Method::Facl(FaclBase::LineOfSight),
    Method::Facl(FaclBase::Absolute),
];

impl std::fmt::Display for ReproduceKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            ReproduceKey::Case1Kc { speed_error } => {
                write!(f, "case1-kc-dv{}", if speed_error { 30 } else { 0 })
            }
            ReproduceKey::Case2Kc { reading } => write!(f, "case2-{}-kc", reading_tag(reading)),
            ReproduceKey::Case2 {
                reading,
                method,
                config,
                seed,
            } => write!(
                f,
                "case2-{}-{}-{}-s{seed}",
                reading_tag(reading),
                method.name(),
                config.name()
            ),
            ReproduceKey::Case3Kc => f.write_str("case3-kc"),
            ReproduceKey::Case3 { config, seed } => {
                write!(f, "case3-sk-facl-{}-s{seed}", config.name())
            }
            ReproduceKey::Case3Turn {
                reading,
                policy,
                seed,
            } => write!(f, "case3-{}-{}-s{seed}", reading.name(), policy.name()),
            ReproduceKey::Fig17Kc { dv_percent, seed } => {
                write!(f, "fig17-kc-dv{dv_percent:02}-s{seed}")
            }
            ReproduceKey::Fig17SkFacl { config, seed } => {
                write!(f, "fig17-sk-facl-{}-dv30-s{seed}", config.name())
            }
        }
    }
}

impl std::str::FromStr for ReproduceKey {
    type Err = UnknownKey;

    fn from_str(id: &str) -> Result<Self, UnknownKey> {
        let seed = |s: &str| s.parse::<u64>().ok();
        let config = |s| strip_one(s, &ConfigName::ALL, ConfigName::name, "-");
        let key = match id {
            "case1-kc-dv0" => Some(ReproduceKey::Case1Kc { speed_error: false }),
            "case1-kc-dv30" => Some(ReproduceKey::Case1Kc { speed_error: true }),
            "case3-kc" => Some(ReproduceKey::Case3Kc),
            _ => {
                if let Some(rest) = id.strip_prefix("case2-") {
                    strip_one(rest, &READINGS, reading_tag, "-").and_then(|(reading, rest)| {
                        if rest == "kc" {
                            return Some(ReproduceKey::Case2Kc { reading });
                        }
                        let (method, rest) = strip_one(rest, &LEARNING_METHODS, |m| m.name(), "-")?;
                        let (config, rest) = config(rest)?;
                        Some(ReproduceKey::Case2 {
                            reading,
                            method,
                            config,
                            seed: seed(rest.strip_prefix('s')?)?,
                        })
                    })
                } else if let Some((reading, rest)) = id
                    .strip_prefix("case3-")
                    .and_then(|rest| strip_one(rest, &TurnReading::ALL, TurnReading::name, "-"))
                {
                    strip_one(rest, &TurnPolicy::ALL, TurnPolicy::name, "-").and_then(
                        |(policy, rest)| {
                            Some(ReproduceKey::Case3Turn {
                                reading,
                                policy,
                                seed: seed(rest.strip_prefix('s')?)?,
                            })
                        },
                    )
                } else if let Some(rest) = id.strip_prefix("case3-sk-facl-") {
                    config(rest).and_then(|(config, rest)| {
                        Some(ReproduceKey::Case3 {
                            config,
                            seed: seed(rest.strip_prefix('s')?)?,
                        })
                    })
                } else if let Some(rest) = id.strip_prefix("fig17-kc-dv") {
                    rest.split_once("-s").and_then(|(dv, s)| {
                        Some(ReproduceKey::Fig17Kc {
                            dv_percent: dv.parse().ok()?,
                            seed: seed(s)?,
                        })
                    })
                } else if let Some(rest) = id.strip_prefix("fig17-sk-facl-") {
                    config(rest).and_then(|(config, rest)| {
                        Some(ReproduceKey::Fig17SkFacl {
                            config,
                            seed: seed(rest.strip_prefix("dv30-s")?)?,
                        })
                    })
                } else {
                    None
                }
            }
        };
        // Only the canonical spelling (`dv05`, `s3`): one id per run.
        canonical(id, "reproduce", key)
    }
}

key_as_id!(ReproduceKey);

/// Which learning configuration a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConfigName {
    /// The paper's hyperparameters and eq. (25) ([`LearningConfig::paper`]).
    Paper,
    /// The project's default ([`LearningConfig::project_default`]).
    Default,
}

impl ConfigName {
    /// Both, in the summaries' order.
    pub const ALL: [ConfigName; 2] = [ConfigName::Paper, ConfigName::Default];

    /// The configuration.
    pub fn config(self) -> LearningConfig {
        match self {
            ConfigName::Paper => LearningConfig::paper(),
            ConfigName::Default => LearningConfig::project_default(),
        }
    }

    /// `paper` or `default`.
    pub fn name(self) -> &'static str {
        match self {
            ConfigName::Paper => "paper",
            ConfigName::Default => "default",
        }
    }
}

/// A reading of Case 3's turning evader.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TurnReading {
    /// The reactive evader of [`Scenario::case3`]: it swerves when a pursuer comes
    /// close.
    Smart,
    /// [`two_turns`]: turns at 35 s and 60 s whatever the pursuers do.
    Scripted,
}

impl TurnReading {
    /// Both readings, in the order of the summaries.
    pub const ALL: [TurnReading; 2] = [TurnReading::Smart, TurnReading::Scripted];

    /// `smart` or `scripted` (in run ids).
    pub fn name(self) -> &'static str {
        match self {
            TurnReading::Smart => "smart",
            TurnReading::Scripted => "scripted",
        }
    }

    /// What the reading is, for people.
    pub fn label(self) -> &'static str {
        match self {
            TurnReading::Smart => "smart evader",
            TurnReading::Scripted => "two scripted turns",
        }
    }

    /// The scenario.
    pub fn scenario(self) -> Scenario {
        match self {
            TurnReading::Smart => Scenario::case3(),
            TurnReading::Scripted => two_turns(),
        }
    }
}

/// A policy of Case 3's turning readings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TurnPolicy {
    /// Knowledge control.
    Kc,
    /// SK-FACL trained with the default guard ([`GuardParams::default`](sk_facl::GuardParams::default)).
    SkFaclGuarded,
    /// SK-FACL as trained.
    SkFacl,
    /// Pure FACL, line-of-sight base.
    FaclLos,
    /// Pure FACL, absolute base.
    FaclAbs,
}

impl TurnPolicy {
    /// Every policy, in the order of the summaries (a name that another starts
    /// with comes after it, so ids read back).
    pub const ALL: [TurnPolicy; 5] = [
        TurnPolicy::Kc,
        TurnPolicy::SkFaclGuarded,
        TurnPolicy::SkFacl,
        TurnPolicy::FaclLos,
        TurnPolicy::FaclAbs,
    ];

    /// In run ids: `kc`, `sk-facl-guarded`, `sk-facl`, `facl-los`, `facl-abs`.
    pub fn name(self) -> &'static str {
        match self {
            TurnPolicy::Kc => "kc",
            TurnPolicy::SkFaclGuarded => "sk-facl-guarded",
            TurnPolicy::SkFacl => "sk-facl",
            TurnPolicy::FaclLos => "facl-los",
            TurnPolicy::FaclAbs => "facl-abs",
        }
    }

    /// What the policy is, for people.
    pub fn label(self) -> &'static str {
        match self {
            TurnPolicy::Kc => "knowledge control",
            TurnPolicy::SkFaclGuarded => "SK-FACL, guarded",
            TurnPolicy::SkFacl => "SK-FACL, unguarded",
            TurnPolicy::FaclLos => "FACL, line-of-sight base",
            TurnPolicy::FaclAbs => "FACL, absolute base",
        }
    }

    /// The method.
    pub fn method(self) -> Method {
        match self {
            TurnPolicy::Kc => Method::KnowledgeControl,
            TurnPolicy::SkFaclGuarded | TurnPolicy::SkFacl => Method::SkFacl,
            TurnPolicy::FaclLos => Method::Facl(FaclBase::LineOfSight),
            TurnPolicy::FaclAbs => Method::Facl(FaclBase::Absolute),
        }
    }

    /// The learning configuration: the project default, for a learning policy.
    pub fn config(self) -> Option<ConfigName> {
        self.method().learns().then_some(ConfigName::Default)
    }
}

pub(super) fn reading_tag(reading: DvReading) -> &'static str {
    match reading {
        DvReading::Actuation => "actuation",
        DvReading::EstimateOwn => "estimate-own",
        DvReading::EstimateEvader => "estimate-evader",
    }
}

/// The seed of a key (0 for the runs without one): with it, "every seed of this
/// run" is an equality of keys.
pub(super) fn seed_of(key: ReproduceKey) -> u64 {
    match key {
        ReproduceKey::Case2 { seed, .. }
        | ReproduceKey::Case3 { seed, .. }
        | ReproduceKey::Case3Turn { seed, .. }
        | ReproduceKey::Fig17Kc { seed, .. }
        | ReproduceKey::Fig17SkFacl { seed, .. } => seed,
        ReproduceKey::Case1Kc { .. } | ReproduceKey::Case2Kc { .. } | ReproduceKey::Case3Kc => 0,
    }
}
