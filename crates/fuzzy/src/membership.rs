//! Triangular membership functions, shoulders included.

use crate::Error;

/// A triangular membership function with corners `left < peak < right`.
///
/// `left` may be `-inf` (a *left shoulder*: membership 1 everywhere left of the
/// peak) and `right` may be `+inf` (a *right shoulder*). The peak is finite.
///
/// ```
/// use skfacl_fuzzy::Triangle;
/// let t = Triangle::new(-1.0, 0.0, 1.0)?;
/// assert_eq!(t.membership(0.5), 0.5);
/// let shoulder = Triangle::left_shoulder(0.0, 1.0)?;
/// assert_eq!(shoulder.membership(-1e9), 1.0);
/// # Ok::<(), skfacl_fuzzy::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    left: f64,
    peak: f64,
    right: f64,
}

impl Triangle {
    /// A triangle with feet `left`, `right` and apex `peak`.
    ///
    /// # Errors
    /// [`Error::InvalidTriangle`] unless `left < peak < right`, the peak is finite, and
    /// neither foot is NaN (a foot may be infinite on its own side).
    pub fn new(left: f64, peak: f64, right: f64) -> Result<Self, Error> {
        let ordered = left < peak && peak < right;
        let feet_ok = left != f64::INFINITY && right != f64::NEG_INFINITY;
        if !(ordered && peak.is_finite() && feet_ok) {
            return Err(Error::InvalidTriangle { left, peak, right });
        }
        Ok(Self { left, peak, right })
    }

    /// A left shoulder: membership 1 up to `peak`, falling to 0 at `right`.
    ///
    /// # Errors
    /// As [`Triangle::new`].
    pub fn left_shoulder(peak: f64, right: f64) -> Result<Self, Error> {
        Self::new(f64::NEG_INFINITY, peak, right)
    }

    /// A right shoulder: rising from 0 at `left` to 1 at `peak`, 1 beyond.
    ///
    /// # Errors
    /// As [`Triangle::new`].
    pub fn right_shoulder(left: f64, peak: f64) -> Result<Self, Error> {
        Self::new(left, peak, f64::INFINITY)
    }

    /// Left foot (`-inf` for a left shoulder).
    pub fn left(&self) -> f64 {
        self.left
    }

    /// Apex, where the membership is 1.
    pub fn peak(&self) -> f64 {
        self.peak
    }

    /// Right foot (`+inf` for a right shoulder).
    pub fn right(&self) -> f64 {
        self.right
    }

    /// Membership degree of `x`, in `[0, 1]`. NaN gives 0.
    pub fn membership(&self, x: f64) -> f64 {
        if x.is_nan() {
            return 0.0;
        }
        if x <= self.peak {
            if self.left == f64::NEG_INFINITY {
                1.0
            } else if x <= self.left {
                0.0
            } else {
                (x - self.left) / (self.peak - self.left)
            }
        } else if self.right == f64::INFINITY {
            1.0
        } else if x >= self.right {
            0.0
        } else {
            (self.right - x) / (self.right - self.peak)
        }
    }
}
