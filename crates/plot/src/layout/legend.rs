//! Legend placement: the candidate corners ([`Corner`]), the one covering the
//! least data, and the headroom that makes room above the data.

use super::interval::Interval;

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
