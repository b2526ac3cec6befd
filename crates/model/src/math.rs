//! Scalar math that works with and without `std`.
//!
//! With the `std` feature these call the standard library; otherwise `libm`. The sign helpers
//! follow SPEC's notation: `sign(0) = 0`, `sig(x)^a = |x|^a sign(x)`, and a fractional power is
//! never taken of a negative number.

/// Sine of `x` (rad).
#[inline]
pub fn sin(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sin()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sin(x)
    }
}

/// Cosine of `x` (rad).
#[inline]
pub fn cos(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.cos()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::cos(x)
    }
}

/// Sine and cosine of `x` (rad), as `(sin, cos)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(feature = "std")]
    {
        x.sin_cos()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sincos(x)
    }
}

/// `e^x`.
#[inline]
pub fn exp(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.exp()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::exp(x)
    }
}

/// Square root of `x`.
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
    #[cfg(feature = "std")]
    {
        x.tanh()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::tanh(x)
    }
}

/// `x^a` for `x >= 0`. Callers pass `|x|`; a negative `x` is a logic error (checked in debug).
#[inline]
pub fn powf(x: f64, a: f64) -> f64 {
    debug_assert!(x >= 0.0 || x.is_nan(), "powf of a negative base {x}");
    #[cfg(feature = "std")]
    {
        x.powf(a)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::pow(x, a)
    }
}

/// `sign(x)` with `sign(0) = 0` (SPEC notation; NaN maps to 0 as well).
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
