//! The figure as plain data: [`Figure`] holds [`Panel`]s of [`Series`] and
//! [`Annotation`]s, drawn with [`Marker`]s, [`LineStyle`]s and [`PALETTE`] colours.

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
    pub(crate) fn pattern(self) -> Option<(f64, f64)> {
        match self {
            LineStyle::Solid => None,
            LineStyle::Dashed => Some((9.0, 5.0)),
            LineStyle::Dotted => Some((2.0, 4.0)),
        }
    }
}

/// Builder setters, one per field: `fn with_x(x: T)` returns `self` with the field
/// `x` set, under the docs written above it.
macro_rules! setters {
    ($($(#[doc = $doc:literal])* fn $name:ident($field:ident: $type:ty);)+) => {
        $(
            $(#[doc = $doc])*
            #[must_use]
            pub fn $name(mut self, $field: $type) -> Self {
                self.$field = $field;
                self
            }
        )+
    };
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

    setters! {
        /// This series with a marker at every point.
        fn with_marker(marker: Marker);
        /// This series with its line drawn in `line_style`.
        fn with_line_style(line_style: LineStyle);
        /// This series with vertical range bars `(x, lo, hi)`.
        fn with_ranges(ranges: Vec<(f64, f64, f64)>);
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
    /// `hi - lo > 1e-9 max(|lo|, |hi|)` (else [`Error::AxisRange`](crate::Error::AxisRange)).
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
    /// [`MIN_PANEL_SIDE`](crate::MIN_PANEL_SIDE)`..=`[`MAX_PANEL_SIDE`](crate::MAX_PANEL_SIDE).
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

    pub(crate) fn effective_columns(&self) -> usize {
        self.columns.min(self.panels.len()).max(1)
    }

    pub(crate) fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.effective_columns())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_wraps_and_starts_red() {
        assert_eq!(palette_color(0), (214, 39, 40));
        assert_eq!(palette_color(16), palette_color(0));
        let distinct: std::collections::HashSet<_> = PALETTE.iter().collect();
        assert_eq!(distinct.len(), PALETTE.len());
    }
}
