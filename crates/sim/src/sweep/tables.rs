//! Writing a sweep's tables: `runs.csv`, `runs.parquet`, `summary.csv` and `summary.json`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use serde::Serialize;
use toml::Value;

use super::{ColumnSummary, SUMMARY_STATISTICS, SweepResult};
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

/// One column of the runs table, as every writer of it sees it (`runs.csv`, `runs.parquet` and
/// the Python package's arrays): [`runs_columns`] is the one list of them.
#[derive(Clone, Debug, PartialEq)]
pub struct RunsColumn<'a> {
    /// The column's name: `run`, `status`, `error`, a swept key or a metric column.
    pub name: &'a str,
    /// One value per run, in run order.
    pub values: RunsValues<'a>,
}

/// The values of a [`RunsColumn`].
#[derive(Clone, Debug, PartialEq)]
pub enum RunsValues<'a> {
    /// The run numbers.
    Run(Vec<u64>),
    /// Each run's status or error.
    Text(Vec<&'a str>),
    /// A swept key's value in each run, as its plan holds it; `numeric` when every value is a
    /// number (integers included), which the tables then hold as floats.
    Swept {
        /// The values.
        values: Vec<&'a Value>,
        /// Whether every value is a number.
        numeric: bool,
    },
    /// A metric column: each run's value, `None` where the run has none.
    Metric(Vec<Option<f64>>),
}

impl RunsValues<'_> {
    /// A numeric swept key's values as floats (NaN for any other value).
    pub fn numbers(values: &[&Value]) -> Vec<f64> {
        values
            .iter()
            .map(|v| match v {
                Value::Float(f) => *f,
                Value::Integer(i) => *i as f64,
                _ => f64::NAN,
            })
            .collect()
    }

    /// The text of the value of run `row`, as `runs.csv` writes it.
    fn text(&self, row: usize) -> String {
        match self {
            RunsValues::Run(v) => v[row].to_string(),
            RunsValues::Text(v) => v[row].to_string(),
            RunsValues::Swept { values, .. } => value_text(values[row]),
            RunsValues::Metric(v) => format_optional(v[row]),
        }
    }
}

/// The columns of the runs table, in order: `run`, `status`, `error`, one per swept key, then
/// one per metric column.
pub fn runs_columns(result: &SweepResult) -> Vec<RunsColumn<'_>> {
    let rows = &result.rows;
    let mut columns = vec![
        RunsColumn {
            name: "run",
            values: RunsValues::Run(rows.iter().map(|r| r.run as u64).collect()),
        },
        RunsColumn {
            name: "status",
            values: RunsValues::Text(rows.iter().map(|r| r.status).collect()),
        },
        RunsColumn {
            name: "error",
            values: RunsValues::Text(rows.iter().map(|r| r.error.as_str()).collect()),
        },
    ];
    for (k, key) in result.keys.iter().enumerate() {
        let values: Vec<&Value> = rows.iter().map(|r| &r.swept[k]).collect();
        let numeric = values
            .iter()
            .all(|v| matches!(v, Value::Float(_) | Value::Integer(_)));
        columns.push(RunsColumn {
            name: key,
            values: RunsValues::Swept { values, numeric },
        });
    }
    for (c, name) in result.metric_columns.iter().enumerate() {
        columns.push(RunsColumn {
            name,
            values: RunsValues::Metric(rows.iter().map(|r| r.metrics[c]).collect()),
        });
    }
    columns
}

fn write_runs_csv(result: &SweepResult, path: &Path) -> Result<()> {
    let csv_err = csv_error(path);
    let mut w = csv::Writer::from_path(path).map_err(&csv_err)?;
    let columns = runs_columns(result);
    w.write_record(columns.iter().map(|c| c.name))
        .map_err(&csv_err)?;
    for row in 0..result.rows.len() {
        w.write_record(columns.iter().map(|c| c.values.text(row)))
            .map_err(&csv_err)?;
    }
    flush(w, path)
}

fn write_runs_parquet(result: &SweepResult, path: &Path) -> Result<()> {
    let (fields, columns): (Vec<Field>, Vec<ArrayRef>) = runs_columns(result)
        .into_iter()
        .map(|c| -> (Field, ArrayRef) {
            match c.values {
                RunsValues::Run(v) => (
                    Field::new(c.name, DataType::UInt64, false),
                    Arc::new(UInt64Array::from(v)),
                ),
                RunsValues::Text(v) => (
                    Field::new(c.name, DataType::Utf8, false),
                    Arc::new(StringArray::from(v)),
                ),
                RunsValues::Swept {
                    values,
                    numeric: true,
                } => (
                    Field::new(c.name, DataType::Float64, false),
                    Arc::new(Float64Array::from(RunsValues::numbers(&values))),
                ),
                RunsValues::Swept { values, .. } => (
                    Field::new(c.name, DataType::Utf8, false),
                    Arc::new(StringArray::from_iter_values(
                        values.into_iter().map(value_text),
                    )),
                ),
                RunsValues::Metric(v) => (
                    Field::new(c.name, DataType::Float64, true),
                    Arc::new(Float64Array::from(v)),
                ),
            }
        })
        .unzip();
    let batch = RecordBatch::try_new(Arc::new(Schema::new(fields)), columns)?;
    crate::output::write_record_batch(&batch, path)?;
    Ok(())
}

fn write_summary(result: &SweepResult, dir: &Path) -> Result<()> {
    let path = dir.join("summary.csv");
    let csv_err = csv_error(&path);
    let mut w = csv::Writer::from_path(&path).map_err(&csv_err)?;
    let header = ["column", "count"]
        .into_iter()
        .chain(SUMMARY_STATISTICS.iter().map(|(name, _)| *name));
    w.write_record(header).map_err(&csv_err)?;
    for s in &result.summary {
        let stats = SUMMARY_STATISTICS
            .iter()
            .map(|(_, stat)| format_optional(stat(s)));
        let record = [s.column.clone(), s.count.to_string()]
            .into_iter()
            .chain(stats);
        w.write_record(record).map_err(&csv_err)?;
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
    mut extra: impl FnMut(&Path) -> std::result::Result<(), Box<dyn std::error::Error + Send + Sync>>,
) -> Result<PathBuf> {
    crate::output::write_dir_atomically(out, "runs.csv", |dir| {
        write_runs_csv(result, &dir.join("runs.csv"))?;
        write_runs_parquet(result, &dir.join("runs.parquet"))?;
        write_summary(result, dir)?;
        extra(dir)
    })?;
    Ok(out.to_path_buf())
}
