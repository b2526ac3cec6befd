//! # spacearm-flight-trace
//!
//! What the firmware (`crates/firmware`) and the host share to prove that the controllers fly
//! unchanged: a closed-loop run of `spacearm` is recorded on the host as a **trace** (for each
//! control sample, the measured state and the reference the controller saw, and the torque it
//! returned), the firmware replays the inputs through the same controller built for the
//! microcontroller, and the host compares the two torque streams bit for bit
//! (`docs/microcontroller.md`).
//!
//! - [`format`]: the trace and torque files (a versioned 64-byte header, then little-endian
//!   `f64` records), encoded and decoded without allocation;
//! - [`traced`]: the traced controllers, each with its scenario, its configuration and its
//!   nominal model, built the same way on both sides;
//! - [`model_spec`]: a spatial model as constants ([`ModelSpec`]), rebuilt with the model
//!   crate's own constructors, and [`satellite_7dof`], the shipped 7-joint arm generated from its
//!   URDF by `flight-trace model` (the URDF reader is `std`-only).
//!
//! The library is `no_std` and allocation-free; the `host` feature (on by default) adds the
//! `flight-trace` command that records traces, compares torques and reports the firmware's
//! figures.
#![no_std]

pub mod format;
pub mod model_spec;
pub mod satellite_7dof;
pub mod traced;

pub use format::{FileKind, FormatError, HEADER_BYTES, Header, sample_bytes, torque_bytes};
pub use model_spec::{BodySpec, ModelSpec};
pub use traced::{TRACED, Traced};

#[cfg(feature = "host")]
extern crate std;
#[cfg(feature = "host")]
pub mod host;
