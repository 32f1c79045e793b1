//! Scenarios that more than one experiment runs.

use skfacl_pursuit_game::{BehaviourSpec, HeadingChange, Scenario};

/// Case 3 under the scripted reading: Case 2 with an evader that turns twice, to
/// 0.9 rad at 35 s and to -0.2 rad at 60 s (from its course of 0.25 rad).
pub fn two_turns() -> Scenario {
    Scenario::case2().with_evader_behaviour(BehaviourSpec::Scripted {
        changes: vec![
            HeadingChange {
                time: 35.0,
                heading: 0.9,
            },
            HeadingChange {
                time: 60.0,
                heading: -0.2,
            },
        ],
    })
}
