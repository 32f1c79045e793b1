//! Scenarios: start states, speeds, model error, horizon; presets, TOML and the
//! check that turns a [`Scenario`] into a [`ValidScenario`].

use std::fmt;
use std::fs;
use std::ops::Deref;
use std::path::Path;

use nalgebra::Point2;
use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::Error;
use crate::evader::BehaviourSpec;

/// Default time step (s): the paper's 200 s chase is 200 steps of eq. (1).
pub const DEFAULT_DT: f64 = 1.0;
/// Default horizon (s): section 5.1, "the simulated time was set to 200 s".
pub const DEFAULT_HORIZON: f64 = 200.0;
/// At most this many steps per episode (`horizon / dt`), checked by
/// [`Scenario::check`]: 50,000 times the paper's 200 steps, a few seconds of one
/// episode and 0.8 GB of its recorded trajectory. Beyond it an episode would run for
/// hours and its trajectory would not fit in memory.
pub const MAX_EPISODE_STEPS: usize = 10_000_000;

fn default_dt() -> f64 {
    DEFAULT_DT
}
fn default_horizon() -> f64 {
    DEFAULT_HORIZON
}

/// A complete description of one pursuit-evasion game (paper section 2.1).
///
/// A scenario is plain data: it is (de)serialised with serde (TOML files through
/// [`Scenario::load`], [`Scenario::save`], [`Scenario::from_toml_str`] and
/// [`Scenario::to_toml`]; unknown keys are rejected) and checked by
/// [`Scenario::check`], which returns the [`ValidScenario`] a
/// [`PursuitGame`](crate::PursuitGame) runs. Loading only parses, so a scenario read
/// from a file can still be edited before its one check.
///
/// Truth and knowledge are kept apart. `speed` of a pursuer is its *nominal* speed
/// `v_p`, the number the paper quotes; what the simulation really moves it at and
/// what it believes about itself and the evader follow from [`Scenario::delta_v`]
/// (the paper's named speed error) or from its own [`PursuerSpec::model_error`]; see
/// [`Scenario::pursuer_speeds`].
///
/// ```
/// use skfacl_pursuit_game::{DvReading, Scenario};
///
/// let s = Scenario::case1().with_speed_error(DvReading::EstimateOwn, 0.3);
/// let valid = s.clone().check()?;
/// let speeds = valid.pursuer_speeds();
/// assert_eq!(speeds[0].true_speed, 45.0);
/// assert!((speeds[0].believed_speed - 58.5).abs() < 1e-12); // (1 + 0.3) * 45
/// let back = Scenario::from_toml_str(&s.to_toml()?)?;
/// assert_eq!(back, s);
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Time step `dt` (s) of eq. (1); default 1.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Episode length (s); default 200. The episode lasts `floor(horizon / dt)` steps
    /// (with a 1e-9 step tolerance, so 200 / 1 and 20 / 0.1 both give whole steps).
    #[serde(default = "default_horizon")]
    pub horizon: f64,
    /// Capture distance `d_c` (section 2.1). `None` (the default) runs every episode
    /// to the horizon, as the paper's minimum-distance results do.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capture_distance: Option<f64>,
    /// How capture is tested when [`Scenario::capture_distance`] is set.
    #[serde(default)]
    pub capture_check: CaptureCheck,
    /// The evader's mission (the duel's rules, see [`Goal`]): reaching the goal ends
    /// the episode and pays the evader its miss. `None` (the default): no goal, as in
    /// the paper's cases.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<Goal>,
    /// The paper's named speed error `Delta v`, applied to every pursuer that has no
    /// [`PursuerSpec::model_error`] of its own. Default: no error.
    #[serde(default)]
    pub delta_v: DeltaV,
    /// Optional random perturbation of the start state, drawn by `reset(seed)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_noise: Option<StartNoise>,
    /// The evader `E_0`.
    pub evader: EvaderSpec,
    /// The pursuers `P_0, P_1, ...` (at least one).
    pub pursuers: Vec<PursuerSpec>,
}

/// Start state and behaviour of the evader.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaderSpec {
    /// Start position `(x_E0, y_E0)`, written `[x, y]` in TOML.
    #[serde(with = "xy")]
    pub position: Point2<f64>,
    /// Start heading `theta_E0` (rad, counter-clockwise from +x).
    pub heading: f64,
    /// Constant speed `v_e` (the truth; every pursuer measures it, section 2.1
    /// assumption 2, unless its model error says otherwise).
    pub speed: f64,
    /// How the evader picks its heading; default a straight line.
    #[serde(default)]
    pub behaviour: BehaviourSpec,
}

/// Start state, nominal speed and optional model error of one pursuer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PursuerSpec {
    /// Start position `(x_Pi, y_Pi)`, written `[x, y]` in TOML.
    #[serde(with = "xy")]
    pub position: Point2<f64>,
    /// Start heading `theta_Pi` (rad).
    pub heading: f64,
    /// Nominal speed `v_p`: the paper's constant pursuer speed.
    pub speed: f64,
    /// This pursuer's own model error. When set it *replaces* the scenario-wide
    /// [`Scenario::delta_v`] for this pursuer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model_error: Option<ModelError>,
}

/// When a capture is detected (only used when a capture distance is set).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaptureCheck {
    /// The paper's reading (section 2.1): capture when the distance at a step instant
    /// `t_k` is `<= d_c`; the capture time is that instant.
    #[default]
    Sampled,
    /// Capture when the straight-line segment between two step instants comes within
    /// `d_c`; the capture time is the first contact inside the step. The positions
    /// reported are still those at the end of the step.
    Continuous,
}

/// Which quantity the paper's "`Delta v = 30 % v_p`" perturbs (section 5.1).
///
/// Every reading makes the pursuer *optimistic*: it acts as if it were relatively
/// faster than it is, so its Apollonius circle is too large.
///
/// Scenario files spell the readings `actuation`, `estimate_own` and
/// `estimate_evader` (what [`Scenario::to_toml`] writes); the command line's
/// spellings `estimate-own` and `estimate-evader` are accepted too.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DvReading {
    /// Actuation error (the default): the pursuer believes `v_p` and knows `v_e`, but
    /// really moves at `(1 - dv) v_p` (31.5 for `v_p = 45`, `dv = 0.3`).
    #[default]
    Actuation,
    /// Own-speed estimate error: it moves at `v_p` but believes `(1 + dv) v_p`.
    #[serde(alias = "estimate-own")]
    EstimateOwn,
    /// Evader-speed estimate error: it moves at and believes `v_p`, but believes the
    /// evader's speed is `v_e - dv * v_p`.
    #[serde(alias = "estimate-evader")]
    EstimateEvader,
}

/// The paper's named speed error: a [`DvReading`] and the fraction `dv` of `v_p`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeltaV {
    /// Which quantity is perturbed; default [`DvReading::Actuation`].
    #[serde(default)]
    pub reading: DvReading,
    /// `dv` as a fraction of the pursuer's nominal speed, in `[0, 1)`; 0 is Case 1's
    /// "no velocity estimation error", 0.3 is Cases 2 and 3.
    #[serde(default)]
    pub fraction: f64,
}

impl DeltaV {
    /// No speed error (Case 1).
    pub const NONE: Self = Self {
        reading: DvReading::Actuation,
        fraction: 0.0,
    };

    /// The general [`ModelError`] this named error amounts to for a pursuer of
    /// nominal speed `nominal_speed`.
    pub fn model_error(&self, nominal_speed: f64) -> ModelError {
        let dv = self.fraction;
        let mut error = ModelError::default();
        match self.reading {
            DvReading::Actuation => error.actuation.factor = 1.0 - dv,
            DvReading::EstimateOwn => error.own_estimate.factor = 1.0 + dv,
            DvReading::EstimateEvader => error.evader_estimate.offset = -dv * nominal_speed,
        }
        error
    }
}

/// An affine distortion `factor * x + offset` of a speed: `factor` is a
/// multiplicative error, `offset` an additive one. The identity is `factor = 1`,
/// `offset = 0` (the defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedDistortion {
    /// Multiplicative error; default 1.
    #[serde(default = "one")]
    pub factor: f64,
    /// Additive error (same unit as speed); default 0.
    #[serde(default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

impl Default for SpeedDistortion {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl SpeedDistortion {
    /// No distortion.
    pub const IDENTITY: Self = Self {
        factor: 1.0,
        offset: 0.0,
    };

    /// `factor * speed + offset`.
    pub fn apply(&self, speed: f64) -> f64 {
        self.factor * speed + self.offset
    }
}

/// General model error of one pursuer: truth (actuation) and knowledge (estimates)
/// distorted separately.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelError {
    /// True speed = `actuation.apply(v_p)`: what the simulation moves it at.
    #[serde(default)]
    pub actuation: SpeedDistortion,
    /// Believed own speed = `own_estimate.apply(v_p)`.
    #[serde(default)]
    pub own_estimate: SpeedDistortion,
    /// Believed evader speed = `evader_estimate.apply(v_e)`.
    #[serde(default)]
    pub evader_estimate: SpeedDistortion,
}

/// The resolved truth and knowledge of one pursuer's speeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PursuerSpeeds {
    /// Speed the simulation moves the pursuer at.
    pub true_speed: f64,
    /// Speed the pursuer believes it has (hand this to a guide law).
    pub believed_speed: f64,
    /// Speed the pursuer believes the evader has (hand this to a guide law).
    pub believed_evader_speed: f64,
}

/// Uniform perturbation of the start state, drawn by
/// [`reset(seed)`](crate::Environment::reset) from
/// `ChaCha8Rng::seed_from_u64(seed)`.
///
/// For each agent in the order evader, pursuer 0, pursuer 1, ..., the draws are
/// `dx`, `dy` in `[-position, position)` and `dheading` in `[-heading, heading)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartNoise {
    /// Half-width of the uniform offset per axis (same unit as positions), `>= 0`.
    #[serde(default)]
    pub position: f64,
    /// Half-width of the uniform heading offset (rad), `>= 0`.
    #[serde(default)]
    pub heading: f64,
}

/// Default goal radius of the duel (same unit as positions).
pub const DEFAULT_GOAL_RADIUS: f64 = 100.0;

fn default_goal_radius() -> f64 {
    DEFAULT_GOAL_RADIUS
}

/// The evader's mission in the two-sided game: reach the disc of `radius` around
/// `position` before the horizon without being captured.
///
/// With a goal, an episode also ends when the evader reaches it: at the first step
/// instant within `radius` ([`CaptureCheck::Sampled`]), or at the first contact of
/// its straight segment with the disc ([`CaptureCheck::Continuous`]). A capture at
/// the same instant or earlier wins: the evader must arrive uncaptured. The game's
/// [`EvaderMetrics::payoff`](crate::EvaderMetrics::payoff) is then the evader's miss
/// from the nearest pursuer, 0 otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Goal {
    /// Centre of the goal disc, written `[x, y]` in TOML.
    pub position: Point2<f64>,
    /// Radius of the disc, `> 0`; default [`DEFAULT_GOAL_RADIUS`].
    #[serde(default = "default_goal_radius")]
    pub radius: f64,
}

/// Capture distance of [`Scenario::duel`].
pub const DUEL_CAPTURE_DISTANCE: f64 = 10.0;
/// Time (s) at which the straight course of [`Scenario::duel`]'s evader reaches its
/// goal.
pub const DUEL_GOAL_TIME: f64 = 160.0;

/// Names accepted by [`Scenario::preset`].
pub const PRESETS: [&str; 4] = ["case1", "case2", "case3", "duel"];

impl Scenario {
    /// Paper Case 1 (section 5.1, Fig. 9): `P0 = (2500, -1500)` heading 0,
    /// `P1 = (3200, 2500)` heading 3 rad, `E0 = (-500, -500)` heading 0.25 rad,
    /// `v_p = 45`, `v_e = 50`, 200 s, straight-line evader, no speed error.
    pub fn case1() -> Self {
        Self {
            dt: DEFAULT_DT,
            horizon: DEFAULT_HORIZON,
            capture_distance: None,
            capture_check: CaptureCheck::Sampled,
            goal: None,
            delta_v: DeltaV::NONE,
            start_noise: None,
            evader: EvaderSpec {
                position: Point2::new(-500.0, -500.0),
                heading: 0.25,
                speed: 50.0,
                behaviour: BehaviourSpec::Straight,
            },
            pursuers: vec![
                PursuerSpec {
                    position: Point2::new(2500.0, -1500.0),
                    heading: 0.0,
                    speed: 45.0,
                    model_error: None,
                },
                PursuerSpec {
                    position: Point2::new(3200.0, 2500.0),
                    heading: 3.0,
                    speed: 45.0,
                    model_error: None,
                },
            ],
        }
    }

    /// Paper Case 2 (sections 5.1 Fig. 10 and 5.2): Case 1 with
    /// `Delta v = 30 % v_p`, actuation reading (see [`DvReading`]).
    pub fn case2() -> Self {
        Self::case1().with_speed_error(DvReading::Actuation, 0.3)
    }

    /// Paper Case 3 (section 5.3, Fig. 16): Case 2 with a smart evader that turns
    /// away twice (see [`SmartEvaderParams::case3`](crate::SmartEvaderParams::case3)
    /// for the chosen trigger distance, cooldown and turn rule).
    pub fn case3() -> Self {
        let mut s = Self::case2();
        s.evader.behaviour = BehaviourSpec::Smart(crate::evader::SmartEvaderParams::case3());
        s
    }

    /// The two-sided game (`docs/two-sided.md`): Case 2's start, speeds and
    /// `Delta v = 30 %` actuation error, with a mission for the evader. Its goal is
    /// the point its straight course reaches at t = 160 s (40 s of slack for detours
    /// within the 200 s horizon), with radius [`DEFAULT_GOAL_RADIUS`]; capture
    /// distance 10 (sampled). The scripted evader heads straight for the goal
    /// ([`BehaviourSpec::GoalSeeking`]); a learning evader is
    /// [`BehaviourSpec::Controlled`].
    pub fn duel() -> Self {
        let mut s = Self::case2().with_capture_distance(Some(DUEL_CAPTURE_DISTANCE));
        let (sin, cos) = libm::sincos(s.evader.heading);
        let reach = DUEL_GOAL_TIME * s.evader.speed;
        s.goal = Some(Goal {
            position: s.evader.position + nalgebra::Vector2::new(cos, sin) * reach,
            radius: DEFAULT_GOAL_RADIUS,
        });
        s.evader.behaviour = BehaviourSpec::GoalSeeking;
        s
    }

    /// A preset by name: one of [`PRESETS`] (`"case1"`, `"case2"`, `"case3"`,
    /// `"duel"`).
    pub fn preset(name: &str) -> Result<Self, Error> {
        match name {
            "case1" => Ok(Self::case1()),
            "case2" => Ok(Self::case2()),
            "case3" => Ok(Self::case3()),
            "duel" => Ok(Self::duel()),
            _ => Err(Error::UnknownPreset {
                name: name.to_owned(),
                known: PRESETS.join(", "),
            }),
        }
    }

    /// Sets the scenario-wide named speed error (`reading`, fraction `dv`). Checked
    /// by [`Scenario::check`], not here.
    #[must_use]
    pub fn with_speed_error(mut self, reading: DvReading, fraction: f64) -> Self {
        self.delta_v = DeltaV { reading, fraction };
        self
    }

    /// Sets (or clears) the capture distance.
    #[must_use]
    pub fn with_capture_distance(mut self, capture_distance: Option<f64>) -> Self {
        self.capture_distance = capture_distance;
        self
    }

    /// Sets (or clears) the start perturbation.
    #[must_use]
    pub fn with_start_noise(mut self, start_noise: Option<StartNoise>) -> Self {
        self.start_noise = start_noise;
        self
    }

    /// Sets the time step (s).
    #[must_use]
    pub fn with_dt(mut self, dt: f64) -> Self {
        self.dt = dt;
        self
    }

    /// Sets the horizon (s).
    #[must_use]
    pub fn with_horizon(mut self, horizon: f64) -> Self {
        self.horizon = horizon;
        self
    }

    /// Sets the evader's behaviour.
    #[must_use]
    pub fn with_evader_behaviour(mut self, behaviour: BehaviourSpec) -> Self {
        self.evader.behaviour = behaviour;
        self
    }

    /// Sets (or clears) the evader's goal.
    #[must_use]
    pub fn with_goal(mut self, goal: Option<Goal>) -> Self {
        self.goal = goal;
        self
    }

    /// Number of steps of an episode that is not ended early by a capture:
    /// `floor(horizon / dt)` with a tolerance of 1e-9 step. Meaningful for a valid
    /// scenario only ([`ValidScenario::num_steps`]).
    pub fn num_steps(&self) -> usize {
        // Saturating float-to-int cast: an absurd ratio gives usize::MAX, not UB.
        (self.horizon / self.dt + 1e-9).floor() as usize
    }

    /// Resolves every pursuer's true and believed speeds (truth versus knowledge).
    ///
    /// A pursuer with its own [`PursuerSpec::model_error`] uses it; the others use
    /// [`DeltaV::model_error`] of [`Scenario::delta_v`]. Fails when a resolved speed
    /// is not positive, naming it (`pursuers[0].believed_evader_speed = -1`).
    pub fn pursuer_speeds(&self) -> Result<Vec<PursuerSpeeds>, Error> {
        self.pursuers
            .iter()
            .enumerate()
            .map(|(i, p)| self.resolve_speeds(i, p))
            .collect()
    }

    fn resolve_speeds(&self, index: usize, pursuer: &PursuerSpec) -> Result<PursuerSpeeds, Error> {
        let error = pursuer
            .model_error
            .unwrap_or_else(|| self.delta_v.model_error(pursuer.speed));
        let speeds = PursuerSpeeds {
            true_speed: error.actuation.apply(pursuer.speed),
            believed_speed: error.own_estimate.apply(pursuer.speed),
            believed_evader_speed: error.evader_estimate.apply(self.evader.speed),
        };
        let prefix = format!("pursuers[{index}]");
        positive(&format!("{prefix}.true_speed"), speeds.true_speed)?;
        positive(&format!("{prefix}.believed_speed"), speeds.believed_speed)?;
        positive(
            &format!("{prefix}.believed_evader_speed"),
            speeds.believed_evader_speed,
        )?;
        Ok(speeds)
    }

    /// Checks every field once and returns the scenario a
    /// [`PursuitGame`](crate::PursuitGame) runs; the error names the first
    /// offending field and its value (`pursuers[1].speed = -3: must be positive`).
    ///
    /// Rules: finite positions and headings; positive finite speeds (a pursuer faster
    /// than the evader is allowed); `dt > 0`; `horizon >= dt` and at most
    /// [`MAX_EPISODE_STEPS`] steps per episode; capture distance, if set, positive;
    /// `delta_v.fraction` in `[0, 1)`; model-error factors and offsets finite and
    /// the resolved speeds positive; start noise finite and `>= 0`; at least one
    /// pursuer; a valid evader behaviour; no pursuer already within the capture
    /// distance at the (unperturbed) start; and, with a [`Goal`], a finite centre, a
    /// positive radius and an evader that starts outside it (a goal-seeking evader
    /// needs a goal). NaN fails every rule.
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::NotPositive`], [`Error::Negative`],
    /// [`Error::OutOfRange`] or [`Error::NotIncreasing`] naming the field;
    /// [`Error::HorizonShorterThanStep`], [`Error::TooManySteps`],
    /// [`Error::NoPursuers`] or [`Error::CapturedAtStart`].
    pub fn check(&self) -> Result<ValidScenario, Error> {
        let speeds = self.checked_speeds()?;
        Ok(ValidScenario {
            scenario: self.clone(),
            speeds,
            num_steps: self.num_steps(),
        })
    }

    /// The rules of [`Scenario::check`]; on success, the resolved speeds.
    fn checked_speeds(&self) -> Result<Vec<PursuerSpeeds>, Error> {
        positive("dt", self.dt)?;
        positive("horizon", self.horizon)?;
        if self.horizon < self.dt {
            return Err(Error::HorizonShorterThanStep {
                horizon: self.horizon,
                dt: self.dt,
            });
        }
        let steps = self.horizon / self.dt;
        if steps > MAX_EPISODE_STEPS as f64 {
            return Err(Error::TooManySteps {
                horizon: self.horizon,
                dt: self.dt,
                steps,
                limit: MAX_EPISODE_STEPS,
            });
        }
        if let Some(dc) = self.capture_distance {
            positive("capture_distance", dc)?;
        }
        let dv = self.delta_v.fraction;
        if !(0.0..1.0).contains(&dv) {
            return Err(Error::OutOfRange {
                field: "delta_v.fraction".into(),
                value: dv,
                range: "[0, 1)",
            });
        }
        if let Some(noise) = &self.start_noise {
            non_negative("start_noise.position", noise.position)?;
            non_negative("start_noise.heading", noise.heading)?;
        }
        point("evader.position", &self.evader.position)?;
        finite("evader.heading", self.evader.heading)?;
        positive("evader.speed", self.evader.speed)?;
        self.evader.behaviour.validate("evader.behaviour")?;
        if self.pursuers.is_empty() {
            return Err(Error::NoPursuers);
        }
        let mut speeds = Vec::with_capacity(self.pursuers.len());
        for (i, p) in self.pursuers.iter().enumerate() {
            let prefix = format!("pursuers[{i}]");
            point(&format!("{prefix}.position"), &p.position)?;
            finite(&format!("{prefix}.heading"), p.heading)?;
            positive(&format!("{prefix}.speed"), p.speed)?;
            if let Some(error) = &p.model_error {
                for (name, d) in [
                    ("actuation", &error.actuation),
                    ("own_estimate", &error.own_estimate),
                    ("evader_estimate", &error.evader_estimate),
                ] {
                    finite(&format!("{prefix}.model_error.{name}.factor"), d.factor)?;
                    finite(&format!("{prefix}.model_error.{name}.offset"), d.offset)?;
                }
            }
            speeds.push(self.resolve_speeds(i, p)?);
        }
        if let Some(dc) = self.capture_distance {
            for (i, p) in self.pursuers.iter().enumerate() {
                let distance = (p.position - self.evader.position).norm();
                if distance <= dc {
                    return Err(Error::CapturedAtStart {
                        pursuer: i,
                        distance,
                        capture_distance: dc,
                    });
                }
            }
        }
        self.validate_goal()?;
        Ok(speeds)
    }

    /// The goal's rules: a finite centre, a positive radius, an evader that does not
    /// start inside it, and a goal for a goal-seeking evader.
    fn validate_goal(&self) -> Result<(), Error> {
        let Some(goal) = &self.goal else {
            if self.evader.behaviour == BehaviourSpec::GoalSeeking {
                return Err(Error::NoGoal);
            }
            return Ok(());
        };
        point("goal.position", &goal.position)?;
        positive("goal.radius", goal.radius)?;
        let distance = (self.evader.position - goal.position).norm();
        if distance <= goal.radius {
            return Err(Error::StartsAtGoal {
                distance,
                radius: goal.radius,
            });
        }
        Ok(())
    }

    /// Parses a scenario from TOML text. Unknown keys, wrong types and positions
    /// that are not two numbers are errors here; the values are checked by
    /// [`Scenario::check`] (or by [`PursuitGame::new`](crate::PursuitGame::new)).
    pub fn from_toml_str(text: &str) -> Result<Self, Error> {
        Ok(toml::from_str(text)?)
    }

    /// The scenario as a TOML template to edit: every set field, defaults included,
    /// each explained in a comment above it (with its default where it has one);
    /// the optional keys that are not set, commented out with their default or an
    /// example; and, in place of the evader's behaviour, the other behaviours with
    /// every field (the smart evader's with its defaults). It parses back to this
    /// scenario.
    pub fn to_toml(&self) -> Result<String, Error> {
        crate::template::template(self)
    }

    /// Reads and parses a TOML scenario file (see [`Scenario::from_toml_str`]; the
    /// values are checked by [`Scenario::check`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text = fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text)
    }

    /// Checks the scenario and writes it as TOML ([`Scenario::to_toml`]),
    /// atomically: the text goes to a temporary file in the same directory, is
    /// flushed to disk, then renamed over `path`, so a reader never sees a
    /// half-written file and an invalid scenario writes nothing.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        self.checked_speeds()?;
        let path = path.as_ref();
        skfacl_io::write_atomic(path, self.to_toml()?.as_bytes()).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// A [`Scenario`] that passed [`Scenario::check`], with the pursuers' resolved
/// speeds and the episode length: the only kind a
/// [`PursuitGame`](crate::PursuitGame) is built from.
///
/// It reads like the scenario it wraps (`valid.pursuers`, through `Deref`) but
/// cannot be changed; [`ValidScenario::into_inner`] gives the scenario back for
/// editing, and a further check. Serialises as [`Scenario`] and is checked again
/// when deserialised.
///
/// ```
/// use skfacl_pursuit_game::{PursuitGame, Scenario};
///
/// let valid = Scenario::case2().check()?;
/// assert_eq!(valid.num_steps(), 200);
/// assert!((valid.pursuer_speeds()[0].true_speed - 31.5).abs() < 1e-12);
/// let game = PursuitGame::new(valid)?; // not checked again
/// # let _ = game;
/// let bad = Scenario::case2().with_dt(0.0).check().unwrap_err();
/// assert_eq!(bad.to_string(), "dt = 0: must be positive");
/// # Ok::<(), skfacl_pursuit_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Scenario", into = "Scenario")]
pub struct ValidScenario {
    scenario: Scenario,
    speeds: Vec<PursuerSpeeds>,
    num_steps: usize,
}

impl ValidScenario {
    /// The checked scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The scenario, to edit (and check again).
    pub fn into_inner(self) -> Scenario {
        self.scenario
    }

    /// Every pursuer's resolved true and believed speeds, in scenario order (see
    /// [`Scenario::pursuer_speeds`]).
    pub fn pursuer_speeds(&self) -> &[PursuerSpeeds] {
        &self.speeds
    }

    /// Steps of an episode that is not ended early by a capture, at most
    /// [`MAX_EPISODE_STEPS`] (see [`Scenario::num_steps`]).
    pub fn num_steps(&self) -> usize {
        self.num_steps
    }
}

impl Deref for ValidScenario {
    type Target = Scenario;

    fn deref(&self) -> &Scenario {
        &self.scenario
    }
}

impl TryFrom<Scenario> for ValidScenario {
    type Error = Error;

    fn try_from(scenario: Scenario) -> Result<Self, Error> {
        let speeds = scenario.checked_speeds()?;
        let num_steps = scenario.num_steps();
        Ok(Self {
            scenario,
            speeds,
            num_steps,
        })
    }
}

impl From<ValidScenario> for Scenario {
    fn from(valid: ValidScenario) -> Self {
        valid.scenario
    }
}

pub(crate) fn finite(field: &str, value: f64) -> Result<(), Error> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::NotFinite {
            field: field.to_owned(),
            value,
        })
    }
}

pub(crate) fn positive(field: &str, value: f64) -> Result<(), Error> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(Error::NotPositive {
            field: field.to_owned(),
            value,
        })
    }
}

pub(crate) fn non_negative(field: &str, value: f64) -> Result<(), Error> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(Error::Negative {
            field: field.to_owned(),
            value,
        })
    }
}

fn point(field: &str, p: &Point2<f64>) -> Result<(), Error> {
    finite(&format!("{field}.x"), p.x)?;
    finite(&format!("{field}.y"), p.y)
}

/// Positions as `[x, y]` in scenario files, with an error that says what is wrong
/// with any other length (`position: expected 2 numbers [x, y], got 3`) instead of
/// nalgebra's "invalid length 2, expected a matrix array".
mod xy {
    use super::{Deserializer, Point2, SeqAccess, Serialize, Serializer, Visitor, de, fmt};

    pub(super) fn serialize<S: Serializer>(
        p: &Point2<f64>,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        [p.x, p.y].serialize(serializer)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Point2<f64>, D::Error> {
        deserializer.deserialize_seq(XyVisitor)
    }

    struct XyVisitor;

    impl<'de> Visitor<'de> for XyVisitor {
        type Value = Point2<f64>;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a position as 2 numbers [x, y]")
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
            let mut xy = [0.0; 2];
            let mut count = 0usize;
            while let Some(value) = seq.next_element::<Number>()? {
                if let Some(slot) = xy.get_mut(count) {
                    *slot = value.0;
                }
                count += 1;
            }
            if count == 2 {
                Ok(Point2::new(xy[0], xy[1]))
            } else {
                Err(de::Error::custom(format_args!(
                    "position: expected 2 numbers [x, y], got {count}"
                )))
            }
        }
    }

    /// One coordinate: any TOML number (`3` as well as `3.0`).
    struct Number(f64);

    impl<'de> serde::Deserialize<'de> for Number {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            deserializer.deserialize_f64(NumberVisitor)
        }
    }

    struct NumberVisitor;

    impl Visitor<'_> for NumberVisitor {
        type Value = Number;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a number in position [x, y]")
        }

        fn visit_f64<E: de::Error>(self, value: f64) -> Result<Number, E> {
            Ok(Number(value))
        }

        fn visit_i64<E: de::Error>(self, value: i64) -> Result<Number, E> {
            Ok(Number(value as f64))
        }

        fn visit_u64<E: de::Error>(self, value: u64) -> Result<Number, E> {
            Ok(Number(value as f64))
        }
    }
}

#[cfg(test)]
// Exact equality is the property under test: values are copied through or exactly
// representable.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn presets_match_section_5_1() {
        let c1 = Scenario::case1();
        assert_eq!(c1.pursuers.len(), 2);
        assert_eq!(c1.pursuers[0].position, Point2::new(2500.0, -1500.0));
        assert_eq!(c1.pursuers[1].position, Point2::new(3200.0, 2500.0));
        assert_eq!(c1.evader.position, Point2::new(-500.0, -500.0));
        assert_eq!(
            [
                c1.pursuers[0].heading,
                c1.pursuers[1].heading,
                c1.evader.heading
            ],
            [0.0, 3.0, 0.25]
        );
        assert_eq!(c1.evader.speed, 50.0);
        assert!(c1.pursuers.iter().all(|p| p.speed == 45.0));
        assert_eq!(c1.num_steps(), 200);
        assert_eq!(c1.delta_v.fraction, 0.0);
        let c2 = Scenario::case2();
        assert_eq!(c2.delta_v.reading, DvReading::Actuation);
        assert_eq!(c2.delta_v.fraction, 0.3);
        assert_eq!(c2.evader.behaviour, BehaviourSpec::Straight);
        assert!(matches!(
            Scenario::case3().evader.behaviour,
            BehaviourSpec::Smart(_)
        ));
        for name in PRESETS {
            Scenario::preset(name).unwrap().check().unwrap();
        }
        assert!(matches!(
            Scenario::preset("case4"),
            Err(Error::UnknownPreset { name, .. }) if name == "case4"
        ));
    }

    #[test]
    fn dv_readings_give_the_documented_speeds() {
        // Hand values for v_p = 45, v_e = 50, dv = 0.3.
        let cases = [
            (DvReading::Actuation, [31.5, 45.0, 50.0]),
            (DvReading::EstimateOwn, [45.0, 58.5, 50.0]),
            (DvReading::EstimateEvader, [45.0, 45.0, 36.5]),
        ];
        for (reading, [t, b, e]) in cases {
            let speeds = Scenario::case1()
                .with_speed_error(reading, 0.3)
                .pursuer_speeds()
                .unwrap();
            for s in speeds {
                assert!((s.true_speed - t).abs() < 1e-12, "{reading:?} {s:?}");
                assert!((s.believed_speed - b).abs() < 1e-12, "{reading:?} {s:?}");
                assert!(
                    (s.believed_evader_speed - e).abs() < 1e-12,
                    "{reading:?} {s:?}"
                );
                // Every reading is optimistic: believed ratio v_p/v_e above the true one.
                assert!(s.believed_speed / s.believed_evader_speed >= s.true_speed / 50.0);
            }
        }
        // dv = 0: truth equals knowledge whatever the reading.
        for reading in [
            DvReading::Actuation,
            DvReading::EstimateOwn,
            DvReading::EstimateEvader,
        ] {
            let s = Scenario::case1()
                .with_speed_error(reading, 0.0)
                .pursuer_speeds()
                .unwrap();
            assert_eq!(
                s[1],
                PursuerSpeeds {
                    true_speed: 45.0,
                    believed_speed: 45.0,
                    believed_evader_speed: 50.0
                }
            );
        }
    }

    #[test]
    fn own_model_error_replaces_delta_v() {
        let mut s = Scenario::case2();
        s.pursuers[1].model_error = Some(ModelError {
            actuation: SpeedDistortion {
                factor: 1.0,
                offset: -5.0,
            },
            own_estimate: SpeedDistortion::IDENTITY,
            evader_estimate: SpeedDistortion {
                factor: 1.1,
                offset: 0.0,
            },
        });
        let speeds = s.pursuer_speeds().unwrap();
        assert!((speeds[0].true_speed - 31.5).abs() < 1e-12);
        assert_eq!(speeds[1].true_speed, 40.0);
        assert_eq!(speeds[1].believed_speed, 45.0);
        assert!((speeds[1].believed_evader_speed - 55.0).abs() < 1e-12);
    }

    fn field_of(e: Error) -> String {
        match e {
            Error::NotFinite { field, .. }
            | Error::NotPositive { field, .. }
            | Error::Negative { field, .. }
            | Error::OutOfRange { field, .. }
            | Error::NotIncreasing { field, .. } => field,
            other => format!("{other:?}"),
        }
    }

    #[test]
    fn validation_names_the_field() {
        let bad = |f: &dyn Fn(&mut Scenario)| {
            let mut s = Scenario::case3();
            f(&mut s);
            field_of(s.check().unwrap_err())
        };
        assert_eq!(bad(&|s| s.pursuers[1].speed = -3.0), "pursuers[1].speed");
        assert_eq!(
            bad(&|s| s.pursuers[0].position.y = f64::NAN),
            "pursuers[0].position.y"
        );
        assert_eq!(
            bad(&|s| s.evader.position.x = f64::INFINITY),
            "evader.position.x"
        );
        assert_eq!(bad(&|s| s.evader.heading = f64::NAN), "evader.heading");
        assert_eq!(bad(&|s| s.evader.speed = 0.0), "evader.speed");
        assert_eq!(bad(&|s| s.dt = 0.0), "dt");
        assert_eq!(bad(&|s| s.dt = f64::NAN), "dt");
        assert_eq!(
            bad(&|s| s.capture_distance = Some(-1.0)),
            "capture_distance"
        );
        assert_eq!(bad(&|s| s.delta_v.fraction = 1.0), "delta_v.fraction");
        assert_eq!(bad(&|s| s.delta_v.fraction = -0.1), "delta_v.fraction");
        assert_eq!(bad(&|s| s.delta_v.fraction = f64::NAN), "delta_v.fraction");
        assert_eq!(
            bad(&|s| s.start_noise = Some(StartNoise {
                position: -1.0,
                heading: 0.0
            })),
            "start_noise.position"
        );
        assert_eq!(
            bad(&|s| s.pursuers[1].model_error = Some(ModelError {
                actuation: SpeedDistortion {
                    factor: -1.0,
                    offset: 0.0
                },
                ..ModelError::default()
            })),
            "pursuers[1].true_speed"
        );
        assert_eq!(
            bad(&|s| s.pursuers[0].model_error = Some(ModelError {
                own_estimate: SpeedDistortion {
                    factor: f64::NAN,
                    offset: 0.0
                },
                ..ModelError::default()
            })),
            "pursuers[0].model_error.own_estimate.factor"
        );
        // EstimateEvader with a pursuer so fast that the believed evader speed is <= 0.
        assert_eq!(
            bad(&|s| {
                s.pursuers[0].speed = 200.0;
                s.delta_v = DeltaV {
                    reading: DvReading::EstimateEvader,
                    fraction: 0.5,
                };
            }),
            "pursuers[0].believed_evader_speed"
        );
        let mut s = Scenario::case1();
        s.horizon = 0.5;
        assert!(matches!(
            s.check(),
            Err(Error::HorizonShorterThanStep { horizon, dt }) if horizon == 0.5 && dt == 1.0
        ));
        s.pursuers.clear();
        s.horizon = 10.0;
        assert!(matches!(s.check(), Err(Error::NoPursuers)));
        let near = Scenario::case1().with_capture_distance(Some(3200.0));
        assert!(matches!(
            near.check(),
            Err(Error::CapturedAtStart { pursuer: 0, .. })
        ));
        // A pursuer faster than the evader is fine.
        let mut fast = Scenario::case1();
        fast.pursuers[0].speed = 80.0;
        fast.check().unwrap();
    }

    #[test]
    fn error_message_reads_like_the_brief() {
        let mut s = Scenario::case1();
        s.pursuers[1].speed = -3.0;
        assert_eq!(
            s.check().unwrap_err().to_string(),
            "pursuers[1].speed = -3: must be positive"
        );
    }

    #[test]
    fn step_count_absorbs_rounding() {
        let s = Scenario::case1().with_dt(0.1).with_horizon(20.0);
        assert_eq!(s.num_steps(), 200);
        assert_eq!(
            Scenario::case1()
                .with_dt(3.0)
                .with_horizon(10.0)
                .num_steps(),
            3
        );
        assert_eq!(
            Scenario::case1().with_dt(1.0).with_horizon(1.0).num_steps(),
            1
        );
    }
}
