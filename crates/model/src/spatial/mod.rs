//! # Spatial free-floating robots (docs/SPEC.md §7)
//!
//! Exact rigid-body dynamics of a tree of bodies on a free-floating base (a satellite), in 3D,
//! with no gravity and no external force: spatial algebra ([`algebra`]), the constant model
//! ([`SpatialModel`], built by hand or by `spacearm-urdf` from a URDF file), the workspace
//! ([`SpatialData`]) and the algorithms (Featherstone's notation; Pinocchio's model/data split):
//!
//! - [`kinematics`], [`crba`] (composite-rigid-body inertia matrix), [`rnea`] (Newton–Euler bias
//!   and inverse dynamics), [`aba`] (articulated-body forward dynamics, O(n)),
//!   [`mass_matrix_derivative`];
//! - the full floating system in the docs/SPEC.md's coordinates `ν = (v0 world, w0 base, qdot)`:
//!   [`full_mass_matrix`], [`full_bias`], [`forward_dynamics_full`] (with a base wrench),
//!   [`rk4_step`] (with the documented quaternion rule), [`system_momentum`], [`frame_pose`];
//! - the reduced models for controllers: [`FreeFloating`] (zero momentum, `D = H*`) and
//!   [`AttitudeControlled`] (base torque, zero linear momentum, rotation-vector chart), both
//!   [`Dynamics`](crate::Dynamics) with the Christoffel-form `H`; [`free_floating_forward_dynamics`],
//!   [`attitude_forward_dynamics`], the generalized Jacobian
//!   ([`FreeFloating::generalized_jacobian`]).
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

pub mod algebra;
pub mod chart;
mod data;
mod floating;
mod model;
mod reduced;

/// Most joint coordinates a model may have (revolute or prismatic joints).
pub const MAX_JOINTS: usize = 16;
/// Most moving bodies, the base included: one per joint plus the base.
pub const MAX_BODIES: usize = MAX_JOINTS + 1;
/// Most velocity coordinates of the full floating system (6 for the base, plus the joints).
pub const MAX_DOF: usize = 6 + MAX_JOINTS;
/// Most named frames (end effectors, merged links, sensors).
pub const MAX_FRAMES: usize = 32;

pub use algebra::{Force, Mat3, Motion, Pose, SpatialInertia, Vec3};
pub use data::{
    DofMatrix, SpatialData, aba, crba, factorize, kinematics, mass_matrix_derivative, rnea,
};
pub use floating::{
    Efforts, FloatingRate, FloatingState, Quat, SystemMomentum, advance, forward_dynamics_full,
    frame_pose, full_bias, full_mass_matrix, normalize_quaternion, quaternion_rate,
    quaternion_to_rotation, rk4_step, rotation_to_quaternion, system_momentum,
};
pub use model::{Body, Frame, Joint, JointKind, SpatialError, SpatialModel, rigid_inertia};
pub use reduced::{
    AttitudeControlled, FreeFloating, attitude_forward_dynamics, chart_rate,
    free_floating_forward_dynamics, zero_momentum_base_twist,
};
