//! Cross-crate integration tests: the `skfacl` binary end to end.

#[macro_use]
#[path = "support/binary.rs"]
mod binary;
mod checkpoints;
mod cli;
mod readme;
mod seeds;
mod sweeps;
mod two_sided;
