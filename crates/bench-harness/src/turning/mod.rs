//! Turning evaders: why learning can end worse than its guide when the evader
//! turns, a tuning search over a distribution of evader behaviours, and the
//! comparison of knowledge control, SK-FACL and pure FACL over held-out turning
//! evaders (`skfacl turning`).
//!
//! The training and test distribution is Case 2's start (Delta v = 30 %, actuation)
//! with a [`RandomEvaderParams::default`] evader: each reset draws a straight line,
//! 1-3 scripted turns or a smart evader from its seed. Held-out behaviours are
//! resets from seeds the training never uses: [`TEST_SEED`]` + k` for the
//! comparison, [`SEARCH_SEED`]` + k` for the search's score, and the guard
//! validates on its own seeds ([`GuardParams::default`]).
//!
//! Three studies, a module each: `diagnose` (`skfacl turning --diagnose`),
//! `search` (`skfacl turning --tune`) and `comparison` (`skfacl turning`); the
//! behaviours, seeds and helpers they share are here.
//!
//! [`GuardParams::default`]: sk_facl::GuardParams::default

use crate::Error;
pub use crate::common::scenarios::two_turns;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sk_facl::{Agent, LearningConfig, Method, Mode, apollonius, evaluate};
use skfacl_pursuit_game::{BehaviourSpec, PursuitGame, RandomEvaderParams, Scenario};

mod comparison;
mod diagnose;
mod search;
#[cfg(test)]
mod tests;

pub use comparison::{
    GuardSummary, HeldOutMisses, KindMisses, PolicyResult, TurningOptions, TurningReport, turning,
};
pub use diagnose::{
    AtTurns, Decomposition, DiagnoseOptions, Diagnosis, DiagnosisRun, ReturnSplit, diagnose,
    diagnosis_configs,
};
pub use search::{
    FinalMisses, SearchOptions, SearchResult, kc_held_out, search, search_candidates, search_config,
};

/// Held-out test behaviours of the comparison: resets `TEST_SEED + k`.
pub const TEST_SEED: u64 = 1_000_000;
/// Held-out behaviours that score the tuning search: resets `SEARCH_SEED + k`.
pub const SEARCH_SEED: u64 = 3_000_000;

/// The training and test distribution: Case 2's start with a random evader
/// ([`RandomEvaderParams::default`]).
pub fn behaviours() -> Scenario {
    Scenario::case2().with_evader_behaviour(BehaviourSpec::Random(RandomEvaderParams::default()))
}

/// Which behaviour reset `seed` draws in [`behaviours`]: `straight`, `scripted`
/// or `smart` (what the game draws, stream 1 of the seed; the scenario has no start
/// noise, so the course is its start heading).
pub fn behaviour_kind(seed: u64) -> &'static str {
    let scenario = behaviours();
    let BehaviourSpec::Random(params) = scenario.evader.behaviour else {
        return "straight";
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    match params.draw(scenario.evader.heading, &mut rng) {
        BehaviourSpec::Scripted { .. } => "scripted",
        BehaviourSpec::Smart(_) => "smart",
        _ => "straight",
    }
}

fn wrap(id: &str) -> impl Fn(sk_facl::Error) -> Error + '_ {
    move |source| Error::experiment(id, source)
}

fn new_game(scenario: &Scenario, id: &str) -> Result<PursuitGame, Error> {
    PursuitGame::new(scenario.clone()).map_err(|e| wrap(id)(e.into()))
}

/// Misses per pursuer and episode, `[pursuer][episode]`: sampled, then exact.
pub type Misses = (Vec<Vec<f64>>, Vec<Vec<f64>>);

/// Greedy misses of `agent` on the resets `seeds`.
pub fn misses_on(
    agent: &mut Agent,
    game: &mut PursuitGame,
    seeds: &[u64],
) -> Result<Misses, sk_facl::Error> {
    let n = agent.num_agents();
    let mut sampled = vec![Vec::with_capacity(seeds.len()); n];
    let mut exact = vec![Vec::with_capacity(seeds.len()); n];
    for &seed in seeds {
        let m = evaluate(agent, game, seed, Mode::Greedy)?;
        for (i, p) in m.pursuers.iter().enumerate().take(n) {
            sampled[i].push(p.min_distance);
            exact[i].push(p.min_distance_exact);
        }
    }
    Ok((sampled, exact))
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn worst(v: &[f64]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

fn range(v: &[f64]) -> (f64, f64) {
    (
        v.iter().copied().fold(f64::INFINITY, f64::min),
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

fn kc_agent(pursuers: usize, id: &str) -> Result<Agent, Error> {
    LearningConfig::paper()
        .build(Method::KnowledgeControl, apollonius(), pursuers, 0)
        .map_err(wrap(id))
}

/// `agent` with the learners training left it (the guard's report keeps them).
fn with_learners(agent: &Agent, learners: &[sk_facl::AnyLearner]) -> Agent {
    let mut raw = agent.clone();
    for (i, l) in learners.iter().enumerate() {
        if let Some(slot) = raw.learner_mut(i) {
            slot.clone_from(l);
        }
    }
    raw
}

// ---------------------------------------------------------------------------------
// Diagnosis
