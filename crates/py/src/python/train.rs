//! Training from Python: the function `train` and the class
//! `skfacl._skfacl.TrainRun` ([`PyTrainRun`]) of its finished run.

use super::arrays::{Pair, rows};
use super::kwargs::Options;
use super::policy::PyPolicy;
use super::py_err;
use crate::options::{MethodOptions, ScenarioOptions};
use crate::trainer::{TrainOptions, TrainRun, train_run};
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sk_facl::GuardParams;
use std::path::PathBuf;

/// A finished training run (see `skfacl.train`).
#[pyclass(module = "skfacl._skfacl", name = "TrainRun")]
pub(super) struct PyTrainRun {
    pub(super) run: TrainRun,
}

#[pymethods]
impl PyTrainRun {
    /// `skfacl train --json` as JSON text.
    fn summary(&self) -> String {
        self.run.summary().to_string()
    }

    /// `(min_distance, min_distance_exact)`, each `(num_pursuers, episodes)`.
    fn curve<'py>(&self, py: Python<'py>) -> PyResult<Pair<'py, PyArray2<f64>>> {
        let curve = &self.run.report.curve;
        let flat = |c: &[Vec<f64>]| c.concat();
        let e = self.run.episodes;
        Ok((
            rows(py, &flat(&curve.miss), e)?,
            rows(py, &flat(&curve.miss_exact), e)?,
        ))
    }

    /// Training steps.
    #[getter]
    fn steps(&self) -> usize {
        self.run.report.steps
    }

    /// `skfacl simulate --json` of the trained policy as JSON text.
    #[pyo3(signature = (seed=None, **options))]
    fn evaluate(
        &self,
        py: Python<'_>,
        seed: Option<u64>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<String> {
        let mut opts = Options::new("evaluate", options);
        let scenario = opts.scenario()?;
        opts.finish()?;
        let scenario = if scenario == ScenarioOptions::default() {
            None
        } else {
            Some(scenario.load().map_err(py_err)?)
        };
        let run = &self.run;
        let value = py
            .detach(|| run.evaluate(scenario.as_ref(), seed))
            .map_err(py_err)?;
        Ok(value.to_string())
    }

    /// Writes the policy file.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.run.save(&path).map_err(py_err)
    }

    /// The text of `skfacl rules`.
    fn rules(&self) -> PyResult<String> {
        self.run.rules().map_err(py_err)
    }

    /// The trained policy as an actor.
    fn policy(&self) -> PyResult<PyPolicy> {
        Ok(PyPolicy {
            actor: self.run.actor().map_err(py_err)?,
            out: Vec::new(),
        })
    }
}

/// Trains as `skfacl train` does (see `skfacl.train`).
#[pyfunction]
#[pyo3(signature = (episodes, seed=0, progress=None, **options))]
pub(super) fn train(
    py: Python<'_>,
    episodes: u64,
    seed: u64,
    progress: Option<Py<PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyTrainRun> {
    let mut opts = Options::new("train", options);
    let (scenario, method, eval_every, guard) = run_options(&mut opts)?;
    opts.finish()?;
    let train_options = TrainOptions {
        scenario,
        method,
        episodes,
        seed,
        eval_every,
        guard,
    };
    let mut callback_error = None;
    let run = py.detach(|| {
        train_run(&train_options, |done, total| {
            report_progress(progress.as_ref(), &mut callback_error, done, total);
        })
    });
    if let Some(e) = callback_error {
        return Err(e);
    }
    Ok(PyTrainRun {
        run: run.map_err(py_err)?,
    })
}

/// Calls `progress(done, total)` every 100 episodes and at the end, until it fails
/// (its error is kept in `error`).
pub(super) fn report_progress(
    progress: Option<&Py<PyAny>>,
    error: &mut Option<PyErr>,
    done: usize,
    total: usize,
) {
    if let (Some(f), None) = (progress, &*error)
        && (done.is_multiple_of(100) || done == total)
    {
        Python::attach(|py| {
            if let Err(e) = f.call1(py, (done, total)) {
                *error = Some(e);
            }
        });
    }
}

/// A run's options: the scenario, the method, `eval_every` and the guard
/// (`skfacl train`'s and its defaults, unless `guard=False`).
pub(super) type RunOptions = (
    ScenarioOptions,
    MethodOptions,
    Option<u64>,
    Option<GuardParams>,
);

/// Takes a run's options (see [`RunOptions`]) from `opts`.
pub(super) fn run_options(opts: &mut Options<'_>) -> PyResult<RunOptions> {
    let scenario = opts.scenario()?;
    let method = MethodOptions {
        method: opts.take("method")?,
        guide: opts.take("guide")?,
        facl_base: opts.take("facl_base")?,
        config: opts.take_text_or_dict("config")?,
    };
    let eval_every = opts.take("eval_every")?;
    let guarded = opts.take::<bool>("guard")?.unwrap_or(true);
    let defaults = GuardParams::default();
    let every = opts.take::<usize>("guard_every")?.unwrap_or(defaults.every);
    let guard_episodes = opts
        .take::<usize>("guard_episodes")?
        .unwrap_or(defaults.episodes);
    let guard = guarded.then_some(GuardParams {
        every,
        episodes: guard_episodes,
        ..defaults
    });
    Ok((scenario, method, eval_every, guard))
}
