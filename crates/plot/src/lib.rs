//! # skfacl-plot
//!
//! Data-driven figures: describe a [`Figure`] as plain data (panels of series and
//! annotations), then [`render`] it to SVG and PNG, or to memory with
//! [`render_svg`] and [`render_rgb`]. A font (DejaVu Sans) is bundled, so
//! rendering needs no system font library.
//!
//! Of the workspace the crate depends only on the file writer `skfacl-io`, and it
//! knows nothing about pursuit games: `skfacl-bench-harness` feeds it the reproduction's data. The
//! builders [`trajectory_stages`], [`learning_curves`] and [`sweep_plot`] give
//! the figure styles of the paper (Figs. 9–14 and 16, 15, and 17).
//!
//! ```
//! use skfacl_plot::{AgentTrack, Figure, Marker, Panel, Series, render, render_svg, trajectory_stages};
//!
//! // A hand-built panel, rendered to an SVG document in memory.
//! let mut panel = Panel::new("(a) a parabola", "x", "y");
//! let points: Vec<(f64, f64)> = (0..=20).map(|k| (f64::from(k), f64::from(k * k))).collect();
//! panel.series.push(Series::line("x²", points, 1).with_marker(Marker::Circle));
//! let svg = render_svg(&Figure::new("Quick start", vec![panel], 1, (400, 300)))?;
//! assert!(svg.starts_with("<svg") && svg.contains("(a) a parabola"));
//!
//! // A straight evader and a pursuer turning after it, 100 steps of 1 s, as the
//! // four time stages of the paper's trajectory figures, written to files.
//! let evader: Vec<(f64, f64)> = (0..=100).map(|k| (50.0 * f64::from(k), 0.0)).collect();
//! let pursuer: Vec<(f64, f64)> = (0..=100)
//!     .map(|k| (3000.0 + 10.0 * f64::from(k), 2000.0 - 20.0 * f64::from(k)))
//!     .collect();
//! let figure = trajectory_stages(
//!     "Knowledge control, no speed error",
//!     &[
//!         AgentTrack::new("E0", evader, true).with_event(60, "E0 turns"),
//!         AgentTrack::new("P0", pursuer, false),
//!     ],
//!     &[25, 50, 75, 100],
//! );
//! assert_eq!(figure.panels.len(), 4);
//!
//! let dir = tempfile::tempdir()?;
//! let [svg, png] = render(&figure, &dir.path().join("fig9"))?;
//! assert!(std::fs::read_to_string(&svg)?.contains("(d) t = 0-100 s"));
//! assert!(std::fs::read(&png)?.starts_with(b"\x89PNG"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Rules for data
//! - **Non-finite values are skipped.** A point with a NaN or infinite
//!   coordinate (or one beyond ±1e150 on a linear axis, where tick arithmetic
//!   would overflow) is not drawn and breaks its line: the two sides are drawn
//!   as separate polylines. On a logarithmic axis (`Panel::log_y`), points with
//!   `y <= 0` are skipped the same way.
//! - **Range bars** `(x, lo, hi)` with a non-finite value are skipped; `lo > hi`
//!   is swapped. On a log axis a bar with `hi <= 0` is skipped and one with
//!   `lo <= 0` runs down to the bottom edge without a lower cap.
//! - **A panel with no drawable data is still drawn**, with its axes on a unit
//!   range and the note "no finite data" in the middle, so a failed run still
//!   yields a complete figure. An empty figure (no panels) is an error.
//! - **A series with no points and no ranges** draws nothing but keeps its
//!   legend entry: use it for marker keys. A series with neither `line` nor a
//!   marker is drawn as small dots.
//! - **Colours** are indices into [`PALETTE`], taken modulo its length.
//! - **Line styles** ([`LineStyle`]): solid, dashed or dotted; the pattern runs
//!   on across the points of a line and is measured in pixels, so it looks the
//!   same on linear and log axes. The legend key shows it.
//!
//! # Axes
//! Automatic ranges cover every drawable value (points, bars, annotations and
//! `Panel::include`) plus 5 % on each side; a single value or a set of equal
//! values is widened to ±5 % of its magnitude (±1 around zero). `equal_aspect`
//! widens the automatic axis that is shorter in units per pixel, so one unit has
//! the same length on both axes; it is ignored on log panels. Explicit
//! `x_range`/`y_range` are used exactly and clip the data.
//!
//! The legend goes into the corner of the plot where it covers no data. If every
//! corner covers some, the top of an automatic y axis is raised to make room,
//! by at most 30 % of the plot's height; failing that, the legend goes beside
//! the plot (which narrows), or, in a panel too narrow for that, into the corner
//! covering the least. Figure titles and panel captions wider than their space
//! are set in a smaller font (down to 9 px).
//!
//! # Output
//! [`render`] writes `<stem>.svg` and `<stem>.png`, each atomically and durably
//! through `skfacl-io` (temporary file in the same directory, fsync, rename,
//! fsync of the directory; mode `0o644`), after all
//! drawing has succeeded in memory. Output is deterministic: the same figure
//! gives the same bytes. Long polylines are thinned before drawing to at most
//! four points per pixel column (the first, lowest, highest and last of each
//! run of points in the column), which leaves the drawn pixels as they were and
//! keeps a 50,000-episode learning curve small and fast. In the PNG, lines
//! wider than 1 px are split at turns sharper than 60° (plotters' rasteriser
//! draws such joins with long spikes and fills overlaps as holes). Text uses the bundled DejaVu Sans (see
//! [`register_bundled_font`]), so no system font is needed; the SVG names the
//! family `sans-serif` and leaves the glyphs to the viewer.

mod builders;
mod data;
mod draw;
mod error;
mod layout;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::prelude::{BitMapBackend, DrawingBackend, IntoDrawingArea, SVGBackend};
use plotters::style::FontStyle;

pub use builders::{
    AgentTrack, StageOptions, learning_curves, sweep_plot, trajectory_stages,
    trajectory_stages_with,
};
pub use error::Error;

use layout::Interval;

/// DejaVu Sans, bundled so that PNG text renders without system fonts. Its
/// licence ships beside it (`assets/fonts/DejaVu-LICENSE.txt`).
const DEJAVU_SANS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// Smallest panel side accepted by [`render`], in pixels: axes, tick labels and
/// a caption need about this much.
pub const MIN_PANEL_SIDE: u32 = 160;
/// Largest panel side accepted by [`render`], in pixels.
pub const MAX_PANEL_SIDE: u32 = 8192;
/// Largest canvas (all panels plus the title band) accepted by [`render`], in
/// pixels; the PNG is drawn in memory at 3 bytes per pixel first.
pub const MAX_CANVAS_PIXELS: u64 = 1 << 25;

/// The colour palette, as RGB. Index 0 is red (the evader in trajectory
/// figures); the others are distinct and readable on white. Indices wrap.
pub const PALETTE: [(u8, u8, u8); 16] = [
    (214, 39, 40),   // red
    (31, 119, 180),  // blue
    (44, 160, 44),   // green
    (255, 127, 14),  // orange
    (148, 103, 189), // purple
    (140, 86, 75),   // brown
    (227, 119, 194), // pink
    (127, 127, 127), // grey
    (188, 189, 34),  // olive
    (23, 190, 207),  // cyan
    (0, 0, 128),     // navy
    (0, 128, 128),   // teal
    (128, 0, 0),     // maroon
    (0, 100, 0),     // dark green
    (184, 134, 11),  // dark gold
    (112, 128, 144), // slate
];

/// Palette index of the neutral grey used for legend keys.
pub const GREY: usize = 7;

/// The RGB colour of palette index `index` (taken modulo [`PALETTE`]'s length).
pub fn palette_color(index: usize) -> (u8, u8, u8) {
    PALETTE[index % PALETTE.len()]
}

/// A point marker.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Marker {
    /// No marker.
    #[default]
    None,
    /// A filled circle.
    Circle,
    /// A filled upward triangle.
    Triangle,
    /// A diagonal cross (×).
    Cross,
    /// A filled square.
    Square,
}

/// How a series' line is drawn: solid, or broken into dashes or dots (so that
/// series of one colour stay apart, in the plot and in the legend).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LineStyle {
    /// One unbroken line.
    #[default]
    Solid,
    /// Dashes of about 9 px with gaps of 5 px (at the reference panel size).
    Dashed,
    /// Dots of about 2 px with gaps of 4 px.
    Dotted,
}

impl LineStyle {
    /// `(on, off)` lengths of the pattern in pixels at the reference panel size;
    /// `None` for a solid line.
    fn pattern(self) -> Option<(f64, f64)> {
        match self {
            LineStyle::Solid => None,
            LineStyle::Dashed => Some((9.0, 5.0)),
            LineStyle::Dotted => Some((2.0, 4.0)),
        }
    }
}

/// One data series of a panel: a polyline, markers, vertical range bars, or any
/// combination.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Legend text; an empty label gives no legend entry.
    pub label: String,
    /// The data points, drawn in order.
    pub points: Vec<(f64, f64)>,
    /// Index into [`PALETTE`] (wraps).
    pub color: usize,
    /// Join the points with a line.
    pub line: bool,
    /// How the line is drawn (in the legend too).
    pub line_style: LineStyle,
    /// Marker drawn at every point.
    pub marker: Marker,
    /// Vertical range bars `(x, lo, hi)`, drawn with caps under the points.
    pub ranges: Vec<(f64, f64, f64)>,
}

impl Series {
    /// A plain polyline.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            line: true,
            ..Self::default()
        }
    }

    /// Markers only, no line.
    pub fn scatter(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: usize,
        marker: Marker,
    ) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            marker,
            ..Self::default()
        }
    }

    /// A legend entry that draws nothing (a key for annotation markers).
    pub fn legend_key(label: impl Into<String>, color: usize, marker: Marker) -> Self {
        Self::scatter(label, Vec::new(), color, marker)
    }

    /// This series with a marker at every point.
    #[must_use]
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.marker = marker;
        self
    }

    /// This series with its line drawn in `style`.
    #[must_use]
    pub fn with_line_style(mut self, style: LineStyle) -> Self {
        self.line_style = style;
        self
    }

    /// This series with vertical range bars `(x, lo, hi)`.
    #[must_use]
    pub fn with_ranges(mut self, ranges: Vec<(f64, f64, f64)>) -> Self {
        self.ranges = ranges;
        self
    }
}

/// A marker with optional text at one point: start and end positions, "E0 turns".
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Annotation {
    /// Where, in data coordinates. Skipped if not drawable (see the module docs).
    pub at: (f64, f64),
    /// The marker; [`Marker::None`] gives text only.
    pub marker: Marker,
    /// Index into [`PALETTE`] (wraps), for the marker and the text.
    pub color: usize,
    /// Text beside the marker.
    pub text: Option<String>,
}

impl Annotation {
    /// A marker without text.
    pub fn marker(at: (f64, f64), marker: Marker, color: usize) -> Self {
        Self {
            at,
            marker,
            color,
            text: None,
        }
    }

    /// This annotation with `text` beside its marker.
    #[must_use]
    pub fn with_text(mut self, text: impl Into<String>) -> Self {
        self.text = Some(text.into());
        self
    }
}

/// One chart: axes, series, annotations, legend.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Panel {
    /// Caption above the chart; empty for none.
    pub title: String,
    /// x axis label; empty for none.
    pub x_label: String,
    /// y axis label; empty for none.
    pub y_label: String,
    /// The data.
    pub series: Vec<Series>,
    /// Markers and notes drawn over the data.
    pub annotations: Vec<Annotation>,
    /// Same length per unit on both axes (trajectories). Ignored when `log_y`.
    pub equal_aspect: bool,
    /// Logarithmic y axis (learning curves); `y <= 0` is skipped.
    pub log_y: bool,
    /// Exact x range `(lo, hi)` instead of the automatic one; data outside is
    /// clipped. Must be finite with `lo < hi`, `|lo|, |hi| <= 1e150` and
    /// `hi - lo > 1e-9 max(|lo|, |hi|)` (else [`Error::AxisRange`]).
    pub x_range: Option<(f64, f64)>,
    /// Exact y range, as `x_range`; on a log axis `lo` must be positive.
    pub y_range: Option<(f64, f64)>,
    /// Extra points the automatic ranges must cover, not drawn (e.g. the whole
    /// trajectory, so that every stage panel of a figure shares its axes).
    pub include: Vec<(f64, f64)>,
}

impl Panel {
    /// An empty panel with a caption and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }
}

/// A grid of panels under a title.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Title above all panels; empty for none.
    pub title: String,
    /// The panels, filled into the grid row by row.
    pub panels: Vec<Panel>,
    /// Panels per row (at least 1; more than there are panels counts as the
    /// number of panels).
    pub columns: usize,
    /// Size of each panel in pixels, `(width, height)`, each side in
    /// [`MIN_PANEL_SIDE`]`..=`[`MAX_PANEL_SIDE`].
    pub panel_size: (u32, u32),
}

impl Default for Figure {
    fn default() -> Self {
        Self {
            title: String::new(),
            panels: Vec::new(),
            columns: 1,
            panel_size: (640, 480),
        }
    }
}

impl Figure {
    /// A figure with `panels` in `columns` columns of `panel_size` pixels.
    pub fn new(
        title: impl Into<String>,
        panels: Vec<Panel>,
        columns: usize,
        panel_size: (u32, u32),
    ) -> Self {
        Self {
            title: title.into(),
            panels,
            columns,
            panel_size,
        }
    }

    /// Canvas size in pixels, `(width, height)`, after the checks [`render`]
    /// makes.
    ///
    /// # Errors
    /// As [`render`], except for file errors.
    pub fn canvas_size(&self) -> Result<(u32, u32), Error> {
        register_bundled_font()?;
        Ok(Plan::new(self)?.canvas)
    }

    fn effective_columns(&self) -> usize {
        self.columns.min(self.panels.len()).max(1)
    }

    fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.effective_columns())
    }
}

/// Registers the bundled DejaVu Sans as plotters' `sans-serif` font (once per
/// process; later calls are free). [`render`] calls it; call it yourself only if
/// you draw with plotters directly.
///
/// # Errors
/// [`Error::Font`] if the bundled font does not parse (a corrupt build).
pub fn register_bundled_font() -> Result<(), Error> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let registered = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if registered {
        Ok(())
    } else {
        Err(Error::Font {
            name: "DejaVuSans.ttf",
        })
    }
}

/// Renders `figure` to `<stem>.svg` and `<stem>.png` and returns both paths, in
/// that order. The suffixes are appended to the stem's file name
/// (`out/fig9.case1` gives `out/fig9.case1.svg`); the directory must exist.
///
/// Both images are drawn in memory first, so a drawing error touches no file;
/// each file is then replaced atomically, so no half-written file ever remains.
///
/// # Errors
/// - [`Error::NoPanels`], [`Error::ZeroColumns`], [`Error::PanelSize`],
///   [`Error::CanvasTooLarge`], [`Error::AxisRange`]: the figure is invalid.
/// - [`Error::InvalidStem`]: `stem` names no file.
/// - [`Error::Io`]: a file could not be written (the SVG may already have been
///   replaced when the PNG fails).
/// - [`Error::Draw`], [`Error::Font`]: plotters failed.
pub fn render(figure: &Figure, stem: &Path) -> Result<[PathBuf; 2], Error> {
    let svg_path = with_suffix(stem, "svg")?;
    let png_path = with_suffix(stem, "png")?;
    let svg = render_svg(figure)?;
    let (rgb, (width, height)) = render_rgb(figure)?;
    skfacl_io::write_atomic(&svg_path, svg.as_bytes()).map_err(|source| Error::Io {
        path: svg_path.clone(),
        source,
    })?;
    skfacl_io::write_atomic_with(&png_path, |temp| {
        // Create the file ourselves first, so that a missing or read-only
        // directory is reported as the I/O error it is.
        std::fs::File::create(temp)?;
        let mut backend = BitMapBackend::new(temp, (width, height));
        backend
            .blit_bitmap((0, 0), (width, height), &rgb)
            .and_then(|()| backend.present())
            .map_err(|error| std::io::Error::other(error.to_string()))
    })
    .map_err(|source| Error::Io {
        path: png_path.clone(),
        source,
    })?;
    Ok([svg_path, png_path])
}

/// Renders `figure` to an SVG document in memory.
///
/// # Errors
/// As [`render`], except for file errors.
pub fn render_svg(figure: &Figure) -> Result<String, Error> {
    register_bundled_font()?;
    let plan = Plan::new(figure)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, plan.canvas).into_drawing_area();
        draw::figure(&root, figure, &plan, draw::Target::Svg).map_err(|error| Error::Draw {
            format: "SVG",
            title: figure.title.clone(),
            message: error.to_string(),
        })?;
    }
    Ok(svg)
}

/// Renders `figure` to an RGB buffer (3 bytes per pixel, row-major) and returns
/// it with the canvas size.
///
/// # Errors
/// As [`render`], except for file errors.
pub fn render_rgb(figure: &Figure) -> Result<(Vec<u8>, (u32, u32)), Error> {
    register_bundled_font()?;
    let plan = Plan::new(figure)?;
    let (width, height) = plan.canvas;
    // Bounded by MAX_CANVAS_PIXELS, checked in Plan::new.
    let mut rgb = vec![0; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, plan.canvas).into_drawing_area();
        draw::figure(&root, figure, &plan, draw::Target::Bitmap).map_err(|error| Error::Draw {
            format: "PNG",
            title: figure.title.clone(),
            message: error.to_string(),
        })?;
    }
    Ok((rgb, plan.canvas))
}

/// `stem` with `.suffix` appended to its file name.
fn with_suffix(stem: &Path, suffix: &str) -> Result<PathBuf, Error> {
    let name = stem.file_name().ok_or_else(|| Error::InvalidStem {
        stem: stem.to_path_buf(),
    })?;
    let mut name = name.to_os_string();
    name.push(".");
    name.push(suffix);
    Ok(stem.with_file_name(name))
}

/// Sizes of text and strokes, scaled with the panel size so that a larger panel
/// is a magnified one rather than a sparser one.
#[derive(Clone, Copy, Debug)]
struct Style {
    scale: f64,
}

impl Style {
    fn new(panel_size: (u32, u32)) -> Self {
        let scale = (f64::from(panel_size.0) / 600.0)
            .min(f64::from(panel_size.1) / 460.0)
            .clamp(0.6, 4.0);
        Self { scale }
    }

    /// `base` pixels at the reference panel size of 600 x 460.
    fn px(self, base: f64) -> u32 {
        (base * self.scale).round().max(1.0) as u32
    }

    fn font(self, base: f64) -> f64 {
        (base * self.scale).round().max(8.0)
    }
}

/// Everything decided before drawing: the validated figure's canvas, the title
/// band and each panel's validated explicit ranges.
#[derive(Debug)]
struct Plan {
    canvas: (u32, u32),
    style: Style,
    /// Font size of the figure title, shrunk to fit the canvas width.
    title_size: f64,
    panels: Vec<PanelRanges>,
}

/// Explicit ranges of one panel, validated and in plotting space (log10 for a
/// log axis).
#[derive(Clone, Copy, Debug)]
struct PanelRanges {
    x: Option<Interval>,
    y: Option<Interval>,
}

impl Plan {
    fn new(figure: &Figure) -> Result<Self, Error> {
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
        let title_size = draw::title_size(
            &figure.title,
            style,
            u32::try_from(canvas_width).unwrap_or(u32::MAX),
        );
        let title_band = draw::title_band(&figure.title, title_size, style);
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
    fn suffixes_are_appended_to_the_file_name() {
        let path = with_suffix(Path::new("out/fig9.case1"), "svg").unwrap();
        assert_eq!(path, Path::new("out/fig9.case1.svg"));
        assert!(matches!(
            with_suffix(Path::new(".."), "svg"),
            Err(Error::InvalidStem { .. })
        ));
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

    #[test]
    fn palette_wraps_and_starts_red() {
        assert_eq!(palette_color(0), (214, 39, 40));
        assert_eq!(palette_color(16), palette_color(0));
        let distinct: std::collections::HashSet<_> = PALETTE.iter().collect();
        assert_eq!(distinct.len(), PALETTE.len());
    }
}
