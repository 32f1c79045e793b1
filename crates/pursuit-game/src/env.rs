//! The `Environment` trait: a narrow, Gymnasium / PettingZoo-parallel style API.

/// A multi-agent environment stepped with one action per controlled agent.
///
/// The conventions are Gymnasium's, with PettingZoo's parallel API for several
/// agents: [`reset`](Environment::reset) starts an episode from a seed and returns
/// the first observation; [`step`](Environment::step) takes one action per agent at
/// once (`actions[i]` is agent `i`'s), advances one time step and returns the next
/// observation with the `terminated` and `truncated` flags. Observations are
/// borrowed, so an implementation can reuse one buffer for the whole episode.
///
/// What an episode achieved so far is reported by [`metrics`](Environment::metrics)
/// (for [`PursuitGame`](crate::PursuitGame), the [`EpisodeMetrics`](crate::EpisodeMetrics)
/// of every pursuer); a learning curve records it through [`Misses`].
///
/// Contract (checked by [`check_env`](crate::check_env)):
/// - `reset(seed)` is deterministic: the same seed gives the same observation and,
///   with the same actions, the same episode;
/// - `step` with `actions.len() != num_actions()` is an error and changes nothing;
/// - `step` after an episode ended (`terminated || truncated`) is an error until the
///   next `reset`;
/// - observations are finite, and the metrics' misses finite and `>= 0`.
pub trait Environment {
    /// What the agents see after each reset and step.
    type Observation;
    /// What the current episode achieved so far (reset by `reset`).
    type Metrics;
    /// Why a reset or step failed.
    type Error: std::error::Error + Send + Sync + 'static;

    /// Number of actions `step` expects: one per controlled agent (for
    /// [`PursuitGame`](crate::PursuitGame), one commanded heading per pursuer, then
    /// the evader's when the scenario lets it be controlled).
    fn num_actions(&self) -> usize;

    /// Starts a new episode; the seed drives every random choice of the episode.
    fn reset(&mut self, seed: u64) -> Result<&Self::Observation, Self::Error>;

    /// Applies one action per agent and advances one time step.
    fn step(&mut self, actions: &[f64]) -> Result<Step<'_, Self::Observation>, Self::Error>;

    /// The current episode's metrics (after a reset: those of its first instant).
    fn metrics(&self) -> &Self::Metrics;

    /// Turns recording of the episode (for plots) on or off and returns the previous
    /// setting. A trainer switches it off while it trains. Default: the environment
    /// records nothing, and this returns `false`.
    fn set_recording(&mut self, on: bool) -> bool {
        let _ = on;
        false
    }
}

/// An environment that records the positions of its episodes (for plots and
/// trajectory files): what `sk_facl::evaluate_with_trajectory` asks of an
/// environment beside [`Environment`].
///
/// Recording is switched by [`Environment::set_recording`]; an episode run with it
/// on is then taken out with [`Recording::take_trajectory`].
pub trait Recording: Environment {
    /// What a recorded episode holds ([`Trajectory`](crate::Trajectory) for the
    /// pursuit game).
    type Trajectory: Default;

    /// Takes the recorded trajectory out (`None` if recording is off).
    fn take_trajectory(&mut self) -> Option<Self::Trajectory>;
}

impl Recording for crate::PursuitGame {
    type Trajectory = crate::Trajectory;

    /// [`PursuitGame::take_trajectory`](crate::PursuitGame::take_trajectory).
    fn take_trajectory(&mut self) -> Option<crate::Trajectory> {
        crate::PursuitGame::take_trajectory(self)
    }
}

/// The result of one [`Environment::step`].
#[derive(Debug)]
pub struct Step<'a, O: ?Sized> {
    /// The observation after the step.
    pub observation: &'a O,
    /// The episode reached a terminal state (here: a capture).
    pub terminated: bool,
    /// The episode was cut by the time limit (here: the horizon) without
    /// terminating. At most one of `terminated` and `truncated` is set by
    /// [`PursuitGame`](crate::PursuitGame): a capture on the last step is a
    /// termination.
    pub truncated: bool,
}

impl<O: ?Sized> Step<'_, O> {
    /// `terminated || truncated`: the episode has ended.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// Per-agent closest approach of the episode so far: what a learning curve records
/// (the minimum distances of the paper's Fig. 15) and what
/// [`check_env`](crate::check_env) checks to be finite and `>= 0`.
///
/// ```
/// use skfacl_pursuit_game::{Environment, Misses, PursuitGame, Scenario};
///
/// let mut game = PursuitGame::new(Scenario::case2())?;
/// game.reset(0)?;
/// let metrics = game.metrics();
/// assert_eq!(metrics.num_agents(), 2);
/// assert_eq!(metrics.miss(0), Some(game.distances()[0]));
/// assert_eq!(metrics.miss(2), None);
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
pub trait Misses {
    /// Number of agents that have a miss distance.
    fn num_agents(&self) -> usize;
    /// Agent `agent`'s smallest distance to its target, sampled at the step instants;
    /// `None` past [`Misses::num_agents`].
    fn miss(&self, agent: usize) -> Option<f64>;
    /// The exact closest approach between the step instants where the environment
    /// computes one; default: [`Misses::miss`].
    fn miss_exact(&self, agent: usize) -> Option<f64> {
        self.miss(agent)
    }
}

/// The zero-sum payoff of a two-sided game: what one side maximises and the other
/// minimises, as the episode's metrics report it.
///
/// For [`PursuitGame`](crate::PursuitGame) with a [`Goal`](crate::Goal) it is the
/// evader's miss from the nearest pursuer once it reached the goal uncaptured, else
/// 0; without a goal there is none.
///
/// ```
/// use skfacl_pursuit_game::{Environment, Payoff, PursuitGame, Scenario};
///
/// let mut game = PursuitGame::new(Scenario::duel())?;
/// game.reset(0)?;
/// assert_eq!(game.metrics().payoff(), Some(0.0)); // not at the goal yet
/// let plain = PursuitGame::new(Scenario::case2())?;
/// assert_eq!(plain.metrics().payoff(), None);
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
pub trait Payoff {
    /// The payoff of the episode so far, if the game has one.
    fn payoff(&self) -> Option<f64>;
}
