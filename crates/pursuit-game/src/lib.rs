//! # skfacl-pursuit-game
//!
//! The planar pursuit-evasion game of SK-FACL (paper section 2.1, eq. 1): `n >= 1`
//! slow pursuers chase one fast evader; every agent flies at a constant speed and
//! steers by its heading. The game is exposed through a narrow, Gymnasium-like
//! [`Environment`] trait (PettingZoo's parallel API for the pursuers), with a public
//! conformance checker, [`check_env`].
//!
//! It depends on no other crate of the workspace. Guide laws (`skfacl-apollonius`)
//! and learners (`skfacl-facl`, `sk-facl`) sit above it and read its
//! [`Observation`]s.
//!
//! - [`Scenario`]: start states, speeds, horizon, capture distance, evader behaviour
//!   and model error; presets for the paper's Cases 1-3 and TOML files.
//!   [`Scenario::check`] turns it into the [`ValidScenario`] a game runs, with
//!   errors that name the field and value.
//! - Truth versus knowledge: each pursuer has a true speed (what moves) and believed
//!   own and evader speeds (what its guide law is handed). The paper's
//!   "`Delta v = 30 % v_p`" is a [`DeltaV`] with a [`DvReading`]; the default reading
//!   is an actuation error.
//! - [`EvaderBehaviour`]: straight line, scripted turns, the reactive
//!   [`SmartEvader`] of Case 3, and a [`RandomEvader`] that draws one of them per
//!   episode; closures work too.
//! - The two-sided game ([`Scenario::duel`]): the evader has a [`Goal`], the episode
//!   ends when it reaches it or is captured, and [`Payoff`] is its miss if it arrived
//!   uncaptured. A controlled evader ([`BehaviourSpec::Controlled`]) is an agent: its
//!   heading is the last action of each step.
//! - [`PursuitGame`]: the environment; [`EpisodeMetrics`] (sampled and exact minimum
//!   distances, capture times) and optional [`Trajectory`] recording.
//!
//! ```
//! use skfacl_pursuit_game::{Environment, PursuitGame, Scenario};
//!
//! let mut game = PursuitGame::new(Scenario::case3())?; // Delta v = 30 %, smart evader
//! game.set_recording(true);
//! game.reset(0)?;
//! let mut actions = vec![0.0; game.num_actions()];
//! loop {
//!     // Pure pursuit: every pursuer heads for the evader's current position.
//!     let obs = game.observation();
//!     for (a, p) in actions.iter_mut().zip(&obs.pursuers) {
//!         let los = obs.evader.position - p.position;
//!         *a = los.y.atan2(los.x);
//!     }
//!     if game.step(&actions)?.done() {
//!         break;
//!     }
//! }
//! for (i, m) in game.metrics().pursuers.iter().enumerate() {
//!     println!("P{i}: min distance {:.1} (exact {:.1})", m.min_distance, m.min_distance_exact);
//!     assert!(m.min_distance_exact <= m.min_distance);
//! }
//! // The smart evader turned twice (at t = 34 s and 54 s).
//! assert_eq!(game.trajectory().unwrap().evader_turn_times(), vec![34.0, 54.0]);
//! # Ok::<(), skfacl_pursuit_game::Error>(())
//! ```
//!
//! All headings are radians, counter-clockwise from +x, stored wrapped into
//! `(-pi, pi]`. Paper readings taken here are listed in `docs/paper-mapping.md`.

mod check;
mod env;
mod error;
mod evader;
mod file;
mod game;
mod metrics;
mod observation;
mod outcome;
mod presets;
mod rules;
mod scenario;
mod speeds;
mod template;
mod trajectory;
mod valid;
mod validate;

pub use check::{BoxError, CheckConfig, ConformanceError, ConformanceReport, Flatten, check_env};
pub use env::{Environment, Misses, Payoff, Recording, Step};
pub use error::Error;
pub use evader::{
    BehaviourSpec, EvaderBehaviour, GoalSeeking, HeadingChange, MAX_RANDOM_TURNS, RandomEvader,
    RandomEvaderParams, Scripted, SmartEvader, SmartEvaderParams, StraightLine, TurnRule,
};
pub use game::{PursuitGame, wrap_angle};
pub use metrics::{EpisodeMetrics, EvaderMetrics, PursuerMetrics, closest_approach, first_contact};
pub use nalgebra::{Point2, Vector2};
pub use observation::{AgentState, Observation, PursuerObservation};
pub use presets::{DUEL_CAPTURE_DISTANCE, DUEL_GOAL_TIME, PRESETS};
pub use rules::{
    CaptureCheck, DEFAULT_DT, DEFAULT_GOAL_RADIUS, DEFAULT_HORIZON, Goal, MAX_EPISODE_STEPS,
    StartNoise,
};
pub use scenario::{EvaderSpec, PursuerSpec, Scenario};
pub use speeds::{DeltaV, DvReading, ModelError, PursuerSpeeds, SpeedDistortion};
pub use trajectory::{Pose, Trajectory};
pub use valid::ValidScenario;
