//! # skfacl-bench-harness
//!
//! The reproduction harness of the SK-FACL workspace: it sits on top of every
//! other crate and turns their results into the files a reader looks at.
//!
//! The crate is layered as `skfacl` lays out its commands: one list at the top,
//! the experiments below it, the engine and the shared helpers at the bottom.
//!
//! - [`jobs`]: the list at the top, [`AnyJob`](jobs::AnyJob), a job of any
//!   sweep as `skfacl jobs` prints it and `skfacl run-job` reads it; the one
//!   module that names every experiment.
//! - The experiments, a module (folder) each, each holding its options, keys,
//!   jobs, result types, report and figures: [`reproduce`], every experiment of
//!   the paper's section 5, run in parallel and deterministically, written as
//!   summaries, CSV files and figures, beside the paper's numbers
//!   ([`reference`](mod@reference)), with [`case3`] (Case 3 under both readings
//!   of a turning evader) inside it; [`study`], [`tune`] (with its ablation) and
//!   [`claims`] hold the measurements behind `skfacl study`, `skfacl tune` and
//!   `skfacl claims`; [`two_sided`] those of the two-sided game (`skfacl
//!   two-sided`, with [`duel_knowledge`] inside it); [`turning`] holds `skfacl
//!   turning` (learning against turning evaders: diagnosis, a tuning search over
//!   evader behaviours, held-out comparison). No experiment imports another:
//!   what two of them share lives in a private leaf module below them.
//! - [`run`]: the one run every sweep is made of ("build the game and the agent,
//!   train, evaluate"), for any method, guide law and number of pursuers.
//! - [`sweep`]: the engine, which names no experiment: sweeps as lists of typed,
//!   independent jobs whose results are kept in the output folder as they
//!   complete: resumable (`--resume`), and runnable one by one by an external
//!   scheduler (`skfacl jobs`, `run-job`, `collect`).
//! - [`plot`]: the figure library, re-exported from `skfacl-plot` (which depends
//!   on no learning crate, only on the file writer `skfacl-io`, for a user who
//!   wants the figures alone).
//!   Describe a [`Figure`] as panels of [`Series`] and [`Annotation`]s, then
//!   [`render`] it to SVG and PNG. The builders [`trajectory_stages`],
//!   [`learning_curves`] and [`sweep_plot`] give the styles of the paper's
//!   Figs. 9–14 and 16, 15 and 17.
//! - [`atomic`]: atomic, durable file replacement for every output (CSV, JSON,
//!   Markdown), so an interrupted run never leaves a half-written file; the
//!   workspace's one writer, `skfacl-io`, re-exported.
//!
//! ```
//! use skfacl_bench_harness::{AgentTrack, render, trajectory_stages};
//!
//! // A straight evader and a pursuer turning after it, 100 steps of 1 s.
//! let evader: Vec<(f64, f64)> = (0..=100).map(|k| (50.0 * k as f64, 0.0)).collect();
//! let pursuer: Vec<(f64, f64)> = (0..=100)
//!     .map(|k| (3000.0 + 10.0 * k as f64, 2000.0 - 20.0 * k as f64))
//!     .collect();
//! let figure = trajectory_stages(
//!     "Knowledge control, no speed error",
//!     &[
//!         AgentTrack::new("E0", evader, true).with_event(60, "E0 turns"),
//!         AgentTrack::new("P0", pursuer, false),
//!     ],
//!     &[25, 50, 75, 100],
//! );
//! assert_eq!(figure.panels.len(), 4);
//!
//! let dir = tempfile::tempdir()?;
//! let [svg, png] = render(&figure, &dir.path().join("fig9"))?;
//! assert!(std::fs::read_to_string(&svg)?.contains("(d) t = 0-100 s"));
//! assert!(std::fs::read(&png)?.starts_with(b"\x89PNG"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod atomic;
pub mod claims;
mod common;
mod error;
pub mod jobs;
pub mod reference;
pub mod reproduce;
pub mod run;
pub mod study;
pub mod sweep;
pub mod tune;
pub mod turning;
pub mod two_sided;

pub use error::Error;
pub use plot::{
    AgentTrack, Annotation, Figure, LineStyle, Marker, Panel, Series, StageOptions,
    learning_curves, render, sweep_plot, trajectory_stages, trajectory_stages_with,
};
/// Case 3 under both readings of a turning evader, under its former path.
pub use reproduce::case3;
/// The figure library (`skfacl-plot`), under its former path.
pub use skfacl_plot as plot;
/// The knowledge study of the two-sided game, under its former path.
pub use two_sided::knowledge as duel_knowledge;
