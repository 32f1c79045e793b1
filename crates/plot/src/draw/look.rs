//! How a series or annotation looks ([`Look`]): palette colours, strokes and the
//! marker glyphs drawn in the plot and in legend keys.

use plotters::element::ComposedElement;
use plotters::prelude::*;

use crate::figure::{Marker, Series, palette_color};
use crate::style::Style;

/// Outline of filled markers, so that a marker stays visible on a line of its
/// own colour.
const OUTLINE: RGBColor = RGBColor(30, 30, 30);

pub(super) fn rgb(index: usize) -> RGBColor {
    let (r, g, b) = palette_color(index);
    RGBColor(r, g, b)
}

/// How one series or annotation looks: colour, stroke and marker size.
#[derive(Clone, Copy, Debug)]
pub(super) struct Look {
    pub(super) color: RGBColor,
    pub(super) line: bool,
    /// Dash pattern `(on, off)` in pixels; `None` for a solid line.
    pub(super) dash: Option<(f64, f64)>,
    pub(super) marker: Marker,
    pub(super) width: u32,
    pub(super) radius: i32,
}

/// A marker glyph: a line (legend keys only), a filled shape and its outline or
/// stroke, all in pixels relative to the anchor. One concrete type for every
/// marker, so that any mix can go into one series or legend.
pub(super) type Glyph<C, DB> = ComposedElement<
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
pub(super) fn glyph<C, DB: DrawingBackend>(
    at: C,
    look: Look,
    line_half: i32,
    offset: i32,
) -> Glyph<C, DB> {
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

/// The look of `series` at `style`.
pub(super) fn look_of(series: &Series, style: Style) -> Look {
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
