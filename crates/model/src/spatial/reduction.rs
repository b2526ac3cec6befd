//! The reduction of the full equations to the kept coordinates, shared by the reduced models
//! ([`super::FreeFloating`], [`super::AttitudeControlled`]; docs/SPEC.md §7), and their workspace.
//!
//! **Reduction.** Partition the full equations `H u̇ + c = Q` (base-frame coordinates `u`) into
//! an eliminated block `e` (the 6 base coordinates when free floating; the 3 linear ones in the
//! attitude-controlled mode) and the kept block `k`. When the eliminated generalized forces vanish
//! and the eliminated momentum `H_ee u_e + H_ek u_k` is zero,
//!
//! ```text
//! u_e = -H_ee⁻¹ H_ek u_k,   M u̇_k + c_k - H_keH_ee⁻¹ c_e = Q_k,   M = H_kk - H_ke H_ee⁻¹ H_ek.
//! ```
//!
//! Both are coordinate-free in the base (a change of base coordinates is a congruence of the
//! `e` block), so `H*`, `c*` and `J*` do not depend on the base pose or on the frame `v0` is kept
//! in. With `H = L Lᵀ` (eliminated block first), `M = L_kk L_kkᵀ` and
//! `H_ke H_ee⁻¹ c_e = L_ke (L_ee⁻¹ c_e)`.
//!
//! **Nominal model with momentum.** The plant ([`super::forward_dynamics_full`]) keeps any initial
//! momentum exactly. The controllers' models here are those at zero momentum; with a non-zero
//! momentum the gyroscopic terms it adds (a drift of the base, and forces quadratic in it) are
//! not in `D` and `H` and act on the controller as a disturbance.

use super::MAX_DOF;
use super::algebra::{Motion, Vec3};
use super::data::{DofMatrix, SpatialData};
use super::factorization::{back_substitute, forward_substitute};
use super::model::SpatialModel;
use crate::{Matrix, Vector};

/// The workspace of a reduced model: the algorithms' [`SpatialData`] and the matrices of the
/// reduction and of its Christoffel form. Fixed size (about 47 KB), built once (zeroed) and reused
/// by every evaluation; like [`SpatialData`] it can serve any model, and no result depends on what
/// an earlier evaluation left in it.
#[derive(Clone, Debug)]
pub struct ReducedData {
    /// The algorithms' workspace.
    pub(crate) spatial: SpatialData,
    /// The reduced inertia `M` of the kept block (leading `m × m`).
    pub(crate) reduced: DofMatrix,
    /// `A = H_ee⁻¹ H_ek` (`e × m`).
    pub(crate) elimination: [[f64; MAX_DOF]; 6],
    /// `∂H_ee A` (`e × m`).
    pub(crate) elimination_derivative: [[f64; MAX_DOF]; 6],
    /// `∂H_u/∂q_j` of the full matrix.
    pub(crate) derivative: DofMatrix,
    /// `∂M/∂q_j` of the reduced matrix.
    pub(crate) reduced_derivative: DofMatrix,
    /// `∂D/∂x_j` of the model's own coordinates (the Christoffel sum's term).
    pub(crate) term: DofMatrix,
}

impl Default for ReducedData {
    fn default() -> Self {
        Self::new()
    }
}

impl ReducedData {
    /// A zeroed workspace; `const`, like [`SpatialData::new`].
    pub const fn new() -> Self {
        ReducedData {
            spatial: SpatialData::new(),
            reduced: [[0.0; MAX_DOF]; MAX_DOF],
            elimination: [[0.0; MAX_DOF]; 6],
            elimination_derivative: [[0.0; MAX_DOF]; 6],
            derivative: [[0.0; MAX_DOF]; MAX_DOF],
            reduced_derivative: [[0.0; MAX_DOF]; MAX_DOF],
            term: [[0.0; MAX_DOF]; MAX_DOF],
        }
    }

    /// The algorithms' workspace, as the last evaluation left it.
    pub fn spatial(&self) -> &SpatialData {
        &self.spatial
    }
}

/// The zero-momentum base twist `u_e = -H_ee⁻¹ H_ek u_k` for the first `e` base coordinates,
/// from the factor (after [`factorize`](super::factorize)); `u` holds `u_k` on entry (entries
/// `>= e`) and gets `u_e` written into its first `e` entries.
pub(crate) fn eliminated_velocity(
    model: &SpatialModel, data: &SpatialData, e: usize, u: &mut [f64],
) {
    let n = model.dof();
    // r = H_ek u_k, then solve H_ee x = -r with H_ee = L_ee L_eeᵀ.
    let mut r = [0.0; MAX_DOF];
    for (a, ra) in r.iter_mut().enumerate().take(e) {
        *ra = -(e..n).map(|j| data.mass[a][j] * u[j]).sum::<f64>();
    }
    forward_substitute(&data.factor, &mut r, 0, e);
    back_substitute(&data.factor, &mut r, e);
    u[..e].copy_from_slice(&r[..e]);
}

/// `u` as a base twist (base coordinates).
pub(crate) fn base_twist_of(u: &[f64]) -> Motion {
    Motion::new(Vec3::new(u[3], u[4], u[5]), Vec3::new(u[0], u[1], u[2]))
}

/// The reduced inertia `M = L_kk L_kkᵀ` of the kept block `e..6+n` into `out` (leading block).
#[allow(clippy::needless_range_loop)] // matrix index notation reads as the formula
pub(crate) fn reduced_mass(
    model: &SpatialModel, data: &SpatialData, e: usize, out: &mut DofMatrix,
) {
    let dof = model.dof();
    let m = dof - e;
    for i in 0..m {
        for j in 0..=i {
            let s: f64 = (e..=e + j)
                .map(|k| data.factor[e + i][k] * data.factor[e + j][k])
                .sum();
            out[i][j] = s;
            out[j][i] = s;
        }
    }
}

/// The reduced bias `c_k - L_ke L_ee⁻¹ c_e` into `out` (after [`rnea`](super::rnea) at the consistent twist).
pub(crate) fn reduced_bias(model: &SpatialModel, data: &SpatialData, e: usize, out: &mut [f64]) {
    let dof = model.dof();
    let mut y = [0.0; MAX_DOF];
    y[..e].copy_from_slice(&data.bias[..e]);
    forward_substitute(&data.factor, &mut y, 0, e);
    for i in e..dof {
        let s: f64 = (0..e).map(|k| data.factor[i][k] * y[k]).sum();
        out[i - e] = data.bias[i] - s;
    }
}

/// `A = H_ee⁻¹ H_ek` (e × (dof - e)) into `a` (after [`factorize`](super::factorize)).
pub(crate) fn elimination_map(
    model: &SpatialModel, data: &SpatialData, e: usize, a: &mut [[f64; MAX_DOF]; 6],
) {
    let dof = model.dof();
    for j in e..dof {
        let mut col = [0.0; MAX_DOF];
        for (r, c) in col.iter_mut().enumerate().take(e) {
            *c = data.mass[r][j];
        }
        forward_substitute(&data.factor, &mut col, 0, e);
        back_substitute(&data.factor, &mut col, e);
        for r in 0..e {
            a[r][j - e] = col[r];
        }
    }
}

/// `∂M/∂q_i` of the reduced inertia, `∂H_kk - ∂H_keA - Aᵀ∂H_ek + Aᵀ∂H_ee A`, into `out`, given
/// `∂H` of the full matrix in `dh` and `A` from [`elimination_map`]; `t` is scratch for
/// `∂H_ee A`.
pub(crate) fn reduced_mass_derivative(
    model: &SpatialModel, e: usize, a: &[[f64; MAX_DOF]; 6], dh: &DofMatrix,
    t: &mut [[f64; MAX_DOF]; 6], out: &mut DofMatrix,
) {
    let m = model.dof() - e;
    // t = ∂H_ee A (e × m).
    for r in 0..e {
        for j in 0..m {
            t[r][j] = (0..e).map(|s| dh[r][s] * a[s][j]).sum();
        }
    }
    for i in 0..m {
        for j in 0..=i {
            let mut v = dh[e + i][e + j];
            for r in 0..e {
                v -= dh[r][e + i] * a[r][j] + a[r][i] * dh[r][e + j];
                v += a[r][i] * t[r][j];
            }
            out[i][j] = v;
            out[j][i] = v;
        }
    }
}

/// `H = ½ (Ḋ + G - Gᵀ)` with `Ḋ = Σ_j ẋ_j ∂_jD` and `G_kj = (∂_jD ẋ)_k`: the Christoffel form
/// `H_kj = Σ_i ½ (∂_iD_kj + ∂_jD_ki - ∂_kD_ij) ẋ_i`. `derivative(j, dd)` writes `∂_jD` (every
/// entry of the leading `N × N` block of `dd`).
pub(crate) fn christoffel<const N: usize>(
    xdot: &Vector<N>, mut derivative: impl FnMut(usize, &mut DofMatrix), dd: &mut DofMatrix,
    h: &mut Matrix<N>,
) {
    let mut ddot = Matrix::<N>::zeros();
    let mut g = Matrix::<N>::zeros();
    for j in 0..N {
        derivative(j, dd);
        for r in 0..N {
            let mut s = 0.0;
            for c in 0..N {
                ddot[(r, c)] += xdot[j] * dd[r][c];
                s += dd[r][c] * xdot[c];
            }
            g[(r, j)] = s;
        }
    }
    *h = (ddot + g - g.transpose()) * 0.5;
}
