//! Writing a sweep's tables: `runs.csv`, `runs.parquet`, `summary.csv` and `summary.json`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use serde::Serialize;
use toml::Value;

use super::{ColumnSummary, SweepResult};
use crate::numbers::{format_number, format_optional};
use crate::output::OutputError;

/// Why a sweep's tables could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepWriteError {
    /// Creating or writing a file failed.
    #[error("writing {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The CSV writer failed.
    #[error("writing {}: {source}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The CSV error.
        source: csv::Error,
    },
    /// Building the Arrow batch failed.
    #[error("building the runs table: {0}")]
    Arrow(#[from] arrow_schema::ArrowError),
    /// The JSON summary could not be serialised.
    #[error("serialising summary.json: {0}")]
    Json(#[from] serde_json::Error),
    /// The output folder could not be staged or replaced, or the Parquet file failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

type Result<T> = std::result::Result<T, SweepWriteError>;

fn csv_error(path: &Path) -> impl Fn(csv::Error) -> SweepWriteError + '_ {
    move |source| SweepWriteError::Csv {
        path: path.to_path_buf(),
        source,
    }
}

/// A swept value as the tables show it: a string without quotes, a float in shortest
/// round-trip form, anything else as TOML.
pub fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Float(f) => format_number(*f),
        other => other.to_string(),
    }
}

fn write_runs_csv(result: &SweepResult, path: &Path) -> Result<()> {
    let csv_err = csv_error(path);
    let mut w = csv::Writer::from_path(path).map_err(&csv_err)?;
    let mut header = vec!["run".to_string(), "status".into(), "error".into()];
    header.extend(result.keys.iter().cloned());
    header.extend(result.metric_columns.iter().cloned());
    w.write_record(&header).map_err(&csv_err)?;
    for row in &result.rows {
        let mut rec = vec![
            row.run.to_string(),
            row.status.to_string(),
            row.error.clone(),
        ];
        rec.extend(row.swept.iter().map(value_text));
        rec.extend(row.metrics.iter().map(|v| format_optional(*v)));
        w.write_record(&rec).map_err(&csv_err)?;
    }
    flush(w, path)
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
    crate::output::write_record_batch(&batch, path)?;
    Ok(())
}

fn write_summary(result: &SweepResult, dir: &Path) -> Result<()> {
    let path = dir.join("summary.csv");
    let csv_err = csv_error(&path);
    let mut w = csv::Writer::from_path(&path).map_err(&csv_err)?;
    w.write_record([
        "column", "count", "mean", "std", "min", "p5", "p50", "p95", "max",
    ])
    .map_err(&csv_err)?;
    for s in &result.summary {
        w.write_record([
            s.column.clone(),
            s.count.to_string(),
            format_optional(s.mean),
            format_optional(s.std),
            format_optional(s.min),
            format_optional(s.p5),
            format_optional(s.p50),
            format_optional(s.p95),
            format_optional(s.max),
        ])
        .map_err(&csv_err)?;
    }
    flush(w, &path)?;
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
        .map_err(|source| SweepWriteError::Io { path, source })?;
    Ok(())
}

fn flush(mut w: csv::Writer<std::fs::File>, path: &Path) -> Result<()> {
    w.flush().map_err(|source| SweepWriteError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes the sweep's tables into `out`, atomically.
pub fn write_sweep(result: &SweepResult, out: &Path) -> Result<PathBuf> {
    write_sweep_with(result, out, |_| Ok(()))
}

/// As [`write_sweep`], then lets `extra` add files (figures, say) to the staged folder before
/// it is moved into place; if `extra` fails, nothing is moved.
pub fn write_sweep_with(
    result: &SweepResult, out: &Path,
    extra: impl FnOnce(&Path) -> std::result::Result<(), Box<dyn std::error::Error + Send + Sync>>,
) -> Result<PathBuf> {
    crate::output::write_dir_atomically(out, "runs.csv", |dir| {
        write_runs_csv(result, &dir.join("runs.csv"))?;
        write_runs_parquet(result, &dir.join("runs.parquet"))?;
        write_summary(result, dir)?;
        extra(dir)
    })?;
    Ok(out.to_path_buf())
}
