//! The observation vectors: their fields ([`OBSERVATION_FIELDS`],
//! [`evader_observation_fields`]), their bounds for a scenario, and the evader's
//! vector filled from the game's observation.

use crate::error::Error;
use skfacl_pursuit_game::{Observation, Scenario, wrap_angle};
use std::f64::consts::PI;

/// The fields of one pursuer's observation vector, in order.
///
/// Angles are radians, counter-clockwise from +x, in `[-pi, pi]`; lengths, speeds
/// and times in the scenario's units. The believed speeds are the pursuer's
/// knowledge (they differ from the true speed under a speed error, which the
/// pursuer does not observe); `guide_heading` is the configured guide law's heading
/// for this pursuer at this state; `dt` is the time step (constant).
pub const OBSERVATION_FIELDS: [&str; 12] = [
    "x",
    "y",
    "heading",
    "evader_x",
    "evader_y",
    "evader_heading",
    "distance",
    "believed_speed",
    "believed_evader_speed",
    "guide_heading",
    "time",
    "dt",
];

/// Length of one pursuer's observation vector.
pub const OBS_DIM: usize = OBSERVATION_FIELDS.len();

/// The fields of a controlled evader's observation vector for `pursuers` pursuers,
/// in order: its own state (`x`, `y`, `heading`, `speed`: its true speed), its goal
/// (`goal_x`, `goal_y`, `goal_radius`, `goal_distance` from the evader to the goal's
/// centre), `guide_heading` (its goal-seeking guide: the line of sight to the goal),
/// then for every pursuer `i` `pursuer_{i}_x`, `pursuer_{i}_y`, `pursuer_{i}_heading`,
/// `pursuer_{i}_speed` (true speed) and `pursuer_{i}_distance`, and last `time` and
/// `dt`. Units as in [`OBSERVATION_FIELDS`].
pub fn evader_observation_fields(pursuers: usize) -> Vec<String> {
    let own = [
        "x",
        "y",
        "heading",
        "speed",
        "goal_x",
        "goal_y",
        "goal_radius",
        "goal_distance",
        "guide_heading",
    ];
    let mut fields: Vec<String> = own.iter().map(|f| (*f).to_owned()).collect();
    for i in 0..pursuers {
        for f in PURSUER_FIELDS {
            fields.push(format!("pursuer_{i}_{f}"));
        }
    }
    fields.extend(["time".to_owned(), "dt".to_owned()]);
    fields
}

/// Index of `goal_distance` in the evader's observation.
pub(crate) const EVADER_GOAL_DISTANCE: usize = 7;

/// The values of each pursuer in the evader's observation.
pub(crate) const PURSUER_FIELDS: [&str; 5] = ["x", "y", "heading", "speed", "distance"];

/// Length of a controlled evader's observation vector for `pursuers` pursuers.
pub fn evader_obs_dim(pursuers: usize) -> usize {
    11 + PURSUER_FIELDS.len() * pursuers
}

/// Lower and upper bounds of one pursuer's observation vector for a scenario: every
/// value an episode can produce lies within them (positions move at most
/// `speed * horizon` from the start).
pub fn observation_bounds(scenario: &Scenario) -> Result<([f64; OBS_DIM], [f64; OBS_DIM]), Error> {
    let speeds = scenario.pursuer_speeds()?;
    let max_speed = speeds
        .iter()
        .flat_map(|s| [s.true_speed, s.believed_speed, s.believed_evader_speed])
        .chain([scenario.evader.speed])
        .fold(0.0, f64::max);
    let noise = scenario.start_noise.map_or(0.0, |n| n.position);
    let start = scenario
        .pursuers
        .iter()
        .map(|p| p.position)
        .chain([scenario.evader.position])
        .flat_map(|p| [p.x.abs(), p.y.abs()])
        .fold(0.0, f64::max);
    // A margin of 1 % against rounding over many steps.
    let reach = (start + noise + max_speed * scenario.horizon) * 1.01 + 1.0;
    let far = 2.0 * core::f64::consts::SQRT_2 * reach;
    let speed = max_speed * 1.01 + 1.0;
    let time = scenario.horizon + scenario.dt;
    let low = [
        -reach, -reach, -PI, -reach, -reach, -PI, 0.0, 0.0, 0.0, -PI, 0.0, 0.0,
    ];
    let high = [
        reach,
        reach,
        PI,
        reach,
        reach,
        PI,
        far,
        speed,
        speed,
        PI,
        time,
        scenario.dt,
    ];
    Ok((low, high))
}

/// Lower and upper bounds of a controlled evader's observation vector
/// ([`evader_observation_fields`]) for a scenario with a goal, as
/// [`observation_bounds`] for a pursuer's.
///
/// # Errors
/// [`Error::Option`] naming `evader` for a scenario without a goal.
pub fn evader_observation_bounds(scenario: &Scenario) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let goal = scenario
        .goal
        .ok_or_else(|| Error::option("evader", "the scenario gives the evader no goal"))?;
    let (low, high) = observation_bounds(scenario)?;
    let g = goal.position;
    // Every position lies within `high[0]` of the origin; the goal's distance from
    // any of them is bounded through the goal's own coordinates.
    let reach = high[0];
    let far = core::f64::consts::SQRT_2 * (reach + g.x.abs().max(g.y.abs())) * 1.01 + 1.0;
    let (speed, time, dt) = (high[7], high[10], high[11]);
    // The goal's values are constants; their bounds are intervals around them (a
    // box with a zero-width side puzzles some checkers).
    let at = reach.max((g.x.abs().max(g.y.abs()) + 1.0) * 1.01);
    let mut lo = vec![-reach, -reach, -PI, 0.0, -at, -at, 0.0, 0.0, -PI];
    let mut hi = vec![reach, reach, PI, speed, at, at, goal.radius, far, PI];
    for _ in &scenario.pursuers {
        lo.extend([-reach, -reach, -PI, 0.0, 0.0]);
        hi.extend([reach, reach, PI, speed, high[6]]);
    }
    lo.extend([low[10], low[11]]);
    hi.extend([time, dt]);
    Ok((lo, hi))
}

/// The evader's observation vector ([`evader_observation_fields`]) of `obs`.
pub(crate) fn observe_evader(obs: &Observation, guide_heading: f64, row: &mut [f64]) {
    let e = &obs.evader;
    let (goal, radius) = obs
        .goal
        .map_or((e.position, 0.0), |g| (g.position, g.radius));
    row[..9].copy_from_slice(&[
        e.position.x,
        e.position.y,
        e.heading,
        e.speed,
        goal.x,
        goal.y,
        radius,
        (goal - e.position).norm(),
        wrap_angle(guide_heading),
    ]);
    for (p, out) in obs
        .pursuers
        .iter()
        .zip(row[9..].chunks_exact_mut(PURSUER_FIELDS.len()))
    {
        out.copy_from_slice(&[
            p.position.x,
            p.position.y,
            p.heading,
            p.true_speed,
            p.distance,
        ]);
    }
    let k = row.len() - 2;
    row[k] = obs.time;
    row[k + 1] = obs.dt;
}
