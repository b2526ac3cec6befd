//! The writers of a run's result files: `scenario.toml`, `summary.csv`, and per controller
//! `timeseries.csv`, `timeseries.parquet` and `metrics.json` (the layout is in the
//! [module docs](super)).

use super::folder::create_folder;
use super::{OutputError, io};
use crate::limits::LimitMetrics;
use crate::metrics::{CoordinateMetrics, Metric, MetricSettings};
use crate::numbers::{NumberBuffer, format_optional};
use crate::record::TimeSeries;
use crate::run::{RunCounters, RunOutcome, ScenarioOutcome};
use crate::task_layer::TaskMetrics;
use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::properties::WriterProperties;
use serde::Serialize;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::Path;
use std::sync::Arc;

/// A buffered writer to a new file at `path`.
fn create(path: &Path) -> Result<BufWriter<File>, OutputError> {
    let file = File::create(path).map_err(io("creating", path))?;
    Ok(BufWriter::with_capacity(1 << 20, file))
}

fn csv_error(path: &Path) -> impl Fn(csv::Error) -> OutputError + Copy + '_ {
    move |source| OutputError::Csv {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes the files of `outcome` into an existing directory (not atomic by itself).
pub(super) fn write_tree(outcome: &ScenarioOutcome, root: &Path) -> Result<(), OutputError> {
    let path = root.join("scenario.toml");
    fs::write(&path, &outcome.scenario_toml).map_err(io("writing", &path))?;
    for file in &outcome.robot_files {
        let path = root.join(&file.copy);
        if let Some(folder) = path.parent() {
            create_folder(folder)?;
        }
        fs::write(&path, &file.bytes).map_err(io("writing", &path))?;
    }
    for run in &outcome.runs {
        let folder = root.join(&run.folder);
        create_folder(&folder)?;
        write_csv(&run.series, &folder.join("timeseries.csv"))?;
        write_parquet(run, outcome, &folder.join("timeseries.parquet"))?;
        write_metrics_json(run, outcome, &folder.join("metrics.json"))?;
    }
    write_summary(outcome, &root.join("summary.csv"))
}

/// Writes a time series as CSV: a header of column names, then one row per record, numbers
/// in shortest round-trip form ([`format_number`](crate::numbers::format_number)'s notation, which never needs quoting).
pub fn write_csv(series: &TimeSeries, path: &Path) -> Result<(), OutputError> {
    let mut out = create(path)?;
    {
        let mut w = csv::WriterBuilder::new().from_writer(&mut out);
        w.write_record(series.names()).map_err(csv_error(path))?;
        w.flush().map_err(io("writing", path))?;
    }
    let mut number = NumberBuffer::new();
    let mut line = Vec::with_capacity(32 * series.columns.len());
    for row in 0..series.len() {
        line.clear();
        for (i, c) in series.columns.iter().enumerate() {
            if i > 0 {
                line.push(b',');
            }
            line.extend_from_slice(number.bytes(c.values[row]));
        }
        line.push(b'\n');
        out.write_all(&line).map_err(io("writing", path))?;
    }
    finish(out, path)
}

fn finish(out: BufWriter<File>, path: &Path) -> Result<(), OutputError> {
    let file = out.into_inner().map_err(|e| OutputError::Io {
        action: "writing",
        path: path.to_path_buf(),
        error: e.into_error(),
    })?;
    file.sync_all().map_err(io("syncing", path))
}

/// Writes a time series as Parquet (one non-null `Float64` column per recorded column, zstd),
/// with the scenario name and label as key-value metadata.
fn write_parquet(
    run: &RunOutcome, outcome: &ScenarioOutcome, path: &Path,
) -> Result<(), OutputError> {
    let pq = |source| OutputError::Parquet {
        path: path.to_path_buf(),
        source,
    };
    let fields: Vec<Field> = run
        .series
        .columns
        .iter()
        .map(|c| Field::new(&c.name, DataType::Float64, false))
        .collect();
    let schema = Arc::new(Schema::new(fields));
    let arrays: Vec<ArrayRef> = run
        .series
        .columns
        .iter()
        .map(|c| Arc::new(Float64Array::from(c.values.clone())) as ArrayRef)
        .collect();
    let batch = if arrays.is_empty() {
        RecordBatch::new_empty(schema.clone())
    } else {
        RecordBatch::try_new(schema.clone(), arrays).map_err(|e| pq(e.into()))?
    };
    // Recorded signals are almost all distinct values: a dictionary only costs time (the
    // encoder builds it, then falls back to plain pages).
    let props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::default()))
        .set_dictionary_enabled(false)
        .set_created_by("spacearm-sim".to_string())
        .set_key_value_metadata(Some(vec![
            parquet::file::metadata::KeyValue::new("scenario".into(), outcome.name.clone()),
            parquet::file::metadata::KeyValue::new("label".into(), run.label.clone()),
        ]))
        .build();
    write_batch(&batch, path, props)
}

fn write_batch(
    batch: &RecordBatch, path: &Path, props: WriterProperties,
) -> Result<(), OutputError> {
    let pq = |source| OutputError::Parquet {
        path: path.to_path_buf(),
        source,
    };
    let file = File::create(path).map_err(io("creating", path))?;
    let mut writer = ArrowWriter::try_new(file, batch.schema(), Some(props)).map_err(pq)?;
    writer.write(batch).map_err(pq)?;
    let file = writer.into_inner().map_err(pq)?;
    file.sync_all().map_err(io("syncing", path))
}

/// Writes any Arrow record batch as a zstd-compressed Parquet file (sweep tables, say).
pub fn write_record_batch(batch: &RecordBatch, path: &Path) -> Result<(), OutputError> {
    let props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::default()))
        .set_created_by("spacearm".to_string())
        .build();
    write_batch(batch, path, props)
}

/// The stop error as data in `metrics.json`.
#[derive(Serialize)]
struct StopJson {
    message: String,
    t: f64,
}

#[derive(Serialize)]
struct MetricsJson<'a> {
    scenario: &'a str,
    label: &'a str,
    controller: &'a str,
    status: &'static str,
    stop: Option<StopJson>,
    end_time: f64,
    settings: &'a MetricSettings,
    coordinates: &'a [CoordinateMetrics],
    #[serde(skip_serializing_if = "Option::is_none")]
    task: Option<&'a TaskMetrics>,
    #[serde(skip_serializing_if = "Option::is_none")]
    limits: Option<&'a LimitMetrics>,
    counters: &'a RunCounters,
}

/// `"completed"` or `"stopped"`.
fn status(run: &RunOutcome) -> &'static str {
    if run.completed() {
        "completed"
    } else {
        "stopped"
    }
}

fn write_metrics_json(
    run: &RunOutcome, outcome: &ScenarioOutcome, path: &Path,
) -> Result<(), OutputError> {
    let doc = MetricsJson {
        scenario: &outcome.name,
        label: &run.label,
        controller: &run.kind,
        status: status(run),
        stop: run.stop.as_ref().map(|e| StopJson {
            message: e.to_string(),
            t: e.time(),
        }),
        end_time: run.metrics.end_time,
        settings: &run.metrics.settings,
        coordinates: &run.metrics.coordinates,
        task: run.task.as_ref(),
        limits: run.limits.as_ref(),
        counters: &run.counters,
    };
    let mut out = create(path)?;
    serde_json::to_writer_pretty(&mut out, &doc).map_err(|source| OutputError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    out.write_all(b"\n").map_err(io("writing", path))?;
    finish(out, path)
}

/// Column names of `summary.csv`: the run's identity, one column per [`Metric`], the end time.
pub fn summary_columns() -> Vec<&'static str> {
    let mut columns = vec!["label", "controller", "status", "coordinate"];
    columns.extend(Metric::ALL.map(Metric::name));
    columns.push("end_time");
    columns
}

/// The task columns `summary.csv` adds for a task scenario (docs/SPEC.md §7.9).
pub const TASK_SUMMARY_COLUMNS: [&str; 12] = [
    "task_position_error",
    "task_orientation_error",
    "task_position_convergence_time",
    "task_orientation_convergence_time",
    "task_relative_speed",
    "task_relative_angular_speed",
    "base_attitude_excursion",
    "base_peak_rate",
    "task_sigma_min",
    "task_path_delay",
    "task_slowed_time",
    "task_rate_saturation_time",
];

/// The values of [`TASK_SUMMARY_COLUMNS`] for one run (all `None` without a task).
pub fn task_summary(task: Option<&TaskMetrics>) -> [Option<f64>; TASK_SUMMARY_COLUMNS.len()] {
    match task {
        Some(t) => [
            Some(t.final_position_error),
            t.final_orientation_error,
            t.position_convergence_time,
            t.orientation_convergence_time,
            t.final_relative_speed,
            t.final_relative_angular_speed,
            Some(t.base_attitude_excursion),
            Some(t.base_peak_rate),
            Some(t.sigma_min),
            Some(t.path_delay),
            Some(t.slowed_time),
            Some(t.rate_saturation_time),
        ],
        None => [None; TASK_SUMMARY_COLUMNS.len()],
    }
}

/// The joint-limit columns `summary.csv` adds for a robot whose URDF gives limits
/// (docs/SPEC.md §7.10).
pub const LIMIT_SUMMARY_COLUMNS: [&str; 4] = [
    "joint_position_margin",
    "joint_peak_rate_ratio",
    "joint_peak_effort_ratio",
    "joint_time_over_limits",
];

/// The values of [`LIMIT_SUMMARY_COLUMNS`] for one run.
fn limit_summary(limits: Option<&LimitMetrics>) -> [Option<f64>; LIMIT_SUMMARY_COLUMNS.len()] {
    match limits {
        Some(l) => [
            l.position_margin,
            l.peak_rate_ratio,
            l.peak_effort_ratio,
            Some(l.time_over_limits),
        ],
        None => [None; LIMIT_SUMMARY_COLUMNS.len()],
    }
}

fn write_summary(outcome: &ScenarioOutcome, path: &Path) -> Result<(), OutputError> {
    let mut out = create(path)?;
    let csv_err = csv_error(path);
    {
        let mut w = csv::WriterBuilder::new().from_writer(&mut out);
        // A task scenario's rows also carry the run's task metrics, and a robot with joint
        // limits the run's margins to them (the same on each of its rows); other scenarios'
        // files keep the columns of `summary_columns`.
        let task = outcome.runs.iter().any(|r| r.task.is_some());
        let limits = outcome.runs.iter().any(|r| r.limits.is_some());
        let mut columns = summary_columns();
        if task {
            columns.extend(TASK_SUMMARY_COLUMNS);
        }
        if limits {
            columns.extend(LIMIT_SUMMARY_COLUMNS);
        }
        w.write_record(columns).map_err(csv_err)?;
        for run in &outcome.runs {
            for c in &run.metrics.coordinates {
                let mut record = vec![
                    run.label.clone(),
                    run.kind.clone(),
                    status(run).to_string(),
                    c.coordinate.to_string(),
                ];
                record.extend(Metric::ALL.map(|m| format_optional(m.of(c))));
                record.push(format_optional(Some(run.metrics.end_time)));
                if task {
                    record.extend(task_summary(run.task.as_ref()).map(format_optional));
                }
                if limits {
                    record.extend(limit_summary(run.limits.as_ref()).map(format_optional));
                }
                w.write_record(record).map_err(csv_err)?;
            }
        }
        w.flush().map_err(io("writing", path))?;
    }
    finish(out, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A result file whose last buffered bytes cannot be written is an error, not a file cut
    /// short in silence: `/dev/full` accepts the open and fails every write with ENOSPC.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_write_that_fails_at_the_final_flush_is_reported() {
        use std::io::Write;
        let path = Path::new("/dev/full");
        let mut out = BufWriter::new(File::options().write(true).open(path).unwrap());
        out.write_all(b"t,q0\n0,1\n").unwrap();
        let e = finish(out, path).unwrap_err();
        assert!(
            matches!(&e, OutputError::Io { action: "writing", path: p, .. } if p == path),
            "{e:?}"
        );
    }
}
