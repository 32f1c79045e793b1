//! Options shared by several commands: the scenario, the method and its guide law,
//! the learning configuration.

use crate::output::{Failure, warn};
use crate::seed_list::{SeedList, parse_seed_list};
use clap::{Args, ValueEnum};
use sk_facl::Side;
use sk_facl::{FaclBase, Guide, LearningConfig, Method, apollonius};
use skfacl::report::guide_used;
use skfacl_apollonius::ProportionalNavigation;
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Preset {
    Case1,
    Case2,
    Case3,
    /// The two-sided game: Case 2 with a goal for the evader (docs/two-sided.md).
    Duel,
}

/// The readings of Delta v. Scenario files write them `estimate_own` and
/// `estimate_evader`; either spelling is accepted in both places.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Reading {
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
pub(crate) struct ScenarioChoice {
    /// A built-in scenario of the paper.
    #[arg(long, value_enum, conflicts_with = "scenario")]
    pub(crate) preset: Option<Preset>,
    /// A scenario file (TOML; `skfacl scenario --preset case2` writes a template); at
    /// most 10^7 steps per episode (horizon / dt).
    #[arg(long)]
    pub(crate) scenario: Option<PathBuf>,
    /// Speed error Delta v as a fraction of v_p (overrides the scenario's).
    #[arg(long)]
    pub(crate) dv: Option<f64>,
    /// Which speed Delta v perturbs (default: actuation).
    #[arg(long, value_enum)]
    pub(crate) dv_reading: Option<Reading>,
    /// Time step in seconds (overrides the scenario's); at most 10^7 steps per episode
    /// (horizon / dt).
    #[arg(long)]
    pub(crate) dt: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum MethodArg {
    /// Knowledge control: the guide law alone.
    Kc,
    /// Pure FACL (see --facl-base).
    Facl,
    /// SK-FACL: the guide law plus a FACL correction.
    SkFacl,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum GuideArg {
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
pub(crate) enum BaseArg {
    /// Line of sight (pure pursuit).
    Los,
    /// Absolute heading (zero base).
    Abs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ConfigArg {
    /// The paper's hyperparameters and reward (eq. 25).
    Paper,
    /// The project's default (best found; see docs/learning.md).
    Default,
}

#[derive(Debug, Args)]
pub(crate) struct MethodChoice {
    /// Method.
    #[arg(long, value_enum, default_value = "sk-facl")]
    pub(crate) method: MethodArg,
    /// Guide law of kc and sk-facl [default: apollonius]; pure FACL uses none (an
    /// error with --method facl).
    #[arg(long, value_enum)]
    pub(crate) guide: Option<GuideArg>,
    /// Base of pure FACL [default: los]; only with --method facl.
    #[arg(long, value_enum)]
    pub(crate) facl_base: Option<BaseArg>,
    /// Learning configuration [default: default]; knowledge control learns nothing
    /// and ignores it (with a warning).
    #[arg(long, value_enum)]
    pub(crate) config: Option<ConfigArg>,
}

/// The method, guide and configuration the flags ask for. A flag the method does not
/// use is an error (`--guide` with pure FACL, `--facl-base` without it), except
/// `--config` with knowledge control, which is harmless and only warned about.
pub(crate) fn method_of(choice: &MethodChoice) -> Result<(Method, Guide, LearningConfig), Failure> {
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

/// `sk-facl (apollonius)`, or `facl-abs` for pure FACL: a label names a guide only
/// where the method uses one.
pub(crate) fn method_label(method: Method, guide: &Guide) -> String {
    match guide_used(method, guide) {
        Some(g) => format!("{} ({g})", method.name()),
        None => method.name().to_owned(),
    }
}

/// A side of the two-sided game, on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum SideArg {
    /// The pursuers.
    Pursuers,
    /// The evader.
    Evader,
}

impl SideArg {
    pub(crate) fn side(self) -> Side {
        match self {
            SideArg::Pursuers => Side::Pursuers,
            SideArg::Evader => Side::Evader,
        }
    }
}

/// What `simulate` and `train` play: a scenario and the pursuers' method.
#[derive(Debug, Args)]
pub(crate) struct GameChoice {
    #[command(flatten)]
    pub(crate) scenario: ScenarioChoice,
    #[command(flatten)]
    pub(crate) method: MethodChoice,
}

#[derive(Debug, Args)]
pub(crate) struct SimulateArgs {
    #[command(flatten)]
    pub(crate) game: GameChoice,
    /// A policy saved by `skfacl train --save` (it defines method, guide and config,
    /// so --method, --guide, --facl-base and --config are errors with it). Without
    /// it a learning method runs untrained (a warning says so).
    #[arg(long, conflicts_with_all = ["method", "guide", "facl_base", "config"])]
    pub(crate) policy: Option<PathBuf>,
    /// Seed (exploration streams and random starts).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write the trajectory as CSV (a pipe or `/dev/stdout` is written in place; at
    /// most an estimated 2 GiB of recorded trajectory).
    #[arg(long)]
    pub(crate) trajectory: Option<PathBuf>,
    /// An evader policy saved by `skfacl train --side evader --save`: the evader then
    /// flies it instead of the scenario's scripted behaviour (a scenario with a goal,
    /// such as `--preset duel`).
    #[arg(long)]
    pub(crate) evader_policy: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub(crate) struct TrainArgs {
    #[command(flatten)]
    pub(crate) game: GameChoice,
    /// Training episodes (with the evaluations, within the limits of 10^10 simulated
    /// steps per command and an estimated 2 GiB of recorded curves).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) episodes: u64,
    /// Seed of the learners' exploration.
    #[arg(long, default_value_t = 0, conflicts_with = "seeds")]
    pub(crate) seed: u64,
    /// Train once per seed of LIST, in parallel, as many `--seed K` runs: `1-8`, `5`,
    /// `1,4,7`, `1-3,10-12` (each seed at most once, at most 10000; every run
    /// together within the limits). Reported in the order of the list: with --json
    /// one JSON array of the runs' objects. --save and --curve then name a folder
    /// (an existing one, or a path ending in `/`, created) that receives
    /// seed-K.json and seed-K.csv. A seed that fails does not stop the others: the
    /// files of the seeds that finished are written, nothing is printed, and the
    /// command fails naming every seed that failed.
    #[arg(long, value_name = "LIST", value_parser = parse_seed_list)]
    pub(crate) seeds: Option<SeedList>,
    /// Worker threads of --seeds (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
    pub(crate) threads: Option<u64>,
    /// Save the learned policy (JSON); with --seeds, a folder.
    #[arg(long)]
    pub(crate) save: Option<PathBuf>,
    /// Write the training curve (per-episode minimum distances) as CSV; with
    /// --seeds, a folder.
    #[arg(long)]
    pub(crate) curve: Option<PathBuf>,
    /// Greedy evaluation every N episodes (reported in the JSON `evaluations`).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) eval_every: Option<u64>,
    /// Deploy the policy as trained. By default a guard validates the policy every
    /// --guard-every episodes on --guard-episodes greedy episodes and deploys, per
    /// pursuer, the last one that was no worse than the untrained policy (for
    /// sk-facl: the guide alone; for pure FACL: its base).
    #[arg(long)]
    pub(crate) no_guard: bool,
    /// Validation period of the guard, in training episodes.
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) guard_every: u64,
    /// Greedy validation episodes per check of the guard (resets 2000000 + j).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub(crate) guard_episodes: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
    /// Which side of the two-sided game learns: the pursuers (the method's team) or
    /// the evader (--method sk-facl or facl; a scenario with a goal).
    #[arg(long, value_enum, default_value = "pursuers")]
    pub(crate) side: SideArg,
    /// The other side, frozen: for --side evader, `kc` (knowledge-control pursuers,
    /// the default) or a pursuers' policy file; for --side pursuers, an evader policy
    /// file (`skfacl train --side evader --save`) or `scripted` (the scenario's
    /// evader, the default).
    #[arg(long)]
    pub(crate) opponent: Option<String>,
    /// Save a checkpoint of the run (everything that determines the rest of it) to
    /// FILE every --checkpoint-every episodes and at the end, atomically; with
    /// --seeds, a folder that receives seed-K.json. A run stopped at any moment
    /// (even killed) and continued with --resume-from prints and saves the bytes of
    /// the run made in one go.
    #[arg(long, value_name = "FILE")]
    pub(crate) checkpoint: Option<PathBuf>,
    /// Episodes between two checkpoints (counted from the start of the run).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_CHECKPOINT_EVERY, requires = "checkpoint", value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) checkpoint_every: u64,
    /// Continue the run saved in FILE (a --checkpoint file of the same options; a
    /// larger --episodes continues further); with --seeds, a folder of seed-K.json,
    /// where a seed without a file starts from the beginning.
    #[arg(long, value_name = "FILE")]
    pub(crate) resume_from: Option<PathBuf>,
}

/// `--checkpoint-every`'s default.
pub(crate) const DEFAULT_CHECKPOINT_EVERY: u64 = 1000;
