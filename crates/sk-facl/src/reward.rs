//! Rewards: eq. (25) of the paper with its readings, and objective-aligned
//! alternatives.

use crate::Error;
use skfacl_pursuit_game::{Observation, Point2, Vector2, closest_approach};

/// A per-agent reward. One instance per agent; it keeps whatever memory it needs
/// (eq. 25 compares with the previous episode).
///
/// `O` is the environment's observation type (the pursuit game's [`Observation`]
/// for the built-in rewards; no default, so that a reward that forgets it is
/// refused where it is written); `pursuer` is the agent's index in it.
///
/// The trainer calls [`Reward::start_episode`] after every reset and
/// [`Reward::reward`] after every step, with `done` set on the last step of the
/// episode. Evaluation never calls it, so evaluation does not disturb the memory.
pub trait Reward<O: ?Sized> {
    /// Starts an episode at its first observation.
    fn start_episode(&mut self, obs: &O, pursuer: usize);
    /// Reward `r_t` for the step that led to `obs`; `done` marks the episode's last
    /// step.
    fn reward(&mut self, obs: &O, pursuer: usize, done: bool) -> f64;

    /// True once this pursuer's learning episode is over although the game goes on
    /// (asked after every [`Reward::reward`]): its last transition is then terminal
    /// and it learns nothing more until the next episode. Default: never.
    fn learning_over(&self) -> bool {
        false
    }
}

/// Which way round the local term of eq. (25) is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LocalTerm {
    /// `v1 [(d_k(t-1) - d_k(t)) - (d_{k-1}(t-1) - d_{k-1}(t))]`: closing faster than
    /// in the previous episode at the same step is rewarded (the paper's prose).
    #[default]
    Corrected,
    /// As printed: `v1 [(d_{k-1}(t-1) - d_{k-1}(t)) - (d_k(t-1) - d_k(t))]`, which
    /// rewards closing *slower* than last time.
    Printed,
}

/// The form of the bonus term of eq. (25).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BonusTerm {
    /// `v3^(v4 - d_k(m))` while `d_k(m) < v4`, else 0: the "exponentially increasing
    /// global bonus" of the prose.
    #[default]
    Exponential,
    /// As printed, `v3 (v4 - d_k(m))`, with no condition (negative beyond `v4`).
    Printed,
}

/// When the global terms (`v2` and the bonus) of eq. (25) enter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GlobalTiming {
    /// Every step, with `d_k(m)` the running minimum so far (eq. 25 read literally:
    /// `r_t` contains them).
    #[default]
    EveryStep,
    /// Only on the episode's last step, with `d_k(m)` the episode's minimum.
    EpisodeEnd,
}

/// Parameters of eq. (25); defaults are the paper's (`v1 = 10`, `v2 = 1`,
/// `v3 = 1.05`, `v4 = 80`) with the corrected local term, the exponential bonus and
/// the global terms every step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PaperRewardParams {
    /// Weight of the local term.
    pub v1: f64,
    /// Weight of the global term.
    pub v2: f64,
    /// Base of the bonus.
    pub v3: f64,
    /// Distance below which the bonus is paid.
    pub v4: f64,
    /// Sign reading of the local term.
    pub local: LocalTerm,
    /// Form of the bonus.
    pub bonus: BonusTerm,
    /// When the global terms enter.
    pub global: GlobalTiming,
}

impl Default for PaperRewardParams {
    fn default() -> Self {
        Self {
            v1: 10.0,
            v2: 1.0,
            v3: 1.05,
            v4: 80.0,
            local: LocalTerm::Corrected,
            bonus: BonusTerm::Exponential,
            global: GlobalTiming::EveryStep,
        }
    }
}

/// Which miss a miss-based reward measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MissMeasure {
    /// Minimum over the step instants (what the paper's figures report).
    #[default]
    Sampled,
    /// Exact closest approach along the straight segments between steps.
    Exact,
}

/// Every built-in reward, as a serialisable choice.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum RewardParams {
    /// Eq. (25) and its readings.
    Paper(PaperRewardParams),
    /// `-scale * miss` on the episode's last step, 0 before: the objective itself.
    TerminalMiss {
        /// Multiplies the miss.
        scale: f64,
        /// Sampled or exact miss.
        miss: MissMeasure,
    },
    /// Potential-based shaping with the zero-effort miss:
    /// `r_t = scale (ZEM_{t-1} - ZEM_t)`, with ZEM the closest approach if both agents
    /// kept the velocities observed over the last step (Ng, Harada & Russell 1999).
    /// Summed over an episode it telescopes to `ZEM_0 - ZEM_T`, the miss predicted
    /// at the end, not the episode's minimum distance.
    ZemShaping {
        /// Multiplies the potential difference.
        scale: f64,
        /// End the pursuer's learning episode at its pass: the first step on which the
        /// distance grows after it has fallen below half the start distance. The
        /// return then telescopes to `ZEM_0 - ZEM_pass`, i.e. (up to a constant) minus
        /// the miss, instead of to the ZEM at the horizon.
        #[serde(default)]
        stop_at_pass: bool,
    },
    /// Shaping whose potential is the predicted miss:
    /// `r_t = scale (Phi_{t-1} - Phi_t)` with `Phi_t = min(m_t, ZEM_t)`, `m_t` the
    /// closest approach so far and `ZEM_t` the zero-effort miss, and on the episode's
    /// last step `Phi_T = m_T`, the miss itself. The return telescopes to
    /// `scale (Phi_1 - miss)` whatever the evader does: before the pass it pays what
    /// ZEM shaping pays, after it nothing unless the pursuer comes closer than its
    /// closest approach so far.
    MissPotential {
        /// Multiplies the potential difference.
        scale: f64,
        /// Sampled or exact miss (in `m_t` and at the end).
        miss: MissMeasure,
    },
}

impl Default for RewardParams {
    fn default() -> Self {
        RewardParams::Paper(PaperRewardParams::default())
    }
}

impl RewardParams {
    /// Validates the parameters and builds the reward.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first non-finite (or, for `v3`,
    /// non-positive) coefficient.
    pub fn check(&self) -> Result<AnyReward, Error> {
        let finite = |field: &'static str, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(Error::InvalidParameter {
                    field,
                    value,
                    reason: "must be finite",
                })
            }
        };
        match self {
            RewardParams::Paper(p) => {
                finite("reward.v1", p.v1)?;
                finite("reward.v2", p.v2)?;
                finite("reward.v4", p.v4)?;
                if !(p.v3.is_finite() && p.v3 > 0.0) {
                    return Err(Error::InvalidParameter {
                        field: "reward.v3",
                        value: p.v3,
                        reason: "must be finite and > 0",
                    });
                }
                Ok(AnyReward::Paper(PaperReward::new(*p)))
            }
            RewardParams::TerminalMiss { scale, miss } => {
                finite("reward.scale", *scale)?;
                Ok(AnyReward::TerminalMiss(TerminalMiss::new(*scale, *miss)))
            }
            RewardParams::ZemShaping {
                scale,
                stop_at_pass,
            } => {
                finite("reward.scale", *scale)?;
                Ok(AnyReward::Zem(
                    ZemShaping::new(*scale).with_stop_at_pass(*stop_at_pass),
                ))
            }
            RewardParams::MissPotential { scale, miss } => {
                finite("reward.scale", *scale)?;
                Ok(AnyReward::MissPotential(MissPotential::new(*scale, *miss)))
            }
        }
    }
}

/// Eq. (25): local progress against the previous episode, global improvement of the
/// minimum distance, and a bonus near the evader.
///
/// `d_k(t)` is the sampled distance at step `t` of episode `k`, `d_k(m)` the minimum
/// (the running minimum for [`GlobalTiming::EveryStep`]). The first episode has no
/// predecessor: it is compared with itself, so its local and `v2` terms are 0 and
/// only the bonus is paid. If the previous episode ended earlier (a capture), the
/// local term is 0 past its end. The previous episode's trace is kept in a buffer
/// that is reused, so no step allocates once the first episode has run.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperReward {
    params: PaperRewardParams,
    previous: Vec<f64>,
    current: Vec<f64>,
    previous_min: f64,
    running_min: f64,
    has_previous: bool,
}

impl PaperReward {
    /// A reward with the given (already checked) parameters.
    pub fn new(params: PaperRewardParams) -> Self {
        Self {
            params,
            previous: Vec::new(),
            current: Vec::new(),
            previous_min: f64::INFINITY,
            running_min: f64::INFINITY,
            has_previous: false,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &PaperRewardParams {
        &self.params
    }

    fn bonus(&self, min: f64) -> f64 {
        let p = &self.params;
        match p.bonus {
            BonusTerm::Exponential if min < p.v4 => libm::pow(p.v3, p.v4 - min),
            BonusTerm::Exponential => 0.0,
            BonusTerm::Printed => p.v3 * (p.v4 - min),
        }
    }
}

impl PaperReward {
    /// What the reward remembers of the previous episode: its sampled distances and
    /// minimum, if an episode has ended (the rest restarts with every episode).
    pub(crate) fn memory(&self) -> Option<(&[f64], f64)> {
        self.has_previous
            .then_some((self.previous.as_slice(), self.previous_min))
    }

    /// Puts back a memory of [`PaperReward::memory`] (`None`: no episode yet).
    pub(crate) fn set_memory(&mut self, memory: Option<(Vec<f64>, f64)>) {
        match memory {
            Some((previous, min)) => {
                self.previous = previous;
                self.previous_min = min;
                self.has_previous = true;
            }
            None => {
                self.previous.clear();
                self.previous_min = f64::INFINITY;
                self.has_previous = false;
            }
        }
    }
}

impl Reward<Observation> for PaperReward {
    fn start_episode(&mut self, obs: &Observation, pursuer: usize) {
        let d0 = obs.pursuers[pursuer].distance;
        self.current.clear();
        // Reserve the previous episode's length so the steps never allocate.
        self.current.reserve(self.previous.len().max(1));
        self.current.push(d0);
        self.running_min = d0;
    }

    fn reward(&mut self, obs: &Observation, pursuer: usize, done: bool) -> f64 {
        let p = self.params;
        let d = obs.pursuers[pursuer].distance;
        let t = self.current.len();
        let d_before = self.current[t - 1];
        self.current.push(d);
        self.running_min = self.running_min.min(d);

        let mut r = 0.0;
        if self.has_previous && t < self.previous.len() {
            let now = d_before - d;
            let then = self.previous[t - 1] - self.previous[t];
            r += p.v1
                * match p.local {
                    LocalTerm::Corrected => now - then,
                    LocalTerm::Printed => then - now,
                };
        }
        if p.global == GlobalTiming::EveryStep || done {
            let previous_min = if self.has_previous {
                self.previous_min
            } else {
                self.running_min
            };
            r += p.v2 * (previous_min - self.running_min) + self.bonus(self.running_min);
        }
        if done {
            std::mem::swap(&mut self.previous, &mut self.current);
            self.previous_min = self.running_min;
            self.has_previous = true;
        }
        r
    }
}

/// Tracks the sampled and exact closest approach of one pursuer over an episode.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MissTracker {
    pursuer: Point2<f64>,
    evader: Point2<f64>,
    sampled: f64,
    exact: f64,
}

impl MissTracker {
    fn start(obs: &Observation, pursuer: usize) -> Self {
        let p = &obs.pursuers[pursuer];
        Self {
            pursuer: p.position,
            evader: obs.evader.position,
            sampled: p.distance,
            exact: p.distance,
        }
    }

    /// The episode's tracker in `slot`, started at `obs` if the episode has none
    /// yet (a reward asked before `start_episode`).
    fn resume<'a>(slot: &'a mut Option<Self>, obs: &Observation, pursuer: usize) -> &'a mut Self {
        slot.get_or_insert_with(|| Self::start(obs, pursuer))
    }

    /// Advances to `obs`; returns the velocities observed over the step.
    fn advance(&mut self, obs: &Observation, pursuer: usize) -> (Vector2<f64>, Vector2<f64>) {
        let p = &obs.pursuers[pursuer];
        let moved_p = p.position - self.pursuer;
        let moved_e = obs.evader.position - self.evader;
        let dt = obs.dt;
        let (_, exact) = closest_approach(self.pursuer - self.evader, (moved_p - moved_e) / dt, dt);
        self.sampled = self.sampled.min(p.distance);
        self.exact = self.exact.min(exact).min(p.distance);
        self.pursuer = p.position;
        self.evader = obs.evader.position;
        (moved_p / dt, moved_e / dt)
    }

    /// The velocities of [`MissTracker::advance`] without the minima (for a reward
    /// that never reads them): the same bits, without the closest-approach solve.
    #[inline]
    fn velocities(&mut self, obs: &Observation, pursuer: usize) -> (Vector2<f64>, Vector2<f64>) {
        let p = &obs.pursuers[pursuer];
        let moved_p = p.position - self.pursuer;
        let moved_e = obs.evader.position - self.evader;
        let dt = obs.dt;
        self.pursuer = p.position;
        self.evader = obs.evader.position;
        (moved_p / dt, moved_e / dt)
    }

    fn miss(&self, measure: MissMeasure) -> f64 {
        match measure {
            MissMeasure::Sampled => self.sampled,
            MissMeasure::Exact => self.exact,
        }
    }
}

/// `-scale * miss` on the last step of the episode, 0 on every other step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerminalMiss {
    scale: f64,
    measure: MissMeasure,
    tracker: Option<MissTracker>,
}

impl TerminalMiss {
    /// A terminal-miss reward.
    pub fn new(scale: f64, measure: MissMeasure) -> Self {
        Self {
            scale,
            measure,
            tracker: None,
        }
    }
}

impl Reward<Observation> for TerminalMiss {
    fn start_episode(&mut self, obs: &Observation, pursuer: usize) {
        self.tracker = Some(MissTracker::start(obs, pursuer));
    }

    fn reward(&mut self, obs: &Observation, pursuer: usize, done: bool) -> f64 {
        let tracker = MissTracker::resume(&mut self.tracker, obs, pursuer);
        tracker.advance(obs, pursuer);
        if done {
            -self.scale * tracker.miss(self.measure)
        } else {
            0.0
        }
    }
}

/// Zero-effort-miss shaping, `r_t = scale (ZEM_{t-1} - ZEM_t)`.
///
/// ZEM is computed from observed positions only: the velocities are the
/// displacements over the last step divided by `dt` (not the believed speeds). The
/// first step of an episode has no previous ZEM and gets reward 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZemShaping {
    scale: f64,
    stop_at_pass: bool,
    tracker: Option<MissTracker>,
    previous_zem: Option<f64>,
    start_distance: f64,
    previous_distance: f64,
    passed: bool,
}

impl ZemShaping {
    /// The scale of the shaping and whether learning stops at the pass.
    pub(crate) fn shape(&self) -> (f64, bool) {
        (self.scale, self.stop_at_pass)
    }

    /// A ZEM-shaping reward over the whole episode.
    pub fn new(scale: f64) -> Self {
        Self {
            scale,
            stop_at_pass: false,
            tracker: None,
            previous_zem: None,
            start_distance: f64::INFINITY,
            previous_distance: f64::INFINITY,
            passed: false,
        }
    }

    /// Ends the learning episode at the pursuer's pass (see
    /// [`RewardParams::ZemShaping`]).
    #[must_use]
    pub fn with_stop_at_pass(mut self, stop: bool) -> Self {
        self.stop_at_pass = stop;
        self
    }
}

/// Closest approach, in the future, of two points moving at constant velocity.
pub fn zero_effort_miss(relative_position: Vector2<f64>, relative_velocity: Vector2<f64>) -> f64 {
    let speed2 = relative_velocity.norm_squared();
    if speed2 == 0.0 {
        return relative_position.norm();
    }
    let t = (-relative_position.dot(&relative_velocity) / speed2).max(0.0);
    (relative_position + relative_velocity * t).norm()
}

/// The zero-effort miss of `pursuer` from the observed positions and the velocities
/// `(pursuer, evader)` observed over the step.
fn observed_zem(obs: &Observation, pursuer: usize, (vp, ve): (Vector2<f64>, Vector2<f64>)) -> f64 {
    zero_effort_miss(
        obs.pursuers[pursuer].position - obs.evader.position,
        vp - ve,
    )
}

/// One step of potential-based shaping: `scale (Phi_{t-1} - Phi_t)`, or 0 on the
/// first step (no `previous` potential); `previous` becomes `potential`.
fn shaping_step(previous: &mut Option<f64>, scale: f64, potential: f64) -> f64 {
    let r = previous.map_or(0.0, |before| scale * (before - potential));
    *previous = Some(potential);
    r
}

impl Reward<Observation> for ZemShaping {
    fn start_episode(&mut self, obs: &Observation, pursuer: usize) {
        self.tracker = Some(MissTracker::start(obs, pursuer));
        self.previous_zem = None;
        self.start_distance = obs.pursuers[pursuer].distance;
        self.previous_distance = self.start_distance;
        self.passed = false;
    }

    fn reward(&mut self, obs: &Observation, pursuer: usize, _done: bool) -> f64 {
        let tracker = MissTracker::resume(&mut self.tracker, obs, pursuer);
        // Only the velocities: this reward never reads the minima.
        let (vp, ve) = tracker.velocities(obs, pursuer);
        let zem = observed_zem(obs, pursuer, (vp, ve));
        let r = shaping_step(&mut self.previous_zem, self.scale, zem);
        let distance = obs.pursuers[pursuer].distance;
        if self.stop_at_pass
            && distance > self.previous_distance
            && self.previous_distance < 0.5 * self.start_distance
        {
            self.passed = true;
        }
        self.previous_distance = distance;
        r
    }

    fn learning_over(&self) -> bool {
        self.passed
    }
}

/// Miss-potential shaping, `r_t = scale (Phi_{t-1} - Phi_t)` with
/// `Phi_t = min(m_t, ZEM_t)` and `Phi_T = m_T` on the last step (see
/// [`RewardParams::MissPotential`]).
///
/// `m_t` is the sampled or the exact closest approach so far; ZEM is computed from
/// observed positions, as in [`ZemShaping`]. The first step of an episode has no
/// previous potential and gets reward 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissPotential {
    scale: f64,
    measure: MissMeasure,
    tracker: Option<MissTracker>,
    previous: Option<f64>,
}

impl MissPotential {
    /// A miss-potential reward.
    pub fn new(scale: f64, measure: MissMeasure) -> Self {
        Self {
            scale,
            measure,
            tracker: None,
            previous: None,
        }
    }
}

impl Reward<Observation> for MissPotential {
    fn start_episode(&mut self, obs: &Observation, pursuer: usize) {
        self.tracker = Some(MissTracker::start(obs, pursuer));
        self.previous = None;
    }

    fn reward(&mut self, obs: &Observation, pursuer: usize, done: bool) -> f64 {
        let tracker = MissTracker::resume(&mut self.tracker, obs, pursuer);
        let (vp, ve) = tracker.advance(obs, pursuer);
        let so_far = tracker.miss(self.measure);
        let potential = if done {
            so_far
        } else {
            so_far.min(observed_zem(obs, pursuer, (vp, ve)))
        };
        shaping_step(&mut self.previous, self.scale, potential)
    }
}

/// Runtime choice among the built-in rewards (what [`RewardParams::check`] builds).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum AnyReward {
    /// Eq. (25).
    Paper(PaperReward),
    /// Terminal miss.
    TerminalMiss(TerminalMiss),
    /// ZEM shaping.
    Zem(ZemShaping),
    /// Miss-potential shaping.
    MissPotential(MissPotential),
}

impl Reward<Observation> for AnyReward {
    fn start_episode(&mut self, obs: &Observation, pursuer: usize) {
        match self {
            AnyReward::Paper(r) => r.start_episode(obs, pursuer),
            AnyReward::TerminalMiss(r) => r.start_episode(obs, pursuer),
            AnyReward::Zem(r) => r.start_episode(obs, pursuer),
            AnyReward::MissPotential(r) => r.start_episode(obs, pursuer),
        }
    }

    #[inline]
    fn reward(&mut self, obs: &Observation, pursuer: usize, done: bool) -> f64 {
        match self {
            AnyReward::Paper(r) => r.reward(obs, pursuer, done),
            AnyReward::TerminalMiss(r) => r.reward(obs, pursuer, done),
            AnyReward::Zem(r) => r.reward(obs, pursuer, done),
            AnyReward::MissPotential(r) => r.reward(obs, pursuer, done),
        }
    }

    fn learning_over(&self) -> bool {
        match self {
            AnyReward::Paper(r) => r.learning_over(),
            AnyReward::TerminalMiss(r) => r.learning_over(),
            AnyReward::Zem(r) => r.learning_over(),
            AnyReward::MissPotential(r) => r.learning_over(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn obs(p: (f64, f64), e: (f64, f64), dt: f64) -> Observation {
        crate::test_observation::one_pursuer(p, 0.0, e, 0.0, dt)
    }

    proptest! {
        /// The shortcut ZEM shaping uses gives the velocities of the full tracker,
        /// bit for bit, step after step.
        #[test]
        fn velocities_are_those_of_advance(
            points in prop::collection::vec(((-1e4..1e4f64, -1e4..1e4f64), (-1e4..1e4f64, -1e4..1e4f64)), 2..8),
            dt in 0.01..5.0f64,
        ) {
            let first = obs(points[0].0, points[0].1, dt);
            let (mut full, mut short) = (MissTracker::start(&first, 0), MissTracker::start(&first, 0));
            for &(p, e) in &points[1..] {
                let o = obs(p, e, dt);
                let (a, b) = (full.advance(&o, 0), short.velocities(&o, 0));
                prop_assert_eq!(
                    [a.0.x, a.0.y, a.1.x, a.1.y].map(f64::to_bits),
                    [b.0.x, b.0.y, b.1.x, b.1.y].map(f64::to_bits)
                );
            }
        }
    }
}
