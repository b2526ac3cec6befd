//! Command-line arguments (clap derive).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use spacearm_sim::overrides::{Override, parse_override};

/// Robust control of free-floating space manipulators: run, compare and sweep controllers.
#[derive(Debug, Parser)]
#[command(name = "spacearm", version, about, long_about = None, propagate_version = true)]
#[command(
    after_help = "Start with `spacearm presets`, then `spacearm show case3 > my.toml`, edit, and \
`spacearm run my.toml --out out`."
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario (a preset name or a TOML file) and write results and plots to --out.
    Run(RunArgs),
    /// List the built-in scenarios.
    Presets,
    /// Print a preset (or a file, after --set) as a complete TOML scenario that `run` accepts.
    Show(ShowArgs),
    /// Check a scenario without running it; prints what would run.
    Check(ShowArgs),
    /// Run a grid or seeded Monte Carlo sweep over scenario keys.
    Sweep(SweepArgs),
    /// Reproduce the paper: run every case of SPEC §6 and write an HTML report (index.html),
    /// report.md, CSV tables, figures and every case's result folder to --out.
    Reproduce(ReproduceArgs),
}

/// Options shared by commands that read a scenario.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// A preset name (see `spacearm presets`) or a scenario TOML file.
    pub scenario: String,
    /// Override a scenario value by key path, e.g. `--set sim.duration=5`,
    /// `--set controllers.NFTSMC-WNN.wnn.learning_rate=0.02`, `--set controllers.*.reaching.eps=1`.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_override)]
    pub overrides: Vec<Override>,
}

/// `spacearm run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scenario and overrides.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Result directory (replaced atomically if it holds an earlier result).
    #[arg(long, short)]
    pub out: PathBuf,
    /// Also write PNG plots beside the SVG ones.
    #[arg(long)]
    pub png: bool,
    /// Do not draw plots.
    #[arg(long, conflicts_with = "png")]
    pub no_plots: bool,
    /// Worker threads for the controllers of the scenario (default: all cores).
    #[arg(long, short)]
    pub jobs: Option<usize>,
    /// Print only errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `spacearm show` and `spacearm check`.
#[derive(Debug, Args)]
pub struct ShowArgs {
    /// The scenario and overrides.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

/// `spacearm sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The sweep file (see `spacearm sweep --help` and README for its format).
    pub file: PathBuf,
    /// Result directory: runs.csv, runs.parquet, summary.csv, summary.json.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, short)]
    pub jobs: Option<usize>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `spacearm reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Report directory (replaced atomically if it holds an earlier report).
    #[arg(long, short)]
    pub out: PathBuf,
    /// Override every case's duration (s), for quick checks; the steady-state metric window
    /// becomes [min(5, T/4), T].
    #[arg(long, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long, short)]
    pub jobs: Option<usize>,
    /// Skip the sensitivity grid (integration step, eps, boundary layer, kappa).
    #[arg(long)]
    pub no_sensitivity: bool,
    /// Print only errors.
    #[arg(long, short)]
    pub quiet: bool,
}
