//! What the agents see: the [`Observation`] a game returns after every reset and
//! step, with each pursuer's truth and knowledge. A leaf of the crate: evader
//! behaviours and the game both read it.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::rules::Goal;

/// Position, heading and (true) speed of an agent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AgentState {
    /// Position.
    pub position: Point2<f64>,
    /// Heading (rad, in `(-pi, pi]`): the one flown over the last step, or the start
    /// heading right after a reset.
    pub heading: f64,
    /// Constant true speed.
    pub speed: f64,
}

/// What one pursuer knows: its own state, its true and believed speeds, its belief
/// about the evader's speed, and its distance to the evader.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PursuerObservation {
    /// Position.
    pub position: Point2<f64>,
    /// Heading (rad, in `(-pi, pi]`), as for [`AgentState::heading`].
    pub heading: f64,
    /// The speed the simulation really moves it at (truth; not for the guide law
    /// when modelling error, but handy for analysis).
    pub true_speed: f64,
    /// The speed it believes it has (knowledge: `\hat V_p` of section 4.2).
    pub believed_speed: f64,
    /// The speed it believes the evader has (knowledge: `\hat V_e`).
    pub believed_evader_speed: f64,
    /// True distance to the evader.
    pub distance: f64,
}

/// The observation after a reset or a step: the full state of the game plus each
/// pursuer's knowledge. The paper's pursuers see the evader's position at every step
/// (section 2.1, assumption 1), so there is one shared observation.
///
/// A game keeps one `Observation` and updates it in place; nothing is allocated
/// per step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    /// Step index `k` (0 after a reset).
    pub step: usize,
    /// Time `t_k = k dt` (s).
    pub time: f64,
    /// Time step (s).
    pub dt: f64,
    /// The evader (true state).
    pub evader: AgentState,
    /// One entry per pursuer, in scenario order.
    pub pursuers: Vec<PursuerObservation>,
    /// The evader's goal, if the scenario gives it one (constant over the game).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<Goal>,
    /// Whether the evader is an agent: its heading is then the last action of every
    /// step, after the pursuers' ([`BehaviourSpec::Controlled`](crate::BehaviourSpec::Controlled)).
    #[serde(default)]
    pub evader_controlled: bool,
    /// Set on the observation of the step at which the evader reached its goal
    /// uncaptured (which ends the episode); false otherwise.
    #[serde(default)]
    pub goal_reached: bool,
}

impl Observation {
    /// Number of pursuers.
    pub fn num_pursuers(&self) -> usize {
        self.pursuers.len()
    }

    /// Index and entry of the pursuer nearest to the evader (the first on ties).
    pub fn nearest_pursuer(&self) -> Option<(usize, &PursuerObservation)> {
        self.pursuers
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.distance.total_cmp(&b.1.distance))
    }
}

/// An observation at `time` (dt = 1) of an evader at `(x, y, heading)` with speed 50
/// and pursuers at the given points (speeds 45), for unit tests of behaviours.
#[cfg(test)]
pub(crate) fn test_observation(
    time: f64,
    evader: (f64, f64, f64),
    pursuers: &[(f64, f64)],
) -> Observation {
    let e = Point2::new(evader.0, evader.1);
    Observation {
        step: time as usize,
        time,
        dt: 1.0,
        evader: AgentState {
            position: e,
            heading: evader.2,
            speed: 50.0,
        },
        pursuers: pursuers
            .iter()
            .map(|&(x, y)| {
                let p = Point2::new(x, y);
                PursuerObservation {
                    position: p,
                    heading: 0.0,
                    true_speed: 45.0,
                    believed_speed: 45.0,
                    believed_evader_speed: 50.0,
                    distance: (p - e).norm(),
                }
            })
            .collect(),
        goal: None,
        evader_controlled: false,
        goal_reached: false,
    }
}
