//! # spacearm-report
//!
//! The reproduction of Mei et al. (2026) and every figure of spacearm, as a library: the
//! `spacearm` binary's `reproduce`, `run` and `sweep` commands and the Python package call it.
//!
//! - **Figures** ([`plots`]): one [`plots::Figure`] API (panels of lines, box plots or heatmap
//!   cells, drawn with plotters and the bundled DejaVu Sans font) for every figure:
//!   a run's standard plots ([`figures`], [`spatial_figures`], [`task_figures`]), a sweep's box
//!   plots, CDFs, line plots and heatmaps ([`sweep_figures`]) and the report's sensitivity charts.
//! - **The report**: `reproduce` runs every case of the repository's `docs/SPEC.md` §6 (Cases 1
//!   and 2 under both readings of the paper's reference, §2.3), rebuilds the paper's Tables 2, 3,
//!   4, 6, 7, 8 with ours beside them, gives a verdict per claim, draws Figs. 3–16, a sensitivity
//!   grid, a robustness study and a tuning study, and lists the choices where this differs from the paper, as one
//!   HTML page (`index.html`, opens from disk), `report.md`, CSV tables and every case's ordinary
//!   result folder.
//!
//! Layout of the report's output directory:
//!
//! ```text
//! index.html  report.md
//! tables/     table2.csv … table8.csv, table*-improvements.csv, claims.csv, sensitivity.csv
//! figures/    fig03-error.svg … fig16-torque.svg, sensitivity-*.svg
//! cases/      <case>/ as written by `spacearm run <preset> --out …` (see [`CASES`]); only
//!             case3/ (see [`REPLAY_CASE`]) has the 3D replay page, plots/replay.html
//! sensitivity/<factor>/ runs.csv, runs.parquet, summary.csv, summary.json (the sweep tables)
//! robustness/ the robustness study's sweep tables and figures/ (see [`robustness`])
//! tuning/     the tuning study's evaluations, validation, best.toml and figures/ (see [`tuning`])
//! ```
//!
//! The seams: [`reproduce`] only orchestrates (check the inputs, run the cases with progress
//! logging, run the [`sensitivity`] grid, the [`robustness`] and the [`tuning`] studies, build,
//! write). [`build()`]
//! is a pure function from the cases' outcomes and the sensitivity results to a [`Report`] value
//! (tables, claims, findings, figures as SVG text, prose about our settings from [`settings`],
//! read from the scenarios' typed configurations); [`write()`] puts that value on disk
//! atomically, with [`render`] turning it into HTML and Markdown. The paper's cases, every paper
//! number and the list of its figures live in [`paper`].

pub mod build;
pub mod case2;
pub mod central;
pub mod compare;
pub mod conditioning;
pub mod document;
pub mod figures;
pub mod metric;
pub mod paper;
pub mod plots;
pub mod readings;
pub mod render;
pub mod replay;
pub mod robustness;
pub mod sensitivity;
pub mod settings;
pub mod spatial_figures;
pub mod sweep_figures;
pub mod task_figures;
pub mod tune_figures;
pub mod tuning;
pub mod write;

use std::io::Write;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use rayon::prelude::*;
use spacearm_sim::run::run_scenario;
use spacearm_sim::scenario::CheckedScenario;
use toml::Value;

use spacearm_sim::InputError;
use spacearm_sim::metrics::default_window;
use spacearm_sim::overrides::{Override, apply_all};
use spacearm_sim::source::{check_tree, scenario_tree};

pub use build::{Case, Inputs, build};
pub use document::{FigureEntry, Report, Section};
pub use paper::{CASES, CaseDef, PAPER, case_def};
pub use write::write;

/// The case whose folder gets the 3D replay page ([`replay`]), linked from `index.html`: Case 3,
/// both controllers.
pub const REPLAY_CASE: &str = "case3";

/// Where a result folder keeps its replay page.
pub const REPLAY_PAGE: &str = "plots/replay.html";

/// Options of `spacearm reproduce`.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Override every case's duration (s); the metric window follows (see [`default_window`]).
    pub duration: Option<f64>,
    /// Worker threads (all cores if `None`).
    pub jobs: Option<usize>,
    /// Skip the sensitivity grid.
    pub no_sensitivity: bool,
    /// Skip the robustness study.
    pub no_robustness: bool,
    /// Skip the tuning study.
    pub no_tuning: bool,
    /// The tuning study's budget in evaluations (default [`tuning::BUDGET`]; at least 1).
    pub tuning_budget: Option<usize>,
    /// Print only errors.
    pub quiet: bool,
    /// Write every K-th control sample into the cases' result folders (default
    /// [`RECORD_EVERY`]; a whole multiple of the presets' own `record.every`). The runs, their
    /// metrics and the figures keep the presets' rate whatever K is.
    pub record_every: Option<u64>,
}

/// The cases' folders' default recording interval in control samples: one row per 20 ms at
/// the paper's 1e-4 s control period, which keeps the report folder small (`--record-every 10`
/// writes the presets' own 1 ms, as `spacearm run` does).
pub const RECORD_EVERY: u64 = 200;

/// The `--set` overrides that `--duration` stands for.
pub fn duration_overrides(duration: Option<f64>) -> Vec<Override> {
    let Some(t) = duration else {
        return Vec::new();
    };
    let [a, b] = default_window(t);
    vec![
        Override {
            key: "sim.duration".into(),
            value: Value::Float(t),
        },
        Override {
            key: "metrics.window".into(),
            value: Value::Array(vec![Value::Float(a), Value::Float(b)]),
        },
    ]
}

/// The command that reproduces one case (by its name, see [`CASES`]) alone.
pub fn run_command(name: &str, duration: Option<f64>) -> String {
    let (preset, overrides) =
        case_def(name).map_or((name, Vec::new()), |c| (c.preset, c.overrides()));
    let mut cmd = format!("spacearm run {preset} --out out/{name}");
    for o in overrides {
        cmd.push_str(&format!(
            " --set {}={}",
            o.key,
            o.value.as_str().unwrap_or_default()
        ));
    }
    if let Some(t) = duration {
        let [a, b] = default_window(t);
        cmd.push_str(&format!(
            " --set sim.duration={t} --set metrics.window=[{a},{b}]"
        ));
    }
    cmd
}

/// Checks the options and loads every case's scenario with the `--duration` overrides (with
/// the tree it was checked from).
fn scenarios(opts: &Options) -> Result<Vec<(CaseDef, toml::Table, CheckedScenario)>> {
    if let Some(t) = opts.duration {
        if !(t.is_finite() && t > 0.0) {
            return Err(InputError::new(format!(
                "--duration {t}: expected a positive number of seconds"
            ))
            .into());
        }
    }
    if opts.tuning_budget == Some(0) {
        return Err(InputError::new(
            "--tuning-budget 0: expected at least 1 evaluation (the paper's gains)",
        )
        .into());
    }
    let every = opts.record_every.unwrap_or(RECORD_EVERY);
    let overrides = duration_overrides(opts.duration);
    let mut scenarios = Vec::new();
    for def in CASES {
        let mut tree = scenario_tree(def.preset)?;
        apply_all(&mut tree, &def.overrides())
            .and_then(|()| apply_all(&mut tree, &overrides))
            .map_err(|e| InputError::new(format!("{}: {e:#}", def.name)))?;
        let scenario = check_tree(tree.clone(), def.name)?;
        let own = scenario.record_every();
        if every == 0 || every % own != 0 {
            return Err(InputError::new(format!(
                "--record-every {every}: expected a whole multiple of {}'s record.every = {own} \
                 control samples (for every sample, run the case alone with `spacearm run`)",
                def.name
            ))
            .into());
        }
        scenarios.push((def, tree, scenario));
    }
    Ok(scenarios)
}

/// Runs the cases and their ensemble ([`conditioning`]) in parallel on `jobs` threads, logging
/// each case as it finishes and the ensemble when it has.
fn run_cases(
    scenarios: Vec<(CaseDef, toml::Table, CheckedScenario)>, opts: &Options,
) -> Result<(Vec<Case>, Vec<conditioning::Member>)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.unwrap_or(0))
        .build()
        .context("starting the worker threads")?;
    let plan = conditioning::Plan::of(&scenarios)?;
    let scenarios: Vec<(CaseDef, CheckedScenario)> =
        scenarios.into_iter().map(|(d, _, s)| (d, s)).collect();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let ensemble = || {
        let t0 = Instant::now();
        let members = plan.run();
        if !opts.quiet {
            eprintln!(
                "  ensemble: {} runs in {:.2} s",
                plan.runs(),
                t0.elapsed().as_secs_f64()
            );
        }
        members
    };
    let cases = || {
        scenarios
            .into_par_iter()
            .map(|(def, scenario)| {
                let t0 = Instant::now();
                let outcome = run_scenario(&scenario);
                let wall_time = t0.elapsed().as_secs_f64();
                let k = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
                if !opts.quiet {
                    eprintln!(
                        "  [{k}/{}] {}: {} controller(s) in {wall_time:.2} s",
                        CASES.len(),
                        def.name,
                        outcome.runs.len(),
                    );
                }
                Case {
                    def,
                    scenario,
                    outcome,
                    wall_time,
                }
            })
            .collect()
    };
    Ok(pool.install(|| rayon::join(cases, ensemble)))
}

/// Runs the sensitivity grid over the Case 3 preset (with the `--duration` overrides).
fn run_sensitivity(opts: &Options) -> Result<Vec<sensitivity::FactorResult>> {
    let mut base = scenario_tree(build::SENSITIVITY_PRESET)?;
    apply_all(&mut base, &duration_overrides(opts.duration))
        .map_err(|e| InputError::new(format!("{e:#}")))?;
    let t0 = Instant::now();
    let r = sensitivity::run(&base, sensitivity::default_factors(), opts.jobs)?;
    if !opts.quiet {
        eprintln!(
            "  sensitivity: {} runs in {:.2} s",
            r.iter().map(|f| f.sweep.rows.len()).sum::<usize>(),
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(r)
}

/// Runs the robustness study (with the `--duration` overrides).
fn run_robustness(opts: &Options) -> Result<robustness::Study> {
    let t0 = Instant::now();
    let study = robustness::run(&duration_overrides(opts.duration), opts.jobs)?;
    if !opts.quiet {
        eprintln!(
            "  robustness: {} runs in {:.2} s",
            study.sweep.rows.len(),
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(study)
}

/// Runs the tuning study (with the `--duration` overrides).
fn run_tuning(opts: &Options) -> Result<tuning::Study> {
    let budget = opts.tuning_budget.unwrap_or(tuning::BUDGET);
    let study = tuning::run(&duration_overrides(opts.duration), budget, opts.jobs)?;
    if !opts.quiet {
        eprintln!(
            "  tuning: {} evaluations of {} runs, then {} validation runs, in {:.2} s",
            study.result.evaluations.len(),
            study.result.draws,
            study
                .result
                .validation
                .as_ref()
                .map_or(0, |v| 2 * v.start_draws.len()),
            study.wall_time
        );
    }
    Ok(study)
}

/// The studies that run after the cases, as the log's first line names them.
fn studies_named(opts: &Options) -> String {
    let named: Vec<&str> = [
        (!opts.no_sensitivity, "the sensitivity grid"),
        (!opts.no_robustness, "the robustness study"),
        (!opts.no_tuning, "the tuning study"),
    ]
    .into_iter()
    .filter_map(|(on, name)| on.then_some(name))
    .collect();
    match named.as_slice() {
        [] => String::new(),
        [one] => format!(", then {one}"),
        [init @ .., last] => format!(", then {} and {last}", init.join(", ")),
    }
}

/// Runs everything and writes the report into `out_dir`; returns the report written. Runs that
/// stopped early are listed in its [`Report::stopped`] (the report is written all the same).
/// Bad options or an `out_dir` that holds something other than an earlier report are
/// [`InputError`]s in the error's chain.
pub fn reproduce(out_dir: &Path, opts: &Options, log: &mut impl Write) -> Result<Report> {
    let scenarios = scenarios(opts)?;
    if !opts.quiet {
        writeln!(
            log,
            "reproducing Mei et al. 2026: {} cases{}{}",
            CASES.len(),
            opts.duration
                .map_or(String::new(), |t| format!(" at {t} s")),
            studies_named(opts)
        )?;
    }
    let start = Instant::now();
    let (cases, ensemble) = run_cases(scenarios, opts)?;
    let sensitivity = if opts.no_sensitivity {
        None
    } else {
        Some(run_sensitivity(opts)?)
    };
    let robustness = if opts.no_robustness {
        None
    } else {
        Some(run_robustness(opts)?)
    };
    let tuning = if opts.no_tuning {
        None
    } else {
        Some(run_tuning(opts)?)
    };
    let input = Inputs {
        cases: &cases,
        sensitivity: sensitivity.as_deref(),
        robustness: robustness.as_ref(),
        tuning: tuning.as_ref(),
        duration: opts.duration,
        record_every: opts.record_every.unwrap_or(RECORD_EVERY),
        wall_time: start.elapsed().as_secs_f64(),
        ensemble: &ensemble,
    };
    let report = build(&input)?;
    write(&report, &input, out_dir)?;
    if !opts.quiet {
        writeln!(
            log,
            "done in {:.1} s: claims under the default reading: {}; open {}",
            start.elapsed().as_secs_f64(),
            report.verdict_counts(),
            out_dir.join("index.html").display()
        )?;
    }
    Ok(report)
}
