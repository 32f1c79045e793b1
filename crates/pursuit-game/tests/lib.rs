//! Integration tests of skfacl-pursuit-game, one binary built from modules.
#![allow(
    clippy::disallowed_methods,
    reason = "tests compute expected values and inputs with std's math"
)]
// Exact float equality is asserted only where values are copied through or exactly
// representable (times k * dt with dt = 1, preset constants, bitwise replays).
#![allow(clippy::float_cmp)]

// First: its `impl_tree!` macro is used by the modules below.
#[macro_use]
#[path = "../../../tests/support/tree_edit.rs"]
mod tree_edit;

mod cases;
mod conformance;
mod duel;
mod fuzz_scenario;
mod props;
mod scenario_files;
mod strategies;
#[path = "../../../tests/support/text_mutation.rs"]
mod text_mutation;
