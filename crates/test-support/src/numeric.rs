//! The scales of tolerances.

/// The largest absolute value among `values` (a matrix, a vector, a slice; 0 when empty): the
/// natural scale of an absolute tolerance. A NaN among them makes it NaN, so that a comparison
/// `max_abs(&x) <= tol` fails rather than passing over the NaN.
pub fn max_abs<'a>(values: impl IntoIterator<Item = &'a f64>) -> f64 {
    values.into_iter().fold(0.0_f64, |acc, v| {
        if v.is_nan() || acc.is_nan() {
            f64::NAN
        } else {
            acc.max(v.abs())
        }
    })
}

/// `|got - expected| / |expected|`, or the absolute error where `expected` is 0.
pub fn relative_error(got: f64, expected: f64) -> f64 {
    let scale = expected.abs();
    let error = (got - expected).abs();
    if scale == 0.0 { error } else { error / scale }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector3};

    #[test]
    fn the_largest_absolute_entry() {
        assert_eq!(max_abs(&Matrix2::new(1.0, -3.5, 2.0, 0.5)), 3.5);
        assert_eq!(max_abs(&Vector3::new(-0.0, 0.0, 0.0)), 0.0);
        assert_eq!(max_abs(&[] as &[f64]), 0.0);
        assert!(max_abs(&[1.0, f64::NAN, 2.0]).is_nan());
        assert!(max_abs(&[f64::NAN, 1.0]).is_nan());
        assert_eq!(max_abs(&[1.0, f64::NEG_INFINITY]), f64::INFINITY);
    }

    #[test]
    fn relative_errors() {
        assert_eq!(relative_error(1.5, 2.0), 0.25);
        assert_eq!(relative_error(-1.5, -2.0), 0.25);
        assert_eq!(relative_error(1e-3, 0.0), 1e-3);
        assert!(relative_error(f64::NAN, 1.0).is_nan());
    }
}
