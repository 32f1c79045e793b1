//! Fixed engagements shared by the integration tests and the benches (`benches/`
//! include this file with `#[path]`, so it uses nothing else of `tests/`).

use skfacl_apollonius::{Engagement, Point2};

/// Section 5.1's P0 / E0 geometry, evader heading inside the capture cone.
pub fn section_5_1() -> Engagement {
    Engagement {
        pursuer: Point2::new(2500.0, -1500.0),
        pursuer_heading: 0.0,
        evader: Point2::new(-500.0, -500.0),
        evader_heading: 0.25,
        pursuer_speed: 45.0,
        evader_speed: 50.0,
        dt: 0.1,
    }
}
