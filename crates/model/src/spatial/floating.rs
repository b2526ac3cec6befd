//! The full floating-base system: state, inertia matrix and bias in the docs/SPEC.md's coordinates,
//! forward dynamics with an applied base wrench, and the RK4 step with its quaternion rule
//! (momentum, energy and frames of a state: [`super::momentum`]).
//!
//! **Frames (docs/SPEC.md §7).** The base pose is its frame's origin `p` (m, world) and the unit
//! quaternion `Q = (w, x, y, z)` (scalar first) that maps base coordinates to world ones. The
//! base twist is `v_b = (v0, w0)`: `v0` the velocity of the base frame origin **in the world
//! frame** (m/s), `w0` the angular velocity **in the base frame** (rad/s), as MuJoCo's free
//! joint keeps them. The full velocity is `ν = (v0, w0, qdot)` (6 + n), and the full equations
//! `H(q, R) ν̇ + c(q, R, ν) = Q` use exactly these coordinates, `ν̇` being the plain time
//! derivative of `ν`. The generalized force `Q = (f_b, n_b, tau)` is a force `f_b` on the base
//! origin (N, world frame), a torque `n_b` (N·m, base frame) and the joint efforts.
//!
//! **Relation to the base-frame coordinates `u = (Rᵀ v0, w0, qdot)` of the recursions.**
//! `u = P ν` with `P = diag(Rᵀ, 1, 1)`, `u̇ = P ν̇ + Ṗ ν`, `Ṗ ν = (-w0 × Rᵀ v0, 0, 0)`, hence
//! `H = Pᵀ H_u P` and `c = Pᵀ (c_u + H_u Ṗ ν)`; the last term is the RNEA with base acceleration
//! `Ṗ ν`.
//!
//! **Quaternion rule.** `Q̇ = ½ Q ⊗ (0, w0)`, integrated as four ordinary state components in
//! every RK4 stage (the stage quaternions are not normalised; the rotation a stage uses is that of
//! `Q/|Q|`); after each full step `Q ← Q/|Q|`. `Q` and `-Q` are the same attitude.

use nalgebra::SVector;

use super::MAX_JOINTS;
use super::aba::aba;
use super::algebra::{Force, Mat3, Motion, Pose, Vec3};
use super::crba::crba;
use super::data::{DofMatrix, SpatialData};
use super::kinematics::kinematics;
use super::model::SpatialModel;
use super::quaternion::{Quat, normalize_quaternion, quaternion_rate, quaternion_to_rotation};
use super::rnea::rnea;
use crate::error::ModelError;

/// The state of the full floating system with `N` joint coordinates (see the module docs for
/// frames).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatingState<const N: usize> {
    /// Base frame origin in the world frame (m).
    pub position: Vec3,
    /// World-from-base unit quaternion `(w, x, y, z)`.
    pub orientation: Quat,
    /// Joint coordinates (rad or m), in the model's coordinate order.
    pub q: SVector<f64, N>,
    /// Velocity of the base frame origin, world frame (m/s).
    pub linear_velocity: Vec3,
    /// Angular velocity of the base, base frame (rad/s).
    pub angular_velocity: Vec3,
    /// Joint rates (rad/s or m/s).
    pub qdot: SVector<f64, N>,
}

impl<const N: usize> FloatingState<N> {
    /// At rest at the world origin, base frame aligned with the world, joints at `q`.
    pub fn at_rest(q: SVector<f64, N>) -> Self {
        FloatingState {
            position: Vec3::zeros(),
            orientation: [1.0, 0.0, 0.0, 0.0],
            q,
            linear_velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            qdot: SVector::zeros(),
        }
    }

    /// The rotation of the base (base to world coordinates).
    pub fn rotation(&self) -> Mat3 {
        quaternion_to_rotation(&self.orientation)
    }

    /// The base pose in the world.
    pub fn base_pose(&self) -> Pose {
        Pose::new(self.rotation(), self.position)
    }

    /// The base twist in base coordinates, `(w0, Rᵀ v0)` as a [`Motion`].
    pub fn base_twist_local(&self) -> Motion {
        Motion::new(
            self.angular_velocity,
            self.rotation().transpose() * self.linear_velocity,
        )
    }
}

/// The time derivative of a [`FloatingState`], field by field in the same layout: `position`
/// is `ṗ = v0` (m/s, world), `orientation` is `Q̇ = ½ Q ⊗ (0, w0)`, `q` is `q̇`,
/// `linear_velocity` is `v̇0` (m/s², world), `angular_velocity` is `ẇ0` (rad/s², base frame) and
/// `qdot` is `q̈`. (Its orientation is a rate, not a unit quaternion: the state's pose methods
/// mean nothing on it.)
pub type FloatingRate<const N: usize> = FloatingState<N>;

/// The efforts on the full system, held over a step: a force on the base origin (N, world
/// frame), a torque on the base (N·m, base frame) and the joint efforts (N·m or N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Efforts<const N: usize> {
    /// Force on the base origin, world frame (N). Zero for a free-floating robot.
    pub base_force: Vec3,
    /// Torque on the base, base frame (N·m): zero when free floating, the attitude control
    /// torque (reaction wheels) in the attitude-controlled mode.
    pub base_torque: Vec3,
    /// Joint efforts.
    pub tau: SVector<f64, N>,
}

impl<const N: usize> Efforts<N> {
    /// Joint efforts only (free floating).
    pub fn joints(tau: SVector<f64, N>) -> Self {
        Efforts {
            base_force: Vec3::zeros(),
            base_torque: Vec3::zeros(),
            tau,
        }
    }
}

/// Panics unless the model has `N` joint coordinates (a programming error, not bad input).
pub(crate) fn check_size<const N: usize>(model: &SpatialModel) {
    assert!(
        N == model.joint_count() && N <= MAX_JOINTS,
        "state has {N} joint coordinates, the model {}",
        model.joint_count()
    );
}

fn check_finite<const N: usize>(s: &FloatingState<N>) -> Result<(), ModelError> {
    let all = s
        .position
        .iter()
        .chain(s.orientation.iter())
        .chain(s.q.iter())
        .chain(s.linear_velocity.iter())
        .chain(s.angular_velocity.iter())
        .chain(s.qdot.iter());
    for (index, &value) in all.enumerate() {
        if !value.is_finite() {
            return Err(ModelError::NonFiniteInput { index, value });
        }
    }
    Ok(())
}

/// The inertia matrix `H` of the full system in `ν = (v0, w0, qdot)` coordinates
/// ((6 + n)², SI units) into `out` (leading block). Leaves `data` holding the kinematics and CRBA
/// of `state`.
pub fn full_mass_matrix<const N: usize>(
    model: &SpatialModel, data: &mut SpatialData, state: &FloatingState<N>, out: &mut DofMatrix,
) {
    check_size::<N>(model);
    kinematics(model, data, state.q.as_slice());
    crba(model, data);
    let r = state.rotation();
    to_world_coordinates(model, &data.mass, &r, out);
}

/// `Pᵀ A P` for `P = diag(Rᵀ, 1, 1)`: rotates the first three rows and columns to the world.
fn to_world_coordinates(model: &SpatialModel, a: &DofMatrix, r: &Mat3, out: &mut DofMatrix) {
    let n = model.dof();
    for i in 0..n {
        out[i][..n].copy_from_slice(&a[i][..n]);
    }
    // Rows: out[0..3][j] = R a[0..3][j].
    for j in 0..n {
        let v = *r * Vec3::new(a[0][j], a[1][j], a[2][j]);
        out[0][j] = v.x;
        out[1][j] = v.y;
        out[2][j] = v.z;
    }
    // Columns: out[i][0..3] = R (row i's first three entries).
    for row in out.iter_mut().take(n) {
        let v = *r * Vec3::new(row[0], row[1], row[2]);
        row[0] = v.x;
        row[1] = v.y;
        row[2] = v.z;
    }
}

/// Runs kinematics, CRBA and the bias RNEA of `state` in `u` coordinates, with the base
/// acceleration that makes the bias refer to `ν̇` (see the module docs).
fn prepare<const N: usize>(model: &SpatialModel, data: &mut SpatialData, state: &FloatingState<N>) {
    kinematics(model, data, state.q.as_slice());
    crba(model, data);
    let twist = state.base_twist_local();
    let pdot_nu = Motion::new(Vec3::zeros(), -twist.angular.cross(&twist.linear));
    rnea(model, data, &twist, state.qdot.as_slice(), &pdot_nu, None);
}

/// The bias `c(q, R, ν)` of the full system in `ν` coordinates (Coriolis, centrifugal and
/// gyroscopic forces; no gravity) into `out[..6 + n]`.
pub fn full_bias<const N: usize>(
    model: &SpatialModel, data: &mut SpatialData, state: &FloatingState<N>, out: &mut [f64],
) {
    check_size::<N>(model);
    prepare(model, data, state);
    let n = model.dof();
    out[..n].copy_from_slice(&data.bias[..n]);
    let f = state.rotation() * Vec3::new(out[0], out[1], out[2]);
    out[..3].copy_from_slice(f.as_slice());
}

/// Forward dynamics of the full floating system: the rate of `state` under `efforts`
/// (`H ν̇ = Q - c`, solved in O(n) by the articulated-body algorithm, [`aba`](super::aba)). Fails on a
/// non-finite state or an inertia matrix that is not positive definite.
pub fn forward_dynamics_full<const N: usize>(
    model: &SpatialModel, data: &mut SpatialData, state: &FloatingState<N>, efforts: &Efforts<N>,
) -> Result<FloatingRate<N>, ModelError> {
    check_size::<N>(model);
    check_finite(state)?;
    kinematics(model, data, state.q.as_slice());
    let r = state.rotation();
    let twist = state.base_twist_local();
    // The base wrench in base coordinates: (n_b, Rᵀ f_b).
    let wrench = Force::new(efforts.base_torque, r.transpose() * efforts.base_force);
    let mut qdd = SVector::<f64, N>::zeros();
    let a0 = aba(
        model,
        data,
        &twist,
        state.qdot.as_slice(),
        efforts.tau.as_slice(),
        &wrench,
        qdd.as_mut_slice(),
    )?;
    // a0 is d/dt of the base-frame twist: v̇0 = R (v̇_b + w0 × v_b).
    Ok(FloatingRate {
        position: state.linear_velocity,
        orientation: quaternion_rate(&state.orientation, &state.angular_velocity),
        q: state.qdot,
        linear_velocity: r * (a0.linear + twist.angular.cross(&twist.linear)),
        angular_velocity: a0.angular,
        qdot: qdd,
    })
}

/// `state + h · rate`, component-wise (no normalisation: the quaternion rule of the module docs).
pub fn advance<const N: usize>(
    state: &FloatingState<N>, rate: &FloatingRate<N>, h: f64,
) -> FloatingState<N> {
    let mut q = state.orientation;
    for (qi, ri) in q.iter_mut().zip(rate.orientation.iter()) {
        *qi += h * ri;
    }
    FloatingState {
        position: state.position + rate.position * h,
        orientation: q,
        q: state.q + rate.q * h,
        linear_velocity: state.linear_velocity + rate.linear_velocity * h,
        angular_velocity: state.angular_velocity + rate.angular_velocity * h,
        qdot: state.qdot + rate.qdot * h,
    }
}

/// One classical RK4 step of length `dt` (s) of the full system with `efforts` held constant,
/// using the quaternion rule of the module docs (quaternion renormalised at the end).
pub fn rk4_step<const N: usize>(
    model: &SpatialModel, data: &mut SpatialData, state: &FloatingState<N>, efforts: &Efforts<N>,
    dt: f64,
) -> Result<FloatingState<N>, ModelError> {
    let k1 = forward_dynamics_full(model, data, state, efforts)?;
    let k2 = forward_dynamics_full(model, data, &advance(state, &k1, 0.5 * dt), efforts)?;
    let k3 = forward_dynamics_full(model, data, &advance(state, &k2, 0.5 * dt), efforts)?;
    let k4 = forward_dynamics_full(model, data, &advance(state, &k3, dt), efforts)?;
    let mut out = *state;
    let w = dt / 6.0;
    out.position += (k1.position + (k2.position + k3.position) * 2.0 + k4.position) * w;
    for i in 0..4 {
        out.orientation[i] += w
            * (k1.orientation[i]
                + 2.0 * (k2.orientation[i] + k3.orientation[i])
                + k4.orientation[i]);
    }
    out.orientation = normalize_quaternion(&out.orientation);
    out.q += (k1.q + (k2.q + k3.q) * 2.0 + k4.q) * w;
    out.linear_velocity +=
        (k1.linear_velocity + (k2.linear_velocity + k3.linear_velocity) * 2.0 + k4.linear_velocity)
            * w;
    out.angular_velocity += (k1.angular_velocity
        + (k2.angular_velocity + k3.angular_velocity) * 2.0
        + k4.angular_velocity)
        * w;
    out.qdot += (k1.qdot + (k2.qdot + k3.qdot) * 2.0 + k4.qdot) * w;
    Ok(out)
}
