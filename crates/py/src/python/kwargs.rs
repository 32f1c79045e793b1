//! [`Options`]: the keyword options of one Python call, taken one by one and
//! turned into the Rust layer's option types; an option nobody asked for is an
//! error.

use super::py_err;
use crate::env::EnvConfig;
use crate::modes::ActionMode;
use crate::options::{self, EvaderOptions, ScenarioOptions};
use crate::render;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyInt, PyString};
use std::path::PathBuf;

/// Keyword options of one call, taken one by one; what is left is an error.
pub(super) struct Options<'py> {
    function: &'static str,
    dict: Option<Bound<'py, PyDict>>,
    known: Vec<&'static str>,
}

impl<'py> Options<'py> {
    pub(super) fn new(function: &'static str, dict: Option<&Bound<'py, PyDict>>) -> Self {
        Self {
            function,
            dict: dict.cloned(),
            known: Vec::new(),
        }
    }

    /// The option `name`, if given and not `None`.
    pub(super) fn take<T: for<'a> FromPyObject<'a, 'py>>(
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
    pub(super) fn take_text_or_dict(&mut self, name: &'static str) -> PyResult<Option<String>> {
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
    pub(super) fn finish(self) -> PyResult<()> {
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

    pub(super) fn scenario(&mut self) -> PyResult<ScenarioOptions> {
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
    pub(super) fn env_config(
        &mut self,
        agent_by_default: bool,
    ) -> PyResult<(EnvConfig, (u32, u32))> {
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
