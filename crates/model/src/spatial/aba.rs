//! The articulated-body algorithm (ABA): forward dynamics of the floating system in O(n)
//! (Featherstone §7.3; Pinocchio's `aba.hxx`).

use nalgebra::{Matrix6, Vector6};

use super::algebra::{Force, Motion, SpatialInertia, Vec3};
use super::data::SpatialData;
use super::model::SpatialModel;
use crate::error::ModelError;

/// The articulated-body algorithm (Featherstone's ABA with a floating base), in base
/// coordinates: the base acceleration `a_0` (base coordinates, `d/dt` of the base twist's
/// components) and the joint accelerations (into `qddot`, indexed by coordinate) for base twist
/// `base_twist`, joint rates `qdot`, joint efforts `tau` and a wrench `base_wrench` on the base
/// (base coordinates, about the base origin), after [`kinematics`](super::kinematics). O(n); it solves the same
/// equations as [`crba`](super::crba) + [`rnea`](super::rnea) + [`factorize`](super::factorize) (tested against them).
///
/// With all quantities in one frame no transforms are needed between levels:
/// backward, `U_i = I^A_i S_i`, `D_i = S_i·U_i`, `u_i = τ_i - S_i·p^A_i`,
/// `I^A_λ += I^A_i - U_i U_iᵀ/D_i`, `p^A_λ += p^A_i + (I^A_i - U_iU_iᵀ/D_i) c_i + U_i u_i/D_i`
/// (starting from `I^A_i = I_i`, `p^A_i = V_i ×* I_i V_i`); then `I^A_0 a_0 = f_b - p^A_0`; forward,
/// `q̈_i = (u_i - U_i·(a_λ + c_i))/D_i`, `a_i = a_λ + c_i + S_i q̈_i`.
pub fn aba(
    model: &SpatialModel, data: &mut SpatialData, base_twist: &Motion, qdot: &[f64], tau: &[f64],
    base_wrench: &Force, qddot: &mut [f64],
) -> Result<Motion, ModelError> {
    let nb = model.n_bodies;
    // Velocities, velocity-product accelerations and bias forces.
    data.velocity[0] = *base_twist;
    for i in 0..nb {
        let v = if i == 0 {
            *base_twist
        } else {
            let body = &model.bodies[i];
            let s = data.axis[i];
            let qd = qdot[body.coordinate];
            let vp = data.velocity[body.parent];
            data.aba_c[i] = vp.cross(&s).to_vector() * qd;
            data.aba_tau[i] = tau[body.coordinate];
            let v = vp + s * qd;
            data.velocity[i] = v;
            v
        };
        let inertia = &data.inertia[i];
        write_matrix(inertia, &mut data.articulated[i]);
        data.articulated_bias[i] = v.cross_force(&inertia.mul_motion(&v)).to_vector();
    }
    // Articulated inertias are symmetric: only their lower triangles are kept and read.
    for i in (1..nb).rev() {
        let s = data.axis[i].to_vector();
        let parent = model.bodies[i].parent;
        let (ia, ip) = pair(&mut data.articulated, i, parent);
        let u_vec = symmetric_mul(ia, &s);
        let d = s.dot(&u_vec);
        let u = data.aba_tau[i] - s.dot(&data.articulated_bias[i]);
        let inv_d = 1.0 / d;
        // I^a = I^A - U Uᵀ / D, in place, then added to the parent's.
        let scaled = u_vec * inv_d;
        for c in 0..6 {
            for r in c..6 {
                let v = ia[(r, c)] - scaled[r] * u_vec[c];
                ia[(r, c)] = v;
                ip[(r, c)] += v;
            }
        }
        let pa = data.articulated_bias[i] + symmetric_mul(ia, &data.aba_c[i]) + scaled * u;
        data.articulated_bias[parent] += pa;
        data.aba_u[i] = u_vec;
        data.aba_d[i] = inv_d;
        data.aba_tau[i] = u;
    }
    let mut a0 = base_wrench.to_vector() - data.articulated_bias[0];
    crate::dynamics::solve_spd(&data.articulated[0], &mut a0)?;
    data.aba_acc[0] = a0;
    for i in 1..nb {
        let body = &model.bodies[i];
        let a = data.aba_acc[body.parent] + data.aba_c[i];
        let qdd = (data.aba_tau[i] - data.aba_u[i].dot(&a)) * data.aba_d[i];
        qddot[body.coordinate] = qdd;
        data.aba_acc[i] = a + data.axis[i].to_vector() * qdd;
    }
    Ok(Motion::new(
        Vec3::new(a0[0], a0[1], a0[2]),
        Vec3::new(a0[3], a0[4], a0[5]),
    ))
}

/// Mutable references to two different entries (`a != b`).
fn pair<T>(x: &mut [T], a: usize, b: usize) -> (&mut T, &mut T) {
    debug_assert_ne!(a, b);
    if a < b {
        let (lo, hi) = x.split_at_mut(b);
        (&mut lo[a], &mut hi[0])
    } else {
        let (lo, hi) = x.split_at_mut(a);
        (&mut hi[0], &mut lo[b])
    }
}

/// `a x` for a symmetric `a` of which only the lower triangle is read.
#[inline]
fn symmetric_mul(a: &Matrix6<f64>, x: &Vector6<f64>) -> Vector6<f64> {
    let mut y = Vector6::zeros();
    for c in 0..6 {
        y[c] += a[(c, c)] * x[c];
        for r in c + 1..6 {
            let v = a[(r, c)];
            y[r] += v * x[c];
            y[c] += v * x[r];
        }
    }
    y
}

/// The lower triangle of the 6 × 6 matrix of a spatial inertia (angular first) into `m`:
/// `I_o` top left, `[h]×ᵀ` bottom left, `m·1` bottom right.
#[inline]
fn write_matrix(i: &SpatialInertia, m: &mut Matrix6<f64>) {
    let h = &i.first_moment;
    for c in 0..3 {
        for r in c..3 {
            m[(r, c)] = i.rotational[(r, c)];
            m[(r + 3, c + 3)] = if r == c { i.mass } else { 0.0 };
        }
    }
    // [h]×ᵀ = -[h]×.
    let hxt = [[0.0, h.z, -h.y], [-h.z, 0.0, h.x], [h.y, -h.x, 0.0]];
    for (r, row) in hxt.iter().enumerate() {
        for (c, &v) in row.iter().enumerate() {
            m[(r + 3, c)] = v;
        }
    }
}
