//! Product rule grids, sparse firing and zero-order TSK output.

use crate::{Error, Partition};

mod axis;
mod fire;
mod firing;
#[cfg(test)]
mod tests;

use axis::Axis;
pub use firing::{Firing, FuzzyInference};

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
    /// What [`RuleGrid::fire`] reads per input, packed together (derived from
    /// `inputs` and `strides`, so it never disagrees with them).
    axes: Vec<Axis>,
    /// Every partition has evenly spaced peaks: the firing loop needs no per-input
    /// branch.
    all_uniform: bool,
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
        let axes = inputs
            .iter()
            .zip(&strides)
            .map(|(p, &stride)| Axis::new(p, stride))
            .collect::<Vec<Axis>>();
        let all_uniform = axes.iter().all(|a| a.uniform);
        Ok(Self {
            inputs,
            strides,
            num_rules,
            axes,
            all_uniform,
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
}
