//! The partial derivatives of the inertia matrix `∂H_u/∂q_i`, from which the reduced models build
//! their Christoffel-form Coriolis matrices.

use super::data::{DofMatrix, SpatialData};
use super::model::SpatialModel;

/// `∂H_u/∂q_i` for joint coordinate `i` into `out` (after [`crba`](super::crba)).
///
/// Derivation. In base coordinates the base axes are constant and `H_kl = S_k · (I^c_l S_l)`
/// for `k ≼ l` (k an ancestor of l or equal to it; a base axis is an ancestor of every joint).
/// Moving joint i (body b) turns every motion axis below it, `∂S_k/∂q_i = S_i × S_k` for
/// `b ≺ k`, and every inertia below it, `∂I/∂q_i = S_i ×* I - I S_i ×`. For `k ≼ l`:
/// - `b ≼ k`: everything in `H_kl` turns together: 0;
/// - `k ≺ b ≼ l`: only `S_k` stays, `∂H_kl = -(S_i × S_k) · F_l`;
/// - `l ≺ b`: only the subtree of b turns inside `I^c_l`:
///   `∂H_kl = -(S_i × S_k) · I^c_b S_l - S_k · I^c_b (S_i × S_l)`;
/// - otherwise (different branches) 0.
pub fn mass_matrix_derivative(
    model: &SpatialModel, data: &SpatialData, i: usize, out: &mut DofMatrix,
) {
    let n = model.dof();
    let b = model.body_of[i];
    let si = data.axis[b];
    let ib = &data.composite[b];
    // Per velocity coordinate d: its body and its axis (from the CRBA).
    let (body, axes) = (&data.dof_body, &data.dof_axis);
    for row in out.iter_mut().take(n) {
        row[..n].fill(0.0);
    }
    for k in 0..n {
        let bk = body[k];
        if model.is_ancestor(b, bk) {
            // b ≼ k: row and column vanish for every l with k ≼ l; for l ≺ k the entry is
            // handled from l's side (by symmetry).
            continue;
        }
        let x_k = si.cross(&axes[k]);
        for l in 0..n {
            let bl = body[l];
            // Require k ≼ l (ties between base axes or equal bodies included).
            if !model.is_ancestor(bk, bl) {
                continue;
            }
            let v = if model.is_ancestor(b, bl) {
                // k ≺ b ≼ l.
                let fl = if bl == 0 {
                    data.composite[0].mul_motion(&axes[l])
                } else {
                    data.column[bl]
                };
                -x_k.dot(&fl)
            } else if model.is_ancestor(bl, b) {
                // l ≺ b.
                -x_k.dot(&ib.mul_motion(&axes[l]))
                    - axes[k].dot(&ib.mul_motion(&si.cross(&axes[l])))
            } else {
                0.0
            };
            out[k][l] = v;
            out[l][k] = v;
        }
    }
}
