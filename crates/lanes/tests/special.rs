//! The special values: NaN, infinities, signed zeros, subnormals, the ends of
//! the ranges.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use skfacl_lanes::{SIN_COS_MAX, atan2, exp, hypot, ln, sin_cos};

/// `a` and `b` are the same float, bit for bit (NaNs compared as NaN).
fn same(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits()
}

#[test]
fn exp_special_values() {
    let cases = [
        (0.0, 1.0),
        (-0.0, 1.0),
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, 0.0),
        (f64::NAN, f64::NAN),
        (709.8, f64::INFINITY),
        (f64::MAX, f64::INFINITY),
        (-745.2, 0.0),
        (f64::MIN, 0.0),
        (1e-300, 1.0),
    ];
    for (x, want) in cases {
        assert!(same(exp(x), want), "exp({x}) = {}, want {want}", exp(x));
    }
    // The edges of the range: the largest finite result and the smallest
    // subnormal one, as libm gives them.
    for x in [709.782_712_893_384, -745.133_219_101_941_1, -740.0, -708.5] {
        assert!(same(exp(x), libm::exp(x)), "exp({x}) = {:e}", exp(x));
    }
}

#[test]
fn ln_special_values() {
    let cases = [
        (1.0, 0.0),
        (0.0, f64::NEG_INFINITY),
        (-0.0, f64::NEG_INFINITY),
        (-1.0, f64::NAN),
        (f64::NEG_INFINITY, f64::NAN),
        (f64::INFINITY, f64::INFINITY),
        (f64::NAN, f64::NAN),
    ];
    for (x, want) in cases {
        assert!(same(ln(x), want), "ln({x}) = {}, want {want}", ln(x));
    }
    for x in [
        5e-324,
        1e-310,
        f64::MIN_POSITIVE,
        f64::MAX,
        std::f64::consts::E,
    ] {
        assert!(same(ln(x), libm::log(x)), "ln({x:e}) = {}", ln(x));
    }
}

#[test]
fn sin_cos_special_values() {
    assert!(same(sin_cos(0.0).0, 0.0) && same(sin_cos(0.0).1, 1.0));
    assert!(same(sin_cos(-0.0).0, -0.0) && same(sin_cos(-0.0).1, 1.0));
    for x in [5e-324, -5e-324, 1e-300, -1e-20] {
        assert!(same(sin_cos(x).0, x), "sin({x:e})");
        assert!(same(sin_cos(x).1, 1.0), "cos({x:e})");
    }
    for x in [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -2.0 * SIN_COS_MAX,
        1e300,
    ] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "sin_cos({x}) = ({s}, {c})");
    }
    // The limit itself is in range, and near multiples of pi/2 the reduction
    // keeps its accuracy (the hard cases of a Cody-Waite reduction).
    for x in [
        SIN_COS_MAX,
        -SIN_COS_MAX,
        PI,
        FRAC_PI_2,
        355.0,
        103_993.0,
        833_719.0,
    ] {
        let (s, c) = sin_cos(x);
        assert!(
            same(s, libm::sin(x)) || (s - libm::sin(x)).abs() <= f64::EPSILON * s.abs(),
            "sin({x})"
        );
        assert!(
            same(c, libm::cos(x)) || (c - libm::cos(x)).abs() <= f64::EPSILON * c.abs(),
            "cos({x})"
        );
    }
}

#[test]
fn atan2_special_values() {
    let inf = f64::INFINITY;
    let cases = [
        ((0.0, 0.0), 0.0),
        ((-0.0, 0.0), -0.0),
        ((0.0, -0.0), PI),
        ((-0.0, -0.0), -PI),
        ((0.0, -1.0), PI),
        ((-0.0, -1.0), -PI),
        ((0.0, 1.0), 0.0),
        ((-0.0, 1.0), -0.0),
        ((1.0, 0.0), FRAC_PI_2),
        ((1.0, -0.0), FRAC_PI_2),
        ((-1.0, 0.0), -FRAC_PI_2),
        ((inf, inf), FRAC_PI_4),
        ((-inf, inf), -FRAC_PI_4),
        ((inf, -inf), 3.0 * FRAC_PI_4),
        ((-inf, -inf), -3.0 * FRAC_PI_4),
        ((inf, 1.0), FRAC_PI_2),
        ((-inf, -1.0), -FRAC_PI_2),
        ((1.0, inf), 0.0),
        ((-1.0, inf), -0.0),
        ((1.0, -inf), PI),
        ((-1.0, -inf), -PI),
        ((1.0, 1.0), FRAC_PI_4),
        ((-1.0, -1.0), -3.0 * FRAC_PI_4),
        ((f64::NAN, 1.0), f64::NAN),
        ((1.0, f64::NAN), f64::NAN),
        ((inf, f64::NAN), f64::NAN),
        ((f64::MAX, 5e-324), FRAC_PI_2),
        ((5e-324, f64::MAX), 0.0),
        ((5e-324, -f64::MAX), PI),
    ];
    for ((y, x), want) in cases {
        assert!(
            same(atan2(y, x), want),
            "atan2({y}, {x}) = {}, want {want}",
            atan2(y, x)
        );
    }
}

#[test]
fn hypot_special_values() {
    let inf = f64::INFINITY;
    let cases = [
        ((0.0, 0.0), 0.0),
        ((-0.0, -0.0), 0.0),
        ((3.0, 4.0), 5.0),
        ((-3.0, 4.0), 5.0),
        ((inf, f64::NAN), inf),
        ((f64::NAN, -inf), inf),
        ((f64::NAN, 1.0), f64::NAN),
        ((f64::MAX, f64::MAX), inf),
        ((f64::MAX, 1.0), f64::MAX),
        ((5e-324, 5e-324), 5e-324),
        ((5e-324, 1e-323), 1e-323),
        ((3e-320, 4e-320), 5e-320),
        ((3e300, 4e300), 5e300),
    ];
    for ((x, y), want) in cases {
        assert!(
            same(hypot(x, y), want),
            "hypot({x:e}, {y:e}) = {:e}, want {want:e}",
            hypot(x, y)
        );
    }
}
