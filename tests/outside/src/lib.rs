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
//! Every part's own error comes back typed, without a downcast or text matching
//! on this side: the guide law's through `skfacl::apollonius::Error::custom` (read
//! back with `Error::guide_error`), the fuzzy system's through
//! `skfacl::fuzzy::Error::custom` (read back with `Error::learner_error`), and the
//! learners' and the environment's through the trainer's `Error::learner_error` and
//! `Error::environment_error`.

pub mod aim;
pub mod crew;
pub mod harbour;
pub mod ramp;
pub mod senses;
pub mod table;
