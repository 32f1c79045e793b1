//! Triangular (Ruspini) partitions of one input.

use crate::{Error, Triangle};

/// A triangular partition of one input into `n >= 2` labelled fuzzy sets.
///
/// Set `i` peaks at `peaks[i]` and has its feet at the neighbouring peaks; the first
/// set is a left shoulder and the last a right shoulder. Inside `[peaks[0],
/// peaks[n-1]]` the memberships sum to 1 (a Ruspini partition) and at most two are
/// non-zero; outside it the nearest set has membership 1, which is the paper's rule for
/// out-of-range states (section 4.2).
///
/// ```
/// use skfacl_fuzzy::Partition;
/// let distance = Partition::uniform(-10.0, 10.0, 3)?.named("distance");
/// assert_eq!(distance.labels(), ["negative", "zero", "positive"]);
/// let [(i, mu_i), (j, mu_j)] = distance.active(5.0)?;
/// assert_eq!((i, j), (1, 2));
/// assert_eq!(mu_i + mu_j, 1.0);
/// # Ok::<(), skfacl_fuzzy::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "PartitionSpec", into = "PartitionSpec")
)]
pub struct Partition {
    name: String,
    peaks: Vec<f64>,
    labels: Vec<String>,
    /// `Some((lo, step))` when the peaks are evenly spaced: O(1) lookup.
    uniform: Option<(f64, f64)>,
}

/// The plain, serialisable description of a [`Partition`], validated on conversion.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct PartitionSpec {
    /// Input name used when rules are printed.
    pub name: String,
    /// Peaks, strictly increasing.
    pub peaks: Vec<f64>,
    /// One label per set.
    pub labels: Vec<String>,
}

impl TryFrom<PartitionSpec> for Partition {
    type Error = Error;
    fn try_from(spec: PartitionSpec) -> Result<Self, Error> {
        Ok(Partition::from_peaks(spec.peaks)?
            .with_labels(spec.labels)?
            .named(spec.name))
    }
}

impl From<Partition> for PartitionSpec {
    fn from(p: Partition) -> Self {
        PartitionSpec {
            name: p.name,
            peaks: p.peaks,
            labels: p.labels,
        }
    }
}

/// Default labels for `n` sets: words for 2, 3, 5 and 7 sets, `set i` otherwise.
pub fn default_labels(n: usize) -> Vec<String> {
    let words: &[&str] = match n {
        2 => &["negative", "positive"],
        3 => &["negative", "zero", "positive"],
        5 => &[
            "negative big",
            "negative small",
            "zero",
            "positive small",
            "positive big",
        ],
        7 => &[
            "negative big",
            "negative medium",
            "negative small",
            "zero",
            "positive small",
            "positive medium",
            "positive big",
        ],
        _ => &[],
    };
    if words.is_empty() {
        (0..n).map(|i| format!("set {i}")).collect()
    } else {
        words.iter().map(|w| (*w).to_owned()).collect()
    }
}

impl Partition {
    /// `n` evenly spaced sets with peaks `lo, lo + step, ..., hi`.
    ///
    /// # Errors
    /// [`Error::InvalidRange`] unless `lo < hi` are finite; [`Error::TooFewSets`] if
    /// `n < 2`.
    pub fn uniform(lo: f64, hi: f64, n: usize) -> Result<Self, Error> {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(Error::InvalidRange { lo, hi });
        }
        if n < 2 {
            return Err(Error::TooFewSets { n });
        }
        let step = (hi - lo) / (n - 1) as f64;
        let mut peaks: Vec<f64> = (0..n).map(|i| lo + step * i as f64).collect();
        peaks[n - 1] = hi;
        Self::from_peaks(peaks)
    }

    /// Sets peaking at the given strictly increasing, finite `peaks`.
    ///
    /// # Errors
    /// [`Error::TooFewSets`] for fewer than two peaks, [`Error::InvalidPeak`] for a
    /// peak that is not finite or not above its predecessor.
    pub fn from_peaks(peaks: Vec<f64>) -> Result<Self, Error> {
        if peaks.len() < 2 {
            return Err(Error::TooFewSets { n: peaks.len() });
        }
        for (index, &value) in peaks.iter().enumerate() {
            if !value.is_finite() || (index > 0 && value <= peaks[index - 1]) {
                return Err(Error::InvalidPeak { index, value });
            }
        }
        let labels = default_labels(peaks.len());
        let uniform = Self::detect_uniform(&peaks);
        Ok(Self {
            name: String::from("x"),
            peaks,
            labels,
            uniform,
        })
    }

    /// `Some((lo, step))` if the peaks are evenly spaced (to 1e-12 of the width), so
    /// that a partition read back from a file gets the O(1) lookup again.
    fn detect_uniform(peaks: &[f64]) -> Option<(f64, f64)> {
        let n = peaks.len();
        let (lo, hi) = (peaks[0], peaks[n - 1]);
        let step = (hi - lo) / (n - 1) as f64;
        let tolerance = 1e-12 * (hi - lo);
        let even = peaks
            .iter()
            .enumerate()
            .all(|(i, &p)| (p - (lo + step * i as f64)).abs() <= tolerance);
        (even && step.is_finite() && step > 0.0).then_some((lo, step))
    }

    /// `Some((lo, step))` when the peaks are evenly spaced (the O(1) lookup).
    pub(crate) fn uniform_lookup(&self) -> Option<(f64, f64)> {
        self.uniform
    }

    /// Replaces the labels (one per set).
    ///
    /// # Errors
    /// [`Error::LabelCount`] if the count differs from the number of sets.
    pub fn with_labels<S: Into<String>>(
        mut self,
        labels: impl IntoIterator<Item = S>,
    ) -> Result<Self, Error> {
        let labels: Vec<String> = labels.into_iter().map(Into::into).collect();
        if labels.len() != self.peaks.len() {
            return Err(Error::LabelCount {
                expected: self.peaks.len(),
                got: labels.len(),
            });
        }
        self.labels = labels;
        Ok(self)
    }

    /// Sets the input's name (used when rules are printed).
    #[must_use]
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The input's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of sets.
    pub fn len(&self) -> usize {
        self.peaks.len()
    }

    /// Always false: a partition has at least two sets.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The peaks, increasing.
    pub fn peaks(&self) -> &[f64] {
        &self.peaks
    }

    /// The labels, one per set.
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// Lower end of the covered interval (the first peak).
    pub fn lo(&self) -> f64 {
        self.peaks[0]
    }

    /// Upper end of the covered interval (the last peak).
    pub fn hi(&self) -> f64 {
        self.peaks[self.peaks.len() - 1]
    }

    /// Set `i` as a [`Triangle`] (shoulders at both ends).
    ///
    /// # Errors
    /// [`Error::SetIndex`] if `i` is out of range.
    pub fn triangle(&self, i: usize) -> Result<Triangle, Error> {
        let n = self.peaks.len();
        if i >= n {
            return Err(Error::SetIndex {
                input: 0,
                set: i,
                sets: n,
            });
        }
        let left = if i == 0 {
            f64::NEG_INFINITY
        } else {
            self.peaks[i - 1]
        };
        let right = if i + 1 == n {
            f64::INFINITY
        } else {
            self.peaks[i + 1]
        };
        Triangle::new(left, self.peaks[i], right)
    }

    /// The two sets that can be non-zero at `x`, as `(set, membership)` pairs with
    /// consecutive set indices and memberships summing to 1.
    ///
    /// At or beyond an end of the interval the nearest set has membership 1 and its
    /// neighbour 0. Infinite `x` saturates the same way.
    ///
    /// # Errors
    /// [`Error::NanInput`] (index 0) for NaN.
    #[inline]
    pub fn active(&self, x: f64) -> Result<[(usize, f64); 2], Error> {
        if x.is_nan() {
            return Err(Error::NanInput { index: 0 });
        }
        Ok(self.active_unchecked_nan(x))
    }

    /// As [`Partition::active`] for a non-NaN `x` (NaN behaves as the lower end).
    #[inline]
    pub(crate) fn active_unchecked_nan(&self, x: f64) -> [(usize, f64); 2] {
        let n = self.peaks.len();
        let (i, frac) = match self.uniform {
            Some((lo, step)) => {
                // Division, not multiplication by 1/step: hand-computable values
                // (6 / 10 = 0.6) come out exact.
                let t = ((x - lo) / step).clamp(0.0, (n - 1) as f64);
                // `t` is clamped, so the cast cannot overflow; NaN casts to 0.
                let i = (t as usize).min(n - 2);
                (i, (t - i as f64).clamp(0.0, 1.0))
            }
            None => {
                if x.is_nan() || x <= self.peaks[0] {
                    (0, 0.0)
                } else if x >= self.peaks[n - 1] {
                    (n - 2, 1.0)
                } else {
                    // First peak strictly above x, minus one: x lies in [p_i, p_{i+1}).
                    let i = self.peaks.partition_point(|&p| p <= x) - 1;
                    let (a, b) = (self.peaks[i], self.peaks[i + 1]);
                    (i, ((x - a) / (b - a)).clamp(0.0, 1.0))
                }
            }
        };
        [(i, 1.0 - frac), (i + 1, frac)]
    }

    /// Membership of `x` in every set (a dense vector; for tests and plots).
    ///
    /// # Errors
    /// [`Error::NanInput`] for NaN.
    pub fn memberships(&self, x: f64) -> Result<Vec<f64>, Error> {
        let mut out = vec![0.0; self.peaks.len()];
        for (i, mu) in self.active(x)? {
            out[i] += mu;
        }
        Ok(out)
    }
}
