//! The acceleration of a frame of the free-floating robot when its joints do not accelerate
//! (docs/SPEC.md §7.9): the term `J̇* q̇` of the frame's acceleration `J* q̈ + J̇* q̇` (plus, for a
//! drifting base, the rate of the drift term `J_b H_b⁻¹ h_b`), without forming `J̇*`.
//!
//! With `q̈ = 0` the bodies move rigidly with the base's acceleration `a_b` on top of the
//! velocity-product accelerations `V_i × S_i q̇_i`. No force acts on the system, so the wrench
//! the bodies' motion needs, summed over the tree at the base origin, is zero:
//! `Σ_i (I_i (a_i⁰ + a_b) + V_i ×* I_i V_i) = 0`, i.e. `I^c_0 a_b = -Σ_i (I_i a_i⁰ + V_i ×* I_i V_i)`
//! (the base's row of Newton–Euler at `q̈ = 0`, solved for `a_b`). The frame's spatial
//! acceleration is then `a_f = a_f⁰ + a_b`, and its origin `p` (base coordinates) has the
//! classical acceleration `a_f.linear + a_f.angular × p + ω_f × (v_f + ω_f × p)`. All spatial
//! quantities are in base coordinates at the instant (docs/SPEC.md §7.3), where `Ṡ_i = V_i × S_i`
//! holds as in inertial ones; the inertial rates of the world-axes twist are those rotated by `R`.

use super::MAX_BODIES;
use super::algebra::{Force, Mat3, Motion, Vec3};
use super::data::SpatialData;
use super::model::SpatialModel;
use super::momentum::relative_twists;
use crate::error::ModelError;

/// The acceleration of frame `frame` (world axes: the classical acceleration of its origin, m/s²,
/// then its angular acceleration, rad/s²) when the joints move at `qdot` and do not accelerate,
/// the system's angular momentum being `h0` (kg·m²/s, world axes, about its centre of mass;
/// linear momentum zero; `h0 = 0` at zero momentum) and the base rotation `rotation` (base to
/// world). This is `J̇* q̇` at zero momentum, and `J̇* q̇ + d/dt(J_b H_b⁻¹ h_b)` for a drifting
/// base (module docs). The base twist is the momentum's
/// ([`drifting_base_twist`](super::drifting_base_twist)). After
/// [`kinematics`](super::kinematics) and [`composite_inertias`](super::composite_inertias) (or
/// [`crba`](super::crba), or [`FreeFloating::task_jacobians`](super::FreeFloating::task_jacobians))
/// at the joints; reads only the workspace's poses, axes, inertias and composite inertias. Fails
/// when the system inertia is not positive definite.
pub fn frame_bias_acceleration(
    model: &SpatialModel, data: &SpatialData, qdot: &[f64], rotation: &Mat3, h0: &Vec3,
    frame: usize,
) -> Result<(Vec3, Vec3), ModelError> {
    let nb = model.n_bodies;
    let system = data.composite[0]
        .factor()
        .ok_or(ModelError::NotPositiveDefinite)?;
    // The twists relative to the base and their momentum, then the base twist the system's
    // momentum leaves: I^c_0 V_0 = (Rᵀ h0, 0) - Σ_i I_i V_i^rel (docs/SPEC.md §7.3).
    let mut velocity = [Motion::ZERO; MAX_BODIES];
    let (_, relative) = relative_twists(model, &data.axis, &data.inertia, qdot, &mut velocity);
    let base = system.solve(&(Force::new(rotation.transpose() * h0, Vec3::zeros()) - relative));
    // The wrench of the motion with the base not accelerating, summed at the base origin.
    let mut acceleration = [Motion::ZERO; MAX_BODIES];
    velocity[0] = base;
    let i0 = &data.inertia[0];
    let mut wrench = base.cross_force(&i0.mul_motion(&base));
    for i in 1..nb {
        let body = &model.bodies[i];
        let s = data.axis[i];
        let qd = qdot[body.coordinate];
        let v = velocity[i] + base;
        let a = acceleration[body.parent] + v.cross(&s) * qd;
        let inertia = &data.inertia[i];
        wrench += inertia.mul_motion(&a) + v.cross_force(&inertia.mul_motion(&v));
        velocity[i] = v;
        acceleration[i] = a;
    }
    let base_acceleration = system.solve(&(Force::ZERO - wrench));
    let f = model.frames()[frame];
    let p = data.pose[f.body].act_point(&f.placement.translation);
    let (v, a) = (velocity[f.body], acceleration[f.body] + base_acceleration);
    let point_velocity = v.linear + v.angular.cross(&p);
    let linear = a.linear + a.angular.cross(&p) + v.angular.cross(&point_velocity);
    Ok((rotation * linear, rotation * a.angular))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::algebra::{Pose, rotation_rpy};
    use crate::spatial::chart::exp_so3;
    use crate::spatial::crba::composite_inertias;
    use crate::spatial::drift::{drift_frame_twist, drifting_base_twist};
    use crate::spatial::fixtures::tree;
    use crate::spatial::free_floating::FreeFloating;
    use crate::spatial::kinematics::kinematics;
    use nalgebra::SVector;

    /// The frame's world twist `J* qdot + J_b H_b⁻¹ h_b` at joints `q` and base rotation `r`.
    fn twist(
        model: &SpatialModel, q: &[f64; 3], qd: &[f64; 3], r: &Mat3, h0: &Vec3, frame: usize,
    ) -> SVector<f64, 6> {
        let q = SVector::<f64, 3>::from_column_slice(q);
        let qd = SVector::<f64, 3>::from_column_slice(qd);
        let j = FreeFloating::<3>::new(model)
            .unwrap()
            .generalized_jacobian(&q, r, frame)
            .unwrap();
        let mut data = SpatialData::new();
        kinematics(model, &mut data, q.as_slice());
        let (v, w) = drift_frame_twist(model, &data, r, h0, frame).unwrap();
        j * qd + SVector::<f64, 6>::new(v.x, v.y, v.z, w.x, w.y, w.z)
    }

    /// The bias acceleration is the time derivative of the frame's twist along the motion with
    /// the joints at constant rates and the base turning as the momentum makes it: a central
    /// difference of the twist (the base's rotation carried by `exp(±h [w_b]×)`, whose second-
    /// order terms cancel in the difference), at zero momentum and drifting.
    #[test]
    fn the_bias_acceleration_is_the_rate_of_the_frames_twist_at_constant_joint_rates() {
        let mut model = tree();
        let frame = model
            .add_frame(2, Pose::from_xyz_rpy([0.15, -0.1, 0.25], [0.2, 0.4, -0.3]))
            .unwrap();
        let q = [0.4, -1.1, 0.7];
        let qd = [0.6, -0.9, 1.3];
        let r = rotation_rpy([0.3, -0.5, 1.1]);
        for h0 in [Vec3::zeros(), Vec3::new(0.8, -1.5, 2.2)] {
            let mut data = SpatialData::new();
            kinematics(&model, &mut data, &q);
            let base = drifting_base_twist(&model, &mut data, &r, &h0, &qd).unwrap();
            composite_inertias(&model, &mut data);
            let (lin, ang) = frame_bias_acceleration(&model, &data, &qd, &r, &h0, frame).unwrap();
            let got = SVector::<f64, 6>::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
            let h = 1e-5;
            let at = |s: f64| {
                let qs = [q[0] + s * qd[0], q[1] + s * qd[1], q[2] + s * qd[2]];
                let rs = r * exp_so3(&(base.angular * s));
                twist(&model, &qs, &qd, &rs, &h0, frame)
            };
            let expected = (at(h) - at(-h)) / (2.0 * h);
            assert!(
                expected.norm() > 0.1,
                "a motion with a bias acceleration: {expected}"
            );
            assert!(
                (got - expected).norm() < 1e-8 * expected.norm(),
                "h0 = {h0}: {got} against the central difference {expected}"
            );
        }
    }
}
