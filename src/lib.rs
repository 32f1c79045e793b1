//! # skfacl
//!
//! Facade of the skfacl workspace: a reproduction, in Rust, of *Accelerating Fuzzy
//! Actor–Critic Learning via Suboptimal Knowledge for a Multi-Agent Tracking Problem*
//! (SK-FACL). It re-exports the member crates, so one dependency brings the whole
//! stack, and it carries the `skfacl` command-line binary (`cargo run --release --
//! reproduce`).
//!
//! | module | crate | what it is |
//! |---|---|---|
//! | [`fuzzy`] | `skfacl-fuzzy` | triangular partitions, rule grids, TSK output |
//! | [`apollonius`] | `skfacl-apollonius` | Apollonius geometry and guide laws |
//! | [`game`] | `skfacl-pursuit-game` | the pursuit-evasion environment |
//! | [`facl`] | `skfacl-facl` | the fuzzy actor–critic learner |
//! | [`sk`] | `sk-facl` | guide + learner composition, rewards, training |
//! | [`harness`] | `skfacl-bench-harness` | reproduction, figures, result files (feature `harness`, part of the default `cli`) |
//!
//! Each module re-exports its crate whole, under a short name that rustc's messages
//! use too (`skfacl::facl::Error`). [`prelude`] holds the traits a user's own parts
//! implement, and [`rand`], [`rand_chacha`] and [`nalgebra`] are re-exported for
//! the types those traits name (`Learner::act` takes a `&mut dyn rand::RngCore`, an
//! `Engagement` holds nalgebra points), so a crate on the facade needs no other
//! dependency to implement them. Without default features
//! (`skfacl = { version = "0.1", default-features = false }`) the facade builds the
//! library crates only: no harness, plotting or command-line crates.
//!
//! [`report`] builds what the command line reports (`simulate --json`, `train
//! --json`, `rules`), for any front end that should report the same.
//!
//! ```
//! use skfacl::game::{PursuitGame, Scenario};
//! use skfacl::sk::{LearningConfig, Method, Mode, apollonius, evaluate};
//!
//! let mut game = PursuitGame::new(Scenario::case1())?;
//! let mut kc = LearningConfig::paper().build(Method::KnowledgeControl, apollonius(), 2, 0)?;
//! let metrics = evaluate(&mut kc, &mut game, 0, Mode::Greedy)?;
//! assert_eq!(metrics.pursuers.len(), 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
// The harness row's link, to the module where it is built and to the crate otherwise.
#![cfg_attr(feature = "harness", doc = "[`harness`]: crate::harness")]
#![cfg_attr(
    not(feature = "harness"),
    doc = "[`harness`]: https://docs.rs/skfacl-bench-harness"
)]

pub mod report;

pub mod fuzzy {
    //! Fuzzy inference (crate `skfacl-fuzzy`): triangular partitions, sparse
    //! product rule grids, zero-order TSK output, and the [`FuzzyInference`] trait.
    pub use skfacl_fuzzy::*;
}

pub mod apollonius {
    //! Guide laws (crate `skfacl-apollonius`): Apollonius-circle geometry, the
    //! [`Engagement`] a law sees, and the [`GuideLaw`] trait with its laws.
    pub use skfacl_apollonius::*;
}

pub mod game {
    //! The pursuit-evasion game (crate `skfacl-pursuit-game`): scenarios, the
    //! [`PursuitGame`] and the [`Environment`] trait with [`Misses`] and [`Payoff`].
    pub use skfacl_pursuit_game::*;
}

pub mod facl {
    //! Fuzzy actor–critic learning (crate `skfacl-facl`): the [`Facl`] learner
    //! over any [`FuzzyInference`], and the [`Learner`] and [`Update`] traits.
    pub use skfacl_facl::*;
}

pub mod sk {
    //! SK-FACL (crate `sk-facl`): a guide law plus learners ([`SkFacl`]), state
    //! features ([`FeatureMap`]), rewards ([`Reward`]), and the training and
    //! evaluation functions ([`train`], [`evaluate`], [`train_teams`]).
    pub use sk_facl::*;
}

#[cfg(feature = "harness")]
pub mod harness {
    //! The reproduction harness (crate `skfacl-bench-harness`, feature
    //! `harness`): the paper's experiments, result files and figures.
    pub use skfacl_bench_harness::*;
}

pub mod prelude {
    //! The traits a user's own parts implement, and the generator trait
    //! [`Learner::act`] takes: `use skfacl::prelude::*;`.
    pub use crate::rand::RngCore;
    pub use sk_facl::{Engagements, FeatureMap, Reward};
    pub use skfacl_apollonius::GuideLaw;
    pub use skfacl_facl::Learner;
    pub use skfacl_fuzzy::FuzzyInference;
    pub use skfacl_pursuit_game::{Environment, Misses};
}

// The README's Rust examples, compiled and run as doctests of the facade (only
// under `cargo test --doc`: nothing is added to the library).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

pub use nalgebra;
pub use rand;
pub use rand_chacha;
