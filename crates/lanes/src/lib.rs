//! Lane-wise `exp`, `ln`, `sin_cos`, `atan2` and `hypot` for `f64` whose bits do
//! not depend on the lane width or on the CPU's instruction set.
//!
//! The workspace's hot paths call these functions for headings and bearings
//! (`atan2`, `sin_cos`, `hypot`) and in the ziggurat normal sampler of
//! `skfacl-facl` (`exp` in the wedge test, `ln` in the tail). A trainer that
//! advances K runs in lockstep, one SIMD lane per run, needs each lane to give the
//! bits that the same run gives alone: the single-run code calls the scalar
//! functions, the lockstep code the lane-wise ones, and both get the same bits.
//!
//! Every function comes twice: a scalar one (`exp`) and a lane-wise one over
//! `[f64; N]` (`exp_lanes`), and both give the same bits: the scalar function
//! gives the bits of `exp_lanes([x])[0]`. For `exp`, `ln` and `hypot` it *is*
//! that one-lane case. `sin_cos` and `atan2`, the two on the hot paths, have
//! scalar versions of their own that branch where the lane kernel selects: they
//! compute only the path the selects would pick, with the same operations in
//! the same order, which is faster one call at a time; the tests compare them
//! with the lane kernel bit for bit (a deterministic sweep of ten million
//! inputs per function, every input class, and random lanes). The lane
//! kernels are written so that the lanes cannot diverge:
//! - no branches on data: both sides of every choice are computed and one is
//!   picked (a select, or a blend once vectorised); special values (NaN, infinities,
//!   signed zeros, subnormals) go through the same arithmetic and are patched by
//!   selects at the end;
//! - no tables indexed by data: the few range-reduction constants are chosen by
//!   selects;
//! - plain IEEE `+ - * / sqrt`, integer bit operations and min/max only, each of
//!   which is correctly rounded or exact on every target; no `mul_add` (Rust never
//!   fuses a multiply and an add on its own), so SSE2, AVX2, AVX-512 and scalar
//!   code give the same bits;
//! - integer/float conversions by the `1.5 * 2^52` trick (an add and a bit
//!   cast), which vectorise on SSE2 where packed `f64 <-> i64` conversions do not
//!   exist.
//!
//! The algorithms and coefficients are musl's (FreeBSD's `msun`), rearranged to
//! be branch-free; see each function for the argument range where its accuracy
//! holds. Measured maximum errors against a 128-bit reference (`cargo run
//! --release -p skfacl-lanes --example accuracy`: 10,000,000 inputs per
//! function; the README has the full table, with libm's errors on
//! the same inputs, and the speeds from `cargo bench -p skfacl-lanes`):
//!
//! | function | inputs | max ulp | libm's max ulp |
//! | --- | --- | ---: | ---: |
//! | [`exp`] | `[-745.13, 709.78]`, `[-1, 1]` | 0.878 | 0.878 |
//! | [`ln`] | all positive floats, `[0.5, 2]` | 0.832 | 0.832 |
//! | [`sin_cos`] (sin) | `[-pi, pi]`, `[-1e5, 1e5]`, `[-2^20, 2^20]` | 0.789 | 0.789 |
//! | [`sin_cos`] (cos) | the same | 0.779 | 0.779 |
//! | [`atan2`] | `[-1e3, 1e3]^2`, `±2^[-600, 600]` | 1.585 | 1.464 |
//! | [`hypot`] | `[-1e3, 1e3]^2`, `±2^[-1074, 1023]` | 1.002 | 1.002 |
//!
//! ```
//! use skfacl_lanes::{atan2, atan2_lanes, exp, exp_lanes, sin_cos_lanes};
//!
//! let x = [0.5, -1.25, 3.0, 700.0];
//! let e = exp_lanes(x);
//! for (lane, &xi) in x.iter().enumerate() {
//!     assert_eq!(e[lane].to_bits(), exp(xi).to_bits());
//! }
//! let (s, c) = sin_cos_lanes([0.0, 1.0]);
//! assert_eq!((s[0], c[0]), (0.0, 1.0));
//! assert!((s[1] - 0.841_470_984_807_896_5).abs() < 1e-15);
//! assert_eq!(atan2_lanes([1.0; 2], [1.0; 2])[1], atan2(1.0, 1.0));
//! ```

// The coefficients are written as musl prints them (21 significant digits), so
// that they can be checked against its source; each parses to the same double
// as its shortest form.
#![allow(clippy::excessive_precision)]

mod atan2;
mod bits;
mod exp;
mod hypot;
mod ln;
mod sin_cos;

pub use atan2::{atan2, atan2_lanes};
pub use exp::{exp, exp_lanes};
pub use hypot::{hypot, hypot_lanes};
pub use ln::{ln, ln_lanes};
pub use sin_cos::{SIN_COS_MAX, sin_cos, sin_cos_lanes};
