//! Integration tests of `sk-facl`.
#![allow(
    clippy::disallowed_methods,
    reason = "tests compute expected values and inputs with std's math"
)]
// Some values are exact by construction (same inputs, same operations).
#![allow(clippy::float_cmp)]

mod batch;
mod boundaries;
mod composition;
mod fuzz_team_policy;
mod guard;
#[path = "../../../tests/support/json_edit.rs"]
mod json_edit;
mod pinned;
mod rewards;
mod support;
#[path = "../../../tests/support/text_mutation.rs"]
mod text_mutation;
mod two_sided;
