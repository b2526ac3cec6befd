//! # spacearm-cli
//!
//! The library behind the `spacearm` binary: scenario overrides, plots, sweeps and reports.
//! The binary (`src/main.rs`) is a thin shell around these calls.

pub mod overrides;
pub mod plots;
pub mod sweep_plan;
