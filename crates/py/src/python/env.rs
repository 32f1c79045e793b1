//! [`PyEnv`], the class `skfacl._skfacl.Env`: one environment, stepped with arrays
//! (Gymnasium) or with `{agent: value}` mappings (PettingZoo).

use super::arrays::{Floats, Pair, bounds, rows, values};
use super::kwargs::Options;
use super::py_err;
use crate::env::{AgentEnv, StepEnd};
use crate::error::Error;
use crate::modes::ActionMode;
use crate::observation::{OBS_DIM, evader_observation_fields};
use crate::render;
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyString};

/// `(observations, rewards, terminated, truncated)` of one step.
type StepResult<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    bool,
    bool,
);

/// `(distance, min_distance, min_distance_exact, captured_at)` per pursuer.
type MetricsResult<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Vec<Option<f64>>,
);

/// An action meaning as Python sees it: `(name, max_correction)`.
fn action_pair(mode: ActionMode) -> (&'static str, Option<f64>) {
    match mode {
        ActionMode::Correction { max_correction } => (mode.name(), Some(max_correction)),
        ActionMode::Heading => (mode.name(), None),
    }
}

/// The pursuit game for one learner or a team of learners (see `skfacl.parallel_env`).
#[pyclass(module = "skfacl._skfacl", name = "Env")]
pub(super) struct PyEnv {
    env: AgentEnv,
    size: (u32, u32),
    /// The agents' names as Python strings, made once.
    names: Vec<Py<PyString>>,
    values: Vec<f64>,
}

/// PettingZoo's `(observations, rewards, terminations, truncations, infos)`.
type AgentStep<'py> = (
    Bound<'py, PyDict>,
    Bound<'py, PyDict>,
    Bound<'py, PyDict>,
    Bound<'py, PyDict>,
    Bound<'py, PyDict>,
);

impl PyEnv {
    /// One value per agent from a mapping `{agent: value}`; a value is a float or
    /// an array of one element.
    fn agent_values(
        &mut self,
        py: Python<'_>,
        mapping: &Bound<'_, PyAny>,
        what: &str,
    ) -> PyResult<()> {
        self.values.clear();
        for name in &self.names {
            let name = name.bind(py);
            let value = mapping
                .get_item(name)
                .map_err(|_| PyValueError::new_err(format!("{what}: no value for {name}")))?;
            let shape_error = |shape: String| {
                PyValueError::new_err(format!(
                    "{what}: the value for {name} has shape {shape}; expected (1,)"
                ))
            };
            // The common cases first: an array of one float64, or a float.
            let fast =
                value
                    .cast::<PyArray1<f64>>()
                    .ok()
                    .and_then(|a| match a.readonly().as_slice() {
                        Ok([v]) => Some(*v),
                        _ => None,
                    });
            let v = if let Some(v) = fast {
                v
            } else if value.is_instance_of::<PyFloat>() || value.is_instance_of::<PyInt>() {
                value.extract::<f64>()?
            } else {
                let array = py
                    .import("numpy")?
                    .call_method1("asarray", (&value, "float64"))
                    .map_err(|e| {
                        PyTypeError::new_err(format!("{what}: the value for {name}: {e}"))
                    })?;
                let size: usize = array.getattr("size")?.extract()?;
                if size != 1 {
                    return Err(shape_error(array.getattr("shape")?.str()?.extract()?));
                }
                array.call_method0("item")?.extract()?
            };
            self.values.push(v);
        }
        Ok(())
    }

    /// `{agent: observation}` and `{agent: info}` of the current state.
    fn agent_observations<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        let observations = PyDict::new(py);
        let infos = PyDict::new(py);
        let distances = self.env.game().distances();
        for (((name, row), m), d) in self
            .names
            .iter()
            .zip(self.env.observations().chunks_exact(OBS_DIM))
            .zip(&self.env.metrics().pursuers)
            .zip(distances)
        {
            let name = name.bind(py);
            observations.set_item(name, PyArray1::from_slice(py, row))?;
            let info = PyDict::new(py);
            info.set_item("distance", d)?;
            info.set_item("min_distance", m.min_distance)?;
            info.set_item("min_distance_exact", m.min_distance_exact)?;
            info.set_item("captured_at", m.captured_at)?;
            infos.set_item(name, info)?;
        }
        if let (Some(row), Some(name)) = (self.env.evader_observation(), self.names.last()) {
            let name = name.bind(py);
            observations.set_item(name, PyArray1::from_slice(py, row))?;
            infos.set_item(name, self.evader_info(py)?)?;
        }
        Ok((observations, infos))
    }

    /// The evader's info: the nearest pursuer's distance now, the episode's miss
    /// so far, its capture, arrival and payoff, its distance to the goal.
    fn evader_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let info = PyDict::new(py);
        let nearest = self
            .env
            .game()
            .distances()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        info.set_item("distance", nearest)?;
        if let Some(m) = &self.env.metrics().evader {
            info.set_item("min_distance", m.min_distance)?;
            info.set_item("min_distance_exact", m.min_distance_exact)?;
            info.set_item("captured_at", m.captured_at)?;
            info.set_item("reached_goal", m.reached_goal())?;
            info.set_item("reached_goal_at", m.reached_goal_at)?;
            info.set_item("payoff", m.payoff)?;
        }
        info.set_item("goal_distance", self.env.evader_goal_distance())?;
        Ok(info)
    }

    /// One step of `step` ([`AgentEnv::step`] or [`AgentEnv::step_headings`]) with
    /// the values of `array`, named `name` in errors.
    fn step_with<'py>(
        &mut self,
        py: Python<'py>,
        array: &Floats<'_>,
        name: &str,
        step: fn(&mut AgentEnv, &[f64]) -> Result<StepEnd, Error>,
    ) -> PyResult<StepResult<'py>> {
        let end = step(&mut self.env, values(array, name)?).map_err(py_err)?;
        self.step_result(py, end)
    }

    fn step_result<'py>(&self, py: Python<'py>, end: StepEnd) -> PyResult<StepResult<'py>> {
        Ok((
            rows(py, self.env.observations(), OBS_DIM)?,
            PyArray1::from_slice(py, self.env.rewards()),
            end.terminated,
            end.truncated,
        ))
    }

    fn agent_step<'py>(&self, py: Python<'py>, end: StepEnd) -> PyResult<AgentStep<'py>> {
        let (observations, infos) = self.agent_observations(py)?;
        let rewards = PyDict::new(py);
        let terminations = PyDict::new(py);
        let truncations = PyDict::new(py);
        let evader = self.env.evader_reward();
        for (name, r) in self
            .names
            .iter()
            .zip(self.env.rewards().iter().chain(&evader))
        {
            let name = name.bind(py);
            rewards.set_item(name, r)?;
            terminations.set_item(name, end.terminated)?;
            truncations.set_item(name, end.truncated)?;
        }
        Ok((observations, rewards, terminations, truncations, infos))
    }
}

#[pymethods]
impl PyEnv {
    #[new]
    #[pyo3(signature = (**options))]
    fn new(options: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut opts = Options::new("Env", options);
        let (config, size) = opts.env_config(true)?;
        opts.finish()?;
        let env = AgentEnv::new(config).map_err(py_err)?;
        let names = Python::attach(|py| {
            env.agent_names()
                .iter()
                .map(|n| PyString::intern(py, n).unbind())
                .collect()
        });
        Ok(Self {
            env,
            size,
            names,
            values: Vec::new(),
        })
    }

    /// PettingZoo's reset: `({agent: observation}, {agent: info})`.
    #[pyo3(signature = (seed, fresh=true))]
    fn reset_agents<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
        fresh: bool,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        self.env.reset(seed, fresh).map_err(py_err)?;
        self.agent_observations(py)
    }

    /// PettingZoo's step with `{agent: action}` (normalised actions) or, with
    /// `headings=True`, `{agent: heading}`.
    #[pyo3(signature = (actions, headings=false))]
    fn step_agents<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
        headings: bool,
    ) -> PyResult<AgentStep<'py>> {
        let what = if headings { "headings" } else { "actions" };
        self.agent_values(py, actions, what)?;
        let end = if headings {
            self.env.step_headings(&self.values)
        } else {
            self.env.step(&self.values)
        }
        .map_err(py_err)?;
        self.agent_step(py, end)
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        self.env.name()
    }

    /// Agents in action order.
    #[getter]
    fn agents(&self) -> Vec<String> {
        self.env.agent_names()
    }

    /// Number of pursuers.
    #[getter]
    fn num_pursuers(&self) -> usize {
        self.env.num_pursuers()
    }

    /// Steps of an episode that runs to the horizon.
    #[getter]
    fn num_steps(&self) -> usize {
        self.env.game().num_steps()
    }

    /// Time step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.env.game().scenario().dt
    }

    /// `("correction", max_correction)` or `("heading", None)`.
    #[getter]
    fn action(&self) -> (&'static str, Option<f64>) {
        action_pair(self.env.action_mode())
    }

    /// The evader's action meaning as `action`, or `None` when it is scripted.
    #[getter]
    fn evader_action(&self) -> Option<(&'static str, Option<f64>)> {
        self.env.evader_action_mode().map(action_pair)
    }

    /// Number of agents (the pursuers, then the evader when it is one).
    #[getter]
    fn num_agents(&self) -> usize {
        self.env.num_agents()
    }

    /// The fields of the evader's observation, or `None` when it is scripted.
    #[getter]
    fn evader_observation_fields(&self) -> Option<Vec<String>> {
        self.env
            .evader_observation()
            .map(|_| evader_observation_fields(self.env.num_pursuers()))
    }

    /// Bounds `(low, high)` of the evader's observation, or `None` when it is
    /// scripted.
    fn evader_observation_bounds<'py>(&self, py: Python<'py>) -> Option<Pair<'py, PyArray1<f64>>> {
        self.env.evader_observation_bounds().map(|(low, high)| {
            (
                PyArray1::from_slice(py, low),
                PyArray1::from_slice(py, high),
            )
        })
    }

    /// The guide law's name.
    #[getter]
    fn guide(&self) -> &'static str {
        self.env.guide().name()
    }

    /// Bounds `(low, high)` of one pursuer's observation.
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        bounds(py, &self.env)
    }

    /// Starts an episode; returns the observations `(num_pursuers, OBS_DIM)`.
    #[pyo3(signature = (seed, fresh=true))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
        fresh: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.env.reset(seed, fresh).map_err(py_err)?;
        rows(py, self.env.observations(), OBS_DIM)
    }

    /// One step with normalised actions; returns `(observations, rewards,
    /// terminated, truncated)`.
    fn step<'py>(&mut self, py: Python<'py>, actions: Floats<'_>) -> PyResult<StepResult<'py>> {
        self.step_with(py, &actions, "actions", AgentEnv::step)
    }

    /// One step flying the given headings (rad).
    fn step_headings<'py>(
        &mut self,
        py: Python<'py>,
        headings: Floats<'_>,
    ) -> PyResult<StepResult<'py>> {
        self.step_with(py, &headings, "headings", AgentEnv::step_headings)
    }

    /// Per pursuer: `(distance, min_distance, min_distance_exact, captured_at)` of
    /// the episode so far.
    fn metrics<'py>(&self, py: Python<'py>) -> MetricsResult<'py> {
        let m = &self.env.metrics().pursuers;
        let distance: Vec<f64> = self.env.game().distances().to_vec();
        let min: Vec<f64> = m.iter().map(|p| p.min_distance).collect();
        let exact: Vec<f64> = m.iter().map(|p| p.min_distance_exact).collect();
        (
            PyArray1::from_vec(py, distance),
            PyArray1::from_vec(py, min),
            PyArray1::from_vec(py, exact),
            m.iter().map(|p| p.captured_at).collect(),
        )
    }

    /// Writes the episode so far as one self-contained HTML page (the playback of
    /// `skfacl view`) to `path`; needs `record=True`.
    fn to_html(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let t = self.env.trajectory().ok_or_else(|| {
            PyRuntimeError::new_err("to_html: the environment was made without record=True")
        })?;
        let scenario = self.env.game().scenario();
        let title = self.env.name().to_owned();
        py.detach(|| render::write_episode_html(&path, t, scenario, &title))
            .map_err(py_err)
    }

    /// The trajectories so far as an RGB frame `(height, width, 3)`; needs
    /// `record=True`.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let t = self.env.trajectory().ok_or_else(|| {
            PyRuntimeError::new_err("render: the environment was made without record=True")
        })?;
        let dt = self.env.game().scenario().dt;
        let title = format!(
            "{}, t = {} s",
            self.env.name(),
            self.env.game().observation().time
        );
        let f = py
            .detach(|| render::frame(t, dt, &title, self.size))
            .map_err(py_err)?;
        PyArray1::from_vec(py, f.rgb).reshape([f.height as usize, f.width as usize, 3])
    }
}
