//! The validators every checked parameter goes through: finite, positive and
//! non-negative numbers and finite points, with errors that name the field and its
//! value. A leaf: it imports nothing of its siblings but the crate's error.

use nalgebra::Point2;

use crate::error::Error;

/// `Ok` when `holds`, else the error `make` builds from the field and value.
fn require(
    field: &str,
    value: f64,
    holds: bool,
    make: fn(String, f64) -> Error,
) -> Result<(), Error> {
    if holds {
        Ok(())
    } else {
        Err(make(field.to_owned(), value))
    }
}

pub(crate) fn finite(field: &str, value: f64) -> Result<(), Error> {
    require(field, value, value.is_finite(), |field, value| {
        Error::NotFinite { field, value }
    })
}

pub(crate) fn positive(field: &str, value: f64) -> Result<(), Error> {
    finite(field, value)?;
    require(field, value, value > 0.0, |field, value| {
        Error::NotPositive { field, value }
    })
}

pub(crate) fn non_negative(field: &str, value: f64) -> Result<(), Error> {
    finite(field, value)?;
    require(field, value, value >= 0.0, |field, value| Error::Negative {
        field,
        value,
    })
}

pub(crate) fn point(field: &str, p: &Point2<f64>) -> Result<(), Error> {
    finite(&format!("{field}.x"), p.x)?;
    finite(&format!("{field}.y"), p.y)
}
