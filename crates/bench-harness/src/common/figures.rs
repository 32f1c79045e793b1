//! The tracks of a trajectory figure, shared by the experiments that draw one.

use crate::plot::AgentTrack;
use skfacl_pursuit_game::Trajectory;

/// The evader's track (`E0`, with `evader_events`) and every pursuer's (`P0`, ...)
/// of `t`, for [`trajectory_stages`](crate::plot::trajectory_stages).
pub(crate) fn tracks(t: &Trajectory, evader_events: &[(usize, String)]) -> Vec<AgentTrack> {
    let mut out = Vec::new();
    let mut evader = AgentTrack::new(
        "E0",
        t.evader
            .iter()
            .map(|p| (p.position.x, p.position.y))
            .collect(),
        true,
    );
    evader.events = evader_events.to_vec();
    out.push(evader);
    for (i, poses) in t.pursuers.iter().enumerate() {
        out.push(AgentTrack::new(
            format!("P{i}"),
            poses.iter().map(|p| (p.position.x, p.position.y)).collect(),
            false,
        ));
    }
    out
}

/// The evader's turns as events of its track: `(step, "turn k")`.
pub(crate) fn turn_events(t: &Trajectory) -> Vec<(usize, String)> {
    t.evader_turn_times()
        .iter()
        .filter(|&&time| time > 0.0)
        .enumerate()
        .filter_map(|(k, &time)| {
            t.times
                .iter()
                .position(|&s| s >= time)
                .map(|step| (step, format!("turn {}", k + 1)))
        })
        .collect()
}

/// The length unit of positions and distances on the figures' axes: the paper
/// gives none (speeds of "45/s"), so the axes say so.
pub(crate) const LENGTH_UNIT: &str = "length units";
