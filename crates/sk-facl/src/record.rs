//! An evaluation episode recorded with what each pursuer decided at every step:
//! the guide's heading, the correction added to it and the reward of the step.

use skfacl_apollonius::GuideLaw;
use skfacl_facl::Learner;
use skfacl_pursuit_game::Recording;

use crate::agent::{Mode, SkFacl};
use crate::error::Error;
use crate::features::FeatureMap;
use crate::guide::Engagements;
use crate::reward::Reward;
use crate::train::EvalEnvironment;

/// Per pursuer and step of a recorded episode: entry `[i][j]` belongs to pursuer
/// `i` over step `j` (from step instant `j` to `j + 1`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepRecord {
    /// The guide's heading (rad): what knowledge control alone would fly.
    pub guide_heading: Vec<Vec<f64>>,
    /// The correction added to it (rad): the greedy or explored action.
    pub correction: Vec<Vec<f64>>,
    /// The reward of the step, from a copy of the pursuer's reward function (its
    /// memory of the last training episode included): shown, never learned from.
    pub reward: Vec<Vec<f64>>,
}

/// As [`evaluate_with_trajectory`](crate::evaluate_with_trajectory), also returning
/// what each pursuer decided at every step ([`StepRecord`]). The episode is the
/// same, bit for bit: the rewards are computed on copies of the agents' reward
/// functions and nothing is learned.
///
/// # Errors
/// As [`SkFacl::run_episode`].
pub fn evaluate_with_steps<E: Recording + EvalEnvironment, G: GuideLaw, L: Learner, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    env: &mut E,
    env_seed: u64,
    mode: Mode,
) -> Result<(E::Metrics, E::Trajectory, StepRecord), Error>
where
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation> + Clone,
{
    let mode = if mode == Mode::Train {
        Mode::Greedy
    } else {
        mode
    };
    let recording = env.set_recording(true);
    let result = run(agent, env, env_seed, mode);
    let trajectory = env.take_trajectory().unwrap_or_default();
    env.set_recording(recording);
    let record = result?;
    Ok((env.metrics().clone(), trajectory, record))
}

fn run<E: EvalEnvironment, G: GuideLaw, L: Learner, F, R>(
    agent: &mut SkFacl<G, L, F, R>,
    env: &mut E,
    env_seed: u64,
    mode: Mode,
) -> Result<StepRecord, Error>
where
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation> + Clone,
{
    let n = agent.agents.len();
    let first = agent.first_agent();
    let mut record = StepRecord {
        guide_heading: vec![Vec::new(); n],
        correction: vec![Vec::new(); n],
        reward: vec![Vec::new(); n],
    };
    let expected = env.num_actions();
    let obs = env.reset(env_seed).map_err(Error::env)?;
    agent.check_start(obs.num_agents(), expected)?;
    agent.prepare_episode(obs, env_seed, mode)?;
    let mut rewards: Vec<R> = agent.agents.iter().map(|a| a.reward.clone()).collect();
    for (i, r) in rewards.iter_mut().enumerate() {
        r.start_episode(obs, first + i);
    }
    agent.act(mode)?;
    loop {
        for (i, a) in agent.agents.iter().enumerate() {
            record.guide_heading[i].push(a.guide_heading);
            record.correction[i].push(match mode {
                Mode::Greedy => a.action.greedy,
                Mode::Train | Mode::Explore => a.action.explored,
            });
        }
        let step = env.step(agent.headings()).map_err(Error::env)?;
        let done = step.terminated || step.truncated;
        for (i, r) in rewards.iter_mut().enumerate() {
            record.reward[i].push(r.reward(step.observation, first + i, done));
        }
        agent.after_step(&step, mode)?;
        if done {
            return Ok(record);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LearningConfig, Method, apollonius, evaluate_with_trajectory};
    use skfacl_apollonius::wrap_angle;
    use skfacl_pursuit_game::{PursuitGame, Scenario};

    #[test]
    fn the_recorded_episode_is_the_evaluated_one_and_headings_are_guide_plus_correction() {
        let mut game = PursuitGame::new(Scenario::case2()).unwrap();
        let mut agent = LearningConfig::project_default()
            .build(Method::SkFacl, apollonius(), 2, 3)
            .unwrap();
        crate::train(
            &mut agent,
            &mut game,
            &crate::TrainConfig {
                episodes: 30,
                ..crate::TrainConfig::default()
            },
            |_| {},
        )
        .unwrap();
        let mut twin = agent.clone();
        let (metrics, trajectory) =
            evaluate_with_trajectory(&mut agent, &mut game, 5, Mode::Greedy).unwrap();
        let (metrics2, trajectory2, record) =
            evaluate_with_steps(&mut twin, &mut game, 5, Mode::Greedy).unwrap();
        assert_eq!(metrics, metrics2);
        assert_eq!(trajectory, trajectory2);
        let steps = trajectory.len() - 1;
        for i in 0..2 {
            assert_eq!(record.guide_heading[i].len(), steps);
            assert_eq!(record.reward[i].len(), steps);
            assert!(record.reward[i].iter().all(|r| r.is_finite()));
            for j in 0..steps {
                let flown = trajectory.pursuers[i][j + 1].heading;
                let commanded = wrap_angle(record.guide_heading[i][j] + record.correction[i][j]);
                assert_eq!(flown.to_bits(), commanded.to_bits(), "pursuer {i} step {j}");
            }
        }
        // A trained SK-FACL pursuer corrects its guide somewhere.
        assert!(record.correction.iter().flatten().any(|c| *c != 0.0));
    }
}
