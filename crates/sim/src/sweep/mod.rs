//! Sweeps: a sweep file ([`SweepSpec`], in [`plan`]) names a scenario and the keys to vary over a
//! grid or by seeded Monte Carlo draws; [`run_sweep`] runs every planned run in parallel, records
//! failures instead of stopping, and [`write_sweep`] writes the tables atomically.
//!
//! Output files:
//! - `runs.csv`, `runs.parquet`: one row per run: `run`, `status` (`ok`, `stopped`, `invalid`),
//!   `error`, one column per swept key, then `<label>.<metric><i>` for every controller label
//!   and coordinate of the base scenario;
//! - `summary.csv`: per metric column, over the runs that produced it: count, mean, std, min,
//!   p5, p50, p95, max;
//! - `summary.json`: the same plus the failures with their errors.

pub mod plan;
mod tables;

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;
use toml::{Table, Value};

use crate::error::InputError;
use crate::metrics::Metric;
use crate::overrides::apply_all;
use crate::run::run_controller;
use crate::source::{check_tree, scenario_tree};

pub use plan::{Distribution, Parameter, Range, RunPlan, Scale, SweepMode, SweepSpec};
pub use tables::{SweepWriteError, write_sweep};

/// Why a sweep could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The sweep file, its scenario or a swept key is invalid (the message names the key).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The worker threads could not be started.
    #[error("starting the worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
}

/// Called once per finished run, from the worker thread that ran it (for progress bars).
pub type OnRunDone<'a> = &'a (dyn Fn() + Sync);

/// The result of one run of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunRow {
    /// Run number.
    pub run: usize,
    /// `ok`, `stopped` (a controller stopped early) or `invalid` (the drawn scenario failed validation).
    pub status: &'static str,
    /// The error, if any.
    pub error: String,
    /// The swept values.
    #[serde(skip)]
    pub swept: Vec<Value>,
    /// One value per metric column (`None`: not available for this run).
    #[serde(skip)]
    pub metrics: Vec<Option<f64>>,
}

/// Statistics of one metric column over the runs that produced it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ColumnSummary {
    /// Column name.
    pub column: String,
    /// Number of runs with a value.
    pub count: usize,
    /// Mean.
    pub mean: Option<f64>,
    /// Sample standard deviation.
    pub std: Option<f64>,
    /// Minimum.
    pub min: Option<f64>,
    /// 5th percentile.
    pub p5: Option<f64>,
    /// Median.
    pub p50: Option<f64>,
    /// 95th percentile.
    pub p95: Option<f64>,
    /// Maximum.
    pub max: Option<f64>,
}

/// A finished sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepResult {
    /// Swept keys, in order.
    pub keys: Vec<String>,
    /// Metric column names.
    pub metric_columns: Vec<String>,
    /// One row per run.
    pub rows: Vec<RunRow>,
    /// Per-column statistics.
    pub summary: Vec<ColumnSummary>,
}

/// Linear-interpolation percentile of sorted data, `p` in `[0, 1]`.
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    match sorted.len() {
        0 => None,
        1 => Some(sorted[0]),
        n => {
            let x = p * (n - 1) as f64;
            let i = x.floor() as usize;
            let f = x - i as f64;
            Some(if i + 1 < n {
                sorted[i] * (1.0 - f) + sorted[i + 1] * f
            } else {
                sorted[n - 1]
            })
        }
    }
}

fn summarise(column: &str, values: &mut [f64]) -> ColumnSummary {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let mean = (n > 0).then(|| values.iter().sum::<f64>() / n as f64);
    let std = mean
        .filter(|_| n > 1)
        .map(|m| (values.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1) as f64).sqrt());
    ColumnSummary {
        column: column.to_string(),
        count: n,
        mean,
        std,
        min: values.first().copied(),
        p5: percentile(values, 0.05),
        p50: percentile(values, 0.5),
        p95: percentile(values, 0.95),
        max: values.last().copied(),
    }
}

fn run_one(base: &Table, plan: &RunPlan, labels: &[String], n: usize) -> RunRow {
    let swept: Vec<Value> = plan.swept.iter().map(|o| o.value.clone()).collect();
    let empty = vec![None; labels.len() * n * Metric::ALL.len()];
    let mut tree = base.clone();
    if let Err(e) = apply_all(&mut tree, &plan.swept) {
        return RunRow {
            run: plan.index,
            status: "invalid",
            error: e.to_string(),
            swept,
            metrics: empty,
        };
    }
    let scenario = match check_tree(tree, &format!("run {}", plan.index)) {
        Ok(s) => s,
        Err(e) => {
            return RunRow {
                run: plan.index,
                status: "invalid",
                error: e.to_string(),
                swept,
                metrics: empty,
            };
        }
    };
    let mut metrics = empty;
    let mut errors = Vec::new();
    // The run's controllers are separate tasks too: with two threads and an odd number of runs
    // left, the last run's controllers still run side by side (results come back in order).
    let outcomes: Vec<_> = (0..scenario.controllers().len())
        .into_par_iter()
        .map(|c| run_controller(&scenario, c))
        .collect();
    for (entry, outcome) in scenario.controllers().iter().zip(outcomes) {
        if let Some(stop) = &outcome.stop {
            errors.push(format!("{}: {stop}", entry.label));
        }
        let Some(slot) = labels.iter().position(|l| *l == entry.label) else {
            continue;
        };
        for cm in outcome
            .metrics
            .coordinates
            .iter()
            .filter(|cm| cm.coordinate < n)
        {
            for (m, metric) in Metric::ALL.into_iter().enumerate() {
                metrics[(slot * n + cm.coordinate) * Metric::ALL.len() + m] = metric.of(cm);
            }
        }
    }
    RunRow {
        run: plan.index,
        status: if errors.is_empty() { "ok" } else { "stopped" },
        error: errors.join("; "),
        swept,
        metrics,
    }
}

/// Resolves the sweep's scenario (a preset, or a file relative to the sweep file).
fn base_tree(spec: &SweepSpec, sweep_file: &Path) -> Result<Table, InputError> {
    let relative = sweep_file.parent().map(|d| d.join(&spec.scenario));
    match relative {
        Some(p) if crate::presets::preset(&spec.scenario).is_none() && p.exists() => {
            scenario_tree(&p.to_string_lossy())
        }
        _ => scenario_tree(&spec.scenario),
    }
}

/// Reads a sweep file and resolves its scenario: the spec and the scenario's TOML tree.
pub fn load_sweep(file: &Path) -> Result<(SweepSpec, Table), InputError> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| InputError::new(format!("could not read {}: {e}", file.display())))?;
    let spec = SweepSpec::from_toml(&text).map_err(|e| e.context(file.display().to_string()))?;
    let base = base_tree(&spec, file)?;
    Ok((spec, base))
}

/// Plans and runs a sweep file on `jobs` threads (all cores if `None`).
pub fn run_sweep(
    file: &Path,
    jobs: Option<usize>,
    on_done: OnRunDone<'_>,
) -> Result<SweepResult, SweepError> {
    let (spec, base) = load_sweep(file)?;
    run_sweep_spec(&spec, base, jobs, on_done).map_err(|e| match e {
        SweepError::Input(e) => SweepError::Input(e.context(file.display())),
        other => other,
    })
}

/// Runs an in-memory sweep over `base` (a scenario TOML tree, e.g. from
/// [`scenario_tree`]): applies the spec's fixed `[set]` overrides, plans it and runs it on
/// `jobs` threads. `spec.scenario` is used only to name the scenario in messages.
pub fn run_sweep_spec(
    spec: &SweepSpec,
    mut base: Table,
    jobs: Option<usize>,
    on_done: OnRunDone<'_>,
) -> Result<SweepResult, SweepError> {
    apply_all(&mut base, &spec.fixed_overrides())
        .map_err(|e| InputError::new(format!("[set]: {e}")))?;
    let plan = spec.plan()?;
    let keys = spec.parameters.iter().map(|p| p.key.clone()).collect();
    run_sweep_plans(&base, &spec.scenario, keys, &plan, jobs, on_done)
}

/// Runs planned runs over `base`: `keys` names the swept keys, and every plan's `swept`
/// overrides must list exactly those keys in that order (a one-factor-at-a-time study whose
/// levels change two keys together, say `sim.dt` and `sim.control_period`, builds its plans
/// by hand and comes here).
pub fn run_sweep_plans(
    base: &Table,
    origin: &str,
    keys: Vec<String>,
    plan: &[RunPlan],
    jobs: Option<usize>,
    on_done: OnRunDone<'_>,
) -> Result<SweepResult, SweepError> {
    let checked = check_tree(base.clone(), origin)?;
    // A key that cannot be applied, or that names no scenario setting (a misspelling such as
    // `nominal.kapa`), is a mistake in the sweep, not a failed run: check them all on the first
    // run's values. A value that breaks a rule only fails its own run.
    if let Some(first) = plan.first() {
        let mut probe = base.clone();
        apply_all(&mut probe, &first.swept)
            .map_err(|e| InputError::new(format!("{origin}: parameters: {e}")))?;
        crate::scenario::Scenario::from_toml_table(probe).map_err(|e| {
            InputError::new(format!(
                "{origin}: parameters: the swept keys do not fit the scenario ({}): {e}",
                first
                    .swept
                    .iter()
                    .map(|o| o.key.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
    }
    let labels: Vec<String> = checked
        .controllers()
        .iter()
        .map(|c| c.label.clone())
        .collect();
    let n = checked.n();
    let mut metric_columns = Vec::new();
    for label in &labels {
        for i in 0..n {
            for metric in Metric::ALL {
                metric_columns.push(format!("{label}.{}{i}", metric.name()));
            }
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()?;
    let rows: Vec<RunRow> = pool.install(|| {
        plan.par_iter()
            .map(|p| {
                let row = run_one(base, p, &labels, n);
                on_done();
                row
            })
            .collect()
    });
    let summary = metric_columns
        .iter()
        .enumerate()
        .map(|(c, name)| {
            let mut values: Vec<f64> = rows
                .iter()
                .filter_map(|r| r.metrics[c])
                .filter(|v| v.is_finite())
                .collect();
            summarise(name, &mut values)
        })
        .collect();
    Ok(SweepResult {
        keys,
        metric_columns,
        rows,
        summary,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&v, 0.5), Some(3.0));
        assert_eq!(percentile(&v, 0.0), Some(1.0));
        assert_eq!(percentile(&v, 1.0), Some(5.0));
        assert!((percentile(&v, 0.05).unwrap() - 1.2).abs() < 1e-12);
        assert_eq!(percentile(&[], 0.5), None);
        let mut w = vec![2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        let s = summarise("x", &mut w);
        assert_eq!(s.mean, Some(5.0));
        assert!((s.std.unwrap() - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
    }
}
