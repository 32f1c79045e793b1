use std::path::PathBuf;

/// Everything that can go wrong in this crate: an invalid figure, a bad output
/// path, a drawing failure or a file error. Each variant names the offending
/// field or path and its value.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// `Figure::panels` is empty: there is nothing to render.
    #[error("figure `{title}` has no panels (figure.panels is empty)")]
    NoPanels {
        /// The figure's title.
        title: String,
    },
    /// `Figure::columns` is zero.
    #[error("figure.columns = {columns}: need at least 1 column")]
    ZeroColumns {
        /// The value given.
        columns: usize,
    },
    /// `Figure::panel_size` is too small for axes and labels, or too large.
    #[error("figure.panel_size = ({width}, {height}) px: each side must lie in {min}..={max} px")]
    PanelSize {
        /// Width given.
        width: u32,
        /// Height given.
        height: u32,
        /// Smallest side accepted.
        min: u32,
        /// Largest side accepted.
        max: u32,
    },
    /// The whole canvas (all panels plus the title band) would be too large.
    #[error("canvas of {width} x {height} px exceeds the limit of {max_pixels} pixels")]
    CanvasTooLarge {
        /// Canvas width in pixels.
        width: u64,
        /// Canvas height in pixels.
        height: u64,
        /// Largest pixel count accepted.
        max_pixels: u64,
    },
    /// An explicit axis range (`Panel::x_range` / `Panel::y_range`) is not a finite
    /// interval with `lo < hi`, `|lo|, |hi| <= 1e150` and a span above 1e-9 of
    /// its magnitude (and `lo > 0` on a logarithmic axis).
    #[error(
        "panels[{panel}].{axis} = ({lo}, {hi}): need finite lo < hi within ±1e150, \
         hi - lo > 1e-9 max(|lo|, |hi|){log_note}"
    )]
    AxisRange {
        /// Index of the panel in `Figure::panels`.
        panel: usize,
        /// `"x_range"` or `"y_range"`.
        axis: &'static str,
        /// Lower bound given.
        lo: f64,
        /// Upper bound given.
        hi: f64,
        /// `", and lo > 0 on a log axis"` when the axis is logarithmic, else empty.
        log_note: &'static str,
    },
    /// The output stem names no file (`""`, `"/"`, `".."`).
    #[error("output stem `{}` names no file", stem.display())]
    InvalidStem {
        /// The stem given.
        stem: PathBuf,
    },
    /// The bundled font could not be parsed (a corrupt build).
    #[error("the bundled font `{name}` is not a valid TrueType font")]
    Font {
        /// File name of the bundled font.
        name: &'static str,
    },
    /// plotters failed while drawing (before any file was touched).
    #[error("drawing the {format} of figure `{title}` failed: {message}")]
    Draw {
        /// `"SVG"` or `"PNG"`.
        format: &'static str,
        /// The figure's title.
        title: String,
        /// plotters' description of the failure.
        message: String,
    },
    /// A file could not be written (missing or read-only directory, full disk...).
    /// No partial file remains at `path`. The message names the file; the reason is
    /// the [`source`](std::error::Error::source) (a reporter that prints the chain,
    /// such as the command line's, shows both: ``cannot write `PATH`: REASON``).
    #[error("cannot write `{}`", path.display())]
    Io {
        /// The file that was to be written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}
