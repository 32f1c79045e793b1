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
//! | [`harness`] | `skfacl-bench-harness` | reproduction, figures, result files |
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

pub mod report;

pub use sk_facl as sk;
pub use skfacl_apollonius as apollonius;
pub use skfacl_bench_harness as harness;
pub use skfacl_facl as facl;
pub use skfacl_fuzzy as fuzzy;
pub use skfacl_pursuit_game as game;
