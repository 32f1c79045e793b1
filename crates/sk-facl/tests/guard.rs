//! The guard: training is unchanged, and every pursuer ends no worse than knowledge
//! control on the validation episodes.

use crate::support::{guard_every, project_agent, random_case2, training};
use sk_facl::{
    AnyLearner, GuardParams, LearningConfig, Method, Mode, TrainConfig, apollonius, evaluate,
    train, train_guarded,
};
use skfacl_pursuit_game::{PursuitGame, Scenario};

/// Mean greedy (sampled, exact) miss per pursuer of `method` over the guard's
/// validation episodes, measured here independently of the guard.
fn mean_misses(
    agent: &mut sk_facl::Agent,
    scenario: &Scenario,
    guard: &GuardParams,
) -> Vec<(f64, f64)> {
    let mut game = PursuitGame::new(scenario.clone()).expect("valid");
    let mut sums = vec![(0.0, 0.0); agent.num_agents()];
    for j in 0..guard.episodes {
        let m = evaluate(agent, &mut game, guard.seed + j as u64, Mode::Greedy).expect("episode");
        for (sum, p) in sums.iter_mut().zip(&m.pursuers) {
            sum.0 += p.min_distance;
            sum.1 += p.min_distance_exact;
        }
    }
    let k = guard.episodes as f64;
    sums.into_iter().map(|(s, x)| (s / k, x / k)).collect()
}

fn actor(agent: &sk_facl::Agent, i: usize) -> Vec<f64> {
    agent
        .learner(i)
        .and_then(AnyLearner::as_facl)
        .expect("a FACL learner")
        .actor()
        .to_vec()
}

fn kc_misses(scenario: &Scenario, guard: &GuardParams) -> Vec<(f64, f64)> {
    let mut kc = LearningConfig::paper()
        .build(Method::KnowledgeControl, apollonius(), 2, 0)
        .expect("valid");
    mean_misses(&mut kc, scenario, guard)
}

#[test]
fn the_guard_leaves_training_alone_and_deploys_no_worse_than_the_guide() {
    let scenario = random_case2();
    let config = TrainConfig {
        episodes: 500,
        env_seed: 4,
        eval_every: Some(250),
        eval_seed: 0,
    };
    let guard = guard_every(100, 4);
    let mut game = PursuitGame::new(scenario.clone()).expect("valid");
    let mut plain = project_agent(Method::SkFacl, 2, 4);
    let plain_report = train(&mut plain, &mut game, &config, |_| {}).expect("training");
    let mut guarded = project_agent(Method::SkFacl, 2, 4);
    let (report, decision) =
        train_guarded(&mut guarded, &mut game, &config, &guard, |_| {}).expect("training");

    // Training is that of `train`, bit for bit.
    assert_eq!(report, plain_report);
    for i in 0..2 {
        let trained = decision.trained[i]
            .as_facl()
            .expect("FACL")
            .actor()
            .to_vec();
        assert_eq!(trained, actor(&plain, i));
    }
    // The reference is knowledge control, and what is deployed is no worse.
    let kc = kc_misses(&scenario, &guard);
    assert_eq!(decision.reference, kc);
    let deployed = mean_misses(&mut guarded, &scenario, &guard);
    assert_eq!(deployed, decision.deployed);
    for i in 0..2 {
        assert!(
            deployed[i].0 <= kc[i].0 && deployed[i].1 <= kc[i].1,
            "pursuer {i}: {:?} against {:?}",
            deployed[i],
            kc[i]
        );
        let from = decision.deployed_from[i];
        let expected = if from == 500 {
            actor(&plain, i)
        } else if from == 0 {
            vec![0.0; 27]
        } else {
            continue;
        };
        assert_eq!(actor(&guarded, i), expected, "pursuer {i} from {from}");
    }
    // Reference, 5 checks, and at most three more combinations of two pursuers.
    assert_eq!(decision.checks.len(), 5);
    let planned = guard.planned_episodes(500);
    let extra = decision.validation_episodes - planned;
    assert!(extra <= 3 * 4 && extra.is_multiple_of(4), "{extra}");
    assert!(decision.validation_episodes as u128 <= guard.max_validation_episodes(500, 2));
}

#[test]
fn a_policy_worse_than_the_guide_is_not_deployed() {
    // The paper's configuration drifts away from the guide within a few hundred
    // episodes of Case 2 (docs/learning.md, section 1).
    let scenario = Scenario::case2();
    let config = training(300, 0);
    let guard = guard_every(100, 1);
    let mut game = PursuitGame::new(scenario.clone()).expect("valid");
    let mut agent = LearningConfig::paper()
        .build(Method::SkFacl, apollonius(), 2, 1)
        .expect("valid");
    let (_, decision) =
        train_guarded(&mut agent, &mut game, &config, &guard, |_| {}).expect("training");
    let rejected = decision
        .checks
        .iter()
        .flat_map(|c| &c.accepted)
        .filter(|&&a| !a)
        .count();
    assert!(rejected > 0, "{:?}", decision.checks);
    let kc = kc_misses(&scenario, &guard);
    let deployed = mean_misses(&mut agent, &scenario, &guard);
    for i in 0..2 {
        assert!(
            deployed[i].0 <= kc[i].0 && deployed[i].1 <= kc[i].1,
            "{deployed:?} {kc:?}"
        );
    }
}
