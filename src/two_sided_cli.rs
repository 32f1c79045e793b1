//! The two-sided game on the command line: `simulate --evader-policy`,
//! `train --side evader | --opponent`, `selfplay` and `two-sided` (docs/two-sided.md).

use super::{
    BaseArg, ConfigArg, Failure, Loaded, MethodArg, MethodChoice, ScenarioChoice, SimulateArgs,
    TrainArgs, Work, check_output_file, check_output_folder, curve_bytes, evaluation_bytes,
    evaluations, guide_used, load_scenario, method_label, method_of, metrics_text, out, product,
    progress_bar, pursuers_json, warn, write_error, write_text, write_trajectory, wrote,
};
use clap::{Args, ValueEnum};
use serde_json::{Value, json};
use sk_facl::{
    Agent, Entry, EvaderAgent, EvaderLearningConfig, EvaderPolicy, FaclBase, Guide, LearningConfig,
    Method, Mode, SelfPlayConfig, Side, Team, TeamPolicy, TeamsReport, TrainConfig, apollonius,
    evaluate_teams, selfplay, train_teams,
};
use skfacl_facl::FaclParams;
use skfacl_pursuit_game::{
    BehaviourSpec, EpisodeMetrics, EvaderMetrics, Observation, PursuitGame, Scenario,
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
    /// SK-FACL: the goal-seeking guide plus a FACL correction.
    SkFacl,
    /// Pure FACL over the absolute base (its line-of-sight base, to the goal, is
    /// the goal-seeking guide of sk-facl).
    Facl,
}

#[derive(Debug, Args)]
pub(super) struct SelfplayArgs {
    #[command(flatten)]
    scenario: ScenarioChoice,
    /// The pursuers' method (their guide, base and configuration as for `train`).
    #[command(flatten)]
    method: MethodChoice,
    /// The evader's method.
    #[arg(long, value_enum, default_value = "sk-facl")]
    evader_method: EvaderMethodArg,
    /// Rounds of self-play.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    rounds: u64,
    /// Training episodes per round (every round together within the limit of 10^10
    /// simulated steps per command).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    episodes: u64,
    /// Seed of both sides' exploration (and of random starts).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The side that learns in the first round; the sides then take turns.
    #[arg(long, value_enum, default_value = "evader")]
    first: SideArg,
    /// Both sides learn in every round, instead of taking turns.
    #[arg(long, conflicts_with = "first")]
    simultaneous: bool,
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

#[derive(Debug, Args)]
pub(super) struct TwoSidedArgs {
    /// Output directory (two_sided.md, two_sided.json, figures/).
    #[arg(long, default_value = "results/two-sided")]
    out: PathBuf,
    /// Fewer episodes and seeds (a first look; what the tests run).
    #[arg(long)]
    quick: bool,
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
    if choice.guide.is_some() {
        return Err(
            "--guide: the evader's guide is goal seeking; --guide chooses the \
                    pursuers' law"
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
                            goal-seeking guide of --method sk-facl; pure FACL for the evader \
                            uses the absolute base"
                        .into(),
                );
            }
        },
    };
    if choice.facl_base.is_some() && !matches!(method, Method::Facl(_)) {
        return Err(format!(
            "--facl-base: only pure FACL (--method facl) has a base; --method {} uses the \
             goal-seeking guide",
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
    Ok((method, Guide::PurePursuit, config))
}

/// The label of the evader's method: `sk-facl (goal-seeking)`, `facl-abs`.
fn evader_label(method: Method) -> String {
    match evader_guide(method) {
        Some(g) => format!("{} ({g})", method.name()),
        None => method.name().to_owned(),
    }
}

fn evader_guide(method: Method) -> Option<&'static str> {
    match method {
        Method::Facl(_) => None,
        Method::KnowledgeControl | Method::SkFacl => Some("goal-seeking"),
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

fn load_evader(path: &Path, evader: usize, seed: u64) -> Result<(EvaderAgent, Method), Failure> {
    let policy = EvaderPolicy::load(path)?;
    let method = policy.method;
    Ok((policy.into_agent(evader, seed, path)?, method))
}

fn load_pursuers(
    path: &Path,
    pursuers: usize,
    seed: u64,
) -> Result<(Agent, Method, Guide), Failure> {
    let policy = TeamPolicy::load(path)?;
    let (method, guide) = (policy.method, policy.guide);
    Ok((policy.into_agent(pursuers, seed, path)?, method, guide))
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
    let (mut evader, evader_method) = load_evader(evader_path, pursuers, a.seed)?;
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
                config.build(method, guide, pursuers, a.seed)?,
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
            evader_label(evader_method),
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
            (agent, method, guide, Some(config))
        }
        Side::Evader => match opponent {
            None | Some("kc") => (
                knowledge_control(pursuers)?,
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
    let (mut evader_team, evader_method, evader_config) = match side {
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
            (agent, method, Some(config))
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
            let (agent, method) = load_evader(Path::new(path), pursuers, a.seed)?;
            (agent, method, None)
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
                TeamPolicy::of(&pursuer_team, pursuer_method, config)?.save(path)
            }
            (Side::Evader, _, Some(config)) => {
                EvaderPolicy::of(&evader_team, evader_method, config)?.save(path)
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
            object["guide"] = json!(evader_guide(evader_method));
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
            Side::Evader => format!("evader {}", evader_label(evader_method)),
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
    let Loaded {
        name,
        scenario,
        steps,
        source,
    } = load_scenario(&a.scenario)?;
    let pursuers = scenario.pursuers.len();
    let scenario = controlled(&scenario, "selfplay")?;
    for (option, path) in [
        ("--save-pursuers", &a.save_pursuers),
        ("--save-evader", &a.save_evader),
    ] {
        if let Some(path) = path {
            check_output_file(option, path)?;
        }
    }
    let rounds = u128::from(a.rounds);
    let episodes = product(&[rounds, u128::from(a.episodes)]);
    check_work(
        steps,
        pursuers + 1,
        episodes,
        rounds + 1,
        a.json,
        &format!(
            "--rounds {} with --episodes {} ({source})",
            a.rounds, a.episodes
        ),
    )?;
    let (pursuer_method, guide, pursuer_config) = method_of(&a.method)?;
    let evader_choice = MethodChoice {
        method: match a.evader_method {
            EvaderMethodArg::SkFacl => MethodArg::SkFacl,
            EvaderMethodArg::Facl => MethodArg::Facl,
        },
        guide: None,
        facl_base: None,
        config: a.method.config,
    };
    let (evader_method, evader_guide_law, evader_config) = evader_method_of(&evader_choice)?;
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
        rounds: usize::try_from(a.rounds)?,
        episodes: usize::try_from(a.episodes)?,
        env_seed: a.seed,
        eval_seed: a.seed,
        first: a.first.side(),
        simultaneous: a.simultaneous,
    };
    let bar = progress_bar(a.rounds.saturating_mul(a.episodes), a.quiet, "selfplay");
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
    if let Some(path) = &a.save_pursuers {
        TeamPolicy::of(&pursuer_team, pursuer_method, pursuer_config)?
            .save(path)
            .map_err(|e| write_error("--save-pursuers", path, &e))?;
        wrote(path);
    }
    if let Some(path) = &a.save_evader {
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
            "evader": {"method": evader_method.name(), "guide": evader_guide(evader_method)},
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
            evader_label(evader_method),
            a.rounds,
            a.episodes,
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
    let mut text = match evader_guide(method) {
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
