//! Drawing a planned figure with plotters, generic over the backend (SVG and
//! bitmap draw the same way).
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::data::{self, LegendSpot, PanelLayout, Prepared};
use crate::figure::{Figure, Marker, Panel, Series};
use crate::layout::{clipped_polylines, dashes, decimate, split_sharp_turns};
use crate::plan::{PanelRanges, Plan};
use crate::style::Style;
use crate::text::{
    AXIS_FONT, CAPTION_FONT, CAPTION_PAD, DrawResult, LEGEND_FONT, NOTE_FONT, TICK_FONT, TITLE_PAD,
    fitted_size, font, has_text, titled,
};

mod axis;
mod legend;
mod look;

use axis::Axis;
use legend::{LegendKeys, draw_legend, legend_box};
use look::{Look, glyph, look_of, rgb};

/// Shown in a panel with nothing drawable.
const EMPTY_NOTE: &str = "no finite data";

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
struct Geometry {
    left: u32,
    right: u32,
    top: u32,
    bottom: u32,
    x_labels: u32,
    y_labels: u32,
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

    /// A chart builder on `area` with these margins and label areas.
    fn chart_on<'a, 'b, DB: DrawingBackend>(
        self,
        area: &'a DrawingArea<DB, Shift>,
    ) -> ChartBuilder<'a, 'b, DB> {
        let mut builder = ChartBuilder::on(area);
        builder
            .margin_left(self.left)
            .margin_right(self.right)
            .margin_top(self.top)
            .margin_bottom(self.bottom)
            .x_label_area_size(self.x_labels)
            .y_label_area_size(self.y_labels);
        builder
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

    let mut chart = geometry.chart_on(&area).build_cartesian_2d(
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
        let chart = geometry
            .chart_on(&area)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .unwrap();
        assert_eq!(
            chart.plotting_area().dim_in_pixel(),
            geometry.plot_px(area.dim_in_pixel())
        );
    }
}
