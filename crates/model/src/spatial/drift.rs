//! A free-floating robot that drifts: the system's angular momentum `h0` (world axes, about its
//! centre of mass) is not zero, its linear momentum is (docs/SPEC.md §7.3). The base twist then
//! follows from the joints *and* the base attitude, since the momentum in base axes is `Rᵀ h0`:
//!
//! ```text
//! H_b v_b + H_bm qdot = (0, Rᵀ h0)        (base coordinates; linear part first in `u`)
//! ```
//!
//! so the joint dynamics depend on `R` and the attitude is a state of the plant
//! ([`drifting_forward_dynamics`] gives its rate with the joints' accelerations). A frame's twist
//! is `J* qdot + J_b H_b⁻¹ h_b` ([`drift_frame_twist`] is the second term).

use super::aba::aba;
use super::algebra::{Force, Mat3, Motion, Vec3};
use super::kinematics::kinematics;
use super::model::SpatialModel;
use super::momentum::relative_momentum;
use super::quaternion::{Quat, quaternion_to_rotation};
use crate::error::ModelError;

/// The base twist (base coordinates, `(w0, Rᵀ v0)`) of the free-floating robot with joint rates
/// `qdot` whose momentum is `h0` (kg·m²/s, world axes, about the system centre of mass; linear
/// momentum zero) for the base rotation `rotation` (base to world), after
/// [`kinematics`](super::kinematics) at the joints: the momentum of the motion relative to the
/// base, `h = Σ_i I_i V_i^rel`, plus the base's own, `I^c_0 V_0`, is `(Rᵀ h0, 0)` (with no linear
/// momentum the angular momentum about the base origin is the one about the centre of mass).
/// Leaves `V_i^rel` in the workspace's body twists. Fails when the system inertia is not positive
/// definite.
pub fn drifting_base_twist(
    model: &SpatialModel, data: &mut super::data::SpatialData, rotation: &Mat3, h0: &Vec3,
    qdot: &[f64],
) -> Result<Motion, ModelError> {
    let (total, h) = relative_momentum(model, data, qdot);
    let own = Force::new(rotation.transpose() * h0, Vec3::zeros());
    total
        .solve(&(own - h))
        .ok_or(ModelError::NotPositiveDefinite)
}

/// Forward dynamics of the drifting free-floating robot (no force or torque on the base): the
/// joint accelerations `qddot` under the efforts `tau` at the joint state `(q, qdot)` and base
/// attitude `orientation` (world from base; the rotation of `Q / |Q|`, as in an RK4 stage of
/// docs/SPEC.md §7.5), with momentum `h0` (world axes). Returns the base twist (base coordinates,
/// `(w0, Rᵀ v0)`), whose angular part moves the attitude: `Q̇ = ½ Q ⊗ (0, w0)`. With `h0 = 0` this
/// is [`free_floating_forward_dynamics`](super::free_floating_forward_dynamics) at any attitude.
/// The articulated-body algorithm with the base free and this twist is the full system of §7.2.
#[allow(clippy::too_many_arguments)]
pub fn drifting_forward_dynamics(
    model: &SpatialModel, data: &mut super::data::SpatialData, orientation: &Quat, h0: &Vec3,
    q: &[f64], qdot: &[f64], tau: &[f64], qddot: &mut [f64],
) -> Result<Motion, ModelError> {
    kinematics(model, data, q);
    let rotation = quaternion_to_rotation(orientation);
    let twist = drifting_base_twist(model, data, &rotation, h0, qdot)?;
    aba(model, data, &twist, qdot, tau, &Force::ZERO, qddot)?;
    Ok(twist)
}

/// The drift term of a frame's twist, `J_b H_b⁻¹ h_b` (world axes: the linear velocity of the
/// frame's origin, then the angular velocity): the twist the frame has when the joints are at
/// rest and the system's momentum is `h0` (world axes), for the base rotation `rotation`, after
/// [`kinematics`](super::kinematics) at the joints. Fails when the system inertia is not
/// positive definite.
pub fn drift_frame_twist(
    model: &SpatialModel, data: &super::data::SpatialData, rotation: &Mat3, h0: &Vec3, frame: usize,
) -> Result<(Vec3, Vec3), ModelError> {
    let mut total = data.inertia[0];
    for i in 1..model.n_bodies {
        total += data.inertia[i];
    }
    let base = total
        .solve(&Force::new(rotation.transpose() * h0, Vec3::zeros()))
        .ok_or(ModelError::NotPositiveDefinite)?;
    let f = model.frames()[frame];
    let p = data.pose[f.body].act_point(&f.placement.translation);
    let linear = base.linear + base.angular.cross(&p);
    Ok((rotation * linear, rotation * base.angular))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::data::SpatialData;
    use crate::spatial::fixtures::tree;
    use crate::spatial::floating::{Efforts, FloatingState, forward_dynamics_full};
    use crate::spatial::momentum::system_momentum;
    use crate::spatial::quaternion::{normalize_quaternion, quaternion_to_rotation};
    use nalgebra::SVector;

    /// The drifting base twist puts the full system at the momentum `(0, h0)`, and the
    /// articulated-body algorithm with it gives the full system's joint accelerations (§7.2).
    #[test]
    fn the_drifting_base_twist_carries_h0_and_gives_the_full_systems_accelerations() {
        let mut model = tree();
        let frame = model
            .add_frame(
                2,
                crate::spatial::algebra::Pose::from_xyz_rpy([0.1, 0.2, 0.3], [0.3, -0.1, 0.2]),
            )
            .unwrap();
        let mut data = SpatialData::new();
        let orientation = normalize_quaternion(&[0.9, 0.2, -0.3, 0.25]);
        let rotation = quaternion_to_rotation(&orientation);
        let h0 = Vec3::new(3.0, -1.5, 2.0);
        let q = SVector::<f64, 3>::new(0.4, 0.1, -0.7);
        let qdot = SVector::<f64, 3>::new(-0.3, 0.2, 0.9);
        let tau = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        let mut qddot = SVector::<f64, 3>::zeros();
        let twist = drifting_forward_dynamics(
            &model,
            &mut data,
            &orientation,
            &h0,
            q.as_slice(),
            qdot.as_slice(),
            tau.as_slice(),
            qddot.as_mut_slice(),
        )
        .unwrap();
        let state = FloatingState {
            position: Vec3::new(0.5, -0.2, 0.1),
            orientation,
            q,
            linear_velocity: rotation * twist.linear,
            angular_velocity: twist.angular,
            qdot,
        };
        let m = system_momentum(&model, &mut data, &state);
        assert!(m.linear.norm() < 1e-12, "{:?}", m.linear);
        assert!((m.angular_about_com - h0).norm() < 1e-12 * h0.norm());
        let rate = forward_dynamics_full(&model, &mut data, &state, &Efforts::joints(tau)).unwrap();
        assert!((rate.qdot - qddot).norm() < 1e-12 * (1.0 + qddot.norm()));
        // At zero momentum it is the zero-momentum dynamics, whatever the attitude.
        let mut at_zero = SVector::<f64, 3>::zeros();
        drifting_forward_dynamics(
            &model,
            &mut data,
            &orientation,
            &Vec3::zeros(),
            q.as_slice(),
            qdot.as_slice(),
            tau.as_slice(),
            at_zero.as_mut_slice(),
        )
        .unwrap();
        let mut zero = SVector::<f64, 3>::zeros();
        crate::spatial::free_floating::free_floating_forward_dynamics(
            &model,
            &mut data,
            q.as_slice(),
            qdot.as_slice(),
            tau.as_slice(),
            zero.as_mut_slice(),
        )
        .unwrap();
        assert!((at_zero - zero).norm() < 1e-13 * (1.0 + zero.norm()));
        // The drift term is the frame's twist with the joints at rest: the base twist at
        // `qdot = 0` carried to the frame.
        kinematics(&model, &mut data, q.as_slice());
        let (v, w) = drift_frame_twist(&model, &data, &rotation, &h0, frame).unwrap();
        let still = drifting_base_twist(&model, &mut data, &rotation, &h0, &[0.0; 3]).unwrap();
        let f = model.frames()[frame];
        let p = data.pose[f.body].act_point(&f.placement.translation);
        assert!((w - rotation * still.angular).norm() < 1e-14);
        assert!((v - rotation * (still.linear + still.angular.cross(&p))).norm() < 1e-14);
    }
}
