//! Running a sweep: every planned run in parallel, failures recorded, tables written atomically.
//!
//! Output files:
//! - `runs.csv`, `runs.parquet`: one row per run: `run`, `status` (`ok`, `stopped`, `invalid`),
//!   `error`, one column per swept key, then `<label>.<metric><i>` for every controller label
//!   and coordinate of the base scenario;
//! - `summary.csv`: per metric column, over the runs that produced it: count, mean, std, min,
//!   p5, p50, p95, max;
//! - `summary.json`: the same plus the failures with their errors.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use spacearm_sim::metrics::CoordinateMetrics;
use spacearm_sim::run::run_controller;
use toml::{Table, Value};

use crate::error::InputError;
use crate::overrides::apply_all;
use crate::source::{check_tree, scenario_tree};
use crate::sweep_plan::{RunPlan, SweepSpec};

/// Reads one metric of one coordinate.
pub type MetricGetter = fn(&CoordinateMetrics) -> Option<f64>;

/// The metrics tabulated per controller and coordinate, as (column stem, getter).
pub const METRICS: [(&str, MetricGetter); 9] = [
    ("convergence_time", |m| m.convergence_time),
    ("mean_error", |m| m.mean_error),
    ("rmse", |m| m.rmse),
    ("iae", |m| m.iae),
    ("itae", |m| m.itae),
    ("energy", |m| Some(m.energy)),
    ("smoothness", |m| Some(m.smoothness)),
    ("peak_torque", |m| Some(m.peak_torque)),
    ("torque_variation", |m| Some(m.torque_variation)),
];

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
    let empty = vec![None; labels.len() * n * METRICS.len()];
    let mut tree = base.clone();
    if let Err(e) = apply_all(&mut tree, &plan.swept) {
        return RunRow {
            run: plan.index,
            status: "invalid",
            error: format!("{e:#}"),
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
            for (m, (_, get)) in METRICS.iter().enumerate() {
                metrics[(slot * n + cm.coordinate) * METRICS.len() + m] = get(cm);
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
        Some(p) if spacearm_sim::presets::preset(&spec.scenario).is_none() && p.exists() => {
            scenario_tree(&p.to_string_lossy())
        }
        _ => scenario_tree(&spec.scenario),
    }
}

/// Plans and runs a sweep file on `jobs` threads (all cores if `None`).
pub fn run_sweep(file: &Path, jobs: Option<usize>, progress: bool) -> Result<SweepResult> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| InputError::new(format!("could not read {}: {e}", file.display())))?;
    let spec = SweepSpec::from_toml(&text)
        .map_err(|e| InputError::new(format!("{}: {e:#}", file.display())))?;
    let base = base_tree(&spec, file)?;
    run_sweep_spec(&spec, base, jobs, progress).map_err(|e| e.context(file.display().to_string()))
}

/// Runs an in-memory sweep over `base` (a scenario TOML tree, e.g. from
/// [`scenario_tree`]): applies the spec's fixed `[set]` overrides, plans it and runs it on
/// `jobs` threads. `spec.scenario` is used only to name the scenario in messages.
pub fn run_sweep_spec(
    spec: &SweepSpec,
    mut base: Table,
    jobs: Option<usize>,
    progress: bool,
) -> Result<SweepResult> {
    apply_all(&mut base, &spec.fixed_overrides())
        .map_err(|e| InputError::new(format!("[set]: {e:#}")))?;
    let plan = spec.plan().map_err(|e| InputError::new(format!("{e:#}")))?;
    let keys = spec.parameters.iter().map(|p| p.key.clone()).collect();
    run_sweep_plans(&base, &spec.scenario, keys, &plan, jobs, progress)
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
    progress: bool,
) -> Result<SweepResult> {
    let checked = check_tree(base.clone(), origin)?;
    // A key that cannot be applied is a mistake in the sweep, not a failed run: check them all.
    if let Some(first) = plan.first() {
        let mut probe = base.clone();
        apply_all(&mut probe, &first.swept)
            .map_err(|e| InputError::new(format!("{origin}: parameters: {e:#}")))?;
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
            for (name, _) in METRICS {
                metric_columns.push(format!("{label}.{name}{i}"));
            }
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .context("starting the worker threads")?;
    let bar = if progress {
        ProgressBar::new(plan.len() as u64).with_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        )
    } else {
        ProgressBar::hidden()
    };
    let rows: Vec<RunRow> = pool.install(|| {
        plan.par_iter()
            .progress_with(bar.clone())
            .map(|p| run_one(base, p, &labels, n))
            .collect()
    });
    bar.finish_and_clear();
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

fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Float(f) => spacearm_sim::record::format_number(*f),
        other => other.to_string(),
    }
}

fn number(v: Option<f64>) -> String {
    v.map(spacearm_sim::record::format_number)
        .unwrap_or_default()
}

fn write_runs_csv(result: &SweepResult, path: &Path) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))?;
    let mut header = vec!["run".to_string(), "status".into(), "error".into()];
    header.extend(result.keys.iter().cloned());
    header.extend(result.metric_columns.iter().cloned());
    w.write_record(&header)?;
    for row in &result.rows {
        let mut rec = vec![
            row.run.to_string(),
            row.status.to_string(),
            row.error.clone(),
        ];
        rec.extend(row.swept.iter().map(value_text));
        rec.extend(row.metrics.iter().map(|v| number(*v)));
        w.write_record(&rec)?;
    }
    w.flush()?;
    Ok(())
}

fn write_runs_parquet(result: &SweepResult, path: &Path) -> Result<()> {
    let mut fields = vec![
        Field::new("run", DataType::UInt64, false),
        Field::new("status", DataType::Utf8, false),
        Field::new("error", DataType::Utf8, false),
    ];
    let mut columns: Vec<ArrayRef> = vec![
        Arc::new(UInt64Array::from_iter_values(
            result.rows.iter().map(|r| r.run as u64),
        )),
        Arc::new(StringArray::from_iter_values(
            result.rows.iter().map(|r| r.status),
        )),
        Arc::new(StringArray::from_iter_values(
            result.rows.iter().map(|r| r.error.as_str()),
        )),
    ];
    for (k, key) in result.keys.iter().enumerate() {
        let numeric = result
            .rows
            .iter()
            .all(|r| matches!(r.swept[k], Value::Float(_) | Value::Integer(_)));
        if numeric {
            fields.push(Field::new(key, DataType::Float64, false));
            columns.push(Arc::new(Float64Array::from_iter_values(
                result.rows.iter().map(|r| match r.swept[k] {
                    Value::Float(f) => f,
                    Value::Integer(i) => i as f64,
                    _ => f64::NAN,
                }),
            )));
        } else {
            fields.push(Field::new(key, DataType::Utf8, false));
            columns.push(Arc::new(StringArray::from_iter_values(
                result.rows.iter().map(|r| value_text(&r.swept[k])),
            )));
        }
    }
    for (c, name) in result.metric_columns.iter().enumerate() {
        fields.push(Field::new(name, DataType::Float64, true));
        columns.push(Arc::new(Float64Array::from(
            result.rows.iter().map(|r| r.metrics[c]).collect::<Vec<_>>(),
        )));
    }
    let batch = RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?;
    spacearm_sim::output::write_record_batch(&batch, path)?;
    Ok(())
}

fn write_summary(result: &SweepResult, dir: &Path) -> Result<()> {
    let path = dir.join("summary.csv");
    let mut w =
        csv::Writer::from_path(&path).with_context(|| format!("creating {}", path.display()))?;
    w.write_record([
        "column", "count", "mean", "std", "min", "p5", "p50", "p95", "max",
    ])?;
    for s in &result.summary {
        w.write_record([
            s.column.clone(),
            s.count.to_string(),
            number(s.mean),
            number(s.std),
            number(s.min),
            number(s.p5),
            number(s.p50),
            number(s.p95),
            number(s.max),
        ])?;
    }
    w.flush()?;
    #[derive(Serialize)]
    struct Failure<'a> {
        run: usize,
        status: &'a str,
        error: &'a str,
    }
    #[derive(Serialize)]
    struct Json<'a> {
        runs: usize,
        ok: usize,
        failures: Vec<Failure<'a>>,
        columns: &'a [ColumnSummary],
    }
    let json = Json {
        runs: result.rows.len(),
        ok: result.rows.iter().filter(|r| r.status == "ok").count(),
        failures: result
            .rows
            .iter()
            .filter(|r| r.status != "ok")
            .map(|r| Failure {
                run: r.run,
                status: r.status,
                error: &r.error,
            })
            .collect(),
        columns: &result.summary,
    };
    let path = dir.join("summary.json");
    std::fs::write(&path, serde_json::to_string_pretty(&json)? + "\n")
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

/// Writes the sweep's tables into `out`, atomically.
pub fn write_sweep(result: &SweepResult, out: &Path) -> Result<PathBuf> {
    spacearm_sim::output::write_dir_atomically(out, "runs.csv", |dir| {
        write_runs_csv(result, &dir.join("runs.csv"))?;
        write_runs_parquet(result, &dir.join("runs.parquet"))?;
        write_summary(result, dir)?;
        Ok(())
    })?;
    Ok(out.to_path_buf())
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
