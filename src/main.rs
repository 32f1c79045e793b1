//! `skfacl`: reproduce the SK-FACL paper, simulate and train single runs, print
//! learned rule tables and write scenario templates.

use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::{Value, json};
use sk_facl::{
    Agent, FaclBase, GuardParams, Guide, LearningConfig, Method, Mode, Progress, TeamPolicy,
    TrainConfig, TrainReport, apollonius, evaluate_with_trajectory, train, train_guarded,
};
use skfacl::report::{
    TrainSummary, guide_used, pursuers_json, simulate_json, team_rules, train_json,
};
use skfacl_apollonius::ProportionalNavigation;
use skfacl_bench_harness::atomic::{AtomicWriteError, write_atomic};
use skfacl_bench_harness::reproduce;
use skfacl_facl::Facl;
use skfacl_pursuit_game::{
    DvReading, EpisodeMetrics, Pose, PursuerMetrics, PursuitGame, Scenario, Trajectory,
    ValidScenario,
};
use std::error::Error as StdError;
use std::fmt::Write as _;
use std::io::{ErrorKind, IsTerminal, Write as _};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod sweeps;
mod turning_cli;

mod two_sided_cli;

/// Reproduce and extend "Accelerating Fuzzy Actor-Critic Learning via Suboptimal
/// Knowledge for a Multi-Agent Tracking Problem" (SK-FACL).
#[derive(Debug, Parser)]
#[command(name = "skfacl", version, about, long_about = None, after_help = LIMITS_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run every experiment of the paper's section 5 and write results and figures.
    Reproduce(sweeps::ReproduceArgs),
    /// Run one episode and report the minimum distances.
    Simulate(SimulateArgs),
    /// Train a method, report its greedy evaluation, optionally save the policy.
    Train(TrainArgs),
    /// Print a learned policy as readable fuzzy rules: what each input means, in its
    /// own units, and one rule per line.
    Rules(RulesArgs),
    /// Print (or write) a scenario as a TOML template to edit: every key explained
    /// with its default, unset keys and the other evader behaviours commented out.
    Scenario(ScenarioArgs),
    /// The paper-faithful pipeline under every reading of eq. (25): Case 2, paper
    /// hyperparameters, KC / SK-FACL / FACL at several checkpoints and seeds.
    Study(sweeps::StudyArgs),
    /// Random search over learning rates, exploration, discount, traces, reward and
    /// features, with the same budget for every method; writes a ranked table.
    Tune(sweeps::TuneArgs),
    /// SK-FACL's claims measured with the default configuration: convergence and
    /// stability, acceleration against pure FACL, Delta v = 0, generalisation.
    Claims(sweeps::ClaimsArgs),
    /// Print a sweep's independent runs as JSON lines, for `run-job` under a
    /// scheduler (xargs -P, GNU parallel, a Slurm job array).
    Jobs(sweeps::JobsArgs),
    /// Run the job line(s) of `skfacl jobs` on standard input; each result goes to
    /// OUT/runs/.
    RunJob(sweeps::RunJobArgs),
    /// Assemble a sweep's summaries and figures from the results in OUT/runs/.
    Collect(sweeps::CollectArgs),
    /// Self-play in the two-sided game (`--preset duel`): pursuers and evader learn in
    /// turns, each against the other's latest policy.
    Selfplay(two_sided_cli::SelfplayArgs),
    /// Play a pair of policies (or mixtures) of the two-sided game on held-out starts
    /// and report the mean payoff.
    Evaluate(two_sided_cli::EvaluateArgs),
    /// The measurements of the two-sided game (docs/two-sided.md): the learned
    /// evader, the pursuers retrained against it, self-play and a cross table.
    TwoSided(two_sided_cli::TwoSidedArgs),
    /// Learning against turning evaders: knowledge control, SK-FACL and pure FACL
    /// trained on random evader behaviours and compared on held-out ones; with
    /// --diagnose, the diagnosis on Case 3; with --tune, the tuning search.
    Turning(turning_cli::TurningArgs),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Preset {
    Case1,
    Case2,
    Case3,
    /// The two-sided game: Case 2 with a goal for the evader (docs/two-sided.md).
    Duel,
}

/// The readings of Delta v. Scenario files write them `estimate_own` and
/// `estimate_evader`; either spelling is accepted in both places.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Reading {
    /// The pursuer moves at (1 - dv) v_p but believes v_p.
    Actuation,
    /// The pursuer believes its speed is (1 + dv) v_p (also `estimate_own`).
    #[value(alias = "estimate_own")]
    EstimateOwn,
    /// The pursuer believes the evader's speed is v_e - dv v_p (also
    /// `estimate_evader`).
    #[value(alias = "estimate_evader")]
    EstimateEvader,
}

#[derive(Debug, Args)]
struct ScenarioChoice {
    /// A built-in scenario of the paper.
    #[arg(long, value_enum, conflicts_with = "scenario")]
    preset: Option<Preset>,
    /// A scenario file (TOML; `skfacl scenario --preset case2` writes a template); at
    /// most 10^7 steps per episode (horizon / dt).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Speed error Delta v as a fraction of v_p (overrides the scenario's).
    #[arg(long)]
    dv: Option<f64>,
    /// Which speed Delta v perturbs (default: actuation).
    #[arg(long, value_enum)]
    dv_reading: Option<Reading>,
    /// Time step in seconds (overrides the scenario's); at most 10^7 steps per episode
    /// (horizon / dt).
    #[arg(long)]
    dt: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MethodArg {
    /// Knowledge control: the guide law alone.
    Kc,
    /// Pure FACL (see --facl-base).
    Facl,
    /// SK-FACL: the guide law plus a FACL correction.
    SkFacl,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum GuideArg {
    Apollonius,
    PurePursuit,
    Parallel,
    Pn,
    /// The evader's law of the duel: to its goal, out of the pursuers' Apollonius
    /// discs (the evader's default; with --side evader).
    Evasion,
    /// A pursuers' law for an evader with a goal: the Apollonius intercept of the
    /// evader's course to its goal (the duel).
    GoalGuard,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum BaseArg {
    /// Line of sight (pure pursuit).
    Los,
    /// Absolute heading (zero base).
    Abs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ConfigArg {
    /// The paper's hyperparameters and reward (eq. 25).
    Paper,
    /// The project's default (best found; see docs/learning.md).
    Default,
}

#[derive(Debug, Args)]
struct MethodChoice {
    /// Method.
    #[arg(long, value_enum, default_value = "sk-facl")]
    method: MethodArg,
    /// Guide law of kc and sk-facl [default: apollonius]; pure FACL uses none (an
    /// error with --method facl).
    #[arg(long, value_enum)]
    guide: Option<GuideArg>,
    /// Base of pure FACL [default: los]; only with --method facl.
    #[arg(long, value_enum)]
    facl_base: Option<BaseArg>,
    /// Learning configuration [default: default]; knowledge control learns nothing
    /// and ignores it (with a warning).
    #[arg(long, value_enum)]
    config: Option<ConfigArg>,
}

#[derive(Debug, Args)]
struct SimulateArgs {
    #[command(flatten)]
    scenario: ScenarioChoice,
    #[command(flatten)]
    method: MethodChoice,
    /// A policy saved by `skfacl train --save` (it defines method, guide and config,
    /// so --method, --guide, --facl-base and --config are errors with it). Without
    /// it a learning method runs untrained (a warning says so).
    #[arg(long, conflicts_with_all = ["method", "guide", "facl_base", "config"])]
    policy: Option<PathBuf>,
    /// Seed (exploration streams and random starts).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Write the trajectory as CSV (a pipe or `/dev/stdout` is written in place; at
    /// most an estimated 2 GiB of recorded trajectory).
    #[arg(long)]
    trajectory: Option<PathBuf>,
    /// An evader policy saved by `skfacl train --side evader --save`: the evader then
    /// flies it instead of the scenario's scripted behaviour (a scenario with a goal,
    /// such as `--preset duel`).
    #[arg(long)]
    evader_policy: Option<PathBuf>,
}

#[derive(Debug, Args)]
struct TrainArgs {
    #[command(flatten)]
    scenario: ScenarioChoice,
    #[command(flatten)]
    method: MethodChoice,
    /// Training episodes (with the evaluations, within the limits of 10^10 simulated
    /// steps per command and an estimated 2 GiB of recorded curves).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    episodes: u64,
    /// Seed of the learners' exploration.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Save the learned policy (JSON).
    #[arg(long)]
    save: Option<PathBuf>,
    /// Write the training curve (per-episode minimum distances) as CSV.
    #[arg(long)]
    curve: Option<PathBuf>,
    /// Greedy evaluation every N episodes (reported in the JSON `evaluations`).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    eval_every: Option<u64>,
    /// Deploy the policy as trained. By default a guard validates the policy every
    /// --guard-every episodes on --guard-episodes greedy episodes and deploys, per
    /// pursuer, the last one that was no worse than the untrained policy (for
    /// sk-facl: the guide alone; for pure FACL: its base).
    #[arg(long)]
    no_guard: bool,
    /// Validation period of the guard, in training episodes.
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..))]
    guard_every: u64,
    /// Greedy validation episodes per check of the guard (resets 2000000 + j).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    guard_episodes: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Which side of the two-sided game learns: the pursuers (the method's team) or
    /// the evader (--method sk-facl or facl; a scenario with a goal).
    #[arg(long, value_enum, default_value = "pursuers")]
    side: two_sided_cli::SideArg,
    /// The other side, frozen: for --side evader, `kc` (knowledge-control pursuers,
    /// the default) or a pursuers' policy file; for --side pursuers, an evader policy
    /// file (`skfacl train --side evader --save`) or `scripted` (the scenario's
    /// evader, the default).
    #[arg(long)]
    opponent: Option<String>,
}

#[derive(Debug, Args)]
struct RulesArgs {
    /// A policy file (`skfacl train --save`).
    #[arg(long)]
    policy: PathBuf,
}

#[derive(Debug, Args)]
struct ScenarioArgs {
    /// Which built-in scenario.
    #[arg(long, value_enum, default_value = "case2")]
    preset: Preset,
    /// Write to this file (atomically) instead of standard output.
    #[arg(long)]
    out: Option<PathBuf>,
}

type Failure = Box<dyn StdError + Send + Sync>;

/// The limits and the broken-pipe rule, printed after `skfacl --help` (README.md,
/// "Limits and pipes", says the same).
const LIMITS_HELP: &str = "Limits, checked before any work starts: at most 10^7 steps per episode \
(horizon / dt), 10^10 simulated steps per command (training, evaluations, sweeps) and an \
estimated 2 GiB of recorded trajectories, curves and evaluations; beyond them a command \
fails with a one-line error naming the option. A closed standard output (`| head`) ends \
any command quietly with exit status 0.";

/// At most this many simulated steps per command, training, evaluations and sweeps
/// together: 14 to 33 times the defaults of `reproduce`, `study` and `claims`
/// (3-8 * 10^8 steps), roughly half an hour on 2 cores at the measured rate.
const MAX_TOTAL_STEPS: u128 = 10_000_000_000;

/// At most this much memory, estimated, for what a command records and keeps
/// (trajectories, learning curves, evaluations and their CSV or JSON text).
const MAX_RECORD_BYTES: u128 = 2 << 30;

/// Bytes of one number written as text: a shortest round-trip `f64` has at most
/// 24 characters, plus its separator.
const NUMBER_TEXT: u128 = 25;

/// Standard output, or a pipe named as an output file, was closed by its reader
/// (`skfacl rules ... | head`): the command ends quietly with status 0.
#[derive(Debug)]
struct OutputClosed;

impl std::fmt::Display for OutputClosed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("output closed by its reader")
    }
}

impl StdError for OutputClosed {}

/// A failed write: [`OutputClosed`] for a broken pipe, otherwise a message naming
/// `target`.
fn write_failure(e: &std::io::Error, target: &str) -> Failure {
    if e.kind() == ErrorKind::BrokenPipe {
        Box::new(OutputClosed)
    } else {
        format!("cannot write to {target}: {e}").into()
    }
}

/// Writes `text` to standard output. Unlike `print!`, a closed pipe does not panic:
/// it ends the command quietly through [`OutputClosed`].
fn out(text: &str) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(|e| write_failure(&e, "standard output"))
}

/// `a * b * ...`, saturating: the estimates compare with the limits, never wrap.
fn product(factors: &[u128]) -> u128 {
    factors.iter().fold(1, |acc, &f| acc.saturating_mul(f))
}

/// The work a command is asked for, summed before it starts.
#[derive(Debug, Default, Clone, Copy)]
struct Work {
    /// Simulated steps: training, evaluations, sweeps.
    steps: u128,
    /// Estimated bytes of what is recorded and kept.
    bytes: u128,
}

impl Work {
    fn add(&mut self, steps: u128, bytes: u128) {
        self.steps = self.steps.saturating_add(steps);
        self.bytes = self.bytes.saturating_add(bytes);
    }

    /// Refuses work beyond [`MAX_TOTAL_STEPS`] or [`MAX_RECORD_BYTES`]; `what` names
    /// the options that asked for it.
    fn check(self, what: &str) -> Result<(), Failure> {
        if self.steps > MAX_TOTAL_STEPS {
            return Err(format!(
                "{what}: asks for {:.1e} simulated steps; the limit is 1e10 steps per command",
                self.steps as f64
            )
            .into());
        }
        if self.bytes > MAX_RECORD_BYTES {
            return Err(format!(
                "{what}: would record an estimated {:.1} GiB; the limit is 2 GiB",
                self.bytes as f64 / f64::from(1u32 << 30)
            )
            .into());
        }
        Ok(())
    }
}

/// Estimated bytes of a recorded trajectory of `instants` instants, and of its CSV
/// text when `csv`.
fn trajectory_bytes(instants: u128, pursuers: usize, csv: bool) -> u128 {
    let agents = pursuers as u128 + 1;
    let record = std::mem::size_of::<f64>() as u128 + agents * std::mem::size_of::<Pose>() as u128;
    let text = if csv {
        NUMBER_TEXT * (1 + 3 * agents)
    } else {
        0
    };
    product(&[instants, record.saturating_add(text)])
}

/// Estimated bytes of one training episode's learning-curve entry (sampled and exact
/// minimum distance per pursuer), and of its CSV line when `csv`.
fn curve_bytes(pursuers: usize, csv: bool) -> u128 {
    let p = pursuers as u128;
    16 * p + if csv { NUMBER_TEXT * (1 + 2 * p) } else { 0 }
}

/// Estimated bytes of one periodic evaluation, and of its JSON text when `json`.
fn evaluation_bytes(pursuers: usize, json: bool) -> u128 {
    let p = pursuers as u128;
    64 + p * std::mem::size_of::<PursuerMetrics>() as u128
        + if json { p * 5 * (NUMBER_TEXT + 24) } else { 0 }
}

/// Periodic evaluations of a run of `episodes` evaluated every `every` (episode 0
/// included), none without a period.
fn evaluations(episodes: u128, every: Option<u128>) -> u128 {
    every.map_or(0, |k| episodes / k.max(1) + 1)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Reproduce(a) => sweeps::run_reproduce(&a),
        Command::Simulate(a) => run_simulate(&a),
        Command::Train(a) => run_train(&a),
        Command::Rules(a) => run_rules(&a),
        Command::Scenario(a) => run_scenario(&a),
        Command::Study(a) => sweeps::run_study(&a),
        Command::Tune(a) => sweeps::run_tune(&a),
        Command::Claims(a) => sweeps::run_claims(&a),
        Command::Jobs(a) => sweeps::run_jobs(&a),
        Command::RunJob(a) => sweeps::run_run_job(&a),
        Command::Collect(a) => sweeps::run_collect(&a),
        Command::Selfplay(a) => two_sided_cli::run_selfplay(&a),
        Command::Evaluate(a) => two_sided_cli::run_evaluate(&a),
        Command::TwoSided(a) => two_sided_cli::run_two_sided(&a),
        Command::Turning(a) => turning_cli::run_turning(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader took what it wanted (`| head`); like ripgrep, end quietly.
        Err(e) if e.is::<OutputClosed>() => ExitCode::SUCCESS,
        Err(e) => {
            let mut message = format!("error: {e}");
            let mut source = e.source();
            while let Some(s) = source {
                let text = s.to_string();
                if !message.contains(&text) {
                    let _ = write!(message, ": {text}");
                }
                source = s.source();
            }
            // Printed as it is: a TOML error's snippet (the line, a caret under the
            // offending value) only reads right on its own lines.
            let message = message.trim_end();
            // A closed standard error leaves nothing to report to.
            let _ = writeln!(std::io::stderr().lock(), "{message}");
            ExitCode::FAILURE
        }
    }
}

fn progress_bar(total: u64, quiet: bool, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(total);
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    if let Ok(style) = ProgressStyle::with_template(
        "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} episodes (eta {eta})",
    ) {
        bar.set_style(style);
    }
    bar.set_message(what.to_owned());
    bar
}

/// A checked scenario ready to run, with its name.
#[derive(Debug)]
struct Loaded {
    name: String,
    scenario: ValidScenario,
    /// Steps of an episode that runs to the horizon (at most
    /// [`MAX_EPISODE_STEPS`](skfacl_pursuit_game::MAX_EPISODE_STEPS)).
    steps: u128,
    /// The options that set the episode length, for an error message.
    source: String,
}

/// The scenario the options ask for: the file or preset, then `--dv`,
/// `--dv-reading` and `--dt`, checked once. An error names the option its value
/// came from.
fn load_scenario(choice: &ScenarioChoice) -> Result<Loaded, Failure> {
    let (name, origin, mut scenario) = match (&choice.scenario, choice.preset) {
        (Some(path), _) => {
            let origin = format!("--scenario {}", path.display());
            let scenario = Scenario::load(path).map_err(|e| {
                let text = sk_facl::Report(&e).to_string();
                // An I/O error names the file already.
                if text.starts_with(&path.display().to_string()) {
                    format!("--scenario {text}")
                } else {
                    format!("{origin}: {text}")
                }
            })?;
            (path.display().to_string(), origin, scenario)
        }
        (None, preset) => {
            let preset = preset.unwrap_or(Preset::Case2);
            let name = match preset {
                Preset::Case1 => "case1",
                Preset::Case2 => "case2",
                Preset::Case3 => "case3",
                Preset::Duel => "duel",
            };
            (
                name.to_owned(),
                format!("--preset {name}"),
                Scenario::preset(name)?,
            )
        }
    };
    if choice.dv.is_some() || choice.dv_reading.is_some() {
        let reading = match choice.dv_reading {
            Some(Reading::Actuation) => DvReading::Actuation,
            Some(Reading::EstimateOwn) => DvReading::EstimateOwn,
            Some(Reading::EstimateEvader) => DvReading::EstimateEvader,
            None => scenario.delta_v.reading,
        };
        let fraction = choice.dv.unwrap_or(scenario.delta_v.fraction);
        scenario = scenario.with_speed_error(reading, fraction);
    }
    if let Some(dt) = choice.dt {
        scenario = scenario.with_dt(dt);
    }
    let scenario = scenario
        .check()
        .map_err(|e| format!("{}: {e}", blame(&e, choice, &origin)))?;
    let source = match choice.dt {
        Some(dt) => format!("--dt {dt}"),
        None => origin,
    };
    let steps = scenario.num_steps() as u128;
    Ok(Loaded {
        name,
        scenario,
        steps,
        source,
    })
}

/// Steps per episode of `scenario`, after the scenario's own check (which refuses
/// more than [`MAX_EPISODE_STEPS`]: an episode of 10^12 steps would run for days and
/// its recorded trajectory would not fit in memory); `source` names where the
/// scenario came from.
fn episode_steps(scenario: &Scenario, source: &str) -> Result<u128, Failure> {
    let valid = scenario
        .check()
        .map_err(|e| Failure::from(format!("{source}: {e}")))?;
    Ok(valid.num_steps() as u128)
}

/// The options a failed scenario check is due to: `--dt` for the step and the
/// episode length, `--dv` / `--dv-reading` for the speed error and the speeds it
/// resolves to, when given; otherwise the file or preset (`origin`).
fn blame(error: &skfacl_pursuit_game::Error, choice: &ScenarioChoice, origin: &str) -> String {
    use skfacl_pursuit_game::Error as E;
    let field = match error {
        E::NotFinite { field, .. }
        | E::NotPositive { field, .. }
        | E::Negative { field, .. }
        | E::OutOfRange { field, .. } => field.as_str(),
        E::HorizonShorterThanStep { .. } | E::TooManySteps { .. } => "dt",
        _ => "",
    };
    let mut speed_options = Vec::new();
    if let Some(dv) = choice.dv {
        speed_options.push(format!("--dv {dv}"));
    }
    if let Some(reading) = choice.dv_reading
        && let Some(value) = reading.to_possible_value()
    {
        speed_options.push(format!("--dv-reading {}", value.get_name()));
    }
    match (field, choice.dt, choice.dv) {
        ("dt", Some(dt), _) => format!("--dt {dt}"),
        ("delta_v.fraction", _, Some(dv)) => format!("--dv {dv}"),
        (f, _, _) if f.ends_with("_speed") && !speed_options.is_empty() => {
            format!("{origin} with {}", speed_options.join(" "))
        }
        _ => origin.to_owned(),
    }
}

/// The method, guide and configuration the flags ask for. A flag the method does not
/// use is an error (`--guide` with pure FACL, `--facl-base` without it), except
/// `--config` with knowledge control, which is harmless and only warned about.
fn method_of(choice: &MethodChoice) -> Result<(Method, Guide, LearningConfig), Failure> {
    let method = match choice.method {
        MethodArg::Kc => Method::KnowledgeControl,
        MethodArg::SkFacl => Method::SkFacl,
        MethodArg::Facl => Method::Facl(match choice.facl_base.unwrap_or(BaseArg::Los) {
            BaseArg::Los => FaclBase::LineOfSight,
            BaseArg::Abs => FaclBase::Absolute,
        }),
    };
    if let (Method::Facl(_), Some(_)) = (method, choice.guide) {
        return Err(
            "--guide: pure FACL (--method facl) uses no guide law; its base is --facl-base".into(),
        );
    }
    if choice.facl_base.is_some() && !matches!(method, Method::Facl(_)) {
        return Err(format!(
            "--facl-base: only pure FACL (--method facl) has a base; --method {} uses --guide",
            method.name()
        )
        .into());
    }
    if choice.config.is_some() && !method.learns() {
        warn(
            "--config: knowledge control (--method kc) learns nothing; the configuration is not used",
        );
    }
    let guide = match choice.guide.unwrap_or(GuideArg::Apollonius) {
        GuideArg::Apollonius => apollonius(),
        GuideArg::PurePursuit => Guide::PurePursuit,
        GuideArg::Parallel => Guide::Parallel,
        GuideArg::Pn => Guide::Proportional(ProportionalNavigation::new(3.0)?),
        GuideArg::GoalGuard => Guide::GoalGuard(skfacl_apollonius::GoalGuard::default()),
        GuideArg::Evasion => {
            return Err(
                "--guide evasion: the evasion law is the evader's (the duel's \
                        `train --side evader`); the pursuers' laws are apollonius, \
                        pure-pursuit, parallel and pn"
                    .into(),
            );
        }
    };
    let config = match choice.config.unwrap_or(ConfigArg::Default) {
        ConfigArg::Paper => LearningConfig::paper(),
        ConfigArg::Default => LearningConfig::project_default(),
    };
    Ok((method, guide, config))
}

fn metrics_text(m: &EpisodeMetrics) -> String {
    let mut text = String::new();
    for (i, p) in m.pursuers.iter().enumerate() {
        let capture = p
            .captured_at
            .map_or(String::new(), |t| format!(", captured at {t:.1} s"));
        let _ = writeln!(
            text,
            "P{i}: min distance {:.1} at t = {:.1} s (exact closest approach {:.1} at {:.2} s){capture}",
            p.min_distance, p.time_of_min, p.min_distance_exact, p.time_of_min_exact
        );
    }
    text
}

/// Writes `simulate --trajectory`'s CSV of a greedy episode, if it was asked for.
fn write_trajectory(path: Option<&Path>, trajectory: &Trajectory) -> Result<(), Failure> {
    match path {
        Some(path) => write_text("--trajectory", path, &reproduce::trajectory_csv(trajectory)),
        None => Ok(()),
    }
}

/// Writes `text` to `path`, the value of `option`, and reports it on stderr.
fn write_text(option: &str, path: &Path, text: &str) -> Result<(), Failure> {
    // A pipe, a terminal or a device (`--trajectory /dev/stdout`) is written in
    // place: an atomic replacement would rename a regular file over it (or fail to
    // create its temporary file in /dev).
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .and_then(|mut f| f.write_all(text.as_bytes()))
            .map_err(|e| write_error(option, path, &e))?;
    } else {
        write_atomic(path, text.as_bytes()).map_err(|e| write_error(option, path, &e))?;
    }
    wrote(path);
    Ok(())
}

/// A failed write of `path`, the value of `option`: [`OutputClosed`] for a broken
/// pipe, otherwise a message naming the option and the user's path with the
/// operating system's reason, never the atomic writer's temporary file.
fn write_error(option: &str, path: &Path, error: &(dyn StdError + 'static)) -> Failure {
    let mut cause = Some(error);
    while let Some(c) = cause {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            if io.kind() == ErrorKind::BrokenPipe {
                return Box::new(OutputClosed);
            }
            let reason = match AtomicWriteError::of(io).and_then(StdError::source) {
                Some(os) => os.to_string(),
                None => io.to_string(),
            };
            return format!("{option} {}: cannot write: {reason}", path.display()).into();
        }
        cause = c.source();
    }
    format!("{option} {}: cannot write: {error}", path.display()).into()
}

/// Reports a written file or folder on stderr (stdout stays the command's result).
fn wrote(path: &Path) {
    let _ = writeln!(std::io::stderr().lock(), "wrote {}", path.display());
}

/// A one-line warning on stderr: a flag that changes nothing, or a result that is
/// not what the flags may suggest.
fn warn(message: &str) {
    let _ = writeln!(std::io::stderr().lock(), "warning: {message}");
}

/// Checks, before any work, that the atomic writer can create `path`, the value of
/// `option`: its folder exists and is writable (probed with a file created and
/// removed at once). A pipe or device is written in place and not probed.
fn check_output_file(option: &str, path: &Path) -> Result<(), Failure> {
    let shown = path.display();
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => return Err(format!("{option} {shown}: is a folder").into()),
        Ok(m) if !m.is_file() => return Ok(()),
        _ => {}
    }
    if path.file_name().is_none() {
        return Err(format!("{option} {shown}: names no file").into());
    }
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    match std::fs::metadata(folder) {
        Ok(m) if m.is_dir() => probe_folder(option, path, folder),
        Ok(_) => Err(format!("{option} {shown}: {} is not a folder", folder.display()).into()),
        Err(e) if e.kind() == ErrorKind::NotFound => Err(format!(
            "{option} {shown}: the folder {} does not exist (create it first)",
            folder.display()
        )
        .into()),
        Err(e) => Err(format!("{option} {shown}: {}: {e}", folder.display()).into()),
    }
}

/// Checks, before any work, that the folder `dir`, the value of `option`, exists
/// and is writable, or can be created: its nearest existing ancestor is a writable
/// folder. Nothing is created here, so a refused command leaves nothing behind.
fn check_output_folder(option: &str, dir: &Path) -> Result<(), Failure> {
    for ancestor in dir.ancestors() {
        let ancestor = if ancestor.as_os_str().is_empty() {
            Path::new(".")
        } else {
            ancestor
        };
        match std::fs::metadata(ancestor) {
            Ok(m) if m.is_dir() => return probe_folder(option, dir, ancestor),
            Ok(_) => {
                return Err(format!(
                    "{option} {}: {} is a file, not a folder",
                    dir.display(),
                    ancestor.display()
                )
                .into());
            }
            Err(_) => {}
        }
    }
    Ok(())
}

/// Creates and removes a probe file in `folder` for the output `path` of `option`.
fn probe_folder(option: &str, path: &Path, folder: &Path) -> Result<(), Failure> {
    let probe = folder.join(format!(".skfacl-write-check-{}.tmp", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(file) => {
            drop(file);
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) if e.kind() == ErrorKind::AlreadyExists => Ok(()),
        Err(e) => Err(format!(
            "{option} {}: cannot write in {}: {e}",
            path.display(),
            folder.display()
        )
        .into()),
    }
}

fn run_simulate(a: &SimulateArgs) -> Result<(), Failure> {
    if let Some(path) = &a.trajectory {
        check_output_file("--trajectory", path)?;
    }
    let Loaded {
        name,
        scenario,
        steps,
        source,
    } = load_scenario(&a.scenario)?;
    let pursuers = scenario.pursuers.len();
    // The greedy episode is always recorded; its CSV only with --trajectory.
    Work {
        steps,
        bytes: trajectory_bytes(steps + 1, pursuers, a.trajectory.is_some()),
    }
    .check(&match &a.trajectory {
        Some(path) => format!("--trajectory {} ({source})", path.display()),
        None => source,
    })?;
    if a.evader_policy.is_some() {
        return two_sided_cli::run_simulate_two_sided(a, &name, &scenario);
    }
    two_sided_cli::require_scripted_evader(&scenario, "--evader-policy")?;
    let mut game = PursuitGame::new(scenario)?;
    let (mut agent, method, guide): (Agent, Method, Guide) = match &a.policy {
        Some(path) => {
            // A policy or a mixture file: the member the episode's seed draws.
            let loaded = sk_facl::load_pursuers(path, pursuers, a.seed)?;
            let member = loaded.mixture.draw(a.seed);
            let agent = loaded.mixture.members()[member].clone();
            (agent, loaded.method, loaded.guide)
        }
        None => {
            let (method, guide, config) = method_of(&a.method)?;
            let base = match method {
                Method::KnowledgeControl => None,
                Method::SkFacl => Some("knowledge control (--method kc)"),
                Method::Facl(FaclBase::LineOfSight) => Some("its base law (line of sight)"),
                Method::Facl(FaclBase::Absolute) => Some("its base law (zero heading)"),
            };
            if let Some(base) = base {
                warn(&format!(
                    "no --policy: the {} learner is untrained, so the result equals {base}; \
                     train one with `skfacl train --save`",
                    method.name()
                ));
            }
            (
                config.build(method, guide, pursuers, a.seed)?,
                method,
                guide,
            )
        }
    };
    let (metrics, trajectory) =
        evaluate_with_trajectory(&mut agent, &mut game, a.seed, Mode::Greedy)?;
    let evader = two_sided_cli::behaviour_name(&game.scenario().evader.behaviour);
    write_trajectory(a.trajectory.as_deref(), &trajectory)?;
    if a.json {
        let mut object = simulate_json(&name, method, &guide, &metrics);
        two_sided_cli::add_evader_json(&mut object, &metrics, evader);
        out(&format!("{object}\n"))
    } else {
        out(&format!(
            "{name}, {}\n{}{}",
            method_label(method, &guide),
            metrics_text(&metrics),
            two_sided_cli::evader_text(&metrics)
        ))
    }
}

/// `sk-facl (apollonius)`, or `facl-abs` for pure FACL: a label names a guide only
/// where the method uses one.
fn method_label(method: Method, guide: &Guide) -> String {
    match guide_used(method, guide) {
        Some(g) => format!("{} ({g})", method.name()),
        None => method.name().to_owned(),
    }
}

fn curve_csv(report: &TrainReport) -> String {
    let mut s = String::from("episode");
    let n = report.curve.min_distance.len();
    for i in 0..n {
        let _ = write!(s, ",p{i}_min_distance,p{i}_min_distance_exact");
    }
    s.push('\n');
    let episodes = report.curve.min_distance.first().map_or(0, Vec::len);
    for k in 0..episodes {
        let _ = write!(s, "{}", k + 1);
        for i in 0..n {
            let _ = write!(
                s,
                ",{},{}",
                report.curve.min_distance[i][k], report.curve.min_distance_exact[i][k]
            );
        }
        s.push('\n');
    }
    s
}

fn run_train(a: &TrainArgs) -> Result<(), Failure> {
    if two_sided_cli::is_two_sided(a) {
        return two_sided_cli::run_train_two_sided(a);
    }
    let Loaded {
        name,
        scenario,
        steps,
        source,
    } = load_scenario(&a.scenario)?;
    let (method, guide, config) = method_of(&a.method)?;
    if !method.learns() && a.save.is_some() {
        return Err("--save: knowledge control (--method kc) learns nothing to save".into());
    }
    // Before the training, which may run for minutes: a run is not lost to a
    // folder that does not exist.
    if let Some(path) = &a.save {
        check_output_file("--save", path)?;
    }
    if let Some(path) = &a.curve {
        check_output_file("--curve", path)?;
    }
    if a.eval_every.is_some() && !a.json {
        warn("--eval-every: the periodic evaluations are reported only with --json");
    }
    let pursuers = scenario.pursuers.len();
    // The final greedy evaluation records its trajectory.
    Work {
        steps: 0,
        bytes: trajectory_bytes(steps + 1, pursuers, false),
    }
    .check(&source)?;
    let episodes = u128::from(a.episodes);
    let evals = evaluations(episodes, a.eval_every.map(u128::from));
    let guard = (!a.no_guard && method.learns()).then(|| GuardParams {
        every: usize::try_from(a.guard_every).unwrap_or(usize::MAX),
        episodes: usize::try_from(a.guard_episodes).unwrap_or(usize::MAX),
        ..GuardParams::default()
    });
    let validations = guard.map_or(0, |g| {
        g.max_validation_episodes(usize::try_from(a.episodes).unwrap_or(usize::MAX), pursuers)
    });
    let mut work = Work::default();
    work.add(
        product(&[episodes + evals + validations + 1, steps]),
        product(&[episodes, curve_bytes(pursuers, a.curve.is_some())])
            .saturating_add(product(&[evals, evaluation_bytes(pursuers, a.json)])),
    );
    work.check(&match a.eval_every {
        Some(k) => format!("--episodes {} with --eval-every {k} ({source})", a.episodes),
        None => format!("--episodes {} ({source})", a.episodes),
    })?;
    two_sided_cli::require_scripted_evader(&scenario, "--side evader or --opponent")?;
    let mut game = PursuitGame::new(scenario)?;
    let mut agent = config.build(method, guide, pursuers, a.seed)?;
    let episodes = usize::try_from(a.episodes)?;
    let train_config = TrainConfig {
        episodes,
        env_seed: a.seed,
        eval_every: a.eval_every.map(usize::try_from).transpose()?,
        eval_seed: a.seed,
    };
    let bar = progress_bar(a.episodes, a.quiet, "train");
    let mut show = |p: Progress| {
        if p.done.is_multiple_of(100) || p.done == p.total {
            bar.set_position(p.done as u64);
        }
    };
    let (report, decision) = match &guard {
        Some(g) => {
            let (report, decision) =
                train_guarded(&mut agent, &mut game, &train_config, g, &mut show)?;
            (report, Some(decision))
        }
        None => (
            train(&mut agent, &mut game, &train_config, &mut show)?,
            None,
        ),
    };
    bar.finish_and_clear();
    let (metrics, _) = evaluate_with_trajectory(&mut agent, &mut game, a.seed, Mode::Greedy)?;
    let evader = two_sided_cli::behaviour_name(&game.scenario().evader.behaviour);
    if let Some(path) = &a.curve {
        write_text("--curve", path, &curve_csv(&report))?;
    }
    if let Some(path) = &a.save {
        TeamPolicy::of(&agent, method, config)?
            .save(path)
            .map_err(|e| write_error("--save", path, &e))?;
        wrote(path);
    }
    if a.json {
        let mut object = train_json(&TrainSummary {
            scenario: &name,
            method,
            guide: &guide,
            episodes,
            seed: a.seed,
            report: &report,
            metrics: &metrics,
            evaluations: a.eval_every.is_some(),
            guard: decision.as_ref(),
        });
        two_sided_cli::add_evader_json(&mut object, &metrics, evader);
        if a.eval_every.is_some() {
            object["evaluations"] = Value::Array(
                report
                    .evaluations
                    .iter()
                    .map(|e| {
                        let mut entry =
                            json!({"episode": e.episode, "pursuers": pursuers_json(&e.metrics)});
                        two_sided_cli::add_evader_json(&mut entry, &e.metrics, evader);
                        entry
                    })
                    .collect(),
            );
        }
        out(&format!("{object}\n"))
    } else {
        let guard = decision.as_ref().map_or(String::new(), |d| {
            let from: Vec<String> = d
                .deployed_from
                .iter()
                .enumerate()
                .map(|(i, &e)| match e {
                    0 => format!("P{i} untrained (the trained policy was worse)"),
                    e => format!("P{i} from episode {e}"),
                })
                .collect();
            format!(
                "guard ({} validation episodes): {}\n",
                d.validation_episodes,
                from.join(", ")
            )
        });
        out(&format!(
            "{name}, {}, {episodes} episodes, seed {}: greedy evaluation\n{}{}{guard}",
            method_label(method, &guide),
            a.seed,
            metrics_text(&metrics),
            two_sided_cli::evader_text(&metrics)
        ))
    }
}

fn run_rules(a: &RulesArgs) -> Result<(), Failure> {
    let text = std::fs::read_to_string(&a.policy)
        .map_err(|e| format!("cannot read `{}`: {e}", a.policy.display()))?;
    let format = serde_json::from_str::<Value>(&text)
        .map_err(|e| format!("`{}` is not JSON: {e}", a.policy.display()))?
        .get("format")
        .and_then(Value::as_str)
        .map(str::to_owned);
    if format.as_deref() == Some(skfacl_facl::POLICY_FORMAT) {
        let facl = Facl::load(&a.policy, None)?;
        return out(&facl.rule_table());
    }
    if two_sided_cli::is_evader_policy(&text) {
        return two_sided_cli::evader_rules(&a.policy);
    }
    let policy = TeamPolicy::load(&a.policy)?;
    out(&team_rules(policy, &a.policy)?)
}

fn run_scenario(a: &ScenarioArgs) -> Result<(), Failure> {
    let scenario = match a.preset {
        Preset::Case1 => Scenario::case1(),
        Preset::Case2 => Scenario::case2(),
        Preset::Case3 => Scenario::case3(),
        Preset::Duel => Scenario::duel(),
    };
    let text = scenario.to_toml()?;
    match &a.out {
        Some(path) => {
            check_output_file("--out", path)?;
            write_text("--out", path, &text)
        }
        None => out(&text),
    }
}
