//! The host side (`host` feature): recording traces from the presets, replaying them through the
//! firmware's construction on the host, writing the spatial model as constants, comparing torque
//! files and reading the firmware's figures. The `flight-trace` command is a thin shell over it.

pub mod compare;
pub mod figures;
pub mod generate;
pub mod record;
