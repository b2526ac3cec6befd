//! The `LLᵀ` factorisation of the inertia matrix and the triangular solves the reduced models
//! build on.

use super::data::{DofMatrix, SpatialData};
use super::model::SpatialModel;
use crate::error::ModelError;

/// `L Lᵀ = H_u` (after [`crba`](super::crba)), into `data.factor` (lower triangle). Fails when `H_u` is not
/// numerically positive definite. The leading `k × k` block of `L` factors the leading block of
/// `H_u`, and the trailing block `L₂₂` gives its Schur complement, `L₂₂ L₂₂ᵀ = H₂₂ - H₂₁ H₁₁⁻¹ H₁₂`.
pub fn factorize(model: &SpatialModel, data: &mut SpatialData) -> Result<(), ModelError> {
    cholesky(&data.mass, model.dof(), &mut data.factor)
}

/// `L Lᵀ = a` for the leading `n × n` block.
pub(crate) fn cholesky(a: &DofMatrix, n: usize, l: &mut DofMatrix) -> Result<(), ModelError> {
    #[inline(always)]
    fn dot(x: &[f64], y: &[f64]) -> f64 {
        x.iter().zip(y).map(|(a, b)| a * b).sum()
    }
    for j in 0..n {
        let (done, rest) = l.split_at_mut(j + 1);
        let lj = &mut done[j];
        let d = a[j][j] - dot(&lj[..j], &lj[..j]);
        if d.is_nan() || d <= 0.0 {
            return Err(ModelError::NotPositiveDefinite);
        }
        let d = crate::math::sqrt(d);
        lj[j] = d;
        let inv = 1.0 / d;
        let lj = &done[j];
        for (i, li) in rest.iter_mut().take(n - j - 1).enumerate() {
            li[j] = (a[j + 1 + i][j] - dot(&li[..j], &lj[..j])) * inv;
        }
    }
    Ok(())
}

/// Solves `L y = b` for rows `from..to` of `L` (rows `< from` of `b` are already final).
#[inline]
pub(crate) fn forward_substitute(l: &DofMatrix, b: &mut [f64], from: usize, to: usize) {
    for i in from..to {
        let (done, rest) = b.split_at_mut(i);
        let s: f64 = l[i][..i].iter().zip(done.iter()).map(|(x, y)| x * y).sum();
        rest[0] = (rest[0] - s) / l[i][i];
    }
}

/// Solves `Lᵀ x = y` for the leading `n × n` block.
#[inline]
pub(crate) fn back_substitute(l: &DofMatrix, b: &mut [f64], n: usize) {
    for i in (0..n).rev() {
        let mut s = b[i];
        for (k, row) in l.iter().enumerate().take(n).skip(i + 1) {
            s -= row[i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}
