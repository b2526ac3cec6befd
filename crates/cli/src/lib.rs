//! # spacearm-cli
//!
//! The library behind the `spacearm` binary: argument parsing, the standard figures, the
//! reproduction report, progress and printing. Scenarios, `--set` overrides and sweeps are the sim
//! crate's (`spacearm_sim::{source, overrides, sweep}`), so Rust and Python callers get the same
//! behaviour. The binary (`src/main.rs`) only parses arguments and maps errors to exit codes
//! (2 for bad input, 1 for failed runs).
//!
//! The report is a pure function and a writer: [`report::build()`] turns the cases' outcomes
//! into a [`report::Report`] value (figures as SVG text from [`figures::figure_svg`]), and
//! [`report::write()`] puts it on disk; [`report::paper`] holds every number of the paper.

pub mod args;
pub mod commands;
pub mod error;
pub mod figures;
pub mod plots;
pub mod report;
pub mod show;
pub mod spatial_figures;
pub mod sweep_figures;
