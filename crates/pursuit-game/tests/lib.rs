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

/// An error and its sources joined by `": "`, as a reporter prints it (a wrapping
/// error's own message does not repeat its source).
fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(cause) = source {
        text.push_str(": ");
        text.push_str(&cause.to_string());
        source = cause.source();
    }
    text
}

mod cases;
mod conformance;
mod duel;
mod fuzz_scenario;
mod props;
mod scenario_files;
mod strategies;
#[path = "../../../tests/support/text_mutation.rs"]
mod text_mutation;
