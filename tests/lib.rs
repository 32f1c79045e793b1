//! Cross-crate integration tests: the `skfacl` binary end to end.

mod cli;
mod readme;
mod sweeps;
mod two_sided;
