//! Case 2 of the paper in a few lines: knowledge control against SK-FACL and pure
//! FACL after training, with the paper's configuration.
//!
//! `cargo run --release -p sk-facl --example case2 -- [EPISODES] [SEED]`

use sk_facl::{FaclBase, LearningConfig, Method, Mode, TrainConfig, apollonius, evaluate, train};
use skfacl_pursuit_game::{PursuitGame, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let episodes: usize = args.next().map_or(Ok(5000), |a| a.parse())?;
    let seed: u64 = args.next().map_or(Ok(1), |a| a.parse())?;
    let mut game = PursuitGame::new(Scenario::case2())?;
    let config = LearningConfig::paper();
    for method in [
        Method::KnowledgeControl,
        Method::SkFacl,
        Method::Facl(FaclBase::LineOfSight),
        Method::Facl(FaclBase::Absolute),
    ] {
        let mut agent = config.build(method, apollonius(), 2, seed)?;
        if method.learns() {
            let train_config = TrainConfig {
                episodes,
                ..TrainConfig::default()
            };
            train(&mut agent, &mut game, &train_config, |_| {})?;
        }
        let m = evaluate(&mut agent, &mut game, 0, Mode::Greedy)?;
        let row: Vec<String> = m
            .pursuers
            .iter()
            .enumerate()
            .map(|(i, p)| {
                format!(
                    "P{i}: min {:8.1} (exact {:8.1}) at t = {:5.1}",
                    p.min_distance, p.min_distance_exact, p.time_of_min
                )
            })
            .collect();
        println!("{:9} {}", method.name(), row.join("   "));
    }
    Ok(())
}
