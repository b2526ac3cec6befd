//! Scalar math, the same on every target.
//!
//! Every function here gives the same bits with and without `std`, so a controller computes
//! bit-identical torques on the host and in the `no_std` build (`scripts/test.sh` runs
//! `crates/torque-trace` both ways and compares the outputs byte for byte):
//! - `exp` and `cbrt` are this crate's own ([`elementary`]): at most 1 ulp from the correctly
//!   rounded value (tested over their whole domain); `cbrt` is twice as fast as the correctly
//!   rounded one, `exp` within 20 % of glibc's;
//! - `sqrt` is IEEE 754's correctly rounded square root on every target;
//! - the rest (`sin`, `cos`, `sin_cos`, `tanh`, `powf`, `acos`, `atan2`) come from the `libm`
//!   crate (a pure-Rust port of musl, under 1 ulp) on every target, not from the platform's C
//!   library.
//!
//! The sign helpers follow docs/SPEC.md's notation: `sign(0) = 0`, `sig(x)^a = |x|^a sign(x)`,
//! and a fractional power is never taken of a negative number.

pub mod elementary;

pub use elementary::{cbrt, exp};

/// Sine of `x` (rad).
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// Cosine of `x` (rad).
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// Sine and cosine of `x` (rad), as `(sin, cos)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// Square root of `x` (correctly rounded everywhere, so the two branches agree bit for bit).
#[inline]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}

/// Hyperbolic tangent of `x`.
#[inline]
pub fn tanh(x: f64) -> f64 {
    libm::tanh(x)
}

/// Arc cosine of `x` (rad, in `[0, pi]`).
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// The angle of the point `(x, y)` (rad, in `[-pi, pi]`).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// `x^a` for `x >= 0`. Callers pass `|x|`; a negative `x` is a logic error (checked in debug).
#[inline]
pub fn powf(x: f64, a: f64) -> f64 {
    debug_assert!(x >= 0.0 || x.is_nan(), "powf of a negative base {x}");
    libm::pow(x, a)
}

/// `sign(x)` with `sign(0) = 0` (docs/SPEC.md notation; NaN maps to 0 as well).
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `sig(x)^a = |x|^a sign(x)`, computed through `|x|` so a fractional `a` is always safe.
#[inline]
pub fn sig(x: f64, a: f64) -> f64 {
    powf(x.abs(), a) * sign(x)
}

/// A fixed exponent `a` of `x^a` (`x >= 0`), classified once so that evaluating the exponents
/// that sliding-mode laws actually use needs no general `powf`.
///
/// | `a` | `x^a` computed as | paper example |
/// |---|---|---|
/// | integer `n`, `abs(n) <= 8` | products (`x^0 = 1`, `x^1 = x`, `x^2 = x x`, …) | `g1 - 1 = 1` |
/// | `k/2` | `x^(k div 2) sqrt(x)` | `1/2`, `3/2` |
/// | `k/3` | `x^(k div 3) cbrt(x)^(k mod 3)` | `g2 - 1 = 2/3`, `2 - g2 = 1/3` |
/// | anything else | `powf(x, a)` | `g2 = 1.3` |
///
/// (with `abs(k) <= 24`; a negative exponent is `1 / x^(-a)`, so `0^a = inf` as with `powf`).
/// A value is recognised as `k/d` when it is within 4 ulps of it, which is how `5.0 / 3.0 - 1.0`
/// or `2.0 - 5.0 / 3.0` arrive. The rational forms then compute the power for the exact rational
/// exponent: they differ from `powf(x, a)` by a few ulps plus `abs(a - k/d) abs(ln x)` (relative),
/// under 1e-13 for every finite positive `x` (tested).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exponent {
    value: f64,
    form: Form,
}

/// How an [`Exponent`] is evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Form {
    /// `x^(k/d)`, split at construction as `x^(k/d) = (x^whole root^fraction)^sign(k)` with
    /// `root = x^(1/d)`, so evaluation needs no division of integers.
    Rational {
        /// `k`.
        numerator: i32,
        /// `d`: 1, 2 or 3.
        denominator: u8,
        /// `abs(k) div d`.
        whole: u8,
        /// `abs(k) mod d`: 0, 1 or 2.
        fraction: u8,
    },
    /// `powf(x, a)`.
    General,
}

impl Form {
    const fn rational(numerator: i32, denominator: u8) -> Self {
        let n = numerator.unsigned_abs();
        let d = denominator as u32;
        Form::Rational {
            numerator,
            denominator,
            whole: (n / d) as u8,
            fraction: (n % d) as u8,
        }
    }
}

impl Exponent {
    /// The exponent 1: `x^1 = x`.
    pub const ONE: Self = Self {
        value: 1.0,
        form: Form::rational(1, 1),
    };

    /// Classifies the exponent `a` (see the type's docs).
    pub fn new(a: f64) -> Self {
        let form = [1u8, 2, 3]
            .into_iter()
            .find_map(|denominator| {
                let t = a * f64::from(denominator);
                if t.is_nan() || t.abs() > 24.0 {
                    return None; // too large, or NaN
                }
                // Nearest integer without `round` (not in `core`): `as` truncates toward zero.
                let k = if t >= 0.0 {
                    (t + 0.5) as i32
                } else {
                    (t - 0.5) as i32
                };
                let tolerance = 4.0 * f64::EPSILON * t.abs().max(1.0);
                let fits = (t - f64::from(k)).abs() <= tolerance;
                (fits && k.unsigned_abs() <= 8 * u32::from(denominator))
                    .then(|| Form::rational(k, denominator))
            })
            .unwrap_or(Form::General);
        Self { value: a, form }
    }

    /// The exponent `a` as given.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// `Some((k, d))` when `a` was recognised as the rational `k/d` (`d` in 1, 2, 3, lowest
    /// terms); `None` when [`Exponent::pow`] falls back to `powf`.
    pub fn rational(&self) -> Option<(i32, u8)> {
        match self.form {
            Form::Rational {
                numerator,
                denominator,
                ..
            } => Some((numerator, denominator)),
            Form::General => None,
        }
    }

    /// `x^a` for `x >= 0` (callers pass `abs(x)`; a negative `x` is a logic error, checked in
    /// debug builds).
    #[inline]
    pub fn pow(&self, x: f64) -> f64 {
        debug_assert!(x >= 0.0 || x.is_nan(), "pow of a negative base {x}");
        match self.form {
            Form::Rational { .. } => self.with_root(x, root(x, self.form)),
            Form::General => powf(x, self.value),
        }
    }

    /// `(x^a, x^b)` for `x >= 0`, where `b` is `other`: one `sqrt` or `cbrt` serves both when
    /// both are halves or both are thirds (the NFTSM's `|edot|^(g2-1)` and `|edot|^(2-g2)`).
    /// Equal, bit for bit, to `(self.pow(x), other.pow(x))`.
    #[inline]
    pub fn pow_pair(&self, other: &Self, x: f64) -> (f64, f64) {
        debug_assert!(x >= 0.0 || x.is_nan(), "pow of a negative base {x}");
        match (self.form, other.form) {
            (
                Form::Rational {
                    denominator: d1, ..
                },
                Form::Rational {
                    denominator: d2, ..
                },
            ) if d1 == d2 => {
                // Whichever needs the root computes it (the same value either way).
                let r = match self.form {
                    Form::Rational { fraction: 0, .. } => root(x, other.form),
                    form => root(x, form),
                };
                (self.with_root(x, r), other.with_root(x, r))
            }
            _ => (self.pow(x), other.pow(x)),
        }
    }

    /// `x^(k/d)` of a rational form from its root `r = x^(1/d)` (unused when `d` divides `k`);
    /// a negative `k` as the reciprocal, so `0^(k/d) = inf` as with `powf`.
    #[inline]
    fn with_root(&self, x: f64, r: f64) -> f64 {
        let Form::Rational {
            numerator,
            whole,
            fraction,
            ..
        } = self.form
        else {
            return powf(x, self.value);
        };
        let fraction = match fraction {
            0 => 1.0,
            1 => r,
            _ => r * r,
        };
        let out = int_pow(x, whole) * fraction;
        if numerator < 0 { 1.0 / out } else { out }
    }
}

/// The root `x^(1/d)` that a rational form needs, or 1 when it needs none.
#[inline]
fn root(x: f64, form: Form) -> f64 {
    match form {
        Form::Rational {
            denominator: 2,
            fraction: 1..,
            ..
        } => sqrt(x),
        Form::Rational {
            denominator: 3,
            fraction: 1..,
            ..
        } => cbrt(x),
        _ => 1.0,
    }
}

/// `x^n` for `0 <= n <= 8` by squaring (at most 4 products).
#[inline]
fn int_pow(x: f64, n: u8) -> f64 {
    match n {
        0 => 1.0,
        1 => x,
        2 => x * x,
        _ => {
            let (mut base, mut n, mut out) = (x, n, 1.0);
            while n > 0 {
                if n & 1 == 1 {
                    out *= base;
                }
                base *= base;
                n >>= 1;
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative difference `abs(a - b) / abs(b)` (0 when both are 0 or equal infinities).
    fn rel(a: f64, b: f64) -> f64 {
        if a == b { 0.0 } else { (a - b).abs() / b.abs() }
    }

    #[test]
    fn exponents_are_classified() {
        let cases: [(f64, Option<(i32, u8)>); 12] = [
            (0.0, Some((0, 1))),
            (1.0, Some((1, 1))),
            (2.0, Some((2, 1))),
            (-3.0, Some((-3, 1))),
            (0.5, Some((1, 2))),
            (1.5, Some((3, 2))),
            // The paper's g2 = 5/3 as it reaches the surface: g2 - 1 and 2 - g2.
            (5.0 / 3.0 - 1.0, Some((2, 3))),
            (2.0 - 5.0 / 3.0, Some((1, 3))),
            (5.0 / 3.0, Some((5, 3))),
            (-2.0 / 3.0, Some((-2, 3))),
            (0.6, None),
            (1.3, None),
        ];
        for (a, expected) in cases {
            assert_eq!(Exponent::new(a).rational(), expected, "a = {a}");
            assert_eq!(Exponent::new(a).value(), a);
        }
        // Close to, but not within a few ulps of, a third: general.
        assert_eq!(Exponent::new(0.33333).rational(), None);
        assert_eq!(Exponent::new(2.0 / 3.0 + 1e-14).rational(), None);
        // Out of the table's range, and NaN: general.
        assert_eq!(Exponent::new(9.0).rational(), None);
        assert_eq!(Exponent::new(f64::NAN).rational(), None);
        assert_eq!(Exponent::new(f64::INFINITY).rational(), None);
        assert_eq!(Exponent::new(1.0), Exponent::ONE);
    }

    #[test]
    fn rational_forms_agree_with_powf() {
        // Bases over 24 decades plus exact special values; exponents of every form.
        let exponents = [
            0.0,
            1.0,
            2.0,
            3.0,
            5.0,
            8.0,
            -1.0,
            -2.0,
            0.5,
            1.5,
            2.5,
            -0.5,
            5.0 / 3.0 - 1.0,
            2.0 - 5.0 / 3.0,
            5.0 / 3.0,
            4.0 / 3.0,
            7.0 / 3.0,
            -1.0 / 3.0,
            -2.0 / 3.0,
            0.6,
            1.3,
        ];
        let mut x = 1.234e-12;
        let mut bases = vec![];
        while x < 1e12 {
            bases.push(x);
            x *= 1.37;
        }
        for &a in &exponents {
            let e = Exponent::new(a);
            for &x in &bases {
                let (ours, reference) = (e.pow(x), powf(x, a));
                // A few ulps for the products and the root, plus the exponent's own rounding
                // (|a - k/d| <= 4 ulp of a) amplified by |ln x|.
                let bound = 8.0 * f64::EPSILON + 4.0 * f64::EPSILON * a.abs() * x.ln().abs();
                assert!(
                    rel(ours, reference) <= bound,
                    "x = {x:e}, a = {a}: {ours:e} vs powf {reference:e} ({:e} > {bound:e})",
                    rel(ours, reference)
                );
            }
            // Special values follow powf: 0, 1, infinity and NaN.
            for x in [0.0, 1.0, f64::INFINITY] {
                assert_eq!(e.pow(x), powf(x, a), "x = {x}, a = {a}");
            }
            assert!(e.pow(f64::NAN).is_nan() || a == 0.0);
        }
        // Exact cases: 8^(2/3) = 4, 8^(1/3) = 2, 8^(5/3) = 32, 4^(3/2) = 8, 2^(-2) = 0.25.
        assert_eq!(Exponent::new(5.0 / 3.0 - 1.0).pow(8.0), 4.0);
        assert_eq!(Exponent::new(2.0 - 5.0 / 3.0).pow(8.0), 2.0);
        assert_eq!(Exponent::new(5.0 / 3.0).pow(8.0), 32.0);
        assert_eq!(Exponent::new(1.5).pow(4.0), 8.0);
        assert_eq!(Exponent::new(-2.0).pow(2.0), 0.25);
    }

    #[test]
    fn pairs_share_the_root_and_match_single_powers() {
        let pairs = [
            (5.0 / 3.0 - 1.0, 2.0 - 5.0 / 3.0), // thirds: one cbrt
            (0.5, 1.5),                         // halves: one sqrt
            (1.0, 2.0 / 3.0),                   // mixed
            (0.3, 0.7),                         // general
            (-1.0 / 3.0, 4.0 / 3.0),
        ];
        for (a, b) in pairs {
            let (ea, eb) = (Exponent::new(a), Exponent::new(b));
            for x in [0.0, 1e-9, 0.37, 1.0, 8.0, 12345.6, f64::INFINITY] {
                let (pa, pb) = ea.pow_pair(&eb, x);
                assert_eq!(pa.to_bits(), ea.pow(x).to_bits(), "x = {x}, a = {a}");
                assert_eq!(pb.to_bits(), eb.pow(x).to_bits(), "x = {x}, b = {b}");
            }
        }
    }

    #[test]
    fn extreme_bases_stay_within_1e_13() {
        // Over the whole positive range the exponent's rounding, |a - 2/3| ~ 1e-16, times
        // |ln x| <= 745 stays below 1e-13 relative.
        for a in [5.0 / 3.0 - 1.0, 2.0 - 5.0 / 3.0, 1.5] {
            let e = Exponent::new(a);
            for x in [f64::MIN_POSITIVE, 1e-300, 1e-100, 1e100, 1e300, f64::MAX] {
                let (ours, reference) = (e.pow(x), powf(x, a));
                assert!(rel(ours, reference) < 1e-13, "x = {x:e}, a = {a}");
            }
        }
    }
}
