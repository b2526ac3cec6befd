//! # spacearm-model
//!
//! The plant of a free-floating planar space manipulator: a base (body 0) carrying a serial chain
//! of `n >= 1` revolute links, with no external force, so that the system centre of mass stays
//! fixed at the origin and the base translation is eliminated (docs/SPEC.md §1).
//!
//! Coordinates are `q = [q0, q1, …, qn]` (rad): `q0` is the base attitude, `q1…qn` the joint
//! angles. Everything here is generic over `N = n + 1`, the number of bodies and coordinates.
//!
//! - [`ChainParams`]: validated physical parameters ([`ChainParams::paper`] is the paper's Table 1).
//! - [`PlanarChain`]: the exact model for any `N`: inertia matrix `D(q)`, Christoffel-form
//!   Coriolis/centrifugal matrix `H(q, qdot)`, positions, energy and angular momentum.
//! - [`TwoLinkClosedForm`]: the fixed-size fast path for `N = 3` using docs/SPEC.md §1's closed form.
//! - [`Dynamics`]: what a controller or simulator needs from a model; [`forward_dynamics`]
//!   solves `D qddot = tau + tau_d - H qdot` by an `LDLᵀ` factorisation ([`solve_spd`]) into a
//!   caller buffer.
//! - [`ScaledModel`]: the paper's nominal model `D0 = kappa D`, `H0 = kappa H`.
//!
//! The crate is `no_std` without the `std` feature (enable `libm` then) and never allocates.
#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "spacearm-model needs either the `std` or the `libm` feature for its math functions"
);

mod chain;
mod dynamics;
mod error;
pub mod math;
mod params;
#[cfg(feature = "serde")]
pub mod serde_array;
pub mod spatial;
mod two_link;

pub use chain::{ChainPositions, PlanarChain};
pub use dynamics::{Dynamics, ScaledModel, forward_dynamics, kinetic_energy, solve_spd};
pub use error::{ModelError, ParamError, ParamRule};
pub use params::{ChainParams, check_chain_values};
pub use two_link::TwoLinkClosedForm;

/// A column vector of `N` generalized quantities (rad, rad/s, N·m, … as documented at each use).
pub type Vector<const N: usize> = nalgebra::SVector<f64, N>;
/// An `N × N` matrix (for `D`: kg·m², for `H`: kg·m²/s).
pub type Matrix<const N: usize> = nalgebra::SMatrix<f64, N, N>;
/// A point or vector in the inertial plane (m).
pub type Point2 = nalgebra::Vector2<f64>;
