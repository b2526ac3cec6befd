//! # Spatial free-floating robots (docs/SPEC.md §7)
//!
//! Exact rigid-body dynamics of a tree of bodies on a free-floating base (a satellite), in 3D,
//! with no gravity and no external force, in Featherstone's notation and Pinocchio's model/data
//! split: spatial algebra ([`algebra`]), the constant model ([`SpatialModel`], built by hand or by
//! `spacearm-urdf` from a URDF file), the workspace ([`SpatialData`]) and one file per algorithm:
//!
//! - `kinematics.rs`: [`kinematics`]; `crba.rs`: [`crba`] (composite-rigid-body inertia matrix)
//!   and its first pass [`composite_inertias`]; `rnea.rs`: [`rnea`] (Newton–Euler bias and inverse dynamics); `aba.rs`: [`aba`]
//!   (articulated-body forward dynamics, O(n)); `factorization.rs`: [`factorize`] (`LLᵀ`);
//!   `derivative.rs`: [`mass_matrix_derivative`];
//! - `floating.rs`: the full floating system in the docs/SPEC.md's coordinates
//!   `ν = (v0 world, w0 base, qdot)`: [`full_mass_matrix`], [`full_bias`],
//!   [`forward_dynamics_full`] (with a base wrench), [`rk4_step`] (with the documented quaternion
//!   rule); `quaternion.rs`: the base attitude ([`attitude_step`] integrates it alone for a known
//!   angular velocity);
//! - `momentum.rs`: [`system_momentum`], [`frame_pose`] (and their forms on a filled workspace,
//!   [`momentum_at`], [`frame_pose_at`]), the zero-momentum base twist
//!   ([`zero_momentum_twist`]) and the base velocity at zero linear momentum
//!   ([`zero_linear_momentum_velocity`]);
//! - the reduced models for controllers (`reduction.rs`, `free_floating.rs`, `attitude.rs`):
//!   [`FreeFloating`] (zero momentum, `D = H*`) and [`AttitudeControlled`] (base torque, zero
//!   linear momentum, rotation-vector chart), both [`Dynamics`](crate::Dynamics) with the
//!   Christoffel-form `H`; [`free_floating_forward_dynamics`], [`attitude_forward_dynamics`], the
//!   generalized Jacobian ([`FreeFloating::generalized_jacobian`]);
//! - `task.rs`: end-effector tasks: the task error ([`task_error`]), the damped-least-squares
//!   inverse ([`damped_inverse`]), the resolved-rate command ([`task_command`]) and the
//!   minimum-jerk reference ([`MinimumJerk`]); `frame_acceleration.rs`: a frame's acceleration
//!   at zero joint acceleration, `J̇* q̇` ([`frame_bias_acceleration`]).
//!
//! **Workspaces.** The algorithms are functions of `(&SpatialModel, &mut SpatialData, ...)`: the
//! model is constant and shared, the data is what they write. A workspace is built (zeroed) once,
//! by its owner, and reused by every later evaluation; no algorithm builds or zeroes one. The
//! reduced models are `Dynamics` values that pair a model with a [`ReducedData`] (a
//! `SpatialData` plus the reduction's matrices), owned ([`FreeFloating::new`]) or borrowed from
//! a caller that keeps one ([`FreeFloating::with_workspace`]). [`Dynamics`](crate::Dynamics)'s
//! methods take `&mut self` for this: a model value evaluates on its own workspace, so the plant,
//! each controller's nominal model and an observer each hold one and reuse it over every stage
//! and sample. No result depends on what an earlier evaluation left in a workspace (each
//! algorithm writes every entry it reads first; tested by evaluating on a used and on a fresh
//! workspace).
//!
//! Conventions: the base pose is its frame origin (m, world) and a world-from-base unit quaternion
//! `(w, x, y, z)`; the base twist keeps `v0`, the velocity of the base origin, in the **world**
//! frame and `w0` in the **base** frame (MuJoCo's free joint); the attitude chart of the
//! attitude-controlled mode is the rotation vector relative to a reference attitude
//! ([`chart`]); the quaternion is integrated as `Q̇ = ½ Q ⊗ (0, w0)` in every RK4 stage and
//! renormalised after each step ([`rk4_step`]).
//!
//! Fixed sizes: at most [`MAX_JOINTS`] = 16 joint coordinates, hence [`MAX_BODIES`] = 17 moving
//! bodies (the base and one per joint; links on fixed joints are merged into their parent), a
//! full system of at most [`MAX_DOF`] = 22 velocity coordinates, and [`MAX_FRAMES`] = 32 named
//! frames. `no_std`, no allocation.

mod aba;
pub mod algebra;
mod attitude;
pub mod chart;
mod crba;
mod data;
mod derivative;
mod drift;
mod factorization;
#[cfg(test)]
mod fixtures;
mod floating;
mod frame_acceleration;
mod free_floating;
mod kinematics;
mod model;
mod momentum;
mod quaternion;
mod reduction;
#[cfg(test)]
mod reuse;
mod rnea;
mod task;

/// Most joint coordinates a model may have (revolute or prismatic joints).
pub const MAX_JOINTS: usize = 16;
/// Most moving bodies, the base included: one per joint plus the base.
pub const MAX_BODIES: usize = MAX_JOINTS + 1;
/// Most velocity coordinates of the full floating system (6 for the base, plus the joints).
pub const MAX_DOF: usize = 6 + MAX_JOINTS;
/// Most named frames (end effectors, merged links, sensors).
pub const MAX_FRAMES: usize = 32;

pub use aba::aba;
pub use algebra::{Force, InertiaFactor, Mat3, Motion, Pose, SpatialInertia, Vec3};
pub use attitude::{AttitudeControlled, attitude_forward_dynamics, chart_rate};
pub use crba::{composite_inertias, crba};
pub use data::{DofMatrix, SpatialData};
pub use derivative::mass_matrix_derivative;
pub use drift::{drift_frame_twist, drifting_base_twist, drifting_forward_dynamics};
pub use factorization::factorize;
pub use floating::{
    Efforts, FloatingRate, FloatingState, advance, forward_dynamics_full, full_bias,
    full_mass_matrix, rk4_step,
};
pub use frame_acceleration::frame_bias_acceleration;
pub use free_floating::{FreeFloating, free_floating_forward_dynamics};
pub use kinematics::kinematics;
pub use model::{Body, Frame, Joint, JointKind, SpatialError, SpatialModel, rigid_inertia};
pub use momentum::{
    SystemMomentum, frame_pose, frame_pose_at, momentum_at, system_momentum,
    zero_linear_momentum_velocity, zero_momentum_base_twist, zero_momentum_twist,
};
pub use quaternion::{
    Quat, attitude_step, normalize_quaternion, quaternion_rate, quaternion_to_rotation,
    rotation_to_quaternion,
};
pub use reduction::ReducedData;
pub use rnea::rnea;
pub use task::{
    ClockedReference, DampedInverse, Damping, MinimumJerk, TargetMotion, TaskReference,
    damped_inverse, minimum_jerk_profile, smallest_singular_value_below, task_command, task_error,
};
