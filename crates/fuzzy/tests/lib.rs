//! Integration tests of `skfacl-fuzzy`: properties of partitions and rule grids, and
//! hand-computed values for the paper's partitions.

// Hand-computed memberships are exact binary fractions: exact comparison is the point.
#![allow(clippy::float_cmp)]

mod paper_values;
mod properties;
mod strategies;
