//! The intercept: eq. (21), the vector quadratic and parallel navigation agree, and
//! flying the eq. (21) heading meets the evader at U.

use std::f64::consts::PI;

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use skfacl_apollonius::{
    Apollonius, Branch, Engagement, GuideLaw, ParallelNavigation, Point2, heading_vector,
};

use crate::strategies::{angle_close, away_from_boundaries, engagement, interceptable};

proptest! {
    /// Inside the capture cone an intercept exists, the Apollonius law takes eq. (21),
    /// and its heading is the bearing to U from the quadratic (an independent
    /// derivation) and the parallel-navigation course (a third one).
    #[test]
    fn eq21_is_the_bearing_to_u_and_parallel_navigation(e in interceptable()) {
        prop_assert!(e.can_intercept().unwrap());
        let hit = e.intercept().unwrap().expect("inside the cone");
        let solution = Apollonius::default().solve(&e).unwrap();
        prop_assert_eq!(solution.branch, Branch::Intercept);
        let bearing = hit.bearing_from(e.pursuer);
        prop_assert!(angle_close(solution.heading, bearing, 1e-8),
            "eq. 21 {} vs bearing to U {}", solution.heading, bearing);
        let pn = ParallelNavigation.heading(&e).unwrap();
        prop_assert!(angle_close(solution.heading, pn, 1e-8),
            "eq. 21 {} vs parallel navigation {}", solution.heading, pn);
    }

    /// Flying the eq. (21) heading in a straight line for the intercept time puts the
    /// pursuer at U, where the evader also is; and the time matches the triangle's
    /// closing speed `d / (v_p cos phi + v_e cos alpha)`.
    #[test]
    fn flying_eq21_meets_the_evader_at_u(e in interceptable()) {
        let hit = e.intercept().unwrap().expect("inside the cone");
        let theta = Apollonius::default().heading(&e).unwrap();
        let pursuer_at = e.pursuer + heading_vector(theta) * (e.pursuer_speed * hit.time);
        let evader_at = e.evader + heading_vector(e.evader_heading) * (e.evader_speed * hit.time);
        let scale = e.distance() + e.evader_speed * hit.time;
        prop_assert!((pursuer_at - hit.point).norm() <= 1e-8 * scale,
            "pursuer misses U by {}", (pursuer_at - hit.point).norm());
        prop_assert!((evader_at - hit.point).norm() <= 1e-9 * scale);
        // Closing speed from the triangle of eq. (20).
        let phi = theta - e.line_of_sight();
        let closing = e.pursuer_speed * phi.cos() + e.evader_speed * e.alpha().cos();
        prop_assert!(closing > 0.0);
        let time = e.distance() / closing;
        prop_assert!((time - hit.time).abs() <= 1e-8 * hit.time, "{time} vs {}", hit.time);
    }

    /// U lies on the Apollonius circle (eq. 13), tying the quadratic to eqs. 14-15.
    #[test]
    fn intercept_point_is_on_the_circle(e in interceptable()) {
        let hit = e.intercept().unwrap().expect("inside the cone");
        let circle = e.apollonius_circle().unwrap();
        prop_assert!(circle.is_on_locus(hit.point, 1e-8),
            "ratio {} vs zeta {}", circle.ratio_at(hit.point), circle.zeta());
    }

    /// For any engagement, an intercept exists exactly when the capture cone holds
    /// the evader heading (away from its boundary), and the Apollonius branch follows
    /// the cone wherever zeta != 1.
    #[test]
    fn intercept_exists_iff_inside_the_cone(e in engagement()) {
        let cone = e.capture_cone().unwrap();
        let alpha = e.alpha();
        prop_assume!((alpha.abs() - cone.half_angle()).abs() > 1e-9);
        let exists = e.intercept().unwrap().is_some();
        prop_assert_eq!(exists, cone.contains_alpha(alpha));
        prop_assert_eq!(exists, e.can_intercept().unwrap());
        let branch = Apollonius::default().solve(&e).unwrap().branch;
        prop_assert_eq!(branch == Branch::Intercept, exists);
        if exists && away_from_boundaries(&e, 1e-6) {
            let pn = ParallelNavigation.heading(&e).unwrap();
            let theta = Apollonius::default().heading(&e).unwrap();
            prop_assert!(angle_close(theta, pn, 1e-7));
        }
    }
}

/// The law in the loop: re-evaluated every step against a straight-moving evader,
/// the eq. (21) heading stays constant (constant bearing) and the pursuer arrives
/// at U at the intercept time. Random scenes from a seeded generator.
#[test]
fn closed_loop_apollonius_arrives_at_u() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let law = Apollonius::default();
    for _ in 0..50 {
        let zeta: f64 = rng.random_range(0.3..0.98);
        let beta: f64 = rng.random_range(-PI..PI);
        let d: f64 = rng.random_range(500.0..5000.0);
        let alpha = rng.random_range(-0.9..0.9) * zeta.asin();
        let v_e = 50.0;
        let pursuer = Point2::new(
            rng.random_range(-3000.0..3000.0),
            rng.random_range(-3000.0..3000.0),
        );
        let mut e = Engagement {
            pursuer,
            pursuer_heading: 0.0,
            evader: pursuer + heading_vector(beta) * d,
            evader_heading: beta + PI - alpha,
            pursuer_speed: zeta * v_e,
            evader_speed: v_e,
            dt: 0.0,
        };
        let hit = e.intercept().unwrap().unwrap();
        let steps = 400;
        let dt = hit.time / f64::from(steps);
        e.dt = dt;
        let theta0 = law.heading(&e).unwrap();
        for step in 0..steps {
            let theta = law.heading(&e).unwrap();
            // Far from the end, rounding is the only source of heading change.
            if step < steps - 5 {
                assert!(
                    angle_close(theta, theta0, 1e-7),
                    "step {step}: {theta} vs {theta0}"
                );
            }
            e.pursuer += heading_vector(theta) * (e.pursuer_speed * dt);
            e.evader += heading_vector(e.evader_heading) * (e.evader_speed * dt);
        }
        let miss = (e.pursuer - e.evader).norm();
        assert!(miss <= 1e-6 * d, "miss {miss} for d = {d}");
        assert!((e.evader - hit.point).norm() <= 1e-6 * d);
    }
}

/// Escape branch: the heading is the bearing from P to the lead point
/// `E' = E + v_e dt u_E` of Figure 6, computed here from the points themselves.
#[test]
fn escape_branch_heads_for_the_lead_point() {
    let e = Engagement {
        pursuer: Point2::new(0.0, 0.0),
        pursuer_heading: 0.0,
        evader: Point2::new(1000.0, 0.0),
        evader_heading: PI / 2.0,
        pursuer_speed: 45.0,
        evader_speed: 50.0,
        dt: 2.0,
    };
    let solution = Apollonius::default().solve(&e).unwrap();
    assert_eq!(solution.branch, Branch::Escape);
    // E' = E + v_e dt u_E = (1000, 100).
    let lead = Point2::new(1000.0, 100.0);
    let bearing = (lead - e.pursuer).y.atan2((lead - e.pursuer).x);
    assert!(angle_close(solution.heading, bearing, 1e-14));
}
