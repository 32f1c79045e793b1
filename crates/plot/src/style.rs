//! [`Style`]: sizes of text and strokes, scaled with the panel size.

/// Sizes of text and strokes, scaled with the panel size so that a larger panel
/// is a magnified one rather than a sparser one.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Style {
    pub(crate) scale: f64,
}

impl Style {
    pub(crate) fn new(panel_size: (u32, u32)) -> Self {
        let scale = (f64::from(panel_size.0) / 600.0)
            .min(f64::from(panel_size.1) / 460.0)
            .clamp(0.6, 4.0);
        Self { scale }
    }

    /// `base` pixels at the reference panel size of 600 x 460.
    pub(crate) fn px(self, base: f64) -> u32 {
        (base * self.scale).round().max(1.0) as u32
    }

    pub(crate) fn font(self, base: f64) -> f64 {
        (base * self.scale).round().max(8.0)
    }
}
