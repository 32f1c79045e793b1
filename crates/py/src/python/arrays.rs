//! NumPy arrays in and out: a read-only array as a slice, rows of a flat buffer,
//! observation bounds as a pair of arrays.

use crate::env::AgentEnv;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A read-only NumPy array of floats of any shape, as the methods take their
/// actions, headings and observations.
pub(super) type Floats<'py> = PyReadonlyArrayDyn<'py, f64>;

/// Two arrays of the same shape.
pub(super) type Pair<'py, A> = (Bound<'py, A>, Bound<'py, A>);

/// The values of `array` as a slice, or a `ValueError` naming `name`.
pub(super) fn values<'a>(array: &'a Floats<'_>, name: &str) -> PyResult<&'a [f64]> {
    array
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))
}

/// Bounds `(low, high)` of one pursuer's observation in `env`.
pub(super) fn bounds<'py>(
    py: Python<'py>,
    env: &AgentEnv,
) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
    let (low, high) = env.observation_bounds();
    (
        PyArray1::from_slice(py, low),
        PyArray1::from_slice(py, high),
    )
}

/// `data` as rows of `columns` values.
pub(super) fn rows<'py>(
    py: Python<'py>,
    data: &[f64],
    columns: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_slice(py, data).reshape([data.len() / columns.max(1), columns])
}
