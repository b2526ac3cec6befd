//! The workspace of the algorithms ("data" in Pinocchio's model/data split): what
//! [`kinematics`](super::kinematics), [`crba`](super::crba), [`rnea`](super::rnea),
//! [`factorize`](super::factorize), [`aba`](super::aba) and
//! [`mass_matrix_derivative`](super::mass_matrix_derivative) write and read, and the layout of
//! the velocity coordinates they share.
//!
//! Everything here is expressed in the **base frame** (body 0) at the current instant. Because no
//! external field acts, the base pose never enters the dynamics, and with all quantities in one
//! frame the composite inertias are plain sums. (At one instant, base coordinates are a fixed
//! coordinate change of inertial ones, so spatial identities such as `Ṡ_i = V_i × S_i` hold
//! unchanged.)
//!
//! Velocity coordinates of the recursions (`u`): `[v_b (3), ω_b (3), qdot (n)]` with `v_b` the
//! velocity of the base origin and `ω_b` the angular velocity, both in base coordinates
//! (Pinocchio's free-flyer convention). The public full-system functions convert to the docs/SPEC.md's
//! `[v0 (world), w0 (base), qdot]` (see [`super::floating`]).
//!
//! A workspace is built once (zeroed, about 31 KB) and reused by every later call: each algorithm
//! writes every entry it or a later algorithm reads before reading it, so no result depends on
//! what an earlier call left behind.

use nalgebra::{ArrayStorage, Matrix6, Vector6};

use super::algebra::{Force, Mat3, Motion, Pose, SpatialInertia, Vec3};
use super::{MAX_BODIES, MAX_DOF};

/// A square matrix of the largest system, used up to the model's size (`6 + n`).
pub type DofMatrix = [[f64; MAX_DOF]; MAX_DOF];

/// The workspace of every spatial algorithm: fixed size, reused between calls, never allocating.
/// A `SpatialData` can serve any [`SpatialModel`](super::SpatialModel); its contents are only meaningful after the
/// functions that fill them (documented at each use).
#[derive(Clone, Debug)]
pub struct SpatialData {
    /// Pose of each body in the base frame.
    pub(crate) pose: [Pose; MAX_BODIES],
    /// Each joint's motion subspace `S_i` in base coordinates (entry 0 unused).
    pub(crate) axis: [Motion; MAX_BODIES],
    /// Each body's spatial inertia in base coordinates.
    pub(crate) inertia: [SpatialInertia; MAX_BODIES],
    /// Composite inertia of the subtree rooted at each body, base coordinates.
    pub(crate) composite: [SpatialInertia; MAX_BODIES],
    /// `F_i = I^c_i S_i`, base coordinates.
    pub(crate) column: [Force; MAX_BODIES],
    /// Each velocity coordinate's body (0 for the base's six) and axis (base coordinates), from
    /// [`crba`](super::crba).
    pub(crate) dof_body: [usize; MAX_DOF],
    pub(crate) dof_axis: [Motion; MAX_DOF],
    /// Body twists (base coordinates) from the last [`rnea`](super::rnea).
    pub(crate) velocity: [Motion; MAX_BODIES],
    /// Body accelerations, then wrenches (base coordinates), from the last [`rnea`](super::rnea).
    pub(crate) acceleration: [Motion; MAX_BODIES],
    pub(crate) force: [Force; MAX_BODIES],
    /// The inertia matrix `H_u` (velocity coordinates `u`), from [`crba`](super::crba).
    pub(crate) mass: DofMatrix,
    /// The bias or inverse-dynamics forces in `u` coordinates, from [`rnea`](super::rnea).
    pub(crate) bias: [f64; MAX_DOF],
    /// Lower-triangular `L` with `H_u = L Lᵀ`, from [`factorize`](super::factorize).
    pub(crate) factor: DofMatrix,
    /// Articulated-body algorithm: articulated inertias and bias forces (base coordinates,
    /// angular first), `U_i = I^A_i S_i`, `1/D_i` with `D_i = S_iᵀ U_i`, `u_i = τ_i - S_iᵀ p^A_i`, the
    /// velocity-product accelerations `c_i = V_i × S_i q̇_i` and the body accelerations.
    pub(crate) articulated: [Matrix6<f64>; MAX_BODIES],
    pub(crate) articulated_bias: [Vector6<f64>; MAX_BODIES],
    pub(crate) aba_u: [Vector6<f64>; MAX_BODIES],
    pub(crate) aba_d: [f64; MAX_BODIES],
    pub(crate) aba_tau: [f64; MAX_BODIES],
    pub(crate) aba_c: [Vector6<f64>; MAX_BODIES],
    pub(crate) aba_acc: [Vector6<f64>; MAX_BODIES],
}

impl Default for SpatialData {
    fn default() -> Self {
        Self::new()
    }
}

impl SpatialData {
    /// A zeroed workspace (about 31 KB; every byte zero). `const`, so a `no_std` program can
    /// keep one in a static (in `.bss`) without building it at run time.
    pub const fn new() -> Self {
        const M6: Matrix6<f64> = Matrix6::from_array_storage(ArrayStorage([[0.0; 6]; 6]));
        const V6: Vector6<f64> = Vector6::from_array_storage(ArrayStorage([[0.0; 6]; 1]));
        SpatialData {
            pose: [Pose {
                rotation: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
                translation: Vec3::new(0.0, 0.0, 0.0),
            }; MAX_BODIES],
            axis: [Motion::ZERO; MAX_BODIES],
            inertia: [SpatialInertia::ZERO; MAX_BODIES],
            composite: [SpatialInertia::ZERO; MAX_BODIES],
            column: [Force::ZERO; MAX_BODIES],
            dof_body: [0; MAX_DOF],
            dof_axis: [Motion::ZERO; MAX_DOF],
            velocity: [Motion::ZERO; MAX_BODIES],
            acceleration: [Motion::ZERO; MAX_BODIES],
            force: [Force::ZERO; MAX_BODIES],
            mass: [[0.0; MAX_DOF]; MAX_DOF],
            bias: [0.0; MAX_DOF],
            factor: [[0.0; MAX_DOF]; MAX_DOF],
            articulated: [M6; MAX_BODIES],
            articulated_bias: [V6; MAX_BODIES],
            aba_u: [V6; MAX_BODIES],
            aba_d: [0.0; MAX_BODIES],
            aba_tau: [0.0; MAX_BODIES],
            aba_c: [V6; MAX_BODIES],
            aba_acc: [V6; MAX_BODIES],
        }
    }

    /// Pose of body `i` in the base frame (after [`kinematics`](super::kinematics)).
    pub fn body_pose(&self, i: usize) -> &Pose {
        &self.pose[i]
    }

    /// The inertia matrix `H_u` in base-frame coordinates `u = (v_b, ω_b, qdot)` (after
    /// [`crba`](super::crba); leading `(6 + n)²` block).
    pub fn inertia_matrix_local(&self) -> &DofMatrix {
        &self.mass
    }

    /// The generalized forces in `u` coordinates from the last [`rnea`](super::rnea) (leading `6 + n`).
    pub fn generalized_forces_local(&self) -> &[f64] {
        &self.bias
    }

    /// Composite inertia of the whole system about the base origin, base coordinates
    /// (after [`crba`](super::crba)).
    pub fn system_inertia(&self) -> &SpatialInertia {
        &self.composite[0]
    }
}

/// The velocity index of joint coordinate `k` in `u` (and in the docs/SPEC.md's full coordinates).
#[inline]
pub(crate) fn joint_dof(k: usize) -> usize {
    6 + k
}

/// The motion vector of base velocity coordinate `d < 6` in base coordinates: `d < 3` is the
/// linear velocity along axis `d`, `3 <= d < 6` the angular velocity about axis `d - 3`.
#[inline]
pub(crate) fn base_axis(d: usize) -> Motion {
    let mut e = Vec3::zeros();
    e[d % 3] = 1.0;
    if d < 3 {
        Motion::new(Vec3::zeros(), e)
    } else {
        Motion::new(e, Vec3::zeros())
    }
}

/// The `u` components of a wrench on the base: `[f; n]`.
#[inline]
pub(crate) fn base_components(f: &Force) -> [f64; 6] {
    [
        f.linear.x,
        f.linear.y,
        f.linear.z,
        f.angular.x,
        f.angular.y,
        f.angular.z,
    ]
}
