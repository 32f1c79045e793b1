//! [`Axis`]: a linear plotters coordinate with the precomputed ticks and labels
//! of [`layout`](crate::layout).

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::layout::{Interval, Ticks, format_value};

/// A linear axis with precomputed ticks and labels (see [`Ticks`]).
pub(super) struct Axis {
    coord: RangedCoordf64,
    ticks: Ticks,
}

impl Axis {
    pub(super) fn new(range: Interval, ticks: Ticks) -> Self {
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
