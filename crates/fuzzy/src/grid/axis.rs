//! [`Axis`]: what the firing loop reads per input of a [`RuleGrid`](super::RuleGrid)
//! (stride and the O(1) lookup of evenly spaced peaks), and the lookup itself.

use crate::Partition;

/// The per-input data of the firing loop: stride and, for evenly spaced peaks, the
/// O(1) lookup, without the labels and names of the [`Partition`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Axis {
    pub(super) stride: usize,
    /// Evenly spaced peaks: `lo`, `step` and `last = n - 1` give the O(1) lookup
    /// (unused, and zero, otherwise).
    pub(super) uniform: bool,
    lo: f64,
    step: f64,
    last: f64,
    /// `step` is a power of two whose reciprocal `inv_step` is a normal number, so
    /// `x * inv_step == x / step` for every `x` (both are the correctly rounded
    /// `x 2^-k`), and the slow division can be skipped.
    pub(super) pow2: bool,
    inv_step: f64,
}

impl Axis {
    /// The axis of partition `p`, whose rules are `stride` apart.
    pub(super) fn new(p: &Partition, stride: usize) -> Self {
        let (lo, step, last) = p.uniform_lookup().map_or((0.0, 0.0, 0.0), |(lo, step)| {
            (lo, step, (p.len() - 1) as f64)
        });
        let pow2 = exact_reciprocal(step);
        Axis {
            stride,
            uniform: p.uniform_lookup().is_some(),
            lo,
            step,
            last,
            pow2,
            inv_step: if pow2 { 1.0 / step } else { 0.0 },
        }
    }

    /// `(i, frac)`: set `i` has membership `1 - frac` and set `i + 1` has `frac`,
    /// with `0 <= frac < 1`, so one set fires exactly when `frac = 0` (a peak, or
    /// saturated). The memberships are those of [`Partition::active`], except that
    /// at the upper end set `n - 1` is reported with `frac = 0` instead of set
    /// `n - 2` with `frac = 1`. `x` must not be NaN.
    #[inline(always)]
    pub(super) fn locate<const UNIFORM: bool>(&self, p: &Partition, x: f64) -> (usize, f64) {
        if UNIFORM || self.uniform {
            // `t` is not NaN and lies in `[0, n - 1]`, so the cast is exact and
            // so is `t - i` (Sterbenz: `i <= t < 2 i` for `i >= 1`).
            // Dividing by a power of two is multiplying by its reciprocal, exactly;
            // any other `step` is divided by, so hand-computable values (6 / 10 =
            // 0.6) come out exact.
            let offset = x - self.lo;
            let scaled = if self.pow2 {
                offset * self.inv_step
            } else {
                offset / self.step
            };
            let t = scaled.max(0.0).min(self.last);
            let i = t as i64;
            (i as usize, t - i as f64)
        } else {
            match p.active_unchecked_nan(x) {
                [(i, _), (_, frac)] if frac < 1.0 => (i, frac),
                [_, (j, _)] => (j, 0.0),
            }
        }
    }
}

/// True when `step` is a power of two with a normal reciprocal.
pub(super) fn exact_reciprocal(step: f64) -> bool {
    const MANTISSA: u64 = (1 << 52) - 1;
    let inv = 1.0 / step;
    step.is_normal()
        && step.to_bits() & MANTISSA == 0
        && inv.is_normal()
        && inv.to_bits() & MANTISSA == 0
}
