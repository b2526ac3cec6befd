//! The elementary functions every target shares (`spacearm_model::math`): each against values
//! known exactly or to the last digit (tables, identities), so that a wrapper returning the wrong
//! function, a constant or the wrong sign is caught here, in the crate that owns it.

use spacearm_model::math::{acos, atan2, cos, powf, sign, sin, sin_cos, sqrt, tanh};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_4, FRAC_PI_6, PI};

/// `|a - b|` within `ulps` units in the last place of `b`.
fn close(a: f64, b: f64, ulps: f64) -> bool {
    (a - b).abs() <= ulps * f64::EPSILON * b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn sine_and_cosine_at_the_table_angles() {
    let table = [
        (0.0, 0.0, 1.0),
        (FRAC_PI_6, 0.5, 0.75f64.sqrt()),
        (FRAC_PI_4, 0.5f64.sqrt(), 0.5f64.sqrt()),
        (FRAC_PI_3, 0.75f64.sqrt(), 0.5),
        (-FRAC_PI_2, -1.0, 0.0),
        (PI, 0.0, -1.0),
        (1.0, 0.841_470_984_807_896_5, 0.540_302_305_868_139_8),
        (-2.5, -0.598_472_144_103_956_5, -0.801_143_615_546_933_7),
    ];
    for (x, s, c) in table {
        // Near a zero of the function the absolute error is what counts (sin(pi) = 1.2e-16).
        let ok = |got: f64, want: f64| close(got, want, 2.0) || (got - want).abs() <= 2e-16;
        assert!(ok(sin(x), s), "sin({x}) = {}, want {s}", sin(x));
        assert!(ok(cos(x), c), "cos({x}) = {}, want {c}", cos(x));
        let (ss, cc) = sin_cos(x);
        assert_eq!((ss, cc), (sin(x), cos(x)), "sin_cos({x})");
    }
}

#[test]
fn tanh_is_odd_bounded_and_right_at_known_points() {
    // tanh(x) = (e^2x - 1) / (e^2x + 1); the values below to 17 digits.
    for (x, want) in [
        (0.5, 0.462_117_157_260_009_8),
        (1.0, 0.761_594_155_955_764_9),
        (3.0, 0.995_054_753_686_730_5),
    ] {
        assert!(close(tanh(x), want, 2.0), "tanh({x}) = {}", tanh(x));
        assert_eq!(tanh(-x), -tanh(x));
    }
    assert_eq!(tanh(0.0), 0.0);
    assert_eq!(tanh(40.0), 1.0);
    assert_eq!(tanh(-40.0), -1.0);
    assert!(close(tanh(1e-9), 1e-9, 1.0));
}

#[test]
fn sign_is_minus_one_zero_or_one() {
    for (x, want) in [
        (2.0, 1.0),
        (5e-324, 1.0),
        (f64::INFINITY, 1.0),
        (-3.0, -1.0),
        (-5e-324, -1.0),
        (f64::NEG_INFINITY, -1.0),
        (0.0, 0.0),
        (-0.0, 0.0),
        (f64::NAN, 0.0),
    ] {
        assert_eq!(sign(x), want, "sign({x})");
    }
}

#[test]
fn roots_powers_and_inverse_functions() {
    assert_eq!(sqrt(2.25), 1.5);
    assert_eq!(sqrt(2.0), std::f64::consts::SQRT_2);
    assert_eq!(powf(2.0, 10.0), 1024.0);
    assert_eq!(powf(8.0, 1.0 / 3.0), 2.0);
    assert!(close(powf(10.0, 0.5), 10f64.sqrt(), 1.0));
    assert_eq!(powf(0.0, 0.5), 0.0);
    assert_eq!(acos(1.0), 0.0);
    assert!(close(acos(0.5), FRAC_PI_3, 1.0));
    assert!(close(acos(-1.0), PI, 1.0));
    assert!(close(atan2(1.0, 1.0), FRAC_PI_4, 1.0));
    assert!(close(atan2(1.0, -1.0), 3.0 * FRAC_PI_4, 1.0));
    assert!(close(atan2(-1.0, 0.0), -FRAC_PI_2, 1.0));
    assert_eq!(atan2(0.0, 2.0), 0.0);
}

#[test]
fn signed_powers_keep_the_sign_and_vanish_at_zero() {
    use spacearm_model::math::sig;
    assert_eq!(sig(-8.0, 1.0 / 3.0), -2.0);
    assert_eq!(sig(4.0, 0.5), 2.0);
    assert_eq!(sig(-2.0, 2.0), -4.0);
    assert_eq!(sig(3.0, 0.0), 1.0);
    // sig(0)^a = 0 for a > 0: |0|^a sign(0), never 0/0.
    assert_eq!(sig(0.0, 0.5), 0.0);
    assert_eq!(sig(-0.0, 5.0 / 3.0), 0.0);
}

#[test]
fn exponent_pairs_share_a_root_only_when_their_denominators_agree() {
    use spacearm_model::math::Exponent;
    let (half, third, two_thirds) = (
        Exponent::new(0.5),
        Exponent::new(1.0 / 3.0),
        Exponent::new(2.0 / 3.0),
    );
    // Different denominators: a square root and a cube root, each its own.
    assert_eq!(half.pow_pair(&third, 64.0), (8.0, 4.0));
    assert_eq!(third.pow_pair(&half, 64.0), (4.0, 8.0));
    // The same denominator: one cube root serves both.
    assert_eq!(two_thirds.pow_pair(&third, 27.0), (9.0, 3.0));
    assert_eq!(third.pow_pair(&two_thirds, 27.0), (3.0, 9.0));
    // A general exponent pairs with anything through powf.
    let general = Exponent::new(0.37);
    let (a, b) = general.pow_pair(&half, 2.0);
    assert!(close(a, 2f64.powf(0.37), 2.0), "{a}");
    assert_eq!(b, std::f64::consts::SQRT_2);
}

#[test]
fn exponents_with_a_whole_part_of_three_or_more() {
    use spacearm_model::math::Exponent;
    assert_eq!(Exponent::new(3.0).pow(2.0), 8.0);
    assert_eq!(Exponent::new(8.0).pow(1.5), 25.628_906_25);
    assert_eq!(Exponent::new(5.0).pow(2.0), 32.0);
    assert_eq!(Exponent::new(10.0 / 3.0).pow(8.0), 1024.0);
    assert_eq!(Exponent::new(-3.0).pow(2.0), 0.125);
    assert_eq!(Exponent::new(7.0 / 2.0).pow(4.0), 128.0);
}
