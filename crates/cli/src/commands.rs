//! The subcommands, each a thin layer over library calls.

use std::io::{IsTerminal, Write};
use std::time::Instant;

use anyhow::{Context, Result};
use spacearm_sim::metrics::Metric;
use spacearm_sim::output::write_results_with;
use spacearm_sim::presets;
use spacearm_sim::run::{ScenarioOutcome, run_scenario};

use crate::args::{ReproduceArgs, RunArgs, ShowArgs, SweepArgs};
use crate::error::EXIT_FAILURE;
use crate::figures::{run_status, write_figures};
use crate::plots::ImageFormat;
use crate::show::commented_toml;
use indicatif::{ProgressBar, ProgressStyle};
use spacearm_sim::source::load;
use spacearm_sim::sweep::{SweepError, write_sweep};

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
    write_results_with(&outcome, &args.out, |dir| {
        let plots = dir.join("plots");
        if !formats.is_empty() {
            std::fs::create_dir_all(&plots)?;
        }
        for &format in formats {
            write_figures(&outcome, &plots, format).map_err(|e| format!("{e:#}"))?;
        }
        Ok(())
    })
    .with_context(|| format!("writing results to {}", args.out.display()))?;
    let stopped = outcome.runs.iter().filter(|r| r.stop.is_some()).count();
    if !args.quiet {
        print_summary(&outcome, out)?;
        writeln!(
            out,
            "simulated in {:.2} s; results in {}/ (summary.csv, <label>/timeseries.csv|.parquet, metrics.json{})",
            simulated.as_secs_f64(),
            args.out.display(),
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

/// `spacearm sweep`.
pub fn sweep(args: &SweepArgs, out: &mut impl Write) -> Result<u8> {
    let start = Instant::now();
    let bar = if !args.quiet && std::io::stderr().is_terminal() {
        ProgressBar::new(0).with_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        )
    } else {
        ProgressBar::hidden()
    };
    let (spec, base) = spacearm_sim::sweep::load_sweep(&args.file)?;
    bar.set_length(spec.plan().map_or(0, |p| p.len() as u64));
    let result = spacearm_sim::sweep::run_sweep_spec(&spec, base, args.jobs, &|| bar.inc(1))
        .map_err(|e| sweep_error(e, &args.file))?;
    bar.finish_and_clear();
    write_sweep(&result, &args.out)?;
    let ok = result.rows.iter().filter(|r| r.status == "ok").count();
    if !args.quiet {
        writeln!(
            out,
            "{} runs in {:.2} s: {ok} ok, {} failed; tables in {}/ (runs.csv, runs.parquet, summary.csv, summary.json)",
            result.rows.len(),
            start.elapsed().as_secs_f64(),
            result.rows.len() - ok,
            args.out.display()
        )?;
        for r in result.rows.iter().filter(|r| r.status != "ok").take(10) {
            writeln!(out, "  run {} {}: {}", r.run, r.status, r.error)?;
        }
    }
    Ok(0)
}

/// A sweep error as an error chain whose bad-input part maps to exit status 2.
fn sweep_error(e: SweepError, file: &std::path::Path) -> anyhow::Error {
    match e {
        SweepError::Input(e) => e.context(file.display()).into(),
        other => other.into(),
    }
}

/// `spacearm reproduce`.
pub fn reproduce(args: &ReproduceArgs, out: &mut impl Write) -> Result<u8> {
    let options = crate::report::Options {
        duration: args.duration,
        jobs: args.jobs,
        no_sensitivity: args.no_sensitivity,
        quiet: args.quiet,
    };
    crate::report::reproduce(&args.out, &options, out)
}
