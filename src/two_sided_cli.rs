//! The two-sided game on the command line: `simulate --evader-policy`,
//! `train --side evader | --opponent`, `selfplay` and `two-sided` (docs/two-sided.md).

use super::{
    BaseArg, ConfigArg, Failure, GuideArg, Loaded, MethodArg, MethodChoice, ScenarioChoice,
    SimulateArgs, TrainArgs, Work, check_output_file, check_output_folder, curve_bytes,
    evaluation_bytes, evaluations, guide_used, load_scenario, method_label, method_of,
    metrics_text, out, product, progress_bar, pursuers_json, warn, write_error, write_text,
    write_trajectory, wrote,
};
use clap::{Args, ValueEnum};
use serde_json::{Value, json};
use sk_facl::{
    Agent, Entry, EvaderAgent, EvaderLearningConfig, EvaderPolicy, FaclBase, Guide, LearningConfig,
    Method, Mixture, Mode, SelfPlayConfig, Side, Team, TeamPolicy, TeamsReport, TrainConfig,
    apollonius, evaluate_teams, selfplay, train_teams,
};
use skfacl_apollonius::ApolloniusEvasion;
use skfacl_facl::FaclParams;
use skfacl_pursuit_game::{
    BehaviourSpec, EpisodeMetrics, EvaderMetrics, Observation, PursuitGame, Scenario, StartNoise,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A side of the two-sided game, on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum SideArg {
    /// The pursuers.
    Pursuers,
    /// The evader.
    Evader,
}

impl SideArg {
    fn side(self) -> Side {
        match self {
            SideArg::Pursuers => Side::Pursuers,
            SideArg::Evader => Side::Evader,
        }
    }
}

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
    scenario: ScenarioChoice,
    /// How self-play trains.
    #[arg(long, value_enum, default_value = "psro")]
    method: SelfplayMethodArg,
    /// The pursuers' method.
    #[arg(long, value_enum, default_value = "sk-facl")]
    pursuers_method: MethodArg,
    /// The pursuers' guide law [default: apollonius].
    #[arg(long, value_enum)]
    guide: Option<GuideArg>,
    /// Learning configuration of both sides [default: default].
    #[arg(long, value_enum)]
    config: Option<ConfigArg>,
    /// The evader's method.
    #[arg(long, value_enum, default_value = "sk-facl")]
    evader_method: EvaderMethodArg,
    /// The evader's guide [default: evasion].
    #[arg(long, value_enum)]
    evader_guide: Option<EvaderGuideArg>,
    /// Rounds of self-play [default: 2 psro and fictitious, 10 alternating].
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    rounds: Option<u64>,
    /// Training episodes per round and side [default: 50000 psro and fictitious, 5000
    /// alternating] (every round together within the limit of 10^10 simulated steps
    /// per command).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    episodes: Option<u64>,
    /// Fictitious and PSRO: training episodes of the fresh best responses that measure each
    /// round's exploitability; 0 measures none.
    #[arg(long, default_value_t = 50_000)]
    best_response_episodes: u64,
    /// Fictitious and PSRO: held-out starts of every payoff (seeds from 1,000,000;
    /// PSRO's meta-game plays as many from 2,000,000; start
    /// noise +-100 per axis and +-0.05 rad unless the scenario has its own).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    starts: u64,
    /// Seed of both sides' exploration (and of random starts).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Alternating: the side that learns in the first round; the sides then take
    /// turns.
    #[arg(long, value_enum, default_value = "evader")]
    first: SideArg,
    /// Alternating: both sides learn in every round, instead of taking turns.
    #[arg(long, conflicts_with = "first")]
    simultaneous: bool,
    /// Write the final strategies to DIR/pursuers.json and DIR/evader.json
    /// (fictitious and PSRO: mixture files of the members DIR/pursuers-K.json and
    /// DIR/evader-K.json).
    #[arg(long)]
    save_dir: Option<PathBuf>,
    /// Save the pursuers' final policy (JSON).
    #[arg(long)]
    save_pursuers: Option<PathBuf>,
    /// Save the evader's final policy (JSON).
    #[arg(long)]
    save_evader: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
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
pub(super) struct EvaluateArgs {
    #[command(flatten)]
    scenario: ScenarioChoice,
    /// The pursuers' policy or mixture file [default: knowledge control, the
    /// Apollonius law alone].
    #[arg(long)]
    policy: Option<PathBuf>,
    /// The evader's policy or mixture file [default: the scenario's scripted evader].
    #[arg(long, conflicts_with = "evader_guide")]
    evader_policy: Option<PathBuf>,
    /// A controlled evader flying this guide alone, instead of a policy.
    #[arg(long, value_enum)]
    evader_guide: Option<EvaderGuideArg>,
    /// The evasion guide's margin (a distance kept outside the pursuers' Apollonius
    /// discs) [default: 250]; only with --evader-guide evasion.
    #[arg(long)]
    margin: Option<f64>,
    /// Held-out starts: start `j` resets with seed `episode_seed(SEED, j)`, its
    /// positions and headings perturbed by the scenario's start noise, or (without
    /// one) by +-100 per axis and +-0.05 rad.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    starts: u64,
    /// Seed of the starts (and of the policies' evaluation streams).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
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

/// An evader's policy or mixture file, as the team that plays it, its method and
/// guide (of the first member).
fn load_evader(
    path: &Path,
    evader: usize,
    seed: u64,
) -> Result<(Mixture<EvaderAgent>, Method, Guide), Failure> {
    let loaded = sk_facl::load_evader(path, evader, seed)?;
    Ok((loaded.mixture, loaded.method, loaded.guide))
}

/// A pursuers' policy or mixture file, as the team that plays it, its method and
/// guide (of the first member).
fn load_pursuers(
    path: &Path,
    pursuers: usize,
    seed: u64,
) -> Result<(Mixture<Agent>, Method, Guide), Failure> {
    let loaded = sk_facl::load_pursuers(path, pursuers, seed)?;
    Ok((loaded.mixture, loaded.method, loaded.guide))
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

/// `simulate --evader-policy`, once `run_simulate` has loaded the scenario and
/// checked the work.
pub(super) fn run_simulate_two_sided(
    a: &SimulateArgs,
    name: &str,
    scenario: &Scenario,
) -> Result<(), Failure> {
    let pursuers = scenario.pursuers.len();
    let scenario = controlled(scenario, "--evader-policy")?;
    let evader_path = a.evader_policy.as_deref().unwrap_or(Path::new(""));
    let (mut evader, evader_method, evader_guide_law) = load_evader(evader_path, pursuers, a.seed)?;
    let (mut agent, method, guide) = match &a.policy {
        Some(path) => load_pursuers(path, pursuers, a.seed)?,
        None => {
            let (method, guide, config) = method_of(&a.method)?;
            if method.learns() {
                warn(&format!(
                    "no --policy: the {} pursuers are untrained; train them with \
                     `skfacl train --side pursuers --opponent {}`",
                    method.name(),
                    evader_path.display()
                ));
            }
            (
                Mixture::single(config.build(method, guide, pursuers, a.seed)?),
                method,
                guide,
            )
        }
    };
    let mut game = PursuitGame::new(scenario)?;
    game.set_recording(true);
    let mut teams = [
        Entry {
            team: &mut agent,
            mode: Mode::Greedy,
        },
        Entry {
            team: &mut evader,
            mode: Mode::Greedy,
        },
    ];
    let metrics = evaluate_teams(&mut game, &mut teams, a.seed)?;
    let trajectory = game.take_trajectory().unwrap_or_default();
    write_trajectory(a.trajectory.as_deref(), &trajectory)?;
    if a.json {
        let mut object = json!({
            "scenario": name,
            "method": method.name(),
            "guide": guide_used(method, &guide),
            "pursuers": pursuers_json(&metrics),
        });
        add_evader_json(&mut object, &metrics, evader_method.name());
        out(&format!("{object}\n"))
    } else {
        out(&format!(
            "{name}, pursuers {}, evader {}\n{}{}",
            method_label(method, &guide),
            evader_label(evader_method, &evader_guide_law),
            metrics_text(&metrics),
            evader_text(&metrics)
        ))
    }
}

/// CSV of one team's training curve and the payoff: `episode`, the team's misses
/// (`p0_...` for pursuers, `evader_...` for the evader), `payoff`.
fn teams_curve_csv(report: &TeamsReport, team: usize, side: Side) -> String {
    let mut s = String::from("episode");
    let Some(curve) = report.curves.get(team) else {
        return s;
    };
    let n = curve.min_distance.len();
    for i in 0..n {
        let who = match side {
            Side::Pursuers => format!("p{i}"),
            Side::Evader => "evader".to_owned(),
        };
        let _ = write!(s, ",{who}_min_distance,{who}_min_distance_exact");
    }
    s.push_str(",payoff\n");
    for (k, payoff) in report.payoff.iter().enumerate() {
        let _ = write!(s, "{}", k + 1);
        for i in 0..n {
            let _ = write!(
                s,
                ",{},{}",
                curve.min_distance[i][k], curve.min_distance_exact[i][k]
            );
        }
        let _ = writeln!(s, ",{payoff}");
    }
    s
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
    let mut work = Work::default();
    work.add(
        product(&[episodes + evals, steps]),
        product(&[episodes, curve_bytes(agents, true)])
            .saturating_add(product(&[evals, evaluation_bytes(agents, json)])),
    );
    work.check(what)
}

pub(super) fn run_train_two_sided(a: &TrainArgs) -> Result<(), Failure> {
    let Loaded {
        name,
        scenario,
        steps,
        source,
    } = load_scenario(&a.scenario)?;
    let pursuers = scenario.pursuers.len();
    let side = a.side.side();
    let option = match side {
        Side::Evader => "--side evader",
        Side::Pursuers => "--opponent",
    };
    let scenario = controlled(&scenario, option)?;
    if let Some(path) = &a.save {
        check_output_file("--save", path)?;
    }
    if let Some(path) = &a.curve {
        check_output_file("--curve", path)?;
    }
    if a.eval_every.is_some() && !a.json {
        warn("--eval-every: the periodic evaluations are reported only with --json");
    }
    let episodes = u128::from(a.episodes);
    let evals = evaluations(episodes, a.eval_every.map(u128::from));
    check_work(
        steps,
        pursuers + 1,
        episodes,
        evals + 1,
        a.json,
        &format!("--episodes {} ({source})", a.episodes),
    )?;
    let opponent = a.opponent.as_deref();
    // The learning side from the method flags, the other from --opponent.
    let (mut pursuer_team, pursuer_method, guide, pursuer_config) = match side {
        Side::Pursuers => {
            let (method, guide, config) = method_of(&a.method)?;
            let agent = config.build(method, guide, pursuers, a.seed)?;
            (Mixture::single(agent), method, guide, Some(config))
        }
        Side::Evader => match opponent {
            None | Some("kc") => (
                Mixture::single(knowledge_control(pursuers)?),
                Method::KnowledgeControl,
                apollonius(),
                None,
            ),
            Some("scripted") => {
                return Err("--opponent scripted: the evader's opponent is `kc` or a \
                            pursuers' policy file"
                    .into());
            }
            Some(path) => {
                let (agent, method, guide) = load_pursuers(Path::new(path), pursuers, a.seed)?;
                (agent, method, guide, None)
            }
        },
    };
    let (mut evader_team, evader_method, evader_guide_law, evader_config) = match side {
        Side::Evader => {
            let (method, guide, config) = evader_method_of(&a.method)?;
            if !method.learns() {
                return Err(
                    "--method kc: the evader's knowledge control (goal seeking) learns \
                            nothing; the evader learns with --method sk-facl or facl"
                        .into(),
                );
            }
            let agent = config
                .build(method, guide, 1, a.seed)?
                .with_first_agent(pursuers);
            (Mixture::single(agent), method, guide, Some(config))
        }
        Side::Pursuers => {
            let path = opponent.unwrap_or_default();
            if path == "kc" {
                return Err(
                    "--opponent kc: the pursuers' opponent is an evader policy file \
                            (`skfacl train --side evader --save`) or `scripted`"
                        .into(),
                );
            }
            let (agent, method, guide) = load_evader(Path::new(path), pursuers, a.seed)?;
            (agent, method, guide, None)
        }
    };
    if !matches!(side, Side::Evader) && !pursuer_method.learns() && a.save.is_some() {
        return Err("--save: knowledge control (--method kc) learns nothing to save".into());
    }
    let mut game = PursuitGame::new(scenario)?;
    let (pursuer_mode, evader_mode) = match side {
        Side::Pursuers => (Mode::Train, Mode::Greedy),
        Side::Evader => (Mode::Greedy, Mode::Train),
    };
    let mut teams = [
        Entry {
            team: &mut pursuer_team,
            mode: pursuer_mode,
        },
        Entry {
            team: &mut evader_team,
            mode: evader_mode,
        },
    ];
    let train_config = TrainConfig {
        episodes: usize::try_from(a.episodes)?,
        env_seed: a.seed,
        eval_every: a.eval_every.map(usize::try_from).transpose()?,
        eval_seed: a.seed,
    };
    let bar = progress_bar(a.episodes, a.quiet, "train");
    let report = train_teams(&mut game, &mut teams, &train_config, |p| {
        if p.done % 100 == 0 || p.done == p.total {
            bar.set_position(p.done as u64);
        }
    })?;
    bar.finish_and_clear();
    let metrics = evaluate_teams(&mut game, &mut teams, a.seed)?;
    if let Some(path) = &a.curve {
        let team = usize::from(side == Side::Evader);
        write_text("--curve", path, &teams_curve_csv(&report, team, side))?;
    }
    if let Some(path) = &a.save {
        match (side, pursuer_config, evader_config) {
            (Side::Pursuers, Some(config), _) => {
                TeamPolicy::of(&pursuer_team.members()[0], pursuer_method, config)?.save(path)
            }
            (Side::Evader, _, Some(config)) => {
                EvaderPolicy::of(&evader_team.members()[0], evader_method, config)?.save(path)
            }
            _ => Ok(()),
        }
        .map_err(|e| write_error("--save", path, &e))?;
        wrote(path);
    }
    let opponent_name = match (side, opponent) {
        (Side::Evader, None) => "kc".to_owned(),
        (_, Some(o)) => o.to_owned(),
        (Side::Pursuers, None) => "scripted".to_owned(),
    };
    if a.json {
        let mut object = json!({
            "scenario": name,
            "side": side.name(),
            "opponent": opponent_name,
            "method": pursuer_method.name(),
            "guide": guide_used(pursuer_method, &guide),
            "episodes": train_config.episodes,
            "steps": report.steps,
            "seed": a.seed,
            "pursuers": pursuers_json(&metrics),
        });
        if side == Side::Evader {
            object["method"] = json!(evader_method.name());
            object["guide"] = json!(evader_guide(evader_method, &evader_guide_law));
            object["pursuers_method"] = json!(pursuer_method.name());
        }
        add_evader_json(&mut object, &metrics, evader_method.name());
        if a.eval_every.is_some() {
            object["evaluations"] = Value::Array(
                report
                    .evaluations
                    .iter()
                    .map(|e| {
                        let mut entry =
                            json!({"episode": e.episode, "pursuers": pursuers_json(&e.metrics)});
                        add_evader_json(&mut entry, &e.metrics, evader_method.name());
                        entry
                    })
                    .collect(),
            );
        }
        out(&format!("{object}\n"))
    } else {
        let learner = match side {
            Side::Pursuers => format!("pursuers {}", method_label(pursuer_method, &guide)),
            Side::Evader => format!("evader {}", evader_label(evader_method, &evader_guide_law)),
        };
        out(&format!(
            "{name}, {learner} against {opponent_name}, {} episodes, seed {}: greedy \
             evaluation\n{}{}",
            a.episodes,
            a.seed,
            metrics_text(&metrics),
            evader_text(&metrics)
        ))
    }
}

pub(super) fn run_selfplay(a: &SelfplayArgs) -> Result<(), Failure> {
    let solver = match a.method {
        SelfplayMethodArg::Fictitious => Some(sk_facl::MetaSolver::Uniform),
        SelfplayMethodArg::Psro => Some(sk_facl::MetaSolver::Nash),
        SelfplayMethodArg::Alternating => None,
    };
    let population = solver.is_some();
    let Loaded {
        name,
        scenario,
        steps,
        source,
    } = load_scenario(&a.scenario)?;
    let pursuers = scenario.pursuers.len();
    let scenario = controlled(&scenario, "selfplay")?;
    if population {
        for (option, given) in [
            ("--first", a.first != SideArg::Evader),
            ("--simultaneous", a.simultaneous),
            ("--save-pursuers", a.save_pursuers.is_some()),
            ("--save-evader", a.save_evader.is_some()),
        ] {
            if given {
                return Err(format!(
                    "{option}: only with --method alternating ({} self-play saves with \
                     --save-dir)",
                    a.method_name()
                )
                .into());
            }
        }
    }
    for (option, path) in [
        ("--save-pursuers", &a.save_pursuers),
        ("--save-evader", &a.save_evader),
    ] {
        if let Some(path) = path {
            check_output_file(option, path)?;
        }
    }
    if let Some(dir) = &a.save_dir {
        check_output_folder("--save-dir", dir)?;
    }
    let (default_rounds, default_episodes) = if population { (2, 50_000) } else { (10, 5000) };
    let rounds_n = a.rounds.unwrap_or(default_rounds);
    let episodes_n = a.episodes.unwrap_or(default_episodes);
    let rounds = u128::from(rounds_n);
    let episodes = if population {
        // Two members per round, and two best responses per measured round.
        product(&[2 * rounds, u128::from(episodes_n)]).saturating_add(product(&[
            2 * (rounds + 1),
            u128::from(a.best_response_episodes),
        ]))
    } else {
        product(&[rounds, u128::from(episodes_n)])
    };
    let evals = if population {
        // The pair and the best responses per round; for PSRO, every pair of
        // members of the meta-game (at most (rounds + 1)^2 in all).
        product(&[3 * (rounds + 1), u128::from(a.starts)]).saturating_add(
            if solver == Some(sk_facl::MetaSolver::Nash) {
                product(&[(rounds + 1) * (rounds + 1), u128::from(a.starts)])
            } else {
                0
            },
        )
    } else {
        rounds + 1
    };
    check_work(
        steps,
        pursuers + 1,
        episodes,
        evals,
        a.json,
        &format!(
            "--rounds {rounds_n} with --episodes {episodes_n} and --best-response-episodes {} \
             ({source})",
            a.best_response_episodes
        ),
    )?;
    let pursuer_choice = MethodChoice {
        method: a.pursuers_method,
        guide: a.guide,
        facl_base: None,
        config: a.config,
    };
    let (pursuer_method, guide, pursuer_config) = method_of(&pursuer_choice)?;
    let evader_choice = MethodChoice {
        method: match a.evader_method {
            EvaderMethodArg::SkFacl => MethodArg::SkFacl,
            EvaderMethodArg::Facl => MethodArg::Facl,
        },
        guide: a.evader_guide.map(|g| match g {
            EvaderGuideArg::Evasion => GuideArg::Evasion,
            EvaderGuideArg::GoalSeeking => GuideArg::PurePursuit,
        }),
        facl_base: None,
        config: a.config,
    };
    let (evader_method, evader_guide_law, evader_config) = evader_method_of(&evader_choice)?;
    if let Some(solver) = solver {
        return run_population(
            a,
            &FictitiousSetup {
                solver,
                name: &name,
                scenario: &scenario,
                pursuers,
                pursuer_method,
                guide,
                pursuer_config,
                evader_method,
                evader_guide_law,
                evader_config,
                rounds: usize::try_from(rounds_n)?,
                episodes: usize::try_from(episodes_n)?,
            },
        );
    }
    if a.save_pursuers.is_some() && !pursuer_method.learns() {
        return Err(
            "--save-pursuers: knowledge control (--method kc) learns nothing to save".into(),
        );
    }
    let mut pursuer_team = pursuer_config.build(pursuer_method, guide, pursuers, a.seed)?;
    let mut evader_team = evader_config
        .build(evader_method, evader_guide_law, 1, a.seed)?
        .with_first_agent(pursuers);
    let mut game = PursuitGame::new(scenario)?;
    let config = SelfPlayConfig {
        rounds: usize::try_from(rounds_n)?,
        episodes: usize::try_from(episodes_n)?,
        env_seed: a.seed,
        eval_seed: a.seed,
        first: a.first.side(),
        simultaneous: a.simultaneous,
    };
    let bar = progress_bar(rounds_n.saturating_mul(episodes_n), a.quiet, "selfplay");
    let start = Instant::now();
    let report = selfplay(
        &mut game,
        &mut pursuer_team as &mut dyn Team<Observation>,
        &mut evader_team as &mut dyn Team<Observation>,
        &config,
        |p| {
            if p.done % 100 == 0 || p.done == p.total {
                bar.set_position(p.done as u64);
            }
        },
    )?;
    bar.finish_and_clear();
    let in_dir = |file: &str| a.save_dir.as_ref().map(|d| d.join(file));
    if let Some(dir) = &a.save_dir {
        std::fs::create_dir_all(dir).map_err(|e| format!("--save-dir {}: {e}", dir.display()))?;
    }
    for path in in_dir("pursuers.json").iter().chain(&a.save_pursuers) {
        TeamPolicy::of(&pursuer_team, pursuer_method, pursuer_config)?
            .save(path)
            .map_err(|e| write_error("--save-pursuers", path, &e))?;
        wrote(path);
    }
    for path in in_dir("evader.json").iter().chain(&a.save_evader) {
        EvaderPolicy::of(&evader_team, evader_method, evader_config)?
            .save(path)
            .map_err(|e| write_error("--save-evader", path, &e))?;
        wrote(path);
    }
    let side_name = |side: Option<Side>| side.map_or("both", Side::name);
    let round_json = |metrics: &EpisodeMetrics| {
        let ev = metrics.evader.unwrap_or(EvaderMetrics {
            min_distance: f64::NAN,
            min_distance_exact: f64::NAN,
            captured_at: None,
            reached_goal_at: None,
            payoff: None,
        });
        json!({
            "payoff": ev.payoff,
            "reached_goal": ev.reached_goal(),
            "min_distance": ev.min_distance,
            "captured_at": ev.captured_at,
        })
    };
    if a.json {
        let rounds: Vec<Value> = report
            .rounds
            .iter()
            .map(|r| {
                let mut entry = round_json(&r.metrics);
                entry["round"] = json!(r.round);
                entry["side"] = json!(side_name(r.side));
                entry["training_payoff"] = json!(r.training_payoff);
                entry
            })
            .collect();
        let object = json!({
            "scenario": name,
            "seed": a.seed,
            "episodes": config.episodes,
            "simultaneous": a.simultaneous,
            "pursuers": pursuers_label(pursuer_method, &guide),
            "evader": {"method": evader_method.name(), "guide": evader_guide(evader_method, &evader_guide_law)},
            "initial": round_json(&report.initial),
            "rounds": rounds,
            "steps": report.steps,
        });
        out(&format!("{object}\n"))
    } else {
        let mut text = format!(
            "{name}, pursuers {} against evader {}, {} rounds of {} episodes, seed {} \
             ({:.1} s)\nbefore: payoff {:.1}\n",
            method_label(pursuer_method, &guide),
            evader_label(evader_method, &evader_guide_law),
            rounds_n,
            episodes_n,
            a.seed,
            start.elapsed().as_secs_f64(),
            report
                .initial
                .evader
                .and_then(|e| e.payoff)
                .unwrap_or(f64::NAN),
        );
        for r in &report.rounds {
            let _ = writeln!(
                text,
                "round {} ({} learned): payoff {:.1} (training mean {:.1})",
                r.round,
                side_name(r.side),
                r.payoff,
                r.training_payoff
            );
        }
        out(&text)
    }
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
    use skfacl_bench_harness::two_sided::{TwoSidedOptions, total_episodes, two_sided};
    check_output_folder("--out", &a.out)?;
    if a.knowledge {
        return run_knowledge(a);
    }
    let options = if a.quick {
        TwoSidedOptions::quick(&a.out)
    } else {
        TwoSidedOptions::full(&a.out)
    };
    let bar = progress_bar(total_episodes(&options), a.quiet, "two-sided");
    let start = Instant::now();
    let run = || two_sided(&options, &|n| bar.inc(n));
    let files = match a.threads {
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(usize::try_from(t)?)
            .build()?
            .install(run)?,
        None => run()?,
    };
    bar.finish_and_clear();
    wrote(&a.out);
    out(&format!(
        "wrote {} files to {} in {:.1} s\n{}\n",
        files.len(),
        a.out.display(),
        start.elapsed().as_secs_f64(),
        a.out.join("two_sided.md").display()
    ))
}

/// Start noise of held-out starts when the scenario has none (as the cross table's).
const HELD_OUT_NOISE: StartNoise = StartNoise {
    position: 100.0,
    heading: 0.05,
};

pub(super) fn run_evaluate(a: &EvaluateArgs) -> Result<(), Failure> {
    let Loaded {
        name,
        scenario,
        steps,
        source,
    } = load_scenario(&a.scenario)?;
    let mut scenario = scenario.into_inner();
    if scenario.start_noise.is_none() {
        scenario = scenario.with_start_noise(Some(HELD_OUT_NOISE));
    }
    let pursuers = scenario.pursuers.len();
    check_work(
        steps,
        pursuers + 1,
        0,
        u128::from(a.starts),
        a.json,
        &format!("--starts {} ({source})", a.starts),
    )?;
    let controlled_evader = a.evader_policy.is_some() || a.evader_guide.is_some();
    if controlled_evader {
        scenario = controlled(&scenario, "--evader-policy")?;
    } else {
        require_scripted_evader(&scenario, "--evader-policy or --evader-guide")?;
    }
    let (mut pursuer_team, pursuer_method, guide) = match &a.policy {
        Some(path) => load_pursuers(path, pursuers, a.seed)?,
        None => (
            Mixture::single(knowledge_control(pursuers)?),
            Method::KnowledgeControl,
            apollonius(),
        ),
    };
    if a.margin.is_some() && a.evader_guide.is_none() {
        return Err("--margin: only with --evader-guide evasion".into());
    }
    let evader = match (&a.evader_policy, a.evader_guide) {
        (Some(path), _) => Some(load_evader(path, pursuers, a.seed)?),
        (None, Some(g)) => {
            let guide = match (g, a.margin) {
                (EvaderGuideArg::Evasion, None) => Guide::Evasion(ApolloniusEvasion::default()),
                (EvaderGuideArg::Evasion, Some(m)) => {
                    Guide::Evasion(ApolloniusEvasion::new(m).map_err(|e| format!("--margin: {e}"))?)
                }
                (EvaderGuideArg::GoalSeeking, None) => Guide::PurePursuit,
                (EvaderGuideArg::GoalSeeking, Some(_)) => {
                    return Err("--margin: only the evasion guide has a margin".into());
                }
            };
            let agent = EvaderLearningConfig::evader_default()
                .build(Method::KnowledgeControl, guide, 1, a.seed)?
                .with_first_agent(pursuers);
            Some((Mixture::single(agent), Method::KnowledgeControl, guide))
        }
        (None, None) => None,
    };
    let mut game = PursuitGame::new(scenario.clone())?;
    let starts = usize::try_from(a.starts)?;
    let (result, evader_label_json) = match evader {
        Some((mut team, method, evader_guide_law)) => (
            sk_facl::evaluate_pair(&mut game, &mut pursuer_team, &mut team, starts, a.seed)?,
            json!({
                "method": method.name(),
                "guide": evader_guide(method, &evader_guide_law),
                "label": evader_label(method, &evader_guide_law),
            }),
        ),
        None => {
            let mut teams = [Entry {
                team: &mut pursuer_team as &mut dyn Team<Observation>,
                mode: Mode::Greedy,
            }];
            (
                sk_facl::evaluate_starts(&mut game, &mut teams, starts, a.seed)?,
                json!({
                    "method": "scripted",
                    "behaviour": behaviour_name(&scenario.evader.behaviour),
                    "label": format!("scripted ({})", behaviour_name(&scenario.evader.behaviour)),
                }),
            )
        }
    };
    if a.json {
        let object = json!({
            "scenario": name,
            "payoff": result.payoff,
            "reached_goal": result.reached_goal,
            "captured": result.captured,
            "min_distance": result.min_distance,
            "starts": result.starts,
            "seed": a.seed,
            "pursuers": pursuers_label(pursuer_method, &guide),
            "evader": evader_label_json,
        });
        out(&format!("{object}\n"))
    } else {
        out(&format!(
            "{name}, pursuers {} against evader {}, {} held-out starts, seed {}: payoff \
             {:.1}, goal reached {:.0} %, captured {:.0} %, mean miss {:.1}\n",
            method_label(pursuer_method, &guide),
            evader_label_json["label"].as_str().unwrap_or("?"),
            result.starts,
            a.seed,
            result.payoff,
            100.0 * result.reached_goal,
            100.0 * result.captured,
            result.min_distance
        ))
    }
}

/// Everything population self-play needs, resolved from the arguments.
struct FictitiousSetup<'a> {
    solver: sk_facl::MetaSolver,
    name: &'a str,
    scenario: &'a Scenario,
    pursuers: usize,
    pursuer_method: Method,
    guide: Guide,
    pursuer_config: LearningConfig,
    evader_method: Method,
    evader_guide_law: Guide,
    evader_config: EvaderLearningConfig,
    rounds: usize,
    episodes: usize,
}

fn pair_json(p: &sk_facl::PairEvaluation) -> Value {
    json!({
        "payoff": p.payoff,
        "reached_goal": p.reached_goal,
        "captured": p.captured,
        "min_distance": p.min_distance,
        "starts": p.starts,
    })
}

fn run_population(a: &SelfplayArgs, s: &FictitiousSetup<'_>) -> Result<(), Failure> {
    let mut game = PursuitGame::new(s.scenario.clone())?;
    let mut noisy = s.scenario.clone();
    if noisy.start_noise.is_none() {
        noisy = noisy.with_start_noise(Some(HELD_OUT_NOISE));
    }
    let mut eval_game = PursuitGame::new(noisy)?;
    let config = sk_facl::FictitiousConfig {
        rounds: s.rounds,
        episodes: s.episodes,
        env_seed: a.seed,
        best_response_episodes: usize::try_from(a.best_response_episodes)?,
        starts: usize::try_from(a.starts)?,
        eval_seed: 1_000_000,
        solver: s.solver,
        // The meta-game's entries: as many starts, from another seed.
        meta_starts: usize::try_from(a.starts)?,
        meta_seed: 2_000_000,
    };
    let total = population_episodes(&config);
    let bar = progress_bar(total, a.quiet, "selfplay");
    let start = Instant::now();
    let seed = a.seed;
    let report = sk_facl::population_selfplay(
        &mut game,
        &mut eval_game,
        |k| {
            s.pursuer_config.build(
                s.pursuer_method,
                s.guide,
                s.pursuers,
                sk_facl::episode_seed(seed, 2 * k as usize),
            )
        },
        |k| {
            Ok(s.evader_config
                .build(
                    s.evader_method,
                    s.evader_guide_law,
                    1,
                    sk_facl::episode_seed(seed, 2 * k as usize + 1),
                )?
                .with_first_agent(s.pursuers))
        },
        &config,
        |n| bar.inc(n as u64),
    )?;
    bar.finish_and_clear();
    if let Some(dir) = &a.save_dir {
        save_mixtures(dir, &report, s)?;
    }
    let rounds: Vec<Value> = report
        .rounds
        .iter()
        .map(|r| {
            let mut entry = pair_json(&r.payoff);
            entry["round"] = json!(r.round);
            entry["members"] = json!(r.members);
            entry["weights"] = json!({
                "pursuers": r.pursuer_weights,
                "evader": r.evader_weights,
            });
            if let Some(meta) = &r.meta {
                entry["meta_game"] = json!({
                    "value": meta.value,
                    "gap": meta.gap,
                    "iterations": meta.iterations,
                });
            }
            entry["exploitability"] = r.exploitability.as_ref().map_or(Value::Null, |x| {
                json!({
                    "nash_conv": x.nash_conv,
                    "best_response_evader": pair_json(&x.best_evader),
                    "evader_against_best_response_pursuers": pair_json(&x.best_pursuers),
                })
            });
            entry
        })
        .collect();
    if a.json {
        let object = json!({
            "scenario": s.name,
            "method": s.solver.method_name(),
            "seed": a.seed,
            "episodes": s.episodes,
            "best_response_episodes": config.best_response_episodes,
            "pursuers": pursuers_label(s.pursuer_method, &s.guide),
            "evader": {"method": s.evader_method.name(), "guide": evader_guide(s.evader_method, &s.evader_guide_law)},
            "rounds": rounds,
            "steps": report.steps,
        });
        out(&format!("{object}\n"))
    } else {
        let mut text = format!(
            "{}, {} self-play, pursuers {} against evader {}, {} rounds of {} episodes \
             per side, seed {} ({:.1} s)\n",
            s.name,
            s.solver.method_name(),
            method_label(s.pursuer_method, &s.guide),
            evader_label(s.evader_method, &s.evader_guide_law),
            s.rounds,
            s.episodes,
            a.seed,
            start.elapsed().as_secs_f64(),
        );
        for r in &report.rounds {
            let _ = write!(
                text,
                "round {} ({} members per side): payoff {:.1}, goal reached {:.0} %",
                r.round,
                r.members,
                r.payoff.payoff,
                100.0 * r.payoff.reached_goal
            );
            if let Some(meta) = &r.meta {
                let weights = |w: &[f64]| {
                    w.iter()
                        .map(|w| format!("{w:.2}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                };
                let _ = write!(
                    text,
                    ", weights pursuers [{}] evader [{}] (meta-game value {:.1})",
                    weights(&r.pursuer_weights),
                    weights(&r.evader_weights),
                    meta.value
                );
            }
            if let Some(x) = &r.exploitability {
                let _ = write!(
                    text,
                    ", exploitability {:.1} (best-response evader {:.1}, best-response \
                     pursuers {:.1})",
                    x.nash_conv, x.best_evader.payoff, x.best_pursuers.payoff
                );
            }
            text.push('\n');
        }
        out(&text)
    }
}

/// Training episodes of a population self-play run (members and best responses).
fn population_episodes(c: &sk_facl::FictitiousConfig) -> u64 {
    let members = 2 * c.rounds * c.episodes;
    let measured = if c.best_response_episodes == 0 {
        0
    } else if c.best_response_episodes == c.episodes {
        2 * c.best_response_episodes
    } else {
        2 * (c.rounds + 1) * c.best_response_episodes
    };
    (members + measured) as u64
}

/// Writes every member and the two final mixtures into `dir`.
fn save_mixtures(
    dir: &Path,
    report: &sk_facl::FictitiousReport<Agent, EvaderAgent>,
    s: &FictitiousSetup<'_>,
) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| format!("--save-dir {}: {e}", dir.display()))?;
    let last = report.rounds.last().ok_or("self-play ran no round")?;
    let mut members = Vec::new();
    for (k, (agent, &weight)) in report
        .pursuers
        .iter()
        .zip(&last.pursuer_weights)
        .enumerate()
    {
        let file = format!("pursuers-{k}.json");
        let path = dir.join(&file);
        TeamPolicy::of(agent, s.pursuer_method, s.pursuer_config)?
            .save(&path)
            .map_err(|e| write_error("--save-dir", &path, &e))?;
        members.push(sk_facl::MixtureMember {
            policy: file.into(),
            weight,
        });
    }
    let path = dir.join("pursuers.json");
    sk_facl::MixturePolicy::new(Side::Pursuers, members)
        .save(&path)
        .map_err(|e| write_error("--save-dir", &path, &e))?;
    let mut members = Vec::new();
    for (k, (agent, &weight)) in report.evaders.iter().zip(&last.evader_weights).enumerate() {
        let file = format!("evader-{k}.json");
        let path = dir.join(&file);
        EvaderPolicy::of(agent, s.evader_method, s.evader_config)?
            .save(&path)
            .map_err(|e| write_error("--save-dir", &path, &e))?;
        members.push(sk_facl::MixtureMember {
            policy: file.into(),
            weight,
        });
    }
    let path = dir.join("evader.json");
    sk_facl::MixturePolicy::new(Side::Evader, members)
        .save(&path)
        .map_err(|e| write_error("--save-dir", &path, &e))?;
    wrote(dir);
    Ok(())
}

fn run_knowledge(a: &TwoSidedArgs) -> Result<(), Failure> {
    use skfacl_bench_harness::duel_knowledge::{KnowledgeOptions, knowledge, knowledge_episodes};
    let options = if a.quick {
        KnowledgeOptions::quick(&a.out)
    } else {
        KnowledgeOptions::full(&a.out)
    };
    let bar = progress_bar(knowledge_episodes(&options), a.quiet, "knowledge");
    let start = Instant::now();
    let run = || knowledge(&options, &|n| bar.inc(n));
    let files = match a.threads {
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(usize::try_from(t)?)
            .build()?
            .install(run)?,
        None => run()?,
    };
    bar.finish_and_clear();
    wrote(&a.out);
    out(&format!(
        "wrote {} files to {} in {:.1} s\n{}\n",
        files.len(),
        a.out.display(),
        start.elapsed().as_secs_f64(),
        a.out.join("duel_knowledge.md").display()
    ))
}
