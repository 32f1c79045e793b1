//! `train --side evader` and `train --opponent`: one side learns against the other.

use super::{
    add_evader_json, controlled, evader_guide, evader_label, evader_method_of, evader_text,
    evaluations_json, knowledge_control, load_team, teams_work,
};
use crate::limits::evaluations;
use crate::options::TrainArgs;
use crate::options::{method_label, method_of};
use crate::output::Failure;
use crate::output::metrics_text;
use crate::scenarios::load_scenario;
use crate::seeds::{Learned, Report, SeedRun, check_outputs, check_work, progress, train_seeds};
use indicatif::ProgressBar;
use skfacl::report::{guide_used, pursuers_json};

use serde_json::json;
use sk_facl::{
    Agent, Entry, EvaderAgent, EvaderLearningConfig, EvaderPolicy, Guide, LearningConfig, Method,
    Mixture, Mode, Side, TeamPolicy, TeamsReport, TrainConfig, apollonius, evaluate_teams,
    train_teams,
};
use skfacl_pursuit_game::{PursuitGame, Scenario};
use std::fmt::Write as _;
use std::path::Path;

/// CSV of one team's training curve and the payoff: `episode`, the team's misses
/// (`p0_...` for pursuers, `evader_...` for the evader), `payoff`.
pub(crate) fn teams_curve_csv(report: &TeamsReport, team: usize, side: Side) -> String {
    let mut s = String::from("episode");
    let Some(curve) = report.curves.get(team) else {
        return s;
    };
    let n = curve.miss.len();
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
            let _ = write!(s, ",{},{}", curve.miss[i][k], curve.miss_exact[i][k]);
        }
        let _ = writeln!(s, ",{payoff}");
    }
    s
}

pub(crate) fn run_train_two_sided(a: &TrainArgs) -> Result<(), Failure> {
    let (name, scenario, steps, source) = load_scenario(&a.game.scenario)?.into_parts();
    let pursuers = scenario.pursuers.len();
    let side = a.side.side();
    let option = match side {
        Side::Evader => "--side evader",
        Side::Pursuers => "--opponent",
    };
    let scenario = controlled(&scenario, option)?;
    check_outputs(a)?;
    let episodes = u128::from(a.episodes);
    let evals = evaluations(episodes, a.eval_every.map(u128::from));
    check_work(
        a,
        teams_work(steps, pursuers + 1, episodes, evals + 1, a.json),
        &format!("--episodes {} ({source})", a.episodes),
    )?;
    let episodes = usize::try_from(a.episodes)?;
    let eval_every = a.eval_every.map(usize::try_from).transpose()?;
    let opponent = a.opponent.as_deref();
    // Read once: the method flags may warn.
    let learning = match side {
        Side::Pursuers => Some(method_of(&a.game.method)?),
        Side::Evader => None,
    };
    let prepare = |seed| prepare_teams(a, learning.as_ref(), &scenario, pursuers, seed);
    let train_one = |seed, mut t: Teams, bar: &ProgressBar| {
        let (pursuer_mode, evader_mode) = match side {
            Side::Pursuers => (Mode::Train, Mode::Greedy),
            Side::Evader => (Mode::Greedy, Mode::Train),
        };
        let mut teams = [
            Entry {
                team: &mut t.pursuer_team,
                mode: pursuer_mode,
            },
            Entry {
                team: &mut t.evader_team,
                mode: evader_mode,
            },
        ];
        let train_config = TrainConfig {
            episodes,
            env_seed: seed,
            eval_every,
            eval_seed: seed,
        };
        let report = train_teams(&mut t.game, &mut teams, &train_config, progress(bar))?;
        let metrics = evaluate_teams(&mut t.game, &mut teams, seed)?;
        let curve = a.curve.as_ref().map(|_| {
            let team = usize::from(side == Side::Evader);
            teams_curve_csv(&report, team, side)
        });
        let policy =
            match (&a.save, side, t.pursuer_config, t.evader_config) {
                (None, ..) => None,
                (Some(_), Side::Pursuers, Some(config), _) => Some(Learned::Pursuers(
                    TeamPolicy::of(&t.pursuer_team.members()[0], t.pursuer_method, config)?,
                )),
                (Some(_), Side::Evader, _, Some(config)) => Some(Learned::Evader(
                    EvaderPolicy::of(&t.evader_team.members()[0], t.evader_method, config)?,
                )),
                _ => None,
            };
        let opponent_name = match (side, opponent) {
            (Side::Evader, None) => "kc".to_owned(),
            (_, Some(o)) => o.to_owned(),
            (Side::Pursuers, None) => "scripted".to_owned(),
        };
        let report = if a.json {
            let mut object = json!({
                "scenario": name,
                "side": side.name(),
                "opponent": opponent_name,
                "method": t.pursuer_method.name(),
                "guide": guide_used(t.pursuer_method, &t.guide),
                "episodes": train_config.episodes,
                "steps": report.steps,
                "seed": seed,
                "pursuers": pursuers_json(&metrics),
            });
            if side == Side::Evader {
                object["method"] = json!(t.evader_method.name());
                object["guide"] = json!(evader_guide(t.evader_method, &t.evader_guide_law));
                object["pursuers_method"] = json!(t.pursuer_method.name());
            }
            add_evader_json(&mut object, &metrics, t.evader_method.name());
            if a.eval_every.is_some() {
                object["evaluations"] =
                    evaluations_json(&report.evaluations, t.evader_method.name());
            }
            Report::Json(object)
        } else {
            let learner = match side {
                Side::Pursuers => {
                    format!("pursuers {}", method_label(t.pursuer_method, &t.guide))
                }
                Side::Evader => format!(
                    "evader {}",
                    evader_label(t.evader_method, &t.evader_guide_law)
                ),
            };
            Report::Text(format!(
                "{name}, {learner} against {opponent_name}, {} episodes, seed {seed}: greedy \
                 evaluation\n{}{}",
                a.episodes,
                metrics_text(&metrics),
                evader_text(&metrics)
            ))
        };
        Ok(SeedRun {
            report,
            curve,
            policy,
        })
    };
    train_seeds(a, prepare, train_one)
}

/// Both teams of one seed's run and the game they play, before training.
struct Teams {
    pursuer_team: Mixture<Agent>,
    pursuer_method: Method,
    guide: Guide,
    pursuer_config: Option<LearningConfig>,
    evader_team: Mixture<EvaderAgent>,
    evader_method: Method,
    evader_guide_law: Guide,
    evader_config: Option<EvaderLearningConfig>,
    game: PursuitGame,
}

/// The learning side from the method flags (`learning`, those of the pursuers when
/// they learn), the other from `--opponent` (a mixture's member drawn by `seed`).
fn prepare_teams(
    a: &TrainArgs,
    learning: Option<&(Method, Guide, LearningConfig)>,
    scenario: &Scenario,
    pursuers: usize,
    seed: u64,
) -> Result<Teams, Failure> {
    let side = a.side.side();
    let opponent = a.opponent.as_deref();
    let (pursuer_team, pursuer_method, guide, pursuer_config) = match learning {
        Some((method, guide, config)) => {
            let agent = config.build(*method, *guide, pursuers, seed)?;
            (Mixture::single(agent), *method, *guide, Some(*config))
        }
        None => match opponent {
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
                let (agent, method, guide) =
                    load_team(sk_facl::load_pursuers, Path::new(path), pursuers, seed)?;
                (agent, method, guide, None)
            }
        },
    };
    let (evader_team, evader_method, evader_guide_law, evader_config) = match side {
        Side::Evader => {
            let (method, guide, config) = evader_method_of(&a.game.method)?;
            if !method.learns() {
                return Err(
                    "--method kc: the evader's knowledge control (goal seeking) learns \
                            nothing; the evader learns with --method sk-facl or facl"
                        .into(),
                );
            }
            let agent = config
                .build(method, guide, 1, seed)?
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
            let (agent, method, guide) =
                load_team(sk_facl::load_evader, Path::new(path), pursuers, seed)?;
            (agent, method, guide, None)
        }
    };
    if !matches!(side, Side::Evader) && !pursuer_method.learns() && a.save.is_some() {
        return Err("--save: knowledge control (--method kc) learns nothing to save".into());
    }
    Ok(Teams {
        pursuer_team,
        pursuer_method,
        guide,
        pursuer_config,
        evader_team,
        evader_method,
        evader_guide_law,
        evader_config,
        game: PursuitGame::new(scenario.clone())?,
    })
}
