//! Integration tests of skfacl-apollonius: one binary built from the modules below.
#![allow(
    clippy::disallowed_methods,
    reason = "tests compute expected values and inputs with std's math"
)]
#![allow(clippy::float_cmp)] // some expected values are exact by construction

mod edge_cases;
mod geometry;
mod intercept;
mod invariance;
mod scenes;
mod strategies;
