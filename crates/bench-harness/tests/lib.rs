//! Integration tests of `skfacl-bench-harness`: one binary, one module per topic.

mod atomic;
mod common;
mod errors;
mod props;
mod render;
