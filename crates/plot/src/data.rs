//! From a [`Panel`] to what will be drawn: drawable values in plotting space
//! (log10 on a log axis), the axis intervals, ticks and the legend corner.

use crate::figure::Panel;
use crate::layout::{self, Corner, Interval, MAX_MAGNITUDE, Rect, Ticks};
use crate::plan::PanelRanges;

/// One range bar in plotting space. `lo` is `-inf` when the bar runs down to the
/// bottom edge (a bar reaching `y <= 0` on a log axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bar {
    pub(crate) x: f64,
    pub(crate) lo: f64,
    pub(crate) hi: f64,
}

/// One series, reduced to its drawable values.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct PreparedSeries {
    /// Maximal runs of consecutive drawable points; each run is one polyline.
    pub(crate) runs: Vec<Vec<(f64, f64)>>,
    pub(crate) bars: Vec<Bar>,
}

/// A panel reduced to its drawable values.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Prepared {
    pub(crate) series: Vec<PreparedSeries>,
    /// Aligned with `Panel::annotations`; `None` when not drawable.
    pub(crate) annotations: Vec<Option<(f64, f64)>>,
    /// Bounding box of everything drawable plus `Panel::include`:
    /// `(x_min, x_max, y_min, y_max)`.
    pub(crate) bounds: Option<(f64, f64, f64, f64)>,
}

impl Prepared {
    /// Whether nothing at all will be drawn inside the axes.
    pub(crate) fn has_no_data(&self) -> bool {
        self.series
            .iter()
            .all(|series| series.runs.is_empty() && series.bars.is_empty())
            && self.annotations.iter().all(Option::is_none)
    }
}

fn linear(value: f64) -> Option<f64> {
    (value.is_finite() && value.abs() <= MAX_MAGNITUDE).then_some(value)
}

fn logarithmic(value: f64) -> Option<f64> {
    (value.is_finite() && value > 0.0).then(|| value.log10())
}

/// `(x, y)` in plotting space, if drawable on this panel (see the module docs
/// of `plot` for the rules).
pub(crate) fn to_plot((x, y): (f64, f64), log_y: bool) -> Option<(f64, f64)> {
    let y = if log_y { logarithmic(y) } else { linear(y) };
    Some((linear(x)?, y?))
}

fn to_bar((x, lo, hi): (f64, f64, f64), log_y: bool) -> Option<Bar> {
    let x = linear(x)?;
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let (lo, hi) = if log_y {
        (
            logarithmic(lo).unwrap_or(f64::NEG_INFINITY),
            logarithmic(hi)?,
        )
    } else {
        (linear(lo)?, linear(hi)?)
    };
    Some(Bar { x, lo, hi })
}

/// Reduces `panel` to its drawable values.
pub(crate) fn prepare(panel: &Panel) -> Prepared {
    let log_y = panel.log_y;
    let mut bounds = Bounds::default();
    let series = panel
        .series
        .iter()
        .map(|series| {
            let mut runs = Vec::new();
            let mut run: Vec<(f64, f64)> = Vec::new();
            for &point in &series.points {
                match to_plot(point, log_y) {
                    Some(point) => {
                        bounds.add(point);
                        run.push(point);
                    }
                    None if !run.is_empty() => runs.push(std::mem::take(&mut run)),
                    None => {}
                }
            }
            if !run.is_empty() {
                runs.push(run);
            }
            let bars: Vec<Bar> = series
                .ranges
                .iter()
                .filter_map(|&range| to_bar(range, log_y))
                .collect();
            for bar in &bars {
                bounds.add((bar.x, bar.hi));
                if bar.lo.is_finite() {
                    bounds.add((bar.x, bar.lo));
                }
            }
            PreparedSeries { runs, bars }
        })
        .collect();
    let annotations = panel
        .annotations
        .iter()
        .map(|annotation| {
            let at = to_plot(annotation.at, log_y);
            if let Some(at) = at {
                bounds.add(at);
            }
            at
        })
        .collect();
    for &point in &panel.include {
        if let Some(point) = to_plot(point, log_y) {
            bounds.add(point);
        }
    }
    Prepared {
        series,
        annotations,
        bounds: bounds.get(),
    }
}

#[derive(Default)]
struct Bounds(Option<(f64, f64, f64, f64)>);

impl Bounds {
    fn add(&mut self, (x, y): (f64, f64)) {
        self.0 = Some(match self.0 {
            None => (x, x, y, y),
            Some((x0, x1, y0, y1)) => (x0.min(x), x1.max(x), y0.min(y), y1.max(y)),
        });
    }

    fn get(&self) -> Option<(f64, f64, f64, f64)> {
        self.0
    }
}

/// A legend box to place: its size in pixels, and the gap to keep around it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LegendBox {
    pub(crate) size: (i32, i32),
    pub(crate) pad: f64,
}

/// Where the legend goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LegendSpot {
    /// In this corner of the plotting area, covering no data.
    Inside(Corner),
    /// Every corner covers data and raising the y axis would cost more than
    /// [`MAX_HEADROOM`] of the height: beside the plotting area, if the panel
    /// is wide enough, else in `fallback`, the corner covering the least.
    Outside {
        /// The corner to use when there is no room beside the plot.
        fallback: Corner,
    },
}

/// Largest fraction of the plotting height given up to keep a legend off the
/// data; beyond it the legend moves beside the plot.
pub(crate) const MAX_HEADROOM: f64 = 0.3;

/// Everything about a panel's axes, decided before drawing.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PanelLayout {
    pub(crate) rect: Rect,
    pub(crate) x_ticks: Ticks,
    pub(crate) y_ticks: Ticks,
    pub(crate) legend: Option<LegendSpot>,
}

/// Axis intervals, ticks and legend corner of a panel drawn in a plotting area
/// of `plot_px` pixels.
pub(crate) fn layout_panel(
    panel: &Panel,
    ranges: PanelRanges,
    prepared: &Prepared,
    plot_px: (u32, u32),
    legend: Option<LegendBox>,
) -> PanelLayout {
    let unit = Interval { lo: 0.0, hi: 1.0 };
    let (x_auto, y_auto) = match prepared.bounds {
        Some((x0, x1, y0, y1)) => (Interval::padded(x0, x1), Interval::padded(y0, y1)),
        None => (unit, unit),
    };
    let x_free = ranges.x.is_none();
    let y_free = ranges.y.is_none();
    let mut rect = Rect {
        x: ranges.x.unwrap_or(x_auto),
        y: ranges.y.unwrap_or(y_auto),
    };
    let equal = panel.equal_aspect && !panel.log_y;
    if equal {
        layout::equalize(&mut rect.x, &mut rect.y, x_free, y_free, plot_px);
    }
    let legend = legend.map(|legend| {
        let samples = sample_pixels(panel, prepared, rect, plot_px);
        let (corner, covered) = layout::best_corner(&samples, legend.size, plot_px, legend.pad);
        if covered == 0 {
            return LegendSpot::Inside(corner);
        }
        let outside = LegendSpot::Outside { fallback: corner };
        let Some((_, _, _, data_top)) = prepared.bounds.filter(|_| y_free) else {
            return outside;
        };
        // Legend height, its 5 px inset and the gap.
        let clearance = f64::from(legend.size.1) + 5.0 + 2.0 * legend.pad;
        match layout::headroom(rect.y, data_top, clearance, plot_px.1, MAX_HEADROOM) {
            Some(raised) => {
                rect.y = raised;
                if equal {
                    layout::equalize(&mut rect.x, &mut rect.y, x_free, false, plot_px);
                }
                let samples = sample_pixels(panel, prepared, rect, plot_px);
                LegendSpot::Inside(
                    layout::best_corner(&samples, legend.size, plot_px, legend.pad).0,
                )
            }
            None => outside,
        }
    });
    let x_target = (plot_px.0 / 90).clamp(2, 10) as usize;
    let y_target = (plot_px.1 / 55).clamp(2, 10) as usize;
    PanelLayout {
        x_ticks: layout::linear_ticks(rect.x, x_target),
        y_ticks: if panel.log_y {
            layout::log_ticks(rect.y, y_target)
        } else {
            layout::linear_ticks(rect.y, y_target)
        },
        rect,
        legend,
    }
}

/// Pixel positions (plotting area, origin top-left) sampled along everything
/// drawn inside `rect`, for scoring legend positions.
fn sample_pixels(
    panel: &Panel,
    prepared: &Prepared,
    rect: Rect,
    plot_px: (u32, u32),
) -> Vec<(f64, f64)> {
    let mut samples = Vec::new();
    let segment = |samples: &mut Vec<(f64, f64)>, a: (f64, f64), b: (f64, f64)| {
        if let Some((a, b)) = rect.clip(a, b) {
            let (a, b) = (rect.to_pixel(a, plot_px), rect.to_pixel(b, plot_px));
            let length = (b.0 - a.0).hypot(b.1 - a.1);
            // One sample every 3 px is enough to hit a legend box.
            let steps = (length / 3.0).ceil().clamp(1.0, 400.0) as usize;
            for step in 0..=steps {
                let t = step as f64 / steps as f64;
                samples.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            }
        }
    };
    for (series, prepared) in panel.series.iter().zip(&prepared.series) {
        for run in &prepared.runs {
            if series.line && run.len() > 1 {
                // The decimated lines cover the same pixels with far fewer segments.
                for line in layout::clipped_polylines(run, rect) {
                    for pair in layout::decimate(&line, rect, plot_px).windows(2) {
                        segment(&mut samples, pair[0], pair[1]);
                    }
                }
            } else {
                for &point in run {
                    segment(&mut samples, point, point);
                }
            }
        }
        for bar in &prepared.bars {
            segment(
                &mut samples,
                (bar.x, bar.lo.max(rect.y.lo)),
                (bar.x, bar.hi),
            );
        }
    }
    for (annotation, at) in panel.annotations.iter().zip(&prepared.annotations) {
        if let Some(at) = *at {
            segment(&mut samples, at, at);
            if let Some(text) = &annotation.text {
                // The text runs to one side of the marker; a few samples along it.
                let (px, py) = rect.to_pixel(at, plot_px);
                let width = 7.0 * text.chars().count() as f64;
                let direction = if px > 0.7 * f64::from(plot_px.0) {
                    -1.0
                } else {
                    1.0
                };
                for step in 0..=(width / 6.0).ceil() as usize {
                    samples.push((px + direction * 6.0 * step as f64, py - 6.0));
                }
            }
        }
    }
    samples
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Annotation, Marker, Series};

    fn panel_with(points: Vec<(f64, f64)>) -> Panel {
        Panel {
            series: vec![Series::line("s", points, 1)],
            ..Panel::default()
        }
    }

    const FREE: PanelRanges = PanelRanges { x: None, y: None };

    #[test]
    fn non_finite_points_split_the_line() {
        let panel = panel_with(vec![
            (0.0, 0.0),
            (1.0, 1.0),
            (f64::NAN, 2.0),
            (3.0, f64::INFINITY),
            (4.0, 4.0),
            (5.0, 1e200),
        ]);
        let prepared = prepare(&panel);
        assert_eq!(
            prepared.series[0].runs,
            vec![vec![(0.0, 0.0), (1.0, 1.0)], vec![(4.0, 4.0)]]
        );
        assert_eq!(prepared.bounds, Some((0.0, 4.0, 0.0, 4.0)));
    }

    #[test]
    fn log_axes_skip_non_positive_values_and_open_bars() {
        let mut panel = panel_with(vec![(0.0, 10.0), (1.0, 0.0), (2.0, -3.0), (3.0, 1000.0)]);
        panel.log_y = true;
        panel.series[0].ranges = vec![(1.0, -5.0, 100.0), (2.0, -5.0, -1.0), (3.0, 1000.0, 10.0)];
        let prepared = prepare(&panel);
        let runs = &prepared.series[0].runs;
        assert_eq!(runs.len(), 2);
        assert!((runs[0][0].1 - 1.0).abs() < 1e-12 && (runs[1][0].1 - 3.0).abs() < 1e-12);
        let bars = &prepared.series[0].bars;
        assert_eq!(bars.len(), 2);
        assert!(bars[0].lo.is_infinite() && (bars[0].hi - 2.0).abs() < 1e-12);
        // Swapped to lo <= hi.
        assert!((bars[1].lo - 1.0).abs() < 1e-12 && (bars[1].hi - 3.0).abs() < 1e-12);
    }

    #[test]
    fn annotations_and_includes_widen_the_bounds() {
        let mut panel = panel_with(vec![(0.0, 0.0)]);
        panel.annotations = vec![
            Annotation::marker((-2.0, 1.0), Marker::Cross, 0),
            Annotation::marker((f64::NAN, 1.0), Marker::Cross, 0),
        ];
        panel.include = vec![(5.0, -7.0)];
        let prepared = prepare(&panel);
        assert_eq!(prepared.bounds, Some((-2.0, 5.0, -7.0, 1.0)));
        assert_eq!(prepared.annotations[1], None);
    }

    #[test]
    fn an_empty_panel_gets_unit_axes() {
        let panel = panel_with(vec![(f64::NAN, 0.0)]);
        let prepared = prepare(&panel);
        assert!(prepared.has_no_data());
        let layout = layout_panel(&panel, FREE, &prepared, (400, 300), None);
        assert_eq!(layout.rect.x, Interval { lo: 0.0, hi: 1.0 });
        assert!(!layout.x_ticks.major.is_empty() && !layout.y_ticks.major.is_empty());
    }

    #[test]
    fn equal_aspect_makes_units_equal() {
        let mut panel = panel_with(vec![(0.0, 0.0), (1000.0, 10.0)]);
        panel.equal_aspect = true;
        let layout = layout_panel(&panel, FREE, &prepare(&panel), (500, 400), None);
        let units_x = layout.rect.x.span() / 500.0;
        let units_y = layout.rect.y.span() / 400.0;
        assert!((units_x - units_y).abs() < 1e-9 * units_x, "{layout:?}");
    }

    #[test]
    fn explicit_ranges_win() {
        let panel = panel_with(vec![(0.0, 0.0), (10.0, 10.0)]);
        let ranges = PanelRanges {
            x: Some(Interval { lo: 2.0, hi: 3.0 }),
            y: None,
        };
        let layout = layout_panel(&panel, ranges, &prepare(&panel), (500, 400), None);
        assert_eq!(layout.rect.x, Interval { lo: 2.0, hi: 3.0 });
    }

    #[test]
    fn the_legend_avoids_data_or_gets_headroom() {
        // A diagonal from lower left to upper right: the upper left is free.
        let panel = panel_with(vec![(0.0, 0.0), (10.0, 10.0)]);
        let legend = Some(LegendBox {
            size: (120, 40),
            pad: 4.0,
        });
        let layout = layout_panel(&panel, FREE, &prepare(&panel), (500, 400), legend);
        assert_eq!(layout.legend, Some(LegendSpot::Inside(Corner::UpperLeft)));
        // A horizontal band across the whole middle and both edges: no corner is
        // free, so the y axis grows above the data.
        let mut dense = Vec::new();
        for i in 0..=100 {
            let x = f64::from(i);
            dense.push((x, if i % 2 == 0 { 0.0 } else { 10.0 }));
        }
        let panel = panel_with(dense);
        let prepared = prepare(&panel);
        let plain = layout_panel(&panel, FREE, &prepared, (500, 400), None);
        let layout = layout_panel(&panel, FREE, &prepared, (500, 400), legend);
        assert!(layout.rect.y.hi > plain.rect.y.hi, "{layout:?}");
        let Some(LegendSpot::Inside(corner)) = layout.legend else {
            panic!("{layout:?}");
        };
        let samples = sample_pixels(&panel, &prepared, layout.rect, (500, 400));
        let (_, covered) = layout::best_corner(&samples, (120, 40), (500, 400), 4.0);
        assert_eq!(covered, 0);
        assert!(matches!(
            corner,
            Corner::UpperLeft | Corner::UpperRight | Corner::UpperMiddle
        ));
        // A legend taller than MAX_HEADROOM of the plot goes beside it, and the
        // axes stay as they are without a legend.
        let tall = Some(LegendBox {
            size: (120, 150),
            pad: 4.0,
        });
        let layout = layout_panel(&panel, FREE, &prepared, (500, 400), tall);
        assert!(
            matches!(layout.legend, Some(LegendSpot::Outside { .. })),
            "{layout:?}"
        );
        assert_eq!(layout.rect, plain.rect);
        // With a fixed y axis there is no headroom to take: beside the plot too.
        let fixed = PanelRanges {
            x: None,
            y: Some(Interval { lo: -1.0, hi: 11.0 }),
        };
        let layout = layout_panel(&panel, fixed, &prepared, (500, 400), legend);
        assert!(
            matches!(layout.legend, Some(LegendSpot::Outside { .. })),
            "{layout:?}"
        );
    }
}
