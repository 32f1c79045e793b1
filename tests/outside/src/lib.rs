//! A user's crate on the `skfacl` facade, built without its default features: every
//! part the trainer accepts, written here with its own error type, composed and
//! trained through `skfacl::sk::train`.
//!
//! Two tugs chase a buoy that drifts on a slow circle across a harbour:
//!
//! - [`harbour`]: the [`Environment`](skfacl::game::Environment) (`Harbour`), its
//!   metrics and its [`HarbourError`](harbour::HarbourError);
//! - [`aim`]: a [`GuideLaw`](skfacl::apollonius::GuideLaw) (`AimAhead`, lead
//!   pursuit) and its [`AimError`](aim::AimError);
//! - [`ramp`]: a [`FuzzyInference`](skfacl::fuzzy::FuzzyInference) (`RampFis`, two
//!   ramps per input) for the facade's `Facl` learner, and its
//!   [`FisError`](ramp::FisError);
//! - [`table`]: a [`Learner`](skfacl::facl::Learner) of its own
//!   (`TableLearner`) and its [`TableError`](table::TableError);
//! - [`crew`]: the mixed team, `Box<dyn Learner<Error = CrewError>>`, one fuzzy seat
//!   and one table seat;
//! - [`senses`]: a [`FeatureMap`](skfacl::sk::FeatureMap) (`RangeBearing`) and a
//!   [`Reward`](skfacl::sk::Reward) (`Closing`).
//!
//! Where today's API hands a user's error back only as a boxed or stringly error,
//! the code says so with a comment starting `DOWNCAST:`.

pub mod aim;
pub mod crew;
pub mod harbour;
pub mod ramp;
pub mod senses;
pub mod table;
