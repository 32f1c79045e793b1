//! Observations built by hand, shared by the unit tests of `src/reward.rs` and
//! the integration tests (one copy, included by path in both).

use skfacl_pursuit_game::{AgentState, Observation, Point2, PursuerObservation};

/// An observation of step 0 with one pursuer at `p` (heading `hp`, speed 45, the
/// evader's believed speed 50) and the evader at `e` (heading `he`, speed 50), with
/// time step `dt`.
pub fn one_pursuer(p: (f64, f64), hp: f64, e: (f64, f64), he: f64, dt: f64) -> Observation {
    let (pp, ee) = (Point2::new(p.0, p.1), Point2::new(e.0, e.1));
    Observation {
        step: 0,
        time: 0.0,
        dt,
        evader: AgentState {
            position: ee,
            heading: he,
            speed: 50.0,
        },
        pursuers: vec![PursuerObservation {
            position: pp,
            heading: hp,
            true_speed: 45.0,
            believed_speed: 45.0,
            believed_evader_speed: 50.0,
            distance: (pp - ee).norm(),
        }],
        goal: None,
        evader_controlled: false,
        goal_reached: false,
    }
}
