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
mod figure;
mod font;
mod layout;
mod plan;
mod render;
mod style;
mod text;

pub use builders::{
    AgentTrack, StageOptions, learning_curves, sweep_plot, trajectory_stages,
    trajectory_stages_with,
};
pub use error::Error;
pub use figure::{
    Annotation, Figure, GREY, LineStyle, Marker, PALETTE, Panel, Series, palette_color,
};
pub use font::register_bundled_font;
pub use plan::{MAX_CANVAS_PIXELS, MAX_PANEL_SIDE, MIN_PANEL_SIDE};
pub use render::{render, render_rgb, render_svg};
