//! # spacearm-control
//!
//! Sliding-mode controllers for free-floating space robots and the estimators that learn their
//! uncertainty bounds (SPEC §3): the paper's NFTSMC with a wavelet network, its RBF and
//! disturbance-observer variants, HOSMC, the TSMC family and a computed-torque PD baseline.
//!
//! Every controller implements [`Controller`]: given one sample of the measured state, the
//! reference and the controller's own nominal model, it writes the torque into a caller buffer
//! and advances its adaptive states by forward Euler over the control period. The crate is
//! `no_std` without the `std` feature and never allocates after construction.
#![cfg_attr(not(feature = "std"), no_std)]

mod interface;

pub use interface::{ControlError, ControlInput, Controller, Signals};
pub use spacearm_model::{Dynamics, Matrix, Vector};
