//! The subcommands, each a thin layer over library calls.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use spacearm_sim::metrics::Metric;
use spacearm_sim::output::{check_target, target_path, write_results_with};
use spacearm_sim::presets;
use spacearm_sim::run::{ScenarioOutcome, run_scenario};
use spacearm_sim::values::shorten;

use crate::args::{
    Command, ExportCommand, ReplayArgs, ReproduceArgs, RobotArgs, RunArgs, ShowArgs, SweepArgs,
    SweepMergeArgs,
};
use crate::error::{EXIT_FAILURE, InputError};
use crate::show::commented_toml;
use indicatif::{ProgressBar, ProgressStyle};
use spacearm_report::figures::{run_status, write_figures};
use spacearm_report::plots::ImageFormat;
use spacearm_report::replay::{ReplayRun, read_result_folder, replay_outcome, write_replay};
use spacearm_sim::source::load;
use spacearm_sim::spatial::{BaseMode, SpatialRobot, shipped_names};
use spacearm_sim::sweep::rows::{RowsHeader, SHARD_FILE};
use spacearm_sim::sweep::{
    Journal, JournalOpened, JournalOptions, OpenError, RecordError, RunRow, Sweep, SweepError,
    SweepMode, SweepResult, SweepSpec, load_sweep, merge_shards, read_shard, run_runs, write_shard,
};
use std::collections::HashSet;

/// Checks, before any simulation, that `--out` can take the results (see
/// [`spacearm_sim::output::check_target`]): a refusal is bad input (exit 2) and names the path.
/// `inputs` are the files the command reads (a scenario or sweep file), which `--out` may not
/// contain.
/// Returns `--out` spelt as the folder it names ([`target_path`]: `out/.` is `out`), which the
/// command writes and names in its messages.
pub(crate) fn check_out(out: &Path, inputs: &[&Path]) -> Result<PathBuf> {
    let named = |e| InputError::new(format!("--out: {e}"));
    let folder = target_path(out).map_err(named)?;
    check_target(&folder, inputs).map_err(named)?;
    Ok(folder)
}

/// The scenario file a `run` reads (none for a preset).
fn scenario_file(source: &str) -> Option<&Path> {
    let path = Path::new(source);
    (presets::preset(source).is_none() && path.exists()).then_some(path)
}

/// What the Ctrl-C / SIGTERM handler says of `command`, which it stops: a command that writes
/// `--out` leaves it as it was (the results being staged are removed), a sweep keeps its
/// finished runs in its journal, and a command that writes no file says so.
pub fn interrupted_message(command: &Command) -> String {
    let out = |out: &Path| {
        format!(
            "interrupted; nothing was written to --out {}",
            out.display()
        )
    };
    let journalled = |dir: &Path| match Journal::path_for(dir) {
        Some(journal) => format!(
            "{}; the runs finished so far are kept in {} (rerun with --resume to finish)",
            out(dir),
            journal.display()
        ),
        None => out(dir),
    };
    match command {
        Command::Run(args) => out(&args.out),
        Command::SweepMerge(args) => out(&args.out),
        Command::Reproduce(args) => out(&args.out),
        Command::Export(ExportCommand::Fmu(args)) => out(&args.out),
        Command::Tune(args) => journalled(&args.out),
        Command::Sweep(args) => journalled(&args.out),
        Command::Presets | Command::Show(_) | Command::Check(_) | Command::Robot(_) => {
            "interrupted (this command writes no file)".into()
        }
        Command::Replay(_) => "interrupted; no replay page was written".into(),
    }
}

/// `spacearm presets`.
pub fn presets_list(out: &mut impl Write) -> Result<u8> {
    let width = presets::PRESETS
        .iter()
        .map(|p| p.name.len())
        .max()
        .unwrap_or(0);
    for p in presets::PRESETS {
        writeln!(out, "{:width$}  {}", p.name, p.description)?;
    }
    writeln!(
        out,
        "\nRun one with `spacearm run NAME --out DIR`; print it as an editable file with `spacearm show NAME`."
    )?;
    Ok(0)
}

/// `spacearm show`.
pub fn show(args: &ShowArgs, out: &mut impl Write) -> Result<u8> {
    let scenario = load(&args.scenario.scenario, &args.scenario.overrides)?;
    out.write_all(commented_toml(&scenario)?.as_bytes())?;
    Ok(0)
}

/// `spacearm check`.
pub fn check(args: &ShowArgs, out: &mut impl Write) -> Result<u8> {
    let s = load(&args.scenario.scenario, &args.scenario.overrides)?;
    let sim = s.sim();
    writeln!(
        out,
        "scenario `{}` is valid: {} coordinates, {} s, dt = {} s, control period = {} s, {} controller(s):",
        s.name(),
        s.n(),
        sim.duration,
        sim.dt,
        sim.control_period,
        s.controllers().len()
    )?;
    for c in s.controllers() {
        writeln!(
            out,
            "  {} ({}) -> {}/",
            c.label,
            c.controller.kind(),
            c.folder
        )?;
    }
    if let (Some(task), Some(robot)) = (s.task(), s.robot().spatial()) {
        writeln!(out, "{}", task.summary(robot.model(), s.initial().0))?;
    }
    Ok(0)
}

/// `spacearm robot`: the robot as the URDF loader sees it, and its controlled coordinates and
/// recorded end effectors in both base modes.
pub fn robot(args: &RobotArgs, out: &mut impl Write) -> Result<u8> {
    let load = |base: BaseMode| {
        let path = Path::new(&args.robot);
        if path.exists() || !shipped_names().contains(&args.robot.as_str()) {
            SpatialRobot::from_file(path, base, "robot")
        } else {
            SpatialRobot::shipped(&args.robot, base, "robot")
        }
    };
    let mut loaded = Vec::new();
    for base in [BaseMode::FreeFloating, BaseMode::AttitudeControlled] {
        match load(base) {
            Ok(robot) => loaded.push(robot),
            // The attitude-controlled mode has three more coordinates, which may not fit.
            Err(e) if !loaded.is_empty() => writeln!(out, "{}: not available: {e}", base.name())?,
            Err(e) => return Err(InputError::new(e.to_string()).into()),
        }
    }
    writeln!(out, "{}", loaded[0].robot().describe())?;
    for robot in &loaded {
        writeln!(
            out,
            "controlled coordinates with [robot] base = \"{}\" ({}): {}",
            robot.base().name(),
            robot.n(),
            robot.coordinate_names().join(", ")
        )?;
    }
    for (k, link) in loaded[0].end_effector_links().iter().enumerate() {
        writeln!(out, "recorded as ee{k}_x, ee{k}_y, ee{k}_z: link '{link}'")?;
    }
    Ok(0)
}

/// The per-coordinate columns of the printed summary: the metric, its heading stem and width.
const PRINTED: [(Metric, &str, usize); 2] = [
    (Metric::ConvergenceTime, "t_c", 9),
    (Metric::Rmse, "RMSE", 10),
];

fn print_summary(outcome: &ScenarioOutcome, out: &mut impl Write) -> Result<()> {
    let n = outcome.n;
    let label_width = outcome
        .runs
        .iter()
        .map(|r| r.label.len())
        .max()
        .unwrap_or(5)
        .max(10);
    write!(out, "{:label_width$}  {:>8}", "controller", "wall")?;
    for (metric, stem, width) in PRINTED {
        for i in 0..n {
            let heading = match metric {
                Metric::ConvergenceTime => format!("{stem}{i} ({})", metric.unit()),
                _ => format!("{stem}{i}"),
            };
            write!(out, "  {heading:>width$}")?;
        }
    }
    writeln!(out, "  {:>10}", "energy (J)")?;
    for run in &outcome.runs {
        write!(
            out,
            "{:label_width$}  {:>7.2}s",
            run.label,
            run.wall_time.as_secs_f64()
        )?;
        let coords = &run.metrics.coordinates;
        for (metric, _, width) in PRINTED {
            for i in 0..n {
                let text = match coords.get(i).and_then(|c| metric.of(c)) {
                    None => "-".to_string(),
                    Some(v) if metric == Metric::ConvergenceTime => format!("{v:.3}"),
                    Some(v) => format!("{v:.3e}"),
                };
                write!(out, "  {text:>width$}")?;
            }
        }
        let energy: f64 = coords.iter().map(|c| c.energy).sum();
        writeln!(out, "  {:>10.3}", energy)?;
        if run.stop.is_some() {
            writeln!(out, "  {}", run_status(run))?;
        }
    }
    Ok(())
}

/// `spacearm run`.
pub fn run(args: &RunArgs, out: &mut impl Write) -> Result<u8> {
    let scenario = load(&args.scenario.scenario, &args.scenario.overrides)?;
    let inputs: Vec<&Path> = scenario_file(&args.scenario.scenario).into_iter().collect();
    let out_dir = check_out(&args.out, &inputs)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .context("starting the worker threads")?;
    if !args.quiet {
        writeln!(
            out,
            "running `{}`: {} controller(s), {} s at dt = {} s",
            scenario.name(),
            scenario.controllers().len(),
            scenario.sim().duration,
            scenario.sim().dt
        )?;
    }
    let start = Instant::now();
    let outcome = pool.install(|| run_scenario(&scenario));
    let simulated = start.elapsed();
    let formats: &[ImageFormat] = match (args.no_plots, args.png) {
        (true, _) => &[],
        (false, false) => &[ImageFormat::Svg],
        (false, true) => &[ImageFormat::Svg, ImageFormat::Png],
    };
    write_results_with(&outcome, &out_dir, |dir| {
        let plots = dir.join("plots");
        if !formats.is_empty() {
            spacearm_sim::output::create_folder(&plots)?;
        }
        for &format in formats {
            write_figures(&outcome, &plots, format).map_err(|e| format!("{e:#}"))?;
        }
        if !formats.is_empty() {
            let page = replay_outcome(&scenario, &outcome).map_err(|e| format!("{e:#}"))?;
            std::fs::write(dir.join(spacearm_report::REPLAY_PAGE), page)?;
        }
        Ok(())
    })?;
    let stopped = outcome.runs.iter().filter(|r| r.stop.is_some()).count();
    if !args.quiet {
        print_summary(&outcome, out)?;
        writeln!(
            out,
            "simulated in {:.2} s; results in {}/ (summary.csv, <label>/timeseries.csv|.parquet, metrics.json{})",
            simulated.as_secs_f64(),
            out_dir.display(),
            if formats.is_empty() { "" } else { ", plots/" }
        )?;
    }
    if stopped > 0 {
        for r in outcome.runs.iter().filter(|r| r.stop.is_some()) {
            eprintln!("spacearm: {}: {}", r.label, run_status(r));
        }
        eprintln!("spacearm: {stopped} run(s) stopped early; their partial records were written");
        return Ok(EXIT_FAILURE);
    }
    Ok(0)
}

/// `spacearm sweep`: runs a sweep (or one shard of it) with a journal beside the output folder,
/// resuming from it with `--resume` (see `crates/sim/src/sweep` and `spacearm sweep --help`).
pub fn sweep(args: &SweepArgs, out: &mut impl Write) -> Result<u8> {
    let start = Instant::now();
    // The size first, on the file as written: checking a sweep computes its ranges' points.
    if let Some(spec) = spacearm_sim::source::read_text(&args.file)
        .ok()
        .and_then(|text| toml::from_str::<SweepSpec>(&text).ok())
    {
        check_runs(&spec, args.max_runs).map_err(|e| e.context(args.file.display()))?;
    }
    let (spec, base) = load_sweep(&args.file)?;
    let sweep = Sweep::new(&spec, base)
        .map_err(|e| match e {
            SweepError::Input(e) => SweepError::Input(e.context(args.file.display())),
            other => other,
        })
        .map_err(sweep_error)?;
    let out_dir = check_out(&args.out, &[&args.file])?;
    let header = sweep.header(args.shard);
    let (journal, done) = open_journal(
        &out_dir,
        &header,
        JournalUse {
            what: "sweep",
            resume: args.resume,
            fresh: args.fresh,
        },
        |path, header| Journal::resume(path, header, sweep.plans()).map_err(journal_error),
    )?;
    let journal_path = journal.path().to_path_buf();
    let wanted: Vec<usize> = match args.shard {
        Some(shard) => shard.runs(sweep.len()).collect(),
        None => (0..sweep.len()).collect(),
    };
    let have: HashSet<usize> = done.iter().map(|r| r.run).collect();
    let todo: Vec<usize> = wanted
        .iter()
        .copied()
        .filter(|k| !have.contains(k))
        .collect();
    if !args.quiet && args.resume && !done.is_empty() {
        writeln!(
            out,
            "resuming from {}: {} of {} run(s) done, {} to run",
            journal_path.display(),
            done.len(),
            wanted.len(),
            todo.len()
        )?;
    }
    let bar = progress_bar(args.quiet, todo.len());
    let on_done = |row: &RunRow| -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
        journal.append(row)?;
        bar.inc(1);
        Ok(())
    };
    let new_rows = run_runs(&sweep, &todo, args.jobs, &on_done).map_err(sweep_error)?;
    bar.finish_and_clear();
    let resumed = done.len();
    let mut rows = done;
    rows.extend(new_rows);
    rows.sort_by_key(|r| r.run);
    let what = match args.shard {
        None => write_tables(&sweep.result(rows.clone()), &out_dir, args.no_plots)?,
        Some(shard) => {
            write_shard(&out_dir, &header, &rows)
                .with_context(|| format!("writing the shard to {}", out_dir.display()))?;
            format!(
                "shard {shard}: rows in {}/{SHARD_FILE}, for `spacearm sweep-merge`",
                out_dir.display()
            )
        }
    };
    // The final output is in place: only now may the journal go.
    journal
        .remove()
        .context("the output is complete, but its journal could not be removed")?;
    finish_sweep(&rows, resumed, start, &what, args.quiet, out)
}

/// How a command uses the journal beside its `--out`: what it is (`sweep`, `tune`, for
/// messages) and its `--resume` and `--fresh` flags.
pub(crate) struct JournalUse {
    /// `sweep` or `tune`.
    pub what: &'static str,
    /// `--resume`.
    pub resume: bool,
    /// `--fresh`.
    pub fresh: bool,
}

/// Opens the journal beside `out_dir` (`DIR.journal`, [`Journal::open_beside`]): discards it
/// with `--fresh`, refuses a left-over one without `--resume` (exit 2, saying what to do),
/// resumes it with `resume`, or starts a new one with `header`. Returns it with the runs it
/// already holds.
pub(crate) fn open_journal(
    out_dir: &Path, header: &RowsHeader, how: JournalUse,
    resume: impl FnOnce(&Path, &RowsHeader) -> Result<(Journal, Vec<RunRow>)>,
) -> Result<(Journal, Vec<RunRow>)> {
    let options = JournalOptions {
        what: how.what,
        resume: how.resume,
        fresh: how.fresh,
        out_spelled: "--out",
        resume_spelled: "rerun with --resume",
        fresh_spelled: "with --fresh",
    };
    match Journal::open_beside(out_dir, header, &options) {
        Ok(JournalOpened::New(journal)) => Ok((journal, Vec::new())),
        Ok(JournalOpened::Resume(path)) => resume(&path, header),
        Err(OpenError::Refused(e)) => Err(e.into()),
        Err(OpenError::Record(e)) => Err(e.into()),
    }
}

/// Refuses a sweep of more than `max_runs` runs before anything is planned, naming the keys and
/// their sizes (a grid) or `runs` (Monte Carlo), the total and the limit.
fn check_runs(spec: &SweepSpec, max_runs: usize) -> Result<(), InputError> {
    // The advice names the sweep's own size, which is always above the limit (and so at
    // least 1, a value --max-runs takes).
    let raise = |needed: Option<usize>| match needed {
        Some(n) => format!(
            "the limit is --max-runs = {max_runs}; give --max-runs {n} (or more) to run it anyway"
        ),
        None => format!(
            "the limit is --max-runs = {max_runs}, and no --max-runs (a whole number of runs, 1 \
             or more, up to {}) admits a sweep this large",
            usize::MAX
        ),
    };
    match spec.mode {
        SweepMode::MonteCarlo => match spec.runs {
            Some(runs) if runs > max_runs => Err(InputError::new(format!(
                "runs = {runs}: a Monte Carlo sweep of more than {max_runs} runs; {}",
                raise(Some(runs))
            ))),
            _ => Ok(()),
        },
        SweepMode::Grid => {
            let axes: Vec<(String, usize)> = spec
                .parameters
                .iter()
                .map(|p| {
                    let n = match (&p.values, &p.range) {
                        (Some(v), _) => v.len(),
                        (None, Some(r)) => r.steps,
                        (None, None) => 1,
                    };
                    (p.key.clone(), n)
                })
                .collect();
            let total = axes
                .iter()
                .try_fold(1usize, |acc, (_, n)| acc.checked_mul((*n).max(1)));
            if total.is_some_and(|t| t <= max_runs) {
                return Ok(());
            }
            let sizes: Vec<String> = axes
                .iter()
                .take(8)
                .map(|(k, n)| format!("parameters `{}`: {n} values", shorten(k)))
                .collect();
            let advice = raise(total);
            let total = total.map_or_else(|| "more than 2^64".to_string(), |t| t.to_string());
            Err(InputError::new(format!(
                "the grid has {total} runs ({}{}), more than {max_runs}; {advice}",
                sizes.join(" × "),
                if axes.len() > 8 { " × …" } else { "" }
            )))
        }
    }
}

/// `spacearm sweep-merge`: checks the shards and writes the whole sweep's tables.
pub fn sweep_merge(args: &SweepMergeArgs, out: &mut impl Write) -> Result<u8> {
    let start = Instant::now();
    let shards = args
        .shards
        .iter()
        .map(|p| read_shard(p))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| InputError::new(format!("reading the shards: {e}")))?;
    let inputs: Vec<&Path> = args.shards.iter().map(|p| p.as_path()).collect();
    let out_dir = check_out(&args.out, &inputs)?;
    let result =
        merge_shards(&shards).map_err(|e| InputError::new(format!("nothing written: {e}")))?;
    let what = format!(
        "merged {} shard(s); {}",
        shards.len(),
        write_tables(&result, &out_dir, args.no_plots)?
    );
    finish_sweep(&result.rows, 0, start, &what, args.quiet, out)
}

/// Writes a sweep's tables and (unless `no_plots`) its figures into `out`, atomically; returns
/// what was written, for the closing line.
fn write_tables(result: &SweepResult, out: &Path, no_plots: bool) -> Result<String> {
    spacearm_report::sweep_figures::write_sweep_folder(result, out, !no_plots)?;
    Ok(format!(
        "tables in {}/ (runs.csv, runs.parquet, summary.csv, summary.json{})",
        out.display(),
        if no_plots { "" } else { ", figures/" }
    ))
}

fn progress_bar(quiet: bool, runs: usize) -> ProgressBar {
    if !quiet && std::io::stderr().is_terminal() {
        ProgressBar::new(runs as u64).with_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        )
    } else {
        ProgressBar::hidden()
    }
}

/// Prints what a sweep did (`resumed` of its rows came from the journal) and returns its exit
/// status: 1 when every run failed.
fn finish_sweep(
    rows: &[RunRow], resumed: usize, start: Instant, what: &str, quiet: bool, out: &mut impl Write,
) -> Result<u8> {
    let ok = rows.iter().filter(|r| r.status == "ok").count();
    if !quiet {
        let from_journal = if resumed > 0 {
            format!(" ({resumed} from the journal)")
        } else {
            String::new()
        };
        writeln!(
            out,
            "{} runs{from_journal} in {:.2} s: {ok} ok, {} failed; {what}",
            rows.len(),
            start.elapsed().as_secs_f64(),
            rows.len() - ok,
        )?;
        for r in rows.iter().filter(|r| r.status != "ok").take(10) {
            writeln!(out, "  run {} {}: {}", r.run, r.status, r.error)?;
        }
    }
    if !rows.is_empty() && ok == 0 {
        eprintln!(
            "spacearm: every run failed ({} of {}); the results were written all the same",
            rows.len(),
            rows.len()
        );
        return Ok(EXIT_FAILURE);
    }
    Ok(0)
}

/// A sweep error as an error chain whose bad-input part maps to exit status 2.
fn sweep_error(e: SweepError) -> anyhow::Error {
    match e {
        SweepError::Input(e) => e.into(),
        other => other.into(),
    }
}

/// A journal that cannot be resumed: another sweep's or damaged is bad input (exit 2), an I/O
/// failure is not.
pub(crate) fn journal_error(e: RecordError) -> anyhow::Error {
    match e {
        RecordError::Io { .. } => e.into(),
        other => InputError::new(format!(
            "{other}; to discard the journal and start over, rerun with --fresh"
        ))
        .into(),
    }
}

/// `spacearm replay`: the replay page of an existing result folder.
pub fn replay(args: &ReplayArgs, out: &mut impl Write) -> Result<u8> {
    let (scenario, series) = read_result_folder(&args.dir)?;
    let runs: Vec<ReplayRun<'_>> = series
        .iter()
        .map(|(label, series)| ReplayRun { label, series })
        .collect();
    let path = match &args.out {
        Some(p) => p.clone(),
        None => {
            let page = args.dir.join(spacearm_report::REPLAY_PAGE);
            if let Some(plots) = page.parent() {
                std::fs::create_dir_all(plots)
                    .with_context(|| format!("creating {}", plots.display()))?;
            }
            page
        }
    };
    write_replay(&scenario, &runs, &path)?;
    writeln!(out, "wrote {}", path.display())?;
    Ok(0)
}

/// `spacearm reproduce`.
pub fn reproduce(args: &ReproduceArgs, out: &mut impl Write) -> Result<u8> {
    let out_dir = check_out(&args.out, &[])?;
    let options = spacearm_report::Options {
        duration: args.duration,
        jobs: args.jobs,
        no_sensitivity: args.no_sensitivity,
        no_robustness: args.no_robustness,
        no_tuning: args.no_tuning,
        tuning_budget: args.tuning_budget,
        quiet: args.quiet,
        record_every: args.record_every,
    };
    let report = spacearm_report::reproduce(&out_dir, &options, out)?;
    if !report.stopped.is_empty() {
        eprintln!(
            "spacearm: run(s) stopped early: {}",
            report.stopped.join(", ")
        );
        return Ok(EXIT_FAILURE);
    }
    Ok(0)
}
