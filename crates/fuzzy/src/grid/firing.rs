//! What a learner needs from a fuzzy system ([`FuzzyInference`]) and the reusable
//! buffer of fired rules it fills ([`Firing`]), with the zero-order TSK output.

use crate::Error;

/// What a learner needs from a fuzzy inference system: the number of rules, and the
/// firing strengths of a state written into a caller-owned buffer.
///
/// [`RuleGrid`](crate::RuleGrid) (triangular partitions, product t-norm) is the implementation the
/// paper uses. Other membership shapes can implement the trait; they only have to
/// fill a [`Firing`] with `(rule, strength)` pairs whose strengths are normalised
/// (eq. 6).
pub trait FuzzyInference {
    /// Number of inputs (the length of a state vector).
    fn num_inputs(&self) -> usize;

    /// Number of rules (the length of a consequent vector).
    fn num_rules(&self) -> usize;

    /// Upper bound on the number of rules that fire at once (sizes the buffer).
    fn max_fired(&self) -> usize {
        self.num_rules()
    }

    /// Writes the rules fired by `inputs`, with their normalised strengths, into
    /// `firing`, replacing its contents. Must not allocate once `firing` has
    /// capacity [`FuzzyInference::max_fired`].
    ///
    /// # Errors
    /// A wrong input count or a NaN input. A system defined outside this crate
    /// reports its own error type through [`Error::custom`] (a caller reads it back
    /// typed with [`Error::custom_ref`]).
    fn fire(&self, inputs: &[f64], firing: &mut Firing) -> Result<(), Error>;

    /// A buffer large enough for this system.
    fn new_firing(&self) -> Firing {
        Firing::with_capacity(self.max_fired(), self.num_rules())
    }
}

/// Fired rules as `(rule index, strength)` pairs; reused across calls.
///
/// Create one per system with [`FuzzyInference::new_firing`]; refilling it never
/// allocates.
#[derive(Debug, Clone, Default)]
pub struct Firing {
    /// Storage; only the first `len` entries are live. Kept at its full size so that
    /// refilling writes by index instead of pushing.
    pub(super) rules: Vec<(usize, f64)>,
    pub(super) len: usize,
    pub(super) num_rules: usize,
}

impl Firing {
    /// An empty buffer with room for `capacity` fired rules of a system with
    /// `num_rules` rules.
    pub fn with_capacity(capacity: usize, num_rules: usize) -> Self {
        Self {
            rules: vec![(0, 0.0); capacity],
            len: 0,
            num_rules,
        }
    }

    /// Clears the buffer for a system with `num_rules` rules (for implementors of
    /// [`FuzzyInference`]).
    pub fn reset(&mut self, num_rules: usize) {
        self.len = 0;
        self.num_rules = num_rules;
    }

    /// Appends a fired rule (for implementors of [`FuzzyInference`]).
    ///
    /// # Errors
    /// [`Error::RuleIndex`] if `rule` is not below the system's rule count.
    pub fn push(&mut self, rule: usize, strength: f64) -> Result<(), Error> {
        if rule >= self.num_rules {
            return Err(Error::RuleIndex {
                index: rule,
                rules: self.num_rules,
            });
        }
        if self.len < self.rules.len() {
            self.rules[self.len] = (rule, strength);
        } else {
            self.rules.push((rule, strength));
        }
        self.len += 1;
        Ok(())
    }

    /// The fired rules.
    #[inline]
    pub fn rules(&self) -> &[(usize, f64)] {
        &self.rules[..self.len]
    }

    /// Number of fired rules.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when nothing has been fired yet.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Rule count of the system that filled the buffer.
    #[inline]
    pub fn num_rules(&self) -> usize {
        self.num_rules
    }

    /// [`Error::ConsequentLength`] unless `values` has one entry per rule.
    #[inline]
    fn check_length(&self, values: &[f64]) -> Result<(), Error> {
        if values.len() == self.num_rules {
            Ok(())
        } else {
            Err(Error::ConsequentLength {
                expected: self.num_rules,
                got: values.len(),
            })
        }
    }

    /// Zero-order TSK output `sum_l phi_l w_l` over the fired rules (eqs. 5 and 10).
    ///
    /// # Errors
    /// [`Error::ConsequentLength`] unless `consequents` has one entry per rule;
    /// [`Error::EmptyFiring`] if nothing has been fired.
    #[inline]
    pub fn output(&self, consequents: &[f64]) -> Result<f64, Error> {
        self.check_length(consequents)?;
        if self.len == 0 {
            return Err(Error::EmptyFiring);
        }
        // In order, as `iter().sum()` would add (from -0.0), four terms per pass to
        // spend fewer instructions on the loop itself.
        let rules = self.rules();
        let mut sum = -0.0;
        let mut quads = rules.chunks_exact(4);
        for q in &mut quads {
            sum += q[0].1 * consequents[q[0].0];
            sum += q[1].1 * consequents[q[1].0];
            sum += q[2].1 * consequents[q[2].0];
            sum += q[3].1 * consequents[q[3].0];
        }
        for &(l, phi) in quads.remainder() {
            sum += phi * consequents[l];
        }
        Ok(sum)
    }

    /// Two zero-order TSK outputs over the same firing in one pass, for example the
    /// actor (eq. 5) and the critic (eq. 10) of FACL; each is added in the same order
    /// as [`Firing::output`], so the results are bit-identical to two calls.
    ///
    /// # Errors
    /// As [`Firing::output`], for either vector.
    #[inline]
    pub fn output_pair(&self, first: &[f64], second: &[f64]) -> Result<(f64, f64), Error> {
        self.check_length(first)?;
        self.check_length(second)?;
        if self.len == 0 {
            return Err(Error::EmptyFiring);
        }
        let (mut a, mut b) = (-0.0, -0.0);
        for &(l, phi) in self.rules() {
            a += phi * first[l];
            b += phi * second[l];
        }
        Ok((a, b))
    }

    /// Adds `scale * phi_l` to `target[l]` for every fired rule: the gradient step of
    /// eq. 12 (`w_l += beta delta eps phi_l`).
    ///
    /// # Errors
    /// [`Error::ConsequentLength`] unless `target` has one entry per rule.
    #[inline]
    pub fn accumulate(&self, target: &mut [f64], scale: f64) -> Result<(), Error> {
        self.check_length(target)?;
        for &(l, phi) in self.rules() {
            target[l] += scale * phi;
        }
        Ok(())
    }
}
