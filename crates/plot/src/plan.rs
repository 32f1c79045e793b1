//! [`Plan`]: everything decided before drawing, from the checks of a [`Figure`]
//! (panel and canvas sizes, explicit axis ranges) to the title band.

use crate::Error;
use crate::figure::Figure;
use crate::font::register_bundled_font;
use crate::layout::Interval;
use crate::style::Style;
use crate::text;

/// Smallest panel side accepted by [`render`](crate::render), in pixels: axes, tick labels and
/// a caption need about this much.
pub const MIN_PANEL_SIDE: u32 = 160;
/// Largest panel side accepted by [`render`](crate::render), in pixels.
pub const MAX_PANEL_SIDE: u32 = 8192;
/// Largest canvas (all panels plus the title band) accepted by [`render`](crate::render), in
/// pixels; the PNG is drawn in memory at 3 bytes per pixel first.
pub const MAX_CANVAS_PIXELS: u64 = 1 << 25;

impl Figure {
    /// Canvas size in pixels, `(width, height)`, after the checks [`render`](crate::render)
    /// makes.
    ///
    /// # Errors
    /// As [`render`](crate::render), except for file errors.
    pub fn canvas_size(&self) -> Result<(u32, u32), Error> {
        register_bundled_font()?;
        Ok(Plan::new(self)?.canvas)
    }
}

/// Everything decided before drawing: the validated figure's canvas, the title
/// band and each panel's validated explicit ranges.
#[derive(Debug)]
pub(crate) struct Plan {
    pub(crate) canvas: (u32, u32),
    pub(crate) style: Style,
    /// Font size of the figure title, shrunk to fit the canvas width.
    pub(crate) title_size: f64,
    pub(crate) panels: Vec<PanelRanges>,
}

/// Explicit ranges of one panel, validated and in plotting space (log10 for a
/// log axis).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PanelRanges {
    pub(crate) x: Option<Interval>,
    pub(crate) y: Option<Interval>,
}

impl Plan {
    pub(crate) fn new(figure: &Figure) -> Result<Self, Error> {
        if figure.panels.is_empty() {
            return Err(Error::NoPanels {
                title: figure.title.clone(),
            });
        }
        if figure.columns == 0 {
            return Err(Error::ZeroColumns {
                columns: figure.columns,
            });
        }
        let (width, height) = figure.panel_size;
        let side = MIN_PANEL_SIDE..=MAX_PANEL_SIDE;
        if !side.contains(&width) || !side.contains(&height) {
            return Err(Error::PanelSize {
                width,
                height,
                min: MIN_PANEL_SIDE,
                max: MAX_PANEL_SIDE,
            });
        }
        let style = Style::new(figure.panel_size);
        let canvas_width = u64::from(width) * figure.effective_columns() as u64;
        let title_size = text::title_size(
            &figure.title,
            style,
            u32::try_from(canvas_width).unwrap_or(u32::MAX),
        );
        let title_band = text::title_band(&figure.title, title_size, style);
        let canvas_height = u64::from(height) * figure.rows() as u64 + u64::from(title_band);
        if canvas_width.saturating_mul(canvas_height) > MAX_CANVAS_PIXELS {
            return Err(Error::CanvasTooLarge {
                width: canvas_width,
                height: canvas_height,
                max_pixels: MAX_CANVAS_PIXELS,
            });
        }
        let panels = figure
            .panels
            .iter()
            .enumerate()
            .map(|(index, panel)| {
                Ok(PanelRanges {
                    x: explicit_range(index, "x_range", panel.x_range, false)?,
                    y: explicit_range(index, "y_range", panel.y_range, panel.log_y)?,
                })
            })
            .collect::<Result<_, Error>>()?;
        Ok(Self {
            // Both fit in u32: their product is at most MAX_CANVAS_PIXELS.
            canvas: (canvas_width as u32, canvas_height as u32),
            style,
            title_size,
            panels,
        })
    }
}

/// Validates an explicit axis range and moves it to plotting space.
fn explicit_range(
    panel: usize,
    axis: &'static str,
    range: Option<(f64, f64)>,
    log: bool,
) -> Result<Option<Interval>, Error> {
    let Some((lo, hi)) = range else {
        return Ok(None);
    };
    let error = || Error::AxisRange {
        panel,
        axis,
        lo,
        hi,
        log_note: if log {
            ", and lo > 0 on a log axis"
        } else {
            ""
        },
    };
    let (plot_lo, plot_hi) = if log {
        if lo.is_nan() || lo <= 0.0 {
            return Err(error());
        }
        (lo.log10(), hi.log10())
    } else {
        (lo, hi)
    };
    if !Interval::is_resolvable(plot_lo, plot_hi) {
        return Err(error());
    }
    Ok(Some(Interval {
        lo: plot_lo,
        hi: plot_hi,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Panel, Series};

    fn one_panel() -> Figure {
        Figure::new(
            "t",
            vec![Panel {
                series: vec![Series::line("a", vec![(0.0, 0.0), (1.0, 1.0)], 1)],
                ..Panel::default()
            }],
            1,
            (400, 300),
        )
    }

    #[test]
    fn canvas_is_the_grid_plus_the_title_band() {
        let mut figure = one_panel();
        figure.panels = vec![Panel::default(); 5];
        figure.columns = 2;
        let (w, h) = figure.canvas_size().unwrap();
        assert_eq!(w, 800);
        let band = h - 3 * 300;
        assert!((10..80).contains(&band), "{band}");
        figure.title.clear();
        assert_eq!(figure.canvas_size().unwrap(), (800, 900));
        // More columns than panels: as many columns as panels.
        figure.columns = 9;
        assert_eq!(figure.canvas_size().unwrap(), (2000, 300));
    }

    #[test]
    fn explicit_ranges_are_checked() {
        assert!(explicit_range(0, "x_range", None, false).unwrap().is_none());
        let log = explicit_range(0, "y_range", Some((1.0, 1000.0)), true)
            .unwrap()
            .unwrap();
        assert!((log.lo - 0.0).abs() < 1e-12 && (log.hi - 3.0).abs() < 1e-12);
        for (range, log) in [
            ((1.0, 1.0), false),
            ((2.0, 1.0), false),
            ((f64::NAN, 1.0), false),
            ((0.0, f64::INFINITY), false),
            ((0.0, 10.0), true),
            ((-1.0, 10.0), true),
        ] {
            let error = explicit_range(3, "y_range", Some(range), log).unwrap_err();
            assert!(
                matches!(
                    error,
                    Error::AxisRange {
                        panel: 3,
                        axis: "y_range",
                        ..
                    }
                ),
                "{range:?}"
            );
        }
    }
}
