//! # skfacl-py
//!
//! The Rust side of the Python package `skfacl` (built by maturin from
//! `python/pyproject.toml`; see `docs/python.md`). It sits on top of the facade
//! `skfacl` and adds what agents written elsewhere need:
//!
//! - [`AgentEnv`]: the pursuit game with one observation vector
//!   ([`OBSERVATION_FIELDS`]) and one normalised action ([`ActionMode`]) per pursuer,
//!   rewards from a configured reward, frames of the trajectories ([`render`]); in
//!   the two-sided game the evader as one more agent ([`EvaderMode`]);
//! - [`VectorEnv`]: many of them stepped in one call, with Gymnasium's next-step
//!   automatic reset;
//! - [`PolicyActor`]: a saved team policy acting on observation vectors;
//! - [`train_run`]: a training run as `skfacl train` makes it, bit for bit.
//!
//! The PyO3 bindings over these are behind the feature `python`, which maturin
//! switches on; without it the crate needs no Python.
//!
//! ```
//! use skfacl_py::{ActionMode, AgentEnv, EnvConfig, EvaderMode, OBS_DIM, ScenarioOptions};
//! use skfacl::sk::{LearningConfig, apollonius};
//!
//! let mut env = AgentEnv::new(EnvConfig {
//!     scenario: ScenarioOptions::default().load()?, // case2
//!     action: ActionMode::Correction { max_correction: 0.5 },
//!     guide: apollonius(),
//!     reward: LearningConfig::project_default().reward,
//!     evader: EvaderMode::Scripted,
//!     record: false,
//! })?;
//! let mut ret = 0.0;
//! loop {
//!     // No correction: the guide law alone (knowledge control).
//!     let end = env.step(&[0.0, 0.0])?;
//!     ret += env.rewards().iter().sum::<f64>();
//!     if end.terminated || end.truncated {
//!         break;
//!     }
//! }
//! assert_eq!(env.observations().len(), 2 * OBS_DIM);
//! println!("return {ret:.2}, min distance {:.1}", env.metrics().team_min_distance());
//! # Ok::<(), skfacl_py::Error>(())
//! ```

mod env;
mod error;
mod incremental;
mod modes;
mod observation;
mod options;
mod policy;
pub mod render;
mod trainer;
mod vector;

#[cfg(feature = "python")]
mod python;

pub use env::{AgentEnv, EnvConfig, StepEnd};
pub use error::Error;
pub use incremental::{IncrementalTrainer, LearningChange, TrainerOptions};
pub use modes::{ActionMode, EvaderMode};
pub use observation::{
    OBS_DIM, OBSERVATION_FIELDS, evader_obs_dim, evader_observation_bounds,
    evader_observation_fields, observation_bounds,
};
pub use options::{
    EvaderOptions, MAX_EPISODE_STEPS, MethodOptions, NamedScenario, ScenarioOptions, evader_reward,
    guide, learning_config, reward,
};
pub use policy::PolicyActor;
pub use trainer::{MAX_TOTAL_STEPS, TrainOptions, TrainRun, train_run};
pub use vector::{MAX_ENVS, MAX_THREADS, VectorEnv};
