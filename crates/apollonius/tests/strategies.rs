//! Shared proptest strategies and helpers.

use std::f64::consts::PI;

use proptest::prelude::*;
use skfacl_apollonius::{
    Apollonius, Engagement, Fixed, GuideLaw, ParallelNavigation, Point2, ProportionalNavigation,
    PurePursuit, angle_difference,
};

/// Half-width of the box positions are drawn from.
pub const SCENE: f64 = 1e4;

/// Every law of the crate with a name, as trait objects.
pub fn all_laws() -> Vec<(&'static str, Box<dyn GuideLaw>)> {
    vec![
        ("apollonius", Box::new(Apollonius::default())),
        (
            "apollonius(lead 2.5)",
            Box::new(Apollonius::with_lead_time(2.5).unwrap()),
        ),
        ("pure pursuit", Box::new(PurePursuit)),
        ("parallel navigation", Box::new(ParallelNavigation)),
        (
            "proportional navigation",
            Box::new(ProportionalNavigation::new(3.0).unwrap()),
        ),
        ("fixed", Box::new(Fixed::new(0.7).unwrap())),
    ]
}

/// The laws whose heading is defined relative to the scene (all but `Fixed`, which
/// commands an absolute heading by design).
pub fn relative_laws() -> Vec<(&'static str, Box<dyn GuideLaw>)> {
    all_laws()
        .into_iter()
        .filter(|(name, _)| *name != "fixed")
        .collect()
}

/// Whether two headings agree modulo 2 pi.
pub fn angle_close(a: f64, b: f64, tol: f64) -> bool {
    angle_difference(a, b).abs() <= tol
}

pub fn point(scale: f64) -> impl Strategy<Value = Point2<f64>> {
    (-scale..scale, -scale..scale).prop_map(|(x, y)| Point2::new(x, y))
}

pub fn heading() -> impl Strategy<Value = f64> {
    -PI..PI
}

pub fn speed() -> impl Strategy<Value = f64> {
    0.1_f64..100.0
}

prop_compose! {
    /// Any engagement of the scene box: speeds in `[0.1, 100)`, `dt` in `[0.01, 1)`.
    fn scene_engagement()(
        pursuer in point(SCENE),
        pursuer_heading in heading(),
        evader in point(SCENE),
        evader_heading in heading(),
        pursuer_speed in speed(),
        evader_speed in speed(),
        dt in 0.01_f64..1.0,
    ) -> Engagement {
        Engagement { pursuer, pursuer_heading, evader, evader_heading, pursuer_speed, evader_speed, dt }
    }
}

/// A realistic engagement: positions in the scene box at least 1 apart, speeds in
/// `[0.1, 100)`, `dt` in `[0.01, 1)`.
pub fn engagement() -> impl Strategy<Value = Engagement> {
    scene_engagement().prop_filter("distinct positions", |e| e.distance() >= 1.0)
}

/// An engagement whose evader heading lies inside the capture cone at a fraction
/// `|u| <= 0.98` of `alpha_max`; the speed ratio is drawn below, equal to or above 1.
pub fn interceptable() -> impl Strategy<Value = Engagement> {
    (
        point(SCENE),
        heading(),
        1.0_f64..SCENE,
        prop_oneof![0.05_f64..0.99, Just(1.0), 1.01_f64..5.0],
        1.0_f64..100.0,
        -0.98_f64..0.98,
        heading(),
    )
        .prop_map(|(pursuer, beta, d, zeta, v_e, u, pursuer_heading)| {
            let alpha_max = if zeta < 1.0 {
                zeta.asin()
            } else if zeta == 1.0 {
                PI / 2.0
            } else {
                PI
            };
            let alpha = u * alpha_max;
            Engagement {
                pursuer,
                pursuer_heading,
                evader: pursuer + nalgebra::Vector2::new(beta.cos(), beta.sin()) * d,
                evader_heading: beta + PI - alpha,
                pursuer_speed: zeta * v_e,
                evader_speed: v_e,
                dt: 0.1,
            }
        })
}

/// `|alpha|` is not within `margin` of `alpha_max` of the Apollonius reading and the
/// eq. (21) argument `v_e sin(alpha) / v_p` is not within `margin` of +-1: away from
/// the eq. (24) jump and from the square-root singularity of the tangent course.
pub fn away_from_boundaries(e: &Engagement, margin: f64) -> bool {
    let alpha = e.alpha();
    let ratio = e.evader_speed * alpha.sin() / e.pursuer_speed;
    let alpha_max = if e.pursuer_speed < e.evader_speed {
        (e.pursuer_speed / e.evader_speed).asin()
    } else {
        PI
    };
    (alpha.abs() - alpha_max).abs() > margin && (ratio.abs() - 1.0).abs() > margin
}
