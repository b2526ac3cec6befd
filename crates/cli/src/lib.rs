//! # spacearm-cli
//!
//! The library behind the `spacearm` binary: scenario sources and `--set` overrides, the
//! standard figures, sweeps, the reproduction report and the subcommands. The binary (`src/main.rs`) only parses
//! arguments and maps errors to exit codes (2 for bad input, 1 for failed runs).
//!
//! The report is a pure function and a writer: [`report::build()`] turns the cases' outcomes
//! into a [`report::Report`] value (figures as SVG text from [`figures::figure_svg`]), and
//! [`report::write()`] puts it on disk; [`report::paper`] holds every number of the paper.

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
