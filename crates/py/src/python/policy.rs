//! [`PyPolicy`], the class `skfacl._skfacl.Policy`: a saved team policy acting on
//! observations.

use super::arrays::{Floats, values};
use super::kwargs::Options;
use super::py_err;
use crate::modes::ActionMode;
use crate::policy::PolicyActor;
use numpy::PyArray1;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A saved team policy acting on observations (see `skfacl.load_policy`).
#[pyclass(module = "skfacl._skfacl", name = "Policy")]
pub(super) struct PyPolicy {
    pub(super) actor: PolicyActor,
    pub(super) out: Vec<f64>,
}

#[pymethods]
impl PyPolicy {
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        Ok(Self {
            actor: PolicyActor::load(&path).map_err(py_err)?,
            out: Vec::new(),
        })
    }

    /// The method it was trained as.
    #[getter]
    fn method(&self) -> &'static str {
        self.actor.method().name()
    }

    /// Number of pursuers.
    #[getter]
    fn num_pursuers(&self) -> usize {
        self.actor.num_pursuers()
    }

    /// The policy file's JSON text.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(self.actor.policy())
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// Forgets the memory of every row.
    fn reset(&mut self) {
        self.actor.reset();
    }

    /// Headings (rad) for observations `(..., num_pursuers * OBS_DIM)`.
    fn headings<'py>(
        &mut self,
        py: Python<'py>,
        obs: Floats<'_>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.actor
            .headings(values(&obs, "obs")?, &mut self.out)
            .map_err(py_err)?;
        Ok(PyArray1::from_slice(py, &self.out))
    }

    /// Normalised actions for observations, for `action` and `max_correction` as
    /// in the environments.
    #[pyo3(signature = (obs, action="correction", max_correction=None))]
    fn actions<'py>(
        &mut self,
        py: Python<'py>,
        obs: Floats<'_>,
        action: &str,
        max_correction: Option<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mode = ActionMode::parse(action, max_correction).map_err(py_err)?;
        self.actor
            .actions(values(&obs, "obs")?, mode, &mut self.out)
            .map_err(py_err)?;
        Ok(PyArray1::from_slice(py, &self.out))
    }

    /// `skfacl simulate --policy FILE --json` as JSON text.
    #[pyo3(signature = (seed=0, **options))]
    fn simulate(
        &self,
        py: Python<'_>,
        seed: u64,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<String> {
        let mut opts = Options::new("simulate", options);
        let scenario = opts.scenario()?.load().map_err(py_err)?;
        opts.finish()?;
        let actor = &self.actor;
        let value = py
            .detach(|| actor.simulate(&scenario, seed))
            .map_err(py_err)?;
        Ok(value.to_string())
    }
}
