//! Result files, written atomically.
//!
//! Layout of a result directory:
//!
//! ```text
//! <dir>/scenario.toml              the scenario, as `run` accepts it
//! <dir>/summary.csv                one row per controller and coordinate
//! <dir>/<folder>/timeseries.csv    the recorded columns (see crate::record)
//! <dir>/<folder>/timeseries.parquet
//! <dir>/<folder>/metrics.json      status, stop error, metric settings, per-coordinate metrics
//! ```
//!
//! `<folder>` is the label made safe ([`folder_name`]). Everything is first
//! written into a temporary directory next to `<dir>` and renamed into place when complete, so
//! `<dir>` either holds a whole result or is untouched. An existing `<dir>` is replaced only if
//! it looks like a result directory (it holds `summary.csv`) or is empty. Files contain no
//! timestamps, wall times or paths: the same outcome gives the same bytes.

use crate::metrics::{CoordinateMetrics, Metric, MetricSettings};
use crate::record::{TimeSeries, write_number};
use crate::run::{RunCounters, RunOutcome, ScenarioOutcome};
use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::properties::WriterProperties;
use serde::Serialize;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Names that a result folder may not take (files at the top of a result directory).
pub const RESERVED_FOLDERS: [&str; 2] = ["summary.csv", "scenario.toml"];

/// The folder name for a label: ASCII letters, digits and `-_.+=` are kept, every other
/// character (space, `/`, `\`, `:`, non-ASCII, …) becomes `_`; a leading `.` becomes `_` (no
/// hidden folders, no `..`); at most 64 characters; an empty result is `run`. Two labels whose
/// folder names are equal ignoring ASCII case are rejected by validation.
pub fn folder_name(label: &str) -> String {
    let mut out: String = label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.+=".contains(c) {
                c
            } else {
                '_'
            }
        })
        .take(64)
        .collect();
    if out.starts_with('.') {
        out.replace_range(0..1, "_");
    }
    if out.is_empty() {
        out.push_str("run");
    }
    out
}

/// Why result files could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A file-system operation failed.
    #[error("{action} {}: {source}", path.display())]
    Io {
        /// What was being done.
        action: &'static str,
        /// On which path.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The Parquet writer failed.
    #[error("writing {}: {source}", path.display())]
    Parquet {
        /// The file.
        path: PathBuf,
        /// The error.
        source: parquet::errors::ParquetError,
    },
    /// JSON serialisation failed.
    #[error("writing {}: {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The error.
        source: serde_json::Error,
    },
    /// The CSV writer failed.
    #[error("writing {}: {source}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The error.
        source: csv::Error,
    },
    /// The target exists and does not look like a result directory.
    #[error("refusing to replace {}: it exists and is not a spacearm result directory (no {marker})", dir.display())]
    NotAResultDirectory {
        /// The target directory.
        dir: PathBuf,
        /// The file whose presence would mark it as an earlier result.
        marker: String,
    },
    /// A writer of extra files (plots, reports) failed.
    #[error("{0}")]
    Extra(String),
}

fn io<'a>(action: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> OutputError + 'a {
    move |source| OutputError::Io {
        action,
        path: path.to_path_buf(),
        source,
    }
}

/// A buffered writer to a new file at `path`.
fn create(path: &Path) -> Result<BufWriter<File>, OutputError> {
    let file = File::create(path).map_err(io("creating", path))?;
    Ok(BufWriter::new(file))
}

fn csv_error(path: &Path) -> impl Fn(csv::Error) -> OutputError + Copy + '_ {
    move |source| OutputError::Csv {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes every result file of `outcome` into `dir`, atomically (see the module docs).
pub fn write_results(outcome: &ScenarioOutcome, dir: impl AsRef<Path>) -> Result<(), OutputError> {
    write_results_with(outcome, dir, |_| Ok(()))
}

/// As [`write_results`], then lets `extra` add files (plots, say) to the staged directory
/// before it is moved into place; if `extra` fails, nothing is moved.
pub fn write_results_with(
    outcome: &ScenarioOutcome, dir: impl AsRef<Path>,
    extra: impl FnOnce(&Path) -> Result<(), Box<dyn std::error::Error + Send + Sync>>,
) -> Result<(), OutputError> {
    write_dir_atomically(dir.as_ref(), "summary.csv", |staged| {
        write_tree(outcome, staged)?;
        extra(staged)
    })
}

/// Fills a fresh temporary directory next to `dir` with `fill`, then renames it to `dir`.
///
/// An existing `dir` is replaced only if it is empty or holds `marker` (the file that marks
/// an earlier result of the same kind, e.g. `summary.csv`); otherwise nothing is written.
/// On any error the temporary directory is removed and `dir` is left as it was.
pub fn write_dir_atomically(
    dir: &Path, marker: &str,
    fill: impl FnOnce(&Path) -> Result<(), Box<dyn std::error::Error + Send + Sync>>,
) -> Result<(), OutputError> {
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&parent).map_err(io("creating", &parent))?;
    let base = dir
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "results".into());
    if dir.exists() {
        let is_result = dir.join(marker).is_file();
        let empty = fs::read_dir(dir)
            .map_err(io("reading", dir))?
            .next()
            .is_none();
        if !is_result && !empty {
            return Err(OutputError::NotAResultDirectory {
                dir: dir.to_path_buf(),
                marker: marker.to_string(),
            });
        }
    }
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{base}.partial-"))
        .tempdir_in(&parent)
        .map_err(io("creating a temporary directory in", &parent))?;
    fill(tmp.path()).map_err(|e| match e.downcast::<OutputError>() {
        Ok(e) => *e,
        Err(e) => OutputError::Extra(e.to_string()),
    })?;
    // Complete: move into place. The temporary directory is removed on any error above.
    let staged = tmp.keep();
    let result = replace_dir(&staged, dir, &parent, &base);
    if result.is_err() {
        let _ = fs::remove_dir_all(&staged);
    }
    result
}

fn replace_dir(staged: &Path, dir: &Path, parent: &Path, base: &str) -> Result<(), OutputError> {
    if dir.exists() {
        let old = tempfile::Builder::new()
            .prefix(&format!(".{base}.old-"))
            .tempdir_in(parent)
            .map_err(io("creating a temporary directory in", parent))?
            .keep();
        let old_target = old.join("previous");
        fs::rename(dir, &old_target).map_err(io("moving the previous results away from", dir))?;
        if let Err(source) = fs::rename(staged, dir) {
            let _ = fs::rename(&old_target, dir);
            let _ = fs::remove_dir_all(&old);
            return Err(OutputError::Io {
                action: "moving the new results to",
                path: dir.to_path_buf(),
                source,
            });
        }
        let _ = fs::remove_dir_all(&old);
    } else {
        fs::rename(staged, dir).map_err(io("moving the new results to", dir))?;
    }
    Ok(())
}

/// Writes the files of `outcome` into an existing directory (not atomic by itself).
fn write_tree(outcome: &ScenarioOutcome, root: &Path) -> Result<(), OutputError> {
    let path = root.join("scenario.toml");
    fs::write(&path, &outcome.scenario_toml).map_err(io("writing", &path))?;
    for run in &outcome.runs {
        let folder = root.join(&run.folder);
        fs::create_dir_all(&folder).map_err(io("creating", &folder))?;
        write_csv(&run.series, &folder.join("timeseries.csv"))?;
        write_parquet(run, outcome, &folder.join("timeseries.parquet"))?;
        write_metrics_json(run, outcome, &folder.join("metrics.json"))?;
    }
    write_summary(outcome, &root.join("summary.csv"))
}

/// Writes a time series as CSV: a header of column names, then one row per record, numbers
/// in shortest round-trip form.
pub fn write_csv(series: &TimeSeries, path: &Path) -> Result<(), OutputError> {
    let mut out = create(path)?;
    let csv_err = csv_error(path);
    {
        let mut w = csv::WriterBuilder::new().from_writer(&mut out);
        w.write_record(series.names()).map_err(csv_err)?;
        let mut cell = String::new();
        for row in 0..series.len() {
            for c in &series.columns {
                cell.clear();
                let _ = write_number(&mut cell, c.values[row]);
                w.write_field(&cell).map_err(csv_err)?;
            }
            w.write_record(None::<&[u8]>).map_err(csv_err)?;
        }
        w.flush().map_err(io("writing", path))?;
    }
    finish(out, path)
}

fn finish(out: BufWriter<File>, path: &Path) -> Result<(), OutputError> {
    let file = out.into_inner().map_err(|e| OutputError::Io {
        action: "writing",
        path: path.to_path_buf(),
        source: e.into_error(),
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
    let props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::default()))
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

fn write_summary(outcome: &ScenarioOutcome, path: &Path) -> Result<(), OutputError> {
    let mut out = create(path)?;
    let csv_err = csv_error(path);
    {
        let mut w = csv::WriterBuilder::new().from_writer(&mut out);
        w.write_record(summary_columns()).map_err(csv_err)?;
        let num = |v: Option<f64>| -> String {
            let mut s = String::new();
            if let Some(v) = v {
                let _ = write_number(&mut s, v);
            }
            s
        };
        for run in &outcome.runs {
            for c in &run.metrics.coordinates {
                let mut record = vec![
                    run.label.clone(),
                    run.kind.clone(),
                    status(run).to_string(),
                    c.coordinate.to_string(),
                ];
                record.extend(Metric::ALL.map(|m| num(m.of(c))));
                record.push(num(Some(run.metrics.end_time)));
                w.write_record(record).map_err(csv_err)?;
            }
        }
        w.flush().map_err(io("writing", path))?;
    }
    finish(out, path)
}
