//! Pure layout arithmetic: axis intervals, equal aspect, ticks and their labels,
//! segment clipping and legend placement. No drawing happens here, so every rule
//! is unit-testable without a backend.
//!
//! Logarithmic axes are handled by the caller transforming values to `log10`
//! first: an [`Interval`] of a log axis holds decades, and [`log_ticks`] labels
//! them with the original values.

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

/// Tick marks of one axis: labelled major ticks and unlabelled minor grid lines,
/// as positions in plotting space.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Ticks {
    pub(crate) major: Vec<(f64, String)>,
    pub(crate) minor: Vec<f64>,
}

impl Ticks {
    /// The label of the major tick nearest to `position` (plotters hands the
    /// formatter back the exact positions it was given).
    pub(crate) fn label(&self, position: f64) -> String {
        self.major
            .iter()
            .min_by(|a, b| (a.0 - position).abs().total_cmp(&(b.0 - position).abs()))
            .map(|(_, label)| label.clone())
            .unwrap_or_default()
    }

    pub(crate) fn positions(&self) -> Vec<f64> {
        self.major.iter().map(|(position, _)| *position).collect()
    }
}

/// A "nice" step (1, 2, 2.5 or 5 times a power of ten) giving at most about
/// `target` intervals over `span`, with the decimal exponent of its last
/// significant digit (2.5e6 = 25e5: 5; 0.25: -2).
fn nice_step(span: f64, target: usize) -> (f64, i32) {
    let raw = span / target.max(1) as f64;
    let exponent = raw.log10().floor();
    let magnitude = 10f64.powf(exponent);
    // Rounding in log10/powf puts an exact 1e-6 at mantissa 1.0000000000000002;
    // the tolerance keeps such steps at the smaller nice value.
    let mantissa = raw / magnitude * (1.0 - 1e-9);
    let (nice, extra_decimal, bump) = if mantissa <= 1.0 {
        (1.0, 0, 0)
    } else if mantissa <= 2.0 {
        (2.0, 0, 0)
    } else if mantissa <= 2.5 {
        (2.5, 1, 0)
    } else if mantissa <= 5.0 {
        (5.0, 0, 0)
    } else {
        (1.0, 0, 1)
    };
    let exponent = exponent + f64::from(bump);
    let step = nice * 10f64.powf(exponent);
    (step, exponent as i32 - extra_decimal)
}

/// Ticks of a linear axis: multiples of a nice step inside `interval`, at most
/// about `target` of them; minor lines halve the step. Labels show every tick to
/// the step's precision: fixed decimals, or scientific notation for magnitudes
/// of 1e6 and more or steps finer than 1e-4.
pub(crate) fn linear_ticks(interval: Interval, target: usize) -> Ticks {
    let (step, last_digit) = nice_step(interval.span(), target);
    let decimals = (-last_digit).max(0) as usize;
    let magnitude = interval.lo.abs().max(interval.hi.abs());
    let scientific = magnitude >= 1e6 || decimals > 4;
    let multiples = |step: f64| {
        let first = (interval.lo / step).ceil();
        let last = (interval.hi / step).floor();
        let count = (last - first).max(-1.0) as i64 + 1;
        (0..count)
            .map(move |k| {
                let value = (first + k as f64) * step;
                // Exact zero, not "-0" or 1e-17 from rounding.
                if value.abs() < step * 1e-9 {
                    0.0
                } else {
                    value
                }
            })
            .filter(move |value| interval.contains(*value))
    };
    let major = multiples(step)
        .map(|value| {
            let label = if !scientific {
                format_fixed(value, decimals)
            } else if value == 0.0 {
                "0".to_owned()
            } else {
                let significant =
                    (value.abs().log10().floor() - f64::from(last_digit)).max(0.0) as usize + 1;
                format_scientific(value, significant)
            };
            (value, label)
        })
        .collect();
    let minor = multiples(step / 2.0).collect();
    Ticks { major, minor }
}

/// Ticks of a logarithmic axis whose `interval` holds decades (`log10` of the
/// values). Two or more whole decades inside: ticks at powers of ten (every
/// k-th decade when there are more than `target`), minor lines at 2..9 times
/// them. Fewer: the linear ticks of the value range, placed logarithmically, so
/// a curve spanning 20..80 still gets labels.
pub(crate) fn log_ticks(interval: Interval, target: usize) -> Ticks {
    let first = interval.lo.ceil();
    let last = interval.hi.floor();
    let decades = (last - first).max(-1.0) as i64 + 1;
    if decades >= 2 {
        let stride = (decades as usize).div_ceil(target.max(1)).max(1) as i64;
        let major = (0..decades)
            .filter(|k| k % stride == 0)
            .map(|k| {
                let exponent = first + k as f64;
                (exponent, format_value(10f64.powf(exponent)))
            })
            .collect();
        let minor = if stride == 1 && decades <= 8 {
            let below = interval.lo.floor() as i64;
            let above = interval.hi.ceil() as i64;
            (below..above)
                .flat_map(|decade| {
                    (2..10).map(move |m| (f64::from(m) * 10f64.powf(decade as f64)).log10())
                })
                .filter(|position| interval.contains(*position))
                .collect()
        } else {
            Vec::new()
        };
        return Ticks { major, minor };
    }
    let values = Interval {
        lo: 10f64.powf(interval.lo),
        hi: 10f64.powf(interval.hi),
    };
    let linear = linear_ticks(values, target);
    let to_log = |value: f64| (value > 0.0).then(|| value.log10());
    Ticks {
        major: linear
            .major
            .into_iter()
            .filter_map(|(value, label)| to_log(value).map(|position| (position, label)))
            .filter(|(position, _)| interval.contains(*position))
            .collect(),
        minor: linear
            .minor
            .into_iter()
            .filter_map(to_log)
            .filter(|position| interval.contains(*position))
            .collect(),
    }
}

/// `value` with `decimals` decimals; never "-0".
fn format_fixed(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    if text.starts_with('-') && text[1..].chars().all(|c| c == '0' || c == '.') {
        text[1..].to_owned()
    } else {
        text
    }
}

/// `value` in scientific notation with `significant` digits: `2.50e6`, `1e-7`.
fn format_scientific(value: f64, significant: usize) -> String {
    format!("{:.*e}", significant.saturating_sub(1), value)
}

/// [`format_scientific`] with trailing zeros of the mantissa trimmed: `2.5e6`.
fn format_scientific_trimmed(value: f64, significant: usize) -> String {
    let text = format_scientific(value, significant);
    match text.split_once('e') {
        Some((mantissa, exponent)) if mantissa.contains('.') => {
            let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
            format!("{mantissa}e{exponent}")
        }
        _ => text,
    }
}

/// A tick value without spurious digits: plain decimals between 1e-3 and 1e6,
/// scientific outside, three significant digits.
pub(crate) fn format_value(value: f64) -> String {
    let magnitude = value.abs();
    if magnitude == 0.0 {
        return "0".to_owned();
    }
    if !(1e-3..1e6).contains(&magnitude) {
        return format_scientific_trimmed(value, 3);
    }
    let decimals = (2.0 - magnitude.log10().floor()).max(0.0) as usize;
    let text = format!("{value:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

/// A rectangle in plotting space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    pub(crate) x: Interval,
    pub(crate) y: Interval,
}

impl Rect {
    pub(crate) fn contains(self, (x, y): (f64, f64)) -> bool {
        self.x.contains(x) && self.y.contains(y)
    }

    /// The part of segment `a`-`b` inside the rectangle (Liang–Barsky), if any.
    pub(crate) fn clip(self, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let mut t0 = 0.0_f64;
        let mut t1 = 1.0_f64;
        for (p, q) in [
            (-dx, a.0 - self.x.lo),
            (dx, self.x.hi - a.0),
            (-dy, a.1 - self.y.lo),
            (dy, self.y.hi - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        // Unclipped ends are returned exactly, so that polylines can be rejoined
        // by comparing points.
        (t0 <= t1).then(|| {
            let start = if t0 > 0.0 {
                (a.0 + t0 * dx, a.1 + t0 * dy)
            } else {
                a
            };
            let end = if t1 < 1.0 {
                (a.0 + t1 * dx, a.1 + t1 * dy)
            } else {
                b
            };
            (start, end)
        })
    }

    /// Pixel position of `point` in a plotting area of `px` pixels, origin top-left.
    pub(crate) fn to_pixel(self, (x, y): (f64, f64), px: (u32, u32)) -> (f64, f64) {
        (
            (x - self.x.lo) / self.x.span() * f64::from(px.0),
            (self.y.hi - y) / self.y.span() * f64::from(px.1),
        )
    }
}

/// The polylines of `run` inside `rect`: segments are clipped, and a run that
/// leaves and re-enters the rectangle becomes several polylines.
pub(crate) fn clipped_polylines(run: &[(f64, f64)], rect: Rect) -> Vec<Vec<(f64, f64)>> {
    let same = |a: (f64, f64), b: (f64, f64)| {
        a.0.to_bits() == b.0.to_bits() && a.1.to_bits() == b.1.to_bits()
    };
    let mut lines = Vec::new();
    if let [point] = run {
        if rect.contains(*point) {
            lines.push(vec![*point]);
        }
        return lines;
    }
    let mut current: Vec<(f64, f64)> = Vec::new();
    for pair in run.windows(2) {
        match rect.clip(pair[0], pair[1]) {
            Some((a, b)) => {
                if !current.last().is_some_and(|&last| same(last, a)) {
                    if !current.is_empty() {
                        lines.push(std::mem::take(&mut current));
                    }
                    current.push(a);
                }
                current.push(b);
            }
            None => {
                if !current.is_empty() {
                    lines.push(std::mem::take(&mut current));
                }
            }
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    lines
}

/// Thins a polyline for drawing without changing its pixels: consecutive points
/// in the same pixel column are reduced to the first, the lowest, the highest and
/// the last of them, in their original order. A 50,000-episode learning curve
/// becomes a few thousand points; a trajectory with one point per column is
/// unchanged.
pub(crate) fn decimate(line: &[(f64, f64)], rect: Rect, plot_px: (u32, u32)) -> Vec<(f64, f64)> {
    let column = |point: (f64, f64)| rect.to_pixel(point, plot_px).0.floor() as i64;
    let mut kept = Vec::with_capacity(line.len().min(4 * plot_px.0 as usize + 4));
    let mut start = 0;
    while start < line.len() {
        let col = column(line[start]);
        let mut end = start + 1;
        while end < line.len() && column(line[end]) == col {
            end += 1;
        }
        let group = &line[start..end];
        if group.len() <= 4 {
            kept.extend_from_slice(group);
        } else {
            let by_y = |a: &(usize, &(f64, f64)), b: &(usize, &(f64, f64))| a.1.1.total_cmp(&b.1.1);
            let low = group.iter().enumerate().min_by(by_y).map_or(0, |(i, _)| i);
            let high = group.iter().enumerate().max_by(by_y).map_or(0, |(i, _)| i);
            let mut picks = [0, low, high, group.len() - 1];
            picks.sort_unstable();
            let mut previous = None;
            for index in picks {
                if previous != Some(index) {
                    kept.push(group[index]);
                    previous = Some(index);
                }
            }
        }
        start = end;
    }
    kept
}

/// Splits a polyline at its sharp turns (more than 60 degrees in pixel space),
/// the pieces sharing the turning vertex.
///
/// plotters draws a polyline wider than 1 px as one polygon whose joins have no
/// limit on the inner side, and fills it as one shape: at a reversal (a noisy
/// learning curve) the join spikes far beyond the data, and overlapping parts
/// cancel into holes. Pieces without sharp turns draw cleanly; a smooth track
/// stays one piece.
pub(crate) fn split_sharp_turns(
    line: &[(f64, f64)],
    rect: Rect,
    plot_px: (u32, u32),
) -> Vec<Vec<(f64, f64)>> {
    /// cos(60 degrees).
    const MIN_COS: f64 = 0.5;
    let mut pieces = Vec::new();
    let mut piece: Vec<(f64, f64)> = Vec::new();
    let mut heading: Option<(f64, f64)> = None;
    for &point in line {
        if let Some(&last) = piece.last() {
            let (a, b) = (rect.to_pixel(last, plot_px), rect.to_pixel(point, plot_px));
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let length = dx.hypot(dy);
            if length > 1e-9 {
                let direction = (dx / length, dy / length);
                if let Some(previous) = heading {
                    let cos = previous.0 * direction.0 + previous.1 * direction.1;
                    if cos < MIN_COS && piece.len() > 1 {
                        pieces.push(std::mem::replace(&mut piece, vec![last]));
                    }
                }
                heading = Some(direction);
            }
        }
        piece.push(point);
    }
    if !piece.is_empty() {
        pieces.push(piece);
    }
    pieces
}

/// Breaks a polyline into dashes: pieces `on` pixels long with gaps of `off`
/// pixels, measured along the line in pixel space (`to_pixel` maps a point
/// there), the pattern running on across its vertices (a dash may turn a
/// corner). Zero-length segments are skipped.
pub(crate) fn dashes(
    line: &[(f64, f64)],
    to_pixel: impl Fn((f64, f64)) -> (f64, f64),
    (on, off): (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut pieces = Vec::new();
    if on.is_nan() || on <= 0.0 || off.is_nan() || off < 0.0 {
        return vec![line.to_vec()];
    }
    let mut piece: Vec<(f64, f64)> = Vec::new();
    let mut drawing = true;
    // Pixels left of the current dash or gap.
    let mut left = on;
    for pair in line.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let (pa, pb) = (to_pixel(a), to_pixel(b));
        let length = (pb.0 - pa.0).hypot(pb.1 - pa.1);
        if length.is_nan() || length <= 1e-9 {
            continue;
        }
        if drawing && piece.is_empty() {
            piece.push(a);
        }
        let mut done = 0.0;
        while length - done > left {
            done += left;
            let t = done / length;
            let at = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if drawing {
                piece.push(at);
                pieces.push(std::mem::take(&mut piece));
            } else {
                piece.push(at);
            }
            drawing = !drawing;
            left = if drawing { on } else { off };
        }
        left -= length - done;
        if drawing {
            piece.push(b);
        }
    }
    if piece.len() > 1 {
        pieces.push(piece);
    }
    pieces
}

/// Where a legend box may go, in order of preference (plotters' names).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
    MiddleRight,
    MiddleLeft,
    UpperMiddle,
    LowerMiddle,
}

impl Corner {
    pub(crate) const ALL: [Corner; 8] = [
        Corner::UpperRight,
        Corner::UpperLeft,
        Corner::LowerRight,
        Corner::LowerLeft,
        Corner::MiddleRight,
        Corner::MiddleLeft,
        Corner::UpperMiddle,
        Corner::LowerMiddle,
    ];

    /// Top-left pixel of a `size` box at this corner of an `area` (plotters' own
    /// layout rule: 5 px from the edges).
    pub(crate) fn origin(self, size: (i32, i32), area: (u32, u32)) -> (i32, i32) {
        let (w, h) = (area.0 as i32, area.1 as i32);
        let left = 5;
        let centre_x = (w - size.0) / 2;
        let right = w - size.0 - 5;
        let top = 5;
        let centre_y = (h - size.1) / 2;
        let bottom = h - size.1 - 5;
        match self {
            Corner::UpperRight => (right, top),
            Corner::UpperLeft => (left, top),
            Corner::LowerRight => (right, bottom),
            Corner::LowerLeft => (left, bottom),
            Corner::MiddleRight => (right, centre_y),
            Corner::MiddleLeft => (left, centre_y),
            Corner::UpperMiddle => (centre_x, top),
            Corner::LowerMiddle => (centre_x, bottom),
        }
    }
}

/// The corner whose legend box of `size` pixels covers the fewest of the sample
/// `pixels` (a margin of `pad` pixels around the box counts as covered), and how
/// many it covers. Ties go to the earlier corner of [`Corner::ALL`].
pub(crate) fn best_corner(
    pixels: &[(f64, f64)],
    size: (i32, i32),
    area: (u32, u32),
    pad: f64,
) -> (Corner, usize) {
    let mut best = (Corner::UpperRight, usize::MAX);
    for corner in Corner::ALL {
        let (x0, y0) = corner.origin(size, area);
        let (x0, y0) = (f64::from(x0) - pad, f64::from(y0) - pad);
        let (x1, y1) = (
            x0 + f64::from(size.0) + 2.0 * pad,
            y0 + f64::from(size.1) + 2.0 * pad,
        );
        let covered = pixels
            .iter()
            .filter(|(x, y)| (x0..=x1).contains(x) && (y0..=y1).contains(y))
            .count();
        if covered < best.1 {
            best = (corner, covered);
        }
    }
    best
}

/// The top of a `y` axis raised so that data up to `data_top` stays at least
/// `clearance_px` below the top edge of a `height_px` plotting area. Returns
/// `None` when that would take more than `max_fraction` (< 1) of the height.
pub(crate) fn headroom(
    y: Interval,
    data_top: f64,
    clearance_px: f64,
    height_px: u32,
    max_fraction: f64,
) -> Option<Interval> {
    let fraction = clearance_px / f64::from(height_px.max(1));
    if !(0.0..=max_fraction.min(0.9)).contains(&fraction) {
        return None;
    }
    // Solve (hi' - data_top) / (hi' - lo) = fraction for hi'.
    let hi = (data_top - fraction * y.lo) / (1.0 - fraction);
    (hi > y.hi && hi.is_finite()).then_some(Interval { lo: y.lo, hi })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn dashes_run_on_across_vertices_in_pixels() {
        let rect = Rect {
            x: interval(0.0, 100.0),
            y: interval(0.0, 1.0),
        };
        let line = [(0.0, 0.5), (50.0, 0.5), (100.0, 0.5)];
        let pixel = |p| rect.to_pixel(p, (100, 10));
        let pieces = dashes(&line, pixel, (9.0, 5.0));
        let starts: Vec<f64> = pieces.iter().map(|p| p[0].0).collect();
        let ends: Vec<f64> = pieces.iter().map(|p| p[p.len() - 1].0).collect();
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
        assert_eq!(pieces.len(), 8);
        assert!(close(
            &starts,
            &[0.0, 14.0, 28.0, 42.0, 56.0, 70.0, 84.0, 98.0]
        ));
        assert!(close(
            &ends,
            &[9.0, 23.0, 37.0, 51.0, 65.0, 79.0, 93.0, 100.0]
        ));
        // The dash over the vertex keeps it.
        assert_eq!(pieces[3].len(), 3);
        assert_eq!(pieces[3][1], (50.0, 0.5));
        // Lengths are pixels, not data units: the same line over a taller range of
        // y takes the same pattern.
        let tall = Rect {
            x: interval(0.0, 100.0),
            y: interval(0.0, 1000.0),
        };
        let steep = [(0.0, 0.0), (0.0, 1000.0)];
        let pieces = dashes(&steep, |p| tall.to_pixel(p, (100, 28)), (9.0, 5.0));
        assert_eq!(pieces.len(), 2);
        assert!((pieces[1][0].1 - 1000.0 * 14.0 / 28.0).abs() < 1e-9);
        // Repeated points are skipped; a bad pattern leaves the line whole.
        assert_eq!(
            dashes(&[(1.0, 0.5), (1.0, 0.5)], pixel, (9.0, 5.0)).len(),
            0
        );
        assert_eq!(dashes(&line, pixel, (0.0, 5.0)), vec![line.to_vec()]);
    }

    fn interval(lo: f64, hi: f64) -> Interval {
        Interval { lo, hi }
    }

    #[test]
    fn padded_adds_five_percent_each_side() {
        let i = Interval::padded(0.0, 100.0);
        assert!(
            (i.lo + 5.0).abs() < 1e-12 && (i.hi - 105.0).abs() < 1e-12,
            "{i:?}"
        );
    }

    #[test]
    fn degenerate_spans_widen_around_the_value() {
        let one = Interval::padded(200.0, 200.0);
        assert!(
            (one.lo - 190.0).abs() < 1e-9 && (one.hi - 210.0).abs() < 1e-9,
            "{one:?}"
        );
        let zero = Interval::padded(0.0, 0.0);
        assert_eq!((zero.lo, zero.hi), (-1.0, 1.0));
        let negative = Interval::padded(-4.0, -4.0);
        assert!(negative.lo < -4.0 && negative.hi > -4.0);
    }

    #[test]
    fn padded_survives_the_extremes() {
        let i = Interval::padded(-MAX_MAGNITUDE, MAX_MAGNITUDE);
        assert!(i.lo.is_finite() && i.hi.is_finite() && i.lo < -MAX_MAGNITUDE);
    }

    #[test]
    fn equalize_widens_the_axis_with_fewer_units_per_pixel() {
        // 100 units over 400 px in x, 10 units over 200 px in y: y must grow to 50.
        let (mut x, mut y) = (interval(0.0, 100.0), interval(0.0, 10.0));
        equalize(&mut x, &mut y, true, true, (400, 200));
        assert_eq!(x, interval(0.0, 100.0));
        assert!(
            (y.span() - 50.0).abs() < 1e-9 && (y.lo + 20.0).abs() < 1e-9,
            "{y:?}"
        );
        // The other way round, x grows.
        let (mut x, mut y) = (interval(0.0, 1.0), interval(0.0, 10.0));
        equalize(&mut x, &mut y, true, true, (400, 200));
        assert!((x.span() - 20.0).abs() < 1e-9, "{x:?}");
    }

    #[test]
    fn equalize_leaves_fixed_axes_alone() {
        let (mut x, mut y) = (interval(0.0, 100.0), interval(0.0, 10.0));
        equalize(&mut x, &mut y, true, false, (400, 200));
        assert_eq!((x, y), (interval(0.0, 100.0), interval(0.0, 10.0)));
    }

    #[test]
    fn nice_steps_follow_1_2_2_5_5() {
        for (span, target, step, last_digit) in [
            (10.0, 5, 2.0, 0),
            (1.0, 4, 0.25, -2),
            (100.0, 4, 25.0, 0),
            (7.0, 1, 10.0, 1),
            (0.03, 6, 0.005, -3),
            (1e7, 4, 2.5e6, 5),
        ] {
            let (got_step, got_last) = nice_step(span, target);
            assert!(
                (got_step - step).abs() < 1e-12 * step,
                "{span}/{target}: {got_step}"
            );
            assert_eq!(got_last, last_digit, "{span}/{target}");
        }
    }

    #[test]
    fn linear_ticks_label_multiples_of_the_step() {
        let ticks = linear_ticks(interval(-3.2, 10.7), 6);
        let labels: Vec<&str> = ticks.major.iter().map(|(_, l)| l.as_str()).collect();
        assert_eq!(labels, ["-2.5", "0.0", "2.5", "5.0", "7.5", "10.0"]);
        assert_eq!(ticks.major[1].0.to_bits(), 0.0f64.to_bits());
        assert_eq!(ticks.minor.len(), 11); // -2.5 to 10.0 by 1.25
    }

    #[test]
    fn large_and_tiny_values_use_scientific_labels() {
        let big = linear_ticks(interval(0.0, 5e7), 5);
        assert_eq!(big.major[1].1, "1e7");
        let tiny = linear_ticks(interval(0.0, 5e-6), 5);
        assert_eq!(tiny.major[1].1, "1e-6");
        let quarter = linear_ticks(interval(0.0, 1e7), 4);
        let labels: Vec<&str> = quarter.major.iter().map(|(_, l)| l.as_str()).collect();
        assert_eq!(labels, ["0", "2.5e6", "5.0e6", "7.5e6", "1.00e7"]);
        let close = linear_ticks(interval(2_000_000.0, 2_000_010.0), 5);
        assert_eq!(close.major[0].1, "2.000000e6");
        assert_eq!(close.major[1].1, "2.000002e6");
    }

    #[test]
    fn log_ticks_use_decades_when_there_are_two() {
        let ticks = log_ticks(interval(0.5, 3.2), 8);
        let labels: Vec<&str> = ticks.major.iter().map(|(_, l)| l.as_str()).collect();
        assert_eq!(labels, ["10", "100", "1000"]);
        // m x 10^k (m = 2..9) inside [10^0.5, 10^3.2] = [3.16, 1585]: 4..9, 20..90,
        // 200..900, and none of 2000..9000.
        assert_eq!(ticks.minor.len(), 6 + 8 + 8);
        let wide = log_ticks(interval(-12.0, 12.0), 6);
        assert_eq!(wide.major.len(), 5); // every 5th of 25 decades
        assert!(wide.minor.is_empty());
    }

    #[test]
    fn log_ticks_fall_back_to_linear_values_inside_one_decade() {
        let ticks = log_ticks(interval(19.9f64.log10(), 80.1f64.log10()), 7);
        let labels: Vec<&str> = ticks.major.iter().map(|(_, l)| l.as_str()).collect();
        assert_eq!(labels, ["20", "30", "40", "50", "60", "70", "80"]);
        for (position, label) in &ticks.major {
            let value: f64 = label.parse().unwrap();
            assert!((position - value.log10()).abs() < 1e-12);
        }
    }

    #[test]
    fn values_format_without_spurious_digits() {
        assert_eq!(format_value(1000.0000001), "1000");
        assert_eq!(format_value(0.30000000000000004), "0.3");
        assert_eq!(format_value(12.3456), "12.3");
        assert_eq!(format_value(1e-5), "1e-5");
        assert_eq!(format_value(2.5e7), "2.5e7");
        assert_eq!(format_fixed(-0.0001, 1), "0.0");
    }

    #[test]
    fn clip_keeps_the_inside_part() {
        let rect = Rect {
            x: interval(0.0, 10.0),
            y: interval(0.0, 10.0),
        };
        assert_eq!(
            rect.clip((1.0, 1.0), (2.0, 2.0)),
            Some(((1.0, 1.0), (2.0, 2.0)))
        );
        assert_eq!(
            rect.clip((-5.0, 5.0), (15.0, 5.0)),
            Some(((0.0, 5.0), (10.0, 5.0)))
        );
        assert_eq!(rect.clip((-5.0, -5.0), (-1.0, 20.0)), None);
        assert_eq!(rect.clip((11.0, 11.0), (11.0, 11.0)), None);
    }

    #[test]
    fn best_corner_avoids_the_data() {
        // Data crowding the upper right of a 400 x 300 area.
        let pixels: Vec<(f64, f64)> = (0..50)
            .map(|i| (350.0 + f64::from(i % 5), 10.0 + f64::from(i)))
            .collect();
        let (corner, covered) = best_corner(&pixels, (100, 40), (400, 300), 4.0);
        assert_eq!((corner, covered), (Corner::UpperLeft, 0));
        let (corner, _) = best_corner(&[], (100, 40), (400, 300), 4.0);
        assert_eq!(corner, Corner::UpperRight);
    }

    #[test]
    fn headroom_keeps_the_data_below_the_clearance() {
        let y = interval(0.0, 10.0);
        let raised = headroom(y, 10.0, 50.0, 200, 0.3).unwrap();
        let (_, top_px) = Rect {
            x: interval(0.0, 1.0),
            y: raised,
        }
        .to_pixel((0.0, 10.0), (1, 200));
        assert!((top_px - 50.0).abs() < 1e-9, "{top_px}");
        assert_eq!(headroom(y, 10.0, 70.0, 200, 0.3), None);
    }

    fn unit() -> Rect {
        Rect {
            x: interval(0.0, 1.0),
            y: interval(0.0, 1.0),
        }
    }

    #[test]
    fn clipping_splits_a_run_that_leaves_and_returns() {
        let run = [(0.2, 0.5), (1.5, 0.5), (1.5, 0.8), (0.5, 0.8), (0.5, 0.9)];
        let lines = clipped_polylines(&run, unit());
        assert_eq!(
            lines,
            vec![
                vec![(0.2, 0.5), (1.0, 0.5)],
                vec![(1.0, 0.8), (0.5, 0.8), (0.5, 0.9)]
            ]
        );
        // Out and back through the same edge point stays one polyline.
        let bounce = [(0.2, 0.5), (1.5, 0.5), (0.5, 0.5)];
        assert_eq!(clipped_polylines(&bounce, unit()).len(), 1);
        assert!(clipped_polylines(&[(2.0, 2.0)], unit()).is_empty());
        assert_eq!(
            clipped_polylines(&[(0.5, 0.5)], unit()),
            vec![vec![(0.5, 0.5)]]
        );
    }

    #[test]
    fn sharp_turns_split_the_line_and_smooth_ones_do_not() {
        let rect = Rect {
            x: interval(0.0, 100.0),
            y: interval(0.0, 100.0),
        };
        let arc: Vec<(f64, f64)> = (0..=30)
            .map(|k| {
                let t = f64::from(k) * 0.1;
                (50.0 + 40.0 * t.cos(), 50.0 + 40.0 * t.sin())
            })
            .collect();
        assert_eq!(split_sharp_turns(&arc, rect, (100, 100)), vec![arc.clone()]);
        let zigzag = [(0.0, 0.0), (10.0, 50.0), (20.0, 0.0), (30.0, 50.0)];
        let pieces = split_sharp_turns(&zigzag, rect, (100, 100));
        assert_eq!(
            pieces,
            vec![
                vec![(0.0, 0.0), (10.0, 50.0)],
                vec![(10.0, 50.0), (20.0, 0.0)],
                vec![(20.0, 0.0), (30.0, 50.0)]
            ]
        );
        // A right angle (90 degrees) splits; a 45 degree bend does not.
        let bend = [(0.0, 0.0), (10.0, 0.0), (20.0, 10.0)];
        assert_eq!(split_sharp_turns(&bend, rect, (100, 100)).len(), 1);
        let corner = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)];
        assert_eq!(split_sharp_turns(&corner, rect, (100, 100)).len(), 2);
        // Repeated points do not count as turns.
        let repeated = [(0.0, 0.0), (10.0, 0.0), (10.0, 0.0), (20.0, 0.0)];
        assert_eq!(split_sharp_turns(&repeated, rect, (100, 100)).len(), 1);
    }

    #[test]
    fn decimation_keeps_the_extremes_of_each_column() {
        let rect = Rect {
            x: interval(0.0, 10.0),
            y: interval(-2.0, 2.0),
        };
        // 1000 points over 10 columns of 1 px each.
        let line: Vec<(f64, f64)> = (0..1000)
            .map(|i| {
                let x = f64::from(i) / 100.0;
                (x, (x * 7.0).sin())
            })
            .collect();
        let kept = decimate(&line, rect, (10, 100));
        assert!(kept.len() <= 40 && kept.len() >= 20, "{}", kept.len());
        assert_eq!(kept.first(), line.first());
        assert_eq!(kept.last(), line.last());
        for col in 0..10 {
            let in_column = |p: &&(f64, f64)| (p.0.floor() as i32) == col;
            let max =
                |points: Vec<&(f64, f64)>| points.iter().map(|p| p.1).fold(f64::MIN, f64::max);
            let min =
                |points: Vec<&(f64, f64)>| points.iter().map(|p| p.1).fold(f64::MAX, f64::min);
            let all: Vec<_> = line.iter().filter(in_column).collect();
            let some: Vec<_> = kept.iter().filter(in_column).collect();
            assert_eq!(
                max(all.clone()).to_bits(),
                max(some.clone()).to_bits(),
                "column {col}"
            );
            assert_eq!(min(all).to_bits(), min(some).to_bits(), "column {col}");
        }
        // One point per column: nothing to drop.
        let sparse: Vec<(f64, f64)> = (0..10).map(|i| (f64::from(i) + 0.5, 0.0)).collect();
        assert_eq!(decimate(&sparse, rect, (10, 100)), sparse);
    }

    proptest! {
        #[test]
        fn decimation_is_an_ordered_subset(
            ys in prop::collection::vec(-5f64..5.0, 0..300), width in 1u32..50,
        ) {
            let line: Vec<(f64, f64)> = ys.iter().enumerate().map(|(i, &y)| (i as f64, y)).collect();
            let rect = Rect { x: interval(-1.0, 301.0), y: interval(-6.0, 6.0) };
            let kept = decimate(&line, rect, (width, 100));
            let mut cursor = 0;
            for point in &kept {
                let found = line[cursor..].iter().position(|p| p == point);
                prop_assert!(found.is_some());
                cursor += found.unwrap_or(0) + 1;
            }
            prop_assert_eq!(kept.first(), line.first());
            prop_assert_eq!(kept.last(), line.last());
        }

        #[test]
        fn padded_contains_the_data(a in -1e12f64..1e12, b in -1e12f64..1e12) {
            let (min, max) = (a.min(b), a.max(b));
            let i = Interval::padded(min, max);
            prop_assert!(i.lo < min && i.hi > max);
            prop_assert!(Interval::is_resolvable(i.lo, i.hi));
        }

        #[test]
        fn equalize_gives_equal_units_per_pixel(
            xs in 1e-3f64..1e6, ys in 1e-3f64..1e6, w in 50u32..2000, h in 50u32..2000,
        ) {
            let (mut x, mut y) = (interval(0.0, xs), interval(0.0, ys));
            equalize(&mut x, &mut y, true, true, (w, h));
            let (ux, uy) = (x.span() / f64::from(w), y.span() / f64::from(h));
            prop_assert!((ux - uy).abs() <= 1e-9 * ux.max(uy));
            prop_assert!(x.span() >= xs * (1.0 - 1e-12) && y.span() >= ys * (1.0 - 1e-12));
        }

        #[test]
        fn linear_ticks_are_inside_sorted_and_few(
            lo in -1e9f64..1e9, span in 1e-6f64..1e9, target in 2usize..12,
        ) {
            let i = interval(lo, lo + span);
            prop_assume!(Interval::is_resolvable(i.lo, i.hi));
            let ticks = linear_ticks(i, target);
            prop_assert!(!ticks.major.is_empty());
            prop_assert!(ticks.major.len() <= 2 * target + 1);
            prop_assert!(ticks.major.iter().all(|(v, _)| i.contains(*v)));
            prop_assert!(ticks.major.windows(2).all(|w| w[0].0 < w[1].0));
            prop_assert!(ticks.major.windows(2).all(|w| w[0].1 != w[1].1), "{:?}", ticks.major);
        }

        #[test]
        fn log_ticks_are_inside_and_labelled(lo in -20f64..20.0, span in 0.05f64..40.0) {
            let i = interval(lo, lo + span);
            let ticks = log_ticks(i, 6);
            prop_assert!(ticks.major.iter().all(|(v, _)| i.contains(*v)));
            prop_assert!(ticks.major.windows(2).all(|w| w[0].0 < w[1].0));
            prop_assert!(ticks.major.iter().all(|(_, l)| !l.is_empty()));
        }

        #[test]
        fn clipped_segments_stay_inside(
            a in (-20f64..20.0, -20f64..20.0), b in (-20f64..20.0, -20f64..20.0),
        ) {
            let rect = Rect { x: interval(-5.0, 5.0), y: interval(-5.0, 5.0) };
            if let Some((p, q)) = rect.clip(a, b) {
                let inside = |(x, y): (f64, f64)| x.abs() <= 5.0 + 1e-9 && y.abs() <= 5.0 + 1e-9;
                prop_assert!(inside(p) && inside(q));
            }
            if rect.contains(a) && rect.contains(b) {
                prop_assert_eq!(rect.clip(a, b), Some((a, b)));
            }
        }
    }
}
