//! The duel both two-sided studies play: its game, its agents, and one training
//! run or greedy episode of a pair of teams.

use sk_facl::{
    Agent, Entry, EvaderAgent, EvaderLearningConfig, Guide, LearningConfig, Method, Mode, Side,
    Team, TeamsReport, TrainConfig, apollonius, evaluate_teams, train_teams,
};
use skfacl_pursuit_game::{
    BehaviourSpec, EpisodeMetrics, Observation, PursuitGame, Scenario, Trajectory,
};

pub(super) fn game(scenario: Scenario) -> Result<PursuitGame, sk_facl::Error> {
    Ok(PursuitGame::new(scenario)?)
}

pub(super) fn controlled(scenario: &Scenario) -> Scenario {
    scenario
        .clone()
        .with_evader_behaviour(BehaviourSpec::Controlled)
}

pub(super) fn knowledge_control() -> Result<Agent, sk_facl::Error> {
    LearningConfig::project_default().build(Method::KnowledgeControl, apollonius(), 2, 0)
}

pub(super) fn pursuers(method: Method, seed: u64) -> Result<Agent, sk_facl::Error> {
    LearningConfig::project_default().build(method, apollonius(), 2, seed)
}

pub(super) fn evader(method: Method, seed: u64) -> Result<EvaderAgent, sk_facl::Error> {
    // The configuration this study was measured with (goal-seeking guide, the
    // predicted-miss reward, sigma 0.05); `skfacl selfplay` and `train --side evader`
    // use the evader's default.
    Ok(EvaderLearningConfig::predicted_miss()
        .build(method, Guide::PurePursuit, 1, seed)?
        .with_first_agent(2))
}

pub(super) fn payoff(m: &EpisodeMetrics) -> f64 {
    m.evader.and_then(|e| e.payoff).unwrap_or(f64::NAN)
}

pub(super) fn reached(m: &EpisodeMetrics) -> bool {
    m.evader.is_some_and(|e| e.reached_goal())
}

pub(super) fn curve(report: &TeamsReport) -> Curve {
    report
        .evaluations
        .iter()
        .map(|e| (e.episode, payoff(&e.metrics)))
        .collect()
}

/// One side learning against the other, frozen, in the duel with a controlled
/// evader.
pub(super) fn duel_train(
    pursuer_team: &mut dyn Team<Observation>,
    evader_team: &mut dyn Team<Observation>,
    learner: Side,
    episodes: usize,
    eval_every: usize,
    seed: u64,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<TeamsReport, sk_facl::Error> {
    let mut g = game(controlled(&Scenario::duel()))?;
    let mode = |side: Side| {
        if side == learner {
            Mode::Train
        } else {
            Mode::Greedy
        }
    };
    let mut teams = entries(
        pursuer_team,
        mode(Side::Pursuers),
        evader_team,
        mode(Side::Evader),
    );
    let config = TrainConfig {
        episodes,
        env_seed: seed,
        eval_every: Some(eval_every),
        eval_seed: 0,
    };
    train_teams(&mut g, &mut teams, &config, |_| progress(1))
}

/// The pursuers and the evader as the two teams of an episode, each in its mode.
pub(super) fn entries<'a>(
    pursuers: &'a mut dyn Team<Observation>,
    pursuer_mode: Mode,
    evader: &'a mut dyn Team<Observation>,
    evader_mode: Mode,
) -> [Entry<'a, Observation>; 2] {
    [
        Entry {
            team: pursuers,
            mode: pursuer_mode,
        },
        Entry {
            team: evader,
            mode: evader_mode,
        },
    ]
}

/// One greedy episode of the duel on `scenario` (the evader controlled by
/// `evader_team`, or the scenario's scripted evader), with its trajectory.
pub(super) fn play(
    scenario: &Scenario,
    pursuer_team: &mut Agent,
    evader_team: Option<&mut EvaderAgent>,
    seed: u64,
) -> Result<(EpisodeMetrics, Trajectory), sk_facl::Error> {
    let (mut g, mut entries) = match evader_team {
        Some(e) => (
            game(controlled(scenario))?,
            entries(pursuer_team, Mode::Greedy, e, Mode::Greedy).into(),
        ),
        None => (
            game(scenario.clone())?,
            vec![Entry {
                team: pursuer_team as &mut dyn Team<Observation>,
                mode: Mode::Greedy,
            }],
        ),
    };
    g.set_recording(true);
    let metrics = evaluate_teams(&mut g, &mut entries, seed)?;
    Ok((metrics, g.take_trajectory().unwrap_or_default()))
}

pub(super) fn late_mean(values: &[f64]) -> f64 {
    let tail = &values[values.len() - values.len().div_ceil(10).min(values.len())..];
    tail.iter().sum::<f64>() / tail.len().max(1) as f64
}

/// A greedy evaluation curve: `(episodes trained, payoff)`.
pub(super) type Curve = Vec<(usize, f64)>;
