//! The composite-rigid-body algorithm (CRBA): the inertia matrix `H_u` of the full system in the
//! base-frame coordinates `u` (Featherstone §6.2; Pinocchio's `crba.hxx`).

use super::data::{SpatialData, base_axis, base_components, joint_dof};
use super::model::SpatialModel;

/// The composite inertias alone, the first pass of [`crba`] (after
/// [`kinematics`](super::kinematics)): each body's inertia plus its descendants', base frame, so
/// that [`SpatialData::system_inertia`] is the whole system's (its mass and centre of mass) for
/// a fraction of the whole algorithm's work.
pub fn composite_inertias(model: &SpatialModel, data: &mut SpatialData) {
    let nb = model.n_bodies;
    data.composite[..nb].copy_from_slice(&data.inertia[..nb]);
    for i in (1..nb).rev() {
        let c = data.composite[i];
        data.composite[model.bodies[i].parent] += c;
    }
}

/// The composite-rigid-body algorithm: fills the composite inertias, the columns
/// `F_i = I^c_i S_i`, the inertia matrix `H_u` and each velocity coordinate's body and axis
/// (after [`kinematics`](super::kinematics)).
///
/// `H_u` has the base block `I^c_0`, base-to-joint columns `F_j`, and joint entries
/// `H_kl = S_k · F_l` when body k is body l or one of its ancestors (zero across branches).
pub fn crba(model: &SpatialModel, data: &mut SpatialData) {
    composite_inertias(model, data);
    let nb = model.n_bodies;
    let h = &mut data.mass;
    // Base block: I^c_0 in u coordinates (linear first).
    let total = &data.composite[0];
    for (a, row) in h.iter_mut().enumerate().take(6) {
        let f = total.mul_motion(&base_axis(a));
        // Row a of the symmetric block is column a.
        let col = base_components(&f);
        row[..6].copy_from_slice(&col);
    }
    // Entries of bodies on different branches stay zero.
    let dof = model.dof();
    for row in h.iter_mut().take(dof).skip(6) {
        row[6..dof].fill(0.0);
    }
    for d in 0..6 {
        data.dof_body[d] = 0;
        data.dof_axis[d] = base_axis(d);
    }
    for j in 1..nb {
        let d = joint_dof(model.bodies[j].coordinate);
        data.dof_body[d] = j;
        data.dof_axis[d] = data.axis[j];
    }
    for j in 1..nb {
        let f = data.composite[j].mul_motion(&data.axis[j]);
        data.column[j] = f;
        let dj = joint_dof(model.bodies[j].coordinate);
        let col = base_components(&f);
        for a in 0..6 {
            h[a][dj] = col[a];
            h[dj][a] = col[a];
        }
        // Walk from j to the base: H_kj = S_k · F_j for every ancestor k (and k = j).
        let mut k = j;
        while k != 0 {
            let dk = joint_dof(model.bodies[k].coordinate);
            let v = data.axis[k].dot(&f);
            h[dk][dj] = v;
            h[dj][dk] = v;
            k = model.bodies[k].parent;
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // matrix entries by index, as in the formulas
mod tests {
    use super::*;
    use crate::spatial::MAX_DOF;
    use crate::spatial::algebra::Motion;
    use crate::spatial::fixtures::tree;
    use crate::spatial::kinematics::kinematics;

    /// `H_u = Σ_i J_iᵀ I_i J_i` with each body's Jacobian `J_i` (base coordinates: the base axes
    /// and the axes of the joints on its path), against the CRBA.
    #[test]
    fn crba_equals_the_sum_over_bodies() {
        let model = tree();
        let mut data = SpatialData::new();
        let q = [0.4, -1.1, 2.0];
        kinematics(&model, &mut data, &q);
        crba(&model, &mut data);
        let n = model.dof();
        let mut brute = [[0.0; MAX_DOF]; MAX_DOF];
        for i in 0..model.n_bodies {
            let mut cols = [Motion::ZERO; MAX_DOF];
            for (d, c) in cols.iter_mut().enumerate().take(6) {
                *c = base_axis(d);
            }
            for j in 1..model.n_bodies {
                if model.is_ancestor(j, i) {
                    cols[joint_dof(model.bodies[j].coordinate)] = data.axis[j];
                }
            }
            for a in 0..n {
                let f = data.inertia[i].mul_motion(&cols[a]);
                for (b, col) in cols.iter().enumerate().take(n) {
                    brute[a][b] += col.dot(&f);
                }
            }
        }
        for a in 0..n {
            for b in 0..n {
                assert!((brute[a][b] - data.mass[a][b]).abs() < 1e-12, "{a} {b}");
            }
        }
    }
}
