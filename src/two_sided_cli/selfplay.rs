//! `selfplay`: its options, and alternating self-play.

use super::{
    EvaderGuideArg, EvaderMethodArg, SideArg, check_work, controlled, evader_guide, evader_label,
    evader_method_of, population::FictitiousSetup, population::run_population, pursuers_label,
};
use crate::{
    ConfigArg, Failure, GuideArg, Loaded, MethodArg, MethodChoice, ScenarioChoice,
    check_output_file, check_output_folder, load_scenario, method_label, method_of, out, product,
    progress_bar, write_error, wrote,
};
use clap::{Args, ValueEnum};
use serde_json::{Value, json};
use sk_facl::{EvaderPolicy, SelfPlayConfig, Side, Team, TeamPolicy, selfplay};
use skfacl_pursuit_game::{EpisodeMetrics, EvaderMetrics, Observation, PursuitGame};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// How self-play trains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum SelfplayMethodArg {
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
pub(crate) struct SelfplayArgs {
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

pub(crate) fn run_selfplay(a: &SelfplayArgs) -> Result<(), Failure> {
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
