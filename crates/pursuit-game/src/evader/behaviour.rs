//! The [`EvaderBehaviour`] trait and the two behaviours that need no parameters:
//! the straight line of Cases 1 and 2 and the duel's goal-seeking evader.

use rand::RngCore;

use crate::observation::Observation;

/// How the evader picks its heading for each step.
///
/// [`heading`](EvaderBehaviour::heading) is asked once per step with the observation
/// at step `k` (the state *before* anyone moves, eq. 1's simultaneous update) and
/// returns the heading the evader flies during `[t_k, t_k + dt]`. Returning
/// `observation.evader.heading` keeps the current heading. A non-finite heading makes
/// [`step`](crate::Environment::step) fail with
/// [`Error::NonFiniteEvaderHeading`](crate::Error::NonFiniteEvaderHeading).
///
/// The trait is object safe (a game holds a `Box<dyn EvaderBehaviour>`) and requires
/// `Send + Sync` so games can run in parallel. Any
/// `FnMut(&Observation) -> f64 + Send + Sync` closure is a behaviour:
///
/// ```
/// use skfacl_pursuit_game::{Observation, PursuitGame, Scenario};
///
/// // An evader that always flees along +y.
/// let flee_north = |_: &Observation| std::f64::consts::FRAC_PI_2;
/// let game = PursuitGame::with_evader_behaviour(Scenario::case1(), Box::new(flee_north))?;
/// # let _ = game;
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
pub trait EvaderBehaviour: Send + Sync {
    /// Called by every reset with the initial observation. `rng` is a generator
    /// derived from the reset seed (stream 1 of `ChaCha8Rng::seed_from_u64(seed)`,
    /// independent of the start-noise draws) for stochastic behaviours; the
    /// built-in behaviours ignore it. Default: nothing.
    fn reset(&mut self, initial: &Observation, rng: &mut dyn RngCore) {
        let _ = (initial, rng);
    }

    /// The evader's heading (rad) for the step that starts at `observation`.
    fn heading(&mut self, observation: &Observation) -> f64;
}

impl<F> EvaderBehaviour for F
where
    F: FnMut(&Observation) -> f64 + Send + Sync,
{
    fn heading(&mut self, observation: &Observation) -> f64 {
        self(observation)
    }
}

/// Cases 1 and 2: the evader keeps its start heading.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StraightLine;

impl EvaderBehaviour for StraightLine {
    fn heading(&mut self, observation: &Observation) -> f64 {
        observation.evader.heading
    }
}

/// The duel's scripted evader: every step it heads straight for the centre of the
/// observation's [`Goal`](crate::Goal) (the line of sight to it), whatever the
/// pursuers do. Without a goal, or on the goal's centre, it keeps its heading.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GoalSeeking;

impl EvaderBehaviour for GoalSeeking {
    fn heading(&mut self, observation: &Observation) -> f64 {
        match &observation.goal {
            Some(goal) if goal.position != observation.evader.position => {
                let to_goal = goal.position - observation.evader.position;
                skfacl_lanes::atan2(to_goal.y, to_goal.x)
            }
            _ => observation.evader.heading,
        }
    }
}
