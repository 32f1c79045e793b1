//! The PyO3 module `skfacl._skfacl`: thin classes over the Rust layer. The
//! Python package wraps them in PettingZoo and Gymnasium classes.
//!
//! Conventions: options arrive as keyword arguments and are checked by [`Options`]
//! (an unknown option or a value of the wrong type is a `TypeError`, a bad value a
//! `ValueError`, each naming the option); engine failures are `RuntimeError`s. No
//! Rust panic is expected here, and PyO3 turns one into a Python exception.

use crate::env::{
    ActionMode, AgentEnv, EnvConfig, OBS_DIM, OBSERVATION_FIELDS, evader_observation_fields,
};
use crate::error::Error;
use crate::options::{self, EvaderOptions, MethodOptions, ScenarioOptions};
use crate::policy::PolicyActor;
use crate::render;
use crate::trainer::{TrainOptions, TrainRun, train_run};
use crate::vector::VectorEnv;
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyString};
use sk_facl::GuardParams;
use skfacl_pursuit_game::PRESETS;
use std::path::PathBuf;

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

/// Two arrays of the same shape.
type Pair<'py, A> = (Bound<'py, A>, Bound<'py, A>);

fn py_err(e: Error) -> PyErr {
    match e {
        Error::Option { .. } => PyValueError::new_err(e.to_string()),
        Error::State(_) | Error::Engine(_) => PyRuntimeError::new_err(e.to_string()),
    }
}

/// Keyword options of one call, taken one by one; what is left is an error.
struct Options<'py> {
    function: &'static str,
    dict: Option<Bound<'py, PyDict>>,
    known: Vec<&'static str>,
}

impl<'py> Options<'py> {
    fn new(function: &'static str, dict: Option<&Bound<'py, PyDict>>) -> Self {
        Self {
            function,
            dict: dict.cloned(),
            known: Vec::new(),
        }
    }

    /// The option `name`, if given and not `None`.
    fn take<T: for<'a> FromPyObject<'a, 'py>>(
        &mut self,
        name: &'static str,
    ) -> PyResult<Option<T>> {
        self.known.push(name);
        let Some(value) = self.raw(name)? else {
            return Ok(None);
        };
        let integer = ["u64", "u32", "usize"]
            .iter()
            .any(|t| std::any::type_name::<T>().contains(t));
        match value.extract::<T>() {
            Ok(v) => Ok(Some(v)),
            Err(_) if integer && value.is_instance_of::<PyInt>() => Err(PyValueError::new_err(
                format!("{name}: {value} is out of range"),
            )),
            Err(_) => Err(PyTypeError::new_err(format!(
                "{name}: expected {}, got {}",
                std::any::type_name::<T>()
                    .rsplit("::")
                    .next()
                    .unwrap_or("another type")
                    .replace("String", "str")
                    .replace("PathBuf", "a path")
                    .replace("f64", "a number")
                    .replace("u64", "an integer >= 0")
                    .replace("bool", "True or False"),
                value.get_type().name()?
            ))),
        }
    }

    /// The option `name` as text: a string as given, a dict as JSON.
    fn take_text_or_dict(&mut self, name: &'static str) -> PyResult<Option<String>> {
        self.known.push(name);
        let Some(value) = self.raw(name)? else {
            return Ok(None);
        };
        if let Ok(text) = value.cast::<PyString>() {
            return Ok(Some(text.extract::<String>()?));
        }
        if value.is_instance_of::<PyDict>() {
            let json = value.py().import("json")?;
            let text = json.call_method1("dumps", (value,)).map_err(|e| {
                PyTypeError::new_err(format!("{name}: the dict is not JSON data: {e}"))
            })?;
            return Ok(Some(text.extract()?));
        }
        Err(PyTypeError::new_err(format!(
            "{name}: expected a name or a dict, got {}",
            value.get_type().name()?
        )))
    }

    fn raw(&self, name: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        Ok(match &self.dict {
            Some(d) => d.get_item(name)?.filter(|v| !v.is_none()),
            None => None,
        })
    }

    /// Errors for options nobody asked for.
    fn finish(self) -> PyResult<()> {
        let Some(dict) = &self.dict else {
            return Ok(());
        };
        for key in dict.keys() {
            let key: String = key.extract()?;
            if !self.known.contains(&key.as_str()) {
                let mut known = self.known.clone();
                known.sort_unstable();
                return Err(PyTypeError::new_err(format!(
                    "{}() got an unexpected option {key:?}; its options are {}",
                    self.function,
                    known.join(", ")
                )));
            }
        }
        Ok(())
    }

    fn scenario(&mut self) -> PyResult<ScenarioOptions> {
        Ok(ScenarioOptions {
            preset: self.take("preset")?,
            scenario: self.take::<PathBuf>("scenario")?,
            dv: self.take("dv")?,
            dv_reading: self.take("dv_reading")?,
            dt: self.take("dt")?,
        })
    }

    /// The environment's options; without `evader`, the evader is an agent when
    /// `agent_by_default` and the scenario has a goal ([`EvaderOptions::resolve`]).
    fn env_config(&mut self, agent_by_default: bool) -> PyResult<(EnvConfig, (u32, u32))> {
        let scenario = self.scenario()?;
        let action: Option<String> = self.take("action")?;
        let max_correction: Option<f64> = self.take("max_correction")?;
        let guide: Option<String> = self.take("guide")?;
        let reward = self.take_text_or_dict("reward")?;
        let evader = EvaderOptions {
            evader: self.take("evader")?,
            action: self.take("evader_action")?,
            max_correction: self.take("evader_max_correction")?,
            reward: self.take_text_or_dict("evader_reward")?,
        };
        let record: Option<bool> = self.take("record")?;
        let size: Option<(u32, u32)> = self.take("render_size")?;
        let scenario = scenario.load().map_err(py_err)?;
        let action = ActionMode::parse(action.as_deref().unwrap_or("correction"), max_correction)
            .map_err(py_err)?;
        let evader = evader
            .resolve(&scenario.scenario, action, agent_by_default)
            .map_err(py_err)?;
        let config = EnvConfig {
            scenario,
            action,
            guide: options::guide("guide", guide.as_deref().unwrap_or("apollonius"))
                .map_err(py_err)?,
            reward: options::reward(reward.as_deref()).map_err(py_err)?,
            evader,
            record: record.unwrap_or(false),
        };
        let size = render::check_size(size.unwrap_or((600, 520))).map_err(py_err)?;
        Ok((config, size))
    }
}

fn action_pair(mode: ActionMode) -> (&'static str, Option<f64>) {
    match mode {
        ActionMode::Correction { max_correction } => (mode.name(), Some(max_correction)),
        ActionMode::Heading => (mode.name(), None),
    }
}

fn values<'a>(array: &'a PyReadonlyArrayDyn<'_, f64>, name: &str) -> PyResult<&'a [f64]> {
    array
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))
}

fn bounds<'py>(
    py: Python<'py>,
    env: &AgentEnv,
) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
    let (low, high) = env.observation_bounds();
    (
        PyArray1::from_slice(py, low),
        PyArray1::from_slice(py, high),
    )
}

fn rows<'py>(py: Python<'py>, data: &[f64], columns: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_slice(py, data).reshape([data.len() / columns.max(1), columns])
}

/// The pursuit game for one learner or a team of learners (see `skfacl.parallel_env`).
#[pyclass(module = "skfacl._skfacl", name = "Env")]
struct PyEnv {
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

    fn step_result<'py>(
        &self,
        py: Python<'py>,
        end: crate::env::StepEnd,
    ) -> PyResult<StepResult<'py>> {
        Ok((
            rows(py, self.env.observations(), OBS_DIM)?,
            PyArray1::from_slice(py, self.env.rewards()),
            end.terminated,
            end.truncated,
        ))
    }

    fn agent_step<'py>(
        &self,
        py: Python<'py>,
        end: crate::env::StepEnd,
    ) -> PyResult<AgentStep<'py>> {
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
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArrayDyn<'_, f64>,
    ) -> PyResult<StepResult<'py>> {
        let end = self
            .env
            .step(values(&actions, "actions")?)
            .map_err(py_err)?;
        self.step_result(py, end)
    }

    /// One step flying the given headings (rad).
    fn step_headings<'py>(
        &mut self,
        py: Python<'py>,
        headings: PyReadonlyArrayDyn<'_, f64>,
    ) -> PyResult<StepResult<'py>> {
        let end = self
            .env
            .step_headings(values(&headings, "headings")?)
            .map_err(py_err)?;
        self.step_result(py, end)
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

/// Many environments stepped in one call (see `skfacl.PursuitVectorEnv`).
#[pyclass(module = "skfacl._skfacl", name = "VectorEnv")]
struct PyVectorEnv {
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
        actions: PyReadonlyArrayDyn<'_, f64>,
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

/// A saved team policy acting on observations (see `skfacl.load_policy`).
#[pyclass(module = "skfacl._skfacl", name = "Policy")]
struct PyPolicy {
    actor: PolicyActor,
    out: Vec<f64>,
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
        obs: PyReadonlyArrayDyn<'_, f64>,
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
        obs: PyReadonlyArrayDyn<'_, f64>,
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

/// A finished training run (see `skfacl.train`).
#[pyclass(module = "skfacl._skfacl", name = "TrainRun")]
struct PyTrainRun {
    run: TrainRun,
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
            rows(py, &flat(&curve.min_distance), e)?,
            rows(py, &flat(&curve.min_distance_exact), e)?,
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

/// Checks an action meaning (`action`, `max_correction`) as the environments do.
#[pyfunction]
#[pyo3(signature = (action, max_correction=None))]
fn check_action(action: &str, max_correction: Option<f64>) -> PyResult<()> {
    ActionMode::parse(action, max_correction)
        .map(|_| ())
        .map_err(py_err)
}

/// Trains as `skfacl train` does (see `skfacl.train`).
#[pyfunction]
#[pyo3(signature = (episodes, seed=0, progress=None, **options))]
fn train(
    py: Python<'_>,
    episodes: u64,
    seed: u64,
    progress: Option<Py<PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyTrainRun> {
    let mut opts = Options::new("train", options);
    let scenario = opts.scenario()?;
    let method = MethodOptions {
        method: opts.take("method")?,
        guide: opts.take("guide")?,
        facl_base: opts.take("facl_base")?,
        config: opts.take_text_or_dict("config")?,
    };
    let eval_every = opts.take("eval_every")?;
    // `skfacl train`'s guard and its defaults, unless `guard=False`.
    let guarded = opts.take::<bool>("guard")?.unwrap_or(true);
    let defaults = GuardParams::default();
    let every = opts.take::<usize>("guard_every")?.unwrap_or(defaults.every);
    let guard_episodes = opts
        .take::<usize>("guard_episodes")?
        .unwrap_or(defaults.episodes);
    opts.finish()?;
    let train_options = TrainOptions {
        scenario,
        method,
        episodes,
        seed,
        eval_every,
        guard: guarded.then_some(GuardParams {
            every,
            episodes: guard_episodes,
            ..defaults
        }),
    };
    let mut callback_error = None;
    let run = py.detach(|| {
        train_run(&train_options, |done, total| {
            if let (Some(f), None) = (&progress, &callback_error)
                && (done % 100 == 0 || done == total)
            {
                Python::attach(|py| {
                    if let Err(e) = f.call1(py, (done, total)) {
                        callback_error = Some(e);
                    }
                });
            }
        })
    });
    if let Some(e) = callback_error {
        return Err(e);
    }
    Ok(PyTrainRun {
        run: run.map_err(py_err)?,
    })
}

#[pymodule]
#[pyo3(name = "_skfacl")]
fn skfacl_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("OBSERVATION_FIELDS", OBSERVATION_FIELDS.to_vec())?;
    m.add("PRESETS", PRESETS.to_vec())?;
    m.add("MAX_ENVS", crate::vector::MAX_ENVS)?;
    m.add("MAX_THREADS", crate::vector::MAX_THREADS)?;
    m.add_class::<PyEnv>()?;
    m.add_class::<PyVectorEnv>()?;
    m.add_class::<PyPolicy>()?;
    m.add_class::<PyTrainRun>()?;
    m.add_function(wrap_pyfunction!(train, m)?)?;
    m.add_function(wrap_pyfunction!(check_action, m)?)?;
    Ok(())
}
