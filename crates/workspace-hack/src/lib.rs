//! No code. This crate only exists for its `Cargo.toml`: a dev-dependency of every
//! member of the skfacl workspace that pins one feature set for the dependencies
//! they share, so that the tests and examples of any one crate reuse the
//! dependencies a workspace build compiled instead of building them again.
