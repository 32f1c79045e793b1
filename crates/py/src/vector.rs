//! [`VectorEnv`]: many [`AgentEnv`]s stepped in one call, for Gymnasium's vector
//! API (one action row per environment, all pursuers' actions in a row).

use crate::env::{AgentEnv, EnvConfig};
use crate::error::Error;
use crate::modes::EvaderMode;
use crate::observation::OBS_DIM;
use rayon::prelude::*;
use sk_facl::episode_seed;

/// At most this many environments in one vector.
pub const MAX_ENVS: usize = 1 << 20;

/// At most this many threads for one vector.
pub const MAX_THREADS: usize = 256;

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
    slots: Vec<Slot>,
    /// The threads of a parallel vector (none: stepped on the caller's thread).
    pool: Option<rayon::ThreadPool>,
    observations: Vec<f64>,
    rewards: Vec<f64>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    min_distance: Vec<f64>,
    min_distance_exact: Vec<f64>,
}

/// One environment and its reset schedule.
#[derive(Debug)]
struct Slot {
    env: AgentEnv,
    seed: u64,
    autoresets: usize,
    pending_reset: bool,
    /// The error of the last step, if it failed (kept here so that a parallel step
    /// reports the failure of the first environment, whatever the thread order).
    error: Option<Error>,
}

/// One environment's part of the output buffers.
struct Out<'a> {
    observations: &'a mut [f64],
    reward: &'a mut f64,
    terminated: &'a mut bool,
    truncated: &'a mut bool,
    min_distance: &'a mut [f64],
    min_distance_exact: &'a mut [f64],
}

impl Slot {
    /// Steps (or, after the end of an episode, resets) the environment with `row`
    /// and writes its part of the outputs.
    fn step(&mut self, row: &[f64], out: Out<'_>) {
        let result = if self.pending_reset {
            self.autoreset().map(|()| (0.0, false, false))
        } else {
            self.env.step(row).map(|end| {
                self.pending_reset = end.terminated || end.truncated;
                (
                    self.env.rewards().iter().sum(),
                    end.terminated,
                    end.truncated,
                )
            })
        };
        match result {
            Ok((reward, terminated, truncated)) => {
                *out.reward = reward;
                *out.terminated = terminated;
                *out.truncated = truncated;
            }
            Err(e) => self.error = Some(e),
        }
        self.collect(out);
    }

    fn autoreset(&mut self) -> Result<(), Error> {
        self.pending_reset = false;
        let mut last = None;
        for _ in 0..START_DRAWS {
            let seed = episode_seed(self.seed, self.autoresets);
            self.autoresets += 1;
            match self.env.reset(seed, false) {
                Ok(()) => return Ok(()),
                Err(e) => last = Some(e),
            }
        }
        Err(last.unwrap_or_else(|| Error::State("no start could be drawn".to_owned())))
    }

    /// Copies the observation and metrics into the outputs.
    #[inline]
    fn collect(&self, out: Out<'_>) {
        out.observations.copy_from_slice(self.env.observations());
        for ((m, d), e) in self
            .env
            .metrics()
            .pursuers
            .iter()
            .zip(out.min_distance)
            .zip(out.min_distance_exact)
        {
            *d = m.min_distance;
            *e = m.min_distance_exact;
        }
    }
}

impl VectorEnv {
    /// `num_envs` environments of `config`, reset with seeds `0, 1, ...`, stepped
    /// on `threads` threads (1: on the caller's thread). The results do not depend
    /// on the number of threads: each environment is stepped alone.
    ///
    /// # Errors
    /// [`Error::Option`] naming `num_envs` outside `1..=MAX_ENVS` or `threads`
    /// outside `1..=MAX_THREADS`, or `evader` for an evader agent
    /// ([`EvaderMode::Agent`]: the vector steers the pursuers only); as
    /// [`AgentEnv::new`].
    pub fn new(config: &EnvConfig, num_envs: usize, threads: usize) -> Result<Self, Error> {
        if !(1..=MAX_ENVS).contains(&num_envs) {
            return Err(Error::option(
                "num_envs",
                format!("{num_envs}; give 1 to {MAX_ENVS} environments"),
            ));
        }
        if !(1..=MAX_THREADS).contains(&threads) {
            return Err(Error::option(
                "threads",
                format!("{threads}; give 1 to {MAX_THREADS} threads"),
            ));
        }
        if config.evader != EvaderMode::Scripted {
            return Err(Error::option(
                "evader",
                "the vector environment steers the pursuers only; its evader is scripted \
                 (use evader=\"scripted\", or parallel_env for an evader agent)",
            ));
        }
        let pool = if threads > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| Error::option("threads", e.to_string()))?,
            )
        } else {
            None
        };
        let first = AgentEnv::new(config.clone())?;
        let n = first.num_pursuers();
        let slot = |env| Slot {
            env,
            seed: 0,
            autoresets: 0,
            pending_reset: false,
            error: None,
        };
        let mut slots = Vec::with_capacity(num_envs);
        slots.push(slot(first));
        for _ in 1..num_envs {
            slots.push(slot(AgentEnv::new(config.clone())?));
        }
        let mut vector = Self {
            slots,
            pool,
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
        self.slots.len()
    }

    /// Pursuers per environment.
    pub fn num_pursuers(&self) -> usize {
        self.slots[0].env.num_pursuers()
    }

    /// The first environment (all have the same configuration).
    pub fn first(&self) -> &AgentEnv {
        &self.slots[0].env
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
        if seeds.len() != self.slots.len() {
            return Err(Error::option(
                "seed",
                format!(
                    "{} seeds for {} environments",
                    seeds.len(),
                    self.slots.len()
                ),
            ));
        }
        for (k, &seed) in seeds.iter().enumerate() {
            let slot = &mut self.slots[k];
            slot.seed = seed;
            slot.autoresets = 0;
            slot.pending_reset = false;
            slot.env.reset(seed, true)?;
        }
        self.rewards.fill(0.0);
        self.terminated.fill(false);
        self.truncated.fill(false);
        self.step_with(&[], |slot, _, out| slot.collect(out));
        Ok(())
    }

    /// One step of every environment; `actions` holds `num_envs x num_pursuers`
    /// normalised actions, row-major.
    ///
    /// # Errors
    /// [`Error::Option`] naming `actions` for a wrong count or a NaN (nothing is
    /// stepped then); the first failing environment's error (a failing guide law).
    pub fn step(&mut self, actions: &[f64]) -> Result<(), Error> {
        let n = self.num_pursuers();
        let envs = self.slots.len();
        if actions.len() != envs * n {
            return Err(Error::option(
                "actions",
                format!(
                    "{} actions for {envs} environments of {n} pursuers (shape ({envs}, {n}))",
                    actions.len()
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
        self.step_with(actions, |slot, row, out| slot.step(row, out));
        match self.slots.iter_mut().find_map(|s| s.error.take()) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Calls `f(slot, its action row, its outputs)` for every environment, on the
    /// vector's threads if it has any. Empty `actions` gives empty rows.
    fn step_with<F>(&mut self, actions: &[f64], f: F)
    where
        F: Fn(&mut Slot, &[f64], Out<'_>) + Sync,
    {
        let n = self.num_pursuers();
        let row_len = if actions.is_empty() { 0 } else { n };
        let row = |k: usize| &actions[k * row_len..(k + 1) * row_len];
        let out = |(
            ((((observations, reward), terminated), truncated), min_distance),
            min_distance_exact,
        )| Out {
            observations,
            reward,
            terminated,
            truncated,
            min_distance,
            min_distance_exact,
        };
        let Some(pool) = &self.pool else {
            let outputs = self
                .observations
                .chunks_exact_mut(n * OBS_DIM)
                .zip(&mut self.rewards)
                .zip(&mut self.terminated)
                .zip(&mut self.truncated)
                .zip(self.min_distance.chunks_exact_mut(n))
                .zip(self.min_distance_exact.chunks_exact_mut(n));
            for (k, (slot, o)) in self.slots.iter_mut().zip(outputs).enumerate() {
                f(slot, row(k), out(o));
            }
            return;
        };
        pool.install(|| {
            let outputs = self
                .observations
                .par_chunks_exact_mut(n * OBS_DIM)
                .zip(self.rewards.par_iter_mut())
                .zip(self.terminated.par_iter_mut())
                .zip(self.truncated.par_iter_mut())
                .zip(self.min_distance.par_chunks_exact_mut(n))
                .zip(self.min_distance_exact.par_chunks_exact_mut(n));
            // One piece per thread: the environments are alike, and a step costs
            // less than splitting the work further.
            let piece = self.slots.len().div_ceil(pool.current_num_threads().max(1));
            self.slots
                .par_iter_mut()
                .zip(outputs)
                .with_min_len(piece)
                .enumerate()
                .for_each(|(k, (slot, o))| f(slot, row(k), out(o)));
        });
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::modes::{ActionMode, EvaderMode};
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
            evader: EvaderMode::Scripted,
            record: false,
        }
    }

    #[test]
    fn each_environment_steps_as_a_single_one() {
        // Sequentially and on threads.
        for (envs, threads) in [(3, 1), (5, 2), (67, 3)] {
            let mut v = VectorEnv::new(&config(), envs, threads).unwrap();
            let mut singles: Vec<AgentEnv> = (0..envs)
                .map(|_| AgentEnv::new(config()).unwrap())
                .collect();
            let action = |k: usize, t: usize| ((k * 7 + t * 13) % 21) as f64 / 10.0 - 1.0;
            for t in 0..250 {
                let actions: Vec<f64> = (0..envs)
                    .flat_map(|k| [action(k, t), -action(k, t)])
                    .collect();
                v.step(&actions).unwrap();
                for (k, single) in singles.iter_mut().enumerate() {
                    if t == 200 {
                        // Every episode ended at step 200; the vector resets here,
                        // from episode_seed(k, 0).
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
    }

    #[test]
    fn bad_calls_are_option_errors() {
        let name = |e: Error| match e {
            Error::Option { option, .. } => option,
            other => panic!("{other}"),
        };
        assert_eq!(
            name(VectorEnv::new(&config(), 0, 1).unwrap_err()),
            "num_envs"
        );
        assert_eq!(
            name(VectorEnv::new(&config(), 2, 0).unwrap_err()),
            "threads"
        );
        let mut v = VectorEnv::new(&config(), 2, 1).unwrap();
        assert_eq!(name(v.step(&[0.0; 3]).unwrap_err()), "actions");
        let err = v.step(&[0.0, 0.0, f64::INFINITY, 0.0]).unwrap_err();
        assert!(
            err.to_string().contains("environment 1, pursuer_0"),
            "{err}"
        );
        assert_eq!(name(v.reset(&[1]).unwrap_err()), "seed");
        let mut duel = config();
        duel.scenario = ScenarioOptions {
            preset: Some("duel".into()),
            ..ScenarioOptions::default()
        }
        .load()
        .unwrap();
        duel.evader = EvaderMode::Agent {
            action: ActionMode::Heading,
            reward: sk_facl::EvaderRewardParams::default(),
        };
        assert_eq!(name(VectorEnv::new(&duel, 2, 1).unwrap_err()), "evader");
        // Its scripted evader seeks the goal.
        duel.evader = EvaderMode::Scripted;
        assert_eq!(VectorEnv::new(&duel, 2, 1).unwrap().num_pursuers(), 2);
        assert_eq!(v.first().game().observation().step, 0);
    }
}
