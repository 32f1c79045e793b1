//! `skfacl`: reproduce the SK-FACL paper, simulate and train single runs, print
//! learned rule tables and write scenario templates.

use clap::{Parser, Subcommand};
use limits::LIMITS_HELP;
use options::{SimulateArgs, TrainArgs};
use output::{OutputClosed, out};
use scenarios::{ScenarioArgs, run_scenario};
use single::{RulesArgs, run_rules, run_simulate, run_train};
use skfacl::report::guide_used;
use std::fmt::Write as _;
use std::io::Write as _;
use std::process::ExitCode;

mod checkpoints;
mod limits;
mod options;
mod output;
mod pool;
mod scenarios;
mod seed_list;
mod seeds;
mod single;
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
    /// OUT/runs/. A line listed by another version of skfacl is refused.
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
