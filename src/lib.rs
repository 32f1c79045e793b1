//! # skfacl
//!
//! Facade of the skfacl workspace: a reproduction, in Rust, of *Accelerating Fuzzy
//! Actor–Critic Learning via Suboptimal Knowledge for a Multi-Agent Tracking Problem*
//! (SK-FACL). The facade re-exports the member crates as they land so that the
//! top-level `tests/` folder can hold cross-crate integration tests, and it carries
//! the `skfacl` command-line binary.
//!
//! Each member crate can also be used on its own; see `docs/architecture.md`.
