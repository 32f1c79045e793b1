//! The results of the two-sided study, as `two_sided.json` holds them.

use super::duel::{Curve, payoff};
use serde::Serialize;
use skfacl_pursuit_game::{EpisodeMetrics, Trajectory};

/// An evader's learning run against knowledge-control pursuers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvaderRun {
    /// Method name (`sk-facl`, `facl-abs`).
    pub method: &'static str,
    /// Greedy payoff during training (in `two_sided_curves.csv`).
    #[serde(skip)]
    pub evaluations: Curve,
    /// Greedy payoff after training.
    pub payoff: f64,
    /// Whether the greedy evader reached its goal uncaptured.
    pub reached_goal: bool,
    /// The first evaluation at which the greedy evader reached its goal (a payoff
    /// above 0), if one did.
    pub first_goal: Option<usize>,
    /// Mean payoff of the last tenth of the training episodes (with exploration).
    pub late_training_payoff: f64,
}

/// The pursuers' learning run against the frozen learned evader.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PursuerRun {
    /// Method name (`sk-facl`, `facl-los`, `facl-abs`).
    pub method: &'static str,
    /// Greedy payoff during training (in `two_sided_curves.csv`).
    #[serde(skip)]
    pub evaluations: Curve,
    /// Greedy payoff after training.
    pub payoff: f64,
    /// How that greedy game ended: `goal`, `captured` or `timed out`.
    pub outcome: &'static str,
    /// First evaluated episode count at which the greedy payoff was at most
    /// [`TARGET_FRACTION`](super::TARGET_FRACTION) of knowledge control's, if it got there.
    pub episodes_to_target: Option<usize>,
}

/// A greedy game of self-play: before the first round, or after a round.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Round {
    /// The side that learned in the round (`none` before the first).
    pub side: &'static str,
    /// The payoff.
    pub payoff: f64,
    /// The evader's miss from the nearest pursuer.
    pub miss: f64,
    /// `goal` (reached uncaptured), `captured` or `timed out`.
    pub outcome: &'static str,
}

impl Round {
    pub(super) fn of(side: &'static str, m: &EpisodeMetrics) -> Self {
        Self {
            side,
            payoff: payoff(m),
            miss: m.evader.map_or(f64::NAN, |e| e.min_distance),
            outcome: outcome(m),
        }
    }
}

/// `goal` (reached uncaptured), `captured` or `timed out`.
pub(super) fn outcome(m: &EpisodeMetrics) -> &'static str {
    match m.evader {
        Some(e) if e.reached_goal() => "goal",
        Some(e) if e.captured_at.is_some() => "captured",
        _ => "timed out",
    }
}

/// Self-play of one seed, and the best responses to its final policies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SelfPlaySummary {
    /// The game before the first round.
    pub initial: Round,
    /// The game after each round.
    pub rounds: Vec<Round>,
    /// A fresh SK-FACL evader trained against the final pursuers: its payoff (high:
    /// the pursuers can be exploited).
    pub evader_best_response: f64,
    /// Fresh SK-FACL pursuers trained against the final evader: their payoff (low:
    /// the evader can be exploited).
    pub pursuer_best_response: f64,
}

/// Everything measured for one seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedResult {
    /// The seed of every learner of this result.
    pub seed: u64,
    /// The evader learning against knowledge control: SK-FACL, pure FACL.
    pub evader_runs: Vec<EvaderRun>,
    /// Knowledge control's payoff against this seed's learned (SK-FACL) evader.
    pub kc_payoff: f64,
    /// Pursuers retrained against that evader: SK-FACL, FACL (line of sight),
    /// FACL (absolute).
    pub pursuer_runs: Vec<PursuerRun>,
    /// Self-play.
    pub selfplay: SelfPlaySummary,
    /// The cross table: `cross[i][j]` is pursuer policy `i` against evader policy
    /// `j` ([`PURSUER_POLICIES`], [`EVADER_POLICIES`]) on the held-out starts: mean
    /// payoff and the number of starts on which the evader reached its goal.
    pub cross: Vec<Vec<(f64, usize)>>,
    /// Trajectories of the seed's matchups on the duel's own start ([`MATCHUPS`]).
    #[serde(skip)]
    pub trajectories: Vec<Trajectory>,
}

/// The pursuer policies of the cross table.
pub const PURSUER_POLICIES: [&str; 4] = [
    "KC",
    "SK-FACL vs straight",
    "SK-FACL vs learned",
    "self-play",
];
/// The evader policies of the cross table.
pub const EVADER_POLICIES: [&str; 5] = [
    "straight",
    "goal-seeking",
    "smart",
    "learned vs KC",
    "self-play",
];
/// The matchups drawn in the trajectory figure.
pub const MATCHUPS: [&str; 4] = [
    "KC vs goal-seeking",
    "KC vs learned evader",
    "retrained SK-FACL vs learned evader",
    "self-play: final vs final",
];

/// A two-leg detour against knowledge control found by a grid search: the
/// reference for what an evader can get in the duel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Detour {
    /// Heading of the first leg (rad).
    pub heading: f64,
    /// Duration of the first leg (s).
    pub first: f64,
    /// Duration of the mirrored second leg (s), after which it heads for the goal.
    pub second: f64,
    /// Its payoff.
    pub payoff: f64,
}

/// What [`two_sided`](super::two_sided()) measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TwoSided {
    /// Seeds.
    pub seeds: usize,
    /// Evader training episodes.
    pub evader_episodes: usize,
    /// Pursuer training episodes.
    pub pursuer_episodes: usize,
    /// Greedy evaluation period of the pursuers' runs.
    pub pursuer_eval_every: usize,
    /// Self-play rounds and episodes per round.
    pub rounds: (usize, usize),
    /// Best-response training episodes.
    pub best_response_episodes: usize,
    /// Held-out starts.
    pub held_out: usize,
    /// Knowledge control against the goal-seeking evader: the payoff.
    pub kc_vs_goal_seeking: f64,
    /// The best two-leg detour against knowledge control.
    pub detour: Detour,
    /// Per seed.
    pub results: Vec<SeedResult>,
    /// The files written, relative to the output directory.
    pub files: Vec<String>,
}

impl TwoSided {
    /// The run of evader `k` ([`EVADER_POLICIES`]) of every seed that has one.
    pub(super) fn evader_runs(&self, k: usize) -> Vec<&EvaderRun> {
        self.results
            .iter()
            .filter_map(|r| r.evader_runs.get(k))
            .collect()
    }

    /// The run of pursuer method `k` of every seed that has one.
    pub(super) fn pursuer_runs(&self, k: usize) -> Vec<&PursuerRun> {
        self.results
            .iter()
            .filter_map(|r| r.pursuer_runs.get(k))
            .collect()
    }
}
