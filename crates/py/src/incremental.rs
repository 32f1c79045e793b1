//! [`IncrementalTrainer`]: a run of `skfacl train` advanced some episodes at a
//! time, saved to a checkpoint and loaded back between two calls; split any way,
//! its bits are those of the run made in one go.

use crate::error::Error;
use crate::options::{MethodOptions, NamedScenario, ScenarioOptions};
use crate::trainer::{MAX_TOTAL_STEPS, TrainRun, checked_guard};
use serde_json::Value;
use sk_facl::{
    Agent, AnyLearner, Checkpoint, GuardParams, GuardedTrainer, MissScore, Mode, RunSpec,
    TrainReport, Trainer, evaluate_with_trajectory,
};
use skfacl::report::pursuers_json;
use skfacl_pursuit_game::{EpisodeMetrics, PursuitGame};
use std::path::Path;

/// What an incremental run is asked for (as [`TrainOptions`](crate::TrainOptions)
/// without the episodes, which each [`IncrementalTrainer::train`] call gives).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainerOptions {
    /// The scenario.
    pub scenario: ScenarioOptions,
    /// Method, guide, configuration.
    pub method: MethodOptions,
    /// Seed of the learners' exploration, the resets and the evaluations.
    pub seed: u64,
    /// Greedy evaluation every this many episodes (and before training).
    pub eval_every: Option<u64>,
    /// Train with this guard (`None`: `--no-guard`).
    pub guard: Option<GuardParams>,
}

/// New values of the learning parameters that a run may change between episodes
/// ([`IncrementalTrainer::with_learning`]); `None` keeps the run's value.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LearningChange {
    /// `alpha_L`, the critic's learning rate, in `(0, 1)`.
    pub critic_rate: Option<f64>,
    /// `beta_L`, the actor's learning rate, in `(0, 1)`.
    pub actor_rate: Option<f64>,
    /// `sigma`, the exploration noise's standard deviation (rad), `>= 0`.
    pub sigma: Option<f64>,
    /// `gamma`, the discount factor, in `[0, 1]`.
    pub gamma: Option<f64>,
}

/// The run's trainer, guarded or not.
#[derive(Debug, Clone)]
enum Run {
    Plain(Trainer<EpisodeMetrics>),
    Guarded(GuardedTrainer<EpisodeMetrics, AnyLearner>),
}

/// A training run between two calls: what `skfacl train --checkpoint` saves.
#[derive(Debug)]
pub struct IncrementalTrainer {
    spec: RunSpec,
    game: PursuitGame,
    agent: Agent,
    run: Run,
}

impl IncrementalTrainer {
    /// A run of no episodes yet (the evaluation before training is made, and for a
    /// guarded run the validation of the starting policy).
    ///
    /// # Errors
    /// [`Error::Option`] naming a bad option; a failure of those evaluations.
    pub fn new(options: &TrainerOptions) -> Result<Self, Error> {
        let scenario = options.scenario.load()?;
        let (method, guide, learning) = options.method.resolve()?;
        let eval_every = match options.eval_every {
            Some(0) => {
                return Err(Error::option(
                    "eval_every",
                    "evaluate every 1 or more episodes",
                ));
            }
            Some(k) => Some(
                usize::try_from(k)
                    .map_err(|_| Error::option("eval_every", format!("{k} is too large")))?,
            ),
            None => None,
        };
        let guard = checked_guard(method, options.guard)?;
        let spec = RunSpec {
            scenario_name: scenario.name,
            scenario: scenario.scenario,
            method,
            guide,
            learning,
            seed: options.seed,
            eval_every,
            guard,
        };
        let (mut game, mut agent) = Self::parts(&spec)?;
        let config = spec.train_config(0);
        let run = match &spec.guard {
            Some(g) => Run::Guarded(GuardedTrainer::new(
                &mut agent, &mut game, &config, g, &MissScore,
            )?),
            None => Run::Plain(Trainer::new(&mut agent, &mut game, &config)?),
        };
        Ok(Self {
            spec,
            game,
            agent,
            run,
        })
    }

    fn parts(spec: &RunSpec) -> Result<(PursuitGame, Agent), Error> {
        let game = PursuitGame::new(spec.scenario.clone())?;
        let pursuers = spec.scenario.pursuers.len();
        let agent = spec
            .learning
            .build(spec.method, spec.guide, pursuers, spec.seed)?;
        Ok((game, agent))
    }

    /// Trains `episodes` more episodes; `progress(done, total)` after each.
    ///
    /// # Errors
    /// [`Error::Option`] naming `episodes` beyond the limit of simulated steps per
    /// call; a failure of the training (the episodes done before it stay done).
    pub fn train(
        &mut self,
        episodes: u64,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<(), Error> {
        let steps = self.spec.scenario.num_steps() as f64;
        let evaluations = self
            .spec
            .eval_every
            .map_or(0.0, |k| episodes as f64 / k as f64 + 1.0);
        let validations = self.spec.guard.map_or(0.0, |g| {
            (episodes as f64 / g.every as f64 + 1.0) * g.episodes as f64
        });
        let total = (episodes as f64 + evaluations + validations) * steps;
        if total > MAX_TOTAL_STEPS {
            return Err(Error::option(
                "episodes",
                format!(
                    "{episodes} episodes ask for {total:.1e} simulated steps; the limit is 1e10 per call"
                ),
            ));
        }
        let episodes = usize::try_from(episodes)
            .map_err(|_| Error::option("episodes", format!("{episodes} is too large")))?;
        let until = self.done().saturating_add(episodes);
        let show = |p: sk_facl::Progress| progress(p.done, p.total);
        match &mut self.run {
            Run::Plain(t) => t.advance(&mut self.agent, &mut self.game, until, show)?,
            Run::Guarded(t) => {
                t.advance(&mut self.agent, &mut self.game, until, &MissScore, show)?;
            }
        }
        Ok(())
    }

    /// Episodes trained.
    pub fn done(&self) -> usize {
        self.report().curve.miss.first().map_or(0, Vec::len)
    }

    /// The report so far.
    pub fn report(&self) -> &TrainReport {
        match &self.run {
            Run::Plain(t) => t.report(),
            Run::Guarded(t) => t.trainer().report(),
        }
    }

    /// The greedy evaluations so far, as `skfacl train --json` reports them.
    pub fn evaluations(&self) -> Value {
        Value::Array(
            self.report()
                .evaluations
                .iter()
                .map(|e| serde_json::json!({"episode": e.episode, "pursuers": pursuers_json(&e.metrics)}))
                .collect(),
        )
    }

    /// What the run is.
    pub fn spec(&self) -> &RunSpec {
        &self.spec
    }

    /// The run as `skfacl train --episodes DONE` ends it (the guard's last check and
    /// choice, the greedy evaluation); this trainer is left as it is, to go on.
    ///
    /// # Errors
    /// A failure of the guard's validations or of the evaluation.
    pub fn finished(&self) -> Result<TrainRun, Error> {
        let mut agent = self.agent.clone();
        // Every episode resets the game from its seed: a new one plays the same.
        let mut game = PursuitGame::new(self.spec.scenario.clone())?;
        let (report, guard) = match self.run.clone() {
            Run::Plain(t) => (t.into_report(), None),
            Run::Guarded(t) => {
                let (report, decision) = t.finish(&mut agent, &mut game, &MissScore)?;
                (report, Some(decision))
            }
        };
        let (metrics, _) =
            evaluate_with_trajectory(&mut agent, &mut game, self.spec.seed, Mode::Greedy)?;
        Ok(TrainRun {
            scenario: NamedScenario {
                name: self.spec.scenario_name.clone(),
                scenario: self.spec.scenario.clone(),
            },
            method: self.spec.method,
            guide: self.spec.guide,
            config: self.spec.learning,
            seed: self.spec.seed,
            episodes: self.done(),
            eval_every: self.spec.eval_every,
            report,
            metrics,
            agent,
            guard,
        })
    }

    /// The checkpoint of the run: `skfacl train --checkpoint`'s file.
    ///
    /// # Errors
    /// [`Error::Engine`] if a learner cannot save its state.
    pub fn checkpoint(&self) -> Result<Checkpoint<EpisodeMetrics>, Error> {
        let state = match &self.run {
            Run::Plain(t) => t.save(&self.agent),
            Run::Guarded(t) => t.save(&mut self.agent.clone()),
        }
        .map_err(Error::engine)?;
        Ok(Checkpoint::new(self.spec.clone(), state))
    }

    /// The checkpoint's bytes.
    ///
    /// # Errors
    /// As [`IncrementalTrainer::checkpoint`].
    pub fn to_bytes(&self) -> Result<Vec<u8>, Error> {
        self.checkpoint()?.to_bytes().map_err(Error::engine)
    }

    /// Writes the checkpoint file, atomically.
    ///
    /// # Errors
    /// As [`IncrementalTrainer::checkpoint`]; [`Error::Option`] naming `path` when it
    /// cannot be written.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        self.checkpoint()?
            .save(path)
            .map_err(|e| Error::option("path", sk_facl::Report(&e).to_string()))
    }

    /// The run a checkpoint holds (one of `skfacl train --checkpoint` too).
    ///
    /// # Errors
    /// [`Error::Option`] naming `path` for a file that cannot be read, is not a
    /// checkpoint, is of another version, or does not fit its configuration.
    pub fn from_checkpoint(
        checkpoint: Checkpoint<EpisodeMetrics>,
        name: &str,
    ) -> Result<Self, Error> {
        let spec = checkpoint.spec;
        let (game, mut agent) = Self::parts(&spec)?;
        let config = spec.train_config(0);
        let bad = |e: sk_facl::CheckpointError| {
            Error::option("path", sk_facl::Report(&e.named(name)).to_string())
        };
        let run = match &spec.guard {
            Some(g) => Run::Guarded(
                GuardedTrainer::restore(&config, g, checkpoint.state, &mut agent).map_err(bad)?,
            ),
            None => {
                Run::Plain(Trainer::restore(&config, checkpoint.state, &mut agent).map_err(bad)?)
            }
        };
        Ok(Self {
            spec,
            game,
            agent,
            run,
        })
    }

    /// The run going on from where this one is (its checkpoint) with other values of
    /// the learning parameters: what population-based training's explore step does.
    /// The learned values, traces, random streams, curve, evaluations and guard go
    /// on as they are; the new values are checked as the configuration is when a run
    /// starts and become the run's configuration (in its specification, its
    /// checkpoint and its hash: `skfacl train --resume-from` then asks for them). A
    /// change of no value is the run itself: the same bits as going on.
    ///
    /// # Errors
    /// [`Error::Option`] naming the parameter with a bad value, or `method` for
    /// knowledge control (it has no learner); as [`IncrementalTrainer::checkpoint`].
    pub fn with_learning(&self, change: &LearningChange) -> Result<Self, Error> {
        if self.spec.method == sk_facl::Method::KnowledgeControl {
            return Err(Error::option(
                "method",
                "kc has no learner, so no learning parameters to change",
            ));
        }
        let mut checkpoint = self.checkpoint()?;
        let mut spec = checkpoint.spec.clone();
        let facl = &mut spec.learning.facl;
        let fields: [(&str, Option<f64>, &mut f64); 4] = [
            ("critic_rate", change.critic_rate, &mut facl.critic_rate),
            ("actor_rate", change.actor_rate, &mut facl.actor_rate),
            ("sigma", change.sigma, &mut facl.sigma),
            ("gamma", change.gamma, &mut facl.gamma),
        ];
        let mut changed = Vec::new();
        for (name, value, field) in fields {
            if let Some(value) = value {
                *field = value;
                changed.push(name);
            }
        }
        if let Err(e) = spec.learning.check() {
            let text = sk_facl::Report(&e).to_string();
            // The parameter the check names, or the first one changed.
            let option = changed
                .iter()
                .find(|name| text.contains(*name))
                .or(changed.first())
                .copied()
                .unwrap_or("learning");
            return Err(Error::option(option, text));
        }
        checkpoint = Checkpoint::new(spec, checkpoint.state);
        Self::from_checkpoint(checkpoint, "(the run with new learning parameters)")
    }

    /// Reads a checkpoint file.
    ///
    /// # Errors
    /// As [`IncrementalTrainer::from_checkpoint`].
    pub fn load(path: &Path) -> Result<Self, Error> {
        let checkpoint = Checkpoint::load(path, None)
            .map_err(|e| Error::option("path", sk_facl::Report(&e).to_string()))?;
        Self::from_checkpoint(checkpoint, &path.display().to_string())
    }

    /// Reads a checkpoint's bytes.
    ///
    /// # Errors
    /// As [`IncrementalTrainer::from_checkpoint`], naming `data`.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, Error> {
        let checkpoint = Checkpoint::from_bytes(bytes, "(bytes)", None)
            .map_err(|e| Error::option("data", sk_facl::Report(&e).to_string()))?;
        Self::from_checkpoint(checkpoint, "(bytes)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trainer::{TrainOptions, train_run};

    fn options(guard: Option<GuardParams>) -> TrainerOptions {
        TrainerOptions {
            seed: 4,
            eval_every: Some(3),
            guard,
            ..TrainerOptions::default()
        }
    }

    #[test]
    fn any_split_through_checkpoints_is_the_run_made_in_one_go() {
        let guard = GuardParams {
            every: 4,
            episodes: 2,
            ..GuardParams::default()
        };
        for guard in [None, Some(guard)] {
            let alone = train_run(
                &TrainOptions {
                    episodes: 11,
                    seed: 4,
                    eval_every: Some(3),
                    guard,
                    ..TrainOptions::default()
                },
                |_, _| {},
            )
            .unwrap();
            let mut t = IncrementalTrainer::new(&options(guard)).unwrap();
            t.train(2, |_, _| {}).unwrap();
            let mut t = IncrementalTrainer::from_bytes(&t.to_bytes().unwrap()).unwrap();
            t.train(5, |_, _| {}).unwrap();
            // Ending a run leaves the trainer as it was.
            let _ = t.finished().unwrap();
            let mut t = IncrementalTrainer::from_bytes(&t.to_bytes().unwrap()).unwrap();
            t.train(4, |_, _| {}).unwrap();
            let run = t.finished().unwrap();
            assert_eq!(run.summary(), alone.summary(), "guard {guard:?}");
            assert_eq!(run.report, alone.report);
            assert_eq!(run.policy().unwrap(), alone.policy().unwrap());
            assert_eq!(t.evaluations(), alone.summary()["evaluations"]);
        }
    }

    #[test]
    fn damaged_bytes_name_the_option() {
        let t = IncrementalTrainer::new(&options(None)).unwrap();
        let bytes = t.to_bytes().unwrap();
        let err = IncrementalTrainer::from_bytes(&bytes[..bytes.len() / 2]).unwrap_err();
        assert!(
            matches!(&err, Error::Option { option, .. } if option == "data"),
            "{err}"
        );
        assert!(err.to_string().contains("truncated"), "{err}");
    }

    #[test]
    fn a_change_of_no_value_goes_on_as_the_run() {
        let mut alone = IncrementalTrainer::new(&options(None)).unwrap();
        alone.train(7, |_, _| {}).unwrap();
        let mut t = IncrementalTrainer::new(&options(None)).unwrap();
        t.train(3, |_, _| {}).unwrap();
        let mut t = t.with_learning(&LearningChange::default()).unwrap();
        t.train(4, |_, _| {}).unwrap();
        assert_eq!(t.to_bytes().unwrap(), alone.to_bytes().unwrap());
    }

    #[test]
    fn new_learning_parameters_become_the_runs_and_change_what_it_learns() {
        let mut t = IncrementalTrainer::new(&options(None)).unwrap();
        t.train(3, |_, _| {}).unwrap();
        let change = LearningChange {
            critic_rate: Some(0.05),
            actor_rate: Some(0.02),
            sigma: Some(0.1),
            gamma: Some(0.9),
        };
        let mut changed = t.with_learning(&change).unwrap();
        let facl = changed.spec().learning.facl;
        assert_eq!(
            (facl.critic_rate, facl.actor_rate, facl.sigma, facl.gamma),
            (0.05, 0.02, 0.1, 0.9)
        );
        // The checkpoint holds the new configuration and reads back (its hash fits).
        let back = IncrementalTrainer::from_bytes(&changed.to_bytes().unwrap()).unwrap();
        assert_eq!(back.spec(), changed.spec());
        // The episodes done stay done; the next ones learn with the new values.
        assert_eq!(changed.done(), 3);
        assert_eq!(changed.report(), t.report());
        t.train(2, |_, _| {}).unwrap();
        changed.train(2, |_, _| {}).unwrap();
        assert_eq!(
            changed.report().curve.miss[0][..3],
            t.report().curve.miss[0][..3]
        );
        assert_ne!(changed.report().curve.miss, t.report().curve.miss);
    }

    #[test]
    fn bad_learning_parameters_are_refused_naming_them() {
        let t = IncrementalTrainer::new(&options(None)).unwrap();
        for (change, name) in [
            (
                LearningChange {
                    critic_rate: Some(1.5),
                    ..LearningChange::default()
                },
                "critic_rate",
            ),
            (
                LearningChange {
                    sigma: Some(f64::NAN),
                    ..LearningChange::default()
                },
                "sigma",
            ),
            (
                LearningChange {
                    actor_rate: Some(0.01),
                    gamma: Some(-1.0),
                    ..LearningChange::default()
                },
                "gamma",
            ),
        ] {
            let err = t.with_learning(&change).unwrap_err();
            assert!(
                matches!(&err, Error::Option { option, .. } if option == name),
                "{change:?}: {err}"
            );
        }
        let kc = IncrementalTrainer::new(&TrainerOptions {
            method: MethodOptions {
                method: Some("kc".to_owned()),
                ..MethodOptions::default()
            },
            ..options(None)
        })
        .unwrap();
        let err = kc.with_learning(&LearningChange::default()).unwrap_err();
        assert!(
            matches!(&err, Error::Option { option, .. } if option == "method"),
            "{err}"
        );
    }
}
