//! Drawing a planned figure with plotters, generic over the backend (SVG and
//! bitmap draw the same way).

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::element::ComposedElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::data::{self, LegendBox, LegendSpot, PanelLayout, Prepared};
use super::layout::{Ticks, clipped_polylines, dashes, decimate, format_value, split_sharp_turns};
use super::{Figure, Marker, Panel, PanelRanges, Plan, Series, Style, palette_color};

type DrawResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Outline of filled markers, so that a marker stays visible on a line of its
/// own colour.
const OUTLINE: RGBColor = RGBColor(30, 30, 30);
/// Shown in a panel with nothing drawable.
const EMPTY_NOTE: &str = "no finite data";

/// Font sizes at the reference panel size (see [`Style`]).
const TITLE_FONT: f64 = 24.0;
const CAPTION_FONT: f64 = 19.0;
const AXIS_FONT: f64 = 17.0;
const TICK_FONT: f64 = 14.0;
const LEGEND_FONT: f64 = 15.0;
const NOTE_FONT: f64 = 14.0;

fn has_text(text: &str) -> bool {
    !text.trim().is_empty()
}

fn font(size: f64) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

fn rgb(index: usize) -> RGBColor {
    let (r, g, b) = palette_color(index);
    RGBColor(r, g, b)
}

/// Padding above and below a title, at the reference size.
const TITLE_PAD: f64 = 10.0;
/// Padding above and below a panel caption, at the reference size.
const CAPTION_PAD: f64 = 6.0;

/// Smallest font a title or caption shrinks to when it is wider than its space.
const MIN_FONT: f64 = 9.0;

/// `size`, reduced so that `text` fits in `max_width` pixels (down to
/// [`MIN_FONT`]; longer text overflows).
pub(crate) fn fitted_size(text: &str, size: f64, max_width: u32) -> f64 {
    let width = ("sans-serif", size)
        .into_font()
        .box_size(text)
        .map_or(0, |(width, _)| width);
    if width <= max_width {
        size
    } else {
        (size * f64::from(max_width) / f64::from(width))
            .floor()
            .max(MIN_FONT)
    }
}

/// Font size of the figure title on a canvas `canvas_width` wide.
pub(crate) fn title_size(title: &str, style: Style, canvas_width: u32) -> f64 {
    let room = canvas_width.saturating_sub(2 * style.px(TITLE_PAD));
    fitted_size(title, style.font(TITLE_FONT), room)
}

/// Height of the figure's title band (text height plus padding) at font `size`,
/// zero without a title.
pub(crate) fn title_band(title: &str, size: f64, style: Style) -> u32 {
    if !has_text(title) {
        return 0;
    }
    let height = ("sans-serif", size)
        .into_font()
        .box_size(title)
        .map_or(size as u32, |(_, height)| height);
    height + 2 * style.px(TITLE_PAD)
}

/// Draws `text` centred at the top of `area` with `pad` pixels above and below,
/// and returns the rest of the area. (plotters' own `titled` pads by at most
/// 5 px, which crowds the edge.)
fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
    pad: u32,
) -> DrawResult<DrawingArea<DB, Shift>, DB> {
    let style = font(size).pos(Pos::new(HPos::Center, VPos::Top));
    let (_, height) = area.estimate_text_size(text, &style)?;
    let (width, _) = area.dim_in_pixel();
    area.draw_text(text, &style, ((width / 2) as i32, pad as i32))?;
    Ok(area.split_vertically(height + 2 * pad).1)
}

/// What the drawing is for; the bitmap needs help with wide polylines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Target {
    /// SVG: the viewer joins lines itself (miters limited by SVG's default).
    Svg,
    /// plotters' own rasteriser: wide polylines are split at sharp turns (see
    /// [`split_sharp_turns`]).
    Bitmap,
}

/// Draws `figure` on `root` (of the canvas size `plan` computed) and presents it.
pub(crate) fn figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    plan: &Plan,
    target: Target,
) -> DrawResult<(), DB> {
    root.fill(&WHITE)?;
    let style = plan.style;
    let body = if has_text(&figure.title) {
        titled(root, &figure.title, plan.title_size, style.px(TITLE_PAD))?
    } else {
        root.clone()
    };
    let cells = body.split_evenly((figure.rows(), figure.effective_columns()));
    for ((panel_data, cell), ranges) in figure.panels.iter().zip(&cells).zip(&plan.panels) {
        panel(cell, panel_data, *ranges, style, target)?;
    }
    root.present()
}

/// Margins and label areas of a panel, in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Geometry {
    pub(crate) left: u32,
    pub(crate) right: u32,
    pub(crate) top: u32,
    pub(crate) bottom: u32,
    pub(crate) x_labels: u32,
    pub(crate) y_labels: u32,
}

impl Geometry {
    fn new(style: Style) -> Self {
        Self {
            left: style.px(6.0),
            // Room for the last x tick label, which is centred on the axis end.
            right: style.px(26.0),
            top: style.px(10.0),
            bottom: style.px(6.0),
            x_labels: style.px(56.0),
            y_labels: style.px(80.0),
        }
    }

    /// Size of the plotting area (inside the axes) of a chart built with these
    /// margins on an area of `area` pixels.
    pub(crate) fn plot_px(self, area: (u32, u32)) -> (u32, u32) {
        (
            area.0
                .saturating_sub(self.left + self.right + self.y_labels)
                .max(1),
            area.1
                .saturating_sub(self.top + self.bottom + self.x_labels)
                .max(1),
        )
    }
}

/// A linear axis with precomputed ticks and labels (see [`Ticks`]).
struct Axis {
    coord: RangedCoordf64,
    ticks: Ticks,
}

impl Axis {
    fn new(range: super::layout::Interval, ticks: Ticks) -> Self {
        Self {
            coord: (range.lo..range.hi).into(),
            ticks,
        }
    }
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.coord.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.ticks.minor.clone()
        } else {
            self.ticks.positions()
        }
    }

    fn range(&self) -> Range<f64> {
        self.coord.range()
    }
}

impl ValueFormatter<f64> for Axis {
    fn format(value: &f64) -> String {
        format_value(*value)
    }

    fn format_ext(&self, value: &f64) -> String {
        self.ticks.label(*value)
    }
}

/// How one series or annotation looks: colour, stroke and marker size.
#[derive(Clone, Copy, Debug)]
struct Look {
    color: RGBColor,
    line: bool,
    /// Dash pattern `(on, off)` in pixels; `None` for a solid line.
    dash: Option<(f64, f64)>,
    marker: Marker,
    width: u32,
    radius: i32,
}

/// A marker glyph: a line (legend keys only), a filled shape and its outline or
/// stroke, all in pixels relative to the anchor. One concrete type for every
/// marker, so that any mix can go into one series or legend.
type Glyph<C, DB> = ComposedElement<
    C,
    DB,
    PathElement<(i32, i32)>,
    ComposedElement<(i32, i32), DB, Polygon<(i32, i32)>, PathElement<(i32, i32)>>,
>;

/// Vertices of a marker of radius `r` centred at `(cx, 0)`, and whether it is
/// stroked (the cross) rather than filled.
fn marker_outline(marker: Marker, r: i32, cx: i32) -> (Vec<(i32, i32)>, bool) {
    let r = f64::from(r);
    let at = |x: f64, y: f64| (cx + x.round() as i32, y.round() as i32);
    let regular = |n: u32, radius: f64, phase: f64| -> Vec<(i32, i32)> {
        (0..n)
            .map(|k| {
                let angle = phase + 2.0 * std::f64::consts::PI * f64::from(k) / f64::from(n);
                at(radius * angle.cos(), radius * angle.sin())
            })
            .collect()
    };
    match marker {
        Marker::None => (Vec::new(), false),
        Marker::Circle => (regular(20, r, 0.0), false),
        // A slightly larger triangle has about the area of the circle.
        Marker::Triangle => (regular(3, r * 1.3, -std::f64::consts::FRAC_PI_2), false),
        Marker::Square => {
            let h = r * 0.9;
            (vec![at(-h, -h), at(h, -h), at(h, h), at(-h, h)], false)
        }
        // Both diagonals in one stroke, through the centre twice.
        Marker::Cross => (
            vec![at(-r, -r), at(r, r), at(0.0, 0.0), at(r, -r), at(-r, r)],
            true,
        ),
    }
}

/// The glyph of `look` anchored at `at`, centred `offset` pixels right of it,
/// over a line of half-length `line_half` when `look.line` (legend keys).
fn glyph<C, DB: DrawingBackend>(at: C, look: Look, line_half: i32, offset: i32) -> Glyph<C, DB> {
    let line_style = if look.line && line_half > 0 {
        look.color.stroke_width(look.width)
    } else {
        TRANSPARENT.into()
    };
    let line = PathElement::new(
        vec![(offset - line_half, 0), (offset + line_half, 0)],
        line_style,
    );
    let (vertices, stroked) = marker_outline(look.marker, look.radius, offset);
    let (fill, edge) = if vertices.is_empty() {
        (TRANSPARENT.into(), TRANSPARENT.into())
    } else if stroked {
        (
            TRANSPARENT.into(),
            look.color.stroke_width(look.width.max(2)),
        )
    } else {
        (look.color.filled(), OUTLINE.stroke_width(1))
    };
    let mut edge_path = vertices.clone();
    if !stroked && let Some(&first) = vertices.first() {
        edge_path.push(first);
    }
    EmptyElement::at(at) + line + Polygon::new(vertices, fill) + PathElement::new(edge_path, edge)
}

/// Size of the legend box [`draw_legend`] draws for `labels`: lines 1.25 font
/// sizes apart (plotters' rule for its own legends), plus the key column and
/// margins.
fn legend_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: &[&str],
    style: &TextStyle,
    key_width: u32,
    margin: u32,
) -> DrawResult<LegendBox, DB> {
    let line_height = style.font.get_size() * 1.25;
    let (mut width, mut height) = (0, 0);
    for (index, label) in labels.iter().enumerate() {
        let (w, h) = area.estimate_text_size(label, style)?;
        width = width.max(w as i32);
        height = height.max((index as f64 * line_height).round() as i32 + h as i32);
    }
    Ok(LegendBox {
        size: (
            width + (key_width + 2 * margin) as i32,
            height + 2 * margin as i32,
        ),
        pad: 4.0,
    })
}

/// Sizes of the legend's key column, in pixels.
#[derive(Clone, Copy, Debug)]
struct LegendKeys {
    width: u32,
    margin: u32,
    line_half: i32,
}

/// Draws the legend box of `size` (from [`legend_box`]) with its top-left corner
/// at `origin` of `area`: one line per series, its key glyph then its label.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    origin: (i32, i32),
    size: (i32, i32),
    series: &[&Series],
    text: &TextStyle,
    keys: LegendKeys,
    style: Style,
) -> DrawResult<(), DB> {
    let (x0, y0) = origin;
    let corners = [(x0, y0), (x0 + size.0, y0 + size.1)];
    area.draw(&Rectangle::new(corners, WHITE.mix(0.92).filled()))?;
    area.draw(&Rectangle::new(corners, BLACK.mix(0.35)))?;
    let line_height = text.font.get_size() * 1.25;
    let margin = keys.margin as i32;
    let top_left = text.pos(Pos::new(HPos::Left, VPos::Top));
    for (index, entry) in series.iter().enumerate() {
        let y = y0 + margin + (index as f64 * line_height).round() as i32;
        let (_, height) = area.estimate_text_size(&entry.label, text)?;
        let centre = y + height as i32 / 2;
        let mut look = look_of(entry, style);
        if let (true, Some(pattern)) = (look.line, look.dash) {
            // The key's line in the series' pattern, then the marker alone.
            let x = f64::from(x0 + margin);
            let key = [(x, 0.0), (x + f64::from(2 * keys.line_half), 0.0)];
            for dash in dashes(&key, |p| p, pattern) {
                let ends: Vec<(i32, i32)> = dash
                    .iter()
                    .map(|&(px, _)| (px.round() as i32, centre))
                    .collect();
                area.draw(&PathElement::new(ends, look.color.stroke_width(look.width)))?;
            }
            look.line = false;
        }
        area.draw(&glyph::<_, DB>(
            (x0 + margin, centre),
            look,
            keys.line_half,
            keys.line_half,
        ))?;
        area.draw(&Text::new(
            entry.label.as_str(),
            (x0 + margin + keys.width as i32, y),
            top_left.clone(),
        ))?;
    }
    Ok(())
}

/// Draws one panel into `cell`.
fn panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    ranges: PanelRanges,
    style: Style,
    target: Target,
) -> DrawResult<(), DB> {
    let area = if has_text(&panel.title) {
        let room = cell
            .dim_in_pixel()
            .0
            .saturating_sub(2 * style.px(CAPTION_PAD));
        let size = fitted_size(&panel.title, style.font(CAPTION_FONT), room);
        titled(cell, &panel.title, size, style.px(CAPTION_PAD))?
    } else {
        cell.clone()
    };
    let tick_font = font(style.font(TICK_FONT));
    let axis_font = font(style.font(AXIS_FONT));
    let legend_font = font(style.font(LEGEND_FONT));
    let prepared = data::prepare(panel);
    let labelled: Vec<&Series> = panel
        .series
        .iter()
        .filter(|series| has_text(&series.label))
        .collect();
    let key_width = style.px(34.0);
    let legend_margin = style.px(7.0);
    let legend = if labelled.is_empty() {
        None
    } else {
        let labels: Vec<&str> = labelled.iter().map(|s| s.label.as_str()).collect();
        Some(legend_box(
            &area,
            &labels,
            &legend_font,
            key_width,
            legend_margin,
        )?)
    };

    // Lay out once with the default label area, then widen the y label area to
    // the widest tick label and lay out again.
    let mut geometry = Geometry::new(style);
    let first = data::layout_panel(
        panel,
        ranges,
        &prepared,
        geometry.plot_px(area.dim_in_pixel()),
        legend,
    );
    let mut widest = 0;
    for (_, label) in &first.y_ticks.major {
        widest = widest.max(area.estimate_text_size(label, &tick_font)?.0);
    }
    let description = if has_text(&panel.y_label) {
        area.estimate_text_size(&panel.y_label, &axis_font)?.1 + style.px(8.0)
    } else {
        0
    };
    geometry.y_labels = (widest + description + style.px(16.0)).max(style.px(48.0));
    let mut plot_px = geometry.plot_px(area.dim_in_pixel());
    let mut layout = data::layout_panel(panel, ranges, &prepared, plot_px, legend);
    // A legend that fits in no corner goes beside the plot, if that leaves the
    // plot at least half its width.
    let mut beside = None;
    if let (Some(LegendSpot::Outside { fallback }), Some(legend)) = (layout.legend, legend) {
        let gap = style.px(12.0);
        let extra = legend.size.0.max(0) as u32 + gap;
        if extra * 2 <= plot_px.0 {
            geometry.right += extra;
            plot_px = geometry.plot_px(area.dim_in_pixel());
            layout = data::layout_panel(panel, ranges, &prepared, plot_px, None);
            beside = Some((plot_px.0 + gap) as i32);
        } else {
            layout.legend = Some(LegendSpot::Inside(fallback));
        }
    }

    let mut chart = ChartBuilder::on(&area)
        .margin_left(geometry.left)
        .margin_right(geometry.right)
        .margin_top(geometry.top)
        .margin_bottom(geometry.bottom)
        .x_label_area_size(geometry.x_labels)
        .y_label_area_size(geometry.y_labels)
        .build_cartesian_2d(
            Axis::new(layout.rect.x, layout.x_ticks.clone()),
            Axis::new(layout.rect.y, layout.y_ticks.clone()),
        )?;
    {
        let mut mesh = chart.configure_mesh();
        mesh.label_style(tick_font.clone())
            .axis_desc_style(axis_font.clone())
            .bold_line_style(BLACK.mix(0.12))
            .light_line_style(BLACK.mix(0.045))
            .axis_style(BLACK.mix(0.8));
        if has_text(&panel.x_label) {
            mesh.x_desc(panel.x_label.as_str());
        }
        if has_text(&panel.y_label) {
            mesh.y_desc(panel.y_label.as_str());
        }
        mesh.draw()?;
    }

    draw_data(
        &mut chart, panel, &prepared, &layout, plot_px, style, target,
    )?;

    // The legend is drawn by hand rather than by plotters' series labels, which
    // clip to the plotting area and so cannot sit beside it.
    let (plot_x, plot_y) = {
        let (base_x, base_y) = area.get_base_pixel();
        let (x_range, y_range) = chart.plotting_area().get_pixel_range();
        (x_range.start - base_x, y_range.start - base_y)
    };
    let origin = match (beside, layout.legend, legend) {
        (Some(x), _, Some(_)) => Some((plot_x + x, plot_y)),
        (
            None,
            Some(LegendSpot::Inside(corner) | LegendSpot::Outside { fallback: corner }),
            Some(legend),
        ) => {
            let (x, y) = corner.origin(legend.size, plot_px);
            Some((plot_x + x, plot_y + y))
        }
        _ => None,
    };
    if let (Some(origin), Some(legend)) = (origin, legend) {
        let keys = LegendKeys {
            width: key_width,
            margin: legend_margin,
            line_half: (key_width as i32 - style.px(8.0) as i32) / 2,
        };
        draw_legend(
            &area,
            origin,
            legend.size,
            &labelled,
            &legend_font,
            keys,
            style,
        )?;
    }

    if prepared.has_no_data() {
        let centre = (
            layout.rect.x.lo / 2.0 + layout.rect.x.hi / 2.0,
            layout.rect.y.lo / 2.0 + layout.rect.y.hi / 2.0,
        );
        let note = font(style.font(NOTE_FONT))
            .color(&RGBColor(110, 110, 110))
            .pos(Pos::new(HPos::Center, VPos::Center));
        chart.draw_series(std::iter::once(Text::new(EMPTY_NOTE, centre, note)))?;
    }
    Ok(())
}

fn look_of(series: &Series, style: Style) -> Look {
    Look {
        color: rgb(series.color),
        line: series.line,
        dash: series
            .line_style
            .pattern()
            .map(|(on, off)| (on * style.scale, off * style.scale)),
        marker: series.marker,
        width: style.px(2.0),
        radius: style.px(4.5) as i32,
    }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Range bars, lines, markers, then annotations on top.
fn draw_data<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    panel: &Panel,
    prepared: &Prepared,
    layout: &PanelLayout,
    plot_px: (u32, u32),
    style: Style,
    target: Target,
) -> DrawResult<(), DB> {
    let rect = layout.rect;
    for (series, data) in panel.series.iter().zip(&prepared.series) {
        let color = rgb(series.color);
        let bar_style = color.stroke_width(style.px(1.6));
        let cap = style.px(5.0) as i32;
        for bar in &data.bars {
            if !rect.x.contains(bar.x) || bar.hi < rect.y.lo || bar.lo > rect.y.hi {
                continue;
            }
            let lo = bar.lo.max(rect.y.lo);
            let hi = bar.hi.min(rect.y.hi);
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(bar.x, lo), (bar.x, hi)],
                bar_style,
            )))?;
            // A cap marks a real end; a clamped end has none.
            let ends = [(bar.lo, lo), (bar.hi, hi)];
            chart.draw_series(
                ends.into_iter()
                    .filter(|(end, shown)| end.to_bits() == shown.to_bits())
                    .map(|(_, shown)| {
                        EmptyElement::at((bar.x, shown))
                            + PathElement::new(vec![(-cap, 0), (cap, 0)], bar_style)
                    }),
            )?;
        }
    }
    for (series, data) in panel.series.iter().zip(&prepared.series) {
        let look = look_of(series, style);
        let line_style = look.color.stroke_width(look.width);
        for run in &data.runs {
            let lines = clipped_polylines(run, rect);
            if series.line {
                let pieces = lines.iter().filter(|line| line.len() > 1).flat_map(|line| {
                    let thin = decimate(line, rect, plot_px);
                    let broken = match look.dash {
                        Some(pattern) => dashes(&thin, |p| rect.to_pixel(p, plot_px), pattern),
                        None => vec![thin],
                    };
                    broken.into_iter().flat_map(move |piece| {
                        if look.width > 1 && target == Target::Bitmap {
                            split_sharp_turns(&piece, rect, plot_px)
                        } else {
                            vec![piece]
                        }
                    })
                });
                chart.draw_series(pieces.map(|piece| PathElement::new(piece, line_style)))?;
            }
            let isolated = |line: &&Vec<(f64, f64)>| line.len() == 1;
            if series.marker != Marker::None {
                chart.draw_series(
                    run.iter()
                        .filter(|point| rect.contains(**point))
                        .map(|&point| glyph(point, look, 0, 0)),
                )?;
            } else if !series.line || lines.iter().any(|line| isolated(&line)) {
                // Without a marker, points not on a line are still shown as dots.
                let dot = style.px(2.5) as i32;
                let dots: Vec<(f64, f64)> = if series.line {
                    lines.iter().filter(isolated).map(|line| line[0]).collect()
                } else {
                    run.iter().copied().filter(|p| rect.contains(*p)).collect()
                };
                chart.draw_series(
                    dots.into_iter()
                        .map(|point| Circle::new(point, dot, look.color.filled())),
                )?;
            }
        }
    }
    let text_size = style.font(NOTE_FONT);
    for (annotation, at) in panel.annotations.iter().zip(&prepared.annotations) {
        let Some(at) = *at else { continue };
        if !rect.contains(at) {
            continue;
        }
        let look = Look {
            color: rgb(annotation.color),
            line: false,
            dash: None,
            marker: annotation.marker,
            width: style.px(2.0),
            radius: style.px(6.0) as i32,
        };
        if annotation.marker != Marker::None {
            chart.draw_series(std::iter::once(glyph(at, look, 0, 0)))?;
        }
        if let Some(text) = annotation.text.as_ref().filter(|text| has_text(text)) {
            // Put the text on the side with room: left of markers near the
            // right edge, below markers near the top.
            let (px, py) = rect.to_pixel(at, plot_px);
            let gap = look.radius + style.px(3.0) as i32;
            let (h_pos, dx) = if px > 0.7 * f64::from(plot_px.0) {
                (HPos::Right, -gap)
            } else {
                (HPos::Left, gap)
            };
            let (v_pos, dy) = if py < 0.12 * f64::from(plot_px.1) {
                (VPos::Top, gap / 2)
            } else {
                (VPos::Bottom, -gap / 2)
            };
            let text_style = font(text_size)
                .color(&look.color)
                .pos(Pos::new(h_pos, v_pos));
            chart.draw_series(std::iter::once(
                EmptyElement::at(at) + Text::new(text.clone(), (dx, dy), text_style),
            ))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn geometry_matches_the_plotting_area_plotters_builds() {
        crate::register_bundled_font().unwrap();
        let style = Style::new((600, 460));
        let geometry = Geometry::new(style);
        let mut buffer = vec![0; 600 * 460 * 3];
        let root = BitMapBackend::with_buffer(&mut buffer, (600, 460)).into_drawing_area();
        let area = titled(&root, "caption", style.font(CAPTION_FONT), 6).unwrap();
        let chart = ChartBuilder::on(&area)
            .margin_left(geometry.left)
            .margin_right(geometry.right)
            .margin_top(geometry.top)
            .margin_bottom(geometry.bottom)
            .x_label_area_size(geometry.x_labels)
            .y_label_area_size(geometry.y_labels)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .unwrap();
        assert_eq!(
            chart.plotting_area().dim_in_pixel(),
            geometry.plot_px(area.dim_in_pixel())
        );
    }
}
