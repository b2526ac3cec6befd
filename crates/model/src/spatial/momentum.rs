//! Momentum, kinetic energy, centre of mass and frame poses of the floating system, and the base
//! motion that a momentum constraint implies: the zero-momentum base twist of a free-floating
//! robot and the base's linear velocity at zero linear momentum.

use super::MAX_DOF;
use super::algebra::{Force, Mat3, Motion, Pose, SpatialInertia, Vec3};
use super::crba::crba;
use super::data::SpatialData;
use super::floating::{FloatingState, check_size};
use super::kinematics::kinematics;
use super::model::SpatialModel;
use super::reduction::{base_twist_of, eliminated_velocity};
use crate::error::ModelError;

/// The system's momentum, energy and centre of mass at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SystemMomentum {
    /// Linear momentum, world frame (kg·m/s).
    pub linear: Vec3,
    /// Angular momentum about the system centre of mass, world frame (kg·m²/s).
    pub angular_about_com: Vec3,
    /// Angular momentum about the world origin, world frame (kg·m²/s).
    pub angular_about_origin: Vec3,
    /// System centre of mass, world frame (m).
    pub com: Vec3,
    /// Kinetic energy `½ νᵀ H ν` (J).
    pub kinetic_energy: f64,
}

/// Momentum, kinetic energy and centre of mass of the full system at `state`.
pub fn system_momentum<const N: usize>(
    model: &SpatialModel, data: &mut SpatialData, state: &FloatingState<N>,
) -> SystemMomentum {
    check_size::<N>(model);
    kinematics(model, data, state.q.as_slice());
    crba(model, data);
    momentum_at(
        model,
        data,
        &state.base_pose(),
        &state.base_twist_local(),
        state.qdot.as_slice(),
    )
}

/// Momentum, kinetic energy and centre of mass of the full system with the base at `base` (world)
/// moving with twist `twist` (base coordinates, `(w0, Rᵀ v0)`) and joint rates `qdot`, after
/// [`kinematics`](super::kinematics) and [`crba`](super::crba) at the joint positions.
pub fn momentum_at(
    model: &SpatialModel, data: &SpatialData, base: &Pose, twist: &Motion, qdot: &[f64],
) -> SystemMomentum {
    let n = model.dof();
    let mut u = [0.0; MAX_DOF];
    u[..3].copy_from_slice(twist.linear.as_slice());
    u[3..6].copy_from_slice(twist.angular.as_slice());
    u[6..n].copy_from_slice(&qdot[..model.joint_count()]);
    let mut h = [0.0; 6];
    let mut energy = 0.0;
    for i in 0..n {
        let hu: f64 = (0..n).map(|j| data.mass[i][j] * u[j]).sum();
        energy += 0.5 * u[i] * hu;
        if i < 6 {
            h[i] = hu;
        }
    }
    // Base-coordinate momentum about the base origin: linear h[0..3], angular h[3..6].
    let momentum = Force::new(Vec3::new(h[3], h[4], h[5]), Vec3::new(h[0], h[1], h[2]));
    let c_local = data.composite[0].com();
    let r = base.rotation;
    let linear = r * momentum.linear;
    let about_com_local = momentum.angular - c_local.cross(&momentum.linear);
    let com = base.translation + r * c_local;
    SystemMomentum {
        linear,
        angular_about_com: r * about_com_local,
        angular_about_origin: r * momentum.angular + base.translation.cross(&linear),
        com,
        kinetic_energy: energy,
    }
}

/// The pose in the world of frame `frame` of the model (after nothing; runs the kinematics).
pub fn frame_pose<const N: usize>(
    model: &SpatialModel, data: &mut SpatialData, state: &FloatingState<N>, frame: usize,
) -> Pose {
    check_size::<N>(model);
    kinematics(model, data, state.q.as_slice());
    frame_pose_at(model, data, &state.base_pose(), frame)
}

/// The pose in the world of frame `frame` with the base at `base` (world), after [`kinematics`](super::kinematics)
/// at the joint positions.
pub fn frame_pose_at(model: &SpatialModel, data: &SpatialData, base: &Pose, frame: usize) -> Pose {
    let f = model.frames()[frame];
    base.compose(&data.pose[f.body].compose(&f.placement))
}

/// The zero-momentum base twist of the free-floating robot, in base coordinates
/// (`(w0, Rᵀ v0)`), for joint rates `qdot` (after [`kinematics`](super::kinematics), [`crba`](super::crba), [`factorize`](super::factorize)).
pub fn zero_momentum_base_twist(model: &SpatialModel, data: &SpatialData, qdot: &[f64]) -> Motion {
    let mut u = [0.0; MAX_DOF];
    u[6..model.dof()].copy_from_slice(&qdot[..model.joint_count()]);
    eliminated_velocity(model, data, 6, &mut u);
    base_twist_of(&u)
}

/// The zero-momentum base twist of the free-floating robot at joint positions `q` and rates
/// `qdot` (base coordinates, `(w0, Rᵀ v0)`): [`kinematics`](super::kinematics) and one pass that
/// cancels the momentum of the motion relative to the base with the composite inertia of the
/// whole system, `I^c_0 V_0 = -Σ_i I_i V_i^rel` (no CRBA or factorisation; it equals
/// [`zero_momentum_base_twist`] to round-off, tested). Fails when the system inertia is not
/// positive definite.
pub fn zero_momentum_twist(
    model: &SpatialModel, data: &mut SpatialData, q: &[f64], qdot: &[f64],
) -> Result<Motion, ModelError> {
    kinematics(model, data, q);
    zero_momentum_twist_direct(model, data, qdot)
}

/// The velocity of the base origin (m/s, base frame) that makes the linear momentum zero for
/// the base angular velocity `omega` (rad/s, base frame) and joint rates `qdot`:
/// `H_ll v_b = -(H_la ω + H_lq qdot)` with the linear blocks of `H_u`, solved by LU (after
/// [`kinematics`](super::kinematics) and [`crba`](super::crba)). Fails when the mass block is singular.
pub fn zero_linear_momentum_velocity(
    model: &SpatialModel, data: &SpatialData, omega: &Vec3, qdot: &[f64],
) -> Result<Vec3, ModelError> {
    let h = &data.mass;
    let dof = model.dof();
    let mut u = [0.0; MAX_DOF];
    u[3..6].copy_from_slice(omega.as_slice());
    u[6..dof].copy_from_slice(&qdot[..model.joint_count()]);
    let h_ll = Mat3::from_fn(|r, c| h[r][c]);
    let rhs = Vec3::from_fn(|r, _| -(3..dof).map(|j| h[r][j] * u[j]).sum::<f64>());
    h_ll.lu().solve(&rhs).ok_or(ModelError::NotPositiveDefinite)
}

/// The zero-momentum base twist without the CRBA (after [`kinematics`](super::kinematics) only): the momentum of
/// the motion relative to the base must be cancelled by the base, `I^c_0 V_0 = -h`
/// ([`relative_momentum`] gives `h` and `I^c_0`). Leaves `V_i^rel` in the workspace's body
/// twists.
pub(crate) fn zero_momentum_twist_direct(
    model: &SpatialModel, data: &mut SpatialData, qdot: &[f64],
) -> Result<Motion, ModelError> {
    let (total, h) = relative_momentum(model, data, qdot);
    total.solve(&(-h)).ok_or(ModelError::NotPositiveDefinite)
}

/// One pass over the bodies (after [`kinematics`](super::kinematics)) for the base motion a
/// momentum implies (docs/SPEC.md §7.3): the twists relative to the base,
/// `V_i^rel = Σ_{k ≼ i} S_k q̇_k`, left in the workspace's body twists (the base's zero), the
/// momentum of that relative motion, `h = Σ_i I_i V_i^rel`, and the system inertia about the
/// base origin, `I^c_0 = Σ_i I_i` (base coordinates). The zero-momentum base twist
/// ([`zero_momentum_twist_direct`]) and the drifting one
/// ([`drifting_base_twist`](super::drift::drifting_base_twist)) both solve `I^c_0 V_0 = m - h`
/// with it, for the base-coordinate momentum `m` the system has.
pub(crate) fn relative_momentum(
    model: &SpatialModel, data: &mut SpatialData, qdot: &[f64],
) -> (SpatialInertia, Force) {
    let SpatialData {
        axis,
        inertia,
        velocity,
        ..
    } = data;
    relative_twists(model, axis, inertia, qdot, velocity)
}

/// [`relative_momentum`] with the twists written into `velocity` (indexed by body), for a caller
/// that reads the workspace without writing it.
pub(crate) fn relative_twists(
    model: &SpatialModel, axis: &[Motion], inertia: &[SpatialInertia], qdot: &[f64],
    velocity: &mut [Motion],
) -> (SpatialInertia, Force) {
    let mut total = inertia[0];
    let mut h = Force::ZERO;
    velocity[0] = Motion::ZERO;
    for i in 1..model.n_bodies {
        let body = &model.bodies[i];
        let v = velocity[body.parent] + axis[i] * qdot[body.coordinate];
        velocity[i] = v;
        h += inertia[i].mul_motion(&v);
        total += inertia[i];
    }
    (total, h)
}
