//! Apollonius circle, capture cone and eq. (19).

use std::f64::consts::PI;

use proptest::prelude::*;
use skfacl_apollonius::{ApolloniusCircle, CaptureCone, Locus, Point2};

use crate::strategies::{SCENE, heading, point};

fn distinct_pair() -> impl Strategy<Value = (Point2<f64>, Point2<f64>)> {
    (point(SCENE), point(SCENE)).prop_filter("distinct", |(p, e)| (p - e).norm() >= 1.0)
}

fn ratio_not_one() -> impl Strategy<Value = f64> {
    prop_oneof![0.01_f64..0.995, 1.005_f64..100.0]
}

proptest! {
    /// Eq. (13) holds on the curve built from eqs. (14)-(15).
    #[test]
    fn circle_points_satisfy_the_ratio((p, e) in distinct_pair(), zeta in ratio_not_one(), t in heading()) {
        let circle = ApolloniusCircle::new(p, e, zeta).unwrap();
        let is_circle = matches!(circle.locus(), Locus::Circle { .. });
        prop_assert!(is_circle);
        let u = circle.locus().point_at(t);
        let ratio = circle.ratio_at(u);
        prop_assert!((ratio - zeta).abs() <= 1e-9 * zeta, "ratio {ratio} vs zeta {zeta}");
    }

    /// zeta = 1: every point of the bisector is equidistant.
    #[test]
    fn bisector_points_are_equidistant((p, e) in distinct_pair(), t in -1e5_f64..1e5) {
        let circle = ApolloniusCircle::new(p, e, 1.0).unwrap();
        let is_line = matches!(circle.locus(), Locus::Bisector { .. });
        prop_assert!(is_line);
        let u = circle.locus().point_at(t);
        prop_assert!((circle.ratio_at(u) - 1.0).abs() <= 1e-9);
    }

    /// The circle encloses the pursuer for zeta < 1 and the evader for zeta > 1, and
    /// a point is inside exactly when its ratio is below zeta.
    #[test]
    fn circle_encloses_the_slower_side((p, e) in distinct_pair(), zeta in ratio_not_one(), q in point(SCENE)) {
        let circle = ApolloniusCircle::new(p, e, zeta).unwrap();
        let Locus::Circle { center, radius } = *circle.locus() else { unreachable!() };
        let inside = |x: Point2<f64>| (x - center).norm() < radius;
        prop_assert_eq!(inside(p), zeta < 1.0);
        prop_assert_eq!(inside(e), zeta > 1.0);
        let gap = ((q - center).norm() - radius).abs();
        prop_assume!(gap > 1e-6 * radius.max(1.0));
        prop_assert_eq!(inside(q), (circle.ratio_at(q) < zeta) == (zeta < 1.0));
    }

    /// Eq. (17): the tangent half-angle from the evader, computed from the circle's
    /// centre and radius, is asin(zeta); eq. (18): the angle AEB is 2 asin(zeta).
    #[test]
    fn tangent_half_angle_is_asin_zeta((p, e) in distinct_pair(), zeta in 0.01_f64..0.995) {
        let circle = ApolloniusCircle::new(p, e, zeta).unwrap();
        let half = circle.tangent_half_angle().unwrap();
        prop_assert!((half - zeta.asin()).abs() <= 1e-12);
        let cone = CaptureCone::new(zeta).unwrap();
        prop_assert!((cone.half_angle() - half).abs() <= 1e-12);
        let [a, b] = circle.virtual_targets().unwrap();
        let ea = a - e;
        let eb = b - e;
        let aeb = ea.angle(&eb);
        prop_assert!((aeb - cone.width()).abs() <= 1e-7, "{aeb} vs {}", cone.width());
        for target in [a, b] {
            prop_assert!(circle.is_on_locus(target, 1e-9));
        }
    }

    /// Eq. (19) as printed is the complement of the capture set (away from the
    /// boundary): the documented discrepancy.
    #[test]
    fn printed_eq19_is_the_complement(zeta in 0.01_f64..0.999, beta in heading(), theta in heading()) {
        let cone = CaptureCone::new(zeta).unwrap();
        let alpha = skfacl_apollonius::wrap_angle(beta + PI - theta);
        prop_assume!((alpha.abs() - cone.half_angle()).abs() > 1e-9);
        let capture = cone.contains_heading(beta, theta);
        prop_assert_eq!(capture, cone.capture_headings(beta).contains(theta));
        prop_assert_eq!(capture, !cone.printed_eq19_region(beta).contains(theta));
    }
}

#[test]
fn circle_is_translation_exact_at_huge_coordinates() {
    let shift = nalgebra::Vector2::new(1e12, -1e12);
    let near =
        ApolloniusCircle::new(Point2::new(0.0, 0.0), Point2::new(300.0, 400.0), 0.9).unwrap();
    let far = ApolloniusCircle::new(
        Point2::new(0.0, 0.0) + shift,
        Point2::new(300.0, 400.0) + shift,
        0.9,
    )
    .unwrap();
    let (
        Locus::Circle {
            center: c0,
            radius: r0,
        },
        Locus::Circle {
            center: c1,
            radius: r1,
        },
    ) = (*near.locus(), *far.locus())
    else {
        panic!("expected circles");
    };
    assert!(((c1 - shift) - c0).norm() < 1e-3);
    assert!((r1 - r0).abs() < 1e-9 * r0);
    // Points near 1e12 carry absolute rounding of about 1e-4 on a circle of radius ~2e3.
    assert!(far.is_on_locus(far.locus().point_at(1.0), 1e-6));
}
