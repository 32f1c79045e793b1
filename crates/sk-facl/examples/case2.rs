//! Case 2 of the paper in a few lines: knowledge control against SK-FACL and pure
//! FACL after training, in the paper's configuration or the project's default.
//!
//! `cargo run --release -p sk-facl --example case2 -- [EPISODES] [SEED] [paper|default]`
//!
//! The paper's configuration (its hyperparameters and the eq. (25) reward, the
//! default here because it is the paper's) learns away from the guide: after
//! training, SK-FACL misses by far more than knowledge control. `default` runs the
//! project's configuration, which learns to beat it (see `docs/learning.md`).

use sk_facl::{FaclBase, LearningConfig, Method, Mode, TrainConfig, apollonius, evaluate, train};
use skfacl_pursuit_game::{PursuitGame, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let episodes: usize = args.next().map_or(Ok(5000), |a| a.parse())?;
    let seed: u64 = args.next().map_or(Ok(1), |a| a.parse())?;
    let (config, label) = match args.next().as_deref() {
        None | Some("paper") => (
            LearningConfig::paper(),
            "the paper's configuration (its hyperparameters, eq. (25) reward)",
        ),
        Some("default") => (
            LearningConfig::project_default(),
            "the project's default configuration (docs/learning.md)",
        ),
        Some(other) => {
            return Err(format!("unknown configuration `{other}`: use paper or default").into());
        }
    };
    let scenario = Scenario::case2().check()?;
    println!(
        "Case 2 (Delta v = 30 % of v_p, read as an actuation error), {} steps of {} s;",
        scenario.num_steps(),
        scenario.dt
    );
    println!("learners trained for {episodes} episodes (seed {seed}) with {label}.");
    println!("Minimum distance to the evader in one greedy episode (sampled, exact):\n");
    println!(
        "{:<10} {:>18} {:>18}",
        "method", "P0 (sampled/exact)", "P1 (sampled/exact)"
    );
    let mut game = PursuitGame::new(scenario)?;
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
        let cells: Vec<String> = m
            .pursuers
            .iter()
            .map(|p| format!("{:>8.1} / {:>7.1}", p.min_distance, p.min_distance_exact))
            .collect();
        println!("{:<10} {}", method.name(), cells.join(" "));
    }
    Ok(())
}
