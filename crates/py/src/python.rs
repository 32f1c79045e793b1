//! The PyO3 module `skfacl._skfacl`: thin classes over the Rust layer. The
//! Python package wraps them in PettingZoo and Gymnasium classes.
//!
//! Conventions: options arrive as keyword arguments and are checked by
//! [`kwargs::Options`] (an unknown option or a value of the wrong type is a
//! `TypeError`, a bad value a `ValueError`, each naming the option); engine failures
//! are `RuntimeError`s. No Rust panic is expected here, and PyO3 turns one into a
//! Python exception. One module per class: [`env`](mod@env), [`vector`], [`policy`],
//! [`train`], [`trainer`]; [`arrays`] holds the NumPy conversions they share.

mod arrays;
mod env;
mod kwargs;
mod policy;
mod train;
mod trainer;
mod vector;

use crate::error::Error;
use crate::modes::ActionMode;
use crate::observation::OBSERVATION_FIELDS;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use skfacl_pursuit_game::PRESETS;

/// A Rust error as the Python exception of the conventions above.
fn py_err(e: Error) -> PyErr {
    match e {
        // The whole source chain, each cause once (the errors' messages do not
        // repeat their sources).
        Error::Option { .. } => PyValueError::new_err(sk_facl::Report(&e).to_string()),
        Error::State(_) | Error::Engine(_) => {
            PyRuntimeError::new_err(sk_facl::Report(&e).to_string())
        }
    }
}

/// Checks an action meaning (`action`, `max_correction`) as the environments do.
#[pyfunction]
#[pyo3(signature = (action, max_correction=None))]
fn check_action(action: &str, max_correction: Option<f64>) -> PyResult<()> {
    ActionMode::parse(action, max_correction)
        .map(|_| ())
        .map_err(py_err)
}

#[pymodule]
#[pyo3(name = "_skfacl")]
fn skfacl_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("OBSERVATION_FIELDS", OBSERVATION_FIELDS.to_vec())?;
    m.add("PRESETS", PRESETS.to_vec())?;
    m.add("MAX_ENVS", crate::vector::MAX_ENVS)?;
    m.add("MAX_THREADS", crate::vector::MAX_THREADS)?;
    m.add_class::<env::PyEnv>()?;
    m.add_class::<vector::PyVectorEnv>()?;
    m.add_class::<policy::PyPolicy>()?;
    m.add_class::<train::PyTrainRun>()?;
    m.add_class::<trainer::PyTrainer>()?;
    m.add_function(wrap_pyfunction!(train::train, m)?)?;
    m.add_function(wrap_pyfunction!(check_action, m)?)?;
    Ok(())
}
