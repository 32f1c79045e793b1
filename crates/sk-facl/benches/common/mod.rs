//! What the batch benches share: the team they train.

use sk_facl::{Agent, LearningConfig, Method, apollonius};
use skfacl_pursuit_game::{PursuitGame, Scenario};

/// Case 2 and the default configuration's SK-FACL team, seeded with `seed`.
pub fn team(seed: u64) -> (Agent, PursuitGame) {
    let game = PursuitGame::new(Scenario::case2()).expect("valid scenario");
    let agent = LearningConfig::project_default()
        .build(Method::SkFacl, apollonius(), 2, seed)
        .expect("valid config");
    (agent, game)
}
