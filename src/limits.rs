//! The limits of a command, checked before any work starts: simulated steps, bytes
//! of records, and the estimate of a command's work.

use crate::output::Failure;
use skfacl_pursuit_game::{Pose, PursuerMetrics};

/// The limits and the broken-pipe rule, printed after `skfacl --help` (README.md,
/// "Limits and pipes", says the same).
pub(crate) const LIMITS_HELP: &str = "Limits, checked before any work starts: at most 10^7 steps per episode \
(horizon / dt), 10^10 simulated steps per command (training, evaluations, sweeps) and an \
estimated 2 GiB of recorded trajectories, curves and evaluations; beyond them a command \
fails with a one-line error naming the option. A closed standard output (`| head`) ends \
any command quietly with exit status 0.";

/// At most this many simulated steps per command, training, evaluations and sweeps
/// together: 14 to 33 times the defaults of `reproduce`, `study` and `claims`
/// (3-8 * 10^8 steps), roughly half an hour on 2 cores at the measured rate.
pub(crate) const MAX_TOTAL_STEPS: u128 = 10_000_000_000;

/// At most this much memory, estimated, for what a command records and keeps
/// (trajectories, learning curves, evaluations and their CSV or JSON text).
pub(crate) const MAX_RECORD_BYTES: u128 = 2 << 30;

/// Bytes of one number written as text: a shortest round-trip `f64` has at most
/// 24 characters, plus its separator.
pub(crate) const NUMBER_TEXT: u128 = 25;

/// `a * b * ...`, saturating: the estimates compare with the limits, never wrap.
pub(crate) fn product(factors: &[u128]) -> u128 {
    factors.iter().fold(1, |acc, &f| acc.saturating_mul(f))
}

/// The work a command is asked for, summed before it starts.
#[derive(Debug, Default, Clone, Copy)]
pub(crate) struct Work {
    /// Simulated steps: training, evaluations, sweeps.
    pub(crate) steps: u128,
    /// Estimated bytes of what is recorded and kept.
    pub(crate) bytes: u128,
}

impl Work {
    pub(crate) fn add(&mut self, steps: u128, bytes: u128) {
        self.steps = self.steps.saturating_add(steps);
        self.bytes = self.bytes.saturating_add(bytes);
    }

    /// Refuses work beyond [`MAX_TOTAL_STEPS`] or [`MAX_RECORD_BYTES`]; `what` names
    /// the options that asked for it.
    pub(crate) fn check(self, what: &str) -> Result<(), Failure> {
        if self.steps > MAX_TOTAL_STEPS {
            return Err(format!(
                "{what}: asks for {:.1e} simulated steps; the limit is 1e10 steps per command",
                self.steps as f64
            )
            .into());
        }
        if self.bytes > MAX_RECORD_BYTES {
            return Err(format!(
                "{what}: would record an estimated {:.1} GiB; the limit is 2 GiB",
                self.bytes as f64 / f64::from(1u32 << 30)
            )
            .into());
        }
        Ok(())
    }
}

/// Estimated bytes of a recorded trajectory of `instants` instants, and of its CSV
/// text when `csv`.
pub(crate) fn trajectory_bytes(instants: u128, pursuers: usize, csv: bool) -> u128 {
    let agents = pursuers as u128 + 1;
    let record = std::mem::size_of::<f64>() as u128 + agents * std::mem::size_of::<Pose>() as u128;
    let text = if csv {
        NUMBER_TEXT * (1 + 3 * agents)
    } else {
        0
    };
    product(&[instants, record.saturating_add(text)])
}

/// Estimated bytes of one training episode's learning-curve entry (sampled and exact
/// minimum distance per pursuer), and of its CSV line when `csv`.
pub(crate) fn curve_bytes(pursuers: usize, csv: bool) -> u128 {
    let p = pursuers as u128;
    16 * p + if csv { NUMBER_TEXT * (1 + 2 * p) } else { 0 }
}

/// Estimated bytes of one periodic evaluation, and of its JSON text when `json`.
pub(crate) fn evaluation_bytes(pursuers: usize, json: bool) -> u128 {
    let p = pursuers as u128;
    64 + p * std::mem::size_of::<PursuerMetrics>() as u128
        + if json { p * 5 * (NUMBER_TEXT + 24) } else { 0 }
}

/// Periodic evaluations of a run of `episodes` evaluated every `every` (episode 0
/// included), none without a period.
pub(crate) fn evaluations(episodes: u128, every: Option<u128>) -> u128 {
    every.map_or(0, |k| episodes / k.max(1) + 1)
}
