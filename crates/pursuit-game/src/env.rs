//! The `Environment` trait: a narrow, Gymnasium / PettingZoo-parallel style API.

/// A multi-agent environment stepped with one action per controlled agent.
///
/// The conventions are Gymnasium's, with PettingZoo's parallel API for several
/// agents: [`reset`](Environment::reset) starts an episode from a seed and returns
/// the first observation; [`step`](Environment::step) takes all actions at once,
/// advances one time step and returns the next observation with the `terminated`
/// and `truncated` flags. Observations are borrowed, so an implementation can
/// reuse one buffer for the whole episode.
///
/// Contract (checked by [`check_env`](crate::check_env)):
/// - `reset(seed)` is deterministic: the same seed gives the same observation and,
///   with the same actions, the same episode;
/// - `step` with `actions.len() != num_actions()` is an error and changes nothing;
/// - `step` after an episode ended (`terminated || truncated`) is an error until the
///   next `reset`;
/// - observations and distances are finite.
pub trait Environment {
    /// What the agents see after each reset and step.
    type Observation;
    /// Why a reset or step failed.
    type Error: std::error::Error + Send + Sync + 'static;

    /// Number of actions `step` expects (one commanded heading per pursuer here).
    fn num_actions(&self) -> usize;

    /// Starts a new episode; the seed drives every random choice of the episode.
    fn reset(&mut self, seed: u64) -> Result<&Self::Observation, Self::Error>;

    /// Applies one action per agent and advances one time step.
    fn step(&mut self, actions: &[f64]) -> Result<Step<'_, Self::Observation>, Self::Error>;
}

/// The result of one [`Environment::step`].
#[derive(Debug)]
pub struct Step<'a, O> {
    /// The observation after the step.
    pub observation: &'a O,
    /// The episode reached a terminal state (here: a capture).
    pub terminated: bool,
    /// The episode was cut by the time limit (here: the horizon) without
    /// terminating. At most one of `terminated` and `truncated` is set by
    /// [`PursuitGame`](crate::PursuitGame): a capture on the last step is a
    /// termination.
    pub truncated: bool,
    /// Per agent distance to the target after the step (here: pursuer `i` to the
    /// evader).
    pub distances: &'a [f64],
}

impl<O> Step<'_, O> {
    /// `terminated || truncated`: the episode has ended.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}
