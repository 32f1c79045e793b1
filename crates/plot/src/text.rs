//! Text: the font sizes and paddings at the reference panel size, fitting a title
//! or caption to its width, the figure's title band, and drawing a padded title.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::style::Style;

/// The result of a plotters drawing call on backend `DB`.
pub(crate) type DrawResult<T, DB> =
    Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Font sizes at the reference panel size (see [`Style`]).
pub(crate) const TITLE_FONT: f64 = 24.0;
pub(crate) const CAPTION_FONT: f64 = 19.0;
pub(crate) const AXIS_FONT: f64 = 17.0;
pub(crate) const TICK_FONT: f64 = 14.0;
pub(crate) const LEGEND_FONT: f64 = 15.0;
pub(crate) const NOTE_FONT: f64 = 14.0;

pub(crate) fn has_text(text: &str) -> bool {
    !text.trim().is_empty()
}

pub(crate) fn font(size: f64) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

/// Padding above and below a title, at the reference size.
pub(crate) const TITLE_PAD: f64 = 10.0;
/// Padding above and below a panel caption, at the reference size.
pub(crate) const CAPTION_PAD: f64 = 6.0;

/// Smallest font a title or caption shrinks to when it is wider than its space.
pub(crate) const MIN_FONT: f64 = 9.0;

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
pub(crate) fn titled<DB: DrawingBackend>(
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
