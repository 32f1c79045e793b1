//! The two-sided game in a few lines: an SK-FACL evader learns against
//! knowledge-control pursuers, then SK-FACL pursuers learn against that frozen
//! evader, and a few rounds of self-play follow.
//!
//! `cargo run --release -p sk-facl --example duel -- [EPISODES] [SEED]`

use sk_facl::{
    Entry, EvaderLearningConfig, Guide, LearningConfig, Method, Mode, SelfPlayConfig, TrainConfig,
    apollonius, evaluate_teams, selfplay, train_teams,
};
use skfacl_pursuit_game::{BehaviourSpec, Payoff, PursuitGame, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let episodes: usize = args.next().map_or(Ok(5000), |a| a.parse())?;
    let seed: u64 = args.next().map_or(Ok(1), |a| a.parse())?;
    // The evader is agent 2, after the two pursuers: its heading is the last action.
    let mut game =
        PursuitGame::new(Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled))?;
    let pursuer_config = LearningConfig::project_default();
    let mut kc = pursuer_config.build(Method::KnowledgeControl, apollonius(), 2, 0)?;
    let mut evader = EvaderLearningConfig::evader_default()
        .build(Method::SkFacl, Guide::PurePursuit, 1, seed)?
        .with_first_agent(2);
    let config = TrainConfig {
        episodes,
        env_seed: seed,
        ..TrainConfig::default()
    };

    // The evader learns, the pursuers are frozen.
    let mut teams = [
        Entry {
            team: &mut kc,
            mode: Mode::Greedy,
        },
        Entry {
            team: &mut evader,
            mode: Mode::Train,
        },
    ];
    let before = evaluate_teams(&mut game, &mut teams, 0)?.payoff();
    train_teams(&mut game, &mut teams, &config, |_| {})?;
    let after = evaluate_teams(&mut game, &mut teams, 0)?.payoff();
    println!("KC pursuers: goal-seeking evader {before:?}, learned evader {after:?}");

    // SK-FACL pursuers learn against the frozen learned evader.
    let mut sk = pursuer_config.build(Method::SkFacl, apollonius(), 2, seed)?;
    let mut teams = [
        Entry {
            team: &mut sk,
            mode: Mode::Train,
        },
        Entry {
            team: &mut evader,
            mode: Mode::Greedy,
        },
    ];
    train_teams(&mut game, &mut teams, &config, |_| {})?;
    let retrained = evaluate_teams(&mut game, &mut teams, 0)?;
    println!(
        "SK-FACL pursuers retrained: payoff {:?}, evader {:?}",
        retrained.payoff(),
        retrained.evader
    );

    // Self-play from scratch: the sides learn in turns.
    let mut pursuers = pursuer_config.build(Method::SkFacl, apollonius(), 2, seed)?;
    let mut learner = EvaderLearningConfig::evader_default()
        .build(Method::SkFacl, Guide::PurePursuit, 1, seed)?
        .with_first_agent(2);
    let rounds = SelfPlayConfig {
        rounds: 4,
        episodes: episodes / 4,
        env_seed: seed,
        ..SelfPlayConfig::default()
    };
    let report = selfplay(&mut game, &mut pursuers, &mut learner, &rounds, |_| {})?;
    for r in &report.rounds {
        println!(
            "self-play round {} ({:?} learned): payoff {:.1}",
            r.round, r.side, r.payoff
        );
    }
    Ok(())
}
