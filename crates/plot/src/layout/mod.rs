//! Pure layout arithmetic: axis intervals, equal aspect, ticks and their labels,
//! segment clipping and legend placement. No drawing happens here, so every rule
//! is unit-testable without a backend.
//!
//! Logarithmic axes are handled by the caller transforming values to `log10`
//! first: an [`Interval`] of a log axis holds decades, and [`log_ticks`] labels
//! them with the original values.
mod interval;
mod legend;
mod lines;
#[cfg(test)]
mod tests;
mod ticks;

pub(crate) use interval::{Interval, MAX_MAGNITUDE, equalize};
pub(crate) use legend::{Corner, best_corner, headroom};
pub(crate) use lines::{Rect, clipped_polylines, dashes, decimate, split_sharp_turns};
pub(crate) use ticks::{Ticks, format_value, linear_ticks, log_ticks};
