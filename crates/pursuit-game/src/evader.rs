//! Evader behaviours: the [`EvaderBehaviour`] trait, the straight line, scripted
//! heading changes, the smart evader of Case 3, the goal-seeking evader of the duel
//! and the randomised evader, and [`BehaviourSpec`], their serialised choice.
//!
//! The submodules depend on each other one way only: the trait and the simple
//! behaviours, then the scripted and smart evaders, the random evader's parameters,
//! the spec, the random evader that draws specs, and last the builder
//! (`BehaviourSpec::build`).

mod behaviour;
mod builder;
mod random;
mod random_params;
mod scripted;
mod smart;
mod spec;

pub use behaviour::{EvaderBehaviour, GoalSeeking, StraightLine};
pub use random::RandomEvader;
pub use random_params::{MAX_RANDOM_TURNS, RandomEvaderParams};
pub use scripted::{HeadingChange, Scripted};
pub use smart::{SmartEvader, SmartEvaderParams, TurnRule};
pub use spec::BehaviourSpec;
