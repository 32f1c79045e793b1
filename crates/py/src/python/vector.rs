//! [`PyVectorEnv`], the class `skfacl._skfacl.VectorEnv`: many environments stepped
//! in one call.

use super::arrays::{Floats, bounds, rows, values};
use super::kwargs::Options;
use super::py_err;
use crate::observation::OBS_DIM;
use crate::vector::VectorEnv;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Many environments stepped in one call (see `skfacl.PursuitVectorEnv`).
#[pyclass(module = "skfacl._skfacl", name = "VectorEnv")]
pub(super) struct PyVectorEnv {
    vector: VectorEnv,
    actions: Vec<f64>,
}

#[pymethods]
impl PyVectorEnv {
    #[new]
    #[pyo3(signature = (num_envs, threads=1, **options))]
    fn new(num_envs: usize, threads: usize, options: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut opts = Options::new("VectorEnv", options);
        let (config, _) = opts.env_config(false)?;
        opts.finish()?;
        Ok(Self {
            vector: VectorEnv::new(&config, num_envs, threads).map_err(py_err)?,
            actions: Vec::new(),
        })
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.vector.num_envs()
    }

    /// Pursuers per environment.
    #[getter]
    fn num_pursuers(&self) -> usize {
        self.vector.num_pursuers()
    }

    /// Bounds `(low, high)` of one pursuer's observation.
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        bounds(py, self.vector.first())
    }

    /// Resets environment `k` with `seeds[k]`; returns the observations
    /// `(num_envs, num_pursuers * OBS_DIM)`.
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<u64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.vector.reset(&seeds).map_err(py_err)?;
        rows(
            py,
            self.vector.observations(),
            self.vector.num_pursuers() * OBS_DIM,
        )
    }

    /// One step of every environment with actions `(num_envs, num_pursuers)`;
    /// returns `(observations, rewards, terminated, truncated, min_distance,
    /// min_distance_exact)`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: Floats<'_>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        self.actions.clear();
        self.actions.extend_from_slice(values(&actions, "actions")?);
        let Self { vector, actions } = self;
        py.detach(|| vector.step(actions)).map_err(py_err)?;
        let n = vector.num_pursuers();
        Ok((
            rows(py, vector.observations(), n * OBS_DIM)?,
            PyArray1::from_slice(py, vector.rewards()),
            PyArray1::from_slice(py, vector.terminated()),
            PyArray1::from_slice(py, vector.truncated()),
            rows(py, vector.min_distance(), n)?,
            rows(py, vector.min_distance_exact(), n)?,
        ))
    }
}
