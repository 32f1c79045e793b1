//! Apollonius circle (eqs. 13-15), capture cone (eqs. 17-19) and the intercept point.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Point2, Vector2};

use crate::Error;
use crate::angle::heading_vector;
use crate::angle::wrap_angle;
use crate::error::{check_finite_non_negative, check_overflow, check_overflow_xy};

/// The locus `{U : |PU| / |EU| = zeta}` as a plane curve.
///
/// Eqs. (14)-(15) divide by `1 - zeta^2`; this type keeps the three regimes apart
/// instead: a circle enclosing the pursuer for `zeta < 1` (the paper's case), the
/// perpendicular bisector of `PE` for `zeta = 1`, and a circle enclosing the evader
/// for `zeta > 1` (eq. 15 with `|1 - zeta^2|`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Locus {
    /// `zeta != 1`: centre `O` (eq. 14) and radius `r` (eq. 15). With coincident
    /// pursuer and evader this is the single point `P` (radius 0).
    Circle {
        /// Centre `O`.
        center: Point2<f64>,
        /// Radius `r >= 0`.
        radius: f64,
    },
    /// `zeta = 1`: the perpendicular bisector of `PE`.
    Bisector {
        /// Midpoint of `PE`, a point of the line.
        midpoint: Point2<f64>,
        /// Unit vector along the line (`PE` turned by +90 degrees).
        direction: Vector2<f64>,
    },
}

impl Locus {
    /// A point of the locus: at angle `t` (radians, from +x) on the circle, or at
    /// signed distance `t` from the midpoint along the bisector.
    #[must_use]
    pub fn point_at(&self, t: f64) -> Point2<f64> {
        match *self {
            Self::Circle { center, radius } => center + heading_vector(t) * radius,
            Self::Bisector {
                midpoint,
                direction,
            } => midpoint + direction * t,
        }
    }
}

/// The Apollonius circle of a pursuer `P` and an evader `E` for the speed ratio
/// `zeta = v_p / v_e` (eq. 13): the points both reach at the same time when flying
/// straight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApolloniusCircle {
    pursuer: Point2<f64>,
    evader: Point2<f64>,
    zeta: f64,
    locus: Locus,
}

impl ApolloniusCircle {
    /// Builds the locus for pursuer `P`, evader `E` and `zeta >= 0`.
    ///
    /// Eq. (14) is evaluated as `O = P + (P - E) zeta^2 / (1 - zeta^2)` (the same
    /// point, but exact under translation), with `1 - zeta^2` factored as
    /// `(1 - zeta)(1 + zeta)` and, for `zeta > 1`, divided through by `zeta` so
    /// large ratios do not overflow. `zeta = 0` gives the point `P`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite coordinate or `zeta`;
    /// [`Error::Negative`] for `zeta < 0`; [`Error::CoincidentPositions`] for
    /// `zeta = 1` and `P = E` (every point of the plane qualifies);
    /// [`Error::Overflow`] when `P - E`, the centre or the radius overflows (for
    /// example `zeta` within a few ulps of 1 at large distances).
    pub fn new(pursuer: Point2<f64>, evader: Point2<f64>, zeta: f64) -> Result<Self, Error> {
        for (field, value) in [
            ("pursuer.x", pursuer.x),
            ("pursuer.y", pursuer.y),
            ("evader.x", evader.x),
            ("evader.y", evader.y),
            ("zeta", zeta),
        ] {
            if !value.is_finite() {
                return Err(Error::NonFinite { field, value });
            }
        }
        if zeta < 0.0 {
            return Err(Error::Negative {
                field: "zeta",
                value: zeta,
            });
        }
        let away = pursuer - evader; // E -> P
        let distance = skfacl_lanes::hypot(away.x, away.y);
        check_overflow("|pursuer - evader|", distance)?;
        let locus = if is_exactly_one(zeta) {
            if distance == 0.0 {
                return Err(Error::CoincidentPositions {
                    x: pursuer.x,
                    y: pursuer.y,
                });
            }
            let unit = away / distance;
            Locus::Bisector {
                midpoint: pursuer - away * 0.5,
                direction: Vector2::new(unit.y, -unit.x),
            }
        } else {
            // offset = zeta^2 / (1 - zeta^2); radius = zeta d / |1 - zeta^2|.
            let (offset, radius) = if zeta < 1.0 {
                let den = (1.0 - zeta) * (1.0 + zeta);
                (zeta * zeta / den, zeta * distance / den)
            } else {
                let den = (zeta - 1.0) * (1.0 + 1.0 / zeta);
                (-zeta / den, distance / den)
            };
            let center = pursuer + away * offset;
            check_overflow_xy("circle centre", center.x, center.y)?;
            check_overflow("circle radius", radius)?;
            Locus::Circle { center, radius }
        };
        Ok(Self {
            pursuer,
            evader,
            zeta,
            locus,
        })
    }

    /// The pursuer `P`.
    #[must_use]
    pub fn pursuer(&self) -> Point2<f64> {
        self.pursuer
    }

    /// The evader `E`.
    #[must_use]
    pub fn evader(&self) -> Point2<f64> {
        self.evader
    }

    /// The speed ratio `zeta`.
    #[must_use]
    pub fn zeta(&self) -> f64 {
        self.zeta
    }

    /// The curve: circle or bisector.
    #[must_use]
    pub fn locus(&self) -> &Locus {
        &self.locus
    }

    /// `|PU| / |EU|`, the left side of eq. (13). `+inf` at `U = E` (NaN if also
    /// `U = P`).
    #[must_use]
    pub fn ratio_at(&self, u: Point2<f64>) -> f64 {
        let pu = self.pursuer - u;
        let eu = self.evader - u;
        skfacl_lanes::hypot(pu.x, pu.y) / skfacl_lanes::hypot(eu.x, eu.y)
    }

    /// The locus test: `| |PU|/|EU| - zeta | <= rel_tol * zeta`, eq. (13).
    /// For `zeta = 0` only `U = P` passes.
    #[must_use]
    pub fn is_on_locus(&self, u: Point2<f64>, rel_tol: f64) -> bool {
        (self.ratio_at(u) - self.zeta).abs() <= rel_tol * self.zeta
    }

    /// Half the angle under which the circle is seen from the evader, `asin(r/|EO|)`:
    /// the tangent half-angle that eq. (17) says equals `asin(zeta)`. Computed from
    /// the constructed centre and radius, so it checks eqs. (14)-(15) against (17).
    /// `None` unless `zeta < 1` and `P != E` (otherwise the evader is on or inside
    /// the locus and there is no tangent).
    #[must_use]
    pub fn tangent_half_angle(&self) -> Option<f64> {
        let (center, radius) = self.tangent_circle()?;
        let eo = center - self.evader;
        Some(libm::asin(
            (radius / skfacl_lanes::hypot(eo.x, eo.y)).min(1.0),
        ))
    }

    /// The virtual targets `A` and `B` of Figure 5: the points where the tangents
    /// from the evader touch the circle, `A` counter-clockwise of the line `EO`.
    /// `None` exactly when [`tangent_half_angle`](Self::tangent_half_angle) is.
    #[must_use]
    pub fn virtual_targets(&self) -> Option<[Point2<f64>; 2]> {
        let (center, radius) = self.tangent_circle()?;
        let eo = center - self.evader;
        let eo_len = skfacl_lanes::hypot(eo.x, eo.y);
        let sin_half = (radius / eo_len).min(1.0);
        let cos_half = (1.0 - sin_half * sin_half).sqrt();
        let unit = eo / eo_len;
        let tangent_len = eo_len * cos_half;
        let turn = |s: f64| {
            Vector2::new(
                cos_half * unit.x - s * unit.y,
                s * unit.x + cos_half * unit.y,
            )
        };
        Some([
            self.evader + turn(sin_half) * tangent_len,
            self.evader + turn(-sin_half) * tangent_len,
        ])
    }

    fn tangent_circle(&self) -> Option<(Point2<f64>, f64)> {
        match self.locus {
            Locus::Circle { center, radius } if self.zeta < 1.0 && self.pursuer != self.evader => {
                Some((center, radius))
            }
            _ => None,
        }
    }
}

/// The speed-ratio regime changes at exactly `zeta = 1`: equal speeds give a line,
/// any other ratio a circle, however close to 1 (it is then huge, not a line).
#[allow(clippy::float_cmp)]
fn is_exactly_one(zeta: f64) -> bool {
    zeta == 1.0
}

/// An interval of headings `center +- half_width` on the circle of directions.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HeadingInterval {
    /// Middle heading, in `(-pi, pi]`.
    pub center: f64,
    /// Half the width, in `[0, pi]`.
    pub half_width: f64,
    /// Whether the end points belong to the interval.
    pub closed: bool,
}

impl HeadingInterval {
    /// Whether `heading` (any finite angle) lies in the interval; NaN never does.
    #[must_use]
    pub fn contains(&self, heading: f64) -> bool {
        let off = wrap_angle(heading - self.center).abs();
        if self.closed {
            off <= self.half_width
        } else {
            off < self.half_width
        }
    }

    /// The end points `(center - half_width, center + half_width)`, each wrapped.
    #[must_use]
    pub fn bounds(&self) -> (f64, f64) {
        (
            wrap_angle(self.center - self.half_width),
            wrap_angle(self.center + self.half_width),
        )
    }
}

/// The set of evader headings a pursuer can intercept, as a cone of half-angle
/// `alpha_max` around the direction `E -> P` (eqs. 17-18).
///
/// | `zeta` | half-angle `alpha_max` | set of `alpha` |
/// |---|---|---|
/// | `< 1` | `asin(zeta)` (eq. 17) | closed: `abs(alpha) <= alpha_max` (tangency still meets) |
/// | `= 1` | `pi / 2` | open: `abs(alpha) < pi / 2` (at `pi / 2` the distance stays constant) |
/// | `> 1` | `pi` | every heading |
///
/// Eq. (19) as printed, `H = (beta + alpha_max - pi, beta - alpha_max + pi)`, is
/// the *complement* of this set (the headings along which the evader escapes); it is
/// available as [`printed_eq19_region`](Self::printed_eq19_region). See
/// `docs/paper-mapping.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureCone {
    zeta: f64,
}

impl CaptureCone {
    /// The cone for `zeta = v_p / v_e`; `+inf` (a stationary evader) is allowed.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or `-inf`, [`Error::Negative`] for `zeta < 0`.
    pub fn new(zeta: f64) -> Result<Self, Error> {
        if zeta.is_nan() || zeta == f64::NEG_INFINITY {
            return Err(Error::NonFinite {
                field: "zeta",
                value: zeta,
            });
        }
        if zeta < 0.0 {
            return Err(Error::Negative {
                field: "zeta",
                value: zeta,
            });
        }
        Ok(Self { zeta })
    }

    /// The cone for speeds `v_p`, `v_e`; a zero evader speed gives `zeta = +inf`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::Negative`] naming `"pursuer_speed"` or
    /// `"evader_speed"`; [`Error::ZeroSpeed`] (`"evader_speed"`) when both are zero.
    pub fn from_speeds(pursuer_speed: f64, evader_speed: f64) -> Result<Self, Error> {
        for (field, value) in [
            ("pursuer_speed", pursuer_speed),
            ("evader_speed", evader_speed),
        ] {
            check_finite_non_negative(field, value)?;
        }
        if evader_speed == 0.0 {
            if pursuer_speed == 0.0 {
                return Err(Error::ZeroSpeed {
                    field: "evader_speed",
                    value: evader_speed,
                });
            }
            return Ok(Self {
                zeta: f64::INFINITY,
            });
        }
        Self::new(pursuer_speed / evader_speed)
    }

    /// `zeta`.
    #[must_use]
    pub fn zeta(&self) -> f64 {
        self.zeta
    }

    /// `alpha_max`: `asin(zeta)` for `zeta < 1` (eq. 17), `pi / 2` for `zeta = 1`,
    /// `pi` for `zeta > 1`.
    #[must_use]
    pub fn half_angle(&self) -> f64 {
        if self.zeta < 1.0 {
            libm::asin(self.zeta)
        } else if is_exactly_one(self.zeta) {
            FRAC_PI_2
        } else {
            PI
        }
    }

    /// `eta = 2 alpha_max` (eq. 18); `2 pi` for `zeta > 1`.
    #[must_use]
    pub fn width(&self) -> f64 {
        2.0 * self.half_angle()
    }

    /// Whether an evader at angle `alpha` (see [`Engagement::alpha`](crate::Engagement::alpha);
    /// wrapped first) can be intercepted. NaN is never inside.
    #[must_use]
    pub fn contains_alpha(&self, alpha: f64) -> bool {
        let off = wrap_angle(alpha).abs();
        if self.zeta < 1.0 {
            off <= self.half_angle()
        } else if is_exactly_one(self.zeta) {
            off < FRAC_PI_2
        } else {
            !off.is_nan()
        }
    }

    /// Whether an evader heading can be intercepted, given the line-of-sight angle
    /// `beta` from pursuer to evader.
    #[must_use]
    pub fn contains_heading(&self, line_of_sight: f64, evader_heading: f64) -> bool {
        self.contains_alpha(line_of_sight + PI - evader_heading)
    }

    /// The interceptable evader headings: centred on `beta + pi` (straight at the
    /// pursuer) with half-width `alpha_max`; open only for `zeta = 1`.
    #[must_use]
    pub fn capture_headings(&self, line_of_sight: f64) -> HeadingInterval {
        HeadingInterval {
            center: wrap_angle(line_of_sight + PI),
            half_width: self.half_angle(),
            closed: !is_exactly_one(self.zeta),
        }
    }

    /// Eq. (19) exactly as printed: the open interval
    /// `(beta + alpha_max - pi, beta - alpha_max + pi)`, centred on `beta` with
    /// half-width `pi - alpha_max`. The paper calls it the region where the evader
    /// "cannot escape", but it contains `beta` itself (the evader flying directly
    /// away) and is the complement of [`capture_headings`](Self::capture_headings)
    /// up to the boundary: it is the escape set. Kept so the discrepancy can be
    /// tested and cited.
    #[must_use]
    pub fn printed_eq19_region(&self, line_of_sight: f64) -> HeadingInterval {
        HeadingInterval {
            center: wrap_angle(line_of_sight),
            half_width: PI - self.half_angle(),
            closed: false,
        }
    }
}

/// Where and when a straight-flying pursuer meets a straight-flying evader; see
/// [`Engagement::intercept`](crate::Engagement::intercept).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Intercept {
    /// The meeting point `U`, on the Apollonius circle.
    pub point: Point2<f64>,
    /// Time until both reach `U`.
    pub time: f64,
}

impl Intercept {
    /// The bearing from `from` to `U`, wrapped to `(-pi, pi]`.
    #[must_use]
    pub fn bearing_from(&self, from: Point2<f64>) -> f64 {
        let r = self.point - from;
        wrap_angle(skfacl_lanes::atan2(r.y, r.x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_matches_equations_14_15_by_hand() {
        // P = (0, 0), E = (4, 0), zeta = 1/2: O = (0 - 0.25 * 4) / 0.75 = -4/3,
        // r = 0.5 * 4 / 0.75 = 8/3.
        let c = ApolloniusCircle::new(Point2::origin(), Point2::new(4.0, 0.0), 0.5).unwrap();
        let Locus::Circle { center, radius } = *c.locus() else {
            panic!("expected a circle");
        };
        assert!((center.x + 4.0 / 3.0).abs() < 1e-12 && center.y.abs() < 1e-12);
        assert!((radius - 8.0 / 3.0).abs() < 1e-12);
        // The points on the axis: x = 4/3 (PU = 4/3, EU = 8/3) and x = -4 (4 and 8).
        assert!(c.is_on_locus(Point2::new(4.0 / 3.0, 0.0), 1e-12));
        assert!(c.is_on_locus(Point2::new(-4.0, 0.0), 1e-12));
        assert!(!c.is_on_locus(Point2::new(1.0, 0.0), 1e-6));
    }

    #[test]
    fn fast_pursuer_circle_encloses_evader() {
        // zeta = 2: O = (0 - 4 * 4) / (1 - 4) = 16/3, r = 2 * 4 / 3 = 8/3.
        let c = ApolloniusCircle::new(Point2::origin(), Point2::new(4.0, 0.0), 2.0).unwrap();
        let Locus::Circle { center, radius } = *c.locus() else {
            panic!("expected a circle");
        };
        assert!((center.x - 16.0 / 3.0).abs() < 1e-12);
        assert!((radius - 8.0 / 3.0).abs() < 1e-12);
        assert!((center - c.evader()).norm() < radius);
        assert_eq!(c.tangent_half_angle(), None);
        assert_eq!(c.virtual_targets(), None);
    }

    #[test]
    fn equal_speeds_give_the_bisector() {
        let c = ApolloniusCircle::new(Point2::new(1.0, 1.0), Point2::new(3.0, 1.0), 1.0).unwrap();
        let Locus::Bisector {
            midpoint,
            direction,
        } = *c.locus()
        else {
            panic!("expected a line");
        };
        assert!((midpoint - Point2::new(2.0, 1.0)).norm() < 1e-15);
        assert!(direction.x.abs() < 1e-15 && (direction.y.abs() - 1.0).abs() < 1e-15);
        for t in [-1e3, -1.0, 0.0, 2.5, 1e3] {
            assert!(c.is_on_locus(c.locus().point_at(t), 1e-12));
        }
        assert_eq!(
            ApolloniusCircle::new(Point2::new(1.0, 1.0), Point2::new(1.0, 1.0), 1.0),
            Err(Error::CoincidentPositions { x: 1.0, y: 1.0 })
        );
    }

    #[test]
    fn circle_rejects_bad_inputs() {
        let p = Point2::origin();
        let e = Point2::new(1.0, 0.0);
        assert!(matches!(
            ApolloniusCircle::new(p, e, f64::NAN),
            Err(Error::NonFinite { field: "zeta", .. })
        ));
        assert_eq!(
            ApolloniusCircle::new(p, e, -0.5),
            Err(Error::Negative {
                field: "zeta",
                value: -0.5
            })
        );
        assert!(matches!(
            ApolloniusCircle::new(Point2::new(f64::INFINITY, 0.0), e, 0.5),
            Err(Error::NonFinite {
                field: "pursuer.x",
                ..
            })
        ));
        // zeta one ulp below 1 at distance 1e300: the radius overflows.
        let z = 1.0 - f64::EPSILON / 2.0;
        assert!(matches!(
            ApolloniusCircle::new(p, Point2::new(1e300, 0.0), z),
            Err(Error::Overflow { .. })
        ));
    }

    #[test]
    fn zero_ratio_is_the_pursuer_point() {
        let c = ApolloniusCircle::new(Point2::new(2.0, 3.0), Point2::new(5.0, -1.0), 0.0).unwrap();
        assert_eq!(
            *c.locus(),
            Locus::Circle {
                center: Point2::new(2.0, 3.0),
                radius: 0.0
            }
        );
    }

    #[test]
    fn huge_ratio_does_not_overflow() {
        let c = ApolloniusCircle::new(Point2::origin(), Point2::new(1.0, 0.0), 1e300).unwrap();
        let Locus::Circle { center, radius } = *c.locus() else {
            panic!("expected a circle");
        };
        assert!((center.x - 1.0).abs() < 1e-12);
        assert!(radius > 0.0 && radius < 1e-299);
    }

    #[test]
    fn virtual_targets_are_tangent_points_on_the_circle() {
        let c = ApolloniusCircle::new(Point2::new(-2.0, 1.0), Point2::new(3.0, 2.0), 0.6).unwrap();
        let Locus::Circle { center, radius } = *c.locus() else {
            panic!("expected a circle");
        };
        let [a, b] = c.virtual_targets().unwrap();
        for t in [a, b] {
            assert!(c.is_on_locus(t, 1e-12));
            assert!(((t - center).norm() - radius).abs() < 1e-12);
            // Tangency: the radius is perpendicular to the tangent line.
            assert!((t - center).dot(&(t - c.evader())).abs() < 1e-10);
        }
        let half = c.tangent_half_angle().unwrap();
        assert!((half - 0.6_f64.asin()).abs() < 1e-14);
        // Angle AEB is eta = 2 asin(zeta) (eq. 18).
        let ea = a - c.evader();
        let eb = b - c.evader();
        let angle = (ea.dot(&eb) / (ea.norm() * eb.norm())).acos();
        assert!((angle - 2.0 * 0.6_f64.asin()).abs() < 1e-10);
    }

    #[test]
    fn cone_half_angles_per_regime() {
        assert!((CaptureCone::new(0.5).unwrap().half_angle() - PI / 6.0).abs() < 1e-15);
        assert!((CaptureCone::new(0.5).unwrap().width() - PI / 3.0).abs() < 1e-15);
        assert_eq!(CaptureCone::new(1.0).unwrap().half_angle(), FRAC_PI_2);
        assert_eq!(CaptureCone::new(1.5).unwrap().half_angle(), PI);
        assert_eq!(
            CaptureCone::from_speeds(3.0, 0.0).unwrap().zeta(),
            f64::INFINITY
        );
        assert!(matches!(
            CaptureCone::from_speeds(0.0, 0.0),
            Err(Error::ZeroSpeed { .. })
        ));
        assert!(matches!(
            CaptureCone::new(f64::NAN),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            CaptureCone::new(-1.0),
            Err(Error::Negative { .. })
        ));
    }

    #[test]
    fn cone_boundaries() {
        let cone = CaptureCone::new(0.5).unwrap();
        assert!(cone.contains_alpha(PI / 6.0 - 1e-12));
        assert!(cone.contains_alpha(-PI / 6.0 + 1e-12));
        assert!(!cone.contains_alpha(PI / 6.0 + 1e-12));
        assert!(!cone.contains_alpha(f64::NAN));
        let equal = CaptureCone::new(1.0).unwrap();
        assert!(equal.contains_alpha(FRAC_PI_2 - 1e-12));
        assert!(!equal.contains_alpha(FRAC_PI_2));
        let fast = CaptureCone::new(1.01).unwrap();
        assert!(fast.contains_alpha(PI));
        assert!(!fast.contains_alpha(f64::NAN));
        // Straight at the pursuer: heading beta + pi, alpha = 0.
        assert!(cone.contains_heading(0.3, 0.3 + PI));
        assert!(!cone.contains_heading(0.3, 0.3));
    }

    #[test]
    fn printed_eq19_is_the_escape_set() {
        let cone = CaptureCone::new(0.7).unwrap();
        let beta = 1.1;
        let capture = cone.capture_headings(beta);
        let printed = cone.printed_eq19_region(beta);
        for k in 0..720 {
            let heading = -PI + (f64::from(k) + 0.5) * PI / 360.0;
            assert_ne!(
                capture.contains(heading),
                printed.contains(heading),
                "heading {heading}"
            );
            assert_eq!(
                capture.contains(heading),
                cone.contains_heading(beta, heading)
            );
        }
        // The printed region contains beta: the evader flying directly away.
        assert!(printed.contains(beta));
        let (lo, hi) = printed.bounds();
        assert!((lo - wrap_angle(beta + cone.half_angle() - PI)).abs() < 1e-15);
        assert!((hi - wrap_angle(beta - cone.half_angle() + PI)).abs() < 1e-15);
    }
}
