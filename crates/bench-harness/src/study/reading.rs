//! The readings of eq. (25) that the study compares.

use serde::{Deserialize, Serialize};
use sk_facl::{BonusTerm, GlobalTiming, LocalTerm, PaperRewardParams};

/// One reading of eq. (25): the sign of the local term, the form of the bonus and
/// when the global terms enter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Eq25Reading {
    /// The local term.
    pub local: LocalTerm,
    /// The bonus.
    pub bonus: BonusTerm,
    /// The timing of the global terms.
    pub global: GlobalTiming,
}

pub(super) const LOCAL_TERMS: [LocalTerm; 2] = [LocalTerm::Corrected, LocalTerm::Printed];
pub(super) const BONUS_TERMS: [BonusTerm; 2] = [BonusTerm::Exponential, BonusTerm::Printed];
pub(super) const TIMINGS: [GlobalTiming; 2] = [GlobalTiming::EveryStep, GlobalTiming::EpisodeEnd];

pub(super) fn local_name(local: LocalTerm) -> &'static str {
    match local {
        LocalTerm::Corrected => "corrected",
        LocalTerm::Printed => "printed",
    }
}

pub(super) fn bonus_name(bonus: BonusTerm) -> &'static str {
    match bonus {
        BonusTerm::Exponential => "exp-bonus",
        BonusTerm::Printed => "linear-bonus",
    }
}

pub(super) fn timing_name(timing: GlobalTiming) -> &'static str {
    match timing {
        GlobalTiming::EveryStep => "every-step",
        GlobalTiming::EpisodeEnd => "episode-end",
    }
}

impl Eq25Reading {
    /// The reward of this reading, with the paper's coefficients.
    pub fn params(self) -> PaperRewardParams {
        PaperRewardParams {
            local: self.local,
            bonus: self.bonus,
            global: self.global,
            ..PaperRewardParams::default()
        }
    }

    /// `corrected/exp-bonus/every-step`, as the tables show it.
    pub fn name(self) -> String {
        format!(
            "{}/{}/{}",
            local_name(self.local),
            bonus_name(self.bonus),
            timing_name(self.global)
        )
    }
}

/// Every reading of eq. (25): local-term sign x bonus form x timing of the global
/// terms.
pub fn eq25_readings() -> Vec<Eq25Reading> {
    let mut out = Vec::new();
    for local in LOCAL_TERMS {
        for bonus in BONUS_TERMS {
            for global in TIMINGS {
                out.push(Eq25Reading {
                    local,
                    bonus,
                    global,
                });
            }
        }
    }
    out
}
