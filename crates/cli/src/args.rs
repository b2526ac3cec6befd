//! Command-line arguments (clap derive).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use spacearm_sim::overrides::{Override, parse_override};
use spacearm_sim::sweep::Shard;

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
    /// Run a grid or seeded Monte Carlo sweep over scenario keys (resumable; or one shard of it).
    #[command(after_long_help = SWEEP_HELP)]
    Sweep(SweepArgs),
    /// Merge the output folders of `sweep --shard I/N` into the tables of the whole sweep.
    #[command(after_long_help = SWEEP_MERGE_HELP)]
    SweepMerge(SweepMergeArgs),
    /// Reproduce the paper: run every case of docs/SPEC.md §6 and write an HTML report (index.html),
    /// report.md, CSV tables, figures and every case's result folder to --out.
    Reproduce(ReproduceArgs),
    /// Print a spatial robot (a URDF file, or a shipped robot's name): bodies, joints, masses,
    /// total mass, and its controlled coordinates in both base modes.
    Robot(RobotArgs),
    /// Tune a controller's gains (CMA-ES or Nelder–Mead) for an objective over seeded draws
    /// (resumable); writes the evaluations, the best scenario and a validation to --out.
    #[command(after_long_help = TUNE_HELP)]
    Tune(TuneArgs),
    /// Write the 3D replay page (one HTML file that opens from disk) of a result folder of `run`.
    Replay(ReplayArgs),
    /// Export a scenario's controller or plant for other tools (an FMI 2.0 co-simulation FMU).
    #[command(subcommand)]
    Export(ExportCommand),
}

/// `spacearm replay`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// A result folder written by `spacearm run` (scenario.toml and each controller's
    /// timeseries.csv; a case folder of `reproduce` too).
    #[arg(value_name = "RESULT_DIR")]
    pub dir: PathBuf,
    /// The page to write (default: RESULT_DIR/plots/replay.html).
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `spacearm export`.
#[derive(Debug, Subcommand)]
pub enum ExportCommand {
    /// Write an FMI 2.0 co-simulation FMU of one controller (--controller LABEL) or of the plant
    /// (--plant) of a scenario (docs/fmi.md).
    Fmu(ExportFmuArgs),
}

/// `spacearm export fmu`.
#[derive(Debug, Args)]
pub struct ExportFmuArgs {
    /// The scenario and overrides.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The label of the controller to export.
    #[arg(
        long,
        value_name = "LABEL",
        required_unless_present = "plant",
        conflicts_with = "plant"
    )]
    pub controller: Option<String>,
    /// Export the plant (robot, disturbance, actuators, sensors, integrator).
    #[arg(long)]
    pub plant: bool,
    /// The FMU file to write.
    #[arg(long, short)]
    pub out: PathBuf,
}

/// `spacearm robot`.
#[derive(Debug, Args)]
pub struct RobotArgs {
    /// A URDF file, or the name of a shipped robot (paper-2link, satellite-7dof,
    /// satellite-dual-arm).
    pub robot: String,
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
    /// Do not draw plots (nor the replay page, plots/replay.html).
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

/// The long help of `spacearm sweep`: journal, resume, shards, exit status.
const SWEEP_HELP: &str = "\
Figures: beside the tables, figures/*.svg: per metric, box plots (box-METRIC.svg) and empirical \
CDFs (cdf-METRIC.svg) of every controller over the runs, one panel per coordinate; for a sweep of \
one key the metric against it (line-METRIC.svg), for a full grid of two keys a heatmap \
(heatmap-METRIC.svg). Failed runs, missing and non-finite values are left out and counted in \
each figure's caption. --no-plots writes none.
Journal: every finished run is appended to DIR.journal (beside DIR) as it finishes and synced to \
disk; the journal is removed once the tables are in place. If the sweep is killed (Ctrl-C, kill \
-9, a crash or a reboot), run the same command with --resume: it checks that the journal is this \
sweep's (the same sweep identity: a hash of the plan, the base scenario and its [set]; and the \
same --shard), runs only the missing runs and writes the same files, byte for byte, as an \
uninterrupted sweep. A journal from another sweep is refused (exit 2). While DIR.journal exists, \
a sweep into DIR without --resume stops (exit 2); --fresh discards the journal and starts over. \
--resume without a journal runs the whole sweep.

Shards: --shard I/N runs only the runs k with k % N == I-1 (round robin; I from 1, as \
$SLURM_ARRAY_TASK_ID) and writes DIR/shard.jsonl (the sweep identity, the shard and one record \
per run) instead of the tables; `spacearm sweep-merge` turns the shards into the tables. Each \
run draws from its own seeded stream, so results do not depend on where a run ran. A shard is \
journalled and resumable the same way.

Exit status: 0 when at least one run succeeded, 1 when every run failed (stopped early or an \
invalid draw: the tables are still written) or a file could not be written, 2 for bad input \
(sweep file, scenario, swept key, journal of another sweep).";

/// The long help of `spacearm sweep-merge`.
const SWEEP_MERGE_HELP: &str = "\
Reads DIR/shard.jsonl of every shard (or the files themselves), checks that they come from the \
same sweep (the same identity) and hold every run exactly once, and writes runs.csv, \
runs.parquet, summary.csv and summary.json, byte for byte as the unsharded sweep writes them, \
and the figures (unless --no-plots). \
Shards of another sweep, missing runs (and which shards) and runs given twice are named, and \
nothing is written (exit 2). Exit status 1 when every run failed (the tables are still written).";

/// `spacearm sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The sweep file (see `spacearm sweep --help` and README for its format).
    pub file: PathBuf,
    /// Result directory: runs.csv, runs.parquet, summary.csv, summary.json and figures/*.svg
    /// (with --shard: shard.jsonl). The journal of a running sweep is DIR.journal beside it.
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Do not draw the figures (figures/*.svg).
    #[arg(long)]
    pub no_plots: bool,
    /// Worker threads (default: all cores).
    #[arg(long, short)]
    pub jobs: Option<usize>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Finish an interrupted sweep: keep the runs in DIR.journal, run only the missing ones.
    #[arg(long, conflicts_with = "fresh")]
    pub resume: bool,
    /// Discard DIR.journal of an interrupted sweep and start over.
    #[arg(long)]
    pub fresh: bool,
    /// Run only shard I of N (runs k with k % N == I-1) and write DIR/shard.jsonl for
    /// `spacearm sweep-merge`.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Refuse, before running anything, a sweep of more runs than this (a grid's product of
    /// its parameters' values, or a Monte Carlo sweep's `runs`); raise it to run bigger sweeps.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_RUNS, value_parser = parse_max_runs)]
    pub max_runs: usize,
}

/// The long help of `spacearm tune`.
const TUNE_HELP: &str = "\
The tune file names the scenario, the controller label, the keys to tune (--set key paths) with \
bounds and a linear or log scale, the objective (a weighted sum of metrics, each summed or maxed \
over coordinates) and its statistic over draws of a sweep file's distributions, the optimiser \
(cmaes or nelder_mead), the budget and the seed; see docs/tuning.md.
Files: DIR/evaluations.csv and .parquet (every evaluation: generation, status, objective, best so \
far, the gains, each draw's objective, the reason of a failure), best.toml (the scenario with the \
best gains: `spacearm run DIR/best.toml`), validation.csv and summary.md (the starting against the \
tuned gains on fresh draws), figures/convergence.svg and figures/gains.svg.
Journal: every finished run is appended to DIR.journal and synced; after a kill, --resume replays \
the optimiser and runs only what is missing, giving the same files byte for byte; --fresh \
discards it. A journal of another tune file (or a changed one) is refused (exit 2).
Exit status: 0 when an evaluation succeeded, 1 when every evaluation failed or a file could not \
be written, 2 for bad input (the tune file, its scenario, sweep or keys; the key is named).";

/// `spacearm tune`.
#[derive(Debug, Args)]
pub struct TuneArgs {
    /// The tune file (see docs/tuning.md).
    pub file: PathBuf,
    /// Result directory: evaluations.csv, evaluations.parquet, best.toml, validation.csv,
    /// summary.md and figures/. The journal of a running tune is DIR.journal beside it.
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Worker threads (default: all cores); the results do not depend on it.
    #[arg(long, short)]
    pub jobs: Option<usize>,
    /// No progress lines.
    #[arg(long, short)]
    pub quiet: bool,
    /// Do not draw the figures.
    #[arg(long)]
    pub no_plots: bool,
    /// Finish an interrupted tune from DIR.journal.
    #[arg(long, conflicts_with = "fresh")]
    pub resume: bool,
    /// Discard DIR.journal of an interrupted tune and start over.
    #[arg(long)]
    pub fresh: bool,
}

/// The default of `spacearm sweep --max-runs`.
pub const DEFAULT_MAX_RUNS: usize = 100_000;

/// `--max-runs`: a whole number of runs, 1 or more (0 would refuse every sweep).
fn parse_max_runs(text: &str) -> Result<usize, String> {
    let expected = format!(
        "expected a whole number of runs, 1 or more (the default is {DEFAULT_MAX_RUNS}; a \
         sweep of more runs than it is refused before it starts)"
    );
    match text.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("`{text}`: {expected}")),
    }
}

fn parse_shard(text: &str) -> Result<Shard, String> {
    text.parse()
        .map_err(|e: spacearm_sim::InputError| e.to_string())
}

/// `spacearm sweep-merge`.
#[derive(Debug, Args)]
pub struct SweepMergeArgs {
    /// The shards' output folders (or their shard.jsonl files), in any order.
    #[arg(required = true, value_name = "SHARD_DIR")]
    pub shards: Vec<PathBuf>,
    /// Result directory: runs.csv, runs.parquet, summary.csv, summary.json, figures/*.svg.
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Do not draw the figures (figures/*.svg).
    #[arg(long)]
    pub no_plots: bool,
    /// Print only errors.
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
    /// Skip the robustness study (a Monte Carlo of `case3-robust`, examples/sweep-robust.toml).
    #[arg(long)]
    pub no_robustness: bool,
    /// Skip the tuning study (the paper's Case 3 gains of NFTSMC-WNN against tuned ones,
    /// examples/tune-case3.toml with a smaller budget).
    #[arg(long)]
    pub no_tuning: bool,
    /// The tuning study's budget in evaluations (default 25; the example file's is 200).
    #[arg(long, value_name = "N")]
    pub tuning_budget: Option<usize>,
    /// Record every K-th control sample in the cases' time series (default 200, one row per
    /// 20 ms; 10 gives the presets' 1 ms, and a folder about ten times larger). The metrics use
    /// every sample either way.
    #[arg(long, value_name = "K")]
    pub record_every: Option<u64>,
    /// Print only errors.
    #[arg(long, short)]
    pub quiet: bool,
}
