//! Positions as `[x, y]` in scenario files, with an error that says what is wrong
//! with any other length (`position: expected 2 numbers [x, y], got 3`) instead of
//! nalgebra's "invalid length 2, expected a matrix array".

use std::fmt;

use nalgebra::Point2;
use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserializer, Serialize, Serializer};

pub(super) fn serialize<S: Serializer>(p: &Point2<f64>, serializer: S) -> Result<S::Ok, S::Error> {
    [p.x, p.y].serialize(serializer)
}

pub(super) fn deserialize<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<Point2<f64>, D::Error> {
    deserializer.deserialize_seq(XyVisitor)
}

struct XyVisitor;

impl<'de> Visitor<'de> for XyVisitor {
    type Value = Point2<f64>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a position as 2 numbers [x, y]")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut xy = [0.0; 2];
        let mut count = 0usize;
        while let Some(value) = seq.next_element::<Number>()? {
            if let Some(slot) = xy.get_mut(count) {
                *slot = value.0;
            }
            count += 1;
        }
        if count == 2 {
            Ok(Point2::new(xy[0], xy[1]))
        } else {
            Err(de::Error::custom(format_args!(
                "position: expected 2 numbers [x, y], got {count}"
            )))
        }
    }
}

/// One coordinate: any TOML number (`3` as well as `3.0`).
struct Number(f64);

impl<'de> serde::Deserialize<'de> for Number {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_f64(NumberVisitor)
    }
}

struct NumberVisitor;

impl Visitor<'_> for NumberVisitor {
    type Value = Number;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number in position [x, y]")
    }

    fn visit_f64<E: de::Error>(self, value: f64) -> Result<Number, E> {
        Ok(Number(value))
    }

    fn visit_i64<E: de::Error>(self, value: i64) -> Result<Number, E> {
        Ok(Number(value as f64))
    }

    fn visit_u64<E: de::Error>(self, value: u64) -> Result<Number, E> {
        Ok(Number(value as f64))
    }
}
