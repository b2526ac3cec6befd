//! # spacearm-cli
//!
//! The `spacearm` binary's shell: argument parsing ([`args`]), the subcommands ([`commands`]),
//! `spacearm show`'s commented TOML ([`show`]) and the exit codes ([`error`]). Scenarios,
//! `--set` overrides, runs and sweeps are the sim crate's (`spacearm_sim::{source, overrides,
//! run, sweep}`), figures and the reproduction report the report crate's (`spacearm_report`),
//! so Rust and Python callers get the same behaviour. The binary (`src/main.rs`) only parses
//! arguments and maps errors to exit codes (2 for bad input, 1 for failed runs).

pub mod args;
pub mod commands;
pub mod error;
pub mod export;
pub mod show;
pub mod tune;
