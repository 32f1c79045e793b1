//! Firing a [`RuleGrid`]: the sparse, allocation-free [`FuzzyInference::fire`]
//! (unrolled for up to four inputs), the general doubling loop, the dense
//! reference, and the input checks they share.

use super::RuleGrid;
use super::firing::{Firing, FuzzyInference};
use crate::Error;

impl RuleGrid {
    /// Dense firing strengths of every rule (a reference for tests; allocates).
    ///
    /// # Errors
    /// As [`FuzzyInference::fire`].
    pub fn fire_dense(&self, inputs: &[f64]) -> Result<Vec<f64>, Error> {
        self.check_inputs(inputs)?;
        let dense: Vec<Vec<f64>> = self
            .inputs
            .iter()
            .zip(inputs)
            .map(|(p, &x)| p.memberships(x))
            .collect::<Result<_, _>>()?;
        Ok((0..self.num_rules)
            .map(|rule| {
                self.inputs
                    .iter()
                    .zip(&self.strides)
                    .zip(&dense)
                    .map(|((p, &stride), mu)| mu[(rule / stride) % p.len()])
                    .product()
            })
            .collect())
    }

    /// The error [`RuleGrid::check_inputs`] reports for `inputs` (out of line: only
    /// called once an input is known to be bad).
    #[cold]
    #[inline(never)]
    fn input_error(&self, inputs: &[f64]) -> Error {
        self.check_inputs(inputs)
            .err()
            .unwrap_or(Error::InputCount {
                expected: self.inputs.len(),
                got: inputs.len(),
            })
    }

    #[inline]
    fn check_inputs(&self, inputs: &[f64]) -> Result<(), Error> {
        if inputs.len() != self.inputs.len() {
            return Err(Error::InputCount {
                expected: self.inputs.len(),
                got: inputs.len(),
            });
        }
        if let Some(index) = inputs.iter().position(|x| x.is_nan()) {
            return Err(Error::NanInput { index });
        }
        Ok(())
    }
}

impl FuzzyInference for RuleGrid {
    fn num_inputs(&self) -> usize {
        self.inputs.len()
    }

    fn num_rules(&self) -> usize {
        self.num_rules
    }

    fn max_fired(&self) -> usize {
        1usize << self.inputs.len()
    }

    #[inline]
    fn fire(&self, inputs: &[f64], firing: &mut Firing) -> Result<(), Error> {
        if inputs.len() != self.inputs.len() {
            return Err(self.input_error(inputs));
        }
        let max = 1usize << self.inputs.len();
        if firing.rules.len() < max {
            // A buffer not made by `new_firing`: grow once, then never again.
            firing.rules.resize(max, (0, 0.0));
        }
        firing.num_rules = self.num_rules;
        let buf = &mut firing.rules[..max];
        // The NaN test is inside each path (unrolled for small grids); on a NaN the
        // buffer is left empty.
        let fired = match (self.axes.len(), self.all_uniform) {
            (1, true) => self.fire_small::<1, 2, true>(inputs, buf),
            (2, true) => self.fire_small::<2, 4, true>(inputs, buf),
            (3, true) => self.fire_small::<3, 8, true>(inputs, buf),
            (4, true) => self.fire_small::<4, 16, true>(inputs, buf),
            (1, false) => self.fire_small::<1, 2, false>(inputs, buf),
            (2, false) => self.fire_small::<2, 4, false>(inputs, buf),
            (3, false) => self.fire_small::<3, 8, false>(inputs, buf),
            (4, false) => self.fire_small::<4, 16, false>(inputs, buf),
            _ => (!inputs.iter().any(|x| x.is_nan())).then(|| self.fire_any(inputs, buf)),
        };
        firing.len = fired.unwrap_or(0);
        if fired.is_none() {
            return Err(self.input_error(inputs));
        }
        Ok(())
    }
}

impl RuleGrid {
    /// Firing for `K` inputs (`N = 2^K`) with no data-dependent branch in the
    /// expansion: the rules are expanded as if every input split (input `q` picks
    /// bit `q` of the slot); when some input fires a single set, its slots are then
    /// dropped (one predictable branch skips this when every input splits). The kept
    /// slots come out in the order [`RuleGrid::fire_any`] produces, with the same
    /// products, bit for bit: an input with one set multiplies by exactly 1.
    /// `UNIFORM` (every partition evenly spaced) removes the per-input branch
    /// between the O(1) lookup and the search. `None` for a NaN input.
    #[inline(always)]
    fn fire_small<const K: usize, const N: usize, const UNIFORM: bool>(
        &self,
        inputs: &[f64],
        buf: &mut [(usize, f64)],
    ) -> Option<usize> {
        let (axes, partitions, inputs, buf) = (
            &self.axes[..K],
            &self.inputs[..K],
            &inputs[..K],
            &mut buf[..N],
        );
        // One test for all inputs (`K` is a constant, so this unrolls); `buf` is
        // untouched when an input is NaN.
        if inputs.iter().fold(false, |nan, x| nan | x.is_nan()) {
            return None;
        }
        // The expansion lives in locals (registers once unrolled), not in `buf`.
        let mut rules = [0usize; N];
        let mut strengths = [0.0f64; N];
        strengths[0] = 1.0;
        // Bit `q` set: input `q` fires one set, so slots with bit `q` are dropped.
        let mut single = 0usize;
        for q in 0..K {
            let axis = &axes[q];
            let (i, frac) = axis.locate::<UNIFORM>(&partitions[q], inputs[q]);
            let low = i * axis.stride;
            let high = low + axis.stride;
            let mu_low = 1.0 - frac;
            let width = 1 << q;
            for e in 0..width {
                let (rule, strength) = (rules[e], strengths[e]);
                rules[e] = rule + low;
                strengths[e] = strength * mu_low;
                rules[e + width] = rule + high;
                strengths[e + width] = strength * frac;
            }
            single |= usize::from(frac == 0.0) << q;
        }
        if single == 0 {
            // Every input splits (the usual case inside the universes): all slots fire.
            for e in 0..N {
                buf[e] = (rules[e], strengths[e]);
            }
            return Some(N);
        }
        // Compact, keeping the order.
        let mut kept = 0;
        for e in 0..N {
            buf[kept] = (rules[e], strengths[e]);
            kept += usize::from(e & single == 0);
        }
        Some(kept)
    }

    /// Firing for any number of inputs: the fired rules double at every input that
    /// splits between two sets.
    pub(super) fn fire_any(&self, inputs: &[f64], buf: &mut [(usize, f64)]) -> usize {
        buf[0] = (0, 1.0);
        let mut m = 1;
        for ((axis, p), &x) in self.axes.iter().zip(&self.inputs).zip(inputs) {
            let (i, frac) = axis.locate::<false>(p, x);
            let low = i * axis.stride;
            let high = low + axis.stride;
            let mu_low = 1.0 - frac;
            // Both halves are written whether or not the input splits: without a
            // split `mu_low = 1` (the product is unchanged, exactly) and the upper
            // half is scratch, overwritten later or never read. Before input `q`,
            // `m <= 2^q <= max / 2`.
            let (head, tail) = buf.split_at_mut(m);
            for (lower, upper) in head.iter_mut().zip(tail.iter_mut()) {
                let (rule, strength) = *lower;
                *lower = (rule + low, strength * mu_low);
                *upper = (rule + high, strength * frac);
            }
            m <<= usize::from(frac != 0.0);
        }
        m
    }
}
