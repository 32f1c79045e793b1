//! The class `skfacl._skfacl.Trainer` ([`PyTrainer`]): a training run advanced some
//! episodes at a time, saved and loaded between two calls (see `skfacl.Trainer`).

use super::kwargs::Options;
use super::py_err;
use super::train::{PyTrainRun, report_progress, run_options};
use crate::incremental::{IncrementalTrainer, LearningChange, TrainerOptions};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;

/// An incremental training run (see `skfacl.Trainer`).
#[pyclass(module = "skfacl._skfacl", name = "Trainer")]
pub(super) struct PyTrainer {
    trainer: IncrementalTrainer,
}

#[pymethods]
impl PyTrainer {
    /// A run of no episodes yet; the options of `skfacl.train` but `episodes`.
    #[new]
    #[pyo3(signature = (seed=0, **options))]
    fn new(py: Python<'_>, seed: u64, options: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut opts = Options::new("Trainer", options);
        let (scenario, method, eval_every, guard) = run_options(&mut opts)?;
        opts.finish()?;
        let options = TrainerOptions {
            scenario,
            method,
            seed,
            eval_every,
            guard,
        };
        let trainer = py
            .detach(|| IncrementalTrainer::new(&options))
            .map_err(py_err)?;
        Ok(Self { trainer })
    }

    /// Trains `episodes` more episodes; returns the evaluations so far as JSON text.
    #[pyo3(signature = (episodes, progress=None))]
    fn train(
        &mut self,
        py: Python<'_>,
        episodes: u64,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<String> {
        let mut callback_error = None;
        let trainer = &mut self.trainer;
        let result = py.detach(|| {
            trainer.train(episodes, |done, total| {
                report_progress(progress.as_ref(), &mut callback_error, done, total);
            })
        });
        if let Some(e) = callback_error {
            return Err(e);
        }
        result.map_err(py_err)?;
        Ok(self.trainer.evaluations().to_string())
    }

    /// Episodes trained.
    #[getter]
    fn episodes_done(&self) -> usize {
        self.trainer.done()
    }

    /// The evaluations so far as JSON text.
    fn evaluations(&self) -> String {
        self.trainer.evaluations().to_string()
    }

    /// The run's specification as JSON text.
    fn spec(&self) -> PyResult<String> {
        serde_json::to_string(self.trainer.spec())
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    /// The run as `skfacl train --episodes DONE` ends it.
    fn finished(&self, py: Python<'_>) -> PyResult<PyTrainRun> {
        let trainer = &self.trainer;
        let run = py.detach(|| trainer.finished()).map_err(py_err)?;
        Ok(PyTrainRun { run })
    }

    /// The run going on with other learning parameters (`None` keeps one).
    #[pyo3(signature = (critic_rate=None, actor_rate=None, sigma=None, gamma=None))]
    fn with_learning(
        &self,
        py: Python<'_>,
        critic_rate: Option<f64>,
        actor_rate: Option<f64>,
        sigma: Option<f64>,
        gamma: Option<f64>,
    ) -> PyResult<Self> {
        let change = LearningChange {
            critic_rate,
            actor_rate,
            sigma,
            gamma,
        };
        let trainer = &self.trainer;
        let trainer = py
            .detach(|| trainer.with_learning(&change))
            .map_err(py_err)?;
        Ok(Self { trainer })
    }

    /// Writes the checkpoint file.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.trainer.save(&path).map_err(py_err)
    }

    /// The checkpoint's bytes.
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = self.trainer.to_bytes().map_err(py_err)?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// A run from a checkpoint file.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let trainer = py
            .detach(|| IncrementalTrainer::load(&path))
            .map_err(py_err)?;
        Ok(Self { trainer })
    }

    /// A run from a checkpoint's bytes.
    #[staticmethod]
    fn from_bytes(py: Python<'_>, data: &[u8]) -> PyResult<Self> {
        let data = data.to_vec();
        let trainer = py
            .detach(|| IncrementalTrainer::from_bytes(&data))
            .map_err(py_err)?;
        Ok(Self { trainer })
    }
}
