//! Every lane of a lane-wise function gives the scalar function's bits, for
//! widths 2, 4 and 8.

use proptest::prelude::*;
use skfacl_lanes::{
    atan2, atan2_lanes, exp, exp_lanes, hypot, hypot_lanes, ln, ln_lanes, sin_cos, sin_cos_lanes,
};

use crate::support::{SPECIAL, any_f64};

/// Checks the five functions on the lanes `a` and `b` (the second argument of
/// `atan2` and `hypot`) against their scalar versions, bit for bit.
fn check_lanes<const N: usize>(a: [f64; N], b: [f64; N]) -> Result<(), TestCaseError> {
    let one = |lanes: [f64; N], scalar: &dyn Fn(usize) -> f64, name: &str| {
        for (lane, value) in lanes.iter().enumerate() {
            prop_assert_eq!(
                value.to_bits(),
                scalar(lane).to_bits(),
                "{} lane {} of a = {:?}, b = {:?}",
                name,
                lane,
                a,
                b
            );
        }
        Ok(())
    };
    one(exp_lanes(a), &|i| exp(a[i]), "exp")?;
    one(ln_lanes(a), &|i| ln(a[i]), "ln")?;
    let (s, c) = sin_cos_lanes(a);
    one(s, &|i| sin_cos(a[i]).0, "sin")?;
    one(c, &|i| sin_cos(a[i]).1, "cos")?;
    one(atan2_lanes(a, b), &|i| atan2(a[i], b[i]), "atan2")?;
    one(hypot_lanes(a, b), &|i| hypot(a[i], b[i]), "hypot")?;
    Ok(())
}

proptest! {
    #[test]
    fn two_lanes_match_scalar(a in [any_f64(), any_f64()], b in [any_f64(), any_f64()]) {
        check_lanes(a, b)?;
    }

    #[test]
    fn four_lanes_match_scalar(a in proptest::array::uniform4(any_f64()),
                               b in proptest::array::uniform4(any_f64())) {
        check_lanes(a, b)?;
    }

    #[test]
    fn eight_lanes_match_scalar(a in proptest::array::uniform8(any_f64()),
                                b in proptest::array::uniform8(any_f64())) {
        check_lanes(a, b)?;
    }
}

#[test]
fn every_pair_of_special_values_matches_scalar() {
    for &a in &SPECIAL {
        for chunk in SPECIAL.chunks(8) {
            let b: [f64; 8] = chunk.try_into().unwrap();
            check_lanes([a; 8], b).unwrap();
            check_lanes(b, [a; 8]).unwrap();
        }
    }
}
