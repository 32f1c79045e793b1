//! Polylines in plotting and pixel space: the plot rectangle ([`Rect`]),
//! clipping, thinning per pixel column, splitting at sharp turns, and dashes.

use super::interval::Interval;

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
    /// Longer segments (in pixels) are drawn solid: a clipped line is never this
    /// long on any canvas, and so many dashes would not fit in memory (or, once
    /// `done + left == done` in floating point, would never end).
    const MAX_DASHED_LENGTH: f64 = 1e6;
    let mut pieces = Vec::new();
    if on.is_nan() || on <= 0.0 || off.is_nan() || off <= 0.0 {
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
        if length > MAX_DASHED_LENGTH {
            // One solid piece to `b`, and the pattern starts afresh there.
            if !drawing {
                piece.push(a);
            }
            piece.push(b);
            pieces.push(std::mem::take(&mut piece));
            drawing = true;
            left = on;
            continue;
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
