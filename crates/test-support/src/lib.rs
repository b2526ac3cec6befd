//! Helpers shared by spacearm's tests (a `publish = false` dev-dependency of the workspace's
//! crates): the one copy of each.
//!
//! - [`numeric`]: the largest absolute entry and relative errors, the scales of tolerances;
//! - [`rk4`]: a reference classic RK4, written out independently of the simulator's;
//! - [`models`]: model-level fixtures (the unit double integrator);
//! - [`cli`]: running a binary with arguments and reading what it printed;
//! - [`folder`]: a folder as a map of relative path to bytes, and how two folders differ;
//! - [`tune`]: the tune file of the tuning tests.
//!
//! It depends on `spacearm-model` only. A crate's unit tests (`#[cfg(test)]` in `src/`) link a
//! second copy of that crate, so a helper here that named a simulator or controller type could not
//! be used by that crate's unit tests; fixtures built on those types stay with the integration
//! tests of their crate (`crates/sim/tests/integration/common`).

pub mod cli;
pub mod folder;
pub mod fuzz;
pub mod models;
pub mod numeric;
pub mod rk4;
pub mod tune;

pub use numeric::{max_abs, relative_error};
pub use rk4::{rk4, rk4_held, rk4_second_order};
