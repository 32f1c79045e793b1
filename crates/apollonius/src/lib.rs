//! # skfacl-apollonius
//!
//! Apollonius-circle geometry and guide laws: the *knowledge controller* of SK-FACL
//! (paper section 4.1, eqs. 13-24). Given what a pursuer believes about an
//! engagement (positions, headings, estimated speeds `v_p hat`, `v_e hat`), a
//! [`GuideLaw`] commands a heading; SK-FACL adds the fuzzy actor's correction to it.
//!
//! It depends on no other crate of the workspace; `skfacl-pursuit-game` and
//! `sk-facl` build on the types defined here.
//!
//! - Geometry: [`ApolloniusCircle`] (eqs. 13-15, with [`Locus`] keeping the circle
//!   and the `zeta = 1` bisector apart), [`CaptureCone`] (eqs. 17-19) and the
//!   closed-form straight-line [`Intercept`] ([`Engagement::intercept`]).
//! - Laws: [`Apollonius`] (eq. 24), [`PurePursuit`], [`ParallelNavigation`],
//!   [`ProportionalNavigation`], [`Fixed`]; any closure
//!   `Fn(&Engagement) -> Result<f64, Error>` is a law too.
//! - An evader's law that reads several engagements (its goal and every pursuer, see
//!   [`GuideLaw::heading_in_context`]): [`ApolloniusEvasion`], which keeps out of
//!   the pursuers' Apollonius discs on its way to a goal; and the pursuers'
//!   counterpart, [`GoalGuard`], which intercepts the evader's course to its goal.
//!
//! Every law returns either a finite heading in `(-pi, pi]` or a typed [`Error`]
//! (tested for arbitrary finite inputs):
//!
//! | input | `Apollonius` | `PurePursuit` | `ParallelNavigation` | `ProportionalNavigation` | `Fixed` |
//! |---|---|---|---|---|---|
//! | NaN / inf field | `NonFinite` | `NonFinite` | `NonFinite` | `NonFinite` | `NonFinite` |
//! | negative speed or `dt` | `Negative` | `Negative` | `Negative` | `Negative` | `Negative` |
//! | `P = E` | evader heading | evader heading | evader heading | own heading | its heading |
//! | `v_p = 0` | `ZeroSpeed` | `beta` | `ZeroSpeed` | finite | its heading |
//! | `v_e = 0` | `beta` | `beta` | `beta` | finite | its heading |
//! | `zeta >= 1` | eq. 21 for every `alpha` | `beta` | collision course | finite | its heading |
//! | `E - P` beyond `f64::MAX` | `Overflow` | `Overflow` | `Overflow` | `Overflow` | its heading |
//!
//! Tiny positive speeds and huge coordinates (1e12) are ordinary inputs: only
//! `E - P` and speed ratios enter the laws. `ProportionalNavigation` also returns
//! `Overflow` when `N lambda_dot dt` does not fit in an `f64`.
//!
//! ```
//! use skfacl_apollonius::{Apollonius, Engagement, GuideLaw, Point2};
//!
//! // Section 5.1: P0 at (2500, -1500), E0 at (-500, -500) heading 0.25 rad,
//! // v_p = 45, v_e = 50.
//! let e = Engagement {
//!     pursuer: Point2::new(2500.0, -1500.0),
//!     pursuer_heading: 0.0,
//!     evader: Point2::new(-500.0, -500.0),
//!     evader_heading: 0.25,
//!     pursuer_speed: 45.0,
//!     evader_speed: 50.0,
//!     dt: 0.1,
//! };
//! let cone = e.capture_cone()?;
//! assert!((cone.half_angle() - 0.9_f64.asin()).abs() < 1e-15); // eq. 17
//! assert!(e.can_intercept()?);
//!
//! let theta = Apollonius::default().heading(&e)?; // eq. 21 branch here
//! let hit = e.intercept()?.expect("inside the capture cone");
//! assert!((theta - hit.bearing_from(e.pursuer)).abs() < 1e-9);
//! # Ok::<(), skfacl_apollonius::Error>(())
//! ```
//!
//! A new law is a closure. This one flies the Apollonius course where capture is
//! possible and pure pursuit otherwise:
//!
//! ```
//! use skfacl_apollonius::{Apollonius, Engagement, Error, GuideLaw, Point2, PurePursuit};
//!
//! let apollonius = Apollonius::default();
//! let hybrid = |e: &Engagement| -> Result<f64, Error> {
//!     if e.can_intercept()? { apollonius.heading(e) } else { PurePursuit.heading(e) }
//! };
//!
//! let mut e = Engagement {
//!     pursuer: Point2::new(0.0, 0.0),
//!     pursuer_heading: 0.0,
//!     evader: Point2::new(100.0, 0.0),
//!     evader_heading: std::f64::consts::PI - 0.2, // coming at the pursuer
//!     pursuer_speed: 45.0,
//!     evader_speed: 50.0,
//!     dt: 0.1,
//! };
//! assert_eq!(hybrid.heading(&e)?, apollonius.heading(&e)?);
//! e.evader_heading = 0.0; // running directly away
//! assert_eq!(hybrid.heading(&e)?, PurePursuit.heading(&e)?);
//! # Ok::<(), Error>(())
//! ```
//!
//! Feature `serde` makes engagements, geometry and laws (de)serialisable; laws and
//! cones are validated on load.

// One allowance for every unit-test module of the crate (the library itself is
// still linted without it): tests compute expected values with std's math and
// compare values that are exact by construction exactly.
#![cfg_attr(test, allow(clippy::disallowed_methods, clippy::float_cmp))]

mod angle;
mod apollonius;
mod engagement;
mod error;
mod evasion;
mod geometry;
mod guard;
mod law;
mod navigation;
#[cfg(feature = "serde")]
mod serde_impl;

pub use nalgebra::{Point2, Vector2};

pub use angle::{angle_difference, heading_vector, wrap_angle};
pub use apollonius::{Apollonius, ApolloniusSolution, Branch};
pub use engagement::Engagement;
pub use error::{CustomError, Error};
pub use evasion::ApolloniusEvasion;
pub use geometry::{ApolloniusCircle, CaptureCone, HeadingInterval, Intercept, Locus};
pub use guard::GoalGuard;
pub use law::{Context, Fixed, GuideLaw, PurePursuit};
pub use navigation::{ParallelNavigation, ProportionalNavigation};
