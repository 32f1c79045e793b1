//! Setup shared by the integration tests: scenarios, configurations and agents
//! that several test modules build the same way.

pub mod observation;

use sk_facl::{
    Agent, Entry, GuardParams, LearningConfig, Method, Mode, Team, TrainConfig, apollonius,
};
use skfacl_pursuit_game::{BehaviourSpec, Observation, PursuitGame, RandomEvaderParams, Scenario};

/// Case 2 with the random evader.
pub fn random_case2() -> Scenario {
    Scenario::case2().with_evader_behaviour(BehaviourSpec::Random(RandomEvaderParams::default()))
}

/// The game of case 2 (no start noise).
pub fn case2_game() -> PursuitGame {
    PursuitGame::new(Scenario::case2()).expect("valid")
}

/// `episodes` training episodes from resets of `env_seed`, no evaluations.
pub fn training(episodes: usize, env_seed: u64) -> TrainConfig {
    TrainConfig {
        episodes,
        env_seed,
        ..TrainConfig::default()
    }
}

/// A guard that validates every `every` episodes on `episodes` episodes, the rest
/// as [`GuardParams::default`].
pub fn guard_every(every: usize, episodes: usize) -> GuardParams {
    GuardParams {
        every,
        episodes,
        ..GuardParams::default()
    }
}

/// The agent of `method` for `pursuers` pursuers with `seed`, from the project's
/// default learning configuration and the Apollonius guide.
pub fn project_agent(method: Method, pursuers: usize, seed: u64) -> Agent {
    LearningConfig::project_default()
        .build(method, apollonius(), pursuers, seed)
        .expect("valid")
}

/// Two teams of the pursuit game in their modes, for `run_teams` and its kin.
pub fn two<'a>(
    (first, first_mode): (&'a mut dyn Team<Observation>, Mode),
    (second, second_mode): (&'a mut dyn Team<Observation>, Mode),
) -> [Entry<'a, Observation>; 2] {
    [
        Entry::new(first, first_mode),
        Entry::new(second, second_mode),
    ]
}
