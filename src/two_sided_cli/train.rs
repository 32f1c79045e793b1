//! `train --side evader` and `train --opponent`: one side learns against the other.

use super::{
    add_evader_json, check_work, controlled, evader_guide, evader_label, evader_method_of,
    evader_text, evaluations_json, knowledge_control, load_team,
};
use crate::limits::evaluations;
use crate::options::TrainArgs;
use crate::options::{method_label, method_of};
use crate::output::metrics_text;
use crate::output::{Failure, out, progress_bar, write_error, write_text, wrote};
use crate::scenarios::load_scenario;
use skfacl::report::{guide_used, pursuers_json};

use serde_json::json;
use sk_facl::{
    Entry, EvaderPolicy, Method, Mixture, Mode, Side, TeamPolicy, TeamsReport, TrainConfig,
    apollonius, evaluate_teams, train_teams,
};
use skfacl_pursuit_game::PursuitGame;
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
    a.check_outputs()?;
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
            let (method, guide, config) = method_of(&a.game.method)?;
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
                let (agent, method, guide) =
                    load_team(sk_facl::load_pursuers, Path::new(path), pursuers, a.seed)?;
                (agent, method, guide, None)
            }
        },
    };
    let (mut evader_team, evader_method, evader_guide_law, evader_config) = match side {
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
            let (agent, method, guide) =
                load_team(sk_facl::load_evader, Path::new(path), pursuers, a.seed)?;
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
            object["evaluations"] = evaluations_json(&report.evaluations, evader_method.name());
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
