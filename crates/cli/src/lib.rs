//! # spacearm-cli
//!
//! The library behind the `spacearm` binary: scenario sources and `--set` overrides, the
//! standard figures, sweeps, the reproduction report and the subcommands. The binary (`src/main.rs`) only parses
//! arguments and maps errors to exit codes (2 for bad input, 1 for failed runs).

pub mod args;
pub mod commands;
pub mod error;
pub mod figures;
pub mod overrides;
pub mod plots;
pub mod report;
pub mod show;
pub mod source;
pub mod sweep;
pub mod sweep_plan;
