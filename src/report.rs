//! What the command line reports, as library functions: the JSON objects of
//! `skfacl simulate --json` and `skfacl train --json`, and the rule tables of
//! `skfacl rules`. The Python package returns the same objects through these, so
//! a result reads the same from either side.

use serde_json::{Value, json};
use sk_facl::{AnyLearner, GuardReport, Guide, Method, PolicyError, TeamPolicy, TrainReport};
use skfacl_pursuit_game::EpisodeMetrics;
use std::fmt::Write as _;
use std::path::Path;

/// The guide law `method` steers with: none for pure FACL, whose heading is its
/// base plus the learned action.
pub fn guide_used(method: Method, guide: &Guide) -> Option<&'static str> {
    match method {
        Method::Facl(_) => None,
        Method::KnowledgeControl | Method::SkFacl => Some(guide.name()),
    }
}

/// One object per pursuer: sampled and exact minimum distances, their times, and
/// the capture time (`null` without a capture).
pub fn pursuers_json(metrics: &EpisodeMetrics) -> Value {
    Value::Array(
        metrics
            .pursuers
            .iter()
            .map(|p| {
                json!({
                    "min_distance": p.min_distance,
                    "min_distance_exact": p.min_distance_exact,
                    "time_of_min": p.time_of_min,
                    "time_of_min_exact": p.time_of_min_exact,
                    "captured_at": p.captured_at,
                })
            })
            .collect(),
    )
}

/// The object of `skfacl simulate --json`: the scenario's name, the method, the
/// guide it steers with and the episode's [`pursuers_json`].
///
/// ```
/// use skfacl::game::{PursuitGame, Scenario};
/// use skfacl::sk::{LearningConfig, Method, Mode, apollonius, evaluate};
///
/// let mut game = PursuitGame::new(Scenario::case1())?;
/// let mut kc = LearningConfig::paper().build(Method::KnowledgeControl, apollonius(), 2, 0)?;
/// let metrics = evaluate(&mut kc, &mut game, 0, Mode::Greedy)?;
/// let object = skfacl::report::simulate_json("case1", Method::KnowledgeControl, &apollonius(), &metrics);
/// assert_eq!(object["guide"], "apollonius");
/// assert_eq!(object["pursuers"].as_array().map(Vec::len), Some(2));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate_json(
    scenario: &str,
    method: Method,
    guide: &Guide,
    metrics: &EpisodeMetrics,
) -> Value {
    json!({
        "scenario": scenario,
        "method": method.name(),
        "guide": guide_used(method, guide),
        "pursuers": pursuers_json(metrics),
    })
}

/// A training run as `skfacl train --json` reports it.
#[derive(Debug, Clone, Copy)]
pub struct TrainSummary<'a> {
    /// The scenario's name (a preset or the file given).
    pub scenario: &'a str,
    /// The method trained.
    pub method: Method,
    /// The guide law of the agent.
    pub guide: &'a Guide,
    /// Training episodes.
    pub episodes: usize,
    /// The run's seed.
    pub seed: u64,
    /// What the trainer returned.
    pub report: &'a TrainReport,
    /// The greedy evaluation after training.
    pub metrics: &'a EpisodeMetrics,
    /// Report the periodic evaluations (`--eval-every` was given).
    pub evaluations: bool,
    /// What the guard decided, for a guarded run (`null` in the JSON otherwise).
    pub guard: Option<&'a GuardReport<AnyLearner>>,
}

/// The object of `skfacl train --json`: [`simulate_json`]'s fields plus episodes,
/// training steps and seed, the guard's decision (`reference`, `deployed`,
/// `deployed_from`, `validation_episodes`; `null` for an unguarded run), and the
/// periodic evaluations when asked for.
pub fn train_json(summary: &TrainSummary<'_>) -> Value {
    let mut object = json!({
        "scenario": summary.scenario,
        "method": summary.method.name(),
        "guide": guide_used(summary.method, summary.guide),
        "episodes": summary.episodes,
        "steps": summary.report.steps,
        "seed": summary.seed,
        "pursuers": pursuers_json(summary.metrics),
        "guard": summary.guard.map_or(Value::Null, |d| json!({
            "reference": d.reference,
            "deployed": d.deployed,
            "deployed_from": d.deployed_from,
            "validation_episodes": d.validation_episodes,
        })),
    });
    if summary.evaluations {
        object["evaluations"] = Value::Array(
            summary
                .report
                .evaluations
                .iter()
                .map(|e| json!({"episode": e.episode, "pursuers": pursuers_json(&e.metrics)}))
                .collect(),
        );
    }
    object
}

/// The text of `skfacl rules` for a team policy: a heading naming the method and
/// guide, what each input means in the units of the policy's features, then each
/// pursuer's learned rule table. `path` names the policy in errors.
///
/// # Errors
/// A policy whose learners do not fit the paper's grid ([`TeamPolicy::into_agent`]).
pub fn team_rules(policy: TeamPolicy, path: &Path) -> Result<String, PolicyError> {
    let pursuers = policy.pursuers.len();
    let method = policy.method;
    let guide = policy.guide;
    // The inputs read in the units of the features this policy was trained with.
    let features = policy.config.features;
    let agent = policy.into_agent(pursuers, 0, path)?;
    let mut text = match guide_used(method, &guide) {
        Some(g) => format!(
            "# {} over {g} guide; consequents are heading corrections in radians\n",
            method.name()
        ),
        None => format!(
            "# {}; consequents are heading corrections to its base, in radians\n",
            method.name()
        ),
    };
    let facls = (0..pursuers).filter_map(|i| {
        agent
            .learner(i)
            .and_then(AnyLearner::as_facl)
            .map(|facl| (i, facl))
    });
    for (k, (i, facl)) in facls.enumerate() {
        if k == 0 {
            text.push_str(&sk_facl::describe_inputs(&features, facl.fis()));
        }
        let table = sk_facl::rule_table(facl.fis(), facl.actor(), &features);
        let _ = write!(text, "\n## P{i}\n{table}");
    }
    Ok(text)
}
