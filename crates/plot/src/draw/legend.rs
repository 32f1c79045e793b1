//! The legend: the size of its box, and drawing it (a key glyph and a label per
//! series).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::look::{glyph, look_of};
use crate::data::LegendBox;
use crate::figure::Series;
use crate::layout::dashes;
use crate::style::Style;
use crate::text::DrawResult;

/// Size of the legend box [`draw_legend`] draws for `labels`: lines 1.25 font
/// sizes apart (plotters' rule for its own legends), plus the key column and
/// margins.
pub(super) fn legend_box<DB: DrawingBackend>(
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
pub(super) struct LegendKeys {
    pub(super) width: u32,
    pub(super) margin: u32,
    pub(super) line_half: i32,
}

/// Draws the legend box of `size` (from [`legend_box`]) with its top-left corner
/// at `origin` of `area`: one line per series, its key glyph then its label.
pub(super) fn draw_legend<DB: DrawingBackend>(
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
