//! The integration tests of `skfacl-lanes`: lanes against the scalar function
//! bit for bit, errors against `libm`, and the special values.

mod accuracy;
mod fixed_bits;
mod lanes;
mod special;
mod support;
mod sweep;
