//! [`train_run`]: one training run as `skfacl train` makes it, and what can be
//! asked of it afterwards (its evaluation, policy file and rule tables), each the
//! same as the command line's.

use crate::error::Error;
use crate::options::{MethodOptions, NamedScenario, ScenarioOptions};
use crate::policy::PolicyActor;
use serde_json::Value;
use sk_facl::{
    Agent, AnyLearner, GuardParams, GuardReport, Guide, LearningConfig, Method, Mode, TeamPolicy,
    TrainConfig, TrainReport, evaluate_with_trajectory, train, train_guarded,
};
use skfacl::report::{TrainSummary, simulate_json, team_rules, train_json};
use skfacl_pursuit_game::{EpisodeMetrics, PursuitGame};
use std::path::Path;

/// At most this many simulated steps per training run (training episodes and
/// evaluations), as per command on the command line.
pub const MAX_TOTAL_STEPS: f64 = 1e10;

/// What a training run is asked for.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainOptions {
    /// The scenario.
    pub scenario: ScenarioOptions,
    /// Method, guide, configuration.
    pub method: MethodOptions,
    /// Training episodes (at least 1).
    pub episodes: u64,
    /// Seed of the learners' exploration, the resets and the evaluations.
    pub seed: u64,
    /// Greedy evaluation every this many episodes (and before training).
    pub eval_every: Option<u64>,
    /// Train with this guard (`skfacl train`'s default: [`GuardParams::default`];
    /// `None` is `--no-guard`). Ignored for a method that learns nothing.
    pub guard: Option<GuardParams>,
}

/// A finished training run.
#[derive(Debug)]
pub struct TrainRun {
    /// The scenario trained on.
    pub scenario: NamedScenario,
    /// The method trained.
    pub method: Method,
    /// Its guide law.
    pub guide: Guide,
    /// Its learning configuration.
    pub config: LearningConfig,
    /// The seed.
    pub seed: u64,
    /// Training episodes.
    pub episodes: usize,
    /// Evaluations were asked for.
    pub eval_every: Option<usize>,
    /// Learning curve, periodic evaluations, steps.
    pub report: TrainReport,
    /// The greedy evaluation after training (`skfacl train --json`'s `pursuers`).
    pub metrics: EpisodeMetrics,
    /// The trained agent, with the guard's choice deployed.
    pub agent: Agent,
    /// What the guard decided, for a guarded run.
    pub guard: Option<GuardReport<AnyLearner>>,
}

/// The guard of a run of `method` (none for a method that learns nothing), checked.
///
/// # Errors
/// [`Error::Option`] naming `guard_every`, `guard_episodes` or `guard_tolerance`.
pub(crate) fn checked_guard(
    method: Method,
    guard: Option<GuardParams>,
) -> Result<Option<GuardParams>, Error> {
    let guard = guard.filter(|_| method.learns());
    if let Some(g) = &guard {
        g.check().map_err(|e| match e {
            sk_facl::Error::InvalidParameter {
                field,
                value,
                reason,
            } => Error::option(field.replace('.', "_"), format!("{value}: {reason}")),
            other => Error::option("guard", other.to_string()),
        })?;
    }
    Ok(guard)
}

/// Trains as `skfacl train` does with the same options: the same seed gives the
/// same bits (learning curve, evaluations, policy file).
///
/// `progress(done, total)` is called after every episode.
///
/// # Errors
/// [`Error::Option`] for a bad option (naming it: `episodes`, `eval_every`, the
/// scenario's or the method's options); a failure of the training.
pub fn train_run(
    options: &TrainOptions,
    mut progress: impl FnMut(usize, usize),
) -> Result<TrainRun, Error> {
    let scenario = options.scenario.load()?;
    let (method, guide, config) = options.method.resolve()?;
    if options.episodes == 0 {
        return Err(Error::option("episodes", "train for at least 1 episode"));
    }
    if options.eval_every == Some(0) {
        return Err(Error::option(
            "eval_every",
            "evaluate every 1 or more episodes",
        ));
    }
    let guard = checked_guard(method, options.guard)?;
    let pursuers = scenario.scenario.pursuers.len();
    let steps = scenario.scenario.num_steps() as f64;
    let episodes = options.episodes as f64;
    let evaluations = options
        .eval_every
        .map_or(0.0, |k| (options.episodes / k) as f64 + 1.0);
    let validations = guard.map_or(0.0, |g| {
        g.max_validation_episodes(
            usize::try_from(options.episodes).unwrap_or(usize::MAX),
            pursuers,
        ) as f64
    });
    let total = (episodes + evaluations + validations + 1.0) * steps;
    if total > MAX_TOTAL_STEPS {
        return Err(Error::option(
            "episodes",
            format!(
                "{} episodes ask for {total:.1e} simulated steps; the limit is 1e10 per run",
                options.episodes
            ),
        ));
    }
    let to_usize = |option: &str, v: u64| {
        usize::try_from(v).map_err(|_| Error::option(option, format!("{v} is too large")))
    };
    let episodes = to_usize("episodes", options.episodes)?;
    let eval_every = options
        .eval_every
        .map(|k| to_usize("eval_every", k))
        .transpose()?;
    let mut game = PursuitGame::new(scenario.scenario.clone())?;
    let mut agent = config.build(method, guide, pursuers, options.seed)?;
    let train_config = TrainConfig {
        episodes,
        env_seed: options.seed,
        eval_every,
        eval_seed: options.seed,
    };
    let show = |p: sk_facl::Progress| progress(p.done, p.total);
    let (report, guard) = match &guard {
        Some(g) => {
            let (report, decision) = train_guarded(&mut agent, &mut game, &train_config, g, show)?;
            (report, Some(decision))
        }
        None => (train(&mut agent, &mut game, &train_config, show)?, None),
    };
    let (metrics, _) = evaluate_with_trajectory(&mut agent, &mut game, options.seed, Mode::Greedy)?;
    Ok(TrainRun {
        scenario,
        method,
        guide,
        config,
        seed: options.seed,
        episodes,
        eval_every,
        report,
        metrics,
        agent,
        guard,
    })
}

impl TrainRun {
    /// The object `skfacl train --json` prints for this run.
    pub fn summary(&self) -> Value {
        train_json(&TrainSummary {
            scenario: &self.scenario.name,
            method: self.method,
            guide: &self.guide,
            episodes: self.episodes,
            seed: self.seed,
            report: &self.report,
            metrics: &self.metrics,
            evaluations: self.eval_every.is_some(),
            guard: self.guard.as_ref(),
        })
    }

    /// The team policy of the trained agent.
    ///
    /// # Errors
    /// [`Error::Option`] naming `method` for knowledge control, which learns nothing.
    pub fn policy(&self) -> Result<TeamPolicy, Error> {
        TeamPolicy::of(&self.agent, self.method, self.config)
            .map_err(|e| Error::option("method", e.to_string()))
    }

    /// The policy as `skfacl train --save` writes it and `--policy` reads it back:
    /// through its JSON text, so that what is evaluated here is what a saved file
    /// gives.
    fn saved_policy(&self) -> Result<TeamPolicy, Error> {
        let text = serde_json::to_string_pretty(&self.policy()?).map_err(Error::engine)?;
        serde_json::from_str(&text).map_err(Error::engine)
    }

    /// Writes the policy file (`skfacl train --save`), atomically.
    ///
    /// # Errors
    /// As [`TrainRun::policy`]; [`Error::Option`] naming `path` when it cannot be
    /// written.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        self.policy()?
            .save(path)
            .map_err(|e| Error::option("path", e.to_string()))
    }

    /// The greedy episode of `skfacl simulate --json` with this run's policy (or,
    /// for knowledge control, its method) on `scenario` (default: the training
    /// scenario) with `seed` (default: the run's seed).
    ///
    /// # Errors
    /// A scenario with another number of pursuers, or a failure of the episode.
    pub fn evaluate(
        &self,
        scenario: Option<&NamedScenario>,
        seed: Option<u64>,
    ) -> Result<Value, Error> {
        let scenario = scenario.unwrap_or(&self.scenario);
        let seed = seed.unwrap_or(self.seed);
        if !self.method.learns() {
            let pursuers = scenario.scenario.pursuers.len();
            let mut agent = self.config.build(self.method, self.guide, pursuers, seed)?;
            let mut game = PursuitGame::new(scenario.scenario.clone())?;
            let (metrics, _) = evaluate_with_trajectory(&mut agent, &mut game, seed, Mode::Greedy)?;
            return Ok(simulate_json(
                &scenario.name,
                self.method,
                &self.guide,
                &metrics,
            ));
        }
        PolicyActor::new(self.saved_policy()?, Path::new("<trained policy>"))?
            .simulate(scenario, seed)
    }

    /// The text of `skfacl rules` for the saved policy.
    ///
    /// # Errors
    /// As [`TrainRun::policy`].
    pub fn rules(&self) -> Result<String, Error> {
        Ok(team_rules(
            self.saved_policy()?,
            Path::new("<trained policy>"),
        )?)
    }

    /// A [`PolicyActor`] of the saved policy.
    ///
    /// # Errors
    /// As [`TrainRun::policy`].
    pub fn actor(&self) -> Result<PolicyActor, Error> {
        PolicyActor::new(self.saved_policy()?, Path::new("<trained policy>"))
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::env::{AgentEnv, EnvConfig};
    use crate::modes::{ActionMode, EvaderMode};
    use sk_facl::apollonius;

    fn options(method: &str, episodes: u64) -> TrainOptions {
        TrainOptions {
            method: MethodOptions {
                method: Some(method.into()),
                ..Default::default()
            },
            episodes,
            seed: 3,
            eval_every: Some(5),
            ..Default::default()
        }
    }

    #[test]
    fn a_run_records_its_curve_and_evaluations() {
        let mut calls = 0;
        let run = train_run(&options("sk-facl", 10), |done, total| {
            calls += 1;
            assert_eq!((done, total), (calls, 10));
        })
        .unwrap();
        assert_eq!(calls, 10);
        assert_eq!(run.report.curve.miss.len(), 2);
        assert_eq!(run.report.curve.miss[0].len(), 10);
        assert_eq!(run.report.evaluations.len(), 3);
        let summary = run.summary();
        assert_eq!(summary["episodes"], 10);
        assert_eq!(summary["evaluations"].as_array().map(Vec::len), Some(3));
        // The saved policy, evaluated, is the trained agent's evaluation.
        let evaluation = run.evaluate(None, None).unwrap();
        assert_eq!(evaluation["pursuers"], summary["pursuers"]);
        assert!(run.rules().unwrap().contains("## P1"));
        let dir = tempfile::tempdir().unwrap();
        run.save(&dir.path().join("p.json")).unwrap();
        let again = train_run(&options("sk-facl", 10), |_, _| {}).unwrap();
        assert_eq!(again.report, run.report);
    }

    #[test]
    fn the_actor_flies_the_trained_agents_headings() {
        let run = train_run(&options("sk-facl", 20), |_, _| {}).unwrap();
        let mut actor = run.actor().unwrap();
        let mut env = AgentEnv::new(EnvConfig {
            scenario: run.scenario.clone(),
            action: ActionMode::Heading,
            guide: apollonius(),
            reward: run.config.reward,
            evader: EvaderMode::Scripted,
            record: false,
        })
        .unwrap();
        env.reset(run.seed, true).unwrap();
        let mut headings = Vec::new();
        while !env.is_done() {
            actor.headings(env.observations(), &mut headings).unwrap();
            env.step_headings(&headings).unwrap();
        }
        assert_eq!(env.metrics(), &run.metrics);
    }

    #[test]
    fn knowledge_control_has_no_policy() {
        let run = train_run(&options("kc", 1), |_, _| {}).unwrap();
        assert!(matches!(run.policy(), Err(Error::Option { option, .. }) if option == "method"));
        let evaluation = run.evaluate(None, Some(0)).unwrap();
        assert_eq!(evaluation["method"], "kc");
        assert_eq!(
            evaluation["pursuers"][0]["min_distance"],
            run.summary()["pursuers"][0]["min_distance"]
        );
    }

    #[test]
    fn bad_runs_are_refused_before_training() {
        let name = |o: TrainOptions| match train_run(&o, |_, _| {}).unwrap_err() {
            Error::Option { option, .. } => option,
            other => panic!("{other}"),
        };
        assert_eq!(name(options("sk-facl", 0)), "episodes");
        assert_eq!(name(options("sk-facl", u64::MAX)), "episodes");
        let mut o = options("sk-facl", 5);
        o.eval_every = Some(0);
        assert_eq!(name(o), "eval_every");
        let mut o = options("sk-facl", 5);
        o.guard = Some(GuardParams {
            every: 0,
            ..GuardParams::default()
        });
        assert_eq!(name(o), "guard_every");
    }

    #[test]
    fn a_guarded_run_reports_and_deploys_the_guards_choice() {
        let mut o = options("sk-facl", 12);
        o.guard = Some(GuardParams {
            every: 4,
            episodes: 2,
            ..GuardParams::default()
        });
        let run = train_run(&o, |_, _| {}).unwrap();
        let decision = run.guard.as_ref().unwrap();
        let summary = run.summary();
        assert_eq!(
            summary["guard"]["validation_episodes"],
            decision.validation_episodes
        );
        // Training is the unguarded run's; what is deployed is the guard's choice.
        let plain = train_run(&options("sk-facl", 12), |_, _| {}).unwrap();
        assert_eq!(plain.report, run.report);
        assert!(plain.summary()["guard"].is_null());
        // Per pursuer the deployed policy is the trained one (from the last episode)
        // or the untrained one (from episode 0); checks at 4 and 8 may give others.
        let deployed = run.policy().unwrap();
        let trained = plain.policy().unwrap();
        let start = TeamPolicy::of(
            &run.config
                .build(run.method, run.guide, 2, run.seed)
                .unwrap(),
            run.method,
            run.config,
        )
        .unwrap();
        for (i, &from) in decision.deployed_from.iter().enumerate() {
            let expected = match from {
                12 => &trained.pursuers[i],
                0 => &start.pursuers[i],
                _ => continue,
            };
            assert_eq!(&deployed.pursuers[i], expected, "pursuer {i}");
        }
    }
}
