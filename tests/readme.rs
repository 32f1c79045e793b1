//! The README's composition example, compiled and run.

use sk_facl::{LearningConfig, Mode, SkFacl, TrainConfig, evaluate, train};
use skfacl_apollonius::{Apollonius, Engagement, Error, GuideLaw, PurePursuit};
use skfacl_facl::Facl;
use skfacl_pursuit_game::{PursuitGame, Scenario};

#[test]
fn readme_hybrid_guide_law_composes_and_trains() -> Result<(), Box<dyn std::error::Error>> {
    let hybrid = |e: &Engagement| -> Result<f64, Error> {
        if e.can_intercept()? {
            Apollonius::default().heading(e)
        } else {
            PurePursuit.heading(e)
        }
    };
    let config = LearningConfig::project_default();
    let params = config.facl.check()?;
    let learners = (0..2)
        .map(|_| Facl::new(Facl::paper_grid(), params))
        .collect();
    let mut agent = SkFacl::try_new(
        hybrid,
        learners,
        config.features.check()?,
        config.reward.check()?,
        7,
    )?;
    let mut game = PursuitGame::new(Scenario::case2())?;
    let before = evaluate(&mut agent, &mut game, 0, Mode::Greedy)?;
    let config = TrainConfig {
        episodes: 300,
        ..Default::default()
    };
    train(&mut agent, &mut game, &config, |_| {})?;
    let after = evaluate(&mut agent, &mut game, 0, Mode::Greedy)?;
    assert_eq!(after.pursuers.len(), 2);
    // Learning moved the policy: the greedy episode is not the untrained one.
    assert_ne!(before, after);
    Ok(())
}

#[test]
fn readme_commands_write_under_results() {
    let readme = include_str!("../README.md");
    let mut in_sh = false;
    for line in readme.lines() {
        if line.starts_with("```") {
            in_sh = line == "```sh";
            continue;
        }
        if !in_sh {
            continue;
        }
        let command = line.split('#').next().unwrap_or("");
        let words: Vec<&str> = command.split_whitespace().collect();
        for pair in words.windows(2) {
            if ["--save", "--curve", "--trajectory", "--out", ">"].contains(&pair[0]) {
                assert!(
                    pair[1].starts_with("results/"),
                    "README writes outside results/: {line}"
                );
            }
        }
    }
}
