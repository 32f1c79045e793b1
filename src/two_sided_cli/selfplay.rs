//! `selfplay`: its options, and alternating self-play.

use super::{
    EvaderGuideArg, EvaderMethodArg, SelfplayArgs, SelfplayMethodArg, check_work, controlled,
    evader_guide, evader_label, evader_method_of, population::FictitiousSetup,
    population::Learners, population::run_population, pursuers_label, with_fields,
};
use crate::limits::product;
use crate::options::SideArg;
use crate::options::{GuideArg, MethodArg, MethodChoice, method_label, method_of};
use crate::output::{
    Failure, check_output_file, check_output_folder, out, progress_bar, write_error, wrote,
};
use crate::scenarios::load_scenario;
use serde_json::{Value, json};
use sk_facl::{EvaderPolicy, SelfPlayConfig, Side, Team, TeamPolicy, selfplay};
use skfacl_pursuit_game::{EpisodeMetrics, EvaderMetrics, Observation, PursuitGame};
use std::fmt::Write as _;
use std::time::Instant;

pub(crate) fn run_selfplay(a: &SelfplayArgs) -> Result<(), Failure> {
    let solver = match a.method {
        SelfplayMethodArg::Fictitious => Some(sk_facl::MetaSolver::Uniform),
        SelfplayMethodArg::Psro => Some(sk_facl::MetaSolver::Nash),
        SelfplayMethodArg::Alternating => None,
    };
    let population = solver.is_some();
    let (name, scenario, steps, source) = load_scenario(&a.scenario)?.into_parts();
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
                pursuer: Learners {
                    method: pursuer_method,
                    guide,
                    config: pursuer_config,
                },
                evader: Learners {
                    method: evader_method,
                    guide: evader_guide_law,
                    config: evader_config,
                },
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
                with_fields(
                    round_json(&r.metrics),
                    json!({
                        "round": r.round,
                        "side": side_name(r.side),
                        "training_payoff": r.training_payoff,
                    }),
                )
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
