//! `check_env` passes on the real game and fails on deliberately broken doubles.

use skfacl_pursuit_game::{
    CaptureCheck, CheckConfig, ConformanceError, Environment, EpisodeMetrics, Error, Flatten,
    Point2, PursuerSpec, PursuitGame, Scenario, StartNoise, Step, check_env,
};

fn crowded() -> Scenario {
    // Five pursuers around the evader, noise and a capture distance, so some
    // episodes terminate early and some run to the horizon.
    let mut s = Scenario::case2()
        .with_capture_distance(Some(150.0))
        .with_start_noise(Some(StartNoise {
            position: 50.0,
            heading: 0.5,
        }))
        .with_horizon(60.0);
    s.capture_check = CaptureCheck::Continuous;
    s.pursuers = (0..5)
        .map(|i| PursuerSpec {
            position: Point2::new(
                -500.0 + 400.0 * (i as f64 - 2.0),
                0.0 + 300.0 * (i % 2) as f64,
            ),
            heading: i as f64,
            speed: 30.0 + 10.0 * i as f64,
            model_error: None,
        })
        .collect();
    s
}

#[test]
fn the_game_conforms() {
    for s in [
        Scenario::case1(),
        Scenario::case2(),
        Scenario::case3(),
        crowded(),
    ] {
        let mut game = PursuitGame::new(s).unwrap();
        let report = check_env(&mut game, &CheckConfig::default()).unwrap();
        assert_eq!(report.episodes, 9);
        assert!(report.steps > 0);
        assert!(report.checks.contains(&"wrong action count is an error"));
    }
    let mut one = Scenario::case1();
    one.pursuers.truncate(1);
    check_env(&mut PursuitGame::new(one).unwrap(), &CheckConfig::default()).unwrap();
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Flaw {
    /// Reset draws from a counter, not only the seed.
    ResetUsesCounter,
    /// Wrong-length action slices are padded or cut.
    PadsActions,
    /// Wrong-length slices step the game, then return an error anyway.
    RejectsAfterStepping,
    /// Steps past the end by resetting silently (auto-reset).
    AutoReset,
    /// NaN actions are replaced by 0.
    SwallowsNan,
    /// A NaN sneaks into the observation at step 5.
    NanObservation,
    /// Actions are perturbed by the number of episodes started so far.
    StepUsesCounter,
    /// Never reports the end of an episode.
    NeverEnds,
}

/// A broken environment: the real game behind a flaw.
#[derive(Debug)]
struct Broken {
    inner: PursuitGame,
    flaw: Flaw,
    counter: u64,
    obs: Vec<f64>,
}

impl Broken {
    fn new(flaw: Flaw) -> Self {
        let s = Scenario::case2()
            .with_horizon(30.0)
            .with_start_noise(Some(StartNoise {
                position: 10.0,
                heading: 0.1,
            }));
        Self {
            inner: PursuitGame::new(s).unwrap(),
            flaw,
            counter: 0,
            obs: Vec::new(),
        }
    }

    fn refresh(&mut self) {
        self.obs.clear();
        self.inner.observation().flatten_into(&mut self.obs);
        if self.flaw == Flaw::NanObservation && self.inner.observation().step == 5 {
            self.obs[4] = f64::NAN;
        }
    }
}

impl Environment for Broken {
    type Observation = Vec<f64>;
    type Metrics = EpisodeMetrics;
    type Error = Error;

    fn metrics(&self) -> &EpisodeMetrics {
        self.inner.metrics()
    }

    fn num_actions(&self) -> usize {
        self.inner.num_actions()
    }

    fn reset(&mut self, seed: u64) -> Result<&Vec<f64>, Error> {
        self.counter += 1;
        let seed = if self.flaw == Flaw::ResetUsesCounter {
            seed + self.counter
        } else {
            seed
        };
        self.inner.reset(seed)?;
        self.refresh();
        Ok(&self.obs)
    }

    fn step(&mut self, actions: &[f64]) -> Result<Step<'_, Vec<f64>>, Error> {
        let n = self.inner.num_actions();
        let mut fixed = actions.to_vec();
        match self.flaw {
            Flaw::PadsActions => fixed.resize(n, 0.0),
            Flaw::RejectsAfterStepping if actions.len() != n => {
                fixed.resize(n, 0.0);
                self.inner.step(&fixed)?;
                self.refresh();
                return Err(Error::ActionCount {
                    expected: n,
                    got: actions.len(),
                });
            }
            Flaw::AutoReset if self.inner.is_done() => {
                self.inner.reset(0)?;
            }
            Flaw::SwallowsNan => fixed
                .iter_mut()
                .filter(|a| a.is_nan())
                .for_each(|a| *a = 0.0),
            Flaw::StepUsesCounter => fixed[0] += 1e-3 * self.counter as f64,
            Flaw::NeverEnds if self.inner.is_done() => {
                self.inner.reset(0)?;
            }
            _ => {}
        }
        let (terminated, truncated) = {
            let step = self.inner.step(&fixed)?;
            (step.terminated, step.truncated)
        };
        self.refresh();
        let (terminated, truncated) = if self.flaw == Flaw::NeverEnds {
            (false, false)
        } else {
            (terminated, truncated)
        };
        Ok(Step {
            observation: &self.obs,
            terminated,
            truncated,
        })
    }
}

fn verdict(flaw: Flaw) -> ConformanceError {
    let config = CheckConfig {
        max_steps: 500,
        ..CheckConfig::default()
    };
    check_env(&mut Broken::new(flaw), &config).expect_err("a broken double must fail")
}

/// Asserts that the double with `flaw` fails with a verdict matching `pattern`
/// (a pattern, so a macro).
macro_rules! assert_verdict {
    ($flaw:expr, $pattern:pat) => {{
        let e = verdict($flaw);
        assert!(matches!(e, $pattern), "{:?}: {e}", $flaw);
    }};
}

#[test]
fn broken_doubles_fail_with_the_right_verdict() {
    use ConformanceError as E;
    assert_verdict!(Flaw::ResetUsesCounter, E::NonDeterministicReset { .. });
    assert_verdict!(
        Flaw::PadsActions,
        E::WrongActionCountAccepted {
            expected: 2,
            got: 3,
            ..
        }
    );
    assert_verdict!(
        Flaw::RejectsAfterStepping,
        E::RejectedStepChangedState { step: 1, .. }
    );
    assert_verdict!(Flaw::AutoReset, E::StepAfterEndAccepted { step: 30, .. });
    assert_verdict!(Flaw::SwallowsNan, E::NanActionAccepted { index: 1, .. });
    assert_verdict!(
        Flaw::NanObservation,
        E::NonFiniteObservation { step: 5, .. }
    );
    assert_verdict!(
        Flaw::StepUsesCounter,
        E::NonDeterministicStep { step: 1, .. }
    );
    assert_verdict!(Flaw::NeverEnds, E::NeverEnded { max_steps: 500, .. });
}

#[test]
fn the_real_game_behind_the_double_conforms() {
    // The harness itself is sound: a flawless wrapper passes.
    #[derive(Debug)]
    struct Clean(Broken);
    impl Environment for Clean {
        type Observation = Vec<f64>;
        type Metrics = EpisodeMetrics;
        type Error = Error;
        fn metrics(&self) -> &EpisodeMetrics {
            self.0.inner.metrics()
        }
        fn num_actions(&self) -> usize {
            self.0.num_actions()
        }
        fn reset(&mut self, seed: u64) -> Result<&Vec<f64>, Error> {
            self.0.inner.reset(seed)?;
            self.0.refresh();
            Ok(&self.0.obs)
        }
        fn step(&mut self, actions: &[f64]) -> Result<Step<'_, Vec<f64>>, Error> {
            let (terminated, truncated) = {
                let s = self.0.inner.step(actions)?;
                (s.terminated, s.truncated)
            };
            self.0.refresh();
            Ok(Step {
                observation: &self.0.obs,
                terminated,
                truncated,
            })
        }
    }
    check_env(
        &mut Clean(Broken::new(Flaw::PadsActions)),
        &CheckConfig::default(),
    )
    .unwrap();
}

#[test]
fn verdicts_name_what_failed() {
    let e = verdict(Flaw::NanObservation);
    assert_eq!(
        e.to_string(),
        "seed 0, step 5: observation value[4] = NaN is not finite"
    );
    let e = verdict(Flaw::PadsActions);
    assert_eq!(
        e.to_string(),
        "seed 0: step accepted 3 actions, num_actions() = 2"
    );
}
