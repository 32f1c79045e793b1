//! `selfplay --method psro | fictitious`: population self-play, its rounds and the
//! mixture files it saves.

use super::{
    HELD_OUT_NOISE, SelfplayArgs, evader_guide, evader_label, pursuers_label, with_fields,
};
use crate::options::method_label;
use crate::output::{Failure, out, progress_bar, write_error, wrote};

use serde_json::{Value, json};
use sk_facl::{
    Agent, EvaderAgent, EvaderLearningConfig, EvaderPolicy, Guide, LearningConfig, Method,
    PolicyError, Side, TeamPolicy,
};
use skfacl_pursuit_game::{PursuitGame, Scenario};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// One side's learners, resolved from the arguments: their method, guide law and
/// learning configuration (`LearningConfig` or `EvaderLearningConfig`).
pub(crate) struct Learners<C> {
    pub(crate) method: Method,
    pub(crate) guide: Guide,
    pub(crate) config: C,
}

/// Everything population self-play needs, resolved from the arguments.
pub(crate) struct FictitiousSetup<'a> {
    pub(crate) solver: sk_facl::MetaSolver,
    pub(crate) name: &'a str,
    pub(crate) scenario: &'a Scenario,
    /// The number of pursuers.
    pub(crate) pursuers: usize,
    pub(crate) pursuer: Learners<LearningConfig>,
    pub(crate) evader: Learners<EvaderLearningConfig>,
    pub(crate) rounds: usize,
    pub(crate) episodes: usize,
}

pub(crate) fn pair_json(p: &sk_facl::PairEvaluation) -> Value {
    json!({
        "payoff": p.payoff,
        "reached_goal": p.reached_goal,
        "captured": p.captured,
        "min_distance": p.min_distance,
        "starts": p.starts,
    })
}

pub(crate) fn run_population(a: &SelfplayArgs, s: &FictitiousSetup<'_>) -> Result<(), Failure> {
    let mut game = PursuitGame::new(s.scenario.clone())?;
    let mut noisy = s.scenario.clone();
    if noisy.start_noise.is_none() {
        noisy = noisy.with_start_noise(Some(HELD_OUT_NOISE));
    }
    let mut eval_game = PursuitGame::new(noisy)?;
    let config = sk_facl::FictitiousConfig {
        rounds: s.rounds,
        episodes: s.episodes,
        env_seed: a.seed,
        best_response_episodes: usize::try_from(a.best_response_episodes)?,
        starts: usize::try_from(a.starts)?,
        eval_seed: 1_000_000,
        solver: s.solver,
        // The meta-game's entries: as many starts, from another seed.
        meta_starts: usize::try_from(a.starts)?,
        meta_seed: 2_000_000,
    };
    let total = population_episodes(&config);
    let bar = progress_bar(total, a.quiet, "selfplay");
    let start = Instant::now();
    let seed = a.seed;
    let report = sk_facl::population_selfplay(
        &mut game,
        &mut eval_game,
        |k| {
            s.pursuer.config.build(
                s.pursuer.method,
                s.pursuer.guide,
                s.pursuers,
                sk_facl::episode_seed(seed, 2 * k as usize),
            )
        },
        |k| {
            Ok(s.evader
                .config
                .build(
                    s.evader.method,
                    s.evader.guide,
                    1,
                    sk_facl::episode_seed(seed, 2 * k as usize + 1),
                )?
                .with_first_agent(s.pursuers))
        },
        &config,
        |n| bar.inc(n as u64),
    )?;
    bar.finish_and_clear();
    if let Some(dir) = &a.save_dir {
        save_mixtures(dir, &report, s)?;
    }
    let rounds: Vec<Value> = report
        .rounds
        .iter()
        .map(|r| {
            let mut entry = with_fields(
                pair_json(&r.payoff),
                json!({
                    "round": r.round,
                    "members": r.members,
                    "weights": {"pursuers": r.pursuer_weights, "evader": r.evader_weights},
                }),
            );
            if let Some(meta) = &r.meta {
                entry["meta_game"] = json!({
                    "value": meta.value,
                    "gap": meta.gap,
                    "iterations": meta.iterations,
                });
            }
            entry["exploitability"] = r.exploitability.as_ref().map_or(Value::Null, |x| {
                json!({
                    "nash_conv": x.nash_conv,
                    "best_response_evader": pair_json(&x.best_evader),
                    "evader_against_best_response_pursuers": pair_json(&x.best_pursuers),
                })
            });
            entry
        })
        .collect();
    if a.json {
        let object = json!({
            "scenario": s.name,
            "method": s.solver.method_name(),
            "seed": a.seed,
            "episodes": s.episodes,
            "best_response_episodes": config.best_response_episodes,
            "pursuers": pursuers_label(s.pursuer.method, &s.pursuer.guide),
            "evader": {"method": s.evader.method.name(), "guide": evader_guide(s.evader.method, &s.evader.guide)},
            "rounds": rounds,
            "steps": report.steps,
        });
        out(&format!("{object}\n"))
    } else {
        let mut text = format!(
            "{}, {} self-play, pursuers {} against evader {}, {} rounds of {} episodes \
             per side, seed {} ({:.1} s)\n",
            s.name,
            s.solver.method_name(),
            method_label(s.pursuer.method, &s.pursuer.guide),
            evader_label(s.evader.method, &s.evader.guide),
            s.rounds,
            s.episodes,
            a.seed,
            start.elapsed().as_secs_f64(),
        );
        for r in &report.rounds {
            let _ = write!(
                text,
                "round {} ({} members per side): payoff {:.1}, goal reached {:.0} %",
                r.round,
                r.members,
                r.payoff.payoff,
                100.0 * r.payoff.reached_goal
            );
            if let Some(meta) = &r.meta {
                let weights = |w: &[f64]| {
                    w.iter()
                        .map(|w| format!("{w:.2}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                };
                let _ = write!(
                    text,
                    ", weights pursuers [{}] evader [{}] (meta-game value {:.1})",
                    weights(&r.pursuer_weights),
                    weights(&r.evader_weights),
                    meta.value
                );
            }
            if let Some(x) = &r.exploitability {
                let _ = write!(
                    text,
                    ", exploitability {:.1} (best-response evader {:.1}, best-response \
                     pursuers {:.1})",
                    x.nash_conv, x.best_evader.payoff, x.best_pursuers.payoff
                );
            }
            text.push('\n');
        }
        out(&text)
    }
}

/// Training episodes of a population self-play run (members and best responses).
pub(crate) fn population_episodes(c: &sk_facl::FictitiousConfig) -> u64 {
    let members = 2 * c.rounds * c.episodes;
    let measured = if c.best_response_episodes == 0 {
        0
    } else if c.best_response_episodes == c.episodes {
        2 * c.best_response_episodes
    } else {
        2 * (c.rounds + 1) * c.best_response_episodes
    };
    (members + measured) as u64
}

/// Writes every member and the two final mixtures into `dir`.
pub(crate) fn save_mixtures(
    dir: &Path,
    report: &sk_facl::FictitiousReport<Agent, EvaderAgent>,
    s: &FictitiousSetup<'_>,
) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| format!("--save-dir {}: {e}", dir.display()))?;
    let last = report.rounds.last().ok_or("self-play ran no round")?;
    let pursuers = report.pursuers.iter().zip(&last.pursuer_weights);
    let policy = |agent: &Agent| TeamPolicy::of(agent, s.pursuer.method, s.pursuer.config);
    let save = |policy: &TeamPolicy, path: &Path| policy.save(path);
    save_mixture(dir, Side::Pursuers, pursuers, policy, save)?;
    let evaders = report.evaders.iter().zip(&last.evader_weights);
    let policy = |agent: &EvaderAgent| EvaderPolicy::of(agent, s.evader.method, s.evader.config);
    let save = |policy: &EvaderPolicy, path: &Path| policy.save(path);
    save_mixture(dir, Side::Evader, evaders, policy, save)?;
    wrote(dir);
    Ok(())
}

/// Writes one side's members (agents and weights) into `dir` as `{side}-K.json`,
/// each the `policy` of its agent written by `save`, then their mixture as
/// `{side}.json`.
fn save_mixture<'a, A: 'a, P>(
    dir: &Path,
    side: Side,
    members: impl IntoIterator<Item = (&'a A, &'a f64)>,
    policy: impl Fn(&A) -> Result<P, PolicyError>,
    save: impl Fn(&P, &Path) -> Result<(), PolicyError>,
) -> Result<(), Failure> {
    let mut mixture = Vec::new();
    for (k, (agent, &weight)) in members.into_iter().enumerate() {
        let file = format!("{}-{k}.json", side.name());
        let path = dir.join(&file);
        save(&policy(agent)?, &path).map_err(|e| write_error("--save-dir", &path, &e))?;
        mixture.push(sk_facl::MixtureMember {
            policy: file.into(),
            weight,
        });
    }
    let path = dir.join(format!("{}.json", side.name()));
    sk_facl::MixturePolicy::new(side, mixture)
        .save(&path)
        .map_err(|e| write_error("--save-dir", &path, &e))?;
    Ok(())
}
