//! [`VectorEnv`]: many [`AgentEnv`]s stepped in one call, for Gymnasium's vector
//! API (one action row per environment, all pursuers' actions in a row).

use crate::env::{AgentEnv, EnvConfig, OBS_DIM};
use crate::error::Error;
use sk_facl::episode_seed;

/// At most this many environments in one vector.
pub const MAX_ENVS: usize = 1 << 20;

/// At most this many draws of a new start when an automatic reset lands on a
/// capture (possible only with start noise and a capture distance).
const START_DRAWS: usize = 64;

/// `num_envs` copies of one [`AgentEnv`], stepped together with Gymnasium's
/// next-step automatic reset: the step after an environment's episode ended resets
/// it (its action is ignored, its reward is 0 and it is neither terminated nor
/// truncated) instead of stepping it.
///
/// Buffers, filled in place by [`VectorEnv::reset`] and [`VectorEnv::step`]:
/// observations `num_envs x num_pursuers x OBS_DIM`; per environment the sum of
/// the pursuers' rewards and the two end flags; per environment and pursuer the
/// episode's sampled and exact minimum distances so far.
///
/// Seeds: environment `k` reset with seed `s_k` starts its `j`-th automatic reset
/// from `episode_seed(s_k, j)`, so one seed per environment fixes everything.
#[derive(Debug)]
pub struct VectorEnv {
    envs: Vec<AgentEnv>,
    seeds: Vec<u64>,
    autoresets: Vec<usize>,
    pending_reset: Vec<bool>,
    observations: Vec<f64>,
    rewards: Vec<f64>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    min_distance: Vec<f64>,
    min_distance_exact: Vec<f64>,
}

impl VectorEnv {
    /// `num_envs` environments of `config`, reset with seeds `0, 1, ...`.
    ///
    /// # Errors
    /// [`Error::Option`] naming `num_envs` outside `1..=MAX_ENVS`; as
    /// [`AgentEnv::new`].
    pub fn new(config: &EnvConfig, num_envs: usize) -> Result<Self, Error> {
        if !(1..=MAX_ENVS).contains(&num_envs) {
            return Err(Error::option(
                "num_envs",
                format!("{num_envs}; give 1 to {MAX_ENVS} environments"),
            ));
        }
        let first = AgentEnv::new(config.clone())?;
        let n = first.num_pursuers();
        let mut envs = Vec::with_capacity(num_envs);
        envs.push(first);
        for _ in 1..num_envs {
            envs.push(AgentEnv::new(config.clone())?);
        }
        let mut vector = Self {
            envs,
            seeds: vec![0; num_envs],
            autoresets: vec![0; num_envs],
            pending_reset: vec![false; num_envs],
            observations: vec![0.0; num_envs * n * OBS_DIM],
            rewards: vec![0.0; num_envs],
            terminated: vec![false; num_envs],
            truncated: vec![false; num_envs],
            min_distance: vec![0.0; num_envs * n],
            min_distance_exact: vec![0.0; num_envs * n],
        };
        let seeds: Vec<u64> = (0..num_envs as u64).collect();
        vector.reset(&seeds)?;
        Ok(vector)
    }

    /// Number of environments.
    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    /// Pursuers per environment.
    pub fn num_pursuers(&self) -> usize {
        self.envs[0].num_pursuers()
    }

    /// The first environment (all have the same configuration).
    pub fn first(&self) -> &AgentEnv {
        &self.envs[0]
    }

    /// Observations, `num_envs x num_pursuers x OBS_DIM`, row-major.
    pub fn observations(&self) -> &[f64] {
        &self.observations
    }

    /// Per environment, the sum of its pursuers' rewards for the last step.
    pub fn rewards(&self) -> &[f64] {
        &self.rewards
    }

    /// Per environment, a capture ended its episode at the last step.
    pub fn terminated(&self) -> &[bool] {
        &self.terminated
    }

    /// Per environment, the horizon ended its episode at the last step.
    pub fn truncated(&self) -> &[bool] {
        &self.truncated
    }

    /// Per environment and pursuer, the sampled minimum distance of the episode so
    /// far (`num_envs x num_pursuers`).
    pub fn min_distance(&self) -> &[f64] {
        &self.min_distance
    }

    /// As [`VectorEnv::min_distance`], the exact closest approach.
    pub fn min_distance_exact(&self) -> &[f64] {
        &self.min_distance_exact
    }

    /// Resets environment `k` with `seeds[k]` (fresh rewards).
    ///
    /// # Errors
    /// [`Error::Option`] naming `seed` for a wrong number of seeds; as
    /// [`AgentEnv::reset`].
    pub fn reset(&mut self, seeds: &[u64]) -> Result<(), Error> {
        if seeds.len() != self.envs.len() {
            return Err(Error::option(
                "seed",
                format!("{} seeds for {} environments", seeds.len(), self.envs.len()),
            ));
        }
        for (k, &seed) in seeds.iter().enumerate() {
            self.seeds[k] = seed;
            self.autoresets[k] = 0;
            self.pending_reset[k] = false;
            self.envs[k].reset(seed, true)?;
            self.rewards[k] = 0.0;
            self.terminated[k] = false;
            self.truncated[k] = false;
            self.collect(k);
        }
        Ok(())
    }

    /// One step of every environment; `actions` holds `num_envs x num_pursuers`
    /// normalised actions, row-major.
    ///
    /// # Errors
    /// [`Error::Option`] naming `actions` for a wrong count or a NaN (nothing is
    /// stepped then); a failing guide law.
    pub fn step(&mut self, actions: &[f64]) -> Result<(), Error> {
        let n = self.num_pursuers();
        if actions.len() != self.envs.len() * n {
            return Err(Error::option(
                "actions",
                format!(
                    "{} actions for {} environments of {n} pursuers (shape ({}, {n}))",
                    actions.len(),
                    self.envs.len(),
                    self.envs.len()
                ),
            ));
        }
        if let Some(i) = actions.iter().position(|a| !a.is_finite()) {
            return Err(Error::option(
                "actions",
                format!(
                    "the action of environment {}, pursuer_{} is {}",
                    i / n,
                    i % n,
                    actions[i]
                ),
            ));
        }
        for (k, row) in actions.chunks_exact(n).enumerate() {
            if self.pending_reset[k] {
                self.autoreset(k)?;
                self.rewards[k] = 0.0;
                self.terminated[k] = false;
                self.truncated[k] = false;
            } else {
                let env = &mut self.envs[k];
                let end = env.step(row)?;
                self.rewards[k] = env.rewards().iter().sum();
                self.terminated[k] = end.terminated;
                self.truncated[k] = end.truncated;
                self.pending_reset[k] = end.terminated || end.truncated;
            }
            self.collect(k);
        }
        Ok(())
    }

    fn autoreset(&mut self, k: usize) -> Result<(), Error> {
        self.pending_reset[k] = false;
        let mut last = None;
        for _ in 0..START_DRAWS {
            let seed = episode_seed(self.seeds[k], self.autoresets[k]);
            self.autoresets[k] += 1;
            match self.envs[k].reset(seed, false) {
                Ok(()) => return Ok(()),
                Err(e) => last = Some(e),
            }
        }
        Err(last.unwrap_or_else(|| Error::State("no start could be drawn".to_owned())))
    }

    /// Copies environment `k`'s observation and metrics into the buffers.
    #[inline]
    fn collect(&mut self, k: usize) {
        let env = &self.envs[k];
        let n = env.num_pursuers();
        self.observations[k * n * OBS_DIM..(k + 1) * n * OBS_DIM]
            .copy_from_slice(env.observations());
        for (i, m) in env.metrics().pursuers.iter().enumerate() {
            self.min_distance[k * n + i] = m.min_distance;
            self.min_distance_exact[k * n + i] = m.min_distance_exact;
        }
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::env::ActionMode;
    use crate::options::ScenarioOptions;
    use sk_facl::{LearningConfig, apollonius};

    fn config() -> EnvConfig {
        EnvConfig {
            scenario: ScenarioOptions::default().load().unwrap(),
            action: ActionMode::Correction {
                max_correction: 1.0,
            },
            guide: apollonius(),
            reward: LearningConfig::project_default().reward,
            record: false,
        }
    }

    #[test]
    fn each_environment_steps_as_a_single_one() {
        let mut v = VectorEnv::new(&config(), 3).unwrap();
        let mut singles: Vec<AgentEnv> = (0..3).map(|_| AgentEnv::new(config()).unwrap()).collect();
        let action = |k: usize, t: usize| ((k * 7 + t * 13) % 21) as f64 / 10.0 - 1.0;
        for t in 0..250 {
            let actions: Vec<f64> = (0..3).flat_map(|k| [action(k, t), -action(k, t)]).collect();
            v.step(&actions).unwrap();
            for (k, single) in singles.iter_mut().enumerate() {
                if t == 200 {
                    // Both ended at step 200; the vector resets here, from
                    // episode_seed(k, 0).
                    assert!(!v.terminated()[k] && !v.truncated()[k]);
                    assert_eq!(v.rewards()[k], 0.0);
                    single.reset(episode_seed(k as u64, 0), false).unwrap();
                } else {
                    let end = single.step(&actions[2 * k..2 * k + 2]).unwrap();
                    assert_eq!(v.truncated()[k], end.truncated);
                    assert_eq!(v.rewards()[k], single.rewards().iter().sum::<f64>());
                }
                assert_eq!(
                    &v.observations()[k * 2 * OBS_DIM..(k + 1) * 2 * OBS_DIM],
                    single.observations()
                );
                let m = &single.metrics().pursuers;
                assert_eq!(v.min_distance()[2 * k + 1], m[1].min_distance);
                assert_eq!(v.min_distance_exact()[2 * k], m[0].min_distance_exact);
            }
            assert_eq!(v.truncated().iter().all(|&t| t), t == 199);
        }
    }

    #[test]
    fn bad_calls_are_option_errors() {
        let name = |e: Error| match e {
            Error::Option { option, .. } => option,
            other => panic!("{other}"),
        };
        assert_eq!(name(VectorEnv::new(&config(), 0).unwrap_err()), "num_envs");
        let mut v = VectorEnv::new(&config(), 2).unwrap();
        assert_eq!(name(v.step(&[0.0; 3]).unwrap_err()), "actions");
        let err = v.step(&[0.0, 0.0, f64::INFINITY, 0.0]).unwrap_err();
        assert!(
            err.to_string().contains("environment 1, pursuer_0"),
            "{err}"
        );
        assert_eq!(name(v.reset(&[1]).unwrap_err()), "seed");
        assert_eq!(v.first().game().observation().step, 0);
    }
}
