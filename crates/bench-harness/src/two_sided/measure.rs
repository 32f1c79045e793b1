//! The measurements: one seed's experiments (the evader learning, the pursuers
//! learning back, self-play and the cross table), the detour reference, and the
//! whole study written to its files.

use super::duel::{
    controlled, curve, duel_train, evader, game, knowledge_control, late_mean, payoff, play,
    pursuers, reached,
};
use super::figures::{curves_csv, write_figures};
use super::report::markdown;
use super::result::{
    Detour, EVADER_POLICIES, EvaderRun, PursuerRun, Round, SeedResult, SelfPlaySummary, TwoSided,
    outcome,
};
use super::{HELD_OUT_NOISE, HELD_OUT_SEED, TARGET_FRACTION, TwoSidedOptions};
use crate::Error;
use crate::common::output::create_dir;
use crate::common::output::write_file;
use crate::common::output::write_report;
use rayon::prelude::*;
use sk_facl::{
    Agent, FaclBase, Method, Mode, SelfPlayConfig, Side, Team, TeamsReport, TrainConfig, selfplay,
    train,
};
use skfacl_pursuit_game::{
    BehaviourSpec, EvaderBehaviour, GoalSeeking, Observation, PursuitGame, Scenario,
    SmartEvaderParams,
};

fn run_seed(
    o: &TwoSidedOptions,
    seed: u64,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SeedResult, Error> {
    let id = |what: &str| format!("two-sided-{what}-s{seed}");
    let duel = Scenario::duel();
    let mut kc = knowledge_control().map_err(|e| Error::experiment(id("kc"), e))?;

    // The evader learns against knowledge control: SK-FACL, then pure FACL.
    let mut learned =
        evader(Method::SkFacl, seed).map_err(|e| Error::experiment(id("evader"), e))?;
    let mut evader_runs = Vec::new();
    for method in [Method::SkFacl, Method::Facl(FaclBase::Absolute)] {
        let tag = id(&format!("evader-{}", method.name()));
        let mut fresh = evader(method, seed).map_err(|e| Error::experiment(&tag, e))?;
        let team = if method == Method::SkFacl {
            &mut learned
        } else {
            &mut fresh
        };
        let report = duel_train(
            &mut kc,
            team,
            Side::Evader,
            o.evader_episodes,
            o.evader_eval_every,
            seed,
            progress,
        )
        .map_err(|e| Error::experiment(&tag, e))?;
        let last = report.evaluations.last().map(|e| &e.metrics);
        let evaluations = curve(&report);
        evader_runs.push(EvaderRun {
            method: method.name(),
            first_goal: evaluations.iter().find(|e| e.1 > 0.0).map(|e| e.0),
            evaluations,
            payoff: last.map_or(f64::NAN, payoff),
            reached_goal: last.is_some_and(reached),
            late_training_payoff: late_mean(&report.payoff),
        });
    }
    let kc_payoff = evader_runs[0].payoff;

    // The pursuers learn against the frozen learned evader.
    let mut pursuer_runs = Vec::new();
    let mut retrained = None;
    for method in [
        Method::SkFacl,
        Method::Facl(FaclBase::LineOfSight),
        Method::Facl(FaclBase::Absolute),
    ] {
        let tag = id(&format!("pursuers-{}", method.name()));
        let mut team = pursuers(method, seed).map_err(|e| Error::experiment(&tag, e))?;
        let report = duel_train(
            &mut team,
            &mut learned,
            Side::Pursuers,
            o.pursuer_episodes,
            o.pursuer_eval_every,
            seed,
            progress,
        )
        .map_err(|e| Error::experiment(&tag, e))?;
        let evaluations = curve(&report);
        let target = TARGET_FRACTION * kc_payoff;
        pursuer_runs.push(PursuerRun {
            method: method.name(),
            outcome: report
                .evaluations
                .last()
                .map_or("timed out", |e| outcome(&e.metrics)),
            payoff: evaluations.last().map_or(f64::NAN, |&(_, p)| p),
            episodes_to_target: evaluations
                .iter()
                .find(|&&(_, p)| p <= target)
                .map(|&(k, _)| k),
            evaluations,
        });
        if method == Method::SkFacl {
            retrained = Some(team);
        }
    }

    // SK-FACL pursuers trained against the straight-flying evader (the scripted
    // duel with a straight evader), for the cross table.
    let mut vs_straight =
        pursuers(Method::SkFacl, seed).map_err(|e| Error::experiment(id("vs-straight"), e))?;
    {
        let mut g = game(duel.clone().with_evader_behaviour(BehaviourSpec::Straight))
            .map_err(|e| Error::experiment(id("vs-straight"), e))?;
        let config = TrainConfig {
            episodes: o.pursuer_episodes,
            env_seed: seed,
            eval_every: None,
            eval_seed: 0,
        };
        train(&mut vs_straight, &mut g, &config, |_| progress(1))
            .map_err(|e| Error::experiment(id("vs-straight"), e))?;
    }

    // Self-play, the evader first, then a best response to each final policy.
    let tag = id("selfplay");
    let mut sp_pursuers = pursuers(Method::SkFacl, seed).map_err(|e| Error::experiment(&tag, e))?;
    let mut sp_evader = evader(Method::SkFacl, seed).map_err(|e| Error::experiment(&tag, e))?;
    let config = SelfPlayConfig {
        rounds: o.rounds,
        episodes: o.round_episodes,
        env_seed: seed,
        eval_seed: 0,
        first: Side::Evader,
        simultaneous: false,
    };
    let report = {
        let mut g = game(controlled(&duel)).map_err(|e| Error::experiment(&tag, e))?;
        selfplay(&mut g, &mut sp_pursuers, &mut sp_evader, &config, |_| {
            progress(1);
        })
        .map_err(|e| Error::experiment(&tag, e))?
    };
    let tag = id("best-response");
    // `learner` trains against a frozen copy of the other side's final policy.
    let best_response = |pursuer_team: &mut dyn Team<Observation>,
                         evader_team: &mut dyn Team<Observation>,
                         learner: Side| {
        let episodes = o.best_response_episodes;
        duel_train(
            pursuer_team,
            evader_team,
            learner,
            episodes,
            episodes,
            seed,
            progress,
        )
        .map_err(|e| Error::experiment(&tag, e))
    };
    let mut br_evader = evader(Method::SkFacl, seed).map_err(|e| Error::experiment(&tag, e))?;
    let evader_br = best_response(&mut sp_pursuers.clone(), &mut br_evader, Side::Evader)?;
    let mut br_pursuers = pursuers(Method::SkFacl, seed).map_err(|e| Error::experiment(&tag, e))?;
    let pursuer_br = best_response(&mut br_pursuers, &mut sp_evader.clone(), Side::Pursuers)?;
    let last_payoff = |r: &TeamsReport| {
        r.evaluations
            .last()
            .map_or(f64::NAN, |e| payoff(&e.metrics))
    };
    let selfplay = SelfPlaySummary {
        initial: Round::of("none", &report.initial),
        rounds: report
            .rounds
            .iter()
            .map(|r| Round::of(r.side.map_or("both", Side::name), &r.metrics))
            .collect(),
        evader_best_response: last_payoff(&evader_br),
        pursuer_best_response: last_payoff(&pursuer_br),
    };

    // The cross table on held-out starts.
    let tag = id("cross");
    let mut retrained = match retrained {
        Some(team) => team,
        None => pursuers(Method::SkFacl, seed).map_err(|e| Error::experiment(&tag, e))?,
    };
    let noisy = duel.clone().with_start_noise(Some(HELD_OUT_NOISE));
    let scripted = [
        BehaviourSpec::Straight,
        BehaviourSpec::GoalSeeking,
        BehaviourSpec::Smart(SmartEvaderParams::case3()),
    ];
    let mut cross = Vec::new();
    {
        let pursuer_teams: [&mut Agent; 4] =
            [&mut kc, &mut vs_straight, &mut retrained, &mut sp_pursuers];
        for team in pursuer_teams {
            let mut row = Vec::new();
            for j in 0..EVADER_POLICIES.len() {
                let (mut sum, mut count) = (0.0, 0);
                for k in 0..o.held_out as u64 {
                    let start = HELD_OUT_SEED + k;
                    let (m, _) = match (scripted.get(j), j) {
                        (Some(behaviour), _) => play(
                            &noisy.clone().with_evader_behaviour(behaviour.clone()),
                            team,
                            None,
                            start,
                        ),
                        (None, 3) => play(&noisy, team, Some(&mut learned), start),
                        (None, _) => play(&noisy, team, Some(&mut sp_evader), start),
                    }
                    .map_err(|e| Error::experiment(&tag, e))?;
                    sum += payoff(&m);
                    count += usize::from(reached(&m));
                }
                row.push((sum / o.held_out.max(1) as f64, count));
            }
            cross.push(row);
        }
    }

    // The matchups of the trajectory figure, on the duel's own start.
    let tag = id("trajectories");
    let trajectories = [
        play(&duel, &mut kc, None, 0),
        play(&duel, &mut kc, Some(&mut learned), 0),
        play(&duel, &mut retrained, Some(&mut learned), 0),
        play(&duel, &mut sp_pursuers, Some(&mut sp_evader), 0),
    ]
    .into_iter()
    .map(|r| r.map(|(_, t)| t))
    .collect::<Result<Vec<_>, _>>()
    .map_err(|e| Error::experiment(&tag, e))?;

    Ok(SeedResult {
        seed,
        evader_runs,
        kc_payoff,
        pursuer_runs,
        selfplay,
        cross,
        trajectories,
    })
}

/// The best two-leg detour against knowledge control: fly `heading` for `first`
/// seconds, the heading mirrored about the goal course for `second` seconds, then
/// head for the goal; headings 0.25 + 0.03 k rad (k = -30..=30), first legs of 0 to
/// 150 s in steps of 5 s, second legs of 0, 20 and 40 s.
fn best_detour() -> Result<Detour, sk_facl::Error> {
    let mut kc = knowledge_control()?;
    let mut best = Detour {
        heading: 0.0,
        first: 0.0,
        second: 0.0,
        payoff: f64::NEG_INFINITY,
    };
    for k in -30..=30 {
        for leg in 0..=30 {
            for second in [0.0, 20.0, 40.0] {
                let heading = 0.25 + f64::from(k) * 0.03;
                let first = f64::from(leg) * 5.0;
                let detour = move |o: &Observation| {
                    let course = GoalSeeking.heading(o);
                    if o.time < first {
                        heading
                    } else if o.time < first + second {
                        2.0 * course - heading
                    } else {
                        course
                    }
                };
                let mut g = PursuitGame::with_evader_behaviour(Scenario::duel(), Box::new(detour))?;
                let m = sk_facl::evaluate(&mut kc, &mut g, 0, Mode::Greedy)?;
                let p = payoff(&m);
                if p > best.payoff {
                    best = Detour {
                        heading,
                        first,
                        second,
                        payoff: p,
                    };
                }
            }
        }
    }
    Ok(best)
}

/// Runs the study (every seed in parallel) and writes `two_sided.md`,
/// `two_sided.json` and the figures under `options.out`; returns the files
/// written.
///
/// # Errors
/// The first failing run, or a file that cannot be written.
pub fn two_sided(
    options: &TwoSidedOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<String>, Error> {
    create_dir(&options.out)?;
    let results = (0..options.seeds as u64)
        .into_par_iter()
        .map(|seed| run_seed(options, seed, progress))
        .collect::<Result<Vec<_>, _>>()?;
    let kc_vs_goal_seeking = knowledge_control()
        .and_then(|mut kc| play(&Scenario::duel(), &mut kc, None, 0))
        .map(|(m, _)| payoff(&m))
        .map_err(|e| Error::experiment("two-sided-kc", e))?;
    let detour = best_detour().map_err(|e| Error::experiment("two-sided-detour", e))?;
    let mut study = TwoSided {
        seeds: options.seeds,
        evader_episodes: options.evader_episodes,
        pursuer_episodes: options.pursuer_episodes,
        pursuer_eval_every: options.pursuer_eval_every,
        rounds: (options.rounds, options.round_episodes),
        best_response_episodes: options.best_response_episodes,
        held_out: options.held_out,
        kc_vs_goal_seeking,
        detour,
        results,
        files: Vec::new(),
    };
    let mut files = write_figures(&study, &options.out)?;
    write_file(
        &options.out.join("two_sided_curves.csv"),
        curves_csv(&study).as_bytes(),
    )?;
    files.push("two_sided_curves.csv".into());
    files.push("two_sided.md".into());
    files.push("two_sided.json".into());
    study.files.clone_from(&files);
    write_report(
        &options.out,
        "two_sided",
        &[("md", &markdown(&study))],
        &study,
    )?;
    Ok(files)
}
