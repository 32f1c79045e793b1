//! # skfacl-facl
//!
//! Fuzzy actor–critic learning (FACL, paper section 2.2): an actor and a critic that
//! share one zero-order TSK fuzzy inference system and its firing strengths
//! (eqs. 5 and 10), Gaussian exploration (eq. 8), and TD(0) updates of both
//! consequent vectors (eqs. 4 and 12), with optional eligibility traces
//! (FACL(lambda), beyond the paper).
//!
//! It sits between `skfacl-fuzzy` (the rule grid, [`FuzzyInference`]) and `sk-facl`,
//! which adds the Apollonius-circle knowledge controller and drives a learner through
//! the narrow [`Learner`] trait.
//!
//! - [`Learner`], [`Action`], [`Transition`]: choose `(a, a')` for a state, learn from
//!   one transition.
//! - [`Facl`]: the learner, generic over the FIS and the [`Update`];
//!   [`Facl::paper_grid`] is the paper's 3 x 3 grid (27 rules, 8 firing).
//! - [`FaclParams`] -> [`FaclParams::check`] -> [`FaclValidParams`]: hyperparameters,
//!   defaulting to the paper's `alpha_L = beta_L = 0.001`, `gamma = 0.93`,
//!   `sigma = 0.02` and no traces. FACL(lambda) is the same learner with
//!   [`FaclParams::with_trace`] ([`TraceKind::Accumulating`], or
//!   [`TraceKind::Replacing`] by the max rule) and [`FaclParams::with_lambda`];
//!   `gamma lambda = 0` is one-step FACL bit for bit. [`FaclLambdaParams`] is the earlier nested form
//!   (and [`FaclLambda`] the earlier name), kept so old code and JSON still work.
//! - [`FaclCore`]: what every update rule shares, public so other fuzzy learners can
//!   be built on it: the FIS and the consequents, the firing cache (each state is
//!   fuzzified once in the usual loop; nothing allocates per step), the actions,
//!   eq. (4)'s TD error, and divergence detection ([`Error::Diverged`] instead of
//!   NaN, the learner left as before the call) with rollback. [`FaclCore::td_step`]
//!   hands an update an [`UpdateStep`].
//! - [`Update`]: how an [`UpdateStep`] changes the consequents, one required method (a
//!   closure is one). [`OneStep`] is eq. (12); [`Traces`], the default, is
//!   [`OneStep`] without traces and accumulating or replacing eligibility traces
//!   otherwise.
//! - [`StandardNormal`]: the exploration noise, `rand_distr`'s ziggurat ported with
//!   `skfacl-lanes`' pure-Rust `exp` and `ln`, so a seed gives the same draws on
//!   every platform.
//! - Policy files: [`Facl::save`], [`Facl::load`], [`Facl::load_expecting`]
//!   (versioned JSON, atomic writes, [`PolicyFile`]) and [`Facl::rule_table`].
//!
//! ```
//! use rand::SeedableRng;
//! use rand_chacha::ChaCha8Rng;
//! use skfacl_facl::{Facl, FaclParams, Learner, Transition};
//!
//! // A one-step task whose best action is 0.3 everywhere: reward -(a' - 0.3)^2.
//! let params = FaclParams::default()
//!     .with_critic_rate(0.2)
//!     .with_actor_rate(0.2)
//!     .with_sigma(0.3)
//!     .check()?;
//! let mut facl = Facl::new(Facl::paper_grid(), params);
//! let mut rng = ChaCha8Rng::seed_from_u64(42);
//! let state = [1.0, -0.2, 0.4];
//! for _ in 0..5_000 {
//!     let action = facl.act(&state, &mut rng)?;
//!     let reward = -(action.explored - 0.3).powi(2);
//!     facl.learn(&Transition::new(&state, action, reward, &state, true))?;
//! }
//! assert!((facl.greedy(&state)? - 0.3).abs() < 0.05);
//! println!("{}", facl.rule_table());
//! # Ok::<(), skfacl_facl::Error>(())
//! ```
//!
//! With one-step TD a reward at the end of an episode reaches the early states only
//! as the critic learns to pass it back, step by step; FACL(lambda)'s traces hand it
//! to every state of the episode at once:
//!
//! ```
//! use rand::SeedableRng;
//! use rand_chacha::ChaCha8Rng;
//! use skfacl_facl::{Facl, FaclParams, Learner, TraceKind, Transition};
//!
//! /// Ten steps closing the distance from 9 to 0; only the last one is rewarded.
//! fn episode<L: Learner>(learner: &mut L) -> Result<(), L::Error> {
//!     let mut rng = ChaCha8Rng::seed_from_u64(3);
//!     learner.start_episode();
//!     for t in 0..10 {
//!         let (s, next) = ([9.0 - t as f64, 0.0, 0.0], [8.0 - t as f64, 0.0, 0.0]);
//!         let action = learner.act(&s, &mut rng)?;
//!         let last = t == 9;
//!         let reward = if last { 1.0 } else { 0.0 };
//!         learner.learn(&Transition::new(&s, action, reward, &next, last))?;
//!     }
//!     Ok(())
//! }
//!
//! let one_step = FaclParams::default().with_critic_rate(0.5).with_gamma(1.0);
//! let traced = one_step.with_trace(TraceKind::Accumulating).with_lambda(0.9);
//! let mut plain = Facl::new(Facl::paper_grid(), one_step.check()?);
//! let mut traced = Facl::new(Facl::paper_grid(), traced.check()?);
//! episode(&mut plain)?;
//! episode(&mut traced)?;
//! // Rule 22 ("distance is positive far", angle and rate zero) fires early only.
//! assert_eq!(plain.critic()[22], 0.0);
//! assert!(traced.critic()[22] > 0.0);
//! # Ok::<(), skfacl_facl::Error>(())
//! ```
//!
//! Where the paper is ambiguous (equal learning rates despite `beta_L < alpha_L`,
//! Algorithm 1's "12 consequents"), the reading taken is documented on the item and
//! in `docs/paper-mapping.md`.

mod core;
mod error;
mod facl;
mod lambda_params;
mod learner;
mod normal;
mod params;
mod policy;
mod setters;
#[cfg(test)]
mod test_systems;
mod traces;
mod update;
mod ziggurat_tables;

pub use crate::core::{FaclCore, FaclLanes, UpdateStep};
pub use error::{Error, Quantity};
pub use facl::{Facl, FaclLambda};
pub use lambda_params::FaclLambdaParams;
pub use learner::{Action, Learner, LearnerState, Snapshot, Transition};
pub use normal::StandardNormal;
pub use params::{FaclParams, FaclValidParams, TraceKind};
pub use policy::{POLICY_FORMAT, POLICY_VERSION, PolicyFile};
pub use skfacl_fuzzy::{Firing, FuzzyInference, RuleGrid};
pub use traces::{TRACE_CUTOFF, Traces};
pub use update::{OneStep, Update};
