//! `flight-trace`: the host side of the firmware check (`scripts/firmware-check.sh`,
//! `docs/microcontroller.md`).
//!
//! ```sh
//! flight-trace record --out target/flight-trace     # traces and the host's torques
//! # ... the firmware replays each NAME.trace under QEMU into NAME.target.tau ...
//! flight-trace check target/flight-trace            # bit-for-bit comparison and the figures
//! flight-trace model examples/robots/satellite-7dof.urdf > crates/flight-trace/src/satellite_7dof.rs
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, anyhow, ensure};
use clap::{Parser, Subcommand};
use spacearm_flight_trace::host::compare::compare;
use spacearm_flight_trace::host::figures::{Measured, Sizes, grouped};
use spacearm_flight_trace::host::generate::model_source;
use spacearm_flight_trace::host::record::{file_name, record, replay};
use spacearm_flight_trace::{TRACED, Traced};

#[derive(Parser)]
#[command(
    about = "Record closed-loop traces for the firmware, and compare its torques with the host's"
)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Runs each traced controller's preset on the host and writes NAME.trace (the controller's
    /// inputs) and NAME.host.tau (its torques) into the folder.
    Record {
        /// The folder to write (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Simulated seconds of the planar presets (10 000 samples per second).
        #[arg(long, default_value_t = 3.0)]
        seconds: f64,
        /// Simulated seconds of the spatial preset (1 000 samples per second).
        #[arg(long, default_value_t = 3.0)]
        spatial_seconds: f64,
        /// Only this traced controller (default: all).
        #[arg(long)]
        only: Option<String>,
    },
    /// Compares every NAME.target.tau with NAME.host.tau bit for bit and prints the firmware's
    /// figures (NAME.qemu.txt, NAME.size) as a Markdown table; fails on any difference.
    Check {
        /// The folder `record` wrote and the firmware filled.
        dir: PathBuf,
        /// Only this traced controller (default: all).
        #[arg(long)]
        only: Option<String>,
    },
    /// Prints a URDF robot's model as Rust constants (crates/flight-trace/src/satellite_7dof.rs).
    Model {
        /// The URDF file.
        urdf: PathBuf,
        /// The constant's name.
        #[arg(long, default_value = "SATELLITE_7DOF")]
        name: String,
    },
}

fn selected(only: &Option<String>) -> Result<Vec<&'static Traced>> {
    match only {
        None => Ok(TRACED.iter().collect()),
        Some(name) => spacearm_flight_trace::traced::by_name(name)
            .map(|t| vec![t])
            .ok_or_else(|| {
                let names: Vec<_> = TRACED.iter().map(|t| t.name).collect();
                anyhow!("--only {name:?}: expected one of {names:?}")
            }),
    }
}

fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).with_context(|| format!("reading {}", path.display()))
}

fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}

fn record_all(out: &Path, seconds: f64, spatial_seconds: f64, only: &Option<String>) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    for traced in selected(only)? {
        let duration = if traced.n == 3 {
            seconds
        } else {
            spatial_seconds
        };
        let recording = record(traced, duration)?;
        // The firmware's construction, replayed on the host, must give the host run's torques.
        let replayed = replay(traced, &recording.trace)?;
        let check = compare(&recording.torques, &replayed)?;
        ensure!(
            check.identical(),
            "{}: replaying the trace on the host through the firmware's controller differs from \
             the host run at {:?}",
            traced.name,
            check.first
        );
        write(&out.join(file_name(traced, "trace")), &recording.trace)?;
        write(&out.join(file_name(traced, "host.tau")), &recording.torques)?;
        println!(
            "{:26} {} s, {} samples, trace {} bytes",
            traced.name,
            duration,
            check.samples,
            grouped(recording.trace.len() as u64)
        );
    }
    Ok(())
}

fn check_all(dir: &Path, only: &Option<String>) -> Result<bool> {
    let mut all_identical = true;
    println!(
        "| controller | samples | torques | flash (B) | static RAM (B) | stack: whole program (B) | start-up (B) | control loop (B) | instructions/update: mean | min | max |"
    );
    println!("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for traced in selected(only)? {
        let host = read(&dir.join(file_name(traced, "host.tau")))?;
        let target = read(&dir.join(file_name(traced, "target.tau")))?;
        let comparison = compare(&host, &target).with_context(|| traced.name)?;
        let verdict = if comparison.identical() {
            "bit-identical".to_string()
        } else {
            all_identical = false;
            format!(
                "{} samples differ, first {:?}",
                comparison.differing_samples, comparison.first
            )
        };
        let output =
            String::from_utf8_lossy(&read(&dir.join(file_name(traced, "qemu.txt")))?).into_owned();
        let measured = Measured::parse(&output).with_context(|| traced.name)?;
        ensure!(
            measured.samples as usize == comparison.samples,
            "{}: the firmware replayed {} samples of {}",
            traced.name,
            measured.samples,
            comparison.samples
        );
        let per_tick = measured.instructions_per_tick();
        ensure!(
            (per_tick - 40.0).abs() < 0.05,
            "{}: {per_tick} instructions per SysTick tick in the calibration loop, expected 40 \
             (is QEMU running with -icount shift=0?)",
            traced.name
        );
        let sizes = Sizes::parse(&String::from_utf8_lossy(&read(
            &dir.join(file_name(traced, "size")),
        )?))
        .with_context(|| traced.name)?;
        let (min, max) = measured.instruction_range();
        println!(
            "| {} | {} | {verdict} | {} | {} | {} | {} | {} | {} | {} | {} |",
            traced.name,
            grouped(comparison.samples as u64),
            grouped(sizes.flash()),
            grouped(sizes.ram()),
            grouped(measured.stack_bytes),
            grouped(measured.startup_stack_bytes),
            grouped(measured.update_stack_bytes),
            grouped(measured.mean_instructions().round() as u64),
            grouped(min.round() as u64),
            grouped(max.round() as u64),
        );
    }
    Ok(all_identical)
}

fn run(args: Args) -> Result<ExitCode> {
    match args.command {
        Command::Record {
            out,
            seconds,
            spatial_seconds,
            only,
        } => record_all(&out, seconds, spatial_seconds, &only)?,
        Command::Check { dir, only } => {
            if !check_all(&dir, &only)? {
                eprintln!("error: the firmware's torques differ from the host's");
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Model { urdf, name } => {
            let robot = spacearm_urdf::Robot::from_file(&urdf)
                .with_context(|| format!("loading {}", urdf.display()))?;
            let file = urdf
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            print!(
                "{}",
                model_source(
                    &robot.model,
                    &name,
                    &format!("The shipped robot `examples/robots/{file}`"),
                    &format!("flight-trace model examples/robots/{file}"),
                )
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
