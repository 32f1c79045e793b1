//! The commands of one run and one policy: `simulate`, `train` and `rules`.

use crate::checkpoints::{self, Trained};
use crate::limits::{Work, curve_bytes, evaluation_bytes, evaluations, product, trajectory_bytes};
use crate::options::{SimulateArgs, TrainArgs};
use crate::options::{method_label, method_of};
use crate::output::metrics_text;
use crate::output::{Failure, check_output_file, out, warn, write_trajectory};
use crate::scenarios::load_scenario;
use crate::seeds::{self, Learned, Report, SeedRun};
use crate::two_sided_cli;
use clap::Args;
use indicatif::ProgressBar;
use serde_json::Value;
use sk_facl::{
    Agent, AnyLearner, BatchRun, FaclBase, GuardParams, GuardReport, Guide, Method, Mode, Progress,
    TeamPolicy, TrainConfig, TrainReport, evaluate_with_trajectory, train, train_guarded,
    train_guarded_pursuit_batch, train_pursuit_batch,
};
use skfacl::report::team_rules;
use skfacl::report::{TrainSummary, simulate_json, train_json};
use skfacl_facl::Facl;
use skfacl_pursuit_game::PursuitGame;
use std::fmt::Write as _;
use std::path::PathBuf;

pub(crate) fn run_simulate(a: &SimulateArgs) -> Result<(), Failure> {
    if let Some(path) = &a.trajectory {
        check_output_file("--trajectory", path)?;
    }
    let (name, scenario, steps, source) = load_scenario(&a.game.scenario)?.into_parts();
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
            let (method, guide, config) = method_of(&a.game.method)?;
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

pub(crate) fn curve_csv(report: &TrainReport) -> String {
    let mut s = String::from("episode");
    let n = report.curve.miss.len();
    for i in 0..n {
        let _ = write!(s, ",p{i}_min_distance,p{i}_min_distance_exact");
    }
    s.push('\n');
    let episodes = report.curve.miss.first().map_or(0, Vec::len);
    for k in 0..episodes {
        let _ = write!(s, "{}", k + 1);
        for i in 0..n {
            let _ = write!(
                s,
                ",{},{}",
                report.curve.miss[i][k], report.curve.miss_exact[i][k]
            );
        }
        s.push('\n');
    }
    s
}

pub(crate) fn run_train(a: &TrainArgs) -> Result<(), Failure> {
    checkpoints::check_options(a, two_sided_cli::is_two_sided(a))?;
    if two_sided_cli::is_two_sided(a) {
        return two_sided_cli::run_train_two_sided(a);
    }
    let (name, scenario, steps, source) = load_scenario(&a.game.scenario)?.into_parts();
    let (method, guide, config) = method_of(&a.game.method)?;
    if !method.learns() && a.save.is_some() {
        return Err("--save: knowledge control (--method kc) learns nothing to save".into());
    }
    seeds::check_outputs(a)?;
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
    let what = match a.eval_every {
        Some(k) => format!("--episodes {} with --eval-every {k} ({source})", a.episodes),
        None => format!("--episodes {} ({source})", a.episodes),
    };
    seeds::check_work(a, work, &what)?;
    two_sided_cli::require_scripted_evader(&scenario, "--side evader or --opponent")?;
    let episodes = usize::try_from(a.episodes)?;
    let eval_every = a.eval_every.map(usize::try_from).transpose()?;
    let prepare = |seed| -> Result<(PursuitGame, Agent), Failure> {
        let game = PursuitGame::new(scenario.clone())?;
        Ok((game, config.build(method, guide, pursuers, seed)?))
    };
    let finish = |seed,
                  mut game: PursuitGame,
                  mut agent: Agent,
                  report: &TrainReport,
                  decision: Option<&GuardReport<AnyLearner>>|
     -> Result<SeedRun, Failure> {
        let (metrics, _) = evaluate_with_trajectory(&mut agent, &mut game, seed, Mode::Greedy)?;
        let evader = two_sided_cli::behaviour_name(&game.scenario().evader.behaviour);
        let curve = a.curve.as_ref().map(|_| curve_csv(report));
        let policy = match a.save {
            Some(_) => Some(Learned::Pursuers(TeamPolicy::of(&agent, method, config)?)),
            None => None,
        };
        let report = if a.json {
            let mut object = train_json(&TrainSummary {
                scenario: &name,
                method,
                guide: &guide,
                episodes,
                seed,
                report,
                metrics: &metrics,
                evaluations: a.eval_every.is_some(),
                guard: decision,
            });
            two_sided_cli::add_evader_json(&mut object, &metrics, evader);
            if a.eval_every.is_some() {
                object["evaluations"] =
                    two_sided_cli::evaluations_json(&report.evaluations, evader);
            }
            Report::Json(object)
        } else {
            let guard = decision.map_or(String::new(), |d| {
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
            Report::Text(format!(
                "{name}, {}, {episodes} episodes, seed {seed}: greedy evaluation\n{}{}{guard}",
                method_label(method, &guide),
                metrics_text(&metrics),
                two_sided_cli::evader_text(&metrics)
            ))
        };
        Ok(SeedRun {
            report,
            curve,
            policy,
        })
    };
    let train_config = |seed| TrainConfig {
        episodes,
        env_seed: seed,
        eval_every,
        eval_seed: seed,
    };
    // The seeds of a batch train together (their learners on shared lanes), each
    // with the bits it has alone; a team that cannot share lanes (knowledge
    // control learns nothing) trains seed by seed, as does a single seed.
    let train_batch = |batch: Vec<(u64, (PursuitGame, Agent))>, bar: &ProgressBar| {
        let (seeds, mut teams): (Vec<u64>, Vec<(PursuitGame, Agent)>) = batch.into_iter().unzip();
        let mut shows: Vec<_> = seeds.iter().map(|_| seeds::progress(bar)).collect();
        // One seed trains alone: the plain trainer is faster than a batch of one
        // (see docs/performance.md), with the same bits.
        // Checkpointed seeds train one by one (the bits of the batch, see above).
        if a.checkpoint.is_some() || a.resume_from.is_some() {
            return seeds
                .into_iter()
                .zip(teams)
                .map(|(seed, (mut game, mut agent))| {
                    let spec = checkpoints::spec(
                        &name,
                        &scenario,
                        (method, guide, config),
                        seed,
                        eval_every,
                        guard,
                    );
                    let (report, decision) = checkpoints::train_resumable(
                        a,
                        &spec,
                        episodes,
                        &mut game,
                        &mut agent,
                        seeds::progress(bar),
                    )?;
                    finish(seed, game, agent, &report, decision.as_ref())
                })
                .collect();
        }
        let batched = (seeds.len() > 1).then(|| {
            let mut runs: Vec<BatchRun<'_, Agent, PursuitGame>> = teams
                .iter_mut()
                .zip(&seeds)
                .map(|((game, agent), &seed)| BatchRun {
                    agent,
                    env: game,
                    config: train_config(seed),
                })
                .collect();
            let show = |r: usize, p: Progress| shows[r](p);
            match &guard {
                Some(g) => train_guarded_pursuit_batch(&mut runs, g, show).map(|results| {
                    results
                        .into_iter()
                        .map(|r| r.map(|(report, decision)| (report, Some(decision))))
                        .collect::<Vec<_>>()
                }),
                None => train_pursuit_batch(&mut runs, show).map(|results| {
                    results
                        .into_iter()
                        .map(|r| r.map(|report| (report, None)))
                        .collect()
                }),
            }
        });
        let trained: Vec<Result<Trained, sk_facl::Error>> = match batched {
            Some(Ok(trained)) => trained,
            None | Some(Err(_)) => teams
                .iter_mut()
                .zip(&seeds)
                .map(|((game, agent), &seed)| {
                    let mut show = seeds::progress(bar);
                    match &guard {
                        Some(g) => train_guarded(agent, game, &train_config(seed), g, &mut show)
                            .map(|(report, decision)| (report, Some(decision))),
                        None => train(agent, game, &train_config(seed), &mut show)
                            .map(|report| (report, None)),
                    }
                })
                .collect(),
        };
        seeds
            .into_iter()
            .zip(teams)
            .zip(trained)
            .map(|((seed, (game, agent)), trained)| {
                let (report, decision) = trained?;
                finish(seed, game, agent, &report, decision.as_ref())
            })
            .collect()
    };
    seeds::train_seed_batches(a, prepare, train_batch)
}

#[derive(Debug, Args)]
pub(crate) struct RulesArgs {
    /// A policy file (`skfacl train --save`).
    #[arg(long)]
    pub(crate) policy: PathBuf,
}

pub(crate) fn run_rules(a: &RulesArgs) -> Result<(), Failure> {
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
