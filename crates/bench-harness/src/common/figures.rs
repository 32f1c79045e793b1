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
