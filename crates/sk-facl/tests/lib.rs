//! Integration tests of `sk-facl`.

// Some values are exact by construction (same inputs, same operations).
#![allow(clippy::float_cmp)]

mod composition;
mod rewards;
