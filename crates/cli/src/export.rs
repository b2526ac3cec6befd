//! `spacearm export fmu`: the FMU is written by `spacearm_fmu::export`; this is the shell.

use std::io::Write;

use anyhow::Result;
use spacearm_fmu::Unit;
use spacearm_fmu::export::{ExportError, LIBRARY_VARIABLE, export_fmu, find_library};
use spacearm_sim::output::check_path_length;
use spacearm_sim::source::load;

use crate::args::{ExportCommand, ExportFmuArgs};
use crate::error::InputError;

/// `spacearm export …`.
pub fn export(command: &ExportCommand, out: &mut impl Write) -> Result<u8> {
    match command {
        ExportCommand::Fmu(args) => fmu(args, out),
    }
}

/// `spacearm export fmu`.
fn fmu(args: &ExportFmuArgs, out: &mut impl Write) -> Result<u8> {
    check_path_length(&args.out).map_err(|e| InputError::new(format!("--out: {e}")))?;
    let scenario = load(&args.scenario.scenario, &args.scenario.overrides)?;
    let unit = match &args.controller {
        Some(label) => Unit::Controller(label.clone()),
        None => Unit::Plant,
    };
    let executable = std::env::current_exe()?;
    let library = find_library(
        std::env::var_os(LIBRARY_VARIABLE).map(Into::into),
        &executable,
    )
    .map_err(InputError::new)?;
    // A write that fails is an I/O failure (exit 1), not bad input.
    export_fmu(&scenario, &unit, &library, &args.out).map_err(|e| match e {
        ExportError::Input(m) => anyhow::Error::new(InputError::new(m)),
        ExportError::Io(m) => anyhow::anyhow!(m),
    })?;
    let what = match &unit {
        Unit::Controller(label) => format!("controller {label}"),
        Unit::Plant => "plant".into(),
    };
    writeln!(
        out,
        "wrote {} ({what} of {}; step {} s)",
        args.out.display(),
        scenario.name(),
        scenario.sim().control_period
    )?;
    Ok(0)
}
