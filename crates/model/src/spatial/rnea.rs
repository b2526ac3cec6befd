//! Recursive Newton–Euler (RNEA): inverse dynamics and the bias forces of the full system in the
//! base-frame coordinates `u` (Featherstone §5.3; Pinocchio's `rnea.hxx`).

use super::algebra::Motion;
use super::data::{SpatialData, base_components, joint_dof};
use super::model::SpatialModel;

/// Recursive Newton–Euler: the generalized forces (`u` coordinates, into `data.bias`) that give
/// base acceleration `base_acceleration` (base coordinates, `d/dt` of `u`'s base part) and joint
/// accelerations `qddot` at base twist `base_twist` (base coordinates) and joint rates `qdot`
/// (after [`kinematics`](super::kinematics)). With zero accelerations it is the bias `c(q, u)`.
///
/// Forward: `V_i = V_λ + S_i q̇_i`, `a_i = a_λ + S_i q̈_i + V_i × S_i q̇_i`,
/// `f_i = I_i a_i + V_i ×* I_i V_i`; backward: `τ_i = S_i · f_i`, `f_λ += f_i`.
pub fn rnea(
    model: &SpatialModel, data: &mut SpatialData, base_twist: &Motion, qdot: &[f64],
    base_acceleration: &Motion, qddot: Option<&[f64]>,
) {
    let nb = model.n_bodies;
    data.velocity[0] = *base_twist;
    data.acceleration[0] = *base_acceleration;
    let i0 = &data.inertia[0];
    data.force[0] =
        i0.mul_motion(base_acceleration) + base_twist.cross_force(&i0.mul_motion(base_twist));
    for i in 1..nb {
        let body = &model.bodies[i];
        let s = data.axis[i];
        let qd = qdot[body.coordinate];
        let v = data.velocity[body.parent] + s * qd;
        let mut a = data.acceleration[body.parent] + v.cross(&s) * qd;
        if let Some(qdd) = qddot {
            a += s * qdd[body.coordinate];
        }
        let inertia = &data.inertia[i];
        data.force[i] = inertia.mul_motion(&a) + v.cross_force(&inertia.mul_motion(&v));
        data.velocity[i] = v;
        data.acceleration[i] = a;
    }
    for i in (1..nb).rev() {
        let body = &model.bodies[i];
        let f = data.force[i];
        data.bias[joint_dof(body.coordinate)] = data.axis[i].dot(&f);
        data.force[body.parent] += f;
    }
    data.bias[..6].copy_from_slice(&base_components(&data.force[0]));
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // matrix entries by index, as in the formulas
mod tests {
    use super::*;
    use crate::spatial::algebra::Vec3;
    use crate::spatial::crba::crba;
    use crate::spatial::data::base_axis;
    use crate::spatial::fixtures::tree;
    use crate::spatial::kinematics::kinematics;

    /// Inverse dynamics is linear in the accelerations with the CRBA matrix as its slope:
    /// `rnea(u̇ = e_j) - rnea(0) = H_u e_j`.
    #[test]
    fn rnea_slope_is_the_crba_matrix() {
        let model = tree();
        let mut data = SpatialData::new();
        let q = [0.4, -1.1, 2.0];
        let qd = [0.3, 0.7, -0.5];
        let twist = Motion::new(Vec3::new(0.1, -0.2, 0.3), Vec3::new(0.5, 0.1, -0.4));
        kinematics(&model, &mut data, &q);
        crba(&model, &mut data);
        rnea(&model, &mut data, &twist, &qd, &Motion::ZERO, None);
        let bias = data.bias;
        let n = model.dof();
        for j in 0..n {
            let (acc, qdd) = if j < 6 {
                (base_axis(j), [0.0; 3])
            } else {
                let mut e = [0.0; 3];
                e[j - 6] = 1.0;
                (Motion::ZERO, e)
            };
            rnea(&model, &mut data, &twist, &qd, &acc, Some(&qdd));
            for i in 0..n {
                let slope = data.bias[i] - bias[i];
                assert!((slope - data.mass[i][j]).abs() < 1e-11, "{i} {j}");
            }
        }
    }
}
