//! Every law commutes with rigid motions of the whole scene.

use std::f64::consts::PI;

use proptest::prelude::*;
use skfacl_apollonius::{Engagement, Point2, Vector2};

use crate::scenes::section_5_1;
use crate::strategies::{
    SCENE, all_laws, angle_close, away_from_boundaries, engagement, relative_laws,
};

/// Rotates the scene by `rho` about the origin and then translates it by `shift`.
fn moved(e: &Engagement, rho: f64, shift: Vector2<f64>) -> Engagement {
    let (s, c) = rho.sin_cos();
    let turn = |p: Point2<f64>| Point2::new(c * p.x - s * p.y, s * p.x + c * p.y) + shift;
    Engagement {
        pursuer: turn(e.pursuer),
        pursuer_heading: e.pursuer_heading + rho,
        evader: turn(e.evader),
        evader_heading: e.evader_heading + rho,
        ..*e
    }
}

/// Mirrors the scene in the x axis.
fn mirrored(e: &Engagement) -> Engagement {
    Engagement {
        pursuer: Point2::new(e.pursuer.x, -e.pursuer.y),
        pursuer_heading: -e.pursuer_heading,
        evader: Point2::new(e.evader.x, -e.evader.y),
        evader_heading: -e.evader_heading,
        ..*e
    }
}

proptest! {
    #[test]
    fn heading_rotates_with_the_scene(
        e in engagement(),
        rho in -PI..PI,
        sx in -SCENE..SCENE,
        sy in -SCENE..SCENE,
    ) {
        prop_assume!(away_from_boundaries(&e, 1e-6));
        let f = moved(&e, rho, Vector2::new(sx, sy));
        for (name, law) in relative_laws() {
            let before = law.heading(&e).unwrap();
            let after = law.heading(&f).unwrap();
            prop_assert!(angle_close(after, before + rho, 1e-7),
                "{name}: {after} vs {before} + {rho}");
        }
    }

    #[test]
    fn heading_is_translation_invariant(e in engagement(), sx in -SCENE..SCENE, sy in -SCENE..SCENE) {
        prop_assume!(away_from_boundaries(&e, 1e-6));
        let f = moved(&e, 0.0, Vector2::new(sx, sy));
        for (name, law) in all_laws() {
            let before = law.heading(&e).unwrap();
            let after = law.heading(&f).unwrap();
            prop_assert!(angle_close(after, before, 1e-7), "{name}: {after} vs {before}");
        }
    }

    #[test]
    fn heading_mirrors_under_reflection(e in engagement()) {
        prop_assume!(away_from_boundaries(&e, 1e-6));
        let f = mirrored(&e);
        for (name, law) in relative_laws() {
            let before = law.heading(&e).unwrap();
            let after = law.heading(&f).unwrap();
            prop_assert!(angle_close(after, -before, 1e-7), "{name}: {after} vs -{before}");
        }
    }

    /// Scaling every speed by k and dt by 1/k leaves the geometry of every law
    /// unchanged (only ratios and the lead distance `v_e dt` matter), down to tiny
    /// and up to huge speeds.
    #[test]
    fn speed_scale_invariance(e in engagement(), exponent in -200_i32..200) {
        prop_assume!(away_from_boundaries(&e, 1e-6));
        let k = 10f64.powi(exponent);
        let f = Engagement {
            pursuer_speed: e.pursuer_speed * k,
            evader_speed: e.evader_speed * k,
            dt: e.dt / k,
            ..e
        };
        for (name, law) in all_laws() {
            if name.starts_with("apollonius(") {
                continue; // a fixed lead time is not rescaled
            }
            let before = law.heading(&e).unwrap();
            let after = law.heading(&f).unwrap();
            prop_assert!(angle_close(after, before, 1e-9), "{name}: {after} vs {before} at k = {k}");
        }
    }
}

/// The absolute `Fixed` law ignores rotations on purpose.
#[test]
fn fixed_law_is_absolute() {
    let e = Engagement {
        pursuer: Point2::new(1.0, 2.0),
        pursuer_heading: 0.3,
        evader: Point2::new(-4.0, 7.0),
        evader_heading: 2.0,
        pursuer_speed: 45.0,
        evader_speed: 50.0,
        dt: 0.1,
    };
    let law = skfacl_apollonius::Fixed::new(0.7).unwrap();
    use skfacl_apollonius::GuideLaw;
    assert_eq!(
        law.heading(&moved(&e, 1.0, Vector2::new(5.0, 5.0))),
        Ok(0.7)
    );
    assert_eq!(law.heading(&mirrored(&e)), Ok(0.7));
}

proptest! {
    /// `heading_and_line_of_sight` is `heading` plus, for the laws that compute it
    /// (pure pursuit; the Apollonius law works with vectors and computes no angle),
    /// the raw `atan2` of `E - P` (libm's, as every law uses), bit for bit (through
    /// `Box<dyn GuideLaw>` too).
    #[test]
    fn line_of_sight_comes_with_the_same_heading(e in engagement()) {
        let r = e.evader - e.pursuer;
        let raw = skfacl_lanes::atan2(r.y, r.x);
        for (name, law) in all_laws() {
            let heading = law.heading(&e);
            let both = law.heading_and_line_of_sight(&e);
            match (heading, both) {
                (Ok(h), Ok((h2, sight))) => {
                    prop_assert_eq!(h.to_bits(), h2.to_bits(), "{}", name);
                    if let Some(beta) = sight {
                        prop_assert_eq!(beta.to_bits(), raw.to_bits(), "{}", name);
                    }
                    let computes = name == "pure pursuit";
                    prop_assert_eq!(sight.is_some(), computes && (r.x != 0.0 || r.y != 0.0), "{}", name);
                }
                (Err(a), Err(b)) => prop_assert_eq!(a, b, "{}", name),
                (a, b) => prop_assert!(false, "{}: {:?} vs {:?}", name, a, b),
            }
        }
    }
}

proptest! {
    /// A batch is one call per engagement, bit for bit, errors included: a team of
    /// three seeing the same evader (the Apollonius law shares the evader's
    /// direction) followed by an unrelated engagement (the share must not leak).
    #[test]
    fn a_batch_is_one_call_each(
        a in engagement(),
        b in engagement(),
        c in engagement(),
        d in engagement(),
        bad in 0usize..5,
    ) {
        let team = |e: Engagement| Engagement { evader: a.evader, evader_heading: a.evader_heading, ..e };
        let mut batch = vec![a, team(b), team(c), d];
        if bad < batch.len() {
            batch[bad].pursuer_speed = f64::NAN;
        }
        for (name, law) in all_laws() {
            let mut out = vec![(f64::NAN, None); batch.len()];
            let result = law.headings_and_lines_of_sight(&batch, &mut out);
            let singles: Vec<_> = batch.iter().map(|e| law.heading_and_line_of_sight(e)).collect();
            match singles.iter().position(Result::is_err) {
                Some(first) => {
                    let expected = singles[first].clone().map(|_| ()).map_err(|e| (first, e));
                    // Debug text: the errors carry the NaN, which is never `==` itself.
                    prop_assert_eq!(format!("{result:?}"), format!("{expected:?}"), "{}", name);
                }
                None => prop_assert_eq!(result, Ok(()), "{}", name),
            }
            let done = singles.iter().take_while(|r| r.is_ok()).count();
            for (got, want) in out.iter().zip(&singles).take(done) {
                let want = want.clone().unwrap();
                prop_assert_eq!(got.0.to_bits(), want.0.to_bits(), "{}", name);
                prop_assert_eq!(got.1.map(f64::to_bits), want.1.map(f64::to_bits), "{}", name);
            }
        }
    }
}

#[test]
fn coincident_positions_have_no_line_of_sight() {
    let mut e = section_5_1();
    e.evader = e.pursuer;
    for (name, law) in all_laws() {
        let (_, sight) = law.heading_and_line_of_sight(&e).expect(name);
        assert_eq!(sight, None, "{name}");
    }
}
