//! The two-sided game on the command line: `simulate --evader-policy`,
//! `train --side evader | --opponent`, `selfplay`, `evaluate` and `two-sided`
//! (docs/two-sided.md). This module holds the options and helpers the commands
//! share; each command's run is in a submodule.

mod play;
mod population;
mod selfplay;
mod train;

pub(super) use play::{EvaluateArgs, run_evaluate, run_simulate_two_sided};
pub(super) use selfplay::run_selfplay;
pub(super) use train::run_train_two_sided;

use super::guide_used;
use crate::limits::{Work, curve_bytes, evaluation_bytes, product};
use crate::options::{BaseArg, ConfigArg, GuideArg, MethodArg, MethodChoice, ScenarioChoice};
use crate::options::{SideArg, TrainArgs};
use crate::output::{Failure, check_output_folder, out, progress_bar, wrote};
use crate::pool::on_threads;
use clap::{Args, ValueEnum};
use serde_json::{Value, json};
use sk_facl::{
    Agent, EvaderLearningConfig, EvaderPolicy, FaclBase, Guide, LearningConfig, Method, Mixture,
    apollonius,
};
use skfacl::report::pursuers_json;
use skfacl_apollonius::ApolloniusEvasion;
use skfacl_facl::FaclParams;
use skfacl_pursuit_game::{BehaviourSpec, EpisodeMetrics, EvaderMetrics, Scenario, StartNoise};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The evader's learning method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum EvaderMethodArg {
    /// SK-FACL: the evasion guide plus a FACL correction.
    SkFacl,
    /// Pure FACL over the absolute base (its line-of-sight base, to the goal, is
    /// the goal-seeking guide of sk-facl).
    Facl,
}

/// How self-play trains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum SelfplayMethodArg {
    /// Fictitious self-play: in every round each side trains a fresh best response
    /// to the uniform mixture of the other side's members so far, and adds it to its
    /// own; the final strategies are the uniform mixtures.
    Fictitious,
    /// PSRO (the default): as fictitious self-play, but every pair of members plays
    /// on starts of its own (seeds from 2,000,000) and each side mixes its members by the equilibrium of that matrix
    /// game (regret matching); new members best-respond to the equilibrium.
    Psro,
    /// The sides take turns, each learning on against the other's latest policy.
    Alternating,
}

#[derive(Debug, Args)]
pub(super) struct SelfplayArgs {
    #[command(flatten)]
    pub(crate) scenario: ScenarioChoice,
    /// How self-play trains.
    #[arg(long, value_enum, default_value = "psro")]
    pub(crate) method: SelfplayMethodArg,
    /// The pursuers' method.
    #[arg(long, value_enum, default_value = "sk-facl")]
    pub(crate) pursuers_method: MethodArg,
    /// The pursuers' guide law [default: apollonius].
    #[arg(long, value_enum)]
    pub(crate) guide: Option<GuideArg>,
    /// Learning configuration of both sides [default: default].
    #[arg(long, value_enum)]
    pub(crate) config: Option<ConfigArg>,
    /// The evader's method.
    #[arg(long, value_enum, default_value = "sk-facl")]
    pub(crate) evader_method: EvaderMethodArg,
    /// The evader's guide [default: evasion].
    #[arg(long, value_enum)]
    pub(crate) evader_guide: Option<EvaderGuideArg>,
    /// Rounds of self-play [default: 2 psro and fictitious, 10 alternating].
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) rounds: Option<u64>,
    /// Training episodes per round and side [default: 50000 psro and fictitious, 5000
    /// alternating] (every round together within the limit of 10^10 simulated steps
    /// per command).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) episodes: Option<u64>,
    /// Fictitious and PSRO: training episodes of the fresh best responses that measure each
    /// round's exploitability; 0 measures none.
    #[arg(long, default_value_t = 50_000)]
    pub(crate) best_response_episodes: u64,
    /// Fictitious and PSRO: held-out starts of every payoff (seeds from 1,000,000;
    /// PSRO's meta-game plays as many from 2,000,000; start
    /// noise +-100 per axis and +-0.05 rad unless the scenario has its own).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub(crate) starts: u64,
    /// Seed of both sides' exploration (and of random starts).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Alternating: the side that learns in the first round; the sides then take
    /// turns.
    #[arg(long, value_enum, default_value = "evader")]
    pub(crate) first: SideArg,
    /// Alternating: both sides learn in every round, instead of taking turns.
    #[arg(long, conflicts_with = "first")]
    pub(crate) simultaneous: bool,
    /// Write the final strategies to DIR/pursuers.json and DIR/evader.json
    /// (fictitious and PSRO: mixture files of the members DIR/pursuers-K.json and
    /// DIR/evader-K.json).
    #[arg(long)]
    pub(crate) save_dir: Option<PathBuf>,
    /// Save the pursuers' final policy (JSON).
    #[arg(long)]
    pub(crate) save_pursuers: Option<PathBuf>,
    /// Save the evader's final policy (JSON).
    #[arg(long)]
    pub(crate) save_evader: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
}

impl SelfplayArgs {
    fn method_name(&self) -> &'static str {
        match self.method {
            SelfplayMethodArg::Fictitious => "fictitious",
            SelfplayMethodArg::Psro => "psro",
            SelfplayMethodArg::Alternating => "alternating",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum EvaderGuideArg {
    /// To the goal, out of the pursuers' Apollonius discs (margin 250).
    Evasion,
    /// Straight for the goal.
    GoalSeeking,
}

#[derive(Debug, Args)]
pub(super) struct TwoSidedArgs {
    /// Output directory (two_sided.md, two_sided.json, figures/).
    #[arg(long, default_value = "results/two-sided")]
    out: PathBuf,
    /// Fewer episodes and seeds (a first look; what the tests run).
    #[arg(long)]
    quick: bool,
    /// Instead, the study of knowledge for both sides: the evader's evasion guide,
    /// its learner's configuration, fictitious self-play and PSRO with their exploitability
    /// (duel_knowledge.md, duel_knowledge.json, figures/).
    #[arg(long)]
    knowledge: bool,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
    threads: Option<u64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Whether `train` runs the two-sided game: the evader learns, or the pursuers
/// learn against an evader policy.
pub(super) fn is_two_sided(a: &TrainArgs) -> bool {
    a.side == SideArg::Evader || a.opponent.as_deref().is_some_and(|o| o != "scripted")
}

/// A controlled evader needs a policy: without one the game would wait for an
/// action nobody gives.
pub(super) fn require_scripted_evader(scenario: &Scenario, option: &str) -> Result<(), Failure> {
    if scenario.evader.behaviour == BehaviourSpec::Controlled {
        return Err(format!(
            "the scenario's evader is controlled (evader.behaviour = controlled): give it a \
             policy with {option}"
        )
        .into());
    }
    Ok(())
}

/// The name of a scripted evader behaviour, as the JSON reports it.
pub(super) fn behaviour_name(behaviour: &BehaviourSpec) -> &'static str {
    match behaviour {
        BehaviourSpec::Straight => "straight",
        BehaviourSpec::Scripted { .. } => "scripted",
        BehaviourSpec::Smart(_) => "smart",
        BehaviourSpec::GoalSeeking => "goal-seeking",
        BehaviourSpec::Controlled => "controlled",
        BehaviourSpec::Random(_) => "random",
    }
}

fn evader_json(ev: &EvaderMetrics, method: &str) -> Value {
    json!({
        "method": method,
        "payoff": ev.payoff,
        "reached_goal": ev.reached_goal(),
        "reached_goal_at": ev.reached_goal_at,
        "min_distance": ev.min_distance,
        "min_distance_exact": ev.min_distance_exact,
        "captured_at": ev.captured_at,
    })
}

/// Adds `"evader"` to a JSON report when the game kept the evader's metrics (a goal,
/// or a controlled evader); the paper's cases report as before.
pub(super) fn add_evader_json(object: &mut Value, metrics: &EpisodeMetrics, method: &str) {
    if let Some(ev) = &metrics.evader {
        object["evader"] = evader_json(ev, method);
    }
}

/// The `"evaluations"` of a JSON training report: each periodic greedy evaluation's
/// episode and pursuers, and its evader (of `method`) where the game kept its
/// metrics.
pub(super) fn evaluations_json(
    evaluations: &[sk_facl::Evaluation<EpisodeMetrics>],
    method: &str,
) -> Value {
    Value::Array(
        evaluations
            .iter()
            .map(|e| {
                let mut entry =
                    json!({"episode": e.episode, "pursuers": pursuers_json(&e.metrics)});
                add_evader_json(&mut entry, &e.metrics, method);
                entry
            })
            .collect(),
    )
}

/// The evader's line of a text report (empty when the game keeps no evader metrics).
pub(super) fn evader_text(metrics: &EpisodeMetrics) -> String {
    let Some(ev) = &metrics.evader else {
        return String::new();
    };
    let outcome = match (ev.reached_goal_at, ev.captured_at) {
        (Some(t), _) => format!("reached its goal at t = {t:.1} s"),
        (None, Some(t)) => format!("captured at t = {t:.1} s"),
        (None, None) => "did not reach its goal".to_owned(),
    };
    let payoff = ev
        .payoff
        .map_or(String::new(), |p| format!("payoff {p:.1}, "));
    format!(
        "E0: {payoff}{outcome}; miss from the nearest pursuer {:.1} (exact {:.1})\n",
        ev.min_distance, ev.min_distance_exact
    )
}

/// The evader's method, guide and configuration from the flags. Its guide is goal
/// seeking (pure pursuit of its goal); `--guide` chooses pursuit laws and is an
/// error here.
fn evader_method_of(
    choice: &MethodChoice,
) -> Result<(Method, Guide, EvaderLearningConfig), Failure> {
    let guide = match choice.guide {
        None | Some(GuideArg::Evasion) => Guide::Evasion(ApolloniusEvasion::default()),
        Some(GuideArg::PurePursuit) => Guide::PurePursuit,
        Some(other) => {
            return Err(format!(
                "--guide {}: the evader's guides are evasion (the default) and \
                 pure-pursuit (goal seeking); the others are the pursuers' laws",
                other
                    .to_possible_value()
                    .map_or_else(String::new, |v| v.get_name().to_owned())
            )
            .into());
        }
    };
    if matches!(choice.method, MethodArg::Facl) && choice.guide.is_some() {
        return Err(
            "--guide: pure FACL (--method facl) uses no guide law; the evader's base is \
             the absolute heading"
                .into(),
        );
    }
    let method = match choice.method {
        MethodArg::Kc => Method::KnowledgeControl,
        MethodArg::SkFacl => Method::SkFacl,
        MethodArg::Facl => match choice.facl_base {
            None | Some(BaseArg::Abs) => Method::Facl(FaclBase::Absolute),
            Some(BaseArg::Los) => {
                return Err(
                    "--facl-base los: the evader's line of sight to its goal is the \
                            goal-seeking guide (--guide pure-pursuit); pure FACL for the \
                            evader uses the absolute base"
                        .into(),
                );
            }
        },
    };
    if choice.facl_base.is_some() && !matches!(method, Method::Facl(_)) {
        return Err(format!(
            "--facl-base: only pure FACL (--method facl) has a base; --method {} uses \
             --guide",
            method.name()
        )
        .into());
    }
    let config = match choice.config.unwrap_or(ConfigArg::Default) {
        ConfigArg::Paper => EvaderLearningConfig {
            facl: FaclParams::paper(),
            ..EvaderLearningConfig::default()
        },
        ConfigArg::Default => EvaderLearningConfig::evader_default(),
    };
    Ok((method, guide, config))
}

/// The label of the evader's method: `sk-facl (evasion)`, `sk-facl (goal-seeking)`,
/// `facl-abs`.
fn evader_label(method: Method, guide: &Guide) -> String {
    match evader_guide(method, guide) {
        Some(g) => format!("{} ({g})", method.name()),
        None => method.name().to_owned(),
    }
}

/// The name of the evader's guide (`goal-seeking` for pure pursuit of its goal),
/// `None` for pure FACL.
fn evader_guide(method: Method, guide: &Guide) -> Option<&'static str> {
    match (method, guide) {
        (Method::Facl(_), _) => None,
        (_, Guide::PurePursuit) => Some("goal-seeking"),
        (_, guide) => Some(guide.name()),
    }
}

/// The scenario's evader made an agent; the scenario must give it a goal.
fn controlled(scenario: &Scenario, option: &str) -> Result<Scenario, Failure> {
    if scenario.goal.is_none() {
        return Err(format!(
            "{option}: the scenario gives the evader no goal (use --preset duel, or set \
             goal = {{ position = [x, y] }} in the scenario file)"
        )
        .into());
    }
    Ok(scenario
        .clone()
        .with_evader_behaviour(BehaviourSpec::Controlled))
}

/// A policy or mixture file read by `load` (`sk_facl::load_pursuers` or
/// `sk_facl::load_evader`), as the team that plays it, its method and guide (of the
/// first member). `pursuers` is the scenario's number of pursuers: the size of the
/// pursuers' team, the index of the evader's agent.
fn load_team<A>(
    load: fn(&Path, usize, u64) -> Result<sk_facl::LoadedPolicy<A>, sk_facl::PolicyError>,
    path: &Path,
    pursuers: usize,
    seed: u64,
) -> Result<(Mixture<A>, Method, Guide), Failure> {
    let loaded = load(path, pursuers, seed)?;
    Ok((loaded.mixture, loaded.method, loaded.guide))
}

/// The JSON object `entry` with the fields of the object `fields` added (a round's
/// payoff with its number and what the method reports of it).
fn with_fields(mut entry: Value, fields: Value) -> Value {
    if let (Value::Object(entry), Value::Object(fields)) = (&mut entry, fields) {
        entry.extend(fields);
    }
    entry
}

/// Knowledge-control pursuers (the Apollonius law alone).
fn knowledge_control(pursuers: usize) -> Result<Agent, Failure> {
    Ok(LearningConfig::project_default().build(
        Method::KnowledgeControl,
        apollonius(),
        pursuers,
        0,
    )?)
}

fn pursuers_label(method: Method, guide: &Guide) -> Value {
    json!({"method": method.name(), "guide": guide_used(method, guide)})
}

/// Refuses, before any work, runs beyond the limits: `episodes` training episodes
/// and `evals` evaluations of `steps` steps, with curves of `agents` agents.
fn check_work(
    steps: u128,
    agents: usize,
    episodes: u128,
    evals: u128,
    json: bool,
    what: &str,
) -> Result<(), Failure> {
    teams_work(steps, agents, episodes, evals, json).check(what)
}

/// The work of `episodes` training episodes and `evals` evaluations of `steps`
/// steps, with curves of `agents` agents.
fn teams_work(steps: u128, agents: usize, episodes: u128, evals: u128, json: bool) -> Work {
    let mut work = Work::default();
    work.add(
        product(&[episodes + evals, steps]),
        product(&[episodes, curve_bytes(agents, true)])
            .saturating_add(product(&[evals, evaluation_bytes(agents, json)])),
    );
    work
}

/// Whether a policy file's JSON marks it as the evader's.
pub(super) fn is_evader_policy(text: &str) -> bool {
    serde_json::from_str::<Value>(text)
        .ok()
        .and_then(|v| v.get("side").and_then(Value::as_str).map(|s| s == "evader"))
        .unwrap_or(false)
}

/// `skfacl rules` for an evader policy.
pub(super) fn evader_rules(path: &Path) -> Result<(), Failure> {
    let policy = EvaderPolicy::load(path)?;
    let method = policy.method;
    let agent = policy.into_agent(0, 0, path)?;
    let mut text = match evader_guide(method, agent.guide()) {
        Some(g) => format!(
            "# evader, {} over the {g} guide; consequents are heading corrections in radians\n",
            method.name()
        ),
        None => format!(
            "# evader, {}; consequents are heading corrections to its base, in radians\n",
            method.name()
        ),
    };
    if let Some(facl) = agent.learner(0).and_then(sk_facl::AnyLearner::as_facl) {
        let _ = write!(text, "\n## E0\n{}", facl.rule_table());
    }
    out(&text)
}

pub(super) fn run_two_sided(a: &TwoSidedArgs) -> Result<(), Failure> {
    use skfacl_bench_harness::duel_knowledge::{KnowledgeOptions, knowledge, knowledge_episodes};
    use skfacl_bench_harness::two_sided::{TwoSidedOptions, total_episodes, two_sided};
    check_output_folder("--out", &a.out)?;
    if a.knowledge {
        let options = if a.quick {
            KnowledgeOptions::quick(&a.out)
        } else {
            KnowledgeOptions::full(&a.out)
        };
        let total = knowledge_episodes(&options);
        return run_study(a, total, "knowledge", "duel_knowledge.md", |progress| {
            knowledge(&options, progress)
        });
    }
    let options = if a.quick {
        TwoSidedOptions::quick(&a.out)
    } else {
        TwoSidedOptions::full(&a.out)
    };
    run_study(
        a,
        total_episodes(&options),
        "two-sided",
        "two_sided.md",
        |progress| two_sided(&options, progress),
    )
}

/// Start noise of held-out starts when the scenario has none (as the cross table's).
const HELD_OUT_NOISE: StartNoise = StartNoise {
    position: 100.0,
    heading: 0.05,
};

/// Runs a study of `total` training episodes on `a.threads` threads with a
/// progress bar, then names the files it wrote and its report `report`.
fn run_study(
    a: &TwoSidedArgs,
    total: u64,
    what: &str,
    report: &str,
    study: impl FnOnce(&(dyn Fn(u64) + Sync)) -> Result<Vec<String>, skfacl_bench_harness::Error> + Send,
) -> Result<(), Failure> {
    let bar = progress_bar(total, a.quiet, what);
    let start = Instant::now();
    let run = || study(&|n| bar.inc(n));
    let files = on_threads(a.threads, run)??;
    bar.finish_and_clear();
    wrote(&a.out);
    out(&format!(
        "wrote {} files to {} in {:.1} s\n{}\n",
        files.len(),
        a.out.display(),
        start.elapsed().as_secs_f64(),
        a.out.join(report).display()
    ))
}
