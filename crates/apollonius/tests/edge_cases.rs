//! Non-finite, degenerate and extreme inputs: a finite heading or a typed error.

use std::f64::consts::PI;

use proptest::prelude::*;
use skfacl_apollonius::{
    Apollonius, Engagement, Error, Fixed, GuideLaw, ParallelNavigation, Point2,
    ProportionalNavigation, PurePursuit, Vector2, wrap_angle,
};

use crate::scenes::section_5_1 as base;
use crate::strategies::{all_laws, angle_close, engagement};

/// Any finite f64, with the awkward ones (zero, subnormal, huge) over-represented.
fn any_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
        -1e3_f64..1e3,
        Just(0.0),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(f64::MIN_POSITIVE),
        Just(1e12),
    ]
}

fn any_finite_engagement() -> impl Strategy<Value = Engagement> {
    proptest::collection::vec(any_finite(), 9).prop_map(|v| Engagement {
        pursuer: Point2::new(v[0], v[1]),
        pursuer_heading: v[2],
        evader: Point2::new(v[3], v[4]),
        evader_heading: v[5],
        pursuer_speed: v[6].abs(),
        evader_speed: v[7].abs(),
        dt: v[8].abs(),
    })
}

fn in_range(h: f64) -> bool {
    h.is_finite() && h > -PI && h <= PI
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    /// No law returns NaN (or anything outside (-pi, pi]) for any finite input; the
    /// only errors are the documented ones.
    #[test]
    fn finite_inputs_give_finite_headings_or_typed_errors(e in any_finite_engagement(), negate in any::<[bool; 3]>()) {
        let mut e = e;
        if negate[0] { e.pursuer_speed = -e.pursuer_speed; }
        if negate[1] { e.evader_speed = -e.evader_speed; }
        if negate[2] { e.dt = -e.dt; }
        for (name, law) in all_laws() {
            match law.heading(&e) {
                Ok(h) => prop_assert!(in_range(h), "{name} returned {h} for {e:?}"),
                Err(Error::Negative { .. } | Error::ZeroSpeed { .. } | Error::Overflow { .. }) => {}
                Err(other) => prop_assert!(false, "{name}: unexpected {other:?} for {e:?}"),
            }
        }
        // The geometry helpers obey the same contract.
        if let Ok(Some(hit)) = e.intercept() {
            prop_assert!(hit.time.is_finite() && hit.time >= 0.0);
            prop_assert!(hit.point.x.is_finite() && hit.point.y.is_finite());
        }
        let _ = e.can_intercept();
    }

    /// Realistic engagements never error.
    #[test]
    fn realistic_engagements_always_succeed(e in engagement()) {
        for (name, law) in all_laws() {
            let h = law.heading(&e);
            prop_assert!(matches!(h, Ok(v) if in_range(v)), "{name}: {h:?}");
        }
        prop_assert!(e.intercept().is_ok());
        prop_assert!(e.apollonius_circle().is_ok());
    }

    /// A 1e12 offset (positions exact to about 1e-4) changes no heading by more
    /// than the rounding of the relative position allows.
    #[test]
    fn huge_coordinates(e in engagement(), sx in prop_oneof![Just(1e12), Just(-1e12)], sy in prop_oneof![Just(1e12), Just(-1e12)]) {
        prop_assume!(e.distance() >= 100.0);
        prop_assume!(crate::strategies::away_from_boundaries(&e, 1e-3));
        let far = Engagement {
            pursuer: e.pursuer + Vector2::new(sx, sy),
            evader: e.evader + Vector2::new(sx, sy),
            ..e
        };
        for (name, law) in all_laws() {
            let near = law.heading(&e).unwrap();
            let shifted = law.heading(&far).unwrap();
            prop_assert!(angle_close(near, shifted, 1e-4), "{name}: {near} vs {shifted}");
        }
    }
}

#[test]
fn every_non_finite_field_is_named() {
    type Setter = fn(&mut Engagement, f64);
    let fields: [(&str, Setter); 9] = [
        ("pursuer.x", |e, v| e.pursuer.x = v),
        ("pursuer.y", |e, v| e.pursuer.y = v),
        ("pursuer_heading", |e, v| e.pursuer_heading = v),
        ("evader.x", |e, v| e.evader.x = v),
        ("evader.y", |e, v| e.evader.y = v),
        ("evader_heading", |e, v| e.evader_heading = v),
        ("pursuer_speed", |e, v| e.pursuer_speed = v),
        ("evader_speed", |e, v| e.evader_speed = v),
        ("dt", |e, v| e.dt = v),
    ];
    for (field, set) in fields {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut e = base();
            set(&mut e, bad);
            for (name, law) in all_laws() {
                match law.heading(&e) {
                    Err(Error::NonFinite { field: f, value }) => {
                        assert_eq!(f, field, "{name}");
                        assert!(value.is_nan() == bad.is_nan(), "{name}");
                    }
                    other => panic!("{name}, {field} = {bad}: {other:?}"),
                }
            }
            assert!(matches!(e.intercept(), Err(Error::NonFinite { .. })));
            assert!(matches!(e.can_intercept(), Err(Error::NonFinite { .. })));
            assert!(matches!(
                e.apollonius_circle(),
                Err(Error::NonFinite { .. })
            ));
        }
    }
}

#[test]
fn negative_speeds_and_dt_are_typed_errors() {
    for (field, e) in [
        (
            "pursuer_speed",
            Engagement {
                pursuer_speed: -1.0,
                ..base()
            },
        ),
        (
            "evader_speed",
            Engagement {
                evader_speed: -1.0,
                ..base()
            },
        ),
        ("dt", Engagement { dt: -0.1, ..base() }),
    ] {
        for (name, law) in all_laws() {
            assert!(
                matches!(law.heading(&e), Err(Error::Negative { field: f, .. }) if f == field),
                "{name}, {field}"
            );
        }
    }
}

#[test]
fn coincident_positions_per_law() {
    let e = Engagement {
        evader: Point2::new(2500.0, -1500.0),
        evader_heading: 4.0,
        pursuer_heading: 1.5,
        ..base()
    };
    let evader_heading = wrap_angle(4.0);
    assert_eq!(Apollonius::default().heading(&e), Ok(evader_heading));
    assert_eq!(PurePursuit.heading(&e), Ok(evader_heading));
    assert_eq!(ParallelNavigation.heading(&e), Ok(evader_heading));
    assert_eq!(
        ProportionalNavigation::new(3.0).unwrap().heading(&e),
        Ok(1.5)
    );
    assert_eq!(Fixed::new(0.7).unwrap().heading(&e), Ok(0.7));
    let hit = e.intercept().unwrap().unwrap();
    assert_eq!(hit.time, 0.0);
    assert!(matches!(
        Engagement {
            pursuer_speed: 50.0,
            ..e
        }
        .apollonius_circle(),
        Err(Error::CoincidentPositions { .. })
    ));
}

#[test]
fn zero_speeds_per_law() {
    let stopped = Engagement {
        pursuer_speed: 0.0,
        ..base()
    };
    for law in [&Apollonius::default() as &dyn GuideLaw, &ParallelNavigation] {
        assert_eq!(
            law.heading(&stopped),
            Err(Error::ZeroSpeed {
                field: "pursuer_speed",
                value: 0.0
            })
        );
    }
    for law in [
        &PurePursuit as &dyn GuideLaw,
        &ProportionalNavigation::new(3.0).unwrap(),
        &Fixed::zero(),
    ] {
        assert!(law.heading(&stopped).is_ok());
    }
    // A stationary evader: the geometric laws all head straight at it.
    let parked = Engagement {
        evader_speed: 0.0,
        ..base()
    };
    let beta = parked.line_of_sight();
    for law in [
        &Apollonius::default() as &dyn GuideLaw,
        &PurePursuit,
        &ParallelNavigation,
    ] {
        assert!(angle_close(law.heading(&parked).unwrap(), beta, 1e-15));
    }
    assert!(parked.can_intercept().unwrap());
    assert!(matches!(
        parked.apollonius_circle(),
        Err(Error::ZeroSpeed { .. })
    ));
    // Both zero: no ratio at all.
    let frozen = Engagement {
        pursuer_speed: 0.0,
        evader_speed: 0.0,
        ..base()
    };
    assert!(matches!(
        frozen.capture_cone(),
        Err(Error::ZeroSpeed { .. })
    ));
    assert_eq!(frozen.intercept(), Ok(None));
}

#[test]
fn tiny_speeds_behave_like_their_ratio() {
    let normal = base();
    let tiny = Engagement {
        pursuer_speed: 45e-300,
        evader_speed: 50e-300,
        dt: 0.1e300,
        ..base()
    };
    for (name, law) in all_laws() {
        if name.starts_with("apollonius(") {
            continue;
        }
        let a = law.heading(&normal).unwrap();
        let b = law.heading(&tiny).unwrap();
        assert!(angle_close(a, b, 1e-12), "{name}: {a} vs {b}");
    }
}

#[test]
fn fast_pursuer_captures_every_heading() {
    for k in 0..72 {
        let theta = -PI + f64::from(k) * PI / 36.0;
        let e = Engagement {
            evader_heading: theta,
            pursuer_speed: 60.0,
            ..base()
        };
        assert!(e.can_intercept().unwrap());
        let hit = e.intercept().unwrap().unwrap();
        let h = Apollonius::default().heading(&e).unwrap();
        assert!(
            angle_close(h, hit.bearing_from(e.pursuer), 1e-9),
            "theta_E = {theta}"
        );
    }
}

#[test]
fn overflowing_separation_is_a_typed_error() {
    let e = Engagement {
        pursuer: Point2::new(-f64::MAX, 0.0),
        evader: Point2::new(f64::MAX, 0.0),
        ..base()
    };
    for (name, law) in all_laws() {
        let h = law.heading(&e);
        if name == "fixed" {
            assert_eq!(h, Ok(0.7));
        } else {
            assert!(matches!(h, Err(Error::Overflow { .. })), "{name}: {h:?}");
        }
    }
    assert!(matches!(e.intercept(), Err(Error::Overflow { .. })));
}
