//! Product rule grids, sparse firing and zero-order TSK output.

use crate::{Error, Partition};

/// What a learner needs from a fuzzy inference system: the number of rules, and the
/// firing strengths of a state written into a caller-owned buffer.
///
/// [`RuleGrid`] (triangular partitions, product t-norm) is the implementation the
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
    /// A wrong input count or a NaN input.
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
    rules: Vec<(usize, f64)>,
    len: usize,
    num_rules: usize,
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
    pub fn rules(&self) -> &[(usize, f64)] {
        &self.rules[..self.len]
    }

    /// Number of fired rules.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when nothing has been fired yet.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Rule count of the system that filled the buffer.
    pub fn num_rules(&self) -> usize {
        self.num_rules
    }

    /// Zero-order TSK output `sum_l phi_l w_l` over the fired rules (eqs. 5 and 10).
    ///
    /// # Errors
    /// [`Error::ConsequentLength`] unless `consequents` has one entry per rule;
    /// [`Error::EmptyFiring`] if nothing has been fired.
    #[inline]
    pub fn output(&self, consequents: &[f64]) -> Result<f64, Error> {
        if consequents.len() != self.num_rules {
            return Err(Error::ConsequentLength {
                expected: self.num_rules,
                got: consequents.len(),
            });
        }
        if self.len == 0 {
            return Err(Error::EmptyFiring);
        }
        Ok(self
            .rules()
            .iter()
            .map(|&(l, phi)| phi * consequents[l])
            .sum())
    }

    /// Adds `scale * phi_l` to `target[l]` for every fired rule: the gradient step of
    /// eq. 12 (`w_l += beta delta eps phi_l`).
    ///
    /// # Errors
    /// [`Error::ConsequentLength`] unless `target` has one entry per rule.
    #[inline]
    pub fn accumulate(&self, target: &mut [f64], scale: f64) -> Result<(), Error> {
        if target.len() != self.num_rules {
            return Err(Error::ConsequentLength {
                expected: self.num_rules,
                got: target.len(),
            });
        }
        for &(l, phi) in self.rules() {
            target[l] += scale * phi;
        }
        Ok(())
    }
}

/// A product rule grid over `k` inputs with triangular partitions.
///
/// Rule `l` combines one set of each input; its strength is the product of their
/// memberships (eq. 7). Because each input has at most two non-zero sets, at most
/// `2^k` rules fire, whatever the number of sets, so the cost of [`RuleGrid::fire`] is
/// flat in the partition size.
///
/// Rules are numbered row-major with the first input varying slowest: for sets
/// `(i_1, ..., i_k)` the index is `((i_1 n_2 + i_2) n_3 + i_3) ...`.
///
/// ```
/// use skfacl_fuzzy::{FuzzyInference, Partition, RuleGrid};
/// let grid = RuleGrid::new(vec![
///     Partition::uniform(-10.0, 10.0, 3)?.named("distance"),
///     Partition::uniform(-1.0, 1.0, 3)?.named("angle"),
///     Partition::uniform(-1.0, 1.0, 3)?.named("rate"),
/// ])?;
/// assert_eq!(grid.num_rules(), 27);
/// let mut firing = grid.new_firing();
/// grid.fire(&[2.5, -0.3, 0.1], &mut firing)?;
/// assert_eq!(firing.len(), 8);
/// let total: f64 = firing.rules().iter().map(|&(_, s)| s).sum();
/// assert!((total - 1.0).abs() < 1e-12);
/// # Ok::<(), skfacl_fuzzy::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "RuleGridSpec", into = "RuleGridSpec")
)]
pub struct RuleGrid {
    inputs: Vec<Partition>,
    strides: Vec<usize>,
    num_rules: usize,
}

/// The serialisable description of a [`RuleGrid`]: its partitions, validated on load.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct RuleGridSpec {
    /// One partition per input.
    pub inputs: Vec<Partition>,
}

impl TryFrom<RuleGridSpec> for RuleGrid {
    type Error = Error;
    fn try_from(spec: RuleGridSpec) -> Result<Self, Error> {
        RuleGrid::new(spec.inputs)
    }
}

impl From<RuleGrid> for RuleGridSpec {
    fn from(grid: RuleGrid) -> Self {
        RuleGridSpec {
            inputs: grid.inputs,
        }
    }
}

impl RuleGrid {
    /// A grid over the given partitions, one per input.
    ///
    /// # Errors
    /// [`Error::NoInputs`] for an empty list; [`Error::TooManyRules`] if the product
    /// of the set counts overflows.
    pub fn new(inputs: Vec<Partition>) -> Result<Self, Error> {
        if inputs.is_empty() {
            return Err(Error::NoInputs);
        }
        let mut strides = vec![0; inputs.len()];
        let mut num_rules: usize = 1;
        for (k, p) in inputs.iter().enumerate().rev() {
            strides[k] = num_rules;
            num_rules = num_rules.checked_mul(p.len()).ok_or(Error::TooManyRules)?;
        }
        // 2^k fired rules must also be representable.
        if inputs.len() >= usize::BITS as usize {
            return Err(Error::TooManyRules);
        }
        Ok(Self {
            inputs,
            strides,
            num_rules,
        })
    }

    /// `k` inputs, each a uniform partition of its `(lo, hi)` into `n` sets.
    ///
    /// # Errors
    /// As [`Partition::uniform`] and [`RuleGrid::new`].
    pub fn uniform(ranges: &[(f64, f64)], n: usize) -> Result<Self, Error> {
        let inputs = ranges
            .iter()
            .enumerate()
            .map(|(k, &(lo, hi))| Ok(Partition::uniform(lo, hi, n)?.named(format!("x{}", k + 1))))
            .collect::<Result<Vec<_>, Error>>()?;
        Self::new(inputs)
    }

    /// The partitions, one per input.
    pub fn inputs(&self) -> &[Partition] {
        &self.inputs
    }

    /// Rule index of a tuple of set indices (one per input).
    ///
    /// # Errors
    /// [`Error::InputCount`] or [`Error::SetIndex`].
    pub fn rule_index(&self, sets: &[usize]) -> Result<usize, Error> {
        if sets.len() != self.inputs.len() {
            return Err(Error::InputCount {
                expected: self.inputs.len(),
                got: sets.len(),
            });
        }
        let mut index = 0;
        for (input, (&set, p)) in sets.iter().zip(&self.inputs).enumerate() {
            if set >= p.len() {
                return Err(Error::SetIndex {
                    input,
                    set,
                    sets: p.len(),
                });
            }
            index += set * self.strides[input];
        }
        Ok(index)
    }

    /// Set indices (one per input) of rule `rule`.
    ///
    /// # Errors
    /// [`Error::RuleIndex`] if out of range.
    pub fn rule_sets(&self, rule: usize) -> Result<Vec<usize>, Error> {
        if rule >= self.num_rules {
            return Err(Error::RuleIndex {
                index: rule,
                rules: self.num_rules,
            });
        }
        Ok(self
            .inputs
            .iter()
            .zip(&self.strides)
            .map(|(p, &stride)| (rule / stride) % p.len())
            .collect())
    }

    /// Labels (one per input) of rule `rule`.
    ///
    /// # Errors
    /// [`Error::RuleIndex`] if out of range.
    pub fn rule_labels(&self, rule: usize) -> Result<Vec<&str>, Error> {
        Ok(self
            .rule_sets(rule)?
            .into_iter()
            .zip(&self.inputs)
            .map(|(set, p)| p.labels()[set].as_str())
            .collect())
    }

    /// The rule as a sentence: `IF distance is zero AND angle is negative THEN 0.031`.
    ///
    /// # Errors
    /// [`Error::RuleIndex`] if out of range.
    pub fn describe_rule(&self, rule: usize, consequent: f64) -> Result<String, Error> {
        let labels = self.rule_labels(rule)?;
        let premise: Vec<String> = self
            .inputs
            .iter()
            .zip(labels)
            .map(|(p, label)| format!("{} is {}", p.name(), label))
            .collect();
        Ok(format!(
            "IF {} THEN {:.6}",
            premise.join(" AND "),
            consequent
        ))
    }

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
        self.check_inputs(inputs)?;
        let max = 1usize << self.inputs.len();
        if firing.rules.len() < max {
            // A buffer not made by `new_firing`: grow once, then never again.
            firing.rules.resize(max, (0, 0.0));
        }
        firing.num_rules = self.num_rules;
        let buf = &mut firing.rules[..];
        buf[0] = (0, 1.0);
        let mut m = 1;
        for ((p, &stride), &x) in self.inputs.iter().zip(&self.strides).zip(inputs) {
            let [(i, mu_i), (j, mu_j)] = p.active_unchecked_nan(x);
            if mu_j == 0.0 || mu_i == 0.0 {
                // Exactly one set is active (on a peak or saturated): no split.
                let offset = if mu_j == 0.0 { i } else { j } * stride;
                for entry in &mut buf[..m] {
                    entry.0 += offset;
                }
            } else {
                let (head, tail) = buf.split_at_mut(m);
                for (low, high) in head.iter_mut().zip(tail.iter_mut()) {
                    let (rule, strength) = *low;
                    *low = (rule + i * stride, strength * mu_i);
                    *high = (rule + j * stride, strength * mu_j);
                }
                m *= 2;
            }
        }
        firing.len = m;
        Ok(())
    }
}
