//! Playing a pair of policies: `simulate --evader-policy` and `evaluate` on held-out
//! starts.

use super::{
    EvaderGuideArg, HELD_OUT_NOISE, add_evader_json, behaviour_name, check_work, controlled,
    evader_guide, evader_label, evader_text, knowledge_control, load_team, pursuers_label,
    require_scripted_evader,
};
use crate::options::SimulateArgs;
use crate::options::{ScenarioChoice, method_label, method_of};
use crate::output::metrics_text;
use crate::output::{Failure, out, warn, write_trajectory};
use crate::scenarios::load_scenario;
use crate::view;
use clap::Args;
use serde_json::json;
use sk_facl::{
    Entry, EvaderLearningConfig, Guide, Method, Mixture, Mode, Team, apollonius, evaluate_teams,
};
use skfacl::report::{guide_used, pursuers_json};
use skfacl_apollonius::ApolloniusEvasion;
use skfacl_pursuit_game::{Observation, PursuitGame, Scenario};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub(crate) struct EvaluateArgs {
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

/// `simulate --evader-policy`, once `run_simulate` has loaded the scenario and
/// checked the work.
pub(crate) fn run_simulate_two_sided(
    a: &SimulateArgs,
    name: &str,
    scenario: &Scenario,
) -> Result<(), Failure> {
    let pursuers = scenario.pursuers.len();
    let scenario = controlled(scenario, "--evader-policy")?;
    let evader_path = a.evader_policy.as_deref().unwrap_or(Path::new(""));
    let (mut evader, evader_method, evader_guide_law) =
        load_team(sk_facl::load_evader, evader_path, pursuers, a.seed)?;
    let (mut agent, method, guide) = match &a.policy {
        Some(path) => load_team(sk_facl::load_pursuers, path, pursuers, a.seed)?,
        None => {
            let (method, guide, config) = method_of(&a.game.method)?;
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
    if a.episode.is_some() || a.html.is_some() {
        let label = format!(
            "{name}, pursuers {}, evader {}",
            method_label(method, &guide),
            evader_label(evader_method, &evader_guide_law)
        );
        // Two teams play: the pursuers' per-step values are not recorded here.
        let episode = view::simulated_episode(&label, &trajectory, game.scenario(), None);
        view::write_episode_files(a.episode.as_deref(), a.html.as_deref(), &episode)?;
    }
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

pub(crate) fn run_evaluate(a: &EvaluateArgs) -> Result<(), Failure> {
    let (name, scenario, steps, source) = load_scenario(&a.scenario)?.into_parts();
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
        Some(path) => load_team(sk_facl::load_pursuers, path, pursuers, a.seed)?,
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
        (Some(path), _) => Some(load_team(sk_facl::load_evader, path, pursuers, a.seed)?),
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
