//! Axis intervals in plotting space ([`Interval`]): the data span padded into an
//! automatic axis, degenerate spans widened, and equal aspect.

/// Coordinates with a larger magnitude are treated like non-finite ones (skipped)
/// on linear axes: beyond this, spans and tick arithmetic would overflow `f64`.
pub(crate) const MAX_MAGNITUDE: f64 = 1e150;

/// Fraction of the data span added on each side of an automatic axis.
pub(crate) const MARGIN_FRACTION: f64 = 0.05;

/// Relative span below which data counts as one value (degenerate axis).
const DEGENERATE_RELATIVE_SPAN: f64 = 1e-9;

/// A closed axis interval in plotting space, always with `lo < hi`, both finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Interval {
    pub(crate) lo: f64,
    pub(crate) hi: f64,
}

impl Interval {
    pub(crate) fn span(self) -> f64 {
        self.hi - self.lo
    }

    pub(crate) fn contains(self, value: f64) -> bool {
        (self.lo..=self.hi).contains(&value)
    }

    /// Whether `lo..hi` is an interval this module can lay out: finite, ordered,
    /// within [`MAX_MAGNITUDE`] and wide enough relative to its values for tick
    /// arithmetic to stay exact enough.
    pub(crate) fn is_resolvable(lo: f64, hi: f64) -> bool {
        lo.is_finite()
            && hi.is_finite()
            && lo.abs() <= MAX_MAGNITUDE
            && hi.abs() <= MAX_MAGNITUDE
            && hi > lo
            && hi - lo > DEGENERATE_RELATIVE_SPAN * lo.abs().max(hi.abs())
    }

    /// The automatic interval for data spanning `min..=max` (finite, `min <= max`):
    /// the span plus [`MARGIN_FRACTION`] on each side. A degenerate span (one
    /// value, or all values equal to within 1e-9 relative) is widened to
    /// `value ± 5 %` of its magnitude, or `± 1` around zero.
    pub(crate) fn padded(min: f64, max: f64) -> Self {
        // Halves first, so that `max - min` cannot overflow.
        let mid = min / 2.0 + max / 2.0;
        let half = max / 2.0 - min / 2.0;
        let magnitude = min.abs().max(max.abs());
        let half = if half * 2.0 <= DEGENERATE_RELATIVE_SPAN * magnitude {
            if magnitude > 0.0 {
                magnitude * MARGIN_FRACTION
            } else {
                1.0
            }
        } else {
            half * (1.0 + 2.0 * MARGIN_FRACTION)
        };
        Self {
            lo: mid - half,
            hi: mid + half,
        }
    }

    /// This interval grown symmetrically to span `span` (no-op if already wider).
    pub(crate) fn widened_to(self, span: f64) -> Self {
        if span <= self.span() {
            return self;
        }
        let mid = self.lo / 2.0 + self.hi / 2.0;
        Self {
            lo: mid - span / 2.0,
            hi: mid + span / 2.0,
        }
    }
}

/// Makes one data unit the same number of pixels on both axes, by widening the
/// axis that is shorter in units per pixel. Only axes marked free may change; if
/// the one that would have to grow is fixed, nothing changes.
pub(crate) fn equalize(
    x: &mut Interval,
    y: &mut Interval,
    x_free: bool,
    y_free: bool,
    plot_px: (u32, u32),
) {
    let (width, height) = (f64::from(plot_px.0.max(1)), f64::from(plot_px.1.max(1)));
    let x_per_px = x.span() / width;
    let y_per_px = y.span() / height;
    if x_per_px > y_per_px && y_free {
        *y = y.widened_to(x_per_px * height);
    } else if y_per_px > x_per_px && x_free {
        *x = x.widened_to(y_per_px * width);
    }
}
